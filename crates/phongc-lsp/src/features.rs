//! The answers to each request, from an [`Analysis`]: diagnostics, hover, definitions,
//! references, symbols, rename, completion and colours. Each takes what the editor sent
//! and returns protocol types; none can fail on what a client sends (an unknown file or a
//! position past the end gets an empty answer).

use crate::index::{Definition, Kind, Reference, Use};
use crate::workspace::{Analysis, Document};
use lsp_types as lsp;
use phongc::program::{Coefficient, Material};
use phongc_front::Span;
use std::collections::BTreeMap;
use std::path::Path;

fn range(document: &Document, span: Span) -> lsp::Range {
    let r = span.range();
    document.lines.range(&document.text, r.start, r.end)
}

fn contains(span: Span, offset: usize) -> bool {
    let r = span.range();
    r.start <= offset && offset <= r.end
}

fn uri(text: &str) -> Option<lsp::Uri> {
    text.parse().ok()
}

/// Every document's diagnostics, by URI (an empty list for a file without any, so that a
/// fixed error disappears).
pub fn diagnostics(analysis: &Analysis) -> BTreeMap<String, Vec<lsp::Diagnostic>> {
    let mut all: BTreeMap<String, Vec<lsp::Diagnostic>> = analysis
        .documents
        .iter()
        .map(|d| (d.uri.clone(), Vec::new()))
        .collect();
    for d in &analysis.compilation.diagnostics {
        let Some(document) = analysis.document_of(d.primary.span.file) else {
            continue;
        };
        let related: Vec<lsp::DiagnosticRelatedInformation> = d
            .secondary
            .iter()
            .filter_map(|label| {
                let other = analysis.document_of(label.span.file)?;
                Some(lsp::DiagnosticRelatedInformation {
                    location: lsp::Location::new(uri(&other.uri)?, range(other, label.span)),
                    message: label.message.clone(),
                })
            })
            .collect();
        let mut message = d.message.clone();
        if let Some(help) = &d.help {
            message.push_str(&format!("\nhelp: {help}"));
        }
        all.entry(document.uri.clone())
            .or_default()
            .push(lsp::Diagnostic {
                range: range(document, d.primary.span),
                severity: Some(match d.severity() {
                    phongc::Severity::Error => lsp::DiagnosticSeverity::ERROR,
                    phongc::Severity::Warning => lsp::DiagnosticSeverity::WARNING,
                }),
                code: Some(lsp::NumberOrString::String(d.code.as_str().to_string())),
                source: Some("phongc".into()),
                message,
                related_information: (!related.is_empty()).then_some(related),
                ..Default::default()
            });
    }
    all
}

/// What stands at `offset` of `document`.
enum Target<'a> {
    Definition(&'a Definition),
    Reference(&'a Reference),
}

fn flatten(definitions: &[Definition]) -> Vec<&Definition> {
    let mut all = Vec::new();
    for d in definitions {
        all.push(d);
        all.extend(flatten(&d.children));
    }
    all
}

fn target(document: &Document, offset: usize) -> Option<Target<'_>> {
    if let Some(r) = document
        .index
        .references
        .iter()
        .find(|r| contains(r.span, offset))
    {
        return Some(Target::Reference(r));
    }
    flatten(&document.index.definitions)
        .into_iter()
        .find(|d| contains(d.name_span, offset))
        .map(Target::Definition)
}

/// Where material `name` is defined: a document and the definition, or the built-in
/// library's (with the workspace's copy of the library as its document, where it has one).
fn material_definition<'a>(
    analysis: &'a Analysis,
    name: &str,
) -> Option<(Option<&'a Document>, &'a Definition)> {
    for document in analysis.documents.iter().filter(|d| !d.is_library) {
        if let Some(d) = document
            .index
            .definitions
            .iter()
            .find(|d| d.kind == Kind::Material && d.name == name)
        {
            return Some((Some(document), d));
        }
    }
    let library_document = analysis.documents.iter().find(|d| d.is_library);
    analysis
        .library
        .1
        .definitions
        .iter()
        .find(|d| d.kind == Kind::Material && d.name == name)
        .map(|d| (library_document, d))
}

