use super::Outcome;

pub fn run() -> Result<Outcome, crate::error::CliError> {
    let input = std::io::BufReader::new(std::io::stdin());
    let status = phongc_lsp::serve(input, std::io::stdout().lock()).map_err(|source| {
        crate::error::CliError::Io {
            path: "<standard output>".into(),
            source,
        }
    })?;
    // The protocol's exit status: 0 after `shutdown` then `exit`, 1 otherwise.
    if status == 0 {
        Ok(Outcome::Success)
    } else {
        std::process::exit(status)
    }
}
