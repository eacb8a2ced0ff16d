//! Texture sampling as the GPU's sampler is configured (`phongc_scene::texture` states the
//! rule), written from Vulkan's texel filtering rules, in f64: each texel decoded from
//! sRGB to linear before it is filtered; bilinear within a level, repeating or clamped to
//! the edge; trilinear between the levels of the mip chain both renderers upload.
//!
//! The level of detail is Vulkan's: λ = log₂ ρ, ρ = max(ρx, ρy), ρx = |∂(u·w, v·h)/∂x|,
//! the derivatives being differences over the pixel's 2 × 2 quad. Vulkan lets a device take
//! them from either row (or column) of the quad, and rounds λ to its
//! `mipmapPrecisionBits`; the reference takes each of those choices, so a pixel's texel is
//! known to lie between two bounds ([`Pick::Lowest`], [`Pick::Highest`]). Vulkan also
//! lets a device approximate each ρ by anything between the larger of its two components
//! and their sum; the reference takes the length itself, as lavapipe and Mesa's GL do
//! (both match it within a level): allowing the whole range would leave half the pixels
//! of a minified map undecided.

use glam::{DVec2, DVec3, DVec4};
use phongc_check::program::Output;
use phongc_check::{Addressing, Channel, Coefficient, Scene};
use phongc_scene::{Encoding, MeshData, Texture, TextureError, load_texture, mip_chain};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// How far a device may round λ: Vulkan's smallest `mipmapPrecisionBits` (4) leaves the
/// blend between two levels in steps of 1/16, so up to half a step off.
const LOD_ROUNDING: f64 = 1.0 / 32.0;

/// A texture's mip chain, level 0 first, and how its texels are encoded.
#[derive(Clone, Debug)]
pub struct Chain {
    /// The levels.
    pub levels: Vec<Texture>,
    /// sRGB (a colour map) or linear (a normal map).
    pub encoding: Encoding,
}

/// The decoded textures a scene's materials name, by path and encoding, each with its mip
/// chain.
#[derive(Clone, Debug, Default)]
pub struct Textures {
    by_path: HashMap<(PathBuf, Encoding), Chain>,
    /// How the scene's colour maps are read.
    colour: Option<Encoding>,
}

/// How a colour map's texels are read under a scene's `output` (docs/language.md,
/// "Colour"): decoded from sRGB for `srgb`, as stored for `linear`. The reference's own
/// statement of the rule; data maps are linear under both.
pub fn colour_encoding(output: Output) -> Encoding {
    match output {
        Output::Srgb => Encoding::Srgb,
        Output::Linear => Encoding::Linear,
    }
}

impl Textures {
    /// Loads every texture `scene`'s objects use.
    pub fn for_scene(scene: &Scene) -> Result<Self, TextureError> {
        let colour = colour_encoding(scene.output);
        let mut textures = Textures {
            colour: Some(colour),
            ..Textures::default()
        };
        for object in &scene.objects {
            let colour_maps = object
                .materials()
                .flat_map(|m| m.coefficients())
                .filter_map(|c| match c {
                    Coefficient::Texture { path, .. } => Some((&**path, colour)),
                    _ => None,
                });
            let data_maps = object
                .materials()
                .flat_map(|m| m.data_maps())
                .map(|n| (&*n.path, Encoding::Linear));
            for (path, encoding) in colour_maps.chain(data_maps) {
                if let std::collections::hash_map::Entry::Vacant(slot) =
                    textures.by_path.entry((path.to_path_buf(), encoding))
                {
                    let levels = mip_chain(&load_texture(path)?, encoding);
                    slot.insert(Chain { levels, encoding });
                }
            }
        }
        Ok(textures)
    }

    /// The mip chain of the texture at `path` read as `encoding` says, if loaded.
    pub fn get(&self, path: &Path, encoding: Encoding) -> Option<&Chain> {
        self.by_path.get(&(path.to_path_buf(), encoding))
    }

    /// The mip chain of the colour map at `path`, read as its scene's output says.
    pub fn colour(&self, path: &Path) -> Option<&Chain> {
        self.get(path, self.colour?)
    }
}

/// The UV of a fragment's 2 × 2 quad, at its four pixel centres (top left, top right,
/// bottom left, bottom right), the triangle's plane extended past its edges as the GPU's
/// helper invocations extend it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// The UVs, row by row.
    pub quad: [DVec2; 4],
}

/// The UV of triangle `triangle` of `mesh` at `weights`, and over the 2 × 2 quad at
/// `quad_weights` (perspective-correct weights of its three vertices, in index order).
pub fn uv_of(
    mesh: &MeshData,
    triangle: u32,
    weights: DVec3,
    quad_weights: &[DVec3; 4],
) -> (DVec2, Footprint) {
    let t = triangle as usize;
    let tri = [0, 1, 2].map(|k| mesh.indices[3 * t + k] as usize);
    let uv = |i: usize| glam::Vec2::from(mesh.uvs[tri[i]]).as_dvec2();
    let at = |w: DVec3| w.x * uv(0) + w.y * uv(1) + w.z * uv(2);
    (
        at(weights),
        Footprint {
            quad: quad_weights.map(at),
        },
    )
}

