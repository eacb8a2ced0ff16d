//! One scene's GPU resources, built once and drawn as often as needed (the first draw
//! pays for pipeline compilation, later ones are warm frames).

use crate::{Gpu, GpuError};
use phongc::CompiledShader;
use phongc::plan::{BindingKind, Interface};
use phongc::program::Scene;

mod ids;
mod object;
pub(crate) mod primitives;

use object::{ObjectDraw, SceneObjects};

/// The colour target's format, as a value (what a pipeline is built for).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorFormat {
    /// 8-bit UNORM per channel, what `phongc render` writes for `output = linear`.
    Rgba8,
    /// 8-bit sRGB-encoded per channel (`Rgba8UnormSrgb`: the target encodes what the
    /// shader writes, and blends in linear light), for `output = srgb`.
    Rgba8Srgb,
    /// 32-bit float per channel, unquantized (linear light under either output).
    Rgba32Float,
}

impl ColorFormat {
    /// The format a renderer of type format `self` draws `output`'s scene into.
    pub fn for_output(self, output: phongc::program::Output) -> ColorFormat {
        match (self, output) {
            (ColorFormat::Rgba8, phongc::program::Output::Srgb) => ColorFormat::Rgba8Srgb,
            (format, _) => format,
        }
    }

    fn wgpu(self) -> wgpu::TextureFormat {
        match self {
            ColorFormat::Rgba8 => wgpu::TextureFormat::Rgba8Unorm,
            ColorFormat::Rgba8Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
            ColorFormat::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
        }
    }

    fn bytes_per_pixel(self) -> u32 {
        match self {
            ColorFormat::Rgba8 | ColorFormat::Rgba8Srgb => 4,
            ColorFormat::Rgba32Float => 16,
        }
    }
}

/// A colour target format as a type, so that what a draw reads back is typed by the
/// renderer it came from: [`Rgba8`] bytes or [`Rgba32Float`] floats.
pub trait TargetFormat {
    /// The format as a value.
    const FORMAT: ColorFormat;
    /// One channel of a pixel read back.
    type Channel: bytemuck::Pod;
}

/// 8-bit UNORM per channel, what `phongc render` writes; reads back as bytes.
#[derive(Clone, Copy, Debug)]
pub struct Rgba8;

impl TargetFormat for Rgba8 {
    const FORMAT: ColorFormat = ColorFormat::Rgba8;
    type Channel = u8;
}

/// 32-bit float per channel, unquantized; reads back as floats.
#[derive(Clone, Copy, Debug)]
pub struct Rgba32Float;

impl TargetFormat for Rgba32Float {
    const FORMAT: ColorFormat = ColorFormat::Rgba32Float;
    type Channel = f32;
}

/// A scene ready to draw at one size, into a target of format `F`.
pub struct SceneRenderer<'g, F: TargetFormat> {
    pub(crate) gpu: &'g Gpu,
    pub(crate) width: u32,
    pub(crate) height: u32,
    format: std::marker::PhantomData<F>,
    background: wgpu::Color,
    scene: SceneObjects,
    color: wgpu::Texture,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
}

fn buffer_layouts(
    layout: &[(u64, [wgpu::VertexAttribute; 1])],
) -> Vec<Option<wgpu::VertexBufferLayout<'_>>> {
    layout
        .iter()
        .map(|(stride, attribute)| {
            Some(wgpu::VertexBufferLayout {
                array_stride: *stride,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: attribute,
            })
        })
        .collect()
}

/// What the renderer needs of one object's shader: the interface the host fills and the
/// validated module. Specialised shaders and the uber-shader both provide it.
#[derive(Clone, Copy)]
pub struct PipelineShader<'a> {
    /// A label for wgpu.
    pub name: &'a str,
    /// Its inputs and bindings.
    pub interface: &'a Interface,
    /// The validated module, with `vs_main` and `fs_main`.
    pub module: &'a naga::Module,
    /// A cut-out's alpha test, which the primitive-id pass repeats.
    pub alpha_test: Option<phongc::plan::AlphaTest<'a>>,
}

impl<'a> From<&'a CompiledShader> for PipelineShader<'a> {
    fn from(shader: &'a CompiledShader) -> Self {
        PipelineShader {
            name: shader.name(),
            interface: shader.plan.interface(),
            module: &shader.validated.module,
            alpha_test: shader.plan.alpha_test(),
        }
    }
}

