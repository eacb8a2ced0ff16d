//! The served program as the page sees it: every `.phong` file under the root, with the
//! page's unsaved edits in place of what is on disk, checked and compiled as `phongc
//! build` would (GLSL in the WebGL2 dialect, ES 3.00).

use crate::files::{FileError, Root};
use serde::Serialize;
use std::collections::BTreeMap;

/// The most unsaved files one request may carry.
pub const MAX_EDITS: usize = 256;

/// The largest image the page may ask the CPU reference for, per side.
pub const MAX_IMAGE_SIDE: u32 = 1024;

/// Why the program could not be compiled for the page.
#[derive(Debug, thiserror::Error)]
pub enum ProgramError {
    /// A file could not be read, or an edit names a path the page may not write.
    #[error(transparent)]
    File(#[from] FileError),
    /// More unsaved files than [`MAX_EDITS`].
    #[error("{0} edited files in one request; at most {MAX_EDITS}")]
    TooManyEdits(usize),
    /// An edit is not a `.phong` file.
    #[error("`{0}`: only .phong files are part of the program")]
    NotProgram(String),
    /// The program has errors, so there is nothing to draw.
    #[error("the program has errors")]
    HasErrors,
    /// No scene of that name.
    #[error("no scene `{0}`")]
    NoScene(String),
    /// No object of that index in the scene.
    #[error("no object {1} in scene `{0}`")]
    NoObject(String, usize),
    /// No `shader` block of that name without a material.
    #[error(
        "no shader `{0}` whose coefficients are a uniform (a `shader` block without a material)"
    )]
    NoShader(String),
    /// A preview's coefficients cannot be written as a program (not finite).
    #[error("the coefficients: {0}")]
    BadCoefficients(phongc_front::PrintError),
    /// The image asked for is empty or too large.
    #[error("{0}×{1} is not a size from 1×1 to {MAX_IMAGE_SIDE}×{MAX_IMAGE_SIDE}")]
    BadSize(u32, u32),
    /// The image the page sent is not one of the size it names.
    #[error("the image: {0}")]
    BadImage(String),
    /// The pixel asked about is not in the image, or the scene's textures cannot be read.
    #[error(transparent)]
    Probe(#[from] phongc_reference::ProbeError),
    /// Generating or rendering failed.
    #[error("{0}")]
    Generate(String),
}

/// One diagnostic, located for the editor.
#[derive(Debug, Serialize)]
pub struct Located {
    /// `error` or `warning`.
    pub severity: &'static str,
    /// Its code, e.g. `E0016`.
    pub code: &'static str,
    /// The headline.
    pub message: String,
    /// The file, relative to the root (`<library>` for the built-in one).
    pub file: String,
    /// 1-based line and column of the span's start.
    pub line: usize,
    /// See `line`.
    pub column: usize,
    /// Byte offsets of the span in the file.
    pub start: usize,
    /// See `start`.
    pub end: usize,
    /// The suggestion, if any.
    pub help: Option<String>,
}

/// One generated file.
#[derive(Debug, Serialize)]
pub struct Output {
    /// Its name, as `phongc build` writes it.
    pub name: String,
    /// Its text; SPIR-V disassembled (as `spirv-dis` writes it, roughly).
    pub text: String,
}

/// What the page shows of a program.
#[derive(Debug, Serialize)]
pub struct Checked {
    /// Every diagnostic as the terminal prints it (without colour).
    pub report: String,
    /// The same, located.
    pub diagnostics: Vec<Located>,
    /// The scenes, by name.
    pub scenes: Vec<String>,
    /// Every file `phongc build` would write, the manifest last.
    pub outputs: Vec<Output>,
    /// Why outputs are missing where the program has no errors but generation failed.
    pub generate_error: Option<String>,
    /// The controls of the scene the request named.
    pub controls: Vec<crate::controls::Control>,
    /// The `shader` blocks whose coefficients are a uniform, which can be previewed.
    pub previews: Vec<String>,
}

