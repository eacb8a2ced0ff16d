//! Texture sampling as the GPU's sampler is configured (`phongc_scene::texture` states the
//! rule): bilinear, repeating or clamped to the edge, one level, each texel decoded from
//! sRGB to linear before it is filtered (Vulkan's order). Written from the rule, in f64.

use glam::{DVec2, DVec3};
use phongc_check::{Addressing, Coefficient, Scene};
use phongc_scene::{Texture, TextureError, load_texture};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The decoded textures a scene's materials name, by path.
#[derive(Clone, Debug, Default)]
pub struct Textures {
    by_path: HashMap<PathBuf, Texture>,
}

impl Textures {
    /// Loads every texture `scene`'s objects use.
    pub fn for_scene(scene: &Scene) -> Result<Self, TextureError> {
        let mut textures = Textures::default();
        for object in &scene.objects {
            let m = &object.material;
            let back = object.back_material.as_ref();
            let coefficients = [&m.diffuse, &m.ambient, &m.emissive, &m.specular]
                .into_iter()
                .chain(
                    back.into_iter()
                        .flat_map(|b| [&b.diffuse, &b.ambient, &b.emissive, &b.specular]),
                );
            for c in coefficients {
                if let Coefficient::Texture { path, .. } = c
                    && !textures.by_path.contains_key(path.as_ref())
                {
                    let texture = load_texture(path)?;
                    textures.by_path.insert(path.to_path_buf(), texture);
                }
            }
        }
        Ok(textures)
    }

    /// The texture at `path`, if loaded.
    pub fn get(&self, path: &Path) -> Option<&Texture> {
        self.by_path.get(path)
    }
}

/// An 8-bit sRGB-encoded value as linear light (IEC 61966-2-1, the transfer function
/// Vulkan's `_SRGB` formats decode with).
fn srgb_to_linear(encoded: u8) -> f64 {
    let c = f64::from(encoded) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn texel(texture: &Texture, x: i64, y: i64, addressing: Addressing) -> DVec3 {
    let (w, h) = (i64::from(texture.width), i64::from(texture.height));
    let (x, y) = match addressing {
        Addressing::Repeat => (x.rem_euclid(w), y.rem_euclid(h)),
        Addressing::ClampToEdge => (x.clamp(0, w - 1), y.clamp(0, h - 1)),
    };
    let [r, g, b, _] = texture.texels[(y * w + x) as usize];
    DVec3::new(srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b))
}

/// The RGB of `texture` at `uv`, outside [0, 1] repeating or clamped to the edge texels;
/// black for a UV that is not finite.
pub fn sample(texture: &Texture, uv: DVec2, addressing: Addressing) -> DVec3 {
    if !uv.is_finite() {
        return DVec3::ZERO;
    }
    let size = DVec2::new(f64::from(texture.width), f64::from(texture.height));
    let at = match addressing {
        // Repeat first, so huge coordinates keep their fraction.
        Addressing::Repeat => uv - uv.floor(),
        // Past the edge every texel index clamps to it: a bounded UV changes nothing.
        Addressing::ClampToEdge => uv.clamp(DVec2::splat(-1.0), DVec2::splat(2.0)),
    } * size
        - 0.5;
    let base = at.floor();
    let t = at - base;
    let (x, y) = (base.x as i64, base.y as i64);
    let at = |x, y| texel(texture, x, y, addressing);
    let top = at(x, y).lerp(at(x + 1, y), t.x);
    let bottom = at(x, y + 1).lerp(at(x + 1, y + 1), t.x);
    top.lerp(bottom, t.y)
}
