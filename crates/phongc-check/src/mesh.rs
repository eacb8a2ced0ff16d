//! Mesh values: `sphere(…)`, `torus(…)`, `cube`, `plane`, `"file.obj"`.

use crate::Confinement;
use crate::program::{Mesh, ObjMesh};
use crate::value::{Evaluator, MESH_CONSTRUCTORS};
use phongc_front::ast::{Expr, ExprKind};
use phongc_front::{Code, Diagnostic, Span, closest_match};
use phongc_mesh::{MeshData, ObjErrorKind, read_obj};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most divisions a built-in mesh may have along one axis.
pub const MAX_DIVISIONS: u32 = 4096;

/// The OBJ files a program names, each read once however many objects use it.
#[derive(Default)]
pub(crate) struct MeshFiles {
    read: HashMap<PathBuf, Result<ReadMesh, phongc_mesh::ObjError>>,
    /// The material libraries the OBJ files name.
    libraries: crate::mtl::MtlLibraries,
    /// The directories no file may lie outside, where the program is confined.
    root: Option<Confinement>,
}

/// An OBJ file as read: its triangles (grouped by part) and what the reader reported.
struct ReadMesh {
    data: Arc<MeshData>,
    warnings: Vec<phongc_mesh::ObjWarning>,
    parts: Vec<phongc_mesh::MeshPart>,
    mtllibs: Vec<(u32, String)>,
}

impl MeshFiles {
    /// Reads files only inside `root`, where it is given.
    pub fn confined_to(root: Option<&Confinement>) -> MeshFiles {
        MeshFiles {
            root: root.cloned(),
            ..MeshFiles::default()
        }
    }

    /// The parts of the OBJ file at `path` (already read) with the materials of its
    /// libraries (`material = mtl`).
    pub fn mtl_parts(
        &mut self,
        eval: &mut Evaluator<'_>,
        site: crate::mtl::Site,
        path: &Path,
        materials: &crate::materials::Materials,
    ) -> Option<Vec<crate::mtl::Part>> {
        let read = self.read.get(path)?.as_ref().ok()?;
        let obj = crate::mtl::ObjParts {
            path,
            data: &read.data,
            parts: &read.parts,
            mtllibs: &read.mtllibs,
        };
        let root = self.root.as_ref();
        crate::mtl::parts(eval, site, obj, materials, root, &mut self.libraries)
    }

    /// The triangles of the OBJ file at `path`, named by the string at `span`; reports
    /// why it cannot be used (and its warnings) at that span.
    fn load(&mut self, eval: &mut Evaluator<'_>, path: PathBuf, span: Span) -> Option<Mesh> {
        if let Some(d) = crate::confine::refuse(self.root.as_ref(), &path, span) {
            eval.diagnostics.push(d);
            return None;
        }
        let read = self.read.entry(path.clone()).or_insert_with(|| {
            read_obj(&path).map(|file| ReadMesh {
                data: Arc::new(file.mesh),
                warnings: file.warnings,
                parts: file.parts,
                mtllibs: file.mtllibs,
            })
        });
        let shown = path.display();
        match read {
            Ok(mesh) => {
                for warning in &mesh.warnings {
                    let help = match warning.kind {
                        phongc_mesh::ObjWarningKind::NulPadding => {
                            "nothing is lost: every line before the padding is read"
                        }
                        _ => "phongc draws faces (`f`) only",
                    };
                    eval.diagnostics.push(
                        Diagnostic::new(
                            Code::IgnoredMeshElements,
                            format!("mesh `{shown}`: {warning}"),
                            span,
                            "in this mesh",
                        )
                        .with_help(help),
                    );
                }
                Some(Mesh::Obj(ObjMesh {
                    path,
                    data: Arc::clone(&mesh.data),
                }))
            }
            Err(error) => {
                let diagnostic = match &error.kind {
                    ObjErrorKind::Read(cause) => Diagnostic::new(
                        Code::MissingFile,
                        format!("mesh file `{shown}` cannot be read: {cause}"),
                        span,
                        "this file",
                    )
                    .with_help("mesh paths are relative to the `.phong` file that names them"),
                    _ => Diagnostic::new(
                        Code::MalformedMesh,
                        format!("mesh `{shown}`: {error}"),
                        span,
                        "in this mesh",
                    )
                    .with_optional_help(malformed_help(&error.kind)),
                };
                eval.diagnostics.push(diagnostic);
                None
            }
        }
    }
}

fn malformed_help(kind: &ObjErrorKind) -> Option<String> {
    Some(match kind {
        ObjErrorKind::Binary => {
            "phongc reads Wavefront OBJ text; convert other formats first".into()
        }
        ObjErrorKind::NoFaces { .. } => {
            "phongc draws the file's `f` faces; this file has none".into()
        }
        ObjErrorKind::IndexOutOfRange { .. } | ObjErrorKind::ZeroIndex(_) => {
            "indices count from 1, or back from -1 for the latest lines".into()
        }
        _ => return None,
    })
}

pub(crate) fn mesh(
    eval: &mut Evaluator<'_>,
    expr: &Expr,
    dir: &Path,
    files: &mut MeshFiles,
) -> Option<Mesh> {
    match &expr.kind {
        ExprKind::Str(path) => files.load(eval, dir.join(path), expr.span),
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
