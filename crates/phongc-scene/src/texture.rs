//! Texture images (decoded by phongc-mesh from PNG, JPEG or TGA) as both renderers
//! sample them.
//!
//! The sampling rule both renderers follow (WebGPU's, with these sampler settings):
//! bilinear filtering, `repeat` addressing, one mip level. A UV (u, v) addresses the
//! texel grid at (u · width − ½, v · height − ½); the four nearest texel centres are
//! blended with the fractional parts as weights, each index wrapped modulo the size.
//! Texels are sRGB-encoded colours (`Rgba8UnormSrgb`): each of the four is decoded to
//! linear light (IEC 61966-2-1) before they are blended. The output is written as linear
//! values (`Rgba8Unorm`), as the lighting equation computes them.

pub use phongc_mesh::texture::{MAX_TEXTURE_SIZE, Texture, TextureError, load_texture};
