//! A scene through the reference pipeline: vertex transform, rasterization to a
//! visibility buffer ([`crate::coverage`]), then the equation evaluated once per visible
//! pixel (deferred, so that hidden surfaces cost nothing and one rasterization can be
//! shaded under several models).

use crate::coverage::{
    BACKGROUND, Coverage, Drawable, Fragment, FragmentTest, Kept, Rasterizer, Visibility,
};
use crate::cutout::CutoutTest;
use crate::lighting::{Environment, SurfacePoint, shade, shade_parts};
use crate::lighting::{direction, mapped_normal};
use crate::sampling::{
    Chain, Footprint, Pick, Textures, lod_candidates, sample_at_lod, sample_channel_at_lod,
    sample_mipmapped, uv_of,
};
use glam::{DMat3, DMat4, DVec2, DVec3};
use phongc_check::program::Output;
use phongc_check::{Channel, Coefficient, Material, Model, Object, Scene};
use phongc_scene::{
    CameraMatrices, Encoding, MeshData, TextureError, camera_matrices, normal_matrix, object_mesh,
};
use rayon::prelude::*;
use std::sync::Arc;

/// The stored value of linear `c` in [0, 1] under `output`: itself for `linear`, its
/// sRGB encoding (IEC 61966-2-1) for `srgb`.
pub fn encode(output: Output, c: f64) -> f64 {
    match output {
        Output::Linear => c,
        Output::Srgb if c <= 0.003_130_8 => 12.92 * c,
        Output::Srgb => 1.055 * c.powf(1.0 / 2.4) - 0.055,
    }
}

