//! The variant key: a canonical description of everything that changes the generated code.
//!
//! Every field of [`LightingPlan`] except its name is written out, so two plans with the
//! same key generate the same code. Floats are written as their bit patterns: two
//! materials that print alike but differ in the last bit are different variants.

use crate::{
    Channel, Coefficient, Equation, Exponent, FaceTerms, LightingPlan, SpecularTerm, TwoSided,
};
use std::fmt::Write;

fn coefficient(out: &mut String, label: &str, c: Option<Coefficient>) {
    let _ = match c {
        None => write!(out, "{label}=0;"),
        Some(Coefficient::Constant(v)) => write!(out, "{label}=c{};", bits(v)),
        Some(Coefficient::VertexColor(v)) => write!(out, "{label}=vc{};", bits(v)),
        Some(Coefficient::Uniform(m)) => write!(out, "{label}=u.{};", m.name()),
        Some(Coefficient::Texture(slot, addressing, v)) => {
            // Repeating is every earlier key's: only a clamping texture says so.
            let clamp = match addressing {
                crate::Addressing::Repeat => "",
                crate::Addressing::ClampToEdge => ".clamp",
            };
            write!(out, "{label}=t.{slot:?}{clamp}{};", bits(v))
        }
    };
}

fn bits(v: [f32; 3]) -> String {
    format!(
        "{:08x}.{:08x}.{:08x}",
        v[0].to_bits(),
        v[1].to_bits(),
        v[2].to_bits()
    )
}

pub(crate) fn variant_key(plan: &LightingPlan) -> String {
    // Destructured without `..`: a new field of the plan is a compile error here until
    // the key says whether it changes the code.
    let LightingPlan {
        name: _,
        equation,
        // Both derived from `equation` by `evaluation::wire`.
        interface: _,
        evaluation: _,
    } = plan;
    let Equation {
        stage,
        color_interpolation,
        emissive,
        ambient,
        unlit,
        diffuse,
        specular,
        lights,
        light_colors,
        two_sided,
        separate_specular,
        alpha,
        normal_map,
        output,
    } = equation;
    let mut out = String::from("v1;");
    let _ = write!(out, "stage={stage:?}/{color_interpolation:?};");
    coefficient(&mut out, "ke", *emissive);
    coefficient(&mut out, "ka", *ambient);
    coefficient(&mut out, "unlit", *unlit);
    coefficient(&mut out, "kd", *diffuse);
    specular_term(&mut out, *specular);
    match lights {
        crate::Lights::Baked(kinds) => {
            let kinds: Vec<&str> = kinds
                .iter()
                .map(|k| match k {
                    crate::LightKind::Directional => "D",
                    crate::LightKind::Point { windowed: false } => "P",
                    crate::LightKind::Spot { windowed: false } => "S",
                    // Written apart, so that the keys of lights without a range stay.
                    crate::LightKind::Point { windowed: true } => "Pw",
                    crate::LightKind::Spot { windowed: true } => "Sw",
                })
                .collect();
            let _ = write!(out, "lights={}", kinds.join(","));
        }
        crate::Lights::Dynamic(storage) => {
            let _ = write!(out, "lights=dynamic/{storage:?}");
        }
    }
    // Written only where it differs from the default, so that the keys of shaders without
    // the newer features (and the manifests that list them) stay as they were.
    if *light_colors == crate::LightColorForm::Separate {
        out.push_str(";colors=separate");
    }
    if *separate_specular {
        out.push_str(";separate_specular");
    }
    // The output changes a shader only through its colour textures' bindings (the code is
    // the same, and the target's encoding is not the shader's): written for those alone,
    // so that the keys of the rest stay as they were.
    let colour_textures = equation
        .textures()
        .into_iter()
        .any(|slot| slot.encoding(crate::Output::Srgb) == crate::Encoding::Srgb);
    if *output == crate::Output::Srgb && colour_textures {
        out.push_str(";output=srgb");
    }
    if let Some(crate::SurfaceMap { addressing, height }) = normal_map {
        let _ = write!(out, ";normal_map/{addressing:?}");
        if let Some(crate::Height { scale, channel }) = height {
            let _ = write!(out, "/height={:08x}", scale.to_bits());
            if *channel != crate::Channel::Red {
                let _ = write!(out, "/{channel:?}");
            }
        }
    }
    if let Some(crate::Alpha {
        front,
        back,
        map,
        cutoff,
    }) = alpha
    {
        let _ = write!(out, ";alpha={:08x}/{:08x}", front.to_bits(), back.to_bits());
        if let Some(crate::AlphaMapTerm {
            addressing,
            channel,
        }) = map
        {
            let _ = write!(out, "/map/{addressing:?}/{channel:?}");
        }
        if let Some(c) = cutoff {
            let _ = write!(out, "/cutoff={:08x}", c.to_bits());
        }
    }
    if let Some(TwoSided { back }) = two_sided {
        out.push_str(";two_sided");
        if let Some(FaceTerms {
            emissive,
            ambient,
            unlit,
            diffuse,
            specular,
        }) = back
        {
            out.push_str(";back:");
            coefficient(&mut out, "ke", *emissive);
            coefficient(&mut out, "ka", *ambient);
            coefficient(&mut out, "unlit", *unlit);
            coefficient(&mut out, "kd", *diffuse);
            specular_term(&mut out, *specular);
        }
    }
    out
}

fn specular_term(out: &mut String, specular: Option<SpecularTerm>) {
    match specular {
        None => out.push_str("ks=0;"),
        Some(SpecularTerm {
            coefficient: ks,
            form,
            exponent,
            power,
            viewer,
        }) => {
            coefficient(out, "ks", Some(ks));
            let exponent = match exponent {
                Exponent::Zero => "0".to_string(),
                Exponent::Constant(n) => format!("{:08x}", n.to_bits()),
                Exponent::Uniform => "u".to_string(),
                Exponent::Texture(_, addressing, n, channel) => match channel {
                    Channel::Red => format!("map/{addressing:?}/{:08x}", n.to_bits()),
                    other => format!("map/{addressing:?}/{:08x}/{other:?}", n.to_bits()),
                },
            };
            let _ = write!(out, "spec={form:?}/{viewer:?}/n={exponent}/{power:?};");
        }
    }
}