fn location(document: &Document, span: Span) -> Option<lsp::Location> {
    Some(lsp::Location::new(
        uri(&document.uri)?,
        range(document, span),
    ))
}

/// Go to definition.
pub fn definition(analysis: &Analysis, document: &Document, offset: usize) -> Vec<lsp::Location> {
    match target(document, offset) {
        Some(Target::Reference(Reference {
            what: Use::Material(name),
            ..
        })) => material_definition(analysis, name)
            .and_then(|(doc, d)| location(doc?, d.name_span))
            .into_iter()
            .collect(),
        Some(Target::Reference(Reference {
            what: Use::File(file),
            ..
        })) => {
            let path = file_of(document, file);
            if !path.exists() {
                return Vec::new();
            }
            uri(&crate::uri::from_path(&path))
                .map(|u| lsp::Location::new(u, lsp::Range::default()))
                .into_iter()
                .collect()
        }
        Some(Target::Definition(d)) => location(document, d.name_span).into_iter().collect(),
        None => Vec::new(),
    }
}

/// The name a position stands on, if it is a material's.
fn material_at(document: &Document, offset: usize) -> Option<&str> {
    match target(document, offset)? {
        Target::Reference(Reference {
            what: Use::Material(name),
            ..
        }) => Some(name),
        Target::Definition(d) if d.kind == Kind::Material => Some(&d.name),
        _ => None,
    }
}

/// The file a reference names, resolved against its document's directory.
fn file_of(document: &Document, file: &str) -> std::path::PathBuf {
    document
        .path
        .parent()
        .unwrap_or(Path::new(""))
        .join(file.replace('\\', "/"))
}

/// Find references: every use of the material at `offset` and its definition; every use
/// of the file at `offset`; a shader, scene, object or light, named nowhere else in the
/// language, is its own one reference.
pub fn references(analysis: &Analysis, document: &Document, offset: usize) -> Vec<lsp::Location> {
    match target(document, offset) {
        Some(Target::Reference(Reference {
            what: Use::File(file),
            ..
        })) => {
            let wanted = file_of(document, file);
            let mut found = Vec::new();
            for doc in &analysis.documents {
                for r in &doc.index.references {
                    if let Use::File(f) = &r.what
                        && file_of(doc, f) == wanted
                    {
                        found.extend(location(doc, r.span));
                    }
                }
            }
            return found;
        }
        Some(Target::Definition(d)) if d.kind != Kind::Material => {
            return location(document, d.name_span).into_iter().collect();
        }
        _ => {}
    }
    let Some(name) = material_at(document, offset) else {
        return Vec::new();
    };
    let mut found = Vec::new();
    if let Some((Some(doc), d)) = material_definition(analysis, name) {
        found.extend(location(doc, d.name_span));
    }
    for doc in &analysis.documents {
        for r in &doc.index.references {
            if r.what == Use::Material(name.to_string()) {
                found.extend(location(doc, r.span));
            }
        }
    }
    found
}

/// Rename a material defined in the workspace (a built-in one cannot be).
pub fn rename(
    analysis: &Analysis,
    document: &Document,
    offset: usize,
    new_name: &str,
) -> Result<lsp::WorkspaceEdit, String> {
    let Some(name) = material_at(document, offset) else {
        return Err("only a material can be renamed".into());
    };
    let valid = new_name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && new_name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !valid {
        return Err(format!(
            "`{new_name}` is not a name (letters, digits and `_`)"
        ));
    }
    match material_definition(analysis, name) {
        Some((Some(doc), _)) if !doc.is_library => {}
        _ => return Err(format!("`{name}` is a built-in material")),
    }
    // lsp-types' `WorkspaceEdit` keys its changes by `Uri`, whose parsed form caches
    // lengths in cells: clippy's mutable-key lint, though the hash is of the text alone.
    #[allow(clippy::mutable_key_type)]
    let mut changes: std::collections::HashMap<lsp::Uri, Vec<lsp::TextEdit>> = Default::default();
    for location in references(analysis, document, offset) {
        changes
            .entry(location.uri)
            .or_default()
            .push(lsp::TextEdit::new(location.range, new_name.to_string()));
    }
    Ok(lsp::WorkspaceEdit::new(changes))
}

