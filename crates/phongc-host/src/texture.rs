//! Texture images as a host uploads them: RGBA8 texels and the full mip chain that
//! phongc's renderers, its CPU reference and its generated bindings all assume.

/// An RGBA8 image, rows from the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Texture {
    /// Width in texels, ≥ 1.
    pub width: u32,
    /// Height in texels, ≥ 1.
    pub height: u32,
    /// `width × height` texels, row by row.
    pub texels: Vec<[u8; 4]>,
}

/// How a texture's channels encode their values, which decides how its mip levels are
/// averaged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Encoding {
    /// A colour map: RGB are sRGB-encoded (IEC 61966-2-1), alpha is linear.
    Srgb,
    /// A data map (normal, height, shininess, alpha): every channel is linear.
    Linear,
}

/// The number of levels of a full mip chain of a `width` × `height` image: down to 1 × 1.
pub fn mip_level_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// `texture`'s full mip chain, level 0 (a copy of it) first: each level is half the one
/// above, rounded down (at least 1), and each of its texels the mean of the 2 × 2 texels
/// above it (the last row or column of an odd size is not read), averaged in linear
/// light for an [`Encoding::Srgb`] map and rounded to the nearest 8-bit value.
///
/// Both renderers sample these levels, as they sample the same decoded image: the chain
/// is input data, generated once at load.
pub fn mip_chain(texture: &Texture, encoding: Encoding) -> Vec<Texture> {
    let decode: [f32; 256] = std::array::from_fn(|v| match encoding {
        Encoding::Srgb => srgb_to_linear(f64::from(v as u8) / 255.0) as f32,
        Encoding::Linear => v as f32 / 255.0,
    });
    let (boundaries, step_codes) = &*SRGB_CODES;
    let quantize = |mean: f32, linear: bool| {
        if linear {
            return (mean * 255.0).round().clamp(0.0, 255.0) as u8;
        }
        let code = step_codes[((mean * STEPS as f32) as usize).min(STEPS - 1)];
        match boundaries.get(usize::from(code)) {
            Some(&next) if mean >= next => code + 1,
            _ => code,
        }
    };
    let unit: [f32; 256] = std::array::from_fn(|v| v as f32 / 255.0);
    let colour = if encoding == Encoding::Srgb {
        &decode
    } else {
        &unit
    };
    let srgb = encoding == Encoding::Srgb;
    let mut levels = vec![texture.clone()];
    while let Some(above) = levels.last()
        && (above.width > 1 || above.height > 1)
    {
        let (width, height) = ((above.width / 2).max(1), (above.height / 2).max(1));
        let row = |y: u32| {
            let y = y.min(above.height - 1) as usize;
            let w = above.width as usize;
            &above.texels[y * w..(y + 1) * w]
        };
        let mut texels = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            let (top, bottom) = (row(2 * y), row(2 * y + 1));
            for x in 0..width as usize {
                let (left, right) = (2 * x, (2 * x + 1).min(above.width as usize - 1));
                let quad = [top[left], top[right], bottom[left], bottom[right]];
                let mean = |table: &[f32; 256], k: usize| {
                    quad.iter().map(|t| table[usize::from(t[k])]).sum::<f32>() / 4.0
                };
                let mut texel = [0u8; 4];
                for (k, out) in texel.iter_mut().enumerate().take(3) {
                    *out = quantize(mean(colour, k), !srgb);
                }
                texel[3] = quantize(mean(&unit, 3), true);
                texels.push(texel);
            }
        }
        levels.push(Texture {
            width,
            height,
            texels,
        });
    }
    levels
}

/// A data map's texels as a host uploads them: each channel c as the half float nearest
/// c / 255, RGBA, for an `Rgba16Float` texture. A normal map is uploaded so, not as
/// `Rgba8Unorm`: a device may filter an 8-bit texture in 8-bit arithmetic (lavapipe does),
/// rounding each filtered normal to a level, which moves a highlight by several levels.
pub fn half_float_texels(texture: &Texture) -> Vec<u16> {
    texture
        .texels
        .iter()
        .flatten()
        .map(|&c| half::f16::from_f32(f32::from(c) / 255.0).to_bits())
        .collect()
}

/// One mip level as a host copies it into a GPU texture (wgpu's `Queue::write_texture`,
/// `glTexImage2D`): rows from the top, tightly packed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UploadLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Bytes per row: 4 per texel for RGBA8, 8 for half floats.
    pub bytes_per_row: u32,
    /// The texels.
    pub bytes: Vec<u8>,
}

