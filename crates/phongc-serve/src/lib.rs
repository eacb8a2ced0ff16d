//! `phongc serve`: a page to author a program on. A local server (127.0.0.1 only) that
//! lists the `.phong`, OBJ and MTL files under one directory, lets the page edit them,
//! and answers each edit, unsaved, with the program's diagnostics as the terminal prints
//! them, every file `phongc build` would write (WGSL, GLSL ES 3.00, SPIR-V, MSL, HLSL and
//! the manifest) and the CPU reference's image of a scene.
//!
//! It reads and writes nothing outside that directory: paths are checked lexically and
//! through their real paths, and the program is checked confined to it (a mesh or
//! texture elsewhere is an error, not a read). Saves are atomic and carry the version
//! they replace, so a file changed since (by another tab, an editor) is not overwritten.

mod api;
pub mod controls;
pub mod files;
mod page;
pub mod preview;
pub mod program;
pub mod webgl;

pub use api::{MAX_BODY_BYTES, router};
pub use files::{FileError, Root};

use std::net::{Ipv4Addr, SocketAddr};
use std::path::Path;

/// Why the server could not run.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The directory to serve is not one.
    #[error("{}: {source}", dir.display())]
    Root {
        /// The directory.
        dir: std::path::PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The port could not be bound, or the server failed.
    #[error("127.0.0.1:{port}: {source}")]
    Listen {
        /// The port asked for.
        port: u16,
        /// What went wrong.
        source: std::io::Error,
    },
}

/// Serves `dir` on 127.0.0.1:`port` (0: any free port) until the process ends; `ready`
/// is told the address once it is listening.
pub fn serve(dir: &Path, port: u16, ready: impl FnOnce(SocketAddr)) -> Result<(), ServeError> {
    let root = Root::new(dir).map_err(|source| ServeError::Root {
        dir: dir.to_path_buf(),
        source,
    })?;
    if !root.dir().is_dir() {
        return Err(ServeError::Root {
            dir: dir.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotADirectory, "not a directory"),
        });
    }
    let listen = |source| ServeError::Listen { port, source };
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        .build()
        .map_err(listen)?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind((Ipv4Addr::LOCALHOST, port))
            .await
            .map_err(listen)?;
        ready(listener.local_addr().map_err(listen)?);
        axum::serve(listener, router(root)).await.map_err(listen)
    })
}
