//! Rendering a scene of a compiled program on the GPU (the generated shaders through wgpu)
//! or with the CPU reference, and the cross-check between the two.

#![warn(missing_docs)]

mod judge;
mod lists;
mod neighbourhood;

pub use judge::{Bound, Failure, describe, difference, forgiven_darkening, judge};
pub use lists::{ProbedLights, probed_lights};
pub use neighbourhood::neighbourhood_comparison;

use phongc::program::Scene;
use phongc::{Compilation, CompiledShader};
use phongc_gpu::{
    Gpu, GpuError, NO_PRIMITIVE, PipelineShader, Rgba8, Rgba32Float, SceneRenderer, TargetFormat,
};
use phongc_image::{Comparison, Rgba8Image, quantize};
use phongc_reference::Frame;
use std::time::{Duration, Instant};

/// Why a scene could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The program has no scene of that name (or no scene at all).
    #[error("{0}")]
    NoScene(String),
    /// The program could not be compiled.
    #[error(transparent)]
    Compile(#[from] phongc::Error),
    /// The GPU path failed.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// The CPU reference failed.
    #[error("{0}")]
    Reference(#[from] phongc_reference::RenderError),
    /// The uber-shader cannot draw the object: its ke or ks is a texture or the vertex
    /// colour, which the uber-shader's material uniform cannot hold, a map of it clamps
    /// to its edge (the uber-shader's one sampler repeats), it has a normal, bump,
    /// shininess or opacity map, or it is flat-shaded with a map (the uber-shader applies
    /// a map per fragment to Gouraud's interpolated colours only).
    #[error(
        "the uber-shader cannot draw object `{0}`: its emissive or specular coefficient is a texture or the vertex colour, a map clamps to its edge, it has a normal, bump, shininess or opacity map, it is flat-shaded with a map or a cut-out, or its scene's `output = srgb` decodes its maps (the uber-shader has repeating ka and kd maps, no flat-interpolated parts for them and no alpha test)"
    )]
    UberUnsupported(String),
}

/// The scene called `name`, or the program's only scene when `name` is `None`.
pub fn find_scene<'a>(
    compilation: &'a Compilation,
    name: Option<&str>,
) -> Result<&'a Scene, RenderError> {
    let program =
        compilation
            .program()
            .ok_or(RenderError::Compile(phongc::Error::ProgramHasErrors {
                count: compilation.error_count(),
            }))?;
    let names: Vec<&str> = program.scenes.iter().map(|s| s.name.as_str()).collect();
    match name {
        Some(name) => program.scene(name).ok_or_else(|| {
            RenderError::NoScene(format!(
                "no scene `{name}`; the scenes are: {}",
                names.join(", ")
            ))
        }),
        None => match program.scenes.as_slice() {
            [only] => Ok(only),
            [] => Err(RenderError::NoScene("the program has no scene".into())),
            _ => Err(RenderError::NoScene(format!(
                "the program has several scenes; choose one with --scene ({})",
                names.join(", ")
            ))),
        },
    }
}

/// A GPU render with its timings.
pub struct GpuRender<F: TargetFormat> {
    /// The image, RGBA rows from the top.
    pub image: Vec<F::Channel>,
    /// Setting up: compiling the scene's shaders, uploading, building pipelines.
    pub setup: Duration,
    /// The first draw, which compiles the pipelines in the driver, and readback.
    pub first_frame: Duration,
}

/// A renderer for `scene` with the generated shaders of its objects
/// ([`phongc::compile_scene`]).
pub fn scene_renderer<'g, F: TargetFormat>(
    gpu: &'g Gpu,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<SceneRenderer<'g, F>, RenderError> {
    let shaders = phongc::compile_scene(scene)?;
    let shaders: Vec<&CompiledShader> = shaders.iter().collect();
    Ok(SceneRenderer::new(gpu, scene, &shaders, width, height)?)
}

