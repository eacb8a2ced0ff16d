//! `material = mtl`: an OBJ mesh drawn part by part with the materials of its `mtllib`
//! (docs/language.md, "Real assets"). Each `usemtl` material is one part, with its own material and shader; a
//! `.phong` material of the same name (one the program defines, not a built-in one) is
//! used instead of the library's.

use crate::materials::{Lookup, Materials};
use crate::program::{Material, Mesh, ObjMesh};
use crate::value::Evaluator;
use phongc_front::names::identifier;
use phongc_front::{Code, Diagnostic, Span, UniqueNames, closest_match};
use phongc_mesh::{MtlError, MtlFile, read_mtl};
use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

mod convert;
mod images;
mod import;

pub use import::{Imported, import_mtl, import_mtl_file};

/// The material libraries a program names, each read once, and what their maps' images
/// say about themselves, each decoded once however many materials name it.
#[derive(Default)]
pub(crate) struct MtlLibraries {
    read: HashMap<PathBuf, Result<Arc<MtlFile>, MtlError>>,
    images: images::Images,
}
/// Where `material = mtl` is written: the mesh's string and the `mtl` keyword.
#[derive(Clone, Copy)]
pub(crate) struct Site {
    pub mesh: Span,
    pub material: Span,
}

/// One part of an object, drawn with its own material.
pub(crate) struct Part {
    /// Its name within the object: the material's, with every character that is not a
    /// letter, a digit or `_` replaced by `_`, unique in the object.
    pub name: String,
    /// Its material.
    pub material: Material,
    /// `illum 0`: the part is drawn unlit, in its kd.
    pub unlit: bool,
    /// Its triangles.
    pub mesh: Mesh,
}

/// An OBJ file as `material = mtl` reads it.
pub(crate) struct ObjParts<'a> {
    /// The file.
    pub path: &'a Path,
    /// Its triangles, grouped by part.
    pub data: &'a phongc_mesh::MeshData,
    /// Its `usemtl` parts.
    pub parts: &'a [phongc_mesh::MeshPart],
    /// Its `mtllib` lines.
    pub mtllibs: &'a [(u32, String)],
}

