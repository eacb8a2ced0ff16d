//! The per-frame constants a host computes (`phongc_host::frame`, where they live so
//! that an engine takes them without the compiler), and the cone of a checked light.

pub use phongc_host::frame::{
    MAX_LENGTH_SQUARED, MIN_LENGTH_SQUARED, halfway, spot_axis, to_light, unit_or_zero,
    view_direction,
};

/// `(cos(cutoff), exponent)` of a checked light's cone as the shaders take them
/// ([`phongc_host::frame::spot_cone`]).
pub fn spot_cone(spot: Option<&phongc_check::Spot>) -> (f64, f64) {
    phongc_host::frame::spot_cone(spot.map(|s| (s.cutoff_degrees, s.exponent)))
}
