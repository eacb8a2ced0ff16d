use crate::Error;
use crate::auto::CompileOptions;
use phongc_check::{LIBRARY_NAME, LIBRARY_SOURCE, Program, SourceFile};
use phongc_emit::{GlslVersion, Validated};
use phongc_front::{Diagnostic, Severity, SourceMap};
use phongc_plan::LightingPlan;
use std::path::PathBuf;
use std::sync::Arc;

use crate::variants::Variants;

/// One `.phong` source to compile.
#[derive(Clone, Debug)]
pub struct Source {
    /// The name diagnostics print (usually the path).
    pub name: String,
    /// The text.
    pub text: String,
    /// The directory relative paths inside it resolve against.
    pub dir: PathBuf,
}

/// The result of checking a program: its diagnostics and, if it has no errors, the program.
pub struct Compilation {
    /// Every source file, the built-in library included, for rendering diagnostics.
    pub sources: SourceMap,
    /// Every error and warning, in source order.
    pub diagnostics: Vec<Diagnostic>,
    program: Program,
    /// What `model = auto` picked for each such object, with every candidate measured.
    pub auto_choices: Vec<crate::auto::AutoChoice>,
    /// A candidate that `model = auto` generated and naga rejected: a bug in phongc,
    /// returned by [`Compilation::shaders`].
    auto_failure: Option<Error>,
    /// With [`CompileOptions::keep_syntax`], each source's file id and syntax tree, in
    /// the order given (`None` for a source that is the built-in library).
    syntax: Vec<Option<(phongc_front::FileId, phongc_front::ast::File)>>,
}

/// Parses and checks `sources` together with the built-in material library.
///
/// A source whose text is exactly the built-in library (`shaders/materials.phong` in a
/// checkout) is the library itself and is not loaded a second time.
///
/// ```
/// let source = phongc::Source {
///     name: "a.phong".into(),
///     text: "material shiny : chrome { shininess = 3200 }".into(),
///     dir: ".".into(),
/// };
/// let compilation = phongc::compile(vec![source]);
/// // A warning (W0001: above OpenGL's 0..128), not an error.
/// assert!(!compilation.has_errors());
/// assert_eq!(compilation.warning_count(), 1);
/// assert_eq!(compilation.diagnostics[0].code, phongc::Code::ShininessAboveRange);
/// ```
pub fn compile(sources: Vec<Source>) -> Compilation {
    compile_with(sources, &CompileOptions::default())
}

/// [`compile`] with options: which scenes' `model = auto` objects to resolve, and where
/// to cache their measurements.
pub fn compile_with(sources: Vec<Source>, options: &CompileOptions) -> Compilation {
    let mut map = SourceMap::new();
    let mut diagnostics = Vec::new();
    let library_id = map.add(LIBRARY_NAME, LIBRARY_SOURCE);
    let library = library_ast(library_id);
    // Each source's place among the parsed ones, or `None` for the library itself.
    let mut places = Vec::with_capacity(sources.len());
    let mut parsed: Vec<_> = Vec::with_capacity(sources.len());
    for source in sources {
        if source.text == LIBRARY_SOURCE {
            places.push(None);
            continue;
        }
        places.push(Some(parsed.len()));
        let id = map.add(source.name, source.text);
        let ast = phongc_front::parse(id, map.text(id), &mut diagnostics);
        parsed.push((id, ast, source.dir));
    }
    let builtin_dir = PathBuf::new();
    let mut files = vec![SourceFile {
        file: library_id,
        ast: library,
        dir: &builtin_dir,
        builtin: true,
    }];
    files.extend(parsed.iter().map(|(id, ast, dir)| SourceFile {
        file: *id,
        ast,
        dir,
        builtin: false,
    }));
    let (mut program, checked) = phongc_check::check_within(&files, options.confinement.as_ref());
    diagnostics.extend(checked);
    let has_errors = diagnostics.iter().any(|d| d.severity() == Severity::Error);
    let (auto_choices, auto_failure) = if has_errors {
        (Vec::new(), None)
    } else {
        crate::auto::resolve(&mut program, options, &mut diagnostics)
    };
    diagnostics.sort_by_key(|d| (d.primary.span.file, d.primary.span.start));
    let syntax = if options.keep_syntax {
        let mut trees: Vec<Option<_>> = parsed
            .into_iter()
            .map(|(id, ast, _)| Some((id, ast)))
            .collect();
        places
            .into_iter()
            .map(|place| place.and_then(|i| trees[i].take()))
            .collect()
    } else {
        Vec::new()
    };
    Compilation {
        sources: map,
        diagnostics,
        program,
        auto_choices,
        auto_failure,
        syntax,
    }
}

