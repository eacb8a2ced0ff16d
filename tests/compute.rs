//! The numerical cross-check: the generated lighting code (the same `shade` function the
//! shaders call, in a compute entry point) evaluated on lavapipe for over a million
//! samples, random and adversarial, against the f64 reference of docs/language.md, "The lighting equation".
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
    Camera, Coefficient, Light, LightColors, LightKind, LightSource, Material, Mesh, Model, Object,
    PowerForm, Scene, Shader, SpecularForm, Spot, Transform, Viewer,
};
use phongc_gpu::Gpu;
use phongc_reference::lighting::Environment;
use phongc_reference::sampling::Textures;
use phongc_tests::XorShift;
use phongc_tests::accuracy::{
    bound, coloured_sample_floats, f32_round, r3, reference_at, rv, sample_floats, unit,
};

const SAMPLES_PER_CONFIG: usize = 768 * 64;

struct Config {
    scene: Scene,
    shader: Shader,
}

fn material(name: &str, specular: f64, shininess: f64, emissive: f64) -> Material {
    Material {
        name: name.into(),
        builtin: false,
        emissive: Coefficient::Constant(r3([emissive, 0.5 * emissive, 0.0])),
        ambient: Coefficient::Constant(r3([0.1745, 0.01175, 0.01175])),
        diffuse: Coefficient::Constant(r3([0.61424, 0.5, 0.04136])),
        specular: Coefficient::Constant(r3([specular, 0.626959, specular * 0.5])),
        shininess: f32_round(shininess),
        alpha: 1.0,
        normal_map: None,
        shininess_map: None,
        bump_map: None,
        alpha_map: None,
        alpha_cutoff: None,
    }
}

/// A scene of one Phong cube lit by `lights`, and its object's shader, with the material
/// baked or (`baked` false) in the uniform.
fn phong_config(
    name: &str,
    (viewer, eye, target): (Viewer, [f64; 3], [f64; 3]),
    lights: Vec<Light>,
    material: Material,
    baked: bool,
    specular: SpecularForm,
) -> Config {
    let scene = Scene {
        name: name.into(),
        ambient: r3([0.2, 0.2, 0.2]),
        background: [0.0; 3],
        viewer,
        output: phongc::program::Output::Linear,
        camera: Camera {
            eye,
            target,
            ..Camera::default()
        },
        lights,
        light_budget: phongc::DEFAULT_LIGHT_BUDGET,
        objects: vec![Object {
            name: "o".into(),
            mesh: Mesh::Cube,
            material: material.clone(),
            model: Model::Phong,
            specular,
            power: PowerForm::Exact,
            two_sided: false,
            back_material: None,
            separate_specular: false,
            dynamic_lights: false,
            auto: None,
            transform: Transform::default(),
        }],
        span: phongc::Span::new(0, 0, 0),
    };
    // The object's shader as every stage derives it, with the material baked or not.
    let mut shader = scene.object_shader(&scene.objects[0]);
    shader.material = baked.then_some(material);
    Config { scene, shader }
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
                vec![LightKind::POINT],
                vec![LightKind::Directional, LightKind::POINT, LightKind::POINT],
            ] {
                for baked in [false, true] {
                    let lights: Vec<Light> = kinds
                        .iter()
                        .enumerate()
                        .map(|(i, kind)| Light {
                            name: format!("l{i}"),
                            colors: LightColors::single(r3([1.0, 0.9 - 0.1 * i as f64, 0.8])),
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
                                LightKind::Point { .. } => LightSource::Point {
                                    position: r3([2.0 - 3.0 * i as f64, 2.0, 1.5]),
                                    attenuation: r3([1.0, 0.1, 0.05 * i as f64]),
                                    spot: None,
                                },
                                LightKind::Spot { .. } => {
                                    unreachable!("spot lights have configs of their own")
                                }
                            },
                            range: None,
                        })
                        .collect();
                    let n = shininess[(k / 2) % shininess.len()];
                    let m = if baked {
                        material("baked", 0.727811, if k % 4 == 1 { 0.0 } else { 76.8 }, 0.05)
                    } else {
                        material("uniform", 0.9, n, 0.0)
                    };
                    out.push(phong_config(
                        &format!("config{k}"),
                        (viewer, eye, target),
                        lights,
                        m,
                        baked,
                        specular,
                    ));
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
        4 => (p, DVec3::new(0.0, 1e-18, 1e-18)), // small but usable (|N| ≥ 1.1e-19)
        5 => (p, DVec3::new(1e18, -2e18, 1e18)), // large but usable (|N| ≤ 1e19)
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
        18 => (p, DVec3::new(0.0, 1e-30, 1e-30)), // |N|² underflows: unusable
        19 => (p, DVec3::new(1e30, -2e30, 1e30)), // |N|² overflows: unusable
        _ => (p, random_normal),
    };
    (rv(p), rv(n))
}

