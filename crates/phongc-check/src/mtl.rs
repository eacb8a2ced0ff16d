//! `material = mtl`: an OBJ mesh drawn part by part with the materials of its `mtllib`
//! (docs/language.md, "Real assets"). Each `usemtl` material is one part, with its own material and shader; a
//! `.phong` material of the same name (one the program defines, not a built-in one) is
//! used instead of the library's.

use crate::materials::{Lookup, Materials};
use crate::program::{Coefficient, Material, Mesh, ObjMesh, Rgb};
use crate::value::Evaluator;
use phongc_front::{Code, Diagnostic, Span, closest_match};
use phongc_mesh::{MapChannel, MapKind, MtlError, MtlFile, MtlMaterial, read_mtl};
use std::collections::{HashMap, HashSet};
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// OpenGL's default material, for what a library leaves out and for faces before any
/// `usemtl`: ka 0.2, kd 0.8, no specular, no emission.
const DEFAULT_AMBIENT: Rgb = [0.2; 3];
const DEFAULT_DIFFUSE: Rgb = [0.8; 3];

/// The material libraries a program names, each read once, and what their maps' images
/// say about themselves, each decoded once however many materials name it.
#[derive(Default)]
pub(crate) struct MtlLibraries {
    read: HashMap<PathBuf, Result<Arc<MtlFile>, MtlError>>,
    images: Images,
}

/// What a map's decoded image tells apart: a normal map given as a bump map, and a
/// `map_d` with transparency (its alpha) from a grey mask (its red). `None`: it does not
/// decode (reported where the map is checked).
#[derive(Default)]
struct Images(HashMap<PathBuf, Option<ImageFacts>>);

#[derive(Clone, Copy)]
struct ImageFacts {
    normal_map: bool,
    srgb_encoded_normal_map: bool,
    transparent: bool,
    /// Per channel ([`channel_index`]), the share of texels whose value there is exactly
    /// 0 or 1: a mask's.
    binary_share: [f64; 5],
}

/// A `map_d` is a cut-out's mask where at least this share of its texels is 0 or 1 in the
/// channel read: painted masks are binary but for the texels of their edges, which the
/// painter (or a resize) antialiases; a soft matte (a decal, smoke) has far fewer.
const BINARY_MASK_SHARE: f64 = 0.95;

/// The cutoff a binary `map_d` is drawn with (docs/language.md "Cut-outs"): halfway, so
/// that a mask's filtered edge is cut where the texel centres' values change.
const MTL_CUTOFF: f64 = 0.5;

fn channel_index(channel: crate::program::Channel) -> usize {
    use crate::program::Channel;
    match channel {
        Channel::Red => 0,
        Channel::Green => 1,
        Channel::Blue => 2,
        Channel::Alpha => 3,
        Channel::Luminance => 4,
    }
}

/// Per channel, the share of `texels` that hold exactly 0 or 255 there; for the
/// luminance, the black and the white ones (the only texels whose luminance is 0 or 1).
fn binary_shares(texels: &[[u8; 4]]) -> [f64; 5] {
    let mut counts = [0usize; 5];
    for t in texels {
        for (count, &v) in counts.iter_mut().zip(t) {
            *count += usize::from(v == 0 || v == 255);
        }
        let grey = t[0] == t[1] && t[1] == t[2];
        counts[4] += usize::from(grey && (t[0] == 0 || t[0] == 255));
    }
    counts.map(|c| c as f64 / texels.len().max(1) as f64)
}

