//! `cs_main`: `results[i] = vec4(shade(samples[i]), 1)`.
//!
//! Each sample is four `vec4<f32>`: world position, world normal and vertex colour in
//! `xyz` (`w` unused) and the UV in `xy` (with, for a two-sided shader, `z` 1 for a back
//! face and 0 for a front one), at binding [`SAMPLES_BINDING`] (read-only storage); the results,
//! one `vec4<f32>` each, at [`RESULTS_BINDING`]. The sample count must be a multiple of
//! [`WORKGROUP_SIZE`]. Textures are read at level 0 (a compute stage has no
//! derivatives), and a normal map's tangent frame is zero (the unperturbed normal).

use crate::COMPUTE_ENTRY;
use crate::builder::FunctionBuilder;
use crate::module::ModuleContext;
use naga::{
    AddressSpace, ArraySize, Binding, BuiltIn, EntryPoint, GlobalVariable, MemoryDecorations,
    ResourceBinding, Scalar, ShaderStage, Span, StorageAccess, StructMember, Type, TypeInner,
    VectorSize,
};
use phongc_plan::ShadeInput;

/// The samples' binding (group 0).
pub const SAMPLES_BINDING: u32 = 8;
/// The results' binding (group 0).
pub const RESULTS_BINDING: u32 = 9;
/// Invocations per workgroup.
pub const WORKGROUP_SIZE: u32 = 64;
/// f32s per sample: position, normal, vertex colour, UV, each padded to four.
pub const SAMPLE_FLOATS: usize = 16;

fn storage(
    cx: &mut ModuleContext,
    name: &str,
    binding: u32,
    ty: naga::Handle<Type>,
    access: StorageAccess,
) -> naga::Handle<GlobalVariable> {
    cx.module.global_variables.append(
        GlobalVariable {
            name: Some(name.into()),
            space: AddressSpace::Storage { access },
            binding: Some(ResourceBinding { group: 0, binding }),
            ty,
            init: None,
            memory_decorations: MemoryDecorations::empty(),
        },
        Span::UNDEFINED,
    )
}

/// The sample and result buffers (`samples`, `results`) and the type of the invocation
/// id.
fn buffers(
    cx: &mut ModuleContext,
) -> (
    naga::Handle<naga::GlobalVariable>,
    naga::Handle<naga::GlobalVariable>,
    naga::Handle<Type>,
) {
    let t = cx.types;
    let member = |name: &str, offset| StructMember {
        name: Some(name.into()),
        ty: t.vec4,
        binding: None,
        offset,
    };
    let sample = cx.module.types.insert(
        Type {
            name: Some("Sample".into()),
            inner: TypeInner::Struct {
                members: vec![
                    member("position", 0),
                    member("normal", 16),
                    member("vertex_color", 32),
                    member("uv", 48),
                ],
                span: 64,
            },
        },
        Span::UNDEFINED,
    );
    let array = |cx: &mut ModuleContext, base, stride| {
        cx.module.types.insert(
            Type {
                name: None,
                inner: TypeInner::Array {
                    base,
                    size: ArraySize::Dynamic,
                    stride,
                },
            },
            Span::UNDEFINED,
        )
    };
    let samples_ty = array(cx, sample, 64);
    let results_ty = array(cx, t.vec4, 16);
    let samples = storage(
        cx,
        "samples",
        SAMPLES_BINDING,
        samples_ty,
        StorageAccess::LOAD,
    );
    let results = storage(
        cx,
        "results",
        RESULTS_BINDING,
        results_ty,
        StorageAccess::LOAD | StorageAccess::STORE,
    );
    let uvec3 = cx.module.types.insert(
        Type {
            name: None,
            inner: TypeInner::Vector {
                size: VectorSize::Tri,
                scalar: Scalar::U32,
            },
        },
        Span::UNDEFINED,
    );

    (samples, results, uvec3)
}

pub(crate) fn entry(
    cx: &mut ModuleContext,
    shade: naga::Handle<naga::Function>,
    parameters: &[ShadeInput],
    plan_two_sided: bool,
) {
    let (samples, results, uvec3) = buffers(cx);
    let t = cx.types;
    let mut f = FunctionBuilder::new(COMPUTE_ENTRY);
    let id = f.argument(
        "id",
        uvec3,
        Some(Binding::BuiltIn(BuiltIn::GlobalInvocationId)),
    );
    let index = f.component(id, 0);
    let index = f.name(index, "index");
    let all_samples = f.global(samples);
    let pointer = f.access(all_samples, index);
    let value = f.load(pointer);
    let field = |f: &mut FunctionBuilder, i: u32, name: &str| {
        let v = f.component(value, i);
        let v = f.xyz(v);
        f.name(v, name)
    };
    let arguments = parameters
        .iter()
        .map(|&input| match input {
            ShadeInput::WorldPosition => field(&mut f, 0, "world_position"),
            ShadeInput::WorldNormal => field(&mut f, 1, "world_normal"),
            ShadeInput::VertexColor => field(&mut f, 2, "vertex_color"),
            ShadeInput::Uv => {
                let v = f.component(value, 3);
                let uv = f.append(naga::Expression::Swizzle {
                    size: VectorSize::Bi,
                    vector: v,
                    pattern: [
                        naga::SwizzleComponent::X,
                        naga::SwizzleComponent::Y,
                        naga::SwizzleComponent::X,
                        naga::SwizzleComponent::X,
                    ],
                });
                f.name(uv, "uv")
            }
            // The samples carry no tangent frame: a normal map's texel then scales the
            // unperturbed normal, which the normalization undoes. The compute check
            // covers the lighting arithmetic; the draws cover the map.
            ShadeInput::WorldTangent | ShadeInput::WorldBitangent => {
                let zero = f.float(0.0);
                f.splat3(zero)
            }
        })
        .collect::<Vec<_>>();
    let mut arguments = arguments;
    if plan_two_sided {
        // A two-sided shader's facing: the fourth field's z, 0 for a front face and 1 for
        // a back face.
        let uv = f.component(value, 3);
        let z = f.component(uv, 2);
        let half = f.float(0.5);
        let front = f.binary(naga::BinaryOperator::Less, z, half);
        arguments.push(f.name(front, "front_facing"));
    }
    let color = f.call(shade, arguments);
    let one = f.float(1.0);
    let rgba = f.compose(t.vec4, vec![color, one]);
    let all_results = f.global(results);
    let target = f.access(all_results, index);
    f.store(target, rgba);
    let function = f.finish();
    cx.module.entry_points.push(EntryPoint {
        name: COMPUTE_ENTRY.into(),
        stage: ShaderStage::Compute,
        early_depth_test: None,
        workgroup_size: [WORKGROUP_SIZE, 1, 1],
        workgroup_size_overrides: None,
        function,
        mesh_info: None,
        task_payload: None,
        incoming_ray_payload: None,
    });
}
