//! Every scene shipped in `shaders/`, rendered with the generated shaders through wgpu on
//! a real Vulkan driver (lavapipe where there is no GPU) and with the CPU reference, and
//! judged by `phongc_render::tolerance`: every pixel where both drew the same triangle is
//! compared (within 1 level of 255 on ≥ 99.9% of them, never more than 2), and where they
//! drew different triangles the reference must have marked the pixel fragile (within f32
//! rounding of another triangle). The Rgba32Float target's distance from the f64
//! reference is checked against a bound derived from f32 accuracy away from silhouettes
//! (see `phongc_render::away_from_silhouettes`).
//!
//! The 8-bit tolerance is the quantization itself: a value within the float error of a
//! rounding boundary may land on the other side (1 level). The float target's bound is
//! derived from f32 accuracy: the specular cosine x comes out of two normalizations
//! (`inverseSqrt` 2 ULP, division 2.5 ULP, products 0.5 ULP each), a dot product and an
//! interpolation, at most about 16 ULP of 1 (16 · 2⁻²³). `pow` turns an absolute error δ in
//! x into at most n · δ (d(xⁿ)/dx ≤ n on [0, 1]); each light's diffuse term and the
//! interpolation add about δ each. So per channel the float error is at most
//! 255 · 16 · 2⁻²³ · (n_max + 1 + 2 · lights) levels.

use phongc_tests::{gpu, repo_root};

/// The float target's extra error where a coefficient comes from a texture, in levels.
///
/// WebGPU does not fix the precision of filtering. Vulkan requires at least 4 bits of
/// sub-texel precision for the bilinear weights (`subTexelPrecisionBits` ≥ 4), so each of
/// the two lerps may be off by 2⁻⁵ of the difference D between neighbouring texels; and a
/// driver may return the filtered value rounded to the texture's own precision (lavapipe
/// does, for RGBA8), 1 level. That error in the texel is then scaled by what multiplies it
/// in the equation: kd's scale times the summed light colour (N·L ≤ 1, attenuation ≤ 1/c),
/// ka's scale times the scene's ambient colour.
fn texture_bound(scene: &phongc::program::Scene) -> f64 {
    use phongc::program::{Coefficient, LightSource};
    let largest = |c: [f64; 3]| c.iter().copied().fold(0.0, f64::max);
    let radiance: f64 = scene
        .lights
        .iter()
        .map(|l| {
            let peak = match l.source {
                LightSource::Directional { .. } => 1.0,
                LightSource::Point { attenuation, .. } => 1.0 / attenuation[0].max(1.0 / 65536.0),
            };
            let c = l.colors;
            (largest(c.ambient) + largest(c.diffuse).max(largest(c.specular))) * peak
        })
        .sum();
    let mut bound: f64 = 0.0;
    for object in &scene.objects {
        let m = &object.material;
        let mut object_bound = 0.0;
        for (c, multiplier) in [(&m.diffuse, radiance), (&m.ambient, largest(scene.ambient))] {
            if let Coefficient::Texture { path, scale, .. } = c {
                let texture = phongc_scene::load_texture(path).unwrap();
                let d = neighbour_difference(&texture);
                object_bound += largest(*scale) * multiplier * (1.0 + 2.0 * d / 32.0);
            }
        }
        bound = bound.max(object_bound);
    }
    bound
}

/// The largest difference, in levels, between horizontally or vertically neighbouring
/// texels (with wrap-around, as the sampler repeats).
fn neighbour_difference(t: &phongc_scene::Texture) -> f64 {
    let (w, h) = (t.width as usize, t.height as usize);
    let at = |x: usize, y: usize| t.texels[(y % h) * w + (x % w)];
    let mut d = 0u8;
    for y in 0..h {
        for x in 0..w {
            let here = at(x, y);
            for other in [at(x + 1, y), at(x, y + 1)] {
                for (a, b) in here.iter().zip(&other).take(3) {
                    d = d.max(a.abs_diff(*b));
                }
            }
        }
    }
    f64::from(d)
}

