//! A scanline-free, edge-function rasterizer that follows the Vulkan/WebGPU rules the GPU
//! applies, so the reference image can be compared pixel by pixel.

use crate::lighting::{Environment, SurfacePoint, shade_object};
use crate::sampling::Textures;
use glam::{DMat3, DVec3, DVec4};
use phongc_check::{Model, Object, Scene};
use phongc_scene::{
    MeshData, MeshError, TextureError, build_mesh, camera_matrices, model_matrix, normal_matrix,
};
use rayon::prelude::*;

/// The id of a pixel no triangle covers.
pub const BACKGROUND: u32 = u32::MAX;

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
}

/// Why a scene could not be rendered.
#[derive(Debug)]
pub enum RenderError {
    /// An object's mesh could not be built.
    Mesh(MeshError),
    /// A material's texture could not be loaded.
    Texture(TextureError),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::Mesh(e) => write!(f, "{e}"),
            RenderError::Texture(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// A vertex after the vertex stage, with what the fragment stage interpolates.
#[derive(Clone, Copy, Debug, Default)]
struct Vertex {
    clip: DVec4,
    position: DVec3,
    normal: DVec3,
    vertex_color: DVec3,
    /// The texture coordinates in x and y.
    uv: DVec3,
    /// The lit colour, for flat and Gouraud shading.
    lit: DVec3,
}

impl Vertex {
    fn lerp(&self, other: &Vertex, t: f64) -> Vertex {
        Vertex {
            clip: self.clip.lerp(other.clip, t),
            position: self.position.lerp(other.position, t),
            normal: self.normal.lerp(other.normal, t),
            vertex_color: self.vertex_color.lerp(other.vertex_color, t),
            uv: self.uv.lerp(other.uv, t),
            lit: self.lit.lerp(other.lit, t),
        }
    }
}

/// A triangle ready to rasterize: screen-space vertices and what it shades with.
struct Triangle {
    object: u32,
    index: u32,
    vertices: [Vertex; 3],
    /// Framebuffer x, y and depth of each vertex.
    screen: [DVec3; 3],
    /// The flat colour (the provoking vertex's), for flat shading.
    flat: DVec3,
    min_y: f64,
    max_y: f64,
}

/// Clips a triangle against the near plane (clip z ≥ 0); the other planes are handled
/// per pixel (the viewport bounds and the depth range).
fn clip_near(vertices: [Vertex; 3]) -> Vec<Vertex> {
    let mut out = Vec::with_capacity(4);
    for i in 0..3 {
        let (a, b) = (vertices[i], vertices[(i + 1) % 3]);
        let (da, db) = (a.clip.z, b.clip.z);
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a.lerp(&b, da / (da - db)));
        }
    }
    out
}

struct ObjectSetup<'a> {
    object: &'a Object,
    mesh: MeshData,
    model: glam::DMat4,
    normals: DMat3,
}

fn vertex_stage(
    setup: &ObjectSetup<'_>,
    env: &Environment<'_>,
    view_projection: &glam::DMat4,
    i: usize,
) -> Vertex {
    let mesh = &setup.mesh;
    let position =
        (setup.model * glam::Vec3::from(mesh.positions[i]).as_dvec3().extend(1.0)).truncate();
    let normal = setup.normals * glam::Vec3::from(mesh.normals[i]).as_dvec3();
    let vertex_color = glam::Vec3::from(mesh.colors[i]).as_dvec3();
    let uv = glam::Vec2::from(mesh.uvs[i]).as_dvec2();
    let object = setup.object;
    let lit = match object.model {
        Model::Flat | Model::Gouraud => shade_object(
            object,
            env,
            &SurfacePoint {
                position,
                normal,
                vertex_color,
                uv,
            },
        ),
        _ => DVec3::ZERO,
    };
    Vertex {
        clip: *view_projection * position.extend(1.0),
        position,
        normal,
        vertex_color,
        uv: uv.extend(0.0),
        lit,
    }
}

