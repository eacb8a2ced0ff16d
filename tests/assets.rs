//! Real assets with their own material libraries (`tests/corpus/mtl/`, sources and
//! licences in the corpus README): each `usemtl` part drawn with its MTL material
//! (`material = mtl`), cross-checked on the GPU and by the CPU reference in Phong and
//! Blinn-Phong at 256²; and hostile material libraries, each of which `check` must reject
//! with a located error or accept with a located warning.

use phongc::program::{Coefficient, Model, Scene};
use phongc_tests::{gpu, repo_root};
use std::path::Path;

fn assets() -> phongc::Compilation {
    compile_corpus("tests/corpus/mtl/assets.phong")
}

fn compile_corpus(file: &str) -> phongc::Compilation {
    let file = repo_root().join(file);
    let compilation = phongc::compile(phongc::load_sources(&[file]).expect("readable"));
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    compilation
}

fn scene<'a>(compilation: &'a phongc::Compilation, name: &str) -> &'a Scene {
    compilation
        .program()
        .and_then(|p| p.scene(name))
        .unwrap_or_else(|| panic!("no scene {name}"))
}

fn diffuse(scene: &Scene, object: &str) -> Coefficient {
    let object = scene.objects.iter().find(|o| o.name == object);
    object
        .unwrap_or_else(|| panic!("no object {object:?}"))
        .material
        .diffuse
        .clone()
}

#[test]
fn every_part_of_a_real_asset_gets_the_material_its_library_names() {
    let compilation = assets();
    // The Cornell box: the four `usemtl` materials that have faces (its `blue` front wall
    // is commented out), in order of first use, drawn with the MTL's Kd (and the light's
    // Ka 20).
    let cornell = scene(&compilation, "cornell_mtl_blinn");
    let names: Vec<&str> = cornell.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["box.white", "box.light", "box.green", "box.red"]);
    assert_eq!(
        diffuse(cornell, "box.red"),
        Coefficient::Constant([1.0, 0.0, 0.0])
    );
    let light = &cornell.objects[1].material;
    assert_eq!(light.ambient, Coefficient::Constant([20.0; 3]));
    // No `model`: MTL's own (illum 2, or none written) is Blinn-Phong; written, it is used.
    assert!(cornell.objects.iter().all(|o| o.model == Model::Blinn));
    let phong = scene(&compilation, "cornell_mtl_phong");
    assert!(phong.objects.iter().all(|o| o.model == Model::Phong));
    // Every triangle of the OBJ is in exactly one part.
    let triangles: usize = cornell
        .objects
        .iter()
        .map(|o| phongc_scene::build_mesh(&o.mesh).triangle_count())
        .sum();
    let whole = phongc_mesh::read_obj(&repo_root().join("tests/corpus/cornell_box.obj")).unwrap();
    assert_eq!(triangles, whole.mesh.triangle_count());

    // Meshlab's fuze: its texture (a JPEG named with a space) times Kd 1, and `Tr 1`
    // drawn opaque.
    let fuze = scene(&compilation, "fuze_mtl_blinn");
    let [object] = &fuze.objects[..] else {
        panic!("one part")
    };
    assert_eq!(object.name, "fuze.a_super_duper_material");
    match &object.material.diffuse {
        Coefficient::Texture { path, scale, .. } => {
            assert!(path.ends_with("fuze uv.jpg"), "{}", path.display());
            assert_eq!(*scale, [1.0; 3]);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(object.material.alpha, 1.0);
    // Blender's box: two materials, two parts.
    let cube = scene(&compilation, "box_mtl_phong");
    let names: Vec<&str> = cube.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["cube.Material", "cube.SecondMaterial"]);
    assert_eq!(cube.objects[0].material.shininess, 323.999994);
    // MilkShape's spider: four materials with faces, each a JPEG colour map named with
    // Windows separators (`.\SpiderTex.jpg`), read with `/`.
    let spider = scene(&compilation, "spider_mtl_phong");
    let maps: Vec<(&str, String)> = spider
        .objects
        .iter()
        .map(|o| match &o.material.diffuse {
            Coefficient::Texture { path, .. } => (
                o.name.as_str(),
                path.file_name().unwrap().to_string_lossy().into_owned(),
            ),
            other => panic!("{}: {other:?}", o.name),
        })
        .collect();
    assert_eq!(
        maps,
        [
            ("spider.HLeibTex", "SpiderTex.jpg".to_string()),
            ("spider.Skin", "wal67ar_small.jpg".to_string()),
            ("spider.BeinTex", "drkwood2.jpg".to_string()),
            ("spider.Augentex", "engineflare1.jpg".to_string()),
        ]
    );
}

#[test]
fn every_textured_multi_material_asset_cross_checks() {
    let compilation = assets();
    let program = compilation.program().expect("checked");
    assert!(
        program.scenes.len() >= 10,
        "{} scenes",
        program.scenes.len()
    );
    cross_check_every_scene(program);
}

/// tinyrenderer's models carry what the MTL assets do not: an artist's tangent-space
/// normal maps and specular-exponent maps, as run-length-encoded TGA files (24-bit, 32-bit
/// and greyscale, one 600² and so not a power of two).
#[test]
fn real_normal_and_shininess_maps_cross_check() {
    let compilation = compile_corpus("tests/corpus/tinyrenderer/tinyrenderer.phong");
    let program = compilation.program().expect("checked");
    assert_eq!(program.scenes.len(), 4);
    for scene in &program.scenes {
        for object in &scene.objects {
            let material = &object.material;
            let maps = (
                material.normal_map.is_some(),
                matches!(material.diffuse, Coefficient::Texture { .. }),
            );
            assert_eq!(maps, (true, true), "{}.{}", scene.name, object.name);
        }
    }
    cross_check_every_scene(program);
}

