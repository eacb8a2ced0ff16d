//! The members of the uniform structs, as values: the plan lays them out, the lowering
//! reads them, hosts fill them and phongc-build names them, all from these enums, so a
//! new member is a compile error everywhere that must handle it.

use crate::MaterialMember;

/// A member of one of the uniform structs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Field {
    /// A member of `Camera` (binding 0).
    Camera(CameraField),
    /// A member of `Lights` (binding 1).
    Lights(LightsField),
    /// A member of `Material` (binding 2).
    Material(MaterialField),
    /// A member of one run-time light's record (`LightRecord`, bindings 6).
    LightRecord(LightRecordField),
}

/// The members of a run-time light's record, each a `vec4<f32>` (docs/language.md, "Lights at run time"): 96 bytes, the
/// same in a storage buffer and in a uniform array.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LightRecordField {
    /// xyz: a point or spot light's position, or a directional light's L (unit); w: 1 for
    /// a light at a position, 0 for a directional one.
    Position,
    /// rgb: the ambient colour; w unused.
    Ambient,
    /// rgb: the diffuse colour; w: cos(cutoff) of the cone (−1 for none).
    Diffuse,
    /// rgb: the specular colour; w: the cone's exponent.
    Specular,
    /// xyz: (constant, linear, quadratic); w: the range, past which the light is skipped.
    Attenuation,
    /// xyz: the cone's unit axis; w unused.
    SpotDirection,
}

impl LightRecordField {
    /// Every member, in the record's order.
    pub const ALL: [LightRecordField; 6] = [
        LightRecordField::Position,
        LightRecordField::Ambient,
        LightRecordField::Diffuse,
        LightRecordField::Specular,
        LightRecordField::Attenuation,
        LightRecordField::SpotDirection,
    ];

    /// Its index among the record's members (its place in [`LightRecordField::ALL`], which
    /// lists them in declaration order).
    pub const fn index(self) -> u32 {
        self as u32
    }

    /// Its name in the generated code.
    pub fn name(self) -> &'static str {
        match self {
            LightRecordField::Position => "position",
            LightRecordField::Ambient => "ambient",
            LightRecordField::Diffuse => "diffuse",
            LightRecordField::Specular => "specular",
            LightRecordField::Attenuation => "attenuation",
            LightRecordField::SpotDirection => "spot_direction",
        }
    }
}

/// The members of `Camera`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CameraField {
    /// World (camera-relative) → clip.
    ViewProj,
    /// Object → clip in one matrix (`view_proj · model`), for shaders that read no world
    /// position: one matrix product per vertex instead of two.
    ModelViewProj,
    /// Object → world (camera-relative).
    Model,
    /// The inverse transpose of `model`'s upper 3×3.
    NormalMatrix,
    /// The eye, for a local viewer.
    EyePosition,
    /// normalize(eye − target), for an infinite viewer.
    ViewDirection,
    /// Where the object's run-time light list starts in the light lists (a per-vertex
    /// shader with dynamic lights).
    LightListStart,
    /// How many lights the object's list has.
    LightListLength,
}

/// The members of `Lights`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LightsField {
    /// The scene's ambient colour.
    Ambient,
    /// How many run-time light records there are.
    LightCount,
    /// The cluster grid of run-time lights: (tiles across, tiles down, depth slices).
    ClusterGrid,
    /// How depth maps to slices: (near, slices / ln(far / near), 0).
    ClusterDepth,
    /// A field of light `index`.
    Light {
        /// The light's index in the shader's light list.
        index: usize,
        /// Which of its fields.
        field: LightField,
    },
}

/// The per-light members, named `light<i>_<field>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LightField {
    /// A point light's position.
    Position,
    /// A directional light's L = −normalize(direction).
    ToLight,
    /// H = normalize(L + V), for a directional light and an infinite viewer.
    Halfway,
    /// The light's colour, for diffuse and specular.
    Color,
    /// Its ambient colour, with separate colours.
    Ambient,
    /// Its diffuse colour, with separate colours.
    Diffuse,
    /// Its specular colour, with separate colours.
    Specular,
    /// A point light's (constant, linear, quadratic) attenuation.
    Attenuation,
    /// A spot light's unit axis D (`frame::spot_axis`).
    SpotDirection,
    /// cos(cutoff) of a spot light's cone (`frame::spot_cone`).
    SpotCosCutoff,
    /// A spot light's exponent (`frame::spot_cone`).
    SpotExponent,
    /// A windowed light's range R: its attenuation is multiplied by
    /// clamp(1 − (d/R)⁴, 0, 1)².
    Range,
}