/// `texture`'s full mip chain ([`mip_chain`]) as phongc's shaders expect it uploaded: a
/// colour map ([`Encoding::Srgb`]) as sRGB-encoded RGBA8 (`rgba8unorm-srgb`), a data map
/// ([`Encoding::Linear`]) as RGBA half floats ([`half_float_texels`], `rgba16float`).
pub fn upload_levels(texture: &Texture, encoding: Encoding) -> Vec<UploadLevel> {
    mip_chain(texture, encoding)
        .iter()
        .map(|level| {
            let (bytes, texel_bytes) = match encoding {
                Encoding::Srgb => (level.texels.iter().flatten().copied().collect(), 4),
                Encoding::Linear => (
                    half_float_texels(level)
                        .iter()
                        .flat_map(|h| h.to_le_bytes())
                        .collect(),
                    8,
                ),
            };
            UploadLevel {
                width: level.width,
                height: level.height,
                bytes_per_row: texel_bytes * level.width,
                bytes,
            }
        })
        .collect()
}

/// The steps of [0, 1] [`SRGB_CODES`] divides linear light into.
const STEPS: usize = 1 << 16;

/// The linear value from which each 8-bit sRGB code rounds up to the next, and the code at
/// the start of each of [`STEPS`] equal steps of [0, 1]: a mean's code is its step's, or
/// the next where a boundary falls in the step (the boundaries are further apart than a
/// step). The nearest code, without a power per texel.
static SRGB_CODES: std::sync::LazyLock<([f32; 255], Vec<u8>)> = std::sync::LazyLock::new(|| {
    let boundaries: [f32; 255] =
        std::array::from_fn(|k| srgb_to_linear((k as f64 + 0.5) / 255.0) as f32);
    let step_codes = (0..STEPS)
        .map(|i| boundaries.partition_point(|&b| b <= i as f32 / STEPS as f32) as u8)
        .collect();
    (boundaries, step_codes)
});

/// IEC 61966-2-1's decoding of an sRGB-encoded value in [0, 1] (the transfer function
/// Vulkan's `_SRGB` formats decode with): how the mip chain and the CPU reference read a
/// colour map's texels.
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod mip_tests {
    use super::*;

    fn flat(width: u32, height: u32, texel: [u8; 4]) -> Texture {
        Texture {
            width,
            height,
            texels: vec![texel; (width * height) as usize],
        }
    }

    #[test]
    fn a_chain_halves_down_to_one_texel() {
        let chain = mip_chain(&flat(12, 5, [10, 20, 30, 40]), Encoding::Srgb);
        let sizes: Vec<_> = chain.iter().map(|t| (t.width, t.height)).collect();
        assert_eq!(sizes, [(12, 5), (6, 2), (3, 1), (1, 1)]);
        assert_eq!(chain.len() as u32, mip_level_count(12, 5));
        // A uniform image stays itself at every level: decode and encode round-trip.
        for level in &chain {
            assert!(level.texels.iter().all(|&t| t == [10, 20, 30, 40]));
        }
    }

    #[test]
    fn every_mean_is_encoded_as_the_nearest_srgb_code() {
        // Every pair of codes side by side in one row: level 1 holds the mean of each pair.
        let pairs: Vec<[u8; 2]> = (0..=255u8)
            .flat_map(|a| (0..=255u8).step_by(3).map(move |b| [a, b]))
            .collect();
        let texture = Texture {
            width: 2 * pairs.len() as u32,
            height: 1,
            texels: pairs.iter().flatten().map(|&c| [c; 4]).collect(),
        };
        let level = &mip_chain(&texture, Encoding::Srgb)[1];
        let decode = |c: u8| srgb_to_linear(f64::from(c) / 255.0) as f32;
        for (pair, texel) in pairs.iter().zip(&level.texels) {
            let mean = f64::from((decode(pair[0]) + decode(pair[1])) / 2.0);
            let encoded = 255.0
                * if mean <= 0.003_130_8 {
                    12.92 * mean
                } else {
                    1.055 * mean.powf(1.0 / 2.4) - 0.055
                };
            // The nearest code; either one at a tie (within f32's rounding of the mean).
            let nearest = encoded.round() as u8;
            let tie = (encoded.fract() - 0.5).abs() < 1e-3;
            assert!(
                texel[0] == nearest || (tie && texel[0].abs_diff(nearest) == 1),
                "{pair:?}: {} for {encoded}",
                texel[0]
            );
        }
    }

    #[test]
    fn srgb_maps_average_in_linear_light_and_data_maps_do_not() {
        // Black and white halves: their mean light is 0.5 linear, 188 encoded; a data
        // map's mean is 128 (127.5 rounded half away).
        let mut t = flat(2, 1, [0; 4]);
        t.texels[1] = [255; 4];
        assert_eq!(
            mip_chain(&t, Encoding::Srgb)[1].texels,
            [[188, 188, 188, 128]]
        );
        assert_eq!(mip_chain(&t, Encoding::Linear)[1].texels, [[128; 4]]);
    }
}
