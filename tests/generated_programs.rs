//! Random *valid* programs from a generator that follows the grammar: every one compiles
//! without diagnostics, and every shader it defines (declared ones and scene objects)
//! validates with naga, writes all three targets, and its WGSL parses and validates again.
//! Bounded: 150 programs of up to 6 materials and 6 shaders.

use phongc::GlslVersion;
use proptest::prelude::*;

const MODELS: [&str; 5] = ["flat", "gouraud", "phong", "blinn", "unlit"];
const LIGHTS: [&str; 2] = ["directional", "point"];

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (0.0f64..1.0).prop_map(|x| format!("{x:.4}")),
        (0u32..128).prop_map(|n| format!("{n}")),
        ((0.0f64..1.0), (1u32..129)).prop_map(|(a, b)| format!("{a:.3} * {b}")),
        ((0.0f64..2.0), (1u32..8)).prop_map(|(a, b)| format!("({a:.3} + 1) / {b}")),
    ]
}

fn colour() -> impl Strategy<Value = String> {
    prop_oneof![
        (0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0)
            .prop_map(|(r, g, b)| format!("rgb({r:.4}, {g:.4}, {b:.4})")),
        (0.0f64..1.0, 0.0f64..1.0).prop_map(|(s, c)| format!("{s:.3} * rgb({c:.3}, 0.5, 1)")),
    ]
}

fn coefficient() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => colour(),
        1 => (0.0f64..1.0).prop_map(|s| format!("{s:.3} * vertex_color")),
        1 => Just("vertex_color".to_string()),
    ]
}

/// A material block; it may inherit from a built-in one or an earlier one.
fn material(index: usize) -> impl Strategy<Value = String> {
    let parents = if index == 0 {
        vec!["ruby".to_string(), "chrome".to_string()]
    } else {
        vec!["ruby".into(), format!("m{}", index - 1)]
    };
    (
        proptest::option::of(proptest::sample::select(parents)),
        proptest::option::of(colour()),
        proptest::option::of(coefficient()),
        proptest::option::of(coefficient()),
        proptest::option::of(colour()),
        proptest::option::of(number()),
    )
        .prop_map(move |(parent, e, a, d, s, n)| {
            let mut text = format!("material m{index}");
            if let Some(p) = parent {
                text += &format!(" : {p}");
            }
            text += " {\n";
            for (name, value) in [
                ("emissive", e),
                ("ambient", a),
                ("diffuse", d),
                ("specular", s),
                ("shininess", n),
            ] {
                if let Some(v) = value {
                    text += &format!("    {name} = {v}\n");
                }
            }
            text + "}\n"
        })
}

fn shader(index: usize, materials: usize) -> impl Strategy<Value = String> {
    (
        proptest::option::of(0..materials.max(1)),
        proptest::sample::select(MODELS.to_vec()),
        proptest::option::of(proptest::sample::select(vec!["reflect", "halfway"])),
        proptest::collection::vec(proptest::sample::select(LIGHTS.to_vec()), 0..=8),
        proptest::sample::select(vec!["local", "infinite"]),
        proptest::option::of(proptest::sample::select(vec![
            "exact", "squaring", "schlick",
        ])),
    )
        .prop_map(move |(material, model, specular, lights, viewer, power)| {
            let mut text = format!("shader s{index} {{ model = {model}");
            let baked = material.filter(|_| materials > 0);
            if let Some(m) = baked {
                text += &format!("; material = m{m}");
            }
            if model != "unlit" {
                if let Some(s) = specular {
                    text += &format!("; specular = {s}");
                }
                // `squaring` needs the exponent at generation time: a baked material.
                if let Some(p) = power.filter(|p| *p != "squaring" || baked.is_some()) {
                    text += &format!("; power = {p}");
                }
                text += &format!("; lights = [{}]; viewer = {viewer}", lights.join(", "));
            }
            text + " }\n"
        })
}

fn scene(materials: usize) -> impl Strategy<Value = String> {
    (
        proptest::collection::vec((any::<bool>(), -3.0f64..3.0, 0.0f64..0.5), 0..=4),
        proptest::collection::vec((0..materials.max(1), proptest::sample::select(MODELS.to_vec()), 3u32..24), 1..=3),
        proptest::sample::select(vec!["local", "infinite"]),
    )
        .prop_map(move |(lights, objects, viewer)| {
            let mut text = format!("scene world {{\n    viewer = {viewer}\n    ambient = rgb(0.1, 0.1, 0.1)\n");
            for (i, (point, x, q)) in lights.iter().enumerate() {
                text += &if *point {
                    format!("    light l{i} {{ position = ({x:.3}, 2, 2); attenuation = (1, 0, {q:.3}) }}\n")
                } else {
                    format!("    light l{i} {{ direction = ({x:.3}, -1, -1) }}\n")
                };
            }
            for (i, (m, model, slices)) in objects.iter().enumerate() {
                let material = if materials > 0 { format!("m{m}") } else { "gold".into() };
                text += &format!("    object o{i} {{ mesh = sphere({slices}, {}); material = {material}; model = {model} }}\n", slices / 2 + 2);
            }
            text + "}\n"
        })
}

fn program() -> impl Strategy<Value = String> {
    (0usize..=6, 0usize..=6).prop_flat_map(|(materials, shaders)| {
        let ms: Vec<_> = (0..materials).map(material).collect();
        let ss: Vec<_> = (0..shaders).map(|i| shader(i, materials)).collect();
        (ms, ss, proptest::option::of(scene(materials)))
            .prop_map(|(ms, ss, sc)| ms.concat() + &ss.concat() + &sc.unwrap_or_default())
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_generated_program_compiles_and_every_output_validates(text in program()) {
        let compilation = phongc::compile_str("generated.phong", &text);
        // Generated programs include lit shaders without lights and materials without
        // colour on purpose (the code generator must handle them): W0004 warns of them,
        // and nothing else may be reported.
        prop_assert!(
            compilation.diagnostics.iter().all(|d| d.code == phongc::Code::Suspicious),
            "{}\n{}",
            text,
            compilation.render_diagnostics()
        );
        let shaders = compilation.shaders().map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        for shader in &shaders {
            let wgsl = shader.wgsl().map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
            for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
                shader.glsl(version).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
            }
            shader.spirv().map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
            let module = naga::front::wgsl::parse_str(&wgsl).map_err(|e| TestCaseError::fail(e.emit_to_string(&wgsl)))?;
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), Default::default())
                .validate(&module)
                .map_err(|e| TestCaseError::fail(e.emit_to_string(&wgsl)))?;
        }
    }
}
