//! The numerical cross-check: the generated lighting code run over a buffer of samples in
//! a compute shader, and the buffers' layout. For tests and tools that check the shaders'
//! arithmetic; an engine does not need it.

use crate::Error;
use phongc_emit::Validated;
use phongc_plan::LightingPlan;

pub use phongc_lower::{
    COMPUTE_ENTRY as ENTRY, RESULTS_BINDING, SAMPLE_FLOATS, SAMPLES_BINDING, WORKGROUP_SIZE,
};

/// The compute module for `plan` (entry point [`ENTRY`]), validated: the same lighting
/// code as the shader's, evaluated over a buffer of samples.
pub fn module(plan: &LightingPlan) -> Result<Validated, Error> {
    phongc_emit::validate(phongc_lower::lower_compute(plan))
        .map_err(|e| Error::internal(&plan.name, e))
}
