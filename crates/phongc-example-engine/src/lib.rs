//! An example engine built on phongc's generated bindings alone: the shader modules and
//! the scenes (camera, lights, transforms, meshes) come from `build.rs` (phongc-build), the
//! matrices and per-frame vectors from `phongc_host`; no compiler runs at run time. It
//! draws through its own wgpu code, headless, and returns RGBA8.

use phongc_host::matrices::{CameraMatrices, ShaderMatrices};
use shaders::blocks::{CameraBlock, LightsBlock};
use shaders::{Shader, scenes};
use wgpu::util::DeviceExt;

/// The generated modules: one per shader of `shaders/` (`gallery_ball`, `gallery_ring`, …),
/// and `scenes`.
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/phongc_shaders.rs"));
}

/// What can go wrong.
#[derive(Debug)]
pub enum EngineError {
    /// The generated module holds something this engine does not draw.
    Scene(String),
    /// No Vulkan adapter.
    NoAdapter(String),
    /// Device creation or rendering failed.
    Gpu(String),
}

impl std::fmt::Display for EngineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EngineError::Scene(e) => write!(f, "the scene: {e}"),
            EngineError::NoAdapter(e) => write!(
                f,
                "no Vulkan adapter ({e}); on Debian: apt-get install mesa-vulkan-drivers"
            ),
            EngineError::Gpu(e) => write!(f, "rendering failed: {e}"),
        }
    }
}

impl std::error::Error for EngineError {}

fn f3(v: [f64; 3]) -> [f32; 3] {
    v.map(|c| c as f32)
}

/// Generated module `$m`'s pipeline and bind group layout, from its helpers alone.
macro_rules! module_pipeline {
    ($m:ident, $cx:expr, $mirrors:expr) => {{
        let cx: &crate::Context<'_> = $cx;
        let module = $m::create_shader_module(cx.device);
        let layouts = $m::vertex_buffer_layouts();
        let bind_group_layout = $m::create_bind_group_layout(cx.device);
        let pipeline_layout = $m::create_pipeline_layout(cx.device, &bind_group_layout);
        let pipeline = cx.pipeline(
            &pipeline_layout,
            $m::vertex_state(&module, &layouts),
            |targets| $m::fragment_state(&module, targets),
            ($m::primitive_state($mirrors), $m::TRANSLUCENT),
        );
        (pipeline, bind_group_layout)
    }};
}

pub mod lamps;

/// One object ready to draw.
struct Draw {
    pipeline: wgpu::RenderPipeline,
    /// `None` until the lamps' first frame binds its light buffers.
    bind_group: Option<wgpu::BindGroup>,
    buffers: Vec<wgpu::Buffer>,
    indices: wgpu::Buffer,
    count: u32,
}

/// Builds the draw of `$object` with generated module `$m`: its WGSL, uniform structs,
/// vertex buffer layouts, bind group layout, typed bind group and pipeline layout. The
/// three gallery shaders have the same interface (a local viewer, a directional and a
/// point light), so one macro fills them all; each uses its own types.
macro_rules! object_draw {
    ($m:path, $cx:expr, $object:expr) => {{
        use $m as m;
        let cx: &Context<'_> = $cx;
        let object: &scenes::Object = $object;
        let camera = m::Camera::from_values(&cx.camera_values(object));
        let lights = m::Lights::from_values(&shaders::blocks::LightsValues {
            ambient: f3(cx.scene.ambient),
            lights: &cx.lights,
            ..Default::default()
        });
        let (pipeline, bind_group_layout) = module_pipeline!(
            m,
            cx,
            phongc_host::matrices::mirrors(object.transform.scale)
        );
        let camera = cx.uniform_buffer(bytemuck::bytes_of(&camera));
        let lights = cx.uniform_buffer(bytemuck::bytes_of(&lights));
        let bind_group = m::create_bind_group(
            cx.device,
            &bind_group_layout,
            m::BindGroupResources {
                camera: camera.as_entire_buffer_binding(),
                lights: lights.as_entire_buffer_binding(),
            },
        );
        cx.draw(pipeline, Some(bind_group), &object.mesh, m::VERTEX_INPUTS)
    }};
}

