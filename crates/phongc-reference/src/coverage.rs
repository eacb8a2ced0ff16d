//! Rasterization into a visibility buffer: for every pixel, the front-most triangle that
//! covers its centre and the perspective-correct barycentrics there.
//!
//! The rules are Vulkan's, as lavapipe applies them: vertices snapped to a grid of
//! 1/2⁸ pixel ([`SUBPIXEL_BITS`], llvmpipe's `FIXED_ORDER`), edge functions evaluated
//! exactly in integers at pixel centres, the top-left rule for centres exactly on an
//! edge, clockwise-on-screen front faces (counter-clockwise in NDC) with back faces and
//! zero-area triangles culled, depth interpolated linearly in screen space and tested
//! with `Less`, so that the first of two equal depths wins.
//!
//! Each pixel is also marked *fragile* where a perturbation of the vertices within f32
//! rounding (one snapping step, plus the f32 error of the vertex transform) could change
//! which triangle it shows: its centre lies within that distance of an edge of a
//! triangle that could be visible there, or two candidates' depths are within their f32
//! error of each other. Only fragile pixels may legitimately differ from the GPU's.
//!
//! A cut-out's fragments pass its alpha test ([`FragmentTest`]) before they take part
//! in the depth test, as a fragment shader's `discard` keeps them out of the depth
//! buffer; a pixel whose front-most fragment the test cannot decide is fragile too.

use crate::clip::{ClipVertex, GuardBand};
use glam::{DMat4, DVec3, DVec4};
use phongc_scene::MeshData;
use rayon::prelude::*;

/// The id of a pixel no triangle covers.
pub const BACKGROUND: u32 = u32::MAX;
/// Sub-pixel precision of snapped vertex positions, in bits.
pub const SUBPIXEL_BITS: u32 = 8;
const ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = ONE / 2;
/// How far beyond the viewport the guard band reaches, in pixels.
const GUARD_MARGIN: f64 = 4096.0;
/// f32's relative error in a vertex transform (two matrix products of four terms each
/// and the perspective division, fused or not), in units of 2⁻²⁴ of the largest term.
const TRANSFORM_ULPS: f64 = 16.0;
/// f32 depth error (interpolation and the division by w), 16 ULP of 1.
const DEPTH_SLACK: f64 = 16.0 / 16_777_216.0;
/// Rows per band; bands are rasterized in parallel.
const BAND_ROWS: usize = 8;

/// What each pixel of an image shows.
#[derive(Clone, Debug)]
pub struct Coverage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels: the rows covered, from `first_row`.
    pub height: u32,
    /// The image row of the coverage's first row (0 for a whole image).
    pub first_row: u32,
    /// The height of the image the rows are of.
    pub image_height: u32,
    /// The object index per pixel ([`BACKGROUND`] for none).
    pub object: Vec<u32>,
    /// The triangle of that object.
    pub triangle: Vec<u32>,
    /// Perspective-correct barycentric weights of the triangle's three vertices (in mesh
    /// index order) at the pixel centre.
    pub weights: Vec<DVec3>,
    /// The same triangle's weights at the centres of the pixel's 2 × 2 quad (top left, top
    /// right, bottom left, bottom right), its plane extended past the edges: what a GPU's
    /// derivatives (and so its texture level of detail) are computed from.
    pub quad_weights: Vec<[DVec3; 4]>,
    /// Whether the pixel's triangle is within rounding of being another (see the module
    /// documentation), or a cut-out's alpha test there is undecided.
    pub fragile: Vec<bool>,
    /// Whether the pixel's triangle is thinner than that rounding distance, so that its
    /// interpolated attributes are not defined to any accuracy (a zero-area triangle in
    /// f64 has some area in the GPU's f32). Such a pixel's shading cannot be compared.
    pub ill_conditioned: Vec<bool>,
    /// Whether the pixel's triangle is a back face (only a two-sided object draws them).
    pub back_facing: Vec<bool>,
    /// The depth there, in [0, 1] (1 where no triangle is).
    pub depth: Vec<f64>,
    /// How far the GPU's depth there may be from it (f32, and the vertices' rounding):
    /// two surfaces nearer than their slacks may be in either order.
    pub depth_slack: Vec<f64>,
}

