//! The `phongc` binary as users run it: exit codes, outputs, determinism, bad input.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const PHONGC: &str = env!("CARGO_BIN_EXE_phongc");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shaders_dir() -> PathBuf {
    repo().join("shaders")
}

fn run(binary: &str, args: &[&std::ffi::OsStr]) -> Output {
    Command::new(binary)
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .expect("phongc runs")
}

fn phongc(args: &[&str]) -> Output {
    let args: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
    run(PHONGC, &args)
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Every file in `dir` with its bytes.
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .map(|e| {
                    (
                        e.file_name().to_string_lossy().into_owned(),
                        std::fs::read(e.path()).unwrap(),
                    )
                })
                .collect()
        })
        .unwrap_or_default()
}

fn build_into(binary: &str, out: &Path) -> Output {
    let shaders = shaders_dir();
    let args = [
        std::ffi::OsStr::new("build"),
        shaders.as_os_str(),
        std::ffi::OsStr::new("-o"),
        out.as_os_str(),
    ];
    run(binary, &args)
}

#[test]
fn check_accepts_the_shipped_shaders() {
    let output = phongc(&["check", shaders_dir().to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stderr(&output).contains("checked:"));
}

#[test]
fn build_writes_every_target_and_a_manifest_describing_them() {
    let out = tempfile::tempdir().unwrap();
    let output = build_into(PHONGC, out.path());
    assert!(output.status.success(), "{}", stderr(&output));
    let files = tree(out.path());
    for name in ["ruby_blinn", "any_gouraud", "blinn_demo.ball"] {
        for ext in ["wgsl", "vert", "frag", "spv"] {
            assert!(
                files.contains_key(&format!("{name}.{ext}")),
                "{name}.{ext} missing"
            );
        }
    }
    assert!(files["ruby_blinn.spv"].starts_with(&0x0723_0203u32.to_le_bytes()));
    let manifest: serde_json::Value = serde_json::from_slice(&files["manifest.json"]).unwrap();
    let shaders = manifest["shaders"].as_array().unwrap();
    let ruby = shaders.iter().find(|s| s["name"] == "ruby_blinn").unwrap();
    assert_eq!(ruby["entry_points"][0]["name"], "vs_main");
    assert_eq!(ruby["entry_points"][1]["name"], "fs_main");
    assert_eq!(ruby["vertex_inputs"][1]["name"], "normal");
    assert_eq!(ruby["vertex_inputs"][1]["format"], "float32x3");
    let camera = &ruby["uniform_layouts"][0];
    assert_eq!(camera["name"], "Camera");
    let eye = camera["fields"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["name"] == "eye_position")
        .unwrap();
    assert_eq!(eye["offset"], 176);
    assert_eq!(ruby["bindings"][0]["size"], camera["size"]);
    // The manifest's hashes are those of the files next to it.
    for file in ruby["files"].as_array().unwrap() {
        let name = file["name"].as_str().unwrap();
        assert!(files.contains_key(name), "{name}");
    }
    // One manifest entry per shader: declared shaders and every scene object. An object
    // whose shader an earlier shader already wrote has no files of its own: its record
    // names that shader (`files_of`, of the same variant) and lists its files.
    let owners: Vec<&serde_json::Value> = shaders
        .iter()
        .filter(|s| s.get("files_of").is_none())
        .collect();
    assert_eq!(owners.len(), (files.len() - 1) / 4);
    let sharing: Vec<&serde_json::Value> = shaders
        .iter()
        .filter(|s| s.get("files_of").is_some())
        .collect();
    assert!(
        !sharing.is_empty(),
        "the shipped scenes have objects of one variant"
    );
    for s in sharing {
        let owner = owners.iter().find(|o| o["name"] == s["files_of"]).unwrap();
        assert_eq!(owner["variant_key"], s["variant_key"], "{}", s["name"]);
        assert_eq!(owner["files"], s["files"], "{}", s["name"]);
    }
    for s in shaders {
        for file in s["files"].as_array().unwrap() {
            assert!(files.contains_key(file["name"].as_str().unwrap()), "{file}");
        }
    }
}

/// A program big enough that its build is still running when a signal comes.
fn many_shaders(dir: &Path) -> PathBuf {
    let mut text = String::new();
    for i in 0..3000 {
        let material = ["ruby", "gold", "jade", "pearl"][i % 4];
        text +=
            &format!("shader s{i} {{ material = {material}; model = phong; lights = [point] }}\n");
    }
    let path = dir.join("many.phong");
    std::fs::write(&path, text).unwrap();
    path
}

/// Starts `phongc build` of `input` into `out` and waits until its staging directory
/// exists, so that a signal sent now arrives mid-build.
fn build_in_progress(input: &Path, out: &Path) -> std::process::Child {
    let child = Command::new(PHONGC)
        .args([
            "build".as_ref(),
            input.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("phongc runs");
    let staging = out.join(format!(".phongc-staging-{}", child.id()));
    let start = std::time::Instant::now();
    while !staging.is_dir() {
        assert!(
            start.elapsed().as_secs() < 120,
            "the build never started staging"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child
}

/// SIGTERM (or SIGINT) mid-build: the build stops, removes its staging directory and
/// leaves the previous outputs as they were.
#[test]
fn an_interrupted_build_leaves_nothing_behind() {
    let input = tempfile::tempdir().unwrap();
    let many = many_shaders(input.path());
    let out = tempfile::tempdir().unwrap();
    assert!(build_into(PHONGC, out.path()).status.success());
    let before = tree(out.path());
    for signal in ["-TERM", "-INT"] {
        let mut child = build_in_progress(&many, out.path());
        let sent = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status();
        assert!(sent.unwrap().success());
        let status = child.wait().unwrap();
        assert!(!status.success(), "{signal}: the build was stopped");
        assert_eq!(
            tree(out.path()),
            before,
            "{signal}: the directory is as it was"
        );
    }
}

/// SIGKILL cannot be caught: the killed build's staging directory stays until the next
/// build into that directory, which removes it (and never a live build's).
#[test]
fn the_next_build_removes_what_a_killed_build_left() {
    let input = tempfile::tempdir().unwrap();
    let many = many_shaders(input.path());
    let out = tempfile::tempdir().unwrap();
    let mut child = build_in_progress(&many, out.path());
    let staging = format!(".phongc-staging-{}", child.id());
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        out.path().join(&staging).is_dir(),
        "SIGKILL leaves the staging directory"
    );
    assert!(build_into(PHONGC, out.path()).status.success());
    let left: Vec<String> = std::fs::read_dir(out.path())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with(".phongc-staging-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn targets_and_glsl_version_select_what_is_written() {
    let out = tempfile::tempdir().unwrap();
    let output = phongc(&[
        "build",
        shaders_dir()
            .join("examples/shaders.phong")
            .to_str()
            .unwrap(),
        "-o",
        out.path().to_str().unwrap(),
        "-t",
        "glsl",
        "--glsl-version",
        "300es",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let files = tree(out.path());
    assert!(
        files
            .keys()
            .all(|n| n.ends_with(".vert") || n.ends_with(".frag") || n == "manifest.json")
    );
    assert!(String::from_utf8_lossy(&files["ruby_blinn.frag"]).starts_with("#version 300 es"));
}

#[test]
fn building_twice_gives_byte_identical_files() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    assert!(build_into(PHONGC, a.path()).status.success());
    assert!(build_into(PHONGC, b.path()).status.success());
    let (first, second) = (tree(a.path()), tree(b.path()));
    assert!(first.len() > 10);
    assert_same_files(&first, &second);
}

/// The build compiles and writes shaders in parallel (rayon): one worker and many must
/// give the same files, each process with its own hash seeds. (A debug build against a
/// release one was the witness before; it needed a second cold build of the workspace in
/// CI, and Rust's float arithmetic does not change with the optimisation level, so what
/// it could catch is order and hashing, which this catches.)
#[test]
fn one_worker_and_many_give_the_same_bytes() {
    let build_with = |threads: &str, out: &Path| {
        let shaders = shaders_dir();
        let output = Command::new(PHONGC)
            .arg("build")
            .arg(&shaders)
            .arg("-o")
            .arg(out)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .expect("phongc runs");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    };
    let (one, many) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    build_with("1", one.path());
    build_with("8", many.path());
    let first = tree(one.path());
    assert!(first.len() > 10);
    assert_same_files(&first, &tree(many.path()));
}

/// The same file names with the same bytes; a failure names the first file that differs.
fn assert_same_files(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>) {
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "different files"
    );
    for (name, bytes) in a {
        assert!(bytes == &b[name], "{name} differs");
    }
}

/// Bad programs: exit 1 with a rendered diagnostic, no panic, nothing written.
#[test]
fn malformed_programs_exit_1_and_write_nothing() {
    let deep = format!(
        "material m {{ shininess = {}1{} }}",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    let cases = [
        ("syntax", "material m { diffuse = rgb(1, 0, 0\n"),
        ("unknown", "shader s { material = nothing; model = phong }"),
        ("cycle", "material a : b { }\nmaterial b : a { }"),
        ("range", "material m { shininess = -3 }"),
        ("garbage", "\u{1}\u{2}{{{{ ]]]] === ((((("),
        ("deep", deep.as_str()),
    ];
    for (name, text) in cases {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join(format!("{name}.phong"));
        std::fs::write(&input, text).unwrap();
        let out = dir.path().join("out");
        let output = phongc(&[
            "build",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(output.status.code(), Some(1), "{name}: {}", stderr(&output));
        assert!(
            stderr(&output).contains("error"),
            "{name}: {}",
            stderr(&output)
        );
        assert!(
            !stderr(&output).contains("panicked"),
            "{name}: {}",
            stderr(&output)
        );
        assert!(!out.exists(), "{name}: the output directory was created");
    }
}

#[test]
fn a_failing_build_keeps_the_previous_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("a.phong");
    std::fs::write(
        &input,
        "shader s { material = ruby; model = phong; lights = [point] }",
    )
    .unwrap();
    let out = dir.path().join("out");
    let build = || {
        phongc(&[
            "build",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
    };
    assert!(build().status.success());
    let before = tree(&out);
    std::fs::write(
        &input,
        "shader s { material = ruby; model = phong; lights = [pont] }",
    )
    .unwrap();
    assert_eq!(build().status.code(), Some(1));
    assert_eq!(tree(&out), before);
}

#[test]
fn input_problems_are_errors_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let not_utf8 = dir.path().join("binary.phong");
    std::fs::write(&not_utf8, [0xff, 0xfe, 0x00, 0x80]).unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let missing = dir.path().join("missing.phong");
    for (path, message) in [
        (&not_utf8, "not UTF-8"),
        (&empty, "no .phong files"),
        (&missing, "No such file"),
    ] {
        let output = phongc(&["check", path.to_str().unwrap()]);
        assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
        assert!(stderr(&output).contains(message), "{}", stderr(&output));
    }
}

#[test]
fn warnings_pass_unless_denied() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("w.phong");
    std::fs::write(&input, "material shiny { shininess = 3200 }").unwrap();
    let path = input.to_str().unwrap();
    let allowed = phongc(&["check", path]);
    assert_eq!(allowed.status.code(), Some(0), "{}", stderr(&allowed));
    assert!(stderr(&allowed).contains("warning[W0001]"));
    let denied = phongc(&["check", "--deny-warnings", path]);
    assert_eq!(denied.status.code(), Some(1), "{}", stderr(&denied));
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(
        phongc(&["build", "shaders"]).status.code(),
        Some(2),
        "no -o"
    );
    assert_eq!(phongc(&["check", "--no-such-flag"]).status.code(), Some(2));
    assert_eq!(
        phongc(&["build", ".", "-o", "x", "-t", "dxil"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(phongc(&["frobnicate"]).status.code(), Some(2));
}

#[test]
fn materials_lists_the_24_built_in_materials() {
    let output = phongc(&["materials", "--json"]);
    assert!(output.status.success());
    let list: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let list = list.as_array().unwrap();
    assert_eq!(list.len(), 24);
    let copper = list.iter().find(|m| m["name"] == "copper").unwrap();
    assert_eq!(copper["specular"][0], 0.256777);
}

fn example(name: &str) -> String {
    shaders_dir()
        .join("examples")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn phongc_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(PHONGC);
    command.args(args).env("NO_COLOR", "1");
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("phongc runs")
}

#[test]
fn render_writes_a_png_on_either_device() {
    let dir = tempfile::tempdir().unwrap();
    for device in ["gpu", "cpu"] {
        let out = dir.path().join(format!("{device}.png"));
        let output = phongc(&[
            "render",
            &example("blinn.phong"),
            "-o",
            out.to_str().unwrap(),
            "--size",
            "64x48",
            "--device",
            device,
        ]);
        assert!(output.status.success(), "{device}: {}", stderr(&output));
        let png = std::fs::read(&out).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{device}: not a PNG");
        // The IHDR chunk holds the size.
        assert_eq!(
            &png[16..24],
            &[0, 0, 0, 64, 0, 0, 0, 48],
            "{device}: wrong size"
        );
    }
}

#[test]
fn compare_reports_json_within_tolerance_and_writes_a_heatmap() {
    let dir = tempfile::tempdir().unwrap();
    let heatmap = dir.path().join("heat.png");
    let output = phongc(&[
        "compare",
        &example("phong.phong"),
        "--size",
        "128x128",
        "--json",
        "--heatmap",
        heatmap.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["within_tolerance"], true);
    let bound = phongc_render::Bound::CROSS_CHECK;
    assert!(report["max_abs_levels"].as_u64().unwrap() <= u64::from(bound.max_levels));
    assert!(report["compared_pixels"].as_u64().unwrap() > 1000);
    // Only pixels within rounding of another triangle may show a different one.
    assert_eq!(report["coverage_unexplained_pixels"], 0);
    assert!(report["compared_share"].as_f64().unwrap() >= 0.99);
    let png = std::fs::read(&heatmap).unwrap();
    // 128 wide, 128 + the legend strip high.
    assert_eq!(&png[16..20], &[0, 0, 0, 128]);
    assert!(u32::from_be_bytes([png[20], png[21], png[22], png[23]]) > 128);
}

/// `explain` gives the reference's own value at the pixel (the CPU render's level there)
/// with the GPU's beside it, says a background pixel is background, and exits 1 for a
/// pixel outside the image or a scene the file does not have.
#[test]
fn explain_gives_a_pixels_equation_beside_the_gpus_value() {
    let file = example("blinn.phong");
    let json = |pixel: &str, extra: &[&str]| {
        let mut args = vec![
            "explain",
            file.as_str(),
            "--size",
            "64x48",
            "--pixel",
            pixel,
            "--json",
        ];
        args.extend(extra);
        let output = phongc(&args);
        assert!(output.status.success(), "{pixel}: {}", stderr(&output));
        serde_json::from_slice::<serde_json::Value>(&output.stdout).unwrap()
    };
    let centre = json("32,24", &[]);
    let probe = &centre["probe"];
    assert!(probe["surface"]["object"].is_string(), "{centre}");
    assert_eq!(
        probe["surface"]["evaluated"]["Pixel"]["evaluation"]["lights"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    // The levels are the whole CPU render's at that pixel, and the GPU's differ by at
    // most the cross-check's bound.
    let compilation = phongc::compile(phongc::load_sources(&[file.clone().into()]).unwrap());
    let frame =
        phongc_reference::render(&compilation.program().unwrap().scenes[0], 64, 48).unwrap();
    let cpu = phongc_render::frame_rgba8(&frame).data;
    let at = 4 * (24 * 64 + 32);
    let levels: Vec<u64> = probe["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(
        levels,
        cpu[at..at + 3]
            .iter()
            .map(|&c| u64::from(c))
            .collect::<Vec<_>>()
    );
    let bound = phongc_render::Bound::CROSS_CHECK.max_levels;
    assert!(
        centre["gpu"]["difference"].as_u64().unwrap() <= u64::from(bound),
        "{centre}"
    );

    let corner = json("0,0", &["--no-gpu"]);
    assert!(corner["probe"]["surface"].is_null(), "{corner}");
    assert!(corner["gpu"].is_null());

    let text = phongc(&["explain", &file, "--size", "64x48", "--pixel", "32,24"]);
    assert!(text.status.success(), "{}", stderr(&text));
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("evaluated at the pixel") && text.contains("GPU ("),
        "{text}"
    );

    assert!(centre["lights"].is_null(), "baked lights have no list");
    // Dynamic lights: the host's list at the pixel, its visits and what it leaves out.
    let lanterns = shaders_dir()
        .join("scenes/lanterns.phong")
        .to_string_lossy()
        .into_owned();
    let dynamic = phongc(&[
        "explain", &lanterns, "--size", "128x128", "--pixel", "64,90", "--no-gpu", "--json",
    ]);
    assert!(dynamic.status.success(), "{}", stderr(&dynamic));
    let dynamic: serde_json::Value = serde_json::from_slice(&dynamic.stdout).unwrap();
    let list = &dynamic["lights"]["list"];
    let visited = list["visited"].as_array().map_or(0, Vec::len);
    let left_out = list["left_out"].as_array().map_or(0, Vec::len);
    assert!(visited > 0 && visited + left_out <= 24, "{list}");
    assert!(list["bound"].as_f64().unwrap() <= list["budget"].as_f64().unwrap());

    let outside = phongc(&[
        "explain", &file, "--size", "64x48", "--pixel", "64,0", "--no-gpu",
    ]);
    assert_eq!(outside.status.code(), Some(1));
    assert!(
        stderr(&outside).contains("outside the 64×48 image"),
        "{}",
        stderr(&outside)
    );
    let no_scene = phongc(&[
        "explain", &file, "--scene", "nope", "--pixel", "1,1", "--no-gpu",
    ]);
    assert_eq!(no_scene.status.code(), Some(1));
    assert!(
        stderr(&no_scene).contains("no scene `nope`"),
        "{}",
        stderr(&no_scene)
    );
}

#[test]
fn compare_fails_when_nothing_was_compared() {
    // The camera looks away from the only object: no pixel is covered, so nothing could
    // be checked, and that is a failure, not "within tolerance".
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("away.phong");
    std::fs::write(
        &file,
        "scene away { camera { eye = (0, 0, 3); target = (0, 0, 6) }\n light sun { direction = (0, 0, -1) }\n\
         object ball { mesh = sphere(16, 8); material = ruby } }",
    )
    .unwrap();
    let output = phongc(&[
        "compare",
        file.to_str().unwrap(),
        "--size",
        "32x32",
        "--json",
    ]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["within_tolerance"], false);
    assert_eq!(report["compared_pixels"], 0);
    let failures = report["failures"].to_string();
    assert!(failures.contains("no pixel was compared"), "{failures}");
}

#[test]
fn no_vulkan_adapter_is_a_clear_error_that_names_device_cpu() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let output = phongc_env(
        &[
            "render",
            &example("blinn.phong"),
            "-o",
            out.to_str().unwrap(),
            "--size",
            "32x32",
        ],
        &[
            ("VK_DRIVER_FILES", "/nonexistent.json"),
            ("VK_ICD_FILENAMES", "/nonexistent.json"),
        ],
    );
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let message = stderr(&output);
    assert!(message.contains("--device cpu"), "{message}");
    assert!(message.contains("mesa-vulkan-drivers"), "{message}");
    assert!(!out.exists());
}

#[test]
fn scene_selection_and_sizes_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let two = dir.path().join("two.phong");
    std::fs::write(&two, "scene a { }\nscene b { }\n").unwrap();
    let output = phongc(&[
        "render",
        two.to_str().unwrap(),
        "--device",
        "cpu",
        "-o",
        dir.path().join("x.png").to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("--scene (a, b)"),
        "{}",
        stderr(&output)
    );
    let output = phongc(&[
        "render",
        two.to_str().unwrap(),
        "--scene",
        "c",
        "--device",
        "cpu",
    ]);
    assert!(
        stderr(&output).contains("no scene `c`"),
        "{}",
        stderr(&output)
    );
    assert_eq!(
        phongc(&["render", &example("blinn.phong"), "--size", "0x5"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        phongc(&["render", &example("blinn.phong"), "--size", "big"])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn a_symlink_loop_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let inner = dir.path().join("a");
    std::fs::create_dir(&inner).unwrap();
    std::fs::copy(
        shaders_dir().join("examples/blinn.phong"),
        inner.join("blinn.phong"),
    )
    .unwrap();
    std::os::unix::fs::symlink("..", inner.join("up")).unwrap();
    let output = phongc(&["check", dir.path().to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("symbolic link loop"),
        "{}",
        stderr(&output)
    );
    // A link to a directory beside it (no loop) is followed once, not an error.
    std::fs::remove_file(inner.join("up")).unwrap();
    let other = dir.path().join("b");
    std::fs::create_dir(&other).unwrap();
    std::os::unix::fs::symlink(&inner, other.join("same")).unwrap();
    let output = phongc(&["check", dir.path().to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("1 shader(s)"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn an_unwritable_output_directory_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("file");
    std::fs::write(&file, "not a directory").unwrap();
    let out = file.join("out");
    let output = phongc(&[
        "build",
        &example("blinn.phong"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("Not a directory"),
        "{}",
        stderr(&output)
    );
    assert_eq!(std::fs::read(&file).unwrap(), b"not a directory");
}

#[test]
fn an_oversized_input_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.phong");
    let file = std::fs::File::create(&big).unwrap();
    // Sparse: the size is what counts, nothing is written.
    file.set_len(64 << 20).unwrap();
    let output = phongc(&["check", big.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("over the limit"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn bench_quick_writes_a_table_a_csv_and_a_plot_whose_errors_order_the_models() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let output = phongc(&["bench", "--quick", "-o", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let table = String::from_utf8_lossy(&output.stdout);
    assert!(table.starts_with("| material | shading |"), "{table}");
    let csv = std::fs::read_to_string(out.join("bench.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    // 2 materials × 9 shadings × 2 power forms × 3 tessellations.
    assert_eq!(rows.len(), 108);
    // Local viewer, reflect form: (material, model, specular, viewer, power, slices, …, rmse).
    let rmse = |material: &str, model: &str, power: &str, slices: &str| -> f64 {
        let specular = if model == "blinn" {
            "halfway"
        } else {
            "reflect"
        };
        let row = rows
            .iter()
            .find(|r| r[..6] == [material, model, specular, "local", power, slices])
            .unwrap_or_else(|| panic!("no row {material} {model} {power} {slices}"));
        row[7].parse().unwrap()
    };
    for material in ["red_rubber", "chrome"] {
        // Per-pixel shading of a fine sphere is within the 8-bit quantization itself: a
        // uniform rounding error has an RMS of 1/√12 ≈ 0.29 levels; allow the f32 and
        // interpolation error on top, well under a level.
        let fine = rmse(material, "phong", "exact", "128");
        assert!(
            (0.2..0.6).contains(&fine),
            "{material}: phong 128×64 RMSE {fine}"
        );
        // Coarser meshes and cheaper models are worse.
        assert!(rmse(material, "phong", "exact", "8") > fine);
        assert!(rmse(material, "flat", "exact", "128") > rmse(material, "gouraud", "exact", "128"));
        assert!(rmse(material, "gouraud", "exact", "128") > fine);
    }
    let png = std::fs::read(out.join("bench.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

fn phongc_stdin(args: &[&str], input: &str) -> Output {
    use std::io::Write;
    let mut child = Command::new(PHONGC)
        .args(args)
        .env("NO_COLOR", "1")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("phongc runs");
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(input.as_bytes()).unwrap();
    drop(stdin);
    child.wait_with_output().unwrap()
}

#[test]
fn a_dash_reads_the_program_from_standard_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let program = "shader s { material = ruby; model = unlit }";
    let output = phongc_stdin(
        &["build", "-", "-o", out.to_str().unwrap(), "-t", "wgsl"],
        program,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(out.join("s.wgsl").is_file());
    // Diagnostics name it.
    let output = phongc_stdin(&["check", "-"], "material m { difuse = rgb(1, 0, 0) }");
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("<stdin>:1:14"),
        "{}",
        stderr(&output)
    );
    // `render -` too; what it names is relative to the working directory.
    let png = dir.path().join("s.png");
    let scene = std::fs::read_to_string(example("blinn.phong")).unwrap();
    let output = phongc_stdin(
        &[
            "render",
            "-",
            "--device",
            "cpu",
            "--size",
            "16x16",
            "-o",
            png.to_str().unwrap(),
        ],
        &scene,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(png.is_file());
}

#[test]
fn an_output_that_cannot_be_written_says_why_in_terms_of_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let missing_dir = dir.path().join("nodir/x.png");
    let output = phongc(&[
        "render",
        &example("blinn.phong"),
        "--device",
        "cpu",
        "--size",
        "8x8",
        "-o",
        missing_dir.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(message.contains("cannot write"), "{message}");
    assert!(message.contains("nodir does not exist"), "{message}");
    // Not the input's help about searching directories for *.phong files.
    assert!(!message.contains("*.phong"), "{message}");
    let file = dir.path().join("file");
    std::fs::write(&file, "").unwrap();
    let under_a_file = file.join("out");
    let output = phongc(&[
        "build",
        &example("blinn.phong"),
        "-o",
        under_a_file.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(message.contains("cannot write"), "{message}");
    assert!(!message.contains("*.phong"), "{message}");
    // A missing input keeps its help.
    let output = phongc(&["check", dir.path().join("missing.phong").to_str().unwrap()]);
    assert!(
        stderr(&output).contains("cannot read"),
        "{}",
        stderr(&output)
    );
    assert!(stderr(&output).contains("*.phong"), "{}", stderr(&output));
}

#[test]
fn every_command_help_has_examples() {
    for command in ["check", "build", "materials", "render", "compare", "bench"] {
        let output = phongc(&[command, "--help"]);
        assert!(output.status.success());
        let help = String::from_utf8_lossy(&output.stdout);
        let examples = help
            .split_once("Examples:")
            .unwrap_or_else(|| panic!("`{command} --help` has no examples:\n{help}"))
            .1;
        assert!(
            examples.contains(&format!("phongc {command}")),
            "`{command} --help`:\n{help}"
        );
    }
}

#[test]
fn the_materials_table_has_every_coefficient_of_the_equation() {
    let output = phongc(&["materials"]);
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    assert_eq!(
        header,
        [
            "name",
            "emissive",
            "ambient",
            "diffuse",
            "specular",
            "shininess"
        ]
    );
    // name, four RGB colours and the shininess.
    let ruby = lines.find(|l| l.starts_with("ruby ")).unwrap();
    assert_eq!(ruby.split_whitespace().count(), 1 + 4 * 3 + 1, "{ruby}");
}

#[test]
fn the_gpu_commands_print_nothing_from_the_driver_without_a_session() {
    // Mesa's device-select layer makes libwayland print "XDG_RUNTIME_DIR is invalid or not
    // set" twice when there is no session; phongc switches the layer off then.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let output = Command::new(PHONGC)
        .args([
            "render",
            &example("blinn.phong"),
            "--size",
            "16x16",
            "-o",
            out.to_str().unwrap(),
        ])
        .env("NO_COLOR", "1")
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let message = stderr(&output);
    assert!(!message.contains("XDG_RUNTIME_DIR"), "{message}");
    // The one line is phongc's own.
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.starts_with("rendered scene"), "{message}");
}

/// `build --watch`: an edit saved by rename rebuilds, generating only the variant that
/// changed and leaving every output whose bytes are the same untouched; an edit inside
/// the output directory does not rebuild; an error is reported and the watch goes on;
/// SIGINT ends it.
#[test]
fn watch_rebuilds_only_what_changed() {
    use std::io::BufRead;
    let dir = tempfile::tempdir().unwrap();
    let (src, out) = (dir.path().join("src"), dir.path().join("out"));
    std::fs::create_dir(&src).unwrap();
    for name in ["blinn.phong", "phong.phong"] {
        std::fs::copy(shaders_dir().join("examples").join(name), src.join(name)).unwrap();
    }
    let mut child = Command::new(PHONGC)
        .args(["build", "--watch", "-o"])
        .arg(&out)
        .arg(&src)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    let stderr = child.stderr.take().unwrap();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            let _ = tx.send(line);
        }
    });
    let next = |wanted: &str| loop {
        let line = rx
            .recv_timeout(std::time::Duration::from_secs(60))
            .unwrap_or_else(|_| panic!("no line with {wanted:?}"));
        if line.contains(wanted) {
            return line;
        }
    };
    let first = next("built ");
    assert!(
        first.contains("(3 variant(s) generated, 0 file(s) unchanged"),
        "{first}"
    );
    next("watching");
    let before = tree(&out);
    let modified = |name: &str| {
        std::fs::metadata(out.join(name))
            .unwrap()
            .modified()
            .unwrap()
    };
    let untouched = modified("phong_demo.cube.wgsl");
    std::thread::sleep(std::time::Duration::from_millis(20));

    // A new material for the Blinn ball, saved by writing a new file and renaming it.
    let text = std::fs::read_to_string(src.join("blinn.phong")).unwrap();
    assert!(text.contains("material = pearl"));
    std::fs::write(
        src.join(".blinn.tmp"),
        text.replace("material = pearl", "material = ruby"),
    )
    .unwrap();
    std::fs::rename(src.join(".blinn.tmp"), src.join("blinn.phong")).unwrap();
    let second = next("built ");
    assert!(
        second.contains("(1 variant(s) generated, 8 file(s) unchanged"),
        "{second}"
    );
    let after = tree(&out);
    let changed: Vec<_> = after
        .keys()
        .filter(|name| before.get(*name) != after.get(*name))
        .cloned()
        .collect();
    assert_eq!(
        changed,
        [
            "blinn_demo.ball.frag",
            "blinn_demo.ball.spv",
            "blinn_demo.ball.vert",
            "blinn_demo.ball.wgsl",
            "manifest.json"
        ]
    );
    assert_eq!(modified("phong_demo.cube.wgsl"), untouched);

    // Writes inside the output directory are not the program's.
    std::fs::write(out.join("notes.phong"), "// not a source\n").unwrap();
    // An error is reported, and the watch goes on to the fix.
    std::fs::write(
        src.join("phong.phong"),
        "scene broken { object o { mesh = cube; material = nope } }\n",
    )
    .unwrap();
    let error = next("error");
    assert!(error.contains("error"), "{error}");
    std::fs::copy(
        shaders_dir().join("examples/phong.phong"),
        src.join("phong.phong"),
    )
    .unwrap();
    let third = next("built ");
    assert!(third.contains("variant(s) generated"), "{third}");

    // SAFETY: signalling our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
}

/// A rebuild leaves each output whose bytes it would write again as it is (time
/// included), removes none of them as stale, and rewrites one the user changed.
#[test]
fn a_rebuild_leaves_unchanged_outputs_untouched() {
    let out = tempfile::tempdir().unwrap();
    let examples = shaders_dir().join("examples");
    let build = || {
        let output = phongc(&[
            "build",
            examples.to_str().unwrap(),
            "-o",
            out.path().to_str().unwrap(),
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
    };
    build();
    let first = tree(out.path());
    let name = first.keys().find(|n| n.ends_with(".wgsl")).unwrap().clone();
    let time = || {
        std::fs::metadata(out.path().join(&name))
            .unwrap()
            .modified()
            .unwrap()
    };
    let before = time();
    std::thread::sleep(std::time::Duration::from_millis(20));
    build();
    assert_eq!(tree(out.path()), first);
    assert_eq!(time(), before, "{name} was not rewritten");
    // A file the user changed is phongc's to restore.
    std::fs::write(out.path().join(&name), "// edited\n").unwrap();
    build();
    assert_eq!(tree(out.path()), first);
}
