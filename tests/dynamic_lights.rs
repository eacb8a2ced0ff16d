//! Lights as data (docs/language.md, "Lights at run time"): scenes of 1 to 65,536
//! run-time lights drawn through wgpu with the dynamic shaders (their cluster and object
//! lists built by `phongc_gpu::SceneLights`) against the CPU reference, which evaluates
//! every light and builds no list.
//!
//! A windowed light (one with a `range`) adds exactly nothing from its range on, in the
//! shaders and in the reference alike, so scenes of windowed lights are held to the
//! shipped scenes' tolerance (`crosscheck.rs`) with nothing forgiven. A light without a
//! range is left out of a list only while what the list leaves out stays within the
//! scene's `light_budget`: the GPU's image may then be darker than the reference's by at
//! most the budget, which `phongc_render::forgiven_darkening` forgives the 8-bit
//! comparison, and which is checked here exactly on the float target, pixel by pixel:
//! −f ≤ reference − GPU ≤ f + budget, f the f32 bound below.
//!
//! f32 summation over N lights: every term is non-negative, so rounding each partial sum
//! adds a relative 2⁻²⁴ of at most the clamped total per addition, 1000 · 2⁻²⁴ · 255 <
//! 0.02 levels at N = 1,000; the per-light error is the existing bound's 2 · lights.

use glam::DVec3;
use phongc::program::Scene;
use phongc_render::{Bound, judge};
use phongc_tests::{XorShift, gpu};

const SIZE: u32 = 160;

/// One light of a generated scene, as `.phong` text.
fn light_text(i: usize, rng: &mut XorShift, short: bool) -> String {
    let color = |rng: &mut XorShift| {
        format!(
            "rgb({:.3}, {:.3}, {:.3})",
            rng.range(0.3, 1.5),
            rng.range(0.3, 1.5),
            rng.range(0.3, 1.5)
        )
    };
    let position = format!(
        "({:.3}, {:.3}, {:.3})",
        rng.range(-9.0, 9.0),
        rng.range(0.3, 1.5),
        rng.range(-5.0, 5.0)
    );
    let q = rng.range(2.0, 12.0);
    let range = if short {
        format!("; range = {:.3}", rng.range(1.5, 4.0))
    } else {
        String::new()
    };
    match i % 5 {
        0 if i < 5 => format!(
            "light l{i} {{ direction = ({:.3}, -1, {:.3}); color = rgb(0.15, 0.15, 0.12) }}",
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0)
        ),
        1 | 3 => format!(
            "light l{i} {{ position = {position}; diffuse = {}; specular = {}; ambient = rgb(0.05, 0.04, 0.03); attenuation = (1, 0.5, {q:.3}){range} }}",
            color(rng),
            color(rng)
        ),
        2 => format!(
            "light l{i} {{ position = {position}; spot_direction = ({:.3}, -1, {:.3}); spot_cutoff = {:.1}; spot_exponent = {:.1}; color = {}; attenuation = (1, 0, {q:.3}){range} }}",
            rng.range(-0.5, 0.5),
            rng.range(-0.5, 0.5),
            rng.range(20.0, 70.0),
            rng.range(0.0, 16.0),
            color(rng)
        ),
        _ => format!(
            "light l{i} {{ position = {position}; color = {}; attenuation = (1, 1, {q:.3}){range} }}",
            color(rng)
        ),
    }
}

/// A scene of `lights` (as `.phong` light blocks) over two floors (Phong and Blinn) and
/// two balls (Gouraud and flat), every object `lights = dynamic`.
fn scene_text(lights: &[String]) -> String {
    format!(
        "scene s {{ ambient = rgb(0.05, 0.05, 0.05)\n\
         camera {{ eye = (0, 9, 12); target = (0, 0, -1); fov = 50; near = 0.5; far = 60 }}\n\
         {}\n\
         object floor_phong {{ mesh = plane; material = white_plastic; model = phong; lights = dynamic; translate = (-5, 0, 0); scale = (5, 1, 6) }}\n\
         object floor_blinn {{ mesh = plane; material = jade; model = blinn; lights = dynamic; translate = (5, 0, 0); scale = (5, 1, 6) }}\n\
         object ball_gouraud {{ mesh = sphere(32, 16); material = ruby; model = gouraud; lights = dynamic; translate = (-2, 1, 1) }}\n\
         object ball_flat {{ mesh = sphere(24, 12); material = gold; model = flat; lights = dynamic; translate = (2.5, 1, 1) }}\n\
         }}",
        lights.join("\n")
    )
}

