//! The values any shader's blocks are filled from (`CameraValues`, `LightValues`,
//! `LightsValues`, `MaterialValues`), written from the plan's fields: each member is one
//! field's, so a field added to the plan is a compile error here until it has one.

use phongc::plan::{CameraField, Field, LightField, LightsField, MaterialField};
use std::fmt::Write;

/// One member of a values struct.
struct Value {
    name: String,
    ty: &'static str,
    doc: &'static str,
}

/// `CameraValues`' members, in their order.
const CAMERA: [CameraField; 8] = [
    CameraField::ViewProj,
    CameraField::ModelViewProj,
    CameraField::Model,
    CameraField::NormalMatrix,
    CameraField::EyePosition,
    CameraField::ViewDirection,
    CameraField::LightListStart,
    CameraField::LightListLength,
];

fn camera(field: CameraField) -> Value {
    let (ty, doc) = match field {
        CameraField::ViewProj => ("[[f32; 4]; 4]", "World → clip."),
        CameraField::ModelViewProj => (
            "[[f32; 4]; 4]",
            "Object → clip (`view_proj · model`), for shaders that read no world position.",
        ),
        CameraField::Model => ("[[f32; 4]; 4]", "Object → world."),
        CameraField::NormalMatrix => (
            "[[f32; 4]; 3]",
            "The inverse transpose of `model`'s 3×3 (`super::mat3_columns`).",
        ),
        CameraField::EyePosition => ("[f32; 3]", "The eye, for a local viewer."),
        CameraField::ViewDirection => (
            "[f32; 3]",
            "normalize(eye − target), for an infinite viewer.",
        ),
        CameraField::LightListStart => (
            "f32",
            "A per-vertex dynamic shader's object list: its start in the lists buffer.",
        ),
        CameraField::LightListLength => ("f32", "Its length."),
    };
    Value {
        name: Field::Camera(field).name(),
        ty,
        doc,
    }
}

/// `LightValues`' members, in their order.
const LIGHT: [LightField; 12] = [
    LightField::ToLight,
    LightField::Halfway,
    LightField::Color,
    LightField::Ambient,
    LightField::Diffuse,
    LightField::Specular,
    LightField::Position,
    LightField::Attenuation,
    LightField::SpotDirection,
    LightField::SpotCosCutoff,
    LightField::SpotExponent,
    LightField::Range,
];

fn light(field: LightField) -> Value {
    let (ty, doc) = match field {
        LightField::ToLight => (
            "[f32; 3]",
            "A directional light's L = −normalize(direction).",
        ),
        LightField::Halfway => (
            "[f32; 3]",
            "H = normalize(L + V), for a directional light, an infinite viewer and the halfway form.",
        ),
        LightField::Color => ("[f32; 3]", "Its one colour (diffuse and specular)."),
        LightField::Ambient => ("[f32; 3]", "GL_AMBIENT."),
        LightField::Diffuse => ("[f32; 3]", "GL_DIFFUSE."),
        LightField::Specular => ("[f32; 3]", "GL_SPECULAR."),
        LightField::Position => ("[f32; 3]", "A point or spot light's position."),
        LightField::Attenuation => ("[f32; 3]", "(constant, linear, quadratic)."),
        LightField::SpotDirection => ("[f32; 3]", "A spot light's unit axis."),
        LightField::SpotCosCutoff => ("f32", "cos(cutoff)."),
        LightField::SpotExponent => ("f32", "The cone's exponent."),
        LightField::Range => (
            "f32",
            "A windowed light's range R: its attenuation is multiplied by\n        /// clamp(1 − (d/R)⁴, 0, 1)² (`f32::MAX`: a light without one, window 1).",
        ),
    };
    Value {
        name: field.name().to_string(),
        ty,
        doc,
    }
}

/// What each `LightValues` member is for a `phongc_host::Light`, in the locals that
/// `LightValues::of` computes: the values phongc's renderers give a baked shader.
fn light_value(field: LightField) -> &'static str {
    match field {
        LightField::ToLight => "to_light",
        LightField::Halfway => "halfway",
        LightField::Color | LightField::Diffuse => "f3(c.diffuse)",
        LightField::Ambient => "f3(c.ambient)",
        LightField::Specular => "f3(c.specular)",
        LightField::Position => "position",
        LightField::Attenuation => "attenuation",
        LightField::SpotDirection => "spot_direction",
        LightField::SpotCosCutoff => "spot_cos_cutoff",
        LightField::SpotExponent => "spot_exponent",
        // A light without a range in a windowed slot reaches everywhere: its window is 1.
        LightField::Range => "light.range.map_or(phongc_host::UNBOUNDED_RANGE, |r| r as f32)",
    }
}

fn light_values_of(out: &mut String) {
    out.push_str(
        r#"    impl LightValues {
        /// `light`'s values in a baked shader's `Lights`: positions relative to `origin`
        /// (the frame the shader's positions are in: the eye, as
        /// `phongc_host::matrices::ShaderMatrices::new(.., origin)`), H from the camera's
        /// `view_direction` (`phongc_host::frame::view_direction(eye, target)`).
        pub fn of(light: &phongc_host::Light, origin: [f64; 3], view_direction: [f64; 3]) -> Self {
            use phongc_host::{LightSource, frame};
            let f3 = |v: [f64; 3]| v.map(|x| x as f32);
            let c = light.colors;
            let zero = [0.0f32; 3];
            let (to_light, halfway, position, attenuation, spot_direction, spot_cos_cutoff, spot_exponent) =
                match light.source {
                    LightSource::Directional { direction } => {
                        let l = frame::to_light(direction);
                        (f3(l), f3(frame::halfway(l, view_direction)), zero, zero, zero, 0.0, 0.0)
                    }
                    LightSource::Point { position, attenuation, spot } => {
                        // A point light is a spot light whose cone holds every direction.
                        let (cos_cutoff, exponent) =
                            frame::spot_cone(spot.map(|s| (s.cutoff_degrees, s.exponent)));
                        let axis = spot.map_or([0.0; 3], |s| frame::spot_axis(s.direction));
                        let relative = [0, 1, 2].map(|i| position[i] - origin[i]);
                        (zero, zero, f3(relative), f3(attenuation), f3(axis), cos_cutoff as f32, exponent as f32)
                    }
                };
            LightValues {
"#,
    );
    for field in LIGHT {
        let _ = writeln!(
            out,
            "                {}: {},",
            field.name(),
            light_value(field)
        );
    }
    out.push_str(
        "            }
        }
    }
",
    );
}

