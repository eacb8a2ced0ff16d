//! The shader's interface with the host: vertex inputs, varyings, uniform bindings.

use crate::layout::StructLayout;

/// The bind group every binding is in.
pub const GROUP: u32 = 0;
/// The camera uniform's binding.
pub const CAMERA_BINDING: u32 = 0;
/// The lights uniform's binding (scene ambient colour and every light).
pub const LIGHTS_BINDING: u32 = 1;
/// The material uniform's binding (only for shaders without a baked material).
pub const MATERIAL_BINDING: u32 = 2;
/// The sampler's binding (only for textured shaders).
pub const SAMPLER_BINDING: u32 = 3;
/// The diffuse texture's binding.
pub const DIFFUSE_TEXTURE_BINDING: u32 = 4;
/// The ambient texture's binding.
pub const AMBIENT_TEXTURE_BINDING: u32 = 5;
/// The sampler of textures that clamp to their edge (MTL's `-clamp on`).
pub const CLAMP_SAMPLER_BINDING: u32 = 12;
/// ke's texture (`texture_2d<f32>`), where it is a file kd and ka do not name.
pub const EMISSIVE_TEXTURE_BINDING: u32 = 10;
/// ks's texture (`texture_2d<f32>`), where it is a file kd, ka and ke do not name.
pub const SPECULAR_TEXTURE_BINDING: u32 = 11;
/// The normal map (`texture_2d<f32>`, linear texels: bound as `Rgba16Float`).
pub const NORMAL_TEXTURE_BINDING: u32 = 13;
/// The shininess map (`texture_2d<f32>`, linear texels: bound as `Rgba16Float`).
pub const SHININESS_TEXTURE_BINDING: u32 = 14;
/// The opacity map (`texture_2d<f32>`, linear texels: bound as `Rgba16Float`).
pub const ALPHA_TEXTURE_BINDING: u32 = 15;
/// The run-time light records' binding (a dynamic shader's).
pub const LIGHT_RECORDS_BINDING: u32 = 6;
/// The run-time light lists' binding: per-cluster (per-pixel models) or per-object
/// (per-vertex models) lists of light indices.
pub const LIGHT_LISTS_BINDING: u32 = 7;

/// How many light records a uniform array holds (`phongc_host::UNIFORM_CAPACITY`).
pub const UNIFORM_RECORD_CAPACITY: u32 = phongc_host::UNIFORM_CAPACITY as u32;

/// How a dynamic shader holds its light records.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RecordStorage {
    /// A read-only storage buffer of any length, with per-cluster or per-object lists in
    /// a second one.
    Storage,
    /// A uniform block of [`UNIFORM_RECORD_CAPACITY`] records; every light is visited,
    /// each skipped past its range.
    Uniform,
}

/// The layout of one run-time light record.
pub fn light_record_layout() -> StructLayout {
    let members: Vec<_> = crate::LightRecordField::ALL
        .iter()
        .map(|&f| (crate::Field::LightRecord(f), crate::MemberType::Vec4))
        .collect();
    StructLayout::new("LightRecord", &members)
}

/// A vertex attribute's format, as wgpu names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VertexFormat {
    /// Two f32s.
    Float32x2,
    /// Three f32s.
    Float32x3,
    /// Four f32s.
    Float32x4,
}

impl VertexFormat {
    /// wgpu's name for it.
    pub fn name(self) -> &'static str {
        match self {
            VertexFormat::Float32x2 => "float32x2",
            VertexFormat::Float32x3 => "float32x3",
            VertexFormat::Float32x4 => "float32x4",
        }
    }

    /// How many f32 components it has.
    pub fn components(self) -> u32 {
        match self {
            VertexFormat::Float32x2 => 2,
            VertexFormat::Float32x3 => 3,
            VertexFormat::Float32x4 => 4,
        }
    }
}

/// The vertex attributes a mesh provides, each at a fixed location so one mesh's buffers
/// fit every shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VertexAttribute {
    /// Object-space position.
    Position,
    /// Object-space normal.
    Normal,
    /// The mesh's vertex colour.
    Color,
    /// Texture coordinates.
    Uv,
    /// MikkTSpace's tangent: xyz, and w the bitangent's sign (only with a normal map).
    Tangent,
}

impl VertexAttribute {
    /// Its `@location`.
    pub fn location(self) -> u32 {
        match self {
            VertexAttribute::Position => 0,
            VertexAttribute::Normal => 1,
            VertexAttribute::Color => 2,
            VertexAttribute::Uv => 3,
            VertexAttribute::Tangent => 4,
        }
    }

    /// Its name in the generated code.
    pub fn name(self) -> &'static str {
        match self {
            VertexAttribute::Position => "position",
            VertexAttribute::Normal => "normal",
            VertexAttribute::Color => "color",
            VertexAttribute::Uv => "uv",
            VertexAttribute::Tangent => "tangent",
        }
    }

    /// Its format.
    pub fn format(self) -> VertexFormat {
        match self {
            VertexAttribute::Uv => VertexFormat::Float32x2,
            VertexAttribute::Tangent => VertexFormat::Float32x4,
            _ => VertexFormat::Float32x3,
        }
    }
}