#[test]
fn generated_lighting_matches_the_f64_reference_within_the_derived_bound() {
    let gpu = gpu();
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    let (mut total, mut worst_ratio) = (0usize, 0.0f64);
    for config in configs() {
        let points: Vec<(DVec3, DVec3)> = (0..SAMPLES_PER_CONFIG)
            .map(|i| sample(&mut rng, i, &config.scene))
            .collect();
        worst_ratio = worst_ratio.max(check_samples(&gpu, &config, &points));
        total += points.len();
    }
    println!("{total} samples, worst error / bound {worst_ratio:.3}");
    assert!(total >= 1_000_000);
}

/// Runs `config`'s compute module at `points` and asserts each channel is finite and
/// within the derived bound of the reference; returns the worst error / bound.
fn check_samples(gpu: &Gpu, config: &Config, points: &[(DVec3, DVec3)]) -> f64 {
    let scene = &config.scene;
    let object = &scene.objects[0];
    let plan = phongc::plan::plan(&config.shader);
    let module = phongc::compute::module(&plan).expect("the compute module validates");
    let uniforms = phongc_gpu::uniform_buffers_in(
        phongc_gpu::Space::World,
        scene,
        object,
        plan.interface(),
        1,
        1,
    );
    let floats = sample_floats(points.iter().copied());
    let results = phongc_gpu::run_samples(gpu, &module.module, &uniforms, &floats).unwrap();
    let camera = phongc_scene_camera(scene);
    let env = Environment {
        ambient: DVec3::from(scene.ambient),
        lights: &scene.lights,
        viewer: scene.viewer,
        eye: camera.0,
        view_vector: camera.1,
        textures: &Textures::default(),
        pick: phongc_reference::sampling::Pick::Middle,
        exponent_pick: phongc_reference::sampling::Pick::Middle,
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
    config_worst
}

/// A white-ish directional light from above, left and in front.
fn sun() -> Light {
    Light {
        name: "sun".into(),
        colors: LightColors::single(r3([1.0, 0.9, 0.8])),
        source: LightSource::Directional {
            direction: r3([-1.0, -1.0, -1.0]),
        },
        range: None,
    }
}

/// A spot light at `position` aimed along `axis`, or (`spot` None) a point light there.
fn spot_light(name: &str, position: [f64; 3], spot: Option<Spot>, colors: LightColors) -> Light {
    Light {
        name: name.into(),
        colors,
        source: LightSource::Point {
            position: r3(position),
            attenuation: r3([1.0, 0.1, 0.02]),
            spot,
        },
        range: None,
    }
}

/// A point on the cone of `spot` at `apex`: `t` along a direction at `angle` degrees from
/// the axis (the edge where `angle` is the cutoff).
fn on_cone(apex: DVec3, axis: DVec3, angle_degrees: f64, t: f64, rng: &mut XorShift) -> DVec3 {
    let axis = axis.normalize();
    let across = axis.cross(unit(rng)).normalize();
    let angle = angle_degrees.to_radians();
    apex + (axis * angle.cos() + across * angle.sin()) * t
}

#[test]
fn spot_cones_and_separate_light_colours_match_the_reference_within_the_derived_bound() {
    let gpu = gpu();
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let apex = DVec3::new(0.5, 2.5, 1.0);
    let axis = rv(DVec3::new(-0.2, -1.0, -0.3));
    let separate = LightColors {
        ambient: r3([0.3, 0.2, 0.1]),
        diffuse: r3([0.9, 0.8, 0.6]),
        specular: r3([0.2, 0.5, 1.0]),
    };
    let single = LightColors::single(r3([1.0, 0.9, 0.8]));
    let mut total = 0;
    let mut worst = 0.0f64;
    // Cutoff 0 (only the axis), a narrow cone, GL's widest (90) and GL's "no cone" (180:
    // a point light); exponents 0, 1, 40 and 128.
    for (cutoff, exponent) in [
        (0.0, 0.0),
        (25.0, 0.0),
        (25.0, 40.0),
        (90.0, 1.0),
        (90.0, 128.0),
        (180.0, 0.0),
    ] {
        for colors in [single, separate] {
            for specular in [SpecularForm::Reflect, SpecularForm::Halfway] {
                let spot = (cutoff < 180.0).then_some(Spot {
                    direction: axis.to_array(),
                    cutoff_degrees: cutoff,
                    exponent,
                });
                let lights = vec![spot_light("spot", apex.to_array(), spot, colors), sun()];
                let view = (Viewer::Local, r3([0.3, 0.2, 4.0]), [0.0; 3]);
                let m = material("m", 0.727811, 32.0, 0.05);
                for baked in [false, true] {
                    let config = phong_config(
                        &format!("spot{cutoff}/{exponent}"),
                        view,
                        lights.clone(),
                        m.clone(),
                        baked,
                        specular,
                    );
                    let edge = cutoff.min(90.0);
                    let points: Vec<(DVec3, DVec3)> = (0..4096)
                        .map(|i| {
                            let t = rng.range(0.5, 4.0);
                            let p = match i % 8 {
                                // On the edge, just inside and just outside it.
                                0 => on_cone(apex, axis, edge, t, &mut rng),
                                1 => on_cone(apex, axis, (edge - 1e-3).max(0.0), t, &mut rng),
                                2 => on_cone(apex, axis, edge + 1e-3, t, &mut rng),
                                // On the axis: D parallel to −L.
                                3 => apex + axis.normalize() * t,
                                // At the apex: L = 0.
                                4 => apex,
                                _ => on_cone(apex, axis, rng.range(0.0, 100.0), t, &mut rng),
                            };
                            let n = match i % 3 {
                                0 => (apex - p).normalize_or_zero(),
                                _ => unit(&mut rng),
                            };
                            (rv(p), rv(n))
                        })
                        .collect();
                    worst = worst.max(check_samples(&gpu, &config, &points));
                    total += points.len();
                }
            }
        }
    }
    println!("{total} spot samples, worst error / bound {worst:.3}");
}

/// The Vulkan adapter, or a failure that says how to install one (never a skip).
fn gpu() -> Gpu {
    Gpu::new().unwrap_or_else(|e| {
        panic!("this test needs a Vulkan adapter: {e}\nOn Debian: apt-get install mesa-vulkan-drivers libvulkan1")
    })
}

/// The eye and eye − target, as the renderer computes them.
fn phongc_scene_camera(scene: &Scene) -> (DVec3, DVec3) {
    let eye = DVec3::from(scene.camera.eye);
    (eye, eye - DVec3::from(scene.camera.target))
}

/// The values that stress an input: NaN, both infinities, a subnormal, the largest f32.
const HOSTILE: [f64; 5] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e-40, 3.4e38];

