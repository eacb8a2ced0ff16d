//! The code generator of phongc: lowers a [`LightingPlan`] to a `naga::Module` directly,
//! without writing and re-parsing shader text.
//!
//! The module has one helper, `shade` (the equation), and the two entry points
//! `vs_main` and `fs_main`. It emits only what the plan asks for: a term the plan dropped
//! has no code, an input it does not list is not declared.
//!
//! Degenerate input is handled here, as docs/language.md, "The lighting equation" requires; see [`guards`] for the defined
//! results.

#![warn(missing_docs)]

mod builder;
mod compute;
mod entry;
pub mod guards;
mod module;
mod shade;
mod terms;
mod types;
mod uber;

use phongc_plan::LightingPlan;

/// The vertex entry point's name.
pub const VERTEX_ENTRY: &str = "vs_main";
/// The fragment entry point's name.
pub const FRAGMENT_ENTRY: &str = "fs_main";
/// The compute entry point's name (cross-check modules only).
pub const COMPUTE_ENTRY: &str = "cs_main";

pub use compute::{RESULTS_BINDING, SAMPLE_FLOATS, SAMPLES_BINDING, WORKGROUP_SIZE};

/// Generates the naga module for `plan`. The result is unvalidated; `phongc-emit`
/// validates it.
pub fn lower(plan: &LightingPlan) -> naga::Module {
    use shade::{Factor, Part, ShadeFunction};
    let mut cx = module::ModuleContext::for_interface(plan.interface());
    let e = plan.evaluation();
    let separate = plan.equation.separate_specular;
    // A per-vertex shader's textures are applied per fragment: its own `shade` sums the
    // plain terms, and each modulated part has a function of its own.
    let (plain, modulated) = match &e.stage {
        phongc_plan::StageWiring::Vertex { modulated, .. } => (Factor::Plain, modulated.as_slice()),
        phongc_plan::StageWiring::Fragment { .. } => (Factor::Any, &[][..]),
    };
    let (color, specular) = if separate {
        (Part::Primary, Some(Part::Secondary))
    } else {
        (Part::All, None)
    };
    let plain_function = |part: Part| ShadeFunction {
        factor: plain,
        ..ShadeFunction::whole(part)
    };
    let shaders = entry::Shade {
        color: shade::build(&mut cx, e, plain_function(color)),
        specular: specular.map(|part| shade::build(&mut cx, e, plain_function(part))),
        modulated: modulated
            .iter()
            .map(|m| {
                let part = match (separate, m.part.specular) {
                    (false, _) => Part::All,
                    (true, false) => Part::Primary,
                    (true, true) => Part::Secondary,
                };
                let varying = phongc_plan::VaryingValue::Modulated {
                    part: m.part,
                    back: false,
                };
                let name = format!("shade_{}", varying.name());
                let function = ShadeFunction {
                    part,
                    factor: Factor::Texture(m.texture),
                    name: &name,
                };
                shade::build(&mut cx, e, function)
            })
            .collect(),
    };
    let varyings = entry::vertex(&mut cx, plan, &shaders);
    entry::fragment(&mut cx, plan, shaders.color, varyings);
    cx.module
}

/// Generates a compute module that evaluates `plan`'s lighting (the same `shade` function
/// as [`lower`]) for every sample of a storage buffer: the GPU half of the numerical
/// cross-check. Its uniforms are `plan`'s; see [`SAMPLES_BINDING`] and [`RESULTS_BINDING`] for the buffers.
pub fn lower_compute(plan: &LightingPlan) -> naga::Module {
    let mut cx = module::ModuleContext::for_interface(plan.interface());
    let shade = shade::build_at(
        &mut cx,
        plan.evaluation(),
        shade::ShadeFunction::whole(shade::Part::All),
        terms::Level::Zero,
    );
    compute::entry(
        &mut cx,
        shade,
        &plan.evaluation().parameters(),
        plan.evaluation().two_sided.is_some(),
    );
    cx.module
}

/// Generates the uber-shader's module: every feature, chosen by run-time flags (see
/// `phongc_plan::uber`). Unvalidated, like [`lower`].
pub fn lower_uber(plan: &phongc_plan::uber::UberPlan) -> naga::Module {
    uber::lower(plan)
}
