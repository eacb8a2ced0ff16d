use super::*;
use phongc_check::{
    Coefficient as C, LightKind, Material, Model, PowerForm, Shader, ShaderOrigin, SpecularForm,
    Viewer,
};

pub(crate) fn ruby() -> Material {
    Material {
        name: "ruby".into(),
        builtin: true,
        emissive: phongc_check::Coefficient::Constant([0.0; 3]),
        ambient: C::Constant([0.1745, 0.01175, 0.01175]),
        diffuse: C::Constant([0.61424, 0.04136, 0.04136]),
        specular: phongc_check::Coefficient::Constant([0.727811, 0.626959, 0.626959]),
        shininess: 76.8,
        alpha: 1.0,
        normal_map: None,
        shininess_map: None,
        bump_map: None,
        alpha_map: None,
        alpha_cutoff: None,
    }
}

fn shader(
    model: Model,
    specular: SpecularForm,
    material: Option<Material>,
    lights: Vec<LightKind>,
    viewer: Viewer,
    power: PowerForm,
) -> Shader {
    Shader {
        name: "s".into(),
        origin: ShaderOrigin::Declared,
        material,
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

fn validated(s: &Shader) -> Validated {
    let plan = phongc_plan::plan(s);
    match validate(phongc_lower::lower(&plan)) {
        Ok(v) => v,
        Err(e) => panic!("{e}: {:?}", e),
    }
}

#[test]
fn every_model_validates_and_writes_every_target() {
    use LightKind::*;
    for model in [
        Model::Flat,
        Model::Gouraud,
        Model::Phong,
        Model::Blinn,
        Model::Unlit,
    ] {
        for (material, power) in [
            (Some(ruby()), PowerForm::Exact),
            (Some(ruby()), PowerForm::Squaring),
            (Some(ruby()), PowerForm::Schlick),
            (None, PowerForm::Exact),
            (None, PowerForm::Schlick),
        ] {
            let s = shader(
                model,
                SpecularForm::Reflect,
                material,
                vec![Directional, LightKind::POINT],
                Viewer::Local,
                power,
            );
            let v = validated(&s);
            let wgsl = write_wgsl(&v).unwrap();
            for version in [GlslVersion::V450, GlslVersion::V330, GlslVersion::Es300] {
                write_glsl(&v, version).unwrap();
            }
            let words = write_spirv(&v).unwrap();
            assert_eq!(words[0], 0x0723_0203, "SPIR-V magic");
            if std::env::var_os("PHONGC_PRINT").is_some() {
                println!("// {model:?}\n{wgsl}");
            }
        }
    }
}
