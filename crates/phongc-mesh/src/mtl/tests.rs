use super::*;

fn parse(text: &str) -> MtlFile {
    parse_mtl(text.as_bytes()).unwrap_or_else(|e| panic!("{e}"))
}

fn error(text: &str) -> MtlError {
    parse_mtl(text.as_bytes()).expect_err("an error")
}

#[test]
fn every_colour_and_scalar_of_a_blender_material_is_read() {
    let file = parse(
        "# Blender MTL File: 'None'\n\
         newmtl Material\n\
         Ns 323.999994\n\
         Ka 1.000000 1.000000 1.000000\n\
         Kd 0.800000 0.800000 0.800000\n\
         Ks 0.500000 0.500000 0.500000\n\
         Ke 0.0 0.1 0.2\n\
         Ni 1.450000\n\
         d 0.5\n\
         illum 2\n",
    );
    let m = &file.materials[0];
    assert_eq!(m.name, "Material");
    assert_eq!(m.line, 2);
    assert_eq!(m.shininess, Some(323.999994));
    assert_eq!(m.ambient, Some([1.0; 3]));
    assert_eq!(m.diffuse, Some([0.8; 3]));
    assert_eq!(m.specular, Some([0.5; 3]));
    assert_eq!(m.emissive, Some([0.0, 0.1, 0.2]));
    assert_eq!(m.dissolve, Some((0.5, 9)));
    assert_eq!(m.illum, Some((2, 10)));
    assert!(file.warnings.is_empty(), "{:?}", file.warnings);
}

#[test]
fn names_keep_their_spaces_and_lose_surrounding_whitespace() {
    let file = parse("newmtl\ta-super-duper-material\t\t\nnewmtl  two words \nKd 1\n");
    let names: Vec<&str> = file.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["a-super-duper-material", "two words"]);
    // `Kd r` alone is grey.
    assert_eq!(file.materials[1].diffuse, Some([1.0; 3]));
}

#[test]
fn options_are_split_off_file_names_before_and_after_them() {
    let file = parse(
        "newmtl m\n\
         map_Ka -clamp on ambient.jpg\n\
         map_Kd -o 0.1 diffuse.jpg\n\
         map_Ks -s 0.1 0.2 specular 01.jpg\n\
         map_Ns -t 0.1 0.2 0.3 -mm 0 1 highlight.jpg\n\
         bump -bm 2 bump 01.png\n\
         map_bump -imfchan r bumpmap2.jpg -bm 1.5\n\
         norm -type sphere -blendu off normal map.png\n\
         map_d -name.png\n",
    );
    let maps = &file.materials[0].maps;
    let files: Vec<&str> = maps.iter().map(|m| m.file.as_str()).collect();
    assert_eq!(
        files,
        [
            "ambient.jpg",
            "diffuse.jpg",
            "specular 01.jpg",
            "highlight.jpg",
            "bump 01.png",
            "bumpmap2.jpg",
            "normal map.png",
            "-name.png"
        ]
    );
    assert!(maps[0].options.clamp);
    assert_eq!(maps[1].options.offset, [0.1, 0.0, 0.0]);
    assert_eq!(maps[2].options.scale, [0.1, 0.2, 1.0]);
    assert_eq!(maps[3].options.ignored, ["-t", "-mm"]);
    assert_eq!(maps[4].options.bump_multiplier, Some(2.0));
    assert_eq!(maps[5].options.bump_multiplier, Some(1.5));
    assert_eq!(maps[5].options.channel, Some(MapChannel::Red));
    assert!(maps[5].options.ignored.is_empty());
    assert_eq!(maps[4].options.channel, None);
    assert_eq!(maps[5].kind, MapKind::Bump);
    assert_eq!(maps[6].kind, MapKind::Normal);
    assert_eq!(maps[6].options.ignored, ["-type", "-blendu"]);
}

#[test]
fn tr_and_d_are_both_kept_for_the_checker_to_decide() {
    let file = parse("newmtl a\nd 0.75\nTr 0.5\nnewmtl b\nTr 0.5\nd 0.75\n");
    for m in &file.materials {
        assert_eq!(m.dissolve.map(|d| d.0), Some(0.75));
        assert_eq!(m.transparency.map(|t| t.0), Some(0.5));
    }
}