/// One vertex attribute the vertex stage reads.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct VertexInput {
    /// Which attribute; `location`, `name` and `format` are its.
    pub attribute: VertexAttribute,
    /// `@location` (fixed per attribute, so a mesh's buffers fit every shader).
    pub location: u32,
    /// Its name.
    pub name: &'static str,
    /// Its format.
    pub format: VertexFormat,
}

/// How a varying is interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VaryingInterpolation {
    /// Perspective-correct.
    Perspective,
    /// Not interpolated: the provoking (first) vertex's value.
    Flat,
}

/// What a varying carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VaryingValue {
    /// The lit colour (flat and Gouraud shading).
    Color,
    /// The back faces' lit colour, for two-sided flat and Gouraud shading.
    BackColor,
    /// The specular sum, apart from `Color` (GL_SEPARATE_SPECULAR_COLOR).
    SpecularColor,
    /// The back faces' specular sum, apart from `BackColor`.
    BackSpecularColor,
    /// The world (camera-relative) position.
    WorldPosition,
    /// The world normal, not normalized.
    WorldNormal,
    /// The mesh's vertex colour.
    VertexColor,
    /// Texture coordinates.
    Uv,
    /// The world tangent, for a normal map.
    WorldTangent,
    /// The world bitangent, for a normal map.
    WorldBitangent,
    /// The uber-shader's flat-interpolated colour.
    FlatColor,
    /// The uber-shader's smoothly interpolated colour.
    SmoothColor,
    /// The uber-shader's flat-interpolated back-face colour.
    FlatBackColor,
    /// The uber-shader's smoothly interpolated back-face colour.
    SmoothBackColor,
    /// A per-vertex shader's sum of the terms a colour texture multiplies per fragment
    /// (the back faces' with `back`).
    Modulated {
        /// The part it carries.
        part: crate::ModulatedPart,
        /// The back faces' sum.
        back: bool,
    },
}

impl VaryingValue {
    /// Its name in the generated code.
    pub fn name(self) -> &'static str {
        match self {
            VaryingValue::Color => "color",
            VaryingValue::BackColor => "back_color",
            VaryingValue::SpecularColor => "specular_color",
            VaryingValue::BackSpecularColor => "back_specular_color",
            VaryingValue::WorldPosition => "world_position",
            VaryingValue::WorldNormal => "world_normal",
            VaryingValue::VertexColor => "vertex_color",
            VaryingValue::Uv => "uv",
            VaryingValue::WorldTangent => "world_tangent",
            VaryingValue::WorldBitangent => "world_bitangent",
            VaryingValue::FlatColor => "flat_color",
            VaryingValue::SmoothColor => "smooth_color",
            VaryingValue::FlatBackColor => "flat_back_color",
            VaryingValue::SmoothBackColor => "smooth_back_color",
            VaryingValue::Modulated { part, back } => modulated_name(part, back),
        }
    }

    /// Its vector type, in vertex-format terms.
    pub fn format(self) -> VertexFormat {
        match self {
            VaryingValue::Uv => VertexFormat::Float32x2,
            VaryingValue::Color
            | VaryingValue::BackColor
            | VaryingValue::SpecularColor
            | VaryingValue::BackSpecularColor
            | VaryingValue::WorldPosition
            | VaryingValue::WorldNormal
            | VaryingValue::WorldTangent
            | VaryingValue::WorldBitangent
            | VaryingValue::VertexColor
            | VaryingValue::FlatColor
            | VaryingValue::SmoothColor
            | VaryingValue::FlatBackColor
            | VaryingValue::SmoothBackColor
            | VaryingValue::Modulated { .. } => VertexFormat::Float32x3,
        }
    }

    /// How many f32 components it has.
    pub fn components(self) -> u32 {
        self.format().components()
    }
}

/// The generated name of a modulated part's varying: the texture's, then `clamped` for a
/// clamping sampler and `specular` for the specular terms' part, prefixed `back_` for the
/// back faces'.
fn modulated_name(part: crate::ModulatedPart, back: bool) -> &'static str {
    use crate::TextureSlot as S;
    const NAMES: [[&str; 4]; 8] = [
        [
            "diffuse_texture_part",
            "back_diffuse_texture_part",
            "diffuse_texture_specular_part",
            "back_diffuse_texture_specular_part",
        ],
        [
            "diffuse_texture_clamped_part",
            "back_diffuse_texture_clamped_part",
            "diffuse_texture_clamped_specular_part",
            "back_diffuse_texture_clamped_specular_part",
        ],
        [
            "ambient_texture_part",
            "back_ambient_texture_part",
            "ambient_texture_specular_part",
            "back_ambient_texture_specular_part",
        ],
        [
            "ambient_texture_clamped_part",
            "back_ambient_texture_clamped_part",
            "ambient_texture_clamped_specular_part",
            "back_ambient_texture_clamped_specular_part",
        ],
        [
            "emissive_texture_part",
            "back_emissive_texture_part",
            "emissive_texture_specular_part",
            "back_emissive_texture_specular_part",
        ],
        [
            "emissive_texture_clamped_part",
            "back_emissive_texture_clamped_part",
            "emissive_texture_clamped_specular_part",
            "back_emissive_texture_clamped_specular_part",
        ],
        [
            "specular_texture_part",
            "back_specular_texture_part",
            "specular_texture_specular_part",
            "back_specular_texture_specular_part",
        ],
        [
            "specular_texture_clamped_part",
            "back_specular_texture_clamped_part",
            "specular_texture_clamped_specular_part",
            "back_specular_texture_clamped_specular_part",
        ],
    ];
    let slot = match part.slot {
        S::Diffuse => 0,
        S::Ambient => 1,
        S::Emissive => 2,
        // Only colour slots modulate (`Equation::modulated_parts`).
        S::Specular | S::Normal | S::Shininess | S::Alpha => 3,
    };
    let clamped = usize::from(part.addressing == crate::Addressing::ClampToEdge);
    NAMES[2 * slot + clamped][usize::from(back) + 2 * usize::from(part.specular)]
}

