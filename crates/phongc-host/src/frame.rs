//! The per-frame constants a host computes once per frame instead of the shader per pixel
//! (the lecture's Phong-Blinn slide): a directional light's L, an infinite viewer's V, and
//! for both together the halfway vector H. They follow the generated code's rules for
//! degenerate input: a vector with no usable direction gives zero.

/// The smallest |v|² of a usable vector: f32's smallest normal number, so a driver that
/// flushes subnormals to zero and one that keeps them agree. The generated shaders'
/// guards (`phongc_lower::guards`) and the host share it.
pub const MIN_LENGTH_SQUARED: f32 = f32::MIN_POSITIVE;
/// The largest |v|² of a usable vector.
pub const MAX_LENGTH_SQUARED: f32 = 1e38;

const SMALLEST_SQUARED: f64 = MIN_LENGTH_SQUARED as f64;
const LARGEST_SQUARED: f64 = MAX_LENGTH_SQUARED as f64;

/// `v` at unit length, or zero when it has no usable direction (|v|² outside
/// [2⁻¹²⁶, 1e38], or NaN).
pub fn unit_or_zero(v: [f64; 3]) -> [f64; 3] {
    let length2: f64 = v.iter().map(|c| c * c).sum();
    // `contains` is false for NaN.
    if !(SMALLEST_SQUARED..=LARGEST_SQUARED).contains(&length2) {
        return [0.0; 3];
    }
    let length = length2.sqrt();
    v.map(|c| c / length)
}

/// L of a directional light shining along `direction`: `−normalize(direction)`.
pub fn to_light(direction: [f64; 3]) -> [f64; 3] {
    unit_or_zero(direction.map(|c| -c))
}

/// V of an infinite viewer: `normalize(eye − target)`.
pub fn view_direction(eye: [f64; 3], target: [f64; 3]) -> [f64; 3] {
    unit_or_zero([eye[0] - target[0], eye[1] - target[1], eye[2] - target[2]])
}

/// H = normalize(L + V); zero where L = −V.
pub fn halfway(to_light: [f64; 3], view_direction: [f64; 3]) -> [f64; 3] {
    unit_or_zero([0, 1, 2].map(|i| to_light[i] + view_direction[i]))
}

/// D of a spot light whose cone points along `direction`: `normalize(direction)`.
pub fn spot_axis(direction: [f64; 3]) -> [f64; 3] {
    unit_or_zero(direction)
}

/// A value below every cosine: a cone that holds every direction.
pub const BELOW_EVERY_COSINE: f64 = -2.0;

/// `(cos(cutoff), exponent)` of a light's cone as the shaders take them, from the cone's
/// `(cutoff in degrees, exponent)`. A light without a cone (`None`, GL's cutoff of 180:
/// the spot factor is 1 everywhere) gets a cosine below every cosine with exponent 0,
/// whose factor is 1.
pub fn spot_cone(cone: Option<(f64, f64)>) -> (f64, f64) {
    match cone {
        None => (BELOW_EVERY_COSINE, 0.0),
        Some((cutoff_degrees, exponent)) => (cutoff_degrees.to_radians().cos(), exponent),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_constants_follow_the_degenerate_rules() {
        assert_eq!(to_light([0.0, 0.0, -2.0]), [0.0, 0.0, 1.0]);
        assert_eq!(halfway([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]), [0.0; 3]);
        assert_eq!(unit_or_zero([f64::NAN, 0.0, 1.0]), [0.0; 3]);
        assert_eq!(unit_or_zero([1e-40, 0.0, 0.0]), [0.0; 3]);
        // Usable: |v| ≥ 1.1e-19 and ≤ 1e19.
        assert_eq!(unit_or_zero([0.0, 2e-19, 0.0]), [0.0, 1.0, 0.0]);
        assert_eq!(unit_or_zero([0.0, 1e-20, 0.0]), [0.0; 3]);
        assert_eq!(unit_or_zero([0.0, 0.0, 9e18]), [0.0, 0.0, 1.0]);
        assert_eq!(unit_or_zero([0.0, 0.0, 2e19]), [0.0; 3]);
        let h = halfway([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert!((h[0] - h[1]).abs() < 1e-15 && (h[0] * h[0] * 2.0 - 1.0).abs() < 1e-15);
    }
}
