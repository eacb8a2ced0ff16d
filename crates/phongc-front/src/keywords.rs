//! The block keywords of the language, written once: the parser, the checker, the
//! language server and the page's server all name blocks through [`BlockKind`].

use crate::ast::Block;

/// The kinds of block the language has (`keyword [name] [: parent] { … }`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BlockKind {
    /// `material`: coefficients, at the top level.
    Material,
    /// `shader`: a model, its lights and a material, at the top level.
    Shader,
    /// `scene`: a camera, lights and objects, at the top level.
    Scene,
    /// `camera`, inside a scene.
    Camera,
    /// `light`, inside a scene.
    Light,
    /// `object`, inside a scene.
    Object,
}

impl BlockKind {
    /// Every kind, the top-level ones first.
    pub const ALL: [BlockKind; 6] = [
        BlockKind::Material,
        BlockKind::Shader,
        BlockKind::Scene,
        BlockKind::Camera,
        BlockKind::Light,
        BlockKind::Object,
    ];

    /// The kinds a file is made of; none of them nests inside another block.
    pub const TOP_LEVEL: [BlockKind; 3] =
        [BlockKind::Material, BlockKind::Shader, BlockKind::Scene];

    /// The kinds a scene holds.
    pub const IN_SCENE: [BlockKind; 3] = [BlockKind::Camera, BlockKind::Light, BlockKind::Object];

    /// The keyword as written.
    pub fn keyword(self) -> &'static str {
        match self {
            BlockKind::Material => "material",
            BlockKind::Shader => "shader",
            BlockKind::Scene => "scene",
            BlockKind::Camera => "camera",
            BlockKind::Light => "light",
            BlockKind::Object => "object",
        }
    }

    /// The kind a keyword names, if it names one.
    pub fn from_keyword(word: &str) -> Option<BlockKind> {
        BlockKind::ALL.into_iter().find(|k| k.keyword() == word)
    }

    /// Whether blocks of this kind stand at the top level of a file.
    pub fn is_top_level(self) -> bool {
        BlockKind::TOP_LEVEL.contains(&self)
    }
}

impl Block {
    /// The kind its keyword names; `None` for a keyword the language does not have.
    pub fn kind(&self) -> Option<BlockKind> {
        BlockKind::from_keyword(&self.keyword.name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_keyword_names_its_kind_and_no_other() {
        for kind in BlockKind::ALL {
            assert_eq!(BlockKind::from_keyword(kind.keyword()), Some(kind));
        }
        assert_eq!(BlockKind::from_keyword("materail"), None);
        assert_eq!(BlockKind::from_keyword("Material"), None);
        assert!(BlockKind::TOP_LEVEL.iter().all(|k| k.is_top_level()));
        assert!(BlockKind::IN_SCENE.iter().all(|k| !k.is_top_level()));
    }
}
