//! One test per diagnostic code: the code, the exact primary span and, where there is one,
//! the help line; and recovery (several errors in one file are all reported).

use phongc::{Code, compile_str};
use phongc_tests::marked;

/// The diagnostics of the user's file (file id 1; 0 is the built-in library).
fn diagnostics(text: &str) -> Vec<phongc::Diagnostic> {
    compile_str("test.phong", text).diagnostics
}

/// Asserts that `source` (with the expected span marked `⟦…⟧`) gives exactly one
/// diagnostic, of `code`, at that span, with a help line containing `help`.
fn expect(code: Code, source: &str, help: Option<&str>) {
    let (text, span) = marked(source);
    let found = diagnostics(&text);
    assert_eq!(
        found.len(),
        1,
        "expected one {code:?} for {text:?}, found {found:#?}"
    );
    let d = &found[0];
    assert_eq!(d.code, code, "{d:#?}");
    assert_eq!(d.primary.span.file, 1, "{d:#?}");
    assert_eq!(
        d.primary.span.range(),
        span.clone(),
        "span {:?} is {:?}, expected {:?}",
        d.primary.span.range(),
        &text[d.primary.span.range()],
        &text[span]
    );
    if let Some(help) = help {
        let actual = d.help.as_deref().unwrap_or("");
        assert!(actual.contains(help), "help {actual:?} lacks {help:?}");
    }
}

/// Asserts that `source` (its span marked `⟦…⟧`) gives exactly one diagnostic, of
/// `code`, at that span, whose message contains `says`.
fn expect_saying(code: Code, source: &str, says: &str) {
    let (text, span) = marked(source);
    let found = diagnostics(&text);
    assert!(
        found.len() == 1
            && found[0].code == code
            && found[0].primary.span.range() == span
            && found[0].message.contains(says),
        "expected one {code:?} saying {says:?} for {text:?}, found {found:#?}"
    );
}

