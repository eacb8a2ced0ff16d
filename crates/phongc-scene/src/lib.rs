//! Scene geometry, shared as *input data* by the GPU renderer and the CPU reference:
//! the triangles of each mesh, and the camera and object matrices.
//!
//! Nothing here evaluates lighting; both renderers read the same vertices and matrices so
//! that a difference between their images can only come from lighting or rasterization.

#![warn(missing_docs)]

mod matrices;
mod mesh;
pub mod texture;

pub use matrices::{
    CameraMatrices, camera_matrices, mirrors, model_matrix, normal_matrix, object_matrix,
    object_translate,
};
pub use mesh::{MeshData, build_mesh, object_mesh};
pub use texture::{Encoding, Texture, TextureError, load_texture, mip_chain, mip_level_count};