/// Cross-checks every scene of `program` at 256² and prints what each compared.
fn cross_check_every_scene(program: &phongc::program::Program) {
    let gpu = gpu();
    let mut failures = Vec::new();
    for scene in &program.scenes {
        let check = phongc_render::cross_check(&gpu, scene, 256, 256)
            .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
        let (l, c) = (&check.levels, &check.coverage);
        println!(
            "{:<22} parts {}  covered {:>6}  compared {:>6}  fragile {:>4}  LOD undecided {:>5}  max {} levels  >1 level {:.4}%",
            scene.name,
            scene.objects.len(),
            c.covered,
            c.same_primitive,
            c.fragile,
            c.lod_undecided,
            l.max_abs,
            100.0 * l.share_over_one,
        );
        assert!(
            c.covered > 256 * 256 / 20,
            "{}: the asset is drawn",
            scene.name
        );
        for failure in check.failures() {
            failures.push(format!("{}: {failure}", scene.name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// What `check` says of an object `material = mtl` on `obj` (written into `dir` with
/// `mtl` as `lib.mtl`): each diagnostic's code, message and the source text its span
/// covers.
fn check_asset(dir: &Path, obj: &str, mtl: &[u8], extra: &str) -> Vec<(String, String, String)> {
    std::fs::write(dir.join("model.obj"), obj).unwrap();
    std::fs::write(dir.join("lib.mtl"), mtl).unwrap();
    let source =
        format!("{extra}\nscene s {{ object o {{ mesh = \"model.obj\"; material = mtl }} }}\n");
    let compilation = phongc::compile(vec![phongc::Source {
        name: "s.phong".into(),
        text: source.clone(),
        dir: dir.to_path_buf(),
    }]);
    compilation
        .diagnostics
        .iter()
        .map(|d| {
            let span = d.primary.span;
            (
                d.code.as_str().to_string(),
                d.message.clone(),
                source[span.start as usize..span.end as usize].to_string(),
            )
        })
        .collect()
}

const TWO_PARTS: &str = "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
                         usemtl red\nf 1/1 2/2 3/3\nusemtl blue\nf 1/1 3/3 4/4\n";

#[test]
fn hostile_material_libraries_get_located_messages() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("ok.png"),
        phongc_image::Rgba8Image::filled(2, 2, [9; 4])
            .to_png()
            .unwrap(),
    )
    .unwrap();
    // A normal map saved sRGB-encoded, as LearnOpenGL's nanosuit's `_ddn` maps are: an
    // unperturbed normal (128, 128, 255) encoded is (188, 188, 255).
    let mut ddn = phongc_image::Rgba8Image::filled(4, 4, [188, 188, 255, 255]);
    ddn.set(1, 2, [196, 181, 250, 255]);
    std::fs::write(d.join("ddn.png"), ddn.to_png().unwrap()).unwrap();
    let good = "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n";
    // (what, the MTL, the code, text the message must hold)
    let cases: Vec<(&str, Vec<u8>, &str, &[&str])> = vec![
        (
            "a missing map file",
            format!("{good}map_Kd not_here.png\n").into(),
            "E0021",
            &["lib.mtl` line 5", "not_here.png", "not found"],
        ),
        (
            "a map that is no image",
            format!("{good}map_Kd lib.mtl\n").into(),
            "E0021",
            &["lib.mtl` line 5", "cannot be used", "PNG, JPEG or TGA"],
        ),
        (
            "options without values",
            format!("{good}map_Kd -s\n").into(),
            "E0023",
            &["line 5", "`-s` needs a number"],
        ),
        (
            "a map option with a bad word",
            format!("{good}map_Kd -clamp sometimes ok.png\n").into(),
            "E0023",
            &["line 5", "`-clamp` needs `on` or `off`"],
        ),
        (
            "illum 11",
            format!("{good}illum 11\n").into(),
            "W0005",
            &["lib.mtl` line 5", "illum 11 is not one of MTL's models"],
        ),
        (
            "Tr and d both, disagreeing",
            format!("{good}d 0.5\nTr 0.9\n").into(),
            "W0005",
            &["`d 0.5`", "`Tr 0.9`", "disagree; `d` is used"],
        ),
        (
            "a map path escaping upward",
            format!(
                "{good}map_Kd ../{}/ok.png\n",
                d.file_name().unwrap().to_string_lossy()
            )
            .into(),
            "W0005",
            &["lib.mtl` line 5", "outside the model's directory"],
        ),
        (
            "an unapplied map",
            format!("{good}disp ok.png\n").into(),
            "W0005",
            &["line 5", "`disp` is not applied"],
        ),
        (
            // Blender writes `Ks 0` beside a `map_Ks` (LearnOpenGL's cyborg), and
            // LearnOpenGL's nanosuit `Ka 0` beside every `map_Ka`.
            "a colour map under a colour of 0 0 0",
            format!("{good}Ks 0 0 0\nmap_Ks ok.png\n").into(),
            "W0005",
            &[
                "line 6",
                "`map_Ks` has no effect",
                "`Ks`, which material `blue` sets to 0 0 0",
            ],
        ),
        (
            // tinyobjloader's and assimp's test libraries hold such materials.
            "a material that is black",
            "newmtl red\nKd 1 0 0\nnewmtl blue\nKa 0 0 0\nKd 0 0 0\nKs 0 0 0\n".into(),
            "W0004",
            &[
                "lib.mtl` line 3",
                "material `blue` is black",
                "Ka, Kd, Ks and Ke",
            ],
        ),
        (
            "a specular map under illum 1",
            format!("{good}illum 1\nmap_Ks ok.png\n").into(),
            "W0005",
            &[
                "line 6",
                "`map_Ks` has no effect: `illum 1` has no specular term",
            ],
        ),
        (
            "a normal map stored sRGB-encoded under map_Bump",
            format!("{good}map_Bump ddn.png\n").into(),
            "W0005",
            &[
                "line 5",
                "looks like a tangent-space normal map stored sRGB-encoded",
                "drawn as a height map",
            ],
        ),
        (
            "a material defined twice",
            format!("{good}newmtl red\nKd 1 1 0\n").into(),
            "W0005",
            &["line 5", "material `red` is defined again"],
        ),
        (
            "a malformed colour",
            format!("{good}Ks 1 one 1\n").into(),
            "E0023",
            &["lib.mtl", "line 5", "`one` is not a number"],
        ),
        (
            "a part whose material is in no library",
            "newmtl red\nKd 1 0 0\nnewmtl blu\n".into(),
            "E0023",
            &[
                "model.obj` line 12",
                "`blue`",
                "none of its libraries defines",
            ],
        ),
        (
            "a binary library",
            b"newmtl red\n\0\0\0Kd 1 0 0\n".to_vec(),
            "E0023",
            &["lib.mtl", "line 2", "binary"],
        ),
    ];
    for (what, mtl, code, needles) in cases {
        let found = check_asset(d, TWO_PARTS, &mtl, "");
        let hit = found.iter().find(|(c, m, span)| {
            c == code && needles.iter().all(|n| m.contains(n)) && span == "\"model.obj\""
        });
        assert!(
            hit.is_some(),
            "{what}: no {code} with {needles:?} at the mesh: {found:#?}"
        );
    }

    // A library over the size limit, and an endless one.
    let mut huge = b"newmtl red\nnewmtl blue\n".to_vec();
    huge.resize(phongc_mesh::MAX_MTL_BYTES as usize + 1, b'#');
    let found = check_asset(d, TWO_PARTS, &huge, "");
    assert!(
        found
            .iter()
            .any(|(c, m, _)| c == "E0023" && m.contains("larger than 16 MiB")),
        "{found:#?}"
    );
    #[cfg(unix)]
    {
        let obj = TWO_PARTS.replace("mtllib lib.mtl", "mtllib endless.mtl");
        std::os::unix::fs::symlink("/dev/zero", d.join("endless.mtl")).unwrap();
        let found = check_asset(d, &obj, good.as_bytes(), "");
        assert!(
            found
                .iter()
                .any(|(c, m, _)| c == "E0023" && m.contains("endless.mtl") && m.contains("binary")),
            "{found:#?}"
        );
    }
    // A missing library, and an OBJ that names none.
    let obj = TWO_PARTS.replace("mtllib lib.mtl", "mtllib absent.mtl");
    let found = check_asset(d, &obj, good.as_bytes(), "");
    assert!(
        found.iter().any(|(c, m, _)| c == "E0023"
            && m.contains("absent.mtl")
            && m.contains("model.obj` line 1")
            && m.contains("cannot read")),
        "{found:#?}"
    );
    let obj = TWO_PARTS.replace("mtllib lib.mtl\n", "");
    let found = check_asset(d, &obj, good.as_bytes(), "");
    assert!(
        found
            .iter()
            .any(|(c, m, _)| c == "E0023" && m.contains("names no material library")),
        "{found:#?}"
    );
    // Faces before any `usemtl` get the default material, with a warning.
    let obj = TWO_PARTS.replace("usemtl red\n", "");
    let found = check_asset(d, &obj, good.as_bytes(), "");
    assert!(
        found
            .iter()
            .any(|(c, m, _)| c == "W0005" && m.contains("before any `usemtl`")),
        "{found:#?}"
    );
    // A tangent-space normal map under `map_Bump` (as Blender writes it) is told apart
    // from a height map, by its colours.
    let mut normal = phongc_image::Rgba8Image::filled(4, 4, [128, 128, 255, 255]);
    normal.set(1, 1, [150, 110, 240, 255]);
    std::fs::write(d.join("normal.png"), normal.to_png().unwrap()).unwrap();
    let height = phongc_image::Rgba8Image::filled(4, 4, [90, 90, 90, 255]);
    std::fs::write(d.join("height.png"), height.to_png().unwrap()).unwrap();
    // A soft matte (a decal's): its alpha is no mask, so it blends.
    let mut matte = phongc_image::Rgba8Image::filled(4, 4, [255, 255, 255, 200]);
    matte.set(2, 2, [255, 255, 255, 0]);
    std::fs::write(d.join("matte.png"), matte.to_png().unwrap()).unwrap();
    // A mask: every texel's alpha 0 or 255.
    let mut mask = phongc_image::Rgba8Image::filled(4, 4, [255, 255, 255, 255]);
    mask.set(2, 2, [255, 255, 255, 0]);
    std::fs::write(d.join("mask.png"), mask.to_png().unwrap()).unwrap();
    // The normal map is applied as one (and said to be); the height map as a bump map,
    // `-bm` its scale, without a word.
    let says = "names a tangent-space normal map, not a height map (its mean colour is near (0.5, 0.5, 1)); it is applied as `norm`";
    let found = check_asset(
        d,
        TWO_PARTS,
        format!("{good}map_Bump -bm 0.5 normal.png\n").as_bytes(),
        "",
    );
    assert!(
        found
            .iter()
            .any(|(c, m, _)| c == "W0005" && m.contains(says)),
        "{found:#?}"
    );
    let found = check_asset(
        d,
        TWO_PARTS,
        format!("{good}map_Bump -bm 0.5 height.png\n").as_bytes(),
        "",
    );
    assert!(
        !found.iter().any(|(_, m, _)| m.contains("bump")),
        "{found:#?}"
    );
    // `norm` is a normal map, applied without a word; `phongc import` writes it.
    let found = check_asset(
        d,
        TWO_PARTS,
        format!("{good}norm normal.png\n").as_bytes(),
        "",
    );
    assert!(
        !found.iter().any(|(_, m, _)| m.contains("norm")),
        "{found:#?}"
    );
    // So are `map_Ns` (times `Ns`, under a specular term) and `map_d` (times `d`; an
    // image with transparency holds it in its alpha).
    let found = check_asset(
        d,
        TWO_PARTS,
        format!("{good}Ks 0.5 0.5 0.5\nNs 50\nmap_Ns height.png\nd 0.8\nmap_d matte.png\n")
            .as_bytes(),
        "",
    );
    assert!(
        !found
            .iter()
            .any(|(_, m, _)| m.contains("map_Ns") || m.contains("map_d")),
        "{found:#?}"
    );
    // A binary mask under `map_d` is a cut-out at ½, and said to be; imported with it.
    let found = check_asset(
        d,
        TWO_PARTS,
        format!("{good}map_d mask.png\n").as_bytes(),
        "",
    );
    assert!(
        found.iter().any(|(c, m, _)| c == "W0005"
            && m.contains("`map_d` is a binary mask (100% of its texels are 0 or 1): drawn as a cut-out, `alpha_cutoff = 0.5`")),
        "{found:#?}"
    );
    std::fs::write(d.join("masked.mtl"), format!("{good}map_d mask.png\n")).unwrap();
    let imported = phongc::import_mtl(&d.join("masked.mtl")).expect("imports");
    assert!(
        imported.text.contains("alpha_cutoff = 0.5"),
        "{}",
        imported.text
    );
    std::fs::write(
        d.join("normal_mapped.mtl"),
        format!(
            "{good}Ns 50\nnorm normal.png\nmap_Ns height.png\nd 0.8\nmap_d matte.png\nnewmtl bumpy\nbump -bm 0.5 height.png\n"
        ),
    )
    .unwrap();
    let imported = phongc::import_mtl(&d.join("normal_mapped.mtl")).expect("imports");
    for written in [
        "normal = normal_map(\"normal.png\")",
        "shininess = 50.0 * texture(\"height.png\", luminance)",
        "alpha = 0.8 * texture(\"matte.png\")",
        "bump = bump_map(\"height.png\", 0.5, luminance)",
    ] {
        assert!(
            imported.text.contains(written),
            "`{written}` in:\n{}",
            imported.text
        );
    }
    // A colour map on a mesh without `vt` would show one colour: a W0004 says so.
    let obj = TWO_PARTS
        .lines()
        .filter(|l| !l.starts_with("vt "))
        .map(|l| {
            l.replace("/1", "")
                .replace("/2", "")
                .replace("/3", "")
                .replace("/4", "")
                + "\n"
        })
        .collect::<String>();
    let found = check_asset(d, &obj, format!("{good}map_Kd ok.png\n").as_bytes(), "");
    assert!(
        found
            .iter()
            .any(|(c, m, _)| c == "W0004" && m.contains("no texture coordinates")),
        "{found:#?}"
    );
    // `-imfchan` chooses the channel of a scalar map (`map_Ns`, `map_d`, `bump`); a
    // colour map reads all three, so there it is said not to be applied.
    let found = check_asset(
        d,
        TWO_PARTS,
        format!("{good}map_Kd -imfchan r ok.png\nNs 50\nmap_Ns -imfchan g height.png\nd 0.8\nmap_d -imfchan m matte.png\nbump -imfchan g height.png\n").as_bytes(),
        "",
    );
    let unapplied: Vec<&str> = found
        .iter()
        .filter(|(c, m, _)| c == "W0005" && m.contains("`-imfchan`"))
        .map(|(_, m, _)| m.as_str())
        .collect();
    assert!(
        unapplied.len() == 1 && unapplied[0].contains("line 5: the options `-imfchan` of `map_Kd`"),
        "{found:#?}"
    );
    // A clean library: no diagnostics at all.
    let found = check_asset(d, TWO_PARTS, good.as_bytes(), "");
    assert!(found.is_empty(), "{found:#?}");
}

/// Every colour coefficient may be a texture: one binding per distinct file (the first of
/// kd, ka, ke, ks naming it), each declared only where read; and an MTL's `map_Ke` and
/// `map_Ks` become ke's and ks's textures (times Ke and Ks, 1 where not given).
#[test]
fn emissive_and_specular_maps_are_bound_once_per_file() {
    let compilation = assets();
    let scene = scene(&compilation, "fuze_maps_phong");
    let shaders = phongc::compile_scene(scene).unwrap();
    let textures = |name: &str| -> Vec<(u32, &'static str)> {
        let shader = shaders.iter().find(|s| s.name() == name).unwrap();
        shader
            .plan
            .interface()
            .bindings
            .iter()
            .filter(|b| matches!(b.kind, phongc::plan::BindingKind::Texture(..)))
            .map(|b| (b.binding, b.name))
            .collect()
    };
    assert_eq!(textures("fuze_maps_phong.one"), [(4, "diffuse_texture")]);
    // The uber-shader has ka and kd maps only: it refuses such objects rather than draw
    // them without their maps.
    let uber = phongc::compile_uber().unwrap();
    let gpu = gpu();
    let refused = phongc_render::uber_renderer::<phongc_gpu::Rgba8>(&gpu, scene, &uber, 64, 64);
    assert!(
        matches!(refused, Err(phongc_render::RenderError::UberUnsupported(ref o)) if o == "one")
    );
    assert_eq!(
        textures("fuze_maps_phong.three"),
        [
            (4, "diffuse_texture"),
            (10, "emissive_texture"),
            (11, "specular_texture")
        ]
    );
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("ok.png"),
        phongc_image::Rgba8Image::filled(2, 2, [9; 4])
            .to_png()
            .unwrap(),
    )
    .unwrap();
    std::fs::write(d.join("model.obj"), TWO_PARTS).unwrap();
    std::fs::write(
        d.join("lib.mtl"),
        "newmtl red\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 20\nmap_Ks ok.png\nmap_Ke ok.png\nnewmtl blue\n",
    )
    .unwrap();
    let scene = phongc_tests::scene_in(
        d,
        "scene s { object o { mesh = \"model.obj\"; material = mtl } }".into(),
        "s",
    );
    let red = &scene.objects[0].material;
    assert!(
        matches!(&red.specular, Coefficient::Texture { scale, .. } if *scale == [0.5; 3]),
        "{red:?}"
    );
    assert!(
        matches!(&red.emissive, Coefficient::Texture { scale, .. } if *scale == [1.0; 3]),
        "{red:?}"
    );
}

/// A map's `-s` and `-o` move its part's texture coordinates (in OBJ's space, v up); a
/// second map of the material asking for another transform is warned about.
#[test]
fn map_scale_and_offset_move_the_parts_texture_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("ok.png"),
        phongc_image::Rgba8Image::filled(2, 2, [9; 4])
            .to_png()
            .unwrap(),
    )
    .unwrap();
    let part_uvs = |mtl: &str| {
        std::fs::write(d.join("model.obj"), TWO_PARTS).unwrap();
        std::fs::write(d.join("lib.mtl"), mtl).unwrap();
        let compilation = phongc::compile(vec![phongc::Source {
            name: "s.phong".into(),
            text: "scene s { object o { mesh = \"model.obj\"; material = mtl } }".into(),
            dir: d.to_path_buf(),
        }]);
        let scene = compilation
            .program()
            .expect("checks")
            .scene("s")
            .unwrap()
            .clone();
        let red = phongc_scene::build_mesh(&scene.objects[0].mesh);
        (
            red.uvs.clone(),
            compilation
                .diagnostics
                .iter()
                .map(|d| d.message.clone())
                .collect::<Vec<_>>(),
        )
    };
    let (plain, _) = part_uvs("newmtl red\nmap_Kd ok.png\nnewmtl blue\n");
    // With and without the third (w) numbers, which a 2D image has no use for:
    // Online3DViewer's test files write `-s 2.0 3.0 0.0`.
    for options in ["-s 2 3 -o 0.5 0.25", "-o 0.5 0.25 0.0 -s 2.0 3.0 0.0"] {
        let (moved, notes) = part_uvs(&format!(
            "newmtl red\nmap_Kd {options} ok.png\nnewmtl blue\n"
        ));
        assert!(notes.is_empty(), "{options}: {notes:?}");
        for (p, m) in plain.iter().zip(&moved) {
            // phongc's v is 1 − OBJ's v.
            let (u, v) = (f64::from(p[0]), 1.0 - f64::from(p[1]));
            let expected = [(u * 2.0 + 0.5) as f32, (1.0 - (v * 3.0 + 0.25)) as f32];
            assert_eq!(*m, expected, "{options}");
        }
    }
    let (_, notes) =
        part_uvs("newmtl red\nmap_Kd -s 2 2 ok.png\nmap_Ka -s 4 4 ok.png\nnewmtl blue\n");
    assert!(
        notes
            .iter()
            .any(|n| n.contains("line 3: the options `-s` of `map_Ka` are not applied")),
        "{notes:?}"
    );
}

