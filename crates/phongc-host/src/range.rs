//! Where a light falls under half an 8-bit level: a natural `range` to window an
//! attenuated light with, since the window then changes the image only where the light
//! adds less than that.

use crate::HALF_LEVEL;

/// The distance beyond which a light with `attenuation` = (c, l, q) adds less than
/// [`HALF_LEVEL`]; `None` where it never does (l = q = 0: unattenuated, it reaches
/// everywhere).
///
/// `brightest` bounds what the light adds before attenuation: the largest channel of its
/// ambient, diffuse and specular colours summed. For material coefficients in [0, 1],
/// N·L, the highlight and the spot factor in [0, 1], the light's whole term is at most
/// `brightest / (c + l·d + q·d²)`, so past the returned distance it is below half a
/// level. A coefficient above 1 scales what is left out by as much.
pub fn range(attenuation: [f64; 3], brightest: f64) -> Option<f64> {
    let [c, l, q] = attenuation;
    if l <= 0.0 && q <= 0.0 {
        return None;
    }
    // brightest / (c + l·d + q·d²) < HALF_LEVEL ⇔ q·d² + l·d + (c − brightest / HALF_LEVEL) > 0.
    let k = c - brightest.max(0.0) / HALF_LEVEL;
    if k >= 0.0 {
        return Some(0.0);
    }
    let d = if q > 0.0 {
        // The positive root, in the form that does not cancel for small q.
        (-2.0 * k) / (l + (l * l - 4.0 * q * k).sqrt())
    } else {
        -k / l
    };
    Some(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brightness(attenuation: [f64; 3], brightest: f64, d: f64) -> f64 {
        brightest / (attenuation[0] + attenuation[1] * d + attenuation[2] * d * d)
    }

    #[test]
    fn at_the_range_a_light_adds_half_a_level_and_less_beyond() {
        for attenuation in [
            [1.0, 0.0, 1.0],
            [1.0, 0.1, 0.0],
            [0.5, 0.2, 0.05],
            [0.0, 0.0, 1e-6],
        ] {
            for brightest in [0.01, 1.0, 3.0, 100.0] {
                let r = range(attenuation, brightest).unwrap();
                let at = brightness(attenuation, brightest, r);
                assert!(
                    (at - HALF_LEVEL).abs() < 1e-12 || r == 0.0,
                    "{attenuation:?} {brightest}: {at}"
                );
                assert!(brightness(attenuation, brightest, r * 1.0001 + 1e-9) < HALF_LEVEL);
            }
        }
    }

    #[test]
    fn an_unattenuated_light_reaches_everywhere_and_a_dim_one_nowhere() {
        assert_eq!(range([1.0, 0.0, 0.0], 1.0), None);
        // Already below half a level at the light itself.
        assert_eq!(range([1000.0, 0.0, 1.0], 1.0), Some(0.0));
        // Quadratic: 1 / (1 + d²) = 1/510 at d = √509.
        assert!((range([1.0, 0.0, 1.0], 1.0).unwrap() - 509f64.sqrt()).abs() < 1e-9);
    }
}