/// `v` with component `i` replaced by `value`.
fn with(v: DVec3, i: usize, value: f64) -> DVec3 {
    let mut a = v.to_array();
    a[i] = value;
    DVec3::from_array(a)
}

/// A Phong object lit by a directional and a point light, seen from a local viewer; its
/// diffuse coefficient is the vertex colour, or (`uniform`) every coefficient comes from
/// the material uniform.
fn hostile_config(specular: SpecularForm, uniform: bool) -> Config {
    let mut m = material("m", 0.7, 32.0, 0.05);
    if !uniform {
        m.diffuse = Coefficient::VertexColor(r3([0.6, 0.5, 0.4]));
    }
    let lights = vec![
        sun(),
        Light {
            name: "bulb".into(),
            // A spot light with separate colours, so that every member the newer features
            // add is among those poked.
            colors: LightColors {
                ambient: r3([0.1, 0.1, 0.2]),
                diffuse: r3([0.8, 0.8, 1.0]),
                specular: r3([1.0, 1.0, 0.9]),
            },
            source: LightSource::Point {
                position: r3([2.0, 2.0, 1.5]),
                attenuation: r3([1.0, 0.1, 0.05]),
                spot: Some(Spot {
                    direction: r3([-2.0, -2.0, -1.5]),
                    cutoff_degrees: 60.0,
                    exponent: 4.0,
                }),
            },
            range: None,
        },
    ];
    let view = (Viewer::Local, r3([0.3, 0.2, 4.0]), [0.0; 3]);
    phong_config("hostile", view, lights, m, !uniform, specular)
}