impl Images {
    fn facts(&mut self, path: &Path) -> Option<ImageFacts> {
        *self.0.entry(path.to_path_buf()).or_insert_with(|| {
            phongc_mesh::texture::load_texture(path)
                .ok()
                .map(|t| ImageFacts {
                    normal_map: phongc_mesh::texture::looks_like_normal_map(&t),
                    srgb_encoded_normal_map:
                        phongc_mesh::texture::looks_like_srgb_encoded_normal_map(&t),
                    transparent: t.texels.iter().any(|t| t[3] < 255),
                    binary_share: binary_shares(&t.texels),
                })
        })
    }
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
            escape_warning(eval, site, dir, &path, &format!("`{shown}` line {line}"));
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
    let mut taken = HashSet::new();
    let mut parts = Vec::new();
    for part in read.parts {
        let name = unique_name(part.material.as_deref().unwrap_or("default"), &mut taken);
        // The part's library material (and its library), looked up once: its `-s` and `-o`
        // move the part's texture coordinates whichever material draws it.
        let library_material = part.material.as_ref().and_then(|written| {
            libs.iter()
                .find_map(|(path, file)| file.material(written).map(|m| (path, m)))
        });
        let transform = library_material.and_then(|(_, m)| uv_transform(m));
        let (material, unlit) = match &part.material {
            None => {
                eval.diagnostics.push(not_applied(
                    site,
                    format!(
                        "`{shown}` line {}: faces before any `usemtl` get OpenGL's default material (kd 0.8, ka 0.2)",
                        part.line
                    ),
                ));
                (default_material("default"), false)
            }
            Some(written) => match library_material {
                // The program's material of the part's name (what `phongc import` writes
                // for this one) replaces the library's coefficients; the part stays unlit
                // where the library says `illum 0`.
                Some((path, m)) => match materials.lookup(&name) {
                    Lookup::Found(own) if !own.builtin => {
                        (own.clone(), matches!(m.illum, Some((0, _))))
                    }
                    _ => convert(eval, site, (path, m), root, &mut libraries.images)?,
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
fn join(dir: &Path, name: &str) -> PathBuf {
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
fn beside(dir: &Path, name: &str) -> Option<PathBuf> {
    let file = name.rsplit(['/', '\\']).next()?;
    let path = dir.join(file);
    (file != name && !file.is_empty() && path.is_file()).then_some(path)
}

/// A W0005 where `path` lies outside `dir` (absolute, or climbing out with `..`): read,
/// but said, since a model's files normally sit beside it.
fn escape_warning(eval: &mut Evaluator<'_>, site: Site, dir: &Path, path: &Path, from: &str) {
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
        eval.diagnostics.push(not_applied(
            site,
            format!(
                "{from} names `{}`, outside the model's directory `{}`; it is read",
                path.display(),
                dir.display()
            ),
        ));
    }
}

fn not_applied(site: Site, message: String) -> Diagnostic {
    Diagnostic::new(
        Code::MaterialLibraryNotApplied,
        message,
        site.mesh,
        "in this mesh's materials",
    )
}

fn default_material(name: &str) -> Material {
    Material {
        name: name.to_string(),
        builtin: false,
        emissive: Coefficient::Constant([0.0; 3]),
        ambient: Coefficient::Constant(DEFAULT_AMBIENT),
        diffuse: Coefficient::Constant(DEFAULT_DIFFUSE),
        specular: Coefficient::Constant([0.0; 3]),
        shininess: 0.0,
        alpha: 1.0,
        normal_map: None,
        shininess_map: None,
        bump_map: None,
        alpha_map: None,
        alpha_cutoff: None,
    }
}

/// `name` as an identifier of the language: every character that is not an ASCII letter,
/// digit or `_` becomes `_`, and a name that does not start with a letter or `_` gets
/// `m_` before it.
fn identifier(name: &str) -> String {
    // Blender's `newmtl` with no name.
    if name.is_empty() {
        return "unnamed".to_string();
    }
    let mut id: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !id.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        id.insert_str(0, "m_");
    }
    id
}

/// `name` as an identifier, unique among `taken`.
fn unique_name(name: &str, taken: &mut HashSet<String>) -> String {
    let base = identifier(name);
    let mut candidate = base.clone();
    let mut n = 2;
    while !taken.insert(candidate.clone()) {
        candidate = format!("{base}_{n}");
        n += 1;
    }
    candidate
}

/// A map's `-s` and `-o` on u and v (w has no use on a 2D map), in OBJ's texture space
/// (v up): (u, v) → (u · su + ou, v · sv + ov).
#[derive(Clone, Copy, Debug, PartialEq)]
struct UvTransform {
    scale: [f64; 2],
    offset: [f64; 2],
}

impl UvTransform {
    fn of(options: &phongc_mesh::MapOptions) -> Option<UvTransform> {
        let t = UvTransform {
            scale: [options.scale[0], options.scale[1]],
            offset: [options.offset[0], options.offset[1]],
        };
        (t.scale != [1.0; 2] || t.offset != [0.0; 2]).then_some(t)
    }

    /// The texture coordinates of `mesh` moved by the transform. phongc's v points down
    /// (v = 1 − v of the OBJ), so v is flipped, transformed and flipped back.
    fn apply(self, mesh: &mut phongc_mesh::MeshData) {
        for uv in &mut mesh.uvs {
            let u = f64::from(uv[0]) * self.scale[0] + self.offset[0];
            let v = (1.0 - f64::from(uv[1])) * self.scale[1] + self.offset[1];
            *uv = [u as f32, (1.0 - v) as f32];
        }
    }
}

/// The texture transform of a library material: the `-s` and `-o` of its first applied
/// map (`map_Kd`, `map_Ka`, `map_Ke`, `map_Ks`) that has them. Texture coordinates are the part's, so one
/// transform serves the material's maps; a map that asks for another is warned about.
fn uv_transform(m: &MtlMaterial) -> Option<UvTransform> {
    m.maps
        .iter()
        .filter(|map| {
            matches!(
                map.kind,
                MapKind::Diffuse | MapKind::Ambient | MapKind::Emissive | MapKind::Specular
            )
        })
        .find_map(|map| UvTransform::of(&map.options))
}

/// The program's form of the library material `m` of `library`, and whether it is
/// unlit; `None` after reporting a map whose file is missing.
fn convert(
    eval: &mut Evaluator<'_>,
    site: Site,
    (library, m): (&Path, &MtlMaterial),
    root: Option<&crate::Confinement>,
    images: &mut Images,
) -> Option<(Material, bool)> {
    let at = |line: u32| format!("`{}` line {line}", library.display());
    let warn = |eval: &mut Evaluator<'_>, message: String| {
        eval.diagnostics.push(not_applied(site, message));
    };
    let dir = library.parent().unwrap_or(Path::new(""));
    let colour = |eval: &mut Evaluator<'_>, c: Option<Rgb>, default: Rgb, what: &str| {
        let c = c.unwrap_or(default);
        if c.iter().any(|&x| x < 0.0) {
            eval.diagnostics.push(not_applied(
                site,
                format!(
                    "{}: material `{}` has a negative {what}; it is taken as 0",
                    at(m.line),
                    m.name
                ),
            ));
        }
        c.map(|x| x.max(0.0))
    };
    let diffuse_map = m.map(MapKind::Diffuse);
    let kd = colour(
        eval,
        m.diffuse,
        if diffuse_map.is_some() {
            [1.0; 3]
        } else {
            DEFAULT_DIFFUSE
        },
        "Kd",
    );
    let ka = colour(eval, m.ambient, DEFAULT_AMBIENT, "Ka");
    // A map without its colour is the map itself (its colour taken as 1).
    let mapped = |kind| {
        if m.map(kind).is_some() {
            [1.0; 3]
        } else {
            [0.0; 3]
        }
    };
    let mut ks = colour(eval, m.specular, mapped(MapKind::Specular), "Ks");
    let ke = colour(eval, m.emissive, mapped(MapKind::Emissive), "Ke");
    let mut unlit = false;
    match m.illum {
        None | Some((2, _)) => {}
        Some((0, _)) => unlit = true,
        Some((1, _)) => ks = [0.0; 3],
        Some((n @ 3..=10, line)) => warn(
            eval,
            format!(
                "{}: illum {n} (reflection, refraction or ray tracing) is drawn as illum 2, Blinn-Phong",
                at(line)
            ),
        ),
        Some((n, line)) => warn(
            eval,
            format!(
                "{}: illum {n} is not one of MTL's models 0 to 10; it is drawn as illum 2",
                at(line)
            ),
        ),
    }
    if m.shininess.unwrap_or(0.0) <= 0.0 && ks != [0.0; 3] {
        warn(
            eval,
            format!(
                "{}: material `{}` has `Ks` but `Ns 0`: with exponent 0 the specular term is Ks wherever the light reaches (write `Ks 0 0 0` for no highlight)",
                at(m.line),
                m.name
            ),
        );
    }
    let alpha = alpha(eval, site, m, &at);
    let mut material = Material {
        name: m.name.clone(),
        builtin: false,
        emissive: Coefficient::Constant(ke),
        ambient: Coefficient::Constant(ka),
        diffuse: Coefficient::Constant(kd),
        specular: Coefficient::Constant(ks),
        shininess: m.shininess.unwrap_or(0.0).max(0.0),
        alpha,
        normal_map: None,
        shininess_map: None,
        bump_map: None,
        alpha_map: None,
        alpha_cutoff: None,
    };
    let mut ok = true;
    for map in &m.maps {
        let mut path = join(dir, &map.file);
        // Exporters write the path the texture had on the author's machine (Blender:
        // `map_Kd C:/Leaves.png`); the file shipped beside the MTL is the one meant.
        if !path.exists()
            && let Some(beside) = beside(dir, &map.file)
        {
            warn(
                eval,
                format!(
                    "{}: `{}` names `{}`, which is not there; `{}` beside the MTL is read",
                    at(map.line),
                    map.statement,
                    map.file,
                    beside.display()
                ),
            );
            path = beside;
        }
        // Reported below, where the map is applied; a refused file is never opened.
        let refused = crate::confine::refuse(root, &path, site.mesh);
        // A normal map given as a bump map (Blender writes them so) is read as one, and
        // said to be: a `.phong` material of the part's name overrides it.
        let bump_facts = (map.kind == MapKind::Bump && refused.is_none())
            .then(|| images.facts(&path))
            .flatten();
        let bump_as_normal = bump_facts.is_some_and(|f| f.normal_map);
        let target = match map.kind {
            MapKind::Diffuse => Some((Slot::Diffuse, kd)),
            MapKind::Ambient => Some((Slot::Ambient, ka)),
            MapKind::Emissive => Some((Slot::Emissive, ke)),
            MapKind::Specular => Some((Slot::Specular, ks)),
            MapKind::Normal => Some((Slot::Normal, [1.0; 3])),
            MapKind::Shininess => Some((Slot::Shininess, [1.0; 3])),
            MapKind::Dissolve => Some((Slot::Dissolve, [1.0; 3])),
            MapKind::Bump if bump_as_normal => Some((Slot::Normal, [1.0; 3])),
            MapKind::Bump => Some((Slot::Bump, [1.0; 3])),
            _ => None,
        };
        // MTL multiplies a colour map by its colour: under a colour of 0 0 0 (Blender
        // writes `Ks 0` beside a `map_Ks`; LearnOpenGL's models `Ka 0` beside a `map_Ka`)
        // or `illum 1`'s missing specular term it draws nothing, and is said not to.
        if let Some((slot, colour)) = target
            && colour == [0.0; 3]
            && let Some(name) = slot.colour_name()
        {
            let why = if slot == Slot::Specular && matches!(m.illum, Some((1, _))) {
                "`illum 1` has no specular term".to_string()
            } else {
                format!(
                    "MTL multiplies it by `{name}`, which material `{}` sets to 0 0 0 (`{name} 1 1 1` draws the map as it is)",
                    m.name
                )
            };
            warn(
                eval,
                format!("{}: `{}` has no effect: {why}", at(map.line), map.statement),
            );
            continue;
        }
        // One stored sRGB-encoded is neither a height map nor, read linearly, the normal
        // map it was: drawn as a height map, with a word on what to do.
        if bump_facts.is_some_and(|f| f.srgb_encoded_normal_map) {
            warn(
                eval,
                format!(
                    "{}: `{}` looks like a tangent-space normal map stored sRGB-encoded (its mean colour is near (0.735, 0.735, 1), an unperturbed normal's (0.5, 0.5, 1) encoded): data maps are read linearly, so it is drawn as a height map; save it with linear values and name it with `norm`",
                    at(map.line),
                    map.statement
                ),
            );
        }
        if bump_as_normal {
            warn(
                eval,
                format!(
                    "{}: `{}` names a tangent-space normal map, not a height map (its mean colour is near (0.5, 0.5, 1)); it is applied as `norm` (a `.phong` material named `{}` overrides it)",
                    at(map.line),
                    map.statement,
                    m.name
                ),
            );
        }
        let Some((slot, scale)) = target else {
            warn(
                eval,
                format!(
                    "{}: `{}` is not applied (phongc reads the Kd, Ka, Ke, Ks, Ns and d maps, and normal and bump maps)",
                    at(map.line),
                    map.statement
                ),
            );
            continue;
        };
        let o = &map.options;
        let mut unapplied: Vec<String> = o.ignored.clone();
        // The material's one transform moves the part's texture coordinates; a map that
        // asks for another cannot have it. An image has no w: the third number of `-o`
        // and `-s` (`-s 2 3 0`, as some writers put it) moves nothing, and is no loss.
        let transform = UvTransform::of(o);
        let other = transform.is_some() && transform != uv_transform(m);
        if other && o.offset[..2] != [0.0; 2] {
            unapplied.push("-o".into());
        }
        if other && o.scale[..2] != [1.0; 2] {
            unapplied.push("-s".into());
        }
        if o.bump_multiplier.is_some() && slot != Slot::Bump {
            unapplied.push("-bm".into());
        }
        if let Some(channel) = o.channel
            && scalar_channel(channel, slot).is_none()
        {
            unapplied.push("-imfchan".into());
        }
        if !unapplied.is_empty() {
            warn(
                eval,
                format!(
                    "{}: the options {} of `{}` are not applied",
                    at(map.line),
                    unapplied
                        .iter()
                        .map(|u| format!("`{u}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    map.statement
                ),
            );
        }
        if let Some(d) = refused {
            ok = false;
            eval.diagnostics.push(d);
            continue;
        }
        escape_warning(eval, site, dir, &path, &at(map.line));
        let problem = if path.is_file() {
            phongc_mesh::texture::texture_size(&path)
                .err()
                .map(|e| format!("cannot be used: {e}"))
        } else {
            Some(format!("`{}` not found", path.display()))
        };
        if let Some(problem) = problem {
            ok = false;
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::MissingFile,
                    format!(
                        "the texture of {} `{}` {problem}",
                        at(map.line),
                        map.statement
                    ),
                    site.mesh,
                    "in this mesh's materials",
                )
                .with_help(
                    "a map's path is relative to its MTL file; phongc decodes PNG, JPEG and TGA",
                ),
            );
            continue;
        }
        let addressing = if o.clamp {
            crate::program::Addressing::ClampToEdge
        } else {
            crate::program::Addressing::Repeat
        };
        let coefficient = match slot {
            Slot::Diffuse => &mut material.diffuse,
            Slot::Ambient => &mut material.ambient,
            Slot::Emissive => &mut material.emissive,
            Slot::Specular => &mut material.specular,
            Slot::Normal => {
                material.normal_map = Some(crate::program::DataMap {
                    path: path.into(),
                    addressing,
                });
                continue;
            }
            // `-bm` scales the height (1 where not given), read from the channel
            // `-imfchan` names, else (Bourke's default) the luminance.
            Slot::Bump => {
                material.bump_map = Some(crate::program::BumpMap {
                    map: crate::program::DataMap {
                        path: path.into(),
                        addressing,
                    },
                    scale: o.bump_multiplier.unwrap_or(1.0),
                    channel: o
                        .channel
                        .and_then(|c| scalar_channel(c, slot))
                        .unwrap_or(crate::program::Channel::Luminance),
                });
                continue;
            }
            // MTL multiplies the map by `d`, read from the channel `-imfchan` names. Without
            // one, an image with transparency holds it in its alpha (a decal's matte, as
            // Bourke has it); an opaque mask in its luminance (his scalar default).
            Slot::Dissolve => {
                let channel = o
                    .channel
                    .and_then(|c| scalar_channel(c, slot))
                    .unwrap_or_else(|| {
                        let transparent = images.facts(&path).is_some_and(|f| f.transparent);
                        if transparent {
                            crate::program::Channel::Alpha
                        } else {
                            crate::program::Channel::Luminance
                        }
                    });
                // A binary mask (foliage, a fence) is a cut-out, as glTF's exporters and
                // the engines that read such files draw it: blended, its overlapping
                // quads would depend on their order.
                let share = images
                    .facts(&path)
                    .map_or(0.0, |f| f.binary_share[channel_index(channel)]);
                if share >= BINARY_MASK_SHARE {
                    material.alpha_cutoff = Some(MTL_CUTOFF);
                    warn(
                        eval,
                        format!(
                            "{}: `{}` is a binary mask ({:.0}% of its texels are 0 or 1): drawn as a cut-out, `alpha_cutoff = {MTL_CUTOFF}`; a `.phong` material named `{}` overrides it",
                            at(map.line),
                            map.statement,
                            100.0 * share,
                            m.name
                        ),
                    );
                }
                material.alpha_map = Some(crate::program::ScalarMap {
                    map: crate::program::DataMap {
                        path: path.into(),
                        addressing,
                    },
                    channel,
                });
                continue;
            }
            // MTL multiplies the map by `Ns`, read from the channel `-imfchan` names (the
            // luminance without one). Blender writes a glTF roughness map so
            // (`map_Ns -imfchan g`): read as the MTL says, n = Ns × roughness.
            Slot::Shininess => {
                material.shininess_map = Some(crate::program::ScalarMap {
                    map: crate::program::DataMap {
                        path: path.into(),
                        addressing,
                    },
                    channel: o
                        .channel
                        .and_then(|c| scalar_channel(c, slot))
                        .unwrap_or(crate::program::Channel::Luminance),
                });
                continue;
            }
        };
        *coefficient = Coefficient::Texture {
            path: path.into(),
            scale,
            addressing,
        };
    }
    // tinyobjloader's and assimp's test libraries hold such materials: every part they
    // name draws black, as an all-zero `.phong` material would.
    if crate::materials::is_black(&material) {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::Suspicious,
                format!(
                    "{}: material `{}` is black: its Ka, Kd, Ks and Ke are all 0 0 0, with no map that counts",
                    at(m.line),
                    m.name
                ),
                site.mesh,
                "in this mesh's materials",
            )
            .with_help(format!(
                "give `{}` a `Kd` (e.g. `Kd 0.8 0.8 0.8`), or a `.phong` material of that name",
                m.name
            )),
        );
    }
    ok.then_some((material, unlit))
}

