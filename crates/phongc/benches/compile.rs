//! Compile time, per shader: phongc from `.phong` text to WGSL + GLSL 450 + SPIR-V, all
//! validated, against naga's own path for the equivalent WGSL (parse + validate + write
//! the same three targets), in the same run. The WGSL fed to naga is the text phongc
//! generates for that shader, so both paths produce the same shader.
//!
//! Run: `cargo bench -p phongc --bench compile`; figures go to BENCHMARKS.md.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use naga::back::{glsl, spv, wgsl};
use naga::valid::{Capabilities, ValidationFlags, Validator};
use std::hint::black_box;

const SHADERS: &[(&str, &str)] = &[
    (
        "ruby_blinn",
        "shader ruby_blinn { material = ruby; model = blinn; lights = [directional, point]; viewer = local }",
    ),
    (
        "any_gouraud",
        "shader any_gouraud { model = gouraud; lights = [point, point] }",
    ),
    (
        "fixed_function",
        "shader fixed_function { material = white_plastic; model = gouraud; specular = halfway; lights = [directional]; viewer = infinite }",
    ),
    (
        "chrome_phong_3",
        "shader chrome_phong_3 { material = chrome; model = phong; lights = [directional, point, point] }",
    ),
    (
        "gold_flat",
        "shader gold_flat { material = gold; model = flat; lights = [directional] }",
    ),
    (
        "emerald_unlit",
        "shader emerald_unlit { material = emerald; model = unlit }",
    ),
];

/// phongc: text → checked program → plan → naga module → validation → three targets.
fn phongc_all_targets(text: &str) -> usize {
    let compilation = phongc::compile_str("bench.phong", text);
    let shaders = compilation.shaders().expect("compiles");
    let shader = &shaders[0];
    let wgsl = shader.wgsl().expect("wgsl");
    let (vert, frag) = shader.glsl(phongc::GlslVersion::V450).expect("glsl");
    let spirv = shader.spirv().expect("spirv");
    wgsl.len() + vert.len() + frag.len() + spirv.len()
}

fn glsl_stage(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    stage: naga::ShaderStage,
    entry: &str,
) -> String {
    let options = glsl::Options {
        version: glsl::Version::Desktop(450),
        writer_flags: glsl::WriterFlags::ADJUST_COORDINATE_SPACE,
        binding_map: Default::default(),
        zero_initialize_workgroup_memory: false,
    };
    let pipeline = glsl::PipelineOptions {
        shader_stage: stage,
        entry_point: entry.into(),
        multiview: None,
    };
    let mut out = String::new();
    glsl::Writer::new(
        &mut out,
        module,
        info,
        &options,
        &pipeline,
        Default::default(),
    )
    .expect("glsl writer")
    .write()
    .expect("glsl");
    out
}

/// naga: WGSL text → module → validation → the same three targets.
fn naga_all_targets(source: &str) -> usize {
    let module = naga::front::wgsl::parse_str(source).expect("parses");
    let info = Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(&module)
        .expect("valid");
    let wgsl = wgsl::write_string(&module, &info, wgsl::WriterFlags::empty()).expect("wgsl");
    let vert = glsl_stage(&module, &info, naga::ShaderStage::Vertex, "vs_main");
    let frag = glsl_stage(&module, &info, naga::ShaderStage::Fragment, "fs_main");
    let options = spv::Options {
        lang_version: (1, 0),
        flags: spv::WriterFlags::ADJUST_COORDINATE_SPACE | spv::WriterFlags::LABEL_VARYINGS,
        ..spv::Options::default()
    };
    let spirv = spv::write_vec(&module, &info, &options, None).expect("spirv");
    wgsl.len() + vert.len() + frag.len() + spirv.len()
}

fn compile_time(c: &mut Criterion) {
    let mut group = c.benchmark_group("text_to_three_targets");
    for &(name, text) in SHADERS {
        let wgsl = phongc::compile_str("bench.phong", text)
            .shaders()
            .expect("compiles")[0]
            .wgsl()
            .expect("wgsl");
        group.bench_with_input(BenchmarkId::new("phongc", name), text, |b, text| {
            b.iter(|| phongc_all_targets(black_box(text)))
        });
        group.bench_with_input(BenchmarkId::new("naga_wgsl", name), &wgsl, |b, wgsl| {
            b.iter(|| naga_all_targets(black_box(wgsl)))
        });
    }
    group.finish();
}

/// A scene with every built-in material on two objects (48 objects, 24 variants): compiled
/// with variant sharing (`Compilation::shaders`), against lowering and validating every
/// object's shader separately (both in parallel).
fn scene_variants(c: &mut Criterion) {
    let names: Vec<String> = phongc::compile_str("x.phong", "")
        .program()
        .expect("the library checks")
        .materials
        .iter()
        .map(|m| m.name.clone())
        .collect();
    let mut text = String::from(
        "scene s {\n light sun { direction = (0, 0, -1) }\n light lamp { position = (1, 2, 3) }\n",
    );
    for (i, m) in names.iter().enumerate() {
        text += &format!(" object a{i} {{ mesh = cube; material = {m}; model = phong }}\n");
        text += &format!(" object b{i} {{ mesh = sphere(8, 4); material = {m}; model = phong }}\n");
    }
    text += "}\n";
    let compilation = phongc::compile_str("scene.phong", &text);
    let shaders = compilation.shaders().expect("compiles");
    eprintln!(
        "scene of {} objects: {} distinct variants",
        shaders.len(),
        phongc::Variants::of(shaders.iter().map(|s| &s.plan)).len()
    );
    let mut group = c.benchmark_group("scene_48_objects_24_materials");
    group.bench_function("shared_variants", |b| {
        b.iter(|| black_box(compilation.shaders().expect("compiles")))
    });
    // Also on every core, as `shaders()` is, so only the sharing differs.
    group.bench_function("every_shader", |b| {
        use rayon::prelude::*;
        b.iter(|| {
            let shaders: Vec<_> = compilation.program().expect("valid").shaders().collect();
            black_box(
                shaders
                    .par_iter()
                    .map(|s| phongc::CompiledShader::new(phongc::plan::plan(s)).expect("compiles"))
                    .collect::<Vec<_>>(),
            )
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(40);
    targets = compile_time, scene_variants
}
criterion_main!(benches);
