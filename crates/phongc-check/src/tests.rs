use super::*;
use phongc_front::parse;

fn check_text(text: &str) -> (Program, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let library = parse(0, LIBRARY_SOURCE, &mut diagnostics);
    let user = parse(1, text, &mut diagnostics);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let dir = Path::new(".");
    check(&[
        SourceFile {
            file: 0,
            ast: &library,
            dir,
            builtin: true,
        },
        SourceFile {
            file: 1,
            ast: &user,
            dir,
            builtin: false,
        },
    ])
}

#[test]
fn library_has_the_24_teapot_materials_with_the_source_values() {
    let (program, diagnostics) = check_text("");
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    assert_eq!(program.materials.len(), 24);
    let copper = program.material("copper").unwrap();
    assert_eq!(copper.specular.factor(), [0.256777, 0.137622, 0.086014]);
    assert_eq!(program.material("red_plastic").unwrap().shininess, 32.0);
    assert_eq!(program.material("white_rubber").unwrap().shininess, 10.0);
    assert!((program.material("ruby").unwrap().shininess - 76.8).abs() < 1e-12);
}

#[test]
fn inheritance_overrides_only_what_it_sets() {
    let (program, diagnostics) = check_text(
        "material glowing_ruby : ruby { emissive = rgb(0.1, 0, 0) }\n\
         material dim : glowing_ruby { diffuse = 0.5 * rgb(1, 1, 1) }",
    );
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let ruby = program.material("ruby").unwrap().clone();
    let dim = program.material("dim").unwrap();
    assert_eq!(dim.emissive.factor(), [0.1, 0.0, 0.0]);
    assert_eq!(dim.diffuse, Coefficient::Constant([0.5; 3]));
    assert_eq!(dim.specular, ruby.specular);
    assert_eq!(dim.shininess, ruby.shininess);
}

#[test]
fn scene_objects_become_shaders_with_the_scene_lights() {
    let (program, diagnostics) = check_text(
        "scene demo {\n light sun { direction = (-1, -1, -1) }\n\
         light lamp { position = (2, 2, 2); attenuation = (1, 0.1, 0) }\n\
         object ball { mesh = sphere(32, 16); material = ruby; model = gouraud }\n}",
    );
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    assert_eq!(program.shader_count(), 1);
    let shader = &program.shaders().next().expect("one shader");
    assert_eq!(shader.name, "demo.ball");
    assert_eq!(
        shader.lights.baked(),
        [LightKind::Directional, LightKind::POINT]
    );
    assert_eq!(shader.model, Model::Gouraud);
    assert_eq!(shader.specular, SpecularForm::Reflect);
}

#[test]
fn max_error_is_in_levels_on_both_sides_of_one() {
    let budget = |value: &str| {
        let (program, diagnostics) = check_text(&format!(
            "scene s {{ light l {{ direction = (0, 0, -1) }}\n object o {{ mesh = cube; material = ruby; model = auto; max_error = {value} }} }}"
        ));
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        program.scenes[0].objects[0].auto
    };
    // One unit throughout: before, 0.99 meant 252 levels and 1 meant 1.
    assert_eq!(budget("0.99"), Some(0.99));
    assert_eq!(budget("1"), Some(1.0));
    assert_eq!(budget("0.01 * 255"), Some(0.01 * 255.0));
}

/// `Program::shaders_in` derives exactly the shaders `Program::shaders` lists at those
/// positions, across the boundary between `shader` blocks and scenes, between scenes, and
/// past a scene with no objects.
#[test]
fn shaders_in_is_a_window_onto_shaders() {
    let (program, diagnostics) = check_text(
        "shader a { material = ruby; model = phong; lights = [point] }\n\
         shader b { material = gold; model = flat; lights = [point] }\n\
         scene s { light sun { direction = (0, 0, -1) }\n\
           object x { mesh = cube; material = jade }\n object y { mesh = plane; material = ruby } }\n\
         scene empty { light sun { direction = (0, 0, -1) } }\n\
         scene t { light lamp { position = (1, 1, 1) }\n\
           object p { mesh = cube; material = pearl }\n object q { mesh = cube; material = gold }\n\
           object r { mesh = plane; material = jade } }",
    );
    assert!(
        diagnostics
            .iter()
            .all(|d| d.severity() != phongc_front::Severity::Error),
        "{diagnostics:?}"
    );
    let all: Vec<Shader> = program.shaders().collect();
    let names: Vec<&str> = all.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "s.x", "s.y", "t.p", "t.q", "t.r"]);
    assert_eq!(program.shader_count(), all.len());
    for start in 0..=all.len() {
        for end in start..=all.len() + 2 {
            let expected: Vec<&Shader> = all.iter().skip(start).take(end - start).collect();
            let window = program.shaders_in(start..end);
            assert_eq!(
                window.iter().collect::<Vec<_>>(),
                expected,
                "{start}..{end}"
            );
        }
    }
}
