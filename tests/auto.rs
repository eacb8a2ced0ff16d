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
    assert_eq!(shader.plan.stage, phongc::plan::Stage::Vertex);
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
fn a_fraction_budget_is_a_share_of_full_scale() {
    let compilation = compile(&scene("0.01", "sphere(24, 12)", "jade"));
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
