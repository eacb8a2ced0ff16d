//! Material definitions and inheritance.

use crate::program::{Coefficient, Material, Rgb};
use crate::props::Props;
use crate::value::Evaluator;
use phongc_front::ast::{Block, Ident};
use phongc_front::limits::MAX_INHERITANCE_DEPTH;
use phongc_front::{Code, Diagnostic, closest_match};

/// OpenGL's upper bound for the specular exponent; larger values are legal but suspicious.
pub const OPENGL_MAX_SHININESS: f64 = 128.0;

const PROPERTIES: &[&str] = &["emissive", "ambient", "diffuse", "specular", "shininess"];

pub(crate) struct MaterialBlock<'a> {
    pub block: &'a Block,
    pub name: &'a Ident,
    pub builtin: bool,
    /// What `texture("…")` paths resolve against.
    pub dir: &'a std::path::Path,
}

/// The properties a material sets itself, before inheritance.
#[derive(Default)]
struct Own {
    emissive: Option<Rgb>,
    ambient: Option<Coefficient>,
    diffuse: Option<Coefficient>,
    specular: Option<Rgb>,
    shininess: Option<f64>,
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
    pub fn reference(&self, ident: &Ident, diagnostics: &mut Vec<Diagnostic>) -> Option<Material> {
        match self.lookup(&ident.name) {
            Lookup::Found(m) => Some(m.clone()),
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
    // A user material shadows the built-in one of the same name (SPEC §3's example
    // redefines `ruby`); two user materials with one name are an error.
    let user_names: std::collections::HashSet<&str> = blocks
        .iter()
        .filter(|d| !d.builtin)
        .map(|d| d.name.name.as_str())
        .collect();
    let mut seen = crate::Seen::new();
    let mut defs = Vec::new();
    for def in blocks
        .iter()
        .filter(|d| !(d.builtin && user_names.contains(d.name.name.as_str())))
    {
        if crate::check_unique(&mut seen, def.name, "material", diagnostics) {
            let own = own_properties(def, diagnostics);
            defs.push((def, own));
        }
    }
    let index: std::collections::HashMap<&str, usize> = defs
        .iter()
        .enumerate()
        .map(|(i, (d, _))| (d.name.name.as_str(), i))
        .collect();

    #[derive(Clone, Copy, PartialEq)]
    enum State {
        Pending,
        OnPath,
        Done,
        Failed,
    }
    let mut state = vec![State::Pending; defs.len()];
    let mut resolved: Vec<Option<Material>> = vec![None; defs.len()];
    // How many ancestors each resolved material has.
    let mut depth = vec![0usize; defs.len()];
    for start in 0..defs.len() {
        // Walk up the parent chain iteratively: inheritance depth is bounded only by input.
        let mut path = Vec::new();
        let mut current = Some(start);
        let mut failed = false;
        while let Some(i) = current {
            match state[i] {
                State::Pending => {}
                State::OnPath => {
                    let at = path.iter().position(|&p| p == i).unwrap_or(0);
                    let all: Vec<&MaterialBlock<'_>> = defs.iter().map(|(d, _)| *d).collect();
                    report_cycle(&path[at..], &all, diagnostics);
                    failed = true;
                    break;
                }
                State::Done | State::Failed => {
                    failed = state[i] == State::Failed;
                    break;
                }
            }
            let ancestors = |i: usize| match &defs[i].0.block.parent {
                Some(parent) => index.get(parent.name.as_str()).map_or(0, |&p| {
                    if state[p] == State::Done {
                        depth[p] + 1
                    } else {
                        0
                    }
                }),
                None => 0,
            };
            if path.len() + ancestors(i) >= MAX_INHERITANCE_DEPTH {
                if let Some(parent) = &defs[i].0.block.parent {
                    diagnostics.push(
                        Diagnostic::new(
                            Code::LimitExceeded,
                            format!("inheritance deeper than {MAX_INHERITANCE_DEPTH} materials"),
                            parent.span,
                            "one level too many",
                        )
                        .with_help(
                            "flatten the chain: a material may repeat its ancestors' properties",
                        ),
                    );
                }
                // Reported once: later walks through this material fail silently.
                state[i] = State::Failed;
                failed = true;
                break;
            }
            state[i] = State::OnPath;
            path.push(i);
            current = match &defs[i].0.block.parent {
                None => None,
                Some(parent) => match index.get(parent.name.as_str()) {
                    Some(&p) => Some(p),
                    None => {
                        diagnostics.push(unknown_material(
                            parent,
                            defs.iter().map(|(d, _)| d.name.name.as_str()),
                        ));
                        failed = true;
                        None
                    }
                },
            };
        }
        let mut base = match current {
            Some(i) if !failed => resolved[i].clone(),
            _ => None,
        };
        let mut base_depth = match current {
            Some(i) if !failed => depth[i] + 1,
            _ => 0,
        };
        for &i in path.iter().rev() {
            if failed {
                state[i] = State::Failed;
                continue;
            }
            let (def, own) = &defs[i];
            let material = apply(def, own, base.as_ref());
            base = Some(material.clone());
            resolved[i] = Some(material);
            depth[i] = base_depth;
            base_depth += 1;
            state[i] = State::Done;
        }
    }
    let entries: Vec<(String, Option<Material>)> = defs
        .iter()
        .zip(resolved)
        .map(|((d, _), m)| (d.name.name.clone(), m))
        .collect();
    let by_name = entries
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (n.clone(), i))
        .collect();
    Materials { entries, by_name }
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
    let props = Props::collect(def.block, "material", PROPERTIES, &[], diagnostics);
    let mut eval = Evaluator {
        diagnostics,
        dir: (!def.builtin).then_some(def.dir),
    };
    let mut own = Own {
        emissive: props.get("emissive").and_then(|e| eval.color(e)),
        ambient: props.get("ambient").and_then(|e| eval.coefficient(e)),
        diffuse: props.get("diffuse").and_then(|e| eval.coefficient(e)),
        specular: props.get("specular").and_then(|e| eval.color(e)),
        shininess: None,
    };
    if let Some(expr) = props.get("shininess")
        && let Some(n) = eval.number(expr)
    {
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
        emissive: own.emissive.or(base.map(|b| b.emissive)).unwrap_or(black),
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
        specular: own.specular.or(base.map(|b| b.specular)).unwrap_or(black),
        shininess: own.shininess.or(base.map(|b| b.shininess)).unwrap_or(0.0),
    }
}