fn checked_scene(text: &str) -> Scene {
    let compilation = phongc::compile_str("dynamic.phong", text);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    compilation.program().expect("no errors").scenes[0].clone()
}

/// What a cross-check of a scene measured on the float target, in levels.
struct Measured {
    /// The largest reference − GPU over the compared interior pixels: what the lists
    /// left out, with the f32 error.
    darkest: f64,
    /// Pixels checked.
    pixels: usize,
}

/// Renders `scene` on the GPU and the CPU at `size`²: the 8-bit images pass the
/// cross-check (with the scene's budget forgiven as darkening, where its lists may leave
/// lights out), and every compared pixel away from silhouettes, on the float target, is
/// within the f32 bound above the reference and within it plus the budget below.
fn assert_matches_reference(scene: &Scene, what: &str, size: u32) -> Measured {
    let gpu = gpu();
    let check = phongc_render::cross_check(&gpu, scene, size, size)
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let failures = check.failures();
    assert!(failures.is_empty(), "{what}: {failures:?}");
    let frame = phongc_reference::render(scene, size, size).expect("no textures");
    let floats = phongc_render::render_gpu::<phongc_gpu::Rgba32Float>(&gpu, scene, size, size)
        .unwrap_or_else(|e| panic!("{what}: {e}"))
        .image;
    let budget = match phongc_render::forgiven_darkening(scene) {
        0 => 0.0,
        _ => scene.light_budget,
    };
    let interior = phongc_render::away_from_silhouettes(&frame);
    let n_max = scene
        .objects
        .iter()
        .map(|o| o.material.shininess)
        .fold(0.0, f64::max);
    // The lights a point sums: its list's (a light it skips adds exactly nothing).
    let lights = longest_list(scene, size) as f64;
    let float_bound = 255.0 * 16.0 * f64::from(f32::EPSILON) * (n_max + 1.0 + 2.0 * lights)
        + 255.0 * lights * f64::from(f32::EPSILON) / 2.0;
    let mut measured = Measured {
        darkest: 0.0,
        pixels: 0,
    };
    for i in (0..frame.color.len()).filter(|&i| check.mask[i] && interior[i]) {
        measured.pixels += 1;
        for c in 0..3 {
            let darker = (frame.color[i][c] - f64::from(floats[4 * i + c])) * 255.0;
            measured.darkest = measured.darkest.max(darker);
            assert!(
                darker <= float_bound + budget && -darker <= float_bound,
                "{what}: pixel {i} channel {c}: the float target is {darker:.4} levels under the reference, outside [-{float_bound:.4}, {float_bound:.4} + a budget of {budget}]"
            );
        }
    }
    println!(
        "{what}: {} lights, {} px compared, max {} levels ({} forgiven), float target at most {:.4} levels darker over {} interior px (bound {float_bound:.4} + budget {budget})",
        scene.lights.len(),
        check.levels.compared,
        check.levels.max_abs,
        check.forgiven_darkening,
        measured.darkest,
        measured.pixels,
    );
    assert!(
        measured.pixels > 500,
        "{what}: only {} pixels checked",
        measured.pixels
    );
    measured
}

/// The longest list of `scene`'s lights at `size`², a cluster's or an object's.
fn longest_list(scene: &Scene, size: u32) -> usize {
    let lights = phongc_gpu::lights::SceneLights::new(scene, size, size, DVec3::ZERO);
    let objects = lights.object_lists.iter().map(|&(_, n)| n as usize);
    objects.fold(list_lengths(scene, size).1, usize::max)
}

