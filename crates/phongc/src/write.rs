use crate::{Error, OutputFile};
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
            Err(Error::io(target, e))
        }
    }
}

/// Writes `bytes` to `path` so that readers see either the old file or the new one, never
/// a part: the bytes go to a temporary file in the same directory, which is then renamed.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let temporary = write_temporary(path, bytes)?;
    std::fs::rename(&temporary, path).map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        Error::io(path, e)
    })
}

/// Writes every file into `dir` (created if missing). All contents are written to
/// temporary files first and only then renamed into place, `manifest.json` last: a failure
/// while writing leaves every previous output as it was.
pub fn write_outputs(dir: &Path, files: &[OutputFile]) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    // Staging (write + fsync) runs in parallel: the fsyncs' latencies overlap.
    use rayon::prelude::*;
    let staged: Vec<Result<(PathBuf, PathBuf), Error>> = files
        .par_iter()
        .map(|file| {
            let target = dir.join(&file.name);
            write_temporary(&target, &file.bytes).map(|temporary| (temporary, target))
        })
        .collect();
    if let Some(position) = staged.iter().position(Result::is_err) {
        let mut staged = staged;
        for (temporary, _) in staged.iter().flatten() {
            let _ = std::fs::remove_file(temporary);
        }
        return match staged.swap_remove(position) {
            Err(e) => Err(e),
            Ok(_) => unreachable!("position points at an error"),
        };
    }
    let staged: Vec<(PathBuf, PathBuf)> = staged.into_iter().flatten().collect();
    // Files are renamed in order; the caller puts the manifest last.
    let mut renames = staged.into_iter();
    while let Some((temporary, target)) = renames.next() {
        if let Err(e) = std::fs::rename(&temporary, &target) {
            let _ = std::fs::remove_file(&temporary);
            for (rest, _) in renames {
                let _ = std::fs::remove_file(rest);
            }
            return Err(Error::io(target, e));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failing_write_leaves_the_old_outputs_and_no_temporary_files() {
        let dir = tempfile::tempdir().unwrap();
        let old = OutputFile {
            name: "a.wgsl".into(),
            bytes: b"old".to_vec(),
        };
        write_outputs(dir.path(), &[old]).unwrap();
        // The second file's name is a directory, so staging it fails after the first.
        std::fs::create_dir(dir.path().join("blocked")).unwrap();
        std::fs::create_dir(
            dir.path()
                .join(".blocked.".to_string() + &std::process::id().to_string() + ".tmp"),
        )
        .unwrap();
        let new = [
            OutputFile {
                name: "a.wgsl".into(),
                bytes: b"new".to_vec(),
            },
            OutputFile {
                name: "blocked".into(),
                bytes: b"x".to_vec(),
            },
        ];
        assert!(write_outputs(dir.path(), &new).is_err());
        assert_eq!(std::fs::read(dir.path().join("a.wgsl")).unwrap(), b"old");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp") && e.path().is_file())
            .collect();
        assert!(leftovers.is_empty());
    }
}
