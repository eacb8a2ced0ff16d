//! A scene through the reference pipeline: vertex transform, rasterization to a
//! visibility buffer ([`crate::coverage`]), then the equation evaluated once per visible
//! pixel (deferred, so that hidden surfaces cost nothing and one rasterization can be
//! shaded under several models).

use crate::coverage::{BACKGROUND, Coverage, Drawable, rasterize};
use crate::lighting::{Environment, SurfacePoint, shade, shade_object, shade_parts};
use crate::sampling::Textures;
use glam::{DMat3, DMat4, DVec3};
use phongc_check::{Model, Object, Scene};
use phongc_scene::{
    CameraMatrices, MeshData, TextureError, build_mesh, camera_matrices, normal_matrix,
};
use rayon::prelude::*;
use std::sync::Arc;

/// A rendered reference image.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGB per pixel, row-major from the top, each channel in [0, 1].
    pub color: Vec<DVec3>,
    /// Which object covers each pixel ([`BACKGROUND`] for none).
    pub object: Vec<u32>,
    /// Which triangle of that object covers it.
    pub triangle: Vec<u32>,
    /// Whether f32 rounding could make another triangle visible there.
    pub fragile: Vec<bool>,
    /// Whether the triangle there is too thin for its interpolation to be defined.
    pub ill_conditioned: Vec<bool>,
}

/// Why a scene could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A material's texture could not be loaded.
    #[error(transparent)]
    Texture(#[from] TextureError),
}

/// A scene's meshes and object matrices, built once and drawn at any size or model.
pub struct SceneGeometry {
    objects: Vec<ObjectGeometry>,
}

struct ObjectGeometry {
    mesh: Arc<MeshData>,
    model: DMat4,
    normals: DMat3,
    /// The transform mirrors, so front faces turn clockwise.
    mirrored: bool,
    /// Back faces are drawn and lit too.
    two_sided: bool,
}

impl SceneGeometry {
    /// The geometry of every object of `scene`, in order.
    pub fn new(scene: &Scene) -> Self {
        SceneGeometry {
            objects: scene
                .objects
                .iter()
                .map(|object| {
                    let model = phongc_scene::object_matrix(object);
                    ObjectGeometry {
                        mesh: build_mesh(&object.mesh),
                        model,
                        normals: normal_matrix(&model),
                        mirrored: phongc_scene::mirrors(&object.transform),
                        two_sided: object.two_sided,
                    }
                })
                .collect(),
        }
    }
}

/// Which triangle each pixel of `scene` shows at `width` × `height`.
pub fn rasterize_scene(
    scene: &Scene,
    geometry: &SceneGeometry,
    width: u32,
    height: u32,
) -> Coverage {
    rasterize_some(scene, geometry, (width, height), |_| true)
}

/// [`rasterize_scene`] of the objects `drawn` selects (by index; the others draw nothing).
fn rasterize_some(
    scene: &Scene,
    geometry: &SceneGeometry,
    (width, height): (u32, u32),
    drawn: impl Fn(usize) -> bool,
) -> Coverage {
    let camera = camera_matrices(&scene.camera, width, height);
    let empty = MeshData::default();
    let drawables: Vec<Drawable<'_>> = geometry
        .objects
        .iter()
        .enumerate()
        .map(|(i, g)| Drawable {
            mesh: if drawn(i) { &g.mesh } else { &empty },
            object_to_clip: camera.view_projection * g.model,
            mirrored: g.mirrored,
            two_sided: g.two_sided,
        })
        .collect();
    rasterize(&drawables, width, height)
}

