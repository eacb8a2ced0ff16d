//! A whole reference image: the opaque pass, then each translucent object's layers,
//! shaded and blended a run of rows at a time, into the [`Frame`] the judge reads.

use crate::coverage::{BACKGROUND, Drawable, ROW_ALIGNMENT, Rasterizer, Visibility};
use crate::raster::{
    LOD_DECIDED, RenderError, SceneGeometry, Shading, alpha_tests, cutout_tests, drawables, encode,
    shade_with, stored_spread,
};
use crate::sampling::{Pick, Textures, sample_channel};
use glam::DVec3;
use phongc_check::Scene;
use phongc_check::program::Output;
use phongc_scene::{Encoding, MeshData, camera_matrices};

/// A rendered reference image.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGB per pixel, row-major from the top, each channel in [0, 1].
    pub color: Vec<DVec3>,
    /// Which object covers each pixel ([`BACKGROUND`] for none).
    pub object: Vec<u32>,
    /// Which triangle of that object covers it.
    pub triangle: Vec<u32>,
    /// Whether f32 rounding could make another triangle visible there.
    pub fragile: Vec<bool>,
    /// Whether the colour there is not defined to any accuracy: a triangle in it is too
    /// thin for its interpolation to be, or a surface blended behind the one it shows
    /// (through a translucent object) is within f32 rounding of covering it or not,
    /// which the triangle it shows cannot tell.
    pub ill_conditioned: Vec<bool>,
    /// Whether the texture level of detail a device may choose there changes the colour
    /// by more than half a level ([`Shading::lod_undecided`]).
    pub lod_undecided: Vec<bool>,
    /// Whether a translucent fragment is blended there: over an 8-bit target a device
    /// rounds what is behind it before blending, and blends at that precision.
    pub blended: Vec<bool>,
    /// How `color` is stored (`Frame::stored`): as it is, or sRGB-encoded.
    pub output: Output,
}

impl Frame {
    /// The stored value of linear `color` component `c` in [0, 1] under the frame's
    /// output, before quantizing.
    pub fn stored(&self, c: f64) -> f64 {
        encode(self.output, c)
    }
}

/// How many image rows the reference renders at a time: about a million pixels (one run
/// for a 1024² image), so that its working memory (about 150 bytes a pixel: coverage,
/// weights, shading, each translucent layer's) is bounded by a run, not the image.
fn rows_per_run(width: u32) -> u32 {
    const PIXELS: u32 = 1 << 20;
    (PIXELS / width.max(1)).max(1)
}

/// Renders `scene` at `width` × `height`: the opaque objects, then each translucent one
/// in scene order, blended src-alpha / one-minus-src-alpha over what is drawn where the
/// opaque objects do not hide it (docs/language.md, "A tour of the language"). A translucent object writes no depth, so it
/// hides nothing, not even itself: every one of its fragments in front of the opaque
/// depth blends, in primitive order, as Vulkan orders blending. Its layers are
/// rasterized one after another, each pixel's next fragment in triangle order, until
/// none is left: a two-sided glass's back and front faces, a teapot's spout over its
/// body.
pub fn render(scene: &Scene, width: u32, height: u32) -> Result<Frame, RenderError> {
    render_in_runs(scene, (width, height), rows_per_run(width))
}

/// [`render`], `rows` image rows at a time (rounded up to a multiple of 8, where the
/// rasterizer's bands start), so that the working memory is that of `rows` rows: every
/// run gives the same pixels as the whole image at once.
pub fn render_in_runs(
    scene: &Scene,
    (width, height): (u32, u32),
    rows: u32,
) -> Result<Frame, RenderError> {
    with_setup(scene, (width, height), |run, opaque, layers| {
        render_runs(run, opaque, layers, (width, height), rows)
    })
}

