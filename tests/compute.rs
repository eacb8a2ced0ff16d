//! The numerical cross-check: the generated lighting code (the same `shade` function the
//! shaders call, in a compute entry point) evaluated on lavapipe for over a million
//! samples, random and adversarial, against the f64 reference of SPEC §2.
//!
//! Every output must be finite and, per channel, within a bound composed from the
//! accuracy the WGSL and Vulkan specs promise for f32 (`inverseSqrt` 2 ULP, division 2.5
//! ULP, `log2` 2⁻²¹ absolute near 1, `exp2` 3 + 2|y| ULP, `pow` = `exp2(n · log2 x)`)
//! along the computation, scaled with the shininess; see [`bound`].
//!
//! Inputs are rounded to f32 first, so both sides see the same numbers: the bound covers
//! the arithmetic, not the inputs.

use glam::DVec3;
use phongc::program::{
    Camera, Coefficient, Light, LightKind, LightSource, Material, Mesh, Model, Object, PowerForm,
    Scene, Shader, ShaderOrigin, SpecularForm, Transform, Viewer,
};
use phongc_gpu::Gpu;
use phongc_reference::lighting::Environment;
use phongc_reference::sampling::Textures;
use phongc_tests::XorShift;
use phongc_tests::accuracy::{bound, f32_round, r3, reference_at, rv, sample_floats, unit};

const SAMPLES_PER_CONFIG: usize = 768 * 64;

struct Config {
    scene: Scene,
    shader: Shader,
}

fn material(name: &str, specular: f64, shininess: f64, emissive: f64) -> Material {
    Material {
        name: name.into(),
        builtin: false,
        emissive: r3([emissive, 0.5 * emissive, 0.0]),
        ambient: Coefficient::Constant(r3([0.1745, 0.01175, 0.01175])),
        diffuse: Coefficient::Constant(r3([0.61424, 0.5, 0.04136])),
        specular: r3([specular, 0.626959, specular * 0.5]),
        shininess: f32_round(shininess),
    }
}

fn configs() -> Vec<Config> {
    let shininess = [0.0, 1.0, 10.0, 76.8, 128.0, 16384.0];
    let eye = r3([0.3, 0.2, 4.0]);
    let target = [0.0; 3];
    let mut out = Vec::new();
    let mut k = 0;
    for specular in [SpecularForm::Reflect, SpecularForm::Halfway] {
        for viewer in [Viewer::Local, Viewer::Infinite] {
            for kinds in [
                vec![LightKind::Directional],
                vec![LightKind::Point],
                vec![LightKind::Directional, LightKind::Point, LightKind::Point],
            ] {
                for baked in [false, true] {
                    let lights: Vec<Light> = kinds
                        .iter()
                        .enumerate()
                        .map(|(i, kind)| Light {
                            name: format!("l{i}"),
                            color: r3([1.0, 0.9 - 0.1 * i as f64, 0.8]),
                            source: match kind {
                                // Halfway + infinite viewer + this light: L = −V everywhere.
                                LightKind::Directional
                                    if specular == SpecularForm::Halfway
                                        && viewer == Viewer::Infinite
                                        && kinds.len() == 1 =>
                                {
                                    LightSource::Directional { direction: eye }
                                }
                                LightKind::Directional => LightSource::Directional {
                                    direction: r3([-1.0, -1.0, -1.0]),
                                },
                                LightKind::Point => LightSource::Point {
                                    position: r3([2.0 - 3.0 * i as f64, 2.0, 1.5]),
                                    attenuation: r3([1.0, 0.1, 0.05 * i as f64]),
                                },
                            },
                        })
                        .collect();
                    let n = shininess[(k / 2) % shininess.len()];
                    let m = if baked {
                        material("baked", 0.727811, if k % 4 == 1 { 0.0 } else { 76.8 }, 0.05)
                    } else {
                        material("uniform", 0.9, n, 0.0)
                    };
                    let scene = Scene {
                        name: format!("config{k}"),
                        ambient: r3([0.2, 0.2, 0.2]),
                        background: [0.0; 3],
                        viewer,
                        camera: Camera {
                            eye,
                            target,
                            ..Camera::default()
                        },
                        lights,
                        objects: vec![Object {
                            name: "o".into(),
                            mesh: Mesh::Cube,
                            material: m.clone(),
                            model: Model::Phong,
                            specular,
                            power: PowerForm::Exact,
                            auto: None,
                            transform: Transform::default(),
                        }],
                        span: phongc::Span::new(0, 0, 0),
                    };
                    let shader = Shader {
                        name: scene.name.clone(),
                        origin: ShaderOrigin::Declared,
                        material: baked.then_some(m),
                        model: Model::Phong,
                        specular,
                        power: PowerForm::Exact,
                        lights: kinds.clone(),
                        viewer,
                        span: phongc::Span::new(0, 0, 0),
                    };
                    out.push(Config { scene, shader });
                    k += 1;
                }
            }
        }
    }
    out
}

