//! `scene` blocks with their camera, lights and objects.

use crate::bounds::{BOUNDS_HELP, SCALE_RANGE, bounded_position, cross, dot, sub};
use crate::materials::Materials;
use crate::mesh::MeshFiles;
use crate::program::{
    Camera, Material, Mesh, Model, Object, Output, PowerForm, Scene, Transform, Vec3, Viewer,
};
use crate::props::Props;
use crate::report::{no_effect, out_of_range};
use crate::shaders::{default_specular, too_many_lights, too_many_scene_lights};
use crate::value::Evaluator;
use phongc_front::BlockKind;
use phongc_front::ast::{Block, ExprKind, Ident};
use phongc_front::{Code, Diagnostic, Span};
use std::path::Path;

/// A scene's `light_budget` when none is given, in 8-bit levels: what a dynamic shader's
/// light list may leave out of a pixel, summed over the lights without a range it leaves
/// out (half a level: the rounding of the 8-bit output).
pub const DEFAULT_LIGHT_BUDGET: f64 = 0.5;

/// The largest `light_budget`, in 8-bit levels: the whole output.
const MAX_LIGHT_BUDGET: f64 = 255.0;

/// `max_error` for `model = auto` when none is given, in 8-bit levels: the bound a
/// candidate's error is held to is the one the cross-check holds the GPU to
/// (`phongc_render::Bound::CROSS_CHECK` takes its levels from here).
pub const DEFAULT_MAX_ERROR: f64 = 2.0;

