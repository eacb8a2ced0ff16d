//! The uber-shader's plan: one shader that handles every feature of the language with
//! run-time flags, the baseline that specialisation is measured against.
//!
//! Its interface is fixed: every vertex input, every varying, and uniforms for everything
//! a scene object can vary: the model, the specular form, the viewer, the coefficient
//! sources (constant, vertex colour, texture), the material; and the scene's lights, any
//! number of any kind, from the same light records as the dynamic shaders (docs/language.md, "Lights at run time"), each
//! visited. Flags are `f32` members holding small integers.

use crate::TextureSlot;
use crate::fields::{CameraField, Field, LightsField, MaterialField};
use crate::handles::{BindingRef, InputRef, InterfaceBuilder, MemberRef, Uniform, VaryingRef};
use crate::interface::RecordStorage;
use crate::interface::{Interface, VaryingInterpolation, VaryingValue, VertexAttribute};
use crate::layout::MemberType;
use phongc_check::{Coefficient, Model, PowerForm, SpecularForm, Viewer};

/// The uber-shader's name in outputs.
pub const UBER_NAME: &str = "uber";

/// The uber-shader's plan: its interface and a handle for every item of it, since
/// everything else is decided at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct UberPlan {
    interface: Interface,
    handles: UberHandles,
}

impl UberPlan {
    /// Inputs, varyings and bindings.
    pub fn interface(&self) -> &Interface {
        &self.interface
    }

    /// Where each item is in [`UberPlan::interface`].
    pub fn handles(&self) -> &UberHandles {
        &self.handles
    }
}

/// The uber-shader's interface item by item.
#[derive(Clone, Debug, PartialEq)]
pub struct UberHandles {
    /// The position, normal, colour and UV attributes.
    pub inputs: [InputRef; 4],
    /// The flat colour, smooth colour, world position, world normal, vertex colour and UV
    /// varyings, then the flat and smooth back-face colours, then the smooth specular sums
    /// (front, back) where they are interpolated apart, then Gouraud's modulated parts
    /// (smooth): the diffuse map's (front, back) and the ambient map's (front, back).
    pub varyings: [VaryingRef; 14],
    /// `view_proj`, `model`, `normal_matrix`, `eye_position`, `view_direction`.
    pub camera: [MemberRef; 5],
    /// The scene's ambient colour.
    pub ambient: MemberRef,
    /// How many light records there are.
    pub light_count: MemberRef,
    /// The light records (`crate::light_record_layout`).
    pub records: BindingRef,
    /// How they are held.
    pub storage: RecordStorage,
    /// The material's colours, n and flags.
    pub material: UberMaterial,
    /// The sampler.
    pub sampler: BindingRef,
    /// The textures, by slot.
    pub textures: [(TextureSlot, BindingRef); 2],
}

/// The uber-shader's material members.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UberMaterial {
    /// ke.
    pub emissive: MemberRef,
    /// n.
    pub shininess: MemberRef,
    /// ka.
    pub ambient: MemberRef,
    /// The lighting model flag.
    pub model: MemberRef,
    /// kd.
    pub diffuse: MemberRef,
    /// The specular form flag.
    pub specular_form: MemberRef,
    /// ks.
    pub specular: MemberRef,
    /// The viewer flag.
    pub viewer: MemberRef,
    /// Where ka comes from.
    pub ambient_source: MemberRef,
    /// Where kd comes from.
    pub diffuse_source: MemberRef,
    /// The power form flag.
    pub power: MemberRef,
    /// Whether back faces are lit (with the back material).
    pub two_sided: MemberRef,
    /// The output alpha of front faces.
    pub alpha: MemberRef,
    /// Whether a Gouraud object's specular sum is interpolated apart.
    pub separate_specular: MemberRef,
    /// The back material: ke, ka, kd, ks, n, where ka and kd come from.
    pub back: UberBackMaterial,
}

/// The uber-shader's back-material members (the front's for an object without one). Its
/// textures are the front material's: a back material textured otherwise is drawn with
/// them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UberBackMaterial {
    /// ke.
    pub emissive: MemberRef,
    /// ka.
    pub ambient: MemberRef,
    /// kd.
    pub diffuse: MemberRef,
    /// ks.
    pub specular: MemberRef,
    /// n.
    pub shininess: MemberRef,
    /// Where ka comes from.
    pub ambient_source: MemberRef,
    /// Where kd comes from.
    pub diffuse_source: MemberRef,
    /// The output alpha of back faces.
    pub alpha: MemberRef,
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

/// The value of a `<coefficient>_source` flag: 0 constant, 1 the vertex colour, 2 a
/// texture.
pub fn source_flag(c: &Coefficient) -> f32 {
    match c {
        Coefficient::Constant(_) => 0.0,
        Coefficient::VertexColor(_) => 1.0,
        Coefficient::Texture { .. } => 2.0,
    }
}

