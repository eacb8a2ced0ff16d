//! What each fixed-function feature (docs/language.md, "A tour of the language") costs where it is used, and that it costs nothing where it is
//! not: pairs of one-ball scenes (`benches/features/configs.phong`) that differ by one
//! feature, each against `base` (or `gouraud_base`):
//!
//! - instructions per stage, with every call inlined and after `spirv-opt -O`;
//! - warm frame time at 512 × 512, the two scenes' frames interleaved, medians;
//! - whether the SPIR-V is the base's, word for word (it must be for `cutoff_180`, a point
//!   light written the GL way), and the largest difference between the two images.
//!
//! Run: `cargo bench -p phongc-render --bench feature_cost` (needs `spirv-opt`; prints a
//! markdown table).

use phongc_gpu::{Gpu, PipelineShader, Rgba8, SceneRenderer};
use std::path::Path;

#[path = "support/measure.rs"]
mod measure;
use measure::{frame_ms, median, sizes};

const SIZE: u32 = 512;
const FRAMES: usize = 61;

/// (scene with the feature, the scene without it).
const PAIRS: [(&str, &str); 7] = [
    ("cutoff_180", "base"),
    ("spot", "base"),
    ("light_colors", "base"),
    ("gouraud_spot", "gouraud_base"),
    ("two_sided", "base"),
    ("gouraud_separate_specular", "gouraud_base"),
    ("translucent", "base"),
];

fn main() {
    let gpu = Gpu::new().expect("a Vulkan adapter (apt-get install mesa-vulkan-drivers)");
    let scratch = std::env::temp_dir().join(format!("phongc-features-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch directory");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/features/configs.phong");
    let compilation = phongc::compile(phongc::load_sources(&[path]).expect("configs.phong"));
    let shaders = compilation.shaders().expect("the configurations compile");
    let program = compilation.program().expect("valid");
    let find = |scene: &str| {
        let shader = shaders
            .iter()
            .find(|s| s.name() == format!("{scene}.ball"))
            .expect("the shader");
        let scene = program.scene(scene).expect("the scene");
        (scene, shader)
    };
    println!(
        "adapter: {}; {SIZE}x{SIZE}; median of {FRAMES} interleaved warm frames\n",
        gpu.adapter
    );
    println!(
        "| feature (against) | vertex inlined (with / without) | vertex -O | fragment inlined | fragment -O | frame ms (with / without) | ratio | SPIR-V identical | max image difference |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (with, without) in PAIRS {
        let (scene_a, a) = find(with);
        let (scene_b, b) = find(without);
        let [va, fa] = sizes(&a.validated, &scratch);
        let [vb, fb] = sizes(&b.validated, &scratch);
        let identical = a.spirv().expect("SPIR-V") == b.spirv().expect("SPIR-V");
        let renderer = |scene, shader: &phongc::CompiledShader| {
            let pipeline = PipelineShader::from(shader);
            SceneRenderer::<Rgba8>::with_shaders(&gpu, scene, &[pipeline], SIZE, SIZE)
                .expect("renderer")
        };
        let (ra, rb) = (renderer(scene_a, a), renderer(scene_b, b));
        let difference = ra
            .draw()
            .expect("draw")
            .iter()
            .zip(rb.draw().expect("draw"))
            .map(|(x, y)| x.abs_diff(y))
            .max()
            .unwrap_or(0);
        for _ in 0..3 {
            frame_ms(&ra);
            frame_ms(&rb);
        }
        let (mut ta, mut tb) = (Vec::new(), Vec::new());
        for _ in 0..FRAMES {
            ta.push(frame_ms(&ra));
            tb.push(frame_ms(&rb));
        }
        let (ta, tb) = (median(ta), median(tb));
        println!(
            "| {with} ({without}) | {} / {} | {} / {} | {} / {} | {} / {} | {ta:.2} / {tb:.2} | {:.3} | {} | {difference} |",
            va.0,
            vb.0,
            va.1,
            vb.1,
            fa.0,
            fb.0,
            fa.1,
            fb.1,
            ta / tb,
            if identical { "yes" } else { "no" },
        );
    }
    let _ = std::fs::remove_dir_all(&scratch);
}
