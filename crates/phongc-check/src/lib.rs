//! The checker of phongc: resolves names and checks every property of a parsed program,
//! producing a [`Program`] in which every value is a typed, in-range constant.
//!
//! Like the parser, it reports every problem it finds (as [`Diagnostic`]s) rather than
//! stopping at the first, and does not cascade: a material that failed to resolve is
//! silently skipped where it is used.

#![warn(missing_docs)]

mod bounds;
pub mod confine;
mod framing;
mod keywords;
mod library;
mod lights;
mod materials;
mod mesh;
mod mtl;
pub mod program;
mod props;
mod report;
mod scenes;
mod shaders;
mod sides;
mod value;
pub mod vocabulary;

pub use confine::Confinement;
pub use library::{LIBRARY_NAME, LIBRARY_SOURCE};
pub use mtl::{Imported, import_mtl, import_mtl_file};
pub use phongc_mesh::{MtlError, MtlErrorKind};
pub use program::*;
pub use scenes::{DEFAULT_LIGHT_BUDGET, DEFAULT_MAX_ERROR};

use phongc_front::ast::{Block, File};
use phongc_front::{BlockKind, Code, Diagnostic, FileId, closest_match};
use std::path::Path;

/// The most lights one shader may bake in (and so a scene whose objects bake them).
pub const MAX_LIGHTS: usize = 8;

/// The most lights one scene may hold, for shaders that read them at run time (docs/language.md, "Lights at run time").
pub const MAX_SCENE_LIGHTS: usize = 65_536;

/// One parsed file to check.
pub struct SourceFile<'a> {
    /// Its id in the source map, for spans.
    pub file: FileId,
    /// Its syntax tree.
    pub ast: &'a File,
    /// The directory that relative paths in it (OBJ meshes) resolve against.
    pub dir: &'a Path,
    /// Whether it is the built-in material library.
    pub builtin: bool,
}

/// Checks a whole program made of `files` (the built-in library among them).
///
/// Returns the checked program and every diagnostic; the program is only meaningful when
/// no diagnostic is an error.
pub fn check(files: &[SourceFile<'_>]) -> (Program, Vec<Diagnostic>) {
    check_within(files, None)
}

/// [`check`], reading no file outside the directories of `root` where it is given: a
/// mesh, texture, material library or map outside them is an E0021 and is not opened.
pub fn check_within(
    files: &[SourceFile<'_>],
    root: Option<&Confinement>,
) -> (Program, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let mut material_blocks = Vec::new();
    let mut shader_blocks = Vec::new();
    let mut scene_blocks = Vec::new();
    for source in files {
        for block in &source.ast.blocks {
            let Some(name) = top_level_name(block, &mut diagnostics) else {
                continue;
            };
            match block.kind() {
                Some(BlockKind::Material) => material_blocks.push(materials::MaterialBlock {
                    block,
                    name,
                    builtin: source.builtin,
                    dir: source.dir,
                    root,
                }),
                Some(BlockKind::Shader) => shader_blocks.push((block, name)),
                Some(BlockKind::Scene) => scene_blocks.push((block, name, source.dir)),
                // `camera`, `light` and `object` stand only inside a scene.
                _ => diagnostics.push(
                    Diagnostic::new(
                        Code::UnknownBlock,
                        format!("unknown block `{}`", block.keyword.name),
                        block.keyword.span,
                        "expected `material`, `shader` or `scene`",
                    )
                    .with_optional_help(
                        closest_match(
                            &block.keyword.name,
                            BlockKind::TOP_LEVEL.map(BlockKind::keyword),
                        )
                        .map(|s| format!("did you mean `{s}`?")),
                    ),
                ),
            }
        }
    }

    let materials = materials::resolve(&material_blocks, &mut diagnostics);
    let declared_shaders = shaders::check_all(&shader_blocks, &materials, &mut diagnostics);
    let scenes = scenes::check_all(&scene_blocks, &materials, root, &mut diagnostics);
    let program = Program {
        materials: materials.into_resolved(),
        declared_shaders,
        scenes,
    };
    use phongc_front::limits::MAX_OUTPUT_NAME_BYTES;
    let names = program
        .declared_shaders
        .iter()
        .map(|s| (s.name.clone(), s.span))
        .chain(program.scenes.iter().flat_map(|scene| {
            scene
                .objects
                .iter()
                .map(|o| (object_shader_name(&scene.name, &o.name), scene.span))
        }));
    for (name, span) in names.filter(|(name, _)| name.len() > MAX_OUTPUT_NAME_BYTES) {
        diagnostics.push(
            Diagnostic::new(
                Code::LimitExceeded,
                format!(
                    "shader name `{}…` is {} bytes; its output files would have names over 255 bytes",
                    name.chars().take(24).collect::<String>(),
                    name.len()
                ),
                span,
                format!("at most {MAX_OUTPUT_NAME_BYTES} bytes, `<scene>.<object>` for an object"),
            )
            .with_help("shorten the name (file systems allow 255 bytes per file name)"),
        );
    }
    (program, diagnostics)
}

/// The name of a top-level block; reports a missing one, or a parent on a non-material.
fn top_level_name<'a>(
    block: &'a Block,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<&'a phongc_front::ast::Ident> {
    if let Some(parent) = &block.parent
        && block.kind() != Some(BlockKind::Material)
    {
        diagnostics.push(Diagnostic::new(
            Code::Syntax,
            format!("a `{}` cannot inherit", block.keyword.name),
            parent.span,
            "only materials inherit",
        ));
    }
    match &block.name {
        Some(name) => Some(name),
        None => {
            diagnostics.push(Diagnostic::new(
                Code::Syntax,
                format!("expected a name after `{}`", block.keyword.name),
                block.keyword.span,
                "this block needs a name",
            ));
            None
        }
    }
}

/// The names defined so far in one namespace.
pub(crate) type Seen<'a> = std::collections::HashMap<&'a str, &'a phongc_front::ast::Ident>;

/// Reports `name` as defined twice, if it is in `seen`; otherwise records it.
fn check_unique<'a>(
    seen: &mut Seen<'a>,
    name: &'a phongc_front::ast::Ident,
    kind: BlockKind,
    diagnostics: &mut Vec<Diagnostic>,
) -> bool {
    if let Some(first) = seen.get(name.name.as_str()) {
        diagnostics.push(
            Diagnostic::new(
                Code::DuplicateDefinition,
                format!("{} `{}` is defined twice", kind.keyword(), name.name),
                name.span,
                "defined again here",
            )
            .with_label(first.span, "first defined here"),
        );
        return false;
    }
    seen.insert(name.name.as_str(), name);
    true
}

#[cfg(test)]
mod tests;