#[test]
fn what_is_malformed_is_an_error_at_its_line() {
    let cases: &[(&str, u32, MtlErrorKind)] = &[
        (
            "newmtl m\nKd 1 x 0\n",
            2,
            MtlErrorKind::NotANumber("x".into()),
        ),
        (
            "newmtl m\nKd nan 0 0\n",
            2,
            MtlErrorKind::NonFinite("nan".into()),
        ),
        (
            "newmtl m\nKd 1 0\n",
            2,
            MtlErrorKind::WrongCount {
                keyword: "Kd".into(),
                expected: "r g b (or r alone)",
                found: 2,
            },
        ),
        ("Kd 1 1 1\n", 1, MtlErrorKind::OutsideMaterial("Kd".into())),
        (
            "newmtl m\nmap_Kd -clamp on\n",
            2,
            MtlErrorKind::NoFile("map_Kd".into()),
        ),
        (
            "newmtl m\nmap_Kd\n",
            2,
            MtlErrorKind::NoFile("map_Kd".into()),
        ),
        (
            "newmtl m\n\nmap_Kd -bm\n",
            3,
            MtlErrorKind::OptionValue {
                option: "-bm".into(),
                expected: "a number",
            },
        ),
        (
            "newmtl m\nmap_Kd -clamp maybe a.png\n",
            2,
            MtlErrorKind::OptionValue {
                option: "-clamp".into(),
                expected: "`on` or `off`",
            },
        ),
        (
            "newmtl m\nillum 2.5\n",
            2,
            MtlErrorKind::BadIllum("2.5".into()),
        ),
        ("newmtl m\nKd 1 1 1\0\n", 2, MtlErrorKind::Binary),
    ];
    for (text, line, kind) in cases {
        let e = error(text);
        assert_eq!((e.line, &e.kind), (Some(*line), kind), "{text:?}");
    }
}

#[test]
fn unknown_statements_and_other_colour_forms_are_warnings_counted_once() {
    let file = parse(
        "newmtl m\nKt 0.1 0.2 0.3\nKt 1 1 1\nKa spectral ident.rfl 1\nPr 0.5\nnewmtl m\nKd 1 1 1\n",
    );
    let kinds: Vec<(&MtlWarningKind, u32, u32)> = file
        .warnings
        .iter()
        .map(|w| (&w.kind, w.line, w.count))
        .collect();
    assert_eq!(
        kinds,
        [
            (&MtlWarningKind::Unknown("Kt".into()), 2, 2),
            (&MtlWarningKind::ColorForm("Ka".into()), 4, 1),
            (&MtlWarningKind::Unknown("Pr".into()), 5, 1),
            (&MtlWarningKind::Redefined("m".into()), 6, 1),
        ]
    );
    // The second `m` replaced the first.
    assert_eq!(file.materials.len(), 1);
    assert_eq!(file.materials[0].diffuse, Some([1.0; 3]));
    assert_eq!(file.materials[0].ambient, None);
}

#[test]
fn a_huge_or_endless_file_is_refused_while_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.mtl");
    let mut text = b"newmtl m\nKd 1 1 1\n".to_vec();
    text.resize(MAX_MTL_BYTES as usize + 2, b'#');
    std::fs::write(&path, &text).unwrap();
    assert_eq!(read_mtl(&path).unwrap_err().kind, MtlErrorKind::TooLarge);
    #[cfg(unix)]
    assert_eq!(
        read_mtl(Path::new("/dev/zero")).unwrap_err().kind,
        MtlErrorKind::Binary
    );
    let missing = read_mtl(&dir.path().join("none.mtl")).unwrap_err();
    assert!(matches!(missing.kind, MtlErrorKind::Read(_)), "{missing}");
}

/// Blender writes `newmtl ` with no name for a material it has none for (assimp keeps such
/// a file, `empty_mat.mtl`, in the corpus): a material named "", not an error.
#[test]
fn newmtl_with_no_name_is_a_material_named_nothing() {
    let file = parse_mtl(b"newmtl \nKd 0.8 0.8 0.8\nnewmtl red\nKd 1 0 0\n").expect("read");
    assert_eq!(file.materials.len(), 2);
    assert_eq!(file.material("").map(|m| m.line), Some(1));
    assert!(file.warnings.is_empty(), "{:?}", file.warnings);
}

/// ZBrush's `map_normal` is read as `norm`, with a warning that says so; NUL padding after
/// the last line is read, with a warning.
#[test]
fn zbrush_map_normal_and_nul_padding_are_read_with_warnings() {
    let file = parse_mtl(b"newmtl m\nmap_normal n.jpg\n\0\0").expect("read");
    let maps = &file.materials[0].maps;
    assert_eq!(maps.len(), 1);
    assert_eq!(maps[0].kind, MapKind::Normal);
    assert_eq!(maps[0].statement, "map_normal");
    let said: Vec<String> = file.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(said.len(), 2, "{said:?}");
    assert!(
        said[0].contains("line 2") && said[0].contains("read as `norm`"),
        "{said:?}"
    );
    assert!(
        said[1].contains("line 3") && said[1].contains("NUL"),
        "{said:?}"
    );
}