impl Coverage {
    /// Pixel `p` alone, as a 1 × 1 coverage (its row is `first_row`'s: a fragment to
    /// evaluate again).
    pub(crate) fn pixel(&self, p: usize) -> Coverage {
        Coverage {
            width: 1,
            height: 1,
            first_row: self.first_row,
            image_height: self.image_height,
            object: vec![self.object[p]],
            triangle: vec![self.triangle[p]],
            weights: vec![self.weights[p]],
            quad_weights: vec![self.quad_weights[p]],
            fragile: vec![self.fragile[p]],
            ill_conditioned: vec![self.ill_conditioned[p]],
            back_facing: vec![self.back_facing[p]],
            depth: vec![self.depth[p]],
            depth_slack: vec![self.depth_slack[p]],
        }
    }
}

/// One object to rasterize: its triangles and object → clip matrix.
pub(crate) struct Drawable<'a> {
    pub mesh: &'a MeshData,
    pub object_to_clip: DMat4,
    /// The object's transform mirrors: its front faces turn the other way.
    pub mirrored: bool,
    /// Its back faces are drawn too (two-sided lighting), not culled.
    pub two_sided: bool,
    /// A cut-out's alpha test, which each of its fragments must pass to be drawn.
    pub alpha_test: Option<FragmentTest<'a>>,
}

/// A cut-out's alpha test, asked of each of its fragments that would be drawn.
pub(crate) type FragmentTest<'a> = &'a (dyn Fn(&Fragment) -> Kept + Sync);

/// One fragment of a triangle, as an alpha test sees it.
pub(crate) struct Fragment {
    /// The triangle (of the drawable's mesh).
    pub triangle: u32,
    /// Perspective-correct weights of its vertices at the pixel centre.
    pub weights: DVec3,
    /// The same at the centres of the pixel's 2 × 2 quad ([`Coverage::quad_weights`]).
    pub quad_weights: [DVec3; 4],
    /// Whether it is a back face.
    pub back: bool,
}

/// What an alpha test says of a fragment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kept {
    /// Drawn, whatever the device's rounding.
    Yes,
    /// Discarded, whatever the device's rounding.
    No,
    /// Its alpha is within the device's error of the cutoff: drawn here, and the pixel
    /// fragile if it shows it.
    Undecided,
}

/// How a setup's corners map to the original triangle's vertices.
enum Corners {
    /// Corner i is vertex `order[i]` (the triangle was only reordered).
    Reordered([u8; 3]),
    /// Corners cut by clipping, as barycentrics over the original vertices.
    Clipped(Box<[DVec3; 3]>),
}

impl Corners {
    fn weights(&self, b: [f64; 3]) -> DVec3 {
        match self {
            Corners::Reordered(order) => {
                let mut w = DVec3::ZERO;
                for i in 0..3 {
                    w[order[i] as usize] = b[i];
                }
                w
            }
            Corners::Clipped(c) => b[0] * c[0] + b[1] * c[1] + b[2] * c[2],
        }
    }
}

/// A triangle ready to rasterize, with positive area in fixed point.
struct Setup {
    object: u32,
    triangle: u32,
    x: [i64; 3],
    y: [i64; 3],
    /// The unsnapped screen positions: attributes and depth are interpolated from them,
    /// only coverage uses the snapped ones.
    screen: [[f64; 2]; 3],
    /// Twice the unsnapped area (positive, or zero for a triangle snapping made larger).
    screen_area: f64,
    /// Thinner than the fragile distance: interpolated from the snapped positions, and
    /// its pixels marked ill-conditioned.
    thin: bool,
    /// Whether each edge (opposite corner i) owns centres exactly on it.
    owns: [bool; 3],
    /// |edge function| below which a centre is within the fragile distance of edge i.
    near: [f64; 3],
    z: [f64; 3],
    inverse_w: [f64; 3],
    /// The depth error of this triangle's fragments, f32 and perturbation.
    depth_slack: f64,
    corners: Corners,
    /// Inclusive pixel bounds, the fragile distance included.
    bounds: [i64; 4],
    /// A back face of a two-sided object.
    back: bool,
}