#[test]
fn every_shipped_scene_matches_the_cpu_reference() {
    let gpu = gpu();
    let files = phongc::phong_files(&[repo_root().join("shaders")]).unwrap();
    let mut scenes = 0;
    for file in files {
        let sources = phongc::load_sources(std::slice::from_ref(&file)).unwrap();
        let compilation = phongc::compile(sources);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        for scene in &compilation.program().unwrap().scenes {
            let check = phongc_render::cross_check(&gpu, scene, 512, 512)
                .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
            let (l, c) = (&check.levels, &check.coverage);
            println!(
                "{:<16} compared {:>6} of {:>6} px (mismatch {}, fragile {})  max {} levels  >1 level {:.4}%  PSNR {:.1} dB  float target max {:.4} mean {:.6} levels (silhouettes included: {:.4})",
                scene.name,
                c.same_primitive,
                c.covered,
                c.mismatched,
                c.fragile,
                l.max_abs,
                100.0 * l.share_over_one,
                l.psnr,
                check.float_max_levels,
                check.float_mean_levels,
                check.float_max_levels_all,
            );
            let failures = check.failures();
            assert!(failures.is_empty(), "{}: {failures:?}", scene.name);
            let n_max = scene
                .objects
                .iter()
                .map(|o| o.material.shininess)
                .fold(0.0, f64::max);
            // A scene whose dynamic lists may leave out lights without a range is darker
            // on the GPU by at most its budget (docs/language.md, "Lights at run time").
            let budget = match check.forgiven_darkening {
                0 => 0.0,
                _ => scene.light_budget,
            };
            let bound = 255.0
                * 16.0
                * f64::from(f32::EPSILON)
                * (n_max + 1.0 + 2.0 * scene.lights.len() as f64)
                + texture_bound(scene)
                + budget;
            assert!(
                check.float_max_levels <= bound,
                "{}: the float target is {} levels off, over the bound {bound}",
                scene.name,
                check.float_max_levels
            );
            scenes += 1;
        }
    }
    assert!(scenes >= 7, "only {scenes} scenes found");
}

/// A mirroring scale is not drawn inside out: a torus mirrored in x, in a scene symmetric
/// about x = 0, renders as the torus itself, on the GPU and in the reference alike (inside
/// out, its far half would show, lit from behind).
#[test]
fn a_mirrored_object_renders_as_its_mirror_image() {
    let gpu = gpu();
    let render = |scale: &str| {
        let text = format!(
            "scene s {{ camera {{ eye = (0, 1.5, 5); target = (0, 0, 0); fov = 40 }}\n\
             light sun {{ direction = (0, -1, -1) }}\n\
             light lamp {{ position = (0, 2, 2) }}\n\
             object o {{ mesh = torus(48, 24, 1, 0.35); material = jade; model = phong; rotate = (60, 0, 0); scale = {scale} }} }}"
        );
        let compilation = phongc::compile_str("m.phong", &text);
        let scene = compilation.program().unwrap().scenes[0].clone();
        let check = phongc_render::cross_check(&gpu, &scene, 128, 128).unwrap();
        assert!(
            check.failures().is_empty(),
            "{scale}: {:?}",
            check.failures()
        );
        let frame = phongc_reference::render(&scene, 128, 128).unwrap();
        phongc_render::frame_rgba8(&frame).data
    };
    let (plain, mirrored) = (render("1"), render("(-1, 1, 1)"));
    let differing = plain
        .chunks(4)
        .zip(mirrored.chunks(4))
        .filter(|(a, b)| a.iter().zip(*b).any(|(x, y)| x.abs_diff(*y) > 2))
        .count();
    // Only the silhouette's and the seams' pixels may differ (the mirrored mesh's
    // triangles split its quads the other way): well under 1% of the image.
    assert!(differing < 128 * 128 / 100, "{differing} pixels differ");
}