/// `-clamp on` clamps a map to its edge texels: the fuze's label, scaled and moved past
/// [0, 1] by `-s` and `-o`, drawn clamped, cross-checks, and differs from it repeating.
#[test]
fn a_clamped_map_cross_checks_and_differs_from_a_repeating_one() {
    let gpu = gpu();
    let corpus = repo_root().join("tests/corpus/mtl");
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::copy(corpus.join("fuze uv.jpg"), d.join("fuze uv.jpg")).unwrap();
    let obj = std::fs::read_to_string(corpus.join("fuze.obj"))
        .unwrap()
        .replace("mtllib ./fuze.obj.mtl", "mtllib lib.mtl");
    std::fs::write(d.join("fuze.obj"), obj).unwrap();
    let scene_text = "scene s {\n  camera { eye = (0, 0.3, 3); target = (0, 0, 0); fov = 40 }\n  \
        light sun { direction = (-1, -1.5, -1) }\n  \
        object fuze { mesh = \"fuze.obj\"; material = mtl; model = phong; scale = 8; rotate = (-90, 0, 0); translate = (0, -0.893, 0) }\n}\n";
    let draw = |options: &str| {
        let mtl = format!(
            "newmtl a-super-duper-material\nKa 0.2 0.2 0.2\nKd 1 1 1\nmap_Kd {options} -s 1.6 1.6 -o -0.3 -0.3 fuze uv.jpg\n"
        );
        std::fs::write(d.join("lib.mtl"), mtl).unwrap();
        let scene = phongc_tests::scene_in(d, scene_text.into(), "s");
        let check = phongc_render::cross_check(&gpu, &scene, 256, 256).unwrap();
        assert!(
            check.failures().is_empty(),
            "{options}: {:?}",
            check.failures()
        );
        phongc_tests::gpu_image(&gpu, &scene, 256)
    };
    let (clamped, repeated) = (draw("-clamp on"), draw("-clamp off"));
    let differ = clamped
        .chunks(4)
        .zip(repeated.chunks(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differ > 1000,
        "only {differ} pixels differ between clamping and repeating"
    );
}

#[test]
fn a_program_material_of_the_same_name_wins_and_mtl_needs_an_obj() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("model.obj"), TWO_PARTS).unwrap();
    std::fs::write(
        d.join("lib.mtl"),
        "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n",
    )
    .unwrap();
    let compilation = phongc::compile(vec![phongc::Source {
        name: "s.phong".into(),
        text: "material blue { diffuse = rgb(0, 1, 0) }\n\
               scene s { object o { mesh = \"model.obj\"; material = mtl; model = gouraud } }\n\
               scene t { object o { mesh = sphere(8, 4); material = mtl } }\n"
            .into(),
        dir: d.to_path_buf(),
    }]);
    let codes: Vec<&str> = compilation
        .diagnostics
        .iter()
        .map(|d| d.code.as_str())
        .collect();
    assert_eq!(codes, ["E0013"], "{}", compilation.render_diagnostics());
    assert!(
        compilation
            .render_diagnostics()
            .contains("`material = mtl` takes the materials of an OBJ mesh's library")
    );
    // Without the sphere's scene, the program checks: blue is the program's green.
    let compilation = phongc::compile(vec![phongc::Source {
        name: "s.phong".into(),
        text: "material blue { diffuse = rgb(0, 1, 0) }\n\
               scene s { object o { mesh = \"model.obj\"; material = mtl; model = gouraud } }\n"
            .into(),
        dir: d.to_path_buf(),
    }]);
    let scene = scene(&compilation, "s");
    assert_eq!(
        diffuse(scene, "o.red"),
        Coefficient::Constant([1.0, 0.0, 0.0])
    );
    assert_eq!(
        diffuse(scene, "o.blue"),
        Coefficient::Constant([0.0, 1.0, 0.0])
    );
    assert!(scene.objects.iter().all(|o| o.model == Model::Gouraud));
    // One shader per part, named `<scene>.<object>.<material>`.
    let names: Vec<String> = phongc::compile_scene(scene)
        .unwrap()
        .iter()
        .map(|s| s.name().to_string())
        .collect();
    assert_eq!(names, ["s.o.red", "s.o.blue"]);
}

