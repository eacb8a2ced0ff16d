//! Printing diagnostics and errors to stderr.

use codespan_reporting::term::termcolor::{ColorChoice, StandardStream};
use phongc::Compilation;
use std::io::IsTerminal;

fn color_choice() -> ColorChoice {
    if std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none() {
        ColorChoice::Auto
    } else {
        ColorChoice::Never
    }
}

/// How many diagnostics are printed; the rest are counted. Past this many, more text
/// helps nobody and printing it dominates the run time.
const MAX_SHOWN: usize = 100;

/// Source lines longer than this are not quoted: the short form is printed instead, so a
/// diagnostic on a megabyte-long line does not print that line.
const MAX_QUOTED_LINE: usize = 500;

/// Prints the diagnostics of `compilation`, rustc-style: the first [`MAX_SHOWN`], then a count.
pub fn diagnostics(compilation: &Compilation) {
    use codespan_reporting::files::Files;
    let mut stderr = StandardStream::stderr(color_choice());
    let rich = codespan_reporting::term::Config::default();
    let short = codespan_reporting::term::Config {
        display_style: codespan_reporting::term::DisplayStyle::Short,
        ..Default::default()
    };
    for d in compilation.diagnostics.iter().take(MAX_SHOWN) {
        let span = d.primary.span;
        let long_line = compilation
            .sources
            .line_index(span.file, span.start as usize)
            .and_then(|line| compilation.sources.line_range(span.file, line))
            .is_ok_and(|range| range.len() > MAX_QUOTED_LINE);
        let config = if long_line { &short } else { &rich };
        let _ = codespan_reporting::term::emit_to_write_style(
            &mut stderr,
            config,
            &compilation.sources,
            &d.to_codespan(),
        );
    }
    let hidden = compilation.diagnostics.len().saturating_sub(MAX_SHOWN);
    if hidden > 0 {
        eprintln!("note: {hidden} more diagnostics after the first {MAX_SHOWN} are not shown");
    }
}

/// Prints an error that is not about the program's text.
pub fn error(error: &crate::error::CliError) {
    use crate::error::CliError;
    eprintln!("error: {error}");
    let help = match error {
        CliError::Phongc(phongc::Error::Read { source, .. })
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            Some("check the path; directories are searched for *.phong files".to_string())
        }
        CliError::Phongc(phongc::Error::Write { path, source }) | CliError::Io { path, source } => {
            write_help(path, source)
        }
        _ => None,
    };
    if let Some(help) = help {
        eprintln!("  = help: {help}");
    }
}

/// Why an output could not be written, in the terms of what the user can change.
fn write_help(path: &std::path::Path, source: &std::io::Error) -> Option<String> {
    use std::io::ErrorKind;
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    match source.kind() {
        ErrorKind::NotFound => Some(match parent {
            Some(parent) if !parent.is_dir() => format!(
                "the directory {} does not exist; create it, or write somewhere else",
                parent.display()
            ),
            _ => format!(
                "{} cannot be created there; write somewhere else",
                path.display()
            ),
        }),
        ErrorKind::PermissionDenied | ErrorKind::ReadOnlyFilesystem => {
            Some("no permission to write there; write somewhere else".to_string())
        }
        ErrorKind::NotADirectory => Some(format!(
            "part of the path {} is a file, not a directory",
            path.display()
        )),
        _ => None,
    }
}

/// Writes `text` to stdout; a closed pipe (`phongc materials | head`) is not an error.
pub fn stdout(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}
