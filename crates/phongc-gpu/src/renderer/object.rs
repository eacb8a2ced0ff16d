//! One object of a scene on the GPU: its pipeline, bind group and vertex and index
//! buffers, built from the shader's interface alone.

use super::{
    ColorFormat, ObjectDraw, PipelineShader, bind_group_layout, buffer_layouts, depth_state,
    primitive_state, vertex_bytes,
};
use crate::{Gpu, GpuError, textures};
use phongc::plan::{BindingKind, Interface, VertexAttribute, VertexFormat};
use phongc::program::{Object, Scene};
use phongc_scene::{MeshData, build_mesh};
use std::borrow::Cow;
use wgpu::util::DeviceExt;

/// Stride and attribute of each vertex buffer the interface reads.
type VertexLayout = Vec<(u64, [wgpu::VertexAttribute; 1])>;

/// Everything needed to draw `object` with `shader`.
pub(super) fn object_draw(
    gpu: &Gpu,
    scene: &Scene,
    object: &Object,
    shader: &PipelineShader<'_>,
    (width, height): (u32, u32),
    format: ColorFormat,
    texture_cache: &mut textures::TextureCache,
) -> Result<ObjectDraw, GpuError> {
    let device = &gpu.device;
    let mesh = build_mesh(&object.mesh);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(shader.name),
        source: wgpu::ShaderSource::Naga(Cow::Owned(shader.module.clone())),
    });
    let vertex_layout = vertex_layout(shader.interface);
    let bind_group_layout = bind_group_layout(device, shader.interface);
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(shader.name),
        bind_group_layouts: &[Some(&bind_group_layout)],
        immediate_size: 0,
    });
    let front_face = if phongc_scene::mirrors(&object.transform) {
        wgpu::FrontFace::Cw
    } else {
        wgpu::FrontFace::Ccw
    };
    // GL_LIGHT_MODEL_TWO_SIDE: a two-sided object's back faces are drawn (and lit).
    let cull_mode = (!object.two_sided).then_some(wgpu::Face::Back);
    let translucent = object.is_translucent();
    let pipeline = color_pipeline(
        device,
        shader.name,
        (&module, &pipeline_layout),
        &vertex_layout,
        (front_face, cull_mode),
        (format, translucent),
    );
    let bind_group = bind_group(
        gpu,
        scene,
        object,
        shader.interface,
        &bind_group_layout,
        (width, height),
        texture_cache,
    )?;
    Ok(ObjectDraw {
        front_face,
        cull_mode,
        translucent,
        module,
        pipeline_layout,
        vertex_buffers: vertex_buffers(device, shader.interface, &mesh),
        vertex_layout,
        pipeline,
        bind_group,
        index_buffer: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: mesh.indices.len() as u32,
    })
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
    label: &str,
    (module, layout): (&wgpu::ShaderModule, &wgpu::PipelineLayout),
    vertex_layout: &VertexLayout,
    (front_face, cull_mode): (wgpu::FrontFace, Option<wgpu::Face>),
    (format, translucent): (ColorFormat, bool),
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(phongc::VERTEX_ENTRY),
            compilation_options: Default::default(),
            buffers: &buffer_layouts(vertex_layout),
        },
        primitive: primitive_state(front_face, cull_mode),
        depth_stencil: Some(depth_state(translucent)),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(phongc::FRAGMENT_ENTRY),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: format.wgpu(),
                // SPEC §5: src-alpha / one-minus-src-alpha for a translucent object.
                blend: translucent.then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The uniform buffers filled for `object`, the sampler and the textures it names.
fn bind_group(
    gpu: &Gpu,
    scene: &Scene,
    object: &Object,
    interface: &Interface,
    layout: &wgpu::BindGroupLayout,
    (width, height): (u32, u32),
    texture_cache: &mut textures::TextureCache,
) -> Result<wgpu::BindGroup, GpuError> {
    let device = &gpu.device;
    let uniforms = crate::uniform_buffers(scene, object, interface, width, height);
    let buffers: Vec<(u32, wgpu::Buffer)> = uniforms
        .iter()
        .map(|(binding, bytes)| {
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("uniforms"),
                contents: bytes,
                usage: wgpu::BufferUsages::UNIFORM,
            });
            (*binding, buffer)
        })
        .collect();
    let mut views = Vec::new();
    let mut sampler = None;
    for binding in &interface.bindings {
        match binding.kind {
            BindingKind::Uniform(_) => {}
            BindingKind::Sampler => {
                sampler = Some((binding.binding, texture_cache.sampler(device)))
            }
            BindingKind::Texture(slot) => {
                let path = textures::slot_path(object, slot);
                views.push((
                    binding.binding,
                    texture_cache.view(device, &gpu.queue, path)?,
                ));
            }
        }
    }
    let mut entries: Vec<wgpu::BindGroupEntry<'_>> = buffers
        .iter()
        .map(|(binding, buffer)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    if let Some((binding, sampler)) = &sampler {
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
        label: Some("uniforms"),
        layout,
        entries: &entries,
    }))
}

/// One vertex buffer per input, from the mesh's array for that attribute.
fn vertex_buffers(
    device: &wgpu::Device,
    interface: &Interface,
    mesh: &MeshData,
) -> Vec<wgpu::Buffer> {
    interface
        .vertex_inputs
        .iter()
        .map(|input| {
            let data: &[u8] = match input.attribute {
                VertexAttribute::Position => vertex_bytes(&mesh.positions),
                VertexAttribute::Normal => vertex_bytes(&mesh.normals),
                VertexAttribute::Color => vertex_bytes(&mesh.colors),
                VertexAttribute::Uv => bytemuck::cast_slice(&mesh.uvs),
            };
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(input.name),
                contents: data,
                usage: wgpu::BufferUsages::VERTEX,
            })
        })
        .collect()
}
