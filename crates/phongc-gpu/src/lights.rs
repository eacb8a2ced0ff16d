//! A scene's lights as dynamic shaders read them (docs/language.md, "Lights at run
//! time"), for hosts that draw with wgpu: the records, and the lists each point visits —
//! per cluster of the view frustum for per-pixel models, per object for per-vertex ones —
//! built with `phongc_host`: every windowed light where it reaches, and the lights
//! without a range but those the scene's `light_budget` leaves out.

use glam::{DMat4, DVec3};
use phongc::program::{
    Coefficient, Light, LightSource, Material, Model, Object, PowerForm, Scene, SpecularForm,
};
use phongc_host::{
    Aabb, ClusterGrid, Cone, FrustumCamera, Highlight, LightColors, LightRecord, NormalCone, Power,
    Surface,
};

/// `light` as phongc-host describes a light: what its records and lists are built from.
pub fn host_light(light: &Light) -> phongc_host::Light {
    let c = light.colors;
    let source = match light.source {
        LightSource::Directional { direction } => {
            phongc_host::LightSource::Directional { direction }
        }
        LightSource::Point {
            position,
            attenuation,
            spot,
        } => phongc_host::LightSource::Point {
            position,
            attenuation,
            spot: spot.map(|s| Cone {
                direction: s.direction,
                cutoff_degrees: s.cutoff_degrees,
                exponent: s.exponent,
            }),
        },
    };
    phongc_host::Light {
        colors: LightColors {
            ambient: c.ambient,
            diffuse: c.diffuse,
            specular: c.specular,
        },
        source,
        range: light.range,
    }
}

/// The record of `light`, its position relative to `origin` (the frame the shader's
/// positions are in), windowed by its `range` where it has one.
pub fn light_record(light: &Light, origin: DVec3) -> LightRecord {
    host_light(light).record(origin.to_array())
}

/// The largest ka, kd and ks, per channel, of `materials`: a texture or the vertex colour
/// (each at most 1) times its constant is at most the constant.
fn largest_coefficients<'m>(materials: impl Iterator<Item = &'m Material>) -> [[f64; 3]; 3] {
    let bound = |c: &Coefficient| match c {
        Coefficient::Constant(rgb) | Coefficient::VertexColor(rgb) => *rgb,
        Coefficient::Texture { scale, .. } => *scale,
    };
    let mut largest = [[0.0f64; 3]; 3];
    for m in materials {
        for (k, c) in [&m.ambient, &m.diffuse, &m.specular]
            .into_iter()
            .enumerate()
        {
            for (channel, v) in bound(c).into_iter().enumerate() {
                largest[k][channel] = largest[k][channel].max(v);
            }
        }
    }
    largest
}

