use crate::{Error, Source};
use std::path::{Path, PathBuf};

/// The `.phong` files named by `paths`: files as given, directories searched recursively,
/// sorted so the same tree always gives the same order. Symbolic links to directories
/// already visited are skipped, so a link loop cannot make the walk endless.
pub fn phong_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut files = Vec::new();
    for path in paths {
        let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
        if meta.is_dir() {
            let before = files.len();
            let mut visited = Vec::new();
            walk(path, &mut visited, &mut files)?;
            if files.len() == before {
                return Err(Error::NoInputs { path: path.clone() });
            }
        } else {
            files.push(path.clone());
        }
    }
    Ok(files)
}

fn walk(dir: &Path, visited: &mut Vec<PathBuf>, files: &mut Vec<PathBuf>) -> Result<(), Error> {
    let canonical = dir.canonicalize().map_err(|e| Error::io(dir, e))?;
    if visited.contains(&canonical) {
        return Ok(());
    }
    visited.push(canonical);
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .map(|entry| entry.map(|e| e.path()).map_err(|e| Error::io(dir, e)))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for path in entries {
        // A dangling link or one into a loop fails `metadata`; it cannot hold inputs.
        let Ok(meta) = std::fs::metadata(&path) else {
            continue;
        };
        if meta.is_dir() {
            walk(&path, visited, files)?;
        } else if path.extension().is_some_and(|e| e == "phong") {
            files.push(path);
        }
    }
    Ok(())
}

/// Reads the `.phong` files named by `paths` (see [`phong_files`]).
pub fn load_sources(paths: &[PathBuf]) -> Result<Vec<Source>, Error> {
    phong_files(paths)?
        .into_iter()
        .map(|path| {
            let bytes = std::fs::read(&path).map_err(|e| Error::io(&path, e))?;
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
