//! Tangent-space normal maps (docs/language.md, "Real assets"): MikkTSpace tangents, the map read in the frame of
//! tangent (red), bitangent (green, up the image) and normal (blue).
//!
//! The witness is the geometry itself: a flat quad whose normal map holds one tilted
//! normal must light exactly as the same quad with that normal written in its OBJ `vn`,
//! which no normal-map code draws. A frame turned the wrong way (T along v, B down the
//! image, a lost sign) tilts it elsewhere and lights it differently. Then a map that
//! varies, on a sphere, cross-checked against the CPU reference; and the pruning: the
//! tangent input and the map exist only in shaders that draw one.

use phongc_image::Rgba8Image;
use phongc_tests::{gpu, gpu_image, scene_in};
use std::path::Path;

const SIZE: u32 = 128;

/// The 8-bit code whose decoding 2 · c / 255 − 1 is nearest `x`.
fn code(x: f64) -> u8 {
    ((x + 1.0) / 2.0 * 255.0).round() as u8
}

fn decoded(c: u8) -> f64 {
    2.0 * f64::from(c) / 255.0 - 1.0
}

fn write_png(path: &Path, image: &Rgba8Image) {
    std::fs::write(path, image.to_png().expect("encodes")).expect("writes");
}

/// A quad in the xy plane facing +z, u along +x and OBJ's v along +y, every `vn` `normal`.
fn quad_obj(normal: [f64; 3]) -> String {
    let [x, y, z] = normal;
    format!(
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
         vn {x} {y} {z}\n\
         f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n"
    )
}

/// The quad as `flat.obj`, and as `parts.obj`: one part drawn with the material
/// `usemtl` of the library `q.mtl`.
fn write_quads(dir: &Path, usemtl: &str) {
    let quad = quad_obj([0.0, 0.0, 1.0]);
    std::fs::write(dir.join("flat.obj"), &quad).unwrap();
    let parts = format!("mtllib q.mtl\nusemtl {usemtl}\n{quad}");
    std::fs::write(dir.join("parts.obj"), parts).unwrap();
}

const STAGE: &str = "camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 50 }\n\
    light lamp { position = (0.3, 0.2, 1.2); color = rgb(1, 1, 1) }";

/// A flat quad whose normal map holds one tilted normal lights as the quad with that
/// normal in its `vn`, and at every scale of the object: the model matrix
/// stretches the tangent and bitangent by s and shrinks the normal by 1/s, and the frame
/// is brought back to unit length at each vertex, as the baker had it. Without that, the
/// quad at scale 2.5 (or 0.4) is lit as though the map held a normal s² times as steep
/// (or as flat): 89 levels off; a 6 cm asset drawn at `scale = 25`, 625 times.
#[test]
fn a_tilted_normal_map_lights_as_the_tilted_normal_does() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::write(dir.path().join("flat.obj"), quad_obj([0.0, 0.0, 1.0])).unwrap();
    let tilt: f64 = 0.5;
    // Red tilts towards the tangent (+u, +x), green towards the bitangent (up the image,
    // OBJ's +v, +y): each against the quad whose `vn` is the map's decoded normal.
    for (name, tangent_space) in [
        ("red", [tilt.sin(), 0.0, tilt.cos()]),
        ("green", [0.0, tilt.sin(), tilt.cos()]),
        ("both", [0.4, -0.3, 0.866]),
    ] {
        let texel = tangent_space.map(code);
        let map = Rgba8Image::filled(8, 8, [texel[0], texel[1], texel[2], 255]);
        write_png(&dir.path().join(format!("{name}.png")), &map);
        // The same normal in world space: T = +x, B = +y, N = +z.
        let n = texel.map(decoded);
        std::fs::write(dir.path().join("tilted.obj"), quad_obj(n)).unwrap();
        for scale in ["1", "0.4", "2.5", "(0.7, 0.7, 0.7)"] {
            let what = format!("{name} at scale {scale}");
            let program = format!(
                "material matte {{ diffuse = rgb(0.8, 0.7, 0.6); specular = rgb(0.3, 0.3, 0.3); shininess = 20 }}\n\
                 material mapped : matte {{ normal = normal_map(\"{name}.png\") }}\n\
                 scene mapped {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = mapped; model = phong; scale = {scale} }} }}\n\
                 scene tilted {{ {STAGE} object q {{ mesh = \"tilted.obj\"; material = matte; model = phong; scale = {scale} }} }}\n\
                 scene flat {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = matte; model = phong; scale = {scale} }} }}\n"
            );
            let draw =
                |scene: &str| gpu_image(&gpu, &scene_in(dir.path(), program.clone(), scene), SIZE);
            let mapped = draw("mapped");
            let every = vec![true; (SIZE * SIZE) as usize];
            let levels = phongc_image::compare(&mapped, &draw("tilted"), &every);
            println!(
                "{what}: the mapped quad against the tilted one: max {} levels",
                levels.max_abs
            );
            // Both f32 on one device, the normal normalized from different sums: one level.
            assert!(levels.max_abs <= 1, "{what}: {} levels", levels.max_abs);
            // And the map does something: the flat quad is far from it.
            let moved = phongc_image::compare(&mapped, &draw("flat"), &every);
            assert!(
                moved.max_abs > 10,
                "{what}: the map changed {} levels",
                moved.max_abs
            );
            // The reference draws the map the same way.
            let scene = scene_in(dir.path(), program.clone(), "mapped");
            let check = phongc_render::cross_check(&gpu, &scene, SIZE, SIZE).expect("renders");
            assert!(
                check.failures().is_empty(),
                "{what}: {:?}",
                check.failures()
            );
        }
    }
}