impl Footprint {
    /// The λ of a `size`-texel level 0 for each choice of derivative rows and columns:
    /// the smallest and the largest.
    fn lod_range(&self, size: DVec2) -> Option<(f64, f64)> {
        let q = self.quad.map(|uv| uv * size);
        let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
        for dx in [q[1] - q[0], q[3] - q[2]] {
            for dy in [q[2] - q[0], q[3] - q[1]] {
                let lod = dx.length().max(dy.length()).log2();
                low = low.min(lod);
                high = high.max(lod);
            }
        }
        // NaN compares false: a footprint with no finite LOD has no range.
        (low <= high).then_some((low, high))
    }
}

/// Which texel a sample gives, of those the LOD rules allow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// At the middle of the allowed λ: the reference's image.
    Middle,
    /// The lowest value each channel takes over the allowed λ.
    Lowest,
    /// The highest.
    Highest,
}

/// An 8-bit sRGB-encoded value as linear light: the host's decoding, which its mip chain
/// (the texels this samples) was averaged with. Not a witness's own copy: the reference
/// samples the host's chain, so the two must decode alike.
fn srgb_to_linear(encoded: u8) -> f64 {
    phongc_scene::texture::srgb_to_linear(f64::from(encoded) / 255.0)
}

fn texel(texture: &Texture, x: i64, y: i64, addressing: Addressing, encoding: Encoding) -> DVec4 {
    let (w, h) = (i64::from(texture.width), i64::from(texture.height));
    let (x, y) = match addressing {
        Addressing::Repeat => (x.rem_euclid(w), y.rem_euclid(h)),
        Addressing::ClampToEdge => (x.clamp(0, w - 1), y.clamp(0, h - 1)),
    };
    let [r, g, b, a] = texture.texels[(y * w + x) as usize];
    // A data map is uploaded as half floats (`half_float_texels`): its texels are those.
    let decode = |c: u8| match encoding {
        Encoding::Srgb => srgb_to_linear(c),
        Encoding::Linear => f64::from(half::f16::from_f32(f32::from(c) / 255.0).to_f32()),
    };
    // Alpha is linear in either encoding.
    let alpha = match encoding {
        Encoding::Srgb => f64::from(a) / 255.0,
        Encoding::Linear => decode(a),
    };
    DVec4::new(decode(r), decode(g), decode(b), alpha)
}

/// The RGB of one level at `uv`, bilinear, outside [0, 1] repeating or clamped to the
/// edge texels; black for a UV that is not finite.
pub fn sample(texture: &Texture, uv: DVec2, addressing: Addressing, encoding: Encoding) -> DVec3 {
    sample_rgba(texture, uv, addressing, encoding).truncate()
}

/// [`sample`] with the alpha.
fn sample_rgba(texture: &Texture, uv: DVec2, addressing: Addressing, encoding: Encoding) -> DVec4 {
    if !uv.is_finite() {
        return DVec4::ZERO;
    }
    let size = DVec2::new(f64::from(texture.width), f64::from(texture.height));
    let at = match addressing {
        // Repeat first, so huge coordinates keep their fraction.
        Addressing::Repeat => uv - uv.floor(),
        // Past the edge every texel index clamps to it: a bounded UV changes nothing.
        Addressing::ClampToEdge => uv.clamp(DVec2::splat(-1.0), DVec2::splat(2.0)),
    } * size
        - 0.5;
    let base = at.floor();
    let t = at - base;
    let (x, y) = (base.x as i64, base.y as i64);
    let at = |x, y| texel(texture, x, y, addressing, encoding);
    let top = at(x, y).lerp(at(x + 1, y), t.x);
    let bottom = at(x, y + 1).lerp(at(x + 1, y + 1), t.x);
    top.lerp(bottom, t.y)
}

/// The chain sampled at level of detail `lod`: level 0 at or below 0 (magnified, or a
/// vertex stage's explicit level 0), else the two levels around it blended by its fraction.
fn trilinear(chain: &Chain, uv: DVec2, addressing: Addressing, lod: f64) -> DVec4 {
    let lod = sampled_level(chain, lod);
    let lower = lod.floor();
    let fraction = lod - lower;
    let level = |l: f64| sample_rgba(&chain.levels[l as usize], uv, addressing, chain.encoding);
    if fraction == 0.0 {
        level(lower)
    } else {
        level(lower).lerp(level(lower + 1.0), fraction)
    }
}

