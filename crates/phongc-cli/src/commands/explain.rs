//! `phongc explain`: one pixel's equation, from the CPU reference's own evaluation
//! (docs/language.md, "Why is this pixel this colour?"), beside the GPU's value.

use super::{Outcome, compile_scene_file};
use crate::cli::ExplainArgs;
use crate::error::CliError;
use phongc_gpu::{Gpu, Rgba8};
use phongc_reference::lighting::{Evaluation, Skipped};
use phongc_reference::{Evaluated, Probe};
use phongc_render::ProbedLights;
use std::fmt::Write;

/// The GPU's value at the probed pixel.
struct GpuPixel {
    adapter: String,
    levels: [u8; 3],
    /// The largest difference from the reference's levels, per channel.
    difference: u8,
}

pub fn run(args: ExplainArgs) -> Result<Outcome, CliError> {
    let Some(compilation) = compile_scene_file(&args.scene)? else {
        return Ok(Outcome::ProgramErrors);
    };
    let scene = phongc_render::find_scene(&compilation, args.scene.scene.as_deref())?;
    let (width, height) = (args.scene.size.width, args.scene.size.height);
    let [x, y] = args.pixel;
    let probe = phongc_reference::probe(scene, (width, height), (x, y))?;
    let lights = phongc_render::probed_lights(scene, &probe);
    let gpu = if args.no_gpu {
        None
    } else {
        let gpu = Gpu::new().map_err(phongc_render::RenderError::from)?;
        let image = phongc_render::render_gpu::<Rgba8>(&gpu, scene, width, height)?.image;
        let at = 4 * (y as usize * width as usize + x as usize);
        let levels = [image[at], image[at + 1], image[at + 2]];
        let difference = (0..3)
            .map(|i| levels[i].abs_diff(probe.levels[i]))
            .max()
            .unwrap_or(0);
        Some(GpuPixel {
            adapter: gpu.adapter,
            levels,
            difference,
        })
    };
    let text = if args.json {
        let gpu = gpu.as_ref().map(|g| {
            serde_json::json!({ "adapter": g.adapter, "levels": g.levels, "difference": g.difference })
        });
        let record = serde_json::json!({
            "scene": scene.name, "probe": probe, "lights": lights, "gpu": gpu
        });
        serde_json::to_string_pretty(&record).unwrap_or_default() + "\n"
    } else {
        describe(scene, &probe, lights.as_ref(), gpu.as_ref())
    };
    crate::report::stdout(&text);
    Ok(Outcome::Success)
}

/// Where and how a texture was sampled, and what it gave.
fn sampled(uv: [f64; 2], (lod, level): (f64, f64), value: [f64; 3]) -> String {
    format!(
        "at uv ({:.4}, {:.4}), level of detail {lod:.3} (level {level:.3}): {}",
        uv[0],
        uv[1],
        v3(value)
    )
}

fn v3(v: [f64; 3]) -> String {
    format!("({:.4}, {:.4}, {:.4})", v[0], v[1], v[2])
}

