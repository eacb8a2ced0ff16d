//! Every combination of model × specular × lights × viewer × baked/uniform material,
//! for every target: naga validates the module and re-validates the WGSL it wrote, and the
//! independent validators `glslangValidator` (GLSL 450, 330, 300 es) and `spirv-val`
//! (Vulkan 1.0) accept every file, run as real processes.

use phongc::{CompiledShader, GlslVersion};
use phongc_tests::tool;
use std::fmt::Write;
use std::path::Path;

const LIT_MODELS: [&str; 4] = ["flat", "gouraud", "phong", "blinn"];
const SPECULAR: [&str; 2] = ["reflect", "halfway"];
const LIGHTS: [&str; 3] = ["[directional]", "[point]", "[directional, point, point]"];
const VIEWERS: [&str; 2] = ["local", "infinite"];

/// One shader per combination; unlit has no specular, lights or viewer, so it appears once
/// per material source. Vertex colours and emissive are covered by `tinted`.
fn matrix_program() -> (String, usize) {
    let mut text = String::from(
        "material tinted : ruby { emissive = rgb(0.05, 0, 0); diffuse = 0.8 * vertex_color }\n",
    );
    let mut count = 0;
    for material in ["ruby", "tinted", ""] {
        let key = if material.is_empty() {
            "uniform"
        } else {
            material
        };
        let material_line = if material.is_empty() {
            String::new()
        } else {
            format!("material = {material}; ")
        };
        for model in LIT_MODELS {
            for specular in SPECULAR {
                for (l, lights) in LIGHTS.iter().enumerate() {
                    for viewer in VIEWERS {
                        let _ = writeln!(
                            text,
                            "shader {model}_{specular}_l{l}_{viewer}_{key} {{ {material_line}model = {model}; specular = {specular}; lights = {lights}; viewer = {viewer} }}"
                        );
                        count += 1;
                    }
                }
            }
        }
        let _ = writeln!(
            text,
            "shader unlit_{key} {{ {material_line}model = unlit }}"
        );
        count += 1;
    }
    (text, count)
}

fn compiled_matrix() -> Vec<CompiledShader> {
    let (text, count) = matrix_program();
    let compilation = phongc::compile_str("matrix.phong", &text);
    assert!(
        compilation.diagnostics.is_empty(),
        "{}",
        compilation.render_diagnostics()
    );
    let shaders = compilation
        .shaders()
        .expect("every combination lowers and validates");
    assert_eq!(shaders.len(), count);
    shaders
}

fn run_ok(mut command: std::process::Command, what: &str) {
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("running {what}: {e}"));
    assert!(
        output.status.success(),
        "{what} failed:\n{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn the_generated_wgsl_parses_and_validates_again() {
    for shader in compiled_matrix() {
        let wgsl = shader.wgsl().unwrap();
        let module = naga::front::wgsl::parse_str(&wgsl)
            .unwrap_or_else(|e| panic!("{}: {}", shader.name(), e.emit_to_string(&wgsl)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), Default::default())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", shader.name(), e.emit_to_string(&wgsl)));
        let entry_points: Vec<&str> = module
            .entry_points
            .iter()
            .map(|e| e.name.as_str())
            .collect();
        assert_eq!(entry_points, ["vs_main", "fs_main"], "{}", shader.name());
    }
}

fn write_glsl(
    shaders: &[CompiledShader],
    version: GlslVersion,
    dir: &Path,
) -> Vec<std::path::PathBuf> {
    let mut files = Vec::new();
    for shader in shaders {
        let (vert, frag) = shader.glsl(version).unwrap();
        for (extension, text) in [("vert", vert), ("frag", frag)] {
            let path = dir.join(format!("{}.{extension}", shader.name()));
            std::fs::write(&path, text).unwrap();
            files.push(path);
        }
    }
    files
}

#[test]
fn glslang_accepts_every_glsl_dialect() {
    let shaders = compiled_matrix();
    for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
        let dir = tempfile::tempdir().unwrap();
        let files = write_glsl(&shaders, version, dir.path());
        let mut command = tool("glslangValidator", "glslang-tools");
        command.args(&files);
        run_ok(
            command,
            &format!("glslangValidator on GLSL {}", version.name()),
        );
    }
}

#[test]
fn spirv_val_accepts_every_module_for_vulkan_1_0() {
    let dir = tempfile::tempdir().unwrap();
    for shader in compiled_matrix() {
        let words = shader.spirv().unwrap();
        assert_eq!(words[0], 0x0723_0203, "SPIR-V magic number");
        assert_eq!(words[1], 0x0001_0000, "SPIR-V 1.0");
        let path = dir.path().join(format!("{}.spv", shader.name()));
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        std::fs::write(&path, bytes).unwrap();
        let mut command = tool("spirv-val", "spirv-tools");
        command.args(["--target-env", "vulkan1.0"]).arg(&path);
        run_ok(command, &format!("spirv-val on {}", shader.name()));
    }
}

