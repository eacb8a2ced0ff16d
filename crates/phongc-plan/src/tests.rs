use super::*;
use phongc_check::{Coefficient as C, LightKind, Material, Model, Shader, ShaderOrigin};
use phongc_front::Span;

fn shader(
    model: Model,
    material: Option<Material>,
    lights: Vec<LightKind>,
    viewer: Viewer,
) -> Shader {
    Shader {
        name: "s".into(),
        origin: ShaderOrigin::Declared,
        material,
        model,
        specular: SpecularForm::Reflect,
        power: PowerForm::Exact,
        lights: phongc_check::LightSet::Baked(lights),
        light_colors: Default::default(),
        two_sided: false,
        back_material: None,
        separate_specular: false,
        viewer,
        output: phongc_check::program::Output::Linear,
        span: Span::new(0, 0, 0),
    }
}

fn matte() -> Material {
    Material {
        name: "matte".into(),
        builtin: false,
        emissive: phongc_check::Coefficient::Constant([0.0; 3]),
        ambient: C::Constant([0.0; 3]),
        diffuse: C::Constant([0.5; 3]),
        specular: phongc_check::Coefficient::Constant([0.0; 3]),
        shininess: 0.0,
        alpha: 1.0,
        normal_map: None,
        shininess_map: None,
        bump_map: None,
        alpha_map: None,
        alpha_cutoff: None,
    }
}

#[test]
fn diffuse_only_directional_needs_no_view_vector_or_position() {
    let plan = plan(&shader(
        Model::Phong,
        Some(matte()),
        vec![LightKind::Directional],
        Viewer::Local,
    ));
    assert!(
        plan.equation.specular.is_none()
            && plan.equation.ambient.is_none()
            && plan.equation.emissive.is_none()
    );
    assert!(!plan.equation.needs_position());
    let camera = plan.interface().uniform("camera").unwrap().1;
    assert!(
        camera
            .member(crate::Field::Camera(crate::CameraField::EyePosition))
            .is_none()
    );
    assert!(
        plan.interface()
            .varying(crate::VaryingValue::WorldPosition)
            .is_none()
    );
    assert!(plan.interface().binding(MATERIAL_BINDING).is_none());
}

#[test]
fn unlit_reads_no_normal_and_no_lights() {
    let plan = plan(&shader(
        Model::Unlit,
        Some(matte()),
        vec![LightKind::POINT],
        Viewer::Local,
    ));
    assert!(!plan.interface().has_input(crate::VertexAttribute::Normal));
    assert!(plan.interface().binding(LIGHTS_BINDING).is_none());
    assert_eq!(plan.equation.unlit, Some(Coefficient::Constant([0.5; 3])));
}

#[test]
fn uniform_material_declares_the_material_binding_and_shininess() {
    let plan = plan(&shader(
        Model::Gouraud,
        None,
        vec![LightKind::POINT],
        Viewer::Infinite,
    ));
    let material = plan.interface().uniform("material").unwrap().1;
    assert_eq!(
        material
            .member(crate::Field::Material(crate::MaterialField::Shininess))
            .unwrap()
            .1
            .offset,
        60
    );
    assert_eq!(material.size, 64);
    let camera = plan.interface().uniform("camera").unwrap().1;
    assert!(
        camera
            .member(crate::Field::Camera(crate::CameraField::ViewDirection))
            .is_some()
    );
}

#[test]
fn variant_key_separates_what_changes_code_and_ignores_names() {
    let a = plan(&shader(
        Model::Phong,
        Some(matte()),
        vec![LightKind::POINT],
        Viewer::Local,
    ));
    let mut renamed = shader(
        Model::Phong,
        Some(matte()),
        vec![LightKind::POINT],
        Viewer::Local,
    );
    renamed.name = "other".into();
    assert_eq!(a.variant_key(), plan(&renamed).variant_key());
    let b = plan(&shader(
        Model::Gouraud,
        Some(matte()),
        vec![LightKind::POINT],
        Viewer::Local,
    ));
    assert_ne!(a.variant_key(), b.variant_key());
}