fn coefficient(c: &Coefficient) -> String {
    let rgb = |c: [f64; 3]| format!("rgb({}, {}, {})", c[0], c[1], c[2]);
    match c {
        Coefficient::Constant(c) => rgb(*c),
        Coefficient::VertexColor(c) => format!("vertex_color × {}", rgb(*c)),
        Coefficient::Texture { path, scale, .. } => {
            format!("texture(\"{}\") × {}", path.display(), rgb(*scale))
        }
    }
}

/// The blocks of material `name` and its ancestors, nearest first: each with the
/// properties it sets itself.
fn chain(analysis: &Analysis, name: &str) -> Vec<(String, Vec<String>, bool)> {
    let mut chain = Vec::new();
    let mut next = Some(name.to_string());
    while let Some(name) = next.take() {
        if chain.iter().any(|(n, _, _)| *n == name) || chain.len() > 64 {
            break;
        }
        let block = analysis
            .documents
            .iter()
            .filter(|d| !d.is_library)
            .flat_map(|d| d.ast.blocks.iter())
            .chain(analysis.library.0.blocks.iter())
            .find(|b| {
                b.kind() == Some(Kind::Material) && b.name.as_ref().is_some_and(|n| n.name == name)
            });
        let Some(block) = block else { break };
        let builtin = analysis
            .library
            .0
            .blocks
            .iter()
            .any(|b| std::ptr::eq(b, block));
        let set = block
            .entries
            .iter()
            .filter_map(|e| match e {
                phongc_front::ast::Entry::Property(p) => Some(p.name.name.clone()),
                phongc_front::ast::Entry::Block(_) => None,
            })
            .collect();
        next = block.parent.as_ref().map(|p| p.name.clone());
        chain.push((name, set, builtin));
    }
    chain
}

fn material_hover(analysis: &Analysis, material: &Material) -> String {
    let chain = chain(analysis, &material.name);
    let from = |property: &str| {
        chain
            .iter()
            .find(|(_, set, _)| set.iter().any(|p| p == property))
            .map_or("the default".to_string(), |(n, _, builtin)| {
                format!("`{n}`{}", if *builtin { " (built-in)" } else { "" })
            })
    };
    let names: Vec<&str> = chain.iter().map(|(n, _, _)| n.as_str()).collect();
    let mut text = format!("**material {}**", material.name);
    if names.len() > 1 {
        text.push_str(&format!(" : {}", names[1..].join(" : ")));
    }
    text.push_str("\n\n| | value | from |\n|---|---|---|\n");
    for (label, property, value) in [
        ("ke", "emissive", coefficient(&material.emissive)),
        ("ka", "ambient", coefficient(&material.ambient)),
        ("kd", "diffuse", coefficient(&material.diffuse)),
        ("ks", "specular", coefficient(&material.specular)),
        ("n", "shininess", format!("{}", material.shininess)),
        ("alpha", "alpha", format!("{}", material.alpha)),
        (
            "cutoff",
            "alpha_cutoff",
            material
                .alpha_cutoff
                .map_or("none: blended".to_string(), |c| format!("{c}")),
        ),
    ] {
        text.push_str(&format!("| {label} | {value} | {} |\n", from(property)));
    }
    for map in material.data_maps() {
        text.push_str(&format!("\nmap: `{}`", map.path.display()));
    }
    text
}

