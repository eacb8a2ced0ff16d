//! Filling the generated shaders' uniform buffers from a scene, member by member, at the
//! offsets the plan's layouts give.

use glam::DVec3;
use phongc::plan::{
    CameraField, Field, Interface, LightField, LightsField, MaterialField, MemberType, frame, uber,
};
use phongc::program::{Coefficient, LightSource, Object, Scene};
use phongc_host::matrices::{ShaderMatrices, relative_position};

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

/// What a dynamic shader's uniforms say of the frame's light lists.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightUniforms {
    /// `cluster_grid` and `cluster_depth` ([`phongc_host::ClusterGrid::uniforms`]).
    pub grid: ([f32; 3], [f32; 3]),
    /// The object's list: (start, length) in the lists buffer.
    pub object_list: (u32, u32),
}

impl LightUniforms {
    /// What `lights` gives object `index`.
    pub fn of(lights: &crate::SceneLights, index: usize) -> Self {
        LightUniforms {
            grid: lights.grid.uniforms(&lights.camera),
            object_list: lights.object_lists.get(index).copied().unwrap_or((0, 0)),
        }
    }
}

/// Everything a binding's members are read from.
pub(crate) struct UniformSources<'a> {
    pub scene: &'a Scene,
    pub object: &'a Object,
    /// The camera's and the object's, relative to `origin`.
    pub matrices: ShaderMatrices,
    /// The world position that the shader's origin stands for: zero, or the eye.
    pub origin: DVec3,
    /// The lists' members, for a dynamic shader.
    pub lights: Option<LightUniforms>,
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
    /// The f32 values of `field`: every member any plan can declare has one.
    fn value(&self, field: Field) -> Vec<f32> {
        let material = &self.object.material;
        // The uber-shader's back faces: the back material, or the front's where there is none.
        let back = self.object.back_material.as_ref().unwrap_or(material);
        match field {
            Field::Camera(c) => match c {
                CameraField::ViewProj => self.matrices.view_proj.to_cols_array().to_vec(),
                CameraField::ModelViewProj => {
                    self.matrices.model_view_proj.to_cols_array().to_vec()
                }
                CameraField::Model => self.matrices.model.to_cols_array().to_vec(),
                CameraField::NormalMatrix => self.matrices.normal_matrix.to_cols_array().to_vec(),
                CameraField::EyePosition => self.matrices.eye.to_array().to_vec(),
                CameraField::ViewDirection => rgb(frame::view_direction(
                    self.scene.camera.eye,
                    self.scene.camera.target,
                )),
                CameraField::LightListStart => {
                    vec![self.lights.map_or(0, |l| l.object_list.0) as f32]
                }
                CameraField::LightListLength => {
                    vec![self.lights.map_or(0, |l| l.object_list.1) as f32]
                }
            },
            Field::Lights(LightsField::Ambient) => rgb(self.scene.ambient),
            Field::Lights(LightsField::LightCount) => vec![self.scene.lights.len() as f32],
            Field::Lights(LightsField::Light { index, field }) => self.light(index, field),
            // Without lists (a renderer that did not build them) one cluster: every light.
            Field::Lights(LightsField::ClusterGrid) => {
                self.lights.map_or([1.0; 3], |l| l.grid.0).to_vec()
            }
            Field::Lights(LightsField::ClusterDepth) => {
                self.lights.map_or([1.0, 0.0, 0.0], |l| l.grid.1).to_vec()
            }
            // A record's members are in the records buffer, never in a uniform block.
            Field::LightRecord(_) => vec![0.0; 4],
            Field::Material(m) => match m {
                MaterialField::Model => vec![uber::model_flag(self.object.model)],
                MaterialField::SpecularForm => vec![uber::specular_flag(self.object.specular)],
                MaterialField::Power => vec![uber::power_flag(self.object.power)],
                MaterialField::Viewer => vec![uber::viewer_flag(self.scene.viewer)],
                MaterialField::AmbientSource => vec![uber::ambient_source_flag(material)],
                MaterialField::DiffuseSource => vec![uber::source_flag(&material.diffuse)],
                MaterialField::Emissive => coefficient(&material.emissive),
                MaterialField::Ambient => coefficient(&material.ambient),
                MaterialField::Diffuse => coefficient(&material.diffuse),
                MaterialField::Specular => coefficient(&material.specular),
                MaterialField::Shininess => vec![material.shininess as f32],
                MaterialField::TwoSided => vec![if self.object.two_sided { 1.0 } else { 0.0 }],
                MaterialField::BackEmissive => coefficient(&back.emissive),
                MaterialField::BackAmbient => coefficient(&back.ambient),
                MaterialField::BackDiffuse => coefficient(&back.diffuse),
                MaterialField::BackSpecular => coefficient(&back.specular),
                MaterialField::BackShininess => vec![back.shininess as f32],
                MaterialField::BackAmbientSource => vec![uber::ambient_source_flag(back)],
                MaterialField::BackDiffuseSource => vec![uber::source_flag(&back.diffuse)],
                MaterialField::Alpha => vec![material.alpha as f32],
                // Only Gouraud interpolates the sums apart (the specialised shaders' rule).
                MaterialField::SeparateSpecular => vec![if self.object.separate_specular
                    && self.object.model == phongc::program::Model::Gouraud
                {
                    1.0
                } else {
                    0.0
                }],
                MaterialField::BackAlpha => vec![back.alpha as f32],
            },
        }
    }

    /// Field `field` of light `index` of a baked shader. A field of the other kind is
    /// never read and is zero.
    fn light(&self, index: usize, field: LightField) -> Vec<f32> {
        let scalar = matches!(
            field,
            LightField::SpotCosCutoff | LightField::SpotExponent | LightField::Range
        );
        let Some(light) = self.scene.lights.get(index) else {
            return if scalar { vec![0.0] } else { vec![0.0; 3] };
        };
        let colors = light.colors;
        match (field, light.source) {
            // A shader with one colour per light is drawn only with lights of one colour.
            (LightField::Color | LightField::Diffuse, _) => rgb(colors.diffuse),
            (LightField::Ambient, _) => rgb(colors.ambient),
            (LightField::Specular, _) => rgb(colors.specular),
            (LightField::SpotDirection, LightSource::Point { spot, .. }) => {
                rgb(spot.map_or([0.0; 3], |s| frame::spot_axis(s.direction)))
            }
            (
                LightField::SpotCosCutoff | LightField::SpotExponent,
                LightSource::Point { spot, .. },
            ) => {
                // A point light is a spot light whose cone holds every direction.
                let (cos_cutoff, exponent) = frame::spot_cone(spot.as_ref());
                vec![if field == LightField::SpotCosCutoff {
                    cos_cutoff
                } else {
                    exponent
                } as f32]
            }
            (
                LightField::SpotCosCutoff | LightField::SpotExponent,
                LightSource::Directional { .. },
            ) => {
                vec![0.0]
            }
            (LightField::ToLight, LightSource::Directional { direction }) => {
                rgb(frame::to_light(direction))
            }
            (LightField::Halfway, LightSource::Directional { direction }) => rgb(frame::halfway(
                frame::to_light(direction),
                frame::view_direction(self.scene.camera.eye, self.scene.camera.target),
            )),
            (LightField::Position, LightSource::Point { position, .. }) => {
                relative_position(position, self.origin).to_array().to_vec()
            }
            (LightField::Attenuation, LightSource::Point { attenuation, .. }) => rgb(attenuation),
            // A light without a range in a windowed slot reaches everywhere: its window
            // is 1.
            (LightField::Range, _) => vec![
                light
                    .range
                    .map_or(phongc_host::UNBOUNDED_RANGE, |r| r as f32),
            ],
            (
                LightField::Position | LightField::Attenuation | LightField::SpotDirection,
                LightSource::Directional { .. },
            )
            | (LightField::ToLight | LightField::Halfway, LightSource::Point { .. }) => {
                vec![0.0; 3]
            }
        }
    }

    /// The bytes of every uniform binding of `interface`, in binding order.
    pub fn buffers(&self, interface: &Interface) -> Vec<(u32, Vec<u8>)> {
        interface
            .bindings
            .iter()
            .filter_map(|binding| binding.layout().map(|layout| (binding, layout)))
            .map(|(binding, layout)| {
                let mut bytes = vec![0u8; layout.size as usize];
                for member in &layout.members {
                    for (i, v) in self.value(member.field).iter().enumerate() {
                        // mat3x3 columns are 16 bytes apart; everything else is packed.
                        let index = match member.ty {
                            MemberType::Mat3x3 => (i / 3) * 4 + i % 3,
                            _ => i,
                        };
                        let at = member.offset as usize + 4 * index;
                        bytes[at..at + 4].copy_from_slice(&v.to_le_bytes());
                    }
                }
                (binding.binding, bytes)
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
) -> Vec<(u32, Vec<u8>)> {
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
) -> Vec<(u32, Vec<u8>)> {
    buffers(space, (scene, object, interface), (width, height), None)
}

/// [`uniform_buffers`] for a dynamic shader, whose lists `lights` describes.
pub fn dynamic_uniform_buffers(
    scene: &Scene,
    object: &Object,
    interface: &Interface,
    size: (u32, u32),
    lights: LightUniforms,
) -> Vec<(u32, Vec<u8>)> {
    buffers(
        Space::CameraRelative,
        (scene, object, interface),
        size,
        Some(lights),
    )
}

fn buffers(
    space: Space,
    (scene, object, interface): (&Scene, &Object, &Interface),
    (width, height): (u32, u32),
    lights: Option<LightUniforms>,
) -> Vec<(u32, Vec<u8>)> {
    let camera = phongc_scene::camera_matrices(&scene.camera, width, height);
    let model = phongc_scene::object_matrix(object);
    let origin = match space {
        Space::CameraRelative => camera.eye,
        Space::World => DVec3::ZERO,
    };
    UniformSources {
        scene,
        object,
        matrices: ShaderMatrices::new(&camera, &model, origin),
        origin,
        lights,
    }
    .buffers(interface)
}