/// Sample `i` of a configuration: (position, normal), f32-exact.
fn sample(rng: &mut XorShift, i: usize, scene: &Scene) -> (DVec3, DVec3) {
    let eye = DVec3::from(scene.camera.eye);
    let first_point = scene.lights.iter().find_map(|l| match l.source {
        LightSource::Point { position, .. } => Some(DVec3::from(position)),
        _ => None,
    });
    let l0 = match scene.lights[0].source {
        LightSource::Directional { direction: d } => -DVec3::from(d).normalize(),
        LightSource::Point { position, .. } => DVec3::from(position).normalize(),
    };
    let p = DVec3::new(
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
    );
    let random_normal = unit(rng) * 10f64.powf(rng.range(-3.0, 3.0));
    let (p, n) = match i % 32 {
        0 => (p, DVec3::ZERO),
        1 => (p, DVec3::splat(f64::NAN)),
        2 => (p, DVec3::new(f64::INFINITY, 0.0, 0.0)),
        3 => (p, DVec3::new(1e-40, 0.0, 0.0)), // subnormal only: unusable
        4 => (p, DVec3::new(0.0, 1e-30, 1e-30)), // tiny but normal: usable
        5 => (p, DVec3::new(1e30, -2e30, 1e30)), // huge: usable
        6 => (p, l0),                          // N = L
        7 => (p, -l0),                         // N = −L
        8 => (p, l0.cross(unit(rng))),         // grazing: N ⊥ L
        9 => (p, (l0.cross(unit(rng)).normalize() + 1e-4 * l0)), // just lit
        10 => (first_point.unwrap_or(p), unit(rng)), // at the light: L = 0
        11 => (eye, unit(rng)),                // at the eye: V = 0
        12 => (first_point.map(|q| (q + eye) * 0.5).unwrap_or(p), unit(rng)), // L = −V
        13 => (p * 1e6, unit(rng)),            // far from the origin
        14 => (p * 1e19, unit(rng)),
        // One NaN component: `max` may pass over it (SPIR-V leaves FMax with a NaN
        // operand undefined), so only a comparison per component rejects it.
        15 => (p, DVec3::new(f64::NAN, 0.0, 1.0)),
        16 => (p, DVec3::new(0.0, 1.0, f64::NAN)),
        17 => (p, DVec3::new(1.0, f64::NAN, f64::INFINITY)),
        _ => (p, random_normal),
    };
    (rv(p), rv(n))
}

#[test]
fn generated_lighting_matches_the_f64_reference_within_the_derived_bound() {
    let gpu = Gpu::new().unwrap_or_else(|e| {
        panic!("this test needs a Vulkan adapter: {e}\nOn Debian: apt-get install mesa-vulkan-drivers libvulkan1")
    });
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    let (mut total, mut worst_ratio) = (0usize, 0.0f64);
    for config in configs() {
        let scene = &config.scene;
        let object = &scene.objects[0];
        let plan = phongc::plan::plan(&config.shader);
        let module = phongc::compute_module(&plan).expect("the compute module validates");
        let uniforms = phongc_gpu::uniform_buffers_in(
            phongc_gpu::Space::World,
            scene,
            object,
            plan.interface(),
            1,
            1,
        );
        let points: Vec<(DVec3, DVec3)> = (0..SAMPLES_PER_CONFIG)
            .map(|i| sample(&mut rng, i, scene))
            .collect();
        let floats = sample_floats(points.iter().copied());
        let results = phongc_gpu::run_samples(&gpu, &module.module, &uniforms, &floats).unwrap();
        let camera = phongc_scene_camera(scene);
        let env = Environment {
            ambient: DVec3::from(scene.ambient),
            lights: &scene.lights,
            viewer: scene.viewer,
            eye: camera.0,
            view_vector: camera.1,
            textures: &Textures::default(),
        };
        let mut config_worst = 0.0f64;
        for (i, ((p, n), gpu_value)) in points.iter().zip(&results).enumerate() {
            let reference = reference_at(object, &env, *p, *n);
            let allowed = bound(scene, &object.material, object.specular, *p, *n);
            for c in 0..3 {
                let g = f64::from(gpu_value[c]);
                assert!(
                    g.is_finite(),
                    "{} sample {i}: {g} for p {p:?} n {n:?}",
                    scene.name
                );
                let error = (g - reference[c]).abs();
                assert!(
                    error <= allowed[c],
                    "{} sample {i} channel {c}: GPU {g} vs reference {} (error {error:e} > bound {:e}) at p {p:?} n {n:?}, shininess {}",
                    scene.name,
                    reference[c],
                    allowed[c],
                    object.material.shininess
                );
                config_worst = config_worst.max(error / allowed[c]);
            }
        }
        println!(
            "{:<9} {:?}/{:?}/{} lights, n = {:<7} {}: worst error / bound = {config_worst:.3}",
            scene.name,
            object.specular,
            scene.viewer,
            scene.lights.len(),
            object.material.shininess as f32,
            if config.shader.material.is_some() {
                "baked"
            } else {
                "uniform"
            }
        );
        worst_ratio = worst_ratio.max(config_worst);
        total += points.len();
    }
    println!("{total} samples, worst error / bound {worst_ratio:.3}");
    assert!(total >= 1_000_000);
}

/// The eye and eye − target, as the renderer computes them.
fn phongc_scene_camera(scene: &Scene) -> (DVec3, DVec3) {
    let eye = DVec3::from(scene.camera.eye);
    (eye, eye - DVec3::from(scene.camera.target))
}