/// A bumpy normal map: the normals of the height field h = a · sin(2πku) · sin(2πkv),
/// smooth, as a baker writes them from a surface.
fn bumps(side: u32, cells: u32) -> Rgba8Image {
    let mut image = Rgba8Image::filled(side, side, [0; 4]);
    let (a, k) = (0.02, f64::from(cells));
    let tau = std::f64::consts::TAU;
    for y in 0..side {
        for x in 0..side {
            let u = (f64::from(x) + 0.5) / f64::from(side);
            // The bitangent points up the image: v grows from the bottom row.
            let v = 1.0 - (f64::from(y) + 0.5) / f64::from(side);
            let dh_du = a * tau * k * (tau * k * u).cos() * (tau * k * v).sin();
            let dh_dv = a * tau * k * (tau * k * u).sin() * (tau * k * v).cos();
            let n = [-dh_du, -dh_dv, 1.0];
            let length = n.iter().map(|c| c * c).sum::<f64>().sqrt();
            let [r, g, b] = n.map(|c| code(c / length));
            image.set(x, y, [r, g, b, 255]);
        }
    }
    image
}

#[test]
fn a_bumpy_normal_map_on_a_sphere_cross_checks() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    write_png(&dir.path().join("bumps.png"), &bumps(256, 8));
    let program = format!(
        "material bumpy {{ diffuse = rgb(0.7, 0.6, 0.5); specular = rgb(0.4, 0.4, 0.4); shininess = 30; normal = normal_map(\"bumps.png\") }}\n\
         scene s {{ {STAGE} object ball {{ mesh = sphere(64, 32); material = bumpy; model = blinn; rotate = (20, 30, 0) }} }}\n"
    );
    let scene = scene_in(dir.path(), program, "s");
    for size in [128, 256] {
        let check = phongc_render::cross_check(&gpu, &scene, size, size).expect("renders");
        let c = &check.coverage;
        println!(
            "{size}²: covered {} compared {} LOD undecided {} fragile {} max {} levels  >1 level {:.4}%",
            c.covered,
            c.same_primitive,
            c.lod_undecided,
            c.fragile,
            check.levels.max_abs,
            100.0 * check.levels.share_over_one
        );
        assert!(
            check.failures().is_empty(),
            "{size}²: {:?}",
            check.failures()
        );
    }
}

