//! `light` blocks of a scene: directional, point and spot lights with their colours
//! (docs/language.md, "The lighting equation" and "A tour of the language").

use crate::bounds::{bounded_position, dot};
use crate::program::{Light, LightColors, LightSource, Spot, Vec3};
use crate::props::Props;
use crate::report::{no_effect, out_of_range};
use crate::value::Evaluator;
use phongc_front::BlockKind;
use phongc_front::ast::{Block, Expr, Ident};
use phongc_front::{Code, Diagnostic};

/// The properties that make a point light a spot light.
const SPOT_PROPERTIES: [&str; 3] = ["spot_direction", "spot_cutoff", "spot_exponent"];

/// GL's cutoff for a light that is not a spot: it shines everywhere.
const NO_SPOT_CUTOFF: f64 = 180.0;

/// GL's range for the spot exponent (as for the shininess).
const MAX_SPOT_EXPONENT: f64 = 128.0;

/// GL's default spot direction, down −z.
const DEFAULT_SPOT_DIRECTION: Vec3 = [0.0, 0.0, -1.0];

pub(crate) fn check_light(block: &Block, name: &Ident, eval: &mut Evaluator<'_>) -> Option<Light> {
    let props = Props::collect(block, BlockKind::Light, eval.diagnostics);
    let colors = colors(&props, eval);
    let direction = props.get("direction").map(|e| (eval.vector(e), e));
    let position = props
        .get("position")
        .map(|e| eval.vector(e).and_then(|v| bounded_position(eval, e, v)));
    let attenuation = props.get("attenuation").map(|e| (eval.vector(e), e));
    let source = match (direction, position) {
        (Some(_), Some(_)) => {
            let (d, p) = (props.property("direction")?, props.property("position")?);
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::ConflictingProperties,
                    format!("light `{}` has both `position` and `direction`", name.name),
                    p.name.span,
                    "a point light",
                )
                .with_label(d.name.span, "a directional light")
                .with_help(
                    "keep `direction` for a directional light, `position` for a point light",
                ),
            );
            return None;
        }
        (None, None) => {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::MissingProperty,
                    format!(
                        "light `{}` has neither `position` nor `direction`",
                        name.name
                    ),
                    name.span,
                    "no position or direction",
                )
                .with_help("add `direction = (x, y, z)` or `position = (x, y, z)`"),
            );
            return None;
        }
        (Some((direction, expr)), None) => directional(&props, eval, direction, expr)?,
        (None, Some(position)) => point(&props, eval, position, attenuation)?,
    };
    let range = match props.get("range") {
        None => None,
        Some(expr) => Some(range(eval, expr)?),
    };
    let colors = colors?;
    Some(Light {
        name: name.name.clone(),
        colors,
        source,
        range,
    })
}

/// A light's `range`: positive and at most a scene coordinate's bound (so finite: NaN and
/// infinities are refused too).
fn range(eval: &mut Evaluator<'_>, expr: &Expr) -> Option<f64> {
    let r = eval.number(expr)?;
    if !(r > 0.0 && r <= crate::bounds::MAX_COORDINATE) {
        out_of_range(
            eval,
            expr,
            format!(
                "a light's range must be in (0, {:e}], not {r}",
                crate::bounds::MAX_COORDINATE
            ),
            "the distance at which the light's window reaches zero, e.g. range = 20",
        );
        return None;
    }
    Some(r)
}

/// A directional light's source: no attenuation or cone, a non-zero direction.
fn directional(
    props: &Props<'_>,
    eval: &mut Evaluator<'_>,
    direction: Option<Vec3>,
    expr: &Expr,
) -> Option<LightSource> {
    for (property, why, help) in [
        (
            "attenuation",
            "a directional light cannot be attenuated",
            "use `position` for an attenuated point light",
        ),
        (
            "spot_cutoff",
            "a directional light has no spot cone",
            "use `position` for a spot light",
        ),
        (
            "spot_direction",
            "a directional light has no spot cone",
            "use `position` for a spot light",
        ),
        (
            "spot_exponent",
            "a directional light has no spot cone",
            "use `position` for a spot light",
        ),
        (
            "range",
            "a directional light reaches everywhere",
            "use `position` for a light with a range",
        ),
    ] {
        if let Some(p) = props.property(property) {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::ConflictingProperties,
                    why,
                    p.name.span,
                    "needs a position",
                )
                .with_label(
                    props.property("direction")?.name.span,
                    "this makes it directional",
                )
                .with_help(help),
            );
            return None;
        }
    }
    let direction = direction?;
    if dot(direction, direction) == 0.0 {
        out_of_range(
            eval,
            expr,
            "a light's direction must not be zero".into(),
            "e.g. direction = (-1, -1, -1)",
        );
        return None;
    }
    Some(LightSource::Directional { direction })
}