/// A value passed from the vertex to the fragment stage.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Varying {
    /// What it carries; `name` and `components` are its.
    pub value: VaryingValue,
    /// `@location`.
    pub location: u32,
    /// Its name.
    pub name: &'static str,
    /// Its interpolation.
    pub interpolation: VaryingInterpolation,
    /// How many f32 components it has (2 or 3).
    pub components: u32,
}

impl Varying {
    /// `value` at `location`.
    pub fn at(location: u32, value: VaryingValue, interpolation: VaryingInterpolation) -> Self {
        Varying {
            value,
            location,
            name: value.name(),
            interpolation,
            components: value.components(),
        }
    }
}

impl VertexInput {
    /// The input reading `attribute`.
    pub fn of(attribute: VertexAttribute) -> Self {
        VertexInput {
            attribute,
            location: attribute.location(),
            name: attribute.name(),
            format: attribute.format(),
        }
    }
}

/// What a binding holds.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum BindingKind {
    /// A uniform buffer with this struct layout.
    Uniform(StructLayout),
    /// A 2D texture of filterable floats (`texture_2d<f32>`) with its full mip chain, for
    /// one coefficient or data map, its texels encoded as the encoding says (which decides
    /// the format a host uploads: `Rgba8UnormSrgb` for sRGB, `Rgba16Float` for linear).
    Texture(crate::TextureSlot, crate::Encoding),
    /// A filtering sampler: bilinear, level 0 (see `phongc_scene::texture`), repeating or
    /// clamping to the edge.
    Sampler(crate::Addressing),
    /// The run-time light records ([`light_record_layout`]): a storage buffer's array, or
    /// a uniform block's array of [`UNIFORM_RECORD_CAPACITY`].
    LightRecords(RecordStorage),
    /// A read-only storage buffer of `u32` light lists (see `phongc_host::ClusterLists`).
    LightLists,
}

impl BindingKind {
    /// The manifest's name for it.
    pub fn name(&self) -> &'static str {
        match self {
            BindingKind::Uniform(_) | BindingKind::LightRecords(RecordStorage::Uniform) => {
                "uniform"
            }
            BindingKind::Texture(..) => "texture",
            BindingKind::Sampler(_) => "sampler",
            BindingKind::LightRecords(RecordStorage::Storage) | BindingKind::LightLists => {
                "storage"
            }
        }
    }
}

/// One resource binding.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Binding {
    /// `@group`.
    pub group: u32,
    /// `@binding`.
    pub binding: u32,
    /// The global's name in the generated code.
    pub name: &'static str,
    /// What it holds.
    pub kind: BindingKind,
}

impl Binding {
    /// The uniform struct's layout, for a uniform buffer.
    pub fn layout(&self) -> Option<&StructLayout> {
        match &self.kind {
            BindingKind::Uniform(layout) => Some(layout),
            _ => None,
        }
    }
}

/// Everything the host must provide to run the shader.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Interface {
    /// Vertex attributes, by location.
    pub vertex_inputs: Vec<VertexInput>,
    /// Vertex-to-fragment values, by location.
    pub varyings: Vec<Varying>,
    /// Uniform bindings, by binding number.
    pub bindings: Vec<Binding>,
}

impl Interface {
    /// The binding numbered `binding`, if declared.
    pub fn binding(&self, binding: u32) -> Option<&Binding> {
        self.bindings.iter().find(|b| b.binding == binding)
    }

    /// The varying carrying `value`, if declared.
    pub fn varying(&self, value: VaryingValue) -> Option<&Varying> {
        self.varyings.iter().find(|v| v.value == value)
    }

    /// Whether the vertex stage reads `attribute`.
    pub fn has_input(&self, attribute: VertexAttribute) -> bool {
        self.vertex_inputs.iter().any(|v| v.attribute == attribute)
    }

    /// The uniform binding called `name` with its layout, if declared.
    pub fn uniform(&self, name: &str) -> Option<(&Binding, &StructLayout)> {
        self.bindings
            .iter()
            .find(|b| b.name == name)
            .and_then(|b| b.layout().map(|l| (b, l)))
    }
}
