//! `vs_main` and `fs_main`.

use crate::builder::FunctionBuilder;
use crate::module::ModuleContext;
use crate::{FRAGMENT_ENTRY, VERTEX_ENTRY};
use naga::{
    Binding, BuiltIn, EntryPoint, Expression, Function, Handle, Interpolation, Sampling,
    ShaderStage, Span, StructMember, Type, TypeInner,
};
use phongc_plan::{
    ClipTransform, Interface, LightingPlan, MemberRef, ShadeInput, StageWiring,
    VaryingInterpolation, VaryingRef, VertexValue,
};

pub(crate) fn location(location: u32, interpolation: Option<VaryingInterpolation>) -> Binding {
    let (interpolation, sampling) = match interpolation {
        None => (None, None),
        Some(VaryingInterpolation::Perspective) => {
            (Some(Interpolation::Perspective), Some(Sampling::Center))
        }
        // No sampling: WGSL's `@interpolate(flat)` takes the first (provoking) vertex.
        Some(VaryingInterpolation::Flat) => (Some(Interpolation::Flat), None),
    };
    Binding::Location {
        location,
        interpolation,
        sampling,
        blend_src: None,
        per_primitive: false,
    }
}

/// The `VertexOutput` struct: clip position, then the interface's varyings in order.
pub(crate) fn vertex_output(cx: &mut ModuleContext, interface: &Interface) -> Handle<Type> {
    let t = cx.types;
    let mut members = vec![StructMember {
        name: Some("clip_position".into()),
        ty: t.vec4,
        binding: Some(Binding::BuiltIn(BuiltIn::Position { invariant: false })),
        offset: 0,
    }];
    for (i, varying) in interface.varyings.iter().enumerate() {
        members.push(StructMember {
            name: Some(varying.name.into()),
            ty: t.vector(varying.value.format()),
            binding: Some(location(varying.location, Some(varying.interpolation))),
            offset: 16 + 16 * i as u32,
        });
    }
    let span = 16 * members.len() as u32;
    cx.module.types.insert(
        Type {
            name: Some("VertexOutput".into()),
            inner: TypeInner::Struct { members, span },
        },
        Span::UNDEFINED,
    )
}

pub(crate) fn add_entry(
    cx: &mut ModuleContext,
    name: &str,
    stage: ShaderStage,
    function: naga::Function,
) {
    cx.module.entry_points.push(EntryPoint {
        name: name.into(),
        stage,
        early_depth_test: None,
        workgroup_size: [0; 3],
        workgroup_size_overrides: None,
        function,
        mesh_info: None,
        task_payload: None,
        incoming_ray_payload: None,
    });
}

/// The `shade` functions a module has: one for the whole colour, or (separate specular)
/// one for the colour without the specular sum and one for that sum; and a per-vertex
/// shader's one per modulated part, in the plan's order.
pub(crate) struct Shade {
    pub color: Handle<Function>,
    pub specular: Option<Handle<Function>>,
    pub modulated: Vec<Handle<Function>>,
}

