//! Specialised shaders against the uber-shader, per shipped scene: the fragment stage's
//! size (SPIR-V instructions in function bodies, naga IR expressions) and the warm frame
//! time at 512 × 512 (lavapipe where there is no GPU), both measured in the same run with
//! the two renderers' frames interleaved, medians of `FRAMES` frames each.
//!
//! Run: `cargo bench -p phongc-render --bench specialisation` (prints a markdown table).

use phongc_gpu::{Gpu, Rgba8, SceneRenderer};
use std::time::Instant;

const SIZE: u32 = 512;
const FRAMES: usize = 41;

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn frame_ms(renderer: &SceneRenderer<'_, Rgba8>) -> f64 {
    let start = Instant::now();
    renderer.draw().expect("draw");
    start.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let gpu = Gpu::new().expect("a Vulkan adapter (apt-get install mesa-vulkan-drivers)");
    let uber = phongc::compile_uber().expect("the uber-shader validates");
    let uber_size = uber.fragment_size().expect("uber size");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
    let files = phongc::phong_files(&[root]).expect("shaders/");
    println!(
        "adapter: {}; {SIZE}x{SIZE}; median of {FRAMES} interleaved warm frames\n",
        gpu.adapter
    );
    println!(
        "| scene | fragment SPIR-V instructions (specialised / uber) | ratio | naga expressions (specialised / uber) | ratio | frame ms (specialised / uber) | ratio |"
    );
    println!("|---|---|---|---|---|---|---|");
    for file in files {
        let sources = phongc::load_sources(std::slice::from_ref(&file)).expect("readable");
        let compilation = phongc::compile(sources);
        for scene in &compilation.program().expect("valid").scenes {
            let shaders = phongc::compile_scene(scene).expect("compiles");
            let objects: Vec<_> = shaders.iter().collect();
            let sizes: Vec<phongc::size::StageSize> = objects
                .iter()
                .map(|s| s.fragment_size().expect("size"))
                .collect();
            let count = sizes.len() as f64;
            let spirv = sizes
                .iter()
                .map(|s| s.spirv_instructions as f64)
                .sum::<f64>()
                / count;
            let exprs = sizes.iter().map(|s| s.naga_expressions as f64).sum::<f64>() / count;
            let specialised =
                SceneRenderer::<Rgba8>::new(&gpu, scene, &objects, SIZE, SIZE).expect("renderer");
            let baseline = phongc_render::uber_renderer(&gpu, scene, &uber, SIZE, SIZE)
                .expect("uber renderer");
            for _ in 0..3 {
                frame_ms(&specialised);
                frame_ms(&baseline);
            }
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for _ in 0..FRAMES {
                a.push(frame_ms(&specialised));
                b.push(frame_ms(&baseline));
            }
            let (a, b) = (median(a), median(b));
            println!(
                "| {} | {spirv:.0} / {} | {:.2} | {exprs:.0} / {} | {:.2} | {a:.2} / {b:.2} | {:.2} |",
                scene.name,
                uber_size.spirv_instructions,
                spirv / uber_size.spirv_instructions as f64,
                uber_size.naga_expressions,
                exprs / uber_size.naga_expressions as f64,
                a / b
            );
        }
    }
}
