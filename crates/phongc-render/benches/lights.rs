//! Frame time against light count (docs/language.md, "Lights at run time"), in two parts.
//!
//! 1. The same floor lit by 1 to 4,096 windowed point lights on a jittered grid, 0.3 grid
//!    steps above it (at most 0.6), each with a range of 1.6 grid steps (so about 8 lights
//!    reach any point), drawn at 512² by
//! - the baked shader (8 lights or fewer),
//! - the uber-shader (every light of the same records, each skipped past its range),
//! - the dynamic shader visiting every light (one cluster: no culling, each light still
//!   skipped past its range),
//! - its GLSL flavour's module (the records in a uniform array, every light visited; 170
//!   lights at most), drawn through wgpu from the same naga IR the GLSL is written from,
//! - the dynamic shader visiting its cluster's list (16 × 8 × 32 clusters),
//!
//! medians of interleaved warm frames in one run; and the host's own work per frame (the
//! records and cluster lists, `phongc_gpu::SceneLights`). Frame times include reading the
//! 512² image back, the same for every shader.
//!
//! 2. The bars' scene: a 40 × 40 floor under a 32 × 32 grid of 1,024 OpenGL point lights
//!    (no range) 0.12 above it, with short attenuation (1, 0, 226), at `light_budget` 0
//!    (nothing left out), 0.1, 0.5 (the default), 2 and 8 levels: each budget's frame
//!    time, mean list length and largest error against the CPU reference (8-bit, and the
//!    float target's largest darkening), side by side with 8 baked lights on the same
//!    floor. The table goes to standard output, and a CSV and an SVG plot of run time
//!    against error to `target/bench-lights/` (`PHONGC_BENCH_OUT` overrides).
//!
//! Run: `cargo bench -p phongc-render --bench lights` (`-- quick` for 3 frames each,
//! `-- budgets` for the second part alone).

use phongc_gpu::{Gpu, Rgba8, SceneLights, SceneRenderer};
use phongc_host::ClusterGrid;
use std::time::Instant;

const SIZE: u32 = 512;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Each of `renderers`' frame times, `frames` of each taken in turn after one warm-up
/// frame each (so that the machine's load falls on every column alike).
fn interleaved(renderers: &[&SceneRenderer<'_, Rgba8>], frames: usize) -> Vec<Vec<f64>> {
    for r in renderers {
        frame_ms(r);
    }
    let mut times = vec![Vec::new(); renderers.len()];
    for _ in 0..frames {
        for (t, r) in times.iter_mut().zip(renderers) {
            t.push(frame_ms(r));
        }
    }
    times
}

fn frame_ms(r: &SceneRenderer<'_, Rgba8>) -> f64 {
    let s = Instant::now();
    r.draw().expect("draws");
    s.elapsed().as_secs_f64() * 1e3
}

/// The scene of `n` lights, each object `lights = <mode>`.
fn scene_text(n: usize, mode: &str) -> String {
    let side = (n as f64).sqrt().ceil() as usize;
    let step = 20.0 / side as f64;
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut jitter = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.5 * step
    };
    let mut text = String::from(
        "scene bench { ambient = rgb(0.02, 0.02, 0.02)\n camera { eye = (0, 14, 9); target = (0, 0, 0); fov = 60; near = 0.5; far = 60 }\n",
    );
    for i in 0..n {
        let (gx, gz) = (i % side, i / side);
        let x = -10.0 + step * (gx as f64 + 0.5) + jitter();
        let z = -10.0 + step * (gz as f64 + 0.5) + jitter();
        let hue = i % 3;
        let color = [
            "rgb(0.9, 0.5, 0.3)",
            "rgb(0.3, 0.9, 0.5)",
            "rgb(0.4, 0.5, 1.0)",
        ][hue];
        let q = 4.0 / (step * step);
        // Above the floor by a fraction of the spacing, so that at every count the range
        // (1.6 steps) reaches a disc of the floor about 1.6 steps across.
        let height = (0.3 * step).min(0.6);
        text += &format!(
            " light l{i} {{ position = ({x:.4}, {height:.4}, {z:.4}); color = {color}; attenuation = (1, 0, {q:.5}); range = {:.4} }}\n",
            1.6 * step
        );
    }
    text += &format!(
        " object floor {{ mesh = plane; material = white_plastic; model = phong; lights = {mode}; scale = (10, 1, 10) }}\n}}"
    );
    text
}

fn scene(n: usize, mode: &str) -> phongc::program::Scene {
    let c = phongc::compile_str("bench.phong", &scene_text(n, mode));
    assert!(!c.has_errors(), "{}", c.render_diagnostics());
    c.program().expect("checked").scenes[0].clone()
}

