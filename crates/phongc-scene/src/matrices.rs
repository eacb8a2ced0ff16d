use glam::{DMat3, DMat4};
use phongc_check::{Camera, Object, Transform};

pub use phongc_host::matrices::CameraMatrices;

/// The camera's matrices for an image of `width` × `height` pixels.
pub fn camera_matrices(camera: &Camera, width: u32, height: u32) -> CameraMatrices {
    phongc_host::matrices::camera_matrices(
        (camera.eye, camera.target, camera.up),
        camera.fov_degrees,
        f64::from(width) / f64::from(height.max(1)),
        (camera.near, camera.far),
    )
}

/// Whether `transform` mirrors (an odd number of negative scale factors): its triangles
/// then turn clockwise on screen where the mesh's front faces are, so both renderers take
/// clockwise triangles as the front faces of that object.
pub fn mirrors(transform: &Transform) -> bool {
    phongc_host::matrices::mirrors(transform.scale)
}

/// Object → world: scale, then rotate about X, Y, Z (degrees), then translate.
pub fn model_matrix(transform: &Transform) -> DMat4 {
    phongc_host::matrices::model_matrix(
        transform.translate,
        transform.rotate_degrees,
        transform.scale,
    )
}

/// Object → world for `object`'s mesh as built (`build_mesh`), whose positions are
/// relative to its origin: the transform's translation moved by the origin in f64
/// (`phongc_host::matrices::origin_translate`). For a built-in mesh it is
/// [`model_matrix`].
pub fn object_matrix(object: &Object) -> DMat4 {
    let t = &object.transform;
    phongc_host::matrices::model_matrix(object_translate(object), t.rotate_degrees, t.scale)
}

/// The translation of [`object_matrix`].
pub fn object_translate(object: &Object) -> [f64; 3] {
    let t = &object.transform;
    phongc_host::matrices::origin_translate(
        t.translate,
        t.rotate_degrees,
        t.scale,
        object.mesh.origin(),
    )
}

/// The inverse transpose of the model matrix's upper 3×3: transforms normals.
pub fn normal_matrix(model: &DMat4) -> DMat3 {
    phongc_host::matrices::normal_matrix(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_projects_to_the_centre_at_mid_depth_range() {
        let camera = Camera::default();
        let m = camera_matrices(&camera, 640, 480);
        let clip = m.view_projection * glam::DVec4::new(0.0, 0.0, 0.0, 1.0);
        let ndc = clip.truncate() / clip.w;
        assert!(ndc.x.abs() < 1e-12 && ndc.y.abs() < 1e-12);
        assert!(ndc.z > 0.0 && ndc.z < 1.0);
        // A point on the near plane maps to depth 0, one on the far plane to depth 1.
        let near = m.view_projection * glam::DVec4::new(0.0, 0.0, 3.0 - camera.near, 1.0);
        assert!((near.z / near.w).abs() < 1e-12);
    }

    #[test]
    fn up_in_the_world_is_up_on_screen() {
        let m = camera_matrices(&Camera::default(), 100, 100);
        let clip = m.view_projection * glam::DVec4::new(0.0, 1.0, 0.0, 1.0);
        assert!(clip.y / clip.w > 0.0);
    }
}
