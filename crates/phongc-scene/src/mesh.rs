use phongc_check::Mesh;
pub use phongc_mesh::MeshData;
use std::f64::consts::TAU;
use std::sync::Arc;

/// The triangles of a mesh: built-in ones generated, OBJ files as the checker read them.
pub fn build_mesh(mesh: &Mesh) -> Arc<MeshData> {
    Arc::new(match *mesh {
        Mesh::Sphere { slices, stacks } => sphere(slices, stacks),
        Mesh::Torus {
            segments,
            sides,
            major_radius,
            minor_radius,
        } => torus(segments, sides, major_radius, minor_radius),
        Mesh::Cube => cube(),
        Mesh::Plane => plane(),
        Mesh::Obj(ref obj) => return Arc::clone(&obj.data),
    })
}

/// The triangles `object` is drawn with: its mesh's, with MikkTSpace tangents (vertices
/// split where they differ) where a normal map is drawn on it. Both renderers take this.
pub fn object_mesh(object: &phongc_check::Object) -> Arc<MeshData> {
    let mesh = build_mesh(&object.mesh);
    if object.normal_mapped() {
        Arc::new(phongc_mesh::tangents::with_tangents(&mesh))
    } else {
        mesh
    }
}

/// A (rows + 1) × (columns + 1) grid of vertices, two triangles per cell; `at(u, v)` gives
/// position and normal with u across columns and v down rows, oriented so that
/// (u, v) → (u + 1, v) → (u + 1, v + 1) is counter-clockwise seen from outside. The
/// texture coordinates are (u, 1 − v): the image's top row maps to the last grid row.
fn grid(columns: u32, rows: u32, at: impl Fn(f64, f64) -> ([f64; 3], [f64; 3])) -> MeshData {
    let mut mesh = MeshData::default();
    for row in 0..=rows {
        for column in 0..=columns {
            let (u, v) = (
                f64::from(column) / f64::from(columns),
                f64::from(row) / f64::from(rows),
            );
            let (p, n) = at(u, v);
            mesh.push_vertex(p, n, [u, 1.0 - v]);
        }
    }
    let index = |column: u32, row: u32| row * (columns + 1) + column;
    for row in 0..rows {
        for column in 0..columns {
            let (a, b) = (index(column, row), index(column + 1, row));
            let (c, d) = (index(column + 1, row + 1), index(column, row + 1));
            mesh.push_triangle(a, b, c);
            mesh.push_triangle(a, c, d);
        }
    }
    mesh
}

/// sin and cos of `fraction` of a full turn, exact at 0, ½ and 1 so that seams and poles
/// of a closed mesh meet at identical positions.
fn turn(fraction: f64) -> (f64, f64) {
    match fraction {
        0.0 | 1.0 => (0.0, 1.0),
        0.5 => (0.0, -1.0),
        _ => (TAU * fraction).sin_cos(),
    }
}

/// Radius 1 at the origin, poles on ±Y, normals = positions.
fn sphere(slices: u32, stacks: u32) -> MeshData {
    // Rows run from the south pole (v = 0) up to the north pole, columns turn from +Z
    // towards +X: that makes the grid's cells counter-clockwise seen from outside.
    let at = |u: f64, v: f64| {
        let (sin_theta, cos_theta) = turn(u);
        let (sin_phi, cos_phi) = turn((1.0 - v) / 2.0);
        let p = [sin_phi * sin_theta, cos_phi, sin_phi * cos_theta];
        (p, p)
    };
    drop_degenerate(grid(slices, stacks, at))
}

/// Removes triangles with two identical positions (at the poles of a sphere).
fn drop_degenerate(mut mesh: MeshData) -> MeshData {
    let positions = mesh.positions.clone();
    let indices = std::mem::take(&mut mesh.indices);
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| positions[i as usize]);
        if a != b && b != c && a != c {
            mesh.indices.extend_from_slice(tri);
        }
    }
    mesh
}

/// Around the Y axis: the tube's centre circle has `major` radius in the XZ plane.
fn torus(segments: u32, sides: u32, major: f64, minor: f64) -> MeshData {
    grid(segments, sides, |u, v| {
        let ((sin_around, cos_around), (sin_tube, cos_tube)) = (turn(u), turn(v));
        let ring = major + minor * cos_tube;
        let p = [ring * sin_around, minor * sin_tube, ring * cos_around];
        let n = [cos_tube * sin_around, sin_tube, cos_tube * cos_around];
        (p, n)
    })
}

/// Four corners c ± u ± v, counter-clockwise around the normal u × v; the texture's
/// top-left corner is at c − u + v.
fn quad(mesh: &mut MeshData, centre: [f64; 3], u: [f64; 3], v: [f64; 3]) {
    let normal = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let corner = |su: f64, sv: f64| [0, 1, 2].map(|i| centre[i] + su * u[i] + sv * v[i]);
    let a = mesh.push_vertex(corner(-1.0, -1.0), normal, [0.0, 1.0]);
    let b = mesh.push_vertex(corner(1.0, -1.0), normal, [1.0, 1.0]);
    let c = mesh.push_vertex(corner(1.0, 1.0), normal, [1.0, 0.0]);
    let d = mesh.push_vertex(corner(-1.0, 1.0), normal, [0.0, 0.0]);
    mesh.push_triangle(a, b, c);
    mesh.push_triangle(a, c, d);
}

/// Side 2, centred, one normal per face.
fn cube() -> MeshData {
    let mut mesh = MeshData::default();
    let faces: [([f64; 3], [f64; 3], [f64; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (centre, u, v) in faces {
        quad(&mut mesh, centre, u, v);
    }
    mesh
}

/// 2 × 2 in the XZ plane, normal +Y.
fn plane() -> MeshData {
    let mut mesh = MeshData::default();
    quad(&mut mesh, [0.0; 3], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle's winding agrees with its vertex normals: front faces are CCW.
    fn assert_outward(mesh: &MeshData, name: &str) {
        assert!(mesh.triangle_count() > 0, "{name}: no triangles");
        for tri in mesh.indices.chunks_exact(3) {
            let p = tri
                .iter()
                .map(|&i| glam::Vec3::from(mesh.positions[i as usize]))
                .collect::<Vec<_>>();
            let n = tri
                .iter()
                .map(|&i| glam::Vec3::from(mesh.normals[i as usize]))
                .fold(glam::Vec3::ZERO, |a, b| a + b);
            let geometric = (p[1] - p[0]).cross(p[2] - p[0]);
            assert!(
                geometric.dot(n) > 0.0,
                "{name}: triangle {tri:?} winds inward"
            );
        }
    }

    #[test]
    fn built_in_meshes_wind_counter_clockwise_seen_from_outside() {
        assert_outward(&sphere(16, 8), "sphere");
        assert_outward(&torus(24, 12, 1.0, 0.3), "torus");
        assert_outward(&cube(), "cube");
        assert_outward(&plane(), "plane");
    }

    #[test]
    fn sphere_has_unit_normals_equal_to_positions_and_no_degenerate_triangles() {
        let mesh = sphere(8, 4);
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            assert_eq!(p, n);
            assert!((glam::Vec3::from(*p).length() - 1.0).abs() < 1e-6);
        }
        // 8 slices × 4 stacks, minus one triangle per cell in the two polar rows.
        assert_eq!(mesh.triangle_count(), 8 * 4 * 2 - 2 * 8);
    }
}
