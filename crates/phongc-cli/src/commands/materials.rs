use super::Outcome;
use crate::cli::MaterialsArgs;
use phongc::program::{Coefficient, Material};
use std::fmt::Write;

fn rgb(c: [f64; 3]) -> String {
    format!("{:.6} {:.6} {:.6}", c[0], c[1], c[2])
}

fn coefficient(c: &Coefficient) -> String {
    match c {
        Coefficient::Constant(v) => rgb(*v),
        Coefficient::VertexColor(v) => format!("vertex_color * {}", rgb(*v)),
        Coefficient::Texture { path, scale, .. } => {
            format!("texture({:?}) * {}", path.display(), rgb(*scale))
        }
    }
}

fn json(materials: &[&Material]) -> String {
    let coefficient = |c: &Coefficient| match c {
        Coefficient::Constant(v) => serde_json::json!(v),
        Coefficient::VertexColor(v) => serde_json::json!({ "vertex_color_times": v }),
        Coefficient::Texture { path, scale, .. } => {
            serde_json::json!({ "texture": path.display().to_string(), "times": scale })
        }
    };
    let list: Vec<serde_json::Value> = materials
        .iter()
        .map(|m| {
            serde_json::json!({
                "name": m.name,
                "emissive": coefficient(&m.emissive),
                "ambient": coefficient(&m.ambient),
                "diffuse": coefficient(&m.diffuse),
                "specular": coefficient(&m.specular),
                "shininess": m.shininess,
            })
        })
        .collect();
    serde_json::to_string_pretty(&list).unwrap_or_default() + "\n"
}

fn table(materials: &[&Material]) -> String {
    let mut out = format!(
        "{:<15} {:<26} {:<26} {:<26} {:<26} {:>9}\n",
        "name", "emissive", "ambient", "diffuse", "specular", "shininess"
    );
    for m in materials {
        let _ = writeln!(
            out,
            "{:<15} {:<26} {:<26} {:<26} {:<26} {:>9.4}",
            m.name,
            coefficient(&m.emissive),
            coefficient(&m.ambient),
            coefficient(&m.diffuse),
            coefficient(&m.specular),
            m.shininess
        );
    }
    out
}

pub fn run(args: MaterialsArgs) -> Result<Outcome, crate::error::CliError> {
    let compilation = phongc::compile(Vec::new());
    let Some(program) = compilation.program() else {
        crate::report::diagnostics(&compilation);
        return Ok(Outcome::ProgramErrors);
    };
    let materials: Vec<&Material> = program.materials.iter().filter(|m| m.builtin).collect();
    let text = if args.json {
        json(&materials)
    } else {
        table(&materials)
    };
    crate::report::stdout(&text);
    Ok(Outcome::Success)
}