#[test]
fn the_tangent_input_and_the_map_exist_only_where_a_normal_map_is_drawn() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    write_png(&dir.path().join("bumps.png"), &bumps(16, 2));
    let compile = |model: &str, normal: bool| {
        let normal = if normal {
            "normal = normal_map(\"bumps.png\")"
        } else {
            ""
        };
        let compilation = phongc::compile(vec![phongc::Source {
            name: "n.phong".into(),
            dir: dir.path().to_path_buf(),
            text: format!(
                "material m {{ diffuse = rgb(0.5, 0.5, 0.5); {normal} }}\n\
                 shader s {{ material = m; model = {model}; lights = [point] }}"
            ),
        }]);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        compilation
    };
    let compilation = compile("phong", true);
    let mapped = &compilation.shaders().unwrap()[0];
    let i = mapped.plan.interface();
    assert!(i.has_input(phongc::plan::VertexAttribute::Tangent));
    assert!(i.has_input(phongc::plan::VertexAttribute::Uv));
    let wgsl = mapped.wgsl().unwrap();
    for needed in [
        "normal_texture",
        "@location(4) tangent: vec4<f32>",
        "world_tangent",
        "world_bitangent",
        "textureSample(",
    ] {
        assert!(wgsl.contains(needed), "`{needed}` missing from:\n{wgsl}");
    }
    // Bound at its own binding, its texels linear (the manifest's `rgba16float`) under
    // either output.
    let normal = phongc::plan::TextureSlot::Normal;
    let map = i
        .bindings
        .iter()
        .find(|b| {
            b.kind == phongc::plan::BindingKind::Texture(normal, phongc::plan::Encoding::Linear)
        })
        .expect("a normal map binding");
    assert_eq!(map.binding, phongc::plan::NORMAL_TEXTURE_BINDING);
    for output in [phongc::plan::Output::Linear, phongc::plan::Output::Srgb] {
        assert_eq!(normal.encoding(output), phongc::plan::Encoding::Linear);
    }
    // A height map takes the same frame and binding as a normal map.
    let bumped = phongc::compile(vec![phongc::Source {
        name: "b.phong".into(),
        dir: dir.path().to_path_buf(),
        text: "material m { diffuse = rgb(0.5, 0.5, 0.5); bump = bump_map(\"bumps.png\", 2) }\n\
               shader s { material = m; model = phong; lights = [point] }"
            .into(),
    }]);
    let bumped = &bumped.shaders().unwrap()[0];
    assert!(
        bumped
            .plan
            .interface()
            .has_input(phongc::plan::VertexAttribute::Tangent)
    );
    assert!(
        bumped
            .wgsl()
            .unwrap()
            .contains("textureDimensions(normal_texture")
    );
    // An opacity map is its own binding too, read in the fragment entry point.
    let cut = phongc::compile(vec![phongc::Source {
        name: "a.phong".into(),
        dir: dir.path().to_path_buf(),
        text: "material m { diffuse = rgb(0.5, 0.5, 0.5); alpha = texture(\"bumps.png\") }\n\
               shader s { material = m; model = phong; lights = [point] }"
            .into(),
    }]);
    let cut = &cut.shaders().unwrap()[0];
    assert!(
        !cut.plan
            .interface()
            .has_input(phongc::plan::VertexAttribute::Tangent)
    );
    assert!(
        cut.plan
            .interface()
            .bindings
            .iter()
            .any(|b| b.binding == phongc::plan::ALPHA_TEXTURE_BINDING)
    );
    assert!(cut.wgsl().unwrap().contains("alpha_texture"));
    // A shininess map is its own binding, with no tangent frame.
    let dir_path = dir.path().to_path_buf();
    let shiny = phongc::compile(vec![phongc::Source {
        name: "s.phong".into(),
        dir: dir_path,
        text: "material m { specular = rgb(1, 1, 1); shininess = 40 * texture(\"bumps.png\") }\n\
               shader s { material = m; model = blinn; lights = [point] }"
            .into(),
    }]);
    let shiny = &shiny.shaders().unwrap()[0];
    let i = shiny.plan.interface();
    assert!(!i.has_input(phongc::plan::VertexAttribute::Tangent));
    assert!(
        i.bindings
            .iter()
            .any(|b| b.binding == phongc::plan::SHININESS_TEXTURE_BINDING)
    );
    assert!(shiny.wgsl().unwrap().contains("shininess_texture"));
    // Without the map, or per vertex (no per-pixel normal to perturb): none of it.
    for compilation in [
        compile("phong", false),
        compile("gouraud", true),
        compile("flat", true),
    ] {
        let shader = &compilation.shaders().unwrap()[0];
        let i = shader.plan.interface();
        assert!(!i.has_input(phongc::plan::VertexAttribute::Tangent));
        let wgsl = shader.wgsl().unwrap();
        for absent in ["tangent", "normal_texture"] {
            assert!(!wgsl.contains(absent), "`{absent}` in:\n{wgsl}");
        }
    }
}

/// A map of two values, one per half of the quad, against the two images of the constant
/// materials it should equal there: away from the map's middle column (the quad spans x
/// from 1/8 to 7/8 of the image), each half within a level of its image, and the two
/// images far apart (the map does something).
fn assert_halves(mapped: &[u8], (left_like, right_like): (&[u8], &[u8]), what: [&str; 2]) {
    let columns = |range: std::ops::Range<u32>| -> Vec<bool> {
        (0..SIZE * SIZE)
            .map(|p| range.contains(&(p % SIZE)))
            .collect()
    };
    let (left, right) = (columns(20..56), columns(72..108));
    let l = phongc_image::compare(mapped, left_like, &left);
    let r = phongc_image::compare(mapped, right_like, &right);
    println!(
        "{}: {} levels; {}: {} levels",
        what[0], l.max_abs, what[1], r.max_abs
    );
    assert!(
        l.max_abs <= 1 && r.max_abs <= 1,
        "{} {}",
        l.max_abs,
        r.max_abs
    );
    assert!(
        phongc_image::compare(left_like, right_like, &right).max_abs > 10,
        "the halves differ"
    );
}