/// The bars' scene: `lights` of its 1,024 lights (8: the first row's middle eight, for the
/// baked comparison), the floor `lights = <mode>`, at `budget` levels.
fn bars_text(lights: usize, mode: &str, budget: f64) -> String {
    let mut text = format!(
        "scene bars {{ ambient = rgb(0.02, 0.02, 0.02); light_budget = {budget}\n camera {{ eye = (0, 12, 24); target = (0, 0, 2); fov = 55; near = 0.5; far = 80 }}\n"
    );
    let step = 40.0 / 32.0;
    let first = if lights == 1024 { 0 } else { 16 * 32 + 12 };
    for i in first..first + lights {
        let (gx, gz) = (i % 32, i / 32);
        let x = -20.0 + step * (gx as f64 + 0.5);
        let z = -20.0 + step * (gz as f64 + 0.5);
        let color = ["rgb(1, 0.6, 0.3)", "rgb(0.4, 1, 0.5)", "rgb(0.5, 0.6, 1)"][i % 3];
        text += &format!(
            " light l{i} {{ position = ({x:.4}, 0.12, {z:.4}); color = {color}; attenuation = (1, 0, 226) }}\n"
        );
    }
    text += &format!(
        " object floor {{ mesh = plane; material = white_plastic; model = phong; lights = {mode}; scale = (20, 1, 20) }}\n}}"
    );
    text
}

fn bars(lights: usize, mode: &str, budget: f64) -> phongc::program::Scene {
    let c = phongc::compile_str("bars.phong", &bars_text(lights, mode, budget));
    assert!(!c.has_errors(), "{}", c.render_diagnostics());
    c.program().expect("checked").scenes[0].clone()
}

/// One budget's measurements on the bars' scene.
struct BudgetRow {
    budget: f64,
    frame_ms: f64,
    mean_list: f64,
    max_levels: u8,
    darkest: f64,
}

/// The bars' scene at every budget against 8 baked lights: a table, a CSV and a plot.
fn budgets(gpu: &Gpu, frames: usize) {
    let baked = phongc_render::scene_renderer::<Rgba8>(gpu, &bars(8, "baked", 0.5), SIZE, SIZE)
        .expect("the baked floor");
    let reference_scene = bars(1024, "dynamic", 0.0);
    let frame = phongc_reference::render(&reference_scene, SIZE, SIZE).expect("no textures");
    let cpu = phongc_render::frame_rgba8(&frame);
    let interior = phongc_render::away_from_silhouettes(&frame);
    let budgets = [0.0, 0.1, 0.5, 2.0, 8.0];
    let renderers: Vec<_> = budgets
        .iter()
        .map(|&b| {
            phongc_render::scene_renderer::<Rgba8>(gpu, &bars(1024, "dynamic", b), SIZE, SIZE)
                .expect("the dynamic floor")
        })
        .collect();
    let all: Vec<&SceneRenderer<'_, Rgba8>> =
        std::iter::once(&baked).chain(renderers.iter()).collect();
    let times = interleaved(&all, frames);
    let medians: Vec<f64> = times.into_iter().map(median).collect();
    let baked_ms = medians[0];
    println!(
        "\nthe bars' scene: 1,024 lights without a range, (1, 0, 226), {SIZE}x{SIZE}; 8 baked lights: {baked_ms:.2} ms"
    );
    println!(
        "{:>7} {:>9} {:>7} {:>10} {:>12} {:>15} {:>11}",
        "budget", "frame", "ratio", "mean list", "max levels", "float darkest", "host"
    );
    let mut rows = Vec::new();
    for ((&budget, renderer), &ms) in budgets.iter().zip(&renderers).zip(&medians[1..]) {
        let scene = bars(1024, "dynamic", budget);
        let image = renderer.draw().expect("draws");
        let ids = renderer.draw_primitives().expect("primitive ids");
        let (mask, _) = phongc_render::agreement(&frame, &ids);
        let levels = phongc_image::compare(&image, &cpu.data, &mask);
        let floats =
            phongc_render::scene_renderer::<phongc_gpu::Rgba32Float>(gpu, &scene, SIZE, SIZE)
                .and_then(|r| Ok(r.draw()?))
                .expect("the float target");
        let darkest = (0..mask.len())
            .filter(|&p| mask[p] && interior[p])
            .flat_map(|p| (0..3).map(move |c| (p, c)))
            .map(|(p, c)| (frame.color[p][c] - f64::from(floats[4 * p + c])) * 255.0)
            .fold(0.0, f64::max);
        let host = median(
            (0..frames)
                .map(|_| {
                    let s = Instant::now();
                    std::hint::black_box(SceneLights::new(&scene, SIZE, SIZE, glam::DVec3::ZERO));
                    s.elapsed().as_secs_f64() * 1e3
                })
                .collect(),
        );
        let lights = SceneLights::new(&scene, SIZE, SIZE, glam::DVec3::ZERO);
        let clusters = lights.grid.len();
        // Over the clusters that have a list (those the floor reaches): what a pixel visits.
        let lengths: Vec<f64> = (0..clusters)
            .map(|c| f64::from(lights.lists[c + 1] - lights.lists[c]))
            .filter(|&n| n > 0.0)
            .collect();
        let mean_list = lengths.iter().sum::<f64>() / lengths.len().max(1) as f64;
        println!(
            "{budget:>7} {ms:>7.2}ms {:>6.2}x {mean_list:>10.1} {:>12} {darkest:>15.3} {host:>9.2}ms",
            ms / baked_ms,
            levels.max_abs
        );
        rows.push(BudgetRow {
            budget,
            frame_ms: ms,
            mean_list,
            max_levels: levels.max_abs,
            darkest,
        });
    }
    let out = std::env::var_os("PHONGC_BENCH_OUT")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/bench-lights")
        });
    std::fs::create_dir_all(&out).expect("the output directory");
    let mut csv = String::from(
        "budget_levels,frame_ms,baked8_ms,ratio,mean_list,max_levels,float_darkest_levels\n",
    );
    for r in &rows {
        csv += &format!(
            "{},{:.3},{baked_ms:.3},{:.3},{:.2},{},{:.4}\n",
            r.budget,
            r.frame_ms,
            r.frame_ms / baked_ms,
            r.mean_list,
            r.max_levels,
            r.darkest
        );
    }
    std::fs::write(out.join("budget.csv"), csv).expect("writes the CSV");
    std::fs::write(out.join("budget.svg"), budget_plot(&rows, baked_ms)).expect("writes the plot");
    println!("wrote {}/budget.csv and budget.svg", out.display());
}