/// The mean length of the lists `scene`'s lights get at `size`², over the clusters that
/// have one (a cluster no per-pixel surface reaches has none: no pixel reads it), and the
/// largest.
fn list_lengths(scene: &Scene, size: u32) -> (f64, usize) {
    let lights = phongc_gpu::lights::SceneLights::new(scene, size, size, DVec3::ZERO);
    let clusters = lights.grid.len();
    let lengths: Vec<usize> = (0..clusters)
        .map(|c| (lights.lists[c + 1] - lights.lists[c]) as usize)
        .filter(|&n| n > 0)
        .collect();
    (
        lengths.iter().sum::<usize>() as f64 / lengths.len().max(1) as f64,
        lengths.into_iter().max().unwrap_or(0),
    )
}

fn lights(n: usize, seed: u64, short: bool) -> Vec<String> {
    let mut rng = XorShift(seed);
    (0..n).map(|i| light_text(i, &mut rng, short)).collect()
}

/// Windowed lights are exact: 1, 9, 100 and 1,024 of them (and a directional one)
/// cross-check with nothing forgiven.
#[test]
fn one_nine_a_hundred_and_1024_windowed_lights_match_the_reference_exactly() {
    for n in [1, 9, 100, 1024] {
        let text = scene_text(&lights(n, 0xc0ffee + n as u64, true))
            .replace("scene s {", "scene s { light_budget = 0;");
        let scene = checked_scene(&text);
        assert_eq!(phongc_render::forgiven_darkening(&scene), 0);
        assert_matches_reference(&scene, &format!("{n} windowed lights"), SIZE);
    }
}

/// `scene` with `lights` in place of its own: the 65,536 lights a scene may hold are more
/// `.phong` text than a source file may be (4 MiB), so they are given as values.
fn with_lights(mut scene: Scene, lights: Vec<phongc::program::Light>) -> Scene {
    scene.lights = lights;
    scene
}

/// A point light `l<i>` at `position` without a cone.
fn point_light(
    i: usize,
    position: [f64; 3],
    color: [f64; 3],
    attenuation: [f64; 3],
    range: Option<f64>,
) -> phongc::program::Light {
    phongc::program::Light {
        name: format!("l{i}"),
        colors: phongc::program::LightColors::single(color),
        source: phongc::program::LightSource::Point {
            position,
            attenuation,
            spot: None,
        },
        range,
    }
}

/// 65,536 windowed lights, the most a scene holds, a few of them reaching each point.
#[test]
fn the_most_windowed_lights_a_scene_holds_match_the_reference_exactly() {
    let mut rng = XorShift(0x0006_5536);
    let lights = (0..phongc::MAX_SCENE_LIGHTS)
        .map(|i| {
            let position = [
                rng.range(-10.0, 10.0),
                rng.range(0.05, 1.2),
                rng.range(-6.0, 6.0),
            ];
            let color = [
                rng.range(0.2, 1.0),
                rng.range(0.2, 1.0),
                rng.range(0.2, 1.0),
            ];
            point_light(
                i,
                position,
                color,
                [1.0, 0.0, 40.0],
                Some(rng.range(0.1, 0.3)),
            )
        })
        .collect();
    let empty = scene_text(&[]).replace("scene s {", "scene s { light_budget = 0;");
    let scene = with_lights(checked_scene(&empty), lights);
    assert_matches_reference(&scene, "65,536 windowed lights", 64);
}