/// The level the chain is sampled at for level of detail `lod`: `lod` clamped to the
/// chain's levels; levels ⌊l⌋ and ⌊l⌋ + 1 are blended by its fraction (one level where it
/// is whole).
pub fn sampled_level(chain: &Chain, lod: f64) -> f64 {
    let last = (chain.levels.len() - 1) as f64;
    lod.clamp(0.0, last)
}

/// What a probe reports of a sample of `chain` (none: the texture is missing) over
/// `footprint` at `Pick::Middle`, the reference's own pick: the level of detail λ it
/// takes (the middle of what the pixel's quad allows; 0 in a vertex stage), and the level
/// sampled ([`sampled_level`]).
pub fn reported_lod(chain: Option<&Chain>, footprint: Option<&Footprint>) -> (f64, f64) {
    chain.map_or((0.0, 0.0), |chain| {
        let lod = lod_candidates(chain, footprint)[0];
        (lod, sampled_level(chain, lod))
    })
}

/// The RGB of `chain` at `uv` and level of detail `lod` (clamped to the chain).
pub fn sample_at_lod(chain: &Chain, uv: DVec2, addressing: Addressing, lod: f64) -> DVec3 {
    trilinear(chain, uv, addressing, lod).truncate()
}

/// Channel `channel` of `chain` at `uv` and level of detail `lod`: what a height map
/// holds there.
pub fn sample_channel_at_lod(
    chain: &Chain,
    uv: DVec2,
    addressing: Addressing,
    lod: f64,
    channel: Channel,
) -> f64 {
    channel_of(trilinear(chain, uv, addressing, lod), channel)
}

/// Rec. 709's luminance weights of R, G and B (MTL's `-imfchan l`, as the language's
/// `luminance` is specified in docs/language.md).
const LUMINANCE: DVec3 = DVec3::new(0.2126, 0.7152, 0.0722);

/// The number a scalar map reads from a filtered texel. Filtering is linear, so the
/// luminance of the filtered texel is the filtered luminance.
fn channel_of(rgba: DVec4, channel: Channel) -> f64 {
    match channel {
        Channel::Red => rgba.x,
        Channel::Green => rgba.y,
        Channel::Blue => rgba.z,
        Channel::Alpha => rgba.w,
        Channel::Luminance => rgba.truncate().dot(LUMINANCE),
    }
}

/// The levels of detail at which a map whose effect is not monotone in its texels (a
/// normal map) is tried, the middle of the allowed λ first: then the two ends, the
/// integers between (where the texel's slope changes) and the midpoints of the pieces.
/// Only the middle where there is no footprint or nothing to choose.
pub fn lod_candidates(chain: &Chain, footprint: Option<&Footprint>) -> Vec<f64> {
    let Some(base) = chain.levels.first() else {
        return vec![0.0];
    };
    let size = DVec2::new(f64::from(base.width), f64::from(base.height));
    let last = (chain.levels.len() - 1) as f64;
    let Some((low, high)) = footprint.and_then(|f| f.lod_range(size)) else {
        return vec![0.0];
    };
    let (low, high) = (low - LOD_ROUNDING, high + LOD_ROUNDING);
    let middle = 0.5 * (low + high);
    let (low, high) = (low.clamp(0.0, last), high.clamp(0.0, last));
    let mut corners = vec![low];
    corners.extend((low.ceil() as usize..=high.floor() as usize).map(|l| l as f64));
    corners.push(high);
    let midpoints: Vec<f64> = corners.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let mut out = vec![middle];
    out.extend(corners);
    out.extend(midpoints);
    out
}

/// The RGB of `chain` at `uv`: from level 0 where there is no footprint (a vertex
/// stage), else trilinearly at the λ `pick` chooses of those `footprint` allows.
pub fn sample_mipmapped(
    chain: &Chain,
    uv: DVec2,
    addressing: Addressing,
    footprint: Option<&Footprint>,
    pick: Pick,
) -> DVec3 {
    sample_mipmapped_rgba(chain, uv, addressing, footprint, pick).truncate()
}

/// Channel `channel` of `chain` at `uv`, as [`sample_mipmapped`] samples the colour:
/// what a scalar map (opacity, shininess) reads.
pub fn sample_channel(
    chain: &Chain,
    uv: DVec2,
    addressing: Addressing,
    footprint: Option<&Footprint>,
    pick: Pick,
    channel: Channel,
) -> f64 {
    channel_of(
        sample_mipmapped_rgba(chain, uv, addressing, footprint, pick),
        channel,
    )
}

