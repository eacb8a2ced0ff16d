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

/// A vertex attribute's format, as wgpu names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VertexFormat {
    /// Three f32s.
    Float32x3,
}

impl VertexFormat {
    /// wgpu's name for it.
    pub fn name(self) -> &'static str {
        match self {
            VertexFormat::Float32x3 => "float32x3",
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
}

/// What a binding holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BindingKind {
    /// A uniform buffer.
    Uniform,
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
    /// The uniform struct's layout.
    pub layout: StructLayout,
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
}

/// The name of member `field` of light `index` in the lights uniform, e.g. `light0_color`.
pub fn light_member(index: usize, field: &str) -> String {
    format!("light{index}_{field}")
}

pub(crate) fn build(plan: &LightingPlan) -> Interface {
    let lit = plan.is_lit();
    let position = plan.needs_position();
    let vertex_color = plan.needs_vertex_color();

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

    let mut varyings = Vec::new();
    let mut varying = |name, interpolation| {
        let location = varyings.len() as u32;
        varyings.push(Varying {
            location,
            name,
            interpolation,
        });
    };
    match plan.stage {
        Stage::Vertex => varying("color", plan.color_interpolation),
        Stage::Fragment => {
            if position {
                varying("world_position", VaryingInterpolation::Perspective);
            }
            if lit {
                varying("world_normal", VaryingInterpolation::Perspective);
            }
            if vertex_color {
                varying("vertex_color", VaryingInterpolation::Perspective);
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
        kind: BindingKind::Uniform,
        layout: StructLayout::new("Camera", &camera),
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
            kind: BindingKind::Uniform,
            layout: StructLayout::new("Lights", &members),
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
            kind: BindingKind::Uniform,
            layout: StructLayout::new("Material", &members),
        });
    }

    Interface {
        vertex_inputs,
        varyings,
        bindings,
    }
}