/// What a drawing request draws: the program (with the preview scene where one is asked
/// for), the scene, and the declared shader every object is drawn with, if any.
pub struct Drawn {
    /// The program.
    pub compilation: phongc::Compilation,
    /// The scene to draw.
    pub scene: String,
    /// For a preview, the `shader` block drawing it.
    pub shader: Option<String>,
}

/// The program under `root` with `edits`, ready to draw `scene`, or `preview`'s scene.
pub fn drawn(
    root: &Root,
    edits: &BTreeMap<String, String>,
    scene: &str,
    preview: Option<&crate::preview::Preview>,
) -> Result<Drawn, ProgramError> {
    let mut sources = sources(root, edits)?;
    let Some(preview) = preview else {
        return Ok(Drawn {
            compilation: compile_sources(root, sources),
            scene: scene.to_string(),
            shader: None,
        });
    };
    let plain = compile_sources(root, sources.clone());
    let program = plain.program().ok_or(ProgramError::HasErrors)?;
    let shader = program
        .declared_shaders
        .iter()
        .find(|s| s.name == preview.shader && s.material.is_none())
        .ok_or_else(|| ProgramError::NoShader(preview.shader.clone()))?;
    sources.push(phongc::Source {
        name: "<preview>".into(),
        text: crate::preview::source(shader, &preview.coefficients)
            .map_err(ProgramError::BadCoefficients)?,
        dir: root.dir().to_path_buf(),
    });
    Ok(Drawn {
        compilation: compile_sources(root, sources),
        scene: crate::preview::SCENE.to_string(),
        shader: Some(preview.shader.clone()),
    })
}

/// `sources` compiled confined to `root`.
pub fn compile_sources(root: &Root, sources: Vec<phongc::Source>) -> phongc::Compilation {
    let options = phongc::CompileOptions {
        confinement: Some(phongc::Confinement::Served(root.dir().to_path_buf())),
        ..Default::default()
    };
    phongc::compile_with(sources, &options)
}

/// The controls the page offers for `scene` of `compilation` (compiled from `sources`).
pub fn controls(
    sources: &[phongc::Source],
    compilation: &phongc::Compilation,
    scene: &str,
) -> Vec<crate::controls::Control> {
    let Some(scene) = compilation.program().and_then(|p| p.scene(scene)) else {
        return Vec::new();
    };
    let materials: Vec<String> = scene
        .objects
        .iter()
        .map(|o| o.material.name.clone())
        .collect();
    let files: Vec<_> = sources
        .iter()
        // A copy of the built-in library (`shaders/materials.phong` served from a
        // checkout) is not loaded by the compiler; editing it would redefine every
        // built-in material, so it offers no controls.
        .filter(|s| s.text != phongc::LIBRARY_SOURCE)
        .map(|s| {
            let mut ignored = Vec::new();
            (
                s.name.clone(),
                phongc_front::parse(0, &s.text, &mut ignored),
            )
        })
        .collect();
    crate::controls::controls(&files, &scene.name, &materials)
}

/// The program's sources: every `.phong` file under `root`, `edits` in place of theirs.
pub fn sources(
    root: &Root,
    edits: &BTreeMap<String, String>,
) -> Result<Vec<phongc::Source>, ProgramError> {
    if edits.len() > MAX_EDITS {
        return Err(ProgramError::TooManyEdits(edits.len()));
    }
    for path in edits.keys() {
        if !path.ends_with(".phong") {
            return Err(ProgramError::NotProgram(path.clone()));
        }
        root.resolve(path)?;
    }
    let mut names: Vec<String> = root
        .list()?
        .into_iter()
        .filter(|p| p.ends_with(".phong"))
        .collect();
    names.extend(
        edits
            .keys()
            .filter(|p| !names.contains(p))
            .cloned()
            .collect::<Vec<_>>(),
    );
    names.sort();
    let mut sources = Vec::new();
    for name in names {
        let path = root.resolve(&name)?;
        let text = match edits.get(&name) {
            Some(text) => text.clone(),
            None => root.read(&name)?.0,
        };
        let dir = path.parent().unwrap_or(root.dir()).to_path_buf();
        sources.push(phongc::Source { name, text, dir });
    }
    Ok(sources)
}

