//! The defined results for degenerate input (SPEC §2), and the constants they use.
//!
//! - A vector is *unusable* when its largest component magnitude is not in
//!   [[`MIN_COMPONENT`], [`MAX_COMPONENT`]] (this includes zero, subnormal-only, beyond 1e38
//!   and infinite components) or any component is NaN; normalising it gives the zero
//!   vector. NaN is caught by ordered comparisons of every component, never by `max`,
//!   whose result for a NaN operand SPIR-V leaves undefined. Usable vectors are scaled by
//!   their largest component before normalising, so neither 1e-30 nor 1e30 over- or
//!   underflows.
//! - An unusable normal makes every N·L zero: the surface gets emissive + ambient only.
//! - An unusable L (a point light at the surface point) or an L = −V (no halfway vector)
//!   gives zero for that dot product, so that light adds nothing there, except that n = 0
//!   still gives a highlight of 1 wherever N·L > 0.
//! - Dot products are clamped to [0, 1]; n = 0 gives 1 wherever N·L > 0 (never `pow(0, 0)`);
//!   `pow` is only evaluated for a strictly positive base.
//! - Point-light attenuation is 1 / max(c + l·d + q·d², [`MIN_ATTENUATION_DENOMINATOR`]),
//!   and 0 where that denominator is not in [0, 1e38] (NaN included).
//! - The result is clamped to [0, 1] per channel.

/// The smallest largest-component magnitude of a usable vector: f32's smallest normal
/// number, so a driver that flushes subnormals to zero and one that keeps them agree.
pub const MIN_COMPONENT: f32 = f32::MIN_POSITIVE;

/// The largest largest-component magnitude of a usable vector, and the largest usable
/// attenuation denominator. Not `f32::MAX`: naga prints that as a decimal slightly above
/// it, which tint rejects ("value cannot be represented as 'f32'"); 1e38 is far inside.
pub const MAX_COMPONENT: f32 = 1e38;

/// Attenuation denominators are raised to this, so attenuation is at most 65536.
pub const MIN_ATTENUATION_DENOMINATOR: f32 = 1.0 / 65536.0;
