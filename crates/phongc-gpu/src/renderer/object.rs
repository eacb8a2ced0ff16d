//! A scene's objects on the GPU, with what they share built once: a shader module, bind
//! group layout and pipeline layout per variant, a pipeline per variant and fixed-function
//! state, vertex and index buffers per mesh, and every object's uniforms in one buffer at
//! aligned offsets. An object itself is a bind group and indices into those.

use super::{ColorFormat, PipelineShader, bind_group_layout, buffer_layouts, depth_state};
use crate::{Gpu, GpuError, textures};
use phongc::plan::{BindingKind, Interface, VertexAttribute, VertexFormat};
use phongc::program::{Mesh, Object, Scene};
use phongc_scene::MeshData;
use std::borrow::Cow;
use std::collections::HashMap;
use wgpu::util::DeviceExt;

/// Stride and attribute of each vertex buffer the interface reads.
pub(super) type VertexLayout = Vec<(u64, [wgpu::VertexAttribute; 1])>;

/// What every object drawn with one shader module shares.
pub(super) struct Variant {
    pub module: wgpu::ShaderModule,
    pub bind_group_layout: wgpu::BindGroupLayout,
    /// The colour pipelines' layout: group 0 alone.
    pub pipeline_layout: wgpu::PipelineLayout,
    pub vertex_layout: VertexLayout,
    /// The mesh attribute each vertex buffer slot takes, in slot order.
    pub attributes: Vec<VertexAttribute>,
    pub label: String,
    /// For a cut-out, the primitive-id pass's fragment stage, which discards what the
    /// colour pass does.
    pub id_fragment: Option<String>,
    /// What its objects' bind groups hold.
    interface: Interface,
}

/// One mesh's vertex attributes and indices, shared by every object drawing it.
pub(super) struct MeshBuffers {
    positions: wgpu::Buffer,
    normals: wgpu::Buffer,
    colors: wgpu::Buffer,
    uvs: wgpu::Buffer,
    /// Empty unless a normal map is drawn on the mesh.
    tangents: wgpu::Buffer,
    indices: wgpu::Buffer,
    pub index_count: u32,
}

impl MeshBuffers {
    fn new(device: &wgpu::Device, mesh: &MeshData) -> Self {
        let buffer = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let vertex = wgpu::BufferUsages::VERTEX;
        MeshBuffers {
            positions: buffer("positions", bytemuck::cast_slice(&mesh.positions), vertex),
            normals: buffer("normals", bytemuck::cast_slice(&mesh.normals), vertex),
            colors: buffer("colors", bytemuck::cast_slice(&mesh.colors), vertex),
            uvs: buffer("uvs", bytemuck::cast_slice(&mesh.uvs), vertex),
            tangents: buffer("tangents", bytemuck::cast_slice(&mesh.tangents), vertex),
            indices: buffer(
                "indices",
                bytemuck::cast_slice(&mesh.indices),
                wgpu::BufferUsages::INDEX,
            ),
            index_count: mesh.indices.len() as u32,
        }
    }

    /// The buffer holding `attribute`.
    pub fn attribute(&self, attribute: VertexAttribute) -> &wgpu::Buffer {
        match attribute {
            VertexAttribute::Position => &self.positions,
            VertexAttribute::Normal => &self.normals,
            VertexAttribute::Color => &self.colors,
            VertexAttribute::Uv => &self.uvs,
            VertexAttribute::Tangent => &self.tangents,
        }
    }

    pub fn indices(&self) -> &wgpu::Buffer {
        &self.indices
    }
}

/// The fixed-function state a pipeline is built for, besides its variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct DrawState {
    /// Clockwise where the object's transform mirrors.
    pub front_face: wgpu::FrontFace,
    /// Back faces culled, except for a two-sided object.
    pub cull_mode: Option<wgpu::Face>,
    /// Blended after the opaque objects, without writing depth (alpha below 1).
    pub translucent: bool,
}

/// One object: indices into the shared resources, and its own bind group.
pub(super) struct ObjectDraw {
    pub variant: usize,
    pub pipeline: usize,
    pub mesh: usize,
    pub state: DrawState,
    pub bind_group: wgpu::BindGroup,
    /// Its uniform blocks in the shared buffer: (binding, offset, size).
    ranges: Vec<(u32, u64, u64)>,
}

/// Everything a scene's draws use.
pub(super) struct SceneObjects {
    pub variants: Vec<Variant>,
    /// Each colour pipeline with its variant and state.
    pub pipelines: Vec<(usize, DrawState, wgpu::RenderPipeline)>,
    pub meshes: Vec<MeshBuffers>,
    pub objects: Vec<ObjectDraw>,
    /// Every object's uniform blocks, at aligned offsets.
    uniforms: Option<wgpu::Buffer>,
    /// The scene's light records and lists, for dynamic shaders.
    lights: Option<LightBuffers>,
    /// The textures and sampler the bind groups hold, for rebuilding them.
    texture_cache: textures::TextureCache,
}

