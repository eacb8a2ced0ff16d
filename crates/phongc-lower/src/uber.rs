//! The uber-shader: the lighting equation (docs/language.md) for every feature at once, chosen by run-time flags
//! (`phongc_plan::uber`). It is the baseline that specialisation is measured against, so
//! it is written the way a good uber-shader is: uniform flags guard `if` blocks, so work
//! for an absent light, an unused light kind or the other specular form is skipped rather
//! than computed and discarded, and each light is one call of a shared `light_term`.

use crate::builder::FunctionBuilder;
use crate::entry::{add_entry, location, read_varying, vertex_inputs, vertex_output};
use crate::module::ModuleContext;
use crate::terms::Extent;
use crate::{FRAGMENT_ENTRY, VERTEX_ENTRY, terms};
use naga::{
    BinaryOperator as Op, Expression, Function, Handle, MathFunction as M, ShaderStage, Span, Type,
};
use phongc_plan::uber::{UberHandles, UberMaterial, UberPlan};
use phongc_plan::{BindingRef, MemberRef};

type Expr = Handle<Expression>;

use crate::entry::load as uniform;

/// `flag == value` for a flag holding a small integer.
fn flag_is(f: &mut FunctionBuilder, flag: Expr, value: f32) -> Expr {
    let value = f.float(value);
    f.binary(Op::Equal, flag, value)
}

/// `var name: ty = value;` as a pointer.
fn local_with(f: &mut FunctionBuilder, name: &str, ty: Handle<Type>, value: Expr) -> Expr {
    let pointer = f.local(name, ty);
    f.store(pointer, value);
    pointer
}

