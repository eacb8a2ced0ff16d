//! `model = auto`: the cheapest candidate within the budget, and a claim that holds when
//! the picked model is rendered again.

use phongc::program::{Model, PowerForm};

fn compile(text: &str) -> phongc::Compilation {
    let compilation = phongc::compile_str("auto.phong", text);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    compilation
}

fn scene(budget: &str, mesh: &str, material: &str) -> String {
    format!(
        "scene s {{ camera {{ eye = (0, 0, 3) }}\n light sun {{ direction = (-1, -1, -1) }}\n\
         object o {{ mesh = {mesh}; material = {material}; model = auto; max_error = {budget} }} }}"
    )
}

/// The largest difference in levels between two renders of the scene, over the pixels
/// whose 3 × 3 neighbourhood the object covers in both.
fn max_difference(a: &phongc_reference::Frame, b: &phongc_reference::Frame) -> f64 {
    let n = a.width as usize;
    let inside = |f: &phongc_reference::Frame, x: usize, y: usize| {
        (y - 1..=y + 1).all(|yy| {
            (x - 1..=x + 1).all(|xx| f.object[yy * n + xx] != phongc_reference::BACKGROUND)
        })
    };
    let mut worst = 0.0f64;
    for y in 1..n - 1 {
        for x in 1..n - 1 {
            if inside(a, x, y) && inside(b, x, y) {
                let d = (a.color[y * n + x] - b.color[y * n + x])
                    .abs()
                    .max_element();
                worst = worst.max(255.0 * d);
            }
        }
    }
    worst
}

#[test]
fn a_loose_budget_picks_a_cheaper_model_and_its_error_holds_on_a_second_render() {
    let compilation = compile(&scene("60", "sphere(24, 12)", "jade"));
    let choice = &compilation.auto_choices[0];
    let picked = choice.picked();
    assert_ne!(picked.model, Model::Phong, "{choice:#?}");
    assert!(picked.max_error <= 60.0);
    // Everything cheaper is over budget.
    for cheaper in &choice.candidates[..choice.chosen] {
        assert!(
            cheaper.max_error > 60.0,
            "{cheaper:?} fits but was passed over"
        );
    }
    // The program now holds the pick, and re-rendering it agrees with the claim.
    let program = compilation.program().unwrap();
    let object = &program.scenes[0].objects[0];
    assert_eq!((object.model, object.power), (picked.model, picked.power));
    let shader = compilation.shaders().unwrap().remove(0);
    assert_eq!(shader.plan.equation.stage, phongc::plan::Stage::Vertex);
    let size = phongc::EVALUATION_SIZE;
    let chosen = phongc_reference::render(&program.scenes[0], size, size).unwrap();
    let mut exact_scene = program.scenes[0].clone();
    exact_scene.objects[0].model = Model::Phong;
    exact_scene.objects[0].power = PowerForm::Exact;
    let exact = phongc_reference::render(&exact_scene, size, size).unwrap();
    let measured = max_difference(&chosen, &exact);
    assert!(
        (measured - picked.max_error).abs() < 1e-9,
        "{measured} vs {}",
        picked.max_error
    );
}

#[test]
fn a_tight_budget_on_a_shiny_material_keeps_per_pixel_shading() {
    let compilation = compile(&scene("1", "sphere(64, 32)", "chrome"));
    let picked = compilation.auto_choices[0].picked();
    assert_eq!(picked.model, Model::Phong);
    assert!(picked.max_error <= 1.0);
}

#[test]
fn a_budget_is_in_levels_and_a_share_of_full_scale_is_a_product() {
    // One unit on both sides of 1 (before, 0.99 meant 252 levels and 1 meant 1).
    let compilation = compile(&scene("0.99", "sphere(24, 12)", "jade"));
    assert_eq!(compilation.auto_choices[0].budget, 0.99);
    let compilation = compile(&scene("0.01 * 255", "sphere(24, 12)", "jade"));
    assert!((compilation.auto_choices[0].budget - 2.55).abs() < 1e-12);
}

