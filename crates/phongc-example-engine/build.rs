//! Generates the typed shader bindings from `shaders/` (phongc-build).

fn main() {
    if let Err(e) = phongc_build::compile_dir("shaders") {
        // Program errors were already reported to cargo with file and line.
        eprintln!("phongc-build: {e}");
        std::process::exit(1);
    }
}