pub(crate) fn check_all(
    blocks: &[(&Block, &Ident, &Path)],
    materials: &Materials,
    root: Option<&crate::Confinement>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Scene> {
    let mut seen = crate::Seen::new();
    let mut scenes = Vec::new();
    let mut files = MeshFiles::confined_to(root);
    for &(block, name, dir) in blocks {
        if crate::check_unique(&mut seen, name, BlockKind::Scene, diagnostics)
            && let Some(scene) = check_one(block, name, dir, materials, &mut files, diagnostics)
        {
            scenes.push(scene);
        }
    }
    scenes
}

fn check_one(
    block: &Block,
    name: &Ident,
    dir: &Path,
    materials: &Materials,
    files: &mut MeshFiles,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Scene> {
    let props = Props::collect(block, BlockKind::Scene, diagnostics);
    let mut eval = Evaluator {
        diagnostics,
        dir: None,
        root: None,
    };
    let ambient = props.get("ambient").map(|e| eval.color(e));
    let background = props.get("background").map(|e| eval.color(e));
    let viewer = props.get("viewer").map(|e| eval.keyword::<Viewer>(e));
    let output = props.get("output").map(|e| eval.keyword::<Output>(e));
    let light_budget = props.get("light_budget").map(|e| {
        let budget = eval.number(e)?;
        if (0.0..=MAX_LIGHT_BUDGET).contains(&budget) {
            return Some(budget);
        }
        out_of_range(
            &mut eval,
            e,
            format!("a scene's light_budget must be in [0, {MAX_LIGHT_BUDGET}] levels, not {budget}"),
            "the levels a dynamic shader may leave out of a pixel, e.g. light_budget = 0.5 (0: leave out nothing)",
        );
        None
    });

    let mut ok = true;
    let mut camera = None;
    let mut first_camera: Option<Span> = None;
    let mut light_names = crate::Seen::new();
    let mut object_names = crate::Seen::new();
    let mut lights = Vec::new();
    let mut objects = Vec::new();
    let mut named_objects = Vec::new();
    for nested in &props.blocks {
        let named = |eval: &mut Evaluator<'_>| match &nested.name {
            Some(n) => Some(n),
            None => {
                eval.diagnostics.push(Diagnostic::new(
                    Code::Syntax,
                    format!("expected a name after `{}`", nested.keyword.name),
                    nested.keyword.span,
                    "this block needs a name",
                ));
                None
            }
        };
        match nested.kind() {
            Some(BlockKind::Camera) => {
                if let Some(first) = first_camera {
                    eval.diagnostics.push(
                        Diagnostic::new(
                            Code::DuplicateProperty,
                            "the camera is set twice",
                            nested.keyword.span,
                            "second camera",
                        )
                        .with_label(first, "first camera"),
                    );
                    ok = false;
                    continue;
                }
                first_camera = Some(nested.keyword.span);
                camera = check_camera(nested, &mut eval);
                ok &= camera.is_some();
            }
            Some(BlockKind::Light) => {
                let Some(light_name) = named(&mut eval) else {
                    ok = false;
                    continue;
                };
                let unique = crate::check_unique(
                    &mut light_names,
                    light_name,
                    BlockKind::Light,
                    eval.diagnostics,
                );
                match crate::lights::check_light(nested, light_name, &mut eval) {
                    Some(light) if unique => lights.push((light, nested.span)),
                    _ => ok = false,
                }
            }
            _ => {
                let Some(object_name) = named(&mut eval) else {
                    ok = false;
                    continue;
                };
                let unique = crate::check_unique(
                    &mut object_names,
                    object_name,
                    BlockKind::Object,
                    eval.diagnostics,
                );
                match check_object(nested, object_name, dir, materials, files, &mut eval) {
                    Some((parts, lights)) if unique => {
                        let first = objects.len();
                        objects.extend(parts.into_iter().map(|part| (part, lights)));
                        let name = (object_name.name.clone(), object_name.span);
                        named_objects.push((name, first..objects.len()));
                    }
                    _ => ok = false,
                }
            }
        }
    }
    if let Some((_, span)) = lights.get(crate::MAX_SCENE_LIGHTS) {
        eval.diagnostics
            .push(too_many_scene_lights(*span, lights.len()));
        ok = false;
    }
    let light_count = lights.len();
    let object_count = objects.len();
    let objects: Vec<Object> = objects
        .into_iter()
        .filter_map(|(mut object, choice): (Object, Option<(bool, Span)>)| {
            object.dynamic_lights = match choice {
                Some((dynamic, _)) => dynamic,
                // More lights than a shader can bake: they are read at run time.
                None => light_count > crate::MAX_LIGHTS,
            };
            if let (Some((false, span)), Some((_, extra))) = (choice, lights.get(crate::MAX_LIGHTS))
            {
                eval.diagnostics.push(
                    too_many_lights(*extra, light_count)
                        .with_label(span, "baked lights asked for here")
                        .with_help("use `lights = dynamic` (the default for this scene)"),
                );
                return None;
            }
            Some(object)
        })
        .collect();
    ok &= objects.len() == object_count;
    let camera = if first_camera.is_some() {
        camera
    } else {
        Some(Camera::default())
    };
    if !ok {
        return None;
    }
    // Every object checked (`ok`), so none was dropped: the parts' ranges hold.
    if let Some(camera) = &camera {
        crate::framing::unseen_objects(camera, &objects, &named_objects, eval.diagnostics);
    }
    Some(Scene {
        name: name.name.clone(),
        ambient: ambient.unwrap_or(Some([0.0; 3]))?,
        background: background.unwrap_or(Some([0.0; 3]))?,
        viewer: viewer.unwrap_or(Some(Viewer::Local))?,
        output: output.unwrap_or(Some(Output::Linear))?,
        camera: camera?,
        lights: lights.into_iter().map(|(l, _)| l).collect(),
        light_budget: light_budget.unwrap_or(Some(DEFAULT_LIGHT_BUDGET))?,
        objects,
        span: block.span,
    })
}

fn check_camera(block: &Block, eval: &mut Evaluator<'_>) -> Option<Camera> {
    let props = Props::collect(block, BlockKind::Camera, eval.diagnostics);
    let defaults = Camera::default();
    let mut ok = true;
    let mut vector = |eval: &mut Evaluator<'_>, name: &str, default: Vec3| match props.get(name) {
        Some(e) => eval
            .vector(e)
            .and_then(|v| match name {
                "up" => Some(v),
                _ => bounded_position(eval, e, v),
            })
            .unwrap_or_else(|| {
                ok = false;
                default
            }),
        None => default,
    };
    let eye = vector(eval, "eye", defaults.eye);
    let target = vector(eval, "target", defaults.target);
    let up = vector(eval, "up", defaults.up);
    let mut number = |eval: &mut Evaluator<'_>, name: &str, default: f64| match props.get(name) {
        Some(e) => eval.number(e).map(|n| (n, Some(e))).unwrap_or_else(|| {
            ok = false;
            (default, None)
        }),
        None => (default, None),
    };
    let (fov, fov_expr) = number(eval, "fov", defaults.fov_degrees);
    let (near, near_expr) = number(eval, "near", defaults.near);
    let (far, far_expr) = number(eval, "far", defaults.far);
    if let Some(e) = fov_expr.filter(|_| !(fov > 0.0 && fov < 180.0)) {
        out_of_range(
            eval,
            e,
            format!("fov must be between 0 and 180 degrees, found {fov}"),
            "fov is the vertical field of view in degrees, e.g. 45",
        );
        ok = false;
    }
    if let Some(e) = fov_expr.filter(|_| fov > 0.0 && fov < 3.0) {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::Suspicious,
                format!("fov = {fov} is a field of view under 3 degrees"),
                e.span,
                "degrees, not radians",
            )
            .with_help(format!(
                "fov is in degrees: {fov} radians would be fov = {:.1}",
                fov.to_degrees()
            )),
        );
    }
    if let Some(e) = near_expr.filter(|_| near <= 0.0) {
        out_of_range(
            eval,
            e,
            format!("near must be > 0, found {near}"),
            "e.g. near = 0.1",
        );
        ok = false;
    }
    if far <= near {
        let e = far_expr.or(near_expr);
        if let Some(e) = e {
            out_of_range(
                eval,
                e,
                format!("far ({far}) must be greater than near ({near})"),
                "e.g. near = 0.1; far = 100",
            );
        }
        ok = false;
    }
    let forward = sub(target, eye);
    let span = props.get("target").or(props.get("eye")).or(props.get("up"));
    if ok && let Some(e) = span {
        if dot(forward, forward) == 0.0 {
            out_of_range(
                eval,
                e,
                "eye and target are the same point".into(),
                "the camera needs a direction to look in",
            );
            ok = false;
        } else {
            let c = cross(forward, up);
            if dot(c, c) <= 1e-12 * dot(forward, forward) * dot(up, up) {
                out_of_range(
                    eval,
                    props.get("up").unwrap_or(e),
                    "`up` is parallel to the view direction".into(),
                    "choose an up vector that is not along eye → target",
                );
                ok = false;
            }
        }
    }
    ok.then_some(Camera {
        eye,
        target,
        up,
        fov_degrees: fov,
        near,
        far,
    })
}

