//! The defined results for degenerate input (docs/language.md, "The lighting equation"), and the constants they use.
//!
//! - A vector is *unusable* when |v|², computed in f32, is below [`MIN_LENGTH_SQUARED`] or
//!   above [`MAX_LENGTH_SQUARED`], or NaN; normalising it gives the zero vector. So a
//!   vector is usable when its length is in about [1.1e-19, 1e19]; zero, cancelled,
//!   infinite and NaN ones are not, and neither is a normal shorter than 1.1e-19 (an
//!   earlier rule, scaling by the largest component first, kept those: it cost ten more
//!   instructions per normalization, for lengths no mesh or scene of sane scale has).
//!   The tests are ordered comparisons of |v|², which are false for NaN on every driver
//!   (never `min`/`max`, whose result for a NaN operand SPIR-V leaves undefined).
//! - Where the plan knows the range, it tests less: L + V (both unit or zero) has
//!   |L + V|² ≤ 4, so only the lower bound is tested.
//! - A point light's L and distance d come from one `inverseSqrt(d²)`. Where L is
//!   unusable (at the light itself) the light gives nothing: N·L = 0 removes its diffuse
//!   and specular terms, and its own ambient term (docs/language.md, "A tour of the language"), which does not vanish with L,
//!   is selected away by the same `usable` test (d there is `inverseSqrt(0)` times 0,
//!   which SPIR-V leaves undefined).
//! - A spot light's factor is 0 where −L·D < cos(cutoff), an ordered comparison (false for
//!   NaN), else max(0, −L·D)^e with 1 for e <= 0; the host sends cutoff 180 as a cosine
//!   below every cosine with e = 0 (`phongc_plan::frame::spot_cone`).
//! - An unusable normal makes every N·L zero: the surface gets emissive + ambient only.
//! - An unusable L (a point light at the surface point) or an L = −V (no halfway vector)
//!   gives zero for that dot product, so that light adds nothing there, except that n = 0
//!   still gives a highlight of 1 wherever N·L > 0.
//! - Dot products are clamped to [0, 1]; n = 0 gives 1 wherever N·L > 0 (never `pow(0, 0)`);
//!   `pow` is only evaluated for a strictly positive base.
//! - Point-light attenuation is 1 / max(c + l·d + q·d², [`MIN_ATTENUATION_DENOMINATOR`]),
//!   and 0 where that denominator is not in [0, 1e38] (NaN included).
//! - The result is clamped to [0, 1] per channel, and a NaN channel is 0: by an ordered
//!   comparison (`select(0, min(I, 1), I > 0)`), since `clamp` leaves NaN undefined.
//! - Uniforms are the host's: a non-finite one (a host's error, never what phongc's own
//!   renderers or `phongc_plan::frame` send) still gives a finite colour in [0, 1], but
//!   which one is not specified, because it may pass through `saturate`, whose result for
//!   NaN is undefined.

/// The smallest and largest |v|² of a usable vector, the host's (`phongc_host::frame`),
/// so that a vector the host computes per frame and one a shader computes per pixel are
/// usable alike. The CPU reference keeps its own copy, as a witness does.
pub use phongc_plan::frame::{MAX_LENGTH_SQUARED, MIN_LENGTH_SQUARED};

/// The largest usable attenuation denominator. Not `f32::MAX`: naga prints that as a
/// decimal slightly above it, which tint rejects ("value cannot be represented as
/// 'f32'"); 1e38 is far inside.
pub const MAX_ATTENUATION_DENOMINATOR: f32 = 1e38;

/// Attenuation denominators are raised to this, so attenuation is at most 65536.
pub const MIN_ATTENUATION_DENOMINATOR: f32 = 1.0 / 65536.0;
