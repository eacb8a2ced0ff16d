//! An output directory that a build owns (docs/language.md, "What a generated shader expects"): files are staged in a hidden
//! directory inside it and moved into place only when the whole build succeeded and every
//! destination was checked; then the files the previous manifest listed and this build
//! did not write are removed. A build that fails anywhere leaves the directory exactly as
//! it was, and no file that phongc did not write is ever deleted.

use crate::Error;
use sha2::{Digest, Sha256};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The manifest's name; it is moved into place last, so a reader that sees it sees the
/// files it lists.
pub const MANIFEST: &str = "manifest.json";

/// A build into a directory, in progress. Dropping it without [`StagedBuild::commit`]
/// removes what it staged (and the directory, if it created it).
pub struct StagedBuild {
    dir: PathBuf,
    staging: PathBuf,
    /// Whether `dir` did not exist before, so a failed build removes it again.
    created: bool,
    /// Names staged so far, in order.
    staged: Vec<String>,
    /// What the previous build wrote: each file's name and SHA-256, in its manifest's
    /// order, and by name.
    previous: Vec<(String, String)>,
    recorded: std::collections::HashMap<String, String>,
    /// Names whose destination already holds the bytes this build would write there, as
    /// the previous build wrote them: not staged, and left as they are.
    unchanged: Vec<String>,
    sync: bool,
    committed: bool,
}

/// The SHA-256 of `bytes`, in hex, as the manifest records files.
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl StagedBuild {
    /// Starts a build into `dir` (created if missing). With `sync`, every file and the
    /// directory are flushed to disk before the build counts as done; by default they are
    /// not, as build tools do not (a rename already keeps readers from half-written files).
    pub fn begin(dir: &Path, sync: bool) -> Result<Self, Error> {
        let created = !dir.exists();
        std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, e))?;
        let staging = dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
        // A staging directory left by a crashed build of this process id is ours, and so
        // is one whose build is no longer running (killed, say): nothing will finish it.
        let _ = std::fs::remove_dir_all(&staging);
        remove_abandoned_staging(dir);
        if let Err(e) = std::fs::create_dir(&staging) {
            if created {
                let _ = std::fs::remove_dir(dir);
            }
            return Err(Error::write(&staging, e));
        }
        let previous = previous_outputs(dir);
        Ok(StagedBuild {
            recorded: previous.iter().cloned().collect(),
            previous,
            dir: dir.to_path_buf(),
            staging,
            created,
            staged: Vec::new(),
            unchanged: Vec::new(),
            sync,
            committed: false,
        })
    }

    /// Stages one output file, unless its destination already holds exactly these bytes
    /// as the previous build wrote them: then it is left as it is (so tools that go by
    /// modification times see no change).
    pub fn stage(&mut self, name: &str, bytes: &[u8]) -> Result<(), Error> {
        if let Some(sha256) = self.recorded.get(name) {
            let hash = sha256_hex(bytes);
            if hash == *sha256
                && std::fs::read(self.dir.join(name)).is_ok_and(|b| sha256_hex(&b) == hash)
            {
                self.unchanged.push(name.to_string());
                return Ok(());
            }
        }
        let path = self.staging.join(name);
        let result = (|| {
            let mut file = std::fs::File::create(&path)?;
            file.write_all(bytes)?;
            if self.sync {
                file.sync_all()?;
            }
            Ok(())
        })();
        // The error names the destination: that is the path the user chose.
        result.map_err(|e| Error::write(self.dir.join(name), e))?;
        self.staged.push(name.to_string());
        Ok(())
    }

    /// Opens staged file `name` for writing piece by piece; [`StagedBuild::streamed`]
    /// counts it as staged once written. Returns the destination, for errors.
    pub fn stream(
        &self,
        name: &str,
    ) -> Result<(PathBuf, std::io::BufWriter<std::fs::File>), Error> {
        let target = self.dir.join(name);
        let file =
            std::fs::File::create(self.staging.join(name)).map_err(|e| Error::write(&target, e))?;
        Ok((target, std::io::BufWriter::new(file)))
    }

    /// Counts the streamed file `name` as staged (flushed to disk first with `sync`).
    pub fn streamed(&mut self, name: &str) -> Result<(), Error> {
        if self.sync {
            std::fs::File::open(self.staging.join(name))
                .and_then(|f| f.sync_all())
                .map_err(|e| Error::write(self.dir.join(name), e))?;
        }
        self.staged.push(name.to_string());
        Ok(())
    }

    /// Checks every destination, moves the staged files into place (the manifest last)
    /// and removes the stale outputs of the previous build. A file whose destination
    /// already holds what the previous build wrote there, byte for byte, is left as it is
    /// (so tools that go by modification times see no change). Returns the names removed
    /// and how many files were left.
    pub fn commit(mut self) -> Result<(Vec<String>, usize), Error> {
        let previous = std::mem::take(&mut self.previous);
        for name in &self.staged {
            let target = self.dir.join(name);
            if let Ok(meta) = std::fs::symlink_metadata(&target)
                && !meta.is_file()
                && !meta.file_type().is_symlink()
            {
                return Err(Error::InTheWay { path: target });
            }
        }
        let (manifest, files): (Vec<&String>, Vec<&String>) =
            self.staged.iter().partition(|n| *n == MANIFEST);
        for name in files.into_iter().chain(manifest) {
            let target = self.dir.join(name);
            std::fs::rename(self.staging.join(name), &target)
                .map_err(|e| Error::write(&target, e))?;
        }
        // A file left unchanged is this build's as much as one written.
        let written: BTreeSet<&str> = self
            .staged
            .iter()
            .chain(&self.unchanged)
            .map(String::as_str)
            .collect();
        let mut removed = Vec::new();
        for (name, sha256) in previous {
            if written.contains(name.as_str()) {
                continue;
            }
            let path = self.dir.join(&name);
            // Only a file that still holds what phongc wrote: one the user changed is theirs.
            if std::fs::read(&path).is_ok_and(|bytes| sha256_hex(&bytes) == sha256)
                && std::fs::remove_file(&path).is_ok()
            {
                removed.push(name);
            }
        }
        if self.sync {
            std::fs::File::open(&self.dir)
                .and_then(|d| d.sync_all())
                .map_err(|e| Error::write(&self.dir, e))?;
        }
        self.committed = true;
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok((removed, self.unchanged.len()))
    }
}

