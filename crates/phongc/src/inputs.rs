use crate::{Error, Source};
use phongc_front::limits::MAX_SOURCE_BYTES;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// The `.phong` files named by `paths`: files as given, directories searched recursively,
/// sorted so the same tree always gives the same order. A symbolic link back to a
/// directory being walked is an error (a loop); a directory reached twice by different
/// paths is walked once.
pub fn phong_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut files = Vec::new();
    let mut visited = HashSet::new();
    for path in paths {
        if is_stdin(path) {
            files.push(path.clone());
            continue;
        }
        let meta = std::fs::metadata(path).map_err(|e| io_or_loop(path, e))?;
        if meta.is_dir() {
            let before = files.len();
            walk(path, &mut Vec::new(), &mut visited, &mut files)?;
            if files.len() == before {
                return Err(Error::NoInputs { path: path.clone() });
            }
        } else {
            files.push(path.clone());
        }
    }
    // A file named twice (directly, or through a directory also given) is read once: read
    // twice, every definition in it would be its own duplicate.
    let mut seen = HashSet::new();
    files.retain(|file| seen.insert(file.canonicalize().unwrap_or_else(|_| file.clone())));
    Ok(files)
}

/// ELOOP: too many levels of symbolic links.
fn is_loop(e: &std::io::Error) -> bool {
    let eloop = if cfg!(target_os = "linux") { 40 } else { 62 };
    cfg!(unix) && e.raw_os_error() == Some(eloop)
}

fn io_or_loop(path: &Path, e: std::io::Error) -> Error {
    if is_loop(&e) {
        Error::SymlinkLoop {
            path: path.to_path_buf(),
        }
    } else {
        Error::read(path, e)
    }
}

fn walk(
    dir: &Path,
    ancestors: &mut Vec<PathBuf>,
    visited: &mut HashSet<PathBuf>,
    files: &mut Vec<PathBuf>,
) -> Result<(), Error> {
    let canonical = dir.canonicalize().map_err(|e| io_or_loop(dir, e))?;
    if ancestors.contains(&canonical) {
        return Err(Error::SymlinkLoop {
            path: dir.to_path_buf(),
        });
    }
    if !visited.insert(canonical.clone()) {
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::read(dir, e))?
        .map(|entry| entry.map(|e| e.path()).map_err(|e| Error::read(dir, e)))
        .collect::<Result<_, _>>()?;
    entries.sort();
    ancestors.push(canonical);
    for path in entries {
        let meta = match std::fs::metadata(&path) {
            Ok(meta) => meta,
            Err(e) if is_loop(&e) => return Err(Error::SymlinkLoop { path }),
            // A dangling link holds no input.
            Err(_) => continue,
        };
        if meta.is_dir() {
            walk(&path, ancestors, visited, files)?;
        } else if path.extension().is_some_and(|e| e == "phong") {
            files.push(path);
        }
    }
    ancestors.pop();
    Ok(())
}

/// The path that names standard input, as in most Unix tools.
pub const STDIN: &str = "-";

/// How standard input is named in diagnostics.
const STDIN_NAME: &str = "<stdin>";

fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == STDIN
}

/// The program on standard input; the files it names are relative to the working directory.
fn read_stdin() -> Result<Source, Error> {
    use std::io::Read;
    let mut bytes = Vec::new();
    let mut stdin = std::io::stdin().lock();
    let read = |e| Error::read(STDIN_NAME, e);
    (&mut stdin)
        .take(MAX_SOURCE_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(read)?;
    if bytes.len() > MAX_SOURCE_BYTES {
        // Counted, not kept, so that the message gives the size.
        let rest = std::io::copy(&mut stdin, &mut std::io::sink()).map_err(read)?;
        return Err(Error::TooLarge {
            path: STDIN_NAME.into(),
            size: bytes.len() as u64 + rest,
            limit: MAX_SOURCE_BYTES,
        });
    }
    let text = String::from_utf8(bytes).map_err(|_| Error::NotUtf8 {
        path: STDIN_NAME.into(),
    })?;
    Ok(Source {
        name: STDIN_NAME.to_string(),
        text,
        dir: PathBuf::new(),
    })
}

/// Reads the `.phong` files named by `paths` (see [`phong_files`]); [`STDIN`] reads
/// standard input.
pub fn load_sources(paths: &[PathBuf]) -> Result<Vec<Source>, Error> {
    phong_files(paths)?
        .into_iter()
        .map(|path| {
            if is_stdin(&path) {
                return read_stdin();
            }
            let size = std::fs::metadata(&path)
                .map_err(|e| Error::read(&path, e))?
                .len();
            if size > MAX_SOURCE_BYTES as u64 {
                return Err(Error::TooLarge {
                    path,
                    size,
                    limit: MAX_SOURCE_BYTES,
                });
            }
            let bytes = std::fs::read(&path).map_err(|e| Error::read(&path, e))?;
            let text =
                String::from_utf8(bytes).map_err(|_| Error::NotUtf8 { path: path.clone() })?;
            Ok(Source {
                name: path.display().to_string(),
                text,
                dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
            })
        })
        .collect()
}
