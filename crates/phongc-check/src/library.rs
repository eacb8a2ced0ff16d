/// The built-in material library, in scope in every file (`shaders/materials.phong`).
pub const LIBRARY_SOURCE: &str = include_str!("../../../shaders/materials.phong");

/// The file name diagnostics use for the built-in library.
pub const LIBRARY_NAME: &str = "<built-in>/materials.phong";
