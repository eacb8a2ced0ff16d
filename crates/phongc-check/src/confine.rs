//! Confinement: a program checked for a server (`phongc serve`) reads no file outside the
//! directory it serves, whatever its `.phong`, OBJ and MTL files name.

use phongc_front::{Code, Diagnostic, Span};
use std::path::Path;

/// An E0021 at `span` where `path` lies outside `root` (lexically, or through a symbolic
/// link where the path exists); `None` where it may be read, or where nothing is confined.
pub(crate) fn refuse(root: Option<&Path>, path: &Path, span: Span) -> Option<Diagnostic> {
    let root = root?;
    if inside(root, path) {
        return None;
    }
    Some(
        Diagnostic::new(
            Code::MissingFile,
            format!(
                "`{}` is outside the served directory `{}`; it is not read",
                path.display(),
                root.display()
            ),
            span,
            "names a file outside it",
        )
        .with_help("`phongc serve` reads only the files inside the directory it serves"),
    )
}

/// Whether `path` is inside `root` (which is canonical): the deepest part of it that
/// exists resolves inside, and nothing after that climbs out.
fn inside(root: &Path, path: &Path) -> bool {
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
        .is_ok_and(|real| real.starts_with(root))
}
