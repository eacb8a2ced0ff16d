//! An example engine built on phongc's generated bindings: the shader modules come from
//! `build.rs` (phongc-build), the scene's camera, lights and meshes from the same `.phong`
//! file read at run time. It draws through its own wgpu code, headless, and returns RGBA8.

use phongc::program::{LightSource, Scene};
use shaders::blocks::{CameraBlock, LightsBlock};
use wgpu::util::DeviceExt;

/// The generated modules: one per shader of `shaders/` (`gallery_ball`, `gallery_ring`, …).
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/phongc_shaders.rs"));
}

/// The scene this engine renders.
pub const SCENE_SOURCE: &str = include_str!("../shaders/gallery.phong");

/// What can go wrong.
#[derive(Debug)]
pub enum EngineError {
    /// The scene file does not check (it is checked at build time too).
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

/// The scene, checked.
pub fn scene() -> Result<Scene, EngineError> {
    let compilation = phongc::compile_str("gallery.phong", SCENE_SOURCE);
    compilation
        .program()
        .and_then(|p| p.scene("gallery").cloned())
        .ok_or_else(|| EngineError::Scene(compilation.render_diagnostics()))
}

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
            $m::primitive_state($mirrors),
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
/// vertex buffer layouts, bind group layout, typed bind group and pipeline layout. The three gallery shaders have the same interface (a local viewer, a
/// directional and a point light), so one macro fills them all; each uses its own types.
macro_rules! object_draw {
    ($m:path, $cx:expr, $object:expr) => {{
        use $m as m;
        let cx: &Context<'_> = $cx;
        let object = $object;
        let camera = m::Camera::from_values(&cx.camera_values(object));
        let lights = m::Lights::from_values(&shaders::blocks::LightsValues {
            ambient: f3(cx.scene.ambient),
            lights: &cx.lights,
            ..Default::default()
        });
        let (pipeline, bind_group_layout) =
            module_pipeline!(m, cx, phongc_scene::mirrors(&object.transform));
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

struct Context<'a> {
    device: &'a wgpu::Device,
    scene: &'a Scene,
    camera: phongc_scene::CameraMatrices,
    /// The baked shaders' lights, in the scene's order (none for the lamps').
    lights: Vec<shaders::blocks::LightValues>,
}

impl Context<'_> {
    /// What any shader's `Camera` takes for `object` (world space).
    fn camera_values(&self, object: &phongc::program::Object) -> shaders::blocks::CameraValues {
        let model = phongc_scene::model_matrix(&object.transform);
        let normal = phongc_scene::normal_matrix(&model).as_mat3();
        shaders::blocks::CameraValues {
            view_proj: self.camera.view_projection.as_mat4().to_cols_array_2d(),
            model: model.as_mat4().to_cols_array_2d(),
            normal_matrix: shaders::mat3_columns(normal.to_cols_array_2d()),
            eye_position: self.camera.eye.as_vec3().to_array(),
            ..Default::default()
        }
    }

    /// A pipeline drawing into the engine's RGBA8 target with a depth test, from a
    /// generated module's stages.
    fn pipeline<'m>(
        &self,
        layout: &wgpu::PipelineLayout,
        vertex: wgpu::VertexState<'m>,
        fragment: impl FnOnce(&'m [Option<wgpu::ColorTargetState>]) -> wgpu::FragmentState<'m>,
        primitive: wgpu::PrimitiveState,
    ) -> wgpu::RenderPipeline {
        const TARGETS: &[Option<wgpu::ColorTargetState>] = &[Some(wgpu::ColorTargetState {
            format: wgpu::TextureFormat::Rgba8Unorm,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: None,
                layout: Some(layout),
                vertex,
                primitive,
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: wgpu::TextureFormat::Depth32Float,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(fragment(TARGETS)),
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

    fn draw(
        &self,
        pipeline: wgpu::RenderPipeline,
        bind_group: Option<wgpu::BindGroup>,
        mesh: &phongc::program::Mesh,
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
        let mesh = phongc_scene::build_mesh(mesh);
        let buffers = inputs
            .iter()
            .map(|&(_, name, _)| {
                let data: &[u8] = match name {
                    "position" => bytemuck::cast_slice(&mesh.positions),
                    "normal" => bytemuck::cast_slice(&mesh.normals),
                    "color" => bytemuck::cast_slice(&mesh.colors),
                    "uv" => bytemuck::cast_slice(&mesh.uvs),
                    other => {
                        return Err(EngineError::Scene(format!(
                            "the generated module reads an input this engine does not know: `{other}`"
                        )));
                    }
                };
                Ok(init(data, wgpu::BufferUsages::VERTEX))
            })
            .collect::<Result<_, _>>()?;
        Ok(Draw {
            pipeline,
            bind_group,
            buffers,
            indices: init(
                bytemuck::cast_slice(&mesh.indices),
                wgpu::BufferUsages::INDEX,
            ),
            count: mesh.indices.len() as u32,
        })
    }
}

/// Renders the gallery at `width` × `height` and returns RGBA8 rows from the top.
pub fn render(width: u32, height: u32) -> Result<Vec<u8>, EngineError> {
    let scene = scene()?;
    let (device, queue) = open_device()?;
    let cx = Context {
        device: &device,
        scene: &scene,
        camera: phongc_scene::camera_matrices(&scene.camera, width, height),
        lights: scene.lights.iter().map(light_values).collect(),
    };
    let draws = object_draws(&cx)?;
    let draws: Vec<&Draw> = draws.iter().collect();
    draw_and_read_back(&device, &queue, &draws, scene.background, (width, height))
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

/// What a baked shader's `Lights` takes of `light`. A directional light's L is a per-frame
/// constant (the same everywhere), computed here once; a spot light's cone too.
fn light_values(light: &phongc::program::Light) -> shaders::blocks::LightValues {
    let c = light.colors;
    let mut v = shaders::blocks::LightValues {
        color: f3(c.diffuse),
        ambient: f3(c.ambient),
        diffuse: f3(c.diffuse),
        specular: f3(c.specular),
        ..Default::default()
    };
    match light.source {
        LightSource::Directional { direction } => {
            v.to_light = f3(phongc_host::frame::to_light(direction));
        }
        LightSource::Point {
            position,
            attenuation,
            spot,
        } => {
            v.position = f3(position);
            v.attenuation = f3(attenuation);
            let (cos_cutoff, exponent) =
                phongc_host::frame::spot_cone(spot.map(|s| (s.cutoff_degrees, s.exponent)));
            v.spot_cos_cutoff = cos_cutoff as f32;
            v.spot_exponent = exponent as f32;
            v.spot_direction =
                f3(spot.map_or([0.0; 3], |s| phongc_host::frame::spot_axis(s.direction)));
        }
    }
    v
}

/// Each object's pipeline and buffers, from the module generated for it.
fn object_draws(cx: &Context<'_>) -> Result<Vec<Draw>, EngineError> {
    let mut draws = Vec::new();
    for object in &cx.scene.objects {
        draws.push(match object.name.as_str() {
            "ball" => object_draw!(shaders::gallery_ball, cx, object)?,
            "ring" => object_draw!(shaders::gallery_ring, cx, object)?,
            "block" => object_draw!(shaders::gallery_block, cx, object)?,
            other => {
                return Err(EngineError::Scene(format!(
                    "no shader module for object `{other}`"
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
    background: [f64; 3],
    (width, height): (u32, u32),
) -> Result<Vec<u8>, EngineError> {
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
    let color = target(
        wgpu::TextureFormat::Rgba8Unorm,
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
