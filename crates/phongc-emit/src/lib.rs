//! The back end of phongc: validates a generated `naga::Module` with every validation
//! flag, then writes it as WGSL, GLSL (450, 330 or 300 es) and SPIR-V 1.0.
//!
//! Writer options are fixed here, never taken from naga's defaults, so the same module
//! gives the same bytes in debug and release builds (naga's SPIR-V writer adds debug names
//! in debug builds by default).

#![warn(missing_docs)]

use naga::back::{glsl, spv, wgsl};
use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};
use naga::{Module, ShaderStage, WithSpan};

/// A module that passed naga's validation, with the analysis the writers need.
pub struct Validated {
    /// The module.
    pub module: Module,
    /// naga's analysis of it.
    pub info: ModuleInfo,
}

/// The GLSL dialects phongc writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum GlslVersion {
    /// `#version 450 core` (Vulkan-era desktop GL).
    #[default]
    V450,
    /// `#version 330 core` (GL 3.3).
    V330,
    /// `#version 300 es` (GLES 3 / WebGL 2).
    Es300,
}

impl GlslVersion {
    /// As written on the command line: `450`, `330`, `300es`.
    pub fn name(self) -> &'static str {
        match self {
            GlslVersion::V450 => "450",
            GlslVersion::V330 => "330",
            GlslVersion::Es300 => "300es",
        }
    }

    fn naga(self) -> glsl::Version {
        match self {
            GlslVersion::V450 => glsl::Version::Desktop(450),
            GlslVersion::V330 => glsl::Version::Desktop(330),
            GlslVersion::Es300 => glsl::Version::Embedded {
                version: 300,
                is_webgl: false,
            },
        }
    }
}

/// Why a module could not be validated or written. Any of these is a bug in phongc's code
/// generator, never a problem with the user's program.
#[derive(Debug, thiserror::Error)]
pub enum EmitError {
    /// naga's validator rejected the module.
    #[error("naga rejected the generated module: {0}")]
    Validation(#[source] Box<WithSpan<naga::valid::ValidationError>>),
    /// The WGSL writer failed.
    #[error("writing WGSL failed: {0}")]
    Wgsl(#[source] wgsl::Error),
    /// The GLSL writer failed for one stage.
    #[error("writing GLSL {version} for the {stage:?} stage failed: {source}")]
    Glsl {
        /// The stage being written.
        stage: ShaderStage,
        /// The dialect.
        version: &'static str,
        /// naga's error.
        #[source]
        source: glsl::Error,
    },
    /// The SPIR-V writer failed.
    #[error("writing SPIR-V failed: {0}")]
    Spirv(#[source] spv::Error),
}

/// Validates `module` with all of naga's validation flags and no optional capabilities.
pub fn validate(module: Module) -> Result<Validated, EmitError> {
    let info = Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(&module)
        .map_err(|e| EmitError::Validation(Box::new(e)))?;
    Ok(Validated { module, info })
}

/// The module as WGSL.
pub fn write_wgsl(v: &Validated) -> Result<String, EmitError> {
    wgsl::write_string(&v.module, &v.info, wgsl::WriterFlags::empty()).map_err(EmitError::Wgsl)
}

/// Every resource at its `@binding` number, so GLSL that can say `layout(binding = N)`
/// does (naga writes no binding for a resource missing from the map).
fn binding_map(module: &Module) -> glsl::BindingMap {
    module
        .global_variables
        .iter()
        .filter_map(|(_, g)| g.binding)
        .filter_map(|b| u8::try_from(b.binding).ok().map(|slot| (b, slot)))
        .collect()
}

/// One stage of a GLSL program.
fn write_glsl_stage(
    v: &Validated,
    version: GlslVersion,
    stage: ShaderStage,
) -> Result<String, EmitError> {
    let err = |source| EmitError::Glsl {
        stage,
        version: version.name(),
        source,
    };
    let options = glsl::Options {
        version: version.naga(),
        // WebGPU's clip space (y up, z in [0, 1]) → GL's, as wgpu's GL backend does.
        writer_flags: glsl::WriterFlags::ADJUST_COORDINATE_SPACE,
        binding_map: binding_map(&v.module),
        zero_initialize_workgroup_memory: false,
    };
    // The module's own entry point for the stage: this crate does not name them.
    let entry_point = v
        .module
        .entry_points
        .iter()
        .find(|e| e.stage == stage)
        .map(|e| e.name.clone())
        .ok_or_else(|| err(glsl::Error::EntryPointNotFound))?;
    let pipeline = glsl::PipelineOptions {
        shader_stage: stage,
        entry_point,
        multiview: None,
    };
    let mut out = String::new();
    let mut writer = glsl::Writer::new(
        &mut out,
        &v.module,
        &v.info,
        &options,
        &pipeline,
        naga::proc::BoundsCheckPolicies::default(),
    )
    .map_err(err)?;
    writer.write().map_err(err)?;
    Ok(out)
}

/// The module as a GLSL vertex shader and a GLSL fragment shader.
pub fn write_glsl(v: &Validated, version: GlslVersion) -> Result<(String, String), EmitError> {
    Ok((
        write_glsl_stage(v, version, ShaderStage::Vertex)?,
        write_glsl_stage(v, version, ShaderStage::Fragment)?,
    ))
}

/// The module as SPIR-V 1.0 words, both entry points in one module.
pub fn write_spirv(v: &Validated) -> Result<Vec<u32>, EmitError> {
    spv::write_vec(&v.module, &v.info, &spirv_options(), None).map_err(EmitError::Spirv)
}

/// The SPIR-V of one entry point alone (with only the functions it calls): what a driver
/// compiles for that stage, for measuring its size.
pub fn write_spirv_stage(
    v: &Validated,
    stage: ShaderStage,
    entry_point: &str,
) -> Result<Vec<u32>, EmitError> {
    let pipeline = spv::PipelineOptions {
        shader_stage: stage,
        entry_point: entry_point.to_string(),
    };
    spv::write_vec(&v.module, &v.info, &spirv_options(), Some(&pipeline)).map_err(EmitError::Spirv)
}

fn spirv_options() -> spv::Options<'static> {
    spv::Options {
        lang_version: (1, 0),
        // Explicit flags: never `DEBUG`, so debug and release builds agree. The y flip
        // matches what wgpu's Vulkan backend does with the same module.
        flags: spv::WriterFlags::ADJUST_COORDINATE_SPACE | spv::WriterFlags::LABEL_VARYINGS,
        debug_info: None,
        ..spv::Options::default()
    }
}

/// SPIR-V words as the bytes of a `.spv` file (little-endian).
pub fn spirv_bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

#[cfg(test)]
mod tests;