/// `fn light_term(kind, position, to_light, ambient, diffuse, specular, attenuation,
/// spot_direction, spot_cos_cutoff, spot_exponent, range, p, n, v, ka, kd, ks, shininess,
/// base_weight, specular_weight) -> vec3`: a light record's fields (kind is its
/// position's w: 1 at a position, 0 directional), then the surface, then which parts to
/// keep.
fn light_term(cx: &mut ModuleContext, m: UberMaterial) -> Handle<Function> {
    let t = cx.types;
    let mut f = FunctionBuilder::new("light_term");
    let kind = f.argument("kind", t.f32, None);
    let [
        position,
        to_light,
        ambient_color,
        diffuse_color,
        specular_color,
        coefficients,
    ] = [
        "position",
        "to_light",
        "ambient_color",
        "diffuse_color",
        "specular_color",
        "attenuation",
    ]
    .map(|name| f.argument(name, t.vec3, None));
    let spot_direction = f.argument("spot_direction", t.vec3, None);
    let [spot_cos_cutoff, spot_exponent, range] =
        ["spot_cos_cutoff", "spot_exponent", "range"].map(|name| f.argument(name, t.f32, None));
    let [p, n, v, ka, kd, ks] =
        ["world_position", "n", "v", "ka", "kd", "ks"].map(|name| f.argument(name, t.vec3, None));
    let exponent = f.argument("shininess", t.f32, None);
    // What of the term to keep: 1 or 0 for the ambient and diffuse part and for the
    // specular part (separate specular sums them apart).
    let [base_weight, specular_weight] =
        ["base_weight", "specular_weight"].map(|name| f.argument(name, t.f32, None));
    f.set_result(t.vec3, None);

    let l_var = local_with(&mut f, "l", t.vec3, to_light);
    let one = f.float(1.0);
    let attenuation_var = local_with(&mut f, "attenuation_factor", t.f32, one);
    let point = flag_is(&mut f, kind, 1.0);
    f.if_then(point, |f| {
        let towards = f.sub(position, p);
        let (l, d, d2, usable) = terms::direction_and_distance(cx, f, towards, "point");
        f.store(l_var, l);
        let a = terms::attenuation(cx, f, coefficients, (d, d2), "point");
        let window = terms::window(f, d2, range, "point");
        let a = f.mul(a, window);
        let spot = terms::spot(f, l, spot_direction, spot_cos_cutoff, spot_exponent);
        let a = f.mul(a, spot);
        // At the light itself nothing, the light's ambient included (see `terms`).
        let zero = f.float(0.0);
        let a = f.select(usable, a, zero);
        f.store(attenuation_var, a);
    });
    let l = f.load(l_var);
    let attenuation = f.load(attenuation_var);
    let n_dot_l = f.dot(n, l);
    let n_dot_l = f.math1(M::Saturate, n_dot_l);
    let n_dot_l = f.name(n_dot_l, "n_dot_l");

    let zero = f.float(0.0);
    let cosine_var = local_with(&mut f, "specular_cosine", t.f32, zero);
    let form = uniform(cx, &mut f, m.specular_form);
    let halfway = flag_is(&mut f, form, 1.0);
    f.if_else(
        halfway,
        |f| {
            let l_plus_v = f.add(l, v);
            let h = terms::normalize(cx, f, l_plus_v, Extent::AtMostTwo);
            let n_dot_h = f.dot(n, h);
            let cosine = f.math1(M::Saturate, n_dot_h);
            f.store(cosine_var, cosine);
        },
        |f| {
            let minus_l = f.negate(l);
            let r = f.math2(M::Reflect, minus_l, n);
            let r_dot_v = f.dot(r, v);
            let cosine = f.math1(M::Saturate, r_dot_v);
            f.store(cosine_var, cosine);
        },
    );
    let cosine = f.load(cosine_var);
    let zero = f.float(0.0);
    let lit = f.binary(Op::Greater, n_dot_l, zero);
    // The power form: `squaring` is xⁿ for the nearest integer n, `schlick` its own.
    let power = uniform(cx, &mut f, m.power);
    let squaring = flag_is(&mut f, power, 1.0);
    let rounded = f.math1(M::Round, exponent);
    let exponent_used = f.select(squaring, rounded, exponent);
    let exact = terms::runtime_highlight(&mut f, exponent_used, cosine, lit);
    let approximated = terms::runtime_schlick(&mut f, exponent, cosine, lit);
    let schlick = flag_is(&mut f, power, 2.0);
    let highlight = f.select(schlick, approximated, exact);
    let ambient = f.mul(ka, ambient_color);
    let kd_diffuse = f.mul(kd, diffuse_color);
    let diffuse = f.mul(kd_diffuse, n_dot_l);
    let ks_specular = f.mul(ks, specular_color);
    let specular = f.mul(ks_specular, highlight);
    let reflectance = f.add(ambient, diffuse);
    let reflectance = f.mul(reflectance, base_weight);
    let specular = f.mul(specular, specular_weight);
    let reflectance = f.add(reflectance, specular);
    let term = f.mul(reflectance, attenuation);
    let function = f.finish_returning(term);
    cx.module.functions.append(function, Span::UNDEFINED)
}

/// What of the material a `shade` call sums (its `part` argument): all of it, textures
/// sampled (per pixel); or, per vertex, where textures are applied per fragment, the
/// terms no map multiplies, the diffuse map's terms or the ambient map's, each map's
/// texel taken as white.
#[derive(Clone, Copy)]
enum Part {
    Sampled = 0,
    Plain = 1,
    DiffuseMap = 2,
    AmbientMap = 3,
}

impl Part {
    fn value(self, f: &mut FunctionBuilder) -> Expr {
        f.float(self as u8 as f32)
    }

    /// Whether the `part` argument is this part.
    fn is(self, f: &mut FunctionBuilder, part: Expr) -> Expr {
        flag_is(f, part, self as u8 as f32)
    }
}

/// Whether a face whose coefficients have these source flags has a diffuse map's part:
/// kd is a map, or ka is kd's map.
fn has_diffuse_map_part(
    f: &mut FunctionBuilder,
    diffuse_source: Expr,
    ambient_source: Expr,
) -> Expr {
    let two = f.float(2.0);
    let mapped = f.binary(Op::GreaterEqual, diffuse_source, two);
    let shares = flag_is(f, ambient_source, 3.0);
    f.binary(Op::LogicalOr, mapped, shares)
}

/// Whether a face whose ka has this source flag has an ambient map's part: ka is a map
/// of its own.
fn has_ambient_map_part(f: &mut FunctionBuilder, ambient_source: Expr) -> Expr {
    flag_is(f, ambient_source, 2.0)
}

