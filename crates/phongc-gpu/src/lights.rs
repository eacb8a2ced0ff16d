//! A scene's lights as dynamic shaders read them (SPEC §8), for hosts that draw with
//! wgpu: the records, and the lists each point visits — per cluster of the view frustum
//! for per-pixel models, per object for per-vertex ones — built with `phongc_host`.

use glam::{DMat4, DVec3};
use phongc::program::{Light, LightSource, Scene};
use phongc_host::{ClusterGrid, Cone, FrustumCamera, LightColors, LightRecord};

/// The record of `light` in a scene of `lights` lights, its position relative to `origin`
/// (the frame the shader's positions are in). A light without a `range` gets its
/// [`phongc_host::default_range`].
pub fn light_record(light: &Light, lights: usize, origin: DVec3) -> LightRecord {
    let c = light.colors;
    let colors = LightColors {
        ambient: c.ambient,
        diffuse: c.diffuse,
        specular: c.specular,
    };
    match light.source {
        LightSource::Directional { direction } => LightRecord::directional(direction, colors),
        LightSource::Point {
            position,
            attenuation,
            spot,
        } => LightRecord::point(
            (DVec3::from(position) - origin).to_array(),
            attenuation,
            colors,
            spot.map(|s| Cone {
                direction: s.direction,
                cutoff_degrees: s.cutoff_degrees,
                exponent: s.exponent,
            }),
            light
                .range
                .or_else(|| phongc_host::default_range(attenuation, colors.brightest(), lights)),
        ),
    }
}

/// The frustum the clusters cut, for `scene`'s camera drawn at `width` × `height`.
pub fn frustum(scene: &Scene, width: u32, height: u32) -> FrustumCamera {
    let camera = &scene.camera;
    FrustumCamera::look_at(
        camera.eye,
        camera.target,
        camera.up,
        camera.fov_degrees,
        f64::from(width) / f64::from(height.max(1)),
        camera.near,
        camera.far,
    )
}

/// Everything a frame's dynamic shaders read of `scene`'s lights.
#[derive(Clone, Debug)]
pub struct SceneLights {
    /// One record per light, in scene order, camera-relative.
    pub records: Vec<LightRecord>,
    /// The grid the cluster lists are for.
    pub grid: ClusterGrid,
    /// The frustum it cuts.
    pub camera: FrustumCamera,
    /// The lists buffer: cluster offsets, the clusters' light indices, then each object's
    /// list (where asked for).
    pub lists: Vec<u32>,
    /// Each object's list in `lists`: (start, length), in object order.
    pub object_lists: Vec<(u32, u32)>,
}

/// The lists buffer's length limit: per-object starts and lengths reach the shader as
/// f32s, exact up to 2²⁴.
pub const MAX_LIST_ENTRIES: usize = 1 << 24;

impl SceneLights {
    /// The records, cluster lists and per-object lists of `scene` drawn at `width` ×
    /// `height`, for a shader origin at `origin`, on the default grid.
    pub fn new(scene: &Scene, width: u32, height: u32, origin: DVec3) -> Self {
        Self::on_grid(scene, (width, height), origin, ClusterGrid::default())
    }

    /// [`SceneLights::new`] on `grid` (1 × 1 × 1: every light in range of the frustum
    /// in one list, no culling).
    pub fn on_grid(
        scene: &Scene,
        (width, height): (u32, u32),
        origin: DVec3,
        grid: ClusterGrid,
    ) -> Self {
        let records: Vec<LightRecord> = scene
            .lights
            .iter()
            .map(|l| light_record(l, scene.lights.len(), origin))
            .collect();
        let camera = frustum(scene, width, height);
        // The grid works in world space: each light at its world position.
        let cluster_lights: Vec<_> = scene
            .lights
            .iter()
            .zip(&records)
            .map(|(light, record)| match (light.source, record.range()) {
                (LightSource::Point { position, .. }, Some(range)) => {
                    phongc_host::ClusterLight::at(position, range)
                }
                _ => phongc_host::ClusterLight::everywhere(),
            })
            .collect();
        let mut lists = grid.build(&camera, &cluster_lights).shader_lists();
        let mut object_lists = Vec::with_capacity(scene.objects.len());
        for object in &scene.objects {
            let (centre, radius) = object_bounds(object);
            let start = lists.len() as u32;
            for (i, light) in cluster_lights.iter().enumerate() {
                let reaches = light.range.is_none_or(|range| {
                    DVec3::from(light.position).distance(centre) <= radius + range
                });
                if reaches {
                    lists.push(i as u32);
                }
            }
            object_lists.push((start, lists.len() as u32 - start));
        }
        SceneLights {
            records,
            grid,
            camera,
            lists,
            object_lists,
        }
    }
}

/// A sphere holding `object`'s mesh in world space.
fn object_bounds(object: &phongc::program::Object) -> (DVec3, f64) {
    let mesh = phongc_scene::build_mesh(&object.mesh);
    let model: DMat4 = phongc_scene::object_matrix(object);
    let points: Vec<DVec3> = mesh
        .positions
        .iter()
        .map(|p| {
            model.transform_point3(DVec3::new(
                f64::from(p[0]),
                f64::from(p[1]),
                f64::from(p[2]),
            ))
        })
        .collect();
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let centre = (lo + hi) / 2.0;
    let radius = points
        .iter()
        .map(|p| p.distance(centre))
        .fold(0.0, f64::max);
    (centre, radius)
}
