//! Any bytes as an OBJ file: the reader never panics, and a mesh it accepts is drawable
//! (every index in range, every number finite, three indices per triangle).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(file) = phongc_mesh::parse_obj(data) {
        let m = file.mesh;
        assert!(!m.indices.is_empty() && m.indices.len() % 3 == 0);
        let n = m.positions.len();
        assert!(m.normals.len() == n && m.colors.len() == n && m.uvs.len() == n);
        assert!(m.indices.iter().all(|&i| (i as usize) < n));
        assert!(m.positions.iter().chain(&m.normals).chain(&m.colors).flatten().all(|c| c.is_finite()));
        assert!(m.uvs.iter().flatten().all(|c| c.is_finite()));
    }
});
