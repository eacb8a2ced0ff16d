//! Renders scenes with phongc's generated shaders through wgpu, headless: no window, no
//! surface, offscreen Rgba8Unorm or Rgba32Float targets with a depth buffer.
//!
//! It runs on any Vulkan driver: Mesa's lavapipe (software) where the machine has no GPU.
//! The shaders are handed to wgpu as validated naga modules, never re-parsed.

#![warn(missing_docs)]

mod compute;
mod device;
pub mod lights;
mod renderer;
mod textures;
mod uniforms;

pub use compute::run_samples;
pub use device::{Gpu, GpuError};
pub use lights::{SceneLights, VisitedLights, visited_lights};
pub use renderer::primitives::NO_PRIMITIVE;
pub use renderer::{ColorFormat, PipelineShader, Rgba8, Rgba32Float, SceneRenderer, TargetFormat};
pub use uniforms::{
    LightUniforms, Space, dynamic_uniform_buffers, uniform_buffers, uniform_buffers_in,
};
