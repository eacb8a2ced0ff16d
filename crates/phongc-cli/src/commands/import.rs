//! `phongc import`: an MTL library's materials as `.phong` text.

use super::Outcome;
use crate::cli::ImportArgs;
use crate::error::CliError;

pub fn run(args: ImportArgs) -> Result<Outcome, CliError> {
    let imported = phongc::import_mtl(&args.library).map_err(|source| CliError::Import {
        path: args.library.clone(),
        source,
    })?;
    for note in &imported.notes {
        eprintln!("warning[W0005]: {note}");
    }
    match &args.output {
        Some(path) => {
            phongc::write_atomically(path, imported.text.as_bytes())?;
            eprintln!("wrote {}", path.display());
        }
        None => crate::report::stdout(&imported.text),
    }
    Ok(Outcome::Success)
}