/// Eight panes of glass over a wall, each a translucent object drawn over the last: over
/// an 8-bit target the GPU rounds what is behind each pane to 8 bits before it blends the
/// pane (Vulkan blends at the target's precision), so the error of a blend carries into
/// the next, shrunk by 1 − α: at most 0.5 / α levels over any number of layers (1.1 for
/// the faintest pane here, α = 0.45), against the reference's colour rounded once (0.5).
/// A blended pixel is then within 2 levels, but not within one on 99.9% of them: on
/// lavapipe about 0.5% of these are 2 levels off, while the float target, blended in f32,
/// is exact. Blended pixels are held to the largest difference, the others to both.
#[test]
fn blended_pixels_are_held_to_the_largest_difference() {
    let gpu = gpu();
    let panes: String = (0..8)
        .map(|k| {
            format!(
                "object pane{k} {{ mesh = plane; material = glass{}; model = blinn; translate = (0, 0, {}); rotate = (90, 0, 0); scale = 1.2 }}\n",
                k % 3,
                0.1 * f64::from(k)
            )
        })
        .collect();
    let text = format!(
        "material glass0 : white_plastic {{ diffuse = rgb(0.7, 0.3, 0.2); specular = rgb(0.6, 0.6, 0.6); shininess = 40; alpha = 0.6 }}\n\
         material glass1 : white_plastic {{ diffuse = rgb(0.2, 0.6, 0.3); specular = rgb(0.5, 0.5, 0.5); shininess = 20; alpha = 0.45 }}\n\
         material glass2 : white_plastic {{ diffuse = rgb(0.3, 0.3, 0.8); specular = rgb(0.4, 0.4, 0.4); shininess = 60; alpha = 0.7 }}\n\
         material wall {{ diffuse = rgb(0.2, 0.5, 0.3) }}\n\
         scene s {{ ambient = rgb(0.2, 0.2, 0.2)\n\
         camera {{ eye = (0.3, 0.4, 3); target = (0, 0, 0); fov = 45 }}\n\
         light key {{ position = (1, 1.5, 2); color = rgb(0.9, 0.9, 0.9) }}\n\
         light sun {{ direction = (-1, -0.5, -1); color = rgb(0.3, 0.3, 0.3) }}\n\
         object wall {{ mesh = plane; material = wall; model = gouraud; translate = (0, 0, -0.75); rotate = (90, 0, 0); scale = 3 }}\n\
         {panes} }}"
    );
    let text = text.as_str();
    let compilation = phongc::compile_str("b.phong", text);
    let scene = compilation.program().unwrap().scenes[0].clone();
    for size in [128, 160, 256] {
        let check = phongc_render::cross_check(&gpu, &scene, size, size).unwrap();
        println!(
            "{size}²: {} blended of {} compared, {:.4}% over one level in all, {:.4}% of the unblended, worst {}",
            check.blended,
            check.levels.compared,
            100.0 * check.levels.share_over_one,
            100.0 * check.unblended_share_over_one,
            check.levels.max_abs
        );
        assert!(
            check.failures().is_empty(),
            "{size}: {:?}",
            check.failures()
        );
        assert!(
            check.blended > check.levels.compared / 2,
            "the panes cover most of the view"
        );
        assert!(check.float_max_levels < 0.01, "{}", check.float_max_levels);
    }
}

/// Gouraud with the separate specular colour (not in a shipped scene: the uber-shader does
/// not have it): the generated shader's two interpolated sums against the reference's.
#[test]
fn separate_specular_gouraud_matches_the_cpu_reference() {
    let gpu = gpu();
    for two_sided in [false, true] {
        let text = format!(
            "scene s {{ ambient = rgb(0.2, 0.2, 0.2)\n\
             camera {{ eye = (0, 0.5, 3.5); target = (0, 0, 0); fov = 45 }}\n\
             light key {{ position = (1.5, 2, 2.5); diffuse = rgb(1.6, 1.2, 0.8); specular = rgb(1, 1, 1) }}\n\
             object ball {{ mesh = sphere(16, 8); material = gold; model = gouraud; separate_specular = true }}\n\
             object leaf {{ mesh = plane; material = jade; back_material = chrome; model = gouraud; separate_specular = true\n\
                           two_sided = {two_sided}; translate = (0, -0.9, 0); rotate = (-110, 0, 0); scale = 0.7 }} }}"
        );
        let compilation = phongc::compile_str("s.phong", &text);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        let shaders = compilation.shaders().unwrap();
        assert!(shaders.iter().all(|s| s.plan.equation.separate_specular));
        let scene = compilation.program().unwrap().scenes[0].clone();
        let check = phongc_render::cross_check(&gpu, &scene, 256, 256).unwrap();
        assert!(
            check.failures().is_empty(),
            "two-sided {two_sided}: {:?}",
            check.failures()
        );
    }
}

