//! phongc for `build.rs`: compiles a directory of `.phong` files into a Rust module in
//! `OUT_DIR`, with per shader its WGSL and SPIR-V, `#[repr(C)]` uniform structs
//! (`bytemuck::Pod`) whose size and field offsets are checked at compile time against the
//! layout naga uses, its vertex inputs, and its baked material's constants.
//!
//! ```no_run
//! // build.rs
//! fn main() {
//!     phongc_build::compile_dir("shaders").expect("the shaders compile");
//! }
//! ```
//!
//! ```ignore
//! // src/lib.rs: one module per shader, named after it (`demo.ball` becomes `demo_ball`).
//! include!(concat!(env!("OUT_DIR"), "/phongc_shaders.rs"));
//! let camera = ruby_blinn::Camera { view_proj: /* … */, ..bytemuck::Zeroable::zeroed() };
//! queue.write_buffer(&buffer, 0, bytemuck::bytes_of(&camera));
//! ```
//!
//! The crate using the module depends on `bytemuck` (with `derive`), and on `wgpu` when this
//! crate's `wgpu` feature is on.

#![warn(missing_docs)]
// The build-script example shows a `build.rs`, whose `main` is the point.
#![allow(clippy::needless_doctest_main)]

mod generate;
mod names;
mod scenes;

pub use generate::{Extras, Generated, generate, generate_program, generate_with_materials};

use std::path::{Path, PathBuf};

/// The file written into `OUT_DIR`.
pub const OUTPUT_FILE: &str = "phongc_shaders.rs";

/// Why the shaders could not be compiled.
#[derive(Debug)]
pub enum BuildError {
    /// Reading the inputs or writing the module failed.
    Phongc(phongc::Error),
    /// The programs have errors; they were reported to cargo, with file and line.
    Program {
        /// How many errors.
        errors: usize,
    },
    /// `OUT_DIR` is not set: not running inside a build script.
    NoOutDir,
    /// A scene's texture could not be read or decoded.
    Texture(phongc_scene::TextureError),
    /// The data directory in `OUT_DIR` could not be made.
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuildError::Phongc(e) => write!(f, "{e}"),
            BuildError::Texture(e) => write!(f, "{e}"),
            BuildError::Program { errors } => {
                write!(f, "the .phong programs have {errors} error(s)")
            }
            BuildError::NoOutDir => write!(f, "OUT_DIR is not set: call this from a build script"),
            BuildError::CreateDir { path, source } => {
                write!(f, "could not create {}: {source}", path.display())
            }
        }
    }
}

impl std::error::Error for BuildError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            BuildError::Phongc(e) => Some(e),
            BuildError::Texture(e) => Some(e),
            BuildError::CreateDir { source, .. } => Some(source),
            BuildError::Program { .. } | BuildError::NoOutDir => None,
        }
    }
}

impl From<phongc::Error> for BuildError {
    fn from(e: phongc::Error) -> Self {
        BuildError::Phongc(e)
    }
}

/// Compiles every `.phong` file below `dir` into `$OUT_DIR/phongc_shaders.rs`, for a build
/// script: tells cargo to rerun when an input changes, reports program errors to cargo as
/// errors at file:line:column, and rewrites the module only when its text changes.
pub fn compile_dir(dir: impl AsRef<Path>) -> Result<PathBuf, BuildError> {
    let out_dir = std::env::var_os("OUT_DIR").ok_or(BuildError::NoOutDir)?;
    compile_dir_into(
        dir.as_ref(),
        Path::new(&out_dir),
        &mut std::io::stdout().lock(),
    )
}