/// The built-in library's syntax tree, parsed once per process: it is always file 0.
fn library_ast(library_id: phongc_front::FileId) -> &'static phongc_front::ast::File {
    static LIBRARY: std::sync::OnceLock<phongc_front::ast::File> = std::sync::OnceLock::new();
    debug_assert_eq!(
        library_id, 0,
        "the library is the first file of every source map"
    );
    LIBRARY.get_or_init(|| {
        let mut diagnostics = Vec::new();
        let ast = phongc_front::parse(library_id, LIBRARY_SOURCE, &mut diagnostics);
        // The shipped library is checked by the tests; a diagnostic here is a build defect.
        debug_assert!(diagnostics.is_empty(), "{diagnostics:?}");
        ast
    })
}

/// Compiles one source held in memory; relative paths resolve against the current directory.
///
/// ```
/// let compilation = phongc::compile_str("bad.phong", "shader s { model = blin }");
/// assert!(compilation.has_errors());
/// let d = &compilation.diagnostics[0];
/// assert_eq!(d.code.as_str(), "E0016");
/// assert_eq!(d.help.as_deref(), Some("did you mean `blinn`?"));
/// assert!(compilation.render_diagnostics().contains("bad.phong:1:20"));
/// ```
pub fn compile_str(name: &str, text: &str) -> Compilation {
    compile(vec![Source {
        name: name.to_string(),
        text: text.to_string(),
        dir: PathBuf::from("."),
    }])
}

impl Compilation {
    /// Each source's file id and syntax tree, in the order given (`None` for a source
    /// that is the built-in library), moved out of the compilation: what
    /// [`CompileOptions::keep_syntax`] kept, empty without it.
    pub fn take_syntax(&mut self) -> Vec<Option<(phongc_front::FileId, phongc_front::ast::File)>> {
        std::mem::take(&mut self.syntax)
    }

    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.error_count() > 0
    }

    /// How many diagnostics are errors.
    pub fn error_count(&self) -> usize {
        self.count(Severity::Error)
    }

    /// How many diagnostics are warnings.
    pub fn warning_count(&self) -> usize {
        self.count(Severity::Warning)
    }

    fn count(&self, severity: Severity) -> usize {
        self.diagnostics
            .iter()
            .filter(|d| d.severity() == severity)
            .count()
    }

    /// The checked program, or `None` if it has errors.
    pub fn program(&self) -> Option<&Program> {
        (!self.has_errors()).then_some(&self.program)
    }

    /// The program as checked, errors or not: every material, shader, scene and object
    /// that could be resolved (one in error is missing or holds a default), for tools
    /// that answer while the user types (`phongc lsp`). Nothing is generated from it.
    pub fn partial_program(&self) -> &Program {
        &self.program
    }

    /// Every diagnostic rendered rustc-style, without colour.
    pub fn render_diagnostics(&self) -> String {
        let config = codespan_reporting::term::Config::default();
        let mut out = String::new();
        for d in &self.diagnostics {
            // Rendering only fails for spans outside their file, which the parser never makes.
            let _ = codespan_reporting::term::emit_to_string(
                &mut out,
                &config,
                &self.sources,
                &d.to_codespan(),
            );
        }
        out
    }

    /// Plans, generates and validates every shader of the program, in program order:
    /// declared shaders, then one per scene object (`<scene>.<object>`).
    ///
    /// ```
    /// let text = "scene s { light sun { direction = (0, 0, -1) }\n object ball { mesh = cube; material = gold } }";
    /// let shaders = phongc::compile_str("s.phong", text).shaders()?;
    /// assert_eq!(shaders[0].name(), "s.ball");
    /// # Ok::<(), phongc::Error>(())
    /// ```
    pub fn shaders(&self) -> Result<Vec<CompiledShader>, Error> {
        let program = self.program_to_generate()?;
        compile_plans(program.shaders().map(|s| phongc_plan::plan(&s)).collect())
    }
}