/// Renders `scene` on the GPU with the generated shaders of its objects.
pub fn render_gpu<F: TargetFormat>(
    gpu: &Gpu,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<GpuRender<F>, RenderError> {
    let start = Instant::now();
    let renderer = scene_renderer::<F>(gpu, scene, width, height)?;
    let setup = start.elapsed();
    let start = Instant::now();
    let image = renderer.draw()?;
    Ok(GpuRender {
        image,
        setup,
        first_frame: start.elapsed(),
    })
}

/// A renderer for `scene` that draws every object with the uber-shader, its flags set from
/// the object (the baseline for specialisation).
pub fn uber_renderer<'g, F: TargetFormat>(
    gpu: &'g Gpu,
    scene: &Scene,
    uber: &phongc::CompiledUber,
    width: u32,
    height: u32,
) -> Result<SceneRenderer<'g, F>, RenderError> {
    use phongc::program::{Addressing, Coefficient};
    let constant = |c: &Coefficient| matches!(c, Coefficient::Constant(_));
    let clamps = |c: &Coefficient| {
        matches!(
            c,
            Coefficient::Texture {
                addressing: Addressing::ClampToEdge,
                ..
            }
        )
    };
    let texture = |c: &Coefficient| matches!(c, Coefficient::Texture { .. });
    // Its colour maps are bound read as stored: an sRGB scene's would be drawn otherwise.
    let srgb = scene.output == phongc::program::Output::Srgb;
    for object in &scene.objects {
        let flat = object.model == phongc::program::Model::Flat;
        if object.materials().any(|m| {
            m.data_maps().next().is_some()
                || m.alpha_cutoff.is_some()
                || (srgb && (texture(&m.ambient) || texture(&m.diffuse)))
                || !constant(&m.emissive)
                || !constant(&m.specular)
                || clamps(&m.ambient)
                || clamps(&m.diffuse)
                || (flat && (texture(&m.ambient) || texture(&m.diffuse)))
        }) {
            return Err(RenderError::UberUnsupported(object.name.clone()));
        }
    }
    let shaders = vec![PipelineShader::from(uber); scene.objects.len()];
    Ok(SceneRenderer::with_shaders(
        gpu, scene, &shaders, width, height,
    )?)
}

/// The CPU reference image as 8-bit RGBA.
pub fn frame_rgba8(frame: &Frame) -> Rgba8Image {
    let mut data = Vec::with_capacity(frame.color.len() * 4);
    let stored = |c: f64| quantize(frame.stored(c.clamp(0.0, 1.0)));
    for c in &frame.color {
        data.extend([stored(c.x), stored(c.y), stored(c.z), 255]);
    }
    Rgba8Image {
        width: frame.width,
        height: frame.height,
        data,
    }
}

/// The cross-check's bounds (those of [`Bound::CROSS_CHECK`]), by name.
pub mod tolerance {
    use crate::Bound;
    /// Every compared pixel within this many 8-bit levels.
    pub const MAX_LEVELS: u8 = Bound::CROSS_CHECK.max_levels;
    /// At least this share of the compared pixels within one level.
    pub const MIN_SHARE_WITHIN_ONE: f64 = Bound::CROSS_CHECK.min_share_within_one;
    /// At least this share of the covered pixels compared.
    pub const MIN_COMPARED_SHARE: f64 = Bound::CROSS_CHECK.min_compared_share;
}

/// The pixels a reference frame can be compared on without knowing what the GPU drew:
/// covered, and not within rounding of showing another triangle. For hosts that cannot
/// render primitive ids (the example engine); [`cross_check`] compares by primitive.
pub fn reference_mask(frame: &Frame) -> Vec<bool> {
    (0..frame.object.len())
        .map(|p| {
            frame.object[p] != phongc_reference::BACKGROUND
                && !frame.fragile[p]
                && !frame.ill_conditioned[p]
                && !frame.lod_undecided[p]
        })
        .collect()
}

/// The pixels whose 3 × 3 neighbourhood shows the same object and that are not fragile.
///
/// A silhouette's triangles are seen edge-on: tiny on screen, so their barycentrics are
/// ill-conditioned, and the f32 rounding of the GPU's interpolation is amplified by the
/// inverse of their height in pixels. The f32 bound the tests derive covers the lighting
/// arithmetic, so it is checked here; every compared pixel is held to the 8-bit
/// [`tolerance`].
pub fn away_from_silhouettes(frame: &Frame) -> Vec<bool> {
    let (w, h) = (frame.width as i64, frame.height as i64);
    let at = |x: i64, y: i64| (y * w + x) as usize;
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let object = frame.object[i as usize];
            object != phongc_reference::BACKGROUND
                && !frame.fragile[i as usize]
                && !frame.lod_undecided[i as usize]
                && (-1..=1).all(|dy| {
                    (-1..=1).all(|dx| {
                        let (nx, ny) = (x + dx, y + dy);
                        nx >= 0 && ny >= 0 && nx < w && ny < h && frame.object[at(nx, ny)] == object
                    })
                })
        })
        .collect()
}

