//! The OBJ reader on small files written to show one rule each; the real-model corpus is
//! exercised in the workspace tests.

use phongc_mesh::{Element, MeshData, ObjErrorKind, ObjWarningKind, parse_obj};

fn mesh(text: &str) -> MeshData {
    match parse_obj(text.as_bytes()) {
        Ok(file) => file.mesh,
        Err(e) => panic!("{e}\n{text}"),
    }
}

fn error(bytes: &[u8]) -> (Option<u32>, ObjErrorKind) {
    match parse_obj(bytes) {
        Ok(file) => panic!("accepted: {:?}", file.mesh),
        Err(e) => (e.line, e.kind),
    }
}

/// The normal at every vertex, keyed by its position (bits), for comparing meshes whose
/// vertices are split differently.
fn normals_by_position(mesh: &MeshData) -> Vec<([u32; 3], [f32; 3])> {
    let mut out: Vec<_> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(p, n)| (p.map(f32::to_bits), *n))
        .collect();
    out.sort_by_key(|a| a.0);
    out.dedup_by(|a, b| a.0 == b.0 && a.1 == b.1);
    out
}

fn close(a: [f32; 3], b: [f32; 3], tolerance: f32) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() <= tolerance)
}

const SQUARE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

#[test]
fn faces_of_every_corner_form_and_negative_indices() {
    let m = mesh(&format!(
        "{SQUARE}vt 0 0\nvn 0 0 1\nf 1 2 3\nf 1/1 3/1 4/1\nf -4//1 -2//1 -1//1\nf 1/1/1 2/1/1 3/1/1\n"
    ));
    assert_eq!(m.triangle_count(), 4);
    // Only the corners that name a `vn` carry it; the others are smoothed (also +Z here).
    assert!(m.normals.iter().all(|n| close(*n, [0.0, 0.0, 1.0], 1e-7)));
    // v is flipped into image rows.
    assert!(m.uvs.contains(&[0.0, 1.0]));
}

