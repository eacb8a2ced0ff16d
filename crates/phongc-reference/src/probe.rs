//! One pixel explained (docs/language.md, "Why is this pixel this colour?"): the surface
//! it shows, where the equation was evaluated for it (the pixel, or its triangle's
//! vertices), and every term, from the reference's own evaluation. Only the pixel's band
//! of rows is rasterized and shaded: a probe does not render the image.

use crate::coverage::ROW_ALIGNMENT;
use crate::lighting::{Evaluation, SurfacePoint, explain};
use crate::raster::{
    Face, RenderError, SceneGeometry, encode, environment, face_inputs, mixed_part,
    modulation_factor, modulation_keys, normal_map_chains, part_of, pixel_point, vertex_point,
};
use crate::render::{Run, with_setup};
use crate::sampling::Pick;
use glam::DVec3;
use phongc_check::vocabulary::Keyword;
use phongc_check::{Model, Scene};

/// What the reference says of one pixel.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Probe {
    /// The pixel, (x, y) from the top left.
    pub pixel: [u32; 2],
    /// The image's width and height.
    pub size: [u32; 2],
    /// The surface the pixel shows; `None` for the background.
    pub surface: Option<ProbedSurface>,
    /// The pixel's linear colour as the reference draws it: the surface's (the scene's
    /// background colour where no surface is), then each of `layers` blended over it.
    pub color: [f64; 3],
    /// `color` as stored: `linear` as it is, `srgb` encoded; then quantized to 8 bits.
    pub stored: [f64; 3],
    /// The 8-bit levels of `stored`.
    pub levels: [u8; 3],
    /// The scene's `output`.
    pub output: &'static str,
    /// Each translucent fragment blended at the pixel, in the order it is blended (by
    /// object in scene order, then by triangle).
    pub layers: Vec<ProbedLayer>,
}

impl Probe {
    /// Whether a translucent object is blended over the surface at this pixel.
    pub fn blended(&self) -> bool {
        !self.layers.is_empty()
    }
}

/// One translucent fragment blended over a pixel.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ProbedLayer {
    /// The translucent object's name.
    pub object: String,
    /// Its index in the scene.
    pub object_index: usize,
    /// The triangle.
    pub triangle: u32,
    /// Whether it is the triangle's back face.
    pub back_face: bool,
    /// Its alpha: the material's, times an opacity map's texel.
    pub alpha: f64,
    /// The colour it is blended over.
    pub over: [f64; 3],
    /// Its own colour.
    pub shaded: [f64; 3],
    /// shaded · alpha + over · (1 − alpha).
    pub result: [f64; 3],
    /// How its own colour was evaluated.
    pub evaluated: Evaluated,
}

/// The surface a pixel shows.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ProbedSurface {
    /// The object's name in the scene.
    pub object: String,
    /// Its index in the scene.
    pub object_index: usize,
    /// The triangle of its mesh.
    pub triangle: u32,
    /// The triangle's vertices, in mesh order.
    pub vertices: [u32; 3],
    /// The object's model.
    pub model: &'static str,
    /// Whether the pixel shows the triangle's back face (a two-sided object's).
    pub back_face: bool,
    /// The perspective-correct barycentric weights of `vertices` at the pixel centre.
    pub weights: [f64; 3],
    /// P, interpolated, in world space.
    pub position: [f64; 3],
    /// The interpolated world normal, before a normal map and normalization.
    pub normal: [f64; 3],
    /// The interpolated texture coordinates.
    pub uv: [f64; 2],
    /// Where and how the equation was evaluated.
    pub evaluated: Evaluated,
    /// The equation's unit vectors at the pixel, as lines on the image (where the
    /// equation was evaluated at the pixel): for drawing them over it.
    pub arrows: Vec<Arrow>,
}

/// One of the equation's vectors drawn from P, projected onto the image: from P to
/// P + s · vector, s a fifth of the distance to the eye.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Arrow {
    /// `N`, `V`, `L <light>`, `R <light>` or `H <light>`.
    pub label: String,
    /// Where it starts and ends, in pixels from the image's top left (the end may be
    /// off the image, or missing where it falls behind the eye).
    pub from: [f64; 2],
    /// Where it ends.
    pub to: Option<[f64; 2]>,
}