/// Renders `scene` at `width` × `height`: the opaque objects, then each translucent one
/// in scene order, blended src-alpha / one-minus-src-alpha over what is drawn where the
/// opaque objects do not hide it (SPEC §5). A translucent object writes no depth, so it
/// hides nothing; of its own triangles the front-most covers a pixel, which is what the
/// GPU draws for one whose front faces do not overlap each other (a convex mesh).
pub fn render(scene: &Scene, width: u32, height: u32) -> Result<Frame, RenderError> {
    let geometry = SceneGeometry::new(scene);
    let translucent = |i: usize| scene.objects[i].is_translucent();
    let coverage = rasterize_some(scene, &geometry, (width, height), |i| !translucent(i));
    let mut color = shade_scene(scene, &geometry, &coverage)?;
    // The opaque depth hides translucent surfaces; the front-most depth so far, translucent
    // ones included, says which triangle a pixel shows.
    let opaque_depth = coverage.depth;
    let mut front_most = opaque_depth.clone();
    let mut frame = Frame {
        width,
        height,
        color: Vec::new(),
        object: coverage.object,
        triangle: coverage.triangle,
        fragile: coverage.fragile,
        ill_conditioned: coverage.ill_conditioned,
    };
    for t in (0..scene.objects.len()).filter(|&i| translucent(i)) {
        let layer = rasterize_some(scene, &geometry, (width, height), |i| i == t);
        let shaded = shade_scene(scene, &geometry, &layer)?;
        let object = &scene.objects[t];
        for p in 0..color.len() {
            if layer.object[p] == BACKGROUND || layer.depth[p] >= opaque_depth[p] {
                continue;
            }
            let material = match (layer.back_facing[p], &object.back_material) {
                (true, Some(back)) => back,
                _ => &object.material,
            };
            let alpha = material.alpha;
            color[p] = shaded[p] * alpha + color[p] * (1.0 - alpha);
            if layer.depth[p] < front_most[p] {
                front_most[p] = layer.depth[p];
                frame.object[p] = layer.object[p];
                frame.triangle[p] = layer.triangle[p];
                frame.ill_conditioned[p] = layer.ill_conditioned[p];
            }
            // Rounding could show or hide it (or, as marked already, the opaque surface
            // behind it).
            frame.fragile[p] |= layer.fragile[p];
        }
    }
    frame.color = color;
    Ok(frame)
}

/// The lit colour of every pixel of `coverage`, with the models, materials and lights
/// `scene` has now (its objects' geometry must be `geometry`'s); background elsewhere.
pub fn shade_scene(
    scene: &Scene,
    geometry: &SceneGeometry,
    coverage: &Coverage,
) -> Result<Vec<DVec3>, RenderError> {
    let camera = camera_matrices(&scene.camera, coverage.width, coverage.height);
    let textures = Textures::for_scene(scene)?;
    let env = environment(scene, &camera, &textures);
    let lit = vertex_colours(scene, geometry, coverage, &env);
    let background = DVec3::from(scene.background);
    Ok((0..coverage.object.len())
        .into_par_iter()
        .map(|p| {
            let object = coverage.object[p];
            if object == BACKGROUND {
                return background;
            }
            let (o, g) = (
                &scene.objects[object as usize],
                &geometry.objects[object as usize],
            );
            let t = coverage.triangle[p] as usize;
            let tri = [0, 1, 2].map(|k| g.mesh.indices[3 * t + k] as usize);
            let w = coverage.weights[p];
            let face = Face::of(coverage.back_facing[p]);
            match o.model {
                Model::Flat => {
                    let [primary, secondary] = lit[face.index()][object as usize][tri[0]];
                    (primary + secondary).min(DVec3::ONE)
                }
                Model::Gouraud => {
                    // Each vertex's colours are in [0, 1], but the weights of a pixel that
                    // coverage puts in a sliver may not be: SPEC §2 clamps the output. With
                    // separate specular the two sums are interpolated and clamped apart.
                    let l = &lit[face.index()][object as usize];
                    let part = |k: usize| {
                        (w.x * l[tri[0]][k] + w.y * l[tri[1]][k] + w.z * l[tri[2]][k])
                            .clamp(DVec3::ZERO, DVec3::ONE)
                    };
                    (part(0) + part(1)).min(DVec3::ONE)
                }
                Model::Phong | Model::Blinn | Model::Unlit => {
                    let mix3 = |a: &[[f32; 3]]| {
                        let v = |i: usize| glam::Vec3::from(a[tri[i]]).as_dvec3();
                        w.x * v(0) + w.y * v(1) + w.z * v(2)
                    };
                    let uv = |i: usize| glam::Vec2::from(g.mesh.uvs[tri[i]]).as_dvec2();
                    shade_face(
                        o,
                        face,
                        &env,
                        &SurfacePoint {
                            position: g.model.transform_point3(mix3(&g.mesh.positions)),
                            normal: g.normals * mix3(&g.mesh.normals),
                            vertex_color: mix3(&g.mesh.colors),
                            uv: w.x * uv(0) + w.y * uv(1) + w.z * uv(2),
                        },
                    )
                }
            }
        })
        .collect())
}