/// The scene's lights as dynamic shaders read them: records and lists, one buffer each.
struct LightBuffers {
    records: wgpu::Buffer,
    lists: wgpu::Buffer,
    /// Why the records cannot be a uniform array, where they cannot.
    over_capacity: Option<phongc_host::OverCapacity>,
}

impl LightBuffers {
    fn new(device: &wgpu::Device, lights: &crate::SceneLights) -> Result<Self, GpuError> {
        if lights.lists.len() > crate::lights::MAX_LIST_ENTRIES {
            return Err(GpuError::TooManyLights(format!(
                "{} light list entries, past the {} that per-object lists address",
                lights.lists.len(),
                crate::lights::MAX_LIST_ENTRIES
            )));
        }
        let storage = |label: &str, contents: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::STORAGE,
            })
        };
        let lists: &[u32] = if lights.lists.is_empty() {
            &[0]
        } else {
            &lights.lists
        };
        // Up to a uniform array's capacity the same buffer also serves the GLSL flavour's
        // uniform block (a shader whose records are `RecordStorage::Uniform`).
        let (records, over_capacity) = match phongc_host::uniform_bytes(&lights.records) {
            Ok(bytes) => (
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("light records"),
                    contents: &bytes,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::UNIFORM,
                }),
                None,
            ),
            Err(over) => (
                storage(
                    "light records",
                    &phongc_host::storage_bytes(&lights.records),
                ),
                Some(over),
            ),
        };
        Ok(LightBuffers {
            records,
            over_capacity,
            lists: storage("light lists", bytemuck::cast_slice(lists)),
        })
    }
}

/// A mesh's identity: objects naming the same built-in mesh or the same OBJ file share
/// its buffers.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum MeshKey {
    Sphere(u32, u32),
    Torus(u32, u32, u64, u64),
    Cube,
    Plane,
    /// The checked program reads each file once, so its triangles' address names it.
    Obj(usize),
}

fn mesh_key(mesh: &Mesh) -> MeshKey {
    match mesh {
        Mesh::Sphere { slices, stacks } => MeshKey::Sphere(*slices, *stacks),
        Mesh::Torus {
            segments,
            sides,
            major_radius,
            minor_radius,
        } => MeshKey::Torus(
            *segments,
            *sides,
            major_radius.to_bits(),
            minor_radius.to_bits(),
        ),
        Mesh::Cube => MeshKey::Cube,
        Mesh::Plane => MeshKey::Plane,
        Mesh::Obj(obj) => MeshKey::Obj(std::sync::Arc::as_ptr(&obj.data) as usize),
    }
}