#[test]
fn forward_references_are_allowed_and_checked_at_the_end() {
    let m = mesh("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    assert_eq!(m.triangle_count(), 1);
    assert_eq!(
        error(b"v 0 0 0\nv 1 0 0\n\nf 1 2 3\n"),
        (
            Some(4),
            ObjErrorKind::IndexOutOfRange {
                element: Element::Position,
                index: 3,
                count: 2
            }
        )
    );
}

#[test]
fn located_errors_for_broken_numbers_and_indices() {
    let cases: &[(&[u8], u32, ObjErrorKind)] = &[
        (b"v 0 0 nan\n", 1, ObjErrorKind::NonFinite("nan".into())),
        (b"\nv 0 inf 0\n", 2, ObjErrorKind::NonFinite("inf".into())),
        (b"v 0 0 1e39\n", 1, ObjErrorKind::OutOfRange("1e39".into())),
        (
            b"v 0 0 1e400\n",
            1,
            ObjErrorKind::OutOfRange("1e400".into()),
        ),
        (b"v 0 0 zero\n", 1, ObjErrorKind::NotANumber("zero".into())),
        (
            b"v 0 0\n",
            1,
            ObjErrorKind::WrongCount {
                keyword: "v",
                expected: "x y z [w] or x y z r g b",
                found: 2,
            },
        ),
        (
            b"v 0 0 0 2 0 0\n",
            1,
            ObjErrorKind::ColorOutOfRange("2".into()),
        ),
        (
            b"vn 0 0\n",
            1,
            ObjErrorKind::WrongCount {
                keyword: "vn",
                expected: "x y z",
                found: 2,
            },
        ),
        (
            b"v 0 0 0\nf 0 1 1\n",
            2,
            ObjErrorKind::ZeroIndex(Element::Position),
        ),
        (
            b"v 0 0 0\nf -2 1 1\n",
            2,
            ObjErrorKind::IndexOutOfRange {
                element: Element::Position,
                index: -2,
                count: 1,
            },
        ),
        (b"v 0 0 0\nf 1 1\n", 2, ObjErrorKind::TooFewCorners(2)),
        (
            b"v 0 0 0\nf 1/a 1 1\n",
            2,
            ObjErrorKind::BadCorner("1/a".into()),
        ),
        (
            b"v 0 0 0\nf 1/1/1/1 1 1\n",
            2,
            ObjErrorKind::BadCorner("1/1/1/1".into()),
        ),
        (
            b"s maybe\n",
            1,
            ObjErrorKind::BadSmoothingGroup("maybe".into()),
        ),
        // A NUL before more text is a binary file; NULs after the last line are padding.
        (b"v 0 0 0\n\0\0\0f 1 1 1\n", 2, ObjErrorKind::Binary),
        (
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\0 3\n",
            4,
            ObjErrorKind::Binary,
        ),
    ];
    for (bytes, line, kind) in cases {
        assert_eq!(
            error(bytes),
            (Some(*line), kind.clone()),
            "{}",
            String::from_utf8_lossy(bytes)
        );
    }
    assert_eq!(
        error(b""),
        (
            None,
            ObjErrorKind::NoFaces {
                lines: 0,
                points: 0
            }
        )
    );
    assert_eq!(
        error(b"v 0 0 0\nv 1 0 0\nl 1 2\np 1\np 2\n"),
        (
            None,
            ObjErrorKind::NoFaces {
                lines: 1,
                points: 2
            }
        )
    );
}

#[test]
fn line_ends_bom_continuations_and_comments_do_not_change_the_mesh() {
    let plain = mesh(&format!("{SQUARE}f 1 2 3 4\n"));
    let crlf = mesh(&format!("{SQUARE}f 1 2 3 4\n").replace('\n', "\r\n"));
    let bom = parse_obj(format!("\u{feff}{SQUARE}f 1 2 3 4").as_bytes())
        .expect("a BOM is skipped")
        .mesh;
    let continued = mesh(&format!("{SQUARE}f 1 2 \\\n 3 4 # the last corner\n"));
    assert_eq!(plain, crlf);
    assert_eq!(plain, bom);
    assert_eq!(plain, continued);
}

#[test]
fn bytes_that_are_not_utf8_are_allowed_in_names_and_comments() {
    let mut file =
        b"# caf\xe9\nmtllib m\xe4terial.mtl\no d\xfcse\ng gr\xfcn\nusemtl r\xf6t\n".to_vec();
    file.extend_from_slice(SQUARE.as_bytes());
    file.extend_from_slice(b"f 1 2 3\n");
    let parsed = parse_obj(&file).expect("Latin-1 names are accepted");
    assert_eq!(parsed.mesh.triangle_count(), 1);
    assert!(parsed.warnings.is_empty());
}

/// `read_obj` reads the OBJ file alone: its `mtllib` is for `material = mtl`, read by
/// the checker (docs/language.md, "Scenes and the cross-check", "Real assets"). Reading the file from disk, the libraries named here would
/// fail to open (a missing file, a directory, a path escaping upwards), so a reader that
/// opened them would fail this test.
#[test]
fn mtllib_is_never_opened() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::create_dir(dir.path().join("a_directory.mtl")).unwrap();
    let file = format!(
        "mtllib missing.mtl\nmtllib a_directory.mtl\nmtllib ../../../../nowhere.mtl\n{SQUARE}f 1 2 3\n"
    );
    let path = dir.path().join("m.obj");
    std::fs::write(&path, file).unwrap();
    let read = phongc_mesh::read_obj(&path).expect("the OBJ alone is read");
    assert_eq!(read.mesh.triangle_count(), 1);
    assert!(read.warnings.is_empty(), "{:?}", read.warnings);
    let names: Vec<&str> = read.mtllibs.iter().map(|(_, n)| n.as_str()).collect();
    assert_eq!(
        names,
        ["missing.mtl", "a_directory.mtl", "../../../../nowhere.mtl"]
    );
}

#[test]
fn usemtl_groups_faces_into_parts_in_order_of_first_use() {
    // Faces before any usemtl, then red, blue, red again (a name with a space).
    let file = format!(
        "{SQUARE}f 1 2 3\nusemtl red  paint \nf 1 3 4\nusemtl blue\nf 1 2 4\nf 2 3 4\n\
         usemtl red  paint\nf 4 3 1\n"
    );
    let parsed = parse_obj(file.as_bytes()).expect("parses");
    let parts: Vec<(Option<&str>, u32, std::ops::Range<u32>)> = parsed
        .parts
        .iter()
        .map(|p| (p.material.as_deref(), p.line, p.indices.clone()))
        .collect();
    let line = |n: u32| SQUARE.lines().count() as u32 + n;
    assert_eq!(
        parts,
        [
            (None, line(1), 0..3),
            (Some("red  paint"), line(2), 3..9),
            (Some("blue"), line(4), 9..15),
        ]
    );
    // Each part's triangles are its faces', in file order.
    let position = |i: u32| parsed.mesh.positions[parsed.mesh.indices[i as usize] as usize];
    let corners = |t: u32| [position(3 * t), position(3 * t + 1), position(3 * t + 2)];
    // Corners are positions alone: the mesh's vertices are the `v` lines.
    let p = &parsed.mesh.positions;
    assert_eq!(corners(1), [p[0], p[2], p[3]]);
    assert_eq!(corners(2), [p[3], p[2], p[0]]);
    assert_eq!(corners(3), [p[0], p[1], p[3]]);
}

