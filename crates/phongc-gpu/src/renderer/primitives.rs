//! The primitive-id pass: the same draws through each object's own generated vertex stage,
//! with a fragment stage that writes (object, primitive index) instead of a colour. Since
//! the vertex stage is the generated one, coverage and depth are exactly those of the
//! colour pass, so the cross-check can compare shading only where both renderers drew
//! the same triangle.

use super::{ObjectDraw, SceneRenderer, buffer_layouts, padded_row};
use crate::GpuError;
use std::borrow::Cow;

/// The id of a pixel no primitive covers (the clear value), in both components.
pub const NO_PRIMITIVE: u32 = u32::MAX;

const ID_SHADER: &str = "
enable primitive_index;

override object_index: u32 = 0u;

@fragment
fn fs_ids(@builtin(primitive_index) primitive: u32) -> @location(0) vec2<u32> {
    return vec2<u32>(object_index, primitive);
}
";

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
        let pipelines: Vec<wgpu::RenderPipeline> = self
            .objects
            .iter()
            .enumerate()
            .map(|(index, object)| id_pipeline(device, object, &ids, index as u32, format))
            .collect();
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
            let opaque = self
                .objects
                .iter()
                .zip(&pipelines)
                .filter(|(o, _)| !o.translucent);
            let translucent = self
                .objects
                .iter()
                .zip(&pipelines)
                .filter(|(o, _)| o.translucent);
            for (object, pipeline) in opaque.chain(translucent) {
                object.draw(&mut pass, pipeline);
            }
        }
        let bytes = self.finish_and_read(encoder, scope, &target, &readback, 8)?;
        Ok(bytemuck::pod_collect_to_vec::<u8, u32>(&bytes)
            .chunks_exact(2)
            .map(|id| [id[0], id[1]])
            .collect())
    }
}

/// The object's vertex stage and state with the id fragment stage; its layout is the
/// colour pipeline's, so the object's bind group serves both.
fn id_pipeline(
    device: &wgpu::Device,
    object: &ObjectDraw,
    ids: &wgpu::ShaderModule,
    index: u32,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let constants = [("object_index", f64::from(index))];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("primitive ids"),
        layout: Some(&object.pipeline_layout),
        vertex: wgpu::VertexState {
            module: &object.module,
            entry_point: Some(phongc::VERTEX_ENTRY),
            compilation_options: Default::default(),
            buffers: &buffer_layouts(&object.vertex_layout),
        },
        primitive: super::primitive_state(object.front_face, object.cull_mode),
        depth_stencil: Some(super::depth_state(false)),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: ids,
            entry_point: Some("fs_ids"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                ..Default::default()
            },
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
