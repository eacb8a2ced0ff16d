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
//!
//! Only its own page may drive it: a request must name it by a loopback name and its port
//! (no DNS rebinding), a change must come from its own origin, and the API needs the
//! secret printed with its address (`guard.rs`). Checking, drawing and judging run at
//! most one per core at once, with a bounded queue and a 503 past it (`work.rs`).

mod api;
pub mod controls;
pub mod files;
pub mod guard;
mod page;
pub mod preview;
pub mod program;
pub mod webgl;
pub mod work;

pub use api::{MAX_BODY_BYTES, router};
pub use files::{FileError, Root};
pub use guard::{Access, TOKEN_HEADER, Token};
pub use work::Capacity;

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

/// How `phongc serve` runs.
#[derive(Clone, Debug)]
pub struct ServeOptions {
    /// The port on 127.0.0.1 (0: any free port).
    pub port: u16,
    /// Whether the API requires the run's secret (`--no-token` turns it off, for scripts).
    pub token: bool,
    /// How much checking, drawing and judging runs at once, and how much may wait.
    pub capacity: Capacity,
}

impl Default for ServeOptions {
    fn default() -> ServeOptions {
        ServeOptions {
            port: 8080,
            token: true,
            capacity: Capacity::of_this_machine(),
        }
    }
}

/// A server that is listening: where, and the secret its API requires.
#[derive(Clone, Debug)]
pub struct Listening {
    /// The address it is bound to.
    pub address: SocketAddr,
    /// The secret, unless `--no-token`.
    pub token: Option<Token>,
}

impl Listening {
    /// The page's address, with the secret the page passes on to the API.
    pub fn url(&self) -> String {
        match &self.token {
            Some(token) => format!("http://{}/?token={}", self.address, token.as_str()),
            None => format!("http://{}/", self.address),
        }
    }
}

/// Serves `dir` on 127.0.0.1 as `options` say until the process ends; `ready` is told
/// where, and the secret, once it is listening.
pub fn serve(
    dir: &Path,
    options: &ServeOptions,
    ready: impl FnOnce(&Listening),
) -> Result<(), ServeError> {
    let port = options.port;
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
    let token = match options.token {
        true => Some(Token::random().map_err(listen)?),
        false => None,
    };
    // The blocking threads are the bounded work's and a few for file requests: each
    // thread keeps an allocator arena, so their number bounds the memory too.
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        .max_blocking_threads(options.capacity.running.max(1) + FILE_THREADS)
        .build()
        .map_err(listen)?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind((Ipv4Addr::LOCALHOST, port))
            .await
            .map_err(listen)?;
        let listening = Listening {
            address: listener.local_addr().map_err(listen)?,
            token,
        };
        ready(&listening);
        let access = Access {
            port: listening.address.port(),
            token: listening.token,
        };
        axum::serve(listener, router(root, access, options.capacity))
            .await
            .map_err(listen)
    })
}

/// Blocking threads beside the bounded work's, for listing, reading and saving files.
const FILE_THREADS: usize = 4;
