//! The lowering on its own: every combination the plan can describe becomes a module that
//! naga validates with every check on, with exactly the interface the plan declares, and
//! the power forms become the code they promise.

use naga::valid::{Capabilities, ValidationFlags, Validator};
use naga::{Expression, MathFunction, Module};
use phongc_check::Model;
use phongc_plan::{LightKind, LightingPlan, PowerForm, SpecularForm, Viewer, plan};

/// A checked shader as the checker would produce it, built directly (no front end).
fn shader(
    model: Model,
    specular: SpecularForm,
    power: PowerForm,
    lights: Vec<LightKind>,
    viewer: Viewer,
    shininess: Option<f64>,
) -> phongc_check::Shader {
    phongc_check::Shader {
        name: "s".into(),
        origin: phongc_check::ShaderOrigin::Declared,
        material: shininess.map(|n| phongc_check::Material {
            name: "m".into(),
            builtin: false,
            emissive: phongc_check::Coefficient::Constant([0.0; 3]),
            ambient: phongc_check::Coefficient::Constant([0.1; 3]),
            diffuse: phongc_check::Coefficient::Constant([0.5, 0.4, 0.3]),
            specular: phongc_check::Coefficient::Constant([0.8; 3]),
            shininess: n,
            alpha: 1.0,
            normal_map: None,
            shininess_map: None,
            bump_map: None,
            alpha_map: None,
            alpha_cutoff: None,
        }),
        model,
        specular,
        power,
        lights: phongc_check::LightSet::Baked(lights),
        light_colors: Default::default(),
        two_sided: false,
        back_material: None,
        separate_specular: false,
        viewer,
        output: phongc_check::program::Output::Linear,
        span: phongc_front::Span::new(0, 0, 0),
    }
}

fn validate(module: &Module) {
    Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(module)
        .unwrap_or_else(|e| panic!("{e:?}"));
}

fn pow_calls(module: &Module) -> usize {
    module
        .functions
        .iter()
        .map(|(_, f)| f)
        .chain(module.entry_points.iter().map(|e| &e.function))
        .flat_map(|f| f.expressions.iter())
        .filter(|(_, e)| {
            matches!(
                e,
                Expression::Math {
                    fun: MathFunction::Pow,
                    ..
                }
            )
        })
        .count()
}

#[test]
fn every_model_light_set_and_viewer_validates_with_the_planned_interface() {
    let light_sets = [
        vec![],
        vec![LightKind::Directional],
        vec![LightKind::POINT],
        vec![LightKind::POINT, LightKind::Directional, LightKind::POINT],
    ];
    let mut lowered = 0;
    for model in [
        Model::Flat,
        Model::Gouraud,
        Model::Phong,
        Model::Blinn,
        Model::Unlit,
    ] {
        for specular in [SpecularForm::Reflect, SpecularForm::Halfway] {
            for lights in &light_sets {
                for viewer in [Viewer::Local, Viewer::Infinite] {
                    for shininess in [Some(32.0), None] {
                        let plan: LightingPlan = plan(&shader(
                            model,
                            specular,
                            PowerForm::Exact,
                            lights.clone(),
                            viewer,
                            shininess,
                        ));
                        let module = phongc_lower::lower(&plan);
                        validate(&module);
                        // One global per planned binding, at its binding number.
                        let mut declared: Vec<u32> = module
                            .global_variables
                            .iter()
                            .filter_map(|(_, g)| g.binding.as_ref().map(|b| b.binding))
                            .collect();
                        declared.sort_unstable();
                        let planned: Vec<u32> = plan
                            .interface()
                            .bindings
                            .iter()
                            .map(|b| b.binding)
                            .collect();
                        assert_eq!(declared, planned, "{plan:?}");
                        let entries: Vec<&str> = module
                            .entry_points
                            .iter()
                            .map(|e| e.name.as_str())
                            .collect();
                        assert_eq!(
                            entries,
                            [phongc_lower::VERTEX_ENTRY, phongc_lower::FRAGMENT_ENTRY]
                        );
                        lowered += 1;
                    }
                }
            }
        }
    }
    assert_eq!(lowered, 5 * 2 * 4 * 2 * 2);
}

#[test]
fn power_forms_become_pow_squarings_or_a_division() {
    let lowered = |power, n| {
        phongc_lower::lower(&plan(&shader(
            Model::Phong,
            SpecularForm::Reflect,
            power,
            vec![LightKind::Directional, LightKind::POINT],
            Viewer::Local,
            Some(n),
        )))
    };
    // One pow per light with the exact form; none with squaring or Schlick's.
    assert_eq!(pow_calls(&lowered(PowerForm::Exact, 32.0)), 2);
    for n in [1.0, 10.0, 32.0, 127.0] {
        assert_eq!(pow_calls(&lowered(PowerForm::Squaring, n)), 0, "n = {n}");
    }
    assert_eq!(pow_calls(&lowered(PowerForm::Schlick, 32.0)), 0);
    // The compute entry point evaluates the same code.
    let compute = phongc_lower::lower_compute(&plan(&shader(
        Model::Phong,
        SpecularForm::Reflect,
        PowerForm::Exact,
        vec![LightKind::Directional],
        Viewer::Local,
        Some(32.0),
    )));
    validate(&compute);
    assert_eq!(compute.entry_points[0].name, phongc_lower::COMPUTE_ENTRY);
}
