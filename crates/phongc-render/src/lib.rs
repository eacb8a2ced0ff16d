//! Rendering a scene of a compiled program on the GPU (the generated shaders through wgpu)
//! or with the CPU reference, and the cross-check between the two.

#![warn(missing_docs)]

use phongc::program::{Model, Scene};
use phongc::{Compilation, CompiledShader};
use phongc_gpu::{ColorFormat, Gpu, GpuError, GpuImage, PipelineShader, SceneRenderer};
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

/// The compiled shaders of `scene`'s objects, in object order.
pub fn scene_shaders<'s>(shaders: &'s [CompiledShader], scene: &Scene) -> Vec<&'s CompiledShader> {
    scene
        .objects
        .iter()
        .filter_map(|object| {
            let name = format!("{}.{}", scene.name, object.name);
            shaders.iter().find(|s| s.name() == name)
        })
        .collect()
}

/// A GPU render with its timings.
pub struct GpuRender {
    /// The image.
    pub image: GpuImage,
    /// Setting up: uploading, building pipelines.
    pub setup: Duration,
    /// The first draw, which compiles the pipelines in the driver, and readback.
    pub first_frame: Duration,
}

/// Renders `scene` on the GPU with the program's generated shaders.
pub fn render_gpu(
    gpu: &Gpu,
    scene: &Scene,
    shaders: &[CompiledShader],
    width: u32,
    height: u32,
    format: ColorFormat,
) -> Result<GpuRender, RenderError> {
    let start = Instant::now();
    let renderer = SceneRenderer::new(
        gpu,
        scene,
        &scene_shaders(shaders, scene),
        width,
        height,
        format,
    )?;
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
pub fn uber_renderer<'g>(
    gpu: &'g Gpu,
    scene: &Scene,
    uber: &phongc::CompiledUber,
    width: u32,
    height: u32,
    format: ColorFormat,
) -> Result<SceneRenderer<'g>, RenderError> {
    let shaders = vec![PipelineShader::from(uber); scene.objects.len()];
    Ok(SceneRenderer::with_shaders(
        gpu, scene, &shaders, width, height, format,
    )?)
}

/// The CPU reference image as 8-bit RGBA.
pub fn frame_rgba8(frame: &Frame) -> Rgba8Image {
    let mut data = Vec::with_capacity(frame.color.len() * 4);
    for c in &frame.color {
        data.extend([quantize(c.x), quantize(c.y), quantize(c.z), 255]);
    }
    Rgba8Image {
        width: frame.width,
        height: frame.height,
        data,
    }
}

/// The pixels the cross-check compares: those not next to a discontinuity of the CPU
/// reference image. A discontinuity is a silhouette (a neighbour of the 3 × 3 block shows
/// another object or the background) and, for flat shading, a triangle edge, where the
/// colour jumps by design and a sub-pixel difference in edge placement flips a pixel
/// between two flat colours.
pub fn comparison_mask(scene: &Scene, frame: &Frame) -> Vec<bool> {
    let (w, h) = (frame.width as i64, frame.height as i64);
    let at = |x: i64, y: i64| (y * w + x) as usize;
    let mut mask = vec![false; frame.object.len()];
    for y in 0..h {
        for x in 0..w {
            let i = at(x, y);
            let object = frame.object[i];
            if object == phongc_reference::BACKGROUND {
                continue;
            }
            let flat = scene.objects[object as usize].model == Model::Flat;
            let mut interior = true;
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= w || ny >= h {
                        interior = false;
                        continue;
                    }
                    let j = at(nx, ny);
                    if frame.object[j] != object || (flat && frame.triangle[j] != frame.triangle[i])
                    {
                        interior = false;
                    }
                }
            }
            mask[i] = interior;
        }
    }
    mask
}

/// The result of rendering one scene on both devices.
pub struct CrossCheck {
    /// The 8-bit GPU image.
    pub gpu: Rgba8Image,
    /// The 8-bit CPU reference image.
    pub cpu: Rgba8Image,
    /// Which pixels were compared.
    pub mask: Vec<bool>,
    /// GPU (Rgba8Unorm target) against CPU, in 8-bit levels.
    pub levels: Comparison,
    /// The largest difference between the Rgba32Float target and the f64 reference over
    /// the compared pixels, in 8-bit levels (unquantized).
    pub float_max_levels: f64,
    /// The mean of that difference.
    pub float_mean_levels: f64,
    /// GPU setup + first frame.
    pub gpu_time: Duration,
    /// CPU reference time.
    pub cpu_time: Duration,
}

/// Renders `scene` on the GPU (8-bit and float targets) and with the CPU reference and
/// compares them.
pub fn cross_check(
    gpu: &Gpu,
    scene: &Scene,
    shaders: &[CompiledShader],
    width: u32,
    height: u32,
) -> Result<CrossCheck, RenderError> {
    let start = Instant::now();
    let gpu8 = render_gpu(gpu, scene, shaders, width, height, ColorFormat::Rgba8)?;
    let gpu_time = start.elapsed();
    let float = render_gpu(gpu, scene, shaders, width, height, ColorFormat::Rgba32Float)?;
    let start = Instant::now();
    let frame = phongc_reference::render(scene, width, height)?;
    let cpu_time = start.elapsed();
    let cpu = frame_rgba8(&frame);
    let GpuImage::Rgba8(gpu_bytes) = gpu8.image else {
        unreachable!("an Rgba8 render returns bytes")
    };
    let GpuImage::Rgba32Float(gpu_floats) = float.image else {
        unreachable!("a float render returns floats")
    };
    let mask = comparison_mask(scene, &frame);
    let levels = phongc_image::compare(&gpu_bytes, &cpu.data, &mask);
    let (mut float_max, mut float_sum, mut count) = (0.0f64, 0.0f64, 0usize);
    for (i, reference) in frame.color.iter().enumerate().filter(|(i, _)| mask[*i]) {
        for c in 0..3 {
            let d = (f64::from(gpu_floats[4 * i + c]) - reference[c]).abs() * 255.0;
            float_max = float_max.max(d);
            float_sum += d;
            count += 1;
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
        levels,
        float_max_levels: float_max,
        float_mean_levels: float_sum / count.max(1) as f64,
        gpu_time,
        cpu_time,
    })
}
