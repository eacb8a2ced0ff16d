//! Triangle meshes as both renderers draw them, and the Wavefront OBJ reader that turns
//! files nobody here wrote into them.
//!
//! The reader is a front end in the compiler's sense: it takes untrusted bytes and either
//! produces well-formed triangles (every index in range, every number finite and within
//! f32) or a located [`ObjError`]. What it accepts but does not draw is reported as
//! [`ObjWarning`]s. It never reads another file (`mtllib` is not followed).

#![warn(missing_docs)]

mod data;
mod normals;
pub mod obj;
mod triangulate;

pub use data::MeshData;
pub use obj::{
    Element, MAX_COORDINATE, MAX_FACE_CORNERS, MAX_FILE_BYTES, ObjError, ObjErrorKind, ObjFile,
    ObjWarning, ObjWarningKind, parse_obj, read_obj,
};
