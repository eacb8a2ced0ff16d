//! One MTL material as the program's: its colours, `illum`, `d` and maps, with a W0005
//! for what is read but not applied and for what is read one of two ways.

use super::images::{BINARY_MASK_SHARE, Images, channel_index};
use super::{Site, beside, escape_warning, join, not_applied};
use crate::program::{Coefficient, Material, Rgb};
use phongc_front::{Code, Diagnostic};
use phongc_mesh::{MapChannel, MapKind, MtlMaterial};
use std::path::Path;

/// OpenGL's default material, for what a library leaves out and for faces before any
/// `usemtl`: ka 0.2, kd 0.8, no specular, no emission.
const DEFAULT_AMBIENT: Rgb = [0.2; 3];
const DEFAULT_DIFFUSE: Rgb = [0.8; 3];

/// The cutoff a binary `map_d` is drawn with (docs/language.md "Cut-outs"): halfway, so
/// that a mask's filtered edge is cut where the texel centres' values change.
const MTL_CUTOFF: f64 = 0.5;

pub(super) fn default_material(name: &str) -> Material {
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
/// A map's `-s` and `-o` on u and v (w has no use on a 2D map), in OBJ's texture space
/// (v up): (u, v) → (u · su + ou, v · sv + ov).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct UvTransform {
    pub scale: [f64; 2],
    pub offset: [f64; 2],
}

impl UvTransform {
    pub(super) fn of(options: &phongc_mesh::MapOptions) -> Option<UvTransform> {
        let t = UvTransform {
            scale: [options.scale[0], options.scale[1]],
            offset: [options.offset[0], options.offset[1]],
        };
        (t.scale != [1.0; 2] || t.offset != [0.0; 2]).then_some(t)
    }

