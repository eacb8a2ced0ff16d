//! Comparing an image from a host that rasterizes with its own precision (a browser's
//! WebGL2) with the reference, where no primitive ids say which triangle a pixel shows.

use phongc_image::Comparison;
use phongc_reference::Frame;

/// How far `image` (RGBA8 rows from the top) is from `frame`, pixel by pixel over
/// `include`, allowing each pixel to be any point of its 3 × 3 neighbourhood, and up to
/// `forgiven_darkening` levels darker (what a light list may leave out).
///
/// A rasterizer snaps vertices to its own sub-pixel grid (Vulkan lets it be as coarse as
/// 1/16 of a pixel) and interpolates with its own plane equations, so where the reference
/// evaluates at a pixel's centre, a host may evaluate a nearby point: at an edge between
/// two flat triangles, or on a highlight's steep slope, the colour moves by many levels
/// for a fraction of a pixel. Within one pixel of the centre, the colour the host draws
/// lies between the reference's colours at the neighbouring centres (where the scene is
/// monotone across a pixel, as its lighting is at these sizes), and quantizing keeps that
/// order; so the distance from a pixel's value to the range of its same-object
/// neighbours' values is one level of f32 rounding at most, and that is what is returned
/// as each pixel's difference.
pub fn neighbourhood_comparison(
    frame: &Frame,
    image: &[u8],
    include: &[bool],
    forgiven_darkening: u8,
) -> Comparison {
    let reference = crate::frame_rgba8(frame);
    let (w, h) = (frame.width as i64, frame.height as i64);
    phongc_image::compare_by(include, |i, c| {
        let (x, y) = (i as i64 % w, i as i64 / w);
        let object = frame.object[i];
        let (mut lo, mut hi) = (u8::MAX, u8::MIN);
        for (nx, ny) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (x + dx, y + dy))) {
            let n = (ny * w + nx) as usize;
            if nx >= 0 && ny >= 0 && nx < w && ny < h && frame.object[n] == object {
                lo = lo.min(reference.data[4 * n + c]);
                hi = hi.max(reference.data[4 * n + c]);
            }
        }
        let value = image[4 * i + c];
        // Darker than the neighbourhood by the forgiven levels (a light list's budget,
        // `crate::forgiven_darkening`) is as good as within it.
        (lo.saturating_sub(value).saturating_sub(forgiven_darkening)).max(value.saturating_sub(hi))
    })
}