/// `object` as the lists' bounds see it: a world box around its mesh, the cone of its
/// world normals (any direction where it is two-sided or a normal or bump map moves
/// them), its largest coefficients and smallest exponent (0 under a shininess map), and
/// its highlight's form.
fn surface(object: &Object) -> Surface {
    let mesh = phongc_scene::build_mesh(&object.mesh);
    let model: DMat4 = phongc_scene::object_matrix(object);
    let normal_matrix = phongc_scene::normal_matrix(&model);
    let points = mesh.positions.iter().map(|p| {
        model
            .transform_point3(DVec3::from(p.map(f64::from)))
            .to_array()
    });
    let bounds = Aabb::around(points).unwrap_or(Aabb {
        lo: [0.0; 3],
        hi: [0.0; 3],
    });
    let normals = if object.two_sided || object.normal_mapped() {
        NormalCone::ANY
    } else {
        NormalCone::of(
            mesh.normals
                .iter()
                .map(|n| (normal_matrix * DVec3::from(n.map(f64::from))).to_array()),
        )
    };
    let shininess = object
        .materials()
        .map(|m| {
            if m.shininess_map.is_some() {
                0.0
            } else {
                m.shininess
            }
        })
        .fold(f64::INFINITY, f64::min);
    let power = match object.power {
        PowerForm::Exact => Power::Exact,
        PowerForm::Squaring => Power::Squaring,
        PowerForm::Schlick => Power::Schlick,
    };
    Surface {
        bounds,
        normals,
        coefficients: largest_coefficients(object.materials()),
        shininess,
        highlight: match object.specular {
            SpecularForm::Reflect => Highlight::Reflect(power),
            SpecularForm::Halfway => Highlight::Halfway(power),
        },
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

/// The lists buffer's length limit (the host's: per-object starts and lengths reach the
/// shader as f32s, exact up to 2²⁴).
pub use phongc_host::MAX_LIST_ENTRIES;

impl SceneLights {
    /// The records, cluster lists and per-object lists of `scene` drawn at `width` ×
    /// `height`, for a shader origin at `origin`, on [`scene_grid`]'s grid.
    pub fn new(scene: &Scene, width: u32, height: u32, origin: DVec3) -> Self {
        Self::on_grid(scene, (width, height), origin, scene_grid(scene))
    }

    /// [`SceneLights::new`] on `grid` (1 × 1 × 1: every light in range of the frustum
    /// in one list, no culling).
    pub fn on_grid(
        scene: &Scene,
        (width, height): (u32, u32),
        origin: DVec3,
        grid: ClusterGrid,
    ) -> Self {
        let lights: Vec<phongc_host::Light> = scene.lights.iter().map(host_light).collect();
        let records: Vec<LightRecord> =
            lights.iter().map(|l| l.record(origin.to_array())).collect();
        let camera = frustum(scene, width, height);
        let ListInputs {
            cluster_lights,
            surfaces,
            per_pixel,
            budget,
        } = ListInputs::of(scene, &lights);
        let eye = scene.camera.eye;
        let mut lists = grid
            .build_for(&camera, &cluster_lights, &per_pixel, budget)
            .shader_lists();
        // Each per-vertex object's own list, bounded over its own box and normals.
        let mut object_lists = Vec::with_capacity(scene.objects.len());
        for (object, surface) in scene.objects.iter().zip(&surfaces) {
            let start = lists.len() as u32;
            if let Some(surface) = surface.filter(|_| !object.model.is_per_pixel()) {
                lists.extend(phongc_host::surface_list(
                    &cluster_lights,
                    &surface,
                    eye,
                    budget,
                ));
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

/// The cluster grid `scene`'s lists are built on: `phongc_host::ClusterGrid::for_lights`
/// of its lights.
pub fn scene_grid(scene: &Scene) -> ClusterGrid {
    let lights: Vec<_> = scene
        .lights
        .iter()
        .map(|l| host_light(l).cluster_light())
        .collect();
    ClusterGrid::for_lights(&lights)
}

/// What a scene's lists are built from: its lights as the grid sees them, the surface of
/// each object that reads lists, and those of the per-pixel ones (the only ones that
/// read the cluster lists).
struct ListInputs {
    cluster_lights: Vec<phongc_host::ClusterLight>,
    surfaces: Vec<Option<Surface>>,
    per_pixel: Vec<Surface>,
    /// The scene's `light_budget`, in the [0, 1] output's units.
    budget: f64,
}

impl ListInputs {
    fn of(scene: &Scene, lights: &[phongc_host::Light]) -> Self {
        // The grid works in world space: each light at its world position.
        let cluster_lights = lights
            .iter()
            .map(phongc_host::Light::cluster_light)
            .collect();
        let surfaces: Vec<Option<Surface>> = scene
            .objects
            .iter()
            .map(|o| (o.dynamic_lights && o.model != Model::Unlit).then(|| surface(o)))
            .collect();
        let per_pixel = scene
            .objects
            .iter()
            .zip(&surfaces)
            .filter(|(o, _)| o.model.is_per_pixel())
            .filter_map(|(_, s)| *s)
            .collect();
        ListInputs {
            cluster_lights,
            surfaces,
            per_pixel,
            budget: scene.light_budget / 255.0,
        }
    }
}

/// The list of lights a dynamic object's shader visits at one of its points, and what the
/// list leaves out (docs/language.md, "Why is this pixel this colour?").
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VisitedLights {
    /// The cluster a per-pixel object's point reads: (tile from the left, tile from the
    /// bottom, slice from the near plane); `None` for a per-vertex object's own list.
    pub cluster: Option<[u32; 3]>,
    /// The grid's tiles across, tiles down and slices ([`scene_grid`]).
    pub grid: [u32; 3],
    /// The lights the list visits, in increasing order.
    pub visited: Vec<u32>,
    /// The lights without a range it leaves out, in increasing order.
    pub left_out: Vec<u32>,
    /// The most those add together anywhere the list is read, in the [0, 1] output's
    /// units: within `budget`.
    pub bound: f64,
    /// The scene's `light_budget`, in the same units.
    pub budget: f64,
}

/// The list object `object` of `scene` drawn at `width` × `height` visits at world point
/// `p`, as [`SceneLights::new`] builds it; `None` where the object
/// reads no list (its lights baked, or unlit).
pub fn visited_lights(
    scene: &Scene,
    (width, height): (u32, u32),
    object: usize,
    p: DVec3,
) -> Option<VisitedLights> {
    let lights: Vec<phongc_host::Light> = scene.lights.iter().map(host_light).collect();
    let inputs = ListInputs::of(scene, &lights);
    let surface = (*inputs.surfaces.get(object)?)?;
    let budget = inputs.budget;
    let grid = ClusterGrid::for_lights(&inputs.cluster_lights);
    if !scene.objects[object].model.is_per_pixel() {
        let eye = scene.camera.eye;
        let (visited, left) =
            phongc_host::surface_selection(&inputs.cluster_lights, &surface, eye, budget);
        return Some(VisitedLights {
            cluster: None,
            grid: [grid.tiles_x, grid.tiles_y, grid.slices],
            visited,
            left_out: left.lights,
            bound: left.bound,
            budget,
        });
    }
    let camera = frustum(scene, width, height);
    let lists = grid.build_for(&camera, &inputs.cluster_lights, &inputs.per_pixel, budget);
    let c = grid.cluster_of_point(&camera, p.to_array());
    let left = grid.left_out(
        &camera,
        &inputs.cluster_lights,
        Some(&inputs.per_pixel),
        budget,
        c,
    );
    let (x, y, z) = grid.coordinates(c);
    Some(VisitedLights {
        cluster: Some([x, y, z]),
        grid: [grid.tiles_x, grid.tiles_y, grid.slices],
        visited: lists.lights_of(c).to_vec(),
        left_out: left.lights,
        bound: left.bound,
        budget,
    })
}