/// Which coefficient [`coefficient`] evaluates: ka may share kd's map (source 3).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ambient,
    Diffuse,
}

/// A coefficient: `value`, times the vertex colour or a texture by the flag `source`
/// (0 constant, 1 the vertex colour, 2 a texture, 3 for ka kd's texture); zero where it
/// is not in `part` (a [`Part`] as a number).
fn coefficient(
    cx: &ModuleContext,
    h: &UberHandles,
    f: &mut FunctionBuilder,
    (name, texture, kind): (&str, BindingRef, Kind),
    (value, source, part): (Expr, Expr, Expr),
    (vertex_color, uv, gradient): (Expr, Expr, (Expr, Expr)),
) -> Expr {
    let t = cx.types;
    let var = local_with(f, name, t.vec3, value);
    let from_vertex = flag_is(f, source, 1.0);
    f.if_then(from_vertex, |f| {
        let scaled = f.mul(value, vertex_color);
        f.store(var, scaled);
    });
    let two = f.float(2.0);
    let textured = f.binary(Op::GreaterEqual, source, two);
    let sampled = Part::Sampled.is(f, part);
    let from_texture = f.binary(Op::LogicalAnd, textured, sampled);
    f.if_then(from_texture, |f| {
        let (texture, sampler) = (cx.binding(texture), cx.binding(h.sampler));
        let (dx, dy) = gradient;
        let level = terms::Level::Gradient(dx, dy);
        let texel = terms::sample_rgb(f, texture, sampler, uv, level);
        let scaled = f.mul(value, texel);
        f.store(var, scaled);
    });
    // Whether the coefficient is in the part: every one when sampled; per vertex, an
    // untextured one in the plain part, and a textured one in its map's part.
    let plain = Part::Plain.is(f, part);
    let untextured = f.binary(Op::Less, source, two);
    let in_plain = f.binary(Op::LogicalAnd, plain, untextured);
    let own_map = match kind {
        Kind::Diffuse => Part::DiffuseMap,
        Kind::Ambient => Part::AmbientMap,
    };
    let in_own_part = own_map.is(f, part);
    let own_source = flag_is(f, source, 2.0);
    let in_own = f.binary(Op::LogicalAnd, in_own_part, own_source);
    let mut kept = f.binary(Op::LogicalOr, sampled, in_plain);
    kept = f.binary(Op::LogicalOr, kept, in_own);
    if kind == Kind::Ambient {
        // ka of kd's map sums with kd.
        let in_diffuse_part = Part::DiffuseMap.is(f, part);
        let shares = flag_is(f, source, 3.0);
        let shared = f.binary(Op::LogicalAnd, in_diffuse_part, shares);
        kept = f.binary(Op::LogicalOr, kept, shared);
    }
    let value = f.load(var);
    let zero = f.float(0.0);
    let zero = f.splat3(zero);
    f.select(kept, value, zero)
}

/// A material member of the face being shaded: the back material's on a back face.
fn sided(
    cx: &ModuleContext,
    f: &mut FunctionBuilder,
    back_face: Expr,
    (front, back): (MemberRef, MemberRef),
) -> Expr {
    let front = uniform(cx, f, front);
    let back = uniform(cx, f, back);
    f.select(back_face, back, front)
}