/// The largest difference of two colours' stored values (channel by channel).
pub(crate) fn stored_spread(output: Output, a: DVec3, b: DVec3) -> f64 {
    (0..3)
        .map(|i| {
            (encode(output, a[i].clamp(0.0, 1.0)) - encode(output, b[i].clamp(0.0, 1.0))).abs()
        })
        .fold(0.0, f64::max)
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

/// One object's mesh and placement.
pub(crate) struct ObjectGeometry {
    pub(crate) mesh: Arc<MeshData>,
    model: DMat4,
    normals: DMat3,
    /// The transform mirrors, so front faces turn clockwise.
    mirrored: bool,
    /// Back faces are drawn and lit too.
    two_sided: bool,
}

impl ObjectGeometry {
    /// The world tangent, bitangent and normal at weights `w` of triangle `tri`, a normal
    /// map's frame: at each vertex its MikkTSpace tangent and its sign times N × T, moved
    /// with the model matrix (directions along the surface, mirrored where it mirrors),
    /// and its normal with the normal matrix, each then at unit length (as a baker has
    /// them, whatever the model matrix scales), interpolated without normalizing.
    pub(crate) fn tangent_frame(&self, tri: [usize; 3], w: DVec3) -> [DVec3; 3] {
        let linear = DMat3::from_mat4(self.model);
        let weights = [w.x, w.y, w.z];
        let mut frame = [DVec3::ZERO; 3];
        for (k, &i) in tri.iter().enumerate() {
            let [x, y, z, sign] = self.mesh.tangents[i].map(f64::from);
            let tangent = DVec3::new(x, y, z);
            let normal = glam::Vec3::from(self.mesh.normals[i]).as_dvec3();
            let at_vertex = [
                linear * tangent,
                linear * (sign * normal.cross(tangent)),
                self.normals * normal,
            ];
            for (sum, v) in frame.iter_mut().zip(at_vertex) {
                *sum += weights[k] * direction(v);
            }
        }
        frame
    }
}

impl ObjectGeometry {
    /// The UV at pixel `p` of `coverage` (which shows this object there) and over its
    /// 2 × 2 quad.
    pub(crate) fn uv_at(&self, coverage: &Coverage, p: usize) -> (DVec2, Footprint) {
        uv_of(
            &self.mesh,
            coverage.triangle[p],
            coverage.weights[p],
            &coverage.quad_weights[p],
        )
    }
}

impl SceneGeometry {
    /// Object `object`'s texture coordinates at pixel `p` of `coverage`, and their
    /// footprint over the pixel's quad.
    pub(crate) fn uv_at(&self, object: usize, coverage: &Coverage, p: usize) -> (DVec2, Footprint) {
        self.objects[object].uv_at(coverage, p)
    }

    /// Object `i`'s mesh and placement.
    pub(crate) fn object(&self, i: usize) -> &ObjectGeometry {
        &self.objects[i]
    }

    /// The geometry of every object of `scene`, in order.
    pub fn new(scene: &Scene) -> Self {
        SceneGeometry {
            objects: scene
                .objects
                .iter()
                .map(|object| {
                    let model = phongc_scene::object_matrix(object);
                    ObjectGeometry {
                        mesh: object_mesh(object),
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

/// Which triangle each pixel of `scene` shows at `width` × `height`, every triangle
/// covering its whole area (a cut-out's alpha test, which needs its textures, is not
/// made: [`render`] makes it).
pub fn rasterize_scene(
    scene: &Scene,
    geometry: &SceneGeometry,
    width: u32,
    height: u32,
) -> Coverage {
    rasterize_picking(
        scene,
        geometry,
        (width, height),
        |_| true,
        (Visibility::FrontMost, None),
    )
}

/// Which triangle each pixel of `scene` shows at `width` × `height` among the objects
/// `drawn` selects (by index; the others draw nothing), each pixel showing the
/// triangle `visibility` picks, the cut-outs' fragments tested against their maps in
/// `textures` where given.
fn rasterize_picking(
    scene: &Scene,
    geometry: &SceneGeometry,
    (width, height): (u32, u32),
    drawn: impl Fn(usize) -> bool,
    (visibility, textures): (Visibility<'_>, Option<&Textures>),
) -> Coverage {
    let camera = camera_matrices(&scene.camera, width, height);
    let tests = cutout_tests(scene, geometry, textures);
    let kept = alpha_tests(&tests);
    let empty = MeshData::default();
    let drawables = drawables(geometry, &camera, &kept, drawn, &empty);
    Rasterizer::new(&drawables, width, height).rows(0..height, visibility)
}

/// Each object's cut-out test, where `textures` (its maps) are given.
pub(crate) fn cutout_tests<'a>(
    scene: &'a Scene,
    geometry: &'a SceneGeometry,
    textures: Option<&'a Textures>,
) -> Vec<Option<CutoutTest<'a>>> {
    scene
        .objects
        .iter()
        .zip(&geometry.objects)
        .map(|(o, g)| textures.and_then(|t| CutoutTest::new(o, &g.mesh, t)))
        .collect()
}

/// `tests` as the rasterizer asks them, fragment by fragment.
pub(crate) fn alpha_tests<'t>(
    tests: &'t [Option<CutoutTest<'_>>],
) -> Vec<Option<impl Fn(&Fragment) -> Kept + Sync + 't>> {
    tests
        .iter()
        .map(|t| t.as_ref().map(|t| move |f: &Fragment| t.kept(f)))
        .collect()
}

/// The objects `drawn` selects, as the rasterizer draws them at `camera` (the others
/// draw `empty`, nothing), each fragment of an object with a test in `kept` tested.
pub(crate) fn drawables<'a>(
    geometry: &'a SceneGeometry,
    camera: &CameraMatrices,
    kept: &'a [Option<impl Fn(&Fragment) -> Kept + Sync>],
    drawn: impl Fn(usize) -> bool,
    empty: &'a MeshData,
) -> Vec<Drawable<'a>> {
    geometry
        .objects
        .iter()
        .enumerate()
        .map(|(i, g)| Drawable {
            mesh: if drawn(i) { &g.mesh } else { empty },
            object_to_clip: camera.view_projection * g.model,
            mirrored: g.mirrored,
            two_sided: g.two_sided,
            alpha_test: kept
                .get(i)
                .and_then(Option::as_ref)
                .map(|k| k as FragmentTest<'_>),
        })
        .collect()
}

/// A pixel's texel is decided when every level of detail the LOD rules allow gives a
/// colour within half an 8-bit level of every other: whichever a device takes, its colour
/// is then within a quarter level of the reference's, far inside the cross-check's
/// allowance for rounding.
pub(crate) const LOD_DECIDED: f64 = 0.5 / 255.0;

/// The lit pixels of a coverage.
#[derive(Clone, Debug)]
pub struct Shading {
    /// Linear RGB per pixel (the background colour where nothing is drawn).
    pub color: Vec<DVec3>,
    /// Whether the pixel samples a texture where the level of detail Vulkan allows a
    /// device to choose changes its colour by more than half a level: not judged.
    pub lod_undecided: Vec<bool>,
}

/// The lit colour of every pixel of `coverage`, with the models, materials and lights
/// `scene` has now (its objects' geometry must be `geometry`'s); background elsewhere.
pub fn shade_scene(
    scene: &Scene,
    geometry: &SceneGeometry,
    coverage: &Coverage,
) -> Result<Vec<DVec3>, RenderError> {
    Ok(shade_scene_marked(scene, geometry, coverage)?.color)
}

/// [`shade_scene`], with the pixels whose texture level of detail is undecided marked.
pub fn shade_scene_marked(
    scene: &Scene,
    geometry: &SceneGeometry,
    coverage: &Coverage,
) -> Result<Shading, RenderError> {
    Ok(shade_with(
        scene,
        geometry,
        coverage,
        &Textures::for_scene(scene)?,
    ))
}

/// [`shade_scene_marked`] with `scene`'s textures already decoded.
pub(crate) fn shade_with(
    scene: &Scene,
    geometry: &SceneGeometry,
    coverage: &Coverage,
    textures: &Textures,
) -> Shading {
    let camera = camera_matrices(&scene.camera, coverage.width, coverage.image_height);
    let env = environment(scene, &camera, textures);
    // Every pairing of the colour maps' and the shininess map's bounds.
    let bounds = [
        (Pick::Lowest, Pick::Lowest),
        (Pick::Lowest, Pick::Highest),
        (Pick::Highest, Pick::Lowest),
        (Pick::Highest, Pick::Highest),
    ]
    .map(|(pick, exponent_pick)| Environment {
        pick,
        exponent_pick,
        ..env
    });
    let textured: Vec<bool> = scene.objects.iter().map(Object::is_textured).collect();
    let normal_maps = normal_map_chains(scene, textures);
    let modulation: Vec<Vec<ModulationKey>> = scene.objects.iter().map(modulation_keys).collect();
    let lit = vertex_colours(scene, geometry, coverage, &env, &modulation);
    let background = DVec3::from(scene.background);
    let (color, lod_undecided) = (0..coverage.object.len())
        .into_par_iter()
        .map(|p| {
            let object = coverage.object[p];
            if object == BACKGROUND {
                return (background, false);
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
                Model::Flat | Model::Gouraud => {
                    let l = &lit[face.index()][object as usize];
                    let part = |key: usize| mixed_part(o.model, |k| l[tri[k]][key], w);
                    let keys = &modulation[object as usize];
                    let footprint = (keys.len() > 1).then(|| g.uv_at(coverage, p));
                    let color = |pick: Pick| {
                        let mut sum = DVec3::ZERO;
                        for (key, texture) in keys.iter().enumerate() {
                            let factor =
                                modulation_factor(textures, texture, footprint.as_ref(), pick);
                            sum += factor * part(key);
                        }
                        sum.min(DVec3::ONE)
                    };
                    let undecided = keys.len() > 1 && {
                        let (low, high) = (color(Pick::Lowest), color(Pick::Highest));
                        stored_spread(scene.output, high, low) > LOD_DECIDED
                    };
                    (color(Pick::Middle), undecided)
                }
                Model::Phong | Model::Blinn | Model::Unlit => {
                    let (point, normals) =
                        pixel_point(g, coverage, p, tri, normal_maps[object as usize]);
                    let with = |normal: DVec3| SurfacePoint { normal, ..point };
                    let color = shade_face(o, face, &env, &with(normals[0]));
                    let undecided = textured[object as usize] && {
                        let (mut low, mut high) = (color, color);
                        for &normal in &normals {
                            for env in &bounds {
                                let c = shade_face(o, face, env, &with(normal));
                                low = low.min(c);
                                high = high.max(c);
                            }
                        }
                        stored_spread(scene.output, high, low) > LOD_DECIDED
                    };
                    (color, undecided)
                }
            }
        })
        .unzip();
    Shading {
        color,
        lod_undecided,
    }
}

/// A flat or Gouraud pixel's part: flat, the provoking vertex's sums; Gouraud, each of
/// the vertices' two sums interpolated with the weights `w` and clamped apart (each is
/// in [0, 1], but the weights of a pixel that coverage puts in a sliver may not be:
/// docs/language.md, "The lighting equation" clamps the output); the two added.
/// `corner(k)` is corner k's two sums.
pub(crate) fn mixed_part(model: Model, corner: impl Fn(usize) -> [DVec3; 2], w: DVec3) -> DVec3 {
    let [a, b] = match model {
        Model::Flat => corner(0),
        _ => {
            let [c0, c1, c2] = [0, 1, 2].map(&corner);
            [0, 1].map(|k| (w.x * c0[k] + w.y * c1[k] + w.z * c2[k]).clamp(DVec3::ZERO, DVec3::ONE))
        }
    };
    a + b
}

/// What a modulated part is multiplied by at a pixel (GL_MODULATE): its texture's texel
/// at the pixel's `footprint` (its UV and quad), at the level of detail `pick` takes; 1
/// for the untextured part.
pub(crate) fn modulation_factor(
    textures: &Textures,
    key: &ModulationKey,
    footprint: Option<&(DVec2, Footprint)>,
    pick: Pick,
) -> DVec3 {
    match (key, footprint) {
        (Some((path, addressing)), Some((uv, footprint))) => {
            textures.colour(path).map_or(DVec3::ZERO, |chain| {
                sample_mipmapped(chain, *uv, *addressing, Some(footprint), pick)
            })
        }
        _ => DVec3::ONE,
    }
}

/// Each object's normal or height map, loaded, where it draws one.
pub(crate) fn normal_map_chains<'t>(
    scene: &'t Scene,
    textures: &'t Textures,
) -> Vec<Option<NormalMapChain<'t>>> {
    scene
        .objects
        .iter()
        .map(|o| {
            if !o.normal_mapped() {
                return None;
            }
            let m = &o.material;
            let (map, height) = match (&m.normal_map, &m.bump_map) {
                (Some(n), _) => (n, None),
                (None, Some(b)) => (&b.map, Some((b.scale, b.channel))),
                (None, None) => return None,
            };
            Some(NormalMapChain {
                path: &map.path,
                chain: textures.get(&map.path, Encoding::Linear)?,
                addressing: map.addressing,
                height,
            })
        })
        .collect()
}

