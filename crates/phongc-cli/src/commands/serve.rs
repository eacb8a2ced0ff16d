use super::Outcome;
use crate::cli::ServeArgs;

pub fn run(args: ServeArgs) -> Result<Outcome, crate::error::CliError> {
    let options = phongc_serve::ServeOptions {
        port: args.port,
        token: !args.no_token,
        ..Default::default()
    };
    phongc_serve::serve(&args.dir, &options, |listening| {
        // The address on standard output, alone on its line, for scripts that start the
        // server on port 0; the rest on standard error.
        println!("{}", listening.url());
        eprintln!(
            "serving {} on {} (127.0.0.1 only; Ctrl-C stops it)",
            args.dir.display(),
            listening.url()
        );
        if listening.token.is_some() {
            eprintln!(
                "the address carries a secret for this run: only a page opened from it can use the server"
            );
        }
    })?;
    Ok(Outcome::Success)
}
