//! Ground truth: the analytic unit sphere, ray-cast through every pixel centre in f64, with
//! the exact normal N = P and the exact power: the limit of infinite tessellation.

use glam::{DVec2, DVec3, DVec4};
use phongc::program::{Model, PowerForm, Scene};
use phongc_reference::lighting::{Environment, SurfacePoint, shade};
use phongc_reference::sampling::Textures;

/// Per pixel (rows from the top), the exact colour where the ray hits the sphere.
pub fn analytic_sphere(scene: &Scene, size: u32) -> Vec<Option<DVec3>> {
    let camera = phongc_scene::camera_matrices(&scene.camera, size, size);
    let inverse = camera.view_projection.inverse();
    let textures = Textures::default();
    let env = Environment {
        ambient: DVec3::from(scene.ambient),
        lights: &scene.lights,
        viewer: scene.viewer,
        eye: camera.eye,
        view_vector: camera.view_vector,
        textures: &textures,
        pick: phongc_reference::sampling::Pick::Middle,
        exponent_pick: phongc_reference::sampling::Pick::Middle,
    };
    let object = &scene.objects[0];
    let unproject = |x: f64, y: f64, z: f64| {
        let p = inverse * DVec4::new(x, y, z, 1.0);
        p.truncate() / p.w
    };
    let mut out = Vec::with_capacity((size * size) as usize);
    for py in 0..size {
        for px in 0..size {
            let x = (f64::from(px) + 0.5) / f64::from(size) * 2.0 - 1.0;
            let y = 1.0 - (f64::from(py) + 0.5) / f64::from(size) * 2.0;
            let (near, far) = (unproject(x, y, 0.0), unproject(x, y, 1.0));
            let direction = (far - near).normalize();
            // |o + t·d|² = 1 with |d| = 1.
            let origin = camera.eye;
            let b = origin.dot(direction);
            let c = origin.length_squared() - 1.0;
            let discriminant = b * b - c;
            out.push((discriminant >= 0.0).then(|| {
                let t = -b - discriminant.sqrt();
                let p = origin + t * direction;
                let point = SurfacePoint {
                    position: p,
                    normal: p,
                    vertex_color: DVec3::ONE,
                    uv: DVec2::ZERO,
                    footprint: None,
                };
                shade(
                    &object.material,
                    Model::Phong,
                    object.specular,
                    PowerForm::Exact,
                    &env,
                    &point,
                )
            }));
        }
    }
    out
}
