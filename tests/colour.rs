//! Colour as authored (docs/language.md, "Colour"): a scene's `output` decides what a
//! colour texture's texels mean and how the image is stored, the same way in every
//! renderer. `linear` (the default) reads textures as stored and writes I as it is;
//! `srgb` decodes textures to linear light and encodes I to sRGB when storing it. Either
//! way an unlit texel is shown as stored.

use phongc::program::{Output, Scene};
use phongc_tests::{gpu, gpu_image};

const SIZE: u32 = 64;

/// A directory holding `grey.png`, a 4 × 4 image of one grey.
fn grey_texture(level: u8) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let image = phongc_image::Rgba8Image {
        width: 4,
        height: 4,
        data: [level, level, level, 255].repeat(16),
    };
    std::fs::write(dir.path().join("grey.png"), image.to_png().unwrap()).unwrap();
    dir
}

/// A plane filling the view from above, drawn with `material` under `output`, lit by
/// `light` (a light block, or nothing).
fn plane(dir: &std::path::Path, output: &str, material: &str, light: &str, model: &str) -> Scene {
    let text = format!(
        "material m {{ {material} }}\n\
         scene s {{ output = {output}\n\
           camera {{ eye = (0, 3, 0); target = (0, 0, 0); up = (0, 0, -1); fov = 30 }}\n\
           {light}\n\
           object floor {{ mesh = plane; material = m; model = {model}; scale = 4 }}\n\
         }}\n"
    );
    phongc_tests::scene_in(dir, text, "s")
}

/// The stored value of every pixel's RGB, on the CPU reference and on the GPU.
fn stored(scene: &Scene) -> [Vec<u8>; 2] {
    let frame = phongc_reference::render(scene, SIZE, SIZE).expect("renders");
    let cpu = phongc_render::frame_rgba8(&frame).data;
    let gpu = gpu_image(&gpu(), scene, SIZE);
    [cpu, gpu].map(|image| {
        image
            .chunks(4)
            .flat_map(|p| p[..3].to_vec())
            .collect::<Vec<u8>>()
    })
}

#[test]
fn an_unlit_texel_is_shown_as_stored_under_both_outputs() {
    let dir = grey_texture(188);
    for output in ["linear", "srgb"] {
        let scene = plane(
            dir.path(),
            output,
            "diffuse = texture(\"grey.png\")",
            "",
            "unlit",
        );
        for (renderer, values) in ["CPU", "GPU"].iter().zip(stored(&scene)) {
            let off = values.iter().filter(|&&v| v != 188).count();
            assert_eq!(off, 0, "{output}, {renderer}: {off} channels are not 188");
        }
    }
}

/// White lit at N·L = ½ (a directional light 60° from the normal): I = 0.5, stored as
/// 0.5 · 255 = 127.5 → 128 under `linear`, and as sRGB(0.5) = 0.7354 · 255 = 187.53 → 188
/// under `srgb`: exactly so on the CPU; on the GPU, 128, and 188 or 187 (187.53 is 0.03
/// above the rounding boundary, inside a device's sRGB conversion error:
/// [`an_srgb_target_stores_the_encoding_of_linear_light`]).
#[test]
fn half_lit_white_is_128_linear_and_188_srgb() {
    let dir = tempfile::tempdir().unwrap();
    let light = "light sun { direction = (-0.8660254037844386, -0.5, 0); color = rgb(1, 1, 1) }";
    for (output, expected, gpu_allows) in [("linear", 128u8, 128..=128), ("srgb", 188, 187..=188)] {
        let scene = plane(dir.path(), output, "diffuse = rgb(1, 1, 1)", light, "phong");
        let [cpu, gpu] = stored(&scene);
        let off: Vec<u8> = cpu.iter().copied().filter(|&v| v != expected).collect();
        assert!(
            off.is_empty(),
            "{output}, CPU: {} channels are not {expected}: {off:?}",
            off.len()
        );
        let off: Vec<u8> = gpu
            .iter()
            .copied()
            .filter(|v| !gpu_allows.contains(v))
            .collect();
        assert!(
            off.is_empty(),
            "{output}, GPU: {} channels outside {gpu_allows:?}",
            off.len()
        );
    }
}