/// [`compile_dir`] with the output directory given and cargo's instructions written to
/// `cargo`; returns the module's path.
pub fn compile_dir_into(
    dir: &Path,
    out_dir: &Path,
    cargo: &mut impl std::io::Write,
) -> Result<PathBuf, BuildError> {
    // A closed stdout only loses cargo's instructions; the result still says what happened.
    let _ = writeln!(cargo, "cargo::rerun-if-changed={}", dir.display());
    let files = phongc::phong_files(&[dir.to_path_buf()])?;
    for file in &files {
        let _ = writeln!(cargo, "cargo::rerun-if-changed={}", file.display());
    }
    let compilation = phongc::compile(phongc::load_sources(&files)?);
    for d in &compilation.diagnostics {
        let (line, column) = compilation.sources.line_column(d.primary.span);
        let level = match d.severity() {
            phongc::Severity::Error => "error",
            phongc::Severity::Warning => "warning",
        };
        let help = d
            .help
            .as_deref()
            .map(|h| format!(" (help: {h})"))
            .unwrap_or_default();
        let _ = writeln!(
            cargo,
            "cargo::{level}={}:{line}:{column}: {level}[{}]: {}{help}",
            compilation.sources.name(d.primary.span.file),
            d.code.as_str(),
            d.message
        );
    }
    if compilation.has_errors() {
        return Err(BuildError::Program {
            errors: compilation.error_count(),
        });
    }
    let generated = match compilation.program() {
        Some(program) => generate_program(
            &compilation.shaders()?,
            program,
            generate::Extras::from_features(),
        )?,
        None => Generated {
            source: generate(&compilation.shaders()?, generate::Extras::from_features())?,
            data_files: Vec::new(),
            inputs: Vec::new(),
        },
    };
    for input in &generated.inputs {
        let _ = writeln!(cargo, "cargo::rerun-if-changed={}", input.display());
    }
    // The data first: the module that includes it never names a missing file.
    let data_dir = out_dir.join(scenes::DATA_DIR);
    if !generated.data_files.is_empty() {
        std::fs::create_dir_all(&data_dir).map_err(|source| BuildError::CreateDir {
            path: data_dir.clone(),
            source,
        })?;
    }
    for (name, bytes) in &generated.data_files {
        write_if_changed(&data_dir.join(name), bytes)?;
    }
    let path = out_dir.join(OUTPUT_FILE);
    write_if_changed(&path, generated.source.as_bytes())?;
    Ok(path)
}