/// The channel `-imfchan` makes a map of `slot` read, where phongc reads that one: red,
/// green, blue, matte (alpha) or luminance for the scalar maps (`map_d`, `map_Ns`,
/// `bump`). Colour and normal maps read every channel, and no map has a depth.
fn scalar_channel(channel: MapChannel, slot: Slot) -> Option<crate::program::Channel> {
    use crate::program::Channel as C;
    if !matches!(slot, Slot::Dissolve | Slot::Shininess | Slot::Bump) {
        return None;
    }
    match channel {
        MapChannel::Red => Some(C::Red),
        MapChannel::Green => Some(C::Green),
        MapChannel::Blue => Some(C::Blue),
        MapChannel::Matte => Some(C::Alpha),
        MapChannel::Luminance => Some(C::Luminance),
        MapChannel::Depth => None,
    }
}

/// What a map of an MTL material is applied to.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Slot {
    Diffuse,
    Ambient,
    Emissive,
    Specular,
    Normal,
    Shininess,
    Bump,
    Dissolve,
}

impl Slot {
    /// The MTL colour a colour map of this slot is multiplied by; none for a data map.
    fn colour_name(self) -> Option<&'static str> {
        match self {
            Slot::Diffuse => Some("Kd"),
            Slot::Ambient => Some("Ka"),
            Slot::Emissive => Some("Ke"),
            Slot::Specular => Some("Ks"),
            _ => None,
        }
    }
}

