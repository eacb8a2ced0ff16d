//! Triangle meshes as both renderers draw them, and the Wavefront OBJ reader that turns
//! files nobody here wrote into them.
//!
//! The reader is a front end in the compiler's sense: it takes untrusted bytes and either
//! produces well-formed triangles (every index in range, every number finite and within
//! f32) or a located [`ObjError`]. What it accepts but does not draw is reported as
//! [`ObjWarning`]s. It never reads another file: `mtllib` names are returned, and the MTL
//! reader ([`mtl`]) reads a material library the same way.

#![warn(missing_docs)]

mod data;
pub mod mtl;
mod normals;
pub mod obj;
pub mod tangents;
mod text;
pub mod texture;
mod triangulate;

pub use data::MeshData;
pub use mtl::{
    MAX_MTL_BYTES, MapChannel, MapKind, MapOptions, MtlError, MtlErrorKind, MtlFile, MtlMaterial,
    MtlWarning, MtlWarningKind, TextureMap, parse_mtl, read_mtl,
};
pub use obj::{
    Element, MAX_COORDINATE, MAX_FACE_CORNERS, MAX_FILE_BYTES, MeshPart, ObjError, ObjErrorKind,
    ObjFile, ObjWarning, ObjWarningKind, parse_obj, read_obj,
};
