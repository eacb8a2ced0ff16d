//! The primitive-id pass's fragment stages: one that writes (object, primitive index),
//! and for a cut-out the same after the alpha test its generated fragment stage makes.

use std::fmt::Write as _;

/// The object's index comes from group 1 at a dynamic offset, so one pipeline per
/// variant (and fixed-function state) serves every object.
pub(super) const ID_SHADER: &str = "
enable primitive_index;

@group(1) @binding(0) var<uniform> object_index: vec4<u32>;

@fragment
fn fs_ids(@builtin(primitive_index) primitive: u32) -> @location(0) vec2<u32> {
    return vec2<u32>(object_index.x, primitive);
}
";

/// The id fragment stage of a cut-out: [`ID_SHADER`]'s, after the alpha test its
/// generated fragment stage makes, on the same binding, varying and constants (bit for
/// bit), so that both passes keep the same fragments.
pub(super) fn cutout_ids(test: &phongc::plan::AlphaTest<'_>) -> String {
    let bits = |v: f32| format!("bitcast<f32>({:#010x}u)", v.to_bits());
    let mut arguments = String::from("@builtin(primitive_index) primitive: u32");
    let mut declarations = String::new();
    let mut alpha = if test.back == test.front {
        bits(test.front)
    } else {
        arguments.push_str(", @builtin(front_facing) front: bool");
        format!("select({}, {}, front)", bits(test.back), bits(test.front))
    };
    if let Some(map) = &test.map {
        let interpolation = match map.uv.interpolation {
            phongc::plan::VaryingInterpolation::Flat => "@interpolate(flat)",
            phongc::plan::VaryingInterpolation::Perspective => "@interpolate(perspective, center)",
        };
        let _ = write!(
            arguments,
            ", @location({}) {interpolation} uv: vec2<f32>",
            map.uv.location
        );
        let _ = write!(
            declarations,
            "@group(0) @binding({}) var opacity_map: texture_2d<f32>;\n\
             @group(0) @binding({}) var opacity_sampler: sampler;\n",
            map.texture.binding, map.sampler.binding
        );
        let texel = "textureSample(opacity_map, opacity_sampler, uv)";
        let opacity = match map.channel.component() {
            Some(c) => format!("{texel}[{c}]"),
            None => {
                let [r, g, b] = phongc::program::Channel::LUMINANCE.map(|w| bits(w as f32));
                format!("dot({texel}.xyz, vec3<f32>({r}, {g}, {b}))")
            }
        };
        alpha = format!("{alpha} * {opacity}");
    }
    format!(
        "enable primitive_index;\n\
         @group(1) @binding(0) var<uniform> object_index: vec4<u32>;\n\
         {declarations}\
         @fragment\n\
         fn fs_ids({arguments}) -> @location(0) vec2<u32> {{\n\
         \x20   if {alpha} < {} {{ discard; }}\n\
         \x20   return vec2<u32>(object_index.x, primitive);\n\
         }}\n",
        bits(test.cutoff)
    )
}
