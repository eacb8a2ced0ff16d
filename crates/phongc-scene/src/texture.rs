//! Texture images (decoded by phongc-mesh from PNG, JPEG or TGA) and their mip chains, as
//! both renderers sample them.
//!
//! The sampling rule both renderers follow (Vulkan's, with these sampler settings):
//! linear magnification and minification, linear between mip levels (trilinear),
//! `repeat` or `clamp-to-edge` addressing. A UV (u, v) addresses a level's texel grid at
//! (u · width − ½, v · height − ½); the four nearest texel centres are blended with the
//! fractional parts as weights. The level of detail is log₂ of the larger screen-space
//! derivative of (u · width, v · height) over the pixel's 2 × 2 quad; the two levels
//! around it are blended by its fraction, and level 0 alone is read where it is at most 0
//! (magnification) and in the vertex stage, which has no derivatives. Colour texels are
//! sRGB-encoded (`Rgba8UnormSrgb`): each is decoded to linear light (IEC 61966-2-1)
//! before it is blended. The levels are [`mip_chain`]'s, generated once at load. The
//! output is written as linear values (`Rgba8Unorm`), as the lighting equation computes
//! them.

pub use phongc_mesh::texture::{
    Encoding, MAX_TEXTURE_SIZE, Texture, TextureError, load_texture, mip_chain, mip_level_count,
};
