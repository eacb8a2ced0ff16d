//! Images for phongc: 8-bit RGBA buffers, PNG encoding, the GPU-against-CPU comparison
//! (in 8-bit levels) and a heatmap of the differences with a legend.

#![warn(missing_docs)]

mod compare;
mod font;
mod heatmap;

pub use compare::{Comparison, compare, compare_by};
pub use heatmap::heatmap;

/// An 8-bit RGBA image, rows from the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rgba8Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub data: Vec<u8>,
}

impl Rgba8Image {
    /// A `width` × `height` image filled with `rgba`.
    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Self {
        Rgba8Image {
            width,
            height,
            data: rgba.repeat((width * height) as usize),
        }
    }

    /// Sets pixel (x, y); outside the image it does nothing.
    pub fn set(&mut self, x: u32, y: u32, rgba: [u8; 4]) {
        if x < self.width && y < self.height {
            let i = ((y * self.width + x) * 4) as usize;
            self.data[i..i + 4].copy_from_slice(&rgba);
        }
    }

    /// The image as a PNG file (8-bit RGBA, no colour-space conversion).
    pub fn to_png(&self) -> Result<Vec<u8>, ImageError> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, self.width, self.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(ImageError::Png)?;
        writer
            .write_image_data(&self.data)
            .map_err(ImageError::Png)?;
        writer.finish().map_err(ImageError::Png)?;
        Ok(out)
    }
}

/// A linear [0, 1] value as an 8-bit UNORM level: round to nearest, as Vulkan converts
/// floats for a UNORM render target.
pub fn quantize(value: f64) -> u8 {
    (value.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Why an image could not be encoded.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Png(#[source] png::EncodingError),
}