macro_rules! code_tests {
    ($( $test:ident: $code:ident, $source:expr, $help:expr; )*) => {
        $( #[test] fn $test() { expect(Code::$code, $source, $help); } )*

        /// Every code the compiler has is exercised above.
        #[test]
        fn every_code_has_a_test() {
            let tested = [$(Code::$code),*];
            for code in Code::ALL {
                assert!(tested.contains(code), "no test for {}", code.as_str());
            }
        }
    };
}

code_tests! {
    e0001_unexpected_character: UnexpectedCharacter,
        "material m { diffuse = rgb(1, 0, 0) ⟦$⟧ }", None;
    e0002_unterminated_comment: Unterminated,
        "material m { ⟦/*⟧ never closed }", Some("`*/`");
    e0003_number_out_of_range: InvalidNumber,
        "material m { shininess = ⟦1e400⟧ }", None;
    e0004_missing_equals: Syntax,
        "material m { diffuse ⟦rgb⟧(1, 0, 0) }", None;
    e0005_unknown_property: UnknownProperty,
        "material m { ⟦difuse⟧ = rgb(1, 0, 0) }", Some("did you mean `diffuse`?");
    e0006_vector_for_a_colour: TypeMismatch,
        "material m { ambient = ⟦(0.2, 0.2, 0.2)⟧ }", Some("rgb(0.2, 0.2, 0.2)");
    e0007_missing_model: MissingProperty,
        "shader ⟦s⟧ { material = ruby }", Some("model = phong");
    e0008_duplicate_property: DuplicateProperty,
        "material m { shininess = 1\n ⟦shininess⟧ = 2 }", None;
    e0009_duplicate_definition: DuplicateDefinition,
        "material m { }\nmaterial ⟦m⟧ { }", None;
    e0010_unknown_material: UnknownName,
        "shader s { material = ⟦rubyy⟧; model = phong }", Some("did you mean `ruby`?");
    e0011_inheritance_cycle: InheritanceCycle,
        "material a : b { }\nmaterial b : ⟦a⟧ { }", None;
    e0012_negative_shininess: OutOfRange,
        "material m { shininess = ⟦-1⟧ }", None;
    e0013_position_and_direction: ConflictingProperties,
        "scene s { light l { direction = (0, 0, -1); ⟦position⟧ = (0, 0, 1) } }", None;
    e0014_nine_lights: TooManyLights,
        "shader s { model = phong; lights = [point, point, point, point, point, point, point, point, ⟦point⟧] }", None;
    e0014_baked_lights_past_eight_in_a_scene: TooManyLights,
        "scene s { light a { direction = (0, -1, 0) }\n light b { direction = (0, -1, 0) }\n light c { direction = (0, -1, 0) }\n light d { direction = (0, -1, 0) }\n light e { direction = (0, -1, 0) }\n light f { direction = (0, -1, 0) }\n light g { direction = (0, -1, 0) }\n light h { direction = (0, -1, 0) }\n ⟦light i { direction = (0, -1, 0) }⟧\n object o { mesh = cube; material = jade; lights = baked } }", Some("lights = dynamic");
    e0012_a_range_out_of_range: OutOfRange,
        "scene s { light l { position = (0, 1, 0); range = ⟦-2⟧ } }", None;
    e0013_a_range_on_a_directional_light: ConflictingProperties,
        "scene s { light l { direction = (0, -1, 0); ⟦range⟧ = 5 } }", None;
    e0016_dynamic_misspelt: UnknownOption,
        "shader s { model = phong; lights = ⟦dinamic⟧ }", Some("did you mean `dynamic`?");
    e0015_division_by_zero: ArithmeticError,
        "material m { shininess = 1 / ⟦0⟧ }", None;
    e0016_unknown_model: UnknownOption,
        "shader s { model = ⟦blin⟧ }", Some("did you mean `blinn`?");
    e0017_unknown_block: UnknownBlock,
        "⟦materail⟧ m { }", Some("did you mean `material`?");
    e0018_unknown_constructor: UnknownFunction,
        "material m { diffuse = ⟦rbg⟧(1, 0, 0) }", Some("did you mean `rgb`?");
    e0019_wrong_argument_count: WrongArgumentCount,
        "material m { diffuse = ⟦rgb(1, 0)⟧ }", None;
    e0020_name_too_long: LimitExceeded,
        &format!("material ⟦{}⟧ {{ }}", "n".repeat(257)), None;
    e0021_missing_texture_file: MissingFile,
        "material m { diffuse = 0.5 * texture(⟦\"no_such.png\"⟧) }", Some("texture paths are relative to the `.phong` file that names them");
    e0021_missing_mesh_file: MissingFile,
        "scene s { object o { mesh = ⟦\"data/no_such.obj\"⟧; material = ruby } }", Some("mesh paths are relative");
    e0022_mesh_index_out_of_range: MalformedMesh,
        "scene s { object o { mesh = ⟦\"data/out_of_range.obj\"⟧; material = ruby } }", Some("indices count from 1");
    e0023_missing_material_library: MalformedMaterialLibrary,
        "scene s { object o { mesh = ⟦\"data/missing_library.obj\"⟧; material = mtl } }", Some("relative to the OBJ file");
    w0005_illum_past_the_ten_models: MaterialLibraryNotApplied,
        "scene s { light l { direction = (0, 0, -1) }\n object o { mesh = ⟦\"data/illum_11.obj\"⟧; material = mtl } }", None;
    w0003_polyline_in_mesh: IgnoredMeshElements,
        "scene s { object o { mesh = ⟦\"data/with_polyline.obj\"⟧; material = ruby } }", Some("faces (`f`) only");
    w0001_shininess_above_opengl_range: ShininessAboveRange,
        "material m { shininess = ⟦3200⟧ }", Some("did you mean 0.25 × 128 = 32?");
    w0002_lights_on_unlit: NoEffect,
        "shader s { model = unlit; ⟦lights⟧ = [point] }", Some("remove `lights`");
    w0004_fov_in_radians: Suspicious,
        "scene s { camera { fov = ⟦0.785⟧ } }", Some("fov = 45.0");
    w0004_lit_shader_without_lights: Suspicious,
        "shader ⟦s⟧ { material = ruby; model = phong }", Some("or use `model = unlit`");
    w0004_texture_on_a_mesh_without_uvs: Suspicious,
        "material m : white_plastic { diffuse = texture(\"../shaders/scenes/bands.png\") }\n\
         scene s { light l { direction = (0, 0, -1) }\n object o { ⟦mesh⟧ = \"data/no_uvs.obj\"; material = m } }",
        Some("export the mesh with UVs");
    w0004_an_object_beyond_the_far_plane: Suspicious,
        "scene s { object ⟦box⟧ { mesh = cube; material = ruby; translate = (0, 0, -200) } }",
        Some("set the camera's `far` above 204.7");
    w0004_black_material: Suspicious,
        "material m { shininess = 10 }\nshader s { material = ⟦m⟧; model = unlit }", Some("set its `diffuse`");
}

#[test]
fn three_errors_in_one_file_give_three_diagnostics() {
    let text = "material a { difuse = rgb(1, 0, 0) }\n\
                material b { shininess = -2 }\n\
                shader s { material = a; model = gourad }\n";
    let found = diagnostics(text);
    let codes: Vec<Code> = found.iter().map(|d| d.code).collect();
    // The typo leaves `a` without a colour, so its use also warns that it is black.
    assert_eq!(
        codes,
        [
            Code::UnknownProperty,
            Code::OutOfRange,
            Code::Suspicious,
            Code::UnknownOption
        ]
    );
    assert_eq!(
        found
            .iter()
            .filter(|d| d.severity() == phongc::Severity::Error)
            .count(),
        3
    );
}

#[test]
fn syntax_errors_do_not_hide_later_checking_errors() {
    let text = "material a { diffuse = }\nmaterial b { shininess = -1 }\n";
    let codes: Vec<Code> = diagnostics(text).iter().map(|d| d.code).collect();
    assert_eq!(codes, [Code::Syntax, Code::OutOfRange]);
}

#[test]
fn an_unknown_material_does_not_cascade() {
    // The shader refers to a material whose parent is unknown: one error, at the parent.
    let text = "material a : nowhere { }\nshader s { material = a; model = phong }\n";
    let codes: Vec<Code> = diagnostics(text).iter().map(|d| d.code).collect();
    assert_eq!(codes, [Code::UnknownName]);
}

#[test]
fn rendered_diagnostics_name_file_line_column_code_and_help() {
    let compilation = compile_str("demo.phong", "material m {\n  difuse = rgb(1, 0, 0)\n}\n");
    let rendered = compilation.render_diagnostics();
    assert!(rendered.contains("error[E0005]"), "{rendered}");
    assert!(rendered.contains("demo.phong:2:3"), "{rendered}");
    assert!(
        rendered.contains("help: did you mean `diffuse`?"),
        "{rendered}"
    );
}

#[test]
fn the_spec_example_compiles_without_diagnostics() {
    let text =
        std::fs::read_to_string(phongc_tests::repo_root().join("tests/data/spec_example.phong"))
            .expect("tests/data/spec_example.phong");
    let compilation = compile_str("spec_example.phong", &text);
    assert!(
        compilation.diagnostics.is_empty(),
        "{}",
        compilation.render_diagnostics()
    );
    let names: Vec<String> = compilation
        .shaders()
        .unwrap()
        .iter()
        .map(|s| s.name().to_string())
        .collect();
    assert_eq!(names, ["ruby_blinn", "any_gouraud", "demo.ball"]);
}

#[test]
fn every_limit_is_a_diagnostic_at_its_place() {
    use phongc::limits::{
        MAX_IDENTIFIER_BYTES, MAX_INHERITANCE_DEPTH, MAX_NESTING, MAX_SOURCE_BYTES,
    };
    let limit_errors = |text: &str| -> Vec<std::ops::Range<usize>> {
        diagnostics(text)
            .iter()
            .filter(|d| d.code == Code::LimitExceeded)
            .map(|d| d.primary.span.range())
            .collect()
    };
    // Names: exactly at the limit is fine, one byte more is not.
    let at = "n".repeat(MAX_IDENTIFIER_BYTES);
    assert!(limit_errors(&format!("material {at} {{ }}")).is_empty());
    let errors = limit_errors(&format!("material {at}n {{ }}"));
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0], 9..9 + MAX_IDENTIFIER_BYTES + 1);
    // Nesting of parentheses.
    let nested = |depth: usize| {
        format!(
            "material m {{ shininess = {}1{} }}",
            "(".repeat(depth),
            ")".repeat(depth)
        )
    };
    assert!(limit_errors(&nested(MAX_NESTING - 2)).is_empty());
    assert_eq!(limit_errors(&nested(MAX_NESTING + 1)).len(), 1);
    // Inheritance depth: a chain of exactly the limit is fine, one more material is not.
    let chain = |n: usize| {
        let mut text = String::from("material m0 { }\n");
        for i in 1..=n {
            text += &format!("material m{i} : m{} {{ }}\n", i - 1);
        }
        text
    };
    assert!(limit_errors(&chain(MAX_INHERITANCE_DEPTH - 1)).is_empty());
    let text = chain(MAX_INHERITANCE_DEPTH);
    let errors = limit_errors(&text);
    assert_eq!(errors.len(), 1, "one error for the whole chain");
    assert_eq!(
        &text[errors[0].clone()],
        format!("m{}", MAX_INHERITANCE_DEPTH - 1)
    );
    // File size.
    let big = " ".repeat(MAX_SOURCE_BYTES + 1);
    let errors = limit_errors(&big);
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0], 0..0);
}

