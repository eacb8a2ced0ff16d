//! The light list behind a probed pixel (docs/language.md, "Why is this pixel this
//! colour?"): what the dynamic shader's list visits there and what it leaves out, from
//! phongc-host's lists (never the reference's, which evaluates every light), beside what
//! the reference says the lights left out add there.

use phongc::program::Scene;
use phongc_gpu::{VisitedLights, visited_lights};
use phongc_reference::lighting::Evaluation;
use phongc_reference::{Evaluated, Probe};

/// A probed pixel's light list and what leaving lights out of it cost there.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ProbedLights {
    /// The list the shader reads, as the host builds it.
    pub list: VisitedLights,
    /// What the lights left out add, by the reference, at each point the equation was
    /// evaluated for the pixel (the pixel, or each vertex, its modulated parts together,
    /// before their texels): the largest channel of their terms summed. Each is at most
    /// `list.bound`.
    pub left_out_adds: Vec<f64>,
}

/// The list `probe`'s surface reads in `scene`, where its object's lights are dynamic.
pub fn probed_lights(scene: &Scene, probe: &Probe) -> Option<ProbedLights> {
    let surface = probe.surface.as_ref()?;
    let [width, height] = probe.size;
    let list = visited_lights(
        scene,
        (width, height),
        surface.object_index,
        surface.position.into(),
    )?;
    let left_out_adds = match &surface.evaluated {
        Evaluated::Pixel { evaluation, .. } => vec![adds(evaluation, &list.left_out)],
        Evaluated::Vertices { vertices } => vertices
            .iter()
            .map(|v| adds(&v.evaluation, &list.left_out))
            .collect(),
        // Each vertex's parts together are its coefficients with every texel 1: what the
        // lights add there before the texels (each at most 1) multiply them.
        Evaluated::Modulated { parts } => (0..parts.first().map_or(0, |p| p.vertices.len()))
            .map(|k| {
                parts
                    .iter()
                    .map(|part| adds(&part.vertices[k].evaluation, &list.left_out))
                    .sum()
            })
            .collect(),
    };
    Some(ProbedLights {
        list,
        left_out_adds,
    })
}

/// The largest channel of what `lights` add in `evaluation` (ambient, diffuse and
/// specular terms).
fn adds(evaluation: &Evaluation, lights: &[u32]) -> f64 {
    let mut sum = [0.0f64; 3];
    for term in &evaluation.lights {
        if lights.binary_search(&(term.light as u32)).is_ok() {
            for (c, s) in sum.iter_mut().enumerate() {
                *s += term.added[c] + term.specular[c];
            }
        }
    }
    sum.into_iter().fold(0.0, f64::max)
}
