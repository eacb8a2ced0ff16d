//! `phongc build --watch`: build, then build again when the program's files change.

use super::Outcome;
use crate::cli::BuildArgs;
use notify::Watcher;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// How long a burst of events (an editor's save: write, rename, attribute change) is
/// gathered before one rebuild.
const SETTLE: Duration = Duration::from_millis(50);

/// The extensions of the files whose change rebuilds: the program and its assets.
const WATCHED: &[&str] = &["phong", "obj", "mtl", "png", "jpg", "jpeg", "tga"];

pub fn run(args: &BuildArgs) -> Result<Outcome, crate::error::CliError> {
    let cache = phongc::BuildCache::default();
    let (tx, rx) = mpsc::channel();
    let mut watcher = notify::recommended_watcher(move |event| {
        let _ = tx.send(event);
    })
    .map_err(watch_error)?;
    // Directories, not files: an editor that saves by writing a new file and renaming it
    // over the old one replaces the file a watch on it would follow.
    for (dir, mode) in watched_dirs(&args.input.paths()) {
        watcher.watch(&dir, mode).map_err(watch_error)?;
    }
    let output = absolute(&args.output);
    let mut watching: Vec<PathBuf> = Vec::new();
    let mut assets = Vec::new();
    report(super::build::build(args, Some(&cache), &mut assets));
    watch_assets(&mut watcher, &mut watching, &assets);
    eprintln!("watching for changes (Ctrl-C stops)");
    let interrupted = crate::interrupt::flag();
    loop {
        if interrupted.load(std::sync::atomic::Ordering::Relaxed) {
            return Ok(Outcome::Success);
        }
        let Ok(event) = rx.recv_timeout(Duration::from_millis(200)) else {
            continue;
        };
        if !relevant(&event, &output) {
            continue;
        }
        // The rest of the burst.
        while rx.recv_timeout(SETTLE).is_ok() {}
        assets.clear();
        report(super::build::build(args, Some(&cache), &mut assets));
        watch_assets(&mut watcher, &mut watching, &assets);
    }
}

/// Adds a watch on the directory of each asset outside the directories watched so far
/// (a mesh named `../models/x.obj`).
fn watch_assets(
    watcher: &mut notify::RecommendedWatcher,
    watching: &mut Vec<PathBuf>,
    assets: &[PathBuf],
) {
    for asset in assets {
        let Some(dir) = asset.parent().map(absolute) else {
            continue;
        };
        if !watching.contains(&dir)
            && watcher
                .watch(&dir, notify::RecursiveMode::NonRecursive)
                .is_ok()
        {
            watching.push(dir);
        }
    }
}

fn watch_error(e: notify::Error) -> crate::error::CliError {
    crate::error::CliError::Io {
        path: e.paths.first().cloned().unwrap_or_default(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// A failed build is reported and the watch goes on: the next edit may fix it.
fn report(result: Result<Outcome, crate::error::CliError>) {
    if let Err(e) = result {
        eprintln!("error: {e}");
    }
}

/// The directories to watch for `paths`: a directory recursively, a file's directory
/// alone.
fn watched_dirs(paths: &[PathBuf]) -> Vec<(PathBuf, notify::RecursiveMode)> {
    paths
        .iter()
        .filter(|p| p.as_os_str() != "-")
        .map(|p| {
            if p.is_dir() {
                (p.clone(), notify::RecursiveMode::Recursive)
            } else {
                let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
                (
                    parent.unwrap_or(Path::new(".")).to_path_buf(),
                    notify::RecursiveMode::NonRecursive,
                )
            }
        })
        .collect()
}

fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Whether `event` touches a program or asset file outside the output directory (whose
/// own writes must not rebuild it again).
fn relevant(event: &notify::Result<notify::Event>, output: &Path) -> bool {
    let Ok(event) = event else {
        return true;
    };
    if event.kind.is_access() {
        return false;
    }
    event.paths.iter().any(|path| {
        !absolute(path).starts_with(output)
            && path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| WATCHED.contains(&e.to_ascii_lowercase().as_str()))
    })
}