fn shader_hover(shader: &phongc::program::Shader) -> String {
    use phongc::vocabulary::Keyword as _;
    let plan = phongc::plan::plan(shader);
    let e = &plan.equation;
    let terms = [
        (e.emissive.is_some(), "emissive"),
        (e.ambient.is_some(), "ambient"),
        (e.diffuse.is_some(), "diffuse"),
        (e.specular.is_some(), "specular"),
        (e.unlit.is_some(), "unlit colour"),
        (e.normal_map.is_some(), "normal map"),
        (e.alpha.is_some(), "alpha"),
        (e.alpha.is_some_and(|a| a.cutoff.is_some()), "alpha test"),
    ];
    let list = |kept: bool| {
        let names: Vec<&str> = terms.iter().filter(|t| t.0 == kept).map(|t| t.1).collect();
        if names.is_empty() {
            "nothing".to_string()
        } else {
            names.join(", ")
        }
    };
    let lights = match &shader.lights {
        phongc::program::LightSet::Baked(kinds) => {
            let names: Vec<&str> = kinds.iter().map(|k| k.keyword()).collect();
            format!("[{}]", names.join(", "))
        }
        phongc::program::LightSet::Dynamic => "dynamic".into(),
    };
    // Lit per vertex, a map is applied per fragment: say which.
    let parts: Vec<&str> = e
        .modulated_parts()
        .into_iter()
        .map(|part| phongc::plan::VaryingValue::Modulated { part, back: false }.name())
        .collect();
    let modulated = if parts.is_empty() {
        String::new()
    } else {
        format!(
            "\n\nper vertex, maps applied per fragment: {}",
            parts.join(", ")
        )
    };
    format!(
        "**shader {}**\n\nmodel {}, specular {}, power {}, viewer {}, lights {lights}\n\n\
         keeps: {}\n\nprunes: {}{modulated}\n\nvariant `{}`",
        shader.name,
        shader.model.keyword(),
        shader.specular.keyword(),
        shader.power.keyword(),
        shader.viewer.keyword(),
        list(true),
        list(false),
        plan.variant_key(),
    )
}

fn mesh_hover(analysis: &Analysis, document: &Document, file: &str) -> Option<String> {
    let path = document.path.parent()?.join(file);
    let program = analysis.compilation.partial_program();
    let data = program
        .scenes
        .iter()
        .flat_map(|s| &s.objects)
        .find_map(|o| match &o.mesh {
            phongc::program::Mesh::Obj(obj) if obj.path == path => Some(&obj.data),
            _ => None,
        })?;
    let origin = data.origin;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &data.positions {
        for k in 0..3 {
            let v = origin[k] + f64::from(p[k]);
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    Some(format!(
        "**mesh `{file}`**\n\n{} triangles, {} vertices\n\nbounds ({:.4}, {:.4}, {:.4}) to ({:.4}, {:.4}, {:.4})",
        data.indices.len() / 3,
        data.positions.len(),
        lo[0],
        lo[1],
        lo[2],
        hi[0],
        hi[1],
        hi[2]
    ))
}

/// Hover.
pub fn hover(analysis: &Analysis, document: &Document, offset: usize) -> Option<lsp::Hover> {
    let program = analysis.compilation.partial_program();
    let (text, span) = match target(document, offset)? {
        Target::Reference(r) => match &r.what {
            Use::Material(name) => (material_hover(analysis, program.material(name)?), r.span),
            Use::File(file) => (mesh_hover(analysis, document, file)?, r.span),
        },
        Target::Definition(d) => {
            let text = match d.kind {
                Kind::Material => material_hover(analysis, program.material(&d.name)?),
                Kind::Shader => {
                    shader_hover(program.declared_shaders.iter().find(|s| s.name == d.name)?)
                }
                Kind::Object => {
                    let scene = program.scene(d.scene.as_deref()?)?;
                    let i = scene.objects.iter().position(|o| o.name == d.name)?;
                    shader_hover(&scene.object_shader(&scene.objects[i]))
                }
                Kind::Scene => {
                    let scene = program.scene(&d.name)?;
                    format!(
                        "**scene {}**\n\n{} object(s), {} light(s)",
                        scene.name,
                        scene.objects.len(),
                        scene.lights.len()
                    )
                }
                Kind::Light | Kind::Camera => return None,
            };
            (text, d.name_span)
        }
    };
    Some(lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value: text,
        }),
        range: Some(range(document, span)),
    })
}

