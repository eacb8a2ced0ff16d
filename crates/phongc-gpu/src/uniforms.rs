//! Filling the generated shaders' uniform buffers from a scene, member by member, at the
//! offsets the plan's layouts give.

use glam::{DMat3, DMat4, DVec3};
use phongc::plan::{Interface, MemberType, frame, uber};
use phongc::program::{Coefficient, LightSource, Object, Scene};
use phongc_scene::CameraMatrices;

/// Which frame the positions a shader sees are expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Space {
    /// World space translated so that the eye is at the origin (the default). The
    /// translations are taken in f64 on the host, so positions stay accurate in f32 however
    /// far the scene is from the world's origin: a unit sphere 10⁶ units out is lit as well
    /// as one at the origin.
    #[default]
    CameraRelative,
    /// World space as the scene gives it: f32 positions lose precision far from the
    /// origin (kept to measure what camera-relative lighting fixes).
    World,
}

/// Everything a binding's members are read from.
pub(crate) struct UniformSources<'a> {
    pub scene: &'a Scene,
    pub object: &'a Object,
    pub camera: &'a CameraMatrices,
    pub model: DMat4,
    pub normal: DMat3,
    /// The world position that the shader's origin stands for: zero, or the eye.
    pub origin: DVec3,
}

fn vec3(v: DVec3) -> Vec<f32> {
    v.as_vec3().to_array().to_vec()
}

fn rgb(c: [f64; 3]) -> Vec<f32> {
    vec3(DVec3::from(c))
}

fn coefficient(c: &Coefficient) -> Vec<f32> {
    rgb(c.factor())
}

impl UniformSources<'_> {
    /// The f32 values of member `member` of binding `binding`.
    fn value(&self, binding: &str, member: &str) -> Option<Vec<f32>> {
        Some(match (binding, member) {
            ("camera", "view_proj") => (self.camera.view_projection
                * DMat4::from_translation(self.origin))
            .as_mat4()
            .to_cols_array()
            .to_vec(),
            ("camera", "model") => (DMat4::from_translation(-self.origin) * self.model)
                .as_mat4()
                .to_cols_array()
                .to_vec(),
            ("camera", "normal_matrix") => self.normal.as_mat3().to_cols_array().to_vec(),
            ("camera", "eye_position") => vec3(self.camera.eye - self.origin),
            ("camera", "view_direction") => rgb(frame::view_direction(
                self.scene.camera.eye,
                self.scene.camera.target,
            )),
            ("lights", "ambient") => rgb(self.scene.ambient),
            // The uber-shader's run-time flags.
            ("lights", "light_count") => vec![self.scene.lights.len() as f32],
            ("material", "model") => vec![uber::model_flag(self.object.model)],
            ("material", "specular_form") => vec![uber::specular_flag(self.object.specular)],
            ("material", "power") => vec![uber::power_flag(self.object.power)],
            ("material", "viewer") => vec![uber::viewer_flag(self.scene.viewer)],
            ("material", "ambient_source") => {
                vec![uber::source_flag(&self.object.material.ambient)]
            }
            ("material", "diffuse_source") => {
                vec![uber::source_flag(&self.object.material.diffuse)]
            }
            ("material", "emissive") => rgb(self.object.material.emissive),
            ("material", "ambient") => coefficient(&self.object.material.ambient),
            ("material", "diffuse") => coefficient(&self.object.material.diffuse),
            ("material", "specular") => rgb(self.object.material.specular),
            ("material", "shininess") => vec![self.object.material.shininess as f32],
            ("lights", name) => {
                let rest = name.strip_prefix("light")?;
                let (index, field) = rest.split_once('_')?;
                let index = index.parse::<usize>().ok()?;
                let Some(light) = self.scene.lights.get(index) else {
                    // An uber-shader slot beyond the scene's lights: never read.
                    return (index < uber::UBER_LIGHTS).then(|| vec![0.0; 3]);
                };
                match (field, light.source) {
                    ("color", _) => rgb(light.color),
                    ("kind", _) => vec![uber::kind_flag(light.kind())],
                    ("to_light", LightSource::Directional { direction }) => {
                        rgb(frame::to_light(direction))
                    }
                    ("halfway", LightSource::Directional { direction }) => rgb(frame::halfway(
                        frame::to_light(direction),
                        frame::view_direction(self.scene.camera.eye, self.scene.camera.target),
                    )),
                    ("position", LightSource::Point { position, .. }) => {
                        vec3(DVec3::from(position) - self.origin)
                    }
                    ("attenuation", LightSource::Point { attenuation, .. }) => rgb(attenuation),
                    // The uber-shader declares every field for every kind; the other
                    // kind's are never read.
                    ("position" | "attenuation", LightSource::Directional { .. })
                    | ("to_light", LightSource::Point { .. }) => vec![0.0; 3],
                    _ => return None,
                }
            }
            _ => return None,
        })
    }

    /// The bytes of every uniform binding of `interface`, in binding order; `Err` names
    /// a member this renderer does not know how to fill.
    pub fn buffers(&self, interface: &Interface) -> Result<Vec<(u32, Vec<u8>)>, String> {
        interface
            .bindings
            .iter()
            .filter_map(|binding| binding.layout().map(|layout| (binding, layout)))
            .map(|(binding, layout)| {
                let mut bytes = vec![0u8; layout.size as usize];
                for member in &layout.members {
                    let values = self.value(binding.name, &member.name).ok_or_else(|| {
                        format!("no value for `{}.{}`", binding.name, member.name)
                    })?;
                    for (i, v) in values.iter().enumerate() {
                        // mat3x3 columns are 16 bytes apart; everything else is packed.
                        let index = match member.ty {
                            MemberType::Mat3x3 => (i / 3) * 4 + i % 3,
                            _ => i,
                        };
                        let at = member.offset as usize + 4 * index;
                        bytes[at..at + 4].copy_from_slice(&v.to_le_bytes());
                    }
                }
                Ok((binding.binding, bytes))
            })
            .collect()
    }
}

/// The bytes of every uniform binding `interface` declares, for `object` of `scene`
/// rendered at `width` × `height`: `(binding, bytes)` in binding order. Positions are
/// camera-relative ([`Space::CameraRelative`]).
pub fn uniform_buffers(
    scene: &Scene,
    object: &Object,
    interface: &Interface,
    width: u32,
    height: u32,
) -> Result<Vec<(u32, Vec<u8>)>, crate::GpuError> {
    uniform_buffers_in(
        Space::CameraRelative,
        scene,
        object,
        interface,
        width,
        height,
    )
}

/// [`uniform_buffers`] with positions in `space`.
pub fn uniform_buffers_in(
    space: Space,
    scene: &Scene,
    object: &Object,
    interface: &Interface,
    width: u32,
    height: u32,
) -> Result<Vec<(u32, Vec<u8>)>, crate::GpuError> {
    let camera = phongc_scene::camera_matrices(&scene.camera, width, height);
    let model = phongc_scene::model_matrix(&object.transform);
    UniformSources {
        scene,
        object,
        camera: &camera,
        model,
        normal: phongc_scene::normal_matrix(&model),
        origin: match space {
            Space::CameraRelative => camera.eye,
            Space::World => DVec3::ZERO,
        },
    }
    .buffers(interface)
    .map_err(crate::GpuError::Validation)
}