/// Where the equation was evaluated for a pixel.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Evaluated {
    /// At the pixel (phong, blinn, unlit): with `normal` (a normal map's, where the
    /// object has one) in place of the interpolated one.
    Pixel {
        /// The normal the equation was given.
        normal: [f64; 3],
        /// What a normal or height map did to it, where the object has one.
        mapped: Option<MappedNormal>,
        /// The evaluation; its `color` is the pixel's.
        evaluation: Box<Evaluation>,
    },
    /// At the triangle's vertices (gouraud: all three, mixed with the weights and each
    /// part clamped; flat: the provoking vertex, the first, alone).
    Vertices {
        /// Each vertex evaluated, with its weight in the mix (1 for a flat triangle's).
        vertices: Vec<VertexEvaluation>,
    },
    /// A per-vertex model under a colour texture: its parts lit per vertex and each
    /// multiplied by its texture per pixel (`GL_MODULATE`).
    Modulated {
        /// Each part, the untextured one first.
        parts: Vec<ModulatedPart>,
    },
}

/// What `map` did to the normal at `point` (of `coverage`'s pixel `p`, of triangle `tri`)
/// as `pixel_point`'s first normal, the one the reference shades with, came from it.
fn normal_map_record(
    g: &crate::raster::ObjectGeometry,
    coverage: &crate::Coverage,
    (p, tri): (usize, [usize; 3]),
    point: &SurfacePoint,
    map: crate::raster::NormalMapChain<'_>,
) -> MappedNormal {
    let [tangent, bitangent, normal] = g.tangent_frame(tri, coverage.weights[p]);
    let (lod, level) = crate::sampling::reported_lod(Some(map.chain), point.footprint.as_ref());
    let (m, texel) = map.tangent_space(point.uv, lod);
    MappedNormal {
        file: map.path.display().to_string(),
        lod,
        level,
        texel: texel.map(|t| t.to_array()),
        tangent_space: m.to_array(),
        tangent: tangent.to_array(),
        bitangent: bitangent.to_array(),
        normal: normal.to_array(),
        mapped: crate::lighting::mapped_normal(m, tangent, bitangent, normal).to_array(),
    }
}

/// What a normal or height map did to a pixel's normal (docs/language.md, "Real assets").
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MappedNormal {
    /// The map's file, as the program resolved it.
    pub file: String,
    /// The level of detail it was sampled at.
    pub lod: f64,
    /// The level sampled: `lod` clamped to the map's levels.
    pub level: f64,
    /// A normal map's filtered texel (linear); `None` for a height map.
    pub texel: Option<[f64; 3]>,
    /// m, the normal in tangent space: 2 · texel − 1, or a height map's
    /// (−s · ∂h/∂x, −s · ∂h/∂y, 1).
    pub tangent_space: [f64; 3],
    /// The interpolated tangent T (world space, not normalized).
    pub tangent: [f64; 3],
    /// The interpolated bitangent B.
    pub bitangent: [f64; 3],
    /// The interpolated normal N.
    pub normal: [f64; 3],
    /// m.x · T + m.y · B + m.z · N: the normal the equation is given.
    pub mapped: [f64; 3],
}

/// The equation at one vertex of a per-vertex object.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VertexEvaluation {
    /// The vertex's index in the mesh.
    pub vertex: u32,
    /// Its weight in the pixel's mix.
    pub weight: f64,
    /// The evaluation at the vertex.
    pub evaluation: Evaluation,
}