/// `fn shade(world_position, world_normal, vertex_color, uv, back_face, base_weight,
/// specular_weight) -> vec3`, every flag honoured; the weights keep the whole colour (1, 1),
/// all but the specular sum (1, 0) or the specular sum alone (0, 1).
fn shade(
    cx: &mut ModuleContext,
    h: &UberHandles,
    light_term: Handle<Function>,
) -> Handle<Function> {
    let t = cx.types;
    let mut f = FunctionBuilder::new("shade");
    let p = f.argument("world_position", t.vec3, None);
    let normal = f.argument("world_normal", t.vec3, None);
    let vertex_color = f.argument("vertex_color", t.vec3, None);
    let uv = f.argument("uv", t.vec2, None);
    let boolean = cx.types.boolean(&mut cx.module.types);
    let back_face = f.argument("back_face", boolean, None);
    // The UV's screen-space derivatives: the level of detail of the fragment stage, zero
    // (level 0) in the vertex stage.
    let [uv_dx, uv_dy] = ["uv_dx", "uv_dy"].map(|name| f.argument(name, t.vec2, None));
    let [base_weight, specular_weight] =
        ["base_weight", "specular_weight"].map(|name| f.argument(name, t.f32, None));
    // Which terms (a `Part`).
    let part = f.argument("part", t.f32, None);
    f.set_result(t.vec3, None);

    let (m, b) = (h.material, h.material.back);
    let [(_, diffuse_texture), (_, ambient_texture)] = h.textures;
    let ke = sided(cx, &mut f, back_face, (m.emissive, b.emissive));
    // ke is constant: a map's part has none of it.
    let ke = {
        let two = Part::DiffuseMap.value(&mut f);
        let of_a_map = f.binary(Op::GreaterEqual, part, two);
        let zero = f.float(0.0);
        let zero = f.splat3(zero);
        f.select(of_a_map, zero, ke)
    };
    let attributes = (vertex_color, uv, (uv_dx, uv_dy));
    let ka = {
        let value = sided(cx, &mut f, back_face, (m.ambient, b.ambient));
        let source = sided(cx, &mut f, back_face, (m.ambient_source, b.ambient_source));
        coefficient(
            cx,
            h,
            &mut f,
            ("ambient", ambient_texture, Kind::Ambient),
            (value, source, part),
            attributes,
        )
    };
    let kd = {
        let value = sided(cx, &mut f, back_face, (m.diffuse, b.diffuse));
        let source = sided(cx, &mut f, back_face, (m.diffuse_source, b.diffuse_source));
        coefficient(
            cx,
            h,
            &mut f,
            ("diffuse", diffuse_texture, Kind::Diffuse),
            (value, source, part),
            attributes,
        )
    };
    let ks = sided(cx, &mut f, back_face, (m.specular, b.specular));
    let shininess = sided(cx, &mut f, back_face, (m.shininess, b.shininess));
    let unlit_color = f.add(ke, kd);
    let unlit_color = f.mul(unlit_color, base_weight);
    let total = local_with(&mut f, "total", t.vec3, unlit_color);
    let model = uniform(cx, &mut f, m.model);
    let lit = {
        let unlit = flag_is(&mut f, model, 3.0);
        f.append(Expression::Unary {
            op: naga::UnaryOperator::LogicalNot,
            expr: unlit,
        })
    };
    f.if_then(lit, |f| {
        let ambient = uniform(cx, f, h.ambient);
        let ambient_term = f.mul(ka, ambient);
        let base = f.add(ke, ambient_term);
        let base = f.mul(base, base_weight);
        f.store(total, base);
        let n = terms::normalize(cx, f, normal, Extent::Unbounded);
        // A back face is lit with the normal negated (GL_LIGHT_MODEL_TWO_SIDE).
        let flipped = f.negate(n);
        let n = f.select(back_face, flipped, n);
        let [_, _, _, eye_position, view_direction] = h.camera;
        let view_direction = uniform(cx, f, view_direction);
        let v_var = local_with(f, "v", t.vec3, view_direction);
        let viewer = uniform(cx, f, m.viewer);
        let local_viewer = flag_is(f, viewer, 0.0);
        f.if_then(local_viewer, |f| {
            let eye = uniform(cx, f, eye_position);
            let towards = f.sub(eye, p);
            let v = terms::normalize(cx, f, towards, Extent::Unbounded);
            f.store(v_var, v);
        });
        let v = f.load(v_var);
        let count = uniform(cx, f, h.light_count);
        let count = f.uint_of(count);
        let end = terms::records_to_visit(f, h.storage, count);
        let start = f.uint(0);
        let uint = cx.types.uint(&mut cx.module.types);
        let records = cx.binding(h.records);
        let storage = h.storage;
        FunctionBuilder::counted_loop(
            f,
            |f| f,
            ("light_cursor", uint),
            (start, end),
            |f, index| {
                let member = |f: &mut FunctionBuilder, m| {
                    terms::record_member(f, records, storage, index, m)
                };
                use terms::record::{AMBIENT, ATTENUATION, DIFFUSE, POSITION, SPECULAR};
                let position = member(f, POSITION);
                let attenuation = member(f, ATTENUATION);
                // Past its range a light is skipped, as in the dynamic shaders.
                let terms::RecordReach {
                    place,
                    kind,
                    reaches,
                    ..
                } = terms::record_reach(f, (position, attenuation), p);
                f.if_then(reaches, |f| {
                    let [ambient, diffuse, specular, axis] =
                        [AMBIENT, DIFFUSE, SPECULAR, terms::record::SPOT_DIRECTION]
                            .map(|m| member(f, m));
                    // `light_term` takes the record's fields in its parameters' order:
                    // kind, position, L, the colours, attenuation, the cone, the range.
                    let mut arguments = vec![kind, place, place];
                    for v in [ambient, diffuse, specular, attenuation, axis] {
                        arguments.push(f.xyz(v));
                    }
                    arguments.push(f.component(diffuse, 3));
                    arguments.push(f.component(specular, 3));
                    arguments.push(f.component(attenuation, 3));
                    arguments.extend([
                        p,
                        n,
                        v,
                        ka,
                        kd,
                        ks,
                        shininess,
                        base_weight,
                        specular_weight,
                    ]);
                    let term = f.call(light_term, arguments);
                    let sum = f.load(total);
                    let sum = f.add(sum, term);
                    f.store(total, sum);
                });
            },
        );
    });
    let total = f.load(total);
    let clamped = terms::output(&mut f, total);
    let function = f.finish_returning(clamped);
    cx.module.functions.append(function, Span::UNDEFINED)
}

