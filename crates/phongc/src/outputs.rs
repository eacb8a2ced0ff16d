use crate::compile::{Modules, validate_plan};
use crate::variants::Variants;
use crate::{Compilation, CompiledShader, Error, manifest};
use phongc_check::Program;
use phongc_emit::GlslVersion;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};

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

/// One shader's files and manifest record as a build with the same options writes them,
/// the record naming its own files: for a host that draws what it compiled without
/// writing a build (phongc serve).
#[derive(Clone, Debug)]
pub struct ShaderOutputs {
    /// Its files, in the order a build writes them.
    pub files: Vec<OutputFile>,
    /// Its manifest record.
    pub record: crate::manifest::ShaderRecord,
}

impl ShaderOutputs {
    /// Its file of `kind`, where its targets include that one.
    pub fn file(&self, kind: crate::manifest::FileKind) -> Option<&OutputFile> {
        let name = kind.file_name(&self.record.name);
        self.files.iter().find(|f| f.name == name)
    }
}

impl CompiledShader {
    /// The shader's files and record for `options`' targets (its cache and staging are
    /// not used: nothing is written).
    pub fn outputs(&self, options: &BuildOptions<'_>) -> Result<ShaderOutputs, Error> {
        let t = texts(self, options.targets, options.glsl)?;
        let files = files(self, &t, options.targets);
        let records = files
            .iter()
            .map(|f| manifest::FileRecord::new(&f.name, &f.bytes))
            .collect();
        let record = manifest::entry(self, &t.wgsl, records, None, t.glsl.as_ref());
        Ok(ShaderOutputs { files, record })
    }
}

/// How a build writes its outputs.
#[derive(Clone, Copy, Debug)]
pub struct BuildOptions<'a> {
    /// Which targets to write.
    pub targets: Targets,
    /// How to write GLSL.
    pub glsl: GlslOptions,
    /// Flush every file and the directory to disk before the build counts as done (build
    /// tools do not: a rename already keeps readers from half-written files).
    pub sync: bool,
    /// Set (by a signal handler, say) to stop the build: it returns
    /// [`Error::Cancelled`] and leaves the output directory as it was.
    pub cancel: Option<&'a AtomicBool>,
    /// What earlier builds of this program made, reused where a variant is unchanged
    /// and updated with this build's.
    pub cache: Option<&'a BuildCache>,
}

impl BuildOptions<'_> {
    /// `targets` with GLSL 450 in OpenGL's clip space, not synced, not cancellable.
    pub fn new(targets: Targets) -> BuildOptions<'static> {
        BuildOptions {
            targets,
            glsl: GlslOptions::default(),
            sync: false,
            cancel: None,
            cache: None,
        }
    }

    /// These options with `glsl`.
    pub fn glsl(self, glsl: impl Into<GlslOptions>) -> Self {
        BuildOptions {
            glsl: glsl.into(),
            ..self
        }
    }

    fn cancelled(&self) -> Result<(), Error> {
        match self.cancel {
            Some(flag) if flag.load(Ordering::Relaxed) => Err(Error::Cancelled),
            _ => Ok(()),
        }
    }
}

/// What a build did.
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
    /// How many variants it generated (lowered, validated and wrote out); the others
    /// came from [`BuildOptions::cache`].
    pub generated: usize,
    /// The files it wrote whose bytes the previous build had already written there: left
    /// as they were (their times too).
    pub unchanged: usize,
}

impl Compilation {
    /// Builds the program into `dir` as docs/language.md, "The command line" and "What a generated shader expects" say: every `shader` block's files,
    /// one set of files per distinct scene-object shader (an object whose shader is the
    /// same as an earlier one's shares its files, and the manifest says which), and
    /// `manifest.json`.
    ///
    /// Every file is staged inside `dir` as it is generated, a chunk of shaders at a time
    /// (so memory does not grow with the outputs), every destination is checked, then the
    /// files are moved into place, `manifest.json` last, and the files the previous
    /// manifest listed and this build did not write are removed (a file changed since is
    /// left). On any error, or when cancelled, `dir` is left exactly as it was.
    ///
    /// ```
    /// use phongc::{BuildOptions, Target, Targets};
    /// let compilation = phongc::compile_str("a.phong", "shader s { material = ruby; model = phong; lights = [point] }");
    /// let dir = std::env::temp_dir().join(format!("phongc-doc-{}", std::process::id()));
    /// let report = compilation.build_into(&dir, &BuildOptions::new(Targets::only(&[Target::Wgsl])))?;
    /// assert_eq!((report.shaders, report.written), (1, 2)); // s.wgsl and manifest.json
    /// # std::fs::remove_dir_all(&dir).ok();
    /// # Ok::<(), phongc::Error>(())
    /// ```
    pub fn build_into(
        &self,
        dir: &std::path::Path,
        options: &BuildOptions<'_>,
    ) -> Result<BuildReport, Error> {
        let source = ProgramShaders::new(self.program_to_generate()?);
        let mut staged = crate::staging::StagedBuild::begin(dir, options.sync)?;
        let mut written = 1;
        let (manifest_path, mut manifest) = staged.stream(crate::staging::MANIFEST)?;
        let generated = generate(
            &source,
            options,
            &mut |file| {
                options.cancelled()?;
                written += 1;
                staged.stage(&file.name, &file.bytes)
            },
            (&manifest_path, &mut manifest),
        )?;
        drop(manifest);
        staged.streamed(crate::staging::MANIFEST)?;
        options.cancelled()?;
        let (removed, unchanged) = staged.commit()?;
        Ok(BuildReport {
            shaders: source.variants.shader_count(),
            variants: source.variants.len(),
            written,
            removed,
            generated,
            unchanged,
        })
    }