/// Scales and positions are bounded where the shaders' degenerate-vector rule would
/// otherwise make lights vanish (phongc-lower's `guards`): the bounds themselves pass,
/// just beyond them is an error at the value.
#[test]
fn scales_and_coordinates_outside_the_shaders_range_are_errors_at_the_value() {
    let scene = |object: &str, light: &str, camera: &str| {
        format!(
            "scene s {{ camera {{ {camera} }}\n light l {{ {light} }}\n\
             object o {{ mesh = cube; material = ruby; {object} }} }}"
        )
    };
    let fine = scene(
        "scale = (1e-6, 1e6, -1e6); translate = (1e9, -1e9, 0)",
        "position = (0, 1e9, 0)",
        "eye = (0, 0, 1e9)",
    );
    // The bounds pass; the object, 1e9 away, is out of the camera's view, and only that
    // is said (W0004).
    let found = diagnostics(&fine);
    assert!(
        found.len() == 1 && found[0].message.contains("not in the camera's view"),
        "{found:#?}"
    );
    for (object, light, camera, bad) in [
        ("scale = 1e-7", "direction = (0, 0, -1)", "", "1e-7"),
        (
            "scale = (1, 2e6, 1)",
            "direction = (0, 0, -1)",
            "",
            "(1, 2e6, 1)",
        ),
        (
            "translate = (2e9, 0, 0)",
            "direction = (0, 0, -1)",
            "",
            "(2e9, 0, 0)",
        ),
        ("", "position = (0, -1e10, 0)", "", "(0, -1e10, 0)"),
        (
            "",
            "direction = (0, 0, -1)",
            "target = (0, 0, 3e9)",
            "(0, 0, 3e9)",
        ),
    ] {
        let text = scene(object, light, camera);
        let found = diagnostics(&text);
        assert_eq!(found.len(), 1, "{text}: {found:#?}");
        assert_eq!(found[0].code, Code::OutOfRange);
        assert_eq!(&text[found[0].primary.span.range()], bad, "{text}");
        assert!(found[0].help.as_deref().unwrap_or("").contains("1e19"));
    }
}