/// What a render sets up once, for every run of rows: the scene's geometry and textures,
/// the opaque objects' rasterizer, with their cut-outs' tests, and each translucent
/// object's alone (its layers are not alpha-tested); handed to `f`.
pub(crate) fn with_setup<R>(
    scene: &Scene,
    (width, height): (u32, u32),
    f: impl FnOnce(&Run<'_>, &Rasterizer<'_>, &[(usize, Rasterizer<'_>)]) -> R,
) -> Result<R, RenderError> {
    let geometry = SceneGeometry::new(scene);
    // Decoded once, for the opaque pass and every translucent layer.
    let textures = Textures::for_scene(scene)?;
    let camera = camera_matrices(&scene.camera, width, height);
    let translucent = |i: usize| scene.objects[i].is_translucent();
    let empty = MeshData::default();
    // Set up once for every run: the opaque objects, with their cut-outs' tests, and each
    // translucent object alone (its layers are not alpha-tested).
    let tests = cutout_tests(scene, &geometry, Some(&textures));
    let kept = alpha_tests(&tests);
    let opaque = drawables(&geometry, &camera, &kept, |i| !translucent(i), &empty);
    let opaque = Rasterizer::new(&opaque, width, height);
    let untested = alpha_tests(&[]);
    let layers: Vec<(usize, Vec<Drawable<'_>>)> = (0..scene.objects.len())
        .filter(|&i| translucent(i))
        .map(|t| {
            (
                t,
                drawables(&geometry, &camera, &untested, |i| i == t, &empty),
            )
        })
        .collect();
    let layers: Vec<(usize, Rasterizer<'_>)> = layers
        .iter()
        .map(|(t, drawables)| (*t, Rasterizer::new(drawables, width, height)))
        .collect();
    let run = Run {
        scene,
        geometry: &geometry,
        textures: &textures,
        camera,
    };
    Ok(f(&run, &opaque, &layers))
}

fn render_runs(
    run: &Run<'_>,
    opaque: &Rasterizer<'_>,
    layers: &[(usize, Rasterizer<'_>)],
    (width, height): (u32, u32),
    rows: u32,
) -> Frame {
    let scene = run.scene;
    let pixels = width as usize * height as usize;
    let mut frame = Frame {
        width,
        height,
        color: Vec::with_capacity(pixels),
        object: Vec::with_capacity(pixels),
        triangle: Vec::with_capacity(pixels),
        fragile: Vec::with_capacity(pixels),
        ill_conditioned: Vec::with_capacity(pixels),
        lod_undecided: Vec::with_capacity(pixels),
        blended: Vec::with_capacity(pixels),
        output: scene.output,
    };
    let step = rows.max(1).div_ceil(ROW_ALIGNMENT) * ROW_ALIGNMENT;
    for start in (0..height).step_by(step as usize) {
        let (part, _) = run.render(opaque, layers, start..(start + step).min(height), None);
        frame.color.extend(part.color);
        frame.object.extend(part.object);
        frame.triangle.extend(part.triangle);
        frame.fragile.extend(part.fragile);
        frame.ill_conditioned.extend(part.ill_conditioned);
        frame.lod_undecided.extend(part.lod_undecided);
        frame.blended.extend(part.blended);
    }
    frame
}

/// What the render did at a watched pixel: the opaque surface it shaded there (the pixel
/// alone, as a 1 × 1 coverage; `None` for the background) and each fragment it blended.
#[derive(Default)]
pub(crate) struct Watched {
    pub surface: Option<crate::Coverage>,
    pub blends: Vec<BlendedLayer>,
}

/// One translucent fragment blended at a watched pixel, as the render blends it.
pub(crate) struct BlendedLayer {
    /// The translucent object.
    pub object: usize,
    /// The fragment's coverage: the pixel alone (1 × 1), for evaluating it.
    pub fragment: crate::Coverage,
    /// Its alpha: the material's, times an opacity map's texel.
    pub alpha: f64,
    /// The colour it is blended over.
    pub over: DVec3,
    /// Its own colour, shaded.
    pub shaded: DVec3,
    /// The blend: shaded · alpha + over · (1 − alpha).
    pub result: DVec3,
}

/// What every run of rows of one render shares.
pub(crate) struct Run<'a> {
    pub scene: &'a Scene,
    pub geometry: &'a SceneGeometry,
    pub textures: &'a Textures,
    /// The image's camera.
    pub camera: phongc_scene::CameraMatrices,
}

impl Run<'_> {
    /// The image rows `rows` of the render: the opaque pass, then each translucent
    /// object's layers, as a frame of those rows; and what it did at the pixel `watch` of
    /// those rows.
    pub(crate) fn render(
        &self,
        opaque: &Rasterizer<'_>,
        layers: &[(usize, Rasterizer<'_>)],
        rows: std::ops::Range<u32>,
        watch: Option<usize>,
    ) -> (Frame, Watched) {
        let (scene, geometry, textures) = (self.scene, self.geometry, self.textures);
        let coverage = opaque.rows(rows.clone(), Visibility::FrontMost);
        let mut watched = Watched {
            surface: watch
                .filter(|&p| coverage.object[p] != BACKGROUND)
                .map(|p| coverage.pixel(p)),
            blends: Vec::new(),
        };
        let Shading {
            mut color,
            mut lod_undecided,
        } = shade_with(scene, geometry, &coverage, textures);
        // The opaque depth hides translucent surfaces; the front-most depth so far, translucent
        // ones included, says which triangle a pixel shows.
        let opaque_depth = coverage.depth;
        let mut front_most = opaque_depth.clone();
        // Whether what is in front at each pixel is fragile, and whether anything blended
        // behind it is.
        let mut front_fragile = coverage.fragile.clone();
        let mut hidden_fragile = vec![false; opaque_depth.len()];
        let opaque_slack = coverage.depth_slack;
        let mut front_slack = opaque_slack.clone();
        let mut frame = Frame {
            width: coverage.width,
            height: coverage.height,
            color: Vec::new(),
            object: coverage.object,
            triangle: coverage.triangle,
            fragile: coverage.fragile,
            ill_conditioned: coverage.ill_conditioned,
            lod_undecided: Vec::new(),
            blended: vec![false; opaque_depth.len()],
            output: scene.output,
        };
        for (t, layer_rasterizer) in layers {
            let t = *t;
            let object = &scene.objects[t];
            let opacity_map = object
                .material
                .alpha_map
                .as_ref()
                .filter(|_| object.alpha_mapped())
                .and_then(|a| Some((textures.get(&a.map.path, Encoding::Linear)?, a)));
            // Each pixel's next fragment is its first triangle at or after this index.
            let mut from = vec![0u32; color.len()];
            loop {
                let layer = layer_rasterizer.rows(rows.clone(), Visibility::InOrderFrom(&from));
                // Where no triangle is next but one is within rounding of it, a device may
                // blend one more fragment: the colour is not decided.
                for (p, &object) in layer.object.iter().enumerate() {
                    if object == BACKGROUND && layer.fragile[p] {
                        frame.fragile[p] = true;
                        hidden_fragile[p] = true;
                    }
                }
                if layer.object.iter().all(|&o| o == BACKGROUND) {
                    break;
                }
                let shaded = shade_with(scene, geometry, &layer, textures);
                for p in 0..color.len() {
                    if layer.object[p] == BACKGROUND {
                        continue;
                    }
                    from[p] = layer.triangle[p] + 1;
                    let within = |a: f64, b: f64, slack: f64| (a - b).abs() <= slack;
                    // Rounding could put it on either side of the opaque surface: whether it
                    // blends at all is not decided.
                    let slack = layer.depth_slack[p];
                    if within(layer.depth[p], opaque_depth[p], slack + opaque_slack[p]) {
                        frame.fragile[p] = true;
                        hidden_fragile[p] = true;
                    }
                    if layer.depth[p] >= opaque_depth[p] {
                        continue;
                    }
                    // Or on either side of what is in front: which one the pixel shows.
                    frame.fragile[p] |=
                        within(layer.depth[p], front_most[p], slack + front_slack[p]);
                    let material = match (layer.back_facing[p], &object.back_material) {
                        (true, Some(back)) => back,
                        _ => &object.material,
                    };
                    // docs/language.md, "Real assets": an opacity map multiplies both faces' alpha, sampled at the pixel
                    // as a colour map is; the LOD choices bound it.
                    let opacity = |pick| match opacity_map {
                        None => 1.0,
                        Some((chain, map)) => {
                            let (uv, footprint) = geometry.uv_at(t, &layer, p);
                            let (addressing, channel) = (map.map.addressing, map.channel);
                            sample_channel(chain, uv, addressing, Some(&footprint), pick, channel)
                        }
                    };
                    let alpha = material.alpha * opacity(Pick::Middle);
                    let blend = |alpha: f64| shaded.color[p] * alpha + color[p] * (1.0 - alpha);
                    let spread = stored_spread(
                        scene.output,
                        blend(material.alpha * opacity(Pick::Highest)),
                        blend(material.alpha * opacity(Pick::Lowest)),
                    );
                    if watch == Some(p) {
                        watched.blends.push(BlendedLayer {
                            object: t,
                            fragment: layer.pixel(p),
                            alpha,
                            over: color[p],
                            shaded: shaded.color[p],
                            result: blend(alpha),
                        });
                    }
                    color[p] = blend(alpha);
                    frame.blended[p] = true;
                    lod_undecided[p] |= shaded.lod_undecided[p] || spread > LOD_DECIDED;
                    if layer.depth[p] < front_most[p] {
                        front_most[p] = layer.depth[p];
                        frame.object[p] = layer.object[p];
                        frame.triangle[p] = layer.triangle[p];
                        hidden_fragile[p] |= front_fragile[p];
                        front_fragile[p] = layer.fragile[p];
                        front_slack[p] = slack;
                    } else {
                        hidden_fragile[p] |= layer.fragile[p];
                    }
                    // A thin triangle's colour is in the blend, whichever is in front.
                    frame.ill_conditioned[p] |= layer.ill_conditioned[p];
                    // Rounding could show or hide it (or, as marked already, the opaque
                    // surface behind it).
                    frame.fragile[p] |= layer.fragile[p];
                }
            }
        }
        for (ill, hidden) in frame.ill_conditioned.iter_mut().zip(hidden_fragile) {
            *ill |= hidden;
        }
        frame.color = color;
        frame.lod_undecided = lod_undecided;
        (frame, watched)
    }
}