/// How far the two renderers agree on what each pixel shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoverageAgreement {
    /// Pixels either renderer covers.
    pub covered: usize,
    /// Pixels where both drew the same triangle of the same object, except ill-conditioned
    /// and LOD-undecided ones: the compared pixels.
    pub same_primitive: usize,
    /// Pixels where both drew the same triangle, but one so thin that its interpolation is
    /// not defined to any accuracy (`Frame::ill_conditioned`): not compared.
    pub ill_conditioned: usize,
    /// Pixels where both drew the same triangle, but the texture level of detail Vulkan
    /// lets a device choose changes the colour by more than half a level
    /// (`Frame::lod_undecided`): not compared.
    pub lod_undecided: usize,
    /// Pixels where they drew different triangles, or only one drew anything.
    pub mismatched: usize,
    /// Mismatched pixels that the reference did not mark fragile: a disagreement that
    /// f32 rounding does not explain.
    pub unexplained: usize,
    /// Pixels the reference marks fragile (the bound on mismatches).
    pub fragile: usize,
}

impl CoverageAgreement {
    /// The share of covered pixels that were compared (1 where nothing is covered).
    pub fn compared_share(&self) -> f64 {
        if self.covered == 0 {
            1.0
        } else {
            self.same_primitive as f64 / self.covered as f64
        }
    }
}

/// The result of rendering one scene on both devices.
pub struct CrossCheck {
    /// The 8-bit GPU image.
    pub gpu: Rgba8Image,
    /// The 8-bit CPU reference image.
    pub cpu: Rgba8Image,
    /// Which pixels were compared: those where both drew the same primitive.
    pub mask: Vec<bool>,
    /// How far the renderers agree on coverage.
    pub coverage: CoverageAgreement,
    /// GPU (Rgba8Unorm target) against CPU, in 8-bit levels.
    pub levels: Comparison,
    /// The levels of the GPU's darkening forgiven before `levels` were taken: the
    /// scene's light budget, rounded up, where its lists may leave lights out
    /// ([`judge::forgiven_darkening`]).
    pub forgiven_darkening: u8,
    /// How many compared pixels a translucent fragment is blended into.
    pub blended: usize,
    /// The share of the other compared pixels more than one level off: what
    /// [`CrossCheck::failures`] holds to the bound's share.
    pub unblended_share_over_one: f64,
    /// The largest difference between the Rgba32Float target and the f64 reference over
    /// the compared pixels away from silhouettes (see [`away_from_silhouettes`]), in
    /// 8-bit levels (unquantized).
    pub float_max_levels: f64,
    /// The mean of that difference.
    pub float_mean_levels: f64,
    /// The largest float difference over every compared pixel, silhouettes included.
    pub float_max_levels_all: f64,
    /// GPU setup + first frame.
    pub gpu_time: Duration,
    /// CPU reference time.
    pub cpu_time: Duration,
}

impl CrossCheck {
    /// Every way this check falls outside [`Bound::CROSS_CHECK`]; empty when it passes.
    ///
    /// A blended pixel is held to the largest difference only, not to the share within
    /// one level: the GPU rounds the colour behind it to 8 bits before blending, and
    /// Vulkan blends an 8-bit target at that precision, so it may be a level further from
    /// the reference's colour (rounded once) than an opaque pixel is.
    pub fn failures(&self) -> Vec<Failure> {
        let judged = Comparison {
            share_over_one: self.unblended_share_over_one,
            per_pixel: Vec::new(),
            ..self.levels
        };
        judge(
            &judged,
            self.coverage.covered,
            Some(&self.coverage),
            &Bound::CROSS_CHECK,
        )
    }
}

/// Compares what each pixel shows: the reference's (object, triangle) against the GPU's
/// primitive ids. Returns the mask of pixels showing the same primitive.
pub fn agreement(frame: &Frame, gpu_ids: &[[u32; 2]]) -> (Vec<bool>, CoverageAgreement) {
    let mut c = CoverageAgreement {
        covered: 0,
        same_primitive: 0,
        ill_conditioned: 0,
        lod_undecided: 0,
        mismatched: 0,
        unexplained: 0,
        fragile: frame.fragile.iter().filter(|&&f| f).count(),
    };
    let mask = (0..frame.object.len())
        .map(|p| {
            let cpu = [frame.object[p], frame.triangle[p]];
            let background = phongc_reference::BACKGROUND;
            let gpu = gpu_ids[p].map(|id| if id == NO_PRIMITIVE { background } else { id });
            let covered = cpu[0] != background || gpu[0] != background;
            c.covered += usize::from(covered);
            let same = covered && cpu == gpu;
            let defined = same && !frame.ill_conditioned[p];
            let compared = defined && !frame.lod_undecided[p];
            c.same_primitive += usize::from(compared);
            c.ill_conditioned += usize::from(same && !defined);
            c.lod_undecided += usize::from(defined && !compared);
            if covered && !same {
                c.mismatched += 1;
                c.unexplained += usize::from(!frame.fragile[p]);
            }
            compared
        })
        .collect();
    (mask, c)
}