/// `vs_main`; returns the `VertexOutput` struct it declares, for the fragment stage.
pub(crate) fn vertex(cx: &mut ModuleContext, plan: &LightingPlan, shaders: &Shade) -> Handle<Type> {
    let shade = shaders.color;
    let t = cx.types;
    let (interface, evaluation) = (plan.interface(), plan.evaluation());
    let output = vertex_output(cx, interface);
    let mut f = FunctionBuilder::new(VERTEX_ENTRY);
    let inputs = vertex_inputs(cx, &mut f, interface);
    f.set_result(output, None);
    let one = f.float(1.0);
    let local = f.compose(t.vec4, vec![inputs[evaluation.position.index()], one]);
    let to_world = |cx: &ModuleContext, f: &mut FunctionBuilder, model: MemberRef| {
        let model = load(cx, f, model);
        let world = f.mul(model, local);
        f.name(world, "world")
    };
    let (clip, world) = match evaluation.clip {
        ClipTransform::ViaWorld { model, view_proj } => {
            let world = to_world(cx, &mut f, model);
            let view_proj = load(cx, &mut f, view_proj);
            (f.mul(view_proj, world), Some(world))
        }
        ClipTransform::Direct { model_view_proj } => {
            let matrix = load(cx, &mut f, model_view_proj);
            (f.mul(matrix, local), None)
        }
    };
    let value = |cx: &mut ModuleContext, f: &mut FunctionBuilder, value: VertexValue| match value {
        VertexValue::WorldPosition(model) => {
            // The plan reaches clip space through the world wherever it reads the world
            // position, so `world` is there; computing it again would also be right.
            let world = world.unwrap_or_else(|| to_world(cx, f, model));
            let p = f.xyz(world);
            f.name(p, "world_position")
        }
        VertexValue::WorldNormal {
            normal,
            matrix,
            unit,
        } => {
            let matrix = load(cx, f, matrix);
            let n = f.mul(matrix, inputs[normal.index()]);
            let n = if unit { unit_vector(cx, f, n) } else { n };
            f.name(n, "world_normal")
        }
        VertexValue::Attribute(input) => inputs[input.index()],
        VertexValue::WorldTangent { tangent, model } => {
            let direction = f.xyz(inputs[tangent.index()]);
            let t = surface_direction(cx, f, model, direction);
            let t = unit_vector(cx, f, t);
            f.name(t, "world_tangent")
        }
        VertexValue::WorldBitangent {
            normal,
            tangent,
            model,
        } => {
            let tangent = inputs[tangent.index()];
            let (direction, sign) = (f.xyz(tangent), f.component(tangent, 3));
            let cross = f.math2(naga::MathFunction::Cross, inputs[normal.index()], direction);
            let bitangent = f.mul(cross, sign);
            let b = surface_direction(cx, f, model, bitangent);
            let b = unit_vector(cx, f, b);
            f.name(b, "world_bitangent")
        }
    };
    let mut fields = vec![clip];
    match &evaluation.stage {
        StageWiring::Vertex {
            arguments: parameters,
            back_color,
            uv,
            ..
        } => {
            let arguments: Vec<_> = parameters
                .iter()
                .map(|&(_, v)| value(cx, &mut f, v))
                .collect();
            // Two-sided: the vertex is lit for either face, and the fragment stage takes
            // the colour of the face it draws (as OpenGL's fixed function does).
            let faces: &[Option<bool>] = match back_color {
                None => &[None],
                Some(_) => &[Some(true), Some(false)],
            };
            // The varyings' order: colours (front, back), then specular sums (front, back),
            // then each modulated part's (front, back).
            let functions = [shade]
                .into_iter()
                .chain(shaders.specular)
                .chain(shaders.modulated.iter().copied());
            for function in functions {
                for &face in faces {
                    let mut call = arguments.clone();
                    if let Some(front) = face {
                        call.push(f.append(Expression::Literal(naga::Literal::Bool(front))));
                    }
                    fields.push(f.call(function, call));
                }
            }
            // Then the UV the fragment stage samples its textures at.
            if uv.is_some() {
                let at = parameters
                    .iter()
                    .position(|&(input, _)| input == ShadeInput::Uv);
                fields.extend(at.map(|i| arguments[i]));
            }
        }
        StageWiring::Fragment { varyings, .. } => {
            fields.extend(varyings.iter().map(|&(_, v)| value(cx, &mut f, v)));
        }
    }
    let out = f.compose(output, fields);
    let function = f.finish_returning(out);
    add_entry(cx, VERTEX_ENTRY, ShaderStage::Vertex, function);
    output
}

/// Declares `vs_main`'s arguments, one per vertex input in the interface's order.
pub(crate) fn vertex_inputs(
    cx: &ModuleContext,
    f: &mut FunctionBuilder,
    interface: &Interface,
) -> Vec<Handle<Expression>> {
    interface
        .vertex_inputs
        .iter()
        .map(|v| {
            let ty = cx.types.vector(v.format);
            f.argument(v.name, ty, Some(location(v.location, None)))
        })
        .collect()
}

/// `v` at unit length, zero where it has no usable direction: a normal map's frame at a
/// vertex, whatever lengths the model matrix gave its vectors.
fn unit_vector(
    cx: &mut ModuleContext,
    f: &mut FunctionBuilder,
    v: Handle<Expression>,
) -> Handle<Expression> {
    crate::terms::normalize(cx, f, v, crate::terms::Extent::Unbounded)
}

/// `mat3(model) · direction`: a direction along the surface (a tangent), which moves with
/// it, mirrored where the model matrix mirrors.
fn surface_direction(
    cx: &ModuleContext,
    f: &mut FunctionBuilder,
    model: MemberRef,
    direction: Handle<Expression>,
) -> Handle<Expression> {
    let zero = f.float(0.0);
    let direction = f.compose(cx.types.vec4, vec![direction, zero]);
    let model = load(cx, f, model);
    let moved = f.mul(model, direction);
    f.xyz(moved)
}

/// Loads a uniform member.
pub(crate) fn load(
    cx: &ModuleContext,
    f: &mut FunctionBuilder,
    member: MemberRef,
) -> Handle<Expression> {
    let (global, index) = cx.member(member);
    f.load_member(global, index)
}

/// Reads `varying` from the fragment stage's `input`.
pub(crate) fn read_varying(
    f: &mut FunctionBuilder,
    input: Handle<Expression>,
    varying: VaryingRef,
) -> Handle<Expression> {
    // Member 0 is the clip position.
    f.component(input, varying.index() as u32 + 1)
}

