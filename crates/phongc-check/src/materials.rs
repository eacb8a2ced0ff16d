//! Material definitions and inheritance.

use crate::program::{BumpMap, Channel, Coefficient, DataMap, Material, ScalarMap};
use crate::props::Props;
use crate::value::Evaluator;
use phongc_front::BlockKind;
use phongc_front::ast::{Block, Ident};
use phongc_front::limits::MAX_INHERITANCE_DEPTH;
use phongc_front::{Code, Diagnostic, closest_match};

/// OpenGL's upper bound for the specular exponent; larger values are legal but suspicious.
pub const OPENGL_MAX_SHININESS: f64 = 128.0;

pub(crate) struct MaterialBlock<'a> {
    pub block: &'a Block,
    pub name: &'a Ident,
    pub builtin: bool,
    /// What `texture("…")` paths resolve against.
    pub dir: &'a std::path::Path,
    /// The directories no texture may lie outside, where the program is confined.
    pub root: Option<&'a crate::Confinement>,
}

/// The properties a material sets itself, before inheritance.
#[derive(Default)]
struct Own {
    emissive: Option<Coefficient>,
    ambient: Option<Coefficient>,
    diffuse: Option<Coefficient>,
    specular: Option<Coefficient>,
    shininess: Option<f64>,
    alpha: Option<f64>,
    alpha_cutoff: Option<f64>,
    normal_map: Option<DataMap>,
    bump_map: Option<BumpMap>,
    /// Set with `alpha`: its map, or none for a number.
    alpha_map: Option<Option<ScalarMap>>,
    /// Set with `shininess`: its map, or none for a number.
    shininess_map: Option<Option<ScalarMap>>,
}

/// Every material, resolved or failed, by name.
pub(crate) struct Materials {
    entries: Vec<(String, Option<Material>)>,
    by_name: std::collections::HashMap<String, usize>,
}

/// What a material reference resolves to.
pub(crate) enum Lookup<'a> {
    Found(&'a Material),
    /// Defined, but its definition has errors (already reported).
    Failed,
    Unknown,
}

impl Materials {
    pub fn lookup(&self, name: &str) -> Lookup<'_> {
        match self.by_name.get(name).map(|&i| &self.entries[i].1) {
            Some(Some(m)) => Lookup::Found(m),
            Some(None) => Lookup::Failed,
            None => Lookup::Unknown,
        }
    }

    /// Resolves a reference written in the source, reporting an unknown name.
    /// A material used where every coefficient is zero renders black: a warning (W0004)
    /// at the use, not the definition, since a base material may leave colours to its
    /// children.
    pub fn reference(&self, ident: &Ident, diagnostics: &mut Vec<Diagnostic>) -> Option<Material> {
        match self.lookup(&ident.name) {
            Lookup::Found(m) => {
                if is_black(m) {
                    diagnostics.push(
                        Diagnostic::new(
                            Code::Suspicious,
                            format!("material `{}` is black: every coefficient is zero", m.name),
                            ident.span,
                            "renders black under any light",
                        )
                        .with_help("set its `diffuse`, e.g. `diffuse = rgb(0.5, 0.5, 0.5)`"),
                    );
                }
                Some(m.clone())
            }
            Lookup::Failed => None,
            Lookup::Unknown => {
                diagnostics.push(unknown_material(ident, self.names()));
                None
            }
        }
    }

    fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|(n, _)| n.as_str())
    }

    pub fn into_resolved(self) -> Vec<Material> {
        self.entries.into_iter().filter_map(|(_, m)| m).collect()
    }
}

fn unknown_material<'a>(ident: &Ident, names: impl Iterator<Item = &'a str>) -> Diagnostic {
    Diagnostic::new(
        Code::UnknownName,
        format!("unknown material `{}`", ident.name),
        ident.span,
        "no material has this name",
    )
    .with_optional_help(closest_match(&ident.name, names).map(|s| format!("did you mean `{s}`?")))
}

