//! A cut-out's alpha test as a host repeats it outside the generated shader: a pass that
//! draws the same triangles for another purpose (the renderers' primitive ids) must drop
//! the fragments the colour pass discards, or it reports surfaces nobody sees.

use crate::{Binding, Channel, LightingPlan, StageWiring, Varying, VaryingRef};

/// What decides whether a cut-out's fragment is kept: alpha = the face's constant times
/// the opacity map's channel (where there is one), kept where alpha ≥ `cutoff`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaTest<'a> {
    /// A front face's alpha.
    pub front: f32,
    /// A back face's.
    pub back: f32,
    /// The threshold.
    pub cutoff: f32,
    /// The opacity map, if any.
    pub map: Option<AlphaTestMap<'a>>,
}

/// Where a cut-out's opacity map comes from, in the shader's interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaTestMap<'a> {
    /// The texture binding.
    pub texture: &'a Binding,
    /// Its sampler's binding.
    pub sampler: &'a Binding,
    /// The varying that carries the UV it is sampled at.
    pub uv: &'a Varying,
    /// The channel that holds the opacity.
    pub channel: Channel,
}

impl LightingPlan {
    /// The varying an opacity map's UV reaches the fragment stage in: the UV argument's
    /// own per pixel, the one passed on for the maps per vertex.
    pub fn alpha_map_uv(&self) -> Option<VaryingRef> {
        let map = self.evaluation().alpha_map?;
        match &self.evaluation().stage {
            StageWiring::Fragment { arguments, .. } => Some(arguments[map.read.uv.index()].1),
            StageWiring::Vertex { uv, .. } => *uv,
        }
    }

    /// A cut-out shader's alpha test; `None` where no fragment is discarded.
    pub fn alpha_test(&self) -> Option<AlphaTest<'_>> {
        let alpha = self.equation.alpha?;
        let cutoff = alpha.cutoff?;
        let bindings = &self.interface().bindings;
        let map = match (self.evaluation().alpha_map, self.alpha_map_uv()) {
            (Some(read), Some(uv)) => Some(AlphaTestMap {
                texture: &bindings[read.read.texture.index()],
                sampler: &bindings[read.read.sampler.index()],
                uv: &self.interface().varyings[uv.index()],
                channel: read.channel,
            }),
            _ => None,
        };
        Some(AlphaTest {
            front: alpha.front,
            back: alpha.back,
            cutoff,
            map,
        })
    }
}