impl<'a> From<&'a phongc::CompiledUber> for PipelineShader<'a> {
    fn from(uber: &'a phongc::CompiledUber) -> Self {
        PipelineShader {
            name: phongc::plan::uber::UBER_NAME,
            interface: uber.plan.interface(),
            module: &uber.validated.module,
            alpha_test: None,
        }
    }
}

impl<'g, F: TargetFormat> SceneRenderer<'g, F> {
    /// Uploads `scene`'s meshes and uniforms and builds its pipelines, with `shaders[i]`
    /// the compiled shader of object `i`. Objects of one variant share a pipeline (per
    /// front face, culling and blending), objects of one mesh its buffers.
    pub fn new(
        gpu: &'g Gpu,
        scene: &Scene,
        shaders: &[&CompiledShader],
        width: u32,
        height: u32,
    ) -> Result<Self, GpuError> {
        let shaders: Vec<PipelineShader<'_>> = shaders.iter().map(|s| (*s).into()).collect();
        Self::with_shaders(gpu, scene, &shaders, width, height)
    }

    /// [`SceneRenderer::new`] for any shaders with a phongc interface (e.g. the
    /// uber-shader, one per object).
    pub fn with_shaders(
        gpu: &'g Gpu,
        scene: &Scene,
        shaders: &[PipelineShader<'_>],
        width: u32,
        height: u32,
    ) -> Result<Self, GpuError> {
        let format = F::FORMAT.for_output(scene.output);
        if shaders.len() != scene.objects.len() {
            return Err(GpuError::ShaderCount {
                scene: scene.name.clone(),
                objects: scene.objects.len(),
                shaders: shaders.len(),
            });
        }
        let device = &gpu.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let objects = SceneObjects::new(gpu, scene, shaders, (width, height), format)?;
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("colour"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: format.wgpu(),
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let depth = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("depth"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Depth32Float,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&Default::default());
        let padded_row = padded_row(width, format.bytes_per_pixel());
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Validation(error.to_string()));
        }
        let [r, g, b] = scene.background;
        Ok(SceneRenderer {
            gpu,
            width,
            height,
            format: std::marker::PhantomData,
            background: wgpu::Color { r, g, b, a: 1.0 },
            scene: objects,
            color,
            depth,
            readback,
        })
    }

    /// Gives the scene's dynamic shaders new lights: `scene` is the one the renderer was
    /// built for with its lights changed (count, kinds, places, colours). Nothing is
    /// recompiled; the light buffers and the uniforms indexing them are rewritten.
    pub fn set_lights(&mut self, scene: &Scene) -> Result<(), GpuError> {
        self.set_lights_on(scene, crate::lights::scene_grid(scene))
    }

    /// [`SceneRenderer::set_lights`] with the per-pixel lists built on `grid`.
    pub fn set_lights_on(
        &mut self,
        scene: &Scene,
        grid: phongc_host::ClusterGrid,
    ) -> Result<(), GpuError> {
        self.scene
            .set_lights(self.gpu, scene, (self.width, self.height), grid)
    }

    /// Draws every object in order and reads the image back.
    pub fn draw(&self) -> Result<Vec<F::Channel>, GpuError> {
        let device = &self.gpu.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let view = self.color.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = self.begin_pass(&mut encoder, "scene", &view, self.background);
            for (_, object) in self.draw_order() {
                pass.set_pipeline(&self.scene.pipelines[object.pipeline].2);
                self.draw_object(&mut pass, object);
            }
        }
        let bytes = self.finish_and_read(
            encoder,
            scope,
            &self.color,
            &self.readback,
            F::FORMAT.bytes_per_pixel(),
        )?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// The objects in the order they are drawn (docs/language.md, "A tour of the language"): the opaque ones in scene order,
    /// then the translucent ones in scene order.
    /// Each with its index in the scene.
    fn draw_order(&self) -> impl Iterator<Item = (usize, &ObjectDraw)> {
        let objects = || self.scene.objects.iter().enumerate();
        let opaque = objects().filter(|(_, o)| !o.state.translucent);
        opaque.chain(objects().filter(|(_, o)| o.state.translucent))
    }

