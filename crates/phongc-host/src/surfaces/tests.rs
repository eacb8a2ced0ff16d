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

/// One random case of the bound's tests: a region (flat for every other case), a
/// surface over it with a normal cone, coefficients and a highlight, a light's colours,
/// an eye, and a light at a position (every seventh directional, along `to_light`).
struct Case {
    region: Aabb,
    axis: DVec3,
    spread: f64,
    surface: Surface,
    colors: Colors,
    eye: DVec3,
    position: Option<DVec3>,
    to_light: DVec3,
}

fn random_case(rng: &mut XorShift, case: usize) -> Case {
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
    let axis = if case.is_multiple_of(3) {
        DVec3::Y
    } else {
        rng.unit()
    };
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
        highlight: if case.is_multiple_of(2) {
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
    let directional = case.is_multiple_of(7);
    let light = centre + rng.unit() * rng.range(0.05, 20.0);
    let to_light = rng.unit();
    Case {
        region,
        axis,
        spread,
        surface,
        colors,
        eye,
        position: (!directional).then_some(light),
        to_light,
    }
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
        let Case {
            region,
            axis,
            spread,
            surface,
            colors,
            eye,
            position,
            to_light,
        } = random_case(&mut rng, case);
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

/// The bound as it was written first, with acos and cos (what `RegionView` computes with
/// the angle-sum identities): the oracle of
/// `the_angle_identities_give_the_bound_the_angles_gave`.
mod by_angles {
    use super::super::*;

    /// A cone of directions from the points of `region` to `target`: its axis and the cosine
    /// of its half-angle (the whole sphere where `target` is in the region).
    struct AcosCone {
        axis: DVec3,
        cos: f64,
    }

    impl AcosCone {
        fn towards(target: DVec3, region: &Aabb) -> AcosCone {
            let offset = target - region.centre();
            let distance = offset.length();
            let r = region.half_diagonal();
            if distance.is_nan() || distance <= r {
                return AcosCone {
                    axis: DVec3::Z,
                    cos: -1.0,
                };
            }
            let sin = r / distance;
            AcosCone {
                axis: offset / distance,
                cos: (1.0 - sin * sin).sqrt(),
            }
        }

        fn along(direction: DVec3) -> AcosCone {
            AcosCone {
                axis: direction,
                cos: 1.0,
            }
        }

        /// Its half-angle in radians.
        fn angle(&self) -> f64 {
            self.cos.clamp(-1.0, 1.0).acos()
        }
    }

    /// The angle between unit vectors `a` and `b`.
    fn acos_angle(a: DVec3, b: DVec3) -> f64 {
        a.dot(b).clamp(-1.0, 1.0).acos()
    }

    /// cos(max(0, x)), and 0 past π/2: the largest cosine of an angle of at least x, where a
    /// negative cosine counts as 0 (the equation saturates its dot products).
    fn acos_cos_at_least(x: f64) -> f64 {
        if x <= 0.0 {
            1.0
        } else if x >= std::f64::consts::FRAC_PI_2 {
            0.0
        } else {
            x.cos()
        }
    }

    /// The most a light at `position` (`None`: directional, along `to_light`) with `colors`
    /// adds to `surface` at any point of `region` (within the surface's bounds), before its
    /// attenuation and cone (each at most its value at the region's nearest point, and 1),
    /// seen from `eye`: the largest channel of ka·ambient + kd·diffuse·N·L + ks·specular·spec.
    pub(super) fn acos_bound(
        light: (Option<DVec3>, DVec3),
        colors: &Colors,
        surface: &Surface,
        region: &Aabb,
        eye: DVec3,
    ) -> f64 {
        let (position, to_light) = light;
        let l = match position {
            Some(p) => AcosCone::towards(p, region),
            None => AcosCone::along(to_light),
        };
        let v = AcosCone::towards(eye, region);
        let cone = surface.normals;
        let (n_dot_l, n_dot_v) = if cone.is_useful() {
            let axis = DVec3::from(cone.axis);
            // From the cones: the angle between N and L is at least the axes' angle less the
            // two spreads.
            let mut a_dot_l = acos_cos_at_least(acos_angle(axis, l.axis) - l.angle());
            if let Some(p) = position {
                // From the heights: axis·L = (axis·p − axis·P) / |p − P| ≤ h / d_min.
                let h = axis.dot(p) - region.min_along(axis);
                let d = region.distance(p);
                let by_height = if h <= 0.0 {
                    0.0
                } else if d > 0.0 {
                    (h / d).min(1.0)
                } else {
                    1.0
                };
                a_dot_l = a_dot_l.min(by_height);
            }
            let toward_l = if a_dot_l <= 0.0 {
                std::f64::consts::FRAC_PI_2
            } else {
                a_dot_l.acos()
            };
            (
                acos_cos_at_least(toward_l - cone.spread),
                acos_cos_at_least(acos_angle(axis, v.axis) - v.angle() - cone.spread),
            )
        } else {
            (1.0, 1.0)
        };
        // No highlight where N·L ≤ 0; otherwise the largest cosine the highlight can raise.
        let spec = if n_dot_l <= 0.0 {
            0.0
        } else {
            match surface.highlight {
                Highlight::Reflect(power) => {
                    let cosine = if cone.is_useful() {
                        // R·V = L·V', V' = V reflected about N: within the viewer's cone
                        // reflected about the axis, widened by twice the normals' spread.
                        let axis = DVec3::from(cone.axis);
                        let reflected = 2.0 * axis.dot(v.axis) * axis - v.axis;
                        acos_cos_at_least(
                            acos_angle(l.axis, reflected)
                                - l.angle()
                                - v.angle()
                                - 2.0 * cone.spread,
                        )
                    } else {
                        1.0
                    };
                    power.at_most(cosine, surface.shininess)
                }
                Highlight::Halfway(power) => {
                    // N·H = (N·L + N·V) / |L + V|, |L + V|² = 2 + 2 L·V.
                    let widest = (acos_angle(l.axis, v.axis) + l.angle() + v.angle())
                        .min(std::f64::consts::PI);
                    let sum2 = 2.0 + 2.0 * widest.cos();
                    let cosine = if sum2 > 1e-12 {
                        ((n_dot_l + n_dot_v) / sum2.sqrt()).min(1.0)
                    } else {
                        1.0
                    };
                    power.at_most(cosine, surface.shininess)
                }
            }
        };
        let [ka, kd, ks] = surface.coefficients;
        let [ambient, diffuse, specular] = colors;
        (0..3)
            .map(|c| {
                ka[c] * ambient[c].max(0.0)
                    + kd[c] * diffuse[c].max(0.0) * n_dot_l
                    + ks[c] * specular[c].max(0.0) * spec
            })
            .fold(0.0, f64::max)
    }
}

/// The bound computed with the angle-sum identities is the one acos and cos gave, to
/// rounding (a few ULPs of each of the half-dozen angles summed), on the same random
/// regions, normal cones, lights and eyes as the sampled test above, and degenerate ones.
#[test]
fn the_angle_identities_give_the_bound_the_angles_gave() {
    let mut rng = XorShift(0x0dd_ba11);
    let mut compared = 0;
    for case in 0..20_000 {
        let Case {
            region,
            surface,
            colors,
            mut eye,
            mut position,
            to_light,
            ..
        } = random_case(&mut rng, case);
        // And every so often the eye or the light inside the region: a cone of every
        // direction.
        let inside = DVec3::from(region.lo).lerp(DVec3::from(region.hi), 0.5);
        match case % 11 {
            3 => eye = inside,
            5 => position = position.map(|_| inside),
            _ => {}
        }
        let new = unattenuated_bound((position, to_light), &colors, &surface, &region, eye);
        let old = by_angles::acos_bound((position, to_light), &colors, &surface, &region, eye);
        assert!(
            (new - old).abs() <= 1e-9 * (1.0 + old),
            "case {case}: {new} by the identities, {old} by the angles"
        );
        compared += usize::from(old > 0.0);
    }
    assert!(compared > 10_000, "only {compared} bounds above 0");
}
