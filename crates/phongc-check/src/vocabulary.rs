//! The language's vocabulary, written once: the keyword of every enumerated value
//! ([`Keyword`]), the properties and nested blocks each kind of block takes, and the
//! names an enumerated property accepts. The checker checks against these, the editor's
//! completion offers them and every writer of `.phong` text spells values with them, so
//! none of them can drift.

pub use crate::keywords::Keyword;
use crate::program::{LightColorForm, LightKind, Model, Output, PowerForm, SpecularForm, Viewer};
use phongc_front::BlockKind;

/// The properties of a `material` block.
const MATERIAL_PROPERTIES: &[&str] = &[
    "emissive",
    "ambient",
    "diffuse",
    "specular",
    "shininess",
    "alpha",
    "alpha_cutoff",
    "normal",
    "bump",
];

/// The properties of a `shader` block.
const SHADER_PROPERTIES: &[&str] = &[
    "material",
    "model",
    "specular",
    "power",
    "lights",
    "light_colors",
    "viewer",
    "two_sided",
    "back_material",
    "separate_specular",
];

/// The properties of a `light` block.
const LIGHT_PROPERTIES: &[&str] = &[
    "direction",
    "position",
    "color",
    "ambient",
    "diffuse",
    "specular",
    "attenuation",
    "spot_direction",
    "spot_cutoff",
    "spot_exponent",
    "range",
];

/// The properties of a `scene` block.
const SCENE_PROPERTIES: &[&str] = &["ambient", "background", "viewer", "light_budget", "output"];

/// The properties of a `camera` block.
const CAMERA_PROPERTIES: &[&str] = &["eye", "target", "up", "fov", "near", "far"];

/// The properties of a `object` block.
const OBJECT_PROPERTIES: &[&str] = &[
    "mesh",
    "material",
    "model",
    "specular",
    "power",
    "max_error",
    "two_sided",
    "back_material",
    "separate_specular",
    "lights",
    "translate",
    "rotate",
    "scale",
];

/// The properties a block of `kind` takes.
pub fn properties(kind: BlockKind) -> &'static [&'static str] {
    match kind {
        BlockKind::Material => MATERIAL_PROPERTIES,
        BlockKind::Shader => SHADER_PROPERTIES,
        BlockKind::Scene => SCENE_PROPERTIES,
        BlockKind::Camera => CAMERA_PROPERTIES,
        BlockKind::Light => LIGHT_PROPERTIES,
        BlockKind::Object => OBJECT_PROPERTIES,
    }
}

/// The blocks a block of `kind` may hold.
pub fn blocks(kind: BlockKind) -> &'static [BlockKind] {
    match kind {
        BlockKind::Scene => &BlockKind::IN_SCENE,
        _ => &[],
    }
}

/// The names `property` accepts as its value, where it takes one of a list.
pub fn choices(property: &str) -> Vec<&'static str> {
    fn names<T: Keyword>() -> Vec<&'static str> {
        T::ALL.iter().map(|v| v.keyword()).collect()
    }
    match property {
        "model" => names::<Option<Model>>(),
        "specular" => names::<SpecularForm>(),
        "power" => names::<PowerForm>(),
        "viewer" => names::<Viewer>(),
        "light_colors" => names::<LightColorForm>(),
        "output" => names::<Output>(),
        "two_sided" | "separate_specular" => names::<bool>(),
        "lights" => {
            let mut kinds = names::<LightKind>();
            kinds.push(crate::keywords::DYNAMIC);
            kinds
        }
        _ => Vec::new(),
    }
}
