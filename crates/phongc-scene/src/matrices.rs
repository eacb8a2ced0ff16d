use glam::{DMat3, DMat4, DVec3};
use phongc_check::{Camera, Transform};

/// The camera's matrices for one image size, in f64 (WebGPU conventions: right-handed
/// view space, clip z in [0, 1]).
#[derive(Clone, Copy, Debug)]
pub struct CameraMatrices {
    /// World → view.
    pub view: DMat4,
    /// View → clip.
    pub projection: DMat4,
    /// World → clip.
    pub view_projection: DMat4,
    /// The eye in world space.
    pub eye: DVec3,
    /// eye − target: the direction towards an infinite viewer.
    pub view_vector: DVec3,
}

/// The camera's matrices for an image of `width` × `height` pixels.
pub fn camera_matrices(camera: &Camera, width: u32, height: u32) -> CameraMatrices {
    let eye = DVec3::from(camera.eye);
    let target = DVec3::from(camera.target);
    let view = glam::dcamera::rh::view::look_at_mat4(eye, target, DVec3::from(camera.up));
    let aspect = f64::from(width) / f64::from(height.max(1));
    let projection = glam::dcamera::rh::proj::directx::perspective(
        camera.fov_degrees.to_radians(),
        aspect,
        camera.near,
        camera.far,
    );
    CameraMatrices {
        view,
        projection,
        view_projection: projection * view,
        eye,
        view_vector: eye - target,
    }
}

/// Whether `transform` mirrors (an odd number of negative scale factors): its triangles
/// then turn clockwise on screen where the mesh's front faces are, so both renderers take
/// clockwise triangles as the front faces of that object.
pub fn mirrors(transform: &Transform) -> bool {
    transform.scale.iter().filter(|&&s| s < 0.0).count() % 2 == 1
}

/// Object → world: scale, then rotate about X, Y, Z (degrees), then translate.
pub fn model_matrix(transform: &Transform) -> DMat4 {
    let [rx, ry, rz] = transform.rotate_degrees.map(f64::to_radians);
    DMat4::from_translation(DVec3::from(transform.translate))
        * DMat4::from_rotation_z(rz)
        * DMat4::from_rotation_y(ry)
        * DMat4::from_rotation_x(rx)
        * DMat4::from_scale(DVec3::from(transform.scale))
}

/// The inverse transpose of the model matrix's upper 3×3: transforms normals.
pub fn normal_matrix(model: &DMat4) -> DMat3 {
    DMat3::from_mat4(*model).inverse().transpose()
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
