//! The uniform structs: one Rust type per distinct layout, shared through `blocks`, and
//! the trait each block implements so that an engine fills any shader's from one set of
//! values.

use super::*;

pub(super) fn uniform_struct(out: &mut String, name: &str, layout: &StructLayout) {
    let _ = writeln!(
        out,
        "    /// The `{}` uniform, laid out as naga lays it out (checked below).",
        layout.type_name
    );
    let _ = writeln!(out, "    #[repr(C)]");
    let _ = writeln!(
        out,
        "    #[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]"
    );
    let _ = writeln!(out, "    pub struct {name} {{");
    let (mut cursor, mut pads) = (0u32, Vec::new());
    let mut pad = |out: &mut String, from: u32, to: u32| {
        if to > from {
            let _ = writeln!(
                out,
                "        _pad{}: [u32; {}],",
                pads.len(),
                (to - from) / 4
            );
            pads.push((to - from) / 4);
        }
    };
    for member in &layout.members {
        pad(out, cursor, member.offset);
        let _ = writeln!(out, "        /// `{}` in WGSL.", member.ty.wgsl());
        let _ = writeln!(
            out,
            "        pub {}: {},",
            member.name(),
            rust_type(member.ty)
        );
        cursor = member.offset + member.ty.size();
    }
    pad(out, cursor, layout.size);
    let _ = writeln!(out, "    }}");
    // The padding is private: a value is made with `new`, every member named in order.
    let parameters: Vec<String> = layout
        .members
        .iter()
        .map(|m| format!("{}: {}", m.name(), rust_type(m.ty)))
        .collect();
    let mut fields: Vec<String> = layout.members.iter().map(|m| m.name()).collect();
    fields.extend(
        pads.iter()
            .enumerate()
            .map(|(i, n)| format!("_pad{i}: [0; {n}]")),
    );
    let _ = writeln!(out, "    impl {name} {{");
    let _ = writeln!(
        out,
        "        /// Every member, in the struct's order; the padding is zero."
    );
    let _ = writeln!(out, "        #[allow(clippy::too_many_arguments)]");
    let _ = writeln!(
        out,
        "        pub const fn new({}) -> Self {{ Self {{ {} }} }}",
        parameters.join(", "),
        fields.join(", ")
    );
    let _ = writeln!(out, "    }}");
    let _ = writeln!(
        out,
        "    const _: () = assert!(::core::mem::size_of::<{name}>() == {});",
        layout.size
    );
    for member in &layout.members {
        let _ = writeln!(
            out,
            "    const _: () = assert!(::core::mem::offset_of!({name}, {}) == {});",
            member.name(),
            member.offset
        );
    }
}

/// The uniform structs of every shader, one Rust type per distinct layout: shaders whose
/// `Camera` blocks are the same share one `Camera` type, which each module re-exports.
pub(super) struct Blocks<'a> {
    /// Each distinct layout with its Rust name, in order of first use.
    distinct: Vec<(String, &'a StructLayout)>,
}