/// Why a pixel cannot be probed.
#[derive(Debug, thiserror::Error)]
pub enum ProbeError {
    /// The pixel is not in the image.
    #[error("pixel ({x}, {y}) is outside the {width}×{height} image")]
    Outside {
        /// The pixel's x.
        x: u32,
        /// The pixel's y.
        y: u32,
        /// The image's width.
        width: u32,
        /// The image's height.
        height: u32,
    },
    /// The scene's textures could not be read.
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// What evaluating one covered pixel gives: the evaluation, the surface point, the
/// triangle's vertices and the face lit.
pub(crate) struct PixelEvaluation {
    pub evaluated: Evaluated,
    pub point: SurfacePoint,
    pub tri: [usize; 3],
    pub face: Face,
}

/// Evaluates the equation for covered pixels of a scene as its shading does, term by term.
pub(crate) struct PixelEvaluator<'a> {
    scene: &'a Scene,
    geometry: &'a SceneGeometry,
    env: crate::lighting::Environment<'a>,
    normal_maps: Vec<Option<crate::raster::NormalMapChain<'a>>>,
    /// Each object's modulated parts (one, `None`, where nothing is modulated).
    modulation: Vec<Vec<crate::raster::ModulationKey>>,
}

impl<'a> PixelEvaluator<'a> {
    /// The evaluator of `run`'s scene, seen by its camera.
    pub fn new(run: &Run<'a>) -> Self {
        PixelEvaluator {
            scene: run.scene,
            geometry: run.geometry,
            env: environment(run.scene, &run.camera, run.textures),
            normal_maps: normal_map_chains(run.scene, run.textures),
            modulation: run.scene.objects.iter().map(modulation_keys).collect(),
        }
    }

    /// The covered pixel `p` of `coverage` evaluated.
    pub fn evaluate(&self, coverage: &crate::Coverage, p: usize) -> PixelEvaluation {
        let index = coverage.object[p] as usize;
        let (object, g) = (&self.scene.objects[index], self.geometry.object(index));
        let triangle = coverage.triangle[p];
        let tri = [0, 1, 2].map(|k| g.mesh.indices[3 * triangle as usize + k] as usize);
        let (point, normals) = pixel_point(g, coverage, p, tri, self.normal_maps[index]);
        let env = &self.env;
        let face = Face::of(coverage.back_facing[p]);
        let forms = (object.model, object.specular, object.power);
        let w = coverage.weights[p].to_array();
        let evaluated = match object.model {
            Model::Phong | Model::Blinn | Model::Unlit => {
                let with = SurfacePoint {
                    normal: normals[0],
                    ..point
                };
                let (material, at) = face_inputs(object, face, &with);
                Evaluated::Pixel {
                    normal: normals[0].to_array(),
                    mapped: self.normal_maps[index]
                        .map(|map| normal_map_record(g, coverage, (p, tri), &point, map)),
                    evaluation: Box::new(explain(material, forms, false, env, &at)),
                }
            }
            Model::Flat | Model::Gouraud if self.modulation[index].len() > 1 => {
                Evaluated::Modulated {
                    parts: self.modulated_parts(index, coverage, p, tri),
                }
            }
            Model::Flat | Model::Gouraud => {
                let corners = if object.model == Model::Flat { 1 } else { 3 };
                let vertices = (0..corners)
                    .map(|k| {
                        let (material, at) = face_inputs(object, face, &vertex_point(g, tri[k]));
                        VertexEvaluation {
                            vertex: tri[k] as u32,
                            weight: if corners == 1 { 1.0 } else { w[k] },
                            evaluation: explain(
                                material,
                                forms,
                                object.separate_specular,
                                env,
                                &at,
                            ),
                        }
                    })
                    .collect();
                Evaluated::Vertices { vertices }
            }
        };
        PixelEvaluation {
            evaluated,
            point,
            tri,
            face,
        }
    }
}

