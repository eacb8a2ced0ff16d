//! `phongc`: the command-line shader emitter.

mod cli;
mod commands;
mod error;
mod report;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    let result = match cli.command {
        cli::Command::Check(args) => commands::check::run(args),
        cli::Command::Build(args) => commands::build::run(args),
        cli::Command::Materials(args) => commands::materials::run(args),
        cli::Command::Render(args) => commands::render::run(args),
        cli::Command::Compare(args) => commands::compare::run(args),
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