/// Lights without a range (OpenGL's) are left out of the lists within the budget: the
/// lists are shorter than the lights, and the image is within the budget of the
/// reference's, at budgets from a tenth of a level to 8 levels.
#[test]
fn lights_without_a_range_are_left_out_within_the_budget() {
    for (n, budget) in [
        (9, 0.5),
        (100, 0.5),
        (1000, 0.1),
        (1000, 0.5),
        (1000, 2.0),
        (1000, 8.0),
    ] {
        let text = scene_text(&lights(n, 0x5eed + n as u64, false))
            .replace("scene s {", &format!("scene s {{ light_budget = {budget};"));
        let scene = checked_scene(&text);
        let (mean, _) = list_lengths(&scene, SIZE);
        assert!(
            mean < n as f64,
            "{n} lights, budget {budget}: nothing was left out (mean list {mean:.1})"
        );
        let measured = assert_matches_reference(
            &scene,
            &format!("{n} lights without a range, budget {budget} (mean list {mean:.1})"),
            SIZE,
        );
        assert!(measured.darkest <= budget + 1.0);
    }
}

/// With a budget of 0 nothing is left out: every list holds every light.
#[test]
fn a_budget_of_zero_leaves_out_no_light() {
    let text =
        scene_text(&lights(40, 0xfeed, false)).replace("scene s {", "scene s { light_budget = 0;");
    let scene = checked_scene(&text);
    // Every cluster a floor reaches, and each ball's own list, holds every light.
    let (mean, max) = list_lengths(&scene, SIZE);
    assert_eq!((mean, max), (40.0, 40));
    let lights = phongc_gpu::lights::SceneLights::new(&scene, SIZE, SIZE, DVec3::ZERO);
    for (object, (_, length)) in scene.objects.iter().zip(&lights.object_lists) {
        if !object.model.is_per_pixel() {
            assert_eq!(*length, 40, "{}", object.name);
        }
    }
    assert_matches_reference(&scene, "40 lights, budget 0", SIZE);
}

#[test]
fn a_thousand_lights_at_one_point() {
    let one = "light l{i} { position = (1, 0.8, 0.5); color = rgb(0.002, 0.0015, 0.001); attenuation = (1, 0.2, 0.5) }";
    let lights: Vec<String> = (0..1000)
        .map(|i| one.replace("{i}", &i.to_string()))
        .collect();
    let scene = checked_scene(&scene_text(&lights));
    assert_matches_reference(&scene, "1000 lights at one point", SIZE);
}

/// 65,536 dim lights without a range, each far under the budget alone and together about
/// twice it: every list leaves out what the budget allows, and no more.
#[test]
fn the_most_dim_lights_without_a_range_stay_within_the_budget() {
    let mut rng = XorShift(0xd1a);
    let lights = (0..phongc::MAX_SCENE_LIGHTS)
        .map(|i| {
            let position = [
                rng.range(-12.0, 12.0),
                rng.range(0.1, 3.0),
                rng.range(-8.0, 8.0),
            ];
            point_light(i, position, [3e-6, 3e-6, 2.5e-6], [1.0, 0.0, 2.0], None)
        })
        .collect();
    let scene = with_lights(checked_scene(&scene_text(&[])), lights);
    let (mean, _) = list_lengths(&scene, 64);
    assert!(
        mean < phongc::MAX_SCENE_LIGHTS as f64,
        "mean list {mean:.0}"
    );
    assert_matches_reference(
        &scene,
        &format!("65,536 dim lights (mean list {mean:.0})"),
        64,
    );
}