    /// The files [`Compilation::build_into`] writes, `manifest.json` last, in memory (for
    /// tools and tests; a build of a directory should not hold them all).
    ///
    /// ```
    /// use phongc::{BuildOptions, GlslVersion, Target, Targets};
    /// let compilation = phongc::compile_str("a.phong", "shader s { material = ruby; model = phong; lights = [point] }");
    /// let options = BuildOptions::new(Targets::only(&[Target::Wgsl, Target::Glsl])).glsl(GlslVersion::V330);
    /// let files = compilation.build_outputs(&options)?;
    /// let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
    /// assert_eq!(names, ["s.wgsl", "s.vert", "s.frag", "manifest.json"]);
    /// # Ok::<(), phongc::Error>(())
    /// ```
    pub fn build_outputs(&self, options: &BuildOptions<'_>) -> Result<Vec<OutputFile>, Error> {
        let source = ProgramShaders::new(self.program_to_generate()?);
        let mut files = Vec::new();
        let mut manifest = Vec::new();
        generate(
            &source,
            options,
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

    /// Each distinct variant's key with the names of the shaders that use it, in order of
    /// first use (what `phongc build -v` prints), from the plans alone.
    pub fn variant_groups(&self) -> Result<Vec<(String, Vec<String>)>, Error> {
        let program = self.program_to_generate()?;
        // Each shader derived once, for its key and its name.
        let (keys, mut names): (Vec<String>, Vec<Option<String>>) = program
            .shaders()
            .map(|shader| (phongc_plan::plan(&shader).variant_key(), Some(shader.name)))
            .unzip();
        Ok(Variants::from_keys(keys)
            .groups()
            .into_iter()
            .map(|(key, members)| {
                let names = members.iter().filter_map(|&i| names[i].take()).collect();
                (key.to_string(), names)
            })
            .collect())
    }
}

/// What builds of one program made, kept for the next build (`phongc build --watch`):
/// each variant's validated modules and texts by variant key, so that a rebuild lowers,
/// validates and writes out only the variants it has not made before. It holds the
/// variants of the latest build only, so it does not grow with the edits.
#[derive(Default)]
pub struct BuildCache {
    inner: std::sync::Mutex<CacheInner>,
}

#[derive(Default)]
struct CacheInner {
    /// The targets and GLSL options the texts were written for.
    options: Option<(Targets, GlslOptions)>,
    variants: HashMap<String, (Modules, Texts)>,
}

impl std::fmt::Debug for BuildCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BuildCache")
            .field("variants", &self.lock().variants.len())
            .finish()
    }
}

impl BuildCache {
    fn lock(&self) -> std::sync::MutexGuard<'_, CacheInner> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Forgets what was made for other options.
    fn begin(&self, targets: Targets, glsl: GlslOptions) {
        let mut inner = self.lock();
        if inner.options != Some((targets, glsl)) {
            *inner = CacheInner {
                options: Some((targets, glsl)),
                variants: HashMap::new(),
            };
        }
    }

    fn modules(&self, key: &str) -> Option<Modules> {
        self.lock().variants.get(key).map(|(m, _)| m.clone())
    }

    fn texts(&self, key: &str) -> Option<Texts> {
        self.lock().variants.get(key).map(|(_, t)| Texts {
            written_by: None,
            ..t.clone()
        })
    }

    fn keep(&self, key: &str, modules: &Modules, texts: &Texts) {
        let texts = Texts {
            written_by: None,
            ..texts.clone()
        };
        self.lock()
            .variants
            .insert(key.to_string(), (modules.clone(), texts));
    }

