//! phongc's generated shaders against hand-written expert shaders with the same interface
//! and the same docs/language.md, "The lighting equation" guarantees (`benches/expert/*.wgsl`), for the five configurations
//! of `benches/expert/configs.phong`:
//!
//! - instructions per stage: SPIR-V instructions in function bodies of the stage's module
//!   with every call inlined and uncalled functions removed (`spirv-opt
//!   --inline-entry-points-exhaustive --eliminate-dead-functions`), and after `spirv-opt
//!   -O`, for both sides alike;
//! - warm frame time at 512 × 512 (lavapipe where there is no GPU), the two renderers'
//!   frames interleaved, medians;
//! - the largest difference between the two images, in 8-bit levels, to show the expert
//!   shader computes the same thing.
//!
//! Run: `cargo bench -p phongc-render --bench expert` (needs `spirv-opt` from spirv-tools;
//! prints a markdown table).

use phongc_gpu::{Gpu, PipelineShader, Rgba8, SceneRenderer};
use std::path::{Path, PathBuf};

#[path = "support/measure.rs"]
mod measure;
use measure::{frame_ms, median, sizes};

const SIZE: u32 = 512;
const FRAMES: usize = 61;

/// (scene, the phongc shader drawn for its one object).
const CONFIGS: [(&str, &str); 5] = [
    ("blinn_two_lights", "blinn_two_lights.ball"),
    ("phong_reflect_infinite", "phong_reflect_infinite.ball"),
    ("gouraud_uniform_two_points", "gouraud_uniform"),
    ("phong_diffuse_only", "phong_diffuse_only.ball"),
    ("fixed_function_object", "fixed_function_object.ball"),
];

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/expert")
}

fn main() {
    let gpu = Gpu::new().expect("a Vulkan adapter (apt-get install mesa-vulkan-drivers)");
    let scratch = std::env::temp_dir().join(format!("phongc-expert-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch directory");
    let sources = phongc::load_sources(&[dir().join("configs.phong")]).expect("configs.phong");
    let compilation = phongc::compile(sources);
    let shaders = compilation.shaders().expect("the configurations compile");
    let program = compilation.program().expect("valid");
    println!(
        "adapter: {}; {SIZE}x{SIZE}; median of {FRAMES} interleaved warm frames\n",
        gpu.adapter
    );
    println!(
        "| configuration | vertex inlined (phongc / expert) | vertex -O | fragment inlined | fragment -O | ratio -O (fragment) | frame ms (phongc / expert) | ratio | max image difference |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut ratios = (Vec::new(), Vec::new());
    for (scene_name, shader_name) in CONFIGS {
        let scene = program
            .scenes
            .iter()
            .find(|s| s.name == scene_name)
            .expect("the scene");
        let ours = shaders
            .iter()
            .find(|s| s.name() == shader_name)
            .expect("the shader");
        let text = std::fs::read_to_string(dir().join(format!("{scene_name}.wgsl")))
            .expect("the expert shader");
        let module = naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{scene_name}.wgsl: {}", e.emit_to_string(&text)));
        let expert = phongc_emit::validate(module).expect("the expert shader validates");

        let [our_vertex, our_fragment] = sizes(&ours.validated, &scratch);
        let [their_vertex, their_fragment] = sizes(&expert, &scratch);

        let interface = ours.plan.interface();
        let renderer = |name, module| {
            let shader = PipelineShader {
                name,
                interface,
                module,
                alpha_test: None,
            };
            SceneRenderer::<Rgba8>::with_shaders(&gpu, scene, &[shader], SIZE, SIZE)
                .expect("renderer")
        };
        let generated = renderer(shader_name, &ours.validated.module);
        let hand_written = renderer(scene_name, &expert.module);
        let difference = generated
            .draw()
            .expect("draw")
            .iter()
            .zip(hand_written.draw().expect("draw"))
            .map(|(a, b)| a.abs_diff(b))
            .max()
            .unwrap_or(0);
        for _ in 0..3 {
            frame_ms(&generated);
            frame_ms(&hand_written);
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for _ in 0..FRAMES {
            a.push(frame_ms(&generated));
            b.push(frame_ms(&hand_written));
        }
        let (a, b) = (median(a), median(b));
        let instruction_ratio = our_fragment.1 as f64 / their_fragment.1 as f64;
        ratios.0.push(instruction_ratio);
        ratios.1.push(a / b);
        println!(
            "| {scene_name} | {} / {} | {} / {} | {} / {} | {} / {} | {instruction_ratio:.2} | {a:.2} / {b:.2} | {:.3} | {difference} |",
            our_vertex.0,
            their_vertex.0,
            our_vertex.1,
            their_vertex.1,
            our_fragment.0,
            their_fragment.0,
            our_fragment.1,
            their_fragment.1,
            a / b,
        );
    }
    println!(
        "\nmedian fragment ratio after -O: {:.2}; median frame-time ratio: {:.3}",
        median(ratios.0),
        median(ratios.1)
    );
    let _ = std::fs::remove_dir_all(&scratch);
}
