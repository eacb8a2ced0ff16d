//! A 3 × 5 pixel font for the heatmap legend's labels.

/// Rows of a glyph, top first; bit 2 is the left column.
fn glyph(c: char) -> [u8; 5] {
    match c {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '+' => [0, 2, 7, 2, 0],
        '>' => [4, 2, 1, 2, 4],
        '=' => [0, 7, 0, 7, 0],
        'x' => [0, 5, 2, 5, 0],
        _ => [0; 5],
    }
}

/// Draws `text` with its top-left corner at (x, y), each font pixel `scale` pixels wide.
pub(crate) fn draw(
    image: &mut crate::Rgba8Image,
    text: &str,
    x: u32,
    y: u32,
    scale: u32,
    rgba: [u8; 4],
) {
    for (n, c) in text.chars().enumerate() {
        let left = x + n as u32 * 4 * scale;
        for (row, bits) in glyph(c).iter().enumerate() {
            for column in 0..3 {
                if bits & (4 >> column) != 0 {
                    for dy in 0..scale {
                        for dx in 0..scale {
                            image.set(
                                left + column * scale + dx,
                                y + row as u32 * scale + dy,
                                rgba,
                            );
                        }
                    }
                }
            }
        }
    }
}
