//! The one judgement of two images: every comparison in the tests, the CLI's `compare`
//! and the example engine is held to a [`Bound`] by [`judge`], so a bound is decided in
//! one place.

use crate::CoverageAgreement;
use phongc_image::Comparison;

/// What a comparison of two renders is held to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// Every compared pixel within this many 8-bit levels.
    pub max_levels: u8,
    /// At least this share of the compared pixels within one level.
    pub min_share_within_one: f64,
    /// At least this share of the covered pixels compared. Only pixels that cannot be
    /// judged (fragile ones: within f32 rounding of another triangle; or next to a
    /// silhouette) may be left out, so a lower share means the renders do not agree on
    /// the geometry, or the image is mostly edges.
    pub min_compared_share: f64,
}

impl Bound {
    /// phongc's GPU path (f32, quantized by the GPU) against the CPU reference (f64,
    /// quantized once): one level of quantization either side of a rounding boundary,
    /// plus one for an f32 error that straddles it, and at most 0.1% of the pixels more
    /// than one level off.
    pub const CROSS_CHECK: Bound = Bound {
        // The number `model = auto`'s default budget is, decided once (phongc-check).
        max_levels: phongc::DEFAULT_MAX_ERROR as u8,
        min_share_within_one: 0.999,
        min_compared_share: 0.5,
    };

    /// An image that must be the same as the reference's up to one rounding step: a
    /// witness evaluating the same equation in f32 with its own code (OpenGL's fixed
    /// function, a GL host drawing the generated GLSL, the uber-shader against the
    /// specialised shaders), where docs/language.md, "A tour of the language" promises "within 1 level".
    pub const SAME_IMAGE: Bound = Bound {
        max_levels: 1,
        min_share_within_one: 1.0,
        min_compared_share: 0.5,
    };
}

/// Why a comparison failed its bound.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Failure {
    /// No pixel was compared.
    #[error("no pixel was compared (the renders share no covered pixel)")]
    NothingCompared,
    /// Too few of the covered pixels were compared.
    #[error(
        "only {compared} of the {covered} covered pixels were compared ({:.1}%; at least {:.0}% must be)",
        100.0 * *compared as f64 / *covered as f64, 100.0 * minimum
    )]
    TooFewCompared {
        /// Pixels compared.
        compared: usize,
        /// Pixels either render covers.
        covered: usize,
        /// The bound's share.
        minimum: f64,
    },
    /// Coverage differs where rounding does not explain it.
    #[error("{} pixels show different triangles on the GPU and the CPU where f32 rounding cannot explain it", .0.unexplained)]
    UnexplainedCoverage(CoverageAgreement),
    /// A compared pixel is too far off.
    #[error("a compared pixel is {found} levels off (at most {allowed} allowed)")]
    MaxLevels {
        /// The largest difference.
        found: u8,
        /// The bound's.
        allowed: u8,
    },
    /// Too many compared pixels are over one level.
    #[error(
        "{:.4}% of the compared pixels are more than 1 level off (at most {:.1}%)",
        100.0 * share, 100.0 * (1.0 - minimum_within_one)
    )]
    ShareOverOne {
        /// The share over one level.
        share: f64,
        /// The bound's share within one level.
        minimum_within_one: f64,
    },
}

/// The levels of darkening a cross-check forgives `scene`'s GPU image: a dynamic shader's
/// list may leave out lights without a range while what they add stays within the scene's
/// `light_budget` (docs/language.md, "Lights at run time"), and the CPU reference
/// evaluates every light. Leaving light out only darkens, by at most the budget b before
/// quantization, and rounding is monotone: round(y − b) ≥ round(y) − ⌈b⌉. So a GPU pixel
/// up to ⌈b⌉ levels darker than the reference's is as good as one that is not, and the
/// usual bound holds for what is left. 0 where nothing can be left out: no dynamic
/// object, no light without a range, or a budget of 0.
pub fn forgiven_darkening(scene: &phongc::program::Scene) -> u8 {
    let dynamic = scene.objects.iter().any(|o| o.dynamic_lights);
    let fading = scene.lights.iter().any(|l| l.range.is_none());
    if dynamic && fading {
        scene.light_budget.ceil().clamp(0.0, 255.0) as u8
    } else {
        0
    }
}

/// The difference of a GPU and a reference channel in levels, after `forgiven` levels of
/// the GPU's darkening ([`forgiven_darkening`]).
pub fn difference(gpu: u8, reference: u8, forgiven: u8) -> u8 {
    if gpu < reference {
        (reference - gpu).saturating_sub(forgiven)
    } else {
        gpu - reference
    }
}

/// Every way `levels` (over the compared pixels, of `covered` covered ones) falls outside
/// `bound`; with `coverage`, also a coverage difference that rounding does not explain.
/// Empty when the comparison passes.
pub fn judge(
    levels: &Comparison,
    covered: usize,
    coverage: Option<&CoverageAgreement>,
    bound: &Bound,
) -> Vec<Failure> {
    let mut failures = Vec::new();
    if levels.compared == 0 {
        failures.push(Failure::NothingCompared);
    } else if covered > 0 && (levels.compared as f64) < bound.min_compared_share * covered as f64 {
        failures.push(Failure::TooFewCompared {
            compared: levels.compared,
            covered,
            minimum: bound.min_compared_share,
        });
    }
    if let Some(c) = coverage.filter(|c| c.unexplained > 0) {
        failures.push(Failure::UnexplainedCoverage(*c));
    }
    if levels.max_abs > bound.max_levels {
        failures.push(Failure::MaxLevels {
            found: levels.max_abs,
            allowed: bound.max_levels,
        });
    }
    if 1.0 - levels.share_over_one < bound.min_share_within_one {
        failures.push(Failure::ShareOverOne {
            share: levels.share_over_one,
            minimum_within_one: bound.min_share_within_one,
        });
    }
    failures
}

/// The bound in words, for a report.
pub fn describe(bound: &Bound) -> String {
    format!(
        "≤ {} levels everywhere, ≤ 1 level on ≥ {:.1}%, ≥ {:.0}% of covered pixels compared",
        bound.max_levels,
        100.0 * bound.min_share_within_one,
        100.0 * bound.min_compared_share
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn levels(compared: usize, max_abs: u8, share_over_one: f64) -> Comparison {
        Comparison {
            compared,
            excluded: 0,
            max_abs,
            mean_abs: 0.0,
            share_over_one,
            psnr: f64::INFINITY,
            per_pixel: Vec::new(),
        }
    }

    #[test]
    fn each_bound_fails_on_what_it_bounds() {
        let b = Bound::CROSS_CHECK;
        assert!(judge(&levels(100, 2, 0.001), 150, None, &b).is_empty());
        assert_eq!(
            judge(&levels(100, 3, 0.0), 150, None, &b),
            [Failure::MaxLevels {
                found: 3,
                allowed: 2
            }]
        );
        assert!(matches!(
            judge(&levels(100, 1, 0.002), 150, None, &b)[..],
            [Failure::ShareOverOne { .. }]
        ));
        assert!(matches!(
            judge(&levels(49, 0, 0.0), 100, None, &b)[..],
            [Failure::TooFewCompared { .. }]
        ));
        assert_eq!(
            judge(&levels(0, 0, 0.0), 0, None, &b),
            [Failure::NothingCompared]
        );
        let same = Bound::SAME_IMAGE;
        assert!(judge(&levels(100, 1, 0.0), 100, None, &same).is_empty());
        assert!(!judge(&levels(100, 2, 0.01), 100, None, &same).is_empty());
    }
}
