//! `shader` blocks.

use crate::keywords::Keyword;
use crate::materials::Materials;
use crate::program::{
    LightColorForm, LightKind, LightSet, Model, PowerForm, Shader, ShaderOrigin, SpecularForm,
    Viewer,
};
use crate::props::Props;
use crate::report::no_effect;
use crate::value::Evaluator;
use phongc_front::BlockKind;
use phongc_front::ast::{Block, Ident};
use phongc_front::{Code, Diagnostic};

/// docs/language.md, "The lighting equation": halfway for `blinn`, reflect for the others.
pub(crate) fn default_specular(model: Model) -> SpecularForm {
    match model {
        Model::Blinn => SpecularForm::Halfway,
        _ => SpecularForm::Reflect,
    }
}

pub(crate) fn check_all(
    blocks: &[(&Block, &Ident)],
    materials: &Materials,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Shader> {
    let mut seen = crate::Seen::new();
    let mut shaders = Vec::with_capacity(blocks.len());
    for &(block, name) in blocks {
        if crate::check_unique(&mut seen, name, BlockKind::Shader, diagnostics)
            && let Some(shader) = check_one(block, name, materials, diagnostics)
        {
            shaders.push(shader);
        }
    }
    shaders
}

fn check_one(
    block: &Block,
    name: &Ident,
    materials: &Materials,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Shader> {
    let props = Props::collect(block, BlockKind::Shader, diagnostics);
    let mut eval = Evaluator {
        diagnostics,
        dir: None,
        root: None,
    };
    let model = match props.get("model") {
        Some(e) if matches!(&e.kind, phongc_front::ast::ExprKind::Name(n) if n == "auto") => {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::ConflictingProperties,
                    "`model = auto` needs a mesh, lights and a camera to measure",
                    e.span,
                    "a `shader` block has none",
                )
                .with_help("use `model = auto` on a scene's object, or name a model here"),
            );
            None
        }
        Some(e) => eval.keyword::<Model>(e),
        None => {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::MissingProperty,
                    format!("shader `{}` has no `model`", name.name),
                    name.span,
                    "`model` is required",
                )
                .with_help("add `model = phong` (one of flat, gouraud, phong, blinn, unlit)"),
            );
            None
        }
    };
    let specular = props
        .get("specular")
        .map(|e| eval.keyword::<SpecularForm>(e));
    let power = props.get("power").map(|e| eval.keyword::<PowerForm>(e));
    let viewer = props.get("viewer").map(|e| eval.keyword::<Viewer>(e));
    let lights = props.get("lights").map(|e| light_list(&mut eval, e));
    let light_colors = props
        .get("light_colors")
        .map(|e| eval.keyword::<LightColorForm>(e));
    let material = match props.get("material") {
        Some(e) => match eval.name(e, "a material name") {
            Some(ident) => Some(materials.reference(&ident, eval.diagnostics)?),
            None => return None,
        },
        None => None,
    };
    let sides = crate::sides::check(&props, &mut eval, materials, model, material.is_some());
    let separate_specular = crate::sides::separate_specular(&props, &mut eval, model);
    let model = model?;
    let sides = sides?;
    let separate_specular = separate_specular?;
    let no_lights = match &lights {
        None => true,
        Some(list) => list.as_ref().is_some_and(LightSet::is_empty),
    };
    if model != Model::Unlit && no_lights {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::Suspicious,
                format!("`{}` is lit but handles no lights", name.name),
                name.span,
                "only emissive and ambient light reach it",
            )
            .with_help("add `lights = [directional]` (or `point`, `spot`), or use `model = unlit`"),
        );
    }
    if model == Model::Unlit {
        for unused in ["specular", "power", "lights", "light_colors", "viewer"] {
            if let Some(p) = props.property(unused) {
                eval.diagnostics
                    .push(no_effect(p.name.span, unused, "an unlit shader"));
            }
        }
    }
    if let (Some(front), Some(back)) = (&material, &sides.back_material) {
        crate::sides::back_maps(&props, eval.diagnostics, front, back);
    }
    let power = power.unwrap_or(Some(PowerForm::Exact))?;
    if power == PowerForm::Squaring
        && material.is_none()
        && let Some(p) = props.property("power")
    {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::ConflictingProperties,
                "`power = squaring` needs the shininess when the shader is generated",
                p.value.span,
                "the exponent comes from a uniform here",
            )
            .with_help("bake a material with `material = …`, or use `exact` or `schlick`"),
        );
        return None;
    }
    Some(Shader {
        name: name.name.clone(),
        origin: ShaderOrigin::Declared,
        material,
        model,
        specular: specular.unwrap_or(Some(default_specular(model)))?,
        power,
        light_colors: match &lights {
            // Run-time lights carry every colour.
            Some(Some(LightSet::Dynamic)) => LightColorForm::Separate,
            _ => light_colors.unwrap_or(Some(LightColorForm::Single))?,
        },
        lights: lights.unwrap_or(Some(LightSet::Baked(Vec::new())))?,
        two_sided: sides.two_sided,
        back_material: sides.back_material,
        separate_specular,
        viewer: viewer.unwrap_or(Some(Viewer::Local))?,
        output: crate::program::Output::Linear,
        span: block.span,
    })
}

/// `lights = [kinds…]` or `lights = dynamic`.
fn light_list(eval: &mut Evaluator<'_>, expr: &phongc_front::ast::Expr) -> Option<LightSet> {
    // A bare light kind is a list written without brackets: the list's help says so.
    if let phongc_front::ast::ExprKind::Name(name) = &expr.kind
        && LightKind::from_keyword(name).is_none()
    {
        return eval
            .choice(expr, &[(crate::keywords::DYNAMIC, ())])
            .map(|()| LightSet::Dynamic);
    }
    let list = eval.choice_list(expr, &LightKind::table())?;
    if let Some((_, extra)) = list.get(crate::MAX_LIGHTS) {
        eval.diagnostics
            .push(too_many_lights(extra.span, list.len()));
        return None;
    }
    Some(LightSet::Baked(list.into_iter().map(|(k, _)| k).collect()))
}

/// An E0014 error at the first light past the limit.
pub(crate) fn too_many_lights(span: phongc_front::Span, count: usize) -> Diagnostic {
    Diagnostic::new(
        Code::TooManyLights,
        format!(
            "{count} lights, but at most {} are supported",
            crate::MAX_LIGHTS
        ),
        span,
        format!("light {} of {count}", crate::MAX_LIGHTS + 1),
    )
    .with_help("use `lights = dynamic`, which reads any number of lights at run time")
}

/// An E0014 error at the first light past a scene's limit.
pub(crate) fn too_many_scene_lights(span: phongc_front::Span, count: usize) -> Diagnostic {
    Diagnostic::new(
        Code::TooManyLights,
        format!(
            "{count} lights, but a scene holds at most {}",
            crate::MAX_SCENE_LIGHTS
        ),
        span,
        format!("light {} of {count}", crate::MAX_SCENE_LIGHTS + 1),
    )
    .with_help("split the scene, or merge lights that are close together")
}