/// A light exactly on a cluster's corner (a tile boundary in x and y and a slice's start
/// in depth), and one outside the frustum whose range sphere grazes its left side.
#[test]
fn lights_on_a_cluster_boundary_and_grazing_the_frustum() {
    let camera = phongc_host::FrustumCamera::look_at(
        [0.0, 9.0, 12.0],
        [0.0, 0.0, -1.0],
        [0.0, 1.0, 0.0],
        50.0,
        1.0,
        0.5,
        60.0,
    );
    let grid = phongc_host::ClusterGrid::default();
    // Slice 10's start depth, on the view axis (tile boundaries at NDC 0 in x and y).
    let depth = grid.slice_start(&camera, 10);
    let eye = DVec3::new(0.0, 9.0, 12.0);
    let forward = (DVec3::new(0.0, 0.0, -1.0) - eye).normalize();
    let corner = eye + forward * depth;
    // Left frustum plane at the eye's depth 14: x = −tan(25°) · 14; a sphere of radius
    // 1.5 whose centre is 1.5 outside it (measured along the plane's normal).
    let half = 25f64.to_radians();
    let d = 14.0;
    let on_plane = eye + forward * d + DVec3::new(-half.tan() * d, 0.0, 0.0);
    let normal = DVec3::new(-half.cos(), 0.0, -half.sin());
    let grazing = on_plane + normal * 1.5;
    let lights = [
        format!(
            "light corner {{ position = ({:.9}, {:.9}, {:.9}); color = rgb(1, 0.9, 0.7); attenuation = (1, 0, 1); range = 6 }}",
            corner.x, corner.y, corner.z
        ),
        format!(
            "light grazing {{ position = ({:.9}, {:.9}, {:.9}); color = rgb(0.6, 0.8, 1); attenuation = (1, 0, 0.5); range = 1.5 }}",
            grazing.x, grazing.y, grazing.z
        ),
        "light sun { direction = (0.3, -1, -0.2); color = rgb(0.2, 0.2, 0.2) }".to_string(),
    ];
    let scene = checked_scene(&scene_text(&lights));
    assert_matches_reference(&scene, "cluster boundary and grazing sphere", SIZE);
    // The same lights without their ranges: each cluster next to the corner leaves them
    // out or not by the bound at its own nearest point, just past its edge.
    let fading: Vec<String> = lights
        .iter()
        .map(|l| l.replace("; range = 6", "").replace("; range = 1.5", ""))
        .collect();
    let scene = checked_scene(&scene_text(&fading));
    assert!(scene.lights.iter().all(|l| l.range.is_none()));
    assert_matches_reference(&scene, "cluster boundary, no ranges", SIZE);
}

/// With eight lights or fewer, a dynamic shader draws what the baked one draws.
#[test]
fn dynamic_with_eight_lights_draws_what_baked_draws() {
    let gpu = gpu();
    let text =
        std::fs::read_to_string(phongc_tests::repo_root().join("shaders/scenes/lights.phong"))
            .expect("the shipped scene");
    let baked = checked_scene(&text);
    let mut dynamic = baked.clone();
    for object in &mut dynamic.objects {
        object.dynamic_lights = true;
    }
    let draw = |scene: &Scene| {
        phongc_render::render_gpu::<phongc_gpu::Rgba8>(&gpu, scene, 256, 256)
            .expect("renders")
            .image
    };
    let (a, b) = (draw(&baked), draw(&dynamic));
    let mask = vec![true; 256 * 256];
    let levels = phongc_image::compare(&a, &b, &mask);
    let failures = judge(&levels, 256 * 256, None, &Bound::SAME_IMAGE);
    assert!(failures.is_empty(), "{failures:?}");
    let shaders = phongc::compile_scene(&dynamic).unwrap();
    assert!(
        shaders
            .iter()
            .all(|s| s.plan.equation.lights.dynamic().is_some())
    );
}

/// A dynamic shader's files do not depend on the lights: 0, 9 and 10,000 lights give the
/// same bytes, and a scene past 8 lights makes its objects dynamic by default.
#[test]
fn a_dynamic_shader_is_the_same_file_for_any_lights() {
    let dir = tempfile::tempdir().unwrap();
    let mut texts = Vec::new();
    for n in [0usize, 9, 10_000] {
        let lights = lights(n, 7, false).join("\n");
        let text = format!(
            "scene s {{ {lights}\n object ball {{ mesh = sphere(16, 8); material = jade; model = blinn{} }} }}",
            if n <= 8 { "; lights = dynamic" } else { "" }
        );
        let compilation = phongc::compile_str("s.phong", &text);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        let out = dir.path().join(n.to_string());
        compilation
            .build_into(&out, &phongc::BuildOptions::new(phongc::Targets::ALL))
            .unwrap();
        let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.file_name().is_some_and(|n| n != "manifest.json"))
            .map(|p| {
                (
                    p.file_name().unwrap().to_string_lossy().into_owned(),
                    std::fs::read(&p).unwrap(),
                )
            })
            .collect();
        files.sort();
        assert!(!files.is_empty());
        texts.push(files);
    }
    assert_eq!(texts[0], texts[1]);
    assert_eq!(texts[1], texts[2]);
}