    /// Keeps only the variants of `variants`.
    fn retain(&self, variants: &Variants) {
        let keys: std::collections::HashSet<&str> =
            (0..variants.len()).map(|v| variants.key(v)).collect();
        self.lock()
            .variants
            .retain(|key, _| keys.contains(key.as_str()));
    }
}

/// The texts of one variant, written once, and the files of the shader that wrote them,
/// which later scene objects of the variant share.
#[derive(Clone)]
struct Texts {
    wgsl: String,
    glsl: Option<[phongc_emit::GlslStage; 2]>,
    spirv: Option<Vec<u8>>,
    msl: Option<String>,
    hlsl: Option<String>,
    /// The name and files of the first shader that wrote them.
    written_by: Option<(String, Vec<manifest::FileRecord>)>,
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
        written_by: None,
    })
}

/// `shader`'s files from its variant's texts, in target order.
fn files(shader: &CompiledShader, t: &Texts, targets: Targets) -> Vec<OutputFile> {
    let name = shader.name();
    let mut written = Vec::new();
    let mut add = |name: String, bytes: Vec<u8>| written.push(OutputFile { name, bytes });
    if targets.wgsl {
        add(
            crate::manifest::FileKind::Wgsl.file_name(name),
            t.wgsl.clone().into_bytes(),
        );
    }
    if let Some([vert, frag]) = &t.glsl {
        add(
            crate::manifest::FileKind::GlslVertex.file_name(name),
            vert.source.clone().into_bytes(),
        );
        add(
            crate::manifest::FileKind::GlslFragment.file_name(name),
            frag.source.clone().into_bytes(),
        );
    }
    if let Some(spirv) = &t.spirv {
        add(
            crate::manifest::FileKind::Spirv.file_name(name),
            spirv.clone(),
        );
    }
    if let Some(msl) = &t.msl {
        add(
            crate::manifest::FileKind::Msl.file_name(name),
            msl.clone().into_bytes(),
        );
    }
    if let Some(hlsl) = &t.hlsl {
        add(
            crate::manifest::FileKind::Hlsl.file_name(name),
            hlsl.clone().into_bytes(),
        );
    }
    written
}

/// Shaders whose variants' texts are written together, in parallel.
const CHUNK: usize = 64;

/// The program's shaders, each derived and planned again when its chunk comes, and each
/// variant lowered and validated once, when first needed.
struct ProgramShaders<'a> {
    program: &'a Program,
    variants: Variants,
}

impl<'a> ProgramShaders<'a> {
    fn new(program: &'a Program) -> Self {
        // Variants by first use, from each plan's key; the plans themselves are dropped.
        let variants = Variants::from_keys(
            program
                .shaders()
                .map(|shader| phongc_plan::plan(&shader).variant_key()),
        );
        ProgramShaders { program, variants }
    }

    /// Whether the shader at `i` is a `shader` block's (which always has files of its
    /// own), not a scene object's.
    fn is_declared(&self, i: usize) -> bool {
        i < self.program.declared_shaders.len()
    }

    /// The shaders at `range`, with the modules of variants first used there validated
    /// (in parallel) into `cached`.
    fn chunk(
        &self,
        range: std::ops::Range<usize>,
        cached: &mut HashMap<usize, Modules>,
        reuse: Option<&BuildCache>,
    ) -> Result<Vec<CompiledShader>, Error> {
        use rayon::prelude::*;
        let first = range.start;
        let plans: Vec<phongc_plan::LightingPlan> = self
            .program
            .shaders_in(range.clone())
            .iter()
            .map(phongc_plan::plan)
            .collect();
        let new: Vec<usize> = range.filter(|&i| self.variants.is_first_use(i)).collect();
        let validated: Vec<(usize, Modules)> = new
            .par_iter()
            .map(|&i| {
                let v = self.variants.of_shader(i);
                let modules = match reuse.and_then(|c| c.modules(self.variants.key(v))) {
                    Some(modules) => modules,
                    None => validate_plan(&plans[i - first])?,
                };
                Ok((v, modules))
            })
            .collect::<Result<_, Error>>()?;
        cached.extend(validated);
        plans
            .into_iter()
            .enumerate()
            .map(
                |(k, plan)| match cached.get(&self.variants.of_shader(first + k)) {
                    Some(modules) => Ok(CompiledShader::of(plan, modules)),
                    None => CompiledShader::new(plan),
                },
            )
            .collect()
    }
}

