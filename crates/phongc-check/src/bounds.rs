//! How far positions and scales may reach, so that every vector of a scene has a length
//! the generated shaders' normalization accepts.

use crate::program::Vec3;
use crate::report::out_of_range;
use crate::value::Evaluator;
use phongc_front::ast::Expr;

/// The largest coordinate magnitude of a position in a scene (an object's translation,
/// the camera's eye and target, a point light's position): the OBJ reader's bound on a
/// vertex, decided there.
pub const MAX_COORDINATE: f64 = phongc_mesh::MAX_COORDINATE;
/// The range of an object's scale factors, in magnitude.
pub const SCALE_RANGE: (f64, f64) = (1e-6, 1e6);

/// Why positions and scales are bounded: the generated shaders normalize a vector only
/// when its length is in about [1.1e-19, 1e19] (phongc-lower's `guards`), and with these
/// bounds every normal, view vector and point-light direction of a scene whose mesh
/// coordinates are sane is; outside them the light would silently vanish.
pub(crate) const BOUNDS_HELP: &str = "phongc's shaders treat vectors longer than 1e19 or shorter than \
    1.1e-19 as degenerate; move the camera or change the mesh's units instead";

/// `v` if every component's magnitude is at most [`MAX_COORDINATE`]; else an error.
pub(crate) fn bounded_position(eval: &mut Evaluator<'_>, expr: &Expr, v: Vec3) -> Option<Vec3> {
    if v.iter().all(|c| c.abs() <= MAX_COORDINATE) {
        return Some(v);
    }
    out_of_range(
        eval,
        expr,
        format!("a coordinate is above {MAX_COORDINATE:e} in magnitude: {v:?}"),
        BOUNDS_HELP,
    );
    None
}

pub(crate) fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