/// Which side of a surface a pixel or vertex is lit for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Face {
    Front,
    /// A two-sided object's back face (GL_LIGHT_MODEL_TWO_SIDE).
    Back,
}

impl Face {
    fn of(back: bool) -> Self {
        if back { Face::Back } else { Face::Front }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// `object` shaded at `point` as its `face` is: a back face with its back material (the
/// front one where it has none) and the normal negated.
fn shade_face(object: &Object, face: Face, env: &Environment<'_>, point: &SurfacePoint) -> DVec3 {
    match face {
        Face::Front => shade_object(object, env, point),
        Face::Back => shade(
            object.back_material.as_ref().unwrap_or(&object.material),
            object.model,
            object.specular,
            object.power,
            env,
            &back_of(point),
        ),
    }
}

fn back_of(point: &SurfacePoint) -> SurfacePoint {
    SurfacePoint {
        normal: -point.normal,
        ..*point
    }
}

/// What the vertex stage passes on for `object`'s `face` at `point`: the colour and
/// nothing, or with separate specular the colour without the specular sum and that sum.
fn vertex_parts(
    object: &Object,
    face: Face,
    env: &Environment<'_>,
    point: &SurfacePoint,
) -> [DVec3; 2] {
    if !object.separate_specular {
        return [shade_face(object, face, env, point), DVec3::ZERO];
    }
    let (material, point) = match face {
        Face::Front => (&object.material, *point),
        Face::Back => (
            object.back_material.as_ref().unwrap_or(&object.material),
            back_of(point),
        ),
    };
    shade_parts(
        material,
        object.model,
        object.specular,
        object.power,
        env,
        &point,
    )
}

fn environment<'a>(
    scene: &'a Scene,
    camera: &CameraMatrices,
    textures: &'a Textures,
) -> Environment<'a> {
    Environment {
        textures,
        ambient: DVec3::from(scene.ambient),
        lights: &scene.lights,
        viewer: scene.viewer,
        eye: camera.eye,
        view_vector: camera.view_vector,
    }
}

/// Per face (front, back), per object, the vertex stage's lit colours (flat and Gouraud
/// shading: [`vertex_parts`]) of every vertex a visible triangle of that face uses; other
/// vertices are never lit.
fn vertex_colours(
    scene: &Scene,
    geometry: &SceneGeometry,
    coverage: &Coverage,
    env: &Environment<'_>,
) -> [Vec<Vec<[DVec3; 2]>>; 2] {
    [Face::Front, Face::Back].map(|face| {
        let mut needed: Vec<Vec<bool>> = scene
            .objects
            .iter()
            .zip(&geometry.objects)
            .map(|(o, g)| match o.model {
                Model::Flat | Model::Gouraud => vec![false; g.mesh.vertex_count()],
                _ => Vec::new(),
            })
            .collect();
        for ((&object, &t), &back) in coverage
            .object
            .iter()
            .zip(&coverage.triangle)
            .zip(&coverage.back_facing)
        {
            if object == BACKGROUND || Face::of(back) != face {
                continue;
            }
            let marks = &mut needed[object as usize];
            if marks.is_empty() {
                continue;
            }
            let indices = &geometry.objects[object as usize].mesh.indices;
            let corners = match scene.objects[object as usize].model {
                Model::Flat => 1,
                _ => 3,
            };
            for k in 0..corners {
                marks[indices[3 * t as usize + k] as usize] = true;
            }
        }
        needed
            .iter()
            .zip(scene.objects.iter().zip(&geometry.objects))
            .map(|(marks, (o, g))| {
                marks
                    .par_iter()
                    .enumerate()
                    .map(|(i, &needed)| {
                        if !needed {
                            return [DVec3::ZERO; 2];
                        }
                        let mesh = &g.mesh;
                        vertex_parts(
                            o,
                            face,
                            env,
                            &SurfacePoint {
                                position: g.model.transform_point3(
                                    glam::Vec3::from(mesh.positions[i]).as_dvec3(),
                                ),
                                normal: g.normals * glam::Vec3::from(mesh.normals[i]).as_dvec3(),
                                vertex_color: glam::Vec3::from(mesh.colors[i]).as_dvec3(),
                                uv: glam::Vec2::from(mesh.uvs[i]).as_dvec2(),
                            },
                        )
                    })
                    .collect()
            })
            .collect()
    })
}