/// Many objects: objects of one variant and state share one pipeline, objects of one
/// mesh share its buffers, every object's uniforms sit at their own offset of one buffer,
/// and the primitive-id pass tells 300 objects apart by a dynamic offset. The cross-check
/// holds, so no object reads another's uniforms.
#[test]
fn objects_share_pipelines_by_variant_and_buffers_by_mesh() {
    let gpu = gpu();
    let mut text = String::from(
        "scene crowd { camera { eye = (0, 0, 26); target = (0, 0, 0); fov = 45 }\n\
         light sun { direction = (-1, -1, -1) }\n light lamp { position = (3, 4, 8) }\n",
    );
    for i in 0..300 {
        let (x, y) = ((i % 20) as f64 - 9.5, (i / 20) as f64 - 7.0);
        let (material, model, mesh) = match i % 3 {
            0 => ("ruby", "phong", "sphere(12, 6)"),
            1 => ("gold", "gouraud", "sphere(12, 6)"),
            _ => ("ruby", "phong", "torus(12, 8, 0.35, 0.15)"),
        };
        // Every 50th object mirrored: the same variant with the other front face.
        let scale = if i % 50 == 7 {
            "(-0.4, 0.4, 0.4)"
        } else {
            "0.4"
        };
        text += &format!(
            " object o{i} {{ mesh = {mesh}; material = {material}; model = {model}; \
             translate = ({x}, {y}, 0); rotate = (0, {}, 30); scale = {scale} }}\n",
            i * 7
        );
    }
    text += "}\n";
    let compilation = phongc::compile_str("crowd.phong", &text);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    let scene = &compilation.program().unwrap().scenes[0];
    let renderer =
        phongc_render::scene_renderer::<phongc_gpu::Rgba8>(&gpu, scene, 256, 256).unwrap();
    // Two variants (ruby Phong, gold Gouraud), each with the mirrored front face too;
    // two meshes.
    assert_eq!(renderer.shared_resources(), (4, 2));
    let check = phongc_render::cross_check(&gpu, scene, 256, 256).unwrap();
    assert!(check.failures().is_empty(), "{:?}", check.failures());
    assert!(
        check.coverage.same_primitive > 10_000,
        "{:?}",
        check.coverage
    );
}

/// The reference renders a large image a run of rows at a time, to bound its memory
/// (`phongc_reference::render_in_runs`): every shipped scene gives the same frame, bit
/// for bit and mark for mark, in runs of 8 rows (the rasterizer's band) as in one run,
/// at a size whose last run is short and whose rows are not square, translucent layers,
/// cut-outs, per-vertex models and maps included.
#[test]
fn the_reference_gives_the_same_frame_in_runs_of_rows_as_at_once() {
    let files = phongc::phong_files(&[repo_root().join("shaders")]).unwrap();
    let (width, height) = (120, 92);
    let mut scenes = 0;
    for file in files {
        let compilation = phongc::compile(phongc::load_sources(&[file]).unwrap());
        for scene in &compilation.program().unwrap().scenes {
            let whole = phongc_reference::render_in_runs(scene, (width, height), height)
                .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
            let runs = phongc_reference::render_in_runs(scene, (width, height), 8).unwrap();
            assert!(
                whole
                    .object
                    .iter()
                    .any(|&o| o != phongc_reference::BACKGROUND),
                "{}: nothing drawn",
                scene.name
            );
            assert!(whole == runs, "{}: the runs differ", scene.name);
            scenes += 1;
        }
    }
    assert!(scenes >= 15, "{scenes} scenes");
}

