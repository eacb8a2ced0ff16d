use super::{Outcome, compile_inputs};
use crate::cli::{BuildArgs, GlslClipSpaceArg, GlslVersionArg, TargetArg};
use phongc::{GlslClipSpace, GlslOptions, GlslVersion, Target, Targets};

pub fn run(args: BuildArgs) -> Result<Outcome, crate::error::CliError> {
    build(&args, None, &mut Vec::new())
}

/// One build of `args`' inputs, reusing and updating `cache` where given; the files the
/// program reads besides its sources (meshes, textures) are added to `assets`.
pub fn build(
    args: &BuildArgs,
    cache: Option<&phongc::BuildCache>,
    assets: &mut Vec<std::path::PathBuf>,
) -> Result<Outcome, crate::error::CliError> {
    let start = std::time::Instant::now();
    let Some(compilation) = compile_inputs(&args.input)? else {
        return Ok(Outcome::ProgramErrors);
    };
    if let Some(program) = compilation.program() {
        assets.extend(asset_files(program));
    }
    let targets: Vec<Target> = args
        .targets
        .iter()
        .map(|t| match t {
            TargetArg::Wgsl => Target::Wgsl,
            TargetArg::Glsl => Target::Glsl,
            TargetArg::Spirv => Target::Spirv,
            TargetArg::Msl => Target::Msl,
            TargetArg::Hlsl => Target::Hlsl,
        })
        .collect();
    let glsl = GlslOptions {
        version: match args.glsl_version {
            GlslVersionArg::V450 => GlslVersion::V450,
            GlslVersionArg::V330 => GlslVersion::V330,
            GlslVersionArg::Es300 => GlslVersion::Es300,
        },
        clip_space: match args.glsl_clip_space {
            GlslClipSpaceArg::Opengl => GlslClipSpace::OpenGl,
            GlslClipSpaceArg::WgpuGl => GlslClipSpace::WgpuGl,
        },
    };
    // Lowered, validated and written a chunk at a time: memory stays flat. An interrupt
    // stops the build between files, and the output directory is left as it was.
    let options = phongc::BuildOptions {
        targets: Targets::only(&targets),
        glsl,
        sync: args.sync,
        cancel: Some(crate::interrupt::flag()),
        cache,
    };
    let report = compilation.build_into(&args.output, &options)?;
    if args.verbose {
        for (key, names) in &compilation.variant_groups()? {
            eprintln!("  variant [{key}]: {}", names.join(", "));
        }
        for choice in &compilation.auto_choices {
            eprint!("{}", describe_choice(choice));
        }
    }
    let removed = match report.removed.len() {
        0 => String::new(),
        n => format!("; removed {n} stale file(s) of the previous build"),
    };
    let reused = match cache {
        Some(_) => format!(
            " ({} variant(s) generated, {} file(s) unchanged, {:.0} ms)",
            report.generated,
            report.unchanged,
            start.elapsed().as_secs_f64() * 1e3
        ),
        None => String::new(),
    };
    eprintln!(
        "built {} shader(s) from {} distinct variant(s): {} file(s) in {}{removed}{reused}",
        report.shaders,
        report.variants,
        report.written,
        args.output.display()
    );
    if args.verbose {
        for name in &report.removed {
            eprintln!("  removed {name}");
        }
    }
    Ok(Outcome::Success)
}

/// Why `model = auto` picked what it did: every candidate, cheapest first.
fn describe_choice(choice: &phongc::AutoChoice) -> String {
    use phongc::vocabulary::Keyword as _;
    let picked = choice.picked();
    let mut out = format!(
        "  auto {}.{}: {} with {} power (max error {:.2} levels, budget {:.2}; {}); candidates, cheapest first:\n",
        choice.scene,
        choice.object,
        picked.model.keyword(),
        picked.power.keyword(),
        picked.max_error,
        choice.budget,
        if choice.from_cache {
            "errors from the cache"
        } else {
            "measured now"
        }
    );
    for (i, c) in choice.candidates.iter().enumerate() {
        let verdict = if i == choice.chosen {
            "picked"
        } else if c.max_error > choice.budget {
            "over budget"
        } else {
            "within budget, costlier"
        };
        out.push_str(&format!(
            "    {:<8} {:<9} cost {:>12.0}  max error {:>7.2}  {verdict}\n",
            c.model.keyword(),
            c.power.keyword(),
            c.cost,
            c.max_error
        ));
    }
    out
}

/// The meshes and textures `program`'s scenes read.
fn asset_files(program: &phongc::program::Program) -> Vec<std::path::PathBuf> {
    use phongc::program::{Coefficient, Mesh};
    let mut files = Vec::new();
    for object in program.scenes.iter().flat_map(|s| &s.objects) {
        if let Mesh::Obj(obj) = &object.mesh {
            files.push(obj.path.clone());
        }
        for material in std::iter::once(&object.material).chain(&object.back_material) {
            for c in material.coefficients() {
                if let Coefficient::Texture { path, .. } = c {
                    files.push(path.to_path_buf());
                }
            }
            files.extend(material.data_maps().map(|m| m.path.to_path_buf()));
        }
    }
    files
}