/// The shaders of `scene`'s objects, in object order, each derived from its object
/// ([`phongc_check::Scene::object_shader`]), planned, lowered and validated (once per
/// variant). What a renderer draws the scene with.
///
/// ```
/// let text = "scene s { light sun { direction = (0, 0, -1) }\n object a { mesh = cube; material = gold }\n object b { mesh = plane; material = gold } }";
/// let compilation = phongc::compile_str("s.phong", text);
/// let scene = &compilation.program().expect("no errors").scenes[0];
/// let shaders = phongc::compile_scene(scene)?;
/// assert_eq!(shaders.iter().map(|s| s.name()).collect::<Vec<_>>(), ["s.a", "s.b"]);
/// assert!(std::sync::Arc::ptr_eq(&shaders[0].validated, &shaders[1].validated));
/// # Ok::<(), phongc::Error>(())
/// ```
pub fn compile_scene(scene: &phongc_check::Scene) -> Result<Vec<CompiledShader>, Error> {
    compile_plans(
        scene
            .objects
            .iter()
            .map(|o| phongc_plan::plan(&scene.object_shader(o)))
            .collect(),
    )
}

/// Lowers and validates each distinct variant of `plans` once, in parallel; shaders of
/// one variant share the module. `collect` keeps order, so output is deterministic.
fn compile_plans(plans: Vec<LightingPlan>) -> Result<Vec<CompiledShader>, Error> {
    use rayon::prelude::*;
    let variants = Variants::of(&plans);
    let firsts: Vec<usize> = (0..plans.len())
        .filter(|&i| variants.is_first_use(i))
        .collect();
    let modules: Vec<Modules> = firsts
        .par_iter()
        .map(|&i| validate_plan(&plans[i]))
        .collect::<Result<_, _>>()?;
    Ok(plans
        .into_iter()
        .enumerate()
        .map(|(i, plan)| CompiledShader::of(plan, &modules[variants.of_shader(i)]))
        .collect())
}

/// A variant's validated modules: the one every target takes, and for dynamic lights
/// the GLSL targets' own (lights in a uniform array).
#[derive(Clone)]
pub(crate) struct Modules {
    main: Arc<Validated>,
    glsl: Option<Arc<Validated>>,
}

impl Compilation {
    /// The program, if code can be generated from it: it has no errors, and no
    /// candidate of `model = auto` was rejected by naga (a bug, returned as it is).
    pub(crate) fn program_to_generate(&self) -> Result<&Program, Error> {
        let program = self.program().ok_or(Error::ProgramHasErrors {
            count: self.error_count(),
        })?;
        match &self.auto_failure {
            Some(Error::Internal { shader, source }) => Err(Error::Internal {
                shader: shader.clone(),
                source: Arc::clone(source),
            }),
            _ => Ok(program),
        }
    }
}

pub(crate) fn validate_plan(plan: &LightingPlan) -> Result<Modules, Error> {
    let validate = |plan: &LightingPlan| {
        phongc_emit::validate(phongc_lower::lower(plan))
            .map(Arc::new)
            .map_err(|e| Error::internal(&plan.name, e))
    };
    let glsl = plan
        .with_record_storage(phongc_plan::RecordStorage::Uniform)
        .map(|glsl| validate(&glsl))
        .transpose()?;
    Ok(Modules {
        main: validate(plan)?,
        glsl,
    })
}

