//! How far a light reaches: past its range it adds less than half an 8-bit level to any
//! pixel, so a shader may skip it there (SPEC §8).

/// Half an 8-bit level of the [0, 1] output: what a light may leave out of a pixel.
pub const HALF_LEVEL: f64 = 0.5 / 255.0;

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

/// The range a light gets where none is given, in a scene of `lights` lights: where it
/// adds less than half a level divided among them ([`range`] with `brightest` times
/// `lights`). However many lights a point is beyond, together they add less than half a
/// level (SPEC §8); a light's own half level, as [`range`] alone gives, would not bound
/// the sum: a thousand lights just past their ranges would leave out hundreds of levels.
pub fn default_range(attenuation: [f64; 3], brightest: f64, lights: usize) -> Option<f64> {
    range(attenuation, brightest * lights.max(1) as f64)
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
    fn default_ranges_leave_out_half_a_level_among_all_the_lights() {
        let (attenuation, brightest) = ([1.0, 0.0, 4.0], 2.0);
        for lights in [1, 9, 1000] {
            let r = default_range(attenuation, brightest, lights).unwrap();
            let each = brightness(attenuation, brightest, r);
            assert!(
                (each * lights as f64 - HALF_LEVEL).abs() < 1e-12,
                "{lights}: {each}"
            );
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
