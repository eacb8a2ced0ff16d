//! Confinement: a program checked for a server (`phongc serve`) or an editor (`phongc
//! lsp`) reads no file outside the directories it was given, whatever its `.phong`, OBJ
//! and MTL files name.

use phongc_front::{Code, Diagnostic, Span};
use std::path::{Path, PathBuf};

/// The directories a confined program may read files in, and whose they are (which the
/// refusal names). Each directory is canonical.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Confinement {
    /// The directory `phongc serve` serves.
    Served(PathBuf),
    /// The workspace folders an editor gave the language server.
    Workspace(Vec<PathBuf>),
}

impl Confinement {
    /// The directories a file may lie in.
    pub fn dirs(&self) -> &[PathBuf] {
        match self {
            Confinement::Served(dir) => std::slice::from_ref(dir),
            Confinement::Workspace(dirs) => dirs,
        }
    }

    /// Whether `path` may be read: the deepest part of it that exists resolves inside one
    /// of the directories, and nothing after that climbs out.
    pub fn allows(&self, path: &Path) -> bool {
        let mut existing = path;
        while !existing.exists() {
            // `file_name` is `None` for a path ending in `..`: one that climbs past what
            // exists is refused.
            let (Some(parent), Some(_)) = (existing.parent(), existing.file_name()) else {
                return false;
            };
            existing = parent;
        }
        existing
            .canonicalize()
            .is_ok_and(|real| self.dirs().iter().any(|dir| real.starts_with(dir)))
    }
}

/// An E0021 at `span` where `path` lies outside `root` (lexically, or through a symbolic
/// link where the path exists); `None` where it may be read, or where nothing is confined.
pub(crate) fn refuse(root: Option<&Confinement>, path: &Path, span: Span) -> Option<Diagnostic> {
    let root = root?;
    if root.allows(path) {
        return None;
    }
    let (message, help) = match root {
        Confinement::Served(dir) => (
            format!(
                "`{}` is outside the served directory `{}`; it is not read",
                path.display(),
                dir.display()
            ),
            "`phongc serve` reads only the files inside the directory it serves",
        ),
        Confinement::Workspace(dirs) => (
            format!(
                "`{}` is outside the workspace folders ({}); it is not read",
                path.display(),
                dirs.iter()
                    .map(|d| format!("`{}`", d.display()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            "the language server reads only the files inside the editor's workspace folders",
        ),
    };
    Some(
        Diagnostic::new(Code::MissingFile, message, span, "names a file outside it")
            .with_help(help),
    )
}