/// Writes `bytes` to `path` atomically, unless it holds them already (cargo then sees
/// nothing to rebuild).
fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<(), BuildError> {
    if std::fs::read(path).ok().as_deref() != Some(bytes) {
        phongc::write_atomically(path, bytes)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn program_errors_reach_cargo_at_file_line_column_and_nothing_is_written() {
        let dir = std::env::temp_dir().join(format!("phongc-build-test-{}", std::process::id()));
        let (shaders, out) = (dir.join("shaders"), dir.join("out"));
        std::fs::create_dir_all(&shaders).unwrap();
        std::fs::create_dir_all(&out).unwrap();
        let file = shaders.join("a.phong");
        std::fs::write(&file, "material m {\n  difuse = rgb(1, 0, 0)\n}\n").unwrap();
        let mut cargo = Vec::new();
        let result = compile_dir_into(&shaders, &out, &mut cargo);
        let text = String::from_utf8(cargo).unwrap();
        assert!(
            matches!(result, Err(BuildError::Program { errors: 1 })),
            "{result:?}"
        );
        assert!(
            text.contains(&format!("cargo::rerun-if-changed={}", file.display())),
            "{text}"
        );
        assert!(
            text.contains(&format!("cargo::error={}:2:3: error[E0005]: unknown material property `difuse` (help: did you mean `diffuse`?)", file.display())),
            "{text}"
        );
        assert!(!out.join(OUTPUT_FILE).exists());

        // Fixed: the module is written, and a second run leaves it untouched.
        std::fs::write(
            &file,
            "shader s { material = ruby; model = phong; lights = [point] }\n",
        )
        .unwrap();
        let path = compile_dir_into(&shaders, &out, &mut Vec::new()).unwrap();
        let written = std::fs::metadata(&path).unwrap().modified().unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        compile_dir_into(&shaders, &out, &mut Vec::new()).unwrap();
        assert_eq!(
            std::fs::metadata(&path).unwrap().modified().unwrap(),
            written,
            "rewritten without a change"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_scene_s_meshes_are_written_beside_the_module_that_includes_them() {
        let dir = std::env::temp_dir().join(format!("phongc-build-scene-{}", std::process::id()));
        let (shaders, out) = (dir.join("shaders"), dir.join("out"));
        std::fs::create_dir_all(&shaders).unwrap();
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(
            shaders.join("s.phong"),
            "scene demo {\n  light sun { direction = (0, -1, 0) }\n  \
             object a { mesh = sphere(8, 4); material = ruby; model = phong }\n  \
             object b { mesh = sphere(8, 4); material = jade; model = phong }\n}\n",
        )
        .unwrap();
        let path = compile_dir_into(&shaders, &out, &mut Vec::new()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("pub const DEMO: Scene = Scene {"), "{text}");
        // Every file the module includes exists; the two spheres share theirs.
        let included: Vec<&str> = text
            .match_indices("/phongc_data/")
            .map(|(at, _)| {
                let name = &text[at + "/phongc_data/".len()..];
                &name[..name.find('"').unwrap()]
            })
            .collect();
        assert_eq!(
            included.len(),
            10,
            "five attributes for each of two objects"
        );
        for name in &included {
            assert!(out.join(scenes::DATA_DIR).join(name).is_file(), "{name}");
        }
        let mut distinct = included.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(distinct.len(), 5, "one file per distinct attribute data");
        let positions = distinct.iter().find(|n| n.ends_with(".positions")).unwrap();
        let bytes = std::fs::read(out.join(scenes::DATA_DIR).join(positions)).unwrap();
        let vertices = (8 + 1) * (4 + 1);
        assert_eq!(bytes.len(), vertices * 3 * 4);
        assert!(text.contains(&format!("vertex_count: {vertices},")));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_scene_s_textures_are_decoded_into_the_module_and_watched() {
        let dir = std::env::temp_dir().join(format!("phongc-build-texture-{}", std::process::id()));
        let (shaders, out) = (dir.join("shaders"), dir.join("out"));
        std::fs::create_dir_all(&shaders).unwrap();
        std::fs::create_dir_all(&out).unwrap();
        let image = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scenes/bands.png");
        std::fs::copy(&image, shaders.join("bands.png")).unwrap();
        std::fs::write(
            shaders.join("s.phong"),
            "material banded : white_plastic { diffuse = texture(\"bands.png\") }\n\
             scene demo {\n  light sun { direction = (0, -1, 0) }\n  \
             object a { mesh = plane; material = banded; model = phong }\n}\n",
        )
        .unwrap();
        let mut cargo = Vec::new();
        let path = compile_dir_into(&shaders, &out, &mut cargo).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let cargo = String::from_utf8(cargo).unwrap();
        assert!(
            cargo.contains(&format!(
                "cargo::rerun-if-changed={}",
                shaders.join("bands.png").display()
            )),
            "{cargo}"
        );
        // The texels are the decoder's, as both renderers read the file.
        let decoded = phongc_scene::load_texture(&image).unwrap();
        let at = text.find(".rgba\"").expect("a texture is included");
        let name_start = text[..at].rfind('/').unwrap() + 1;
        let name = &text[name_start..at + ".rgba".len()];
        let bytes = std::fs::read(out.join(scenes::DATA_DIR).join(name)).unwrap();
        let texels: Vec<u8> = decoded.texels.iter().flatten().copied().collect();
        assert_eq!(bytes, texels);
        // Under the default `output = linear` a colour map is read as stored
        // (docs/language.md, "Colour").
        assert!(text.contains(&format!(
            "width: {}, height: {}, encoding: Encoding::Linear",
            decoded.width, decoded.height
        )));
        std::fs::remove_dir_all(&dir).ok();
    }
}
