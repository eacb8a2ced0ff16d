//! Lights as data (SPEC §8): scenes of 1 to 1,000 run-time lights drawn through wgpu with
//! the dynamic shaders (their cluster and object lists built by `phongc_gpu::SceneLights`)
//! against the CPU reference, which evaluates every light with no cut.
//!
//! The tolerance is the shipped scenes' (`crosscheck.rs`) plus what the cut leaves out,
//! computed here from the scene alone: at a surface point P, a light whose range P is
//! beyond adds at most b / (c + l·d + q·d²) per channel (b its brightest channel of
//! ambient + diffuse + specular; every coefficient, N·L, the highlight and the spot factor
//! are at most 1), so the cut at P is at most the sum of that over those lights. The
//! floors' points are found by casting each pixel's ray onto the plane; a per-vertex
//! model interpolates its vertices' colours, so its cut is at most its vertices' largest.
//! With the default ranges that sum is below half a level by construction
//! (`phongc_host::default_range`), which the test checks too.
//!
//! f32 summation over N lights: every term is non-negative, so rounding each partial sum
//! adds a relative 2⁻²⁴ of at most the clamped total per addition, 1000 · 2⁻²⁴ · 255 <
//! 0.02 levels at N = 1,000; the per-light error is the existing bound's 2 · lights.

use glam::{DMat4, DVec3, DVec4};
use phongc::program::{LightSource, Scene};
use phongc_gpu::lights::light_record;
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

/// A scene's lights with the ranges the renderer gives them (computed once: the checks
/// below ask at every pixel).
struct Cut<'a> {
    scene: &'a Scene,
    /// Each light's range as its record holds it; `None`: everywhere.
    ranges: Vec<Option<f64>>,
    textures: phongc_reference::sampling::Textures,
}

impl<'a> Cut<'a> {
    fn new(scene: &'a Scene) -> Self {
        let n = scene.lights.len();
        Cut {
            scene,
            ranges: scene
                .lights
                .iter()
                .map(|light| light_record(light, n, DVec3::ZERO).range())
                .collect(),
            textures: phongc_reference::sampling::Textures::for_scene(scene).expect("no textures"),
        }
    }

    /// What the cut may leave out at world point `p`, in [0, 1] units: the bound of every
    /// light whose range `p` is beyond (by the shader's f32 comparison, so a light within
    /// rounding of its range counts).
    fn at(&self, p: DVec3) -> f64 {
        self.scene
            .lights
            .iter()
            .zip(&self.ranges)
            .map(|(light, range)| {
                let (
                    LightSource::Point {
                        position,
                        attenuation: [c, l, q],
                        ..
                    },
                    Some(range),
                ) = (light.source, *range)
                else {
                    return 0.0;
                };
                let d = DVec3::from(position).distance(p);
                if d < range * (1.0 - 1e-5) {
                    return 0.0;
                }
                let brightest = phongc_host::LightColors {
                    ambient: light.colors.ambient,
                    diffuse: light.colors.diffuse,
                    specular: light.colors.specular,
                }
                .brightest();
                brightest / (c + l * d + q * d * d)
            })
            .sum()
    }
}

/// Where each pixel's ray meets a floor (the plane y = 0), for the pixels showing one.
fn floor_points(scene: &Scene, frame: &phongc_reference::Frame) -> Vec<Option<DVec3>> {
    let camera = phongc_scene::camera_matrices(&scene.camera, SIZE, SIZE);
    let inverse: DMat4 = camera.view_projection.inverse();
    (0..(SIZE * SIZE) as usize)
        .map(|i| {
            let object = frame.object[i];
            if object == phongc_reference::BACKGROUND
                || scene.objects[object as usize].mesh != phongc::program::Mesh::Plane
            {
                return None;
            }
            let (x, y) = (
                (i as u32 % SIZE) as f64 + 0.5,
                (i as u32 / SIZE) as f64 + 0.5,
            );
            let ndc = (
                2.0 * x / f64::from(SIZE) - 1.0,
                1.0 - 2.0 * y / f64::from(SIZE),
            );
            let unproject = |z: f64| {
                let p = inverse * DVec4::new(ndc.0, ndc.1, z, 1.0);
                p.truncate() / p.w
            };
            let (near, far) = (unproject(0.0), unproject(1.0));
            let t = near.y / (near.y - far.y);
            Some(near + (far - near) * t)
        })
        .collect()
}

