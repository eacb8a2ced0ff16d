use crate::{Comparison, Rgba8Image, font};

/// The colour for a difference of `levels` (0 black … 8 or more red).
fn palette(levels: u8) -> [u8; 4] {
    const RAMP: [[u8; 3]; 9] = [
        [0, 0, 0],
        [40, 40, 160],
        [0, 140, 200],
        [0, 180, 90],
        [150, 200, 0],
        [240, 220, 0],
        [250, 150, 0],
        [240, 70, 0],
        [220, 0, 0],
    ];
    let [r, g, b] = RAMP[usize::from(levels.min(8))];
    [r, g, b, 255]
}

/// The legend strip's height in pixels.
const LEGEND: u32 = 24;

/// A heatmap of `comparison.per_pixel` (`width` × `height`), excluded pixels grey, with a
/// legend strip below: one swatch per level 0 … 8+ with its number.
pub fn heatmap(comparison: &Comparison, include: &[bool], width: u32, height: u32) -> Rgba8Image {
    let mut image = Rgba8Image::filled(width, height + LEGEND, [255, 255, 255, 255]);
    for y in 0..height {
        for x in 0..width {
            let i = (y * width + x) as usize;
            let colour = if include[i] {
                palette(comparison.per_pixel[i])
            } else {
                [96, 96, 96, 255]
            };
            image.set(x, y, colour);
        }
    }
    let swatch = (width / 9).max(8);
    for level in 0..9u8 {
        let left = u32::from(level) * swatch;
        for y in height + 2..height + LEGEND - 2 {
            for x in left + 1..left + swatch - 1 {
                image.set(x, y, palette(level));
            }
        }
        let label = if level == 8 {
            "8+".to_string()
        } else {
            level.to_string()
        };
        let ink = if level == 0 {
            [255, 255, 255, 255]
        } else {
            [0, 0, 0, 255]
        };
        font::draw(&mut image, &label, left + 3, height + 7, 2, ink);
    }
    image
}