/// Renders `scene` on the GPU (8-bit and float targets, and primitive ids) and with the
/// CPU reference, and compares them where both drew the same primitive.
pub fn cross_check(
    gpu: &Gpu,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<CrossCheck, RenderError> {
    // One compilation serves both targets.
    let shaders = phongc::compile_scene(scene)?;
    let shaders: Vec<&CompiledShader> = shaders.iter().collect();
    let start = Instant::now();
    // The 8-bit renderer draws the primitive ids too: its meshes are uploaded once.
    let renderer = SceneRenderer::<Rgba8>::new(gpu, scene, &shaders, width, height)?;
    let gpu_bytes = renderer.draw()?;
    let gpu_time = start.elapsed();
    let ids = renderer.draw_primitives()?;
    let gpu_floats =
        SceneRenderer::<Rgba32Float>::new(gpu, scene, &shaders, width, height)?.draw()?;
    let start = Instant::now();
    let frame = phongc_reference::render(scene, width, height)?;
    let cpu_time = start.elapsed();
    let cpu = frame_rgba8(&frame);
    let (mask, coverage) = agreement(&frame, &ids);
    let forgiven = judge::forgiven_darkening(scene);
    let levels = phongc_image::compare_by(&mask, |p, c| {
        judge::difference(gpu_bytes[4 * p + c], cpu.data[4 * p + c], forgiven)
    });
    let (mut blended, mut unblended, mut unblended_over_one) = (0, 0, 0);
    for p in (0..mask.len()).filter(|&p| mask[p]) {
        if frame.blended[p] {
            blended += 1;
        } else {
            unblended += 1;
            unblended_over_one += usize::from(levels.per_pixel[p] > 1);
        }
    }
    let unblended_share_over_one = unblended_over_one as f64 / unblended.max(1) as f64;
    let interior = away_from_silhouettes(&frame);
    let (mut float_max, mut float_max_all, mut float_sum, mut count) = (0.0f64, 0.0f64, 0.0, 0);
    for (i, reference) in frame.color.iter().enumerate().filter(|(i, _)| mask[*i]) {
        for c in 0..3 {
            let d = (f64::from(gpu_floats[4 * i + c]) - reference[c]).abs() * 255.0;
            float_max_all = float_max_all.max(d);
            if interior[i] {
                float_max = float_max.max(d);
                float_sum += d;
                count += 1;
            }
        }
    }
    Ok(CrossCheck {
        gpu: Rgba8Image {
            width,
            height,
            data: gpu_bytes,
        },
        cpu,
        mask,
        coverage,
        levels,
        forgiven_darkening: forgiven,
        blended,
        unblended_share_over_one,
        float_max_levels: float_max,
        float_mean_levels: float_sum / count.max(1) as f64,
        float_max_levels_all: float_max_all,
        gpu_time,
        cpu_time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use phongc_reference::BACKGROUND;

    /// A 4-pixel frame: pixel 0 background, 1–3 object 0 triangles 5, 6, 7; pixel 3 fragile.
    fn frame() -> Frame {
        Frame {
            width: 4,
            height: 1,
            color: vec![glam::DVec3::ZERO; 4],
            object: vec![BACKGROUND, 0, 0, 0],
            triangle: vec![BACKGROUND, 5, 6, 7],
            fragile: vec![false, false, false, true],
            ill_conditioned: vec![false; 4],
            lod_undecided: vec![false; 4],
            blended: vec![false; 4],
            output: phongc::program::Output::Linear,
        }
    }

    #[test]
    fn only_pixels_showing_the_same_primitive_are_compared() {
        let none = [NO_PRIMITIVE; 2];
        let (mask, c) = agreement(&frame(), &[none, [0, 5], [0, 6], [0, 9]]);
        assert_eq!(mask, [false, true, true, false]);
        assert_eq!((c.covered, c.same_primitive, c.mismatched), (3, 2, 1));
        // Pixel 3 differs but is fragile: explained.
        assert_eq!(c.unexplained, 0);
        // The GPU drawing where the reference shows background, robustly: unexplained.
        let (_, c) = agreement(&frame(), &[[0, 1], [0, 5], [0, 6], [0, 7]]);
        assert_eq!((c.covered, c.mismatched, c.unexplained), (4, 1, 1));
    }

    #[test]
    fn the_compared_share_and_its_failure() {
        let none = [NO_PRIMITIVE; 2];
        let (_, c) = agreement(&frame(), &[none, [0, 5], [1, 6], [1, 7]]);
        assert!((c.compared_share() - 1.0 / 3.0).abs() < 1e-12);
        assert!(c.compared_share() < Bound::CROSS_CHECK.min_compared_share);
        let (_, empty) = agreement(&frame(), &[none; 4]);
        assert_eq!(empty.same_primitive, 0);
    }
}