/// A scene holds up to 65,536 lights; one more is an error at the first one past.
#[test]
fn a_scene_holds_65536_lights_and_no_more() {
    let text = |n: usize| {
        let lights: String = (0..n)
            .map(|i| format!("light l{i} {{ direction = (0, -1, 0) }}\n"))
            .collect();
        format!("scene s {{ {lights} object o {{ mesh = cube; material = jade }} }}")
    };
    let full = phongc::compile_str("s.phong", &text(phongc::MAX_SCENE_LIGHTS));
    assert!(!full.has_errors(), "{}", full.render_diagnostics());
    let scene = &full.program().unwrap().scenes[0];
    assert!(
        scene.objects[0].dynamic_lights,
        "past 8 lights, dynamic by default"
    );
    let over = phongc::compile_str("s.phong", &text(phongc::MAX_SCENE_LIGHTS + 1));
    let codes: Vec<_> = over.diagnostics.iter().map(|d| d.code).collect();
    assert_eq!(codes, [phongc::Code::TooManyLights]);
    assert!(
        over.diagnostics[0].message.contains("65536"),
        "{}",
        over.diagnostics[0].message
    );
}

/// Lights change between frames (count, kinds, places, colours) with nothing rebuilt:
/// the renderer given the new lights draws what a renderer built for them draws.
#[test]
fn lights_change_between_frames_with_no_shader_rebuilt() {
    let gpu = gpu();
    let first = checked_scene(&scene_text(&lights(20, 11, true)));
    let shaders = phongc::compile_scene(&first).unwrap();
    let shaders: Vec<&phongc::CompiledShader> = shaders.iter().collect();
    let mut renderer =
        phongc_gpu::SceneRenderer::<phongc_gpu::Rgba8>::new(&gpu, &first, &shaders, SIZE, SIZE)
            .unwrap();
    let before = renderer.draw().unwrap();
    for (n, seed) in [(300, 12), (0, 13), (3, 14)] {
        let next = checked_scene(&scene_text(&lights(n, seed, true)));
        // The same shader modules serve the new lights.
        let again = phongc::compile_scene(&next).unwrap();
        for (a, b) in shaders.iter().zip(&again) {
            assert_eq!(a.plan.variant_key(), b.plan.variant_key());
        }
        renderer.set_lights(&next).unwrap();
        let moved = renderer.draw().unwrap();
        let fresh = phongc_render::render_gpu::<phongc_gpu::Rgba8>(&gpu, &next, SIZE, SIZE)
            .unwrap()
            .image;
        assert!(
            moved == fresh,
            "{n} lights: set_lights draws what a fresh renderer draws"
        );
        assert!(moved != before, "{n} lights: the image changed");
    }
}

