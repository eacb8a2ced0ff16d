//! Hundreds of moving lamps through phongc's dynamic shaders: the lamps are the engine's
//! own data, turned into light records and per-cluster lists each frame by `phongc_host`
//! (no compiler, no phongc-gpu) and bound through the generated modules `lamps_floor` and
//! `lamps_ball`. Nothing is recompiled when the lamps move, come or go.

use crate::{Draw, EngineError, shaders};
use glam::DVec3;
use phongc_host::{ClusterGrid, FrameLights, FrustumCamera, LightColors};
use shaders::blocks::{CameraBlock, LightsBlock};
use shaders::{Shader, scenes};
use wgpu::util::DeviceExt;

/// The scene the lamps light (its camera, objects and the moon), as `build.rs` generated it.
pub const SCENE: &scenes::Scene = &scenes::LAMPS;

/// One lamp of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lamp {
    /// Where it is.
    pub position: [f64; 3],
    /// Its colour (diffuse and specular).
    pub color: [f64; 3],
    /// (constant, linear, quadratic).
    pub attenuation: [f64; 3],
    /// How far it reaches.
    pub range: f64,
}

/// `count` lamps at frame `frame`: each circles its own point of a grid over the floor.
pub fn lamps_at(frame: u32, count: usize) -> Vec<Lamp> {
    let side = (count as f64).sqrt().ceil().max(1.0);
    let step = 20.0 / side;
    (0..count)
        .map(|i| {
            let (gx, gz) = ((i as f64) % side, (i as f64 / side).floor());
            let phase = 0.7 * i as f64 + 0.15 * f64::from(frame);
            let hue = [[3.0, 1.6, 0.8], [0.8, 3.0, 1.6], [1.2, 1.6, 3.0]][i % 3];
            let attenuation = [1.0, 0.0, 100.0 / (step * step)];
            // Windowed where its own term falls under half a level: its edge is invisible.
            let brightest = LightColors::single(hue).brightest();
            Lamp {
                position: [
                    -10.0 + step * (gx + 0.5) + 0.3 * step * phase.cos(),
                    0.15 + 0.1 * (phase * 1.3).sin().abs(),
                    -10.0 + step * (gz + 0.5) + 0.3 * step * phase.sin(),
                ],
                color: hue,
                attenuation,
                range: phongc_host::range(attenuation, brightest).unwrap_or(f64::MAX),
            }
        })
        .collect()
}

/// The lights of a frame in world space, as phongc-host takes them: the moon, then the
/// lamps.
fn lights(lamps: &[Lamp]) -> Vec<phongc_host::Light> {
    let moon = SCENE.lights.iter().map(scenes::Light::host);
    let lamps = lamps.iter().map(|lamp| phongc_host::Light {
        colors: LightColors::single(lamp.color),
        source: phongc_host::LightSource::Point {
            position: lamp.position,
            attenuation: lamp.attenuation,
            spot: None,
        },
        range: Some(lamp.range),
    });
    moon.chain(lamps).collect()
}

/// An object of the lamps' scene, with what a frame rewrites.
struct LampDraw {
    draw: Draw,
    layout: wgpu::BindGroupLayout,
    camera: wgpu::Buffer,
    lights: wgpu::Buffer,
    /// Where `light_count` is in `lights`.
    count_offset: u64,
    /// Builds this object's bind group from its buffers and the frame's light buffers.
    bind: fn(&wgpu::Device, &wgpu::BindGroupLayout, [&wgpu::Buffer; 4]) -> wgpu::BindGroup,
}

