//! `model = auto`: for each such scene object, the cheapest model and power form whose
//! measured error stays within the object's `max_error`.
//!
//! Each candidate (flat, Gouraud or per-pixel × exact, squaring or Schlick power) is
//! rendered by the CPU reference with the object alone in its scene, at
//! [`EVALUATION_SIZE`]². Its error is the largest difference, in 8-bit levels, from the
//! per-pixel exact-power rendering of the same mesh (the best this mesh allows), over the
//! pixels whose 3 × 3 neighbourhood the object covers. Its cost comes from the code the
//! compiler generates for it: vertex-stage SPIR-V instructions times the mesh's vertices,
//! plus fragment-stage instructions times the pixels the object covers at 512 × 512.

use crate::stats::function_instructions;
use naga::ShaderStage;
use phongc_check::{Model, Object, PowerForm, Program, Scene, Shader, ShaderOrigin, SpecularForm};

/// The side of the square image candidates are measured on.
pub const EVALUATION_SIZE: u32 = 128;
/// The image side the cost's pixel count is scaled to.
const COST_SIZE: u32 = 512;

/// One candidate's measurements.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Where the equation is evaluated.
    pub model: Model,
    /// How the specular power is computed.
    pub power: PowerForm,
    /// Its largest error against the per-pixel exact rendering, in 8-bit levels.
    pub max_error: f64,
    /// Estimated instructions per frame (see the module documentation).
    pub cost: f64,
}

/// What `model = auto` picked for one object, and from what.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoChoice {
    /// The scene.
    pub scene: String,
    /// The object.
    pub object: String,
    /// Its error budget, in levels.
    pub budget: f64,
    /// Every candidate measured, cheapest first.
    pub candidates: Vec<Candidate>,
    /// The index of the one picked.
    pub chosen: usize,
}

impl AutoChoice {
    /// The candidate picked.
    pub fn picked(&self) -> &Candidate {
        &self.candidates[self.chosen]
    }
}

fn per_pixel(specular: SpecularForm) -> Model {
    match specular {
        SpecularForm::Halfway => Model::Blinn,
        SpecularForm::Reflect => Model::Phong,
    }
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
) -> Option<(f64, f64)> {
    let shader = Shader {
        name: format!("{}.{}", scene.name, object.name),
        origin: ShaderOrigin::SceneObject {
            scene: scene.name.clone(),
            object: object.name.clone(),
        },
        material: Some(object.material.clone()),
        model,
        specular: object.specular,
        power,
        lights: scene.lights.iter().map(phongc_check::Light::kind).collect(),
        viewer: scene.viewer,
        span: scene.span,
    };
    let plan = phongc_plan::plan(&shader);
    let validated = phongc_emit::validate(phongc_lower::lower(&plan)).ok()?;
    let count = |stage, entry| {
        phongc_emit::write_spirv_stage(&validated, stage, entry)
            .ok()
            .map(|words| function_instructions(&words) as f64)
    };
    Some((
        count(ShaderStage::Vertex, phongc_lower::VERTEX_ENTRY)?,
        count(ShaderStage::Fragment, phongc_lower::FRAGMENT_ENTRY)?,
    ))
}

/// Measures every candidate for `object`; `None` when its mesh cannot be built.
fn choose_one(scene: &Scene, object: &Object, budget: f64) -> Option<AutoChoice> {
    let size = EVALUATION_SIZE;
    let best = per_pixel(object.specular);
    let truth =
        phongc_reference::render(&alone(scene, object, best, PowerForm::Exact), size, size).ok()?;
    let vertices = phongc_scene::build_mesh(&object.mesh).ok()?.positions.len() as f64;
    let n = size as usize;
    let covered = |x: usize, y: usize| truth.object[y * n + x] != phongc_reference::BACKGROUND;
    let interior: Vec<usize> = (1..n - 1)
        .flat_map(|y| (1..n - 1).map(move |x| (x, y)))
        .filter(|&(x, y)| (y - 1..=y + 1).all(|yy| (x - 1..=x + 1).all(|xx| covered(xx, yy))))
        .map(|(x, y)| y * n + x)
        .collect();
    let coverage = (0..n * n)
        .filter(|&i| truth.object[i] != phongc_reference::BACKGROUND)
        .count() as f64;
    let pixels = coverage * f64::from(COST_SIZE / size).powi(2);
    let mut candidates = Vec::new();
    for model in [Model::Flat, Model::Gouraud, best] {
        for power in [PowerForm::Exact, PowerForm::Squaring, PowerForm::Schlick] {
            let frame =
                phongc_reference::render(&alone(scene, object, model, power), size, size).ok()?;
            let max_error = interior
                .iter()
                .map(|&i| 255.0 * (frame.color[i] - truth.color[i]).abs().max_element())
                .fold(0.0, f64::max);
            let (vertex, fragment) = stage_instructions(scene, object, model, power)?;
            candidates.push(Candidate {
                model,
                power,
                max_error,
                cost: vertex * vertices + fragment * pixels,
            });
        }
    }
    candidates.sort_by(|a, b| {
        a.cost
            .total_cmp(&b.cost)
            .then(a.max_error.total_cmp(&b.max_error))
    });
    // The per-pixel exact candidate is the reference itself (error 0), so one always fits.
    let chosen = candidates.iter().position(|c| c.max_error <= budget)?;
    Some(AutoChoice {
        scene: scene.name.clone(),
        object: object.name.clone(),
        budget,
        candidates,
        chosen,
    })
}

/// Resolves every `model = auto` object of `program` in place (objects and their derived
/// shaders). An object whose mesh cannot be built keeps the per-pixel exact model; the
/// renderer reports the mesh error.
pub(crate) fn resolve(program: &mut Program) -> Vec<AutoChoice> {
    let mut choices = Vec::new();
    for s in 0..program.scenes.len() {
        for o in 0..program.scenes[s].objects.len() {
            let scene = &program.scenes[s];
            let object = &scene.objects[o];
            let Some(budget) = object.auto else { continue };
            let (model, power) = match choose_one(scene, object, budget) {
                Some(choice) => {
                    let picked = choice.picked();
                    let decided = (picked.model, picked.power);
                    choices.push(choice);
                    decided
                }
                None => (per_pixel(object.specular), PowerForm::Exact),
            };
            let name = format!("{}.{}", scene.name, object.name);
            let object = &mut program.scenes[s].objects[o];
            object.model = model;
            object.power = power;
            if let Some(shader) = program.shaders.iter_mut().find(|sh| sh.name == name) {
                shader.model = model;
                shader.power = power;
            }
        }
    }
    choices
}
