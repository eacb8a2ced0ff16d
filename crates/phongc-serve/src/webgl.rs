//! What the page needs to draw a scene as a host would, in WebGL2 and in WebGPU: per
//! object, its GLSL ES 3.00 and WGSL and its manifest record (the page binds everything by
//! the record's names and binding numbers), and the data those stand for: vertex arrays
//! by input name, uniform, storage and texture data by binding number. The bytes are the
//! renderer's; WebGL2's have the clip-space matrices taken to OpenGL's depth range (it has
//! no `glClipControl`), as any GL host does.

use crate::program::ProgramError;
use base64::Engine;
use glam::{DMat4, DVec3, Mat4};
use phongc::plan::{BindingKind, CameraField, Field};
use phongc::program::{Addressing, Object, Scene};
use phongc_scene::Encoding;
use serde::Serialize;
use std::collections::BTreeMap;

/// A scene as the page draws it.
#[derive(Debug, Serialize)]
pub struct DrawList {
    /// The image's size.
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// The clear colour (linear light; an sRGB target encodes it).
    pub background: [f64; 3],
    /// How the image is stored (the scene's `output`): `"srgb"`, drawn into an sRGB target
    /// that encodes what the shaders write, or `"linear"`, as it is.
    pub output: &'static str,
    /// The objects in draw order: the opaque ones, then the translucent ones.
    pub objects: Vec<DrawObject>,
}

/// One object to draw.
#[derive(Debug, Serialize)]
pub struct DrawObject {
    /// Its shader's name (`<scene>.<object>`).
    pub shader: String,
    /// Its manifest record.
    pub record: phongc::manifest::ShaderRecord,
    /// The GLSL ES 3.00 vertex stage.
    pub vertex: String,
    /// The fragment stage.
    pub fragment: String,
    /// Each vertex input's floats (base64, little-endian f32) by the record's input name.
    pub inputs: BTreeMap<String, String>,
    /// The triangles' vertex indices (base64, little-endian u32), three per triangle, as
    /// the mesh gives them: the page reorders them where the record says so.
    pub indices: String,
    /// Each uniform block's bytes (base64) by binding number, for WebGL2.
    pub uniforms: BTreeMap<u32, String>,
    /// The WGSL module.
    pub wgsl: String,
    /// Each uniform and storage buffer's bytes (base64) by binding number, for WebGPU:
    /// WebGPU's clip space, and a dynamic shader's light records and lists.
    pub buffers: BTreeMap<u32, String>,
    /// Each sampler's addressing (`repeat`, `clamp`) by binding number.
    pub samplers: BTreeMap<u32, &'static str>,
    /// Each texture by binding number.
    pub textures: BTreeMap<u32, DrawTexture>,
    /// Back faces culled (not two-sided).
    pub cull_back: bool,
    /// Front faces wound clockwise (the transform mirrors).
    pub front_clockwise: bool,
    /// Blended, writing no depth.
    pub translucent: bool,
}

/// A texture with phongc's mip chain.
#[derive(Debug, Serialize)]
pub struct DrawTexture {
    /// `srgb`: RGBA8, sRGB-encoded (SRGB8_ALPHA8); `linear`: RGBA16F halves.
    pub encoding: &'static str,
    /// `repeat` or `clamp`.
    pub addressing: &'static str,
    /// Every level from the full size to 1 × 1.
    pub levels: Vec<DrawLevel>,
}

/// One mip level.
#[derive(Debug, Serialize)]
pub struct DrawLevel {
    /// Its size.
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// Its texels, base64: four bytes each (sRGB) or four f16 (linear), rows from the top.
    pub texels: String,
}

