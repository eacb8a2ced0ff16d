//! The program's files as the page may see them: only regular files inside the served
//! directory, named by relative paths that cannot leave it.

use sha2::{Digest, Sha256};
use std::path::{Component, Path, PathBuf};

/// The longest relative path the page may name, in bytes.
pub const MAX_PATH_BYTES: usize = 1024;

/// The extensions of the files the page lists and reads: the program and its assets'
/// text files.
pub const READABLE: &[&str] = &["phong", "obj", "mtl"];

/// The extensions of the files the page may write.
pub const WRITABLE: &[&str] = &["phong", "mtl"];

/// Why a path or a file operation was refused.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The path is not a plain relative path inside the served directory.
    #[error("`{0}` is not a relative path inside the served directory")]
    OutsideRoot(String),
    /// The path names a file kind the page does not read or write.
    #[error("`{path}`: only .{} files may be {verb}", allowed.join(", ."))]
    Kind {
        /// The path.
        path: String,
        /// "read" or "written".
        verb: &'static str,
        /// The extensions allowed.
        allowed: &'static [&'static str],
    },
    /// There is no such file.
    #[error("`{0}` does not exist")]
    NotFound(String),
    /// The file changed since the version the writer had read.
    #[error("`{path}` changed since it was read: save again to replace it, or reload it")]
    Conflict {
        /// The path.
        path: String,
        /// Its version on disk; `None` where it does not exist (any more).
        current: Option<String>,
    },
    /// The file is not UTF-8 text.
    #[error("`{0}` is not UTF-8 text")]
    NotText(String),
    /// Reading or writing failed.
    #[error("`{path}`: {source}")]
    Io {
        /// The path.
        path: String,
        /// What went wrong.
        source: std::io::Error,
    },
}

/// A file's version: the SHA-256 of its bytes, in hex. Two tabs that read the same
/// version and both save are told apart by it: the second save is refused.
pub fn version(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The served directory.
#[derive(Clone, Debug)]
pub struct Root {
    dir: PathBuf,
}

impl Root {
    /// Serves `dir`, which must exist; symbolic links inside it are followed only where
    /// they stay inside it.
    pub fn new(dir: &Path) -> std::io::Result<Root> {
        Ok(Root {
            dir: dir.canonicalize()?,
        })
    }

    /// The directory itself, resolved.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file `relative` names, checked lexically (no `..`, no absolute path, no
    /// backslash, no NUL, no `%` left from an encoding) and then, where it exists,
    /// through its real path, so that a symbolic link out is refused too.
    pub fn resolve(&self, relative: &str) -> Result<PathBuf, FileError> {
        let outside = || FileError::OutsideRoot(relative.to_string());
        if relative.is_empty()
            || relative.len() > MAX_PATH_BYTES
            || relative.contains(['\\', '\0', '%', ':'])
        {
            return Err(outside());
        }
        let path = Path::new(relative);
        if !path.components().all(|c| matches!(c, Component::Normal(_))) {
            return Err(outside());
        }
        let joined = self.dir.join(path);
        // The deepest part of the path that exists must resolve inside the root.
        let mut existing = joined.as_path();
        while !existing.exists() {
            existing = existing.parent().ok_or_else(outside)?;
        }
        let real = existing.canonicalize().map_err(|_| outside())?;
        if !real.starts_with(&self.dir) {
            return Err(outside());
        }
        if existing == joined && !real.is_file() && real != self.dir {
            return Err(outside());
        }
        Ok(joined)
    }

    /// Every readable file under the root, as relative paths with `/` separators,
    /// sorted; symbolic links are not followed.
    pub fn list(&self) -> Result<Vec<String>, FileError> {
        let mut files = Vec::new();
        let mut pending = vec![self.dir.clone()];
        while let Some(dir) = pending.pop() {
            let entries = std::fs::read_dir(&dir).map_err(|source| FileError::Io {
                path: dir.display().to_string(),
                source,
            })?;
            for entry in entries.flatten() {
                let Ok(kind) = entry.file_type() else {
                    continue;
                };
                let path = entry.path();
                if kind.is_dir() {
                    pending.push(path);
                } else if kind.is_file()
                    && has_extension(&path, READABLE)
                    && let Ok(relative) = path.strip_prefix(&self.dir)
                {
                    let parts: Vec<_> = relative
                        .components()
                        .map(|c| c.as_os_str().to_string_lossy().into_owned())
                        .collect();
                    files.push(parts.join("/"));
                }
            }
        }
        files.sort();
        Ok(files)
    }

    /// Every readable file's version, by relative path: what the page polls to see
    /// files change on disk.
    pub fn versions(&self) -> Result<std::collections::BTreeMap<String, String>, FileError> {
        let mut versions = std::collections::BTreeMap::new();
        for relative in self.list()? {
            if let Ok(bytes) = std::fs::read(self.dir.join(&relative)) {
                versions.insert(relative, version(&bytes));
            }
        }
        Ok(versions)
    }

    /// The text of `relative` and its version.
    pub fn read(&self, relative: &str) -> Result<(String, String), FileError> {
        let path = self.resolve(relative)?;
        if !has_extension(&path, READABLE) {
            return Err(FileError::Kind {
                path: relative.to_string(),
                verb: "read",
                allowed: READABLE,
            });
        }
        let bytes = std::fs::read(&path).map_err(|source| match source.kind() {
            std::io::ErrorKind::NotFound => FileError::NotFound(relative.to_string()),
            _ => FileError::Io {
                path: relative.to_string(),
                source,
            },
        })?;
        let v = version(&bytes);
        let text = String::from_utf8(bytes).map_err(|_| FileError::NotText(relative.into()))?;
        Ok((text, v))
    }

    /// Writes `text` to `relative` atomically, if the file is still at `base` (`None`:
    /// it must not exist yet); returns the new version.
    pub fn write(
        &self,
        relative: &str,
        text: &str,
        base: Option<&str>,
    ) -> Result<String, FileError> {
        let path = self.resolve(relative)?;
        if !has_extension(&path, WRITABLE) {
            return Err(FileError::Kind {
                path: relative.to_string(),
                verb: "written",
                allowed: WRITABLE,
            });
        }
        if !path.parent().is_some_and(Path::is_dir) {
            return Err(FileError::NotFound(relative.to_string()));
        }
        let current = match std::fs::read(&path) {
            Ok(bytes) => Some(version(&bytes)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(source) => {
                return Err(FileError::Io {
                    path: relative.to_string(),
                    source,
                });
            }
        };
        if current.as_deref() != base {
            return Err(FileError::Conflict {
                path: relative.to_string(),
                current,
            });
        }
        phongc::write_atomically(&path, text.as_bytes()).map_err(|e| FileError::Io {
            path: relative.to_string(),
            source: std::io::Error::other(e.to_string()),
        })?;
        Ok(version(text.as_bytes()))
    }
}

fn has_extension(path: &Path, allowed: &[&str]) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| allowed.contains(&e))
}
