//! Any program that checks without errors generates shaders that validate and write every
//! target; a failure there is a bug (phongc never rejects a checked program).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let compilation = phongc::compile_str("fuzz.phong", text);
    if compilation.has_errors() {
        return;
    }
    let shaders = match compilation.shaders() {
        Ok(shaders) => shaders,
        Err(e) => panic!("a checked program failed to generate: {e}"),
    };
    for shader in &shaders {
        shader.wgsl().expect("WGSL");
        shader.glsl(phongc::GlslVersion::V450).expect("GLSL");
        shader.spirv().expect("SPIR-V");
    }
});