fn vertex(cx: &mut ModuleContext, plan: &UberPlan, shade: Handle<Function>) -> Handle<Type> {
    let t = cx.types;
    let h = plan.handles();
    let output = vertex_output(cx, plan.interface());
    let mut f = FunctionBuilder::new(VERTEX_ENTRY);
    let inputs = vertex_inputs(cx, &mut f, plan.interface());
    let [position, normal, color, uv] = h.inputs.map(|input| inputs[input.index()]);
    let [view_proj, model, normal_matrix, _, _] = h.camera;
    f.set_result(output, None);
    let one = f.float(1.0);
    let local = f.compose(t.vec4, vec![position, one]);
    let model = uniform(cx, &mut f, model);
    let world = f.mul(model, local);
    let view_proj = uniform(cx, &mut f, view_proj);
    let clip = f.mul(view_proj, world);
    let world_position = f.xyz(world);
    let normal_matrix = uniform(cx, &mut f, normal_matrix);
    let world_normal = f.mul(normal_matrix, normal);
    let zero = f.float(0.0);
    let zero = f.splat3(zero);
    let lit = local_with(&mut f, "vertex_lit", t.vec3, zero);
    let lighting_model = uniform(cx, &mut f, h.material.model);
    let per_vertex_limit = f.float(1.5);
    let per_vertex = f.binary(Op::Less, lighting_model, per_vertex_limit);
    let back_lit = local_with(&mut f, "vertex_back_lit", t.vec3, zero);
    let specular = local_with(&mut f, "vertex_specular", t.vec3, zero);
    let back_specular = local_with(&mut f, "vertex_back_specular", t.vec3, zero);
    let [
        diffuse_part,
        back_diffuse_part,
        ambient_part,
        back_ambient_part,
    ] = [
        "vertex_diffuse_part",
        "vertex_back_diffuse_part",
        "vertex_ambient_part",
        "vertex_back_ambient_part",
    ]
    .map(|name| local_with(&mut f, name, t.vec3, zero));
    f.if_then(per_vertex, |f| {
        let separate = uniform(cx, f, h.material.separate_specular);
        let separate = flag_is(f, separate, 1.0);
        // All of it, or (separate specular) all but the specular sum, and that sum.
        let one = f.float(1.0);
        let zero = f.float(0.0);
        let specular_weight = f.select(separate, zero, one);
        let two_sided = uniform(cx, f, h.material.two_sided);
        let two_sided = flag_is(f, two_sided, 1.0);
        let (m, b) = (h.material, h.material.back);
        let faces = [
            (
                false,
                lit,
                specular,
                (diffuse_part, ambient_part),
                m.diffuse_source,
                m.ambient_source,
            ),
            (
                true,
                back_lit,
                back_specular,
                (back_diffuse_part, back_ambient_part),
                b.diffuse_source,
                b.ambient_source,
            ),
        ];
        for (
            back,
            color_var,
            specular_var,
            (diffuse_var, ambient_var),
            diffuse_source,
            ambient_source,
        ) in faces
        {
            let light = |f: &mut FunctionBuilder| {
                let face = f.append(Expression::Literal(naga::Literal::Bool(back)));
                let no_gradient = f.splat2(zero);
                let arguments = vec![
                    world_position,
                    world_normal,
                    color,
                    uv,
                    face,
                    no_gradient,
                    no_gradient,
                ];
                let plain = Part::Plain.value(f);
                let mut all = arguments.clone();
                all.extend([one, specular_weight, plain]);
                let c = f.call(shade, all);
                f.store(color_var, c);
                f.if_then(separate, |f| {
                    let mut sum = arguments.clone();
                    sum.extend([zero, one, plain]);
                    let s = f.call(shade, sum);
                    f.store(specular_var, s);
                });
                // The maps' parts, which the fragment stage multiplies by their texels (ks
                // is never a map here, so they have no specular sum).
                let diffuse_source = uniform(cx, f, diffuse_source);
                let ambient_source = uniform(cx, f, ambient_source);
                let diffuse_mapped = has_diffuse_map_part(f, diffuse_source, ambient_source);
                let ambient_mapped = has_ambient_map_part(f, ambient_source);
                for (mapped, part, var) in [
                    (diffuse_mapped, Part::DiffuseMap, diffuse_var),
                    (ambient_mapped, Part::AmbientMap, ambient_var),
                ] {
                    f.if_then(mapped, |f| {
                        let mut call = arguments.clone();
                        let part = part.value(f);
                        call.extend([one, zero, part]);
                        let c = f.call(shade, call);
                        f.store(var, c);
                    });
                }
            };
            if back {
                f.if_then(two_sided, |f| light(f));
            } else {
                light(f);
            }
        }
    });
    let lit = f.load(lit);
    let back_lit = f.load(back_lit);
    let specular = f.load(specular);
    let back_specular = f.load(back_specular);
    let parts = [
        diffuse_part,
        back_diffuse_part,
        ambient_part,
        back_ambient_part,
    ]
    .map(|var| f.load(var));
    let mut fields = vec![
        clip,
        lit,
        lit,
        world_position,
        world_normal,
        color,
        uv,
        back_lit,
        back_lit,
        specular,
        back_specular,
    ];
    fields.extend(parts);
    let out = f.compose(output, fields);
    let function = f.finish_returning(out);
    add_entry(cx, VERTEX_ENTRY, ShaderStage::Vertex, function);
    output
}