fn base64(bytes: &[u8]) -> String {
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

fn floats<const N: usize>(values: &[[f32; N]]) -> String {
    let bytes: Vec<u8> = values
        .iter()
        .flatten()
        .flat_map(|f| f.to_le_bytes())
        .collect();
    base64(&bytes)
}

/// WebGPU's clip space (z in [0, 1]) to OpenGL's (z in [−w, w]): z' = 2z − w.
const GL_DEPTH: DMat4 = DMat4::from_cols_array(&[
    1.0, 0.0, 0.0, 0.0, //
    0.0, 1.0, 0.0, 0.0, //
    0.0, 0.0, 2.0, 0.0, //
    0.0, 0.0, -1.0, 1.0,
]);

/// The draw list of `scene` in `compilation` at `width` × `height`, every object drawn
/// with its own shader, or with the `shader` block `drawn_with` (a preview).
pub fn draw_list(
    compilation: &phongc::Compilation,
    scene: &str,
    width: u32,
    height: u32,
    drawn_with: Option<&str>,
) -> Result<DrawList, ProgramError> {
    crate::program::check_size(width, height)?;
    let generate = |e: &dyn std::fmt::Display| ProgramError::Generate(e.to_string());
    let program = compilation.program().ok_or(ProgramError::HasErrors)?;
    let scene = program
        .scene(scene)
        .ok_or_else(|| ProgramError::NoScene(scene.to_string()))?;
    let options = phongc::BuildOptions::new(phongc::Targets::only(&[
        phongc::Target::Glsl,
        phongc::Target::Wgsl,
    ]))
    .glsl(phongc::GlslVersion::Es300);
    let shaders = match drawn_with {
        None => phongc::compile_scene(scene).map_err(|e| generate(&e))?,
        Some(name) => {
            let declared = program
                .declared_shaders
                .iter()
                .find(|s| s.name == name)
                .ok_or_else(|| ProgramError::NoShader(name.to_string()))?;
            // A preview has one object.
            let plan = phongc::plan::plan(declared);
            vec![phongc::CompiledShader::new(plan).map_err(|e| generate(&e))?]
        }
    };
    let mut objects = Vec::new();
    let lights = phongc_gpu::SceneLights::new(scene, width, height, DVec3::from(scene.camera.eye));
    for (index, (object, shader)) in scene.objects.iter().zip(&shaders).enumerate() {
        // The shader's own files and record, taken from the compilation: nothing is
        // written, read back or found by name.
        let outputs = shader.outputs(&options).map_err(|e| generate(&e))?;
        let file = |kind: phongc::FileKind| -> Result<String, ProgramError> {
            let file = outputs
                .file(kind)
                .ok_or_else(|| ProgramError::Generate(format!("no .{} file", kind.extension())))?;
            Ok(String::from_utf8_lossy(&file.bytes).into_owned())
        };
        // Built once: its attributes and its indices both go to the page.
        let mesh = phongc_scene::object_mesh(object);
        objects.push(DrawObject {
            shader: shader.name().to_string(),
            vertex: file(phongc::FileKind::GlslVertex)?,
            fragment: file(phongc::FileKind::GlslFragment)?,
            inputs: inputs(&mesh, shader),
            indices: base64(
                &mesh
                    .indices
                    .iter()
                    .flat_map(|i| i.to_le_bytes())
                    .collect::<Vec<_>>(),
            ),
            uniforms: uniforms(scene, object, shader, width, height),
            wgsl: file(phongc::FileKind::Wgsl)?,
            buffers: webgpu_buffers(scene, object, shader, &lights, index, (width, height)),
            samplers: samplers(shader),
            textures: textures(object, shader)?,
            cull_back: !object.two_sided,
            front_clockwise: phongc_scene::mirrors(&object.transform),
            translucent: object.is_translucent(),
            record: outputs.record,
        });
    }
    // docs/language.md's "A tour of the language" order: the opaque objects, then the translucent ones, in scene order.
    objects.sort_by_key(|o| o.translucent);
    Ok(DrawList {
        width,
        height,
        background: scene.background,
        output: phongc::vocabulary::Keyword::keyword(scene.output),
        objects,
    })
}

/// Each vertex input the shader reads, by its name in the record, from `mesh`.
fn inputs(
    mesh: &phongc_scene::MeshData,
    shader: &phongc::CompiledShader,
) -> BTreeMap<String, String> {
    use phongc::plan::VertexAttribute as A;
    shader
        .plan
        .interface()
        .vertex_inputs
        .iter()
        .map(|input| {
            let data = match input.attribute {
                A::Position => floats(&mesh.positions),
                A::Normal => floats(&mesh.normals),
                A::Color => floats(&mesh.colors),
                A::Uv => floats(&mesh.uvs),
                A::Tangent => floats(&mesh.tangents),
            };
            (input.name.to_string(), data)
        })
        .collect()
}

fn uniforms(
    scene: &Scene,
    object: &Object,
    shader: &phongc::CompiledShader,
    width: u32,
    height: u32,
) -> BTreeMap<u32, String> {
    let interface = shader.plan.interface();
    let mut buffers = phongc_gpu::uniform_buffers(scene, object, interface, width, height);
    for binding in &interface.bindings {
        let BindingKind::Uniform(layout) = &binding.kind else {
            continue;
        };
        let Some((_, bytes)) = buffers.iter_mut().find(|(b, _)| *b == binding.binding) else {
            continue;
        };
        for member in &layout.members {
            if matches!(
                member.field,
                Field::Camera(CameraField::ViewProj | CameraField::ModelViewProj)
            ) {
                let at = member.offset as usize;
                let Some(slot) = bytes.get_mut(at..at + 64) else {
                    continue;
                };
                let mut m = [0f32; 16];
                for (k, c) in slot.chunks_exact(4).enumerate() {
                    m[k] = f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
                }
                let gl = (GL_DEPTH * Mat4::from_cols_array(&m).as_dmat4()).as_mat4();
                let written: Vec<u8> = gl
                    .to_cols_array()
                    .iter()
                    .flat_map(|f| f.to_le_bytes())
                    .collect();
                slot.copy_from_slice(&written);
            }
        }
    }
    // GLSL reads a dynamic shader's lights from a uniform block of records.
    if shader.plan.dynamic_lights().is_some() {
        let number = phongc::plan::LIGHT_RECORDS_BINDING;
        let eye = DVec3::from(scene.camera.eye);
        let records: Vec<_> = scene
            .lights
            .iter()
            .map(|l| phongc_gpu::lights::light_record(l, eye))
            .collect();
        if let Ok(bytes) = phongc_host::uniform_bytes(&records) {
            buffers.push((number, bytes));
        }
    }
    buffers
        .into_iter()
        .map(|(binding, bytes)| (binding, base64(&bytes)))
        .collect()
}

fn textures(
    object: &Object,
    shader: &phongc::CompiledShader,
) -> Result<BTreeMap<u32, DrawTexture>, ProgramError> {
    let mut textures = BTreeMap::new();
    for binding in &shader.plan.interface().bindings {
        let BindingKind::Texture(slot, encoding) = binding.kind else {
            continue;
        };
        let texture = match slot.file(&object.material) {
            Some(path) => phongc_scene::load_texture(path)
                .map_err(|e| ProgramError::Generate(e.to_string()))?,
            None => phongc_scene::Texture {
                width: 1,
                height: 1,
                texels: vec![[255; 4]],
            },
        };
        let levels = phongc_scene::mip_chain(&texture, encoding)
            .iter()
            .map(|level| DrawLevel {
                width: level.width,
                height: level.height,
                texels: match encoding {
                    Encoding::Srgb => base64(&level.texels.concat()),
                    Encoding::Linear => base64(
                        &phongc_host::texture::half_float_texels(level)
                            .iter()
                            .flat_map(|h| h.to_le_bytes())
                            .collect::<Vec<_>>(),
                    ),
                },
            })
            .collect();
        textures.insert(
            binding.binding,
            DrawTexture {
                encoding: match encoding {
                    Encoding::Srgb => "srgb",
                    Encoding::Linear => "linear",
                },
                addressing: match slot.addressing(&object.material) {
                    Addressing::Repeat => "repeat",
                    Addressing::ClampToEdge => "clamp",
                },
                levels,
            },
        );
    }
    Ok(textures)
}

/// WebGPU's buffers for `object` (number `index` of `scene`): the renderer's uniform
/// bytes, and for a dynamic shader its light records and lists, as `phongc-gpu` binds
/// them.
fn webgpu_buffers(
    scene: &Scene,
    object: &Object,
    shader: &phongc::CompiledShader,
    lights: &phongc_gpu::SceneLights,
    index: usize,
    size: (u32, u32),
) -> BTreeMap<u32, String> {
    let interface = shader.plan.interface();
    let buffers = if shader.plan.dynamic_lights().is_some() {
        let light_uniforms = phongc_gpu::LightUniforms::of(lights, index);
        phongc_gpu::dynamic_uniform_buffers(scene, object, interface, size, light_uniforms)
    } else {
        phongc_gpu::uniform_buffers(scene, object, interface, size.0, size.1)
    };
    let mut all: BTreeMap<u32, String> = buffers
        .into_iter()
        .map(|(binding, bytes)| (binding, base64(&bytes)))
        .collect();
    for binding in &interface.bindings {
        let bytes = match binding.kind {
            BindingKind::LightRecords(phongc::plan::RecordStorage::Storage) => {
                phongc_host::storage_bytes(&lights.records)
            }
            BindingKind::LightLists => lights.lists.iter().flat_map(|i| i.to_le_bytes()).collect(),
            _ => continue,
        };
        all.insert(binding.binding, base64(&bytes));
    }
    all
}

fn samplers(shader: &phongc::CompiledShader) -> BTreeMap<u32, &'static str> {
    shader
        .plan
        .interface()
        .bindings
        .iter()
        .filter_map(|b| match b.kind {
            BindingKind::Sampler(Addressing::Repeat) => Some((b.binding, "repeat")),
            BindingKind::Sampler(Addressing::ClampToEdge) => Some((b.binding, "clamp")),
            _ => None,
        })
        .collect()
}
