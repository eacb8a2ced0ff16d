//! Frame times per model at 512 × 512: a warm frame on the GPU (lavapipe where there is no
//! GPU), the first frame (pipelines built and compiled by the driver, draw, readback), and
//! the CPU reference, measured side by side. One sphere(64, 32) with a directional and an
//! attenuated point light, a local viewer and the ruby material.
//!
//! Run: `MESA_SHADER_CACHE_DISABLE=true cargo bench -p phongc-render --bench frames`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use phongc_gpu::{Gpu, Rgba8, SceneRenderer};
use std::hint::black_box;

const SIZE: u32 = 512;

fn scene_text(model: &str) -> String {
    format!(
        "scene bench {{\n ambient = rgb(0.2, 0.2, 0.2)\n camera {{ eye = (0, 0, 3); fov = 45 }}\n\
         light sun {{ direction = (-1, -1, -1) }}\n\
         light lamp {{ position = (2, 2, 2); attenuation = (1, 0.1, 0) }}\n\
         object ball {{ mesh = sphere(64, 32); material = ruby; model = {model} }}\n}}"
    )
}

fn frames(c: &mut Criterion) {
    let gpu = Gpu::new().expect("a Vulkan adapter (apt-get install mesa-vulkan-drivers)");
    eprintln!("adapter: {}", gpu.adapter);
    let mut warm = c.benchmark_group("gpu_warm_frame_512");
    let models = ["flat", "gouraud", "phong", "blinn", "unlit"];
    let compiled: Vec<_> = models
        .iter()
        .map(|model| {
            let compilation = phongc::compile_str("bench.phong", &scene_text(model));
            let scene = &compilation.program().expect("valid").scenes[0];
            let shaders = phongc::compile_scene(scene).expect("compiles");
            (model, compilation, shaders)
        })
        .collect();
    let renderer_for = |compilation: &phongc::Compilation, shaders: &[phongc::CompiledShader]| {
        let scene = &compilation.program().expect("valid").scenes[0];
        let objects: Vec<_> = shaders.iter().collect();
        SceneRenderer::<Rgba8>::new(&gpu, scene, &objects, SIZE, SIZE).expect("renderer")
    };
    for (model, compilation, shaders) in &compiled {
        let renderer = renderer_for(compilation, shaders);
        warm.bench_function(BenchmarkId::from_parameter(model), |b| {
            b.iter(|| black_box(renderer.draw().expect("draw")))
        });
    }
    warm.finish();

    let mut first = c.benchmark_group("gpu_first_frame_512");
    first.sample_size(10);
    for (model, compilation, shaders) in &compiled {
        first.bench_function(BenchmarkId::from_parameter(model), |b| {
            b.iter(|| black_box(renderer_for(compilation, shaders).draw().expect("draw")))
        });
    }
    first.finish();

    let mut cpu = c.benchmark_group("cpu_reference_512");
    cpu.sample_size(10);
    for (model, compilation, _) in &compiled {
        let scene = &compilation.program().expect("valid").scenes[0];
        cpu.bench_function(BenchmarkId::from_parameter(model), |b| {
            b.iter(|| black_box(phongc_reference::render(scene, SIZE, SIZE).expect("render")))
        });
    }
    cpu.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(20);
    targets = frames
}
criterion_main!(benches);