/// `phongc import`'s materials, drawn in place of the library's (an object with
/// `material = mtl` takes a program material of its part's name), give the same image, bit
/// for bit; and an edit of one of them shows.
#[test]
fn an_imported_library_draws_the_same_image_and_takes_edits() {
    let gpu = gpu();
    let corpus = repo_root().join("tests/corpus");
    let dir = tempfile::tempdir().unwrap();
    for file in ["cornell_box.obj", "cornell_box.mtl"] {
        std::fs::copy(corpus.join(file), dir.path().join(file)).unwrap();
    }
    for file in ["fuze.obj", "fuze.obj.mtl", "fuze uv.jpg"] {
        std::fs::copy(corpus.join("mtl").join(file), dir.path().join(file)).unwrap();
    }
    std::fs::create_dir(dir.path().join("textures")).unwrap();
    for file in [
        "avocado.obj",
        "avocado.mtl",
        "textures/Avocado_baseColor.png",
        "textures/Avocado_normal.png",
        "textures/Avocado_roughnessMetallic.png",
    ] {
        let from = corpus.join("mtl/avocado").join(file);
        std::fs::copy(from, dir.path().join(file)).unwrap();
    }
    let scenes = "scene cornell {\n  ambient = rgb(0.2, 0.2, 0.2)\n  \
        camera { eye = (0, 0.47, -3.16); target = (0, 0, 0); fov = 42; near = 0.5; far = 10 }\n  \
        light sun { direction = (-1, -1.5, -0.7) }\n  \
        object box { mesh = \"cornell_box.obj\"; material = mtl; scale = 0.00208; translate = (-0.579, -0.571, -0.582) }\n}\n\
        scene fuze {\n  camera { eye = (0, 0.3, 3); target = (0, 0, 0); fov = 40 }\n  \
        light sun { direction = (-1, -1.5, -1) }\n  \
        object fuze { mesh = \"fuze.obj\"; material = mtl; model = gouraud; scale = 8; rotate = (-90, 0, 0); translate = (0, -0.893, 0) }\n}\n\
        scene avocado {\n  camera { eye = (0, 0.3, 3); target = (0, 0, 0); fov = 40 }\n  \
        light sun { direction = (-1, -1.5, -1) }\n  \
        object avocado { mesh = \"avocado.obj\"; material = mtl; scale = 25; rotate = (0, 40, 0); translate = (0, -0.785, 0) }\n}\n";
    let draw = |extra: &str, scene: &str| {
        let scene = phongc_tests::scene_in(dir.path(), format!("{extra}\n{scenes}"), scene);
        phongc_tests::gpu_image(&gpu, &scene, 128)
    };
    for (library, scene, edit) in [
        (
            "cornell_box.mtl",
            "cornell",
            (
                "diffuse = rgb(1.0, 1.0, 1.0)",
                "diffuse = rgb(0.5, 0.5, 1.0)",
            ),
        ),
        (
            "fuze.obj.mtl",
            "fuze",
            (
                "specular = rgb(1.0, 1.0, 1.0)",
                "specular = rgb(0.0, 0.0, 0.0)",
            ),
        ),
        // Its normal map from `map_Bump`, its roughness map from green.
        (
            "avocado.mtl",
            "avocado",
            (
                "diffuse = rgb(1.0, 1.0, 1.0) * texture",
                "diffuse = rgb(0.5, 1.0, 1.0) * texture",
            ),
        ),
    ] {
        let imported = phongc::import_mtl(&dir.path().join(library)).unwrap();
        let original = draw("", scene);
        let lit = original.chunks(4).filter(|p| p[..3] != [0, 0, 0]).count();
        assert!(lit > 128 * 128 / 20, "{library}: {lit} pixels lit");
        assert!(
            draw(&imported.text, scene) == original,
            "{library}: the imported materials draw another image"
        );
        assert!(imported.text.contains(edit.0), "{}", imported.text);
        let edited = imported.text.replacen(edit.0, edit.1, 1);
        assert!(
            draw(&edited, scene) != original,
            "{library}: the edit does not show"
        );
    }
}

