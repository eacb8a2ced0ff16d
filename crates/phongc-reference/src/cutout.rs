//! A cut-out's alpha test (docs/language.md "Cut-outs"): a fragment whose alpha is below
//! the material's `alpha_cutoff` is not drawn; OpenGL's `glAlphaFunc(GL_GEQUAL, c)`.
//!
//! The alpha is the face's `alpha` times the opacity map's channel at the fragment, the
//! map sampled as the device may sample it: every level of detail Vulkan allows
//! ([`Pick::Lowest`], [`Pick::Highest`]) at every position within the device's
//! sub-texel precision of the UV. Where that range, widened by [`ALPHA_SLACK`], holds the
//! cutoff, the test is undecided: the device may keep the fragment or not.

use crate::coverage::{Fragment, Kept};
use crate::sampling::{Chain, Footprint, Pick, Textures, sample_channel, uv_of};
use glam::DVec2;
use phongc_check::{Object, ScalarMap};
use phongc_scene::{Encoding, MeshData};

/// How far a device's alpha may be from the reference's beyond the sampling choices: the
/// opacity map is held as 16-bit floats (11 significant bits: 2⁻¹² of a value in
/// [½, 1]), filtered in f32, then multiplied by the alpha in f32; 2⁻¹⁰ bounds their sum.
pub const ALPHA_SLACK: f64 = 1.0 / 1024.0;

/// How far a device may place the sample within a texel: Vulkan's smallest
/// `subTexelPrecisionBits` (4) puts the filter weights in steps of 1/16 texel, half a
/// step off at most.
const SUB_TEXEL: f64 = 1.0 / 32.0;

/// The alpha test of one cut-out object.
pub(crate) struct CutoutTest<'a> {
    object: &'a Object,
    mesh: &'a MeshData,
    map: Option<(&'a Chain, &'a ScalarMap)>,
    cutoff: f64,
}

impl<'a> CutoutTest<'a> {
    /// `object`'s test, if it is a cut-out (drawn with `mesh`, its maps decoded in
    /// `textures`).
    pub(crate) fn new(
        object: &'a Object,
        mesh: &'a MeshData,
        textures: &'a Textures,
    ) -> Option<Self> {
        let cutoff = object.material.alpha_cutoff?;
        let map = object
            .material
            .alpha_map
            .as_ref()
            .and_then(|a| Some((textures.get(&a.map.path, Encoding::Linear)?, a)));
        Some(CutoutTest {
            object,
            mesh,
            map,
            cutoff,
        })
    }

    /// Whether `fragment` is drawn.
    pub(crate) fn kept(&self, fragment: &Fragment) -> Kept {
        let material = match (fragment.back, &self.object.back_material) {
            (true, Some(back)) => back,
            _ => &self.object.material,
        };
        let (low, high) = match self.map {
            None => (material.alpha, material.alpha),
            Some((chain, map)) => {
                let (uv, footprint) = uv_of(
                    self.mesh,
                    fragment.triangle,
                    fragment.weights,
                    &fragment.quad_weights,
                );
                let (low, high) = opacity_range(chain, map, uv, &footprint);
                (material.alpha * low, material.alpha * high)
            }
        };
        if low - ALPHA_SLACK >= self.cutoff {
            Kept::Yes
        } else if high + ALPHA_SLACK < self.cutoff {
            Kept::No
        } else {
            Kept::Undecided
        }
    }
}

/// The lowest and highest opacity a device may read at `uv`: at the centre and the four
/// corners of the square its sub-texel rounding allows (bilinear filtering is monotone
/// along each axis between texel centres, so its extremes over a small square lie at
/// such points), each at the lowest and the highest level of detail allowed.
fn opacity_range(chain: &Chain, map: &ScalarMap, uv: DVec2, footprint: &Footprint) -> (f64, f64) {
    let Some(base) = chain.levels.first() else {
        return (0.0, 0.0);
    };
    let size = DVec2::new(f64::from(base.width), f64::from(base.height));
    // A sub-texel step of the finest level, and of the coarsest a minified pixel reads,
    // whose texels are about as large as the pixel's footprint.
    let across = |a: DVec2, b: DVec2| (b - a).abs();
    let q = footprint.quad;
    let extent = across(q[0], q[1]).max(across(q[0], q[2]));
    let step = SUB_TEXEL * (extent + DVec2::ONE / size);
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for offset in [
        (0.0, 0.0),
        (-1.0, -1.0),
        (1.0, -1.0),
        (-1.0, 1.0),
        (1.0, 1.0),
    ] {
        let at = uv + DVec2::new(offset.0, offset.1) * step;
        for pick in [Pick::Lowest, Pick::Highest] {
            let (addressing, channel) = (map.map.addressing, map.channel);
            let v = sample_channel(chain, at, addressing, Some(footprint), pick, channel);
            low = low.min(v);
            high = high.max(v);
        }
    }
    (low, high)
}