/// A shininess map: n from its red channel times `shininess` (MTL's `map_Ns`).
#[test]
fn a_shininess_map_sets_n_per_pixel_and_cross_checks() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    // Left half red 255 (n = 80), right half red 32 (n = 80 · 32/255 ≈ 10).
    let mut map = Rgba8Image::filled(64, 64, [255, 0, 0, 255]);
    for y in 0..64 {
        for x in 32..64 {
            map.set(x, y, [32, 0, 0, 255]);
        }
    }
    write_png(&dir.path().join("ns.png"), &map);
    std::fs::write(dir.path().join("flat.obj"), quad_obj([0.0, 0.0, 1.0])).unwrap();
    let program = format!(
        "material base {{ diffuse = rgb(0.3, 0.3, 0.3); specular = rgb(0.8, 0.8, 0.8) }}\n\
         material mapped : base {{ shininess = 80 * texture(\"ns.png\") }}\n\
         material sharp : base {{ shininess = 80 }}\n\
         material broad : base {{ shininess = {} }}\n\
         scene mapped {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = mapped; model = blinn }} }}\n\
         scene sharp {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = sharp; model = blinn }} }}\n\
         scene broad {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = broad; model = blinn }} }}\n",
        80.0 * 32.0 / 255.0
    );
    let scene = |name| scene_in(dir.path(), program.clone(), name);
    let check = phongc_render::cross_check(&gpu, &scene("mapped"), SIZE, SIZE).expect("renders");
    assert!(check.failures().is_empty(), "{:?}", check.failures());
    // Away from the map's middle column, each half is the constant material's image.
    let (mapped, sharp, broad) = (
        gpu_image(&gpu, &scene("mapped"), SIZE),
        gpu_image(&gpu, &scene("sharp"), SIZE),
        gpu_image(&gpu, &scene("broad"), SIZE),
    );
    assert_halves(
        &mapped,
        (&sharp, &broad),
        ["left against n = 80", "right against n = 10"],
    );
}

/// A shininess map reads the channel named: `texture(…, green)` in the language, MTL's
/// `-imfchan g` (Blender writes a glTF roughness map so: `map_Ns -imfchan g`). Each
/// channel in turn holds 255 on the left and 32 on the right, and every other channel the
/// reverse, so reading any other channel swaps the halves.
#[test]
fn a_shininess_map_reads_the_channel_it_names() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    write_quads(dir.path(), "glossy");
    let base = "diffuse = rgb(0.3, 0.3, 0.3); specular = rgb(0.8, 0.8, 0.8)";
    let scene = |shininess: &str| {
        let program = format!(
            "material m {{ {base}; shininess = {shininess} }}\n\
             scene s {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = m; model = blinn }} }}\n"
        );
        scene_in(dir.path(), program, "s")
    };
    let draw = |shininess: &str| gpu_image(&gpu, &scene(shininess), SIZE);
    let (sharp, broad) = (draw("80"), draw(&format!("{}", 80.0 * 32.0 / 255.0)));
    for (k, (channel, imfchan)) in [("red", "r"), ("green", "g"), ("blue", "b"), ("alpha", "m")]
        .into_iter()
        .enumerate()
    {
        let texel = |named: u8, other: u8| {
            let mut t = [other; 4];
            t[k] = named;
            t
        };
        let mut map = Rgba8Image::filled(64, 64, texel(255, 32));
        for y in 0..64 {
            for x in 32..64 {
                map.set(x, y, texel(32, 255));
            }
        }
        let file = format!("ns_{channel}.png");
        write_png(&dir.path().join(&file), &map);
        let shininess = format!("80 * texture(\"{file}\", {channel})");
        let mapped = draw(&shininess);
        assert_halves(&mapped, (&sharp, &broad), [channel, "the other half"]);
        let check =
            phongc_render::cross_check(&gpu, &scene(&shininess), SIZE, SIZE).expect("renders");
        assert!(
            check.failures().is_empty(),
            "{channel}: {:?}",
            check.failures()
        );

        // The MTL spelling, and its import.
        let library = format!(
            "newmtl glossy\nKd 0.3 0.3 0.3\nKs 0.8 0.8 0.8\nNs 80\nmap_Ns -imfchan {imfchan} {file}\n"
        );
        std::fs::write(dir.path().join("q.mtl"), library).unwrap();
        let mtl_scene = format!(
            "scene s {{ {STAGE} object q {{ mesh = \"parts.obj\"; material = mtl; model = blinn }} }}\n"
        );
        let compilation = phongc::compile(vec![phongc::Source {
            name: "s.phong".into(),
            text: mtl_scene.clone(),
            dir: dir.path().to_path_buf(),
        }]);
        assert!(
            compilation.diagnostics.is_empty(),
            "-imfchan {imfchan} is applied: {}",
            compilation.render_diagnostics()
        );
        let from_mtl = gpu_image(&gpu, &scene_in(dir.path(), mtl_scene.clone(), "s"), SIZE);
        assert_like(&from_mtl, &mapped, &format!("-imfchan {imfchan}"));
        let written = match channel {
            "red" => format!("shininess = 80.0 * texture(\"{file}\")"),
            _ => format!("shininess = 80.0 * texture(\"{file}\", {channel})"),
        };
        assert_imported_draws(&gpu, dir.path(), &mtl_scene, &from_mtl, &written);
    }
}

