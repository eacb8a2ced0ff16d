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

/// An angle in [0, π] as its cosine and sine (the sine never negative): the bounds below
/// add and subtract angles with the angle-sum identities, where acos and cos per light
/// and region were most of the host's time.
#[derive(Clone, Copy, Debug)]
struct Angle {
    cos: f64,
    sin: f64,
}

impl Angle {
    const ZERO: Angle = Angle { cos: 1.0, sin: 0.0 };
    const RIGHT: Angle = Angle { cos: 0.0, sin: 1.0 };
    const STRAIGHT: Angle = Angle {
        cos: -1.0,
        sin: 0.0,
    };

    /// The angle whose cosine is `cos` (clamped to [−1, 1]; NaN gives 0: between N and L,
    /// or R and V, the angle that bounds nothing away).
    fn of_cos(cos: f64) -> Angle {
        if cos.is_nan() {
            return Angle::ZERO;
        }
        let cos = cos.clamp(-1.0, 1.0);
        Angle {
            cos,
            sin: (1.0 - cos * cos).max(0.0).sqrt(),
        }
    }

    /// The angle between unit vectors `a` and `b`.
    fn between(a: DVec3, b: DVec3) -> Angle {
        Angle::of_cos(a.dot(b))
    }

    /// An angle of `radians`, clamped to [0, π].
    fn of_radians(radians: f64) -> Angle {
        let radians = radians.clamp(0.0, std::f64::consts::PI);
        Angle {
            cos: radians.cos(),
            sin: radians.sin().max(0.0),
        }
    }

    /// self − other where it is positive; `None` where it is not (self ≤ other).
    fn less(self, other: Angle) -> Option<Angle> {
        if self.cos >= other.cos {
            return None;
        }
        Some(Angle {
            cos: self.cos * other.cos + self.sin * other.sin,
            sin: (self.sin * other.cos - self.cos * other.sin).max(0.0),
        })
    }

    /// self + other, at most π.
    fn plus(self, other: Angle) -> Angle {
        // a + b ≥ π exactly where cos b ≤ cos(π − a) = −cos a.
        if self.cos + other.cos <= 0.0 {
            return Angle::STRAIGHT;
        }
        Angle {
            cos: self.cos * other.cos - self.sin * other.sin,
            sin: (self.sin * other.cos + self.cos * other.sin).max(0.0),
        }
    }
}

/// cos(max(0, x)), and 0 past π/2, of x = the difference `d` (`None`: not positive): the
/// largest cosine of an angle of at least x, where a negative cosine counts as 0 (the
/// equation saturates its dot products).
fn cos_at_least(d: Option<Angle>) -> f64 {
    d.map_or(1.0, |d| d.cos.max(0.0))
}

/// The half-angle of the cone of directions from the points of `region` (its centre
/// and half diagonal) to `target`, and the cone's axis: asin(r / distance), the whole
/// sphere where `target` is in the region.
fn cone_towards(target: DVec3, (centre, r): (DVec3, f64)) -> (DVec3, Angle) {
    let offset = target - centre;
    let distance = offset.length();
    if distance.is_nan() || distance <= r {
        return (DVec3::Z, Angle::STRAIGHT);
    }
    let sin = r / distance;
    (
        offset / distance,
        Angle {
            cos: (1.0 - sin * sin).sqrt(),
            sin,
        },
    )
}

/// A surface over one region seen from one eye: what every light's bound there shares,
/// computed once for all of them.
#[derive(Clone, Copy, Debug)]
pub struct RegionView<'s> {
    surface: &'s Surface,
    centre: DVec3,
    radius: f64,
    /// Whether the normal cone tells anything (its spread under π/2).
    useful: bool,
    axis: DVec3,
    spread: Angle,
    twice_spread: Angle,
    /// The directions to the eye: their axis and half-angle.
    v_axis: DVec3,
    v_half: Angle,
    n_dot_v: f64,
    /// The viewer's axis reflected about the normal cone's.
    reflected: DVec3,
    /// The smallest axis · P over the region.
    lowest: f64,
}

