//! Texture images as real assets ship them (PNG, JPEG, TGA, by their content), decoded
//! into RGBA8, bounded in size before any texel is decoded.

use std::path::{Path, PathBuf};

pub use phongc_host::texture::{Encoding, Texture, mip_chain, mip_level_count, srgb_to_linear};

/// Why a texture could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The file is not an image this decoder reads.
    #[error("{}: not a readable PNG, JPEG or TGA image: {message}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// The image is larger than phongc accepts.
    #[error("{}: {width}×{height} texels is over the {MAX_TEXTURE_SIZE}-texel limit per side", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
    },
}

/// The largest texture side accepted: WebGPU's guaranteed `maxTextureDimension2D`.
pub const MAX_TEXTURE_SIZE: u32 = 8192;

fn reader(
    path: &Path,
) -> Result<image::ImageReader<std::io::BufReader<std::fs::File>>, TextureError> {
    let io = |source| TextureError::Io {
        path: path.to_path_buf(),
        source,
    };
    image::ImageReader::open(path)
        .map_err(io)?
        .with_guessed_format()
        .map_err(io)
}

fn decode_error(path: &Path, e: impl std::fmt::Display) -> TextureError {
    TextureError::Decode {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The size of the image at `path`, read from its header alone; an error where it is not
/// an image phongc decodes, or is over [`MAX_TEXTURE_SIZE`].
pub fn texture_size(path: &Path) -> Result<(u32, u32), TextureError> {
    let (width, height) = reader(path)?
        .into_dimensions()
        .map_err(|e| decode_error(path, e))?;
    if width > MAX_TEXTURE_SIZE || height > MAX_TEXTURE_SIZE {
        return Err(TextureError::TooLarge {
            path: path.to_path_buf(),
            width,
            height,
        });
    }
    Ok((width, height))
}

/// Whether `texture` reads as a tangent-space normal map rather than a height map: three
/// channels that differ (not a grey image) whose mean is near (0.5, 0.5, 1), the colour
/// of an unperturbed normal. Blender's and LearnOpenGL's MTL files put normal maps under
/// `map_Bump`, which Bourke's specification reserves for height.
pub fn looks_like_normal_map(texture: &Texture) -> bool {
    colour_mean(texture).is_some_and(|mean| near(mean, [0.5, 0.5, 1.0]))
}

/// Whether `texture` reads as a tangent-space normal map stored sRGB-encoded, as an
/// exporter that treats every image as a colour writes it: its mean near (0.735, 0.735,
/// 1), an unperturbed normal's (0.5, 0.5, 1) encoded (LearnOpenGL's nanosuit's `_ddn`
/// maps, whose flat texels are (191, 191, 255)). Read linearly, as data maps are, every
/// normal it holds would lean some 35° towards the tangent and bitangent.
pub fn looks_like_srgb_encoded_normal_map(texture: &Texture) -> bool {
    // sRGB's encoding of 0.5: 1.055 · 0.5^(1/2.4) − 0.055.
    let half = 1.055 * 0.5f64.powf(1.0 / 2.4) - 0.055;
    colour_mean(texture).is_some_and(|mean| near(mean, [half, half, 1.0]))
}

/// The mean of a texture's R, G and B in [0, 1]; `None` for a grey image (every texel's
/// three channels equal), which no normal map is.
fn colour_mean(texture: &Texture) -> Option<[f64; 3]> {
    let n = texture.texels.len().max(1) as f64;
    let mut mean = [0.0f64; 3];
    let mut grey = true;
    for t in &texture.texels {
        grey &= t[0] == t[1] && t[1] == t[2];
        for k in 0..3 {
            mean[k] += f64::from(t[k]) / 255.0 / n;
        }
    }
    (!grey).then_some(mean)
}

/// Whether each channel of `mean` is within 0.1 of `target`'s: the two means above are
/// 0.235 apart, so no image is both.
fn near(mean: [f64; 3], target: [f64; 3]) -> bool {
    (0..3).all(|k| (mean[k] - target[k]).abs() <= 0.1)
}

/// Decodes the PNG, JPEG or TGA at `path` (any colour type and bit depth) into RGBA8.
pub fn load_texture(path: &Path) -> Result<Texture, TextureError> {
    texture_size(path)?;
    let image = reader(path)?.decode().map_err(|e| decode_error(path, e))?;
    let rgba = image.into_rgba8();
    let (width, height) = rgba.dimensions();
    let texels = rgba
        .into_raw()
        .chunks_exact(4)
        .map(|t| [t[0], t[1], t[2], t[3]])
        .collect();
    Ok(Texture {
        width,
        height,
        texels,
    })
}
