//! phongc for `build.rs`: compiles a directory of `.phong` files into a Rust module in
//! `OUT_DIR`, with per shader its WGSL and SPIR-V, `#[repr(C)]` uniform structs
//! (`bytemuck::Pod`) whose size and field offsets are checked at compile time against the
//! layout naga uses, its vertex inputs, and its baked material's constants.
//!
//! ```no_run
//! // build.rs
//! fn main() {
//!     phongc_build::compile_dir("shaders").expect("the shaders compile");
//! }
//! ```
//!
//! ```ignore
//! // src/lib.rs: one module per shader, named after it (`demo.ball` becomes `demo_ball`).
//! include!(concat!(env!("OUT_DIR"), "/phongc_shaders.rs"));
//! let camera = ruby_blinn::Camera { view_proj: /* … */, ..bytemuck::Zeroable::zeroed() };
//! queue.write_buffer(&buffer, 0, bytemuck::bytes_of(&camera));
//! ```
//!
//! The crate using the module depends on `bytemuck` (with `derive`), and on `wgpu` when this
//! crate's `wgpu` feature is on.

#![warn(missing_docs)]
// The build-script example shows a `build.rs`, whose `main` is the point.
#![allow(clippy::needless_doctest_main)]

mod generate;

pub use generate::generate;

use std::path::{Path, PathBuf};

/// The file written into `OUT_DIR`.
pub const OUTPUT_FILE: &str = "phongc_shaders.rs";

/// Why the shaders could not be compiled.
#[derive(Debug)]
pub enum BuildError {
    /// Reading the inputs or writing the module failed.
    Phongc(phongc::Error),
    /// The programs have errors; they were reported to cargo, with file and line.
    Program {
        /// How many errors.
        errors: usize,
    },
    /// `OUT_DIR` is not set: not running inside a build script.
    NoOutDir,
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuildError::Phongc(e) => write!(f, "{e}"),
            BuildError::Program { errors } => {
                write!(f, "the .phong programs have {errors} error(s)")
            }
            BuildError::NoOutDir => write!(f, "OUT_DIR is not set: call this from a build script"),
        }
    }
}

impl std::error::Error for BuildError {}

impl From<phongc::Error> for BuildError {
    fn from(e: phongc::Error) -> Self {
        BuildError::Phongc(e)
    }
}

/// Compiles every `.phong` file below `dir` into `$OUT_DIR/phongc_shaders.rs`, for a build
/// script: tells cargo to rerun when an input changes, reports program errors to cargo as
/// errors at file:line:column, and rewrites the module only when its text changes.
pub fn compile_dir(dir: impl AsRef<Path>) -> Result<PathBuf, BuildError> {
    let dir = dir.as_ref();
    let out_dir = std::env::var_os("OUT_DIR").ok_or(BuildError::NoOutDir)?;
    println!("cargo::rerun-if-changed={}", dir.display());
    let files = phongc::phong_files(&[dir.to_path_buf()])?;
    for file in &files {
        println!("cargo::rerun-if-changed={}", file.display());
    }
    let compilation = phongc::compile(phongc::load_sources(&files)?);
    for d in &compilation.diagnostics {
        let (line, column) = compilation.sources.line_column(d.primary.span);
        let level = match d.severity() {
            phongc::Severity::Error => "error",
            phongc::Severity::Warning => "warning",
        };
        let help = d
            .help
            .as_deref()
            .map(|h| format!(" (help: {h})"))
            .unwrap_or_default();
        println!(
            "cargo::{level}={}:{line}:{column}: {level}[{}]: {}{help}",
            compilation.sources.name(d.primary.span.file),
            d.code.as_str(),
            d.message
        );
    }
    if compilation.has_errors() {
        return Err(BuildError::Program {
            errors: compilation.error_count(),
        });
    }
    let source = generate(&compilation.shaders()?, cfg!(feature = "wgpu"))?;
    let path = Path::new(&out_dir).join(OUTPUT_FILE);
    if std::fs::read(&path).ok().as_deref() != Some(source.as_bytes()) {
        phongc::write_atomically(&path, source.as_bytes())?;
    }
    Ok(path)
}
