//! Any bytes: parsing and checking never panic, and every diagnostic renders.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let compilation = phongc::compile_str("fuzz.phong", text);
        let _ = compilation.render_diagnostics();
    }
});
