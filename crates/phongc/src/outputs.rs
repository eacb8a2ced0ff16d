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

/// Generates every requested file for `shaders`, then `manifest.json`, in memory. For a
/// directory, [`build_into`] writes the same files without holding them all.
///
/// ```
/// use phongc::{GlslVersion, Target, Targets};
/// let shaders = phongc::compile_str("a.phong", "shader s { material = ruby; model = phong; lights = [point] }").shaders()?;
/// let files = phongc::build_outputs(&shaders, Targets::only(&[Target::Wgsl]), GlslVersion::V450)?;
/// let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
/// assert_eq!(names, ["s.wgsl", "manifest.json"]);
/// let dir = std::env::temp_dir().join(format!("phongc-doc-{}", std::process::id()));
/// phongc::write_outputs(&dir, &files)?; // staged, checked, then moved into place
/// # std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), phongc::Error>(())
/// ```
pub fn build_outputs(
    shaders: &[CompiledShader],
    targets: Targets,
    glsl: impl Into<GlslOptions>,
) -> Result<Vec<OutputFile>, Error> {
    let mut files = Vec::new();
    let mut manifest = Vec::new();
    generate(
        shaders,
        targets,
        glsl.into(),
        &mut |file| {
            files.push(file);
            Ok(())
        },
        (
            std::path::Path::new(crate::staging::MANIFEST),
            &mut manifest,
        ),
    )?;
    files.push(OutputFile {
        name: crate::staging::MANIFEST.into(),
        bytes: manifest,
    });
    Ok(files)
}

/// What `build_into` did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BuildReport {
    /// How many shaders it built.
    pub shaders: usize,
    /// How many distinct variants they are.
    pub variants: usize,
    /// How many files it wrote, the manifest included.
    pub written: usize,
    /// The previous build's files that this one did not write, removed.
    pub removed: Vec<String>,
}

/// Builds `shaders` into `dir` as SPEC §6 says: every file is staged inside `dir` as it is
/// generated (so memory does not grow with the outputs), every destination is checked,
/// then the files are moved into place, `manifest.json` last, and the files the previous
/// manifest listed and this build did not write are removed (a file changed since is
/// left). On any error, `dir` is left exactly as it was. With `sync`, the files and the
/// directory are flushed to disk; by default they are not.
pub fn build_into(
    dir: &std::path::Path,
    shaders: &[CompiledShader],
    targets: Targets,
    glsl: impl Into<GlslOptions>,
    sync: bool,
) -> Result<BuildReport, Error> {
    build_source_into(dir, shaders, targets, glsl.into(), sync)
}

pub(crate) fn build_source_into<S: ShaderSource + ?Sized>(
    dir: &std::path::Path,
    shaders: &S,
    targets: Targets,
    glsl: GlslOptions,
    sync: bool,
) -> Result<BuildReport, Error> {
    let mut staged = crate::staging::StagedBuild::begin(dir, sync)?;
    let mut written = 1;
    let (manifest_path, mut manifest) = staged.stream(crate::staging::MANIFEST)?;
    let variants = generate(
        shaders,
        targets,
        glsl,
        &mut |file| {
            written += 1;
            staged.stage(&file.name, &file.bytes)
        },
        (&manifest_path, &mut manifest),
    )?;
    drop(manifest);
    staged.streamed(crate::staging::MANIFEST)?;
    let removed = staged.commit()?;
    Ok(BuildReport {
        shaders: shaders.len(),
        variants,
        written,
        removed,
    })
}

/// The texts of one variant, written once and copied to each of its shaders' files.
struct Texts {
    wgsl: String,
    glsl: Option<[phongc_emit::GlslStage; 2]>,
    spirv: Option<Vec<u8>>,
    msl: Option<String>,
    hlsl: Option<String>,
}

