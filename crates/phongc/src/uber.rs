//! The uber-shader, compiled through the same lowering and validation as every shader:
//! the baseline for measuring what specialisation saves.

use crate::Error;
use phongc_emit::Validated;
use phongc_plan::RecordStorage;
use phongc_plan::uber::{UBER_NAME, UberPlan, uber_plan, uber_plan_with};

/// The validated uber-shader.
pub struct CompiledUber {
    /// Its interface (fixed: every input and binding).
    pub plan: UberPlan,
    /// The naga module and its analysis.
    pub validated: Validated,
    /// The module the GLSL targets are written from: its lights in a uniform array.
    glsl_validated: Validated,
}

fn internal(source: phongc_emit::EmitError) -> Error {
    Error::internal(UBER_NAME, source)
}

/// Lowers and validates the uber-shader.
///
/// ```
/// let uber = phongc::compile_uber()?;
/// assert!(uber.wgsl()?.contains("fn light_term"));
/// # Ok::<(), phongc::Error>(())
/// ```
pub fn compile_uber() -> Result<CompiledUber, Error> {
    let plan = uber_plan();
    let validated = phongc_emit::validate(phongc_lower::lower_uber(&plan)).map_err(internal)?;
    let glsl = uber_plan_with(RecordStorage::Uniform);
    let glsl_validated =
        phongc_emit::validate(phongc_lower::lower_uber(&glsl)).map_err(internal)?;
    Ok(CompiledUber {
        plan,
        validated,
        glsl_validated,
    })
}

impl CompiledUber {
    /// WGSL source.
    pub fn wgsl(&self) -> Result<String, Error> {
        phongc_emit::write_wgsl(&self.validated).map_err(internal)
    }

    /// GLSL vertex and fragment shader sources.
    pub fn glsl(&self, version: phongc_emit::GlslVersion) -> Result<(String, String), Error> {
        phongc_emit::write_glsl(&self.glsl_validated, version).map_err(internal)
    }

    /// The size of its fragment stage.
    pub fn fragment_size(&self) -> Result<crate::size::StageSize, Error> {
        crate::stats::fragment_size(&self.validated, UBER_NAME)
    }

    /// SPIR-V 1.0 words, both entry points.
    pub fn spirv(&self) -> Result<Vec<u32>, Error> {
        phongc_emit::write_spirv(&self.validated).map_err(internal)
    }
}