/// A file named twice, or named and also inside a directory given, is read once, so its
/// definitions are not each other's duplicates.
#[test]
fn a_file_given_twice_is_read_once() {
    let data = phongc_tests::repo_root().join("tests/data");
    let file = data.join("spec_example.phong");
    let files = phongc::phong_files(&[file.clone(), file.clone(), data.clone()]).unwrap();
    let canonical = file.canonicalize().unwrap();
    let copies = files
        .iter()
        .filter(|f| f.canonicalize().unwrap() == canonical)
        .count();
    assert_eq!(copies, 1, "{files:?}");
    let compilation = phongc::compile(phongc::load_sources(&[file.clone(), file]).unwrap());
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
}

/// A shader whose output files could not be named (over 255 bytes with `.metal`) is an
/// E0020 at its block, in `check`, not an I/O error in `build`.
#[test]
fn a_shader_name_too_long_for_its_files_is_a_limit_error() {
    use phongc::limits::MAX_OUTPUT_NAME_BYTES;
    let name = |n: usize| "s".repeat(n);
    let fits = format!("shader {} {{ model = unlit }}", name(MAX_OUTPUT_NAME_BYTES));
    assert!(diagnostics(&fits).is_empty(), "{:#?}", diagnostics(&fits));
    let long = format!(
        "shader {} {{ model = unlit }}",
        name(MAX_OUTPUT_NAME_BYTES + 1)
    );
    let found = diagnostics(&long);
    assert_eq!(found.len(), 1, "{found:#?}");
    assert_eq!(found[0].code, Code::LimitExceeded);
    assert_eq!(found[0].primary.span.range(), 0..long.len());
    // An object's shader is `<scene>.<object>`: two names that fit alone may not together.
    let half = name(MAX_OUTPUT_NAME_BYTES / 2 + 1);
    let object = format!(
        "scene {half} {{ light l {{ direction = (0, 0, -1) }}\n object {half} {{ mesh = cube; material = ruby }} }}"
    );
    let found = diagnostics(&object);
    assert_eq!(
        found.iter().map(|d| d.code).collect::<Vec<_>>(),
        [Code::LimitExceeded],
        "{found:#?}"
    );
}

/// The mistakes a new user makes first: one diagnostic each, at the mistake, saying how to
/// write it, and no errors that follow only from the parser's confusion.
mod first_mistakes {
    use super::*;

    #[test]
    fn an_unclosed_brace_marks_the_brace_and_where_the_next_block_begins() {
        let source = "material a ⟦{⟧\n  diffuse = rgb(1, 0, 0)\n\nshader s { material = a; model = unlit }\n";
        expect(Code::Syntax, source, Some("close `material a` with `}`"));
        let (text, _) = marked(source);
        let d = &diagnostics(&text)[0];
        let shader = text.find("shader").unwrap();
        assert_eq!(d.secondary.len(), 1, "{d:#?}");
        assert_eq!(d.secondary[0].span.range(), shader..shader + "shader".len());
        assert!(d.secondary[0].message.contains("`}` is probably missing"));
    }

    #[test]
    fn nested_unclosed_braces_give_one_diagnostic_marking_each() {
        let source = "scene s {\n camera ⟦{⟧ eye = (0, 0, 3)\n";
        expect(Code::Syntax, source, Some("close `camera`"));
        let (text, _) = marked(source);
        let d = &diagnostics(&text)[0];
        let outer = text.find('{').unwrap();
        assert_eq!(d.secondary.len(), 1, "{d:#?}");
        assert_eq!(d.secondary[0].span.range(), outer..outer + 1);
    }