/// Renders `scene` at `width` × `height`.
pub fn render(scene: &Scene, width: u32, height: u32) -> Result<Frame, RenderError> {
    let camera = camera_matrices(&scene.camera, width, height);
    let textures = Textures::for_scene(scene).map_err(RenderError::Texture)?;
    let env = Environment {
        textures: &textures,
        ambient: DVec3::from(scene.ambient),
        lights: &scene.lights,
        viewer: scene.viewer,
        eye: camera.eye,
        view_vector: camera.view_vector,
    };
    let setups = scene
        .objects
        .iter()
        .map(|object| {
            let model = model_matrix(&object.transform);
            Ok(ObjectSetup {
                object,
                mesh: build_mesh(&object.mesh).map_err(RenderError::Mesh)?,
                model,
                normals: normal_matrix(&model),
            })
        })
        .collect::<Result<Vec<_>, RenderError>>()?;

    let (w, h) = (f64::from(width), f64::from(height));
    let mut triangles = Vec::new();
    for (object_index, setup) in setups.iter().enumerate() {
        let vertices: Vec<Vertex> = (0..setup.mesh.positions.len())
            .into_par_iter()
            .map(|i| vertex_stage(setup, &env, &camera.view_projection, i))
            .collect();
        for (index, tri) in setup.mesh.indices.chunks_exact(3).enumerate() {
            let original = [0, 1, 2].map(|k| vertices[tri[k] as usize]);
            // The provoking vertex is the primitive's first, whatever clipping does.
            let flat = original[0].lit;
            let polygon = clip_near(original);
            for k in 1..polygon.len().saturating_sub(1) {
                let mut corners = [polygon[0], polygon[k], polygon[k + 1]];
                let mut screen = corners.map(|v| {
                    let ndc = v.clip.truncate() / v.clip.w;
                    DVec3::new((ndc.x + 1.0) * 0.5 * w, (1.0 - ndc.y) * 0.5 * h, ndc.z)
                });
                // Counter-clockwise in NDC (y up) is clockwise on screen (y down), where it
                // has negative area: anything else is a back face or degenerate, culled.
                let area = edge(screen[0], screen[1], screen[2].x, screen[2].y);
                // NaN (a vertex at infinity) is culled too.
                if area.is_nan() || area >= 0.0 {
                    continue;
                }
                // Rasterize with positive area; the flat colour is already taken.
                corners.swap(1, 2);
                screen.swap(1, 2);
                let (min_y, max_y) = screen
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                        (lo.min(s.y), hi.max(s.y))
                    });
                triangles.push(Triangle {
                    object: object_index as u32,
                    index: index as u32,
                    vertices: corners,
                    screen,
                    flat,
                    min_y,
                    max_y,
                });
            }
        }
    }

    let pixels = (width * height) as usize;
    let background = DVec3::from(scene.background);
    let mut frame = Frame {
        width,
        height,
        color: vec![background; pixels],
        object: vec![BACKGROUND; pixels],
        triangle: vec![BACKGROUND; pixels],
    };
    let row = width as usize;
    frame
        .color
        .par_chunks_mut(row)
        .zip(frame.object.par_chunks_mut(row))
        .zip(frame.triangle.par_chunks_mut(row))
        .enumerate()
        .for_each(|(y, ((color, object), triangle))| {
            let mut depth = vec![1.0f64; row];
            let centre_y = y as f64 + 0.5;
            for t in triangles
                .iter()
                .filter(|t| t.min_y <= centre_y && t.max_y >= centre_y)
            {
                rasterize_row(
                    t, &setups, &env, centre_y, width, &mut depth, color, object, triangle,
                );
            }
        });
    Ok(frame)
}

/// Edge function of edge a → b at p: positive on the inside of a triangle with positive area.
fn edge(a: DVec3, b: DVec3, px: f64, py: f64) -> f64 {
    (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)
}

/// Top-left rule for a triangle of positive area (clockwise as seen on the y-down screen):
/// an edge going up is a left edge and a horizontal edge going right is a top edge; they
/// own the pixel centres exactly on them.
fn owns_boundary(a: DVec3, b: DVec3) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    dy < 0.0 || (dy == 0.0 && dx > 0.0)
}

#[allow(clippy::too_many_arguments)]
fn rasterize_row(
    t: &Triangle,
    setups: &[ObjectSetup<'_>],
    env: &Environment<'_>,
    centre_y: f64,
    width: u32,
    depth: &mut [f64],
    color: &mut [DVec3],
    object_ids: &mut [u32],
    triangle_ids: &mut [u32],
) {
    let [s0, s1, s2] = t.screen;
    let area = edge(s0, s1, s2.x, s2.y);
    let min_x = s0.x.min(s1.x).min(s2.x).floor().max(0.0) as u32;
    let max_x = (s0.x.max(s1.x).max(s2.x).ceil().min(f64::from(width))) as u32;
    let owns = [
        owns_boundary(s1, s2),
        owns_boundary(s2, s0),
        owns_boundary(s0, s1),
    ];
    let setup = &setups[t.object as usize];
    let object = setup.object;
    for x in min_x..max_x {
        let centre_x = f64::from(x) + 0.5;
        let e = [
            edge(s1, s2, centre_x, centre_y),
            edge(s2, s0, centre_x, centre_y),
            edge(s0, s1, centre_x, centre_y),
        ];
        if !(0..3).all(|i| e[i] > 0.0 || (e[i] == 0.0 && owns[i])) {
            continue;
        }
        let screen_weights = e.map(|v| v / area);
        let z = screen_weights[0] * s0.z + screen_weights[1] * s1.z + screen_weights[2] * s2.z;
        let pixel = x as usize;
        if !(0.0..=1.0).contains(&z) || z >= depth[pixel] {
            continue;
        }
        depth[pixel] = z;
        // Perspective-correct weights.
        let inverse_w = [0, 1, 2].map(|i| screen_weights[i] / t.vertices[i].clip.w);
        let sum: f64 = inverse_w.iter().sum();
        let weight = inverse_w.map(|v| v / sum);
        let mix = |f: fn(&Vertex) -> DVec3| {
            weight[0] * f(&t.vertices[0])
                + weight[1] * f(&t.vertices[1])
                + weight[2] * f(&t.vertices[2])
        };
        color[pixel] = match object.model {
            Model::Flat => t.flat,
            Model::Gouraud => mix(|v| v.lit),
            Model::Phong | Model::Blinn | Model::Unlit => shade_object(
                object,
                env,
                &SurfacePoint {
                    position: mix(|v| v.position),
                    normal: mix(|v| v.normal),
                    vertex_color: mix(|v| v.vertex_color),
                    uv: mix(|v| v.uv).truncate(),
                },
            ),
        };
        object_ids[pixel] = t.object;
        triangle_ids[pixel] = t.index;
    }
}
