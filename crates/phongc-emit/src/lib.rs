//! The back end of phongc: validates a generated `naga::Module` with every validation
//! flag, then writes it as WGSL, GLSL (450, 330 or 300 es) and SPIR-V 1.0.
//!
//! Writer options are fixed here, never taken from naga's defaults, so the same module
//! gives the same bytes in debug and release builds (naga's SPIR-V writer adds debug names
//! in debug builds by default).

#![warn(missing_docs)]

use naga::back::{glsl, hlsl, msl, spv, wgsl};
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

/// The clip space a GLSL vertex stage writes `gl_Position` in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum GlslClipSpace {
    /// OpenGL's: `gl_Position` is what the host's projection makes of the world (a
    /// gluPerspective-style matrix maps depth to [−1, 1]); y up, so rows read bottom-up,
    /// and the mesh's counter-clockwise triangles are front faces.
    #[default]
    OpenGl,
    /// WebGPU's clip space (z in [0, 1]) converted at the end of the vertex stage the way
    /// wgpu's GL backend expects: y negated and z mapped to [−1, 1]. For hosts that pass
    /// WebGPU projections and render through wgpu's GL backend; with it, front faces are
    /// clockwise and rows read top-down.
    WgpuGl,
}

impl GlslClipSpace {
    /// As written on the command line and in the manifest: `opengl`, `wgpu-gl`.
    pub fn name(self) -> &'static str {
        match self {
            GlslClipSpace::OpenGl => "opengl",
            GlslClipSpace::WgpuGl => "wgpu-gl",
        }
    }

    fn flags(self) -> glsl::WriterFlags {
        match self {
            GlslClipSpace::OpenGl => glsl::WriterFlags::empty(),
            GlslClipSpace::WgpuGl => glsl::WriterFlags::ADJUST_COORDINATE_SPACE,
        }
    }
}

/// What a GL host binds one GLSL stage by: GLSL 330 and 300 es cannot say
/// `layout(binding = N)` or `layout(location = N)` for everything, so names are the
/// interface.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GlslNames {
    /// Each vertex input's attribute name, by location (vertex stage only).
    pub attributes: Vec<(u32, String)>,
    /// The uniform block or combined sampler declared for each resource binding the stage
    /// reads, by (group, binding). A sampler has none of its own: GLSL combines it with
    /// the texture it samples.
    pub resources: Vec<((u32, u32), String)>,
}

