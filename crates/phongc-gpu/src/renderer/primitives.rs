//! The primitive-id pass: the same draws through each object's own generated vertex stage,
//! with a fragment stage that writes (object, primitive index) instead of a colour. Since
//! the vertex stage is the generated one, coverage and depth are exactly those of the
//! colour pass, so the cross-check can compare shading only where both renderers drew
//! the same triangle.

use super::ids::ID_SHADER;
use super::object::{DrawState, Variant};
use super::{SceneRenderer, buffer_layouts, padded_row};
use crate::GpuError;
use std::borrow::Cow;
use wgpu::util::DeviceExt;

/// The id of a pixel no primitive covers (the clear value), in both components.
pub const NO_PRIMITIVE: u32 = u32::MAX;

impl<F: super::TargetFormat> SceneRenderer<'_, F> {
    /// Which object and which of its triangles each pixel shows, rows from the top;
    /// [`NO_PRIMITIVE`] where none does.
    pub fn draw_primitives(&self) -> Result<Vec<[u32; 2]>, GpuError> {
        if !self.gpu.primitive_index {
            return Err(GpuError::NoPrimitiveIndex(self.gpu.adapter.clone()));
        }
        let device = &self.gpu.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let format = wgpu::TextureFormat::Rg32Uint;
        let ids = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("primitive ids"),
            source: wgpu::ShaderSource::Wgsl(Cow::Borrowed(ID_SHADER)),
        });
        let (index_layout, index_group, stride) = object_indices(device, self.scene.objects.len());
        // One id pipeline per variant, front face and culling: depth is always written, so
        // colour pipelines that differ only in blending share one. `id_of[p]` is colour
        // pipeline p's.
        let mut keys: Vec<(usize, wgpu::FrontFace, Option<wgpu::Face>)> = Vec::new();
        let mut pipelines: Vec<wgpu::RenderPipeline> = Vec::new();
        let mut id_of = Vec::with_capacity(self.scene.pipelines.len());
        for &(variant, state, _) in &self.scene.pipelines {
            let key = (variant, state.front_face, state.cull_mode);
            let index = keys.iter().position(|k| *k == key).unwrap_or_else(|| {
                let shared = &self.scene.variants[variant];
                let own = shared.id_fragment.as_ref().map(|wgsl| {
                    device.create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some("primitive ids of a cut-out"),
                        source: wgpu::ShaderSource::Wgsl(Cow::Borrowed(wgsl)),
                    })
                });
                pipelines.push(id_pipeline(
                    device,
                    shared,
                    state,
                    (own.as_ref().unwrap_or(&ids), &index_layout),
                    format,
                ));
                keys.push(key);
                pipelines.len() - 1
            });
            id_of.push(index);
        }
        let target = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("primitive ids"),
            size: wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("primitive ids readback"),
            size: u64::from(padded_row(self.width, 8)) * u64::from(self.height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let view = target.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let none = f64::from(NO_PRIMITIVE);
            let clear = wgpu::Color {
                r: none,
                g: none,
                b: 0.0,
                a: 0.0,
            };
            let mut pass = self.begin_pass(&mut encoder, "primitive ids", &view, clear);
            // Every object writes depth here, so each pixel shows its front-most triangle,
            // translucent or not; the order is the colour pass's.
            for (index, object) in self.draw_order() {
                pass.set_pipeline(&pipelines[id_of[object.pipeline]]);
                pass.set_bind_group(1, &index_group, &[(index as u64 * stride) as u32]);
                self.draw_object(&mut pass, object);
            }
        }
        let bytes = self.finish_and_read(encoder, scope, &target, &readback, 8)?;
        Ok(bytemuck::pod_collect_to_vec::<u8, u32>(&bytes)
            .chunks_exact(2)
            .map(|id| [id[0], id[1]])
            .collect())
    }
}

/// A variant's vertex stage and state with the id fragment stage; group 0 is the colour
/// pipeline's, so each object's bind group serves both.
fn id_pipeline(
    device: &wgpu::Device,
    variant: &Variant,
    state: DrawState,
    (ids, index_layout): (&wgpu::ShaderModule, &wgpu::BindGroupLayout),
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("primitive ids"),
        bind_group_layouts: &[Some(&variant.bind_group_layout), Some(index_layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("primitive ids"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &variant.module,
            entry_point: Some(phongc::VERTEX_ENTRY),
            compilation_options: Default::default(),
            buffers: &buffer_layouts(&variant.vertex_layout),
        },
        primitive: super::primitive_state(state.front_face, state.cull_mode),
        depth_stencil: Some(super::depth_state(false)),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: ids,
            entry_point: Some("fs_ids"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The object indices the id fragment stage reads: one 16-byte entry per object at
/// `stride`, bound at a dynamic offset (layout, bind group, stride).
fn object_indices(
    device: &wgpu::Device,
    count: usize,
) -> (wgpu::BindGroupLayout, wgpu::BindGroup, u64) {
    let index_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("object index"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: true,
                min_binding_size: wgpu::BufferSize::new(16),
            },
            count: None,
        }],
    });
    let stride = super::uniform_alignment(device);
    let mut indices = vec![0u8; (stride as usize) * count.max(1)];
    for i in 0..count {
        let at = i * stride as usize;
        indices[at..at + 4].copy_from_slice(&(i as u32).to_le_bytes());
    }
    let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("object indices"),
        contents: &indices,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let index_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("object index"),
        layout: &index_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &index_buffer,
                offset: 0,
                size: wgpu::BufferSize::new(16),
            }),
        }],
    });
    (index_layout, index_group, stride)
}
