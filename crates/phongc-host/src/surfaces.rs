//! What a light can add to a surface, bounded from what the host knows of the surface: a
//! box holding it, a cone holding its normals, its largest coefficients and smallest
//! exponent. Lists are built for surfaces (a cluster's list is read only where a surface
//! lies in it), so a light's bound over a list's region can use N·L and the highlight,
//! not only its attenuation: a light 0.12 above a floor at distance d has N·L ≤ 0.12 / d,
//! and its highlight seen from above is far below 1 (Olsson et al. 2012 cluster by normal
//! direction for the same reason).
//!
//! Every bound here is an upper bound of the lighting equation's term (docs/language.md,
//! "The lighting equation") over every point P of the region, normal N of the cone and
//! viewer at the eye: the directions from the region to the light and to the eye lie in
//! cones around the directions to the region's centre (half-angle asin(r / distance), r
//! the region's half diagonal), and angles between cones are bounded by the triangle
//! inequality on the sphere.

use glam::DVec3;

/// A box in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The smallest corner.
    pub lo: [f64; 3],
    /// The largest corner.
    pub hi: [f64; 3],
}

impl Aabb {
    /// The smallest box holding `points`; `None` for no point.
    pub fn around(points: impl IntoIterator<Item = [f64; 3]>) -> Option<Aabb> {
        let mut points = points.into_iter();
        let first = DVec3::from(points.next()?);
        let (lo, hi) = points.fold((first, first), |(lo, hi), p| {
            (lo.min(DVec3::from(p)), hi.max(DVec3::from(p)))
        });
        Some(Aabb {
            lo: lo.to_array(),
            hi: hi.to_array(),
        })
    }

    /// The part of this box inside `other`, if they meet.
    pub fn intersection(&self, other: &Aabb) -> Option<Aabb> {
        let lo = DVec3::from(self.lo).max(DVec3::from(other.lo));
        let hi = DVec3::from(self.hi).min(DVec3::from(other.hi));
        (lo.cmple(hi).all()).then(|| Aabb {
            lo: lo.to_array(),
            hi: hi.to_array(),
        })
    }

    /// This box grown by `by` on every side.
    pub fn grown(&self, by: f64) -> Aabb {
        Aabb {
            lo: (DVec3::from(self.lo) - by).to_array(),
            hi: (DVec3::from(self.hi) + by).to_array(),
        }
    }

    fn centre(&self) -> DVec3 {
        (DVec3::from(self.lo) + DVec3::from(self.hi)) / 2.0
    }

    fn half_diagonal(&self) -> f64 {
        (DVec3::from(self.hi) - DVec3::from(self.lo)).length() / 2.0
    }

    /// The distance from `p` to the box (0 inside).
    pub fn distance(&self, p: DVec3) -> f64 {
        p.clamp(DVec3::from(self.lo), DVec3::from(self.hi))
            .distance(p)
    }

    /// The smallest `axis · P` over the box.
    fn min_along(&self, axis: DVec3) -> f64 {
        (0..3)
            .map(|i| {
                axis[i]
                    * if axis[i] >= 0.0 {
                        self.lo[i]
                    } else {
                        self.hi[i]
                    }
            })
            .sum()
    }
}

/// The directions a surface's normals take: within `spread` radians of the unit `axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalCone {
    /// The cone's unit axis.
    pub axis: [f64; 3],
    /// Its half-angle in radians; π/2 or more tells nothing usable.
    pub spread: f64,
}

impl NormalCone {
    /// Any direction: a two-sided surface, a normal or bump map, or normals all round.
    pub const ANY: NormalCone = NormalCone {
        axis: [0.0, 0.0, 1.0],
        spread: std::f64::consts::PI,
    };

    /// The cone holding `normals` (any length but zero), around their mean direction.
    /// Interpolating two normals of the cone stays in it while its spread is under π/2.
    pub fn of(normals: impl IntoIterator<Item = [f64; 3]>) -> NormalCone {
        let units: Vec<DVec3> = normals
            .into_iter()
            .map(DVec3::from)
            .filter_map(|n| n.try_normalize())
            .collect();
        let Some(axis) = units.iter().sum::<DVec3>().try_normalize() else {
            return NormalCone::ANY;
        };
        let spread = units
            .iter()
            .map(|n| n.dot(axis).clamp(-1.0, 1.0).acos())
            .fold(0.0, f64::max);
        NormalCone {
            axis: axis.to_array(),
            spread,
        }
    }

