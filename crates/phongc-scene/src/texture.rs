//! Texture images, decoded once from PNG into the texels both renderers sample.
//!
//! The sampling rule both renderers follow (WebGPU's, with these sampler settings):
//! bilinear filtering, `repeat` addressing, one mip level. A UV (u, v) addresses the
//! texel grid at (u · width − ½, v · height − ½); the four nearest texel centres are
//! blended with the fractional parts as weights, each index wrapped modulo the size.
//! Texels are linear values (`Rgba8Unorm`, no sRGB decoding), like the output.

use std::path::{Path, PathBuf};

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
    /// The file is not a PNG this decoder reads.
    #[error("{}: not a readable PNG: {message}", path.display())]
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

/// Decodes a PNG of any colour type and bit depth into RGBA8.
pub fn load_texture(path: &Path) -> Result<Texture, TextureError> {
    let file = std::fs::File::open(path).map_err(|source| TextureError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let decode = |e: png::DecodingError| TextureError::Decode {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(decode)?;
    let (width, height) = (reader.info().width, reader.info().height);
    if width > MAX_TEXTURE_SIZE || height > MAX_TEXTURE_SIZE {
        return Err(TextureError::TooLarge {
            path: path.to_path_buf(),
            width,
            height,
        });
    }
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| TextureError::Decode {
            path: path.to_path_buf(),
            message: "the image is too large to decode".into(),
        })?;
    let mut buffer = vec![0; size];
    let frame = reader.next_frame(&mut buffer).map_err(decode)?;
    let bytes = &buffer[..frame.buffer_size()];
    let texels = match frame.color_type {
        png::ColorType::Rgba => bytes
            .chunks_exact(4)
            .map(|t| [t[0], t[1], t[2], t[3]])
            .collect(),
        png::ColorType::Rgb => bytes
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2], 255])
            .collect(),
        png::ColorType::GrayscaleAlpha => bytes
            .chunks_exact(2)
            .map(|t| [t[0], t[0], t[0], t[1]])
            .collect(),
        png::ColorType::Grayscale => bytes.iter().map(|&g| [g, g, g, 255]).collect(),
        // EXPAND turns palettes into RGB(A).
        png::ColorType::Indexed => {
            return Err(TextureError::Decode {
                path: path.to_path_buf(),
                message: "palette image not expanded".into(),
            });
        }
    };
    Ok(Texture {
        width,
        height,
        texels,
    })
}