impl Cut<'_> {
    /// The reference's colour at floor point `p` of `object` with only the lights whose
    /// range reaches `p` (what the dynamic shader sums there); `None` where a light is
    /// within f32 rounding of its range, so that either answer is right.
    fn reference_within_ranges(&self, object: usize, p: DVec3) -> Option<DVec3> {
        let scene = self.scene;
        let mut reaching = Vec::new();
        for (light, range) in scene.lights.iter().zip(&self.ranges) {
            match (light.source, *range) {
                (LightSource::Point { position, .. }, Some(range)) => {
                    let d = DVec3::from(position).distance(p);
                    if (d - range).abs() <= 1e-4 * range {
                        return None;
                    }
                    if d <= range {
                        reaching.push(light.clone());
                    }
                }
                _ => reaching.push(light.clone()),
            }
        }
        let env = phongc_reference::lighting::Environment {
            ambient: DVec3::from(scene.ambient),
            lights: &reaching,
            viewer: scene.viewer,
            eye: DVec3::from(scene.camera.eye),
            view_vector: DVec3::from(scene.camera.eye) - DVec3::from(scene.camera.target),
            textures: &self.textures,
            pick: phongc_reference::sampling::Pick::Middle,
            exponent_pick: phongc_reference::sampling::Pick::Middle,
        };
        let o = &scene.objects[object];
        Some(phongc_reference::lighting::shade(
            &o.material,
            o.model,
            o.specular,
            o.power,
            &env,
            &phongc_reference::lighting::SurfacePoint {
                position: p,
                normal: DVec3::Y,
                vertex_color: DVec3::ONE,
                uv: glam::DVec2::ZERO,
                footprint: None,
            },
        ))
    }

    /// The cut bound of each pixel: on a floor, at `floors`' point (where its ray meets
    /// the plane y = 0); on a ball, its vertices' largest; zero on the background.
    fn per_pixel(&self, frame: &phongc_reference::Frame, floors: &[Option<DVec3>]) -> Vec<f64> {
        let per_object: Vec<Option<f64>> = self
            .scene
            .objects
            .iter()
            .map(|o| match o.mesh {
                phongc::program::Mesh::Plane => None,
                _ => {
                    let mesh = phongc_scene::build_mesh(&o.mesh);
                    let model = phongc_scene::object_matrix(o);
                    Some(
                        mesh.positions
                            .iter()
                            .map(|v| self.at(model.transform_point3(DVec3::from(v.map(f64::from)))))
                            .fold(0.0, f64::max),
                    )
                }
            })
            .collect();
        floors
            .iter()
            .enumerate()
            .map(|(i, floor)| match (floor, frame.object[i]) {
                (Some(p), _) => self.at(*p),
                (None, phongc_reference::BACKGROUND) => 0.0,
                (None, object) => per_object[object as usize].unwrap_or(0.0),
            })
            .collect()
    }
}