/// A point (or spot) light's source: attenuation ≥ 0 and not all zero, and its cone.
fn point(
    props: &Props<'_>,
    eval: &mut Evaluator<'_>,
    position: Option<Vec3>,
    attenuation: Option<(Option<Vec3>, &Expr)>,
) -> Option<LightSource> {
    let attenuation = match attenuation {
        None => [1.0, 0.0, 0.0],
        Some((value, expr)) => {
            let a = value?;
            if a.iter().any(|c| *c < 0.0) || a.iter().all(|c| *c == 0.0) {
                out_of_range(
                    eval,
                    expr,
                    format!(
                        "attenuation ({}, {}, {}) must be ≥ 0 and not all zero",
                        a[0], a[1], a[2]
                    ),
                    "attenuation = (constant, linear, quadratic), e.g. (1, 0.1, 0)",
                );
                return None;
            }
            a
        }
    };
    let spot = spot(props, eval)?;
    Some(LightSource::Point {
        position: position?,
        attenuation,
        spot,
    })
}

/// `color` (diffuse and specular), or `ambient`, `diffuse` and `specular` one by one;
/// white diffuse and specular and black ambient where unset, as `color`'s default.
fn colors(props: &Props<'_>, eval: &mut Evaluator<'_>) -> Option<LightColors> {
    if let Some(color) = props.property("color") {
        for separate in ["diffuse", "specular"] {
            if let Some(p) = props.property(separate) {
                eval.diagnostics.push(
                    Diagnostic::new(
                        Code::ConflictingProperties,
                        format!("`color` and `{separate}` both set the {separate} colour"),
                        p.name.span,
                        "set again here",
                    )
                    .with_label(color.name.span, "`color` sets diffuse and specular")
                    .with_help("keep `color`, or give `diffuse` and `specular` without it"),
                );
                return None;
            }
        }
    }
    let mut color = |name: &str, default: [f64; 3]| match props.get(name) {
        Some(e) => eval.color(e),
        None => Some(default),
    };
    let single = color("color", [1.0; 3]);
    let ambient = color("ambient", [0.0; 3]);
    let single = single?;
    let diffuse = color("diffuse", single);
    let specular = color("specular", single);
    Some(LightColors {
        ambient: ambient?,
        diffuse: diffuse?,
        specular: specular?,
    })
}

/// The cone of a point light with a `spot_cutoff` other than 180; `Some(None)` for a
/// light that is not a spot.
fn spot(props: &Props<'_>, eval: &mut Evaluator<'_>) -> Option<Option<Spot>> {
    let cutoff = match props.get("spot_cutoff") {
        None => None,
        Some(e) => {
            let c = eval.number(e)?;
            if !((0.0..=90.0).contains(&c) || c == NO_SPOT_CUTOFF) {
                out_of_range(
                    eval,
                    e,
                    format!("spot_cutoff must be in [0, 90] or 180, found {c}"),
                    "it is half the cone's angle in degrees (180: no cone, as in OpenGL)",
                );
                return None;
            }
            Some(c)
        }
    };
    let Some(cutoff) = cutoff.filter(|&c| c != NO_SPOT_CUTOFF) else {
        let why = if cutoff.is_some() {
            "a light with `spot_cutoff = 180`, which shines everywhere"
        } else {
            "a light without `spot_cutoff`, which shines everywhere"
        };
        for unused in &SPOT_PROPERTIES[..] {
            if *unused != "spot_cutoff"
                && let Some(p) = props.property(unused)
            {
                eval.diagnostics.push(no_effect(p.name.span, unused, why));
            }
        }
        return Some(None);
    };
    let direction = match props.get("spot_direction") {
        None => DEFAULT_SPOT_DIRECTION,
        Some(e) => {
            let d = eval.vector(e)?;
            if dot(d, d) == 0.0 {
                out_of_range(
                    eval,
                    e,
                    "a spot light's direction must not be zero".into(),
                    "it is the cone's axis, e.g. spot_direction = (0, -1, 0)",
                );
                return None;
            }
            d
        }
    };
    let exponent = match props.get("spot_exponent") {
        None => 0.0,
        Some(e) => {
            let x = eval.number(e)?;
            if !(0.0..=MAX_SPOT_EXPONENT).contains(&x) {
                out_of_range(
                    eval,
                    e,
                    format!("spot_exponent must be in [0, {MAX_SPOT_EXPONENT}], found {x}"),
                    "0 lights the cone evenly; higher values fall off towards its edge",
                );
                return None;
            }
            x
        }
    };
    Some(Some(Spot {
        direction,
        cutoff_degrees: cutoff,
        exponent,
    }))
}
