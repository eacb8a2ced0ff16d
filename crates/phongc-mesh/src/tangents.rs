//! Tangents for normal maps: MikkTSpace's (Mikkelsen 2008), the convention Blender,
//! xNormal, Substance and glTF bake tangent-space normal maps in, computed by
//! `bevy_mikktspace` (a byte-identical port of the reference C code).
//!
//! MikkTSpace gives a tangent per triangle corner; a vertex whose corners get different
//! ones (a UV seam, a mirrored half) is split, so that each vertex carries one.

use crate::MeshData;
use std::collections::HashMap;

/// What MikkTSpace reads: the triangles of a mesh, with texture coordinates in the
/// convention the maps are baked in (v up, OBJ's `vt`: phongc's v is down).
struct Corners<'a> {
    mesh: &'a MeshData,
    /// Per corner (3 per triangle), the tangent written back.
    tangents: Vec<[f32; 4]>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[3 * face + vert] as usize
    }
}

impl bevy_mikktspace::Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangle_count()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)]
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.vertex(face, vert)]
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let [u, v] = self.mesh.uvs[self.vertex(face, vert)];
        [u, 1.0 - v]
    }

    fn set_tangent(
        &mut self,
        tangent_space: Option<bevy_mikktspace::TangentSpace>,
        face: usize,
        vert: usize,
    ) {
        // A corner MikkTSpace leaves without one (a degenerate triangle with no
        // neighbour) gets +x: any tangent, since its triangle covers no pixel.
        self.tangents[3 * face + vert] =
            tangent_space.map_or([1.0, 0.0, 0.0, 1.0], |t| t.tangent_encoded());
    }
}

/// `mesh` with a MikkTSpace tangent per vertex: its vertices split where corners of one
/// vertex get different tangents, its triangles in the same order.
pub fn with_tangents(mesh: &MeshData) -> MeshData {
    let mut corners = Corners {
        mesh,
        tangents: vec![[1.0, 0.0, 0.0, 1.0]; mesh.indices.len()],
    };
    // It fails only for a mesh with no triangle: nothing to draw, any tangents do.
    let _ = bevy_mikktspace::generate_tangents(&mut corners);
    let mut out = MeshData {
        origin: mesh.origin,
        ..MeshData::default()
    };
    let mut vertices: HashMap<(u32, [u32; 4]), u32> = HashMap::new();
    for (&i, tangent) in mesh.indices.iter().zip(&corners.tangents) {
        let key = (i, tangent.map(f32::to_bits));
        let index = *vertices.entry(key).or_insert_with(|| {
            let v = i as usize;
            out.positions.push(mesh.positions[v]);
            out.normals.push(mesh.normals[v]);
            out.colors.push(mesh.colors[v]);
            out.uvs.push(mesh.uvs[v]);
            out.tangents.push(*tangent);
            (out.positions.len() - 1) as u32
        });
        out.indices.push(index);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit quad in the xy plane facing +z, u along +x and v (phongc's, down) along −y.
    fn quad() -> MeshData {
        let mut m = MeshData::default();
        for (p, uv) in [
            ([0.0, 0.0, 0.0], [0.0, 1.0]),
            ([1.0, 0.0, 0.0], [1.0, 1.0]),
            ([1.0, 1.0, 0.0], [1.0, 0.0]),
            ([0.0, 1.0, 0.0], [0.0, 0.0]),
        ] {
            m.push_vertex(p, [0.0, 0.0, 1.0], uv);
        }
        m.push_triangle(0, 1, 2);
        m.push_triangle(0, 2, 3);
        m
    }

    #[test]
    fn the_tangent_follows_u_and_the_bitangent_the_maps_up() {
        let m = with_tangents(&quad());
        assert_eq!(m.vertex_count(), 4, "one tangent per vertex: nothing split");
        for t in &m.tangents {
            // T = +x; B = w · N × T = +y, up the image (the baker's v, OBJ's vt).
            assert!((t[0] - 1.0).abs() < 1e-6 && t[1].abs() < 1e-6 && t[2].abs() < 1e-6);
            assert_eq!(t[3], 1.0);
        }
    }

    #[test]
    fn a_mirrored_half_splits_its_shared_vertices() {
        // The second triangle's UVs wind the other way (a mirrored half, as symmetric
        // models are unwrapped): its tangent frame has the other handedness, so the two
        // vertices it shares with the first are split.
        let mut m = quad();
        m.uvs[3] = [2.0, 0.0];
        let t = with_tangents(&m);
        assert_eq!(t.triangle_count(), 2);
        assert_eq!(t.vertex_count(), 6, "vertices 0 and 2 split");
        let handedness = |tri: usize| t.tangents[t.indices[3 * tri] as usize][3];
        assert_eq!(handedness(0), -handedness(1));
        // Each triangle's corners agree with each other.
        for tri in 0..2 {
            let w: Vec<f32> = (0..3)
                .map(|k| t.tangents[t.indices[3 * tri + k] as usize][3])
                .collect();
            assert!(w.iter().all(|&x| x == w[0]));
        }
    }
}