impl PixelEvaluator<'_> {
    /// The parts of a flat or Gouraud pixel under a colour texture: each lit at the
    /// triangle's vertices with the part's coefficients, mixed, and multiplied by its
    /// texture's texel at the pixel, as the shading does.
    fn modulated_parts(
        &self,
        index: usize,
        coverage: &crate::Coverage,
        p: usize,
        tri: [usize; 3],
    ) -> Vec<ModulatedPart> {
        let (object, g) = (&self.scene.objects[index], self.geometry.object(index));
        let face = Face::of(coverage.back_facing[p]);
        let forms = (object.model, object.specular, object.power);
        let corners = if object.model == Model::Flat { 1 } else { 3 };
        let w = coverage.weights[p];
        let footprint = g.uv_at(coverage, p);
        self.modulation[index]
            .iter()
            .map(|key| {
                let vertices: Vec<VertexEvaluation> = (0..corners)
                    .map(|k| {
                        let (material, at) = face_inputs(object, face, &vertex_point(g, tri[k]));
                        VertexEvaluation {
                            vertex: tri[k] as u32,
                            weight: if corners == 1 { 1.0 } else { w.to_array()[k] },
                            evaluation: explain(
                                &part_of(material, key),
                                forms,
                                object.separate_specular,
                                &self.env,
                                &at,
                            ),
                        }
                    })
                    .collect();
                let corner = |k: usize| vertices[k].evaluation.parts.map(DVec3::from);
                let mixed = mixed_part(object.model, corner, w);
                let factor =
                    modulation_factor(self.env.textures, key, Some(&footprint), Pick::Middle);
                let texel = key.as_ref().map(|(path, _)| {
                    let chain = self.env.textures.colour(path);
                    let (lod, level) = crate::sampling::reported_lod(chain, Some(&footprint.1));
                    TextureFactor {
                        file: path.display().to_string(),
                        uv: footprint.0.to_array(),
                        lod,
                        level,
                        value: factor.to_array(),
                    }
                });
                ModulatedPart {
                    texel,
                    vertices,
                    mixed: mixed.to_array(),
                    product: (factor * mixed).to_array(),
                }
            })
            .collect()
    }
}

/// One part of a flat or Gouraud pixel under a colour texture (`GL_MODULATE`): the
/// coefficients of one texture (or those of none), lit per vertex, times its texel.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModulatedPart {
    /// The texture the part is multiplied by at the pixel; `None` for the untextured
    /// coefficients, multiplied by 1.
    pub texel: Option<TextureFactor>,
    /// Each vertex lit with the part's coefficients (a texture's replaced by its scale,
    /// the other parts' zero), with its weight.
    pub vertices: Vec<VertexEvaluation>,
    /// The part at the pixel: the vertices' sums mixed with the weights, each clamped,
    /// added (flat: the provoking vertex's).
    pub mixed: [f64; 3],
    /// `mixed` times the texel: the pixel is the parts' products summed, clamped to 1.
    pub product: [f64; 3],
}

/// A colour texture's texel at a pixel, which a modulated part is multiplied by.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TextureFactor {
    /// The file, as the program resolved it.
    pub file: String,
    /// The texture coordinates at the pixel.
    pub uv: [f64; 2],
    /// The level of detail sampled at.
    pub lod: f64,
    /// The level sampled: `lod` clamped to the texture's levels.
    pub level: f64,
    /// The filtered texel, linear.
    pub value: [f64; 3],
}

/// Pixel (`x`, `y`) of `scene` drawn at `width` × `height`, explained.
pub fn probe(
    scene: &Scene,
    (width, height): (u32, u32),
    (x, y): (u32, u32),
) -> Result<Probe, ProbeError> {
    if x >= width || y >= height {
        return Err(ProbeError::Outside {
            x,
            y,
            width,
            height,
        });
    }
    // The pixel's band of rows alone: the rasterizer's bands start every ROW_ALIGNMENT rows.
    let start = y / ROW_ALIGNMENT * ROW_ALIGNMENT;
    let rows = start..(start + ROW_ALIGNMENT).min(height);
    let p = ((y - start) * width + x) as usize;
    let probe = with_setup(scene, (width, height), |run, opaque, layers| {
        // The render's own run of these rows, watching the pixel's blends.
        let (frame, watched) = run.render(opaque, layers, rows, Some(p));
        let evaluator = PixelEvaluator::new(run);
        let surface = watched
            .surface
            .map(|pixel| surface(&evaluator, &pixel, (&run.camera, (width, height))));
        let layers = watched
            .blends
            .into_iter()
            .map(|b| {
                let object = &scene.objects[b.object];
                let PixelEvaluation { evaluated, .. } = evaluator.evaluate(&b.fragment, 0);
                ProbedLayer {
                    object: object.name.clone(),
                    object_index: b.object,
                    triangle: b.fragment.triangle[0],
                    back_face: b.fragment.back_facing[0],
                    alpha: b.alpha,
                    over: b.over.to_array(),
                    shaded: b.shaded.to_array(),
                    result: b.result.to_array(),
                    evaluated,
                }
            })
            .collect::<Vec<_>>();
        let color = frame.color[p];
        let stored = color
            .to_array()
            .map(|c| encode(scene.output, c.clamp(0.0, 1.0)));
        Probe {
            pixel: [x, y],
            size: [width, height],
            surface,
            color: color.to_array(),
            stored,
            levels: stored.map(|c| (c * 255.0).round() as u8),
            output: scene.output.keyword(),
            layers,
        }
    })?;
    Ok(probe)
}

