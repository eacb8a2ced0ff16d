//! Normals for OBJ corners that have no `vn`: angle-weighted sums per position (and
//! smoothing group), or the face's own normal where smoothing is off.

use crate::triangulate::{P3, cross, dot, sub};

/// The unit normal of triangle a, b, c and its three corner angles (radians); `None` for
/// a triangle with no area, which has no normal to contribute.
pub(crate) fn weighted_corners(a: P3, b: P3, c: P3) -> Option<(P3, [f64; 3])> {
    let n = cross(sub(b, a), sub(c, a));
    let length = dot(n, n).sqrt();
    if !(length > 0.0 && length.is_finite()) {
        return None;
    }
    let angle = |p: P3, q: P3, r: P3| {
        let (u, v) = (sub(q, p), sub(r, p));
        let s = dot(cross(u, v), cross(u, v)).sqrt();
        s.atan2(dot(u, v))
    };
    Some((
        n.map(|x| x / length),
        [angle(a, b, c), angle(b, c, a), angle(c, a, b)],
    ))
}

/// `v` scaled to unit length; zero where it has no usable direction (an isolated or fully
/// degenerate position): the host's rule, which the shaders' guards share.
pub(crate) use phongc_host::frame::unit_or_zero;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_angles_sum_to_pi_and_the_normal_follows_the_winding() {
        let (n, angles) =
            weighted_corners([0., 0., 0.], [1., 0., 0.], [0., 2., 0.]).expect("has area");
        assert_eq!(n, [0.0, 0.0, 1.0]);
        assert!((angles.iter().sum::<f64>() - std::f64::consts::PI).abs() < 1e-12);
        assert!((angles[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(weighted_corners([0.; 3], [1., 1., 1.], [2., 2., 2.]).is_none());
    }
}