/// tint is in no package registry, so this test is ignored by default; the test command
/// runs it (`cargo test -- --ignored tint`) where `tint` is on the PATH and says it did not
/// run where it is not. Run by hand, it fails without tint: it never passes untested.
#[test]
#[ignore = "needs tint, which no registry packages; tests/run.sh runs it where tint is on PATH"]
fn tint_accepts_every_wgsl_file() {
    // Fails with the install hint when tint is missing.
    drop(phongc_tests::tool(
        "tint",
        "tint (build it from Dawn's sources)",
    ));
    let dir = tempfile::tempdir().unwrap();
    for shader in compiled_matrix() {
        let path = dir.path().join(format!("{}.wgsl", shader.name()));
        std::fs::write(&path, shader.wgsl().unwrap()).unwrap();
        // Parsing, resolving and writing WGSL back exits non-zero on any error.
        let mut command = std::process::Command::new("tint");
        command.args(["--format", "wgsl"]).arg(&path);
        run_ok(command, &format!("tint on {}", shader.name()));
    }
}

/// What `phongc build` writes for the shipped shaders and scenes passes the validators too.
#[test]
fn the_shipped_build_outputs_pass_the_independent_validators() {
    let sources = phongc::load_sources(&[phongc_tests::repo_root().join("shaders")]).unwrap();
    let compilation = phongc::compile(sources);
    let declared = compilation.program().unwrap().declared_shaders.len();
    let variants = compilation.variant_groups().unwrap().len();
    for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
        let dir = tempfile::tempdir().unwrap();
        let options = phongc::BuildOptions::new(phongc::Targets::ALL).glsl(version);
        compilation.build_into(dir.path(), &options).unwrap();
        let files = compilation.build_outputs(&options).unwrap();
        let glsl: Vec<_> = files
            .iter()
            .filter(|f| f.name.ends_with(".vert") || f.name.ends_with(".frag"))
            .map(|f| dir.path().join(&f.name))
            .collect();
        // Every shader block has its files; scene objects share theirs by variant.
        assert!(glsl.len() >= 2 * declared.max(variants), "{}", glsl.len());
        let mut command = tool("glslangValidator", "glslang-tools");
        command.args(&glsl);
        run_ok(
            command,
            &format!(
                "glslangValidator on the shipped build, GLSL {}",
                version.name()
            ),
        );
        for spv in files.iter().filter(|f| f.name.ends_with(".spv")) {
            let mut command = tool("spirv-val", "spirv-tools");
            command
                .args(["--target-env", "vulkan1.0"])
                .arg(dir.path().join(&spv.name));
            run_ok(command, &format!("spirv-val on {}", spv.name));
        }
    }
}

/// The uber-shader (the baseline, `phongc::compile_uber`) passes the validators too.
#[test]
fn the_uber_shader_passes_the_independent_validators() {
    let uber = phongc::compile_uber().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let wgsl = dir.path().join("uber.wgsl");
    std::fs::write(&wgsl, uber.wgsl().unwrap()).unwrap();
    let module = naga::front::wgsl::parse_str(&uber.wgsl().unwrap()).unwrap();
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .unwrap();
    for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
        let (vert, frag) = uber.glsl(version).unwrap();
        let (v, f) = (dir.path().join("uber.vert"), dir.path().join("uber.frag"));
        std::fs::write(&v, vert).unwrap();
        std::fs::write(&f, frag).unwrap();
        let mut command = tool("glslangValidator", "glslang-tools");
        command.arg(&v).arg(&f);
        run_ok(
            command,
            &format!(
                "glslangValidator on the uber-shader, GLSL {}",
                version.name()
            ),
        );
    }
    let spv = dir.path().join("uber.spv");
    std::fs::write(&spv, spirv_file_bytes(&uber.spirv().unwrap())).unwrap();
    let mut command = tool("spirv-val", "spirv-tools");
    command.args(["--target-env", "vulkan1.0"]).arg(&spv);
    run_ok(command, "spirv-val on the uber-shader");
}

fn spirv_file_bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// HLSL goes through glslang's HLSL front end, each entry point as its stage.
#[test]
fn glslang_accepts_every_hlsl_entry_point() {
    let dir = tempfile::tempdir().unwrap();
    for shader in compiled_matrix() {
        let path = dir.path().join(format!("{}.hlsl", shader.name()));
        std::fs::write(&path, shader.hlsl().unwrap()).unwrap();
        for (stage, entry) in [("vert", "vs_main"), ("frag", "fs_main")] {
            let mut command = tool("glslangValidator", "glslang-tools");
            command
                .args(["-D", "-V", "-S", stage, "-e", entry, "-o"])
                .arg(dir.path().join("out.spv"))
                .arg(&path);
            run_ok(
                command,
                &format!("glslangValidator -D on {} ({stage})", shader.name()),
            );
        }
    }
}