/// One GLSL stage: its source and the names it binds by.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GlslStage {
    /// The source text.
    pub source: String,
    /// Its attribute, uniform block and sampler names.
    pub names: GlslNames,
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
    /// The Metal Shading Language writer failed.
    #[error("writing MSL failed: {0}")]
    Msl(#[source] msl::Error),
    /// The HLSL writer failed.
    #[error("writing HLSL failed: {0}")]
    Hlsl(#[source] hlsl::Error),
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
    clip_space: GlslClipSpace,
    stage: ShaderStage,
) -> Result<GlslStage, EmitError> {
    let err = |source| EmitError::Glsl {
        stage,
        version: version.name(),
        source,
    };
    let options = glsl::Options {
        version: version.naga(),
        writer_flags: clip_space.flags(),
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
    let reflection = writer.write().map_err(err)?;
    let names = names(&v.module, stage, reflection, &out);
    Ok(GlslStage { source: out, names })
}

/// The `layout(location = N) in TYPE NAME;` declarations of `source`: naga reflects
/// attribute names only where it cannot write a location, so where it can, they are read
/// from its output.
fn located_inputs(source: &str) -> Vec<(u32, String)> {
    source
        .lines()
        .filter_map(|line| {
            let rest = line.strip_prefix("layout(location = ")?;
            let (location, declaration) = rest.split_once(") in ")?;
            let name = declaration.strip_suffix(';')?.split_whitespace().last()?;
            Some((location.parse().ok()?, name.to_string()))
        })
        .collect()
}

/// The host-visible names in naga's reflection of one stage, in binding order.
fn names(
    module: &Module,
    stage: ShaderStage,
    reflection: glsl::ReflectionInfo,
    source: &str,
) -> GlslNames {
    let binding_of = |h: naga::Handle<naga::GlobalVariable>| {
        module.global_variables[h]
            .binding
            .as_ref()
            .map(|b| (b.group, b.binding))
    };
    let mut resources: Vec<((u32, u32), String)> = reflection
        .uniforms
        .iter()
        .filter_map(|(&h, name)| binding_of(h).map(|b| (b, name.clone())))
        .chain(
            reflection
                .texture_mapping
                .iter()
                .filter_map(|(name, mapping)| {
                    binding_of(mapping.texture).map(|b| (b, name.clone()))
                }),
        )
        .collect();
    resources.sort();
    // The vertex stage's `varying` map holds the inputs without a written location; the
    // fragment stage's, its output.
    let mut attributes: Vec<(u32, String)> = match stage {
        ShaderStage::Vertex => reflection
            .varying
            .into_iter()
            .map(|(name, at)| (at.location, name))
            .chain(located_inputs(source))
            .collect(),
        _ => Vec::new(),
    };
    attributes.dedup();
    attributes.sort();
    GlslNames {
        attributes,
        resources,
    }
}

/// The module as a GLSL vertex shader and a GLSL fragment shader in OpenGL's clip space.
pub fn write_glsl(v: &Validated, version: GlslVersion) -> Result<(String, String), EmitError> {
    let [vertex, fragment] = write_glsl_stages(v, version, GlslClipSpace::OpenGl)?;
    Ok((vertex.source, fragment.source))
}

/// The vertex and fragment stages as GLSL, with the names a host binds them by.
pub fn write_glsl_stages(
    v: &Validated,
    version: GlslVersion,
    clip_space: GlslClipSpace,
) -> Result<[GlslStage; 2], EmitError> {
    Ok([
        write_glsl_stage(v, version, clip_space, ShaderStage::Vertex)?,
        write_glsl_stage(v, version, clip_space, ShaderStage::Fragment)?,
    ])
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

/// The module as Metal Shading Language 2.0, both entry points in one file. Each
/// resource is at its binding number in its kind's Metal slots: the camera at
/// `[[buffer(0)]]`, the lights at `[[buffer(1)]]`, the material at `[[buffer(2)]]`, the
/// sampler at `[[sampler(3)]]`, the textures at `[[texture(4)]]` and `[[texture(5)]]`.
pub fn write_msl(v: &Validated) -> Result<String, EmitError> {
    let mut resources = msl::BindingMap::new();
    for (_, global) in v.module.global_variables.iter() {
        let Some(binding) = global.binding else {
            continue;
        };
        let Ok(slot) = u8::try_from(binding.binding) else {
            continue;
        };
        let mut target = msl::BindTarget::default();
        match v.module.types[global.ty].inner {
            naga::TypeInner::Image { .. } => target.texture = Some(slot),
            naga::TypeInner::Sampler { .. } => {
                target.sampler = Some(msl::BindSamplerTarget::Resource(slot))
            }
            _ => target.buffer = Some(slot),
        }
        resources.insert(binding, target);
    }
    let per_entry_point_map = v
        .module
        .entry_points
        .iter()
        .map(|e| {
            let resources = msl::EntryPointResources {
                resources: resources.clone(),
                ..msl::EntryPointResources::default()
            };
            (e.name.clone(), resources)
        })
        .collect();
    let options = msl::Options {
        lang_version: (2, 0),
        per_entry_point_map,
        fake_missing_bindings: false,
        ..msl::Options::default()
    };
    let (text, _) = msl::write_string(
        &v.module,
        &v.info,
        &options,
        &msl::PipelineOptions::default(),
    )
    .map_err(EmitError::Msl)?;
    Ok(text)
}

/// The module as HLSL for shader model 5.1, both entry points in one file (`vs_main`,
/// `fs_main`); each resource in register space `group` at its binding number (naga's
/// `fake_missing_bindings`).
pub fn write_hlsl(v: &Validated) -> Result<String, EmitError> {
    let options = hlsl::Options {
        shader_model: hlsl::ShaderModel::V5_1,
        fake_missing_bindings: true,
        ..hlsl::Options::default()
    };
    let pipeline = hlsl::PipelineOptions { entry_point: None };
    let mut text = String::new();
    let mut writer = hlsl::Writer::new(&mut text, &options, &pipeline);
    writer
        .write(&v.module, &v.info, None)
        .map_err(EmitError::Hlsl)?;
    Ok(text)
}

/// SPIR-V words as the bytes of a `.spv` file (little-endian).
pub fn spirv_bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

#[cfg(test)]
mod tests;