impl SceneObjects {
    /// Builds the resources to draw `scene`, object `i` with `shaders[i]`.
    pub fn new(
        gpu: &Gpu,
        scene: &Scene,
        shaders: &[PipelineShader<'_>],
        (width, height): (u32, u32),
        format: ColorFormat,
    ) -> Result<Self, GpuError> {
        let device = &gpu.device;
        let mut variants: Vec<Variant> = Vec::new();
        let mut variant_of: HashMap<*const naga::Module, usize> = HashMap::new();
        let mut pipelines: Vec<(usize, DrawState, wgpu::RenderPipeline)> = Vec::new();
        let mut meshes: Vec<MeshBuffers> = Vec::new();
        // With tangents or without: a normal-mapped object's mesh is split where they
        // differ.
        let mut mesh_of: HashMap<(MeshKey, bool), usize> = HashMap::new();
        let mut placed = Vec::with_capacity(scene.objects.len());
        let mut uniform_bytes: Vec<u8> = Vec::new();
        let alignment = super::uniform_alignment(device);
        let dynamic = shaders.iter().any(|s| {
            s.interface
                .bindings
                .iter()
                .any(|b| matches!(b.kind, BindingKind::LightRecords(_)))
        });
        let scene_lights = dynamic.then(|| {
            crate::SceneLights::new(scene, width, height, glam::DVec3::from(scene.camera.eye))
        });
        let light_buffers = match &scene_lights {
            Some(lights) => Some(LightBuffers::new(device, lights)?),
            None => None,
        };
        for (index, (object, shader)) in scene.objects.iter().zip(shaders).enumerate() {
            let variant = *variant_of
                .entry(std::ptr::from_ref(shader.module))
                .or_insert_with(|| {
                    variants.push(Variant::new(device, shader));
                    variants.len() - 1
                });
            let state = DrawState {
                front_face: if phongc_scene::mirrors(&object.transform) {
                    wgpu::FrontFace::Cw
                } else {
                    wgpu::FrontFace::Ccw
                },
                // GL_LIGHT_MODEL_TWO_SIDE: a two-sided object's back faces are drawn.
                cull_mode: (!object.two_sided).then_some(wgpu::Face::Back),
                translucent: object.is_translucent(),
            };
            let pipeline = match pipelines
                .iter()
                .position(|(v, s, _)| *v == variant && *s == state)
            {
                Some(p) => p,
                None => {
                    let built = color_pipeline(device, &variants[variant], state, format);
                    pipelines.push((variant, state, built));
                    pipelines.len() - 1
                }
            };
            let key = (mesh_key(&object.mesh), object.normal_mapped());
            let mesh = *mesh_of.entry(key).or_insert_with(|| {
                meshes.push(MeshBuffers::new(device, &phongc_scene::object_mesh(object)));
                meshes.len() - 1
            });
            let blocks = match &scene_lights {
                Some(lights) => crate::dynamic_uniform_buffers(
                    scene,
                    object,
                    shader.interface,
                    (width, height),
                    crate::LightUniforms::of(lights, index),
                ),
                None => crate::uniform_buffers(scene, object, shader.interface, width, height),
            };
            let mut ranges = Vec::with_capacity(blocks.len());
            for (binding, bytes) in blocks {
                let offset = (uniform_bytes.len() as u64).next_multiple_of(alignment);
                uniform_bytes.resize(offset as usize, 0);
                uniform_bytes.extend_from_slice(&bytes);
                ranges.push((binding, offset, bytes.len() as u64));
            }
            placed.push((variant, pipeline, mesh, state, ranges));
        }
        let uniforms = (!uniform_bytes.is_empty()).then(|| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("object uniforms"),
                contents: &uniform_bytes,
                // Rewritten in place when the lights change (`set_lights`).
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            })
        });
        let mut texture_cache = textures::TextureCache::default();
        let mut objects = Vec::with_capacity(placed.len());
        for ((variant, pipeline, mesh, state, ranges), (object, shader)) in
            placed.into_iter().zip(scene.objects.iter().zip(shaders))
        {
            let bind_group = bind_group(
                gpu,
                object,
                shader.interface,
                &variants[variant].bind_group_layout,
                (uniforms.as_ref(), &ranges),
                light_buffers.as_ref(),
                &mut texture_cache,
            )?;
            objects.push(ObjectDraw {
                variant,
                pipeline,
                mesh,
                state,
                bind_group,
                ranges,
            });
        }
        Ok(SceneObjects {
            variants,
            pipelines,
            meshes,
            objects,
            uniforms,
            lights: light_buffers,
            texture_cache,
        })
    }

    /// Gives the dynamic shaders `scene`'s lights (any number, kind and place; the
    /// objects must be those the renderer was built for): new records and lists, the
    /// uniforms that index them rewritten in place, and the bind groups that hold them.
    /// No shader or pipeline is rebuilt.
    pub fn set_lights(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        (width, height): (u32, u32),
        grid: phongc_host::ClusterGrid,
    ) -> Result<(), GpuError> {
        if scene.objects.len() != self.objects.len() {
            return Err(GpuError::ShaderCount {
                scene: scene.name.clone(),
                objects: scene.objects.len(),
                shaders: self.objects.len(),
            });
        }
        let Some(uniforms) = &self.uniforms else {
            return Ok(());
        };
        if self.lights.is_none() {
            return Ok(());
        }
        let lights = crate::SceneLights::on_grid(
            scene,
            (width, height),
            glam::DVec3::from(scene.camera.eye),
            grid,
        );
        let buffers = LightBuffers::new(&gpu.device, &lights)?;
        for (index, (draw, object)) in self.objects.iter_mut().zip(&scene.objects).enumerate() {
            let variant = &self.variants[draw.variant];
            let blocks = crate::dynamic_uniform_buffers(
                scene,
                object,
                &variant.interface,
                (width, height),
                crate::LightUniforms::of(&lights, index),
            );
            for ((_, bytes), &(_, offset, _)) in blocks.iter().zip(&draw.ranges) {
                gpu.queue.write_buffer(uniforms, offset, bytes);
            }
            draw.bind_group = bind_group(
                gpu,
                object,
                &variant.interface,
                &variant.bind_group_layout,
                (Some(uniforms), &draw.ranges),
                Some(&buffers),
                &mut self.texture_cache,
            )?;
        }
        self.lights = Some(buffers);
        Ok(())
    }
}

impl Variant {
    fn new(device: &wgpu::Device, shader: &PipelineShader<'_>) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(shader.name),
            source: wgpu::ShaderSource::Naga(Cow::Owned(shader.module.clone())),
        });
        let bind_group_layout = bind_group_layout(device, shader.interface);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(shader.name),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        Variant {
            module,
            bind_group_layout,
            pipeline_layout,
            vertex_layout: vertex_layout(shader.interface),
            attributes: shader
                .interface
                .vertex_inputs
                .iter()
                .map(|i| i.attribute)
                .collect(),
            label: shader.name.to_string(),
            id_fragment: shader.alpha_test.as_ref().map(super::ids::cutout_ids),
            interface: shader.interface.clone(),
        }
    }
}