impl Drop for StagedBuild {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
            if self.created {
                let _ = std::fs::remove_dir(&self.dir);
            }
        }
    }
}

/// The staging directories' names: this prefix and the building process's id.
const STAGING_PREFIX: &str = ".phongc-staging-";

/// Removes the staging directories in `dir` of builds that are no longer running (a build
/// killed by SIGKILL, or by a crash, cannot remove its own). A live build's, another
/// process building into the same directory, is left alone.
fn remove_abandoned_staging(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(STAGING_PREFIX))
            .and_then(|pid| pid.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id()
            && !process_is_running(pid)
            && entry.file_type().is_ok_and(|t| t.is_dir())
        {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// Whether a process with id `pid` exists (where that cannot be known, it is assumed to).
fn process_is_running(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else {
            return true;
        };
        // SAFETY: signal 0 only checks that the process exists and may be signalled.
        let alive = unsafe { libc::kill(pid, 0) } == 0;
        alive || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// The files the manifest in `dir` lists, with their SHA-256: what the previous build
/// wrote. Nothing when there is no readable manifest, so a directory phongc never built
/// into loses nothing.
fn previous_outputs(dir: &Path) -> Vec<(String, String)> {
    let Ok(text) = std::fs::read_to_string(dir.join(MANIFEST)) else {
        return Vec::new();
    };
    // Only the file records are read: a manifest of 10,000 shaders parsed whole as a
    // `serde_json::Value` took 200 MB.
    #[derive(serde::Deserialize)]
    struct Previous {
        shaders: Vec<Shader>,
    }
    #[derive(serde::Deserialize)]
    struct Shader {
        #[serde(default)]
        files: Vec<File>,
    }
    #[derive(serde::Deserialize)]
    struct File {
        name: String,
        sha256: String,
    }
    let Ok(manifest) = serde_json::from_str::<Previous>(&text) else {
        return Vec::new();
    };
    let mut seen = std::collections::HashSet::new();
    let mut files = Vec::new();
    for file in manifest.shaders.into_iter().flat_map(|s| s.files) {
        // Objects that share files list them again.
        if is_plain_name(&file.name) && seen.insert(file.name.clone()) {
            files.push((file.name, file.sha256));
        }
    }
    files
}

/// A file name in the directory itself: never a path out of it, whatever a manifest says.
fn is_plain_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\', '\0'])
        && name != MANIFEST
}