    fn is_useful(&self) -> bool {
        self.spread < std::f64::consts::FRAC_PI_2
    }
}

/// How a surface raises its highlight (its object's `specular` and `power`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Highlight {
    /// max(0, R·V)ⁿ, n computed exactly.
    Reflect(Power),
    /// max(0, N·H)ⁿ.
    Halfway(Power),
}

/// How xⁿ is computed (the object's `power`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Power {
    /// xⁿ.
    Exact,
    /// x to the nearest integer power, at least 1.
    Squaring,
    /// Schlick's x / (n − n·x + x).
    Schlick,
}

impl Power {
    /// The largest the power can be for a cosine of at most `x` (in [0, 1]) and an
    /// exponent of at least `n`: every form is increasing in x and, for x ≤ 1, does not
    /// grow with n.
    fn at_most(self, x: f64, n: f64) -> f64 {
        if n <= 0.0 {
            return 1.0;
        }
        let x = x.clamp(0.0, 1.0);
        match self {
            Power::Exact => x.powf(n),
            // The exponent is round(n) ≥ floor(n), and at least 1.
            Power::Squaring => x.powf(n.floor().max(1.0)),
            Power::Schlick => x / (n - n * x + x),
        }
    }
}

/// A surface the lists are built for: one object as a bound needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// A world-space box holding it.
    pub bounds: Aabb,
    /// Its normals in world space.
    pub normals: NormalCone,
    /// Its largest ka, kd and ks, per channel (a texture or the vertex colour, at most 1,
    /// times its constant is at most the constant).
    pub coefficients: [[f64; 3]; 3],
    /// Its smallest specular exponent (0 where a shininess map can make it 0).
    pub shininess: f64,
    /// How its highlight is computed.
    pub highlight: Highlight,
}

/// A light's colours, as a bound needs them: ambient, diffuse, specular (RGB).
pub type Colors = [[f64; 3]; 3];

/// A cone of directions from the points of `region` to `target`: its axis and the cosine
/// of its half-angle (the whole sphere where `target` is in the region).
struct DirectionCone {
    axis: DVec3,
    cos: f64,
}

impl DirectionCone {
    fn towards(target: DVec3, region: &Aabb) -> DirectionCone {
        let offset = target - region.centre();
        let distance = offset.length();
        let r = region.half_diagonal();
        if distance.is_nan() || distance <= r {
            return DirectionCone {
                axis: DVec3::Z,
                cos: -1.0,
            };
        }
        let sin = r / distance;
        DirectionCone {
            axis: offset / distance,
            cos: (1.0 - sin * sin).sqrt(),
        }
    }

    fn along(direction: DVec3) -> DirectionCone {
        DirectionCone {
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
fn angle(a: DVec3, b: DVec3) -> f64 {
    a.dot(b).clamp(-1.0, 1.0).acos()
}

/// cos(max(0, x)), and 0 past π/2: the largest cosine of an angle of at least x, where a
/// negative cosine counts as 0 (the equation saturates its dot products).
fn cos_at_least(x: f64) -> f64 {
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
pub fn unattenuated_bound(
    light: (Option<DVec3>, DVec3),
    colors: &Colors,
    surface: &Surface,
    region: &Aabb,
    eye: DVec3,
) -> f64 {
    let (position, to_light) = light;
    let l = match position {
        Some(p) => DirectionCone::towards(p, region),
        None => DirectionCone::along(to_light),
    };
    let v = DirectionCone::towards(eye, region);
    let cone = surface.normals;
    let (n_dot_l, n_dot_v) = if cone.is_useful() {
        let axis = DVec3::from(cone.axis);
        // From the cones: the angle between N and L is at least the axes' angle less the
        // two spreads.
        let mut a_dot_l = cos_at_least(angle(axis, l.axis) - l.angle());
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
            cos_at_least(toward_l - cone.spread),
            cos_at_least(angle(axis, v.axis) - v.angle() - cone.spread),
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
                    cos_at_least(
                        angle(l.axis, reflected) - l.angle() - v.angle() - 2.0 * cone.spread,
                    )
                } else {
                    1.0
                };
                power.at_most(cosine, surface.shininess)
            }
            Highlight::Halfway(power) => {
                // N·H = (N·L + N·V) / |L + V|, |L + V|² = 2 + 2 L·V.
                let widest =
                    (angle(l.axis, v.axis) + l.angle() + v.angle()).min(std::f64::consts::PI);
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

#[cfg(test)]
pub(crate) mod tests;