/// Vertex `i` of `g` as the vertex stage lights it.
pub(crate) fn vertex_point(g: &ObjectGeometry, i: usize) -> SurfacePoint {
    let mesh = &g.mesh;
    SurfacePoint {
        position: g
            .model
            .transform_point3(glam::Vec3::from(mesh.positions[i]).as_dvec3()),
        normal: g.normals * glam::Vec3::from(mesh.normals[i]).as_dvec3(),
        vertex_color: glam::Vec3::from(mesh.colors[i]).as_dvec3(),
        uv: glam::Vec2::from(mesh.uvs[i]).as_dvec2(),
        footprint: None,
    }
}

/// The material a face of `object` is lit with, and `point` as that face sees it (a back
/// face's normal reversed).
pub(crate) fn face_inputs<'o>(
    object: &'o Object,
    face: Face,
    point: &SurfacePoint,
) -> (&'o Material, SurfacePoint) {
    match face {
        Face::Front => (&object.material, *point),
        Face::Back => (
            object.back_material.as_ref().unwrap_or(&object.material),
            back_of(point),
        ),
    }
}

/// The surface at pixel `p` of `coverage` (on triangle `tri` of `g`): the attributes
/// interpolated with the pixel's weights, and the normals a normal map gives there at each
/// level of detail and sub-texel rounding a device may take (the reference's own first;
/// the interpolated normal alone where there is no map).
pub(crate) fn pixel_point(
    g: &ObjectGeometry,
    coverage: &Coverage,
    p: usize,
    tri: [usize; 3],
    normal_map: Option<NormalMapChain<'_>>,
) -> (SurfacePoint, Vec<DVec3>) {
    let w = coverage.weights[p];
    let mix3 = |a: &[[f32; 3]]| {
        let v = |i: usize| glam::Vec3::from(a[tri[i]]).as_dvec3();
        w.x * v(0) + w.y * v(1) + w.z * v(2)
    };
    let uv = |i: usize| glam::Vec2::from(g.mesh.uvs[tri[i]]).as_dvec2();
    let at = |w: DVec3| w.x * uv(0) + w.y * uv(1) + w.z * uv(2);
    let point = SurfacePoint {
        position: g.model.transform_point3(mix3(&g.mesh.positions)),
        normal: g.normals * mix3(&g.mesh.normals),
        vertex_color: mix3(&g.mesh.colors),
        uv: at(w),
        footprint: Some(Footprint {
            quad: coverage.quad_weights[p].map(at),
        }),
    };
    // A normal map's normal at each level of detail it is tried at (the
    // reference's own first); the unperturbed normal where there is none.
    let normals: Vec<DVec3> = match normal_map {
        Some(map) => {
            let frame = g.tangent_frame(tri, w);
            lod_candidates(map.chain, point.footprint.as_ref())
                .into_iter()
                .flat_map(|lod| sub_texel_offsets(map.chain, lod).map(|offset| (lod, offset)))
                .map(|(lod, offset)| {
                    let (m, _) = map.tangent_space(point.uv + offset, lod);
                    mapped_normal(m, frame[0], frame[1], frame[2])
                })
                .collect()
        }
        None => vec![point.normal],
    };
    (point, normals)
}