    #[test]
    fn a_comma_between_properties_is_one_error_and_the_next_property_counts() {
        // Without recovery the comma hid `model` too: "shader `s` has no `model`".
        expect(
            Code::Syntax,
            "shader s { material = ruby⟦,⟧ model = unlit }",
            Some("separate properties with `;`"),
        );
    }

    #[test]
    fn an_unquoted_file_name_is_one_error_that_says_to_quote_it() {
        let (text, span) = marked(
            "scene s { light l { direction = (0, 0, -1) }\n object o { mesh = ⟦mesh.obj⟧; material = ruby } }",
        );
        let found = diagnostics(&text);
        let syntax: Vec<_> = found.iter().filter(|d| d.code == Code::Syntax).collect();
        assert_eq!(syntax.len(), 1, "{found:#?}");
        assert_eq!(syntax[0].primary.span.range(), span);
        assert_eq!(
            syntax[0].help.as_deref(),
            Some("write it as a string: \"mesh.obj\"")
        );
        // Read on as the quoted name: no "invalid number `.obj`", no missing `mesh`. The
        // one other diagnostic is that no such file exists, as for `"mesh.obj"`.
        let codes: Vec<Code> = found.iter().map(|d| d.code).collect();
        assert_eq!(codes, [Code::Syntax, Code::MissingFile], "{found:#?}");
    }

    #[test]
    fn a_colon_for_equals_is_one_error_and_the_value_is_read() {
        expect(
            Code::Syntax,
            "material m { diffuse⟦:⟧ rgb(1, 0, 0) }",
            Some("write `diffuse = …`"),
        );
        // A block that inherits still parses: `name : parent {`.
        assert!(diagnostics("material a { }\nmaterial b : a { }").is_empty());
    }

    #[test]
    fn a_number_for_a_colour_shows_the_grey_it_may_mean() {
        expect(
            Code::TypeMismatch,
            "material m { diffuse = ⟦0.5⟧ }",
            Some("rgb(0.5, 0.5, 0.5)"),
        );
    }

    #[test]
    fn a_light_kind_for_a_list_shows_the_list() {
        expect(
            Code::TypeMismatch,
            "shader s { material = ruby; model = phong; lights = ⟦point⟧ }",
            Some("[point]"),
        );
    }

    #[test]
    fn a_name_outside_ascii_is_one_error_for_the_whole_name() {
        expect(
            Code::UnexpectedCharacter,
            "material ⟦rubí⟧ { diffuse = rgb(1, 0, 0) }",
            Some("names are ASCII"),
        );
        expect(
            Code::UnexpectedCharacter,
            "material ⟦ñame⟧ { diffuse = rgb(1, 0, 0) }",
            Some("names are ASCII"),
        );
    }
}

/// docs/language.md's "A tour of the language" light properties, each checked at its value.
mod fixed_function_lights {
    use super::*;

    fn light(properties: &str) -> String {
        format!("scene s {{ light l {{ {properties} }} }}")
    }

    #[test]
    fn a_cutoff_outside_0_to_90_and_not_180_is_out_of_range() {
        expect(
            Code::OutOfRange,
            &light("position = (0, 2, 0); spot_cutoff = ⟦120⟧"),
            Some("180: no cone"),
        );
        expect(
            Code::OutOfRange,
            &light("position = (0, 2, 0); spot_cutoff = ⟦-1⟧"),
            None,
        );
    }

    #[test]
    fn a_zero_spot_direction_is_out_of_range() {
        expect(
            Code::OutOfRange,
            &light("position = (0, 2, 0); spot_cutoff = 30; spot_direction = ⟦(0, 0, 0)⟧"),
            Some("the cone's axis"),
        );
    }

    #[test]
    fn a_spot_exponent_outside_opengls_range_is_out_of_range() {
        expect(
            Code::OutOfRange,
            &light("position = (0, 2, 0); spot_cutoff = 30; spot_exponent = ⟦129⟧"),
            None,
        );
    }

    #[test]
    fn a_directional_light_cannot_be_a_spot() {
        expect(
            Code::ConflictingProperties,
            &light("direction = (0, -1, 0); ⟦spot_cutoff⟧ = 30"),
            Some("use `position`"),
        );
    }

    #[test]
    fn spot_properties_without_a_cone_have_no_effect() {
        expect(
            Code::NoEffect,
            &light("position = (0, 2, 0); ⟦spot_exponent⟧ = 4"),
            Some("remove `spot_exponent`"),
        );
        expect(
            Code::NoEffect,
            &light("position = (0, 2, 0); spot_cutoff = 180; ⟦spot_direction⟧ = (0, -1, 0)"),
            None,
        );
    }

