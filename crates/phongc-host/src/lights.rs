//! A light as a scene or an engine holds it (world space, f64), and one call that turns a
//! frame's lights into everything a dynamic shader reads of them (docs/language.md,
//! "Lights at run time"): the records, the cluster lists and the two cluster uniforms.

use crate::{ClusterGrid, ClusterLight, Cone, FrustumCamera, LightColors, LightRecord};
use glam::DVec3;

/// A light's geometry, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightSource {
    /// Shines along `direction` everywhere ([`crate::frame::to_light`]).
    Directional {
        /// The direction the light travels (any length but zero).
        direction: [f64; 3],
    },
    /// Shines from `position`, attenuated, in a cone if it is a spot light.
    Point {
        /// Where it is.
        position: [f64; 3],
        /// (constant, linear, quadratic).
        attenuation: [f64; 3],
        /// The cone; `None` shines everywhere.
        spot: Option<Cone>,
    },
}

/// A light of a frame, as the language describes one (a scene's `light` block), in world
/// space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Its colours.
    pub colors: LightColors,
    /// Its geometry.
    pub source: LightSource,
    /// Its range: its attenuation is multiplied by clamp(1 − (d/R)⁴, 0, 1)², so it adds
    /// nothing from R on (`None`: OpenGL's light, which reaches everywhere).
    pub range: Option<f64>,
}

impl Light {
    /// The light's record, its position relative to `origin`: the frame the shader's
    /// positions are in (phongc's renderers, and [`crate::matrices::ShaderMatrices::new`]
    /// with the same origin, use the camera's eye, so that f32 keeps its precision far
    /// from the world's origin).
    pub fn record(&self, origin: [f64; 3]) -> LightRecord {
        match self.source {
            LightSource::Directional { direction } => {
                LightRecord::directional(direction, self.colors)
            }
            LightSource::Point {
                position,
                attenuation,
                spot,
            } => LightRecord::point(
                (DVec3::from(position) - DVec3::from(origin)).to_array(),
                attenuation,
                self.colors,
                spot,
                self.range,
            ),
        }
    }

    /// The light as the cluster grid sees it, in world space: a windowed light by its
    /// range, one without a range by its attenuation and colours.
    pub fn cluster_light(&self) -> ClusterLight {
        let c = self.colors;
        let colors = [c.ambient, c.diffuse, c.specular];
        match (self.source, self.range) {
            (LightSource::Point { position, .. }, Some(range)) => ClusterLight::at(position, range),
            (
                LightSource::Point {
                    position,
                    attenuation,
                    ..
                },
                None,
            ) => ClusterLight::fading(position, attenuation, colors),
            (LightSource::Directional { direction }, _) => {
                ClusterLight::directional(crate::frame::to_light(direction), colors)
            }
        }
    }
}

/// Everything a frame's per-pixel dynamic shaders read of its lights, built by
/// [`FrameLights::build`]: upload `record_bytes()` and `lists` as the two storage buffers,
/// and write `cluster_grid` and `cluster_depth` into the `Lights` uniform with the count.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameLights {
    /// One record per light, in the order given, relative to the origin given.
    pub records: Vec<LightRecord>,
    /// The lists buffer ([`crate::ClusterLists::shader_lists`]).
    pub lists: Vec<u32>,
    /// The `Lights` uniform's `cluster_grid`.
    pub cluster_grid: [f32; 3],
    /// The `Lights` uniform's `cluster_depth`.
    pub cluster_depth: [f32; 3],
}

impl FrameLights {
    /// The frame's lights seen by `camera` (world space, as the lights are) on `grid`,
    /// the records relative to `origin`, the lists leaving out of each cluster no more
    /// than `budget` of the lights without a range (in the [0, 1] output's units: a
    /// scene's `light_budget` / 255, [`crate::HALF_LEVEL`] by default).
    pub fn build(
        grid: &ClusterGrid,
        camera: &FrustumCamera,
        origin: [f64; 3],
        lights: &[Light],
        budget: f64,
    ) -> Self {
        let records = lights.iter().map(|l| l.record(origin)).collect();
        let cluster_lights: Vec<ClusterLight> = lights.iter().map(Light::cluster_light).collect();
        let (cluster_grid, cluster_depth) = grid.uniforms(camera);
        FrameLights {
            records,
            lists: grid.build(camera, &cluster_lights, budget).shader_lists(),
            cluster_grid,
            cluster_depth,
        }
    }

    /// The records buffer's bytes ([`crate::storage_bytes`]).
    pub fn record_bytes(&self) -> Vec<u8> {
        crate::storage_bytes(&self.records)
    }

    /// The lists buffer's bytes, little-endian `u32`s.
    pub fn list_bytes(&self) -> Vec<u8> {
        self.lists.iter().flat_map(|i| i.to_le_bytes()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lamp(position: [f64; 3], range: Option<f64>) -> Light {
        Light {
            colors: LightColors::single([1.0, 0.5, 0.25]),
            source: LightSource::Point {
                position,
                attenuation: [1.0, 0.0, 1.0],
                spot: None,
            },
            range,
        }
    }

    #[test]
    fn records_are_relative_to_the_origin_and_lists_are_in_world_space() {
        let eye = [1e6, 2.0, 1e6 + 5.0];
        let camera =
            FrustumCamera::look_at(eye, [1e6, 0.0, 1e6], [0.0, 1.0, 0.0], 60.0, 1.0, 0.1, 50.0);
        let lights = [
            lamp([1e6, 0.5, 1e6], Some(2.0)),
            // Far behind the camera: in no cluster.
            lamp([1e6, 0.5, 1e6 + 400.0], Some(2.0)),
        ];
        let grid = ClusterGrid::default();
        let frame = FrameLights::build(&grid, &camera, eye, &lights, crate::HALF_LEVEL);
        // Shifted in f64 before the f32 record: exact here.
        assert_eq!(frame.records[0].position, [0.0, -1.5, -5.0, 1.0]);
        let listed: Vec<u32> = frame.lists[grid.len() + 1..].to_vec();
        assert!(listed.contains(&0), "the lamp in view is listed");
        assert!(
            !listed.contains(&1),
            "the lamp behind the camera is in no list"
        );
        assert_eq!(
            (frame.cluster_grid, frame.cluster_depth),
            grid.uniforms(&camera)
        );
        assert_eq!(frame.record_bytes().len(), 2 * crate::RECORD_SIZE);
        assert_eq!(frame.list_bytes().len(), 4 * frame.lists.len());
    }

    #[test]
    fn a_light_without_a_range_fades_and_a_directional_one_shines_everywhere() {
        let fading = lamp([0.0; 3], None).cluster_light();
        assert!(matches!(fading.reach, crate::Reach::Fading { .. }));
        // Its brightest channel (red: diffuse 1 + specular 1) over 1 + 1·d² at d = 1.
        assert_eq!(fading.bound_at(1.0), 1.0);
        let sun = Light {
            colors: LightColors::single([1.0; 3]),
            source: LightSource::Directional {
                direction: [0.0, -2.0, 0.0],
            },
            range: None,
        };
        assert_eq!(sun.cluster_light().position, None);
        assert_eq!(sun.record([5.0; 3]).position, [0.0, 1.0, 0.0, 0.0]);
    }
}