/// The page's view of `compilation`.
pub fn checked(compilation: &phongc::Compilation) -> Checked {
    let map = &compilation.sources;
    let diagnostics = compilation
        .diagnostics
        .iter()
        .map(|d| {
            let span = d.primary.span;
            let (line, column) = map.line_column(span);
            Located {
                severity: match d.severity() {
                    phongc::Severity::Error => "error",
                    phongc::Severity::Warning => "warning",
                },
                code: d.code.as_str(),
                message: d.message.clone(),
                file: map.name(span.file).to_string(),
                line,
                column,
                start: span.range().start,
                end: span.range().end,
                help: d.help.clone(),
            }
        })
        .collect();
    let scenes = compilation
        .program()
        .map(|p| p.scenes.iter().map(|s| s.name.clone()).collect())
        .unwrap_or_default();
    let (outputs, generate_error) = if compilation.has_errors() {
        (Vec::new(), None)
    } else {
        let options =
            phongc::BuildOptions::new(phongc::Targets::ALL).glsl(phongc::GlslVersion::Es300);
        match compilation.build_outputs(&options) {
            Ok(files) => (files.into_iter().map(output).collect(), None),
            Err(e) => (Vec::new(), Some(e.to_string())),
        }
    };
    Checked {
        report: compilation.render_diagnostics(),
        diagnostics,
        scenes,
        outputs,
        generate_error,
        controls: Vec::new(),
        previews: compilation
            .program()
            .map(crate::preview::previewable)
            .unwrap_or_default(),
    }
}

fn output(file: phongc::OutputFile) -> Output {
    let text = if file.name.ends_with(".spv") {
        disassembled(&file.bytes)
    } else {
        String::from_utf8_lossy(&file.bytes).into_owned()
    };
    Output {
        name: file.name,
        text,
    }
}

/// SPIR-V as text, or why it cannot be read as SPIR-V (naga validated it, so that would
/// be a bug, shown rather than hidden).
fn disassembled(bytes: &[u8]) -> String {
    use rspirv::binary::Disassemble;
    match rspirv::dr::load_bytes(bytes) {
        Ok(module) => module.disassemble(),
        Err(e) => format!(
            "; SPIR-V that rspirv cannot read ({e}); {} bytes",
            bytes.len()
        ),
    }
}

/// `width` × `height`, if it is a size the page may ask for.
pub(crate) fn check_size(width: u32, height: u32) -> Result<(), ProgramError> {
    let side = 1..=MAX_IMAGE_SIDE;
    if side.contains(&width) && side.contains(&height) {
        Ok(())
    } else {
        Err(ProgramError::BadSize(width, height))
    }
}

/// The CPU reference's frame of `scene` at `width` × `height`.
/// The witness name the page gives its WebGPU image.
pub const WEBGPU: &str = "webgpu";

/// The CPU reference's frame of `scene`, and the darkening a light-list renderer of it is
/// forgiven (`phongc_render::forgiven_darkening`).
fn reference_frame(
    compilation: &phongc::Compilation,
    scene: &str,
    width: u32,
    height: u32,
) -> Result<(phongc_reference::Frame, u8), ProgramError> {
    check_size(width, height)?;
    let program = compilation.program().ok_or(ProgramError::HasErrors)?;
    let scene = program
        .scene(scene)
        .ok_or_else(|| ProgramError::NoScene(scene.to_string()))?;
    let frame = phongc_reference::render(scene, width, height)
        .map_err(|e| ProgramError::Generate(e.to_string()))?;
    Ok((frame, phongc_render::forgiven_darkening(scene)))
}