/// What the manifest tells a host: a colour map's texel format follows the output (read
/// as stored, `rgba16float`; or sRGB-encoded, `rgba8unorm-srgb`), a data map's does not,
/// and only an `srgb` shader carries `"output": "srgb"`. The variant key differs only
/// where a binding does (a colour map); an untextured shader is one variant for both.
#[test]
fn the_manifest_and_the_key_say_what_each_output_needs() {
    let dir = grey_texture(100);
    let records = |output: &str, material: &str| {
        let text = format!(
            "material m {{ {material} }}\n\
             scene s {{ output = {output}; light sun {{ direction = (0, -1, 0) }}\n\
               object o {{ mesh = plane; material = m; model = phong }} }}\n"
        );
        let (_, manifest) = phongc_tests::build_in(dir.path(), text);
        manifest["shaders"][0].clone()
    };
    let textured = "diffuse = texture(\"grey.png\"); normal = normal_map(\"grey.png\")";
    let formats = |record: &serde_json::Value| -> Vec<(String, String)> {
        record["bindings"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|b| b["kind"] == "texture")
            .map(|b| {
                (
                    b["name"].as_str().unwrap().to_string(),
                    b["texel_format"].as_str().unwrap().to_string(),
                )
            })
            .collect()
    };
    let linear = records("linear", textured);
    let srgb = records("srgb", textured);
    let pair = |name: &str, format: &str| (name.to_string(), format.to_string());
    assert_eq!(
        formats(&linear),
        [
            pair("diffuse_texture", "rgba16float"),
            pair("normal_texture", "rgba16float")
        ]
    );
    assert_eq!(
        formats(&srgb),
        [
            pair("diffuse_texture", "rgba8unorm-srgb"),
            pair("normal_texture", "rgba16float")
        ]
    );
    assert_eq!(linear.get("output"), None);
    assert_eq!(srgb["output"], "srgb");
    assert_ne!(linear["variant_key"], srgb["variant_key"]);
    let plain = "diffuse = rgb(0.5, 0.5, 0.5)";
    let (linear, srgb) = (records("linear", plain), records("srgb", plain));
    assert_eq!(
        linear["variant_key"], srgb["variant_key"],
        "the code is the same"
    );
    assert_eq!(linear["files"], srgb["files"]);
    assert_eq!(srgb["output"], "srgb");
}

/// Every shipped scene says nothing of its output: it is `linear`, and a scene that asks
/// for something else is a located error with the two choices.
#[test]
fn output_is_linear_unless_a_scene_says_and_anything_else_is_an_error() {
    let scene = phongc_tests::scene_in(
        std::path::Path::new("."),
        "scene s { light sun { direction = (0, -1, 0) } object o { mesh = cube; material = jade } }"
            .into(),
        "s",
    );
    assert_eq!(scene.output, Output::Linear);
    let source = "scene s { output = gamma; object o { mesh = cube; material = jade } }";
    let compilation = phongc::compile_str("s.phong", source);
    let [d] = &compilation.diagnostics[..] else {
        panic!("{:#?}", compilation.diagnostics)
    };
    assert_eq!(d.severity(), phongc::Severity::Error);
    assert_eq!(&source[d.primary.span.range()], "gamma");
    let said = format!("{} {}", d.message, d.help.clone().unwrap_or_default());
    assert!(said.contains("linear") && said.contains("srgb"), "{said}");
}

/// The sRGB target encodes: unlit greys from 0 to 1 stored, on the CPU, as the exact
/// encoding rounded, and on the GPU within one level of it. A device's conversion to sRGB
/// on write need not be exact: lavapipe's is up to about 0.08 levels off before rounding
/// (exact 192.58 stored as 192), which moves a value within 0.08 of a rounding boundary by
/// one level. Without the encoding the greys would be up to 50 levels darker.
#[test]
fn an_srgb_target_stores_the_encoding_of_linear_light() {
    let dir = tempfile::tempdir().unwrap();
    let centre = 3 * (SIZE as usize * SIZE as usize / 2 + SIZE as usize / 2);
    let mut worst: f64 = 0.0;
    for k in 0..=100 {
        let v = f64::from(k) / 100.0;
        let scene = plane(
            dir.path(),
            "srgb",
            &format!("diffuse = rgb({v}, {v}, {v})"),
            "",
            "unlit",
        );
        let [cpu, gpu] = stored(&scene);
        let exact = 255.0 * phongc_reference::encode(Output::Srgb, v);
        assert_eq!(f64::from(cpu[centre]), exact.round(), "{v}: the CPU's");
        let off = (f64::from(gpu[centre]) - exact.round()).abs();
        worst = worst.max((f64::from(gpu[centre]) - exact).abs());
        assert!(
            off <= 1.0,
            "{v}: the GPU stores {} for {exact:.3}",
            gpu[centre]
        );
    }
    println!("the GPU's stored greys at most {worst:.3} levels from the exact encoding");
}
