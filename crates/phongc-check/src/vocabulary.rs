//! The language's vocabulary, for editors (`phongc lsp`'s completion): the properties and
//! nested blocks each kind of block takes, and the names an enumerated property accepts.
//! It is read from the lists the checker itself checks against, so the two cannot drift.

/// The properties a block of kind `block` (`material`, `shader`, `scene`, `camera`,
/// `light`, `object`) takes.
pub fn properties(block: &str) -> &'static [&'static str] {
    match block {
        "material" => crate::materials::PROPERTIES,
        "shader" => crate::shaders::PROPERTIES,
        "scene" => crate::scenes::SCENE_PROPERTIES,
        "camera" => crate::scenes::CAMERA_PROPERTIES,
        "light" => crate::lights::PROPERTIES,
        "object" => crate::scenes::OBJECT_PROPERTIES,
        _ => &[],
    }
}

/// The blocks a block of kind `block` may hold.
pub fn blocks(block: &str) -> &'static [&'static str] {
    match block {
        "scene" => crate::scenes::SCENE_BLOCKS,
        _ => &[],
    }
}

/// The names `property` accepts as its value, where it takes one of a list.
pub fn choices(property: &str) -> Vec<&'static str> {
    fn names<T>(list: &'static [(&'static str, T)]) -> Vec<&'static str> {
        list.iter().map(|(name, _)| *name).collect()
    }
    match property {
        "model" => names(crate::scenes::OBJECT_MODELS),
        "specular" => names(crate::shaders::SPECULAR_FORMS),
        "power" => names(crate::shaders::POWER_FORMS),
        "viewer" => names(crate::shaders::VIEWERS),
        "light_colors" => names(crate::shaders::LIGHT_COLOR_FORMS),
        "two_sided" | "separate_specular" => names(crate::sides::BOOLEANS),
        "lights" => {
            let mut kinds = names(crate::shaders::LIGHT_KINDS);
            kinds.push("dynamic");
            kinds
        }
        _ => Vec::new(),
    }
}

/// How the language writes `model`.
pub fn model_name(model: crate::program::Model) -> &'static str {
    crate::shaders::MODELS
        .iter()
        .find(|(_, m)| *m == model)
        .map_or("?", |(name, _)| name)
}

/// How the language writes `form`.
pub fn specular_name(form: crate::program::SpecularForm) -> &'static str {
    crate::shaders::SPECULAR_FORMS
        .iter()
        .find(|(_, f)| *f == form)
        .map_or("?", |(name, _)| name)
}

/// How the language writes `form`.
pub fn power_name(form: crate::program::PowerForm) -> &'static str {
    crate::shaders::POWER_FORMS
        .iter()
        .find(|(_, f)| *f == form)
        .map_or("?", |(name, _)| name)
}

/// How the language writes `viewer`.
pub fn viewer_name(viewer: crate::program::Viewer) -> &'static str {
    crate::shaders::VIEWERS
        .iter()
        .find(|(_, v)| *v == viewer)
        .map_or("?", |(name, _)| name)
}

/// How the language writes `kind`.
pub fn light_kind_name(kind: crate::program::LightKind) -> &'static str {
    crate::shaders::LIGHT_KINDS
        .iter()
        .find(|(_, k)| *k == kind)
        .map_or("?", |(name, _)| name)
}
