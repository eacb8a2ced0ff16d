use crate::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

fn temporary_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

fn write_temporary(target: &Path, bytes: &[u8]) -> Result<PathBuf, Error> {
    let temporary = temporary_path(target);
    let result = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()
    })();
    match result {
        Ok(()) => Ok(temporary),
        Err(e) => {
            let _ = std::fs::remove_file(&temporary);
            Err(Error::write(target, e))
        }
    }
}

/// Writes one file that is not part of a build (an image, a CSV table, generated Rust) so
/// that readers see either the old file or the new one, never a part: the bytes go to a temporary file in the same directory, which is then renamed.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let temporary = write_temporary(path, bytes)?;
    std::fs::rename(&temporary, path).map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        Error::write(path, e)
    })
}

#[cfg(test)]
mod tests;