/// One buffer per vertex input, at its location.
fn vertex_layout(interface: &Interface) -> VertexLayout {
    interface
        .vertex_inputs
        .iter()
        .map(|input| {
            let format = match input.format {
                VertexFormat::Float32x2 => wgpu::VertexFormat::Float32x2,
                VertexFormat::Float32x3 => wgpu::VertexFormat::Float32x3,
                VertexFormat::Float32x4 => wgpu::VertexFormat::Float32x4,
            };
            let attribute = wgpu::VertexAttribute {
                format,
                offset: 0,
                shader_location: input.location,
            };
            (4 * u64::from(input.format.components()), [attribute])
        })
        .collect()
}

fn color_pipeline(
    device: &wgpu::Device,
    variant: &Variant,
    state: DrawState,
    format: ColorFormat,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(&variant.label),
        layout: Some(&variant.pipeline_layout),
        vertex: wgpu::VertexState {
            module: &variant.module,
            entry_point: Some(phongc::VERTEX_ENTRY),
            compilation_options: Default::default(),
            buffers: &buffer_layouts(&variant.vertex_layout),
        },
        primitive: super::primitive_state(state.front_face, state.cull_mode),
        depth_stencil: Some(depth_state(state.translucent)),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &variant.module,
            entry_point: Some(phongc::FRAGMENT_ENTRY),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: format.wgpu(),
                // docs/language.md, "A tour of the language": src-alpha / one-minus-src-alpha for a translucent object.
                blend: state
                    .translucent
                    .then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// `object`'s bind group: its uniform blocks at `ranges` (binding, offset, size) of the
/// shared buffer, the sampler and the textures it names.
fn bind_group(
    gpu: &Gpu,
    object: &Object,
    interface: &Interface,
    layout: &wgpu::BindGroupLayout,
    (uniforms, ranges): (Option<&wgpu::Buffer>, &[(u32, u64, u64)]),
    lights: Option<&LightBuffers>,
    texture_cache: &mut textures::TextureCache,
) -> Result<wgpu::BindGroup, GpuError> {
    let device = &gpu.device;
    let mut views = Vec::new();
    let mut samplers = Vec::new();
    let mut storage = Vec::new();
    for binding in &interface.bindings {
        match binding.kind {
            BindingKind::Uniform(_) => {}
            BindingKind::LightRecords(_) | BindingKind::LightLists => {
                let lights = lights.ok_or_else(|| {
                    GpuError::Validation("a dynamic shader without the scene's lights".into())
                })?;
                if let (
                    BindingKind::LightRecords(phongc::plan::RecordStorage::Uniform),
                    Some(over),
                ) = (&binding.kind, lights.over_capacity)
                {
                    return Err(GpuError::TooManyLights(over.to_string()));
                }
                let buffer = match binding.kind {
                    BindingKind::LightLists => &lights.lists,
                    _ => &lights.records,
                };
                storage.push((binding.binding, buffer));
            }
            BindingKind::Sampler(addressing) => {
                samplers.push((binding.binding, texture_cache.sampler(device, addressing)))
            }
            BindingKind::Texture(slot, encoding) => {
                // Only an uber-shader declares a texture an object does not use: it gets white.
                let path = slot.file(&object.material);
                views.push((
                    binding.binding,
                    texture_cache.view(device, &gpu.queue, path, encoding)?,
                ));
            }
        }
    }
    let mut entries: Vec<wgpu::BindGroupEntry<'_>> = Vec::new();
    if let Some(buffer) = uniforms {
        entries.extend(
            ranges
                .iter()
                .map(|&(binding, offset, size)| wgpu::BindGroupEntry {
                    binding,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer,
                        offset,
                        size: wgpu::BufferSize::new(size),
                    }),
                }),
        );
    }
    for &(binding, buffer) in &storage {
        entries.push(wgpu::BindGroupEntry {
            binding,
            resource: buffer.as_entire_binding(),
        });
    }
    for (binding, sampler) in &samplers {
        entries.push(wgpu::BindGroupEntry {
            binding: *binding,
            resource: wgpu::BindingResource::Sampler(sampler),
        });
    }
    for (binding, view) in &views {
        entries.push(wgpu::BindGroupEntry {
            binding: *binding,
            resource: wgpu::BindingResource::TextureView(view),
        });
    }
    entries.sort_by_key(|e| e.binding);
    Ok(device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("object"),
        layout,
        entries: &entries,
    }))
}