/// `texture("…", clamp)` in the language: the clamping sampler, as `-clamp on` gives; and
/// an unknown mode is an error at it.
#[test]
fn the_language_names_a_clamping_texture() {
    let dir = repo_root().join("tests/corpus/mtl");
    let scene = phongc_tests::scene_in(
        &dir,
        "material m : white_plastic { diffuse = texture(\"fuze uv.jpg\", clamp) }\n\
         scene s { object o { mesh = \"fuze.obj\"; material = m } }"
            .into(),
        "s",
    );
    assert!(matches!(
        scene.objects[0].material.diffuse,
        Coefficient::Texture {
            addressing: phongc::program::Addressing::ClampToEdge,
            ..
        }
    ));
    let compilation = phongc::compile(vec![phongc::Source {
        name: "s.phong".into(),
        text: "material m { diffuse = texture(\"fuze uv.jpg\", wrap) }".into(),
        dir,
    }]);
    let d = &compilation.diagnostics[0];
    assert_eq!(
        d.code.as_str(),
        "E0016",
        "{}",
        compilation.render_diagnostics()
    );
}

/// Confined to a directory (`phongc serve`), a map outside it is an E0021 and is never
/// opened, not even to tell a normal map given as `map_Bump` from a height map, or a
/// `map_d`'s alpha from a grey mask: here each outside file is a named pipe, whose opening
/// would block the check forever.
#[test]
fn a_confined_check_opens_no_map_outside_its_root() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("served");
    std::fs::create_dir(&root).unwrap();
    let pipe = dir.path().join("pipe.png");
    let made = std::process::Command::new("mkfifo")
        .arg(&pipe)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    std::fs::write(root.join("model.obj"), TWO_PARTS).unwrap();
    let root = root.canonicalize().unwrap();
    for map in ["map_Bump ../pipe.png", "d 0.5\nmap_d ../pipe.png"] {
        std::fs::write(
            root.join("lib.mtl"),
            format!("newmtl red\nKd 1 0 0\n{map}\nnewmtl blue\nKd 0 0 1\n"),
        )
        .unwrap();
        let options = phongc::CompileOptions {
            confinement: Some(phongc::Confinement::Served(root.clone())),
            ..Default::default()
        };
        let (done, finished) = std::sync::mpsc::channel();
        let dir = root.clone();
        std::thread::spawn(move || {
            let compilation = phongc::compile_with(
                vec![phongc::Source {
                    name: "s.phong".into(),
                    text: "scene s { object o { mesh = \"model.obj\"; material = mtl } }\n".into(),
                    dir,
                }],
                &options,
            );
            let _ = done.send(compilation.diagnostics);
        });
        let diagnostics = finished
            .recv_timeout(std::time::Duration::from_secs(60))
            .unwrap_or_else(|_| panic!("`{map}`: the check opened the pipe outside its root"));
        let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.as_str()).collect();
        assert_eq!(codes, ["E0021"], "`{map}`: {diagnostics:#?}");
        assert!(
            diagnostics[0]
                .message
                .contains("outside the served directory")
        );
    }
}