/// `LightsValues`' members, in their order (one `Light` stands for every baked light).
const LIGHTS: [LightsField; 5] = [
    LightsField::Ambient,
    LightsField::Light {
        index: 0,
        field: LightField::Position,
    },
    LightsField::LightCount,
    LightsField::ClusterGrid,
    LightsField::ClusterDepth,
];

fn lights(field: LightsField) -> Value {
    let (name, ty, doc) = match field {
        LightsField::Ambient => ("ambient", "[f32; 3]", "The scene's ambient colour."),
        LightsField::Light { .. } => (
            "lights",
            "&'a [LightValues]",
            "The baked lights, in the shader's order.",
        ),
        LightsField::LightCount => ("light_count", "f32", "A dynamic shader's record count."),
        LightsField::ClusterGrid => (
            "cluster_grid",
            "[f32; 3]",
            "A per-pixel dynamic shader's `phongc_host::ClusterGrid::uniforms`.",
        ),
        LightsField::ClusterDepth => ("cluster_depth", "[f32; 3]", "Its depth mapping."),
    };
    Value {
        name: name.to_string(),
        ty,
        doc,
    }
}

/// `MaterialValues`' members, in their order: what a specialised shader's `Material`
/// block can hold.
const MATERIAL: [MaterialField; 5] = [
    MaterialField::Emissive,
    MaterialField::Ambient,
    MaterialField::Diffuse,
    MaterialField::Specular,
    MaterialField::Shininess,
];

/// The member of `MaterialValues` for `field`; `None` for the uber-shader's members,
/// which phongc-build never writes a module for.
fn material(field: MaterialField) -> Option<Value> {
    use MaterialField as M;
    let (ty, doc) = match field {
        M::Emissive => ("[f32; 3]", "ke."),
        M::Ambient => ("[f32; 3]", "ka."),
        M::Diffuse => ("[f32; 3]", "kd."),
        M::Specular => ("[f32; 3]", "ks."),
        M::Shininess => ("f32", "n."),
        M::Model
        | M::SpecularForm
        | M::Power
        | M::Viewer
        | M::AmbientSource
        | M::DiffuseSource
        | M::TwoSided
        | M::BackEmissive
        | M::BackAmbient
        | M::BackDiffuse
        | M::BackSpecular
        | M::BackShininess
        | M::BackAmbientSource
        | M::BackDiffuseSource
        | M::Alpha
        | M::BackAlpha
        | M::SeparateSpecular => return None,
    };
    Some(Value {
        name: Field::Material(field).name(),
        ty,
        doc,
    })
}

fn members(out: &mut String, values: impl IntoIterator<Item = Value>) {
    for v in values {
        let _ = writeln!(out, "        /// {}", v.doc);
        let _ = writeln!(out, "        pub {}: {},", v.name, v.ty);
    }
}

/// The values structs, as the `blocks` module holds them.
pub(super) fn block_values(out: &mut String) {
    out.push_str(
        "    /// Everything a `Camera` block of any shader may hold; each shader's `Camera` takes the\n    /// members it has ([`CameraBlock::from_values`]).\n    #[derive(Clone, Copy, Debug, Default, PartialEq)]\n    pub struct CameraValues {\n",
    );
    members(out, CAMERA.map(camera));
    out.push_str("    }\n");
    out.push_str(
        "    /// One baked light's values (`phongc_host::frame` computes L, H and the cone). The\n    /// default is zero everywhere but `range`, which is `f32::MAX`: no window.\n    #[derive(Clone, Copy, Debug, PartialEq)]\n    pub struct LightValues {\n",
    );
    members(out, LIGHT.map(light));
    out.push_str("    }\n    impl Default for LightValues {\n        fn default() -> Self {\n            LightValues {\n");
    for v in LIGHT.map(light) {
        let zero = match (v.ty, v.name.as_str()) {
            (_, "range") => "f32::MAX",
            ("f32", _) => "0.0",
            _ => "[0.0; 3]",
        };
        let _ = writeln!(out, "                {}: {zero},", v.name);
    }
    out.push_str("            }\n        }\n    }\n");
    light_values_of(out);
    out.push_str(
        "    /// Everything a `Lights` block of any shader may hold.\n    #[derive(Clone, Copy, Debug, Default, PartialEq)]\n    pub struct LightsValues<'a> {\n",
    );
    members(out, LIGHTS.map(lights));
    out.push_str("    }\n");
    out.push_str(
        "    /// Everything a `Material` block holds (`super::materials` has every material's).\n    #[derive(Clone, Copy, Debug, Default, PartialEq)]\n    pub struct MaterialValues {\n",
    );
    members(out, MATERIAL.into_iter().filter_map(material));
    out.push_str("    }\n");
}
