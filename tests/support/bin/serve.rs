//! `phongc serve` in a process of its own, for tests that measure it from outside (its
//! resident memory under load): serves the directory given as the first argument on any
//! free port, with the secret required, and prints the page's address on one line.

use std::io::Write;

fn main() {
    let Some(dir) = std::env::args_os().nth(1) else {
        eprintln!("usage: phongc-test-serve DIR");
        std::process::exit(2);
    };
    let options = phongc_serve::ServeOptions {
        port: 0,
        ..Default::default()
    };
    let result = phongc_serve::serve(std::path::Path::new(&dir), &options, |listening| {
        let mut out = std::io::stdout();
        let _ = writeln!(out, "{}", listening.url());
        let _ = out.flush();
    });
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
