//! phongc as a library: compile `.phong` programs into validated lighting shaders.
//!
//! The pipeline is `phongc-front` (parse) → `phongc-check` (resolve and check) →
//! `phongc-plan` (what each shader needs) → `phongc-lower` (naga module) → `phongc-emit`
//! (validate, write WGSL / GLSL / SPIR-V). This crate drives it and handles what a build
//! needs around it: reading inputs, rendering diagnostics, the manifest, atomic writes.
//!
//! ```
//! let compilation = phongc::compile_str("demo.phong", "shader s { material = ruby; model = blinn; lights = [point] }");
//! assert!(!compilation.has_errors());
//! let shaders = compilation.shaders().unwrap();
//! let wgsl = shaders[0].wgsl().unwrap();
//! assert!(wgsl.contains("fn fs_main"));
//! ```

#![warn(missing_docs)]
// The build-script example shows a `build.rs`, whose `main` is the point.
#![allow(clippy::needless_doctest_main)]

mod auto;
mod compile;
pub mod compute;
mod error;
mod inputs;
/// The types of `manifest.json`, serde both ways, for hosts and tools that read it.
pub mod manifest;
pub use manifest::{FileKind, texel_format};
mod outputs;
mod staging;
mod stats;
mod uber;
mod variants;
mod write;

pub use auto::{AutoChoice, Candidate, CompileOptions, EVALUATION_SIZE};
pub use compile::{
    Compilation, CompiledShader, Source, compile, compile_scene, compile_str, compile_with,
};
pub use error::Error;
pub use inputs::{load_sources, phong_files};
pub use outputs::{
    BuildCache, BuildOptions, BuildReport, GlslOptions, OutputFile, ShaderOutputs, Target, Targets,
};
/// The entry points every generated module has (docs/language.md, "The command line").
pub use phongc_lower::{FRAGMENT_ENTRY, VERTEX_ENTRY};
/// Sizes of generated code, for benchmarks.
pub mod size {
    pub use crate::stats::{StageSize, spirv_function_instructions};
}
pub use uber::{CompiledUber, compile_uber};
pub use variants::Variants;
pub use write::write_atomically;

/// The checked program's types: materials, shaders, scenes.
pub use phongc_check::program;
pub use phongc_check::vocabulary;
pub use phongc_check::{
    Confinement, DEFAULT_LIGHT_BUDGET, DEFAULT_MAX_ERROR, Imported, LIBRARY_NAME, LIBRARY_SOURCE,
    MAX_LIGHTS, MAX_SCENE_LIGHTS, MtlError, MtlErrorKind, Program, import_mtl, import_mtl_file,
};
pub use phongc_emit::{GlslClipSpace, GlslNames, GlslStage, GlslVersion, Validated};
pub use phongc_front::{Code, Diagnostic, Severity, SourceMap, Span, UniqueNames, limits};
/// The lighting plan's types: what a shader needs from the host.
pub use phongc_plan as plan;
pub use phongc_plan::LightingPlan;

/// README.md's Rust examples, compiled (and run) as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeExamples;