/// The probe as a person reads it: the surface, then the equation with its numbers.
fn describe(
    scene: &phongc::program::Scene,
    probe: &Probe,
    lights: Option<&ProbedLights>,
    gpu: Option<&GpuPixel>,
) -> String {
    let mut out = String::new();
    let [x, y] = probe.pixel;
    let [width, height] = probe.size;
    let _ = writeln!(
        out,
        "scene `{}` at {width}x{height}, pixel ({x}, {y})",
        scene.name
    );
    match &probe.surface {
        None => {
            let _ = writeln!(out, "background: {}", v3(probe.color));
        }
        Some(s) => {
            let _ = writeln!(
                out,
                "object `{}`, triangle {} (vertices {} {} {}), {}, {} face",
                s.object,
                s.triangle,
                s.vertices[0],
                s.vertices[1],
                s.vertices[2],
                s.model,
                if s.back_face { "back" } else { "front" }
            );
            let _ = writeln!(
                out,
                "weights {}  P {}  normal {}  uv ({:.4}, {:.4})",
                v3(s.weights),
                v3(s.position),
                v3(s.normal),
                s.uv[0],
                s.uv[1]
            );
            evaluated(&mut out, scene, &s.evaluated);
            if let Some(lights) = lights {
                list(&mut out, scene, lights);
            }
        }
    }
    for layer in &probe.layers {
        let _ = writeln!(
            out,
            "\nblended over it: object `{}`, triangle {}, {} face, alpha {:.4}",
            layer.object,
            layer.triangle,
            if layer.back_face { "back" } else { "front" },
            layer.alpha
        );
        evaluated(&mut out, scene, &layer.evaluated);
        let _ = writeln!(
            out,
            "  {} · {:.4} + {} · {:.4} = {}",
            v3(layer.shaded),
            layer.alpha,
            v3(layer.over),
            1.0 - layer.alpha,
            v3(layer.result)
        );
    }
    let _ = writeln!(
        out,
        "\ncolour {}  stored ({}) {} = levels {} {} {}",
        v3(probe.color),
        probe.output,
        v3(probe.stored),
        probe.levels[0],
        probe.levels[1],
        probe.levels[2]
    );
    match gpu {
        Some(g) => {
            let _ = writeln!(
                out,
                "GPU ({}): levels {} {} {}, {} level(s) from the reference",
                g.adapter, g.levels[0], g.levels[1], g.levels[2], g.difference
            );
        }
        None => {
            let _ = writeln!(out, "GPU: not asked (--no-gpu)");
        }
    }
    out
}

/// Where and how the equation was evaluated for a pixel or a blended fragment.
fn evaluated(out: &mut String, scene: &phongc::program::Scene, evaluated_at: &Evaluated) {
    match evaluated_at {
        Evaluated::Pixel {
            normal,
            mapped,
            evaluation,
        } => {
            let _ = writeln!(
                out,
                "\nevaluated at the pixel, with the normal {}",
                v3(*normal)
            );
            if let Some(m) = mapped {
                let texel = m.texel.map_or("a height map's slopes".to_string(), |t| {
                    format!("texel {}", v3(t))
                });
                let _ = writeln!(
                    out,
                    "  from {} at level of detail {:.3} (level {:.3}): {texel}, m {}\n  T {}  B {}  N {}  m.x·T + m.y·B + m.z·N = {}",
                    m.file,
                    m.lod,
                    m.level,
                    v3(m.tangent_space),
                    v3(m.tangent),
                    v3(m.bitangent),
                    v3(m.normal),
                    v3(m.mapped)
                );
            }
            equation(out, scene, evaluation);
        }
        Evaluated::Vertices { vertices: at } => {
            vertices(out, scene, at);
            let _ = writeln!(
                out,
                "\nthe pixel: the vertices' colours mixed with the weights, each part clamped"
            );
        }
        Evaluated::Modulated { parts } => {
            for part in parts {
                match &part.texel {
                    None => {
                        let _ = writeln!(out, "\nthe untextured coefficients, lit per vertex");
                    }
                    Some(t) => {
                        let _ = writeln!(
                            out,
                            "\nthe coefficients of {}, lit per vertex, times its texel {}",
                            t.file,
                            sampled(t.uv, (t.lod, t.level), t.value)
                        );
                    }
                }
                vertices(out, scene, &part.vertices);
                let _ = writeln!(
                    out,
                    "  mixed {}  × texel = {}",
                    v3(part.mixed),
                    v3(part.product)
                );
            }
            let _ = writeln!(out, "\nthe pixel: the parts summed, clamped");
        }
    }
}

/// Each vertex of a per-vertex pixel, evaluated.
fn vertices(
    out: &mut String,
    scene: &phongc::program::Scene,
    vertices: &[phongc_reference::VertexEvaluation],
) {
    for v in vertices {
        let _ = writeln!(
            out,
            "\nevaluated at vertex {} (weight {:.4})",
            v.vertex, v.weight
        );
        equation(out, scene, &v.evaluation);
    }
}