pub(crate) fn resolve(
    blocks: &[MaterialBlock<'_>],
    diagnostics: &mut Vec<Diagnostic>,
) -> Materials {
    let definitions = definitions(blocks, diagnostics);
    let mut resolver = Resolver {
        index: definitions
            .iter()
            .enumerate()
            .map(|(i, (d, _))| (d.name.name.as_str(), i))
            .collect(),
        nodes: vec![Node::Pending; definitions.len()],
        definitions: &definitions,
    };
    for start in 0..definitions.len() {
        let (path, inherited) = resolver.walk_up(start, diagnostics);
        resolver.resolve_down(&path, inherited);
    }

    let entries: Vec<(String, Option<Material>)> = definitions
        .iter()
        .zip(resolver.nodes)
        .map(|((d, _), node)| {
            let material = match node {
                Node::Done { material, .. } => Some(*material),
                Node::Pending | Node::OnPath | Node::Failed => None,
            };
            (d.name.name.clone(), material)
        })
        .collect();
    let by_name = entries
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (n.clone(), i))
        .collect();
    Materials { entries, by_name }
}

/// The materials that take part, each with its own properties. A user material shadows
/// the built-in one of the same name (docs/language.md's "A tour of the language" example redefines `ruby`); two user
/// materials with one name are an error, and the second is left out.
fn definitions<'b, 'a>(
    blocks: &'b [MaterialBlock<'a>],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<(&'b MaterialBlock<'a>, Own)> {
    let user_names: std::collections::HashSet<&str> = blocks
        .iter()
        .filter(|d| !d.builtin)
        .map(|d| d.name.name.as_str())
        .collect();
    let mut seen = crate::Seen::new();
    let mut definitions = Vec::new();
    for def in blocks
        .iter()
        .filter(|d| !(d.builtin && user_names.contains(d.name.name.as_str())))
    {
        if crate::check_unique(&mut seen, def.name, BlockKind::Material, diagnostics) {
            let own = own_properties(def, diagnostics);
            definitions.push((def, own));
        }
    }
    definitions
}

/// Where the resolution of one material stands.
#[derive(Clone)]
enum Node {
    Pending,
    /// On the parent chain being walked: meeting it again is a cycle.
    OnPath,
    Done {
        material: Box<Material>,
        /// How many materials it inherits from, transitively.
        ancestors: usize,
    },
    /// Its definition or an ancestor's has errors (already reported).
    Failed,
}

/// What the top of a walked path inherits from.
enum Inherited {
    /// No parent.
    Nothing,
    /// A resolved parent, and how many ancestors the top of the path therefore has.
    Material(Box<Material>, usize),
    /// The chain failed; the path fails with it.
    Failure,
}

/// Resolves inheritance chains iteratively: their depth is bounded only by the input.
struct Resolver<'d, 'b, 'a> {
    definitions: &'d [(&'b MaterialBlock<'a>, Own)],
    index: std::collections::HashMap<&'d str, usize>,
    nodes: Vec<Node>,
}

/// Whether `m` reflects and emits nothing: it renders black whatever the light.
pub(crate) fn is_black(m: &Material) -> bool {
    [
        m.emissive.factor(),
        m.ambient.factor(),
        m.diffuse.factor(),
        m.specular.factor(),
    ]
    .iter()
    .all(|c| c.iter().all(|&x| x == 0.0))
}