    #[test]
    fn color_and_a_separate_colour_conflict() {
        expect(
            Code::ConflictingProperties,
            &light("direction = (0, -1, 0); color = rgb(1, 1, 1); ⟦specular⟧ = rgb(1, 0, 0)"),
            Some("keep `color`"),
        );
    }

    #[test]
    fn light_colours_on_an_unlit_shader_have_no_effect() {
        expect(
            Code::NoEffect,
            "shader s { material = ruby; model = unlit; ⟦light_colors⟧ = separate }",
            None,
        );
    }

    #[test]
    fn the_lights_of_a_scene_decide_its_objects_light_colours_and_kinds() {
        let compilation = compile_str(
            "t.phong",
            "scene s {\n light a { position = (0, 2, 0); spot_cutoff = 30; ambient = rgb(0.1, 0.1, 0.1) }\n\
             light b { position = (0, 2, 0); spot_cutoff = 180 }\n\
             object o { mesh = cube; material = ruby } }\n\
             scene t { light a { direction = (0, -1, 0); color = rgb(1, 0, 0) }\n\
             object o { mesh = cube; material = ruby } }",
        );
        let program = compilation.program().unwrap();
        let s = program
            .scene("s")
            .unwrap()
            .object_shader(&program.scenes[0].objects[0]);
        assert_eq!(
            s.lights.baked(),
            [
                phongc::program::LightKind::SPOT,
                phongc::program::LightKind::POINT
            ]
        );
        assert_eq!(s.light_colors, phongc::program::LightColorForm::Separate);
        let t = program
            .scene("t")
            .unwrap()
            .object_shader(&program.scenes[1].objects[0]);
        assert_eq!(t.light_colors, phongc::program::LightColorForm::Single);
    }
}

/// docs/language.md's "A tour of the language" two-sided lighting, checked where it is written.
mod two_sided {
    use super::*;

    #[test]
    fn a_back_material_without_two_sided_has_no_effect() {
        expect(
            Code::NoEffect,
            "shader s { material = ruby; model = phong; lights = [point]; ⟦back_material⟧ = jade }",
            Some("add `two_sided = true`"),
        );
    }

    #[test]
    fn two_sided_lighting_on_an_unlit_shader_has_no_effect() {
        expect(
            Code::NoEffect,
            "shader s { material = ruby; model = unlit; ⟦two_sided⟧ = true }",
            Some("add a `back_material`"),
        );
        // With a back material the back faces have a colour of their own.
        assert!(diagnostics(
            "shader s { material = ruby; model = unlit; two_sided = true; back_material = jade }"
        )
        .is_empty());
    }

    #[test]
    fn a_baked_back_material_needs_a_baked_front() {
        expect(
            Code::ConflictingProperties,
            "shader s { model = phong; lights = [point]; two_sided = true; ⟦back_material⟧ = jade }",
            Some("give the shader a `material`"),
        );
    }

    #[test]
    fn two_sided_takes_true_or_false() {
        expect(
            Code::UnknownOption,
            "shader s { material = ruby; model = phong; lights = [point]; two_sided = ⟦yes⟧ }",
            Some("true"),
        );
    }
}

#[test]
fn separate_specular_outside_gouraud_has_no_effect() {
    expect(
        Code::NoEffect,
        "shader s { material = ruby; model = phong; lights = [point]; ⟦separate_specular⟧ = true }",
        Some("only Gouraud interpolates"),
    );
    assert!(diagnostics(
        "shader s { material = ruby; model = gouraud; lights = [point]; separate_specular = true }"
    )
    .is_empty());
}

#[test]
fn an_alpha_outside_0_to_1_is_out_of_range() {
    expect(
        Code::OutOfRange,
        "material m { diffuse = rgb(1, 0, 0); alpha = ⟦2⟧ }",
        Some("1 is opaque"),
    );
}