#[test]
fn polylines_points_and_free_form_are_warned_about_and_not_drawn() {
    let file = format!("{SQUARE}l 1 2\nf 1 2 3\nl 2 3 4\np 1\ncurv 0 1 1 2\nvp 0.5\nzz 1\n");
    let parsed = parse_obj(file.as_bytes()).expect("parses");
    assert_eq!(parsed.mesh.triangle_count(), 1);
    let summary = warning_summary(&parsed);
    assert_eq!(
        summary,
        vec![
            (5, 2, ObjWarningKind::Lines),
            (8, 1, ObjWarningKind::Points),
            (9, 2, ObjWarningKind::FreeForm),
            (11, 1, ObjWarningKind::Unknown("zz".into())),
        ]
    );
}

/// A bumpy height field as OBJ, every vertex shared by up to six triangles.
fn height_field(n: usize, with_uvs: bool, groups_every: Option<usize>) -> String {
    let mut s = String::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
            s += &format!("v {x} {y} {}\n", 0.2 * (5.0 * x).sin() * (3.0 * y).cos());
        }
    }
    let at = |i: usize, j: usize| j * (n + 1) + i + 1;
    let mut faces = 0;
    for j in 0..n {
        for i in 0..n {
            for tri in [
                [at(i, j), at(i + 1, j), at(i + 1, j + 1)],
                [at(i, j), at(i + 1, j + 1), at(i, j + 1)],
            ] {
                if let Some(every) = groups_every
                    && faces % every == 0
                {
                    s += &format!("g part{faces}\n");
                }
                if with_uvs {
                    // A fresh vt per face: every vertex is split at every face, the worst seam.
                    s += "vt 0 0\nvt 1 0\nvt 0 1\n";
                    s += &format!("f {}/-3 {}/-2 {}/-1\n", tri[0], tri[1], tri[2]);
                } else {
                    s += &format!("f {} {} {}\n", tri[0], tri[1], tri[2]);
                }
                faces += 1;
            }
        }
    }
    s
}

#[test]
fn uv_seams_and_groups_do_not_crease_smooth_normals() {
    let plain = mesh(&height_field(8, false, None));
    let seamed = mesh(&height_field(8, true, None));
    let grouped = mesh(&height_field(8, false, Some(7)));
    assert!(
        seamed.vertex_count() > plain.vertex_count(),
        "the seams split vertices"
    );
    assert_eq!(normals_by_position(&plain), normals_by_position(&seamed));
    assert_eq!(normals_by_position(&plain), normals_by_position(&grouped));
    // One normal per position: nothing is creased.
    assert_eq!(normals_by_position(&seamed).len(), 81);
}

#[test]
fn angle_weighting_makes_normals_independent_of_how_a_face_is_split() {
    // Three faces of a cube meeting at the corner (1, 1, 1): once as quads, once with the
    // top quad split into two triangles, and once with it split into four (a fan around
    // its centre). Area or count weighting would tilt the corner's normal; angle
    // weighting gives (1, 1, 1)/√3 each time.
    let v = "v 0 1 1\nv 1 1 1\nv 1 0 1\nv 0 0 1\nv 1 1 0\nv 1 0 0\nv 0 1 0\nv 0.5 1 0.5\n";
    let corner = |m: &MeshData| {
        let i = (0..m.vertex_count())
            .position(|i| m.object_position(i) == [1.0, 1.0, 1.0])
            .expect("corner");
        m.normals[i]
    };
    let quads = mesh(&format!("{v}f 4 3 2 1\nf 3 6 5 2\nf 1 2 5 7\n"));
    let split = mesh(&format!("{v}f 4 3 2 1\nf 3 6 5 2\nf 1 2 5\nf 1 5 7\n"));
    let fan = mesh(&format!(
        "{v}f 4 3 2 1\nf 3 6 5 2\nf 8 1 2\nf 8 2 5\nf 8 5 7\nf 8 7 1\n"
    ));
    let expected = [1.0 / 3f32.sqrt(); 3];
    for m in [&quads, &split, &fan] {
        assert!(close(corner(m), expected, 1e-6), "{:?}", corner(m));
    }
}