/// The alpha of `m`: `d`, else 1 − `Tr`; a `Tr` that would make the material invisible
/// is read as opaque (Meshlab writes `Tr 1` for opaque), with a warning.
fn alpha(eval: &mut Evaluator<'_>, site: Site, m: &MtlMaterial, at: &dyn Fn(u32) -> String) -> f64 {
    let mut warn = |message: String| eval.diagnostics.push(not_applied(site, message));
    let clamped = |a: f64, line: u32, warn: &mut dyn FnMut(String)| {
        if !(0.0..=1.0).contains(&a) {
            warn(format!(
                "{}: opacity {a} is outside 0..1; it is clamped",
                at(line)
            ));
        }
        a.clamp(0.0, 1.0)
    };
    let alpha = match (m.dissolve, m.transparency) {
        (Some((d, line)), tr) => {
            if let Some((tr, tr_line)) = tr
                && (d - (1.0 - tr)).abs() > 1e-6
            {
                warn(format!(
                    "{}: `d {d}` and {}: `Tr {tr}` disagree; `d` is used",
                    at(line),
                    at(tr_line)
                ));
            }
            clamped(d, line, &mut warn)
        }
        (None, Some((tr, line))) if tr >= 1.0 => {
            warn(format!(
                "{}: `Tr {tr}` would make material `{}` invisible; it is read as opaque, as Meshlab means it (write `d 0` for an invisible material)",
                at(line),
                m.name
            ));
            1.0
        }
        (None, Some((tr, line))) => clamped(1.0 - tr, line, &mut warn),
        (None, None) => 1.0,
    };
    if alpha == 0.0 {
        warn(format!(
            "{}: material `{}` is fully transparent (`d 0`): its part is invisible",
            at(m.line),
            m.name
        ));
    }
    alpha
}

