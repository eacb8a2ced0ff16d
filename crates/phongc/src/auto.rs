//! `model = auto`: for each such scene object, the cheapest model and power form whose
//! measured error stays within the object's `max_error`.
//!
//! Each candidate (flat, Gouraud or per-pixel × exact, squaring or Schlick power) is
//! shaded by the CPU reference with the object alone in its scene, at
//! [`EVALUATION_SIZE`]². The object is rasterized once and every candidate shades that
//! one visibility buffer. A candidate's error is the largest difference, in 8-bit levels,
//! from the per-pixel exact-power shading of the same mesh (the best this mesh allows),
//! over the pixels whose 3 × 3 neighbourhood the object covers. Its cost comes from the
//! code the compiler generates for it: vertex-stage SPIR-V instructions times the mesh's
//! vertices, plus fragment-stage instructions times the pixels the object covers at
//! 512 × 512.
//!
//! The measurements (not the decision: costs follow the code generator) are cached in
//! [`CompileOptions::auto_cache`](crate::CompileOptions), keyed by a hash of everything
//! they depend on: the mesh's triangles, the material and its texture files, the
//! object's transform and specular form, the scene's lights, camera, ambient colour and
//! viewer, and the compiler's version.
//!
//! Measuring needs the CPU reference, so it is behind the facade's `auto` cargo feature
//! (on by default). A build without it gives `model = auto` objects per-pixel exact
//! shading and says so with a W0002 warning.

use phongc_check::{Model, PowerForm, Program, SpecularForm};
use phongc_front::Diagnostic;

#[cfg(feature = "auto")]
mod measure;

/// Choices for [`crate::compile_with`] that change how long compiling takes, never what a
/// compiled shader is for the objects it resolves.
#[derive(Clone, Debug, Default)]
pub struct CompileOptions {
    /// Resolve `model = auto` only for the objects of these scenes (the ones a command
    /// renders); the auto objects of other scenes get the per-pixel exact model without
    /// being measured. `None`: every scene (what `check` and `build` need).
    pub auto_scenes: Option<Vec<String>>,
    /// A directory for `model = auto`'s measurements, keyed by a hash of their inputs,
    /// so an unchanged object is not rendered again. `None`: measure every time.
    pub auto_cache: Option<std::path::PathBuf>,
    /// The directories that no file the program names may lie outside: a mesh,
    /// texture, material library or map elsewhere is an E0021 and is not read. `None`:
    /// any file (the command line's). `phongc serve` confines its program to what it
    /// serves, `phongc lsp` to the editor's workspace folders.
    pub confinement: Option<phongc_check::Confinement>,
    /// Keep each source's syntax tree in the compilation ([`crate::Compilation::syntax`]),
    /// for a tool that reads the trees as well (the language server), so that nothing is
    /// parsed twice. Off, the trees are dropped once checked.
    pub keep_syntax: bool,
}

/// The side of the square image candidates are measured on.
pub const EVALUATION_SIZE: u32 = 128;

/// One candidate's measurements.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Where the equation is evaluated.
    pub model: Model,
    /// How the specular power is computed.
    pub power: PowerForm,
    /// Its largest error against the per-pixel exact rendering, in 8-bit levels.
    pub max_error: f64,
    /// Estimated instructions per frame (see the module documentation).
    pub cost: f64,
}

/// What `model = auto` picked for one object, and from what.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoChoice {
    /// The scene.
    pub scene: String,
    /// The object.
    pub object: String,
    /// Its error budget, in levels.
    pub budget: f64,
    /// Every candidate measured, cheapest first.
    pub candidates: Vec<Candidate>,
    /// The index of the one picked.
    pub chosen: usize,
    /// Whether the errors came from the cache rather than from rendering.
    pub from_cache: bool,
}

impl AutoChoice {
    /// The candidate picked.
    pub fn picked(&self) -> &Candidate {
        &self.candidates[self.chosen]
    }
}

/// The per-pixel model with the object's specular form: the best a mesh allows.
pub(crate) fn per_pixel(specular: SpecularForm) -> Model {
    match specular {
        SpecularForm::Halfway => Model::Blinn,
        SpecularForm::Reflect => Model::Phong,
    }
}