#[allow(deprecated)] // DocumentSymbol::deprecated has no default
fn symbol(document: &Document, d: &Definition) -> lsp::DocumentSymbol {
    let kind = match d.kind {
        Kind::Material => lsp::SymbolKind::STRUCT,
        Kind::Shader => lsp::SymbolKind::FUNCTION,
        Kind::Scene => lsp::SymbolKind::NAMESPACE,
        Kind::Object => lsp::SymbolKind::OBJECT,
        Kind::Light => lsp::SymbolKind::CONSTANT,
        Kind::Camera => lsp::SymbolKind::PROPERTY,
    };
    lsp::DocumentSymbol {
        name: if d.name.is_empty() {
            d.kind.keyword().to_string()
        } else {
            d.name.clone()
        },
        detail: Some(d.kind.keyword().to_string()),
        kind,
        tags: None,
        deprecated: None,
        range: range(document, d.span),
        selection_range: range(document, d.name_span),
        children: Some(d.children.iter().map(|c| symbol(document, c)).collect()),
    }
}

/// Document symbols.
pub fn document_symbols(document: &Document) -> Vec<lsp::DocumentSymbol> {
    document
        .index
        .definitions
        .iter()
        .map(|d| symbol(document, d))
        .collect()
}

/// Workspace symbols whose name contains `query` (any case).
#[allow(deprecated)] // SymbolInformation::deprecated has no default
pub fn workspace_symbols(analysis: &Analysis, query: &str) -> Vec<lsp::SymbolInformation> {
    let query = query.to_lowercase();
    let mut found = Vec::new();
    for document in analysis.documents.iter().filter(|d| !d.is_library) {
        for d in flatten(&document.index.definitions) {
            if d.name.is_empty() || !d.name.to_lowercase().contains(&query) {
                continue;
            }
            let Some(location) = location(document, d.name_span) else {
                continue;
            };
            found.push(lsp::SymbolInformation {
                name: d.name.clone(),
                kind: symbol(document, d).kind,
                tags: None,
                deprecated: None,
                location,
                container_name: d.scene.clone(),
            });
            if found.len() >= 1000 {
                return found;
            }
        }
    }
    found
}

fn item(label: &str, kind: lsp::CompletionItemKind, detail: &str) -> lsp::CompletionItem {
    lsp::CompletionItem {
        label: label.to_string(),
        kind: Some(kind),
        detail: Some(detail.to_string()),
        ..Default::default()
    }
}

/// Completion at `offset`.
pub fn completion(
    analysis: &Analysis,
    document: &Document,
    offset: usize,
) -> Vec<lsp::CompletionItem> {
    let before = &document.text[..offset.min(document.text.len())];
    let line = before.rsplit('\n').next().unwrap_or("");
    // Inside a string: file names beside the document.
    let quotes = line.matches('"').count();
    if quotes % 2 == 1 {
        let opened = &line[..line.rfind('"').unwrap_or(0)];
        let wanted: &[&str] = if opened.trim_end().ends_with('=') && opened.contains("mesh") {
            &["obj"]
        } else {
            &["png", "jpg", "jpeg", "tga"]
        };
        let dir = document.path.parent().unwrap_or(Path::new("."));
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| e.file_name().into_string().ok())
            .filter(|n| {
                Path::new(n)
                    .extension()
                    .and_then(|e| e.to_str())
                    .is_some_and(|e| wanted.contains(&e.to_ascii_lowercase().as_str()))
            })
            .collect();
        names.sort();
        return names
            .iter()
            .map(|n| item(n, lsp::CompletionItemKind::FILE, "file"))
            .collect();
    }
    // After `property =`: its values.
    let statement = line.rsplit([';', '{']).next().unwrap_or("");
    if let Some((property, _)) = statement.split_once('=') {
        let property = property.trim();
        if matches!(property, "material" | "back_material") {
            return material_names(analysis);
        }
        let choices = phongc::vocabulary::choices(property);
        if !choices.is_empty() {
            return choices
                .iter()
                .map(|c| item(c, lsp::CompletionItemKind::ENUM_MEMBER, property))
                .collect();
        }
        return Vec::new();
    }
    // `material name : ` — a parent.
    if statement.trim_start().starts_with(Kind::Material.keyword()) && statement.contains(':') {
        return material_names(analysis);
    }
    // Otherwise the properties and blocks of the enclosing block.
    let blocks = crate::index::blocks_at(&document.ast, offset);
    let Some(block) = blocks.last() else {
        return Kind::TOP_LEVEL
            .iter()
            .map(|k| item(k.keyword(), lsp::CompletionItemKind::KEYWORD, "block"))
            .collect();
    };
    let Some(kind) = block.kind() else {
        return Vec::new();
    };
    let what = kind.keyword();
    let mut items: Vec<_> = phongc::vocabulary::properties(kind)
        .iter()
        .map(|p| item(p, lsp::CompletionItemKind::PROPERTY, what))
        .collect();
    items.extend(
        phongc::vocabulary::blocks(kind)
            .iter()
            .map(|b| item(b.keyword(), lsp::CompletionItemKind::KEYWORD, what)),
    );
    items
}