/// A height map of a ramp tilts the quad as its slope says: (−s · ∂h/∂x, 0, 1) per texel,
/// against the quad with that normal in its `vn`.
#[test]
fn a_ramp_height_map_tilts_the_normal_by_its_slope() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    // 64 columns, red 4 · x: 4/255 per texel, rising to the right (+u, the tangent).
    let mut ramp = Rgba8Image::filled(64, 8, [0, 0, 0, 255]);
    for y in 0..8 {
        for x in 0..64 {
            ramp.set(x, y, [4 * x as u8, 0, 0, 255]);
        }
    }
    write_png(&dir.path().join("ramp.png"), &ramp);
    let scale = 25.0;
    let slope = 4.0 / 255.0;
    let n = [-scale * slope, 0.0, 1.0];
    std::fs::write(dir.path().join("flat.obj"), quad_obj([0.0, 0.0, 1.0])).unwrap();
    std::fs::write(dir.path().join("tilted.obj"), quad_obj(n)).unwrap();
    let program = format!(
        "material matte {{ diffuse = rgb(0.8, 0.7, 0.6); specular = rgb(0.3, 0.3, 0.3); shininess = 20 }}\n\
         material bumped : matte {{ bump = bump_map(\"ramp.png\", {scale}, clamp) }}\n\
         scene bumped {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = bumped; model = phong }} }}\n\
         scene tilted {{ {STAGE} object q {{ mesh = \"tilted.obj\"; material = matte; model = phong }} }}\n"
    );
    let bumped = scene_in(dir.path(), program.clone(), "bumped");
    let tilted = scene_in(dir.path(), program, "tilted");
    let (a, b) = (
        gpu_image(&gpu, &bumped, SIZE),
        gpu_image(&gpu, &tilted, SIZE),
    );
    // Away from the map's first and last columns, where clamping makes the difference
    // one-sided.
    let inner: Vec<bool> = (0..SIZE * SIZE)
        .map(|p| (24..104).contains(&(p % SIZE)))
        .collect();
    let levels = phongc_image::compare(&a, &b, &inner);
    println!(
        "the bumped quad against the tilted one: max {} levels",
        levels.max_abs
    );
    // The texels are half floats: each slope is within 1.6% (2⁻¹¹ over a difference of
    // 8/255), under a level of this light; one more for rounding.
    assert!(levels.max_abs <= 2, "{} levels", levels.max_abs);
    let check = phongc_render::cross_check(&gpu, &bumped, SIZE, SIZE).expect("renders");
    assert!(check.failures().is_empty(), "{:?}", check.failures());
}

/// An opacity map (`alpha = texture(…)`, MTL's `map_d`): each half of a two-valued map
/// blends as the constant alpha of that value does, in every model: the per-vertex ones
/// (flat, Gouraud) read it per fragment too, at the UV their vertex stage passes on.
#[test]
fn an_opacity_map_blends_as_its_constant_alpha_does() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    // Left half opaque, right half alpha 128.
    let mut map = Rgba8Image::filled(64, 64, [255, 255, 255, 255]);
    for y in 0..64 {
        for x in 32..64 {
            map.set(x, y, [255, 255, 255, 128]);
        }
    }
    write_png(&dir.path().join("d.png"), &map);
    std::fs::write(dir.path().join("flat.obj"), quad_obj([0.0, 0.0, 1.0])).unwrap();
    for model in ["phong", "gouraud", "flat"] {
        let program = format!(
            "material glass {{ diffuse = rgb(0.2, 0.5, 0.9); specular = rgb(0.3, 0.3, 0.3); shininess = 20 }}\n\
             material mapped : glass {{ alpha = texture(\"d.png\") }}\n\
             material half : glass {{ alpha = {} }}\n\
             material wall {{ diffuse = rgb(0.9, 0.4, 0.1) }}\n\
             scene mapped {{ {STAGE} object back {{ mesh = plane; material = wall; scale = 3; translate = (0, 0, -0.5) }}\n\
                 object q {{ mesh = \"flat.obj\"; material = mapped; model = {model} }} }}\n\
             scene opaque {{ {STAGE} object back {{ mesh = plane; material = wall; scale = 3; translate = (0, 0, -0.5) }}\n\
                 object q {{ mesh = \"flat.obj\"; material = glass; model = {model} }} }}\n\
             scene half {{ {STAGE} object back {{ mesh = plane; material = wall; scale = 3; translate = (0, 0, -0.5) }}\n\
                 object q {{ mesh = \"flat.obj\"; material = half; model = {model} }} }}\n",
            128.0 / 255.0
        );
        let scene = |name| scene_in(dir.path(), program.clone(), name);
        let (mapped, opaque, half) = (
            gpu_image(&gpu, &scene("mapped"), SIZE),
            gpu_image(&gpu, &scene("opaque"), SIZE),
            gpu_image(&gpu, &scene("half"), SIZE),
        );
        println!("{model}:");
        assert_halves(
            &mapped,
            (&opaque, &half),
            ["opaque half", "translucent half"],
        );
        // And the reference composites the map the same way.
        let check =
            phongc_render::cross_check(&gpu, &scene("mapped"), SIZE, SIZE).expect("renders");
        assert!(
            check.failures().is_empty(),
            "{model}: {:?}",
            check.failures()
        );
    }
}

