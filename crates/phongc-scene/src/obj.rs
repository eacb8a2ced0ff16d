//! Wavefront OBJ meshes, through `tobj`.

use crate::{MeshData, MeshError};
use std::path::Path;

/// Loads every model of an OBJ file as one mesh. Faces are triangulated; vertices missing
/// a normal get the area-weighted average of their faces' normals; vertices without a
/// colour are white, without texture coordinates (0, 0). OBJ's `vt` has v pointing up, so
/// it is flipped to the image-row convention of [`MeshData::uvs`].
pub(crate) fn load(path: &Path) -> Result<MeshData, MeshError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..tobj::LoadOptions::default()
    };
    let (models, _materials) = tobj::load_obj(path, &options).map_err(|e| MeshError::Obj {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut mesh = MeshData::default();
    for model in models {
        let m = model.mesh;
        let base = mesh.positions.len() as u32;
        let count = m.positions.len() / 3;
        let triple = |v: &[f32], i: usize| [v[3 * i], v[3 * i + 1], v[3 * i + 2]];
        for i in 0..count {
            mesh.positions.push(triple(&m.positions, i));
            mesh.colors
                .push(if m.vertex_color.len() == m.positions.len() {
                    triple(&m.vertex_color, i)
                } else {
                    [1.0; 3]
                });
            mesh.uvs.push(if m.texcoords.len() == 2 * count {
                [m.texcoords[2 * i], 1.0 - m.texcoords[2 * i + 1]]
            } else {
                [0.0; 2]
            });
        }
        let indices: Vec<u32> = m.indices.iter().map(|i| base + i).collect();
        if m.normals.len() == m.positions.len() {
            mesh.normals
                .extend((0..count).map(|i| triple(&m.normals, i)));
        } else {
            mesh.normals
                .extend(face_normals(&mesh.positions[base as usize..], &m.indices));
        }
        mesh.indices.extend(indices);
    }
    if mesh.indices.is_empty() {
        return Err(MeshError::Empty {
            path: path.to_path_buf(),
        });
    }
    Ok(mesh)
}

fn face_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    let mut sums = vec![glam::DVec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let p: Vec<glam::DVec3> = tri
            .iter()
            .map(|&i| glam::Vec3::from(positions[i as usize]).as_dvec3())
            .collect();
        let area_normal = (p[1] - p[0]).cross(p[2] - p[0]);
        for &i in tri {
            sums[i as usize] += area_normal;
        }
    }
    sums.iter()
        .map(|n| n.normalize_or_zero().as_vec3().to_array())
        .collect()
}