/// A material library written as `.phong` materials: what `phongc import` prints.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The `.phong` text: one `material` per library material, each named as
    /// `material = mtl` looks it up (the MTL name as an identifier), with texture paths
    /// relative to the library's directory.
    pub text: String,
    /// What the conversion read but did not apply (the W0005 and E0021 messages).
    pub notes: Vec<String>,
}

/// The materials of the MTL library at `path` as `.phong` text: drawn in place of the
/// library's (`material = mtl` takes a program material of a part's name first), they
/// give the same image, and they can be edited.
pub fn import_mtl(path: &Path) -> Result<Imported, MtlError> {
    let file = read_mtl(path)?;
    let mut diagnostics = Vec::new();
    let mut eval = Evaluator {
        diagnostics: &mut diagnostics,
        dir: None,
        root: None,
    };
    let nowhere = Span::new(0, 0, 0);
    let site = Site {
        mesh: nowhere,
        material: nowhere,
    };
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut text = format!(
        "// Imported from `{}` by `phongc import`.\n\
         // Texture paths are relative to its directory: keep this file beside it. Each\n\
         // name is the MTL name as an identifier, which `material = mtl` takes in place\n\
         // of the library's material of that name.\n",
        path.display()
    );
    for warning in &file.warnings {
        eval.diagnostics
            .push(not_applied(site, format!("{warning}")));
    }
    let mut taken = HashSet::new();
    let mut images = Images::default();
    for m in &file.materials {
        let name = unique_name(&m.name, &mut taken);
        let Some((material, unlit)) = convert(&mut eval, site, (path, m), None, &mut images) else {
            text.push_str(&format!(
                "\n// `{}`: not imported (a map file cannot be used)\n",
                m.name
            ));
            continue;
        };
        let file = |path: &Path, addressing: &crate::program::Addressing| {
            let relative = path.strip_prefix(dir).unwrap_or(path);
            let mode = match addressing {
                crate::program::Addressing::Repeat => "",
                crate::program::Addressing::ClampToEdge => ", clamp",
            };
            format!("\"{}\"{mode}", relative.display())
        };
        let coefficient = |c: &Coefficient| match c {
            Coefficient::Constant(v) | Coefficient::VertexColor(v) => rgb(*v),
            Coefficient::Texture {
                path,
                scale,
                addressing,
            } => format!("{} * texture({})", rgb(*scale), file(path, addressing)),
        };
        text.push('\n');
        if name != m.name {
            match m.name.as_str() {
                "" => text.push_str("// the library's material with no name (`newmtl` alone)\n"),
                name => text.push_str(&format!("// `{name}` in the library\n")),
            }
        }
        if unlit {
            text.push_str("// illum 0: `material = mtl` draws this part unlit\n");
        }
        if let Some(t) = uv_transform(m) {
            text.push_str(&format!(
                "// its map's -s {} {} -o {} {} move the part's texture coordinates (kept by `material = mtl`)\n",
                t.scale[0], t.scale[1], t.offset[0], t.offset[1]
            ));
        }
        let mut normal = material.normal_map.as_ref().map_or(String::new(), |n| {
            format!(
                "    normal = normal_map({})\n",
                file(&n.path, &n.addressing)
            )
        });
        if let Some(b) = &material.bump_map {
            normal.push_str(&format!(
                "    bump = bump_map({}, {:?}{}{})\n",
                file(&b.map.path, &crate::program::Addressing::Repeat),
                b.scale,
                match b.map.addressing {
                    crate::program::Addressing::Repeat => "",
                    crate::program::Addressing::ClampToEdge => ", clamp",
                },
                match b.channel {
                    crate::program::Channel::Red => String::new(),
                    other => format!(", {}", other.keyword()),
                }
            ));
        }
        // A number, or a number times its map: `texture(…)` reads `default` (a shininess
        // map's red, an opacity map's alpha); another channel is named.
        let scalar = |n: f64, map: &Option<crate::program::ScalarMap>, default| match map {
            Some(m) => format!(
                "{n:?} * texture({}{})",
                file(&m.map.path, &m.map.addressing),
                if m.channel == default {
                    String::new()
                } else {
                    format!(", {}", m.channel.keyword())
                }
            ),
            None => format!("{n:?}"),
        };
        let shininess = scalar(
            material.shininess,
            &material.shininess_map,
            crate::program::Channel::Red,
        );
        let alpha = scalar(
            material.alpha,
            &material.alpha_map,
            crate::program::Channel::Alpha,
        );
        let cutoff = material
            .alpha_cutoff
            .map_or(String::new(), |c| format!("    alpha_cutoff = {c:?}\n"));
        text.push_str(&format!(
            "material {name} {{\n    emissive = {}\n    ambient = {}\n    diffuse = {}\n    specular = {}\n    shininess = {shininess}\n    alpha = {alpha}\n{cutoff}{normal}}}\n",
            coefficient(&material.emissive),
            coefficient(&material.ambient),
            coefficient(&material.diffuse),
            coefficient(&material.specular),
        ));
    }
    Ok(Imported {
        text,
        notes: diagnostics.into_iter().map(|d| d.message).collect(),
    })
}

fn rgb(c: Rgb) -> String {
    format!("rgb({:?}, {:?}, {:?})", c[0], c[1], c[2])
}
