//! One module per subcommand.

pub mod bench;
pub mod build;
pub mod check;
pub mod compare;
pub mod explain;
pub mod import;
pub mod lsp;
pub mod materials;
pub mod render;
pub mod serve;
pub mod watch;

use crate::cli::InputArgs;
use crate::report;
use phongc::Compilation;
use std::process::ExitCode;

/// How a command ended, when it did not fail outright.
pub enum Outcome {
    /// Everything worked.
    Success,
    /// The program has errors (already reported).
    ProgramErrors,
    /// `compare` found the renderers further apart than the tolerance (already reported).
    OverTolerance,
}

impl Outcome {
    pub fn exit_code(self) -> ExitCode {
        match self {
            Outcome::Success => ExitCode::SUCCESS,
            // docs/language.md, "The command line": errors and a failed comparison both exit 1.
            Outcome::ProgramErrors | Outcome::OverTolerance => ExitCode::from(1),
        }
    }
}

/// Loads and checks the file holding the scene `args` names; `model = auto` is resolved
/// for that scene's objects only (the renderers generate its shaders). `None` when the
/// program has errors (already reported).
pub fn compile_scene_file(
    args: &crate::cli::SceneArgs,
) -> Result<Option<Compilation>, crate::error::CliError> {
    let input = InputArgs {
        paths: vec![args.file.clone()],
        deny_warnings: false,
        auto: args.auto.clone(),
    };
    let scenes = args.scene.clone().map(|name| vec![name]);
    let Some(compilation) = compile(&input, scenes)? else {
        return Ok(None);
    };
    Ok(Some(compilation))
}

/// Writes a PNG atomically.
pub fn write_png(
    path: &std::path::Path,
    image: &phongc_image::Rgba8Image,
) -> Result<(), crate::error::CliError> {
    phongc::write_atomically(path, &image.to_png()?)?;
    Ok(())
}

/// Loads and checks the inputs, printing diagnostics; `None` if the program must not be
/// compiled further (errors, or warnings under `--deny-warnings`).
pub fn compile_inputs(input: &InputArgs) -> Result<Option<Compilation>, phongc::Error> {
    compile(input, None)
}

/// [`compile_inputs`], resolving `model = auto` only in `scenes` when given.
fn compile(
    input: &InputArgs,
    scenes: Option<Vec<String>>,
) -> Result<Option<Compilation>, phongc::Error> {
    let sources = phongc::load_sources(&input.paths())?;
    let options = phongc::CompileOptions {
        auto_scenes: scenes,
        auto_cache: input.auto.cache_dir(),
        confinement: None,
        keep_syntax: false,
    };
    let compilation = phongc::compile_with(sources, &options);
    report::diagnostics(&compilation);
    let (errors, warnings) = (compilation.error_count(), compilation.warning_count());
    if errors > 0 || (input.deny_warnings && warnings > 0) {
        let denied = if errors == 0 {
            " (warnings denied)"
        } else {
            ""
        };
        eprintln!("error: {errors} error(s), {warnings} warning(s){denied}; nothing generated");
        return Ok(None);
    }
    Ok(Some(compilation))
}