mod wiring;

/// The bindings whose kind `matches` of a Phong shader whose ka and kd are textures of
/// `ambient` and `diffuse`; a file named `clamped…` is read clamped.
fn textured_bindings(
    ambient: &str,
    diffuse: &str,
    matches: fn(&BindingKind) -> bool,
) -> Vec<(u32, &'static str)> {
    let texture = |file: &str| C::Texture {
        path: std::path::Path::new(file).into(),
        scale: [0.5; 3],
        addressing: if file.starts_with("clamped") {
            Addressing::ClampToEdge
        } else {
            Addressing::Repeat
        },
    };
    let material = Material {
        ambient: texture(ambient),
        diffuse: texture(diffuse),
        ..matte()
    };
    let plan = plan(&shader(
        Model::Phong,
        Some(material),
        vec![LightKind::Directional],
        Viewer::Local,
    ));
    plan.interface()
        .bindings
        .iter()
        .filter(|b| matches(&b.kind))
        .map(|b| (b.binding, b.name))
        .collect()
}

#[test]
fn one_texture_file_is_one_binding_however_many_coefficients_sample_it() {
    let textured = |ambient: &str, diffuse: &str| -> Vec<u32> {
        textured_bindings(ambient, diffuse, |k| matches!(k, BindingKind::Texture(..)))
            .into_iter()
            .map(|(binding, _)| binding)
            .collect()
    };
    assert_eq!(textured("wood.png", "wood.png"), [DIFFUSE_TEXTURE_BINDING]);
    assert_eq!(
        textured("wood.png", "moss.png"),
        [DIFFUSE_TEXTURE_BINDING, AMBIENT_TEXTURE_BINDING]
    );
}

#[test]
fn a_clamped_texture_gets_the_clamping_sampler_and_only_it_does() {
    let samplers = |ambient: &str, diffuse: &str| {
        textured_bindings(ambient, diffuse, |k| matches!(k, BindingKind::Sampler(_)))
    };
    assert_eq!(
        samplers("a.png", "b.png"),
        [(SAMPLER_BINDING, "texture_sampler")]
    );
    assert_eq!(
        samplers("a.png", "clamped.png"),
        [
            (SAMPLER_BINDING, "texture_sampler"),
            (CLAMP_SAMPLER_BINDING, "clamp_sampler")
        ]
    );
    assert_eq!(
        samplers("clamped.png", "clamped2.png"),
        [(CLAMP_SAMPLER_BINDING, "clamp_sampler")]
    );
}

/// The shaders' record is laid out from `LightRecordField`; the host writes
/// `phongc_host::LightRecord`. Each member sits where the host's struct puts it, so the
/// bytes a host writes are the bytes a shader reads (a new member is a compile error
/// in the match).
#[test]
fn the_shaders_light_record_is_the_hosts_byte_for_byte() {
    use crate::LightRecordField as F;
    use phongc_host::LightRecord as R;
    use std::mem::offset_of;
    let layout = crate::light_record_layout();
    assert_eq!(layout.size as usize, phongc_host::RECORD_SIZE);
    assert_eq!(layout.members.len(), F::ALL.len());
    for member in &layout.members {
        let Field::LightRecord(field) = member.field else {
            panic!("a record's member is a record field")
        };
        let host = match field {
            F::Position => offset_of!(R, position),
            F::Ambient => offset_of!(R, ambient),
            F::Diffuse => offset_of!(R, diffuse),
            F::Specular => offset_of!(R, specular),
            F::Attenuation => offset_of!(R, attenuation),
            F::SpotDirection => offset_of!(R, spot_direction),
        };
        assert_eq!(member.offset as usize, host, "{field:?}");
        assert_eq!(member.ty.size(), 16, "{field:?} is a vec4<f32>");
    }
    assert_eq!(
        crate::UNIFORM_RECORD_CAPACITY as usize * phongc_host::RECORD_SIZE,
        16 * 1024 - 16 * 1024 % phongc_host::RECORD_SIZE
    );
}