/// No Metal compiler runs on Linux, so MSL is checked for what a Metal host binds: both
/// entry points with their stage attributes, and each resource the interface declares at
/// a Metal slot. (naga validated the module it is written from.)
#[test]
fn msl_declares_both_entry_points_and_every_resource() {
    for shader in compiled_matrix() {
        let msl = shader.msl().unwrap();
        assert!(
            msl.starts_with("// language: metal2.0"),
            "{}",
            shader.name()
        );
        assert!(
            msl.contains("vertex vs_mainOutput vs_main("),
            "{}:\n{msl}",
            shader.name()
        );
        assert!(
            msl.contains("fragment fs_mainOutput fs_main("),
            "{}:\n{msl}",
            shader.name()
        );
        for binding in &shader.plan.interface().bindings {
            let slot = match binding.kind {
                phongc::plan::BindingKind::Uniform(_)
                | phongc::plan::BindingKind::LightRecords(_)
                | phongc::plan::BindingKind::LightLists => "[[buffer(",
                phongc::plan::BindingKind::Texture(..) => "[[texture(",
                phongc::plan::BindingKind::Sampler(_) => "[[sampler(",
            };
            assert!(
                msl.lines()
                    .any(|l| l.contains(binding.name) && l.contains(slot)),
                "{}: {} has no {slot}…)]]:\n{msl}",
                shader.name(),
                binding.name
            );
        }
    }
}

/// GLSL is in OpenGL's clip space unless asked for wgpu's GL convention, which converts
/// WebGPU's at the end of the vertex stage.
#[test]
fn glsl_is_in_opengl_clip_space_by_default() {
    let flip = "gl_Position.yz = vec2(-gl_Position.y, gl_Position.z * 2.0 - gl_Position.w);";
    for shader in compiled_matrix() {
        for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
            let (vert, _) = shader.glsl(version).unwrap();
            assert!(
                !vert.contains("gl_Position.yz"),
                "{}:\n{vert}",
                shader.name()
            );
            let [wgpu_gl, _] = shader
                .glsl_stages(version, phongc::GlslClipSpace::WgpuGl)
                .unwrap();
            assert!(wgpu_gl.source.contains(flip), "{}", shader.name());
        }
    }
}

/// The manifest names exactly what each GLSL stage declares: every attribute name is an
/// `in` of the vertex stage, and each binding's name in a stage is its uniform block or
/// combined sampler there, null exactly where the stage declares none for it.
#[test]
fn the_manifest_names_what_each_glsl_stage_declares() {
    let sources = phongc::load_sources(&[phongc_tests::repo_root().join("shaders")]).unwrap();
    let compilation = phongc::compile(sources);
    for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
        let options = phongc::BuildOptions::new(phongc::Targets::ALL).glsl(version);
        let files = compilation.build_outputs(&options).unwrap();
        let text = |name: &str| {
            let file = files.iter().find(|f| f.name == name).expect(name);
            String::from_utf8(file.bytes.clone()).unwrap()
        };
        let manifest: serde_json::Value = serde_json::from_str(&text("manifest.json")).unwrap();
        assert_eq!(manifest["glsl_clip_space"], "opengl");
        for entry in manifest["shaders"].as_array().unwrap() {
            let name = entry["name"].as_str().unwrap();
            let file = |extension: &str| {
                let files = entry["files"].as_array().unwrap().iter();
                let mut names = files.filter_map(|f| f["name"].as_str());
                names.find(|n| n.ends_with(extension)).unwrap().to_string()
            };
            let stages = [text(&file(".vert")), text(&file(".frag"))];
            for input in entry["vertex_inputs"].as_array().unwrap() {
                let glsl = input["glsl_name"].as_str().expect("a GLSL attribute name");
                let declaration = format!(
                    "layout(location = {}) in ",
                    input["location"].as_u64().unwrap()
                );
                assert!(
                    stages[0]
                        .lines()
                        .any(|l| l.starts_with(&declaration) && l.ends_with(&format!(" {glsl};"))),
                    "{name}: attribute {glsl} ({version:?})"
                );
            }
            for binding in entry["bindings"].as_array().unwrap() {
                let number = binding["binding"].as_u64().unwrap();
                for (stage, source) in ["vertex", "fragment"].iter().zip(&stages) {
                    // naga names a block's instance and a combined sampler
                    // `_group_0_binding_<n>_<vs|fs>` (the block's own name, `<Type>_block_
                    // <k><Stage>`, counts blocks, not bindings).
                    let declares = |glsl: &str| {
                        source.lines().any(|l| {
                            l.contains("uniform ")
                                && (l.contains(&format!(" {glsl} "))
                                    || l.contains(&format!(" {glsl};")))
                        })
                    };
                    let any_for_binding = source.lines().any(|l| {
                        l.contains("uniform ") && l.contains(&format!("_binding_{number}_"))
                    });
                    match binding["glsl"][stage].as_str() {
                        Some(glsl) => {
                            assert!(declares(glsl), "{name}: {glsl} in the {stage} stage")
                        }
                        None => assert!(
                            !any_for_binding || binding["kind"] == "sampler",
                            "{name}: binding {number} is declared in the {stage} stage but not named"
                        ),
                    }
                }
            }
        }
    }
}
