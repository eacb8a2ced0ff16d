//! `vs_main` and `fs_main`.

use crate::builder::FunctionBuilder;
use crate::module::ModuleContext;
use crate::shade::ShadeSignature;
use crate::{FRAGMENT_ENTRY, VERTEX_ENTRY};
use naga::{
    Binding, BuiltIn, EntryPoint, Expression, Handle, Interpolation, Sampling, ShaderStage, Span,
    StructMember, Type, TypeInner,
};
use phongc_plan::{
    CameraField, Field, Interface, LightingPlan, Stage, VaryingInterpolation, VaryingValue,
    VertexAttribute,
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
            ty: t.vector(varying.components),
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

/// `vs_main`; returns the `VertexOutput` struct it declares, for the fragment stage.
pub(crate) fn vertex(
    cx: &mut ModuleContext,
    plan: &LightingPlan,
    shade: ShadeSignature,
) -> Handle<Type> {
    let t = cx.types;
    let output = vertex_output(cx, &plan.interface);
    let mut f = FunctionBuilder::new(VERTEX_ENTRY);
    let input = |f: &mut FunctionBuilder, attribute: VertexAttribute| {
        plan.interface.has_input(attribute).then(|| {
            let ty = t.vector(attribute.format().components());
            f.argument(
                attribute.name(),
                ty,
                Some(location(attribute.location(), None)),
            )
        })
    };
    // Every plan reads the position; the other attributes only where a term uses them.
    let position = {
        let p = VertexAttribute::Position;
        f.argument(
            p.name(),
            t.vector(p.format().components()),
            Some(location(p.location(), None)),
        )
    };
    let normal = input(&mut f, VertexAttribute::Normal);
    let color = input(&mut f, VertexAttribute::Color);
    let uv = input(&mut f, VertexAttribute::Uv);
    f.set_result(output, None);
    let camera = cx.camera.global;
    let one = f.float(1.0);
    let local = f.compose(t.vec4, vec![position, one]);
    let model = f.load_member(camera, cx.member(Field::Camera(CameraField::Model)).1);
    let world = f.mul(model, local);
    let world = f.name(world, "world");
    let view_proj = f.load_member(camera, cx.member(Field::Camera(CameraField::ViewProj)).1);
    let clip = f.mul(view_proj, world);
    let world_position = plan.needs_position().then(|| {
        let p = f.xyz(world);
        f.name(p, "world_position")
    });
    let world_normal = normal.map(|normal| {
        let matrix = f.load_member(
            camera,
            cx.member(Field::Camera(CameraField::NormalMatrix)).1,
        );
        let n = f.mul(matrix, normal);
        f.name(n, "world_normal")
    });
    let mut fields = vec![clip];
    match plan.stage {
        Stage::Vertex => {
            let arguments = shade_arguments(shade, world_position, world_normal, color, uv);
            let c = f.call(shade.function, arguments);
            fields.push(c);
        }
        Stage::Fragment => {
            for varying in &plan.interface.varyings {
                let value = match varying.value {
                    VaryingValue::WorldPosition => world_position,
                    VaryingValue::WorldNormal => world_normal,
                    VaryingValue::VertexColor => color,
                    VaryingValue::Uv => uv,
                    // Only vertex-stage plans (and the uber-shader) pass colours.
                    VaryingValue::Color | VaryingValue::FlatColor | VaryingValue::SmoothColor => {
                        None
                    }
                };
                let Some(value) = value else {
                    unreachable!("varying `{}` has no source", varying.name)
                };
                fields.push(value);
            }
        }
    }
    let out = f.compose(output, fields);
    let function = f.finish_returning(out);
    add_entry(cx, VERTEX_ENTRY, ShaderStage::Vertex, function);
    output
}

fn shade_arguments(
    shade: ShadeSignature,
    world_position: Option<Handle<Expression>>,
    world_normal: Option<Handle<Expression>>,
    vertex_color: Option<Handle<Expression>>,
    uv: Option<Handle<Expression>>,
) -> Vec<Handle<Expression>> {
    [
        (shade.world_position, world_position),
        (shade.world_normal, world_normal),
        (shade.vertex_color, vertex_color),
        (shade.uv, uv),
    ]
    .into_iter()
    .filter(|(wanted, _)| *wanted)
    .map(|(_, value)| match value {
        Some(v) => v,
        None => unreachable!("shade takes an argument the stage does not have"),
    })
    .collect()
}

/// `fs_main`, reading the `VertexOutput` struct that [`vertex`] declared.
pub(crate) fn fragment(
    cx: &mut ModuleContext,
    plan: &LightingPlan,
    shade: ShadeSignature,
    output: Handle<Type>,
) {
    let t = cx.types;
    let mut f = FunctionBuilder::new(FRAGMENT_ENTRY);
    let input = f.argument("input", output, None);
    f.set_result(t.vec4, Some(location(0, None)));
    let varying = |f: &mut FunctionBuilder, value: VaryingValue| {
        plan.interface
            .varying(value)
            .map(|v| f.component(input, v.location + 1))
    };
    let color = match plan.stage {
        Stage::Vertex => match varying(&mut f, VaryingValue::Color) {
            // Interpolated colours leave [0, 1] where the rasterizer extrapolates: a pixel
            // centre that snapping puts inside a sliver can lie outside the unsnapped
            // triangle, with barycentrics far from [0, 1]. SPEC §2 clamps the output.
            Some(c) if plan.color_interpolation == VaryingInterpolation::Perspective => {
                f.math1(naga::MathFunction::Saturate, c)
            }
            Some(c) => c,
            None => unreachable!("a vertex-stage plan passes the colour"),
        },
        Stage::Fragment => {
            let p = varying(&mut f, VaryingValue::WorldPosition);
            let n = varying(&mut f, VaryingValue::WorldNormal);
            let c = varying(&mut f, VaryingValue::VertexColor);
            let uv = varying(&mut f, VaryingValue::Uv);
            let arguments = shade_arguments(shade, p, n, c, uv);
            f.call(shade.function, arguments)
        }
    };
    let one = f.float(1.0);
    let rgba = f.compose(t.vec4, vec![color, one]);
    let function = f.finish_returning(rgba);
    add_entry(cx, FRAGMENT_ENTRY, ShaderStage::Fragment, function);
}