/// A device's bilinear weights have `subTexelPrecisionBits` (8 on lavapipe and the
/// desktop drivers): a weight may be off by half a step, 1/512 of a texel.
const SUB_TEXEL_ROUNDING: f64 = 1.0 / 512.0;

/// The UV offsets that move `lod`'s finer level by the weight rounding a device may make:
/// none first (the reference's own), then half a step each way along u and v. A normal
/// map's effect is steep where its normals turn sharply, so this rounding, harmless for
/// a colour, can move a highlight.
fn sub_texel_offsets(chain: &Chain, lod: f64) -> [DVec2; 5] {
    let level = (lod.max(0.0).floor() as usize).min(chain.levels.len() - 1);
    let t = &chain.levels[level];
    let step = DVec2::new(
        SUB_TEXEL_ROUNDING / f64::from(t.width),
        SUB_TEXEL_ROUNDING / f64::from(t.height),
    );
    [
        DVec2::ZERO,
        DVec2::new(step.x, 0.0),
        DVec2::new(-step.x, 0.0),
        DVec2::new(0.0, step.y),
        DVec2::new(0.0, -step.y),
    ]
}

/// An object's normal or height map, loaded.
#[derive(Clone, Copy)]
pub(crate) struct NormalMapChain<'a> {
    pub(crate) path: &'a std::path::Path,
    pub(crate) chain: &'a Chain,
    addressing: phongc_check::Addressing,
    /// `Some((s, c))` for a height map of scale s, its heights in channel c.
    height: Option<(f64, Channel)>,
}