/// A probed pixel's terms add up to what the reference draws there, exactly
/// (docs/language.md, "Why is this pixel this colour?"): at a grid of pixels of every
/// shipped scene, each light's additions summed in order give the evaluation's two sums,
/// the clamped sum (or, per vertex, the weighted and clamped parts) gives the pixel's
/// colour, and that colour is the full render's at the pixel.
#[test]
fn a_probed_pixels_terms_sum_to_what_the_reference_draws() {
    use phongc_reference::{Evaluated, lighting::Evaluation};
    let files = phongc::phong_files(&[repo_root().join("shaders")]).unwrap();
    let (width, height) = (64, 48);
    let clamp = |c: f64| if c > 0.0 { c.min(1.0) } else { 0.0 };
    let sums = |e: &Evaluation| {
        let c = &e.coefficients;
        let mut primary = [0, 1, 2].map(|i| c.ke[i] + c.scene_ambient[i]);
        let mut specular = [0.0; 3];
        for light in e.lights.iter().filter(|l| l.skipped.is_none()) {
            for i in 0..3 {
                primary[i] += light.added[i];
                specular[i] += light.specular[i];
            }
        }
        (primary, specular)
    };
    // A per-vertex pixel's vertices mixed: flat, the provoking vertex's two parts; Gouraud,
    // each part mixed with the weights and clamped; the two added.
    let mixed = |vertices: &[phongc_reference::VertexEvaluation], at: &str| {
        let part = |k: usize, i: usize| match vertices {
            [only] => only.evaluation.parts[k][i],
            [a, b, c] => {
                let w =
                    |v: &phongc_reference::VertexEvaluation| v.weight * v.evaluation.parts[k][i];
                (w(a) + w(b) + w(c)).clamp(0.0, 1.0)
            }
            other => panic!("{at}: {} vertices", other.len()),
        };
        [0, 1, 2].map(|i| part(0, i) + part(1, i))
    };
    let (mut probed, mut per_vertex, mut texels, mut blends) = (0, 0, 0, 0);
    let mut modulated = 0;
    for file in files {
        let compilation = phongc::compile(phongc::load_sources(&[file]).unwrap());
        for scene in &compilation.program().unwrap().scenes {
            let frame = phongc_reference::render(scene, width, height).unwrap();
            for (x, y) in (0..width)
                .step_by(5)
                .flat_map(|x| (0..height).step_by(5).map(move |y| (x, y)))
            {
                let probe = phongc_reference::probe(scene, (width, height), (x, y)).unwrap();
                let p = (y * width + x) as usize;
                let at = format!("{} ({x}, {y})", scene.name);
                assert_eq!(probe.color, frame.color[p].to_array(), "{at}: the colour");
                // Where a translucent object is blended over it, the frame shows that one.
                if !probe.blended() {
                    assert_eq!(
                        probe.surface.as_ref().map(|s| s.object_index as u32),
                        (frame.object[p] != phongc_reference::BACKGROUND)
                            .then_some(frame.object[p]),
                        "{at}: the surface"
                    );
                }
                // Each blend is over the last one's result, the first over the surface (or
                // the background), the last giving the pixel's colour.
                let under =
                    probe
                        .surface
                        .as_ref()
                        .map_or(scene.background, |s| match &s.evaluated {
                            Evaluated::Pixel { evaluation, .. } => evaluation.color,
                            _ => probe.layers.first().map_or(probe.color, |l| l.over),
                        });
                let mut over = under;
                for layer in &probe.layers {
                    blends += 1;
                    assert_eq!(layer.over, over, "{at}: blended over");
                    let blended = [0, 1, 2].map(|i| {
                        layer.shaded[i] * layer.alpha + layer.over[i] * (1.0 - layer.alpha)
                    });
                    assert_eq!(layer.result, blended, "{at}: the blend");
                    if let Evaluated::Pixel { evaluation, .. } = &layer.evaluated {
                        assert_eq!(evaluation.color, layer.shaded, "{at}: the layer's colour");
                    }
                    over = layer.result;
                }
                if !probe.layers.is_empty() {
                    assert_eq!(over, probe.color, "{at}: the last blend");
                }
                let Some(surface) = &probe.surface else {
                    if probe.layers.is_empty() {
                        assert_eq!(probe.color, scene.background, "{at}: the background");
                    }
                    continue;
                };
                probed += 1;
                match &surface.evaluated {
                    Evaluated::Pixel { evaluation, .. } if surface.model == "unlit" => {
                        let c = &evaluation.coefficients;
                        let color = [0, 1, 2].map(|i| clamp(c.ke[i] + c.kd[i]));
                        if !probe.blended() {
                            assert_eq!(color, probe.color, "{at}: the unlit pixel");
                        }
                    }
                    Evaluated::Pixel { evaluation, .. } => {
                        // Each texture sampled gives a filtered colour in [0, 1].
                        for t in &evaluation.texels {
                            assert!(
                                t.value.iter().all(|v| (0.0..=1.0).contains(v)),
                                "{at}: {t:?}"
                            );
                            // The level sampled is λ clamped to the chain's levels.
                            assert!(
                                t.level == t.lod.max(0.0) || (t.level < t.lod && t.level >= 0.0),
                                "{at}: {t:?}"
                            );
                            texels += 1;
                        }
                        let (primary, specular) = sums(evaluation);
                        assert_eq!(primary, evaluation.primary, "{at}: the first sum");
                        assert_eq!(specular, evaluation.specular_sum, "{at}: the specular sum");
                        let color = [0, 1, 2].map(|i| clamp(primary[i] + specular[i]));
                        assert_eq!(color, evaluation.color, "{at}");
                        if !probe.blended() {
                            assert_eq!(color, probe.color, "{at}: the pixel");
                        }
                    }
                    Evaluated::Vertices { vertices } => {
                        per_vertex += 1;
                        for v in vertices {
                            let (primary, specular) = sums(&v.evaluation);
                            assert_eq!(primary, v.evaluation.primary, "{at}");
                            assert_eq!(specular, v.evaluation.specular_sum, "{at}");
                        }
                        let color = mixed(vertices, &at).map(|c| c.min(1.0));
                        if !probe.blended() {
                            assert_eq!(color, probe.color, "{at}: the mixed vertices");
                        }
                    }
                    Evaluated::Modulated { parts } => {
                        modulated += 1;
                        // Each part is its vertices mixed, times its texel; the pixel the
                        // products summed, clamped.
                        let mut sum = [0.0; 3];
                        for part in parts {
                            assert_eq!(part.mixed, mixed(&part.vertices, &at), "{at}: a part");
                            let texel = part.texel.as_ref().map_or([1.0; 3], |t| t.value);
                            let product = [0, 1, 2].map(|i| texel[i] * part.mixed[i]);
                            assert_eq!(part.product, product, "{at}: a part's product");
                            for i in 0..3 {
                                sum[i] += product[i];
                            }
                        }
                        assert!(parts.len() > 1 && parts[0].texel.is_none(), "{at}");
                        if !probe.blended() {
                            assert_eq!(sum.map(|c| c.min(1.0)), probe.color, "{at}: the parts");
                        }
                    }
                }
            }
        }
    }
    assert!(
        probed > 500 && per_vertex > 50 && texels > 20 && blends > 20 && modulated > 5,
        "{probed} surfaces, {per_vertex} per vertex, {texels} texels, {blends} blends, \
         {modulated} modulated"
    );
}

