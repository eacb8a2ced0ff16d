//! Scene geometry, shared as *input data* by the GPU renderer and the CPU reference:
//! the triangles of each mesh, and the camera and object matrices.
//!
//! Nothing here evaluates lighting; both renderers read the same vertices and matrices so
//! that a difference between their images can only come from lighting or rasterization.

#![warn(missing_docs)]

mod matrices;
mod mesh;
mod obj;
pub mod texture;

pub use matrices::{CameraMatrices, camera_matrices, model_matrix, normal_matrix};
pub use mesh::{MeshData, build_mesh};
pub use texture::{Texture, TextureError, load_texture};

/// Why a mesh could not be built.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The OBJ file could not be read or parsed.
    #[error("{}: {message}", path.display())]
    Obj {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The OBJ file holds no triangles.
    #[error("{}: the file holds no triangles", path.display())]
    Empty {
        /// The file.
        path: std::path::PathBuf,
    },
}