/// Resolves the `model = auto` objects of `program` in place (their shaders are derived
/// from them): those of the scenes `options` names, or of every scene. The others, and an
/// object whose texture cannot be decoded, keep the per-pixel exact model unmeasured.
/// The error is the first candidate naga rejected (a bug in phongc), if any.
pub(crate) fn resolve(
    program: &mut Program,
    options: &CompileOptions,
    diagnostics: &mut Vec<Diagnostic>,
) -> (Vec<AutoChoice>, Option<crate::Error>) {
    let mut choices = Vec::new();
    let mut failure = None;
    for s in 0..program.scenes.len() {
        let wanted = options
            .auto_scenes
            .as_ref()
            .is_none_or(|names| names.contains(&program.scenes[s].name));
        for o in 0..program.scenes[s].objects.len() {
            let scene = &program.scenes[s];
            let object = &scene.objects[o];
            let Some(budget) = object.auto else { continue };
            let choice = if wanted {
                measure_or_explain(scene, object, budget, options, diagnostics, &mut failure)
            } else {
                None
            };
            let (model, power) = match choice {
                Some(choice) => {
                    let picked = choice.picked();
                    let decided = (picked.model, picked.power);
                    choices.push(choice);
                    decided
                }
                None => (per_pixel(object.specular), PowerForm::Exact),
            };
            // The object's shader is derived from the object, so this is the one place
            // the choice is recorded.
            let object = &mut program.scenes[s].objects[o];
            object.model = model;
            object.power = power;
        }
    }
    (choices, failure)
}

/// A warning at `scene` that `object`'s `model = auto` fell back to per-pixel exact.
fn fallback(
    scene: &phongc_check::Scene,
    object: &phongc_check::Object,
    why: &str,
    help: &str,
) -> Diagnostic {
    Diagnostic::new(
        phongc_front::Code::NoEffect,
        format!(
            "`model = auto` on `{}.{}` has no effect: {why}",
            scene.name, object.name
        ),
        scene.span,
        "the object gets per-pixel exact shading",
    )
    .with_help(help)
}

#[cfg(feature = "auto")]
fn measure_or_explain(
    scene: &phongc_check::Scene,
    object: &phongc_check::Object,
    budget: f64,
    options: &CompileOptions,
    diagnostics: &mut Vec<Diagnostic>,
    failure: &mut Option<crate::Error>,
) -> Option<AutoChoice> {
    match measure::choose_one(scene, object, budget, options.auto_cache.as_deref()) {
        Ok(choice) => Some(choice),
        Err(measure::Unmeasured::Texture) => {
            diagnostics.push(fallback(
                scene,
                object,
                "it could not be measured (a texture it names could not be decoded)",
                "check that the texture is a readable PNG",
            ));
            None
        }
        Err(measure::Unmeasured::Internal(error)) => {
            failure.get_or_insert(error);
            None
        }
    }
}

#[cfg(not(feature = "auto"))]
fn measure_or_explain(
    scene: &phongc_check::Scene,
    object: &phongc_check::Object,
    _budget: f64,
    _options: &CompileOptions,
    diagnostics: &mut Vec<Diagnostic>,
    _failure: &mut Option<crate::Error>,
) -> Option<AutoChoice> {
    diagnostics.push(fallback(
        scene,
        object,
        "this phongc was built without its `auto` feature",
        "enable the `auto` feature of `phongc` (or of `phongc-build`) to measure it",
    ));
    None
}

#[cfg(test)]
mod tests {
    /// Without the `auto` feature (`cargo test -p phongc --no-default-features`, which the
    /// test command runs), an auto object gets per-pixel exact shading and a warning.
    #[cfg(not(feature = "auto"))]
    #[test]
    fn without_the_feature_auto_falls_back_and_says_so() {
        let compilation = crate::compile_str(
            "a.phong",
            "scene s { light sun { direction = (0, 0, -1) }\n\
             object o { mesh = cube; material = ruby; model = auto; max_error = 4 } }",
        );
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        let warnings: Vec<_> = compilation.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(warnings, [phongc_front::Code::NoEffect]);
        assert!(
            compilation.diagnostics[0]
                .message
                .contains("without its `auto` feature")
        );
        assert!(compilation.auto_choices.is_empty());
        let object = &compilation.program().expect("checked").scenes[0].objects[0];
        assert_eq!(object.model, phongc_check::Model::Phong);
    }

    /// With the feature, an object whose texture cannot be decoded is not measured, and
    /// the warning says why.
    #[cfg(feature = "auto")]
    #[test]
    fn an_object_that_cannot_be_measured_falls_back_and_says_so() {
        let dir = std::env::temp_dir().join(format!("phongc-auto-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        // A PNG cut off in its image data: `check` reads the header, the texels fail.
        let png = std::fs::read(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scenes/bands.png"),
        )
        .expect("the shipped texture");
        let idat = png
            .windows(4)
            .position(|w| w == b"IDAT")
            .expect("image data");
        std::fs::write(dir.join("broken.png"), &png[..idat + 8]).expect("writes");
        let compilation = crate::compile(vec![crate::Source {
            name: "a.phong".into(),
            text: "material m { diffuse = texture(\"broken.png\") }\n\
                   scene s { light sun { direction = (0, 0, -1) }\n\
                   object o { mesh = cube; material = m; model = auto } }"
                .into(),
            dir: dir.clone(),
        }]);
        let _ = std::fs::remove_dir_all(&dir);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        let message = &compilation.diagnostics[0].message;
        assert!(message.contains("could not be measured"), "{message}");
        assert!(compilation.auto_choices.is_empty());
    }
}