/// Renders `scene` on the GPU and the CPU and checks every compared pixel against the
/// derived bound; returns the largest cut bound, in levels.
fn assert_matches_reference(scene: &Scene, what: &str) -> f64 {
    let gpu = gpu();
    let check = phongc_render::cross_check(&gpu, scene, SIZE, SIZE)
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let frame = phongc_reference::render(scene, SIZE, SIZE).expect("no textures");
    let floats = phongc_render::render_gpu::<phongc_gpu::Rgba32Float>(&gpu, scene, SIZE, SIZE)
        .unwrap_or_else(|e| panic!("{what}: {e}"))
        .image;
    let ranged = Cut::new(scene);
    let floors = floor_points(scene, &frame);
    let cut = ranged.per_pixel(&frame, &floors);
    let interior = phongc_render::away_from_silhouettes(&frame);
    let n_max = scene
        .objects
        .iter()
        .map(|o| o.material.shininess)
        .fold(0.0, f64::max);
    let lights = scene.lights.len() as f64;
    let float_bound = 255.0 * 16.0 * f64::from(f32::EPSILON) * (n_max + 1.0 + 2.0 * lights)
        + 255.0 * lights * f64::from(f32::EPSILON) / 2.0;
    let mut worst_cut: f64 = 0.0;
    let mut cut_pixels = 0;
    let (mut exact, mut exact_worst) = (0, 0.0f64);
    for i in (0..cut.len()).filter(|&i| check.mask[i]) {
        // On a floor, the reference with the lights that reach the point is what the
        // shader sums: the f32 bound alone holds there.
        if interior[i]
            && let Some(p) = floors[i]
            && let Some(expected) = ranged.reference_within_ranges(frame.object[i] as usize, p)
        {
            exact += 1;
            for c in 0..3 {
                let d = (f64::from(floats[4 * i + c]) - expected[c]).abs() * 255.0;
                exact_worst = exact_worst.max(d);
                assert!(
                    d <= float_bound,
                    "{what}: floor pixel {i} channel {c}: {d:.4} levels from the reference of the lights in range, over {float_bound:.4}"
                );
            }
        }
        let cut_levels = 255.0 * cut[i];
        worst_cut = worst_cut.max(cut_levels);
        cut_pixels += usize::from(cut_levels > 0.0);
        for c in 0..3 {
            let reference = frame.color[i][c];
            let gpu8 = check.gpu.data[4 * i + c];
            let cpu8 = check.cpu.data[4 * i + c];
            let allowed = f64::from(Bound::CROSS_CHECK.max_levels) + cut_levels.ceil();
            assert!(
                f64::from(gpu8.abs_diff(cpu8)) <= allowed,
                "{what}: pixel {i} channel {c}: GPU {gpu8}, CPU {cpu8}, at most {allowed} allowed (cut {cut_levels:.3} levels)"
            );
            if interior[i] {
                let d = (f64::from(floats[4 * i + c]) - reference).abs() * 255.0;
                assert!(
                    d <= float_bound + cut_levels,
                    "{what}: pixel {i} channel {c}: the float target is {d:.4} levels off, over {float_bound:.4} + a cut of {cut_levels:.4}"
                );
            }
        }
    }
    // Where nothing is cut, the shipped scenes' bound holds as it is.
    let uncut = check
        .mask
        .iter()
        .zip(&cut)
        .map(|(&m, &c)| m && c == 0.0)
        .collect::<Vec<_>>();
    let levels = phongc_image::compare(&check.gpu.data, &check.cpu.data, &uncut);
    let failures = if levels.compared == 0 {
        Vec::new()
    } else {
        judge(
            &levels,
            0,
            Some(&check.coverage),
            &Bound {
                min_compared_share: 0.0,
                ..Bound::CROSS_CHECK
            },
        )
    };
    assert!(failures.is_empty(), "{what}: {failures:?}");
    println!(
        "{what}: {} lights, compared {} px, max {} levels, largest cut bound {worst_cut:.3} levels on {cut_pixels} px; {exact} floor px against the lights in range: worst {exact_worst:.4} levels (bound {float_bound:.4})",
        scene.lights.len(),
        check.levels.compared,
        check.levels.max_abs
    );
    assert!(
        exact > 1000,
        "{what}: only {exact} floor pixels checked exactly"
    );
    worst_cut
}

fn lights(n: usize, seed: u64, short: bool) -> Vec<String> {
    let mut rng = XorShift(seed);
    (0..n).map(|i| light_text(i, &mut rng, short)).collect()
}

#[test]
fn one_nine_hundred_and_a_thousand_lights_match_the_reference() {
    for n in [1, 9, 100, 1000] {
        let scene = checked_scene(&scene_text(&lights(n, 0x5eed + n as u64, false)));
        let cut = assert_matches_reference(&scene, &format!("{n} lights, default ranges"));
        assert!(
            cut < 0.5,
            "{n} lights: default ranges leave out {cut} levels, over half a level"
        );
    }
}

#[test]
fn short_ranges_are_cut_per_cluster_and_object_within_the_derived_bound() {
    for n in [9, 100, 1000] {
        let scene = checked_scene(&scene_text(&lights(n, 0xc0ffee + n as u64, true)));
        let cut = assert_matches_reference(&scene, &format!("{n} lights, short ranges"));
        assert!(
            cut > 0.0,
            "{n} lights: nothing was cut, the test tests no cut"
        );
    }
}

#[test]
fn a_thousand_lights_at_one_point() {
    let one = "light l{i} { position = (1, 0.8, 0.5); color = rgb(0.002, 0.0015, 0.001); attenuation = (1, 0.2, 0.5) }";
    let lights: Vec<String> = (0..1000)
        .map(|i| one.replace("{i}", &i.to_string()))
        .collect();
    let scene = checked_scene(&scene_text(&lights));
    assert_matches_reference(&scene, "1000 lights at one point");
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
    assert_matches_reference(&scene, "cluster boundary and grazing sphere");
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