/// One generated, validated shader.
pub struct CompiledShader {
    /// What it computes and what it needs from the host.
    pub plan: LightingPlan,
    /// The naga module and its analysis, ready for `wgpu::ShaderSource::Naga`; shared by
    /// every shader of the same variant.
    pub validated: Arc<Validated>,
    /// For dynamic lights, the module the GLSL targets are written from (the lights in a
    /// uniform array: GLSL 3.30 and ES 3.00 have no storage buffers).
    glsl_validated: Option<Arc<Validated>>,
}

impl CompiledShader {
    /// Lowers and validates a plan.
    pub fn new(plan: LightingPlan) -> Result<Self, Error> {
        let modules = validate_plan(&plan)?;
        Ok(CompiledShader::of(plan, &modules))
    }

    pub(crate) fn of(plan: LightingPlan, modules: &Modules) -> Self {
        CompiledShader {
            plan,
            validated: Arc::clone(&modules.main),
            glsl_validated: modules.glsl.clone(),
        }
    }

    /// The module the GLSL targets are written from.
    fn glsl_module(&self) -> &Validated {
        self.glsl_validated.as_deref().unwrap_or(&self.validated)
    }

    /// Its output name.
    pub fn name(&self) -> &str {
        &self.plan.name
    }

    fn internal(&self, source: phongc_emit::EmitError) -> Error {
        Error::internal(&self.plan.name, source)
    }

    /// WGSL source.
    pub fn wgsl(&self) -> Result<String, Error> {
        phongc_emit::write_wgsl(&self.validated).map_err(|e| self.internal(e))
    }

    /// GLSL vertex and fragment shader sources, in OpenGL's clip space.
    ///
    /// ```
    /// let compilation = phongc::compile_str("a.phong", "shader s { material = jade; model = gouraud; lights = [point] }");
    /// let (vert, frag) = compilation.shaders()?[0].glsl(phongc::GlslVersion::Es300)?;
    /// assert!(vert.starts_with("#version 300 es") && frag.starts_with("#version 300 es"));
    /// # Ok::<(), phongc::Error>(())
    /// ```
    pub fn glsl(&self, version: GlslVersion) -> Result<(String, String), Error> {
        phongc_emit::write_glsl(self.glsl_module(), version).map_err(|e| self.internal(e))
    }

    /// The GLSL vertex and fragment stages in `clip_space`, each with the attribute,
    /// uniform block and sampler names a GL host binds it by.
    pub fn glsl_stages(
        &self,
        version: GlslVersion,
        clip_space: phongc_emit::GlslClipSpace,
    ) -> Result<[phongc_emit::GlslStage; 2], Error> {
        phongc_emit::write_glsl_stages(self.glsl_module(), version, clip_space)
            .map_err(|e| self.internal(e))
    }

    /// Metal Shading Language 2.0, both entry points in one file.
    pub fn msl(&self) -> Result<String, Error> {
        phongc_emit::write_msl(&self.validated).map_err(|e| self.internal(e))
    }

    /// HLSL (shader model 5.1), both entry points in one file.
    pub fn hlsl(&self) -> Result<String, Error> {
        phongc_emit::write_hlsl(&self.validated).map_err(|e| self.internal(e))
    }

    /// The size of its fragment stage (for comparison with the uber-shader).
    pub fn fragment_size(&self) -> Result<crate::size::StageSize, Error> {
        crate::stats::fragment_size(&self.validated, &self.plan.name)
    }

    /// SPIR-V 1.0 words, both entry points in one module.
    ///
    /// ```
    /// let compilation = phongc::compile_str("a.phong", "shader s { material = pearl; model = flat; lights = [directional] }");
    /// let words = compilation.shaders()?[0].spirv()?;
    /// assert_eq!(words[0], 0x0723_0203); // the SPIR-V magic number
    /// # Ok::<(), phongc::Error>(())
    /// ```
    pub fn spirv(&self) -> Result<Vec<u32>, Error> {
        phongc_emit::write_spirv(&self.validated).map_err(|e| self.internal(e))
    }
}
