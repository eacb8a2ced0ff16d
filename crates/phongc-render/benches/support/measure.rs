//! What the shader benches measure, shared: instructions per stage after `spirv-opt`, warm
//! frame times, medians.

use naga::ShaderStage;
use phongc_gpu::{Rgba8, SceneRenderer};
use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// The median (the upper one of an even count).
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Function-body instructions of `words` after `spirv-opt` with `passes`.
pub fn optimised_instructions(words: &[u32], passes: &[&str], scratch: &Path) -> usize {
    let input = scratch.join("in.spv");
    let output = scratch.join("out.spv");
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    std::fs::write(&input, bytes).expect("scratch file");
    let status = Command::new("spirv-opt")
        .args(passes)
        .arg(&input)
        .arg("-o")
        .arg(&output)
        .status()
        .expect("spirv-opt runs (apt-get install spirv-tools)");
    assert!(status.success(), "spirv-opt {passes:?} failed");
    let bytes = std::fs::read(&output).expect("spirv-opt output");
    let words: Vec<u32> = bytes
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    phongc::size::spirv_function_instructions(&words)
}

/// (inlined, after -O) instruction counts of each stage: [vertex, fragment].
pub fn sizes(validated: &phongc::Validated, scratch: &Path) -> [(usize, usize); 2] {
    [
        (ShaderStage::Vertex, phongc::VERTEX_ENTRY),
        (ShaderStage::Fragment, phongc::FRAGMENT_ENTRY),
    ]
    .map(|(stage, entry)| {
        let words = phongc_emit::write_spirv_stage(validated, stage, entry).expect("SPIR-V");
        (
            optimised_instructions(
                &words,
                &[
                    "--inline-entry-points-exhaustive",
                    "--eliminate-dead-functions",
                ],
                scratch,
            ),
            optimised_instructions(&words, &["-O"], scratch),
        )
    })
}

/// One warm frame's wall time, in milliseconds, read back included.
pub fn frame_ms(renderer: &SceneRenderer<'_, Rgba8>) -> f64 {
    let start = Instant::now();
    renderer.draw().expect("draw");
    start.elapsed().as_secs_f64() * 1e3
}
