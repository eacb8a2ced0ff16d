//! Measuring `model = auto`'s candidates with the CPU reference (the `auto` feature).

use super::{AutoChoice, Candidate, EVALUATION_SIZE, per_pixel};
use crate::stats::spirv_function_instructions;
use naga::ShaderStage;
use phongc_check::{Coefficient, Mesh, Model, Object, PowerForm, Scene, SpecularForm};
use phongc_reference::{BACKGROUND, SceneGeometry, rasterize_scene, shade_scene};
use sha2::{Digest, Sha256};
use std::path::Path;

/// The image side the cost's pixel count is scaled to.
const COST_SIZE: u32 = 512;
/// Changes whenever what is cached, or how it is measured, changes.
const CACHE_FORMAT: &str = "phongc-auto-measurements-1";

const POWERS: [PowerForm; 3] = [PowerForm::Exact, PowerForm::Squaring, PowerForm::Schlick];

fn candidates(specular: SpecularForm) -> impl Iterator<Item = (Model, PowerForm)> {
    [Model::Flat, Model::Gouraud, per_pixel(specular)]
        .into_iter()
        .flat_map(|model| POWERS.map(|power| (model, power)))
}

fn alone(scene: &Scene, object: &Object, model: Model, power: PowerForm) -> Scene {
    let mut one = object.clone();
    one.model = model;
    one.power = power;
    Scene {
        objects: vec![one],
        ..scene.clone()
    }
}

/// Vertex- and fragment-stage instruction counts of `object`'s shader as `model`/`power`.
fn stage_instructions(
    scene: &Scene,
    object: &Object,
    model: Model,
    power: PowerForm,
) -> Result<(f64, f64), crate::Error> {
    let mut shader = scene.object_shader(object);
    shader.model = model;
    shader.power = power;
    let plan = phongc_plan::plan(&shader);
    let internal = |e| crate::Error::internal(&plan.name, e);
    let validated = phongc_emit::validate(phongc_lower::lower(&plan)).map_err(internal)?;
    let count = |stage, entry| {
        phongc_emit::write_spirv_stage(&validated, stage, entry)
            .map(|words| spirv_function_instructions(&words) as f64)
            .map_err(internal)
    };
    Ok((
        count(ShaderStage::Vertex, phongc_lower::VERTEX_ENTRY)?,
        count(ShaderStage::Fragment, phongc_lower::FRAGMENT_ENTRY)?,
    ))
}

/// What rendering measures of one object: the candidates' errors (in [`candidates`]
/// order) and the pixels it covers at [`EVALUATION_SIZE`]².
#[derive(Clone, Debug, PartialEq)]
struct Measurements {
    errors: Vec<f64>,
    covered: usize,
}

impl Measurements {
    fn to_text(&self) -> String {
        let errors: Vec<String> = self.errors.iter().map(|e| format!("{e:?}")).collect();
        format!("{CACHE_FORMAT}\n{}\n{}\n", self.covered, errors.join(" "))
    }

    fn from_text(text: &str, count: usize) -> Option<Self> {
        let mut lines = text.lines();
        (lines.next()? == CACHE_FORMAT).then_some(())?;
        let covered = lines.next()?.parse().ok()?;
        let errors: Vec<f64> = lines
            .next()?
            .split(' ')
            .map(|e| e.parse().ok())
            .collect::<Option<_>>()?;
        (errors.len() == count).then_some(Measurements { errors, covered })
    }
}

/// Renders the object once and shades it as every candidate.
fn measure(scene: &Scene, object: &Object) -> Option<Measurements> {
    let size = EVALUATION_SIZE;
    let best = alone(scene, object, per_pixel(object.specular), PowerForm::Exact);
    let geometry = SceneGeometry::new(&best);
    let coverage = rasterize_scene(&best, &geometry, size, size);
    let truth = shade_scene(&best, &geometry, &coverage).ok()?;
    let n = size as usize;
    let covered_at = |x: usize, y: usize| coverage.object[y * n + x] != BACKGROUND;
    let interior: Vec<usize> = (1..n - 1)
        .flat_map(|y| (1..n - 1).map(move |x| (x, y)))
        .filter(|&(x, y)| (y - 1..=y + 1).all(|yy| (x - 1..=x + 1).all(|xx| covered_at(xx, yy))))
        .map(|(x, y)| y * n + x)
        .collect();
    let mut errors = Vec::new();
    for (model, power) in candidates(object.specular) {
        let color = shade_scene(&alone(scene, object, model, power), &geometry, &coverage).ok()?;
        errors.push(
            interior
                .iter()
                .map(|&i| 255.0 * (color[i] - truth[i]).abs().max_element())
                .fold(0.0, f64::max),
        );
    }
    Some(Measurements {
        errors,
        covered: coverage.object.iter().filter(|&&o| o != BACKGROUND).count(),
    })
}

