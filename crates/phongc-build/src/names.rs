//! What the generated code calls each shader, decided once for the modules, the
//! `Shader` enum and the scenes that name them.

use phongc::CompiledShader;

/// `snake_case` words as `UpperCamelCase` (`position_normal` → `PositionNormal`).
pub(crate) fn upper_camel(snake: &str) -> String {
    snake
        .split('_')
        .filter(|w| !w.is_empty())
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|first| first.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// What the generated code calls each shader: its module (`demo.ball` → `demo_ball`, a
/// second `demo_ball` is `demo_ball_2`, and `blocks` is taken by the shared structs) and
/// its variant of the `Shader` enum (`DemoBall`), each unique in the file.
pub(crate) fn shader_names(shaders: &[CompiledShader]) -> Vec<(String, String)> {
    let mut modules = phongc::UniqueNames::new();
    modules.claim("blocks");
    let mut variants = phongc::UniqueNames::new();
    shaders
        .iter()
        .map(|s| {
            let module = modules.claim(&s.name().replace('.', "_"));
            let camel = upper_camel(&module);
            // A name that starts with a digit after its first `_` (`m_2`) stays a Rust name.
            let camel = if camel.starts_with(|c: char| c.is_ascii_digit()) || camel.is_empty() {
                format!("S{camel}")
            } else {
                camel
            };
            let variant = variants.claim(&camel);
            (module, variant)
        })
        .collect()
}
