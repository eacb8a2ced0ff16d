use super::{Outcome, compile_inputs};
use crate::cli::CheckArgs;
use phongc::GlslVersion;

pub fn run(args: CheckArgs) -> Result<Outcome, crate::error::CliError> {
    let Some(compilation) = compile_inputs(&args.input)? else {
        return Ok(Outcome::ProgramErrors);
    };
    let shaders = compilation.shaders()?;
    for shader in &shaders {
        shader.wgsl()?;
        for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
            shader.glsl(version)?;
        }
        shader.spirv()?;
        shader.msl()?;
        shader.hlsl()?;
    }
    eprintln!(
        "checked: {} shader(s) valid for WGSL, GLSL 450/330/300es, SPIR-V, MSL and HLSL; {} warning(s)",
        shaders.len(),
        compilation.warning_count()
    );
    Ok(Outcome::Success)
}
