//! `phongc bench`: run time against error. Every lighting model (with both specular forms
//! and both viewers where they matter), every specular power form and every sphere
//! tessellation, with a dull and a shiny material, is rendered on the GPU (lavapipe where
//! there is no GPU) and compared with the analytic sphere ray-cast per pixel in f64 with
//! exact normals: the limit of infinite tessellation.
//!
//! The results are a markdown table, CSV, and a PNG plot of time against error with each
//! shading's curve and the Pareto front.

#![warn(missing_docs)]

mod config;
mod measure;
mod plot;
mod report;
mod truth;

pub use config::{Config, MATERIALS, Plan, Shading, plan};
pub use measure::Row;
pub use plot::{FONT_PATH, plot};
pub use report::{csv, markdown, on_front};
pub use truth::analytic_sphere;

/// Why the benchmark stopped.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A generated benchmark program did not compile (a bug in phongc).
    #[error("the benchmark scene does not compile (please report it):\n{0}")]
    Program(String),
    /// Compilation failed inside the pipeline.
    #[error(transparent)]
    Compile(#[from] phongc::Error),
    /// The GPU path failed.
    #[error(transparent)]
    Gpu(#[from] phongc_gpu::GpuError),
    /// The CPU reference failed.
    #[error("{0}")]
    Reference(#[from] phongc_reference::RenderError),
    /// The plot's font is missing.
    #[error("no font for the plot's labels: {0}\n  = help: apt-get install fonts-dejavu-core")]
    Font(String),
    /// Drawing the plot failed.
    #[error("drawing the plot failed: {0}")]
    Plot(String),
}

/// Measures every configuration of `plan`; `progress` is called after each one with the
/// number done.
pub fn run(
    gpu: &phongc_gpu::Gpu,
    plan: &Plan,
    mut progress: impl FnMut(usize),
) -> Result<Vec<Row>, BenchError> {
    let mut shared = measure::Shared::default();
    let mut rows = Vec::with_capacity(plan.configs.len());
    for (i, &config) in plan.configs.iter().enumerate() {
        rows.push(measure::measure(
            gpu,
            config,
            plan.size,
            plan.frames,
            &mut shared,
        )?);
        progress(i + 1);
    }
    Ok(rows)
}
