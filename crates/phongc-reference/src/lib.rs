//! The CPU reference of phongc: the lighting equation of docs/language.md evaluated in f64, written from
//! the formulas alone, and a rasterizer that applies it to a scene the way the GPU
//! pipeline does (Vulkan's clipping, sub-pixel snapping and top-left rule,
//! perspective-correct interpolation, depth test, back-face culling, the provoking vertex
//! for flat shading, per-vertex and per-pixel clamping for Gouraud).
//!
//! It shares no code with the code generator (`phongc-plan`, `phongc-lower`): it is the
//! independent witness that the generated shaders compute the equation. The results it
//! defines for degenerate input are docs/language.md's, restated in [`lighting`].

#![warn(missing_docs)]

mod clip;
pub mod coverage;
mod cutout;
pub mod lighting;
mod probe;
mod raster;
mod render;
pub mod sampling;
mod terms;

pub use coverage::{BACKGROUND, Coverage};
pub use cutout::ALPHA_SLACK;
pub use probe::{
    Evaluated, MappedNormal, ModulatedPart, Probe, ProbeError, ProbedSurface, TextureFactor,
    VertexEvaluation, probe,
};
pub use raster::{
    RenderError, SceneGeometry, Shading, encode, rasterize_scene, shade_scene, shade_scene_marked,
};
pub use render::{Frame, render, render_in_runs};
pub use terms::{TermImages, term_images};