/// `fs_main`, reading the `VertexOutput` struct that [`vertex`] declared.
pub(crate) fn fragment(
    cx: &mut ModuleContext,
    plan: &LightingPlan,
    shade: Handle<Function>,
    output: Handle<Type>,
) {
    let t = cx.types;
    let mut f = FunctionBuilder::new(FRAGMENT_ENTRY);
    let input = f.argument("input", output, None);
    let front_facing = plan.evaluation().two_sided.as_ref().map(|_| {
        let boolean = cx.types.boolean(&mut cx.module.types);
        f.argument(
            "front_facing",
            boolean,
            Some(Binding::BuiltIn(BuiltIn::FrontFacing)),
        )
    });
    f.set_result(t.vec4, Some(location(0, None)));
    let color = match &plan.evaluation().stage {
        StageWiring::Vertex {
            color,
            back_color,
            specular_color,
            modulated,
            uv,
            ..
        } => {
            let interpolation = plan.interface().varyings[color.index()].interpolation;
            let face_color = |f: &mut FunctionBuilder,
                              front: VaryingRef,
                              back: Option<VaryingRef>| {
                let mut c = read_varying(f, input, front);
                if let (Some(back), Some(facing)) = (back, front_facing) {
                    let back = read_varying(f, input, back);
                    c = f.select(facing, c, back);
                }
                match interpolation {
                    // Interpolated colours leave [0, 1] where the rasterizer extrapolates: a
                    // pixel centre that snapping puts inside a sliver can lie outside the
                    // unsnapped triangle, with barycentrics far from [0, 1]. docs/language.md, "The lighting equation" clamps
                    // the output.
                    VaryingInterpolation::Perspective => f.math1(naga::MathFunction::Saturate, c),
                    VaryingInterpolation::Flat => c,
                }
            };
            let mut sum = face_color(&mut f, *color, *back_color);
            let mut parts = 1;
            // GL_SEPARATE_SPECULAR_COLOR: the specular sum, clamped and interpolated
            // apart, is added here.
            if let Some((front, back)) = specular_color {
                let s = face_color(&mut f, *front, *back);
                sum = f.add(sum, s);
                parts += 1;
            }
            // GL_MODULATE: each modulated part, clamped and interpolated apart, times its
            // texture's texel at the fragment.
            let uv = uv.map(|uv| read_varying(&mut f, input, uv));
            for m in modulated {
                // The plan passes the UV on wherever there is a modulated part.
                let Some(uv) = uv else { break };
                let part = face_color(&mut f, m.color, m.back_color);
                let (texture, sampler) =
                    (cx.binding(m.texture.texture), cx.binding(m.texture.sampler));
                let texel = crate::terms::sample_rgb(
                    &mut f,
                    texture,
                    sampler,
                    uv,
                    crate::terms::Level::Implicit,
                );
                let part = f.mul(texel, part);
                sum = f.add(sum, part);
                parts += 1;
            }
            // And the sum clamped, as docs/language.md, "The lighting equation" clamps the output.
            if parts > 1 {
                let one = f.float(1.0);
                let one = f.splat3(one);
                sum = f.math2(naga::MathFunction::Min, sum, one);
            }
            sum
        }
        StageWiring::Fragment { arguments, .. } => {
            let mut arguments: Vec<_> = arguments
                .iter()
                .map(|&(_, v)| read_varying(&mut f, input, v))
                .collect();
            arguments.extend(front_facing);
            f.call(shade, arguments)
        }
    };
    let alpha = match plan.equation.alpha {
        None => f.float(1.0),
        // A translucent shader's alpha, the back material's on a back face.
        Some(a) => {
            let front = cx.scalar_constant("ALPHA", a.front);
            let front = f.constant(front);
            match front_facing {
                Some(facing) if a.back != a.front => {
                    let back = cx.scalar_constant("BACK_ALPHA", a.back);
                    let back = f.constant(back);
                    f.select(facing, front, back)
                }
                _ => front,
            }
        }
    };
    // An opacity map multiplies it, read at the fragment's UV.
    let alpha = match (plan.evaluation().alpha_map, plan.alpha_map_uv()) {
        (Some(map), Some(uv)) => {
            let uv = read_varying(&mut f, input, uv);
            let (texture, sampler) = (cx.binding(map.read.texture), cx.binding(map.read.sampler));
            let level = crate::terms::Level::Implicit;
            let texel = crate::terms::sample_rgba(&mut f, texture, sampler, uv, level);
            let opacity = crate::terms::channel_of(&mut f, t.vec3, texel, true, map.channel);
            let opacity = f.name(opacity, "map_opacity");
            f.mul(alpha, opacity)
        }
        _ => alpha,
    };
    // A cut-out (docs/language.md "Cut-outs") discards what is below its cutoff, as
    // `glAlphaFunc(GL_GEQUAL, c)` does, and writes the rest opaque. The test comes last,
    // after every texture is sampled, so that no derivative follows a discard.
    let alpha = match plan.equation.alpha.and_then(|a| a.cutoff) {
        Some(c) => {
            let cutoff = cx.scalar_constant("ALPHA_CUTOFF", c);
            let cutoff = f.constant(cutoff);
            let below = f.binary(naga::BinaryOperator::Less, alpha, cutoff);
            f.if_then(below, |f| f.discard());
            f.float(1.0)
        }
        None => alpha,
    };
    let rgba = f.compose(t.vec4, vec![color, alpha]);
    let function = f.finish_returning(rgba);
    add_entry(cx, FRAGMENT_ENTRY, ShaderStage::Fragment, function);
}
