//! Cut-outs (docs/language.md, "Cut-outs"): `alpha_cutoff = c` on a material discards each
//! fragment whose alpha is below c and draws the rest opaque, writing depth: OpenGL's
//! `glAlphaFunc(GL_GEQUAL, c)`, glTF's `MASK`. What the language accepts, what the shader
//! does (and skips), what a host is told, and both renderers' pixels. OpenGL's own alpha
//! test is the witness in `fixed_function.rs`; a real foliage asset in `assets.rs`.

use phongc::program::Scene;
use phongc_tests::{gpu, gpu_image};

const SIZE: u32 = 64;

/// A directory holding `mask.png`: 8 × 8 texels, its left half alpha 0, its right half
/// alpha 255, white throughout.
fn mask() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let mut image = phongc_image::Rgba8Image::filled(8, 8, [255, 255, 255, 255]);
    for y in 0..8 {
        for x in 0..4 {
            image.set(x, y, [255, 255, 255, 0]);
        }
    }
    std::fs::write(dir.path().join("mask.png"), image.to_png().unwrap()).unwrap();
    dir
}

/// Seen from above: a red floor, a cut-out plane over it (`material`, drawn first) that
/// fills the view, and a green strip under the cut-out's bottom edge, above the floor,
/// drawn after it in scene order.
fn stack(dir: &std::path::Path, material: &str) -> Scene {
    let text = format!(
        "material leaf {{ {material} }}\n\
         material red {{ emissive = rgb(1, 0, 0) }}\n\
         material green {{ emissive = rgb(0, 1, 0) }}\n\
         scene s {{ camera {{ eye = (0, 5, 0); target = (0, 0, 0); up = (0, 0, -1); fov = 30 }}\n\
           object leaf  {{ mesh = plane; material = leaf; model = unlit; scale = 2; translate = (0, 1, 0) }}\n\
           object under {{ mesh = plane; material = green; model = unlit; scale = (2, 1, 0.25); translate = (0, 0.5, 1) }}\n\
           object floor {{ mesh = plane; material = red; model = unlit; scale = 4 }}\n\
         }}\n"
    );
    phongc_tests::scene_in(dir, text, "s")
}

/// The RGB of pixel (x, y) of an RGBA8 image `SIZE` wide.
fn at(image: &[u8], x: u32, y: u32) -> [u8; 3] {
    let i = 4 * (y * SIZE + x) as usize;
    [image[i], image[i + 1], image[i + 2]]
}

/// Where the mask's alpha is 0 the floor shows through the cut-out; where it is 1 the
/// cut-out is drawn opaque and hides the green plane drawn after it, since it wrote
/// depth (a translucent plane, writing none, would let the green one over it). Both
/// renderers, and the GPU within the cross-check's tolerance of the reference.
#[test]
fn a_cut_out_discards_below_its_cutoff_and_hides_what_is_behind_the_rest() {
    let dir = mask();
    let scene = stack(
        dir.path(),
        "emissive = rgb(1, 1, 1); alpha = texture(\"mask.png\", clamp); alpha_cutoff = 0.5",
    );
    assert!(scene.objects[0].is_cutout() && !scene.objects[0].is_translucent());
    let reference =
        phongc_render::frame_rgba8(&phongc_reference::render(&scene, SIZE, SIZE).unwrap());
    let gpu_image = gpu_image(&gpu(), &scene, SIZE);
    // The leaf fills the view, its map's left half (u < ½) the top half of the image; the
    // green strip lies under the bottom eighth.
    let (cut, kept, column) = (SIZE / 4, SIZE - SIZE / 16, SIZE / 2);
    for (who, image) in [("reference", &reference.data), ("GPU", &gpu_image)] {
        let floor = at(image, column, cut);
        assert_eq!(floor, [255, 0, 0], "{who}: the floor through the cut");
        let leaf = at(image, column, kept);
        assert_eq!(leaf, [255, 255, 255], "{who}: the kept half, opaque");
    }
    let check = phongc_render::cross_check(&gpu(), &scene, SIZE, SIZE).unwrap();
    assert!(check.failures().is_empty(), "{:?}", check.failures());
}