/// One scene's frame: the camera at an image size and the baked lights' values.
struct Context<'a> {
    device: &'a wgpu::Device,
    scene: &'static scenes::Scene,
    camera: CameraMatrices,
    /// The baked shaders' lights, in the scene's order.
    lights: Vec<shaders::blocks::LightValues>,
}

impl<'a> Context<'a> {
    fn new(device: &'a wgpu::Device, scene: &'static scenes::Scene, (w, h): (u32, u32)) -> Self {
        let c = &scene.camera;
        let camera = phongc_host::matrices::camera_matrices(
            (c.eye, c.target, c.up),
            c.fov_y_degrees,
            f64::from(w) / f64::from(h.max(1)),
            (c.near, c.far),
        );
        // L, H and the cone are per-frame constants, computed here once; positions are
        // camera-relative.
        let view = phongc_host::frame::view_direction(scene.camera.eye, scene.camera.target);
        let lights = scene
            .lights
            .iter()
            .map(|l| shaders::blocks::LightValues::of(&l.host(), camera.eye.to_array(), view))
            .collect();
        Context {
            device,
            scene,
            camera,
            lights,
        }
    }

    /// What any shader's `Camera` takes for `object`. Camera-relative, as phongc's own
    /// renderers draw: the eye is the origin, the shifts taken in f64.
    fn camera_values(&self, object: &scenes::Object) -> shaders::blocks::CameraValues {
        let t = &object.transform;
        let model = phongc_host::matrices::model_matrix(t.translate, t.rotate_degrees, t.scale);
        let m = ShaderMatrices::new(&self.camera, &model, self.camera.eye);
        let c = &self.scene.camera;
        shaders::blocks::CameraValues {
            view_proj: m.view_proj.to_cols_array_2d(),
            model_view_proj: m.model_view_proj.to_cols_array_2d(),
            model: m.model.to_cols_array_2d(),
            normal_matrix: shaders::mat3_columns(m.normal_matrix.to_cols_array_2d()),
            eye_position: m.eye.to_array(),
            view_direction: f3(phongc_host::frame::view_direction(c.eye, c.target)),
            ..Default::default()
        }
    }

    /// A pipeline drawing into the engine's RGBA8 target with a depth test, from a
    /// generated module's stages; a translucent shader's blends and leaves depth alone.
    fn pipeline<'m>(
        &self,
        layout: &wgpu::PipelineLayout,
        vertex: wgpu::VertexState<'m>,
        fragment: impl FnOnce(&'m [Option<wgpu::ColorTargetState>]) -> wgpu::FragmentState<'m>,
        (primitive, translucent): (wgpu::PrimitiveState, bool),
    ) -> wgpu::RenderPipeline {
        const fn targets(
            format: wgpu::TextureFormat,
            blend: Option<wgpu::BlendState>,
        ) -> [Option<wgpu::ColorTargetState>; 1] {
            [Some(wgpu::ColorTargetState {
                format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })]
        }
        use wgpu::TextureFormat::{Rgba8Unorm as LINEAR, Rgba8UnormSrgb as SRGB};
        const ALPHA: Option<wgpu::BlendState> = Some(wgpu::BlendState::ALPHA_BLENDING);
        const OPAQUE: [&[Option<wgpu::ColorTargetState>]; 2] =
            [&targets(LINEAR, None), &targets(SRGB, None)];
        const BLENDED: [&[Option<wgpu::ColorTargetState>]; 2] =
            [&targets(LINEAR, ALPHA), &targets(SRGB, ALPHA)];
        let encoded = usize::from(self.scene.srgb_target);
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: None,
                layout: Some(layout),
                vertex,
                primitive,
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: wgpu::TextureFormat::Depth32Float,
                    depth_write_enabled: Some(!translucent),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(fragment(if translucent {
                    BLENDED[encoded]
                } else {
                    OPAQUE[encoded]
                })),
                multiview_mask: None,
                cache: None,
            })
    }

    fn uniform_buffer(&self, contents: &[u8]) -> wgpu::Buffer {
        self.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents,
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    /// `mesh`'s buffers for a shader reading `inputs` (its `VERTEX_INPUTS`).
    fn draw(
        &self,
        pipeline: wgpu::RenderPipeline,
        bind_group: Option<wgpu::BindGroup>,
        mesh: &scenes::Mesh,
        inputs: &[(u32, &str, u32)],
    ) -> Result<Draw, EngineError> {
        let init = |contents: &[u8], usage| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: None,
                    contents,
                    usage,
                })
        };
        let buffers = inputs
            .iter()
            .map(|&(_, name, _)| {
                let data = mesh.attribute(name).ok_or_else(|| {
                    EngineError::Scene(format!("the shader reads an input no mesh has: `{name}`"))
                })?;
                Ok(init(data, wgpu::BufferUsages::VERTEX))
            })
            .collect::<Result<_, _>>()?;
        Ok(Draw {
            pipeline,
            bind_group,
            buffers,
            indices: init(mesh.indices, wgpu::BufferUsages::INDEX),
            count: mesh.index_count,
        })
    }
}