/// The parts of the OBJ `read` with their materials; `None` after reporting why they
/// cannot be drawn.
pub(crate) fn parts(
    eval: &mut Evaluator<'_>,
    site: Site,
    read: ObjParts<'_>,
    materials: &Materials,
    root: Option<&crate::Confinement>,
    libraries: &mut MtlLibraries,
) -> Option<Vec<Part>> {
    let obj = read.path;
    let shown = obj.display();
    if read.mtllibs.is_empty() {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::MalformedMaterialLibrary,
                format!("`{shown}` names no material library (no `mtllib` line)"),
                site.mesh,
                "this mesh",
            )
            .with_label(site.material, "its materials asked for here")
            .with_help("give the object a material of the program (`material = ruby`), or add `mtllib file.mtl` to the OBJ"),
        );
        return None;
    }
    let dir = obj.parent().unwrap_or(Path::new(""));
    let mut ok = true;
    let mut libs: Vec<(PathBuf, Arc<MtlFile>)> = Vec::new();
    for (line, names) in read.mtllibs {
        for path in library_paths(dir, names) {
            escape_warning(
                eval.diagnostics,
                site,
                dir,
                &path,
                &format!("`{shown}` line {line}"),
            );
            if let Some(d) = crate::confine::refuse(root, &path, site.mesh) {
                ok = false;
                eval.diagnostics.push(d);
                continue;
            }
            match libraries.load(&path) {
                Ok(file) => {
                    for warning in &file.warnings {
                        eval.diagnostics.push(not_applied(
                            site,
                            format!("material library `{}`: {warning}", path.display()),
                        ));
                    }
                    libs.push((path, file));
                }
                Err(error) => {
                    ok = false;
                    eval.diagnostics.push(
                        Diagnostic::new(
                            Code::MalformedMaterialLibrary,
                            format!(
                                "material library `{}` (`mtllib` at `{shown}` line {line}): {error}",
                                path.display()
                            ),
                            site.mesh,
                            "in this mesh's library",
                        )
                        .with_help("a library's path is relative to the OBJ file"),
                    );
                }
            }
        }
    }
    if !ok {
        return None;
    }
    let mut names = UniqueNames::new();
    let mut parts = Vec::new();
    for part in read.parts {
        let name = names.claim(&identifier(part.material.as_deref().unwrap_or("default")));
        // The part's library material (and its library), looked up once: its `-s` and `-o`
        // move the part's texture coordinates whichever material draws it.
        let library_material = part.material.as_ref().and_then(|written| {
            libs.iter()
                .find_map(|(path, file)| file.material(written).map(|m| (path, m)))
        });
        let transform = library_material.and_then(|(_, m)| convert::uv_transform(m));
        let (material, unlit) = match &part.material {
            None => {
                eval.diagnostics.push(not_applied(
                    site,
                    format!(
                        "`{shown}` line {}: faces before any `usemtl` get OpenGL's default material (kd 0.8, ka 0.2)",
                        part.line
                    ),
                ));
                (convert::default_material("default"), false)
            }
            Some(written) => match library_material {
                // The program's material of the part's name (what `phongc import` writes
                // for this one) replaces the library's coefficients; the part stays unlit
                // where the library says `illum 0`.
                Some((path, m)) => match materials.lookup(&name) {
                    Lookup::Found(own) if !own.builtin => {
                        (own.clone(), matches!(m.illum, Some((0, _))))
                    }
                    _ => convert::convert(
                        eval.diagnostics,
                        site,
                        (path, m),
                        root,
                        &mut libraries.images,
                    )?,
                },
                None => {
                    ok = false;
                    let defined = libs
                        .iter()
                        .flat_map(|(_, f)| f.materials.iter().map(|m| m.name.as_str()));
                    let help = match closest_match(written, defined.clone()) {
                        Some(close) => format!("did you mean `{close}`?"),
                        None => format!(
                            "its libraries define {}",
                            defined
                                .map(|d| format!("`{d}`"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    };
                    eval.diagnostics.push(
                        Diagnostic::new(
                            Code::MalformedMaterialLibrary,
                            format!(
                                "`{shown}` line {} uses material `{written}`, which none of its libraries defines",
                                part.line
                            ),
                            site.mesh,
                            "in this mesh",
                        )
                        .with_help(help),
                    );
                    continue;
                }
            },
        };
        let mut data = read.data.part(part.indices.clone());
        if let Some(transform) = transform {
            transform.apply(&mut data);
        }
        parts.push(Part {
            name,
            material,
            unlit,
            mesh: Mesh::Obj(ObjMesh {
                path: obj.to_path_buf(),
                data: Arc::new(data),
            }),
        });
    }
    ok.then_some(parts)
}

impl MtlLibraries {
    fn load(&mut self, path: &Path) -> Result<Arc<MtlFile>, MtlError> {
        self.read
            .entry(path.to_path_buf())
            .or_insert_with(|| read_mtl(path).map(Arc::new))
            .clone()
    }
}
/// The files an `mtllib` line names: the whole line as one name where that file exists
/// (names with spaces), else each whitespace-separated name.
fn library_paths(dir: &Path, names: &str) -> Vec<PathBuf> {
    let whole = join(dir, names);
    if whole.is_file() || !names.contains(char::is_whitespace) {
        return vec![whole];
    }
    names.split_whitespace().map(|n| join(dir, n)).collect()
}

/// `dir` joined with the relative name `name`, without its `.` components (`./a.mtl`);
/// a name written with Windows separators (`textures\wood.png`) is read with `/` where
/// that is the file that exists.
pub(super) fn join(dir: &Path, name: &str) -> PathBuf {
    let forward = name.replace('\\', "/");
    let name = if name.contains('\\') && !dir.join(name).exists() && dir.join(&forward).exists() {
        forward.as_str()
    } else {
        name
    };
    let mut path = dir.to_path_buf();
    for component in Path::new(name).components() {
        if component != Component::CurDir {
            path.push(component);
        }
    }
    path
}

/// The file of `name`'s last component in `dir`, where `name` has directories (written
/// with either separator, or a drive such as `C:`) and that file exists.
pub(super) fn beside(dir: &Path, name: &str) -> Option<PathBuf> {
    let file = name.rsplit(['/', '\\']).next()?;
    let path = dir.join(file);
    (file != name && !file.is_empty() && path.is_file()).then_some(path)
}

/// A W0005 where `path` lies outside `dir` (absolute, or climbing out with `..`): read,
/// but said, since a model's files normally sit beside it.
pub(super) fn escape_warning(
    diagnostics: &mut Vec<Diagnostic>,
    site: Site,
    dir: &Path,
    path: &Path,
    from: &str,
) {
    let relative = path.strip_prefix(dir).unwrap_or(path);
    let mut depth = 0i32;
    let mut escapes = relative.is_absolute();
    for component in relative.components() {
        match component {
            Component::ParentDir => depth -= 1,
            Component::Normal(_) => depth += 1,
            Component::RootDir | Component::Prefix(_) => escapes = true,
            Component::CurDir => {}
        }
        escapes |= depth < 0;
    }
    if escapes {
        diagnostics.push(not_applied(
            site,
            format!(
                "{from} names `{}`, outside the model's directory `{}`; it is read",
                path.display(),
                dir.display()
            ),
        ));
    }
}
pub(super) fn not_applied(site: Site, message: String) -> Diagnostic {
    Diagnostic::new(
        Code::MaterialLibraryNotApplied,
        message,
        site.mesh,
        "in this mesh's materials",
    )
}