impl<'s> RegionView<'s> {
    /// `surface` at the points of `region` (within its bounds) seen from `eye`.
    pub fn new(surface: &'s Surface, region: &Aabb, eye: DVec3) -> Self {
        let (centre, radius) = (region.centre(), region.half_diagonal());
        let (v_axis, v_half) = cone_towards(eye, (centre, radius));
        let cone = surface.normals;
        let axis = DVec3::from(cone.axis);
        let spread = Angle::of_radians(cone.spread);
        let twice_spread = Angle::of_radians(2.0 * cone.spread);
        let useful = cone.is_useful();
        let n_dot_v = if useful {
            cos_at_least(
                Angle::between(axis, v_axis)
                    .less(v_half)
                    .and_then(|d| d.less(spread)),
            )
        } else {
            1.0
        };
        RegionView {
            surface,
            centre,
            radius,
            useful,
            axis,
            spread,
            twice_spread,
            v_axis,
            v_half,
            n_dot_v,
            reflected: 2.0 * axis.dot(v_axis) * axis - v_axis,
            lowest: region.min_along(axis),
        }
    }

    /// [`unattenuated_bound`] of a light at `position` (`None`: directional, along
    /// `to_light`) with `colors`, `distance` its distance to the region (unused for a
    /// directional light).
    pub fn bound(
        &self,
        (position, to_light): (Option<DVec3>, DVec3),
        colors: &Colors,
        distance: f64,
    ) -> f64 {
        let surface = self.surface;
        let (l_axis, l_half) = match position {
            Some(p) => cone_towards(p, (self.centre, self.radius)),
            None => (to_light, Angle::ZERO),
        };
        let n_dot_l = if self.useful {
            // From the cones: the angle between N and L is at least the axes' angle less
            // the two spreads.
            let mut a_dot_l = cos_at_least(Angle::between(self.axis, l_axis).less(l_half));
            if let Some(p) = position {
                // From the heights: axis·L = (axis·p − axis·P) / |p − P| ≤ h / d_min.
                let h = self.axis.dot(p) - self.lowest;
                let by_height = if h <= 0.0 {
                    0.0
                } else if distance > 0.0 {
                    (h / distance).min(1.0)
                } else {
                    1.0
                };
                a_dot_l = a_dot_l.min(by_height);
            }
            let toward_l = if a_dot_l <= 0.0 {
                Angle::RIGHT
            } else {
                Angle::of_cos(a_dot_l)
            };
            cos_at_least(toward_l.less(self.spread))
        } else {
            1.0
        };
        // No highlight where N·L ≤ 0; otherwise the largest cosine the highlight can raise.
        let spec = if n_dot_l <= 0.0 {
            0.0
        } else {
            match surface.highlight {
                Highlight::Reflect(power) => {
                    let cosine = if self.useful {
                        // R·V = L·V', V' = V reflected about N: within the viewer's cone
                        // reflected about the axis, widened by twice the normals' spread.
                        cos_at_least(
                            Angle::between(l_axis, self.reflected)
                                .less(l_half)
                                .and_then(|d| d.less(self.v_half))
                                .and_then(|d| d.less(self.twice_spread)),
                        )
                    } else {
                        1.0
                    };
                    power.at_most(cosine, surface.shininess)
                }
                Highlight::Halfway(power) => {
                    // N·H = (N·L + N·V) / |L + V|, |L + V|² = 2 + 2 L·V.
                    // The widest angle between L and V (π where it is not a number).
                    let l_dot_v = l_axis.dot(self.v_axis);
                    let between = if l_dot_v.is_nan() {
                        Angle::STRAIGHT
                    } else {
                        Angle::of_cos(l_dot_v)
                    };
                    let widest = between.plus(l_half).plus(self.v_half);
                    let sum2 = 2.0 + 2.0 * widest.cos;
                    let cosine = if sum2 > 1e-12 {
                        ((n_dot_l + self.n_dot_v) / sum2.sqrt()).min(1.0)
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
    let distance = light.0.map_or(0.0, |p| region.distance(p));
    RegionView::new(surface, region, eye).bound(light, colors, distance)
}

#[cfg(test)]
pub(crate) mod tests;
