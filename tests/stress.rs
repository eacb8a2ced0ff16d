//! Numerical stress: property tests over adversarial inputs, the generated lighting code on
//! the GPU (compute entry point, lavapipe where there is no GPU) against the f64
//! reference. Scenes sit 10⁴ to 10⁶ units from the origin with the camera and lights near
//! the object, and positions are passed camera-relative, as the renderer does. Samples mix
//! grazing angles, zero, NaN, infinite, huge and subnormal normals, near-cancelling
//! normals (what a sliver or degenerate triangle interpolates to), L = −V, points at the
//! light and at the eye; n ranges over 0–16384.
//!
//! Every output must be finite, and within the bound `phongc_tests::accuracy::bound`
//! derives from the WGSL/Vulkan f32 accuracy rules. The reference evaluates the same f32
//! inputs the GPU sees (the scene translated by −eye in f64, then rounded), so the bound
//! covers the arithmetic. That the translation keeps far scenes accurate at all is
//! measured by `cargo bench -p phongc-tests --bench precision` (BENCHMARKS.md).

use glam::DVec3;
use phongc::program::{
    Camera, Coefficient, Light, LightColors, LightKind, LightSource, Material, Mesh, Model, Object,
    PowerForm, Scene, SpecularForm, Spot, Transform, Viewer,
};
use phongc_gpu::Gpu;
use phongc_reference::lighting::Environment;
use phongc_reference::sampling::Textures;
use phongc_tests::XorShift;
use phongc_tests::accuracy::{bound, f32_round, r3, reference_at, rv, sample_floats, unit};
use proptest::prelude::*;
use std::sync::OnceLock;

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(phongc_tests::gpu)
}

/// One generated case.
#[derive(Clone, Debug)]
struct Case {
    /// log₁₀ of the distance from the origin, 4 to 6.
    distance_exponent: f64,
    shininess: f64,
    specular: SpecularForm,
    viewer: Viewer,
    kinds: Vec<LightKind>,
    /// Whether the object's shader reads the lights as run-time records (`lights =
    /// dynamic`; the compute module visits every record of GLSL's uniform array).
    dynamic: bool,
    seed: u64,
}

fn cases() -> impl Strategy<Value = Case> {
    (
        4.0..=6.0f64,
        prop_oneof![Just(0.0), Just(16384.0), 0.0..16384.0f64, 0.0..128.0f64],
        prop_oneof![Just(SpecularForm::Reflect), Just(SpecularForm::Halfway)],
        prop_oneof![Just(Viewer::Local), Just(Viewer::Infinite)],
        prop::collection::vec(
            prop_oneof![
                Just(LightKind::Directional),
                Just(LightKind::POINT),
                Just(LightKind::SPOT),
                Just(LightKind::Point { windowed: true }),
                Just(LightKind::Spot { windowed: true })
            ],
            1..=3,
        ),
        any::<bool>(),
        any::<u64>(),
    )
        .prop_map(
            |(distance_exponent, shininess, specular, viewer, kinds, dynamic, seed)| Case {
                distance_exponent,
                shininess: f32_round(shininess),
                specular,
                viewer,
                kinds,
                dynamic,
                seed,
            },
        )
}