fn fragment(
    cx: &mut ModuleContext,
    h: &UberHandles,
    shade: Handle<Function>,
    output: Handle<Type>,
) {
    let t = cx.types;
    let mut f = FunctionBuilder::new(FRAGMENT_ENTRY);
    let input = f.argument("input", output, None);
    let boolean = cx.types.boolean(&mut cx.module.types);
    let front_facing = f.argument(
        "front_facing",
        boolean,
        Some(naga::Binding::BuiltIn(naga::BuiltIn::FrontFacing)),
    );
    f.set_result(t.vec4, Some(location(0, None)));
    let [
        flat,
        smooth,
        p,
        n,
        c,
        uv,
        flat_back,
        smooth_back,
        specular,
        back_specular,
        diffuse_part,
        back_diffuse_part,
        ambient_part,
        back_ambient_part,
    ] = h.varyings.map(|v| read_varying(&mut f, input, v));
    // Derivatives are only defined in uniform control flow: taken here, before any branch.
    let uv_dx = f.derivative(naga::DerivativeAxis::X, uv);
    let uv_dy = f.derivative(naga::DerivativeAxis::Y, uv);
    // Back faces reach here only for a two-sided object; the others are culled.
    let flat = f.select(front_facing, flat, flat_back);
    let smooth = f.select(front_facing, smooth, smooth_back);
    let specular = f.select(front_facing, specular, back_specular);
    let diffuse_part = f.select(front_facing, diffuse_part, back_diffuse_part);
    let ambient_part = f.select(front_facing, ambient_part, back_ambient_part);
    let color = local_with(&mut f, "color", t.vec3, flat);
    let model = uniform(cx, &mut f, h.material.model);
    let gouraud = flag_is(&mut f, model, 1.0);
    f.if_then(gouraud, |f| {
        // As in the specialised shaders: interpolation can extrapolate on slivers. The
        // specular sum is 0 unless it is interpolated apart.
        let clamped = f.math1(M::Saturate, smooth);
        let specular = f.math1(M::Saturate, specular);
        let sum = f.add(clamped, specular);
        f.store(color, sum);
        // GL_MODULATE: each map's part times its texel here, where a face's material has
        // the map.
        let (m, b) = (h.material, h.material.back);
        let [(_, diffuse_texture), (_, ambient_texture)] = h.textures;
        // Where either face's material has the part.
        let [diffuse, ambient, back_diffuse, back_ambient] = [
            m.diffuse_source,
            m.ambient_source,
            b.diffuse_source,
            b.ambient_source,
        ]
        .map(|source| uniform(cx, f, source));
        let diffuse_mapped = {
            let front = has_diffuse_map_part(f, diffuse, ambient);
            let back = has_diffuse_map_part(f, back_diffuse, back_ambient);
            f.binary(Op::LogicalOr, front, back)
        };
        let ambient_mapped = {
            let front = has_ambient_map_part(f, ambient);
            let back = has_ambient_map_part(f, back_ambient);
            f.binary(Op::LogicalOr, front, back)
        };
        for (mapped, texture, part) in [
            (diffuse_mapped, diffuse_texture, diffuse_part),
            (ambient_mapped, ambient_texture, ambient_part),
        ] {
            f.if_then(mapped, |f| {
                let (texture, sampler) = (cx.binding(texture), cx.binding(h.sampler));
                let level = terms::Level::Gradient(uv_dx, uv_dy);
                let texel = terms::sample_rgb(f, texture, sampler, uv, level);
                let part = f.math1(M::Saturate, part);
                let modulated = f.mul(texel, part);
                let sum = f.load(color);
                let sum = f.add(sum, modulated);
                f.store(color, sum);
            });
        }
        let sum = f.load(color);
        let one = f.float(1.0);
        let one = f.splat3(one);
        let sum = f.math2(M::Min, sum, one);
        f.store(color, sum);
    });
    let per_vertex_limit = f.float(1.5);
    let per_pixel = f.binary(Op::Greater, model, per_vertex_limit);
    f.if_then(per_pixel, |f| {
        let back_face = f.append(Expression::Unary {
            op: naga::UnaryOperator::LogicalNot,
            expr: front_facing,
        });
        let one = f.float(1.0);
        let sampled = Part::Sampled.value(f);
        let arguments = vec![p, n, c, uv, back_face, uv_dx, uv_dy, one, one, sampled];
        let shaded = f.call(shade, arguments);
        f.store(color, shaded);
    });
    let color = f.load(color);
    let alpha = {
        let front = uniform(cx, &mut f, h.material.alpha);
        let back = uniform(cx, &mut f, h.material.back.alpha);
        f.select(front_facing, front, back)
    };
    let rgba = f.compose(t.vec4, vec![color, alpha]);
    let function = f.finish_returning(rgba);
    add_entry(cx, FRAGMENT_ENTRY, ShaderStage::Fragment, function);
}

/// The uber-shader's module.
pub(crate) fn lower(plan: &UberPlan) -> naga::Module {
    let h = plan.handles();
    let mut cx = ModuleContext::for_interface(plan.interface());
    let light_term = light_term(&mut cx, h.material);
    let shade = shade(&mut cx, h, light_term);
    let output = vertex(&mut cx, plan, shade);
    fragment(&mut cx, h, shade, output);
    cx.module
}
