//! Mesh values: `sphere(…)`, `torus(…)`, `cube`, `plane`, `"file.obj"`.

use crate::program::Mesh;
use crate::value::Evaluator;
use phongc_front::ast::{Expr, ExprKind};
use phongc_front::{Code, Diagnostic, closest_match};
use std::path::Path;

/// Names that construct meshes (so `rgb`-style errors can say "found a mesh").
pub(crate) const MESH_CONSTRUCTORS: &[&str] = &["sphere", "torus", "cube", "plane"];

/// The most divisions a built-in mesh may have along one axis.
pub const MAX_DIVISIONS: u32 = 4096;

pub(crate) fn mesh(eval: &mut Evaluator<'_>, expr: &Expr, dir: &Path) -> Option<Mesh> {
    match &expr.kind {
        ExprKind::Str(path) => Some(Mesh::Obj(dir.join(path))),
        ExprKind::Name(n) if n == "cube" => Some(Mesh::Cube),
        ExprKind::Name(n) if n == "plane" => Some(Mesh::Plane),
        ExprKind::Call { callee, args } if callee.name == "sphere" => {
            arity(eval, expr, "sphere(slices, stacks)", args, 2)?;
            let slices = divisions(eval, &args[0], 3);
            let stacks = divisions(eval, &args[1], 2);
            Some(Mesh::Sphere {
                slices: slices?,
                stacks: stacks?,
            })
        }
        ExprKind::Call { callee, args } if callee.name == "torus" => {
            arity(
                eval,
                expr,
                "torus(segments, sides, major_radius, minor_radius)",
                args,
                4,
            )?;
            let segments = divisions(eval, &args[0], 3);
            let sides = divisions(eval, &args[1], 3);
            let major = positive(eval, &args[2]);
            let minor = positive(eval, &args[3]);
            Some(Mesh::Torus {
                segments: segments?,
                sides: sides?,
                major_radius: major?,
                minor_radius: minor?,
            })
        }
        _ => {
            let written = match &expr.kind {
                ExprKind::Name(n) => Some(n.as_str()),
                ExprKind::Call { callee, .. } => Some(callee.name.as_str()),
                _ => None,
            };
            let help = written
                .and_then(|w| closest_match(w, MESH_CONSTRUCTORS.iter().copied()))
                .map(|s| format!("did you mean `{s}`?"))
                .unwrap_or_else(|| {
                    "a mesh is sphere(slices, stacks), torus(segments, sides, major, minor), cube, plane or \"file.obj\"".into()
                });
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::TypeMismatch,
                    "expected a mesh",
                    expr.span,
                    "not a mesh",
                )
                .with_help(help),
            );
            None
        }
    }
}

fn arity(eval: &mut Evaluator<'_>, expr: &Expr, form: &str, args: &[Expr], n: usize) -> Option<()> {
    if args.len() == n {
        return Some(());
    }
    eval.diagnostics.push(Diagnostic::new(
        Code::WrongArgumentCount,
        format!("expected {form}: {n} arguments, {} given", args.len()),
        expr.span,
        format!("expected {n} arguments"),
    ));
    None
}

fn divisions(eval: &mut Evaluator<'_>, expr: &Expr, min: u32) -> Option<u32> {
    let n = eval.number(expr)?;
    if n.fract() != 0.0 || n < f64::from(min) || n > f64::from(MAX_DIVISIONS) {
        eval.diagnostics.push(Diagnostic::new(
            Code::OutOfRange,
            format!("expected a whole number from {min} to {MAX_DIVISIONS}, found {n}"),
            expr.span,
            "out of range",
        ));
        return None;
    }
    Some(n as u32)
}

fn positive(eval: &mut Evaluator<'_>, expr: &Expr) -> Option<f64> {
    let n = eval.number(expr)?;
    if n <= 0.0 {
        eval.diagnostics.push(Diagnostic::new(
            Code::OutOfRange,
            format!("expected a radius > 0, found {n}"),
            expr.span,
            "out of range",
        ));
        return None;
    }
    Some(n)
}
