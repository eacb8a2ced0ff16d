//! The f32 accuracy the shaders can promise, composed from the WGSL and Vulkan accuracy
//! rules (`inverseSqrt` 2 ULP, division 2.5 ULP, `log2` 2⁻²¹ absolute near 1, `exp2`
//! 3 + 2|y| ULP, `pow` = `exp2(n · log2 x)`), and the helpers that round inputs to f32 so
//! that the GPU and the reference see the same numbers. Shared by the compute cross-check
//! and the stress tests.

use crate::XorShift;
use glam::DVec3;
use phongc::program::{LightSource, Material, Model, Object, Scene, SpecularForm, Viewer};
use phongc_reference::lighting::{Environment, SurfacePoint, direction, shade};

/// One ULP of 1: 2⁻²³.
pub const U: f64 = f32::EPSILON as f64;

/// A random unit vector.
pub fn unit(rng: &mut XorShift) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        if v.length() > 0.1 && v.length() <= 1.0 {
            return v.normalize();
        }
    }
}

pub fn f32_round(v: f64) -> f64 {
    f64::from(v as f32)
}

pub fn r3(v: [f64; 3]) -> [f64; 3] {
    v.map(f32_round)
}

pub fn rv(v: DVec3) -> DVec3 {
    DVec3::from(r3(v.to_array()))
}

/// The bound on |GPU − reference| per channel; see the module comment. The first-order
/// error terms are composed as below and doubled for the second-order terms left out.
pub fn bound(
    scene: &Scene,
    m: &Material,
    specular: SpecularForm,
    p: DVec3,
    normal: DVec3,
) -> DVec3 {
    let dir = 8.0 * U; // per component, after safe_normalize: division, inverseSqrt, dot, products
    let dot_error = 3.0 * dir + 4.0 * U; // a dot product of two such vectors
    let n = direction(normal);
    let v = direction(match scene.viewer {
        Viewer::Local => DVec3::from(scene.camera.eye) - p,
        Viewer::Infinite => DVec3::from(scene.camera.eye) - DVec3::from(scene.camera.target),
    });
    let kd = DVec3::from(m.diffuse.factor());
    let ks = DVec3::from(m.specular.factor());
    let shininess = m.shininess;
    let constant = DVec3::from(m.emissive.factor()) + DVec3::splat(0.2) * 0.2;
    let mut total = constant * 4.0 * U;
    let ka = DVec3::from(m.ambient.factor());
    for light in &scene.lights {
        let (l, attenuation, spot) = match light.source {
            LightSource::Directional { direction: d } => (direction(-DVec3::from(d)), 1.0, None),
            LightSource::Point {
                position,
                attenuation: [c, lin, q],
                spot,
            } => {
                let to = DVec3::from(position) - p;
                let d = to.length();
                (
                    direction(to),
                    1.0 / (c + lin * d + q * d * d).max(1.0 / 65536.0),
                    spot,
                )
            }
        };
        // The spot factor and its error: −L·D is a dot of two directions, carried through
        // x^e like the highlight; within that error of the cutoff either side of the edge
        // may be taken, so the whole factor.
        let (cone, dcone) = match spot {
            None => (1.0, 0.0),
            Some(spot) => {
                let x = -l.dot(direction(DVec3::from(spot.direction)));
                let cutoff = spot.cutoff_degrees.to_radians().cos();
                let e = spot.exponent;
                let factor = |x: f64| {
                    if x < cutoff {
                        0.0
                    } else if e == 0.0 {
                        1.0
                    } else {
                        x.max(0.0).powf(e)
                    }
                };
                let value = factor(x);
                let smooth = |x: f64| {
                    if e == 0.0 {
                        1.0
                    } else {
                        x.clamp(0.0, 1.0).powf(e)
                    }
                };
                let mut error = (smooth(x + dot_error) - smooth(x))
                    .abs()
                    .max((smooth(x) - smooth(x - dot_error)).abs())
                    + value * (std::f64::consts::LN_2 * e * 2f64.powi(-21) + 3.0 * U);
                if (x - cutoff).abs() <= dot_error + 2.0 * U {
                    error = error.max(smooth(x + dot_error));
                }
                (value, error)
            }
        };
        let raw = n.dot(l);
        let n_dot_l = raw.clamp(0.0, 1.0);
        let (x, dx) = match specular {
            SpecularForm::Reflect => {
                let r = 2.0 * raw * n - l;
                let dr = 2.0 * (dot_error + dir) + dir;
                (r.dot(v).clamp(0.0, 1.0), 3.0 * (dr + dir) + 4.0 * U)
            }
            SpecularForm::Halfway => {
                let s = l + v;
                let len = s.length();
                // L + V cancels near L = −V: H's error grows as 1 / |L + V|.
                let dh = if len > 0.0 {
                    2.0 * dir * 3f64.sqrt() / len + dir
                } else {
                    1.0
                };
                (
                    n.dot(direction(s)).clamp(0.0, 1.0),
                    (3.0 * (dir + dh) + 4.0 * U).min(1.0),
                )
            }
        };
        let power = |x: f64| {
            if shininess == 0.0 {
                1.0
            } else {
                x.clamp(0.0, 1.0).powf(shininess)
            }
        };
        let h = if n_dot_l <= 0.0 {
            0.0
        } else if shininess == 0.0 {
            1.0
        } else if x > 0.0 {
            x.powf(shininess)
        } else {
            0.0
        };
        let mut dh = if shininess == 0.0 {
            0.0
        } else {
            // The error in x, carried through xⁿ exactly, then pow's own error.
            let input = (power(x + dx) - power(x))
                .abs()
                .max((power(x) - power(x - dx)).abs());
            let log_term = if x > 0.0 {
                shininess * x.log2().abs()
            } else {
                0.0
            };
            input
                + h * (std::f64::consts::LN_2 * shininess * 2f64.powi(-21) + 3.0 * U)
                + 2.0 * U * h * log_term
        };
        // Within its error of 0, N·L may be taken as lit or not: the whole highlight.
        if n_dot_l <= dot_error {
            dh = dh.max(power(x + dx));
        }
        let colors = light.colors;
        let (ambient_l, diffuse_l, specular_l) = (
            DVec3::from(colors.ambient),
            DVec3::from(colors.diffuse),
            DVec3::from(colors.specular),
        );
        let reflected = ka * ambient_l + kd * diffuse_l * n_dot_l + ks * specular_l * h;
        let error = kd * diffuse_l * dot_error + ks * specular_l * dh;
        total += attenuation * (cone * error + dcone * reflected + cone * reflected * 12.0 * U);
    }
    2.0 * total + DVec3::splat(2.0 * U)
}

