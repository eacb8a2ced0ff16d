//! The shader's interface with the host: vertex inputs, varyings, uniform bindings.

use crate::layout::{MemberType, StructLayout};
use crate::{Exponent, LightKind, LightingPlan, Stage, Viewer};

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

/// A vertex attribute's format, as wgpu names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VertexFormat {
    /// Two f32s.
    Float32x2,
    /// Three f32s.
    Float32x3,
}

impl VertexFormat {
    /// wgpu's name for it.
    pub fn name(self) -> &'static str {
        match self {
            VertexFormat::Float32x2 => "float32x2",
            VertexFormat::Float32x3 => "float32x3",
        }
    }

    /// How many f32 components it has.
    pub fn components(self) -> u32 {
        match self {
            VertexFormat::Float32x2 => 2,
            VertexFormat::Float32x3 => 3,
        }
    }
}

/// One vertex attribute the vertex stage reads.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct VertexInput {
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

/// A value passed from the vertex to the fragment stage.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Varying {
    /// `@location`.
    pub location: u32,
    /// Its name.
    pub name: &'static str,
    /// Its interpolation.
    pub interpolation: VaryingInterpolation,
    /// How many f32 components it has (2 or 3).
    pub components: u32,
}

/// What a binding holds.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum BindingKind {
    /// A uniform buffer with this struct layout.
    Uniform(StructLayout),
    /// A 2D texture of filterable floats (`texture_2d<f32>`), RGBA8 UNORM, one mip level.
    Texture,
    /// A filtering sampler: bilinear, repeat, level 0 (see `phongc_scene::texture`).
    Sampler,
}

impl BindingKind {
    /// The manifest's name for it.
    pub fn name(&self) -> &'static str {
        match self {
            BindingKind::Uniform(_) => "uniform",
            BindingKind::Texture => "texture",
            BindingKind::Sampler => "sampler",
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

    /// The varying called `name`, if declared.
    pub fn varying(&self, name: &str) -> Option<&Varying> {
        self.varyings.iter().find(|v| v.name == name)
    }

    /// Whether the vertex input called `name` is declared.
    pub fn has_input(&self, name: &str) -> bool {
        self.vertex_inputs.iter().any(|v| v.name == name)
    }

    /// The uniform binding called `name` with its layout, if declared.
    pub fn uniform(&self, name: &str) -> Option<(&Binding, &StructLayout)> {
        self.bindings
            .iter()
            .find(|b| b.name == name)
            .and_then(|b| b.layout().map(|l| (b, l)))
    }
}

/// The name of member `field` of light `index` in the lights uniform, e.g. `light0_color`.
pub fn light_member(index: usize, field: &str) -> String {
    format!("light{index}_{field}")
}

pub(crate) fn build(plan: &LightingPlan) -> Interface {
    let lit = plan.is_lit();
    let position = plan.needs_position();
    let vertex_color = plan.needs_vertex_color();
    let textures = plan.textures();

    let mut vertex_inputs = vec![VertexInput {
        location: 0,
        name: "position",
        format: VertexFormat::Float32x3,
    }];
    if lit {
        vertex_inputs.push(VertexInput {
            location: 1,
            name: "normal",
            format: VertexFormat::Float32x3,
        });
    }
    if vertex_color {
        vertex_inputs.push(VertexInput {
            location: 2,
            name: "color",
            format: VertexFormat::Float32x3,
        });
    }
    if !textures.is_empty() {
        vertex_inputs.push(VertexInput {
            location: 3,
            name: "uv",
            format: VertexFormat::Float32x2,
        });
    }

    let mut varyings = Vec::new();
    let mut varying = |name, interpolation, components| {
        let location = varyings.len() as u32;
        varyings.push(Varying {
            location,
            name,
            interpolation,
            components,
        });
    };
    let smooth = VaryingInterpolation::Perspective;
    match plan.stage {
        Stage::Vertex => varying("color", plan.color_interpolation, 3),
        Stage::Fragment => {
            if position {
                varying("world_position", smooth, 3);
            }
            if lit {
                varying("world_normal", smooth, 3);
            }
            if vertex_color {
                varying("vertex_color", smooth, 3);
            }
            if !textures.is_empty() {
                varying("uv", smooth, 2);
            }
        }
    }

    let mut camera = vec![
        ("view_proj", MemberType::Mat4x4),
        ("model", MemberType::Mat4x4),
    ];
    if lit {
        camera.push(("normal_matrix", MemberType::Mat3x3));
    }
    match plan.specular.map(|s| s.viewer) {
        Some(Viewer::Local) => camera.push(("eye_position", MemberType::Vec3)),
        // V is the same everywhere: computed once per frame (`frame::view_direction`).
        Some(Viewer::Infinite) => camera.push(("view_direction", MemberType::Vec3)),
        None => {}
    }
    let mut bindings = vec![Binding {
        group: GROUP,
        binding: CAMERA_BINDING,
        name: "camera",
        kind: BindingKind::Uniform(StructLayout::new("Camera", &camera)),
    }];

    let mut light_members: Vec<(String, MemberType)> = Vec::new();
    if plan.ambient.is_some() {
        light_members.push(("ambient".into(), MemberType::Vec3));
    }
    for (i, kind) in plan.lights.iter().enumerate() {
        // A directional light's L (and, with an infinite viewer and the halfway form, H)
        // is the same everywhere: computed once per frame (`frame`).
        let fields: &[&str] = match kind {
            LightKind::Directional if plan.halfway_is_constant() => {
                &["to_light", "halfway", "color"]
            }
            LightKind::Directional => &["to_light", "color"],
            LightKind::Point => &["position", "color", "attenuation"],
        };
        light_members.extend(
            fields
                .iter()
                .map(|f| (light_member(i, f), MemberType::Vec3)),
        );
    }
    if !light_members.is_empty() {
        let members: Vec<(&str, MemberType)> = light_members
            .iter()
            .map(|(n, t)| (n.as_str(), *t))
            .collect();
        bindings.push(Binding {
            group: GROUP,
            binding: LIGHTS_BINDING,
            name: "lights",
            kind: BindingKind::Uniform(StructLayout::new("Lights", &members)),
        });
    }

    if plan.needs_material_uniform() {
        let mut members = vec![
            ("emissive", MemberType::Vec3),
            ("ambient", MemberType::Vec3),
            ("diffuse", MemberType::Vec3),
            ("specular", MemberType::Vec3),
        ];
        if plan
            .specular
            .is_some_and(|s| s.exponent == Exponent::Uniform)
        {
            members.push(("shininess", MemberType::F32));
        }
        bindings.push(Binding {
            group: GROUP,
            binding: MATERIAL_BINDING,
            name: "material",
            kind: BindingKind::Uniform(StructLayout::new("Material", &members)),
        });
    }
    if !textures.is_empty() {
        bindings.push(Binding {
            group: GROUP,
            binding: SAMPLER_BINDING,
            name: "texture_sampler",
            kind: BindingKind::Sampler,
        });
    }
    for slot in textures {
        bindings.push(Binding {
            group: GROUP,
            binding: slot.binding(),
            name: slot.binding_name(),
            kind: BindingKind::Texture,
        });
    }

    Interface {
        vertex_inputs,
        varyings,
        bindings,
    }
}
