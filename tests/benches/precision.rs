//! f32 error of the generated lighting code against the f64 reference of the exact scene,
//! as the scene moves away from the origin and as the shininess grows, with positions
//! passed in world space (before) and camera-relative (after, what the renderer does).
//!
//! The unit sphere is sampled at 4096 points with exact normals, and evaluated by the
//! shader's own `shade` function in a compute entry point. The reference evaluates the
//! unrounded f64 scene, so the error includes the rounding of the inputs to f32, which is
//! what camera-relative positions fix.
//!
//! Run: `cargo bench -p phongc-tests --bench precision` (prints two markdown tables).

use glam::DVec3;
use phongc::program::{
    Camera, Coefficient, Light, LightColors, LightSource, Material, Mesh, Model, Object, PowerForm,
    Scene, SpecularForm, Transform, Viewer,
};
use phongc_gpu::{Gpu, Space};
use phongc_reference::lighting::Environment;
use phongc_reference::sampling::Textures;
use phongc_tests::accuracy::{reference_at, sample_floats};

const SIDE: usize = 64;

fn scene(centre: DVec3, shininess: f64) -> Scene {
    Scene {
        name: "precision".into(),
        ambient: [0.2; 3],
        background: [0.0; 3],
        viewer: Viewer::Local,
        output: phongc::program::Output::Linear,
        camera: Camera {
            eye: (centre + DVec3::new(0.0, 0.0, 3.0)).to_array(),
            target: centre.to_array(),
            ..Camera::default()
        },
        lights: vec![
            Light {
                name: "sun".into(),
                colors: LightColors::single([1.0; 3]),
                source: LightSource::Directional {
                    direction: [-1.0, -1.0, -1.0],
                },
                range: None,
            },
            Light {
                name: "lamp".into(),
                colors: LightColors::single([0.6; 3]),
                source: LightSource::Point {
                    position: (centre + DVec3::new(2.0, 2.0, 2.0)).to_array(),
                    attenuation: [1.0, 0.0, 0.0],
                    spot: None,
                },
                range: None,
            },
        ],
        light_budget: phongc::DEFAULT_LIGHT_BUDGET,
        objects: vec![Object {
            name: "ball".into(),
            mesh: Mesh::Sphere {
                slices: 8,
                stacks: 4,
            },
            material: Material {
                name: "shiny".into(),
                builtin: false,
                emissive: Coefficient::Constant([0.0; 3]),
                ambient: Coefficient::Constant([0.1; 3]),
                diffuse: Coefficient::Constant([0.4, 0.3, 0.3]),
                specular: Coefficient::Constant([0.8; 3]),
                shininess,
                alpha: 1.0,
                normal_map: None,
                shininess_map: None,
                bump_map: None,
                alpha_map: None,
                alpha_cutoff: None,
            },
            model: Model::Phong,
            specular: SpecularForm::Reflect,
            power: PowerForm::Exact,
            two_sided: false,
            back_material: None,
            separate_specular: false,
            dynamic_lights: false,
            auto: None,
            transform: Transform {
                translate: centre.to_array(),
                ..Transform::default()
            },
        }],
        span: phongc::Span::new(0, 0, 0),
    }
}

/// (max, RMS) error in 8-bit levels over the sphere's front half.
fn error(gpu: &Gpu, scene: &Scene, space: Space) -> (f64, f64) {
    let object = &scene.objects[0];
    // The object's shader as every stage derives it: Phong, exact power, the scene's lights.
    let shader = scene.object_shader(object);
    let plan = phongc::plan::plan(&shader);
    let module = phongc::compute::module(&plan).expect("validates");
    let uniforms = phongc_gpu::uniform_buffers_in(space, scene, object, plan.interface(), 1, 1);
    let centre = DVec3::from(object.transform.translate);
    let eye = DVec3::from(scene.camera.eye);
    let origin = match space {
        Space::World => DVec3::ZERO,
        Space::CameraRelative => eye,
    };
    // Points of the hemisphere facing the eye, on a latitude-longitude grid.
    let mut points = Vec::with_capacity(SIDE * SIDE);
    for i in 0..SIDE {
        for j in 0..SIDE {
            let theta = std::f64::consts::PI * (i as f64 + 0.5) / SIDE as f64;
            let phi = std::f64::consts::PI * (j as f64 + 0.5) / SIDE as f64;
            let n = DVec3::new(
                theta.cos(),
                phi.cos() * theta.sin(),
                phi.sin() * theta.sin(),
            );
            points.push((centre + n, n));
        }
    }
    let floats = sample_floats(points.iter().map(|&(p, n)| (p - origin, n)));
    let results = phongc_gpu::run_samples(gpu, &module.module, &uniforms, &floats).expect("runs");
    let textures = Textures::default();
    let env = Environment {
        ambient: DVec3::from(scene.ambient),
        lights: &scene.lights,
        viewer: scene.viewer,
        eye,
        view_vector: eye - centre,
        textures: &textures,
        pick: phongc_reference::sampling::Pick::Middle,
        exponent_pick: phongc_reference::sampling::Pick::Middle,
    };
    let (mut max, mut sum) = (0.0f64, 0.0);
    for ((p, n), g) in points.iter().zip(&results) {
        let exact = reference_at(object, &env, *p, *n);
        for c in 0..3 {
            let e = 255.0 * (f64::from(g[c]) - exact[c]).abs();
            max = max.max(e);
            sum += e * e;
        }
    }
    (max, (sum / (3 * points.len()) as f64).sqrt())
}

fn main() {
    let gpu = Gpu::new().expect("a Vulkan adapter");
    println!(
        "adapter: {}; {} samples per row; errors in 8-bit levels (max / RMS)\n",
        gpu.adapter,
        SIDE * SIDE
    );
    println!("| distance from the origin | world space (before) | camera-relative (after) |");
    println!("|---:|---:|---:|");
    let direction = DVec3::new(0.6, 0.48, 0.64);
    for distance in [0.0, 1e2, 1e3, 1e4, 1e5, 1e6] {
        let s = scene(direction * distance, 76.8);
        let (bm, br) = error(&gpu, &s, Space::World);
        let (am, ar) = error(&gpu, &s, Space::CameraRelative);
        println!("| {distance:e} | {bm:.4} / {br:.1e} | {am:.4} / {ar:.1e} |");
    }
    println!("\n| shininess | at the origin | 10⁴ away, world space | 10⁴ away, camera-relative |");
    println!("|---:|---:|---:|---:|");
    for n in [1.0, 10.0, 76.8, 128.0, 1024.0, 16384.0] {
        let (om, or) = error(&gpu, &scene(DVec3::ZERO, n), Space::CameraRelative);
        let far = scene(direction * 1e4, n);
        let (bm, br) = error(&gpu, &far, Space::World);
        let (am, ar) = error(&gpu, &far, Space::CameraRelative);
        println!("| {n} | {om:.4} / {or:.1e} | {bm:.4} / {br:.1e} | {am:.4} / {ar:.1e} |");
    }
}