#[test]
fn smoothing_off_gives_face_normals_and_groups_smooth_separately() {
    // Two faces folded at a right angle along the edge x = 1.
    let v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 -1\nv 1 1 -1\n";
    let smooth = mesh(&format!("{v}f 1 2 3 4\nf 2 5 6 3\n"));
    let faceted = mesh(&format!("{v}s off\nf 1 2 3 4\nf 2 5 6 3\n"));
    let separate = mesh(&format!("{v}s 1\nf 1 2 3 4\ns 2\nf 2 5 6 3\n"));
    let on_edge = |m: &MeshData| {
        let mut n: Vec<[f32; 3]> = m
            .positions
            .iter()
            .zip(&m.normals)
            .filter(|(p, _)| **p == [1.0, 0.0, 0.0])
            .map(|(_, n)| *n)
            .collect();
        n.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
        n
    };
    let h = 1.0 / 2f32.sqrt();
    assert_eq!(on_edge(&smooth).len(), 1);
    assert!(close(on_edge(&smooth)[0], [h, 0.0, h], 1e-6));
    assert_eq!(on_edge(&faceted), vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]);
    assert_eq!(on_edge(&separate), vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]);
}

#[test]
fn partial_normals_and_colours_are_kept_where_given() {
    let m = mesh("v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nvn 1 0 0\nf 1//1 2 3\n");
    assert_eq!(m.triangle_count(), 1);
    let at = |p: [f32; 3]| m.positions.iter().position(|q| *q == p).expect("vertex");
    assert_eq!(m.normals[at([0.0, 0.0, 0.0])], [1.0, 0.0, 0.0]);
    assert_eq!(m.normals[at([1.0, 0.0, 0.0])], [0.0, 0.0, 1.0]);
    assert_eq!(m.colors[at([0.0, 0.0, 0.0])], [1.0, 0.0, 0.0]);
    assert_eq!(m.colors[at([1.0, 0.0, 0.0])], [1.0, 1.0, 1.0]);
    assert_eq!(m.colors[at([0.0, 1.0, 0.0])], [0.0, 0.0, 1.0]);
}

#[test]
fn a_concave_ring_is_not_filled() {
    // A 66-gon: an outer and an inner circle joined by a bridge, the hole at the origin.
    let mut s = String::new();
    for (radius, order) in [(2.0, false), (1.0, true)] {
        let mut angles: Vec<usize> = (0..33).collect();
        if order {
            angles.reverse();
        }
        for i in angles {
            let a = std::f64::consts::TAU * i as f64 / 32.0;
            s += &format!("v {} {} 0\n", radius * a.cos(), radius * a.sin());
        }
    }
    s += "f";
    for i in 1..=66 {
        s += &format!(" {i}");
    }
    s += "\n";
    let m = mesh(&s);
    assert_eq!(m.triangle_count(), 64);
    let area: f64 = m
        .indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| m.positions[t[k] as usize].map(f64::from));
            0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
        })
        .sum();
    let annulus = 0.5 * 32.0 * (std::f64::consts::TAU / 32.0).sin() * (4.0 - 1.0);
    assert!((area - annulus).abs() < 1e-5, "{area} vs {annulus}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
    /// Any bytes give a mesh or an error, never a panic; a mesh has only in-range indices
    /// and finite numbers.
    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(proptest::sample::select(b"vtnfsl0123456789 /-.e\n#\\".to_vec()), 0..400)) {
        if let Ok(file) = parse_obj(&bytes) {
            let m = file.mesh;
            proptest::prop_assert!(m.indices.iter().all(|&i| (i as usize) < m.vertex_count()));
            proptest::prop_assert!(m.positions.iter().flatten().all(|c| c.is_finite()));
            proptest::prop_assert!(m.normals.iter().flatten().all(|c| c.is_finite()));
        }
    }
}