fn material_names(analysis: &Analysis) -> Vec<lsp::CompletionItem> {
    analysis
        .compilation
        .partial_program()
        .materials
        .iter()
        .map(|m| {
            item(
                &m.name,
                lsp::CompletionItemKind::STRUCT,
                if m.builtin {
                    "built-in material"
                } else {
                    "material"
                },
            )
        })
        .collect()
}

fn colors_in(expr: &phongc_front::ast::Expr, out: &mut Vec<(Span, [f64; 3])>) {
    use phongc_front::ast::ExprKind;
    match &expr.kind {
        ExprKind::Call { callee, args } => {
            let values: Vec<f64> = args
                .iter()
                .filter_map(|a| match a.kind {
                    ExprKind::Number(n) => Some(n),
                    _ => None,
                })
                .collect();
            if callee.name == "rgb" && values.len() == 3 && args.len() == 3 {
                out.push((expr.span, [values[0], values[1], values[2]]));
            }
            for arg in args {
                colors_in(arg, out);
            }
        }
        ExprKind::Binary { lhs, rhs, .. } => {
            colors_in(lhs, out);
            colors_in(rhs, out);
        }
        _ => {}
    }
}

fn block_colors(block: &phongc_front::ast::Block, out: &mut Vec<(Span, [f64; 3])>) {
    for entry in &block.entries {
        match entry {
            phongc_front::ast::Entry::Property(p) => colors_in(&p.value, out),
            phongc_front::ast::Entry::Block(b) => block_colors(b, out),
        }
    }
}

/// The literal colours (`rgb(r, g, b)`) of a document, for an editor's swatches.
pub fn document_colors(document: &Document) -> Vec<lsp::ColorInformation> {
    let mut found = Vec::new();
    for block in &document.ast.blocks {
        block_colors(block, &mut found);
    }
    found
        .into_iter()
        .map(|(span, c)| lsp::ColorInformation {
            range: range(document, span),
            color: lsp::Color {
                red: c[0].clamp(0.0, 1.0) as f32,
                green: c[1].clamp(0.0, 1.0) as f32,
                blue: c[2].clamp(0.0, 1.0) as f32,
                alpha: 1.0,
            },
        })
        .collect()
}

/// How a picked colour is written.
pub fn color_presentation(color: lsp::Color) -> Vec<lsp::ColorPresentation> {
    let n = |x: f32| {
        let x = (f64::from(x) * 1000.0).round() / 1000.0;
        format!("{x}")
    };
    vec![lsp::ColorPresentation {
        label: format!(
            "rgb({}, {}, {})",
            n(color.red),
            n(color.green),
            n(color.blue)
        ),
        ..Default::default()
    }]
}
