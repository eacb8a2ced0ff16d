//! The uber-shader's plan: one shader that handles every feature of the language with
//! run-time flags, the baseline that specialisation is measured against.
//!
//! Its interface is fixed: every vertex input, every varying, and uniforms for everything
//! a scene object can vary: the model, the specular form, the viewer, the coefficient
//! sources (constant, vertex colour, texture), the material, and up to [`UBER_LIGHTS`]
//! lights of either kind. Flags are `f32` members holding small integers.

use crate::fields::{CameraField, Field, LightField, LightsField, MaterialField};
use crate::interface::uniform;
use crate::interface::{
    AMBIENT_TEXTURE_BINDING, Binding, BindingKind, CAMERA_BINDING, DIFFUSE_TEXTURE_BINDING, GROUP,
    Interface, LIGHTS_BINDING, MATERIAL_BINDING, SAMPLER_BINDING, Varying, VaryingInterpolation,
    VaryingValue, VertexAttribute, VertexInput,
};
use crate::layout::{MemberType, StructLayout};
use phongc_check::{Coefficient, LightKind, Model, PowerForm, SpecularForm, Viewer};

/// How many lights the uber-shader handles (the language's maximum).
pub const UBER_LIGHTS: usize = 8;

/// The uber-shader's name in outputs.
pub const UBER_NAME: &str = "uber";

/// The light fields of each slot, whatever its kind.
pub const UBER_LIGHT_FIELDS: [LightField; 5] = [
    LightField::Kind,
    LightField::Position,
    LightField::ToLight,
    LightField::Color,
    LightField::Attenuation,
];

/// The uber-shader's plan: only its interface, since everything else is decided at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct UberPlan {
    /// Inputs, varyings and bindings.
    pub interface: Interface,
}

/// The value of the `model` flag.
pub fn model_flag(model: Model) -> f32 {
    match model {
        Model::Flat => 0.0,
        Model::Gouraud => 1.0,
        Model::Phong | Model::Blinn => 2.0,
        Model::Unlit => 3.0,
    }
}

/// The value of the `specular_form` flag.
pub fn specular_flag(form: SpecularForm) -> f32 {
    match form {
        SpecularForm::Reflect => 0.0,
        SpecularForm::Halfway => 1.0,
    }
}

/// The value of the `power` flag.
pub fn power_flag(power: PowerForm) -> f32 {
    match power {
        PowerForm::Exact => 0.0,
        PowerForm::Squaring => 1.0,
        PowerForm::Schlick => 2.0,
    }
}

/// The value of the `viewer` flag.
pub fn viewer_flag(viewer: Viewer) -> f32 {
    match viewer {
        Viewer::Local => 0.0,
        Viewer::Infinite => 1.0,
    }
}

/// The value of a `<coefficient>_source` flag.
pub fn source_flag(c: &Coefficient) -> f32 {
    match c {
        Coefficient::Constant(_) => 0.0,
        Coefficient::VertexColor(_) => 1.0,
        Coefficient::Texture { .. } => 2.0,
    }
}

/// The value of a light slot's `kind` flag.
pub fn kind_flag(kind: LightKind) -> f32 {
    match kind {
        LightKind::Directional => 0.0,
        LightKind::Point => 1.0,
    }
}

/// The uber-shader's plan.
pub fn uber_plan() -> UberPlan {
    use MemberType::{F32, Mat3x3, Mat4x4, Vec3};
    let vertex_inputs = [
        VertexAttribute::Position,
        VertexAttribute::Normal,
        VertexAttribute::Color,
        VertexAttribute::Uv,
    ]
    .map(VertexInput::of)
    .to_vec();
    let smooth = VaryingInterpolation::Perspective;
    let varyings = [
        (VaryingValue::FlatColor, VaryingInterpolation::Flat),
        (VaryingValue::SmoothColor, smooth),
        (VaryingValue::WorldPosition, smooth),
        (VaryingValue::WorldNormal, smooth),
        (VaryingValue::VertexColor, smooth),
        (VaryingValue::Uv, smooth),
    ]
    .into_iter()
    .enumerate()
    .map(|(i, (value, interpolation))| Varying::at(i as u32, value, interpolation))
    .collect();
    let c = Field::Camera;
    let camera = StructLayout::new(
        "Camera",
        &[
            (c(CameraField::ViewProj), Mat4x4),
            (c(CameraField::Model), Mat4x4),
            (c(CameraField::NormalMatrix), Mat3x3),
            (c(CameraField::EyePosition), Vec3),
            (c(CameraField::ViewDirection), Vec3),
        ],
    );
    let mut light_members: Vec<(Field, MemberType)> = vec![
        (Field::Lights(LightsField::Ambient), Vec3),
        (Field::Lights(LightsField::LightCount), F32),
    ];
    for i in 0..UBER_LIGHTS {
        for field in UBER_LIGHT_FIELDS {
            let ty = if field == LightField::Kind { F32 } else { Vec3 };
            light_members.push((Field::light(i, field), ty));
        }
    }
    let m = Field::Material;
    let material = StructLayout::new(
        "Material",
        &[
            (m(MaterialField::Emissive), Vec3),
            (m(MaterialField::Shininess), F32),
            (m(MaterialField::Ambient), Vec3),
            (m(MaterialField::Model), F32),
            (m(MaterialField::Diffuse), Vec3),
            (m(MaterialField::SpecularForm), F32),
            (m(MaterialField::Specular), Vec3),
            (m(MaterialField::Viewer), F32),
            (m(MaterialField::AmbientSource), F32),
            (m(MaterialField::DiffuseSource), F32),
            (m(MaterialField::Power), F32),
        ],
    );
    let handle = |binding, name, kind| Binding {
        group: GROUP,
        binding,
        name,
        kind,
    };
    let bindings = vec![
        uniform(CAMERA_BINDING, "camera", camera),
        uniform(
            LIGHTS_BINDING,
            "lights",
            StructLayout::new("Lights", &light_members),
        ),
        uniform(MATERIAL_BINDING, "material", material),
        handle(SAMPLER_BINDING, "texture_sampler", BindingKind::Sampler),
        handle(
            DIFFUSE_TEXTURE_BINDING,
            "diffuse_texture",
            BindingKind::Texture(crate::TextureSlot::Diffuse),
        ),
        handle(
            AMBIENT_TEXTURE_BINDING,
            "ambient_texture",
            BindingKind::Texture(crate::TextureSlot::Ambient),
        ),
    ];
    UberPlan {
        interface: Interface {
            vertex_inputs,
            varyings,
            bindings,
        },
    }
}