/// An `auto` object's error budget in 8-bit levels (`Some(None)`: the default), or
/// `None` when the value is unusable (reported); a W0002 where the model is not `auto`.
fn max_error(props: &Props<'_>, eval: &mut Evaluator<'_>, auto: bool) -> Option<Option<f64>> {
    let max_error = match props.get("max_error") {
        Some(e) => match eval.number(e) {
            Some(x) if x > 0.0 && x.is_finite() => Some(x),
            Some(x) => {
                out_of_range(
                    eval,
                    e,
                    format!("max_error must be > 0, found {x}"),
                    "give 8-bit levels, e.g. 2 (a fraction of full scale: 0.01 * 255)",
                );
                return None;
            }
            None => return None,
        },
        None => None,
    };
    if !auto && let Some(p) = props.property("max_error") {
        eval.diagnostics.push(no_effect(
            p.name.span,
            "max_error",
            "an object whose model is not `auto`",
        ));
    }
    Some(max_error)
}

/// The object's scale factors: non-zero and within [`SCALE_RANGE`] in magnitude.
fn scale(props: &Props<'_>, eval: &mut Evaluator<'_>, default: Vec3) -> Option<Vec3> {
    match props.get("scale") {
        Some(e) => match eval.number_or_vector(e) {
            Some(s) if s.contains(&0.0) => {
                out_of_range(
                    eval,
                    e,
                    "scale must not be zero".into(),
                    "a zero scale flattens the object; remove it",
                );
                None
            }
            Some(s)
                if s.iter()
                    .any(|c| !(SCALE_RANGE.0..=SCALE_RANGE.1).contains(&c.abs())) =>
            {
                out_of_range(
                    eval,
                    e,
                    format!(
                        "scale factors must be between {:e} and {:e} in magnitude, found {s:?}",
                        SCALE_RANGE.0, SCALE_RANGE.1
                    ),
                    BOUNDS_HELP,
                );
                None
            }
            s => s,
        },
        None => Some(default),
    }
}