/// The scene in world space, far out, and the same scene translated by −eye and rounded
/// to f32: what the GPU sees.
fn scenes(case: &Case, rng: &mut XorShift) -> (Scene, Scene) {
    let centre = unit(rng) * 10f64.powf(case.distance_exponent);
    let eye_offset = DVec3::new(0.3, 0.2, 3.0);
    let light_offsets = [
        DVec3::new(2.0, 2.0, 1.5),
        DVec3::new(-1.5, 1.0, 2.0),
        DVec3::new(0.0, -2.0, 2.5),
    ];
    let build = |origin: DVec3, round: bool| {
        let at = |p: DVec3| {
            let v = p - origin;
            if round { rv(v) } else { v }
        };
        let lights = case
            .kinds
            .iter()
            .enumerate()
            .map(|(i, kind)| Light {
                name: format!("l{i}"),
                colors: LightColors::single(r3([1.0, 0.9, 0.8])),
                source: match kind {
                    LightKind::Directional => LightSource::Directional {
                        direction: r3([-1.0, -1.0 + i as f64, -1.0]),
                    },
                    LightKind::Point { .. } => LightSource::Point {
                        position: at(centre + light_offsets[i]).to_array(),
                        attenuation: r3([1.0, 0.1, 0.02]),
                        spot: None,
                    },
                    // Aimed at the object, so that the samples fall inside, outside and
                    // on the edge of the cone.
                    LightKind::Spot { .. } => LightSource::Point {
                        position: at(centre + light_offsets[i]).to_array(),
                        attenuation: r3([1.0, 0.1, 0.02]),
                        spot: Some(Spot {
                            direction: r3((-light_offsets[i]).to_array()),
                            cutoff_degrees: 20.0,
                            exponent: 8.0,
                        }),
                    },
                },
                // Past the object's near side and short of its far side, so that the
                // samples fall where the window is 1, in between, and 0.
                range: kind.is_windowed().then(|| 1.1 * light_offsets[i].length()),
            })
            .collect();
        let material = Material {
            name: "m".into(),
            builtin: false,
            emissive: Coefficient::Constant(r3([0.02, 0.01, 0.0])),
            ambient: Coefficient::Constant(r3([0.1745, 0.01175, 0.01175])),
            diffuse: Coefficient::Constant(r3([0.61424, 0.5, 0.04136])),
            specular: Coefficient::Constant(r3([0.727811, 0.626959, 0.4])),
            shininess: case.shininess,
            alpha: 1.0,
            normal_map: None,
            shininess_map: None,
            bump_map: None,
            alpha_map: None,
            alpha_cutoff: None,
        };
        Scene {
            name: "stress".into(),
            ambient: r3([0.2, 0.2, 0.2]),
            background: [0.0; 3],
            viewer: case.viewer,
            output: phongc::program::Output::Linear,
            camera: Camera {
                eye: at(centre + eye_offset).to_array(),
                target: at(centre).to_array(),
                ..Camera::default()
            },
            lights,
            light_budget: phongc::DEFAULT_LIGHT_BUDGET,
            objects: vec![Object {
                name: "o".into(),
                mesh: Mesh::Cube,
                material,
                model: Model::Phong,
                specular: case.specular,
                power: PowerForm::Exact,
                two_sided: false,
                back_material: None,
                separate_specular: false,
                dynamic_lights: case.dynamic,
                auto: None,
                transform: Transform::default(),
            }],
            span: phongc::Span::new(0, 0, 0),
        }
    };
    let world = build(DVec3::ZERO, false);
    let eye = DVec3::from(world.camera.eye);
    (world, build(eye, true))
}

/// Sample `i` around the camera-relative scene's object: (position, normal), f32-exact.
fn sample(rng: &mut XorShift, i: usize, scene: &Scene) -> (DVec3, DVec3) {
    let eye = DVec3::from(scene.camera.eye);
    let target = DVec3::from(scene.camera.target);
    let p = target + unit(rng) * rng.range(0.2, 1.0);
    let l = match scene.lights[0].source {
        LightSource::Directional { direction } => -DVec3::from(direction).normalize(),
        LightSource::Point { position, .. } => (DVec3::from(position) - p).normalize(),
    };
    let light_point = scene.lights.iter().find_map(|l| match l.source {
        LightSource::Point { position, .. } => Some(DVec3::from(position)),
        _ => None,
    });
    let n = unit(rng);
    let (p, n) = match i % 16 {
        0 => (p, DVec3::ZERO),
        1 => (p, DVec3::splat(f64::NAN)),
        2 => (p, DVec3::new(f64::INFINITY, 1.0, 0.0)),
        3 => (p, DVec3::new(1e-40, -1e-41, 0.0)), // subnormal only
        4 => (p, DVec3::new(1e-39, 1.0, 1e-40)),  // subnormal components of a usable normal
        5 => (p, n * 1e35),                       // |N|² overflows: unusable
        6 => (p, l.cross(n)),                     // grazing: N ⊥ L
        7 => (p, l.cross(n).normalize() + 1e-5 * l), // barely lit
        8 => (p, n + (-n + 1e-7 * l)),            // two opposite normals averaged (sliver)
        9 => (light_point.unwrap_or(p), n),       // at the light
        10 => (eye, n),                           // at the eye
        11 => (light_point.map(|q| (q + eye) * 0.5).unwrap_or(p), n), // L = −V
        12 => (p, DVec3::new(f64::NAN, 0.0, 1.0)), // one NaN component: unusable
        13 => (DVec3::new(p.x, f64::NAN, p.z), n), // a NaN position: no V, no point L
        14 => (DVec3::new(p.x, p.y, f64::INFINITY), n), // an infinite one: the same
        _ => (p, n),
    };
    (rv(p), rv(n))
}

const SAMPLES: usize = 64 * 16;