/// The four term images (emissive, ambient, diffuse, specular) of every shipped scene add
/// up to the reference's image wherever nothing is clamped (per-pixel models, where the
/// sum is below 1, no translucent object over it): within the rounding of adding a
/// light's ambient and diffuse terms apart, a few ULPs of 1 per light.
#[test]
fn the_term_images_add_up_to_the_reference_image() {
    let files = phongc::phong_files(&[repo_root().join("shaders")]).unwrap();
    let (width, height) = (64, 48);
    let mut compared = 0;
    for file in files {
        let compilation = phongc::compile(phongc::load_sources(&[file]).unwrap());
        for scene in &compilation.program().unwrap().scenes {
            let frame = phongc_reference::render(scene, width, height).unwrap();
            let terms = phongc_reference::term_images(scene, width, height).unwrap();
            let tolerance = 8.0 * f64::EPSILON * (1 + scene.lights.len()) as f64;
            for p in 0..frame.color.len() {
                let object = frame.object[p];
                if !terms.taken_apart[p]
                    || frame.blended[p]
                    || object == phongc_reference::BACKGROUND
                {
                    continue;
                }
                if !scene.objects[object as usize].model.is_per_pixel() {
                    continue;
                }
                let sum =
                    terms.emissive[p] + terms.ambient[p] + terms.diffuse[p] + terms.specular[p];
                for t in [
                    terms.emissive[p],
                    terms.ambient[p],
                    terms.diffuse[p],
                    terms.specular[p],
                ] {
                    assert!(
                        t.min_element() >= 0.0,
                        "{}: a negative term at {p}",
                        scene.name
                    );
                }
                if sum.max_element() >= 1.0 {
                    continue;
                }
                let off = (sum - frame.color[p]).abs().max_element();
                assert!(off <= tolerance, "{}: pixel {p} off by {off:e}", scene.name);
                compared += 1;
            }
        }
    }
    assert!(compared > 5000, "{compared} pixels compared");
}