impl Resolver<'_, '_, '_> {
    /// Walks from `start` up its parent chain to the first material that is already
    /// resolved or failed, or to the root, marking the way. Returns the path walked
    /// (child first) and what its topmost material inherits.
    fn walk_up(
        &mut self,
        start: usize,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> (Vec<usize>, Inherited) {
        let mut path = Vec::new();
        let mut current = start;
        loop {
            match &self.nodes[current] {
                Node::Pending => {}
                Node::OnPath => {
                    let at = path.iter().position(|&p| p == current).unwrap_or(0);
                    let all: Vec<&MaterialBlock<'_>> =
                        self.definitions.iter().map(|(d, _)| *d).collect();
                    report_cycle(&path[at..], &all, diagnostics);
                    return (path, Inherited::Failure);
                }
                Node::Done {
                    material,
                    ancestors,
                } => {
                    return (path, Inherited::Material(material.clone(), ancestors + 1));
                }
                Node::Failed => return (path, Inherited::Failure),
            }
            let parent = &self.definitions[current].0.block.parent;
            if path.len() + self.parent_ancestors(current) >= MAX_INHERITANCE_DEPTH {
                if let Some(parent) = parent {
                    diagnostics.push(too_deep(parent));
                }
                // Reported once: later walks through this material fail silently.
                self.nodes[current] = Node::Failed;
                return (path, Inherited::Failure);
            }
            self.nodes[current] = Node::OnPath;
            path.push(current);
            let Some(parent) = parent else {
                return (path, Inherited::Nothing);
            };
            match self.index.get(parent.name.as_str()) {
                Some(&p) => current = p,
                None => {
                    let names = self.definitions.iter().map(|(d, _)| d.name.name.as_str());
                    diagnostics.push(unknown_material(parent, names));
                    return (path, Inherited::Failure);
                }
            }
        }
    }

    /// How many materials `i`'s parent already inherits from, if it is resolved.
    fn parent_ancestors(&self, i: usize) -> usize {
        let parent = self.definitions[i].0.block.parent.as_ref();
        match parent.and_then(|p| self.index.get(p.name.as_str())) {
            Some(&p) => match &self.nodes[p] {
                Node::Done { ancestors, .. } => ancestors + 1,
                Node::Pending | Node::OnPath | Node::Failed => 0,
            },
            None => 0,
        }
    }

    /// Resolves `path` from its top down, each material on its parent.
    fn resolve_down(&mut self, path: &[usize], inherited: Inherited) {
        let (mut parent, mut ancestors) = match inherited {
            Inherited::Nothing => (None, 0),
            Inherited::Material(material, ancestors) => (Some(material), ancestors),
            Inherited::Failure => {
                for &i in path {
                    self.nodes[i] = Node::Failed;
                }
                return;
            }
        };
        for &i in path.iter().rev() {
            let (def, own) = &self.definitions[i];
            let material = Box::new(apply(def, own, parent.as_deref()));

            self.nodes[i] = Node::Done {
                material: material.clone(),
                ancestors,
            };
            parent = Some(material);
            ancestors += 1;
        }
    }
}

fn too_deep(parent: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::LimitExceeded,
        format!("inheritance deeper than {MAX_INHERITANCE_DEPTH} materials"),
        parent.span,
        "one level too many",
    )
    .with_help("flatten the chain: a material may repeat its ancestors' properties")
}

fn report_cycle(cycle: &[usize], defs: &[&MaterialBlock<'_>], diagnostics: &mut Vec<Diagnostic>) {
    let names: Vec<&str> = cycle.iter().map(|&i| defs[i].name.name.as_str()).collect();
    let closing = defs[cycle[cycle.len() - 1]];
    let Some(parent) = &closing.block.parent else {
        return;
    };
    let mut d = Diagnostic::new(
        Code::InheritanceCycle,
        format!(
            "materials inherit from each other in a cycle: {} → {}",
            names.join(" → "),
            names[0]
        ),
        parent.span,
        "this closes the cycle",
    );
    for &i in &cycle[..cycle.len() - 1] {
        if let Some(p) = &defs[i].block.parent {
            d = d.with_label(
                p.span,
                format!("`{}` inherits from here", defs[i].name.name),
            );
        }
    }
    diagnostics.push(d.with_help("remove one of the `: parent` clauses"));
}

fn own_properties(def: &MaterialBlock<'_>, diagnostics: &mut Vec<Diagnostic>) -> Own {
    let props = Props::collect(def.block, BlockKind::Material, diagnostics);
    let mut eval = Evaluator {
        diagnostics,
        dir: (!def.builtin).then_some(def.dir),
        root: def.root,
    };
    let mut own = Own {
        emissive: props.get("emissive").and_then(|e| eval.coefficient(e)),
        ambient: props.get("ambient").and_then(|e| eval.coefficient(e)),
        diffuse: props.get("diffuse").and_then(|e| eval.coefficient(e)),
        specular: props.get("specular").and_then(|e| eval.coefficient(e)),
        shininess: None,
        alpha: None,
        alpha_cutoff: None,
        normal_map: props.get("normal").and_then(|e| eval.normal_map(e)),
        shininess_map: None,
        bump_map: props.get("bump").and_then(|e| eval.bump_map(e)),
        alpha_map: None,
    };
    if let (Some(_), Some(_), Some(bump)) = (&own.normal_map, &own.bump_map, props.get("bump")) {
        eval.diagnostics.push(
            Diagnostic::new(
                Code::NoEffect,
                "`bump` has no effect: the material's normal map gives the normal",
                bump.span,
                "not applied",
            )
            .with_help("remove `bump`, or `normal` to draw the height map"),
        );
    }
    if let Some(expr) = props.get("alpha")
        && let Some((a, map)) = eval.number_or_scalar_map(expr, Channel::Alpha)
    {
        if (0.0..=1.0).contains(&a) {
            own.alpha = Some(a);
            own.alpha_map = Some(map);
        } else {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::OutOfRange,
                    format!("alpha must be in [0, 1], found {a}"),
                    expr.span,
                    "out of range",
                )
                .with_help("1 is opaque, 0 invisible; e.g. alpha = 0.5"),
            );
        }
    }
    if let Some(expr) = props.get("alpha_cutoff")
        && let Some(c) = eval.number(expr)
    {
        if (0.0..=1.0).contains(&c) {
            own.alpha_cutoff = Some(c);
        } else {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::OutOfRange,
                    format!("alpha_cutoff must be in [0, 1], found {c}"),
                    expr.span,
                    "out of range",
                )
                .with_help(
                    "fragments with alpha below it are discarded; 0.5 is the usual cut-out, e.g. alpha_cutoff = 0.5",
                ),
            );
        }
    }
    if let Some(expr) = props.get("shininess")
        && let Some((n, map)) = eval.number_or_scalar_map(expr, Channel::Red)
    {
        own.shininess_map = Some(map);
        if n < 0.0 {
            eval.diagnostics.push(
                Diagnostic::new(
                    Code::OutOfRange,
                    format!("shininess must be ≥ 0, found {n}"),
                    expr.span,
                    "negative exponent",
                )
                .with_help("the specular exponent is between 0 (matte) and 128 (mirror-like)"),
            );
        } else {
            if n > OPENGL_MAX_SHININESS {
                eval.diagnostics.push(shininess_warning(n, expr.span));
            }
            own.shininess = Some(n);
        }
    }
    own
}