/// The opaque surface a pixel shows (`pixel`, its 1 × 1 coverage), evaluated.
fn surface(
    evaluator: &PixelEvaluator<'_>,
    pixel: &crate::Coverage,
    view: (&phongc_scene::CameraMatrices, (u32, u32)),
) -> ProbedSurface {
    let (coverage, p) = (pixel, 0);
    let scene = evaluator.scene;
    let index = coverage.object[p] as usize;
    let object = &scene.objects[index];
    let PixelEvaluation {
        evaluated,
        point,
        tri,
        face,
    } = evaluator.evaluate(coverage, p);
    let arrows = match &evaluated {
        Evaluated::Pixel { evaluation, .. } => {
            let (camera, size) = view;
            arrows(
                scene,
                (camera, size, object.specular),
                point.position,
                evaluation,
            )
        }
        _ => Vec::new(),
    };
    ProbedSurface {
        object: object.name.clone(),
        object_index: index,
        triangle: coverage.triangle[p],
        vertices: tri.map(|i| i as u32),
        model: object.model.keyword(),
        back_face: face == Face::Back,
        weights: coverage.weights[p].to_array(),
        position: point.position.to_array(),
        normal: point.normal.to_array(),
        uv: point.uv.to_array(),
        evaluated,
        arrows,
    }
}

/// N, V, and each evaluated light's L and R (or H, for the halfway form) at `p`, as
/// lines on the image.
fn arrows(
    scene: &Scene,
    (camera, (width, height), specular): (
        &phongc_scene::CameraMatrices,
        (u32, u32),
        phongc_check::SpecularForm,
    ),
    p: glam::DVec3,
    evaluation: &Evaluation,
) -> Vec<Arrow> {
    use glam::DVec3;
    let pixel = |world: DVec3| {
        let clip = camera.view_projection * world.extend(1.0);
        (clip.w > 0.0).then(|| {
            let ndc = clip.truncate() / clip.w;
            [
                (ndc.x + 1.0) * 0.5 * f64::from(width),
                (1.0 - ndc.y) * 0.5 * f64::from(height),
            ]
        })
    };
    let Some(from) = pixel(p) else {
        return Vec::new();
    };
    let length = 0.2 * (camera.eye - p).length();
    let arrow = |label: String, d: DVec3| Arrow {
        label,
        from,
        to: pixel(p + length * d),
    };
    let c = &evaluation.coefficients;
    let (n, v) = (DVec3::from(c.n), DVec3::from(c.v));
    let mut out = vec![arrow("N".into(), n), arrow("V".into(), v)];
    for term in evaluation.lights.iter().filter(|t| t.skipped.is_none()) {
        let name = scene
            .lights
            .get(term.light)
            .map_or("?", |l| l.name.as_str());
        let l = DVec3::from(term.l);
        out.push(arrow(format!("L {name}"), l));
        let (label, d) = match specular {
            phongc_check::SpecularForm::Halfway => ("H", crate::lighting::direction(l + v)),
            phongc_check::SpecularForm::Reflect => ("R", 2.0 * n.dot(l) * n - l),
        };
        out.push(arrow(format!("{label} {name}"), d));
    }
    out
}