impl Setup {
    /// The perspective-correct weights of the original vertices at screen point `at`,
    /// inside the triangle or not.
    fn weights_at(&self, at: [f64; 2]) -> DVec3 {
        let [s0, s1, s2] = self.screen;
        let lambda = [
            float_edge(s1, s2, at),
            float_edge(s2, s0, at),
            float_edge(s0, s1, at),
        ];
        let b = [0, 1, 2].map(|i| lambda[i] / self.screen_area * self.inverse_w[i]);
        let sum = b[0] + b[1] + b[2];
        self.corners.weights(b.map(|v| v / sum))
    }
}

struct Viewport {
    width: f64,
    height: f64,
    pixels: [i64; 2],
    band: GuardBand,
}

fn edge(ax: i64, ay: i64, bx: i64, by: i64, px: i64, py: i64) -> i64 {
    (bx - ax) * (py - ay) - (by - ay) * (px - ax)
}

/// Top-left rule for a triangle of positive area in this orientation: an edge going up
/// the screen is a left edge, a horizontal edge going right a top edge.
fn float_edge(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

fn owns_boundary(ax: i64, ay: i64, bx: i64, by: i64) -> bool {
    let (dx, dy) = (bx - ax, by - ay);
    dy < 0 || (dy == 0 && dx > 0)
}

impl Viewport {
    /// Builds the setup of one (possibly clipped) triangle, if it can cover a pixel.
    fn setup(
        &self,
        object: u32,
        triangle: u32,
        clip: [DVec4; 3],
        corners: Corners,
        two_sided: bool,
    ) -> Option<Setup> {
        let largest = self.width.max(self.height);
        let mut snapped = [[0i64; 2]; 3];
        let mut screen = [[0.0f64; 2]; 3];
        let mut z = [0.0; 3];
        let mut inverse_w = [0.0; 3];
        let mut rounding: f64 = 0.0;
        for i in 0..3 {
            let c = clip[i];
            let ndc = c.truncate() / c.w;
            let sx = (ndc.x + 1.0) * 0.5 * self.width;
            let sy = (1.0 - ndc.y) * 0.5 * self.height;
            screen[i] = [sx, sy];
            snapped[i] = [
                (sx * ONE as f64).round() as i64,
                (sy * ONE as f64).round() as i64,
            ];
            z[i] = ndc.z;
            inverse_w[i] = 1.0 / c.w;
            let terms = c.x.abs() + c.y.abs() + c.z.abs() + c.w.abs();
            rounding =
                rounding.max(0.5 * largest * TRANSFORM_ULPS * terms / c.w.abs() / 16_777_216.0);
        }
        let [[x0, y0], [x1, y1], [x2, y2]] = snapped;
        // Counter-clockwise in NDC (y up) has negative area on the y-down screen; positive
        // area is a back face, culled unless the object is two-sided; zero area is nothing.
        let area = edge(x0, y0, x1, y1, x2, y2);
        let back = area > 0;
        if area == 0 || (back && !two_sided) {
            return None;
        }
        let (x, y, corners, area) = if back {
            // Already positive in this order.
            ([x0, x1, x2], [y0, y1, y2], corners, area)
        } else {
            // Swap corners 1 and 2 to rasterize with positive area.
            z.swap(1, 2);
            inverse_w.swap(1, 2);
            screen.swap(1, 2);
            let corners = match corners {
                Corners::Reordered(o) => Corners::Reordered([o[0], o[2], o[1]]),
                Corners::Clipped(c) => Corners::Clipped(Box::new([c[0], c[2], c[1]])),
            };
            ([x0, x2, x1], [y0, y2, y1], corners, -area)
        };
        let screen_area = float_edge(screen[0], screen[1], screen[2]);
        let fragile_distance = 1.0 / ONE as f64 + rounding;
        let longest = (0..3)
            .map(|i| {
                let (a, b) = (screen[i], screen[(i + 1) % 3]);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .fold(0.0, f64::max);
        // Twice the area over the longest edge is twice the smallest height.
        let thin = !(screen_area > 0.0 && screen_area >= 2.0 * fragile_distance * longest);
        let (screen, screen_area) = if thin {
            let snapped = [0, 1, 2].map(|i| [x[i] as f64 / ONE as f64, y[i] as f64 / ONE as f64]);
            (snapped, float_edge(snapped[0], snapped[1], snapped[2]))
        } else {
            (screen, screen_area)
        };
        let reach = (fragile_distance * ONE as f64).ceil() as i64 + 1;
        let lowest = |v: [i64; 3]| v.iter().copied().min().unwrap_or(0);
        let highest = |v: [i64; 3]| v.iter().copied().max().unwrap_or(0);
        // Pixel p's centre is p·ONE + HALF; the bounds hold every centre within reach.
        let first = |low: i64| (low - reach - HALF).div_euclid(ONE) + 1;
        let last = |high: i64| (high + reach - HALF).div_euclid(ONE);
        let bounds = [
            first(lowest(x)).max(0),
            last(highest(x)).min(self.pixels[0] - 1),
            first(lowest(y)).max(0),
            last(highest(y)).min(self.pixels[1] - 1),
        ];
        if bounds[0] > bounds[1] || bounds[2] > bounds[3] {
            return None;
        }
        let next = |i: usize| (i + 1) % 3;
        let opposite = |i: usize| (next(i), next(next(i)));
        let mut owns = [false; 3];
        let mut near = [0.0; 3];
        let (mut dzdx, mut dzdy) = (0.0, 0.0);
        for i in 0..3 {
            let (a, b) = opposite(i);
            owns[i] = owns_boundary(x[a], y[a], x[b], y[b]);
            let (dx, dy) = ((x[b] - x[a]) as f64, (y[b] - y[a]) as f64);
            near[i] = fragile_distance * ONE as f64 * dx.hypot(dy);
            dzdx -= z[i] * dy;
            dzdy += z[i] * dx;
        }
        let per_pixel = ONE as f64 / area as f64;
        let depth_slack = DEPTH_SLACK + fragile_distance * per_pixel * (dzdx.abs() + dzdy.abs());
        Some(Setup {
            object,
            triangle,
            x,
            y,
            screen,
            screen_area,
            thin,
            owns,
            near,
            z,
            inverse_w,
            depth_slack,
            corners,
            bounds,
            back,
        })
    }

    /// The setups of one triangle: none, one, or several after clipping. A mirrored
    /// object's triangles are taken in reverse order, so that its front faces (clockwise
    /// on screen) pass the same test as everyone else's.
    fn triangle(
        &self,
        object: u32,
        index: u32,
        clip: [DVec4; 3],
        drawable: &Drawable<'_>,
        out: &mut Vec<Setup>,
    ) {
        let order: [u8; 3] = if drawable.mirrored {
            [0, 2, 1]
        } else {
            [0, 1, 2]
        };
        let two_sided = drawable.two_sided;
        let ordered = order.map(|i| clip[usize::from(i)]);
        if self.band.contains(&ordered) {
            out.extend(self.setup(object, index, ordered, Corners::Reordered(order), two_sided));
            return;
        }
        let corner = |i: u8| ClipVertex {
            clip: clip[usize::from(i)],
            bary: DVec3::from_array(std::array::from_fn(|k| {
                f64::from(u8::from(k == usize::from(i)))
            })),
        };
        let polygon = self.band.clip(order.map(corner));
        for k in 1..polygon.len().saturating_sub(1) {
            let (a, b, c) = (polygon[0], polygon[k], polygon[k + 1]);
            out.extend(self.setup(
                object,
                index,
                [a.clip, b.clip, c.clip],
                Corners::Clipped(Box::new([a.bary, b.bary, c.bary])),
                two_sided,
            ));
        }
    }
}

/// What one band of rows knows per pixel while it rasterizes.
struct BandState {
    depth: Vec<f64>,
    slack: Vec<f64>,
    winner_near: Vec<bool>,
    /// The nearest depth (minus its slack) of any other candidate for the pixel.
    others: Vec<f64>,
    /// Whether the alpha test of the fragment shown could not be decided.
    winner_undecided: Vec<bool>,
}

/// Which of the triangles that cover a pixel it shows.
#[derive(Clone, Copy)]
pub(crate) enum Visibility<'a> {
    /// The front-most (the depth test `Less`): what an opaque pass draws.
    FrontMost,
    /// Of one object's triangles, the first in primitive order whose index is at least
    /// the pixel's entry, whatever its depth: one layer of a translucent object, which
    /// writes no depth, so that each of its fragments blends, in primitive order (the
    /// order in which Vulkan blends them).
    InOrderFrom(&'a [u32]),
}

/// Rasterizes `objects` in order into a `width` × `height` visibility buffer.
#[cfg(test)]
pub(crate) fn rasterize(objects: &[Drawable<'_>], width: u32, height: u32) -> Coverage {
    rasterize_with(objects, width, height, Visibility::FrontMost)
}

/// [`rasterize`], each pixel showing the triangle `visibility` picks.
#[cfg(test)]
pub(crate) fn rasterize_with(
    objects: &[Drawable<'_>],
    width: u32,
    height: u32,
    visibility: Visibility<'_>,
) -> Coverage {
    Rasterizer::new(objects, width, height).rows(0..height, visibility)
}

/// Rows of the image at a time: every row a multiple of [`BAND_ROWS`] from the top
/// starts a band, so a pixel's coverage is the same in whichever run of rows it is
/// rasterized.
pub(crate) const ROW_ALIGNMENT: u32 = BAND_ROWS as u32;

/// `objects`' triangles set up once (clipped, snapped, bounded) for a `width` × `height`
/// image, to rasterize any run of its rows: what bounds the reference's memory by a run
/// of rows, not the image.
pub(crate) struct Rasterizer<'a> {
    objects: &'a [Drawable<'a>],
    width: u32,
    height: u32,
    setups: Vec<Setup>,
}

impl<'a> Rasterizer<'a> {
    pub(crate) fn new(objects: &'a [Drawable<'a>], width: u32, height: u32) -> Self {
        let viewport = Viewport {
            width: f64::from(width),
            height: f64::from(height),
            pixels: [i64::from(width), i64::from(height)],
            band: GuardBand::around(width, height, GUARD_MARGIN),
        };
        let mut setups: Vec<Setup> = Vec::new();
        for (index, drawable) in objects.iter().enumerate() {
            let mesh = drawable.mesh;
            let clip: Vec<DVec4> = mesh
                .positions
                .par_iter()
                .map(|p| drawable.object_to_clip * glam::Vec3::from(*p).as_dvec3().extend(1.0))
                .collect();
            let chunks: Vec<Vec<Setup>> = mesh
                .indices
                .par_chunks(3 * 4096)
                .enumerate()
                .map(|(chunk, indices)| {
                    let mut out = Vec::new();
                    for (k, tri) in indices.chunks_exact(3).enumerate() {
                        let triangle = (chunk * 4096 + k) as u32;
                        let corners = [0, 1, 2].map(|i| clip[tri[i] as usize]);
                        viewport.triangle(index as u32, triangle, corners, drawable, &mut out);
                    }
                    out
                })
                .collect();
            setups.extend(chunks.into_iter().flatten());
        }
        Rasterizer {
            objects,
            width,
            height,
            setups,
        }
    }

    /// The coverage of image rows `rows` (starting at a multiple of [`ROW_ALIGNMENT`]),
    /// each pixel showing the triangle `visibility` picks (its `InOrderFrom` indexed from
    /// the first of these rows).
    pub(crate) fn rows(&self, rows: std::ops::Range<u32>, visibility: Visibility<'_>) -> Coverage {
        debug_assert!(rows.start.is_multiple_of(ROW_ALIGNMENT) && rows.end <= self.height);
        rasterize_rows(self, rows, visibility)
    }
}

fn rasterize_rows(
    rasterizer: &Rasterizer<'_>,
    image_rows: std::ops::Range<u32>,
    visibility: Visibility<'_>,
) -> Coverage {
    let (objects, width, setups) = (rasterizer.objects, rasterizer.width, &rasterizer.setups);
    let (first_image_row, rows) = (image_rows.start as usize, image_rows.len());
    let bands = rows.div_ceil(BAND_ROWS);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); bands];
    for (i, s) in setups.iter().enumerate() {
        let (top, bottom) = (s.bounds[2] as usize, s.bounds[3] as usize);
        if rows == 0 || bottom < first_image_row || top >= first_image_row + rows {
            continue;
        }
        let top = top.max(first_image_row) - first_image_row;
        let bottom = bottom.min(first_image_row + rows - 1) - first_image_row;
        for bin in &mut bins[top / BAND_ROWS..=bottom / BAND_ROWS] {
            bin.push(i as u32);
        }
    }

    let pixels = width as usize * rows;
    let mut coverage = Coverage {
        width,
        height: rows as u32,
        first_row: image_rows.start,
        image_height: rasterizer.height,
        object: vec![BACKGROUND; pixels],
        triangle: vec![BACKGROUND; pixels],
        weights: vec![DVec3::ZERO; pixels],
        quad_weights: vec![[DVec3::ZERO; 4]; pixels],
        fragile: vec![false; pixels],
        ill_conditioned: vec![false; pixels],
        back_facing: vec![false; pixels],
        depth: vec![1.0; pixels],
        depth_slack: vec![0.0; pixels],
    };
    let band_pixels = BAND_ROWS * width as usize;
    coverage
        .object
        .par_chunks_mut(band_pixels)
        .zip(coverage.triangle.par_chunks_mut(band_pixels))
        .zip(
            coverage
                .weights
                .par_chunks_mut(band_pixels)
                .zip(coverage.quad_weights.par_chunks_mut(band_pixels)),
        )
        .zip(coverage.fragile.par_chunks_mut(band_pixels))
        .zip(coverage.ill_conditioned.par_chunks_mut(band_pixels))
        .zip(coverage.back_facing.par_chunks_mut(band_pixels))
        .zip(
            coverage
                .depth
                .par_chunks_mut(band_pixels)
                .zip(coverage.depth_slack.par_chunks_mut(band_pixels)),
        )
        .enumerate()
        .for_each(
            |(
                band,
                (
                    (
                        ((((object, triangle), (weights, quad_weights)), fragile), ill_conditioned),
                        back_facing,
                    ),
                    (depth, depth_slack),
                ),
            )| {
                let n = object.len();
                let mut state = BandState {
                    depth: vec![1.0; n],
                    slack: vec![0.0; n],
                    winner_near: vec![false; n],
                    others: vec![f64::INFINITY; n],
                    winner_undecided: vec![false; n],
                };
                let first_row = (first_image_row + band * BAND_ROWS) as i64;
                let last_row = first_row + (n / width as usize) as i64 - 1;
                let mut out = BandOutput {
                    object,
                    triangle,
                    weights,
                    quad_weights,
                    ill_conditioned,
                    back_facing,
                };
                let from = match visibility {
                    Visibility::FrontMost => None,
                    Visibility::InOrderFrom(from) => {
                        let start = band * band_pixels;
                        Some(&from[start..start + n])
                    }
                };
                for &i in &bins[band] {
                    let s = &setups[i as usize];
                    for y in s.bounds[2].max(first_row)..=s.bounds[3].min(last_row) {
                        let row = (y - first_row) as usize * width as usize;
                        let test = objects[s.object as usize].alpha_test;
                        rasterize_row(s, y, row, &mut state, &mut out, (from, test));
                    }
                }
                for (p, fragile) in fragile.iter_mut().enumerate() {
                    *fragile = state.winner_near[p]
                        || state.others[p] <= state.depth[p] + state.slack[p]
                        || state.winner_undecided[p];
                }
                depth.copy_from_slice(&state.depth);
                depth_slack.copy_from_slice(&state.slack);
            },
        );
    coverage
}