/// `texture(…)` takes one addressing mode and one channel after its file; a channel is
/// for an opacity, shininess or height map, and anywhere else it is an error at the
/// channel.
#[test]
fn a_texture_channel_is_for_an_alpha_map_and_named_once() {
    expect(
        Code::ConflictingProperties,
        "material m { alpha = texture(\"corpus/mtl/fuze uv.jpg\", red, ⟦blue⟧) }",
        Some("texture(\"mask.png\", clamp, red)"),
    );
    expect(
        Code::ConflictingProperties,
        "material m { alpha = texture(\"corpus/mtl/fuze uv.jpg\", clamp, ⟦repeat⟧) }",
        None,
    );
    expect(
        Code::WrongArgumentCount,
        "material m { alpha = ⟦texture(\"corpus/mtl/fuze uv.jpg\", clamp, red, red)⟧ }",
        None,
    );
    expect(
        Code::UnknownOption,
        "material m { alpha = texture(\"corpus/mtl/fuze uv.jpg\", ⟦gren⟧) }",
        Some("did you mean `green`?"),
    );
    // A colour map reads every channel: it cannot name one.
    expect_saying(
        Code::TypeMismatch,
        "material m { diffuse = 8 * texture(\"corpus/mtl/fuze uv.jpg\", ⟦green⟧) }",
        "a colour map",
    );
    // An opacity, a shininess or a height map reads one: any may be named.
    for channel in ["red", "green", "blue", "alpha", "luminance"] {
        let source = format!(
            "material m {{ shininess = 8 * texture(\"corpus/mtl/fuze uv.jpg\", {channel}); alpha = texture(\"corpus/mtl/fuze uv.jpg\", clamp, {channel}); bump = bump_map(\"corpus/mtl/fuze uv.jpg\", 0.5, clamp, {channel}) }}"
        );
        assert!(diagnostics(&source).is_empty(), "{source}");
    }
}

/// A light's `range` is part of its equation (a window to exactly zero), so no range is
/// warned about any more; a range or a scene's `light_budget` out of bounds is an error at
/// its value, with the bounds and an example.
#[test]
fn a_bad_range_or_light_budget_is_an_error_at_the_value() {
    // One error, inside the value's span; `why` in its message where the value is a
    // number (0 / 0 is refused as a division by zero before it is a range).
    let one_error_in = |source: &str, value: &str, why: Option<&str>| {
        let found = diagnostics(source);
        assert_eq!(found.len(), 1, "{source}: {found:#?}");
        let d = &found[0];
        assert_eq!(d.severity(), phongc::Severity::Error, "{d:#?}");
        let at = source.rfind(value).unwrap();
        let span = d.primary.span.range();
        assert!(
            span.start >= at && span.end <= at + value.len(),
            "{source}: at {:?}",
            &source[span]
        );
        if let Some(why) = why {
            assert!(d.message.contains(why), "{d:#?}");
        }
    };
    for (range, why) in [
        ("-1", true),
        ("0", true),
        ("2e9", true),
        ("1e200 * 1e200", false),
        ("0 / 0", false),
    ] {
        let source = format!("scene s {{ light l {{ position = (0, 1, 0); range = {range} }} }}");
        one_error_in(
            &source,
            range,
            why.then_some("a light's range must be in (0, "),
        );
    }
    for (budget, why) in [("-0.5", true), ("256", true), ("1 / 0", false)] {
        let source =
            format!("scene s {{ light_budget = {budget}; light l {{ position = (0, 1, 0) }} }}");
        one_error_in(
            &source,
            budget,
            why.then_some("light_budget must be in [0, 255] levels"),
        );
    }
    for fine in [
        "scene s { light l { position = (0, 1, 0); attenuation = (1, 0.1, 0); range = 2 } }",
        "scene s { light_budget = 0; light l { position = (0, 1, 0) } }",
        "scene s { light_budget = 255; light l { position = (0, 1, 0) } }",
    ] {
        assert!(
            diagnostics(fine).is_empty(),
            "{fine}: {:#?}",
            diagnostics(fine)
        );
    }
}

/// An object the camera cannot see at all draws nothing: a W0004 at its name says which
/// plane hides it (the sphere around it wholly past it), and an object any part of whose
/// sphere is in view gets none. The mesh's own offset and the object's rotation count: a
/// triangle 200 behind the default camera, turned half round, is 200 in front of it.
#[test]
fn an_object_the_camera_cannot_see_is_a_warning_at_its_name() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("behind.obj"),
        "v -1 0 200\nv 1 0 200\nv 0 1 200\nf 1 2 3\n",
    )
    .unwrap();
    let said = |objects: &str, camera: &str| -> Vec<String> {
        let compilation = phongc::compile(vec![phongc::Source {
            name: "s.phong".into(),
            text: format!(
                "scene s {{ camera {{ eye = (0, 0, 3); target = (0, 0, 0); {camera} }}\n{objects} }}"
            ),
            dir: dir.path().to_path_buf(),
        }]);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        compilation
            .diagnostics
            .iter()
            .map(|d| format!("{:?}: {}", d.code, d.message))
            .collect()
    };
    let one = |objects: &str, camera: &str, needle: &str| {
        let found = said(objects, camera);
        assert!(
            found.len() == 1 && found[0].contains("Suspicious") && found[0].contains(needle),
            "{objects}: {found:#?}"
        );
    };
    let cube = |rest: &str| format!("object box {{ mesh = cube; material = ruby; {rest} }}");
    one(
        &cube("translate = (0, 0, 10)"),
        "",
        "all of it is behind the camera",
    );
    one(
        &cube("translate = (0, 0, 2); scale = 0.1"),
        "near = 2",
        "nearer than the near plane",
    );
    one(
        &cube("translate = (0, 50, 0)"),
        "",
        "above the field of view",
    );
    one(
        &cube("translate = (0, -50, 0)"),
        "fov = 30",
        "below the field of view (`fov` = 30)",
    );
    one(
        &cube("translate = (0, 0, -200)"),
        "far = 150",
        "beyond the far plane",
    );
    // In view, or partly: no word.
    for (objects, camera) in [
        (cube(""), ""),
        // Its sphere straddles the far plane.
        (cube("translate = (0, 0, -97); scale = 5"), ""),
        // Off to one side: the left and right planes wait for the image's aspect.
        (cube("translate = (500, 0, 0)"), ""),
        (
            "object t { mesh = \"behind.obj\"; material = ruby; translate = (0, 0, -200) }".into(),
            "",
        ),
    ] {
        assert!(
            said(&objects, camera).is_empty(),
            "{objects}: {:#?}",
            said(&objects, camera)
        );
    }
    let turned = "object t { mesh = \"behind.obj\"; material = ruby; rotate = (0, 180, 0) }";
    one(turned, "", "beyond the far plane");
    one(
        &turned.replace("rotate = (0, 180, 0)", ""),
        "",
        "behind the camera",
    );
}