/// docs/language.md, "Scenes and the cross-check": a face that names a `vt` or `vn` the file does not have loses it with a
/// warning at the face's line, and its normal is computed, as other readers do.
#[test]
fn a_face_naming_missing_vt_or_vn_loses_it_with_a_warning() {
    let triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (face, element) in [
        ("f 1//4 2//4 3//4", Element::Normal),
        ("f 1//-1 2//-1 3//-1", Element::Normal),
        ("f 1/2 2/2 3/2", Element::TextureCoordinate),
    ] {
        let file = format!("{triangle}# a comment\n{face}\n");
        let parsed = parse_obj(file.as_bytes()).unwrap_or_else(|e| panic!("{face}: {e}"));
        let summary = warning_summary(&parsed);
        assert_eq!(
            summary,
            [(5, 3, ObjWarningKind::MissingData(element))],
            "{face}"
        );
        let mesh = parsed.mesh;
        assert_eq!(mesh.triangle_count(), 1);
        // Counter-clockwise in XY: the computed normal is +Z at every corner.
        for n in &mesh.normals {
            assert!(
                (n[2] - 1.0).abs() < 1e-6 && n[0].abs() < 1e-6,
                "{face}: {n:?}"
            );
        }
    }
    // A position past the file's is still an error.
    assert!(parse_obj(format!("{triangle}f 1 2 4\n").as_bytes()).is_err());
}

/// A face over the corner limit is reported with its own count of corners.
#[test]
fn a_face_over_the_corner_limit_says_how_many_corners_it_has() {
    let mut file = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
    for i in 0..20_000 {
        file += &format!(" {}", i % 3 + 1);
    }
    file.push('\n');
    let error = parse_obj(file.as_bytes()).expect_err("over the limit");
    assert_eq!(
        (error.line, &error.kind),
        (Some(4), &ObjErrorKind::TooManyCorners(20_000))
    );
    assert!(
        error.to_string().contains("a face with 20000 corners"),
        "{error}"
    );
}

/// Vertex coordinates beyond the scene bound (1e9) are errors at their line, where before
/// anything up to f32's range passed and the two renderers then disagreed; a
/// georeferenced model at 4.2e6 still reads.
#[test]
fn vertex_coordinates_are_bounded_as_scene_coordinates_are() {
    for far in ["1e20", "-3.4e38", "1.5e9"] {
        let file = format!("v 0 0 0\nv 1 0 0\nv 0 {far} 0\nf 1 2 3\n");
        let error = parse_obj(file.as_bytes()).expect_err(far);
        assert_eq!(
            (error.line, &error.kind),
            (Some(3), &ObjErrorKind::CoordinateOutOfRange(far.into()))
        );
    }
    let geo = "v 4200000 0 0\nv 4200001 0 0\nv 4200000 1 0\nf 1 2 3\n";
    assert!(parse_obj(geo.as_bytes()).is_ok());
}

/// Each warning as (first line, count, kind).
fn warning_summary(parsed: &phongc_mesh::ObjFile) -> Vec<(u32, usize, ObjWarningKind)> {
    parsed
        .warnings
        .iter()
        .map(|w| (w.line, w.count, w.kind.clone()))
        .collect()
}

#[test]
fn a_double_sided_shell_keeps_a_normal_for_each_side() {
    // A square and its twin wound the other way on the same vertices, as some exporters
    // write thin chairs and leaves: smoothing them together would sum to zero.
    let file = format!("{SQUARE}f 1 2 3 4\nf 4 3 2 1\n");
    let parsed = parse_obj(file.as_bytes()).expect("parses");
    let mesh = &parsed.mesh;
    assert_eq!(mesh.triangle_count(), 4);
    for (t, triangle) in mesh.indices.chunks(3).enumerate() {
        let expected = if t < 2 { 1.0 } else { -1.0 };
        for &i in triangle {
            assert_eq!(
                mesh.normals[i as usize],
                [0.0, 0.0, expected],
                "triangle {t}"
            );
        }
    }
    // A smoothed corner of faces at right angles is still one vertex with one normal.
    let corner = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n";
    let parsed = parse_obj(corner.as_bytes()).expect("parses");
    assert_eq!(parsed.mesh.vertex_count(), 4);
}

/// ZBrush ends an OBJ with NUL bytes after its last line (Lee Perry-Smith's head, in the
/// corpus, ends `\r\n\r\n\0`): the file is read, with a warning at the padding's line.
#[test]
fn nul_padding_after_the_last_line_is_read_with_a_warning() {
    let file = parse_obj(b"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n\r\n\0\0").expect("read");
    assert_eq!(file.mesh.indices.len(), 3);
    let padding: Vec<_> = file
        .warnings
        .iter()
        .filter(|w| w.kind == phongc_mesh::ObjWarningKind::NulPadding)
        .collect();
    assert_eq!(padding.len(), 1, "{:?}", file.warnings);
    assert_eq!(padding[0].line, 6);
    assert!(padding[0].to_string().contains("ZBrush"), "{}", padding[0]);
}
