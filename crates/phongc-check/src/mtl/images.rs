//! What a map's image says about itself, read once per file however many materials
//! name it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What a map's decoded image tells apart: a normal map given as a bump map, and a
/// `map_d` with transparency (its alpha) from a grey mask (its red). `None`: it does not
/// decode (reported where the map is checked).
#[derive(Default)]
pub(super) struct Images(HashMap<PathBuf, Option<ImageFacts>>);

#[derive(Clone, Copy)]
pub(super) struct ImageFacts {
    pub normal_map: bool,
    pub srgb_encoded_normal_map: bool,
    pub transparent: bool,
    /// Per channel ([`channel_index`]), the share of texels whose value there is exactly
    /// 0 or 1: a mask's.
    pub binary_share: [f64; 5],
}

/// A `map_d` is a cut-out's mask where at least this share of its texels is 0 or 1 in the
/// channel read: painted masks are binary but for the texels of their edges, which the
/// painter (or a resize) antialiases; a soft matte (a decal, smoke) has far fewer.
pub(super) const BINARY_MASK_SHARE: f64 = 0.95;

pub(super) fn channel_index(channel: crate::program::Channel) -> usize {
    use crate::program::Channel;
    match channel {
        Channel::Red => 0,
        Channel::Green => 1,
        Channel::Blue => 2,
        Channel::Alpha => 3,
        Channel::Luminance => 4,
    }
}

/// Per channel, the share of `texels` that hold exactly 0 or 255 there; for the
/// luminance, the black and the white ones (the only texels whose luminance is 0 or 1).
fn binary_shares(texels: &[[u8; 4]]) -> [f64; 5] {
    let mut counts = [0usize; 5];
    for t in texels {
        for (count, &v) in counts.iter_mut().zip(t) {
            *count += usize::from(v == 0 || v == 255);
        }
        let grey = t[0] == t[1] && t[1] == t[2];
        counts[4] += usize::from(grey && (t[0] == 0 || t[0] == 255));
    }
    counts.map(|c| c as f64 / texels.len().max(1) as f64)
}

impl Images {
    pub(super) fn facts(&mut self, path: &Path) -> Option<ImageFacts> {
        *self.0.entry(path.to_path_buf()).or_insert_with(|| {
            phongc_mesh::texture::load_texture(path)
                .ok()
                .map(|t| ImageFacts {
                    normal_map: phongc_mesh::texture::looks_like_normal_map(&t),
                    srgb_encoded_normal_map:
                        phongc_mesh::texture::looks_like_srgb_encoded_normal_map(&t),
                    transparent: t.texels.iter().any(|t| t[3] < 255),
                    binary_share: binary_shares(&t.texels),
                })
        })
    }
}
