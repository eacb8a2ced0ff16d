use super::{Outcome, compile_inputs};
use crate::cli::{BuildArgs, GlslVersionArg, TargetArg};
use phongc::{GlslVersion, Target, Targets};

pub fn run(args: BuildArgs) -> Result<Outcome, crate::error::CliError> {
    let Some(compilation) = compile_inputs(&args.input)? else {
        return Ok(Outcome::ProgramErrors);
    };
    let shaders = compilation.shaders()?;
    let targets: Vec<Target> = args
        .targets
        .iter()
        .map(|t| match t {
            TargetArg::Wgsl => Target::Wgsl,
            TargetArg::Glsl => Target::Glsl,
            TargetArg::Spirv => Target::Spirv,
        })
        .collect();
    let glsl_version = match args.glsl_version {
        GlslVersionArg::V450 => GlslVersion::V450,
        GlslVersionArg::V330 => GlslVersion::V330,
        GlslVersionArg::Es300 => GlslVersion::Es300,
    };
    let files = phongc::build_outputs(&shaders, Targets::only(&targets), glsl_version)?;
    phongc::write_outputs(&args.output, &files)?;
    let variants = phongc::variants(&shaders);
    if args.verbose {
        for (key, names) in &variants {
            eprintln!("  variant [{key}]: {}", names.join(", "));
        }
    }
    eprintln!(
        "built {} shader(s) from {} distinct variant(s): {} file(s) in {}",
        shaders.len(),
        variants.len(),
        files.len(),
        args.output.display()
    );
    Ok(Outcome::Success)
}