/// An opacity map reads the channel it is told to: `texture("d.png", green)` in the
/// language, `-imfchan g` in an MTL file (a grey mask's red when neither says). One map
/// holds a different split in each channel, so reading the wrong one draws another image;
/// `phongc import` writes the channel, and the imported material draws the same image.
#[test]
fn an_opacity_map_reads_the_channel_it_names() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    // Red and alpha opaque everywhere; green opaque on the left and 128 on the right,
    // blue the other way round.
    let mut map = Rgba8Image::filled(64, 64, [255, 255, 128, 255]);
    for y in 0..64 {
        for x in 32..64 {
            map.set(x, y, [255, 128, 255, 255]);
        }
    }
    write_png(&dir.path().join("d.png"), &map);
    write_quads(dir.path(), "mask");
    let glass = "diffuse = rgb(0.2, 0.5, 0.9); specular = rgb(0.3, 0.3, 0.3); shininess = 20";
    let program = |alpha: &str| {
        format!(
            "material glass {{ {glass} }}\n\
             material mapped : glass {{ alpha = {alpha} }}\n\
             material wall {{ diffuse = rgb(0.9, 0.4, 0.1) }}\n\
             scene s {{ {STAGE} object back {{ mesh = plane; material = wall; scale = 3; translate = (0, 0, -0.5) }}\n\
                 object q {{ mesh = \"flat.obj\"; material = mapped; model = phong }} }}\n"
        )
    };
    let draw = |alpha: &str| gpu_image(&gpu, &scene_in(dir.path(), program(alpha), "s"), SIZE);
    let opaque = draw("1");
    let half = draw(&format!("{}", 128.0 / 255.0));
    assert_halves(
        &draw("texture(\"d.png\", green)"),
        (&opaque, &half),
        ["green: opaque half", "translucent half"],
    );
    let blue = draw("texture(\"d.png\", blue)");
    assert_halves(
        &blue,
        (&half, &opaque),
        ["blue: translucent half", "opaque half"],
    );
    for alpha in [
        "texture(\"d.png\")",
        "texture(\"d.png\", clamp, red)",
        "texture(\"d.png\", alpha)",
    ] {
        assert_like(&draw(alpha), &opaque, alpha);
    }
    let check = phongc_render::cross_check(
        &gpu,
        &scene_in(dir.path(), program("texture(\"d.png\", green)"), "s"),
        SIZE,
        SIZE,
    )
    .expect("renders");
    assert!(check.failures().is_empty(), "{:?}", check.failures());

    // The MTL spelling, drawn part by part: `-imfchan b` is the language's `blue`.
    let mtl_scene = format!(
        "material wall {{ diffuse = rgb(0.9, 0.4, 0.1) }}\n\
         scene s {{ {STAGE} object back {{ mesh = plane; material = wall; scale = 3; translate = (0, 0, -0.5) }}\n\
             object q {{ mesh = \"parts.obj\"; material = mtl; model = phong }} }}\n"
    );
    let library = "newmtl mask\nKd 0.2 0.5 0.9\nKs 0.3 0.3 0.3\nNs 20\nmap_d -imfchan b d.png\n";
    std::fs::write(dir.path().join("q.mtl"), library).unwrap();
    let from_mtl = gpu_image(&gpu, &scene_in(dir.path(), mtl_scene.clone(), "s"), SIZE);
    assert_halves(
        &from_mtl,
        (&half, &opaque),
        ["-imfchan b: translucent half", "opaque half"],
    );
    let written = "alpha = 1.0 * texture(\"d.png\", blue)";
    assert_imported_draws(&gpu, dir.path(), &mtl_scene, &from_mtl, written);
    // Without `-imfchan`, a map with no transparency is a mask read by its luminance
    // (Bourke's default): each half blends as the constant alpha of its luminance does.
    std::fs::write(dir.path().join("q.mtl"), library.replace("-imfchan b ", "")).unwrap();
    let default = gpu_image(&gpu, &scene_in(dir.path(), mtl_scene, "s"), SIZE);
    let [left, right] = [[255, 255, 128], [255, 128, 255]].map(|t| draw(&luminance(t).to_string()));
    assert_halves(
        &default,
        (&left, &right),
        ["no -imfchan: the left half's luminance", "the right half's"],
    );
}

/// Rec. 709's luminance of an 8-bit RGB texel, as docs/language.md specifies
/// `luminance` (and MTL's `-imfchan l`).
fn luminance([r, g, b]: [u8; 3]) -> f64 {
    (0.2126 * f64::from(r) + 0.7152 * f64::from(g) + 0.0722 * f64::from(b)) / 255.0
}