fn texts(shader: &CompiledShader, targets: Targets, glsl: GlslOptions) -> Result<Texts, Error> {
    Ok(Texts {
        wgsl: shader.wgsl()?,
        glsl: if targets.glsl {
            Some(shader.glsl_stages(glsl.version, glsl.clip_space)?)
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
}

/// `shader`'s files from its variant's texts, in target order.
fn files(shader: &CompiledShader, t: &Texts, targets: Targets) -> Vec<OutputFile> {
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
    written
}

/// Shaders whose variants' texts are written together, in parallel.
const CHUNK: usize = 64;

/// Where `generate` gets shaders from, a chunk at a time.
pub(crate) trait ShaderSource {
    /// How many shaders there are.
    fn len(&self) -> usize;
    /// The variant (an index, the same for shaders that share code) of each shader.
    fn variants(&self) -> Vec<usize>;
    /// The shaders at `indices`, each with its validated module; `cached` holds the
    /// modules of variants still in use, which a source may reuse and fill.
    fn chunk(
        &self,
        indices: &[usize],
        cached: &mut std::collections::HashMap<usize, std::sync::Arc<phongc_emit::Validated>>,
    ) -> Result<Vec<CompiledShader>, Error>;
}

/// Shaders already compiled.
impl ShaderSource for [CompiledShader] {
    fn len(&self) -> usize {
        <[CompiledShader]>::len(self)
    }

    fn variants(&self) -> Vec<usize> {
        let mut variant = vec![0; self.len()];
        for (v, (_, members)) in crate::compile::variant_indices(self).iter().enumerate() {
            for &i in members {
                variant[i] = v;
            }
        }
        variant
    }

    fn chunk(
        &self,
        indices: &[usize],
        _: &mut std::collections::HashMap<usize, std::sync::Arc<phongc_emit::Validated>>,
    ) -> Result<Vec<CompiledShader>, Error> {
        Ok(indices
            .iter()
            .map(|&i| CompiledShader {
                plan: self[i].plan.clone(),
                validated: std::sync::Arc::clone(&self[i].validated),
            })
            .collect())
    }
}

/// Generates the files of `shaders` in order, the manifest last, handing each to `emit`;
/// returns how many distinct variants they are.
/// Each variant's module and texts are made once (shaders of one variant share them) and
/// dropped after the variant's last shader, so what is held at a time is one chunk and
/// the manifest, whatever the number of shaders.
pub(crate) fn generate<S: ShaderSource + ?Sized>(
    shaders: &S,
    targets: Targets,
    glsl: GlslOptions,
    emit: &mut dyn FnMut(OutputFile) -> Result<(), Error>,
    (manifest_path, manifest_out): (&std::path::Path, &mut dyn std::io::Write),
) -> Result<usize, Error> {
    use rayon::prelude::*;
    use std::collections::HashMap;
    let variant_of = shaders.variants();
    let mut last_use: HashMap<usize, usize> = HashMap::new();
    for (i, &v) in variant_of.iter().enumerate() {
        last_use.insert(v, i);
    }
    let mut modules = HashMap::new();
    let mut cache: HashMap<usize, Texts> = HashMap::new();
    let io = |e| Error::write(manifest_path, e);
    let mut manifest = manifest::Document::new(glsl, manifest_out).map_err(io)?;
    let indices: Vec<usize> = (0..shaders.len()).collect();
    for chunk in indices.chunks(CHUNK) {
        let compiled = shaders.chunk(chunk, &mut modules)?;
        let mut needed: Vec<usize> = Vec::new();
        for (k, &i) in chunk.iter().enumerate() {
            let v = variant_of[i];
            if !cache.contains_key(&v) && !needed.iter().any(|&j| variant_of[chunk[j]] == v) {
                needed.push(k);
            }
        }
        let written: Vec<(usize, Texts)> = needed
            .par_iter()
            .map(|&k| Ok((variant_of[chunk[k]], texts(&compiled[k], targets, glsl)?)))
            .collect::<Result<_, Error>>()?;
        cache.extend(written);
        for (shader, &i) in compiled.iter().zip(chunk) {
            let v = variant_of[i];
            let Some(t) = cache.get(&v) else {
                continue;
            };
            let files = files(shader, t, targets);
            manifest
                .push(manifest::entry(shader, &t.wgsl, &files, t.glsl.as_ref()))
                .map_err(io)?;
            for file in files {
                emit(file)?;
            }
            if last_use.get(&v) == Some(&i) {
                cache.remove(&v);
                modules.remove(&v);
            }
        }
    }
    manifest.finish().map_err(io)?;
    Ok(last_use.len())
}
