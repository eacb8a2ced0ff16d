//! Names made for the language and for what is generated from it: any text as an
//! identifier, and names kept unique within one scope.

use std::collections::HashSet;

/// `name` as an identifier of the language: every character that is not an ASCII letter,
/// digit or `_` becomes `_`, a name that does not start with a letter or `_` gets `m_`
/// before it, and the empty name (Blender's `newmtl` alone) is `unnamed`.
pub fn identifier(name: &str) -> String {
    if name.is_empty() {
        return "unnamed".to_string();
    }
    let mut id: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !id.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        id.insert_str(0, "m_");
    }
    id
}

/// The names given out in one scope (an object's parts, a module's items), each unique:
/// the second `base` asked for is `base_2`, the third `base_3`, and a name given out so
/// is taken like any other.
#[derive(Debug, Default)]
pub struct UniqueNames {
    taken: HashSet<String>,
}

impl UniqueNames {
    /// A scope with no name taken.
    pub fn new() -> Self {
        Self::default()
    }

    /// `base`, or the first of `base_2`, `base_3`, … not yet taken; taken from now on.
    pub fn claim(&mut self, base: &str) -> String {
        let mut candidate = base.to_string();
        let mut n = 2;
        while !self.taken.insert(candidate.clone()) {
            candidate = format!("{base}_{n}");
            n += 1;
        }
        candidate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn any_text_becomes_an_identifier_the_lexer_reads_as_one() {
        for (text, id) in [
            ("Material.001", "Material_001"),
            ("2 sided", "m_2_sided"),
            ("", "unnamed"),
            ("été", "_t_"),
            ("_ok", "_ok"),
        ] {
            assert_eq!(identifier(text), id);
            let mut diagnostics = Vec::new();
            let tokens = crate::lex(0, id, &mut diagnostics);
            assert!(
                diagnostics.is_empty() && tokens.len() == 2,
                "{id}: {tokens:?}"
            );
        }
    }

    #[test]
    fn a_name_asked_for_again_gets_the_next_free_number() {
        let mut names = UniqueNames::new();
        assert_eq!(names.claim("a"), "a");
        assert_eq!(names.claim("a"), "a_2");
        assert_eq!(names.claim("a_2"), "a_2_2");
        assert_eq!(names.claim("a"), "a_3");
        assert_eq!(names.claim("b"), "b");
    }
}