/// The CPU reference's image of `scene`, as PNG.
pub fn reference_png(
    compilation: &phongc::Compilation,
    scene: &str,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, ProgramError> {
    let (frame, _) = reference_frame(compilation, scene, width, height)?;
    phongc_render::frame_rgba8(&frame)
        .to_png()
        .map_err(|e| ProgramError::Generate(e.to_string()))
}

/// A pixel explained (docs/language.md, "Why is this pixel this colour?"), with the names
/// of the scene's lights, which the record gives by index.
#[derive(Debug, Serialize)]
pub struct Probed {
    /// The CPU reference's record of the pixel.
    pub probe: phongc_reference::Probe,
    /// Each light's name, in scene order.
    pub lights: Vec<String>,
    /// The light list the pixel's dynamic shader reads, from phongc-host; `None` where
    /// its object's lights are baked.
    pub list: Option<phongc_render::ProbedLights>,
}

/// Pixel (`x`, `y`) of `scene` at `width` × `height`, explained by the CPU reference.
pub fn probe(
    compilation: &phongc::Compilation,
    scene: &str,
    (width, height): (u32, u32),
    (x, y): (u32, u32),
) -> Result<Probed, ProgramError> {
    check_size(width, height)?;
    let program = compilation.program().ok_or(ProgramError::HasErrors)?;
    let scene = program
        .scene(scene)
        .ok_or_else(|| ProgramError::NoScene(scene.to_string()))?;
    let probe = phongc_reference::probe(scene, (width, height), (x, y))?;
    Ok(Probed {
        list: phongc_render::probed_lights(scene, &probe),
        probe,
        lights: scene.lights.iter().map(|l| l.name.clone()).collect(),
    })
}

/// The four terms of the reference's image apart (emissive, ambient, diffuse, specular):
/// each linear, clamped to [0, 1] and quantized, as PNG, base64.
#[derive(Debug, Serialize)]
pub struct Terms {
    /// ke.
    pub emissive: String,
    /// ka · ambient and each light's ambient term.
    pub ambient: String,
    /// Each light's diffuse term.
    pub diffuse: String,
    /// Each light's specular term.
    pub specular: String,
}

/// `scene`'s term images at `width` × `height` (phongc_reference::term_images).
pub fn terms(
    compilation: &phongc::Compilation,
    scene: &str,
    width: u32,
    height: u32,
) -> Result<Terms, ProgramError> {
    use base64::Engine;
    check_size(width, height)?;
    let program = compilation.program().ok_or(ProgramError::HasErrors)?;
    let scene = program
        .scene(scene)
        .ok_or_else(|| ProgramError::NoScene(scene.to_string()))?;
    let images = phongc_reference::term_images(scene, width, height)
        .map_err(|e| ProgramError::Generate(e.to_string()))?;
    let png = |colors: &[glam::DVec3]| -> Result<String, ProgramError> {
        let mut image = phongc_image::Rgba8Image::filled(width, height, [0, 0, 0, 255]);
        for (p, c) in colors.iter().enumerate() {
            let level = |v: f64| phongc_image::quantize(v);
            let (x, y) = (p as u32 % width, p as u32 / width);
            image.set(x, y, [level(c.x), level(c.y), level(c.z), 255]);
        }
        let bytes = image
            .to_png()
            .map_err(|e| ProgramError::Generate(e.to_string()))?;
        Ok(base64::engine::general_purpose::STANDARD.encode(bytes))
    };
    Ok(Terms {
        emissive: png(&images.emissive)?,
        ambient: png(&images.ambient)?,
        diffuse: png(&images.diffuse)?,
        specular: png(&images.specular)?,
    })
}

/// The server's one GPU device for timing frames, opened by the first request that times
/// one (opening a device takes longer than the frames it times); `None` where there is
/// no adapter.
fn shared_gpu() -> Option<&'static phongc_gpu::Gpu> {
    static GPU: std::sync::OnceLock<Option<phongc_gpu::Gpu>> = std::sync::OnceLock::new();
    GPU.get_or_init(|| phongc_gpu::Gpu::new().ok()).as_ref()
}