/// Blender's export of a glTF material (Khronos's Avocado): its normal map under
/// `map_Bump`, read as one; no `Kd` (the map is the colour) and no `Ks` (no highlight);
/// the roughness map as `map_Ns -imfchan g`, read from green; the metalness map as
/// `map_refl`, warned. Each message quotes the statement as the file spells it, at its
/// line.
#[test]
fn blenders_avocado_gets_its_maps_and_a_located_word_for_what_is_not_drawn() {
    let compilation = assets();
    let scene = scene(&compilation, "avocado_mtl_blinn");
    let [part] = &scene.objects[..] else {
        panic!("one part")
    };
    assert_eq!(part.name, "avocado.m_2256_Avocado_d");
    let material = &part.material;
    let file = |p: &Path| p.file_name().unwrap().to_string_lossy().into_owned();
    match &material.diffuse {
        Coefficient::Texture { path, scale, .. } => {
            assert_eq!(file(path), "Avocado_baseColor.png");
            assert_eq!(*scale, [1.0; 3]);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(material.specular, Coefficient::Constant([0.0; 3]));
    let normal = material
        .normal_map
        .as_ref()
        .expect("map_Bump read as a normal map");
    assert_eq!(file(&normal.path), "Avocado_normal.png");
    assert!(material.bump_map.is_none());
    let shininess = material.shininess_map.as_ref().expect("map_Ns");
    assert_eq!(file(&shininess.map.path), "Avocado_roughnessMetallic.png");
    assert_eq!(shininess.channel, phongc::program::Channel::Green);
    assert_eq!(material.shininess, 250.0);
    // What the library says of it: three W0005s per scene, at its lines 11, 13 and 14
    // (Blender's roughness map is read, but the material has no specular term to shape).
    let mtl = "avocado/avocado.mtl";
    let said: Vec<&str> = compilation
        .diagnostics
        .iter()
        .filter(|d| d.message.contains(mtl))
        .map(|d| d.message.as_str())
        .collect();
    assert_eq!(said.len(), 6, "{said:#?}");
    assert!(
        said.iter().any(|m| m.contains(
            "line 13: `map_Ns` has no effect: material `2256_Avocado_d` has no specular term"
        )),
        "{said:#?}"
    );
    assert!(
        said.iter()
            .any(|m| m.contains("line 11: `map_Bump` names a tangent-space normal map")),
        "{said:#?}"
    );
    assert!(
        said.iter()
            .any(|m| m.contains("line 14: `map_refl` is not applied")),
        "{said:#?}"
    );
}

/// An artist's tangent-space normal map given as `map_Bump`, as Blender and LearnOpenGL's
/// models give theirs: tinyrenderer's head (its OBJ with an `mtllib` line put first, and
/// a library written here that names its real maps as an exporter would) is told to have
/// a normal map, said so in a W0005, and draws exactly what the same maps named in the
/// language draw.
#[test]
fn a_real_normal_map_under_map_bump_is_read_as_one() {
    let gpu = gpu();
    let corpus = repo_root().join("tests/corpus/tinyrenderer");
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for file in [
        "african_head.obj",
        "african_head_diffuse.tga",
        "african_head_nm_tangent.tga",
        "african_head_spec.tga",
    ] {
        std::fs::copy(corpus.join(file), d.join(file)).unwrap();
    }
    let obj = std::fs::read_to_string(corpus.join("african_head.obj")).unwrap();
    std::fs::write(
        d.join("head.obj"),
        format!("mtllib head.mtl\nusemtl head\n{obj}"),
    )
    .unwrap();
    std::fs::write(
        d.join("head.mtl"),
        "newmtl head\nKa 0.2 0.2 0.2\nKd 1 1 1\nKs 0.5 0.5 0.5\nNs 128\nillum 2\n\
         map_Ka african_head_diffuse.tga\nmap_Kd african_head_diffuse.tga\n\
         map_Ns african_head_spec.tga\nmap_Bump -bm 1 african_head_nm_tangent.tga\n",
    )
    .unwrap();
    let stage = "ambient = rgb(0.2, 0.2, 0.2)\n\
        camera { eye = (0.6, 0.4, 3); target = (0, 0, 0); fov = 40 }\n\
        light sun  { direction = (-1, -1.5, -1); color = rgb(0.9, 0.9, 0.9) }\n\
        light lamp { position = (1.5, 2.5, 3); color = rgb(0.8, 0.75, 0.7); attenuation = (1, 0.05, 0) }";
    let program = format!(
        "material named : white_plastic {{\n\
             ambient = 0.2 * texture(\"african_head_diffuse.tga\"); diffuse = texture(\"african_head_diffuse.tga\")\n\
             specular = rgb(0.5, 0.5, 0.5); shininess = 128 * texture(\"african_head_spec.tga\")\n\
             normal = normal_map(\"african_head_nm_tangent.tga\") }}\n\
         scene from_mtl {{ {stage}\n object head {{ mesh = \"head.obj\"; material = mtl; model = phong; scale = 0.9 }} }}\n\
         scene named {{ {stage}\n object head {{ mesh = \"african_head.obj\"; material = named; model = phong; scale = 0.9 }} }}\n"
    );
    let compilation = phongc::compile(vec![phongc::Source {
        name: "head.phong".into(),
        text: program.clone(),
        dir: d.to_path_buf(),
    }]);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    let says = compilation.diagnostics.iter().filter(|d| {
        d.code.as_str() == "W0005" && d.message.contains("names a tangent-space normal map")
    });
    assert_eq!(says.count(), 1, "{}", compilation.render_diagnostics());
    let from_mtl = phongc_tests::scene_in(d, program.clone(), "from_mtl");
    assert!(from_mtl.objects[0].material.normal_map.is_some());
    let named = phongc_tests::scene_in(d, program, "named");
    let (a, b) = (
        phongc_tests::gpu_image(&gpu, &from_mtl, 256),
        phongc_tests::gpu_image(&gpu, &named, 256),
    );
    assert!(
        a == b,
        "the MTL's maps draw another image than the language's"
    );
    let check = phongc_render::cross_check(&gpu, &from_mtl, 256, 256).expect("renders");
    assert!(check.failures().is_empty(), "{:?}", check.failures());
}

/// Lee Perry-Smith's head as ZBrush exported it and its MTL names its maps: the OBJ ends in
/// a NUL byte after its last line (read, with a W0003), the MTL names its normal map with
/// ZBrush's `map_normal` (read as `norm`, with a W0005), and its one material carries
/// every map the corpus had lacked: a real specular map (`map_Ks`), a tangent-space normal
/// map and a height map (`map_bump -bm 0.001`), over an OBJ with no `vn`. Cross-checked in
/// Phong and Blinn-Phong.
#[test]
fn zbrushs_head_reads_with_its_maps_and_cross_checks() {
    let file = repo_root().join("tests/corpus/mtl/head/head.phong");
    let compilation = phongc::compile(phongc::load_sources(&[file]).expect("readable"));
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    let said: Vec<(phongc::Code, &str)> = compilation
        .diagnostics
        .iter()
        .map(|d| (d.code, d.message.as_str()))
        .collect();
    for (code, needle) in [
        (
            phongc::Code::IgnoredMeshElements,
            "ends in NUL bytes after its last line",
        ),
        (
            phongc::Code::MaterialLibraryNotApplied,
            "`map_normal` is no MTL statement",
        ),
    ] {
        assert!(
            said.iter().any(|(c, m)| *c == code && m.contains(needle)),
            "{code:?} {needle}: {said:#?}"
        );
    }
    let program = compilation.program().expect("checked");
    let head = &scene(&compilation, "head_mtl_phong").objects[0];
    let material = &head.material;
    assert!(matches!(material.diffuse, Coefficient::Texture { .. }));
    match &material.specular {
        Coefficient::Texture { path, .. } => assert!(path.ends_with("Map-SPEC.jpg")),
        other => panic!("the specular map: {other:?}"),
    }
    assert!(
        material
            .normal_map
            .as_ref()
            .is_some_and(|m| m.path.ends_with("Infinite-Level_02_Tangent_SmoothUV.jpg")),
        "{:?}",
        material.normal_map
    );
    assert!(material.bump_map.is_some());
    let mesh = phongc_mesh::read_obj(&repo_root().join("tests/corpus/mtl/head/head.obj")).unwrap();
    assert_eq!(mesh.mesh.triangle_count(), 17_684);
    cross_check_every_scene(program);
}

/// Quaternius's bush as Blender exported it (docs/language.md "Cut-outs"): its MTL names
/// the texture by the path it had on the author's machine (`C:/…`), read beside the MTL
/// with a W0005, and its `map_d` is a binary mask (98% of texels 0 or 1), so the part is
/// a cut-out at ½ (W0005), drawn opaque with depth written. Blended instead, its 900 leaf
/// triangles overlap in primitive order and `compare` could judge 18% of its pixels; as a
/// cut-out, every pixel whose alpha test and triangle are decided is judged, and those
/// must be most of them (more than half, the cross-check's own floor, asserted here
/// apart). A `.phong` material of the part's name overrides the cut-out.
#[test]
fn quaternius_bush_is_a_cut_out_judged_on_most_of_its_pixels() {
    let compilation = compile_corpus("tests/corpus/mtl/bush/bush.phong");
    let said: Vec<&str> = compilation
        .diagnostics
        .iter()
        .filter(|d| d.code == phongc::Code::MaterialLibraryNotApplied)
        .map(|d| d.message.as_str())
        .collect();
    for needle in [
        "`map_Kd` names `C:/Leaves_TwistedTree_C.png`, which is not there",
        "`map_d` is a binary mask (98% of its texels are 0 or 1): drawn as a cut-out",
    ] {
        assert!(
            said.iter().any(|m| m.contains(needle)),
            "{needle}: {said:#?}"
        );
    }
    let program = compilation.program().expect("checked");
    let bush = &scene(&compilation, "bush_phong").objects[0];
    assert_eq!(bush.material.alpha_cutoff, Some(0.5));
    assert!(bush.is_cutout() && !bush.is_translucent());
    let gpu = gpu();
    for scene in &program.scenes {
        let check = phongc_render::cross_check(&gpu, scene, 256, 256)
            .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
        let c = &check.coverage;
        let judged = c.same_primitive as f64 / c.covered as f64;
        println!(
            "{}: {} of {} covered pixels judged ({:.1}%), {} fragile",
            scene.name,
            c.same_primitive,
            c.covered,
            100.0 * judged,
            c.fragile
        );
        assert!(judged > 0.5, "{}: judged on {judged:.3}", scene.name);
        assert!(
            check.failures().is_empty(),
            "{}: {:?}",
            scene.name,
            check.failures()
        );
    }
    let dir = repo_root().join("tests/corpus/mtl/bush");
    let text = std::fs::read_to_string(dir.join("bush.phong")).unwrap();
    let blended = phongc_tests::scene_in(
        &dir,
        format!(
            "material Leaves_TwistedTree {{ diffuse = texture(\"Leaves_TwistedTree_C.png\"); alpha = texture(\"Leaves_TwistedTree_C.png\") }}\n{text}"
        ),
        "bush_phong",
    );
    let overridden = &blended.objects[0];
    assert!(overridden.is_translucent() && !overridden.is_cutout());
}

/// Blender's `newmtl ` with no name (assimp's `empty_mat` test files): the part that
/// `usemtl ` (no name) selects gets that material, drawn and cross-checked; its imported
/// `.phong` material is `unnamed`, and with it in scope the same image.
#[test]
fn a_material_with_no_name_is_used_drawn_and_imported() {
    let compilation = compile_corpus("tests/corpus/mtl/empty_mat/empty_mat.phong");
    let program = compilation.program().expect("checked");
    let part = &scene(&compilation, "empty_mat_phong").objects[0];
    assert_eq!(part.name, "cylinder.unnamed");
    assert_eq!(part.material.diffuse, Coefficient::Constant([0.8; 3]));
    cross_check_every_scene(program);
    let dir = repo_root().join("tests/corpus/mtl/empty_mat");
    let imported = phongc::import_mtl(&dir.join("empty_mat.mtl")).unwrap();
    assert!(
        imported.text.contains("material unnamed {"),
        "{}",
        imported.text
    );
    let text = std::fs::read_to_string(dir.join("empty_mat.phong")).unwrap();
    let gpu = gpu();
    let draw = |extra: &str| {
        let scene = phongc_tests::scene_in(&dir, format!("{extra}\n{text}"), "empty_mat_phong");
        phongc_tests::gpu_image(&gpu, &scene, 128)
    };
    let original = draw("");
    assert!(
        draw(&imported.text) == original,
        "the imported material draws another image"
    );
    let edited = imported.text.replace(
        "diffuse = rgb(0.8, 0.8, 0.8)",
        "diffuse = rgb(0.2, 0.8, 0.8)",
    );
    assert!(
        draw(&edited) != original,
        "the imported material is not the one used"
    );
}
