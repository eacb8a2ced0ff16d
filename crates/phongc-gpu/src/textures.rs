//! Texture and sampler resources for the bindings a shader declares.

use crate::GpuError;
use phongc::plan::Addressing;
use phongc_scene::{Texture, load_texture};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Each texture of a scene, decoded and uploaded once however many objects use it.
#[derive(Default)]
pub(crate) struct TextureCache {
    views: HashMap<Option<PathBuf>, wgpu::TextureView>,
    /// The repeating sampler and the clamping one, each made once.
    samplers: [Option<wgpu::Sampler>; 2],
}

impl TextureCache {
    /// The view of the texture at `path` (white for `None`).
    pub fn view(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        path: Option<&Path>,
    ) -> Result<wgpu::TextureView, GpuError> {
        let key = path.map(Path::to_path_buf);
        if let Some(view) = self.views.get(&key) {
            return Ok(view.clone());
        }
        let texture = match path {
            Some(path) => load_texture(path)?,
            None => Texture {
                width: 1,
                height: 1,
                texels: vec![[255; 4]],
            },
        };
        let view = upload(device, queue, &texture);
        self.views.insert(key, view.clone());
        Ok(view)
    }

    /// The sampler of `addressing` (every textured shader shares it).
    pub fn sampler(&mut self, device: &wgpu::Device, addressing: Addressing) -> wgpu::Sampler {
        let slot = &mut self.samplers[addressing as usize];
        slot.get_or_insert_with(|| sampler(device, addressing))
            .clone()
    }
}

/// Uploads `texture` as `Rgba8UnormSrgb` with one mip level: a colour map is
/// sRGB-encoded, and the sampler decodes each texel to linear before it filters.
fn upload(device: &wgpu::Device, queue: &wgpu::Queue, texture: &Texture) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width: texture.width,
        height: texture.height,
        depth_or_array_layers: 1,
    };
    let gpu_texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("material texture"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        gpu_texture.as_image_copy(),
        bytemuck::cast_slice(&texture.texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * texture.width),
            rows_per_image: Some(texture.height),
        },
        size,
    );
    gpu_texture.create_view(&Default::default())
}

/// The sampler `phongc_scene::texture` specifies: bilinear, level 0, repeating or
/// clamping to the edge.
fn sampler(device: &wgpu::Device, addressing: Addressing) -> wgpu::Sampler {
    let mode = match addressing {
        Addressing::Repeat => wgpu::AddressMode::Repeat,
        Addressing::ClampToEdge => wgpu::AddressMode::ClampToEdge,
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("material sampler"),
        address_mode_u: mode,
        address_mode_v: mode,
        address_mode_w: mode,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Nearest,
        ..Default::default()
    })
}