impl NormalMapChain<'_> {
    /// The tangent-space normal m at `uv` and level of detail `lod`, and the normal map's
    /// texel it came from (none for a height map).
    pub(crate) fn tangent_space(&self, uv: DVec2, lod: f64) -> (DVec3, Option<DVec3>) {
        match self.height {
            None => {
                let texel = sample_at_lod(self.chain, uv, self.addressing, lod);
                (2.0 * texel - DVec3::ONE, Some(texel))
            }
            Some(height) => (height_slope(self, uv, lod, height), None),
        }
    }
}

/// docs/language.md's "Real assets" tangent-space normal of a height map at `uv`: (−s · ∂h/∂x, −s · ∂h/∂y, 1),
/// the slopes per texel of level 0 by central differences of the height's channel (each
/// sample at level of detail `lod`), y up the image.
fn height_slope(
    map: &NormalMapChain<'_>,
    uv: DVec2,
    lod: f64,
    (scale, channel): (f64, Channel),
) -> DVec3 {
    let base = &map.chain.levels[0];
    let step = DVec2::new(1.0 / f64::from(base.width), 1.0 / f64::from(base.height));
    let h = |at: DVec2| sample_channel_at_lod(map.chain, at, map.addressing, lod, channel);
    let dx = 0.5 * (h(uv + DVec2::new(step.x, 0.0)) - h(uv - DVec2::new(step.x, 0.0)));
    let dy = 0.5 * (h(uv - DVec2::new(0.0, step.y)) - h(uv + DVec2::new(0.0, step.y)));
    DVec3::new(-scale * dx, -scale * dy, 1.0)
}

/// Which side of a surface a pixel or vertex is lit for.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Face {
    Front,
    /// A two-sided object's back face (GL_LIGHT_MODEL_TWO_SIDE).
    Back,
}