/// A map read by its luminance (`texture(…, luminance)`, `bump_map(…, luminance)`,
/// MTL's `-imfchan l` and its default for `map_Ns` and `bump`) reads R, G and B weighed
/// as Rec. 709 weighs them, not one channel. The maps are coloured so that reading
/// their red draws another image: a shininess map green on one half and magenta on the
/// other (red reads n = 0 and 80 where the luminance reads 57 and 23), and a height
/// ramp in green alone (red reads no slope at all).
#[test]
fn a_luminance_map_reads_the_weighed_sum_of_its_colours() {
    let gpu = gpu();
    let dir = tempfile::tempdir().expect("a temporary directory");
    write_quads(dir.path(), "glossy");
    let (green, magenta) = ([0, 255, 0], [255, 0, 255]);
    let mut map = Rgba8Image::filled(64, 64, [0, 255, 0, 255]);
    for y in 0..64 {
        for x in 32..64 {
            map.set(x, y, [255, 0, 255, 255]);
        }
    }
    write_png(&dir.path().join("ns.png"), &map);
    let base = "diffuse = rgb(0.3, 0.3, 0.3); specular = rgb(0.8, 0.8, 0.8)";
    let scene = |shininess: &str| {
        let program = format!(
            "material m {{ {base}; shininess = {shininess} }}
             scene s {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = m; model = blinn }} }}
"
        );
        scene_in(dir.path(), program, "s")
    };
    let draw = |shininess: &str| gpu_image(&gpu, &scene(shininess), SIZE);
    let [left, right] = [green, magenta].map(|t| draw(&(80.0 * luminance(t)).to_string()));
    let shininess = "80 * texture(\"ns.png\", luminance)";
    let mapped = draw(shininess);
    assert_halves(&mapped, (&left, &right), ["green half", "magenta half"]);
    let check = phongc_render::cross_check(&gpu, &scene(shininess), SIZE, SIZE).expect("renders");
    assert!(check.failures().is_empty(), "{:?}", check.failures());
    // MTL: `-imfchan l`, and no `-imfchan` at all, read the luminance; import names it.
    let mtl_scene = format!(
        "scene s {{ {STAGE} object q {{ mesh = \"parts.obj\"; material = mtl; model = blinn }} }}\n"
    );
    for option in ["-imfchan l ", ""] {
        let library = format!(
            "newmtl glossy\nKd 0.3 0.3 0.3\nKs 0.8 0.8 0.8\nNs 80\nmap_Ns {option}ns.png\n"
        );
        std::fs::write(dir.path().join("q.mtl"), library).unwrap();
        let from_mtl = gpu_image(&gpu, &scene_in(dir.path(), mtl_scene.clone(), "s"), SIZE);
        assert_like(&from_mtl, &mapped, &format!("map_Ns {option}"));
        let written = "shininess = 80.0 * texture(\"ns.png\", luminance)";
        assert_imported_draws(&gpu, dir.path(), &mtl_scene, &from_mtl, written);
    }

    // A height ramp in green: 4 · x per texel, so the luminance rises 0.7152 · 4/255 per
    // texel and the quad tilts as the one whose `vn` is (−s · that, 0, 1).
    let mut ramp = Rgba8Image::filled(64, 8, [0, 0, 0, 255]);
    for y in 0..8 {
        for x in 0..64 {
            ramp.set(x, y, [0, 4 * x as u8, 0, 255]);
        }
    }
    write_png(&dir.path().join("ramp.png"), &ramp);
    let scale = 25.0;
    let n = [-scale * luminance([0, 4, 0]), 0.0, 1.0];
    std::fs::write(dir.path().join("tilted.obj"), quad_obj(n)).unwrap();
    let matte = "diffuse = rgb(0.8, 0.7, 0.6); specular = rgb(0.3, 0.3, 0.3); shininess = 20";
    let program = format!(
        "material matte {{ {matte} }}\n\
         material bumped : matte {{ bump = bump_map(\"ramp.png\", {scale}, clamp, luminance) }}\n\
         scene bumped {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = bumped; model = phong }} }}\n\
         scene tilted {{ {STAGE} object q {{ mesh = \"tilted.obj\"; material = matte; model = phong }} }}\n\
         scene flat {{ {STAGE} object q {{ mesh = \"flat.obj\"; material = matte; model = phong }} }}\n"
    );
    let bumped = scene_in(dir.path(), program.clone(), "bumped");
    let [a, tilted, flat] = ["bumped", "tilted", "flat"]
        .map(|name| gpu_image(&gpu, &scene_in(dir.path(), program.clone(), name), SIZE));
    // Away from the map's first and last columns, where clamping makes the difference
    // one-sided; within two levels, as the red ramp is held to.
    let inner: Vec<bool> = (0..SIZE * SIZE)
        .map(|p| (24..104).contains(&(p % SIZE)))
        .collect();
    let levels = phongc_image::compare(&a, &tilted, &inner);
    assert!(
        levels.max_abs <= 2,
        "the luminance ramp: {} levels",
        levels.max_abs
    );
    assert!(
        phongc_image::compare(&tilted, &flat, &inner).max_abs > 10,
        "the tilt shows"
    );
    let check = phongc_render::cross_check(&gpu, &bumped, SIZE, SIZE).expect("renders");
    assert!(check.failures().is_empty(), "{:?}", check.failures());
    // MTL's `bump` reads the luminance unless `-imfchan` names another channel.
    let mtl_scene = format!(
        "scene s {{ {STAGE} object q {{ mesh = \"parts.obj\"; material = mtl; model = phong }} }}\n"
    );
    let library = format!(
        "newmtl glossy\nKd 0.8 0.7 0.6\nKs 0.3 0.3 0.3\nNs 20\nbump -bm {scale} -clamp on ramp.png\n"
    );
    std::fs::write(dir.path().join("q.mtl"), library).unwrap();
    let from_mtl = gpu_image(&gpu, &scene_in(dir.path(), mtl_scene.clone(), "s"), SIZE);
    assert_like(&from_mtl, &a, "bump without -imfchan");
    let written = format!("bump = bump_map(\"ramp.png\", {scale:?}, clamp, luminance)");
    assert_imported_draws(&gpu, dir.path(), &mtl_scene, &from_mtl, &written);
}