#[test]
fn auto_needs_a_scene_object_and_max_error_needs_auto() {
    let shader = phongc::compile_str("a.phong", "shader s { model = auto; lights = [point] }");
    assert!(shader.has_errors());
    assert!(
        shader.render_diagnostics().contains("needs a mesh"),
        "{}",
        shader.render_diagnostics()
    );
    let unused = phongc::compile_str(
        "a.phong",
        "scene s { light l { direction = (0, 0, -1) }\n object o { mesh = cube; material = jade; model = phong; max_error = 2 } }",
    );
    assert!(!unused.has_errors());
    assert_eq!(unused.diagnostics[0].code, phongc::Code::NoEffect);
}

fn compile_with(text: &str, options: &phongc::CompileOptions) -> phongc::Compilation {
    let compilation = phongc::compile_with(
        vec![phongc::Source {
            name: "auto.phong".into(),
            text: text.into(),
            dir: ".".into(),
        }],
        options,
    );
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    compilation
}

#[test]
fn measurements_are_cached_by_their_inputs_and_reused_only_when_nothing_changed() {
    let cache = tempfile::tempdir().expect("a temporary directory");
    let options = phongc::CompileOptions {
        auto_cache: Some(cache.path().to_path_buf()),
        ..Default::default()
    };
    let text = scene("4", "sphere(24, 12)", "jade");
    let first = compile_with(&text, &options);
    let second = compile_with(&text, &options);
    assert!(!first.auto_choices[0].from_cache);
    assert!(second.auto_choices[0].from_cache);
    // The decision and every measurement are the same; only where they came from differs.
    let mut recalled = second.auto_choices[0].clone();
    recalled.from_cache = false;
    assert_eq!(recalled, first.auto_choices[0]);
    // Anything the measurement depends on is a new key: the material, the mesh, a light.
    for changed in [
        scene("4", "sphere(24, 12)", "ruby"),
        scene("4", "sphere(24, 13)", "jade"),
        text.replace("(-1, -1, -1)", "(-1, -1, -0.9)"),
    ] {
        assert!(
            !compile_with(&changed, &options).auto_choices[0].from_cache,
            "{changed}"
        );
    }
    // The budget is not: it only selects among the cached measurements.
    let tighter = compile_with(&scene("0.5", "sphere(24, 12)", "jade"), &options);
    assert!(tighter.auto_choices[0].from_cache);
    assert_eq!(
        tighter.auto_choices[0]
            .candidates
            .iter()
            .map(|c| c.max_error)
            .collect::<Vec<_>>(),
        first.auto_choices[0]
            .candidates
            .iter()
            .map(|c| c.max_error)
            .collect::<Vec<_>>()
    );
    // A corrupt cache file is measured again, not trusted.
    for entry in std::fs::read_dir(cache.path()).expect("the cache") {
        std::fs::write(entry.expect("an entry").path(), "garbage").expect("overwrite");
    }
    assert!(!compile_with(&text, &options).auto_choices[0].from_cache);
}

#[test]
fn only_the_scenes_a_command_needs_are_measured() {
    let text = format!(
        "{}\n{}",
        scene("4", "sphere(24, 12)", "jade"),
        scene("4", "sphere(24, 12)", "ruby").replace("scene s", "scene other")
    );
    let options = phongc::CompileOptions {
        auto_scenes: Some(vec!["other".into()]),
        ..Default::default()
    };
    let compilation = compile_with(&text, &options);
    let measured: Vec<&str> = compilation
        .auto_choices
        .iter()
        .map(|c| c.scene.as_str())
        .collect();
    assert_eq!(measured, ["other"]);
    // The unmeasured object still has a shader: the per-pixel exact one.
    let program = compilation.program().expect("checked");
    let skipped = &program.scene("s").expect("scene s").objects[0];
    assert_eq!(
        (skipped.model, skipped.power),
        (Model::Phong, PowerForm::Exact)
    );
}
