//! `phongc`: the command-line shader emitter.

mod cli;
mod commands;
mod error;
mod interrupt;
mod report;

use clap::Parser;
use std::process::ExitCode;

/// Mesa's Vulkan device-select layer connects to a Wayland display while the loader lists
/// adapters, and libwayland prints "XDG_RUNTIME_DIR is invalid or not set" for each
/// connection when there is no session (a server, CI, a container). The layer only orders
/// adapters, and phongc picks its own, so without a session it is switched off by its
/// documented variable. A user's own setting of it is kept.
fn quiet_device_select_without_a_session() {
    let session =
        std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|dir| std::path::Path::new(&dir).is_dir());
    if !session && std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: called first thing in `main`, before any thread exists that could read
        // the environment concurrently.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}

fn main() -> ExitCode {
    quiet_device_select_without_a_session();
    let cli = cli::Cli::parse();
    let result = match cli.command {
        cli::Command::Check(args) => commands::check::run(args),
        // A watch builds again and again; it calls the one build, not the other way round.
        cli::Command::Build(args) if args.watch => commands::watch::run(&args),
        cli::Command::Build(args) => commands::build::run(args),
        cli::Command::Materials(args) => commands::materials::run(args),
        cli::Command::Import(args) => commands::import::run(args),
        cli::Command::Serve(args) => commands::serve::run(args),
        cli::Command::Lsp(_) => commands::lsp::run(),
        cli::Command::Render(args) => commands::render::run(args),
        cli::Command::Compare(args) => commands::compare::run(args),
        cli::Command::Explain(args) => commands::explain::run(args),
        cli::Command::Bench(args) => commands::bench::run(args),
    };
    match result {
        Ok(outcome) => outcome.exit_code(),
        Err(error) => {
            report::error(&error);
            ExitCode::from(1)
        }
    }
}