/// A shader binds one texture per slot, for both faces, from the front material: a back
/// material's texture that is not the front's in its slot is an error at
/// `back_material` (it would draw the front's, or white); the same texture is not.
#[test]
fn a_back_materials_own_textures_must_be_the_fronts() {
    let materials = "material front { diffuse = texture(\"corpus/mtl/spider/drkwood2.jpg\") }\n\
         material label { diffuse = texture(\"corpus/mtl/fuze uv.jpg\") }\n\
         material grain { ambient = 0.2 * texture(\"corpus/mtl/spider/drkwood2.jpg\"); diffuse = 0.5 * texture(\"corpus/mtl/spider/drkwood2.jpg\") }\n\
         material shiny { specular = texture(\"corpus/mtl/fuze uv.jpg\"); shininess = 9 * texture(\"corpus/mtl/fuze uv.jpg\", green) }\n";
    for (back, lost) in [
        ("label", "diffuse texture"),
        ("shiny", "specular texture"),
        ("shiny", "shininess map"),
    ] {
        expect_saying(
            Code::ConflictingProperties,
            &format!(
                "{materials}shader s {{ material = front; model = phong; lights = [point]; two_sided = true; back_material = ⟦{back}⟧ }}"
            ),
            lost,
        );
    }
    // On a scene object too.
    let found = diagnostics(&format!(
        "{materials}scene x {{ object o {{ mesh = sphere(16, 8); material = front; two_sided = true; back_material = label }} }}"
    ));
    assert!(
        found.iter().any(|d| d.code == Code::ConflictingProperties
            && d.message.contains("back material's diffuse texture")),
        "{found:#?}"
    );
    // The front's file in the same slot (other scales; ka sharing kd's binding) binds.
    assert!(
        diagnostics(&format!(
            "{materials}shader s {{ material = front; model = phong; lights = [point]; two_sided = true; back_material = grain }}"
        ))
        .is_empty()
    );
}

/// Both faces of a two-sided object draw the front material's normal and opacity maps: a
/// back material's own is said to have no effect, at `back_material`; the front's own map
/// named again is not.
#[test]
fn a_back_materials_own_maps_have_no_effect() {
    let materials = "material front { diffuse = rgb(1, 0, 0) }\n\
         material bumpy : front { normal = normal_map(\"corpus/mtl/fuze uv.jpg\") }\n\
         material masked : front { alpha = texture(\"corpus/mtl/fuze uv.jpg\", red) }\n";
    for (back, lost) in [
        ("bumpy", "normal (or height) map"),
        ("masked", "opacity map"),
    ] {
        expect_saying(
            Code::NoEffect,
            &format!(
                "{materials}shader s {{ material = front; model = phong; lights = [point]; two_sided = true; back_material = ⟦{back}⟧ }}"
            ),
            lost,
        );
    }
    // The same on a scene object, and not where the back's map is the front's.
    let found = diagnostics(&format!(
        "{materials}scene x {{ object o {{ mesh = sphere(16, 8); material = front; two_sided = true; back_material = bumpy }} }}"
    ));
    assert!(
        found
            .iter()
            .any(|d| d.code == Code::NoEffect && d.message.contains("back material")),
        "{found:#?}"
    );
    assert!(
        diagnostics(&format!(
            "{materials}shader s {{ material = bumpy; model = phong; lights = [point]; two_sided = true; back_material = bumpy }}"
        ))
        .is_empty()
    );
}
