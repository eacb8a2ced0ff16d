//! Any bytes as an MTL library, as `phongc serve` and `material = mtl` feed the reader
//! files they did not write: the reader never panics, and what `phongc import` writes
//! of a library it accepts reads back as a program with no syntax error.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(file) = phongc_mesh::parse_mtl(data) {
        // Its maps are not found there: each material is written, or said not to be.
        let imported = phongc::import_mtl_file(std::path::Path::new("/nonexistent/fuzz.mtl"), &file);
        let mut diagnostics = Vec::new();
        phongc_front::parse(0, &imported.text, &mut diagnostics);
        assert!(diagnostics.is_empty(), "{}\n{diagnostics:?}", imported.text);
    }
});
