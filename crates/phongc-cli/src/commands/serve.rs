use super::Outcome;
use crate::cli::ServeArgs;

pub fn run(args: ServeArgs) -> Result<Outcome, crate::error::CliError> {
    phongc_serve::serve(&args.dir, args.port, |address| {
        // The address on standard output, alone on its line, for scripts that start the
        // server on port 0; the rest on standard error.
        println!("http://{address}/");
        eprintln!(
            "serving {} on http://{address}/ (127.0.0.1 only; Ctrl-C stops it)",
            args.dir.display()
        );
    })?;
    Ok(Outcome::Success)
}
