//! The README's engine, built as a new user builds it: the four files of its
//! "From `build.rs`" section are copied out of README.md into a crate outside this
//! workspace (its path dependencies pointed at this checkout, nothing else changed),
//! built with cargo offline and run. Its image must be what phongc's own renderer draws
//! for the same scene on the same driver, bit for bit: the README then holds everything
//! an engine needs, and it is right.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The fenced block of `readme` whose first line is `first`, without its fences.
fn block<'a>(readme: &'a str, first: &str) -> &'a str {
    let start = readme
        .find(&format!("\n{first}\n"))
        .unwrap_or_else(|| panic!("README.md has no block starting `{first}`"))
        + 1;
    let end = start + readme[start..].find("\n```").expect("the block is closed");
    &readme[start..=end]
}

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// A binary PPM's RGB bytes.
fn ppm_rgb(bytes: &[u8], size: usize) -> &[u8] {
    let header = format!("P6\n{size} {size}\n255\n");
    assert!(bytes.starts_with(header.as_bytes()), "not a {size}² PPM");
    &bytes[header.len()..]
}

#[test]
fn the_readme_engine_builds_outside_the_workspace_and_draws_what_phongc_draws() {
    let root = phongc_tests::repo_root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let dir: PathBuf = std::env::temp_dir()
        .join(format!("phongc-readme-engine-{}", std::process::id()))
        .join("demo-engine");
    let _ = std::fs::remove_dir_all(&dir);
    let manifest = block(&readme, "# Cargo.toml");
    // The README's engine sits beside a checkout called `phongc`; this one is `root`.
    let manifest = manifest.replace("../phongc/", &format!("{}/", root.display()));
    assert!(manifest.contains(&format!("{}/crates/phongc-build", root.display())));
    write(&dir.join("Cargo.toml"), &manifest);
    write(&dir.join("build.rs"), block(&readme, "// build.rs"));
    // Its texture is a file of the checkout beside it, named from its shaders folder.
    let phong = block(&readme, "// shaders/demo.phong")
        .replace("../../phongc/", &format!("{}/", root.display()));
    assert!(phong.contains(&format!("{}/shaders/", root.display())));
    write(&dir.join("shaders/demo.phong"), &phong);
    write(
        &dir.join("src/main.rs"),
        block(
            &readme,
            "// src/main.rs: draws the scene `demo` with Vulkan, headless, into a PPM image.",
        ),
    );
    // The workspace's lock file, so that the engine builds offline from the same crate
    // versions (cargo drops what it does not use).
    std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock")).unwrap();

    // Its own target directory, kept between runs: the first build compiles wgpu, without
    // debug info, which the test does not need (80 s cold on the 2-core CI machine;
    // BENCHMARKS.md, "CI").
    let target = root.join("target/readme-engine");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let build = Command::new(&cargo)
        .args(["build", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", &target)
        .env("CARGO_PROFILE_DEV_DEBUG", "false")
        .env_remove("RUSTFLAGS")
        .output()
        .expect("cargo runs");
    assert!(
        build.status.success(),
        "the README's engine does not build:\n{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let image = dir.join("demo.ppm");
    let run = Command::new(target.join("debug/demo-engine"))
        .arg(&image)
        .current_dir(&dir)
        .output()
        .expect("the engine runs");
    assert!(
        run.status.success(),
        "the README's engine failed (it needs a Vulkan adapter: on Debian, \
         apt-get install mesa-vulkan-drivers):\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let ours = std::fs::read(&image).unwrap();
    let size = 256;
    let ours = ppm_rgb(&ours, size);

    let compilation = phongc::compile_str("demo.phong", &phong);
    let scene = compilation
        .program()
        .and_then(|p| p.scene("demo"))
        .unwrap_or_else(|| panic!("{}", compilation.render_diagnostics()));
    let gpu = phongc_gpu::Gpu::new().expect("a Vulkan adapter");
    let theirs = phongc_render::render_gpu::<phongc_gpu::Rgba8>(&gpu, scene, 256, 256)
        .unwrap()
        .image;
    let theirs: Vec<u8> = theirs.chunks(4).flat_map(|p| p[..3].to_vec()).collect();
    let differing = ours
        .chunks(3)
        .zip(theirs.chunks(3))
        .filter(|(a, b)| a != b)
        .count();
    let lit = ours.chunks(3).filter(|p| p.iter().any(|&c| c > 0)).count();
    println!("{lit} lit pixels, {differing} differ from phongc's renderer");
    assert!(
        lit > size * size / 10,
        "the engine drew the scene ({lit} px lit)"
    );
    assert_eq!(differing, 0, "pixels differ from phongc's renderer");
    std::fs::remove_dir_all(dir.parent().unwrap()).ok();
}