    /// The texture coordinates of `mesh` moved by the transform. phongc's v points down
    /// (v = 1 − v of the OBJ), so v is flipped, transformed and flipped back.
    pub(super) fn apply(self, mesh: &mut phongc_mesh::MeshData) {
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
pub(super) fn uv_transform(m: &MtlMaterial) -> Option<UvTransform> {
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
pub(super) fn convert(
    diagnostics: &mut Vec<Diagnostic>,
    site: Site,
    (library, m): (&Path, &MtlMaterial),
    root: Option<&crate::Confinement>,
    images: &mut Images,
) -> Option<(Material, bool)> {
    let at = |line: u32| format!("`{}` line {line}", library.display());
    let warn = |diagnostics: &mut Vec<Diagnostic>, message: String| {
        diagnostics.push(not_applied(site, message));
    };
    let colour = |diagnostics: &mut Vec<Diagnostic>, c: Option<Rgb>, default: Rgb, what: &str| {
        let c = c.unwrap_or(default);
        if c.iter().any(|&x| x < 0.0) {
            diagnostics.push(not_applied(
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
        diagnostics,
        m.diffuse,
        if diffuse_map.is_some() {
            [1.0; 3]
        } else {
            DEFAULT_DIFFUSE
        },
        "Kd",
    );
    let ka = colour(diagnostics, m.ambient, DEFAULT_AMBIENT, "Ka");
    // A map without its colour is the map itself (its colour taken as 1).
    let mapped = |kind| {
        if m.map(kind).is_some() {
            [1.0; 3]
        } else {
            [0.0; 3]
        }
    };
    let mut ks = colour(diagnostics, m.specular, mapped(MapKind::Specular), "Ks");
    let ke = colour(diagnostics, m.emissive, mapped(MapKind::Emissive), "Ke");
    let mut unlit = false;
    match m.illum {
        None | Some((2, _)) => {}
        Some((0, _)) => unlit = true,
        Some((1, _)) => ks = [0.0; 3],
        Some((n @ 3..=10, line)) => warn(
            diagnostics,
            format!(
                "{}: illum {n} (reflection, refraction or ray tracing) is drawn as illum 2, Blinn-Phong",
                at(line)
            ),
        ),
        Some((n, line)) => warn(
            diagnostics,
            format!(
                "{}: illum {n} is not one of MTL's models 0 to 10; it is drawn as illum 2",
                at(line)
            ),
        ),
    }
    if m.shininess.unwrap_or(0.0) <= 0.0 && ks != [0.0; 3] {
        warn(
            diagnostics,
            format!(
                "{}: material `{}` has `Ks` but `Ns 0`: with exponent 0 the specular term is Ks wherever the light reaches (write `Ks 0 0 0` for no highlight)",
                at(m.line),
                m.name
            ),
        );
    }
    let alpha = alpha(diagnostics, site, m, &at);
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
    let colours = [kd, ka, ke, ks];
    let mut ok = true;
    for map in &m.maps {
        ok &= apply_map(
            diagnostics,
            (site, root),
            (library, m),
            map,
            (&mut material, colours),
            images,
        );
    }
    warn_if_black(diagnostics, site, &at(m.line), &material);
    ok.then_some((material, unlit))
}

/// `map` of `m` applied to `material`, whose colours before any map were `colours` (Kd,
/// Ka, Ke, Ks); `false` after reporting a file that cannot be used.
fn apply_map(
    diagnostics: &mut Vec<Diagnostic>,
    (site, root): (Site, Option<&crate::Confinement>),
    (library, m): (&Path, &MtlMaterial),
    map: &phongc_mesh::TextureMap,
    (material, [kd, ka, ke, ks]): (&mut Material, [Rgb; 4]),
    images: &mut Images,
) -> bool {
    let at = |line: u32| format!("`{}` line {line}", library.display());
    let warn = |diagnostics: &mut Vec<Diagnostic>, message: String| {
        diagnostics.push(not_applied(site, message));
    };
    let dir = library.parent().unwrap_or(Path::new(""));
    let mut path = join(dir, &map.file);
    // Exporters write the path the texture had on the author's machine (Blender:
    // `map_Kd C:/Leaves.png`); the file shipped beside the MTL is the one meant.
    if !path.exists()
        && let Some(beside) = beside(dir, &map.file)
    {
        warn(
            diagnostics,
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
        MapKind::Diffuse => Some((MapTarget::Diffuse, kd)),
        MapKind::Ambient => Some((MapTarget::Ambient, ka)),
        MapKind::Emissive => Some((MapTarget::Emissive, ke)),
        MapKind::Specular => Some((MapTarget::Specular, ks)),
        MapKind::Normal => Some((MapTarget::Normal, [1.0; 3])),
        MapKind::Shininess => Some((MapTarget::Shininess, [1.0; 3])),
        MapKind::Dissolve => Some((MapTarget::Dissolve, [1.0; 3])),
        MapKind::Bump if bump_as_normal => Some((MapTarget::Normal, [1.0; 3])),
        MapKind::Bump => Some((MapTarget::Bump, [1.0; 3])),
        _ => None,
    };
    // MTL multiplies a colour map by its colour: under a colour of 0 0 0 (Blender
    // writes `Ks 0` beside a `map_Ks`; LearnOpenGL's models `Ka 0` beside a `map_Ka`)
    // or `illum 1`'s missing specular term it draws nothing, and is said not to.
    if let Some((target, colour)) = target
        && colour == [0.0; 3]
        && let Some(name) = target.colour_name()
    {
        let why = if target == MapTarget::Specular && matches!(m.illum, Some((1, _))) {
            "`illum 1` has no specular term".to_string()
        } else {
            format!(
                "MTL multiplies it by `{name}`, which material `{}` sets to 0 0 0 (`{name} 1 1 1` draws the map as it is)",
                m.name
            )
        };
        warn(
            diagnostics,
            format!("{}: `{}` has no effect: {why}", at(map.line), map.statement),
        );
        return true;
    }
    // A shininess map shapes a highlight the material does not have: read (a `.phong`
    // material of the part's name that gives it a specular term takes it), and said.
    if matches!(target, Some((MapTarget::Shininess, _))) && ks == [0.0; 3] {
        let why = if matches!(m.illum, Some((1, _))) {
            "`illum 1` has no specular term".to_string()
        } else {
            format!(
                "material `{}` has no specular term (`Ks` is 0 0 0), whose exponent it would scale",
                m.name
            )
        };
        warn(
            diagnostics,
            format!("{}: `{}` has no effect: {why}", at(map.line), map.statement),
        );
    }
    // One stored sRGB-encoded is neither a height map nor, read linearly, the normal
    // map it was: drawn as a height map, with a word on what to do.
    if bump_facts.is_some_and(|f| f.srgb_encoded_normal_map) {
        warn(
            diagnostics,
            format!(
                "{}: `{}` looks like a tangent-space normal map stored sRGB-encoded (its mean colour is near (0.735, 0.735, 1), an unperturbed normal's (0.5, 0.5, 1) encoded): data maps are read linearly, so it is drawn as a height map; save it with linear values and name it with `norm`",
                at(map.line),
                map.statement
            ),
        );
    }
    if bump_as_normal {
        warn(
            diagnostics,
            format!(
                "{}: `{}` names a tangent-space normal map, not a height map (its mean colour is near (0.5, 0.5, 1)); it is applied as `norm` (a `.phong` material named `{}` overrides it)",
                at(map.line),
                map.statement,
                m.name
            ),
        );
    }
    let Some((target, scale)) = target else {
        warn(
            diagnostics,
            format!(
                "{}: `{}` is not applied (phongc reads the Kd, Ka, Ke, Ks, Ns and d maps, and normal and bump maps)",
                at(map.line),
                map.statement
            ),
        );
        return true;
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
    if o.bump_multiplier.is_some() && target != MapTarget::Bump {
        unapplied.push("-bm".into());
    }
    if let Some(channel) = o.channel
        && scalar_channel(channel, target).is_none()
    {
        unapplied.push("-imfchan".into());
    }
    if !unapplied.is_empty() {
        warn(
            diagnostics,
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
        diagnostics.push(d);
        return false;
    }
    escape_warning(diagnostics, site, dir, &path, &at(map.line));
    let problem = if path.is_file() {
        phongc_mesh::texture::texture_size(&path)
            .err()
            .map(|e| format!("cannot be used: {e}"))
    } else {
        Some(format!("`{}` not found", path.display()))
    };
    if let Some(problem) = problem {
        diagnostics.push(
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
        return false;
    }
    set_map(
        diagnostics,
        site,
        (library, m, map),
        material,
        (target, scale),
        path,
        images,
    );
    true
}

/// The file `path` of `map` (applied to `target`, a colour map times `scale`) set in
/// `material`.
fn set_map(
    diagnostics: &mut Vec<Diagnostic>,
    site: Site,
    (library, m, map): (&Path, &MtlMaterial, &phongc_mesh::TextureMap),
    material: &mut Material,
    (target, scale): (MapTarget, Rgb),
    path: std::path::PathBuf,
    images: &mut Images,
) {
    let o = &map.options;
    let at = |line: u32| format!("`{}` line {line}", library.display());
    let warn = |diagnostics: &mut Vec<Diagnostic>, message: String| {
        diagnostics.push(not_applied(site, message));
    };
    let addressing = if o.clamp {
        crate::program::Addressing::ClampToEdge
    } else {
        crate::program::Addressing::Repeat
    };
    let coefficient = match target {
        MapTarget::Diffuse => &mut material.diffuse,
        MapTarget::Ambient => &mut material.ambient,
        MapTarget::Emissive => &mut material.emissive,
        MapTarget::Specular => &mut material.specular,
        MapTarget::Normal => {
            material.normal_map = Some(crate::program::DataMap {
                path: path.into(),
                addressing,
            });
            return;
        }
        // `-bm` scales the height (1 where not given), read from the channel
        // `-imfchan` names, else (Bourke's default) the luminance.
        MapTarget::Bump => {
            material.bump_map = Some(crate::program::BumpMap {
                map: crate::program::DataMap {
                    path: path.into(),
                    addressing,
                },
                scale: o.bump_multiplier.unwrap_or(1.0),
                channel: o
                    .channel
                    .and_then(|c| scalar_channel(c, target))
                    .unwrap_or(crate::program::Channel::Luminance),
            });
            return;
        }
        // MTL multiplies the map by `d`, read from the channel `-imfchan` names. Without
        // one, an image with transparency holds it in its alpha (a decal's matte, as
        // Bourke has it); an opaque mask in its luminance (his scalar default).
        MapTarget::Dissolve => {
            let channel = o
                .channel
                .and_then(|c| scalar_channel(c, target))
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
                    diagnostics,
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
            return;
        }
        // MTL multiplies the map by `Ns`, read from the channel `-imfchan` names (the
        // luminance without one). Blender writes a glTF roughness map so
        // (`map_Ns -imfchan g`): read as the MTL says, n = Ns × roughness.
        MapTarget::Shininess => {
            material.shininess_map = Some(crate::program::ScalarMap {
                map: crate::program::DataMap {
                    path: path.into(),
                    addressing,
                },
                channel: o
                    .channel
                    .and_then(|c| scalar_channel(c, target))
                    .unwrap_or(crate::program::Channel::Luminance),
            });
            return;
        }
    };
    *coefficient = Coefficient::Texture {
        path: path.into(),
        scale,
        addressing,
    };
}

/// A W0004 for a material that draws black under any light: tinyobjloader's and
/// assimp's test libraries hold such materials, and every part they name draws black, as
/// an all-zero `.phong` material would.
fn warn_if_black(diagnostics: &mut Vec<Diagnostic>, site: Site, at: &str, material: &Material) {
    if crate::materials::is_black(material) {
        diagnostics.push(
            Diagnostic::new(
                Code::Suspicious,
                format!(
                    "{}: material `{}` is black: its Ka, Kd, Ks and Ke are all 0 0 0, with no map that counts",
                    at,
                    material.name
                ),
                site.mesh,
                "in this mesh's materials",
            )
            .with_help(format!(
                "give `{}` a `Kd` (e.g. `Kd 0.8 0.8 0.8`), or a `.phong` material of that name",
                material.name
            )),
        );
    }
}

/// The channel `-imfchan` makes a map of `target` read, where phongc reads that one: red,
/// green, blue, matte (alpha) or luminance for the scalar maps (`map_d`, `map_Ns`,
/// `bump`). Colour and normal maps read every channel, and no map has a depth.
fn scalar_channel(channel: MapChannel, target: MapTarget) -> Option<crate::program::Channel> {
    use crate::program::Channel as C;
    if !matches!(
        target,
        MapTarget::Dissolve | MapTarget::Shininess | MapTarget::Bump
    ) {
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

/// What a map of an MTL material is applied to: `phongc_mesh::MapKind` (every statement
/// the format has, twelve) narrowed to the eight phongc draws, with a normal map written
/// under `bump` resolved to `Normal`. Not the shader's binding (`phongc_plan::TextureSlot`),
/// which the plan gives each distinct file once, however many coefficients share it.
#[derive(Clone, Copy, PartialEq, Eq)]
enum MapTarget {
    Diffuse,
    Ambient,
    Emissive,
    Specular,
    Normal,
    Shininess,
    Bump,
    Dissolve,
}

impl MapTarget {
    /// The MTL colour a colour map of this target is multiplied by; none for a data map.
    fn colour_name(self) -> Option<&'static str> {
        match self {
            MapTarget::Diffuse => Some("Kd"),
            MapTarget::Ambient => Some("Ka"),
            MapTarget::Emissive => Some("Ke"),
            MapTarget::Specular => Some("Ks"),
            _ => None,
        }
    }
}

/// The alpha of `m`: `d`, else 1 − `Tr`; a `Tr` that would make the material invisible
/// is read as opaque (Meshlab writes `Tr 1` for opaque), with a warning.
fn alpha(
    diagnostics: &mut Vec<Diagnostic>,
    site: Site,
    m: &MtlMaterial,
    at: &dyn Fn(u32) -> String,
) -> f64 {
    let mut warn = |message: String| diagnostics.push(not_applied(site, message));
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
