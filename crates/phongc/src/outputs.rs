use crate::{CompiledShader, Error, manifest};
use phongc_emit::GlslVersion;

/// A kind of output file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Target {
    /// `<name>.wgsl`
    Wgsl,
    /// `<name>.vert` and `<name>.frag`
    Glsl,
    /// `<name>.spv`
    Spirv,
    /// `<name>.metal`
    Msl,
    /// `<name>.hlsl`
    Hlsl,
}

impl Target {
    /// Every target, in output order.
    pub const ALL: [Target; 5] = [
        Target::Wgsl,
        Target::Glsl,
        Target::Spirv,
        Target::Msl,
        Target::Hlsl,
    ];

    /// As written on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Target::Wgsl => "wgsl",
            Target::Glsl => "glsl",
            Target::Spirv => "spirv",
            Target::Msl => "msl",
            Target::Hlsl => "hlsl",
        }
    }

    /// The target called `name` on the command line.
    pub fn from_name(name: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == name)
    }
}

/// Which targets a build writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Targets {
    /// Write WGSL.
    pub wgsl: bool,
    /// Write GLSL.
    pub glsl: bool,
    /// Write SPIR-V.
    pub spirv: bool,
    /// Write Metal Shading Language.
    pub msl: bool,
    /// Write HLSL.
    pub hlsl: bool,
}

impl Targets {
    /// Every target.
    pub const ALL: Targets = Targets {
        wgsl: true,
        glsl: true,
        spirv: true,
        msl: true,
        hlsl: true,
    };

    /// Exactly the given targets.
    pub fn only(targets: &[Target]) -> Targets {
        Targets {
            wgsl: targets.contains(&Target::Wgsl),
            glsl: targets.contains(&Target::Glsl),
            spirv: targets.contains(&Target::Spirv),
            msl: targets.contains(&Target::Msl),
            hlsl: targets.contains(&Target::Hlsl),
        }
    }
}

/// How a build writes GLSL.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GlslOptions {
    /// The dialect.
    pub version: GlslVersion,
    /// The clip space the vertex stage writes.
    pub clip_space: phongc_emit::GlslClipSpace,
}

impl From<GlslVersion> for GlslOptions {
    /// `version` in OpenGL's clip space.
    fn from(version: GlslVersion) -> Self {
        GlslOptions {
            version,
            clip_space: phongc_emit::GlslClipSpace::OpenGl,
        }
    }
}

/// A file a build writes, relative to the output directory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputFile {
    /// File name, e.g. `ruby_blinn.wgsl`.
    pub name: String,
    /// Its exact contents.
    pub bytes: Vec<u8>,
}

/// Generates every requested file for `shaders`, then `manifest.json`, all in memory, so
/// that nothing is written unless everything succeeded.
///
/// ```
/// use phongc::{GlslVersion, Target, Targets};
/// let shaders = phongc::compile_str("a.phong", "shader s { material = ruby; model = phong; lights = [point] }").shaders()?;
/// let files = phongc::build_outputs(&shaders, Targets::only(&[Target::Wgsl]), GlslVersion::V450)?;
/// let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
/// assert_eq!(names, ["s.wgsl", "manifest.json"]);
/// let dir = std::env::temp_dir().join(format!("phongc-doc-{}", std::process::id()));
/// phongc::write_outputs(&dir, &files)?; // atomically: temporary files, then renames
/// # std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), phongc::Error>(())
/// ```
pub fn build_outputs(
    shaders: &[CompiledShader],
    targets: Targets,
    glsl: impl Into<GlslOptions>,
) -> Result<Vec<OutputFile>, Error> {
    use rayon::prelude::*;
    let glsl_options = glsl.into();
    // Each distinct variant's text is written once, in parallel; `collect` keeps order.
    struct Texts {
        wgsl: String,
        glsl: Option<[phongc_emit::GlslStage; 2]>,
        spirv: Option<Vec<u8>>,
        msl: Option<String>,
        hlsl: Option<String>,
    }
    let groups = crate::compile::variant_indices(shaders);
    let texts: Vec<Texts> = groups
        .par_iter()
        .map(|(_, indices)| {
            let shader = &shaders[indices[0]];
            Ok(Texts {
                wgsl: shader.wgsl()?,
                glsl: if targets.glsl {
                    Some(shader.glsl_stages(glsl_options.version, glsl_options.clip_space)?)
                } else {
                    None
                },
                spirv: if targets.spirv {
                    Some(phongc_emit::spirv_bytes(&shader.spirv()?))
                } else {
                    None
                },
                msl: targets.msl.then(|| shader.msl()).transpose()?,
                hlsl: targets.hlsl.then(|| shader.hlsl()).transpose()?,
            })
        })
        .collect::<Result<_, Error>>()?;
    let mut text_of: Vec<Option<&Texts>> = vec![None; shaders.len()];
    for ((_, indices), t) in groups.iter().zip(&texts) {
        for &i in indices {
            text_of[i] = Some(t);
        }
    }
    let generated: Vec<(Vec<OutputFile>, manifest::Entry)> = shaders
        .iter()
        .zip(text_of)
        .filter_map(|(shader, t)| t.map(|t| (shader, t)))
        .map(|(shader, t)| {
            let name = shader.name();
            let mut written = Vec::new();
            let mut add = |name: String, bytes: Vec<u8>| written.push(OutputFile { name, bytes });
            if targets.wgsl {
                add(format!("{name}.wgsl"), t.wgsl.clone().into_bytes());
            }
            if let Some([vert, frag]) = &t.glsl {
                add(format!("{name}.vert"), vert.source.clone().into_bytes());
                add(format!("{name}.frag"), frag.source.clone().into_bytes());
            }
            if let Some(spirv) = &t.spirv {
                add(format!("{name}.spv"), spirv.clone());
            }
            if let Some(msl) = &t.msl {
                add(format!("{name}.metal"), msl.clone().into_bytes());
            }
            if let Some(hlsl) = &t.hlsl {
                add(format!("{name}.hlsl"), hlsl.clone().into_bytes());
            }
            let entry = manifest::entry(shader, &t.wgsl, &written, t.glsl.as_ref());
            (written, entry)
        })
        .collect();
    let mut files = Vec::new();
    let mut entries = Vec::new();
    for (written, entry) in generated {
        files.extend(written);
        entries.push(entry);
    }
    files.push(OutputFile {
        name: "manifest.json".into(),
        bytes: manifest::document(entries, glsl_options).into_bytes(),
    });
    Ok(files)
}