/// The GLSL flavour (records in a 16 KiB uniform array, every light visited) drawn through
/// wgpu from the naga module its GLSL is written from: the same image as the storage
/// flavour with its cluster lists, within a level; past 170 lights a clear error.
#[test]
fn the_glsl_flavour_draws_what_the_storage_flavour_draws() {
    let gpu = gpu();
    let uniform_flavour = |scene: &Scene| -> Vec<phongc::CompiledShader> {
        phongc::compile_scene(scene)
            .unwrap()
            .iter()
            .map(|s| {
                let plan = s
                    .plan
                    .with_record_storage(phongc::plan::RecordStorage::Uniform)
                    .expect("dynamic");
                phongc::CompiledShader::new(plan).unwrap()
            })
            .collect()
    };
    let scene = checked_scene(&scene_text(&lights(100, 21, false)));
    let shaders = uniform_flavour(&scene);
    let refs: Vec<&phongc::CompiledShader> = shaders.iter().collect();
    let glsl = phongc_gpu::SceneRenderer::<phongc_gpu::Rgba8>::new(&gpu, &scene, &refs, SIZE, SIZE)
        .unwrap()
        .draw()
        .unwrap();
    let storage = phongc_render::render_gpu::<phongc_gpu::Rgba8>(&gpu, &scene, SIZE, SIZE)
        .unwrap()
        .image;
    let mask = vec![true; (SIZE * SIZE) as usize];
    let levels = phongc_image::compare(&glsl, &storage, &mask);
    let failures = judge(&levels, mask.len(), None, &Bound::SAME_IMAGE);
    assert!(failures.is_empty(), "{failures:?}");

    let over = checked_scene(&scene_text(&lights(
        phongc_host::UNIFORM_CAPACITY + 1,
        22,
        false,
    )));
    let shaders = uniform_flavour(&over);
    let refs: Vec<&phongc::CompiledShader> = shaders.iter().collect();
    let error = phongc_gpu::SceneRenderer::<phongc_gpu::Rgba8>::new(&gpu, &over, &refs, SIZE, SIZE)
        .err()
        .expect("171 lights do not fit a uniform array");
    assert!(
        matches!(error, phongc_gpu::GpuError::TooManyLights(_)),
        "{error:?}"
    );
    assert!(error.to_string().contains("171 lights"), "{error}");
}

/// A light past its range adds exactly nothing: a scene with lights whose ranges end
/// short of every object draws, bit for bit, what the scene without them draws, on the
/// GPU (the float target, dynamic and baked shaders) and on the CPU.
#[test]
fn a_light_past_its_range_adds_exactly_nothing() {
    let gpu = gpu();
    let base = [
        "light sun { direction = (0.3, -1, -0.2); color = rgb(0.3, 0.3, 0.3) }",
        "light lamp { position = (-3, 1.5, 1); color = rgb(1, 0.8, 0.6); attenuation = (1, 0, 0.3); range = 5 }",
    ]
    .map(String::from)
    .to_vec();
    // Lamps high above the scene (the balls' tops are at y = 2), each ending short of it,
    // one of them a spot. (Their colours are single, as the others': a light with
    // separate colours would change every light's code in a baked shader.)
    let beyond = [
        "light far0 { position = (0, 9, 0); color = rgb(5, 5, 5); attenuation = (1, 0, 0.01); range = 6.9 }",
        "light far1 { position = (-5, 7, -2); spot_direction = (0, -1, 0); spot_cutoff = 40; color = rgb(3, 2, 1); range = 4.9 }",
        "light far2 { position = (6, 6, 3); color = rgb(2, 0, 2); range = 3.9 }",
    ]
    .map(String::from);
    let with: Vec<String> = base.iter().chain(&beyond).cloned().collect();
    for lights in ["lights = dynamic", "lights = baked"] {
        let scene = |l: &[String]| {
            let text = scene_text(l).replace("lights = dynamic", lights);
            checked_scene(&text)
        };
        let (without, with) = (scene(&base), scene(&with));
        let floats = |s: &Scene| {
            phongc_render::render_gpu::<phongc_gpu::Rgba32Float>(&gpu, s, SIZE, SIZE)
                .unwrap()
                .image
        };
        let (a, b) = (floats(&without), floats(&with));
        let differing = a
            .iter()
            .zip(&b)
            .filter(|(x, y)| x.to_bits() != y.to_bits())
            .count();
        assert_eq!(differing, 0, "{lights}: {differing} GPU channels changed");
        let reference = |s: &Scene| phongc_reference::render(s, SIZE, SIZE).unwrap().color;
        assert!(
            reference(&without) == reference(&with),
            "{lights}: the CPU reference changed"
        );
    }
}

