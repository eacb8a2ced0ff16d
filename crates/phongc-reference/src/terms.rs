//! Each of the equation's terms alone as an image (docs/language.md, "Why is this pixel
//! this colour?"): emissive, ambient, diffuse and specular, from the reference's own
//! evaluation of every pixel, so that the four add up to its image before the clamp.

use crate::Coverage;
use crate::coverage::{BACKGROUND, Visibility};
use crate::lighting::Evaluation;
use crate::probe::{Evaluated, PixelEvaluator};
use crate::raster::RenderError;
use crate::render::with_setup;
use glam::DVec3;
use phongc_check::Scene;
use rayon::prelude::*;

/// The four terms of every pixel, linear and unclamped, rows from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct TermImages {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// ke.
    pub emissive: Vec<DVec3>,
    /// ka · the scene's ambient colour, and each light's ambient term.
    pub ambient: Vec<DVec3>,
    /// Each light's diffuse term (an unlit surface's kd).
    pub diffuse: Vec<DVec3>,
    /// Each light's specular term.
    pub specular: Vec<DVec3>,
    /// Whether the pixel's terms are taken apart: not where no opaque surface is.
    pub taken_apart: Vec<bool>,
}

/// The terms of one evaluation: emissive, ambient, diffuse, specular.
fn terms(e: &Evaluation, unlit: bool) -> [DVec3; 4] {
    let c = &e.coefficients;
    if unlit {
        return [
            DVec3::from(c.ke),
            DVec3::ZERO,
            DVec3::from(c.kd),
            DVec3::ZERO,
        ];
    }
    let mut out = [
        DVec3::from(c.ke),
        DVec3::from(c.scene_ambient),
        DVec3::ZERO,
        DVec3::ZERO,
    ];
    for l in e.lights.iter().filter(|l| l.skipped.is_none()) {
        out[1] += DVec3::from(l.ambient);
        out[2] += DVec3::from(l.diffuse);
        out[3] += DVec3::from(l.specular);
    }
    out
}

/// The opaque surfaces of `scene` at `width` × `height`, each term apart (a translucent
/// object is not drawn: the terms are of what it is blended over).
pub fn term_images(scene: &Scene, width: u32, height: u32) -> Result<TermImages, RenderError> {
    with_setup(scene, (width, height), |run, opaque, _| {
        let evaluator = PixelEvaluator::new(run);
        let coverage = opaque.rows(0..height, Visibility::FrontMost);
        images(scene, &evaluator, &coverage)
    })
}

/// Adds each of `vertices`' terms, times its weight and `factor`, to `sum`.
fn add_vertices(
    sum: &mut [DVec3; 4],
    vertices: &[crate::VertexEvaluation],
    factor: DVec3,
    unlit: bool,
) {
    for v in vertices {
        for (s, t) in sum.iter_mut().zip(terms(&v.evaluation, unlit)) {
            *s += factor * v.weight * t;
        }
    }
}

/// Every covered pixel of `coverage` evaluated by `evaluator`, its terms apart.
fn images(scene: &Scene, evaluator: &PixelEvaluator<'_>, coverage: &Coverage) -> TermImages {
    let (width, height) = (coverage.width, coverage.height);
    let per_pixel: Vec<Option<[DVec3; 4]>> = (0..coverage.object.len())
        .into_par_iter()
        .map(|p| {
            if coverage.object[p] == BACKGROUND {
                return None;
            }
            let unlit =
                scene.objects[coverage.object[p] as usize].model == phongc_check::Model::Unlit;
            match evaluator.evaluate(coverage, p).evaluated {
                Evaluated::Pixel { evaluation, .. } => Some(terms(&evaluation, unlit)),
                Evaluated::Vertices { vertices } => {
                    let mut sum = [DVec3::ZERO; 4];
                    add_vertices(&mut sum, &vertices, DVec3::ONE, unlit);
                    Some(sum)
                }
                Evaluated::Modulated { parts } => {
                    let mut sum = [DVec3::ZERO; 4];
                    for part in &parts {
                        let factor = part.texel.as_ref().map_or(DVec3::ONE, |t| t.value.into());
                        add_vertices(&mut sum, &part.vertices, factor, unlit);
                    }
                    Some(sum)
                }
            }
        })
        .collect();
    let image = |k: usize| -> Vec<DVec3> {
        per_pixel
            .iter()
            .map(|t| t.map_or(DVec3::ZERO, |t| t[k]))
            .collect()
    };
    TermImages {
        width,
        height,
        emissive: image(0),
        ambient: image(1),
        diffuse: image(2),
        specular: image(3),
        taken_apart: per_pixel.iter().map(Option::is_some).collect(),
    }
}
