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
//! (magnification) and in the vertex stage, which has no derivatives. A colour map's
//! texels are read as the scene's `output` says: as stored under `linear` (uploaded as
//! `Rgba16Float` halves of c / 255, [`Encoding::Linear`]), or decoded from sRGB to linear
//! light (IEC 61966-2-1) before they are blended under `srgb` (`Rgba8UnormSrgb`,
//! [`Encoding::Srgb`]); data maps are linear under both. The levels are [`mip_chain`]'s,
//! generated once at load. The image is stored as the equation computes it under
//! `linear` (`Rgba8Unorm`), sRGB-encoded under `srgb` (`Rgba8UnormSrgb`).

pub use phongc_mesh::texture::{
    Encoding, MAX_TEXTURE_SIZE, Texture, TextureError, load_texture, mip_chain, mip_level_count,
    srgb_to_linear,
};