impl Face {
    pub(crate) fn of(back: bool) -> Self {
        if back { Face::Back } else { Face::Front }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// `object` shaded at `point` as its `face` is: a back face with its back material (the
/// front one where it has none) and the normal negated.
fn shade_face(object: &Object, face: Face, env: &Environment<'_>, point: &SurfacePoint) -> DVec3 {
    let (material, point) = face_inputs(object, face, point);
    shade(
        material,
        object.model,
        object.specular,
        object.power,
        env,
        &point,
    )
}

fn back_of(point: &SurfacePoint) -> SurfacePoint {
    SurfacePoint {
        normal: -point.normal,
        ..*point
    }
}

/// A part of a flat or Gouraud object's colour: the terms a colour texture (a file, as
/// sampled) multiplies per fragment, or (`None`) the terms no texture multiplies.
pub(crate) type ModulationKey = Option<(Arc<std::path::Path>, phongc_check::Addressing)>;

/// The parts a flat or Gouraud `object`'s colour is summed in: the plain part first, then
/// one per colour texture of its materials (OpenGL's `GL_MODULATE` applies a texture per
/// fragment to a colour lit per vertex; docs/language.md's "The lighting equation" per-vertex models do so for each
/// texture a coefficient is). Every other model's colour is one part.
pub(crate) fn modulation_keys(object: &Object) -> Vec<ModulationKey> {
    let mut keys: Vec<ModulationKey> = vec![None];
    if matches!(object.model, Model::Flat | Model::Gouraud) {
        for m in object.materials() {
            for c in [&m.emissive, &m.ambient, &m.diffuse, &m.specular] {
                if let Coefficient::Texture {
                    path, addressing, ..
                } = c
                {
                    let key = Some((path.clone(), *addressing));
                    if !keys.contains(&key) {
                        keys.push(key);
                    }
                }
            }
        }
    }
    keys
}

/// `material` with only the coefficients of part `key`: those that are its texture times
/// a colour become that colour (the texel is applied per fragment), those of other parts
/// zero.
pub(crate) fn part_of(material: &Material, key: &ModulationKey) -> Material {
    let keep = |c: &Coefficient| match (c, key) {
        (
            Coefficient::Texture {
                path,
                scale,
                addressing,
            },
            Some((p, a)),
        ) if path == p && addressing == a => Coefficient::Constant(*scale),
        (Coefficient::Texture { .. }, _) | (_, Some(_)) => Coefficient::Constant([0.0; 3]),
        (c, None) => c.clone(),
    };
    Material {
        emissive: keep(&material.emissive),
        ambient: keep(&material.ambient),
        diffuse: keep(&material.diffuse),
        specular: keep(&material.specular),
        ..material.clone()
    }
}

/// What the vertex stage passes on for `object`'s `face` at `point`, per part of `keys`:
/// the colour and nothing, or with separate specular the colour without the specular sum
/// and that sum.
fn vertex_parts(
    object: &Object,
    face: Face,
    env: &Environment<'_>,
    point: &SurfacePoint,
    keys: &[ModulationKey],
) -> Vec<[DVec3; 2]> {
    let (material, point) = face_inputs(object, face, point);
    keys.iter()
        .map(|key| {
            let material = part_of(material, key);
            let (model, form, power) = (object.model, object.specular, object.power);
            if object.separate_specular {
                shade_parts(&material, model, form, power, env, &point)
            } else {
                [
                    shade(&material, model, form, power, env, &point),
                    DVec3::ZERO,
                ]
            }
        })
        .collect()
}

pub(crate) fn environment<'a>(
    scene: &'a Scene,
    camera: &CameraMatrices,
    textures: &'a Textures,
) -> Environment<'a> {
    Environment {
        textures,
        pick: Pick::Middle,
        exponent_pick: Pick::Middle,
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
    modulation: &[Vec<ModulationKey>],
) -> [Vec<Vec<Vec<[DVec3; 2]>>>; 2] {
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
            .zip(modulation)
            .map(|((marks, (o, g)), keys)| {
                marks
                    .par_iter()
                    .enumerate()
                    .map(|(i, &needed)| {
                        if !needed {
                            return vec![[DVec3::ZERO; 2]; keys.len()];
                        }
                        vertex_parts(o, face, env, &vertex_point(g, i), keys)
                    })
                    .collect()
            })
            .collect()
    })
}
