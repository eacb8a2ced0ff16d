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

/// Prints every diagnostic of `compilation`, rustc-style.
pub fn diagnostics(compilation: &Compilation) {
    let mut stderr = StandardStream::stderr(color_choice());
    let config = codespan_reporting::term::Config::default();
    for d in &compilation.diagnostics {
        let _ = codespan_reporting::term::emit_to_write_style(
            &mut stderr,
            &config,
            &compilation.sources,
            &d.to_codespan(),
        );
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