impl<'a> Blocks<'a> {
    pub(super) fn of(shaders: &'a [CompiledShader]) -> Self {
        let mut distinct: Vec<(String, &'a StructLayout)> = Vec::new();
        for shader in shaders {
            for layout in shader
                .plan
                .interface()
                .bindings
                .iter()
                .filter_map(|b| b.layout())
            {
                if !distinct.iter().any(|(_, l)| *l == layout) {
                    let mut name = block_name(layout);
                    // Two shapes whose hashes collide still get two names.
                    while distinct.iter().any(|(n, _)| *n == name) {
                        name.push('_');
                    }
                    distinct.push((name, layout));
                }
            }
        }
        Blocks { distinct }
    }

    /// The Rust name of `layout`'s type in the shared `blocks` module.
    pub(super) fn name(&self, layout: &StructLayout) -> &str {
        self.distinct
            .iter()
            .find(|(_, l)| *l == layout)
            .map_or("", |(name, _)| name.as_str())
    }

    pub(super) fn write(&self, out: &mut String) {
        if self.distinct.is_empty() {
            return;
        }
        let _ = writeln!(
            out,
            "\n/// Every distinct uniform struct of the shaders below, once: a shader module's\n\
             /// `Camera` is one of these, shared with every shader whose `Camera` is the same."
        );
        let _ = writeln!(
            out,
            "#[allow(dead_code, non_camel_case_types, clippy::all)]"
        );
        let _ = writeln!(out, "pub mod blocks {{");
        out.push_str(BLOCK_VALUES);
        for (name, layout) in &self.distinct {
            uniform_struct(out, name, layout);
            block_trait_impl(out, name, layout);
        }
        let _ = writeln!(out, "}}");
    }
}

/// `impl CameraBlock`, `LightsBlock` or `MaterialBlock` for one block: each member from
/// the value of its name (a light's from `lights[i]`, zero past the list's end).
pub(super) fn block_trait_impl(out: &mut String, name: &str, layout: &StructLayout) {
    use phongc::plan::{Field, LightsField};
    // A block's members are all of its uniform: the first says which one it is.
    let (trait_name, values) = match layout.members.first().map(|m| m.field) {
        Some(Field::Camera(_)) => ("CameraBlock", "CameraValues"),
        Some(Field::Lights(_)) => ("LightsBlock", "LightsValues<'_>"),
        Some(Field::Material(_)) => ("MaterialBlock", "MaterialValues"),
        Some(Field::LightRecord(_)) | None => return,
    };
    let arguments: Vec<String> = layout
        .members
        .iter()
        .map(|m| match m.field {
            Field::Lights(LightsField::Light { index, field }) => format!(
                "v.lights.get({index}).map_or(Default::default(), |l| l.{})",
                field.name()
            ),
            Field::Camera(_) | Field::Lights(_) | Field::Material(_) | Field::LightRecord(_) => {
                format!("v.{}", m.name())
            }
        })
        .collect();
    let _ = writeln!(out, "    impl {trait_name} for {name} {{");
    let _ = writeln!(
        out,
        "        fn from_values(v: &{values}) -> Self {{ Self::new({}) }}",
        arguments.join(", ")
    );
    let _ = writeln!(out, "    }}");
}

/// The values any shader's blocks are filled from, and the traits the blocks implement,
/// so one function fills the `Camera` (or `Lights`, `Material`) of shaders of different
/// shapes.
pub(super) const BLOCK_VALUES: &str = r#"    /// Everything a `Camera` block of any shader may hold; each shader's `Camera` takes the
    /// members it has ([`CameraBlock::from_values`]).
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct CameraValues {
        /// World → clip.
        pub view_proj: [[f32; 4]; 4],
        /// Object → clip (`view_proj · model`), for shaders that read no world position.
        pub model_view_proj: [[f32; 4]; 4],
        /// Object → world.
        pub model: [[f32; 4]; 4],
        /// The inverse transpose of `model`'s 3×3 (`super::mat3_columns`).
        pub normal_matrix: [[f32; 4]; 3],
        /// The eye, for a local viewer.
        pub eye_position: [f32; 3],
        /// normalize(eye − target), for an infinite viewer.
        pub view_direction: [f32; 3],
        /// A per-vertex dynamic shader's object list: its start in the lists buffer.
        pub light_list_start: f32,
        /// Its length.
        pub light_list_length: f32,
    }
    /// One baked light's values (`phongc_host::frame` computes L, H and the cone). The
    /// default is zero everywhere but `range`, which is `f32::MAX`: no window.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct LightValues {
        /// A directional light's L = −normalize(direction).
        pub to_light: [f32; 3],
        /// H = normalize(L + V), for a directional light, an infinite viewer and the halfway form.
        pub halfway: [f32; 3],
        /// Its one colour (diffuse and specular).
        pub color: [f32; 3],
        /// GL_AMBIENT.
        pub ambient: [f32; 3],
        /// GL_DIFFUSE.
        pub diffuse: [f32; 3],
        /// GL_SPECULAR.
        pub specular: [f32; 3],
        /// A point or spot light's position.
        pub position: [f32; 3],
        /// (constant, linear, quadratic).
        pub attenuation: [f32; 3],
        /// A spot light's unit axis.
        pub spot_direction: [f32; 3],
        /// cos(cutoff).
        pub spot_cos_cutoff: f32,
        /// The cone's exponent.
        pub spot_exponent: f32,
        /// A windowed light's range R: its attenuation is multiplied by
        /// clamp(1 − (d/R)⁴, 0, 1)² (`f32::MAX`: a light without one, window 1).
        pub range: f32,
    }
    impl Default for LightValues {
        fn default() -> Self {
            LightValues {
                to_light: [0.0; 3],
                halfway: [0.0; 3],
                color: [0.0; 3],
                ambient: [0.0; 3],
                diffuse: [0.0; 3],
                specular: [0.0; 3],
                position: [0.0; 3],
                attenuation: [0.0; 3],
                spot_direction: [0.0; 3],
                spot_cos_cutoff: 0.0,
                spot_exponent: 0.0,
                range: f32::MAX,
            }
        }
    }
    /// Everything a `Lights` block of any shader may hold.
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct LightsValues<'a> {
        /// The scene's ambient colour.
        pub ambient: [f32; 3],
        /// The baked lights, in the shader's order.
        pub lights: &'a [LightValues],
        /// A dynamic shader's record count.
        pub light_count: f32,
        /// A per-pixel dynamic shader's `phongc_host::ClusterGrid::uniforms`.
        pub cluster_grid: [f32; 3],
        /// Its depth mapping.
        pub cluster_depth: [f32; 3],
    }
    /// Everything a `Material` block holds (`super::materials` has every material's).
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct MaterialValues {
        /// ke.
        pub emissive: [f32; 3],
        /// ka.
        pub ambient: [f32; 3],
        /// kd.
        pub diffuse: [f32; 3],
        /// ks.
        pub specular: [f32; 3],
        /// n.
        pub shininess: f32,
    }
    /// A shader's `Camera` block, whatever its shape.
    pub trait CameraBlock: bytemuck::Pod {
        /// The block with the members it has, from `v`.
        fn from_values(v: &CameraValues) -> Self;
    }
    /// A shader's `Lights` block, whatever its shape.
    pub trait LightsBlock: bytemuck::Pod {
        /// The block with the members it has, from `v`.
        fn from_values(v: &LightsValues<'_>) -> Self;
    }
    /// A shader's `Material` block.
    pub trait MaterialBlock: bytemuck::Pod {
        /// The block from `v`.
        fn from_values(v: &MaterialValues) -> Self;
    }
"#;

/// `Camera_1a2b3c4d`: the WGSL type name and a hash of the layout, so that the name of a
/// shape stays the same however many other shapes a program has.
pub(super) fn block_name(layout: &StructLayout) -> String {
    // FNV-1a over the layout's text: stable across runs and platforms.
    let mut text = format!("{}:{}:{}", layout.type_name, layout.size, layout.align);
    for m in &layout.members {
        let _ = write!(text, ";{}:{}:{}", m.name(), m.ty.wgsl(), m.offset);
    }
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{}_{:08x}", layout.type_name, hash as u32)
}
