//! `two_sided` and `back_material`, on shaders and scene objects (docs/language.md, "A tour of the language",
//! GL_LIGHT_MODEL_TWO_SIDE).

use crate::materials::Materials;
use crate::program::{Material, Model};
use crate::props::Props;
use crate::report::no_effect;
use crate::value::Evaluator;
use phongc_front::{Code, Diagnostic};

/// The two properties, as a shader or object has them.
pub(crate) struct Sides {
    /// Back faces drawn and lit with N negated.
    pub two_sided: bool,
    /// Their material, where it is not the front's.
    pub back_material: Option<Material>,
}

/// Checks `two_sided` and `back_material` of a block of `model`, whose front material is
/// baked (`baked`) or comes from the material uniform.
pub(crate) fn check(
    props: &Props<'_>,
    eval: &mut Evaluator<'_>,
    materials: &Materials,
    model: Option<Model>,
    baked: bool,
) -> Option<Sides> {
    let two_sided = match props.get("two_sided") {
        Some(e) => eval.keyword::<bool>(e)?,
        None => false,
    };
    let back = props.property("back_material");
    let back_material = match back {
        None => None,
        Some(p) => {
            let ident = eval.name(&p.value, "a material name")?;
            Some(materials.reference(&ident, eval.diagnostics)?)
        }
    };
    if let Some(p) = back {
        if !two_sided {
            eval.diagnostics.push(
                no_effect(
                    p.name.span,
                    "back_material",
                    "one-sided faces, which are culled",
                )
                .with_help("add `two_sided = true`, or remove `back_material`"),
            );
            return Some(Sides {
                two_sided,
                back_material: None,
            });
        }
        if !baked {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::ConflictingProperties,
                    "a baked `back_material` needs a baked front `material`",
                    p.name.span,
                    "the front's coefficients come from the material uniform here",
                )
                .with_help("give the shader a `material`, or remove `back_material`"),
            );
            return None;
        }
    }
    if two_sided
        && back_material.is_none()
        && model == Some(Model::Unlit)
        && let Some(p) = props.property("two_sided")
    {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::NoEffect,
                "two-sided lighting has no effect on an unlit shader",
                p.name.span,
                "back faces are drawn, with the front's colour",
            )
            .with_help("for back faces of another colour, add a `back_material`"),
        );
    }
    Some(Sides {
        two_sided,
        back_material,
    })
}

/// What a shader cannot draw of `back`'s maps, at `back_material`: the normal (or height)
/// and opacity maps that are not the front's (W0002), and the textures it cannot bind
/// (E0013).
pub(crate) fn back_maps(
    props: &Props<'_>,
    diagnostics: &mut Vec<Diagnostic>,
    front: &Material,
    back: &Material,
) {
    let Some(p) = props.property("back_material") else {
        return;
    };
    diagnostics.extend(unused_back_maps(front, back, p.value.span));
    diagnostics.extend(unbindable_back_textures(front, back, p.value.span));
}

/// A W0002 for the maps of `back` that its faces do not draw: both faces take the front
/// material's normal (or height) map and opacity map, so a back material's own is lost
/// unless it is the front's.
fn unused_back_maps(
    front: &Material,
    back: &Material,
    at: phongc_front::Span,
) -> Option<Diagnostic> {
    type Map<'a, T> = Option<(&'a std::path::Path, crate::program::Addressing, T)>;
    fn surface(m: &Material) -> Map<'_, Option<f64>> {
        let normal = m
            .normal_map
            .as_ref()
            .map(|n| (&*n.path, n.addressing, None));
        normal.or(m
            .bump_map
            .as_ref()
            .map(|b| (&*b.map.path, b.map.addressing, Some(b.scale))))
    }
    fn opacity(m: &Material) -> Map<'_, crate::program::Channel> {
        let map = m.alpha_map.as_ref();
        map.map(|a| (&*a.map.path, a.map.addressing, a.channel))
    }
    let mut lost = Vec::new();
    if surface(back).is_some() && surface(back) != surface(front) {
        lost.push("normal (or height) map");
    }
    if opacity(back).is_some() && opacity(back) != opacity(front) {
        lost.push("opacity map");
    }
    if lost.is_empty() {
        return None;
    }
    Some(
        Diagnostic::new(
            Code::NoEffect,
            format!(
                "the back material's {} has no effect: both faces take the front material's",
                lost.join(" and ")
            ),
            at,
            "its map is not drawn",
        )
        .with_help("give the front material the map, which both faces then draw"),
    )
}

/// An E0013 for the textures of `back` that a shader cannot bind: a
/// shader has one binding per texture slot for both faces (kd's, ka's, ke's and ks's
/// files, the first of them naming a file taking it, and the shininess map's), which
/// the host fills from the front material. A back material's texture draws only where it
/// is the file the front binds in the slot it would be sampled from; any other would
/// draw the front's texture (or white) on back faces.
fn unbindable_back_textures(
    front: &Material,
    back: &Material,
    at: phongc_front::Span,
) -> Option<Diagnostic> {
    fn file(c: &crate::program::Coefficient) -> Option<&std::path::Path> {
        match c {
            crate::program::Coefficient::Texture { path, .. } => Some(path),
            _ => None,
        }
    }
    let names = ["emissive", "ambient", "diffuse", "specular"];
    // The slots in the order a shared file takes the first of: kd, ka, ke, ks.
    let order = [2, 1, 0, 3];
    let (front_files, back_files) = (
        front.coefficients().map(file),
        back.coefficients().map(file),
    );
    let mut lost: Vec<String> = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let Some(wanted) = back_files[k] else {
            continue;
        };
        let slot = order
            .into_iter()
            .find(|&s| back_files[s] == Some(wanted))
            .unwrap_or(k);
        if front_files[slot] != Some(wanted) {
            lost.push(format!("{name} texture `{}`", wanted.display()));
        }
    }
    fn shininess(m: &Material) -> Option<&std::path::Path> {
        m.shininess_map.as_ref().map(|s| &*s.map.path)
    }
    if let Some(wanted) = shininess(back)
        && shininess(front) != Some(wanted)
    {
        lost.push(format!("shininess map `{}`", wanted.display()));
    }
    if lost.is_empty() {
        return None;
    }
    Some(
        Diagnostic::new(
            Code::ConflictingProperties,
            format!(
                "the back material's {} cannot be bound: a shader binds one texture per slot for both faces, the front material's",
                lost.join(" and ")
            ),
            at,
            "its texture is not the front's",
        )
        .with_help(
            "give both materials the same texture there, make the back's a colour, or draw the back faces as an object of their own",
        ),
    )
}

/// `separate_specular` of a block of `model` (`None` for `model = auto`, decided later):
/// it changes only Gouraud shading, where the two sums are clamped and interpolated apart;
/// per pixel, and at flat's one vertex, clamping each and then their sum is clamping the
/// sum (both are ≥ 0).
pub(crate) fn separate_specular(
    props: &Props<'_>,
    eval: &mut Evaluator<'_>,
    model: Option<Model>,
) -> Option<bool> {
    let Some(p) = props.property("separate_specular") else {
        return Some(false);
    };
    let separate = eval.keyword::<bool>(&p.value)?;
    if separate && model.is_some_and(|m| m != Model::Gouraud) {
        eval.diagnostics.push(
            no_effect(
                p.name.span,
                "separate_specular",
                "a model other than `gouraud`",
            )
            .with_help(
                "it interpolates the specular sum apart, which only Gouraud interpolates; \
                     per pixel the result is the same",
            ),
        );
    }
    Some(separate)
}
