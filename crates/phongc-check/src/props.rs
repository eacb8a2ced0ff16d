//! Gathering a block's properties by name, with the checks every block shares.

use phongc_front::ast::{Block, Entry, Expr, Property};
use phongc_front::{BlockKind, Code, Diagnostic, closest_match};

/// A block's properties and nested blocks, unknown and duplicate ones already reported.
pub(crate) struct Props<'a> {
    properties: Vec<&'a Property>,
    /// Nested blocks whose keyword is allowed, in source order.
    pub blocks: Vec<&'a Block>,
}

impl<'a> Props<'a> {
    /// Collects the entries of `block`, of `kind`, reporting names that kind does not
    /// take and nested blocks it may not hold.
    pub fn collect(block: &'a Block, kind: BlockKind, diagnostics: &mut Vec<Diagnostic>) -> Self {
        let what = kind.keyword();
        let allowed = crate::vocabulary::properties(kind);
        let allowed_blocks: Vec<&str> = crate::vocabulary::blocks(kind)
            .iter()
            .map(|k| k.keyword())
            .collect();
        let mut properties: Vec<&Property> = Vec::new();
        let mut seen: std::collections::HashMap<&str, &Property> = std::collections::HashMap::new();
        let mut blocks = Vec::new();
        for entry in &block.entries {
            match entry {
                Entry::Property(p) => {
                    if !allowed.contains(&p.name.name.as_str()) {
                        let help = closest_match(&p.name.name, allowed.iter().copied())
                            .map(|s| format!("did you mean `{s}`?"))
                            .unwrap_or_else(|| {
                                format!("{what} properties are: {}", allowed.join(", "))
                            });
                        diagnostics.push(
                            Diagnostic::new(
                                Code::UnknownProperty,
                                format!("unknown {what} property `{}`", p.name.name),
                                p.name.span,
                                "unknown property",
                            )
                            .with_help(help),
                        );
                    } else if let Some(first) = seen.get(p.name.name.as_str()) {
                        diagnostics.push(
                            Diagnostic::new(
                                Code::DuplicateProperty,
                                format!("property `{}` is set twice", p.name.name),
                                p.name.span,
                                "set again here",
                            )
                            .with_label(first.name.span, "first set here"),
                        );
                    } else {
                        seen.insert(p.name.name.as_str(), p);
                        properties.push(p);
                    }
                }
                Entry::Block(b) => {
                    if b.kind()
                        .is_some_and(|k| crate::vocabulary::blocks(kind).contains(&k))
                    {
                        blocks.push(&**b);
                    } else {
                        let help = closest_match(&b.keyword.name, allowed_blocks.iter().copied())
                            .map(|s| format!("did you mean `{s}`?"))
                            .unwrap_or_else(|| {
                                if allowed_blocks.is_empty() {
                                    format!("a {what} holds no nested blocks")
                                } else {
                                    format!("a {what} may hold: {}", allowed_blocks.join(", "))
                                }
                            });
                        diagnostics.push(
                            Diagnostic::new(
                                Code::UnknownBlock,
                                format!("unexpected `{}` block in a {what}", b.keyword.name),
                                b.keyword.span,
                                "not allowed here",
                            )
                            .with_help(help),
                        );
                    }
                }
            }
        }
        Props { properties, blocks }
    }

    /// The value of property `name`, if set.
    pub fn get(&self, name: &str) -> Option<&'a Expr> {
        self.property(name).map(|p| &p.value)
    }

    /// Property `name`, if set.
    pub fn property(&self, name: &str) -> Option<&'a Property> {
        self.properties
            .iter()
            .copied()
            .find(|p| p.name.name == name)
    }
}