/// Generates the files of `shaders` in order, the manifest last, handing each to `emit`.
/// Each variant's module and texts are made once (shaders of one variant share them) and
/// dropped after the variant's last shader, so what is held at a time is one chunk and
/// the manifest, whatever the number of shaders.
fn generate(
    shaders: &ProgramShaders<'_>,
    options: &BuildOptions<'_>,
    emit: &mut dyn FnMut(OutputFile) -> Result<(), Error>,
    (manifest_path, manifest_out): (&std::path::Path, &mut dyn std::io::Write),
) -> Result<usize, Error> {
    use rayon::prelude::*;
    let (targets, glsl) = (options.targets, options.glsl);
    let variants = &shaders.variants;
    let mut modules = HashMap::new();
    let mut cache: HashMap<usize, Texts> = HashMap::new();
    let io = |e| Error::write(manifest_path, e);
    let header = (glsl.version, glsl.clip_space);
    let mut manifest = manifest::Document::new(header, manifest_out).map_err(io)?;
    let count = variants.shader_count();
    let reuse = options.cache;
    if let Some(cache) = reuse {
        cache.begin(targets, glsl);
    }
    let generated = std::sync::atomic::AtomicUsize::new(0);
    for start in (0..count).step_by(CHUNK) {
        options.cancelled()?;
        let range = start..(start + CHUNK).min(count);
        let compiled = shaders.chunk(range.clone(), &mut modules, reuse)?;
        let needed: Vec<usize> = range.filter(|&i| variants.is_first_use(i)).collect();
        let written: Vec<(usize, Texts)> = needed
            .par_iter()
            .map(|&i| {
                let v = variants.of_shader(i);
                let key = variants.key(v);
                let texts = match reuse.and_then(|c| c.texts(key)) {
                    Some(texts) => texts,
                    None => {
                        generated.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let texts = texts(&compiled[i - start], targets, glsl)?;
                        if let (Some(cache), Some(m)) = (reuse, modules.get(&v)) {
                            cache.keep(key, m, &texts);
                        }
                        texts
                    }
                };
                Ok((v, texts))
            })
            .collect::<Result<_, Error>>()?;
        cache.extend(written);
        for (k, shader) in compiled.iter().enumerate() {
            let (i, v) = (start + k, variants.of_shader(start + k));
            let Some(t) = cache.get_mut(&v) else {
                continue;
            };
            let shared = match &t.written_by {
                Some(written_by) if !shaders.is_declared(i) => Some(written_by.clone()),
                _ => None,
            };
            let entry = match shared {
                // An object whose shader an earlier shader already wrote: its files.
                Some((name, records)) => {
                    manifest::entry(shader, &t.wgsl, records, Some(name), t.glsl.as_ref())
                }
                None => {
                    let files = files(shader, t, targets);
                    let records: Vec<manifest::FileRecord> = files
                        .iter()
                        .map(|f| manifest::FileRecord::new(&f.name, &f.bytes))
                        .collect();
                    let entry =
                        manifest::entry(shader, &t.wgsl, records.clone(), None, t.glsl.as_ref());
                    if t.written_by.is_none() {
                        t.written_by = Some((shader.name().to_string(), records));
                    }
                    for file in files {
                        emit(file)?;
                    }
                    entry
                }
            };
            manifest.push(entry).map_err(io)?;
            if variants.is_last_use(i) {
                cache.remove(&v);
                modules.remove(&v);
            }
        }
    }
    manifest.finish().map_err(io)?;
    if let Some(cache) = reuse {
        cache.retain(variants);
    }
    Ok(generated.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::{FileKind, Manifest};

    #[test]
    fn a_shaders_outputs_are_what_a_build_writes_for_it() {
        let compilation = crate::compile_str(
            "a.phong",
            "shader s { material = ruby; model = blinn; lights = [point] }",
        );
        let options = BuildOptions::new(Targets::only(&[Target::Glsl, Target::Wgsl]));
        let built = compilation.build_outputs(&options).unwrap();
        let shaders = compilation.shaders().unwrap();
        let outputs = shaders[0].outputs(&options).unwrap();
        assert_eq!(outputs.files.len(), 3, "WGSL and two GLSL stages");
        for file in &outputs.files {
            let written = built.iter().find(|b| b.name == file.name).unwrap();
            assert_eq!(written.bytes, file.bytes, "{}", file.name);
        }
        let manifest = built.iter().find(|b| b.name == "manifest.json").unwrap();
        let manifest: Manifest = serde_json::from_slice(&manifest.bytes).unwrap();
        assert_eq!(manifest.shaders, std::slice::from_ref(&outputs.record));
        assert!(outputs.file(FileKind::GlslFragment).is_some());
        assert!(outputs.file(FileKind::Spirv).is_none(), "not a target here");
    }
}