/// A probed pixel's light list (docs/language.md, "Why is this pixel this colour?") is the
/// host's: every light it neither visits nor leaves out adds exactly nothing there by the
/// reference (a windowed light past its range), and what it leaves out adds, by the
/// reference, at most the bound it reports, which is within the scene's budget.
#[test]
fn a_probed_pixel_names_the_lights_its_list_visits_and_bounds_what_it_left_out() {
    use phongc_reference::Evaluated;
    let mut windowed = lights(300, 0x11575, true);
    windowed.extend(lights(300, 0xfad1, false).into_iter().skip(5).map(|l| {
        // Renamed: the two halves are one scene's lights.
        l.replacen("light l", "light m", 1)
    }));
    let (mut per_pixel, mut per_vertex, mut left, mut unlisted) = (0, 0, 0, 0);
    // The mixed lights on the default grid at two budgets; 400 windowed lights (one
    // directional) on the fine grid.
    let only_windowed = lights(400, 0x0f1e, true);
    for (lights, budget, grid) in [
        (&windowed, 0.5, [16, 8, 32]),
        (&windowed, 4.0, [16, 8, 32]),
        (&only_windowed, 0.5, [32, 32, 64]),
    ] {
        let text = scene_text(lights)
            .replace("scene s {", &format!("scene s {{ light_budget = {budget};"));
        let scene = checked_scene(&text);
        for (x, y) in (8..SIZE)
            .step_by(24)
            .flat_map(|x| (8..SIZE).step_by(24).map(move |y| (x, y)))
        {
            let probe = phongc_reference::probe(&scene, (SIZE, SIZE), (x, y)).unwrap();
            let Some(surface) = &probe.surface else {
                continue;
            };
            let at = format!("budget {budget}, ({x}, {y}), {}", surface.object);
            let probed = phongc_render::probed_lights(&scene, &probe).expect("dynamic lights");
            let list = &probed.list;
            assert_eq!(list.budget, budget / 255.0, "{at}");
            assert_eq!(
                list.grid, grid,
                "{at}: the grid the frame's lists are built on"
            );
            assert!(
                list.bound <= list.budget,
                "{at}: {} over the budget",
                list.bound
            );
            let evaluations: Vec<_> = match &surface.evaluated {
                Evaluated::Pixel { evaluation, .. } => {
                    assert!(
                        list.cluster.is_some(),
                        "{at}: a per-pixel object reads a cluster"
                    );
                    per_pixel += 1;
                    vec![evaluation.as_ref()]
                }
                Evaluated::Vertices { vertices } => {
                    assert_eq!(
                        list.cluster, None,
                        "{at}: a per-vertex object reads its own list"
                    );
                    per_vertex += 1;
                    vertices.iter().map(|v| &v.evaluation).collect()
                }
                Evaluated::Modulated { .. } => panic!("{at}: the scene has no texture"),
            };
            assert_eq!(probed.left_out_adds.len(), evaluations.len(), "{at}");
            for adds in &probed.left_out_adds {
                // The reference's terms are f64, the bound's arithmetic too: a few ULPs.
                assert!(
                    *adds <= list.bound * (1.0 + 1e-12),
                    "{at}: {adds} over {}",
                    list.bound
                );
            }
            left += list.left_out.len();
            for (i, light) in scene.lights.iter().enumerate() {
                let i = i as u32;
                let (visited, left_out) = (
                    list.visited.binary_search(&i).is_ok(),
                    list.left_out.binary_search(&i).is_ok(),
                );
                assert!(
                    !(visited && left_out),
                    "{at}: light {i} both visited and left out"
                );
                if visited || left_out {
                    continue;
                }
                unlisted += 1;
                assert!(
                    light.range.is_some(),
                    "{at}: {} has no range but is in no list",
                    light.name
                );
                for e in &evaluations {
                    let term = &e.lights[i as usize];
                    assert!(
                        term.skipped.is_some()
                            || (term.added == [0.0; 3] && term.specular == [0.0; 3]),
                        "{at}: {} is not listed but adds {:?}",
                        light.name,
                        term
                    );
                }
            }
        }
    }
    assert!(
        per_pixel > 20 && per_vertex > 2 && left > 100 && unlisted > 1000,
        "{per_pixel} per-pixel and {per_vertex} per-vertex probes, {left} left out, {unlisted} not listed"
    );
}
