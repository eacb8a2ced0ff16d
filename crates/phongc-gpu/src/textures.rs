//! Texture and sampler resources for the bindings a shader declares.

use crate::GpuError;
use phongc::plan::Addressing;
use phongc_scene::{Encoding, Texture, load_texture};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Each texture of a scene, decoded and uploaded once however many objects use it.
#[derive(Default)]
pub(crate) struct TextureCache {
    /// By file (`None`: white) and encoding: a file is uploaded once per way it is read.
    views: HashMap<(Option<PathBuf>, Encoding), wgpu::TextureView>,
    /// The repeating sampler and the clamping one, each made once.
    samplers: [Option<wgpu::Sampler>; 2],
}

impl TextureCache {
    /// The view of the texture at `path` (white for `None`), its texels `encoding`'s.
    pub fn view(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        path: Option<&Path>,
        encoding: Encoding,
    ) -> Result<wgpu::TextureView, GpuError> {
        let key = (path.map(Path::to_path_buf), encoding);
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
        let view = upload(device, queue, &texture, encoding);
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

/// Uploads `texture` with its full mip chain (`phongc_host::texture::upload_levels`): a colour map as
/// `Rgba8UnormSrgb` (sRGB-encoded: the sampler decodes each texel to linear before it
/// filters), a data map as `Rgba16Float` (`phongc_host::texture::half_float_texels`).
fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &Texture,
    encoding: Encoding,
) -> wgpu::TextureView {
    let levels = phongc_host::texture::upload_levels(texture, encoding);
    let gpu_texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("material texture"),
        size: extent(texture.width, texture.height),
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: match encoding {
            Encoding::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
            Encoding::Linear => wgpu::TextureFormat::Rgba16Float,
        },
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (mip_level, level) in (0..).zip(&levels) {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                mip_level,
                ..gpu_texture.as_image_copy()
            },
            &level.bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(level.bytes_per_row),
                rows_per_image: Some(level.height),
            },
            extent(level.width, level.height),
        );
    }
    gpu_texture.create_view(&Default::default())
}

fn extent(width: u32, height: u32) -> wgpu::Extent3d {
    wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    }
}

/// The sampler `phongc_scene::texture` specifies: trilinear, repeating or clamping to
/// the edge.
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
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        ..Default::default()
    })
}