fn sample_mipmapped_rgba(
    chain: &Chain,
    uv: DVec2,
    addressing: Addressing,
    footprint: Option<&Footprint>,
    pick: Pick,
) -> DVec4 {
    let Some(base) = chain.levels.first() else {
        return DVec4::ZERO;
    };
    let size = DVec2::new(f64::from(base.width), f64::from(base.height));
    let Some((low, high)) = footprint.and_then(|f| f.lod_range(size)) else {
        return trilinear(chain, uv, addressing, 0.0);
    };
    let (low, high) = (low - LOD_ROUNDING, high + LOD_ROUNDING);
    match pick {
        Pick::Middle => trilinear(chain, uv, addressing, 0.5 * (low + high)),
        Pick::Lowest | Pick::Highest => {
            // The texel is piecewise linear in λ, with corners at the integers: its
            // extremes over [low, high] are at the ends or at an integer between.
            let last = (chain.levels.len() - 1) as f64;
            let (low, high) = (low.clamp(0.0, last), high.clamp(0.0, last));
            let integers = (low.ceil() as usize..=high.floor() as usize).map(|l| l as f64);
            let values = [low, high]
                .into_iter()
                .chain(integers)
                .map(|lod| trilinear(chain, uv, addressing, lod));
            let fold = if pick == Pick::Lowest {
                DVec4::min
            } else {
                DVec4::max
            };
            values.reduce(fold).unwrap_or(DVec4::ZERO)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `size` × `size` checkerboard of single black and white texels.
    fn checkerboard(size: u32) -> Chain {
        let texels = (0..size * size)
            .map(|i| {
                let white = (i % size + i / size).is_multiple_of(2);
                [if white { 255 } else { 0 }; 4]
            })
            .collect();
        let texture = Texture {
            width: size,
            height: size,
            texels,
        };
        Chain {
            levels: mip_chain(&texture, Encoding::Srgb),
            encoding: Encoding::Srgb,
        }
    }

    /// A quad whose UV steps by `step` per pixel in x and y.
    fn quad(step: f64) -> Footprint {
        let uv = DVec2::splat(0.25);
        Footprint {
            quad: [
                uv,
                uv + DVec2::new(step, 0.0),
                uv + DVec2::new(0.0, step),
                uv + DVec2::splat(step),
            ],
        }
    }

    #[test]
    fn the_level_of_detail_is_log2_of_the_texels_a_pixel_steps() {
        // 4 texels of a 64-texel side per pixel: λ = 2 whichever row or column.
        let (low, high) = quad(4.0 / 64.0).lod_range(DVec2::splat(64.0)).unwrap();
        assert!((low - 2.0).abs() < 1e-12 && (high - 2.0).abs() < 1e-12);
        // A quad stretched more along x than y takes the larger: 8 texels, λ = 3.
        let mut f = quad(2.0 / 64.0);
        f.quad[1].x += 6.0 / 64.0;
        f.quad[3].x += 6.0 / 64.0;
        let (_, high) = f.lod_range(DVec2::splat(64.0)).unwrap();
        assert!((high - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_minified_checkerboard_is_its_mean_and_a_magnified_one_its_texels() {
        let chain = checkerboard(64);
        let grey = 0.5; // the mean light of black and white texels
        let uv = DVec2::splat(0.25 + 0.5 / 64.0); // a texel centre: a white texel
        let minified = sample_mipmapped(
            &chain,
            uv,
            Addressing::Repeat,
            Some(&quad(0.25)),
            Pick::Middle,
        );
        assert!(
            (minified - DVec3::splat(grey)).abs().max_element() < 0.01,
            "{minified}"
        );
        let magnified = sample_mipmapped(
            &chain,
            uv,
            Addressing::Repeat,
            Some(&quad(0.1 / 64.0)),
            Pick::Middle,
        );
        assert_eq!(magnified, DVec3::ONE);
        // The vertex stage (no footprint) reads level 0 too.
        assert_eq!(
            sample_mipmapped(&chain, uv, Addressing::Repeat, None, Pick::Middle),
            DVec3::ONE
        );
    }

    #[test]
    fn the_bounds_bracket_the_middle_and_meet_where_levels_agree() {
        let chain = checkerboard(64);
        let uv = DVec2::splat(0.25 + 0.5 / 64.0);
        // Between level 0 (white there) and level 1 (grey): the bounds differ.
        let f = quad(1.5 / 64.0);
        let pick = |pick| sample_mipmapped(&chain, uv, Addressing::Repeat, Some(&f), pick);
        let (low, middle, high) = (pick(Pick::Lowest), pick(Pick::Middle), pick(Pick::Highest));
        assert!(low.cmple(middle).all() && middle.cmple(high).all());
        assert!((high - low).max_element() > 0.01);
        // Past level 1 every level is the same grey: nothing to decide.
        let f = quad(8.0 / 64.0);
        let pick = |pick| sample_mipmapped(&chain, uv, Addressing::Repeat, Some(&f), pick);
        assert!((pick(Pick::Highest) - pick(Pick::Lowest)).max_element() < 1e-3);
    }
}
