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
    eprintln!("error: {error}");
    if let crate::error::CliError::Phongc(phongc::Error::Io { source, .. }) = error
        && source.kind() == std::io::ErrorKind::NotFound
    {
        eprintln!("  = help: check the path; directories are searched for *.phong files");
    }
}

/// Writes `text` to stdout; a closed pipe (`phongc materials | head`) is not an error.
pub fn stdout(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}
