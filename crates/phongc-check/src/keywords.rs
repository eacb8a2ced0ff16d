//! The keyword of every enumerated value of the language, written once: the checker
//! matches them, the editor's completion offers them and every writer of `.phong` text
//! spells values with them.

use crate::program::{LightColorForm, LightKind, Model, Output, PowerForm, SpecularForm, Viewer};

/// `lights = dynamic`: the lights read at run time.
pub(crate) const DYNAMIC: &str = "dynamic";

/// A value the language writes as one keyword: `model = blinn`, `power = schlick`.
pub trait Keyword: Copy + PartialEq + 'static {
    /// Every value, in the order docs/language.md lists them.
    const ALL: &'static [Self];

    /// The keyword as written.
    fn keyword(self) -> &'static str;

    /// The value a keyword names, if it names one.
    fn from_keyword(word: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.keyword() == word)
    }

    /// Every value with its keyword, as the checker matches them.
    fn table() -> Vec<(&'static str, Self)> {
        Self::ALL.iter().map(|v| (v.keyword(), *v)).collect()
    }
}

impl Keyword for Model {
    const ALL: &'static [Self] = &[
        Model::Flat,
        Model::Gouraud,
        Model::Phong,
        Model::Blinn,
        Model::Unlit,
    ];
    fn keyword(self) -> &'static str {
        match self {
            Model::Flat => "flat",
            Model::Gouraud => "gouraud",
            Model::Phong => "phong",
            Model::Blinn => "blinn",
            Model::Unlit => "unlit",
        }
    }
}

/// An object's `model`: a model, or `auto` (`None`: chosen by measurement).
impl Keyword for Option<Model> {
    const ALL: &'static [Self] = &[
        Some(Model::Flat),
        Some(Model::Gouraud),
        Some(Model::Phong),
        Some(Model::Blinn),
        Some(Model::Unlit),
        None,
    ];
    fn keyword(self) -> &'static str {
        self.map_or("auto", Model::keyword)
    }
}

impl Keyword for SpecularForm {
    const ALL: &'static [Self] = &[SpecularForm::Reflect, SpecularForm::Halfway];
    fn keyword(self) -> &'static str {
        match self {
            SpecularForm::Reflect => "reflect",
            SpecularForm::Halfway => "halfway",
        }
    }
}

impl Keyword for PowerForm {
    const ALL: &'static [Self] = &[PowerForm::Exact, PowerForm::Squaring, PowerForm::Schlick];
    fn keyword(self) -> &'static str {
        match self {
            PowerForm::Exact => "exact",
            PowerForm::Squaring => "squaring",
            PowerForm::Schlick => "schlick",
        }
    }
}

impl Keyword for Viewer {
    const ALL: &'static [Self] = &[Viewer::Local, Viewer::Infinite];
    fn keyword(self) -> &'static str {
        match self {
            Viewer::Local => "local",
            Viewer::Infinite => "infinite",
        }
    }
}

impl Keyword for LightColorForm {
    const ALL: &'static [Self] = &[LightColorForm::Single, LightColorForm::Separate];
    fn keyword(self) -> &'static str {
        match self {
            LightColorForm::Single => "single",
            LightColorForm::Separate => "separate",
        }
    }
}

impl Keyword for Output {
    const ALL: &'static [Self] = &[Output::Linear, Output::Srgb];
    fn keyword(self) -> &'static str {
        match self {
            Output::Linear => "linear",
            Output::Srgb => "srgb",
        }
    }
}

impl Keyword for LightKind {
    const ALL: &'static [Self] = &[
        LightKind::Directional,
        LightKind::POINT,
        LightKind::SPOT,
        LightKind::Point { windowed: true },
        LightKind::Spot { windowed: true },
    ];
    fn keyword(self) -> &'static str {
        match self {
            LightKind::Directional => "directional",
            LightKind::Point { windowed: false } => "point",
            LightKind::Spot { windowed: false } => "spot",
            LightKind::Point { windowed: true } => "windowed_point",
            LightKind::Spot { windowed: true } => "windowed_spot",
        }
    }
}

/// `two_sided = true`, `separate_specular = false`.
impl Keyword for bool {
    const ALL: &'static [Self] = &[true, false];
    fn keyword(self) -> &'static str {
        if self { "true" } else { "false" }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trips<T: Keyword + std::fmt::Debug>() {
        for v in T::ALL {
            assert_eq!(T::from_keyword(v.keyword()), Some(*v), "{v:?}");
        }
        let mut words: Vec<_> = T::ALL.iter().map(|v| v.keyword()).collect();
        words.sort_unstable();
        words.dedup();
        assert_eq!(words.len(), T::ALL.len(), "one keyword per value");
    }

    #[test]
    fn every_keyword_names_one_value_and_back() {
        round_trips::<Model>();
        round_trips::<Option<Model>>();
        round_trips::<SpecularForm>();
        round_trips::<PowerForm>();
        round_trips::<Viewer>();
        round_trips::<LightColorForm>();
        round_trips::<Output>();
        round_trips::<LightKind>();
        round_trips::<bool>();
        assert_eq!(Model::from_keyword("blin"), None);
    }
}