/// Runs `config`'s compute module over samples of (position, normal, vertex colour).
fn run(gpu: &Gpu, config: &Config, samples: &[[DVec3; 3]]) -> Vec<[f32; 4]> {
    let plan = phongc::plan::plan(&config.shader);
    let module = phongc::compute::module(&plan).expect("the compute module validates");
    let uniforms = phongc_gpu::uniform_buffers_in(
        phongc_gpu::Space::World,
        &config.scene,
        &config.scene.objects[0],
        plan.interface(),
        1,
        1,
    );
    let mut floats = coloured_sample_floats(samples.iter().copied());
    let padded = samples
        .len()
        .next_multiple_of(phongc::compute::WORKGROUP_SIZE as usize);
    floats.resize(padded * phongc::compute::SAMPLE_FLOATS, 0.0);
    phongc_gpu::run_samples(gpu, &module.module, &uniforms, &floats).expect("the samples run")
}

/// NaN, ±∞, a subnormal and the largest f32 in one component of every input the
/// interface can receive. Attributes (the world position, the normal, the vertex colour)
/// are geometry, which docs/language.md's "The lighting equation" rules cover: the GPU gives the reference's result (NaN
/// and overflow vanish through the documented guards; a NaN channel is 0) within the
/// derived bound. Uniforms are the host's: a non-finite one must still give a finite
/// colour in [0, 1] (guards.rs leaves which one unspecified).
#[test]
fn nan_infinities_and_subnormals_on_every_input_give_the_documented_result() {
    let gpu = gpu();
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let mut checked = 0;
    for specular in [SpecularForm::Reflect, SpecularForm::Halfway] {
        // Attributes, with the vertex colour as kd.
        let config = hostile_config(specular, false);
        let mut samples = Vec::new();
        for _ in 0..8 {
            let p = DVec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            let (n, color) = (unit(&mut rng), DVec3::new(0.9, 0.6, 0.3));
            for &value in &HOSTILE {
                for i in 0..3 {
                    samples.push([rv(with(p, i, value)), rv(n), color]);
                    samples.push([rv(p), rv(with(n, i, value)), color]);
                    samples.push([rv(p), rv(n), rv(with(color, i, value))]);
                }
            }
        }
        let results = run(&gpu, &config, &samples);
        let scene = &config.scene;
        let object = &scene.objects[0];
        let env = Environment {
            ambient: DVec3::from(scene.ambient),
            lights: &scene.lights,
            viewer: scene.viewer,
            eye: DVec3::from(scene.camera.eye),
            view_vector: DVec3::from(scene.camera.eye),
            textures: &Textures::default(),
            pick: phongc_reference::sampling::Pick::Middle,
            exponent_pick: phongc_reference::sampling::Pick::Middle,
        };
        for (sample, gpu_value) in samples.iter().zip(&results) {
            let [p, n, color] = *sample;
            let point = phongc_reference::lighting::SurfacePoint {
                position: p,
                normal: n,
                vertex_color: color,
                uv: glam::DVec2::ZERO,
                footprint: None,
            };
            let reference = phongc_reference::lighting::shade(
                &object.material,
                Model::Phong,
                specular,
                PowerForm::Exact,
                &env,
                &point,
            );
            let allowed = bound(scene, &object.material, specular, p, n);
            for c in 0..3 {
                let g = f64::from(gpu_value[c]);
                assert!(
                    g.is_finite() && (0.0..=1.0).contains(&g),
                    "{specular:?}: {g} at p {p:?} n {n:?} colour {color:?}"
                );
                assert!(
                    (g - reference[c]).abs() <= allowed[c],
                    "{specular:?} channel {c}: GPU {g} vs reference {} at p {p:?} n {n:?} colour {color:?}",
                    reference[c]
                );
                checked += 1;
            }
        }

        // Uniforms: one hostile component at a time, in each member the host fills.
        let point = [[
            rv(DVec3::new(0.2, -0.1, 0.3)),
            rv(DVec3::new(0.3, 0.4, 0.85)),
            DVec3::ONE,
        ]];
        type Poke = fn(&mut Scene, usize, f64);
        let pokes: [(&str, Poke); 14] = [
            ("ambient", |s, i, v| s.ambient[i] = v),
            ("eye", |s, i, v| s.camera.eye[i] = v),
            ("light colour", |s, i, v| {
                s.lights[0].colors.diffuse[i] = v;
                s.lights[0].colors.specular[i] = v;
            }),
            ("light ambient", |s, i, v| s.lights[1].colors.ambient[i] = v),
            ("light specular", |s, i, v| {
                s.lights[1].colors.specular[i] = v
            }),
            ("spot direction", |s, i, v| {
                if let LightSource::Point {
                    spot: Some(spot), ..
                } = &mut s.lights[1].source
                {
                    spot.direction[i] = v;
                }
            }),
            ("spot cutoff", |s, _, v| {
                if let LightSource::Point {
                    spot: Some(spot), ..
                } = &mut s.lights[1].source
                {
                    spot.cutoff_degrees = v;
                }
            }),
            ("spot exponent", |s, _, v| {
                if let LightSource::Point {
                    spot: Some(spot), ..
                } = &mut s.lights[1].source
                {
                    spot.exponent = v;
                }
            }),
            ("point position", |s, i, v| {
                if let LightSource::Point { position, .. } = &mut s.lights[1].source {
                    position[i] = v;
                }
            }),
            ("attenuation", |s, i, v| {
                if let LightSource::Point { attenuation, .. } = &mut s.lights[1].source {
                    attenuation[i] = v;
                }
            }),
            ("emissive", |s, i, v| {
                let m = &mut s.objects[0].material;
                let mut c = m.emissive.factor();
                c[i] = v;
                m.emissive = Coefficient::Constant(c);
            }),
            ("diffuse", |s, i, v| {
                s.objects[0].material.diffuse =
                    Coefficient::Constant(with(DVec3::splat(0.5), i, v).to_array())
            }),
            ("specular", |s, i, v| {
                let m = &mut s.objects[0].material;
                let mut c = m.specular.factor();
                c[i] = v;
                m.specular = Coefficient::Constant(c);
            }),
            ("shininess", |s, _, v| s.objects[0].material.shininess = v),
        ];
        for (what, poke) in pokes {
            for &value in &HOSTILE {
                for i in 0..3 {
                    let mut config = hostile_config(specular, true);
                    poke(&mut config.scene, i, value);
                    let g = run(&gpu, &config, &point)[0];
                    for c in g.iter().take(3) {
                        assert!(
                            c.is_finite() && (0.0..=1.0).contains(c),
                            "{specular:?}: {what}[{i}] = {value:e} gives {g:?}"
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    // 2 forms × (8 points × 5 values × 3 components × 3 attributes + 14 members × 5 values
    // × 3 components), 3 channels each.
    assert_eq!(checked, 2 * (8 * 5 * 3 * 3 + 14 * 5 * 3) * 3);
}

/// Two-sided lighting per pixel: front and back faces (the fourth field's z is the face),
/// a back material of other coefficients, and back faces seen edge-on (N ⊥ V), where
/// either face's answer must still be the reference's for that face.
#[test]
fn two_sided_back_faces_match_the_reference_lit_with_the_back_material_and_n_negated() {
    let gpu = gpu();
    let mut rng = XorShift(0x2f6b_1c0d_93a4_5e77);
    let eye = r3([0.3, 0.2, 4.0]);
    let lights = vec![
        sun(),
        spot_light(
            "lamp",
            [0.0, -2.5, 1.0],
            None,
            LightColors::single(r3([0.8, 0.8, 1.0])),
        ),
    ];
    let mut worst = 0.0f64;
    for specular in [SpecularForm::Reflect, SpecularForm::Halfway] {
        for back in [None, Some(material("back", 0.3, 8.0, 0.02))] {
            let front = material("front", 0.727811, 32.0, 0.05);
            let mut config = phong_config(
                "two_sided",
                (Viewer::Local, eye, [0.0; 3]),
                lights.clone(),
                front,
                true,
                specular,
            );
            config.shader.two_sided = true;
            config.shader.back_material = back.clone();
            config.scene.objects[0].two_sided = true;
            config.scene.objects[0].back_material = back.clone();
            let object = &config.scene.objects[0];
            let env = Environment {
                ambient: DVec3::from(config.scene.ambient),
                lights: &config.scene.lights,
                viewer: config.scene.viewer,
                eye: DVec3::from(eye),
                view_vector: DVec3::from(eye),
                textures: &Textures::default(),
                pick: phongc_reference::sampling::Pick::Middle,
                exponent_pick: phongc_reference::sampling::Pick::Middle,
            };
            let samples: Vec<(DVec3, DVec3, bool)> = (0..4096)
                .map(|i| {
                    let p = DVec3::new(
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                    );
                    let n = match i % 4 {
                        // Edge-on: N ⊥ V.
                        0 => (DVec3::from(eye) - p).cross(unit(&mut rng)).normalize(),
                        _ => unit(&mut rng),
                    };
                    (rv(p), rv(n), i % 2 == 1)
                })
                .collect();
            let plan = phongc::plan::plan(&config.shader);
            let module = phongc::compute::module(&plan).expect("the compute module validates");
            let uniforms = phongc_gpu::uniform_buffers_in(
                phongc_gpu::Space::World,
                &config.scene,
                object,
                plan.interface(),
                1,
                1,
            );
            let mut floats = Vec::new();
            for &(p, n, back_face) in &samples {
                let facing = if back_face { 1.0 } else { 0.0 };
                for v in [p, n, DVec3::ONE] {
                    floats.extend([v.x as f32, v.y as f32, v.z as f32, 0.0]);
                }
                floats.extend([0.0, 0.0, facing, 0.0]);
            }
            let results =
                phongc_gpu::run_samples(&gpu, &module.module, &uniforms, &floats).unwrap();
            for ((p, n, back_face), g) in samples.iter().zip(&results) {
                let (m, normal) = match (back_face, &back) {
                    (false, _) => (&object.material, *n),
                    (true, Some(b)) => (b, -*n),
                    (true, None) => (&object.material, -*n),
                };
                let point = phongc_reference::lighting::SurfacePoint {
                    position: *p,
                    normal,
                    vertex_color: DVec3::ONE,
                    uv: glam::DVec2::ZERO,
                    footprint: None,
                };
                let reference = phongc_reference::lighting::shade(
                    m,
                    Model::Phong,
                    specular,
                    PowerForm::Exact,
                    &env,
                    &point,
                );
                let allowed = bound(&config.scene, m, specular, *p, normal);
                for c in 0..3 {
                    let error = (f64::from(g[c]) - reference[c]).abs();
                    assert!(
                        error <= allowed[c],
                        "{specular:?} back {back_face} channel {c}: GPU {} vs reference {} at p {p:?} n {n:?}",
                        g[c],
                        reference[c]
                    );
                    worst = worst.max(error / allowed[c]);
                }
            }
        }
    }
    println!("worst error / bound {worst:.3}");
}
