//! Mutated programs: whatever the input, compiling never panics, and any mutant that
//! checks without errors generates shaders that naga validates for every target.
//! Deterministic (a fixed xorshift seed) and bounded, so it runs in every test run.

use phongc::GlslVersion;
use phongc_tests::{XorShift, repo_root};

/// Fragments that keep mutants close to the language, so many of them still check.
const FRAGMENTS: &[&str] = &[
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    ",",
    ";",
    ":",
    "=",
    "\n",
    " ",
    "-",
    "*",
    "/",
    "+",
    "0",
    "1",
    "128",
    "0.5",
    "1e-30",
    "1e30",
    "rgb(1, 0, 0)",
    "vertex_color",
    "point",
    "directional",
    "blinn",
    "phong",
    "flat",
    "unlit",
    "gouraud",
    "halfway",
    "infinite",
    "ruby",
    "chrome",
    "material",
    "shader",
    "scene",
    "light",
    "object",
    "camera",
    "model",
    "lights",
    "diffuse",
    "shininess",
    "sphere(3, 2)",
    "\"a.obj\"",
    "/*",
    "*/",
    "//",
    "é",
    "\u{0}",
];

fn mutate(rng: &mut XorShift, text: &str) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(chars.len() + 1);
        match rng.below(3) {
            0 if at < chars.len() => {
                let len = (1 + rng.below(8)).min(chars.len() - at);
                chars.drain(at..at + len);
            }
            1 => {
                let fragment = FRAGMENTS[rng.below(FRAGMENTS.len())];
                chars.splice(at..at, fragment.chars());
            }
            _ if at < chars.len() => {
                let fragment = FRAGMENTS[rng.below(FRAGMENTS.len())];
                let len = (1 + rng.below(6)).min(chars.len() - at);
                chars.splice(at..at + len, fragment.chars());
            }
            _ => {}
        }
    }
    chars.into_iter().collect()
}

#[test]
fn mutated_programs_never_panic_and_valid_ones_always_validate() {
    let examples = repo_root().join("shaders/examples");
    let sources = phongc::load_sources(&[examples]).expect("the examples load");
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let (mut valid, mut total) = (0, 0);
    for round in 0..1500 {
        let source = &sources[round % sources.len()];
        let text = mutate(&mut rng, &source.text);
        let compilation = phongc::compile_str("mutant.phong", &text);
        total += 1;
        if compilation.has_errors() {
            assert!(!compilation.render_diagnostics().is_empty());
            continue;
        }
        valid += 1;
        let shaders = compilation
            .shaders()
            .unwrap_or_else(|e| panic!("{e}\nfor the program:\n{text}"));
        for shader in &shaders {
            shader.wgsl().unwrap_or_else(|e| panic!("{e}\n{text}"));
            shader
                .glsl(GlslVersion::V450)
                .unwrap_or_else(|e| panic!("{e}\n{text}"));
            shader.spirv().unwrap_or_else(|e| panic!("{e}\n{text}"));
        }
    }
    // Both paths must run often enough to matter: generation of clean mutants, and
    // diagnostics for the rest.
    assert!(
        valid >= 50 && total - valid >= 50,
        "{valid} of {total} mutants checked clean"
    );
}