/// Run time against error: each budget's frame time (log scale) over its float target's
/// largest darkening, with the baked 8 lights' frame and the 3× goal as lines.
fn budget_plot(rows: &[BudgetRow], baked_ms: f64) -> String {
    let (w, h, margin) = (640.0, 400.0, 60.0);
    let x_max = rows.iter().map(|r| r.darkest).fold(1.0, f64::max) * 1.1;
    let times = rows
        .iter()
        .map(|r| r.frame_ms)
        .chain([baked_ms, 3.0 * baked_ms]);
    let (lo, hi) = times.fold((f64::INFINITY, 0.0f64), |(lo, hi), t| {
        (lo.min(t), hi.max(t))
    });
    let (y_lo, y_hi) = ((lo / 1.5).log10(), (hi * 1.5).log10());
    let x = |v: f64| margin + (w - 2.0 * margin) * v / x_max;
    let y = |v: f64| h - margin - (h - 2.0 * margin) * (v.log10() - y_lo) / (y_hi - y_lo);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    svg += &format!(
        "<line x1=\"{m}\" y1=\"{b}\" x2=\"{r}\" y2=\"{b}\" stroke=\"black\"/><line x1=\"{m}\" y1=\"{t}\" x2=\"{m}\" y2=\"{b}\" stroke=\"black\"/>\n",
        m = margin,
        b = h - margin,
        r = w - margin,
        t = margin
    );
    svg += &format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">largest error against the CPU reference (levels, float target)</text>\n",
        w / 2.0,
        h - 20.0
    );
    svg += &format!(
        "<text x=\"18\" y=\"{}\" transform=\"rotate(-90 18 {})\" text-anchor=\"middle\">frame time (ms, log scale; lavapipe, {SIZE}²)</text>\n",
        h / 2.0,
        h / 2.0
    );
    svg += &format!(
        "<text x=\"{}\" y=\"30\" text-anchor=\"middle\" font-size=\"14\">1,024 OpenGL lights (no range) at budgets 0 to 8 levels</text>\n",
        w / 2.0
    );
    for (value, label, colour) in [
        (baked_ms, "8 baked lights", "#2ca02c"),
        (3.0 * baked_ms, "goal: 3x 8 baked", "#d62728"),
    ] {
        svg += &format!(
            "<line x1=\"{}\" y1=\"{yv:.1}\" x2=\"{}\" y2=\"{yv:.1}\" stroke=\"{colour}\" stroke-dasharray=\"6 4\"/><text x=\"{}\" y=\"{:.1}\" fill=\"{colour}\" text-anchor=\"end\">{label} ({value:.1} ms)</text>\n",
            margin,
            w - margin,
            w - margin,
            y(value) - 4.0,
            yv = y(value)
        );
    }
    for k in 0..=4 {
        let v = x_max * f64::from(k) / 4.0;
        svg += &format!(
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{v:.2}</text>\n",
            x(v),
            h - margin + 16.0
        );
    }
    let mut decade = 10f64.powf(y_lo.floor());
    while decade.log10() <= y_hi {
        for t in [decade, 2.0 * decade, 5.0 * decade] {
            if (y_lo..=y_hi).contains(&t.log10()) {
                svg += &format!(
                    "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{t}</text>\n",
                    margin - 6.0,
                    y(t) + 4.0
                );
            }
        }
        decade *= 10.0;
    }
    let points: Vec<String> = rows
        .iter()
        .map(|r| format!("{:.1},{:.1}", x(r.darkest), y(r.frame_ms)))
        .collect();
    svg += &format!(
        "<polyline points=\"{}\" fill=\"none\" stroke=\"#1f77b4\"/>\n",
        points.join(" ")
    );
    for r in rows {
        svg += &format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"#1f77b4\"/><text x=\"{:.1}\" y=\"{:.1}\">budget {} ({:.1} ms)</text>\n",
            x(r.darkest),
            y(r.frame_ms),
            x(r.darkest) + 6.0,
            y(r.frame_ms) - 6.0,
            r.budget,
            r.frame_ms
        );
    }
    svg + "</svg>\n"
}

