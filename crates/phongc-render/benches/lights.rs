//! Frame time against light count (SPEC §8, issue 22): the same floor lit by 1 to 4,096
//! short-range point lights on a jittered grid, each reaching 1.6 grid steps (so about 8
//! lights reach any point), drawn at 512² by
//! - the baked shader (8 lights or fewer),
//! - the uber-shader (every light of the same records, each skipped past its range),
//! - the dynamic shader visiting every light (one cluster: no culling, each light still
//!   skipped past its range),
//! - its GLSL flavour's module (the records in a uniform array, every light visited; 170
//!   lights at most), drawn through wgpu from the same naga IR the GLSL is written from,
//! - the dynamic shader visiting its cluster's list (16 × 8 × 32 clusters),
//!
//! medians of interleaved warm frames in one run; and the host's own work per frame (the
//! records and cluster lists, `phongc_gpu::SceneLights`). Frame times include reading the
//! 512² image back, the same for every shader.
//!
//! Run: `cargo bench -p phongc-render --bench lights` (`-- quick` for 3 frames each).

use phongc_gpu::{Gpu, Rgba8, SceneLights, SceneRenderer};
use phongc_host::ClusterGrid;
use std::time::Instant;

const SIZE: u32 = 512;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn frame_ms(r: &SceneRenderer<'_, Rgba8>) -> f64 {
    let s = Instant::now();
    r.draw().expect("draws");
    s.elapsed().as_secs_f64() * 1e3
}

/// The scene of `n` lights, each object `lights = <mode>`.
fn scene_text(n: usize, mode: &str) -> String {
    let side = (n as f64).sqrt().ceil() as usize;
    let step = 20.0 / side as f64;
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut jitter = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.5 * step
    };
    let mut text = String::from(
        "scene bench { ambient = rgb(0.02, 0.02, 0.02)\n camera { eye = (0, 14, 9); target = (0, 0, 0); fov = 60; near = 0.5; far = 60 }\n",
    );
    for i in 0..n {
        let (gx, gz) = (i % side, i / side);
        let x = -10.0 + step * (gx as f64 + 0.5) + jitter();
        let z = -10.0 + step * (gz as f64 + 0.5) + jitter();
        let hue = i % 3;
        let color = [
            "rgb(0.9, 0.5, 0.3)",
            "rgb(0.3, 0.9, 0.5)",
            "rgb(0.4, 0.5, 1.0)",
        ][hue];
        let q = 4.0 / (step * step);
        text += &format!(
            " light l{i} {{ position = ({x:.4}, 0.6, {z:.4}); color = {color}; attenuation = (1, 0, {q:.5}); range = {:.4} }}\n",
            1.6 * step
        );
    }
    text += &format!(
        " object floor {{ mesh = plane; material = white_plastic; model = phong; lights = {mode}; scale = (10, 1, 10) }}\n}}"
    );
    text
}

fn scene(n: usize, mode: &str) -> phongc::program::Scene {
    let c = phongc::compile_str("bench.phong", &scene_text(n, mode));
    assert!(!c.has_errors(), "{}", c.render_diagnostics());
    c.program().expect("checked").scenes[0].clone()
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let frames = if quick { 3 } else { 9 };
    let gpu = Gpu::new().expect("a Vulkan adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let compiled_uber = phongc::compile_uber().expect("the uber-shader compiles");
    println!(
        "adapter: {}\n{SIZE}x{SIZE}, medians of {frames} interleaved warm frames (ms)\n",
        gpu.adapter
    );
    println!(
        "{:>6} {:>9} {:>9} {:>12} {:>12} {:>11} {:>9} {:>10}",
        "lights", "baked", "uber", "dynamic-all", "uniform-all", "clustered", "host", "per-cluster"
    );
    let mut baked_eight = None;
    for n in [1usize, 8, 64, 256, 1024, 4096] {
        let dynamic = scene(n, "dynamic");
        let mut all = phongc_render::scene_renderer::<Rgba8>(&gpu, &dynamic, SIZE, SIZE).unwrap();
        all.set_lights_on(
            &dynamic,
            ClusterGrid {
                tiles_x: 1,
                tiles_y: 1,
                slices: 1,
            },
        )
        .unwrap();
        let clustered = phongc_render::scene_renderer::<Rgba8>(&gpu, &dynamic, SIZE, SIZE).unwrap();
        let baked = (n <= phongc::MAX_LIGHTS).then(|| {
            let s = scene(n, "baked");
            phongc_render::scene_renderer::<Rgba8>(&gpu, &s, SIZE, SIZE).unwrap()
        });
        let uber =
            phongc_render::uber_renderer::<Rgba8>(&gpu, &dynamic, &compiled_uber, SIZE, SIZE)
                .unwrap();
        let uniform_shaders: Vec<phongc::CompiledShader> = phongc::compile_scene(&dynamic)
            .unwrap()
            .iter()
            .map(|s| {
                phongc::CompiledShader::new(
                    s.plan
                        .with_record_storage(phongc::plan::RecordStorage::Uniform)
                        .unwrap(),
                )
                .unwrap()
            })
            .collect();
        let refs: Vec<&phongc::CompiledShader> = uniform_shaders.iter().collect();
        let uniform_all = (n <= phongc_host::UNIFORM_CAPACITY)
            .then(|| SceneRenderer::<Rgba8>::new(&gpu, &dynamic, &refs, SIZE, SIZE).unwrap());
        // Each column's renderer, where it has one at this light count.
        let columns: [Option<&SceneRenderer<'_, Rgba8>>; 5] = [
            baked.as_ref(),
            Some(&uber),
            Some(&all),
            uniform_all.as_ref(),
            Some(&clustered),
        ];
        let renderers: Vec<&SceneRenderer<'_, Rgba8>> = columns.iter().flatten().copied().collect();
        for r in &renderers {
            frame_ms(r);
        }
        let mut times = vec![Vec::new(); renderers.len()];
        for _ in 0..frames {
            for (t, r) in times.iter_mut().zip(&renderers) {
                t.push(frame_ms(r));
            }
        }
        let mut medians = times.into_iter().map(median);
        let ms: Vec<Option<f64>> = columns
            .iter()
            .map(|c| c.and_then(|_| medians.next()))
            .collect();
        let host: Vec<f64> = (0..frames)
            .map(|_| {
                let s = Instant::now();
                let lights = SceneLights::new(&dynamic, SIZE, SIZE, glam::DVec3::ZERO);
                std::hint::black_box(&lights);
                s.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        let lights = SceneLights::new(&dynamic, SIZE, SIZE, glam::DVec3::ZERO);
        let clusters = lights.grid.len();
        let listed = lights.lists.len() - (clusters + 1);
        let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
        if n == 8 {
            baked_eight = ms[0];
        }
        println!(
            "{n:>6} {:>9} {:>9} {:>12} {:>12} {:>11} {:>9.3} {:>10.1}",
            cell(ms[0]),
            cell(ms[1]),
            cell(ms[2]),
            cell(ms[3]),
            cell(ms[4]),
            median(host),
            listed as f64 / clusters as f64
        );
        if let Some(b8) = baked_eight {
            let ratio = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.2}x", v / b8));
            println!(
                "        ratios to baked 8: uber {}, dynamic-all {}, uniform-all {}, clustered {}",
                ratio(ms[1]),
                ratio(ms[2]),
                ratio(ms[3]),
                ratio(ms[4])
            );
        }
    }
}