    /// Records `object`'s draw with the pipeline already set (its own, or one sharing its
    /// vertex stage and group 0).
    fn draw_object(&self, pass: &mut wgpu::RenderPass<'_>, object: &ObjectDraw) {
        let mesh = &self.scene.meshes[object.mesh];
        pass.set_bind_group(0, &object.bind_group, &[]);
        for (slot, attribute) in self.scene.variants[object.variant]
            .attributes
            .iter()
            .enumerate()
        {
            pass.set_vertex_buffer(slot as u32, mesh.attribute(*attribute).slice(..));
        }
        pass.set_index_buffer(mesh.indices().slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
    }

    /// How many colour pipelines and distinct meshes the scene's objects share.
    pub fn shared_resources(&self) -> (usize, usize) {
        (self.scene.pipelines.len(), self.scene.meshes.len())
    }

    /// A pass drawing into `target` cleared to `clear`, with the depth buffer cleared to
    /// the far plane.
    pub(crate) fn begin_pass<'e>(
        &self,
        encoder: &'e mut wgpu::CommandEncoder,
        label: &str,
        target: &wgpu::TextureView,
        clear: wgpu::Color,
    ) -> wgpu::RenderPass<'e> {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    /// Copies `texture` into `readback` after the encoded work, submits it and returns
    /// the rows, unpadded.
    fn finish_and_read(
        &self,
        mut encoder: wgpu::CommandEncoder,
        scope: wgpu::ErrorScopeGuard,
        texture: &wgpu::Texture,
        readback: &wgpu::Buffer,
        bytes_per_pixel: u32,
    ) -> Result<Vec<u8>, GpuError> {
        let row = (self.width * bytes_per_pixel) as usize;
        let padded_row = padded_row(self.width, bytes_per_pixel);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
        self.gpu.queue.submit([encoder.finish()]);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Validation(error.to_string()));
        }
        let mapped = self.gpu.read_buffer(readback)?;
        let mut bytes = Vec::with_capacity(row * self.height as usize);
        for y in 0..self.height as usize {
            let start = y * padded_row as usize;
            bytes.extend_from_slice(&mapped[start..start + row]);
        }
        Ok(bytes)
    }
}

/// The layout of group 0 from the interface's bindings, visible to both stages (so that
/// any pipeline with the same vertex stage can share it).
fn bind_group_layout(device: &wgpu::Device, interface: &Interface) -> wgpu::BindGroupLayout {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = interface
        .bindings
        .iter()
        .map(|binding| wgpu::BindGroupLayoutEntry {
            binding: binding.binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: match &binding.kind {
                BindingKind::Uniform(layout) => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(u64::from(layout.size)),
                },
                BindingKind::Texture(..) => wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                BindingKind::Sampler(_) => {
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)
                }
                BindingKind::LightRecords(phongc::plan::RecordStorage::Storage)
                | BindingKind::LightLists => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                BindingKind::LightRecords(phongc::plan::RecordStorage::Uniform) => {
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    }
                }
            },
            count: None,
        })
        .collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("group 0"),
        entries: &entries,
    })
}

/// Triangle lists; front faces counter-clockwise, or clockwise for an object whose
/// transform mirrors (`phongc_scene::mirrors`); back faces culled unless `cull_mode` is
/// `None` (a two-sided object).
fn primitive_state(
    front_face: wgpu::FrontFace,
    cull_mode: Option<wgpu::Face>,
) -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        front_face,
        cull_mode,
        ..Default::default()
    }
}

/// A 32-bit float depth buffer tested with `Less`, written unless `translucent` (a
/// blended object is hidden by opaque ones but hides nothing).
fn depth_state(translucent: bool) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: wgpu::TextureFormat::Depth32Float,
        depth_write_enabled: Some(!translucent),
        depth_compare: Some(wgpu::CompareFunction::Less),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

/// The offset step of uniform ranges bound within one buffer (at least 16, a `vec4`).
pub(crate) fn uniform_alignment(device: &wgpu::Device) -> u64 {
    u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16)
}

/// Bytes per row of a readback buffer: rows are padded to wgpu's copy alignment.
pub(crate) fn padded_row(width: u32, bytes_per_pixel: u32) -> u32 {
    (width * bytes_per_pixel).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}
