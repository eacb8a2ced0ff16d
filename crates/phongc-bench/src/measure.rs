//! Measuring one configuration: its error against the ground truth and its frame time.

use crate::BenchError;
use crate::config::Config;
use glam::DVec3;
use phongc_gpu::{Gpu, Rgba8, SceneRenderer};
use std::collections::HashMap;
use std::time::Instant;

/// The measurements of one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What was measured.
    pub config: Config,
    /// Root-mean-square error against the analytic sphere, in 8-bit levels.
    pub rmse: f64,
    /// The largest error, in levels.
    pub max: f64,
    /// The share of compared pixels more than 1 level off.
    pub over_one: f64,
    /// How many pixels were compared.
    pub compared: usize,
    /// Median warm frame on the GPU (draw + readback), in milliseconds.
    pub gpu_ms: f64,
    /// Process CPU time (user + system, all threads) per warm frame, in milliseconds: on
    /// lavapipe this is the rasterizer's real cost.
    pub cpu_ms: f64,
}

/// Seconds of CPU time this process has used, all threads.
fn process_cpu_seconds() -> f64 {
    // SAFETY: `getrusage` writes one `rusage` into the zeroed struct it is given.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_SELF, &mut usage);
        usage
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// What is shared between configurations, computed once.
#[derive(Default)]
pub(crate) struct Shared {
    /// Ground truths by everything they depend on: material, viewer, specular form.
    truths: HashMap<(&'static str, bool, bool), Vec<Option<DVec3>>>,
    /// Which pixels the tessellated sphere covers, by (slices, stacks).
    coverage: HashMap<(u32, u32), Vec<bool>>,
}

/// Renders `config` at `size`², times `frames` warm frames and compares the image with
/// the analytic sphere.
pub(crate) fn measure(
    gpu: &Gpu,
    config: Config,
    size: u32,
    frames: usize,
    shared: &mut Shared,
) -> Result<Row, BenchError> {
    let compilation = phongc::compile_str("bench.phong", &config.scene_text());
    if compilation.has_errors() {
        return Err(BenchError::Program(compilation.render_diagnostics()));
    }
    let Some(scene) = compilation.program().and_then(|p| p.scenes.first()) else {
        return Err(BenchError::Program("the benchmark scene is missing".into()));
    };
    let shaders = phongc::compile_scene(scene)?;
    let objects: Vec<_> = shaders.iter().collect();
    let renderer = SceneRenderer::<Rgba8>::new(gpu, scene, &objects, size, size)?;
    let image = renderer.draw()?;
    let mut times = Vec::with_capacity(frames);
    let cpu_start = process_cpu_seconds();
    for _ in 0..frames {
        let start = Instant::now();
        renderer.draw()?;
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let cpu_ms = (process_cpu_seconds() - cpu_start) * 1e3 / frames as f64;

    let key = (
        config.material,
        config.shading.viewer == phongc::program::Viewer::Infinite,
        config.shading.specular == phongc::program::SpecularForm::Halfway,
    );
    let truth = shared
        .truths
        .entry(key)
        .or_insert_with(|| crate::truth::analytic_sphere(scene, size));
    // Pixels that both the analytic sphere and the tessellated one cover, with their 3×3
    // neighbourhood: the silhouette of a coarse mesh lies inside the sphere's, and that
    // geometric error is not the shading error measured here.
    let mesh = match shared.coverage.entry((config.slices, config.stacks)) {
        std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
        std::collections::hash_map::Entry::Vacant(e) => {
            let frame = phongc_reference::render(scene, size, size)?;
            e.insert(
                frame
                    .object
                    .iter()
                    .map(|&o| o != phongc_reference::BACKGROUND)
                    .collect(),
            )
        }
    };
    let n = size as usize;
    let covered = |x: usize, y: usize| truth[y * n + x].is_some() && mesh[y * n + x];
    let (mut sum, mut max, mut over, mut compared) = (0.0, 0.0f64, 0usize, 0usize);
    for y in 1..n - 1 {
        for x in 1..n - 1 {
            let interior = (y - 1..=y + 1).all(|yy| (x - 1..=x + 1).all(|xx| covered(xx, yy)));
            let Some(exact) = truth[y * n + x].filter(|_| interior) else {
                continue;
            };
            let pixel = &image[4 * (y * n + x)..4 * (y * n + x) + 3];
            for (c, &value) in pixel.iter().enumerate() {
                let error = (f64::from(value) - 255.0 * exact[c]).abs();
                sum += error * error;
                max = max.max(error);
                if error > 1.0 {
                    over += 1;
                }
            }
            compared += 1;
        }
    }
    let samples = (3 * compared).max(1) as f64;
    Ok(Row {
        config,
        rmse: (sum / samples).sqrt(),
        max,
        over_one: over as f64 / samples,
        compared,
        gpu_ms: median(times),
        cpu_ms,
    })
}