/// The draw of `$object` with generated module `$m` (both objects' shaders are dynamic,
/// per pixel, and read the same `Camera` and `Lights` types).
macro_rules! lamp_draw {
    ($m:path, $cx:expr, $object:expr, $grid:expr) => {{
        use $m as m;
        let cx: &crate::Context<'_> = $cx;
        let object: &scenes::Object = $object;
        let camera = m::Camera::from_values(&cx.camera_values(object));
        let (cluster_grid, cluster_depth) = $grid;
        // The count is written each frame.
        let lights = m::Lights::from_values(&shaders::blocks::LightsValues {
            ambient: crate::f3(cx.scene.ambient),
            cluster_grid,
            cluster_depth,
            ..Default::default()
        });
        let (pipeline, layout) = module_pipeline!(m, cx, false);
        let uniform = |bytes: &[u8]| {
            cx.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: None,
                    contents: bytes,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                })
        };
        let camera = uniform(bytemuck::bytes_of(&camera));
        let lights = uniform(bytemuck::bytes_of(&lights));
        // A bind group placeholder until the first frame's light buffers exist.
        let draw = cx.draw(pipeline, None, &object.mesh, m::VERTEX_INPUTS)?;
        fn bind(
            device: &wgpu::Device,
            layout: &wgpu::BindGroupLayout,
            [camera, lights, records, lists]: [&wgpu::Buffer; 4],
        ) -> wgpu::BindGroup {
            m::create_bind_group(
                device,
                layout,
                m::BindGroupResources {
                    camera: camera.as_entire_buffer_binding(),
                    lights: lights.as_entire_buffer_binding(),
                    light_records: records.as_entire_buffer_binding(),
                    light_lists: lists.as_entire_buffer_binding(),
                },
            )
        }
        Ok::<LampDraw, EngineError>(LampDraw {
            draw,
            layout,
            camera,
            lights,
            count_offset: ::core::mem::offset_of!(m::Lights, light_count) as u64,
            bind,
        })
    }};
}

/// The lamps' scene on one device, drawn frame after frame with new lamps.
pub struct LampsRenderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    /// The eye: the shaders' origin.
    eye: DVec3,
    frustum: FrustumCamera,
    grid: ClusterGrid,
    draws: Vec<LampDraw>,
    size: (u32, u32),
}

impl LampsRenderer {
    /// The pipelines and the objects' buffers, built once.
    pub fn new(width: u32, height: u32) -> Result<Self, EngineError> {
        let (device, queue) = crate::open_device()?;
        let grid = ClusterGrid::default();
        let c = &SCENE.camera;
        let frustum = FrustumCamera::look_at(
            c.eye,
            c.target,
            c.up,
            c.fov_y_degrees,
            f64::from(width) / f64::from(height),
            c.near,
            c.far,
        );
        let uniforms = grid.uniforms(&frustum);
        let cx = crate::Context::new(&device, SCENE, (width, height));
        let eye = cx.camera.eye;
        let mut draws = Vec::new();
        for object in SCENE.objects {
            draws.push(match object.shader {
                Shader::LampsFloor => lamp_draw!(shaders::lamps_floor, &cx, object, uniforms)?,
                Shader::LampsBall => lamp_draw!(shaders::lamps_ball, &cx, object, uniforms)?,
                other => {
                    return Err(EngineError::Scene(format!(
                        "the lamps' scene draws no `{}`",
                        other.name()
                    )));
                }
            });
        }
        Ok(LampsRenderer {
            device,
            queue,
            eye,
            frustum,
            grid,
            draws,
            size: (width, height),
        })
    }

    /// Draws a frame lit by the moon and `lamps`, and reads it back (RGBA8 rows from the
    /// top): the records and cluster lists are built here, on the host, for this frame.
    pub fn frame(&mut self, lamps: &[Lamp]) -> Result<Vec<u8>, EngineError> {
        let budget = SCENE.light_budget / 255.0;
        let frame = FrameLights::build(
            &self.grid,
            &self.frustum,
            self.eye.to_array(),
            &lights(lamps),
            budget,
        );
        let storage = |bytes: &[u8]| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: None,
                    contents: bytes,
                    usage: wgpu::BufferUsages::STORAGE,
                })
        };
        let records_buffer = storage(&frame.record_bytes());
        let lists_buffer = storage(&frame.list_bytes());
        let count = frame.records.len() as f32;
        for d in &mut self.draws {
            self.queue
                .write_buffer(&d.lights, d.count_offset, bytemuck::bytes_of(&count));
            d.draw.bind_group = Some((d.bind)(
                &self.device,
                &d.layout,
                [&d.camera, &d.lights, &records_buffer, &lists_buffer],
            ));
        }
        let draws: Vec<&Draw> = self.draws.iter().map(|d| &d.draw).collect();
        crate::draw_and_read_back(&self.device, &self.queue, &draws, SCENE, self.size)
    }
}
