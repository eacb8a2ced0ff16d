//! Real models that nobody here made (`tests/corpus/`, sources and licences in its
//! README), each rendered flat, Gouraud, Phong and Blinn-Phong at 256² on the GPU and by
//! the CPU reference and compared where both drew the same triangle; and hostile
//! variants of them, each of which `check` must reject with a located error (or accept
//! with the documented warning).

use phongc_tests::{gpu, repo_root};
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    repo_root().join("tests/corpus")
}

/// The models that have scenes (the hostile originals have none).
fn scene_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus())
        .expect("the corpus directory")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "phong"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_real_model_cross_checks_in_all_four_models() {
    let gpu = gpu();
    let files = scene_files();
    assert!(files.len() >= 8, "only {} corpus models", files.len());
    let mut checked = 0;
    let mut failures = Vec::new();
    for file in &files {
        let sources = phongc::load_sources(std::slice::from_ref(file)).expect("readable");
        let compilation = phongc::compile(sources);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        let program = compilation.program().expect("checked");
        assert_eq!(program.scenes.len(), 4, "{}: four shadings", file.display());
        for scene in &program.scenes {
            let check = phongc_render::cross_check(&gpu, scene, 256, 256)
                .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
            let (l, c) = (&check.levels, &check.coverage);
            println!(
                "{:<28} covered {:>6}  compared {:>6}  coverage mismatch {:>3} (fragile {:>4}, unexplained {})  max {} levels  >1 level {:.4}%  float max {:.3}",
                scene.name,
                c.covered,
                c.same_primitive,
                c.mismatched,
                c.fragile,
                c.unexplained,
                l.max_abs,
                100.0 * l.share_over_one,
                check.float_max_levels,
            );
            for failure in check.failures() {
                failures.push(format!("{}: {failure}", scene.name));
            }
            checked += 1;
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(checked, 4 * files.len());
}

/// `phongc check` of a scene naming `mesh`: its diagnostics.
fn check_with_mesh(dir: &Path, mesh: &str) -> (bool, String) {
    let source = format!(
        "scene s {{\n    light sun {{ direction = (0, 0, -1) }}\n    object o {{ mesh = \"{mesh}\"; material = gold; model = phong }}\n}}\n"
    );
    let compilation = phongc::compile(vec![phongc::Source {
        name: "scene.phong".into(),
        text: source,
        dir: dir.to_path_buf(),
    }]);
    (compilation.has_errors(), compilation.render_diagnostics())
}

fn read(name: &str) -> Vec<u8> {
    std::fs::read(corpus().join(name)).expect("a corpus file")
}

/// Writes `bytes` as `name` into `dir` and checks a scene naming it.
fn hostile(dir: &Path, name: &str, bytes: &[u8]) -> (bool, String) {
    std::fs::write(dir.join(name), bytes).expect("writes the variant");
    check_with_mesh(dir, name)
}

#[test]
fn hostile_variants_of_real_models_get_located_errors() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let spot = read("spot.obj");
    let suzanne = read("suzanne.obj");

    // Files cut off a third, half and two thirds of the way: wherever the cut leaves a
    // broken last line (a face of two corners, an index past the vertices, a vertex of
    // two coordinates), the error names that line; a cut on a line boundary is a file.
    let mut rejected = 0;
    for (name, bytes) in [("spot.obj", &spot), ("suzanne.obj", &suzanne)] {
        for fraction in [3, 2] {
            for numerator in 1..fraction {
                let truncated = &bytes[..bytes.len() * numerator / fraction];
                let last = truncated.iter().filter(|&&b| b == b'\n').count() + 1;
                let (errors, text) = hostile(dir.path(), "truncated.obj", truncated);
                if errors {
                    rejected += 1;
                    let located =
                        text.contains(&format!("line {last}:")) || text.contains("holds no faces");
                    assert!(
                        text.contains("E0022") && located,
                        "{name} cut at {numerator}/{fraction}: {text}"
                    );
                }
            }
        }
    }
    assert!(rejected >= 1, "no cut left a broken line");

    // NaN and infinite coordinates, and one beyond f32, each at its own line.
    for (name, bad) in [("nan.obj", "nan"), ("inf.obj", "inf"), ("huge.obj", "1e39")] {
        let text_in = String::from_utf8_lossy(&suzanne).into_owned();
        let line = text_in
            .lines()
            .position(|l| l.starts_with("v "))
            .expect("a vertex")
            + 1;
        let mut lines: Vec<String> = text_in.lines().map(str::to_string).collect();
        lines[line - 1] = format!("v 0.1 {bad} 0.2");
        let (errors, text) = hostile(dir.path(), name, lines.join("\n").as_bytes());
        assert!(
            errors
                && text.contains("E0022")
                && text.contains(&format!("line {line}:"))
                && text.contains(bad),
            "{name}: {text}"
        );
    }

    // An out-of-range index, a zero index.
    let (errors, text) = hostile(
        dir.path(),
        "range.obj",
        &[&suzanne[..], b"f 1 2 100000\n"].concat(),
    );
    assert!(
        errors && text.contains("v index 100000 refers to none of the 507"),
        "{text}"
    );
    let (errors, text) = hostile(
        dir.path(),
        "zero.obj",
        &[&suzanne[..], b"f 0 1 2\n"].concat(),
    );
    assert!(errors && text.contains("index 0"), "{text}");

    // Missing, empty, binary, and endless files.
    let (errors, text) = check_with_mesh(dir.path(), "absent.obj");
    assert!(
        errors && text.contains("E0021") && text.contains("absent.obj"),
        "{text}"
    );
    let (errors, text) = hostile(dir.path(), "empty.obj", b"");
    assert!(
        errors && text.contains("E0022") && text.contains("no faces"),
        "{text}"
    );
    let mut binary = spot[..4096].to_vec();
    binary.extend_from_slice(&[0, 1, 2, 3, 0xff]);
    let (errors, text) = hostile(dir.path(), "binary.obj", &binary);
    assert!(errors && text.contains("NUL byte"), "{text}");
    let (errors, text) = check_with_mesh(Path::new("/dev"), "zero");
    assert!(errors && text.contains("NUL byte"), "{text}");

    // Real files shipped broken: a NaN vertex colour (an error), and normal indices with
    // no `vn` (a warning at the line: the normals are computed, docs/language.md, "Scenes and the cross-check").
    let (errors, text) = check_with_mesh(&corpus(), "nancolor.obj");
    assert!(
        errors && text.contains("line 7:") && text.contains("`nan` is not finite"),
        "{text}"
    );
    let (errors, text) = check_with_mesh(&corpus(), "catmark_torus_creases0.obj");
    assert!(
        !errors && text.contains("W0003") && text.contains("names a `vn` the file does not have"),
        "{text}"
    );
}

/// The variants that must change nothing: the same triangles (or the same normals).
#[test]
fn harmless_variants_of_real_models_give_the_same_mesh() {
    let load = |bytes: &[u8]| phongc_mesh::parse_obj(bytes).expect("parses").mesh;
    let spot = read("spot.obj");
    let original = load(&spot);
    let crlf: Vec<u8> = String::from_utf8_lossy(&spot)
        .replace('\n', "\r\n")
        .into_bytes();
    assert_eq!(load(&crlf), original, "CRLF");
    assert_eq!(
        load(&[b"\xEF\xBB\xBF", &spot[..]].concat()),
        original,
        "BOM"
    );
    let latin1 = [
        b"# mod\xe8le t\xe9l\xe9charg\xe9\nmtllib /dev/zero\nusemtl cr\xe8me\ng vache\n",
        &spot[..],
    ]
    .concat();
    assert_eq!(
        load(&latin1),
        original,
        "Latin-1 names and an endless mtllib"
    );

    // Spot with and without its texture coordinates: the UV seams crease nothing.
    let without_vt: Vec<u8> = String::from_utf8_lossy(&spot)
        .lines()
        .filter(|l| !l.starts_with("vt "))
        .map(|l| {
            if let Some(face) = l.strip_prefix("f ") {
                let corners: Vec<&str> = face
                    .split_whitespace()
                    .map(|c| c.split('/').next().unwrap_or(c))
                    .collect();
                format!("f {}\n", corners.join(" "))
            } else {
                format!("{l}\n")
            }
        })
        .collect::<String>()
        .into_bytes();
    let plain = load(&without_vt);
    assert!(
        original.vertex_count() > plain.vertex_count(),
        "the seams split vertices"
    );
    assert_eq!(normals_by_position(&original), normals_by_position(&plain));

    // The bunny with a `g` line halfway through its faces: the boundary creases nothing.
    let bunny = read("stanford-bunny.obj");
    let text = String::from_utf8_lossy(&bunny);
    let faces: Vec<usize> = text.match_indices("\nf ").map(|(i, _)| i + 1).collect();
    let half = faces[faces.len() / 2];
    let grouped = [&bunny[..half], b"g second_half\n", &bunny[half..]].concat();
    assert_eq!(load(&grouped), load(&bunny));

    // Suzanne with `vn` removed from every other face: the faces that keep theirs keep
    // them, the others are smoothed per position; nothing is dropped or rejected.
    let suzanne_text = String::from_utf8_lossy(&read("suzanne.obj")).into_owned();
    let mut face = 0;
    let partial: String = suzanne_text
        .lines()
        .map(|l| {
            let Some(corners) = l.strip_prefix("f ") else {
                return format!("{l}\n");
            };
            face += 1;
            if face % 2 == 0 {
                let bare: Vec<&str> = corners
                    .split_whitespace()
                    .map(|c| c.split('/').next().unwrap_or(c))
                    .collect();
                format!("f {}\n", bare.join(" "))
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let full = load(suzanne_text.as_bytes());
    let mixed = load(partial.as_bytes());
    assert_eq!(mixed.triangle_count(), full.triangle_count());
    let explicit: std::collections::HashSet<[u32; 3]> =
        full.normals.iter().map(|n| n.map(f32::to_bits)).collect();
    let kept = mixed
        .normals
        .iter()
        .filter(|n| explicit.contains(&n.map(f32::to_bits)))
        .count();
    assert!(
        kept > 0 && kept < mixed.vertex_count(),
        "{kept} of {} normals are the file's",
        mixed.vertex_count()
    );

    // Polylines and points beside the faces: warned about, not drawn.
    let mut with_lines = read("suzanne.obj");
    with_lines.extend_from_slice(b"l 1 2 3\np 4\n");
    let dir = tempfile::tempdir().expect("a temporary directory");
    let (errors, text) = hostile(dir.path(), "lines.obj", &with_lines);
    assert!(
        !errors && text.contains("W0003") && text.contains("polyline"),
        "{text}"
    );
    assert_eq!(load(&with_lines), load(&read("suzanne.obj")));
}

/// Each position's normals, sorted and deduplicated (one entry per position when smooth).
fn normals_by_position(mesh: &phongc_mesh::MeshData) -> Vec<([u32; 3], [u32; 3])> {
    let mut out: Vec<_> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(p, n)| (p.map(f32::to_bits), n.map(f32::to_bits)))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

#[test]
fn concave_faces_of_a_real_model_stay_inside_their_outline() {
    // wallhole.obj: a wall with a window, its faces 6- and 8-gons, several concave. The
    // triangles of each face must cover exactly its area: a fan over a concave face covers
    // more (the parts outside the notch count twice, once with each sign, at most).
    let text = String::from_utf8_lossy(&read("wallhole.obj"))
        .replace("\r\n", "\n")
        .replace("\\\n", " ");
    let vertices: Vec<[f64; 3]> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|x| x.parse().expect("a number"))
                .collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let mut concave = 0;
    for face in text.lines().filter_map(|l| l.strip_prefix("f ")) {
        let corners: Vec<&str> = face.split_whitespace().collect();
        let mut obj = String::new();
        for c in &corners {
            let i: usize = c
                .split('/')
                .next()
                .and_then(|i| i.parse().ok())
                .expect("an index");
            let [x, y, z] = vertices[i - 1];
            obj += &format!("v {x} {y} {z}\n");
        }
        obj += &format!(
            "f {}\n",
            (1..=corners.len())
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        );
        let mesh = phongc_mesh::parse_obj(obj.as_bytes()).expect("a face").mesh;
        let p = |i: u32| glam::Vec3::from(mesh.positions[i as usize]).as_dvec3();
        let normal: glam::DVec3 = (0..corners.len())
            .map(|i| p(i as u32).cross(p(((i + 1) % corners.len()) as u32)))
            .sum::<glam::DVec3>();
        let polygon_area = normal.length() / 2.0;
        let unit = normal.normalize();
        let (mut signed, mut absolute) = (0.0, 0.0);
        for t in mesh.indices.chunks_exact(3) {
            let a = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).dot(unit) / 2.0;
            signed += a;
            absolute += a.abs();
        }
        let fan_absolute: f64 = (1..corners.len() - 1)
            .map(|k| ((p(k as u32) - p(0)).cross(p(k as u32 + 1) - p(0)).dot(unit) / 2.0).abs())
            .sum();
        concave += usize::from(fan_absolute > polygon_area * (1.0 + 1e-9));
        assert!(
            (signed - polygon_area).abs() <= 1e-6 * polygon_area,
            "{face}"
        );
        assert!(
            (absolute - polygon_area).abs() <= 1e-6 * polygon_area,
            "{face}: a triangle folds over"
        );
    }
    assert!(concave >= 1, "the wall should have a concave face");
}

/// A real model made into a double-sided shell (every face followed by its twin wound the
/// other way on the same vertices, as some exporters write thin chairs and leaves): its
/// smooth normals must not cancel. Drawn one-sided, the twins are culled and the image is
/// the model's own, bit for bit; summed together, the normals would be zero and it black.
#[test]
fn a_double_sided_shell_of_a_real_model_renders_as_the_model() {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let model = String::from_utf8(read("spot.obj")).unwrap();
    let mut shell = String::new();
    for line in model.lines() {
        shell.push_str(line);
        shell.push('\n');
        if let Some(corners) = line.strip_prefix("f ") {
            let reversed: Vec<&str> = corners.split_whitespace().rev().collect();
            shell.push_str(&format!("f {}\n", reversed.join(" ")));
        }
    }
    std::fs::write(dir.path().join("spot.obj"), &model).unwrap();
    std::fs::write(dir.path().join("shell.obj"), &shell).unwrap();
    let scenes = std::fs::read_to_string(corpus().join("spot.phong")).unwrap();
    let render = |mesh: &str, scene: &str| {
        let text = scenes.replace("\"spot.obj\"", &format!("\"{mesh}\""));
        phongc_tests::gpu_image(&gpu, &phongc_tests::scene_in(dir.path(), text, scene), 128)
    };
    for scene in ["spot_gouraud", "spot_phong"] {
        let (original, shelled) = (render("spot.obj", scene), render("shell.obj", scene));
        let lit = |image: &[u8]| {
            image
                .chunks(4)
                .filter(|p| p[..3].iter().any(|&c| c > 8))
                .count()
        };
        assert!(
            lit(&original) > 128 * 128 / 10,
            "{scene}: the model is drawn"
        );
        assert_eq!(
            lit(&shelled),
            lit(&original),
            "{scene}: the shell is as lit as the model"
        );
        assert!(
            shelled == original,
            "{scene}: the shell draws another image than the model"
        );
    }
}

/// A georeferenced model: Spot moved millions of units out in its file and brought back
/// by its `translate`, as survey and city models come. Its positions are kept relative to
/// its first vertex in f64 until its transform is applied, so it draws as Spot at the
/// origin does (within a level of f32 rounding) and cross-checks; read as f32 at 4.2e6,
/// where f32's step is a quarter of a unit, its 1.2-unit body would be rubble.
#[test]
fn a_georeferenced_model_draws_as_the_model_at_the_origin() {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let offset = [4.2e6, -3.1e6, 1.5e6];
    let model = String::from_utf8(read("spot.obj")).unwrap();
    let mut moved = String::new();
    for line in model.lines() {
        match line.strip_prefix("v ") {
            Some(rest) => {
                let p: Vec<f64> = rest
                    .split_whitespace()
                    .map(|c| c.parse().unwrap())
                    .collect();
                moved.push_str(&format!(
                    "v {} {} {}\n",
                    p[0] + offset[0],
                    p[1] + offset[1],
                    p[2] + offset[2]
                ));
            }
            None => {
                moved.push_str(line);
                moved.push('\n');
            }
        }
    }
    std::fs::write(dir.path().join("spot.obj"), &model).unwrap();
    std::fs::write(dir.path().join("far.obj"), &moved).unwrap();
    let (scale, translate) = (0.922146, [0.0, -0.0999892, -0.17525]);
    let far = [0, 1, 2].map(|k| translate[k] - scale * offset[k]);
    let scene = |mesh: &str, t: [f64; 3]| {
        format!(
            "scene s {{\n    ambient = rgb(0.2, 0.2, 0.2)\n    \
             camera {{ eye = (1.51317, 1.26098, 2.52195); target = (0, 0, 0); fov = 42; near = 0.5; far = 10 }}\n    \
             light sun {{ direction = (-1, -1.5, -0.7); color = rgb(0.9, 0.9, 0.9) }}\n    \
             object model {{ mesh = \"{mesh}\"; material = gold; model = phong; scale = {scale}; translate = ({}, {}, {}) }}\n}}\n",
            t[0], t[1], t[2]
        )
    };
    let (near, far) = (
        phongc_tests::scene_in(dir.path(), scene("spot.obj", translate), "s"),
        phongc_tests::scene_in(dir.path(), scene("far.obj", far), "s"),
    );
    let size = 256;
    let (at_origin, far_out) = (
        phongc_tests::gpu_image(&gpu, &near, size),
        phongc_tests::gpu_image(&gpu, &far, size),
    );
    // Where both drew the model (the background is black): a silhouette pixel whose
    // centre is within f32 rounding of an edge may be covered in one and not the other.
    let drawn =
        |image: &[u8]| -> Vec<bool> { image.chunks(4).map(|p| p[..3] != [0, 0, 0]).collect() };
    let (a, b) = (drawn(&at_origin), drawn(&far_out));
    let both: Vec<bool> = a.iter().zip(&b).map(|(a, b)| *a && *b).collect();
    let covered = a.iter().filter(|&&d| d).count();
    let differ = a.iter().zip(&b).filter(|(a, b)| a != b).count();
    assert!(covered > (size * size) as usize / 10, "the model is drawn");
    assert!(
        differ * 1000 <= covered,
        "{differ} of {covered} pixels covered in one image only"
    );
    let c = phongc_image::compare(&far_out, &at_origin, &both);
    println!(
        "far against near: {} compared, max {} levels, {:.4}% over 1, {differ} silhouette pixels differ",
        c.compared,
        c.max_abs,
        100.0 * c.share_over_one
    );
    let failures = phongc_render::judge(&c, covered, None, &phongc_render::Bound::SAME_IMAGE);
    assert!(failures.is_empty(), "{failures:?}");
    let check = phongc_render::cross_check(&gpu, &far, size, size).unwrap();
    assert!(check.failures().is_empty(), "{:?}", check.failures());
}
