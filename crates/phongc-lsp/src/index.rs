//! What the program's files name, and where: each definition (material, shader, scene,
//! and a scene's objects and lights) and each use of a material's name, read from the
//! syntax trees, so that a position in a file can be told what it stands on.

use phongc_front::Span;
use phongc_front::ast::{Block, Entry, Expr, ExprKind, File};

/// What a definition defines: the kind of its block.
pub use phongc_front::BlockKind as Kind;

/// A named block.
#[derive(Clone, Debug)]
pub struct Definition {
    /// What it is.
    pub kind: Kind,
    /// Its name (empty for a camera).
    pub name: String,
    /// The scene it is in, for objects, lights and cameras.
    pub scene: Option<String>,
    /// Its name's span (the keyword's, for a camera).
    pub name_span: Span,
    /// The whole block.
    pub span: Span,
    /// Its nested definitions (a scene's objects, lights, camera).
    pub children: Vec<Definition>,
}

/// A use of a name or a file.
#[derive(Clone, Debug, PartialEq)]
pub enum Use {
    /// A material named (`: parent`, `material = x`, `back_material = x`).
    Material(String),
    /// A file named (`mesh = "x.obj"`, `texture("x.png")`, …), as written.
    File(String),
}

/// Where a name or file is used.
#[derive(Clone, Debug)]
pub struct Reference {
    /// What.
    pub what: Use,
    /// The span of the name, or of the string with its quotes.
    pub span: Span,
}

/// One file's definitions and references.
#[derive(Clone, Debug, Default)]
pub struct FileIndex {
    /// Top-level definitions, with their children.
    pub definitions: Vec<Definition>,
    /// Every reference, in order.
    pub references: Vec<Reference>,
}

fn properties(block: &Block) -> impl Iterator<Item = (&str, &Expr)> {
    block.entries.iter().filter_map(|e| match e {
        Entry::Property(p) => Some((p.name.name.as_str(), &p.value)),
        Entry::Block(_) => None,
    })
}

fn references_in(block: &Block, out: &mut Vec<Reference>) {
    if let (Some(parent), Some(Kind::Material)) = (&block.parent, block.kind()) {
        out.push(Reference {
            what: Use::Material(parent.name.clone()),
            span: parent.span,
        });
    }
    for (property, value) in properties(block) {
        match (&value.kind, property) {
            (ExprKind::Name(name), "material" | "back_material") if name != "mtl" => {
                out.push(Reference {
                    what: Use::Material(name.clone()),
                    span: value.span,
                })
            }
            (ExprKind::Str(path), "mesh") => out.push(Reference {
                what: Use::File(path.clone()),
                span: value.span,
            }),
            _ => files_in(value, out),
        }
    }
    for entry in &block.entries {
        if let Entry::Block(inner) = entry {
            references_in(inner, out);
        }
    }
}

/// The files named by `texture("…")`, `normal_map("…")` and `bump_map("…")` in `expr`.
fn files_in(expr: &Expr, out: &mut Vec<Reference>) {
    match &expr.kind {
        ExprKind::Call { callee, args } => {
            if matches!(callee.name.as_str(), "texture" | "normal_map" | "bump_map")
                && let Some(Expr {
                    kind: ExprKind::Str(path),
                    span,
                }) = args.first()
            {
                out.push(Reference {
                    what: Use::File(path.clone()),
                    span: *span,
                });
            }
            for arg in args {
                files_in(arg, out);
            }
        }
        ExprKind::Binary { lhs, rhs, .. } => {
            files_in(lhs, out);
            files_in(rhs, out);
        }
        ExprKind::Negate(inner) => files_in(inner, out),
        ExprKind::Tuple(items) | ExprKind::List(items) => {
            for item in items {
                files_in(item, out);
            }
        }
        _ => {}
    }
}

fn definition(block: &Block, scene: Option<&str>) -> Option<Definition> {
    let kind = block.kind()?;
    let (name, name_span) = match &block.name {
        Some(name) => (name.name.clone(), name.span),
        None => (String::new(), block.keyword.span),
    };
    let inner_scene = (kind == Kind::Scene).then_some(name.as_str());
    let children = block
        .entries
        .iter()
        .filter_map(|e| match e {
            Entry::Block(b) => definition(b, inner_scene),
            Entry::Property(_) => None,
        })
        .collect();
    Some(Definition {
        kind,
        scene: scene.map(str::to_string),
        name,
        name_span,
        span: block.span,
        children,
    })
}

/// The index of `file`.
pub fn index(file: &File) -> FileIndex {
    let mut index = FileIndex::default();
    for block in &file.blocks {
        index.definitions.extend(definition(block, None));
        references_in(block, &mut index.references);
    }
    index
}

/// The innermost block of `file` whose span holds `offset`, with its ancestors, outermost
/// first.
pub fn blocks_at(file: &File, offset: usize) -> Vec<&Block> {
    let mut path: Vec<&Block> = Vec::new();
    let mut level: Vec<&Block> = file.blocks.iter().collect();
    while let Some(block) = level.iter().copied().find(|b| {
        let range = b.span.range();
        range.start <= offset && offset <= range.end
    }) {
        path.push(block);
        level = block
            .entries
            .iter()
            .filter_map(|e| match e {
                Entry::Block(b) => Some(&**b),
                Entry::Property(_) => None,
            })
            .collect();
    }
    path
}