/// One object of a scene drawn under one model, for the page's four models side by side.
#[derive(Debug, Serialize)]
pub struct ModelView {
    /// The model.
    pub model: &'static str,
    /// The CPU reference's image of the scene with the object under this model, PNG,
    /// base64.
    pub image: String,
    /// The largest difference from its Phong image, in 8-bit levels, over the pixels the
    /// object covers in both.
    pub max_levels: u8,
    /// The mean difference there.
    pub mean_levels: f64,
    /// The median of five GPU frames of the scene (lavapipe here), drawn and read back, in
    /// milliseconds; `None` without a Vulkan adapter.
    pub gpu_ms: Option<f64>,
}

/// The scene with object `object` under each of flat, Gouraud, Phong and Blinn: the
/// reference's image, its difference from Phong, and its GPU frame time.
pub fn models(
    compilation: &phongc::Compilation,
    scene: &str,
    (width, height): (u32, u32),
    object: usize,
) -> Result<Vec<ModelView>, ProgramError> {
    use base64::Engine;
    use phongc::program::Model;
    check_size(width, height)?;
    let program = compilation.program().ok_or(ProgramError::HasErrors)?;
    let scene = program
        .scene(scene)
        .ok_or_else(|| ProgramError::NoScene(scene.to_string()))?;
    if object >= scene.objects.len() {
        return Err(ProgramError::NoObject(scene.name.clone(), object));
    }
    let generate = |e: &dyn std::fmt::Display| ProgramError::Generate(e.to_string());
    let gpu = shared_gpu();
    let models = [Model::Flat, Model::Gouraud, Model::Phong, Model::Blinn];
    let mut drawn = Vec::new();
    for model in models {
        let mut variant = scene.clone();
        variant.objects[object].model = model;
        let frame = phongc_reference::render(&variant, width, height).map_err(|e| generate(&e))?;
        let gpu_ms = gpu.and_then(|gpu| {
            let renderer =
                phongc_render::scene_renderer::<phongc_gpu::Rgba8>(gpu, &variant, width, height)
                    .ok()?;
            let mut times: Vec<f64> = (0..5)
                .filter_map(|_| {
                    let start = std::time::Instant::now();
                    renderer.draw().ok()?;
                    Some(start.elapsed().as_secs_f64() * 1e3)
                })
                .collect();
            times.sort_by(f64::total_cmp);
            times.get(times.len() / 2).copied()
        });
        drawn.push((model, frame, gpu_ms));
    }
    let phong = phongc_render::frame_rgba8(&drawn[2].1).data;
    drawn
        .iter()
        .map(|(model, frame, gpu_ms)| {
            let image = phongc_render::frame_rgba8(frame);
            let (mut max, mut sum, mut count) = (0u8, 0u64, 0u64);
            for p in 0..frame.object.len() {
                if frame.object[p] != object as u32 || drawn[2].1.object[p] != object as u32 {
                    continue;
                }
                for c in 0..3 {
                    let d = image.data[4 * p + c].abs_diff(phong[4 * p + c]);
                    max = max.max(d);
                    sum += u64::from(d);
                    count += 1;
                }
            }
            let png = image.to_png().map_err(|e| generate(&e))?;
            Ok(ModelView {
                model: phongc::vocabulary::Keyword::keyword(*model),
                image: base64::engine::general_purpose::STANDARD.encode(png),
                max_levels: max,
                mean_levels: sum as f64 / count.max(1) as f64,
                gpu_ms: *gpu_ms,
            })
        })
        .collect()
}