fn check(case: &Case) -> Result<(), TestCaseError> {
    let mut rng = XorShift(case.seed | 1);
    let (world, relative) = scenes(case, &mut rng);
    // The object's shader as every stage derives it: Phong, exact power, the case's
    // specular form, viewer and light kinds.
    let shader = world.object_shader(&world.objects[0]);
    let kinds: &[LightKind] = if case.dynamic { &[] } else { &case.kinds };
    assert_eq!(
        (shader.lights.baked(), shader.specular),
        (kinds, case.specular)
    );
    let mut plan = phongc::plan::plan(&shader);
    if case.dynamic {
        // Every record of a uniform array, as GLSL reads them: the compute module's
        // samples are points anywhere, not fragments with a cluster.
        plan = plan
            .with_record_storage(phongc::plan::RecordStorage::Uniform)
            .expect("a dynamic plan");
    }
    let module = phongc::compute::module(&plan).expect("the compute module validates");
    // The renderer's uniforms: camera-relative, from the world scene.
    let mut uniforms =
        phongc_gpu::uniform_buffers(&world, &world.objects[0], plan.interface(), 1, 1);
    if case.dynamic {
        let eye = DVec3::from(world.camera.eye);
        let records: Vec<_> = world
            .lights
            .iter()
            .map(|l| phongc_gpu::lights::light_record(l, eye))
            .collect();
        uniforms.push((
            phongc::plan::LIGHT_RECORDS_BINDING,
            phongc_host::uniform_bytes(&records).expect("at most 3 lights"),
        ));
    }
    let points: Vec<(DVec3, DVec3)> = (0..SAMPLES)
        .map(|i| sample(&mut rng, i, &relative))
        .collect();
    let floats = sample_floats(points.iter().copied());
    let results = phongc_gpu::run_samples(gpu(), &module.module, &uniforms, &floats).unwrap();
    let textures = Textures::default();
    let env = Environment {
        ambient: DVec3::from(relative.ambient),
        lights: &relative.lights,
        viewer: relative.viewer,
        eye: DVec3::from(relative.camera.eye),
        view_vector: DVec3::from(relative.camera.eye) - DVec3::from(relative.camera.target),
        textures: &textures,
        pick: phongc_reference::sampling::Pick::Middle,
        exponent_pick: phongc_reference::sampling::Pick::Middle,
    };
    let object = &relative.objects[0];
    for (i, ((p, n), gpu_value)) in points.iter().zip(&results).enumerate() {
        let reference = reference_at(object, &env, *p, *n);
        let allowed = bound(&relative, &object.material, case.specular, *p, *n);
        for c in 0..3 {
            let g = f64::from(gpu_value[c]);
            prop_assert!(g.is_finite(), "sample {i}: {g} at p {p:?} n {n:?}");
            let error = (g - reference[c]).abs();
            prop_assert!(
                error <= allowed[c],
                "sample {i} channel {c}: GPU {g} vs {} (error {error:e} > {:e}) at p {p:?} n {n:?}",
                reference[c],
                allowed[c]
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn far_scenes_and_degenerate_inputs_stay_finite_and_within_the_bound(case in cases()) {
        check(&case)?;
    }
}

/// Sliver and degenerate triangles with cancelling, zero, subnormal and huge vertex
/// normals, through the whole renderer: every pixel of the float target is finite and in
/// [0, 1], and the 8-bit image matches the CPU reference like every shipped scene.
#[test]
fn sliver_and_degenerate_triangles_render_finite_and_like_the_reference() {
    let text = "scene slivers {\n ambient = rgb(0.2, 0.2, 0.2)\n camera { eye = (0, 0, 3); fov = 60 }\n\
                light sun { direction = (-1, -1, -1) }\n\
                light lamp { position = (0.5, 0.5, 0.6); attenuation = (0, 0, 1) }\n\
                object a { mesh = \"slivers.obj\"; material = ruby; model = phong }\n\
                object b { mesh = \"slivers.obj\"; material = chrome; model = gouraud; translate = (0, 0, -0.5); rotate = (0, 180, 0) }\n}";
    let dir = phongc_tests::repo_root().join("tests/data");
    let compilation = phongc::compile(vec![phongc::Source {
        name: "slivers.phong".into(),
        text: text.into(),
        dir,
    }]);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    let scene = &compilation.program().unwrap().scenes[0];
    let values = phongc_render::render_gpu::<phongc_gpu::Rgba32Float>(gpu(), scene, 128, 128)
        .unwrap()
        .image;
    assert!(
        values
            .iter()
            .all(|v| v.is_finite() && (0.0..=1.0).contains(v))
    );
    let check = phongc_render::cross_check(gpu(), scene, 128, 128).unwrap();
    assert!(
        check.levels.max_abs <= phongc_render::tolerance::MAX_LEVELS,
        "{} levels off",
        check.levels.max_abs
    );
}

/// An OBJ of `triangles`, each three (position, normal) corners.
fn obj_text(triangles: &[[(DVec3, DVec3); 3]]) -> String {
    let mut text = String::new();
    for t in triangles {
        for (p, _) in t {
            text.push_str(&format!("v {:e} {:e} {:e}\n", p.x, p.y, p.z));
        }
        for (_, n) in t {
            text.push_str(&format!("vn {:e} {:e} {:e}\n", n.x, n.y, n.z));
        }
    }
    for i in 0..triangles.len() {
        let k = 3 * i;
        text.push_str(&format!(
            "f {}//{} {}//{} {}//{}\n",
            k + 1,
            k + 1,
            k + 2,
            k + 2,
            k + 3,
            k + 3
        ));
    }
    text
}

/// A sliver facing the camera: base from `a` to `b`, apex `height` off the base's middle.
fn sliver(a: [f64; 2], b: [f64; 2], height: f64, normals: [DVec3; 3]) -> [(DVec3, DVec3); 3] {
    let (a, b) = (DVec3::new(a[0], a[1], 0.0), DVec3::new(b[0], b[1], 0.0));
    let along = (b - a).normalize_or(DVec3::X);
    let apex = (a + b) * 0.5 + DVec3::new(-along.y, along.x, 0.0) * height;
    [(a, normals[0]), (b, normals[1]), (apex, normals[2])]
}

fn normal_strategy() -> impl Strategy<Value = DVec3> {
    prop_oneof![
        Just(DVec3::ZERO),
        Just(DVec3::Z),
        Just(-DVec3::Z),
        Just(DVec3::new(1e-40, 0.0, 1e-40)),
        Just(DVec3::new(0.0, 1e30, 1e30)),
        (-1.0..1.0f64, -1.0..1.0f64, 0.0..1.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Random sliver triangles, 10⁻⁶ to 10⁻² high (and some of height zero), with
    /// adversarial vertex normals, rendered through the whole pipeline: the float target is
    /// finite and in [0, 1] everywhere, and the 8-bit image is within 2 levels of the
    /// CPU reference wherever it is compared.
    #[test]
    fn random_slivers_render_finite_and_like_the_reference(
        slivers in prop::collection::vec(
            (
                (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
                prop_oneof![Just(0.0), (-6.0..-2.0f64).prop_map(|e| 10f64.powf(e))],
                [normal_strategy(), normal_strategy(), normal_strategy()],
            ),
            1..6,
        ),
        model in prop_oneof![Just("flat"), Just("gouraud"), Just("phong"), Just("blinn")],
    ) {
        let triangles: Vec<_> = slivers
            .iter()
            .map(|&((ax, ay, bx, by), h, normals)| sliver([ax, ay], [bx, by], h, normals))
            .collect();
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.obj"), obj_text(&triangles)).unwrap();
        let text = format!(
            "scene s {{ camera {{ eye = (0, 0, 2.5) }}\n light sun {{ direction = (-1, -1, -1) }}\n\
             light lamp {{ position = (0.2, 0.1, 0.5); attenuation = (0, 0, 1) }}\n\
             object o {{ mesh = \"s.obj\"; material = chrome; model = {model} }} }}"
        );
        let compilation = phongc::compile(vec![phongc::Source {
            name: "s.phong".into(),
            text,
            dir: dir.path().to_path_buf(),
        }]);
        prop_assert!(!compilation.has_errors(), "{}", compilation.render_diagnostics());
        let scene = &compilation.program().unwrap().scenes[0];
        let values = phongc_render::render_gpu::<phongc_gpu::Rgba32Float>(gpu(), scene, 64, 64).unwrap().image;
        let bad: Vec<(usize, f32)> = values.iter().copied().enumerate().filter(|(_, v)| !(v.is_finite() && (0.0..=1.0).contains(v))).take(6).collect();
        prop_assert!(bad.is_empty(), "{bad:?}");
        let check = phongc_render::cross_check(gpu(), scene, 64, 64).unwrap();
        prop_assert!(check.levels.max_abs <= phongc_render::tolerance::MAX_LEVELS, "{} levels off", check.levels.max_abs);
    }
}