/// The value of `material`'s `ambient_source` flag: [`source_flag`], or 3 where ka is
/// kd's map (the same file, sampled alike), whose per-vertex terms then sum into one
/// modulated part, as the specialised shaders sum them.
pub fn ambient_source_flag(material: &phongc_check::Material) -> f32 {
    match (&material.ambient, &material.diffuse) {
        (
            Coefficient::Texture {
                path, addressing, ..
            },
            Coefficient::Texture {
                path: diffuse_path,
                addressing: diffuse_addressing,
                ..
            },
        ) if path == diffuse_path && addressing == diffuse_addressing => 3.0,
        (ambient, _) => source_flag(ambient),
    }
}

/// A Gouraud modulated part's varying, for the uber-shader's repeating maps.
fn modulated(slot: TextureSlot, back: bool) -> VaryingValue {
    VaryingValue::Modulated {
        part: crate::ModulatedPart {
            slot,
            addressing: crate::Addressing::Repeat,
            specular: false,
        },
        back,
    }
}

/// The uber-shader's plan, its lights in a storage buffer (WGSL, SPIR-V, MSL, HLSL).
pub fn uber_plan() -> UberPlan {
    uber_plan_with(RecordStorage::Storage)
}

/// The uber-shader's plan with its lights held as `storage` says (GLSL: a uniform array).
pub fn uber_plan_with(storage: RecordStorage) -> UberPlan {
    use MemberType::{F32, Mat3x3, Mat4x4, Vec3};
    let mut b = InterfaceBuilder::default();
    let inputs = [
        VertexAttribute::Position,
        VertexAttribute::Normal,
        VertexAttribute::Color,
        VertexAttribute::Uv,
    ]
    .map(|a| b.input(a));
    let smooth = VaryingInterpolation::Perspective;
    let varyings = [
        (VaryingValue::FlatColor, VaryingInterpolation::Flat),
        (VaryingValue::SmoothColor, smooth),
        (VaryingValue::WorldPosition, smooth),
        (VaryingValue::WorldNormal, smooth),
        (VaryingValue::VertexColor, smooth),
        (VaryingValue::Uv, smooth),
        (VaryingValue::FlatBackColor, VaryingInterpolation::Flat),
        (VaryingValue::SmoothBackColor, smooth),
        (VaryingValue::SpecularColor, smooth),
        (VaryingValue::BackSpecularColor, smooth),
        (modulated(TextureSlot::Diffuse, false), smooth),
        (modulated(TextureSlot::Diffuse, true), smooth),
        (modulated(TextureSlot::Ambient, false), smooth),
        (modulated(TextureSlot::Ambient, true), smooth),
    ]
    .map(|(value, interpolation)| b.varying(value, interpolation));
    let camera = [
        (CameraField::ViewProj, Mat4x4),
        (CameraField::Model, Mat4x4),
        (CameraField::NormalMatrix, Mat3x3),
        (CameraField::EyePosition, Vec3),
        (CameraField::ViewDirection, Vec3),
    ]
    .map(|(field, ty)| b.member(Uniform::Camera, Field::Camera(field), ty));
    let ambient = b.member(Uniform::Lights, Field::Lights(LightsField::Ambient), Vec3);
    let light_count = b.member(Uniform::Lights, Field::Lights(LightsField::LightCount), F32);
    let mut m = |field, ty| b.member(Uniform::Material, Field::Material(field), ty);
    let material = UberMaterial {
        emissive: m(MaterialField::Emissive, Vec3),
        shininess: m(MaterialField::Shininess, F32),
        ambient: m(MaterialField::Ambient, Vec3),
        model: m(MaterialField::Model, F32),
        diffuse: m(MaterialField::Diffuse, Vec3),
        specular_form: m(MaterialField::SpecularForm, F32),
        specular: m(MaterialField::Specular, Vec3),
        viewer: m(MaterialField::Viewer, F32),
        ambient_source: m(MaterialField::AmbientSource, F32),
        diffuse_source: m(MaterialField::DiffuseSource, F32),
        power: m(MaterialField::Power, F32),
        two_sided: m(MaterialField::TwoSided, F32),
        alpha: m(MaterialField::Alpha, F32),
        separate_specular: m(MaterialField::SeparateSpecular, F32),
        back: UberBackMaterial {
            emissive: m(MaterialField::BackEmissive, Vec3),
            ambient: m(MaterialField::BackAmbient, Vec3),
            diffuse: m(MaterialField::BackDiffuse, Vec3),
            specular: m(MaterialField::BackSpecular, Vec3),
            shininess: m(MaterialField::BackShininess, F32),
            ambient_source: m(MaterialField::BackAmbientSource, F32),
            diffuse_source: m(MaterialField::BackDiffuseSource, F32),
            alpha: m(MaterialField::BackAlpha, F32),
        },
    };
    let sampler = b.sampler(crate::Addressing::Repeat);
    // Its colour maps are read as stored (a scene's default `output = linear`); a scene
    // with `output = srgb` and maps is refused by its renderer, not drawn differently.
    let textures = [TextureSlot::Diffuse, TextureSlot::Ambient]
        .map(|slot| (slot, b.texture(slot, slot.encoding(crate::Output::Linear))));
    let records = b.light_records(storage);
    UberPlan {
        interface: b.finish(),
        handles: UberHandles {
            inputs,
            varyings,
            camera,
            ambient,
            light_count,
            records,
            storage,
            material,
            sampler,
            textures,
        },
    }
}
