//! Previews of the shaders whose coefficients a host sets at run time (a `shader` block
//! without a material: ka, kd, ks, ke and n come from its material uniform): a sphere
//! under lights of the shader's kinds, drawn with the shader itself and the coefficients
//! of the page's controls, beside the CPU reference of the same scene.

use phongc::program::{
    LightColorForm, LightKind, LightSet, Model, PowerForm, Shader, SpecularForm, Viewer,
};
use serde::Deserialize;

/// The scene every preview is, by name.
pub const SCENE: &str = "phongc_preview";

/// The page's coefficients for the material uniform.
#[derive(Clone, Debug, Deserialize)]
pub struct Coefficients {
    /// ke.
    #[serde(default)]
    pub emissive: [f64; 3],
    /// ka.
    #[serde(default = "ambient")]
    pub ambient: [f64; 3],
    /// kd.
    #[serde(default = "diffuse")]
    pub diffuse: [f64; 3],
    /// ks.
    #[serde(default = "specular")]
    pub specular: [f64; 3],
    /// n.
    #[serde(default = "shininess")]
    pub shininess: f64,
}

fn ambient() -> [f64; 3] {
    [0.1, 0.1, 0.1]
}
fn diffuse() -> [f64; 3] {
    [0.6, 0.4, 0.3]
}
fn specular() -> [f64; 3] {
    [0.5, 0.5, 0.5]
}
fn shininess() -> f64 {
    32.0
}

/// A preview request: which shader, with what coefficients.
#[derive(Clone, Debug, Deserialize)]
pub struct Preview {
    /// The `shader` block's name.
    pub shader: String,
    /// Its material uniform's values.
    #[serde(default = "default_coefficients")]
    pub coefficients: Coefficients,
}

fn default_coefficients() -> Coefficients {
    Coefficients {
        emissive: [0.0; 3],
        ambient: ambient(),
        diffuse: diffuse(),
        specular: specular(),
        shininess: shininess(),
    }
}

fn rgb(c: [f64; 3]) -> String {
    // Written with every digit f64 has, so the reference reads exactly these values.
    format!("rgb({:?}, {:?}, {:?})", c[0], c[1], c[2])
}

/// The lights of a preview: one of each kind the shader bakes, in its order (every kind
/// for dynamic lights), placed so that each lights the sphere's front.
fn lights(shader: &Shader) -> String {
    let kinds = match &shader.lights {
        LightSet::Baked(kinds) => kinds.clone(),
        LightSet::Dynamic => vec![LightKind::Directional, LightKind::POINT, LightKind::SPOT],
    };
    let separate = shader.light_colors == LightColorForm::Separate;
    let colors = |i: usize| {
        let c = [[1.0, 0.95, 0.9], [0.5, 0.6, 0.9], [0.9, 0.8, 0.5]][i % 3];
        if separate {
            format!(
                "ambient = rgb(0.05, 0.05, 0.05); diffuse = {}; specular = rgb(1, 1, 1)",
                rgb(c)
            )
        } else {
            format!("color = {}", rgb(c))
        }
    };
    kinds
        .iter()
        .enumerate()
        .map(|(i, kind)| {
            let place = match kind {
                LightKind::Directional => "direction = (-1, -1, -1)".to_string(),
                LightKind::Point { .. } => format!(
                    "position = ({}, 2, 3); attenuation = (1, 0.05, 0)",
                    2.0 - i as f64
                ),
                LightKind::Spot { .. } => {
                    "position = (0, 3, 2); spot_direction = (0, -3, -2); spot_cutoff = 35; spot_exponent = 6"
                        .to_string()
                }
            };
            // A windowed kind's light has a range, well past the sphere it lights.
            let range = if kind.is_windowed() { "; range = 12" } else { "" };
            format!("    light l{i} {{ {place}{range}; {} }}\n", colors(i))
        })
        .collect()
}

/// The `.phong` text of `shader`'s preview scene with `c`: a material and a scene whose
/// one object is lit by the equation the shader evaluates.
pub fn source(shader: &Shader, c: &Coefficients) -> String {
    let model = match shader.model {
        Model::Flat => "flat",
        Model::Gouraud => "gouraud",
        Model::Phong => "phong",
        Model::Blinn => "blinn",
        Model::Unlit => "unlit",
    };
    let specular = match shader.specular {
        SpecularForm::Reflect => "reflect",
        SpecularForm::Halfway => "halfway",
    };
    let power = match shader.power {
        PowerForm::Exact => "exact",
        PowerForm::Squaring => "squaring",
        PowerForm::Schlick => "schlick",
    };
    let viewer = match shader.viewer {
        Viewer::Local => "local",
        Viewer::Infinite => "infinite",
    };
    format!(
        "material {SCENE}_material {{ emissive = {}; ambient = {}; diffuse = {}; specular = {}; shininess = {:?} }}\n\
         scene {SCENE} {{\n    ambient = rgb(0.2, 0.2, 0.2); viewer = {viewer}\n    \
         camera {{ eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }}\n{}    \
         object ball {{ mesh = sphere(48, 24); material = {SCENE}_material; model = {model}; \
         specular = {specular}; power = {power}; two_sided = {}; separate_specular = {} }}\n}}\n",
        rgb(c.emissive),
        rgb(c.ambient),
        rgb(c.diffuse),
        rgb(c.specular),
        c.shininess,
        lights(shader),
        shader.two_sided,
        shader.separate_specular,
    )
}

/// The declared shaders a preview can be drawn for: those without a material.
pub fn previewable(program: &phongc::program::Program) -> Vec<String> {
    program
        .declared_shaders
        .iter()
        .filter(|s| s.material.is_none())
        .map(|s| s.name.clone())
        .collect()
}