/// Asserts that `phongc import` of `q.mtl` in `dir` writes `written`, and that its
/// materials, in the program with `scene`, draw `from_mtl` bit for bit.
fn assert_imported_draws(
    gpu: &phongc_gpu::Gpu,
    dir: &Path,
    scene: &str,
    from_mtl: &[u8],
    written: &str,
) {
    let imported = phongc::import_mtl(&dir.join("q.mtl")).expect("imports");
    assert!(imported.text.contains(written), "{}", imported.text);
    let program = format!("{}\n{scene}", imported.text);
    let redrawn = gpu_image(gpu, &scene_in(dir, program, "s"), SIZE);
    assert!(
        redrawn == from_mtl,
        "{written}: the imported material draws another image"
    );
}

/// Asserts that `image` is `like` within a level everywhere.
fn assert_like(image: &[u8], like: &[u8], what: &str) {
    let everywhere = vec![true; (SIZE * SIZE) as usize];
    let levels = phongc_image::compare(image, like, &everywhere);
    assert!(levels.max_abs <= 1, "{what}: {} levels", levels.max_abs);
}

/// A probe of a normal-mapped asset (docs/language.md, "Why is this pixel this colour?")
/// gives the texel and the tangent frame the normal came from, and they give the normal
/// the equation was evaluated with, bit for bit; a shininess map's texel is the factor of
/// the exponent.
#[test]
fn a_probe_shows_the_normal_maps_texel_and_frame_and_the_shininess_maps_texel() {
    use phongc_reference::Evaluated;
    let path = phongc_tests::repo_root().join("tests/corpus/mtl/assets.phong");
    let compilation = phongc::compile(phongc::load_sources(&[path]).unwrap());
    let program = compilation.program().expect("the corpus compiles");
    let scene = program
        .scene("avocado_mtl_phong")
        .expect("the avocado scene");
    let size = (96, 96);
    let (mut mapped, mut exponents) = (0, 0);
    for (x, y) in (4..96)
        .step_by(8)
        .flat_map(|x| (4..96).step_by(8).map(move |y| (x, y)))
    {
        let probe = phongc_reference::probe(scene, size, (x, y)).unwrap();
        let Some(Evaluated::Pixel {
            normal,
            mapped: m,
            evaluation,
        }) = probe.surface.as_ref().map(|s| &s.evaluated)
        else {
            continue;
        };
        let m = m.as_ref().expect("the avocado has a normal map");
        let texel = m.texel.expect("a normal map, not a height map");
        assert_eq!(m.tangent_space, texel.map(|t| 2.0 * t - 1.0), "({x}, {y})");
        let [t, b, n] = [m.tangent, m.bitangent, m.normal].map(glam::DVec3::from);
        let [mx, my, mz] = m.tangent_space;
        assert_eq!(
            (mx * t + my * b + mz * n).to_array(),
            m.mapped,
            "({x}, {y})"
        );
        assert_eq!(&m.mapped, normal, "({x}, {y}): the normal shaded with");
        let unit = glam::DVec3::from(m.mapped).normalize();
        assert!(
            (unit - glam::DVec3::from(evaluation.coefficients.n)).length() < 1e-12,
            "({x}, {y}): N"
        );
        mapped += 1;
        let object = &scene.objects[probe.surface.as_ref().unwrap().object_index];
        for sample in evaluation.texels.iter().filter(|s| s.coefficient == "n") {
            let shininess = evaluation.coefficients.shininess;
            assert!(
                object
                    .materials()
                    .any(|mat| mat.shininess * sample.value[0] == shininess),
                "({x}, {y}): n {shininess} is no material's shininess times {}",
                sample.value[0]
            );
            exponents += 1;
        }
    }
    assert!(
        mapped > 20 && exponents > 20,
        "{mapped} mapped normals, {exponents} shininess texels"
    );
}
