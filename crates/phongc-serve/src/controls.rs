//! The values of a program the page offers controls for (sliders, colour pickers): the
//! literal colours, numbers and points of a scene, its camera and lights, and the
//! materials its objects are drawn with. A control edits the program's text at the
//! value's span, so what the page shows is always a program that can be saved.

use phongc_front::BlockKind;
use phongc_front::ast::{Block, Entry, Expr, ExprKind, File};
use serde::Serialize;

/// One tunable value.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Control {
    /// The file it is written in, relative to the served directory.
    pub file: String,
    /// What it belongs to: `material jade`, `scene stage`, `light key`, `camera`.
    pub owner: String,
    /// The property: `diffuse`, `eye`, `fov`, …
    pub property: String,
    /// `color` (`rgb(r, g, b)`), `point` (`(x, y, z)`) or `number`.
    pub kind: &'static str,
    /// The values written there now.
    pub values: Vec<f64>,
    /// The value's byte span in the file: what a change replaces.
    pub start: usize,
    /// See `start`.
    pub end: usize,
}

const MATERIAL_COLORS: &[&str] = &["emissive", "ambient", "diffuse", "specular"];
const MATERIAL_NUMBERS: &[&str] = &["shininess", "alpha"];
const SCENE_COLORS: &[&str] = &["ambient", "background"];
const LIGHT_COLORS: &[&str] = &["color", "ambient", "diffuse", "specular"];
const LIGHT_POINTS: &[&str] = &["position", "direction", "spot_direction"];
const CAMERA_POINTS: &[&str] = &["eye", "target"];
const CAMERA_NUMBERS: &[&str] = &["fov"];

fn number(expr: &Expr) -> Option<f64> {
    match &expr.kind {
        ExprKind::Number(n) => Some(*n),
        ExprKind::Negate(inner) => number(inner).map(|n| -n),
        _ => None,
    }
}

fn numbers(args: &[Expr]) -> Option<Vec<f64>> {
    args.iter().map(number).collect()
}

/// The control for `value`, if it is a literal of the kind `property` takes.
fn control(
    file: &str,
    owner: &str,
    property: &str,
    value: &Expr,
    colors: &[&str],
    points: &[&str],
    plain: &[&str],
) -> Option<Control> {
    let (kind, values) = match &value.kind {
        ExprKind::Call { callee, args } if callee.name == "rgb" && colors.contains(&property) => {
            ("color", numbers(args).filter(|v| v.len() == 3)?)
        }
        ExprKind::Tuple(items) if points.contains(&property) => {
            ("point", numbers(items).filter(|v| v.len() == 3)?)
        }
        _ if plain.contains(&property) => ("number", vec![number(value)?]),
        _ => return None,
    };
    let range = value.span.range();
    Some(Control {
        file: file.to_string(),
        owner: owner.to_string(),
        property: property.to_string(),
        kind,
        values,
        start: range.start,
        end: range.end,
    })
}

fn properties(block: &Block) -> impl Iterator<Item = (&str, &Expr)> {
    block.entries.iter().filter_map(|e| match e {
        Entry::Property(p) => Some((p.name.name.as_str(), &p.value)),
        Entry::Block(_) => None,
    })
}

fn nested(block: &Block, kind: BlockKind) -> impl Iterator<Item = &Block> {
    block.entries.iter().filter_map(move |e| match e {
        Entry::Block(b) if b.kind() == Some(kind) => Some(&**b),
        _ => None,
    })
}

/// The controls of `scene` (its block, camera and lights) and of the `materials` its
/// objects are drawn with, found in `files` (relative path, syntax tree).
pub fn controls(files: &[(String, File)], scene: &str, materials: &[String]) -> Vec<Control> {
    let mut found = Vec::new();
    for (path, ast) in files {
        for block in &ast.blocks {
            let Some(name) = &block.name else { continue };
            match block.kind() {
                Some(BlockKind::Material) if materials.contains(&name.name) => {
                    let owner = format!("{} {}", BlockKind::Material.keyword(), name.name);
                    for (property, value) in properties(block) {
                        found.extend(control(
                            path,
                            &owner,
                            property,
                            value,
                            MATERIAL_COLORS,
                            &[],
                            MATERIAL_NUMBERS,
                        ));
                    }
                }
                Some(BlockKind::Scene) if name.name == scene => {
                    let owner = format!("{} {}", BlockKind::Scene.keyword(), name.name);
                    for (property, value) in properties(block) {
                        found.extend(control(
                            path,
                            &owner,
                            property,
                            value,
                            SCENE_COLORS,
                            &[],
                            &[],
                        ));
                    }
                    for camera in nested(block, BlockKind::Camera) {
                        for (property, value) in properties(camera) {
                            found.extend(control(
                                path,
                                BlockKind::Camera.keyword(),
                                property,
                                value,
                                &[],
                                CAMERA_POINTS,
                                CAMERA_NUMBERS,
                            ));
                        }
                    }
                    for light in nested(block, BlockKind::Light) {
                        let owner = format!(
                            "{} {}",
                            BlockKind::Light.keyword(),
                            light.name.as_ref().map_or("", |n| n.name.as_str())
                        );
                        for (property, value) in properties(light) {
                            found.extend(control(
                                path,
                                &owner,
                                property,
                                value,
                                LIGHT_COLORS,
                                LIGHT_POINTS,
                                &[],
                            ));
                        }
                    }
                }
                _ => {}
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> File {
        let mut diagnostics = Vec::new();
        let file = phongc_front::parse(0, text, &mut diagnostics);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        file
    }

    #[test]
    fn literal_values_get_controls_at_their_spans() {
        let text = "material m : jade { diffuse = rgb(0.5, 0.25, 1); shininess = 32; specular = 0.5 * rgb(1, 1, 1) }\n\
                    scene s { ambient = rgb(0.1, 0.1, 0.1)\n camera { eye = (0, -2, 5); fov = 45 }\n \
                    light l { position = (1, 2, 3); color = rgb(1, 0.9, 0.8) }\n \
                    object o { mesh = cube; material = m } }\n";
        let files = vec![("a.phong".to_string(), parse(text))];
        let found = controls(&files, "s", &["m".to_string()]);
        let summary: Vec<_> = found
            .iter()
            .map(|c| {
                (
                    c.owner.as_str(),
                    c.property.as_str(),
                    c.kind,
                    c.values.clone(),
                    &text[c.start..c.end],
                )
            })
            .collect();
        assert_eq!(
            summary,
            [
                (
                    "material m",
                    "diffuse",
                    "color",
                    vec![0.5, 0.25, 1.0],
                    "rgb(0.5, 0.25, 1)"
                ),
                ("material m", "shininess", "number", vec![32.0], "32"),
                (
                    "scene s",
                    "ambient",
                    "color",
                    vec![0.1, 0.1, 0.1],
                    "rgb(0.1, 0.1, 0.1)"
                ),
                ("camera", "eye", "point", vec![0.0, -2.0, 5.0], "(0, -2, 5)"),
                ("camera", "fov", "number", vec![45.0], "45"),
                (
                    "light l",
                    "position",
                    "point",
                    vec![1.0, 2.0, 3.0],
                    "(1, 2, 3)"
                ),
                (
                    "light l",
                    "color",
                    "color",
                    vec![1.0, 0.9, 0.8],
                    "rgb(1, 0.9, 0.8)"
                ),
            ]
        );
        // An expression (`0.5 * rgb(…)`) is not a literal: no control, the text stays.
        assert!(controls(&files, "other", &[]).is_empty());
    }
}
