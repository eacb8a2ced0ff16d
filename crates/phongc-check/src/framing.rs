//! Whether the camera sees an object at all. A model in its own units (a Cornell box
//! 556 wide, an asset in millimetres) framed by a camera far enough to hold it lies past
//! the default far plane of 100, and draws nothing: an empty image, and no word why. A
//! W0004 says which plane hides it and what would show it.
//!
//! The test is conservative: an object is unseen only when a sphere around all of it lies
//! wholly beyond the far plane, before the near plane, or above or below the vertical
//! field of view. The left and right planes depend on the image's aspect, which a render
//! chooses later, so they are not tested.

use crate::bounds::{cross, dot, sub};
use crate::program::{Camera, Mesh, Object, Transform, Vec3};
use crate::report::round;
use phongc_front::{Code, Diagnostic, Span};
use std::ops::Range;

/// A W0004 for each object that `camera` does not see: each is its name, the span of
/// its name, and the range of `objects` it was checked into (one, or an MTL model's
/// `usemtl` parts, taken together).
pub(crate) fn unseen_objects(
    camera: &Camera,
    objects: &[Object],
    named: &[((String, Span), Range<usize>)],
    diagnostics: &mut Vec<Diagnostic>,
) {
    for ((name, span), parts) in named {
        let parts = objects.get(parts.clone()).unwrap_or_default();
        let Some(sphere) = parts.iter().map(world_sphere).reduce(Sphere::union) else {
            continue;
        };
        if let Some((why, help)) = hidden(camera, sphere) {
            diagnostics.push(
                Diagnostic::new(
                    Code::Suspicious,
                    format!("object `{name}` is not in the camera's view: {why}"),
                    *span,
                    "nothing of this object is drawn",
                )
                .with_help(help),
            );
        }
    }
}

/// A sphere that holds a set of points.
#[derive(Clone, Copy, Debug)]
struct Sphere {
    centre: Vec3,
    radius: f64,
}

impl Sphere {
    /// A sphere holding both.
    fn union(self, other: Sphere) -> Sphere {
        let d = sub(other.centre, self.centre);
        let distance = dot(d, d).sqrt();
        if distance + other.radius <= self.radius {
            return self;
        }
        if distance + self.radius <= other.radius {
            return other;
        }
        let radius = 0.5 * (distance + self.radius + other.radius);
        let t = (radius - self.radius) / distance;
        Sphere {
            centre: [0, 1, 2].map(|i| self.centre[i] + t * d[i]),
            radius,
        }
    }
}

/// The object's mesh in object space: the sphere around its bounding box.
fn mesh_sphere(mesh: &Mesh) -> Sphere {
    let around = |radius| Sphere {
        centre: [0.0; 3],
        radius,
    };
    match mesh {
        Mesh::Sphere { .. } => around(1.0),
        Mesh::Torus {
            major_radius,
            minor_radius,
            ..
        } => around(major_radius + minor_radius),
        Mesh::Cube => around(3f64.sqrt()),
        Mesh::Plane => around(2f64.sqrt()),
        Mesh::Obj(obj) => {
            let (mut low, mut high) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for p in &obj.data.positions {
                for i in 0..3 {
                    let c = obj.data.origin[i] + f64::from(p[i]);
                    low[i] = low[i].min(c);
                    high[i] = high[i].max(c);
                }
            }
            if low[0] > high[0] {
                return around(0.0);
            }
            let half = [0, 1, 2].map(|i| 0.5 * (high[i] - low[i]));
            Sphere {
                centre: [0, 1, 2].map(|i| low[i] + half[i]),
                radius: dot(half, half).sqrt(),
            }
        }
    }
}

/// The sphere around the object where its transform puts it: scaled, rotated about X,
/// then Y, then Z, and translated, its radius grown by the largest scale.
fn world_sphere(object: &Object) -> Sphere {
    let Transform {
        translate,
        rotate_degrees,
        scale,
    } = object.transform;
    let sphere = mesh_sphere(&object.mesh);
    let mut c = [0, 1, 2].map(|i| sphere.centre[i] * scale[i]);
    for (axis, degrees) in rotate_degrees.into_iter().enumerate() {
        let (sin, cos) = degrees.to_radians().sin_cos();
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        let (x, y) = (c[a], c[b]);
        c[a] = cos * x - sin * y;
        c[b] = sin * x + cos * y;
    }
    let largest = scale.iter().fold(0.0f64, |m, s| m.max(s.abs()));
    Sphere {
        centre: [0, 1, 2].map(|i| c[i] + translate[i]),
        radius: sphere.radius * largest,
    }
}

/// Why `camera` sees nothing of `sphere`, and what would show it; `None` where it may
/// see some of it.
fn hidden(camera: &Camera, sphere: Sphere) -> Option<(String, String)> {
    let forward = unit(sub(camera.target, camera.eye));
    let right = unit(cross(forward, camera.up));
    let up = cross(right, forward);
    let to = sub(sphere.centre, camera.eye);
    let (depth, height, r) = (dot(to, forward), dot(to, up), sphere.radius);
    if depth - r > camera.far {
        return Some((
            format!(
                "all of it is beyond the far plane (it begins {} or more along the view; `far` = {})",
                round(depth - r),
                camera.far
            ),
            format!(
                "set the camera's `far` above {} (where it ends, at most), or bring the camera or the object nearer",
                round(depth + r)
            ),
        ));
    }
    if depth + r < 0.0 {
        return Some((
            "all of it is behind the camera".into(),
            "aim the camera's `target` at it, or move the `eye`".into(),
        ));
    }
    if depth + r < camera.near {
        return Some((
            format!(
                "all of it is nearer than the near plane (it ends {} or less along the view; `near` = {})",
                round(depth + r),
                camera.near
            ),
            "lower the camera's `near`, or move the camera back".into(),
        ));
    }
    let (sin, cos) = (0.5 * camera.fov_degrees).to_radians().sin_cos();
    for (side, sign) in [("above", 1.0), ("below", -1.0)] {
        if sign * height * cos - depth * sin > r {
            return Some((
                format!(
                    "all of it is {side} the field of view (`fov` = {})",
                    camera.fov_degrees
                ),
                "aim the camera's `target` at it, or widen `fov`".into(),
            ));
        }
    }
    None
}

fn unit(v: Vec3) -> Vec3 {
    let length = dot(v, v).sqrt();
    v.map(|c| c / length)
}