/// The members of `Material`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MaterialField {
    /// ke.
    Emissive,
    /// ka.
    Ambient,
    /// kd.
    Diffuse,
    /// ks.
    Specular,
    /// n.
    Shininess,
    /// The lighting model flag (uber-shader).
    Model,
    /// The specular form flag (uber-shader).
    SpecularForm,
    /// The power form flag (uber-shader).
    Power,
    /// The viewer flag (uber-shader).
    Viewer,
    /// Where ka comes from (uber-shader).
    AmbientSource,
    /// Where kd comes from (uber-shader).
    DiffuseSource,
    /// Whether back faces are lit, with the back material (uber-shader).
    TwoSided,
    /// The back material's ke (uber-shader).
    BackEmissive,
    /// The back material's ka (uber-shader).
    BackAmbient,
    /// The back material's kd (uber-shader).
    BackDiffuse,
    /// The back material's ks (uber-shader).
    BackSpecular,
    /// The back material's n (uber-shader).
    BackShininess,
    /// Where the back material's ka comes from (uber-shader).
    BackAmbientSource,
    /// Where the back material's kd comes from (uber-shader).
    BackDiffuseSource,
    /// The material's alpha (uber-shader).
    Alpha,
    /// The back material's alpha (uber-shader).
    BackAlpha,
    /// Whether the specular sum is interpolated apart (uber-shader).
    SeparateSpecular,
}

impl LightField {
    /// The field's part of the member name.
    pub fn name(self) -> &'static str {
        match self {
            LightField::Position => "position",
            LightField::ToLight => "to_light",
            LightField::Halfway => "halfway",
            LightField::Color => "color",
            LightField::Ambient => "ambient",
            LightField::Diffuse => "diffuse",
            LightField::Specular => "specular",
            LightField::Attenuation => "attenuation",
            LightField::SpotDirection => "spot_direction",
            LightField::SpotCosCutoff => "spot_cos_cutoff",
            LightField::SpotExponent => "spot_exponent",
            LightField::Range => "range",
        }
    }
}

impl From<MaterialMember> for MaterialField {
    fn from(m: MaterialMember) -> Self {
        match m {
            MaterialMember::Emissive => MaterialField::Emissive,
            MaterialMember::Ambient => MaterialField::Ambient,
            MaterialMember::Diffuse => MaterialField::Diffuse,
            MaterialMember::Specular => MaterialField::Specular,
        }
    }
}

impl Field {
    /// The member's name in the generated code (and the manifest, and phongc-build's
    /// structs).
    pub fn name(self) -> String {
        let fixed = match self {
            Field::Camera(c) => match c {
                CameraField::ViewProj => "view_proj",
                CameraField::ModelViewProj => "model_view_proj",
                CameraField::Model => "model",
                CameraField::NormalMatrix => "normal_matrix",
                CameraField::EyePosition => "eye_position",
                CameraField::ViewDirection => "view_direction",
                CameraField::LightListStart => "light_list_start",
                CameraField::LightListLength => "light_list_length",
            },
            Field::Lights(LightsField::Ambient) => "ambient",
            Field::Lights(LightsField::LightCount) => "light_count",
            Field::Lights(LightsField::ClusterGrid) => "cluster_grid",
            Field::Lights(LightsField::ClusterDepth) => "cluster_depth",
            Field::LightRecord(r) => r.name(),
            Field::Lights(LightsField::Light { index, field }) => {
                return format!("light{index}_{}", field.name());
            }
            Field::Material(m) => match m {
                MaterialField::Emissive => "emissive",
                MaterialField::Ambient => "ambient",
                MaterialField::Diffuse => "diffuse",
                MaterialField::Specular => "specular",
                MaterialField::Shininess => "shininess",
                MaterialField::Model => "model",
                MaterialField::SpecularForm => "specular_form",
                MaterialField::Power => "power",
                MaterialField::Viewer => "viewer",
                MaterialField::AmbientSource => "ambient_source",
                MaterialField::DiffuseSource => "diffuse_source",
                MaterialField::TwoSided => "two_sided",
                MaterialField::BackEmissive => "back_emissive",
                MaterialField::BackAmbient => "back_ambient",
                MaterialField::BackDiffuse => "back_diffuse",
                MaterialField::BackSpecular => "back_specular",
                MaterialField::BackShininess => "back_shininess",
                MaterialField::BackAmbientSource => "back_ambient_source",
                MaterialField::BackDiffuseSource => "back_diffuse_source",
                MaterialField::Alpha => "alpha",
                MaterialField::BackAlpha => "back_alpha",
                MaterialField::SeparateSpecular => "separate_specular",
            },
        };
        fixed.to_string()
    }

    /// A field of light `index`.
    pub fn light(index: usize, field: LightField) -> Field {
        Field::Lights(LightsField::Light { index, field })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_member_s_index_is_its_place_in_the_layout() {
        let layout = crate::light_record_layout();
        for (i, field) in LightRecordField::ALL.into_iter().enumerate() {
            assert_eq!(field.index(), i as u32);
            assert_eq!(
                layout.member(Field::LightRecord(field)).map(|m| m.0),
                Some(i as u32)
            );
        }
    }
}
