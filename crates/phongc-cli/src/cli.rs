//! The command-line grammar.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Compile .phong materials into validated lighting shaders (WGSL, GLSL, SPIR-V).
#[derive(Parser)]
#[command(name = "phongc", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Parse and check files, generate every shader for every target and validate it.
    Check(CheckArgs),
    /// Write every shader and scene object as WGSL, GLSL and SPIR-V, with manifest.json.
    Build(BuildArgs),
    /// List the built-in materials with their coefficients.
    Materials(MaterialsArgs),
}

/// Inputs and warning handling shared by the commands that compile.
#[derive(Args)]
pub struct InputArgs {
    /// .phong files, or directories searched for them recursively (default: .).
    pub paths: Vec<PathBuf>,
    /// Treat warnings as errors.
    #[arg(long)]
    pub deny_warnings: bool,
}

impl InputArgs {
    pub fn paths(&self) -> Vec<PathBuf> {
        if self.paths.is_empty() {
            vec![PathBuf::from(".")]
        } else {
            self.paths.clone()
        }
    }
}

#[derive(Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub input: InputArgs,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TargetArg {
    Wgsl,
    Glsl,
    Spirv,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum GlslVersionArg {
    #[value(name = "450")]
    V450,
    #[value(name = "330")]
    V330,
    #[value(name = "300es")]
    Es300,
}

#[derive(Args)]
pub struct BuildArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// The output directory (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Which targets to write.
    #[arg(short, long, value_delimiter = ',', default_value = "wgsl,glsl,spirv")]
    pub targets: Vec<TargetArg>,
    /// The GLSL dialect.
    #[arg(long, default_value = "450")]
    pub glsl_version: GlslVersionArg,
    /// Print each shader with its variant key.
    #[arg(short, long)]
    pub verbose: bool,
}

#[derive(Args)]
pub struct MaterialsArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}