fn shininess_warning(n: f64, span: phongc_front::Span) -> Diagnostic {
    let d = Diagnostic::new(
        Code::ShininessAboveRange,
        format!("shininess {n} is above OpenGL's 0..128"),
        span,
        "unusually sharp highlight",
    );
    // The lecture's table has factors that are 100× too large (25 for 0.25): suggest that.
    let hundredth = n / 100.0;
    if hundredth <= OPENGL_MAX_SHININESS {
        d.with_help(format!(
            "did you mean {} × 128 = {}?",
            hundredth / OPENGL_MAX_SHININESS,
            hundredth
        ))
    } else {
        d.with_help("exponents above 128 are allowed but give a near-mirror highlight")
    }
}

fn apply(def: &MaterialBlock<'_>, own: &Own, base: Option<&Material>) -> Material {
    let black = [0.0; 3];
    Material {
        name: def.name.name.clone(),
        builtin: def.builtin,
        emissive: own
            .emissive
            .clone()
            .or(base.map(|b| b.emissive.clone()))
            .unwrap_or(Coefficient::Constant(black)),
        ambient: own
            .ambient
            .clone()
            .or(base.map(|b| b.ambient.clone()))
            .unwrap_or(Coefficient::Constant(black)),
        diffuse: own
            .diffuse
            .clone()
            .or(base.map(|b| b.diffuse.clone()))
            .unwrap_or(Coefficient::Constant(black)),
        specular: own
            .specular
            .clone()
            .or(base.map(|b| b.specular.clone()))
            .unwrap_or(Coefficient::Constant(black)),
        shininess: own.shininess.or(base.map(|b| b.shininess)).unwrap_or(0.0),
        alpha: own.alpha.or(base.map(|b| b.alpha)).unwrap_or(1.0),
        alpha_cutoff: own.alpha_cutoff.or(base.and_then(|b| b.alpha_cutoff)),
        normal_map: own
            .normal_map
            .clone()
            .or(base.and_then(|b| b.normal_map.clone())),
        shininess_map: own
            .shininess_map
            .clone()
            .unwrap_or(base.and_then(|b| b.shininess_map.clone())),
        bump_map: own
            .bump_map
            .clone()
            .or(base.and_then(|b| b.bump_map.clone())),
        alpha_map: own
            .alpha_map
            .clone()
            .unwrap_or(base.and_then(|b| b.alpha_map.clone())),
    }
}