/// The cache key: a hash of everything [`measure`] reads.
fn cache_key(scene: &Scene, object: &Object) -> String {
    let mut h = Sha256::new();
    h.update(CACHE_FORMAT);
    h.update(env!("CARGO_PKG_VERSION"));
    // Debug output of f64 round-trips exactly, so equal text means equal inputs.
    h.update(format!(
        "{EVALUATION_SIZE}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|",
        object.material,
        object.specular,
        object.transform,
        scene.lights,
        scene.camera,
        scene.ambient,
        scene.background,
        scene.viewer,
    ));
    let mesh = phongc_scene::build_mesh(&object.mesh);
    h.update(format!("{:?}|", std::mem::discriminant(&object.mesh)));
    hash_floats(&mut h, mesh.positions.iter().flatten());
    hash_floats(&mut h, mesh.normals.iter().flatten());
    hash_floats(&mut h, mesh.colors.iter().flatten());
    hash_floats(&mut h, mesh.uvs.iter().flatten());
    hash_words(&mut h, mesh.indices.iter().map(|i| i.to_le_bytes()));
    for c in [&object.material.diffuse, &object.material.ambient] {
        if let Coefficient::Texture { path, .. } = c {
            h.update(std::fs::read(path).unwrap_or_default());
        }
    }
    if let Mesh::Obj(obj) = &object.mesh {
        h.update(obj.path.as_os_str().as_encoded_bytes());
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

fn hash_floats<'a>(h: &mut Sha256, values: impl Iterator<Item = &'a f32>) {
    hash_words(h, values.map(|c| c.to_le_bytes()));
}

/// Hashes 4-byte words through a small buffer, so a million-triangle mesh is not copied.
fn hash_words(h: &mut Sha256, words: impl Iterator<Item = [u8; 4]>) {
    let mut buffer = Vec::with_capacity(1 << 16);
    let mut count = 0u64;
    for word in words {
        buffer.extend_from_slice(&word);
        count += 1;
        if buffer.len() == buffer.capacity() {
            h.update(&buffer);
            buffer.clear();
        }
    }
    h.update(&buffer);
    h.update(count.to_le_bytes());
}

/// The object's measurements, from `cache` when it holds them (and into it when not).
fn measurements(
    scene: &Scene,
    object: &Object,
    cache: Option<&Path>,
) -> Option<(Measurements, bool)> {
    let count = candidates(object.specular).count();
    let file = cache.map(|dir| dir.join(format!("auto-{}.txt", cache_key(scene, object))));
    if let Some(file) = &file
        && let Ok(text) = std::fs::read_to_string(file)
        && let Some(m) = Measurements::from_text(&text, count)
    {
        return Some((m, true));
    }
    let m = measure(scene, object)?;
    if let Some(file) = &file {
        // The cache only saves time: a directory that cannot be written costs a re-render.
        let _ = file
            .parent()
            .map(std::fs::create_dir_all)
            .transpose()
            .map(|_| crate::write_atomically(file, m.to_text().as_bytes()));
    }
    Some((m, false))
}

/// Why an object could not be measured.
pub(super) enum Unmeasured {
    /// A texture it names could not be decoded.
    Texture,
    /// A candidate's module was rejected by naga: a bug in phongc.
    Internal(crate::Error),
}

/// Measures (or recalls) every candidate for `object` and picks the cheapest in budget.
pub(super) fn choose_one(
    scene: &Scene,
    object: &Object,
    budget: f64,
    cache: Option<&Path>,
) -> Result<AutoChoice, Unmeasured> {
    let (measured, from_cache) = measurements(scene, object, cache).ok_or(Unmeasured::Texture)?;
    let vertices = phongc_scene::build_mesh(&object.mesh).vertex_count() as f64;
    let pixels = measured.covered as f64 * f64::from(COST_SIZE / EVALUATION_SIZE).powi(2);
    let mut candidates: Vec<Candidate> = candidates(object.specular)
        .zip(&measured.errors)
        .map(|((model, power), &max_error)| {
            let (vertex, fragment) = stage_instructions(scene, object, model, power)?;
            Ok(Candidate {
                model,
                power,
                max_error,
                cost: vertex * vertices + fragment * pixels,
            })
        })
        .collect::<Result<_, _>>()
        .map_err(Unmeasured::Internal)?;
    candidates.sort_by(|a, b| {
        a.cost
            .total_cmp(&b.cost)
            .then(a.max_error.total_cmp(&b.max_error))
    });
    // The per-pixel exact candidate is the reference itself (error 0), so one always
    // fits; the cheapest is the fallback should a budget be below every error.
    let chosen = candidates
        .iter()
        .position(|c| c.max_error <= budget)
        .unwrap_or(0);
    Ok(AutoChoice {
        scene: scene.name.clone(),
        object: object.name.clone(),
        budget,
        candidates,
        chosen,
        from_cache,
    })
}