/// `alpha_cutoff` is inherited like the colours, and outside [0, 1] is a located error
/// that says the range.
#[test]
fn alpha_cutoff_is_inherited_and_out_of_range_is_an_error() {
    let dir = mask();
    let scene = phongc_tests::scene_in(
        dir.path(),
        "material base { diffuse = texture(\"mask.png\"); alpha = texture(\"mask.png\"); alpha_cutoff = 0.25 }\n\
         material leaf : base { diffuse = rgb(0.2, 0.6, 0.2) }\n\
         scene s { object o { mesh = plane; material = leaf } }"
            .into(),
        "s",
    );
    assert_eq!(scene.objects[0].material.alpha_cutoff, Some(0.25));
    for bad in ["1.5", "-0.1"] {
        let source = format!(
            "material m {{ alpha_cutoff = {bad} }}\nscene s {{ object o {{ mesh = cube; material = m }} }}"
        );
        let compilation = phongc::compile_str("s.phong", &source);
        let errors: Vec<_> = compilation
            .diagnostics
            .iter()
            .filter(|d| d.severity() == phongc::Severity::Error)
            .collect();
        let [d] = &errors[..] else {
            panic!("{:#?}", compilation.diagnostics)
        };
        assert_eq!(d.severity(), phongc::Severity::Error);
        assert_eq!(&source[d.primary.span.range()], bad);
        assert!(
            d.message.contains("alpha_cutoff must be in [0, 1]"),
            "{}",
            d.message
        );
    }
}

/// The shader's and the host's side. A cut-out's fragment stage discards (in WGSL and
/// GLSL), its key says so, and the manifest gives the cutoff (drawn with the opaque
/// shaders; phongc-build's constants are tested in its crate). A cut-out whose alpha is one number no fragment can fail needs no test: it is the
/// opaque shader, the same key and code as without the cutoff.
#[test]
fn a_cut_out_shader_discards_and_a_needless_test_is_skipped() {
    let dir = mask();
    let outputs = |material: &str| {
        let text = format!(
            "material m {{ {material} }}\n\
             scene s {{ light sun {{ direction = (0, -1, 0) }}\n\
               object o {{ mesh = plane; material = m; model = phong }} }}\n"
        );
        let (files, manifest) = phongc_tests::build_in(dir.path(), text);
        let text_of = |suffix: &str| {
            let file = files.iter().find(|f| f.name.ends_with(suffix)).unwrap();
            String::from_utf8(file.bytes.clone()).unwrap()
        };
        (
            manifest["shaders"][0].clone(),
            text_of(".wgsl"),
            text_of(".frag"),
        )
    };
    let (record, wgsl, glsl) =
        outputs("diffuse = rgb(0.2, 0.6, 0.2); alpha = texture(\"mask.png\"); alpha_cutoff = 0.5");
    assert!(wgsl.contains("discard"), "{wgsl}");
    assert!(glsl.contains("discard"), "{glsl}");
    assert_eq!(record["alpha"]["cutoff"], 0.5);
    assert!(
        record["variant_key"].as_str().unwrap().contains("/cutoff="),
        "{}",
        record["variant_key"]
    );
    let (opaque, opaque_wgsl, _) =
        outputs("diffuse = rgb(0.2, 0.6, 0.2); alpha = 0.8; alpha_cutoff = 0.5");
    let (plain, plain_wgsl, _) = outputs("diffuse = rgb(0.2, 0.6, 0.2)");
    assert_eq!(opaque["variant_key"], plain["variant_key"]);
    assert_eq!(opaque.get("alpha"), None);
    assert!(!opaque_wgsl.contains("discard"));
    assert_eq!(opaque_wgsl, plain_wgsl);
}