/// A W0004 where a textured material (a colour or a data map) meets an OBJ mesh whose
/// corners all have the same texture coordinate (a file without `vt`): the texture would
/// show one colour, and a normal map tilt the whole mesh one way.
fn untextured_mesh(
    eval: &mut Evaluator<'_>,
    span: phongc_front::Span,
    mesh: &crate::program::Mesh,
    materials: [Option<&crate::program::Material>; 2],
) {
    use crate::program::Mesh;
    let Mesh::Obj(obj) = mesh else {
        return;
    };
    let textured = materials
        .into_iter()
        .flatten()
        .any(crate::program::Material::is_textured);
    let uvs = &obj.data.uvs;
    if textured && uvs.iter().all(|uv| *uv == uvs[0]) {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::Suspicious,
                format!(
                    "`{}` has no texture coordinates, so a texture shows one colour on it",
                    obj.path.display()
                ),
                span,
                "every corner has the same UV",
            )
            .with_help(
                "export the mesh with UVs (`vt` lines), or use a colour instead of a texture",
            ),
        );
    }
}

/// An object's `lights = dynamic | baked` where it says, and the value's span.
type LightsChoice = (bool, Span);

fn check_object(
    block: &Block,
    name: &Ident,
    dir: &Path,
    materials: &Materials,
    files: &mut MeshFiles,
    eval: &mut Evaluator<'_>,
) -> Option<(Vec<Object>, Option<LightsChoice>)> {
    let props = Props::collect(block, BlockKind::Object, eval.diagnostics);
    fn missing<T>(eval: &mut Evaluator<'_>, name: &Ident, property: &str, help: &str) -> Option<T> {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::MissingProperty,
                format!("object `{}` has no `{property}`", name.name),
                name.span,
                format!("`{property}` is required"),
            )
            .with_help(help.to_string()),
        );
        None
    }
    let mesh = match props.get("mesh") {
        Some(e) => crate::mesh::mesh(eval, e, dir, files),
        None => missing(eval, name, "mesh", "add `mesh = sphere(32, 16)`"),
    };
    // `material = mtl`: the OBJ's own materials, one part each (decided with the mesh).
    let mtl = props
        .property("material")
        .filter(|p| matches!(&p.value.kind, ExprKind::Name(n) if n == "mtl"))
        .map(|p| p.value.span);
    let material = match (mtl, props.get("material")) {
        (Some(_), _) => None,
        (None, Some(e)) => Some(
            eval.name(e, "a material name")
                .and_then(|ident| materials.reference(&ident, eval.diagnostics)),
        ),
        (None, None) => Some(missing(
            eval,
            name,
            "material",
            "add `material = ruby` (see `phongc materials`)",
        )),
    };
    // `auto` is decided after checking (the compiler measures candidates on this object);
    // until then the object reads as Phong.
    let choice = match props.get("model") {
        Some(e) => eval.keyword::<Option<Model>>(e),
        None => Some(Some(Model::Phong)),
    };
    let auto = choice == Some(None);
    let model = choice.map(|m| m.unwrap_or(Model::Phong));
    let max_error = max_error(&props, eval, auto)?;
    let specular = props
        .get("specular")
        .map(|e| eval.keyword::<crate::program::SpecularForm>(e));
    let power = props.get("power").map(|e| eval.keyword::<PowerForm>(e));
    if model == Some(Model::Unlit) {
        for unused in ["specular", "power"] {
            if let Some(p) = props.property(unused) {
                eval.diagnostics
                    .push(no_effect(p.name.span, unused, "an unlit object"));
            }
        }
    }
    let lights = match props.property("lights") {
        None => None,
        Some(p) => Some((
            eval.choice(&p.value, &[("dynamic", true), ("baked", false)])?,
            p.value.span,
        )),
    };
    let defaults = Transform::default();
    let translate = props
        .get("translate")
        .map(|e| eval.vector(e).and_then(|v| bounded_position(eval, e, v)));
    let rotate = props.get("rotate").map(|e| eval.vector(e));
    let scale = scale(&props, eval, defaults.scale);
    let sides = crate::sides::check(&props, eval, materials, model, true);
    // `auto` picks the model later: no warning for what it may pick.
    let separate_specular = crate::sides::separate_specular(&props, eval, model.filter(|_| !auto));
    let model = model?;
    let sides = sides?;
    let separate_specular = separate_specular?;
    let mesh = mesh?;
    // `None`: not written (each object's model gives its default).
    let specular = match specular {
        Some(form) => Some(form?),
        None => None,
    };
    let power = power.unwrap_or(Some(PowerForm::Exact))?;
    let transform = Transform {
        translate: translate.unwrap_or(Some(defaults.translate))?,
        rotate_degrees: rotate.unwrap_or(Some(defaults.rotate_degrees))?,
        scale: scale?,
    };
    // (name, material, model, mesh) of each object this block draws: itself, or one per
    // part of its OBJ. A part's model is the object's where it sets one (Blinn-Phong, MTL's
    // own, where not); an `illum 0` part is unlit.
    let drawn: Vec<(String, Material, Model, Mesh)> = match (mtl, material) {
        (Some(material_span), _) => {
            let mesh_span = props.get("mesh").map_or(material_span, |e| e.span);
            let Mesh::Obj(obj) = &mesh else {
                eval.diagnostics.push(
                    Diagnostic::new(
                        Code::ConflictingProperties,
                        "`material = mtl` takes the materials of an OBJ mesh's library",
                        material_span,
                        "asked for here",
                    )
                    .with_label(mesh_span, "not an OBJ file")
                    .with_help("use `mesh = \"model.obj\"`, or a material of the program"),
                );
                return None;
            };
            let site = crate::mtl::Site {
                mesh: mesh_span,
                material: material_span,
            };
            let written = props.get("model").is_some();
            files
                .mtl_parts(eval, site, &obj.path.clone(), materials)?
                .into_iter()
                .map(|part| {
                    let model = match (part.unlit, written) {
                        (true, _) => Model::Unlit,
                        (false, true) => model,
                        (false, false) => Model::Blinn,
                    };
                    (
                        format!("{}.{}", name.name, part.name),
                        part.material,
                        model,
                        part.mesh,
                    )
                })
                .collect()
        }
        (None, material) => vec![(name.name.clone(), material??, model, mesh)],
    };
    let mut objects = Vec::new();
    for (object_name, material, model, mesh) in drawn {
        if let Some(back) = &sides.back_material {
            crate::sides::back_maps(&props, eval.diagnostics, &material, back);
        }
        if let Some(p) = props.property("mesh") {
            untextured_mesh(
                eval,
                p.name.span,
                &mesh,
                [Some(&material), sides.back_material.as_ref()],
            );
        }
        objects.push(Object {
            name: object_name,
            mesh,
            material,
            model,
            specular: specular.unwrap_or(default_specular(model)),
            power,
            two_sided: sides.two_sided,
            back_material: sides.back_material.clone(),
            separate_specular,
            // Decided with the scene's lights (`check_scene`).
            dynamic_lights: false,
            auto: auto.then(|| max_error.unwrap_or(DEFAULT_MAX_ERROR)),
            transform,
        });
    }
    Some((objects, lights))
}