/// Renders the gallery at `width` × `height` and returns RGBA8 rows from the top.
pub fn render(width: u32, height: u32) -> Result<Vec<u8>, EngineError> {
    let (device, queue) = open_device()?;
    let cx = Context::new(&device, &scenes::GALLERY, (width, height));
    let draws = object_draws(&cx)?;
    let draws: Vec<&Draw> = draws.iter().collect();
    draw_and_read_back(&device, &queue, &draws, cx.scene, (width, height))
}

/// A device on the first Vulkan adapter.
fn open_device() -> Result<(wgpu::Device, wgpu::Queue), EngineError> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))
        .map_err(|e| EngineError::NoAdapter(e.to_string()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))
        .map_err(|e| EngineError::Gpu(e.to_string()))?;
    Ok((device, queue))
}

/// Each object's pipeline and buffers, from the module generated for it: the opaque
/// objects first, then the translucent ones, each in scene order.
fn object_draws(cx: &Context<'_>) -> Result<Vec<Draw>, EngineError> {
    let mut objects: Vec<&scenes::Object> = cx.scene.objects.iter().collect();
    objects.sort_by_key(|o| o.translucent);
    let mut draws = Vec::new();
    for object in objects {
        draws.push(match object.shader {
            Shader::GalleryBall => object_draw!(shaders::gallery_ball, cx, object)?,
            Shader::GalleryRing => object_draw!(shaders::gallery_ring, cx, object)?,
            Shader::GalleryBlock => object_draw!(shaders::gallery_block, cx, object)?,
            // The lamps' objects and the declared shaders are drawn elsewhere or not at all.
            other => {
                return Err(EngineError::Scene(format!(
                    "the gallery draws no `{}`",
                    other.name()
                )));
            }
        });
    }
    Ok(draws)
}

/// Draws `draws` into an RGBA8 target cleared to `background` and reads it back.
fn draw_and_read_back(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    draws: &[&Draw],
    scene: &scenes::Scene,
    (width, height): (u32, u32),
) -> Result<Vec<u8>, EngineError> {
    let background = scene.background;
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let target = |format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    // An sRGB scene's target encodes what its shaders write (`SRGB_TARGET`).
    let format = match scene.srgb_target {
        true => wgpu::TextureFormat::Rgba8UnormSrgb,
        false => wgpu::TextureFormat::Rgba8Unorm,
    };
    let color = target(
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let depth = target(
        wgpu::TextureFormat::Depth32Float,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let (color_view, depth_view) = (
        color.create_view(&Default::default()),
        depth.create_view(&Default::default()),
    );
    let padded = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(padded * height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let [r, g, b] = background;
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        for draw in draws {
            pass.set_pipeline(&draw.pipeline);
            pass.set_bind_group(0, draw.bind_group.as_ref(), &[]);
            for (slot, buffer) in draw.buffers.iter().enumerate() {
                pass.set_vertex_buffer(slot as u32, buffer.slice(..));
            }
            pass.set_index_buffer(draw.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..draw.count, 0, 0..1);
        }
    }
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &color,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        size,
    );
    queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| EngineError::Gpu(e.to_string()))?;
    let mapped = slice
        .get_mapped_range()
        .map_err(|e| EngineError::Gpu(e.to_string()))?;
    let mut rgba = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height as usize {
        let start = y * padded as usize;
        rgba.extend_from_slice(&mapped[start..start + width as usize * 4]);
    }
    Ok(rgba)
}
