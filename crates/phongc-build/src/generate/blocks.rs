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
    offset_asserts(out, name, layout);
}

/// Compile-time asserts that the Rust type `name` puts every member of `layout` where
/// the shaders read it.
pub(super) fn offset_asserts(out: &mut String, name: &str, layout: &StructLayout) {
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
        super::values::block_values(out);
        out.push_str(BLOCK_TRAITS);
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
pub(super) const BLOCK_TRAITS: &str = r#"    /// A shader's `Camera` block, whatever its shape.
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