/// How far an image the page drew is from the CPU reference's, judged as an OpenGL host's
/// image is (`phongc_render::Bound::SAME_IMAGE`, away from silhouettes: the page draws no
/// primitive ids to tell which triangle a pixel shows).
#[derive(Debug, Serialize)]
pub struct Agreement {
    /// Covered pixels in the reference.
    pub covered: usize,
    /// Pixels compared.
    pub compared: usize,
    /// The largest difference from the reference's range over a pixel's neighbourhood,
    /// in 8-bit levels (`phongc_render::neighbourhood_comparison`): what is judged.
    pub max_levels: u8,
    /// The largest difference pixel for pixel, for information.
    pub max_levels_direct: u8,
    /// The share of compared pixels more than one level off.
    pub share_over_one: f64,
    /// The pixels (x, y) at the largest difference, at most 16.
    pub worst: Vec<[u32; 2]>,
    /// Why it falls outside the bound; empty when it passes.
    pub failures: Vec<String>,
    /// The bound, in words.
    pub bound: String,
    /// The difference heatmap, PNG, base64.
    pub heatmap: String,
}

/// The most images one request may have judged.
pub const MAX_IMAGES: usize = 4;

/// The reference's image of a scene and how far each image the page drew is from it.
#[derive(Debug, Serialize)]
pub struct Judged {
    /// The CPU reference's image, PNG, base64.
    pub reference: String,
    /// Each image's agreement, by the name the page gave it (`webgl2`, `webgpu`).
    pub agreements: BTreeMap<String, Agreement>,
}

/// Renders the reference's `scene` once, and judges each of `images` (by name: RGBA8
/// rows from the top, base64) against it.
pub fn compare(
    compilation: &phongc::Compilation,
    scene: &str,
    width: u32,
    height: u32,
    images: &BTreeMap<String, String>,
) -> Result<Judged, ProgramError> {
    use base64::Engine;
    let base64 = &base64::engine::general_purpose::STANDARD;
    if images.len() > MAX_IMAGES {
        return Err(ProgramError::BadImage(format!(
            "{} images in one request; at most {MAX_IMAGES}",
            images.len()
        )));
    }
    let (frame, forgiven) = reference_frame(compilation, scene, width, height)?;
    let reference = phongc_render::frame_rgba8(&frame);
    let interior = phongc_render::away_from_silhouettes(&frame);
    let covered = frame
        .object
        .iter()
        .filter(|&&o| o != phongc_reference::BACKGROUND)
        .count();
    let bound = phongc_render::Bound::SAME_IMAGE;
    let mut agreements = BTreeMap::new();
    for (name, pixels) in images {
        let image = base64
            .decode(pixels)
            .map_err(|e| ProgramError::BadImage(format!("{name}: {e}")))?;
        let expected = width as usize * height as usize * 4;
        if image.len() != expected {
            return Err(ProgramError::BadImage(format!(
                "{name}: {} bytes for {width}×{height} RGBA8 ({expected})",
                image.len()
            )));
        }
        let direct = phongc_image::compare(&image, &reference.data, &interior);
        // WebGPU draws a dynamic shader with its light lists, which may leave out lights
        // within the scene's budget; WebGL2's GLSL visits every light.
        let forgiven = if name == WEBGPU { forgiven } else { 0 };
        let levels = phongc_render::neighbourhood_comparison(&frame, &image, &interior, forgiven);
        let worst = (0..levels.per_pixel.len())
            .filter(|&p| levels.max_abs > 0 && levels.per_pixel[p] == levels.max_abs)
            .take(16)
            .map(|p| [p as u32 % width, p as u32 / width])
            .collect();
        let failures = phongc_render::judge(&levels, covered, None, &bound)
            .iter()
            .map(ToString::to_string)
            .collect();
        let heatmap = phongc_image::heatmap(&levels, &interior, width, height)
            .to_png()
            .map_err(|e| ProgramError::Generate(e.to_string()))?;
        let agreement = Agreement {
            covered,
            compared: levels.compared,
            max_levels: levels.max_abs,
            max_levels_direct: direct.max_abs,
            share_over_one: levels.share_over_one,
            worst,
            failures,
            bound: phongc_render::describe(&bound),
            heatmap: base64.encode(heatmap),
        };
        agreements.insert(name.clone(), agreement);
    }
    let png = reference
        .to_png()
        .map_err(|e| ProgramError::Generate(e.to_string()))?;
    Ok(Judged {
        reference: base64.encode(png),
        agreements,
    })
}