struct BandOutput<'a> {
    object: &'a mut [u32],
    triangle: &'a mut [u32],
    weights: &'a mut [DVec3],
    quad_weights: &'a mut [[DVec3; 4]],
    ill_conditioned: &'a mut [bool],
    back_facing: &'a mut [bool],
}

/// Rasterizes row `y` of `s`: each covered centre it wins, by depth, or where `from` is
/// given (the band's [`Visibility::InOrderFrom`]), by primitive order; a fragment
/// `test` discards is no candidate at all.
fn rasterize_row(
    s: &Setup,
    y: i64,
    row: usize,
    state: &mut BandState,
    out: &mut BandOutput<'_>,
    (from, test): (Option<&[u32]>, Option<FragmentTest<'_>>),
) {
    let cy = y * ONE + HALF;
    let [x0, x1, x2] = s.x;
    let [y0, y1, y2] = s.y;
    let [s0, s1, s2] = s.screen;
    let first = s.bounds[0];
    // Edge functions at the row's first centre, then stepped by their x slopes: exact in
    // integers, and the float barycentrics (for depth and attributes) alongside.
    let cx = first * ONE + HALF;
    let mut e = [
        edge(x1, y1, x2, y2, cx, cy),
        edge(x2, y2, x0, y0, cx, cy),
        edge(x0, y0, x1, y1, cx, cy),
    ];
    let step = [-(y2 - y1) * ONE, -(y0 - y2) * ONE, -(y1 - y0) * ONE];
    let centre = [first as f64 + 0.5, y as f64 + 0.5];
    let mut lambda = [
        float_edge(s1, s2, centre),
        float_edge(s2, s0, centre),
        float_edge(s0, s1, centre),
    ]
    .map(|v| v / s.screen_area);
    let lambda_step = [s2[1] - s1[1], s0[1] - s2[1], s1[1] - s0[1]].map(|d| -d / s.screen_area);
    for x in first..=s.bounds[1] {
        let here_e = e;
        let here_lambda = lambda;
        for i in 0..3 {
            e[i] += step[i];
            lambda[i] += lambda_step[i];
        }
        let ef = here_e.map(|v| v as f64);
        if (0..3).any(|i| ef[i] < -s.near[i]) {
            continue;
        }
        let covered = (0..3).all(|i| here_e[i] > 0 || (here_e[i] == 0 && s.owns[i]));
        let near = (0..3).any(|i| ef[i] <= s.near[i]);
        let l = here_lambda;
        let z = l[0] * s.z[0] + l[1] * s.z[1] + l[2] * s.z[2];
        let p = row + x as usize;
        // In primitive order the setups come in triangle order: the first at or after
        // `from` wins, and any earlier one that rounding could make cover the centre
        // makes it fragile.
        let open = from.map(|from| s.triangle >= from[p] && out.object[p] == BACKGROUND);
        let wins =
            covered && (0.0..=1.0).contains(&z) && open.unwrap_or_else(|| z < state.depth[p]);
        let quad = |s: &Setup| {
            let (qx, qy) = ((x & !1) as f64 + 0.5, (y & !1) as f64 + 0.5);
            [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
                .map(|[dx, dy]| s.weights_at([qx + dx, qy + dy]))
        };
        let weights = |s: &Setup| {
            let b = [0, 1, 2].map(|i| l[i] * s.inverse_w[i]);
            let sum = b[0] + b[1] + b[2];
            s.corners.weights(b.map(|v| v / sum))
        };
        let kept = match test {
            Some(test) if wins => test(&Fragment {
                triangle: s.triangle,
                weights: weights(s),
                quad_weights: quad(s),
                back: s.back,
            }),
            _ => Kept::Yes,
        };
        if kept == Kept::No {
            continue;
        }
        if wins {
            if out.object[p] != BACKGROUND {
                state.others[p] = state.others[p].min(state.depth[p] - state.slack[p]);
            }
            state.depth[p] = z;
            state.slack[p] = s.depth_slack;
            state.winner_near[p] = near || (open.is_some() && state.winner_near[p]);
            state.winner_undecided[p] = kept == Kept::Undecided;
            out.object[p] = s.object;
            out.triangle[p] = s.triangle;
            out.weights[p] = weights(s);
            out.quad_weights[p] = quad(s);
            out.ill_conditioned[p] = s.thin;
            out.back_facing[p] = s.back;
        } else if let Some(open) = open {
            state.winner_near[p] |= open && near;
        } else {
            state.others[p] = state.others[p].min(z - s.depth_slack);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mesh of triangles given in NDC (z = 0.5, w = 1: the identity transform).
    fn mesh(triangles: &[[[f32; 2]; 3]]) -> MeshData {
        let mut m = MeshData::default();
        for t in triangles {
            let base = m.positions.len() as u32;
            for p in t {
                m.push_vertex(
                    [f64::from(p[0]), f64::from(p[1]), 0.5],
                    [0.0, 0.0, 1.0],
                    [0.0; 2],
                );
            }
            m.push_triangle(base, base + 1, base + 2);
        }
        m
    }

    fn cover(m: &MeshData, size: u32) -> Coverage {
        rasterize(
            &[Drawable {
                mesh: m,
                object_to_clip: DMat4::IDENTITY,
                mirrored: false,
                two_sided: false,
                alpha_test: None,
            }],
            size,
            size,
        )
    }

    #[test]
    fn two_triangles_sharing_edges_cover_every_pixel_exactly_once() {
        // The whole viewport as a fan of four triangles around the centre, counter-
        // clockwise in NDC: their shared edges pass exactly through pixel centres (the
        // diagonals of a square viewport of even size), where the top-left rule decides.
        let c = [0.0, 0.0];
        let corners = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
        let fan: Vec<[[f32; 2]; 3]> = (0..4)
            .map(|i| [c, corners[i], corners[(i + 1) % 4]])
            .collect();
        let coverage = cover(&mesh(&fan), 16);
        assert!(
            coverage.object.iter().all(|&o| o == 0),
            "a pixel was missed"
        );
        // Weights are a partition of unity everywhere.
        for w in &coverage.weights {
            assert!((w.x + w.y + w.z - 1.0).abs() < 1e-12 && w.min_element() > -1e-12);
        }
        // The diagonals' pixels are fragile (another triangle is as close as rounding),
        // the pixels well inside a triangle are not.
        let at = |x: usize, y: usize| y * 16 + x;
        assert!(coverage.fragile[at(3, 3)] && coverage.fragile[at(12, 3)]);
        assert!(!coverage.fragile[at(7, 2)] && !coverage.fragile[at(2, 7)]);
    }

    #[test]
    fn back_faces_and_zero_area_triangles_are_culled() {
        let clockwise = [[[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0]]];
        let line = [[[-1.0, -1.0], [0.0, 0.0], [1.0, 1.0]]];
        for m in [mesh(&clockwise), mesh(&line)] {
            assert!(cover(&m, 8).object.iter().all(|&o| o == BACKGROUND));
        }
    }

    #[test]
    fn the_nearer_triangle_wins_and_equal_depths_keep_the_first() {
        let mut m = MeshData::default();
        for (z, corner) in [(0.6, 0.0), (0.4, 0.0), (0.4, 0.0)] {
            let base = m.positions.len() as u32;
            for p in [[-1.0, -1.0], [1.0 + corner, -1.0], [-1.0, 1.0]] {
                m.push_vertex([p[0], p[1], z], [0.0, 0.0, 1.0], [0.0; 2]);
            }
            m.push_triangle(base, base + 1, base + 2);
        }
        let coverage = cover(&m, 8);
        let shown: std::collections::BTreeSet<u32> = coverage
            .triangle
            .iter()
            .copied()
            .filter(|&t| t != BACKGROUND)
            .collect();
        assert_eq!(shown, [1].into());
    }

    /// In primitive order a pixel shows its first triangle at or after its entry,
    /// whatever the depths: the far one first, then the near one, then none.
    #[test]
    fn in_primitive_order_each_layer_is_the_next_triangle_whatever_its_depth() {
        let mut m = MeshData::default();
        for z in [0.8, 0.2] {
            let base = m.positions.len() as u32;
            for p in [[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0]] {
                m.push_vertex([p[0], p[1], z], [0.0, 0.0, 1.0], [0.0; 2]);
            }
            m.push_triangle(base, base + 1, base + 2);
        }
        let drawable = [Drawable {
            mesh: &m,
            object_to_clip: DMat4::IDENTITY,
            mirrored: false,
            two_sided: false,
            alpha_test: None,
        }];
        let inside = 7 * 8; // the bottom-left pixel, inside both
        let mut from = vec![0u32; 64];
        for expected in [Some(0), Some(1), None] {
            let layer = rasterize_with(&drawable, 8, 8, Visibility::InOrderFrom(&from));
            let shown = (layer.object[inside] != BACKGROUND).then_some(layer.triangle[inside]);
            assert_eq!(shown, expected);
            // Its own depth (positions are stored in f32: within 2⁻²⁴ of it).
            if let Some(t) = shown {
                assert!((layer.depth[inside] - [0.8, 0.2][t as usize]).abs() < 1e-7);
            }
            for (f, &t) in from.iter_mut().zip(&layer.triangle) {
                if t != BACKGROUND {
                    *f = t + 1;
                }
            }
        }
        // By depth, the near one.
        assert_eq!(rasterize(&drawable, 8, 8).triangle[inside], 1);
    }

    #[test]
    fn a_vertex_far_outside_the_viewport_is_clipped_not_lost() {
        // One corner at x = 1e30: the triangle still covers the lower-left half.
        let far = mesh(&[[[-1.0, -1.0], [1e30, -1.0], [-1.0, 1.0]]]);
        let coverage = cover(&far, 8);
        assert_eq!(
            coverage.object[7 * 8],
            0,
            "the bottom-left pixel is covered"
        );
        assert!(coverage.object.iter().filter(|&&o| o == 0).count() >= 32);
    }
}