/// The cluster grid's resolution against what it costs: on the windowed floor (8 and
/// 1,024 lights) and the bars' 1,024 lights at the default budget, each grid's frame
/// (against 8 baked lights on the same floor, in the same run), the host's records and
/// lists per frame, and the mean list over the clusters the floor reaches.
fn grids(gpu: &Gpu, frames: usize) {
    let grids = [
        (16, 8, 32),
        (32, 16, 32),
        (32, 16, 64),
        (32, 32, 64),
        (64, 32, 64),
    ];
    let cases = [
        ("8 windowed", scene(8, "dynamic"), scene(8, "baked")),
        ("1,024 windowed", scene(1024, "dynamic"), scene(8, "baked")),
        (
            "bars, budget 0.5",
            bars(1024, "dynamic", 0.5),
            bars(8, "baked", 0.5),
        ),
    ];
    println!("\ncluster grids, {SIZE}x{SIZE}, medians of {frames} interleaved warm frames");
    for (name, dynamic, baked) in cases {
        let baked = phongc_render::scene_renderer::<Rgba8>(gpu, &baked, SIZE, SIZE).unwrap();
        let renderers: Vec<SceneRenderer<'_, Rgba8>> = grids
            .iter()
            .map(|&(tiles_x, tiles_y, slices)| {
                let mut r =
                    phongc_render::scene_renderer::<Rgba8>(gpu, &dynamic, SIZE, SIZE).unwrap();
                let grid = ClusterGrid {
                    tiles_x,
                    tiles_y,
                    slices,
                };
                r.set_lights_on(&dynamic, grid).unwrap();
                r
            })
            .collect();
        let all: Vec<&SceneRenderer<'_, Rgba8>> =
            std::iter::once(&baked).chain(renderers.iter()).collect();
        let times = interleaved(&all, frames);
        let medians: Vec<f64> = times.into_iter().map(median).collect();
        println!("{name}: 8 baked {:.2} ms", medians[0]);
        println!(
            "{:>12} {:>9} {:>7} {:>9} {:>10}",
            "grid", "frame", "ratio", "host", "mean list"
        );
        for (&(x, y, z), &ms) in grids.iter().zip(&medians[1..]) {
            let grid = ClusterGrid {
                tiles_x: x,
                tiles_y: y,
                slices: z,
            };
            let origin = glam::DVec3::ZERO;
            let host = median(
                (0..frames.min(5))
                    .map(|_| {
                        let s = Instant::now();
                        std::hint::black_box(SceneLights::on_grid(
                            &dynamic,
                            (SIZE, SIZE),
                            origin,
                            grid,
                        ));
                        s.elapsed().as_secs_f64() * 1e3
                    })
                    .collect(),
            );
            let lights = SceneLights::on_grid(&dynamic, (SIZE, SIZE), origin, grid);
            let lengths: Vec<f64> = (0..grid.len())
                .map(|c| f64::from(lights.lists[c + 1] - lights.lists[c]))
                .filter(|&n| n > 0.0)
                .collect();
            let mean_list = lengths.iter().sum::<f64>() / lengths.len().max(1) as f64;
            println!(
                "{:>12} {ms:>7.2}ms {:>6.2}x {host:>7.2}ms {mean_list:>10.1}",
                format!("{x}x{y}x{z}"),
                ms / medians[0]
            );
        }
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let budgets_only = std::env::args().any(|a| a == "budgets");
    let frames = if quick { 3 } else { 9 };
    let gpu = Gpu::new().expect("a Vulkan adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    if std::env::args().any(|a| a == "grids") {
        grids(&gpu, frames);
        return;
    }
    let compiled_uber = phongc::compile_uber().expect("the uber-shader compiles");
    println!(
        "adapter: {}\n{SIZE}x{SIZE}, medians of {frames} interleaved warm frames (ms)\n",
        gpu.adapter
    );
    println!(
        "{:>6} {:>9} {:>9} {:>12} {:>12} {:>11} {:>9} {:>10}",
        "lights", "baked", "uber", "dynamic-all", "uniform-all", "clustered", "host", "per-cluster"
    );
    let mut baked_eight = None;
    let counts: &[usize] = if budgets_only {
        &[]
    } else {
        &[1, 8, 64, 256, 1024, 4096]
    };
    for &n in counts {
        let dynamic = scene(n, "dynamic");
        let mut all = phongc_render::scene_renderer::<Rgba8>(&gpu, &dynamic, SIZE, SIZE).unwrap();
        all.set_lights_on(
            &dynamic,
            ClusterGrid {
                tiles_x: 1,
                tiles_y: 1,
                slices: 1,
            },
        )
        .unwrap();
        let clustered = phongc_render::scene_renderer::<Rgba8>(&gpu, &dynamic, SIZE, SIZE).unwrap();
        let baked = (n <= phongc::MAX_LIGHTS).then(|| {
            let s = scene(n, "baked");
            phongc_render::scene_renderer::<Rgba8>(&gpu, &s, SIZE, SIZE).unwrap()
        });
        let uber =
            phongc_render::uber_renderer::<Rgba8>(&gpu, &dynamic, &compiled_uber, SIZE, SIZE)
                .unwrap();
        let uniform_shaders: Vec<phongc::CompiledShader> = phongc::compile_scene(&dynamic)
            .unwrap()
            .iter()
            .map(|s| {
                phongc::CompiledShader::new(
                    s.plan
                        .with_record_storage(phongc::plan::RecordStorage::Uniform)
                        .unwrap(),
                )
                .unwrap()
            })
            .collect();
        let refs: Vec<&phongc::CompiledShader> = uniform_shaders.iter().collect();
        let uniform_all = (n <= phongc_host::UNIFORM_CAPACITY)
            .then(|| SceneRenderer::<Rgba8>::new(&gpu, &dynamic, &refs, SIZE, SIZE).unwrap());
        // Each column's renderer, where it has one at this light count.
        let columns: [Option<&SceneRenderer<'_, Rgba8>>; 5] = [
            baked.as_ref(),
            Some(&uber),
            Some(&all),
            uniform_all.as_ref(),
            Some(&clustered),
        ];
        let renderers: Vec<&SceneRenderer<'_, Rgba8>> = columns.iter().flatten().copied().collect();
        let times = interleaved(&renderers, frames);
        let mut medians = times.into_iter().map(median);
        let ms: Vec<Option<f64>> = columns
            .iter()
            .map(|c| c.and_then(|_| medians.next()))
            .collect();
        let host: Vec<f64> = (0..frames)
            .map(|_| {
                let s = Instant::now();
                let lights = SceneLights::new(&dynamic, SIZE, SIZE, glam::DVec3::ZERO);
                std::hint::black_box(&lights);
                s.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        let lights = SceneLights::new(&dynamic, SIZE, SIZE, glam::DVec3::ZERO);
        let clusters = lights.grid.len();
        let listed = lights.lists.len() - (clusters + 1);
        let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
        if n == 8 {
            baked_eight = ms[0];
        }
        println!(
            "{n:>6} {:>9} {:>9} {:>12} {:>12} {:>11} {:>9.3} {:>10.1}",
            cell(ms[0]),
            cell(ms[1]),
            cell(ms[2]),
            cell(ms[3]),
            cell(ms[4]),
            median(host),
            listed as f64 / clusters as f64
        );
        if let Some(b8) = baked_eight {
            let ratio = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.2}x", v / b8));
            println!(
                "        ratios to baked 8: uber {}, dynamic-all {}, uniform-all {}, clustered {}",
                ratio(ms[1]),
                ratio(ms[2]),
                ratio(ms[3]),
                ratio(ms[4])
            );
        }
    }
    budgets(&gpu, frames);
}