/// The compute runner's input for `points` (position, normal): white vertex colour, UV 0,
/// each field padded to four f32s.
pub fn sample_floats(points: impl IntoIterator<Item = (DVec3, DVec3)>) -> Vec<f32> {
    coloured_sample_floats(points.into_iter().map(|(p, n)| [p, n, DVec3::ONE]))
}

/// The compute runner's input for samples of (position, normal, vertex colour): UV 0,
/// each field padded to four f32s.
pub fn coloured_sample_floats(samples: impl IntoIterator<Item = [DVec3; 3]>) -> Vec<f32> {
    let mut floats = Vec::new();
    for [p, n, colour] in samples {
        for v in [p, n, colour, DVec3::ZERO] {
            floats.extend([v.x as f32, v.y as f32, v.z as f32, 0.0]);
        }
    }
    floats
}

/// The reference's I for `object` at (p, n), per pixel as the compute entry point
/// evaluates it.
pub fn reference_at(object: &Object, env: &Environment<'_>, p: DVec3, n: DVec3) -> DVec3 {
    let point = SurfacePoint {
        position: p,
        normal: n,
        vertex_color: DVec3::ONE,
        uv: glam::DVec2::ZERO,
        footprint: None,
    };
    shade(
        &object.material,
        Model::Phong,
        object.specular,
        object.power,
        env,
        &point,
    )
}