/// The dynamic shader's light list at the pixel: what it visits and what it leaves out.
fn list(out: &mut String, scene: &phongc::program::Scene, lights: &ProbedLights) {
    let l = &lights.list;
    let name = |i: &u32| {
        scene
            .lights
            .get(*i as usize)
            .map_or("?", |l| l.name.as_str())
    };
    let names = |list: &[u32]| {
        let shown: Vec<&str> = list.iter().take(8).map(name).collect();
        let more = list.len().saturating_sub(shown.len());
        shown.join(", ")
            + &if more > 0 {
                format!(", … ({more} more)")
            } else {
                String::new()
            }
    };
    let whose = match l.cluster {
        Some([x, y, z]) => {
            let [across, down, slices] = l.grid;
            format!("cluster ({x}, {y}, {z}) of the {across}×{down}×{slices} grid")
        }
        None => "the object's own list".to_string(),
    };
    let _ = writeln!(
        out,
        "\nlights at run time, {whose}: visits {} of {} ({})",
        l.visited.len(),
        scene.lights.len(),
        names(&l.visited)
    );
    if !l.left_out.is_empty() {
        let adds: Vec<String> = lights
            .left_out_adds
            .iter()
            .map(|a| format!("{a:.6}"))
            .collect();
        let _ = writeln!(
            out,
            "  leaves out {} without a range ({}): together at most {:.6} (budget {:.6}); the reference: they add {} here",
            l.left_out.len(),
            names(&l.left_out),
            l.bound,
            l.budget,
            adds.join(", ")
        );
    }
}

/// One evaluation: the coefficients, a row per light, the sums.
fn equation(out: &mut String, scene: &phongc::program::Scene, e: &Evaluation) {
    let c = &e.coefficients;
    let _ = writeln!(
        out,
        "  ke {}  ka {}  kd {}  ks {}  n {:.3}",
        v3(c.ke),
        v3(c.ka),
        v3(c.kd),
        v3(c.ks),
        c.shininess
    );
    for t in &e.texels {
        let _ = writeln!(
            out,
            "  {} sampled from {} {}",
            t.coefficient,
            t.file,
            sampled(t.uv, (t.lod, t.level), t.value)
        );
    }
    let _ = writeln!(out, "  N {}  V {}", v3(c.n), v3(c.v));
    let _ = writeln!(
        out,
        "  ke + ka·ambient = {}",
        v3([0, 1, 2].map(|i| c.ke[i] + c.scene_ambient[i]))
    );
    if !e.lights.is_empty() {
        let _ = writeln!(
            out,
            "  {:<12} {:>8} {:>8} {:>6} {:>6} {:>6} {:>6} {:>8}  {:<28} specular",
            "light",
            "distance",
            "atten",
            "window",
            "cone",
            "N·L",
            "cos",
            "spec",
            "ambient + diffuse"
        );
    }
    for l in &e.lights {
        let name = scene.lights.get(l.light).map_or("?", |l| l.name.as_str());
        match l.skipped {
            Some(Skipped::PastItsRange) => {
                let _ = writeln!(out, "  {name:<12} past its range: adds nothing");
            }
            Some(Skipped::NoDirection) => {
                let _ = writeln!(
                    out,
                    "  {name:<12} at the point itself: no direction, adds nothing"
                );
            }
            None => {
                let distance = l.distance.map_or("-".to_string(), |d| format!("{d:.4}"));
                let _ = writeln!(
                    out,
                    "  {name:<12} {distance:>8} {:>8.4} {:>6.4} {:>6.4} {:>6.4} {:>6.4} {:>8.5}  {:<28} {}",
                    l.attenuation,
                    l.window,
                    l.cone,
                    l.n_dot_l,
                    l.cosine,
                    l.highlight,
                    v3(l.added),
                    v3(l.specular)
                );
            }
        }
    }
    let _ = writeln!(
        out,
        "  first sum {}  + specular sum {}  → clamped {}",
        v3(e.primary),
        v3(e.specular_sum),
        v3(e.color)
    );
}
