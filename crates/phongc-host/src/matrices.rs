//! The matrices a host gives phongc's shaders, in f64: the camera's (WebGPU conventions:
//! right-handed view space looking down −Z, clip z in [0, 1], `fov` vertical), an
//! object's (scale, then rotate about X, Y, Z in degrees, then translate) and the normal
//! matrix. phongc's own renderers take them from here too.

use glam::{DMat3, DMat4, DVec3, Mat3, Mat4, Vec3};

/// The camera's matrices for one image size.
#[derive(Clone, Copy, Debug, PartialEq)]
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

/// A perspective camera at `eye` looking at `target`, `fov_y_degrees` the vertical field
/// of view, for an image `aspect` = width / height wide.
pub fn camera_matrices(
    (eye, target, up): ([f64; 3], [f64; 3], [f64; 3]),
    fov_y_degrees: f64,
    aspect: f64,
    (near, far): (f64, f64),
) -> CameraMatrices {
    let (eye, target) = (DVec3::from(eye), DVec3::from(target));
    let view = glam::dcamera::rh::view::look_at_mat4(eye, target, DVec3::from(up));
    let projection = glam::dcamera::rh::proj::directx::perspective(
        fov_y_degrees.to_radians(),
        aspect,
        near,
        far,
    );
    CameraMatrices {
        view,
        projection,
        view_projection: projection * view,
        eye,
        view_vector: eye - target,
    }
}

/// Object → world: scale, then rotate about X, Y, Z (degrees), then translate.
pub fn model_matrix(translate: [f64; 3], rotate_degrees: [f64; 3], scale: [f64; 3]) -> DMat4 {
    let [rx, ry, rz] = rotate_degrees.map(f64::to_radians);
    DMat4::from_translation(DVec3::from(translate))
        * DMat4::from_rotation_z(rz)
        * DMat4::from_rotation_y(ry)
        * DMat4::from_rotation_x(rx)
        * DMat4::from_scale(DVec3::from(scale))
}

/// The translation of an object whose mesh positions are relative to `origin` (a mesh
/// far from its file's origin): where its transform puts `origin`, in f64. A model matrix
/// from it and the same rotation and scale takes the mesh's positions where
/// `model_matrix` takes `origin + position`, with the large offsets cancelled in f64
/// before anything is rounded to f32.
pub fn origin_translate(
    translate: [f64; 3],
    rotate_degrees: [f64; 3],
    scale: [f64; 3],
    origin: [f64; 3],
) -> [f64; 3] {
    model_matrix(translate, rotate_degrees, scale)
        .transform_point3(DVec3::from(origin))
        .to_array()
}

/// The inverse transpose of the model matrix's upper 3×3: transforms normals.
pub fn normal_matrix(model: &DMat4) -> DMat3 {
    DMat3::from_mat4(*model).inverse().transpose()
}

/// Whether a scale mirrors (an odd number of negative factors): the object's triangles
/// then turn clockwise on screen where its mesh's front faces are.
pub fn mirrors(scale: [f64; 3]) -> bool {
    scale.iter().filter(|&&s| s < 0.0).count() % 2 == 1
}

/// What a shader's `Camera` block takes for one object, in f32, in the frame its positions
/// are expressed in: world space shifted so that `origin` is at zero. With the eye as the
/// origin (camera-relative, as phongc's renderers draw) the shifts are taken in f64 before
/// the one rounding to f32, so a scene far from the world's origin keeps its precision;
/// with zero it is world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaderMatrices {
    /// `view_proj`: world → clip, for positions relative to the origin.
    pub view_proj: Mat4,
    /// `model_view_proj`: object → clip (the origin's shifts cancel).
    pub model_view_proj: Mat4,
    /// `model`: object → world, relative to the origin.
    pub model: Mat4,
    /// `normal_matrix`: the model matrix's inverse transpose (no shift).
    pub normal_matrix: Mat3,
    /// `eye_position`: the eye, relative to the origin.
    pub eye: Vec3,
}

impl ShaderMatrices {
    /// The matrices of an object placed by `model` (object → world, from [`model_matrix`]),
    /// seen by `camera`, with `origin` at zero.
    pub fn new(camera: &CameraMatrices, model: &DMat4, origin: DVec3) -> Self {
        ShaderMatrices {
            view_proj: (camera.view_projection * DMat4::from_translation(origin)).as_mat4(),
            model_view_proj: (camera.view_projection * *model).as_mat4(),
            model: (DMat4::from_translation(-origin) * *model).as_mat4(),
            normal_matrix: normal_matrix(model).as_mat3(),
            eye: (camera.eye - origin).as_vec3(),
        }
    }
}

/// A world position (a light's) relative to `origin`, as [`ShaderMatrices`] expresses
/// positions.
pub fn relative_position(position: [f64; 3], origin: DVec3) -> Vec3 {
    (DVec3::from(position) - origin).as_vec3()
}
