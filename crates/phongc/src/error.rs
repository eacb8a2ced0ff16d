use std::path::PathBuf;

/// What can go wrong around the compiler: reading inputs, writing outputs, or (a bug) a
/// generated module that naga rejects. Errors in the user's program are [`crate::Diagnostic`]s.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An input (a `.phong` file or a directory of them) could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The path involved.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// An output (a build directory, a file in it, an image) could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The path involved.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// An input file is not UTF-8 text.
    #[error("{}: not UTF-8 text", path.display())]
    NotUtf8 {
        /// The file.
        path: PathBuf,
    },
    /// A directory holds a symbolic link back to itself or to a directory above it.
    #[error("{}: a symbolic link loop (a link back to a directory being searched)", path.display())]
    SymlinkLoop {
        /// The link.
        path: PathBuf,
    },
    /// An input file is larger than phongc reads.
    #[error("{}: {size} bytes, over the limit of {limit} bytes for one file", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: u64,
        /// The limit.
        limit: usize,
    },
    /// A directory given as input holds no `.phong` file.
    #[error("{}: no .phong files found", path.display())]
    NoInputs {
        /// The directory.
        path: PathBuf,
    },
    /// The build was cancelled (by an interrupt, say); the output directory is as it was.
    #[error("the build was cancelled; the output directory is unchanged")]
    Cancelled,
    /// The program has errors; nothing was generated.
    #[error("the program has {count} error(s)")]
    ProgramHasErrors {
        /// How many.
        count: usize,
    },
    /// Something other than a file is where a build output goes (a directory, say); the
    /// build changed nothing.
    #[error("{}: in the way of a build output (not a file); nothing was written", path.display())]
    InTheWay {
        /// The path.
        path: PathBuf,
    },
    /// A generated shader failed validation or writing: a bug in phongc.
    #[error("internal error in shader `{shader}` (please report it): {source}")]
    Internal {
        /// The shader's name.
        shader: String,
        /// What failed (shared, so a failure found while measuring `model = auto` can
        /// be returned by every later call).
        #[source]
        source: std::sync::Arc<phongc_emit::EmitError>,
    },
}

impl Error {
    /// A generated module of `shader` that naga rejected or could not write.
    pub(crate) fn internal(shader: &str, source: phongc_emit::EmitError) -> Self {
        Error::Internal {
            shader: shader.to_string(),
            source: std::sync::Arc::new(source),
        }
    }
}

impl Error {
    pub(crate) fn read(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Read {
            path: path.into(),
            source,
        }
    }

    pub(crate) fn write(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Write {
            path: path.into(),
            source,
        }
    }
}
