use super::*;

/// A small deterministic generator, so that failures reproduce.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            if let Some(u) = v.try_normalize().filter(|_| v.length() <= 1.0) {
                return u;
            }
        }
    }

    /// A unit vector within `spread` (under π) of the unit `axis`: turned from it by up
    /// to `spread`, towards a random perpendicular.
    fn within(&mut self, axis: DVec3, spread: f64) -> DVec3 {
        let side = axis.any_orthonormal_pair();
        let around = self.range(0.0, std::f64::consts::TAU);
        let perpendicular = side.0 * around.cos() + side.1 * around.sin();
        // A third on the cone's edge, where the bounds are tightest.
        let turn = if self.next() < 1.0 / 3.0 {
            spread
        } else {
            spread * self.next().sqrt()
        };
        (axis * turn.cos() + perpendicular * turn.sin()).normalize()
    }
}

/// The equation's term (docs/language.md) before attenuation and cone, per channel's
/// largest, for one point, normal, light direction and viewer direction.
pub(crate) fn term(surface: &Surface, colors: &Colors, n: DVec3, l: DVec3, v: DVec3) -> f64 {
    let raw = n.dot(l);
    let n_dot_l = raw.clamp(0.0, 1.0);
    let cosine = match surface.highlight {
        Highlight::Reflect(_) => (2.0 * raw * n - l).dot(v),
        Highlight::Halfway(_) => n.dot((l + v).normalize_or_zero()),
    }
    .clamp(0.0, 1.0);
    let power = match surface.highlight {
        Highlight::Reflect(p) | Highlight::Halfway(p) => p,
    };
    let nn = surface.shininess;
    let spec = if n_dot_l <= 0.0 {
        0.0
    } else if nn == 0.0 {
        1.0
    } else {
        match power {
            Power::Exact => cosine.powf(nn),
            Power::Squaring => cosine.powi(nn.round_ties_even().max(1.0) as i32),
            Power::Schlick => cosine / (nn - nn * cosine + cosine),
        }
    };
    let [ka, kd, ks] = surface.coefficients;
    (0..3)
        .map(|c| {
            ka[c] * colors[0][c] + kd[c] * colors[1][c] * n_dot_l + ks[c] * colors[2][c] * spec
        })
        .fold(0.0, f64::max)
}

/// At random points of random regions, with random normals of the cone, random lights and
/// eyes, every form of the highlight and exponents from 0 to 128: the term is never above
/// the bound, and the bound is not always 1 (it uses what it knows).
#[test]
fn the_bound_holds_at_every_sampled_point_normal_and_light() {
    let mut rng = XorShift(0x1234_5678_9abc_def1);
    let mut tighter = 0;
    let cases = 6000;
    for case in 0..cases {
        let centre = DVec3::new(
            rng.range(-5.0, 5.0),
            rng.range(-1.0, 1.0),
            rng.range(-5.0, 5.0),
        );
        let half = DVec3::new(
            rng.range(0.0, 2.0),
            rng.range(0.0, 0.3) * (case % 2) as f64,
            rng.range(0.0, 2.0),
        );
        let region = Aabb {
            lo: (centre - half).to_array(),
            hi: (centre + half).to_array(),
        };
        let axis = if case % 3 == 0 { DVec3::Y } else { rng.unit() };
        let spread = [0.0, 0.2, 0.8, 1.4, 3.2][case % 5];
        let power = [Power::Exact, Power::Squaring, Power::Schlick][case % 3];
        let surface = Surface {
            bounds: region,
            normals: NormalCone {
                axis: axis.to_array(),
                spread,
            },
            coefficients: [
                [rng.next(), rng.next(), rng.next()],
                [rng.next(), rng.next(), rng.next()],
                [rng.next(), rng.next(), rng.next()],
            ],
            shininess: [0.0, 0.4, 1.0, 8.0, 32.0, 128.0][case % 6],
            highlight: if case % 2 == 0 {
                Highlight::Reflect(power)
            } else {
                Highlight::Halfway(power)
            },
        };
        let colors = [
            [rng.next() * 0.2, 0.0, rng.next() * 0.2],
            [rng.next(), rng.next(), rng.next()],
            [rng.next(), rng.next(), rng.next()],
        ];
        let eye = centre + rng.unit() * rng.range(0.5, 30.0);
        let directional = case % 7 == 0;
        let light = centre + rng.unit() * rng.range(0.05, 20.0);
        let to_light = rng.unit();
        let position = (!directional).then_some(light);
        let bound = unattenuated_bound((position, to_light), &colors, &surface, &region, eye);
        tighter += usize::from(bound < 0.999 * term_ceiling(&surface, &colors));
        for sample in 0..60 {
            // A third at the region's corners, where distances and angles are extreme.
            let corner = |rng: &mut XorShift, i: usize| {
                if sample % 3 == 0 {
                    if rng.next() < 0.5 {
                        region.lo[i]
                    } else {
                        region.hi[i]
                    }
                } else {
                    rng.range(region.lo[i], region.hi[i])
                }
            };
            let p = DVec3::new(
                corner(&mut rng, 0),
                corner(&mut rng, 1),
                corner(&mut rng, 2),
            );
            let n = if spread >= std::f64::consts::PI {
                rng.unit()
            } else {
                rng.within(axis, spread)
            };
            let l = match position {
                Some(at) => match (at - p).try_normalize() {
                    Some(l) => l,
                    None => continue,
                },
                None => to_light,
            };
            let Some(v) = (eye - p).try_normalize() else {
                continue;
            };
            let t = term(&surface, &colors, n, l, v);
            assert!(
                t <= bound * (1.0 + 1e-9) + 1e-12,
                "case {case}: the term is {t} at P {p}, N {n}, above the bound {bound}"
            );
        }
    }
    assert!(
        tighter > cases / 3,
        "the bound used the geometry in only {tighter} of {cases} cases"
    );
}

/// The bound with nothing known: every dot product 1.
fn term_ceiling(surface: &Surface, colors: &Colors) -> f64 {
    let [ka, kd, ks] = surface.coefficients;
    (0..3)
        .map(|c| ka[c] * colors[0][c] + kd[c] * colors[1][c] + ks[c] * colors[2][c])
        .fold(0.0, f64::max)
}

/// The floor of the example: a light 0.12 above a flat floor, 2 away, adds under
/// a tenth of what its colours could (N·L ≤ 0.06), and nothing to a floor it is under.
#[test]
fn a_light_just_above_a_floor_adds_little_to_it_and_nothing_from_below() {
    let floor = Aabb {
        lo: [1.9, 0.0, -0.1],
        hi: [2.1, 0.0, 0.1],
    };
    let surface = Surface {
        bounds: floor,
        normals: NormalCone {
            axis: [0.0, 1.0, 0.0],
            spread: 0.0,
        },
        coefficients: [[0.0; 3], [0.55; 3], [0.0; 3]],
        shininess: 32.0,
        highlight: Highlight::Reflect(Power::Exact),
    };
    let colors = [[0.0; 3], [1.0; 3], [1.0; 3]];
    let eye = DVec3::new(0.0, 12.0, 24.0);
    let above = unattenuated_bound(
        (Some(DVec3::new(0.0, 0.12, 0.0)), DVec3::Y),
        &colors,
        &surface,
        &floor,
        eye,
    );
    assert!(above <= 0.55 * 0.12 / 1.9 + 1e-12, "{above}");
    let below = unattenuated_bound(
        (Some(DVec3::new(0.0, -0.5, 0.0)), DVec3::Y),
        &colors,
        &surface,
        &floor,
        eye,
    );
    assert_eq!(below, 0.0);
}
