//! The example engine, built on phongc-build's generated bindings: its render is the one
//! `phongc render` draws on the same driver, bit for bit, and matches the CPU reference
//! within the cross-check tolerance; the generated scenes are the program's; and the
//! bindings equal what the compiler reports at run time (so the compile-time layout
//! asserts checked the real thing).

use phongc_example_engine::shaders;

/// How many RGBA8 pixels of `a` and `b` are not the same bytes.
fn differing_pixels(a: &[u8], b: &[u8]) -> usize {
    assert_eq!(a.len(), b.len());
    a.chunks(4).zip(b.chunks(4)).filter(|(a, b)| a != b).count()
}

/// The engine's program as the compiler checks it: the scenes the generated module holds.
fn program_scene(name: &str) -> phongc::program::Scene {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let compilation = phongc::compile(phongc::load_sources(&[dir]).expect("the shaders read"));
    let program = compilation.program().expect("the shaders check");
    program.scene(name).expect("the scene").clone()
}

#[test]
fn the_engine_draws_what_phongc_render_draws_and_the_cpu_reference_agrees() {
    let (width, height) = (320, 180);
    let ours = phongc_example_engine::render(width, height)
        .unwrap_or_else(|e| panic!("this test needs a Vulkan adapter: {e}"));
    let scene = program_scene("gallery");
    let gpu = phongc_gpu::Gpu::new().expect("a Vulkan adapter");
    let theirs = phongc_render::render_gpu::<phongc_gpu::Rgba8>(&gpu, &scene, width, height)
        .unwrap()
        .image;
    let differing = ours
        .chunks(4)
        .zip(theirs.chunks(4))
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(
        differing, 0,
        "{differing} pixels differ from phongc's renderer on the same driver"
    );

    let frame = phongc_reference::render(&scene, width, height).unwrap();
    let cpu = phongc_render::frame_rgba8(&frame);
    // The engine draws no primitive ids, so it is compared where the reference's answer
    // does not depend on rounding (which is where the id-based cross-check finds the two
    // renderers drawing the same triangle).
    let mask = phongc_render::reference_mask(&frame);
    let c = phongc_image::compare(&ours, &cpu.data, &mask);
    let covered = frame
        .object
        .iter()
        .filter(|&&o| o != phongc_reference::BACKGROUND)
        .count();
    println!(
        "compared {} px: max {} levels, {:.4}% over 1 level",
        c.compared,
        c.max_abs,
        100.0 * c.share_over_one
    );
    let failures = phongc_render::judge(&c, covered, None, &phongc_render::Bound::CROSS_CHECK);
    assert!(failures.is_empty(), "{failures:?}");
}

/// Every generated scene is the program's: its camera, colours, lights, transforms, the
/// files its textures sample and its meshes' bytes (as phongc's renderers build them).
#[test]
fn the_generated_scenes_are_the_programs() {
    use shaders::scenes;
    fn f32_bytes<const N: usize>(values: &[[f32; N]]) -> Vec<u8> {
        values
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect()
    }
    for generated in [&scenes::GALLERY, &scenes::LAMPS] {
        let scene = program_scene(generated.name);
        let c = &scene.camera;
        assert_eq!(
            generated.camera,
            scenes::Camera {
                eye: c.eye,
                target: c.target,
                up: c.up,
                fov_y_degrees: c.fov_degrees,
                near: c.near,
                far: c.far,
            }
        );
        assert_eq!(
            (generated.ambient, generated.background),
            (scene.ambient, scene.background)
        );
        assert_eq!(generated.lights.len(), scene.lights.len());
        for (g, l) in generated.lights.iter().zip(&scene.lights) {
            assert_eq!((g.name, g.range), (l.name.as_str(), l.range));
            assert_eq!(g.host(), phongc_gpu::lights::host_light(l));
        }
        assert_eq!(generated.objects.len(), scene.objects.len());
        for (g, o) in generated.objects.iter().zip(&scene.objects) {
            let t = o.transform;
            assert_eq!(g.name, o.name);
            assert_eq!(g.shader.name(), format!("{}.{}", scene.name, o.name));
            assert_eq!(
                g.transform,
                scenes::Transform {
                    translate: phongc_scene::object_translate(o),
                    rotate_degrees: t.rotate_degrees,
                    scale: t.scale,
                }
            );
            assert_eq!(g.translucent, o.is_translucent());
            let mesh = phongc_scene::build_mesh(&o.mesh);
            assert_eq!(g.mesh.positions, f32_bytes(&mesh.positions));
            assert_eq!(g.mesh.normals, f32_bytes(&mesh.normals));
            assert_eq!(g.mesh.colors, f32_bytes(&mesh.colors));
            assert_eq!(g.mesh.uvs, f32_bytes(&mesh.uvs));
            let indices: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
            assert_eq!(g.mesh.indices, indices);
            assert_eq!(
                (g.mesh.vertex_count, g.mesh.index_count),
                (mesh.positions.len() as u32, mesh.indices.len() as u32)
            );
        }
    }
}

/// How the generated constants of one module disagree with the WGSL it ships, read by
/// naga on its own: vertex inputs against `vs_main`'s located arguments, each uniform
/// struct's Rust size against naga's layout of the global at that binding, and
/// `TWO_SIDED` against whether the code reads `front_facing`. Empty when they agree.
fn disagreements(
    wgsl: &str,
    inputs: &[(u32, &str, u32)],
    uniforms: &[(u32, usize)],
    two_sided: bool,
) -> Vec<String> {
    let module = naga::front::wgsl::parse_str(wgsl).expect("the shipped WGSL parses");
    let mut found = Vec::new();
    let vs = module.entry_points.iter().find(|e| e.name == "vs_main");
    let vs = vs.expect("a vertex entry point");
    let mut arguments: Vec<(u32, u32)> = vs
        .function
        .arguments
        .iter()
        .filter_map(|a| match (&a.binding, &module.types[a.ty].inner) {
            (
                Some(naga::Binding::Location { location, .. }),
                naga::TypeInner::Vector { size, .. },
            ) => Some((*location, *size as u32)),
            _ => None,
        })
        .collect();
    arguments.sort_unstable();
    let mut declared: Vec<(u32, u32)> = inputs.iter().map(|&(l, _, n)| (l, n)).collect();
    declared.sort_unstable();
    if arguments != declared {
        found.push(format!(
            "vertex inputs {declared:?}, the WGSL reads {arguments:?}"
        ));
    }
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).expect("a layout");
    for &(binding, size) in uniforms {
        let global = module.global_variables.iter().find(|(_, g)| {
            g.space == naga::AddressSpace::Uniform
                && g.binding
                    .as_ref()
                    .is_some_and(|b| b.group == 0 && b.binding == binding)
        });
        match global {
            Some((_, g)) if layouter[g.ty].size as usize == size => {}
            Some((_, g)) => found.push(format!(
                "binding {binding}: the Rust struct is {size} bytes, the WGSL's {}",
                layouter[g.ty].size
            )),
            None => found.push(format!("binding {binding}: no uniform in the WGSL")),
        }
    }
    if wgsl.contains("@builtin(front_facing)") != two_sided {
        found.push(format!("TWO_SIDED is {two_sided}, the WGSL disagrees"));
    }
    found
}

/// The generated bindings agree with the shader code they ship, as naga reads it, and a
/// binding changed in any of the ways checked is caught.
#[test]
fn generated_bindings_agree_with_the_shipped_wgsl() {
    macro_rules! check {
        ($m:ident) => {{
            use shaders::$m as m;
            let uniforms = [
                (m::CAMERA_BINDING, std::mem::size_of::<m::Camera>()),
                (m::LIGHTS_BINDING, std::mem::size_of::<m::Lights>()),
            ];
            let found = disagreements(m::WGSL, m::VERTEX_INPUTS, &uniforms, m::TWO_SIDED);
            assert!(found.is_empty(), "{}: {found:?}", m::NAME);
            // Mutations of each checked binding are caught.
            let mut moved = m::VERTEX_INPUTS.to_vec();
            moved[0].0 += 7;
            assert!(!disagreements(m::WGSL, &moved, &uniforms, m::TWO_SIDED).is_empty());
            let mut padded = uniforms;
            padded[1].1 += 16;
            assert!(!disagreements(m::WGSL, m::VERTEX_INPUTS, &padded, m::TWO_SIDED).is_empty());
            assert!(!disagreements(m::WGSL, m::VERTEX_INPUTS, &uniforms, !m::TWO_SIDED).is_empty());
            assert_eq!(m::SPIRV[0], 0x0723_0203, "{}: SPIR-V magic", m::NAME);
            assert_eq!(m::VERTEX_ENTRY, "vs_main");
        }};
    }
    check!(gallery_ball);
    check!(gallery_ring);
    check!(gallery_block);
    check!(fixed_function_light);
    const { assert!(shaders::fixed_function_light::TWO_SIDED) };
    const { assert!(shaders::fixed_function_light::TRANSLUCENT) };
    const { assert!(!shaders::gallery_ball::TWO_SIDED && !shaders::gallery_ball::TRANSLUCENT) };
    // The ball's ruby as Kilgard's table gives it (0.6 × 128), not the compiler's
    // own word for it.
    assert_eq!(shaders::gallery_ball::material::SHININESS, 76.8);
    assert_eq!(shaders::gallery_ring::vertex_buffer_layouts().len(), 2);
}

/// Hundreds of lamps move between frames through the engine's own host code (records and
/// cluster lists from `phongc_host`, bound through the generated modules): each frame is
/// what phongc's renderer draws for the same lights on the same driver, bit for bit.
#[test]
fn hundreds_of_moving_lamps_draw_what_phongc_draws() {
    use phongc_example_engine::lamps::{LampsRenderer, lamps_at};
    let size = 192;
    let mut engine = LampsRenderer::new(size, size)
        .unwrap_or_else(|e| panic!("this test needs a Vulkan adapter: {e}"));
    let gpu = phongc_gpu::Gpu::new().expect("a Vulkan adapter");
    let base = program_scene("lamps");
    let mut previous: Option<Vec<u8>> = None;
    for (frame, count) in [(0, 400), (9, 400), (20, 150)] {
        let lamps = lamps_at(frame, count);
        let ours = engine.frame(&lamps).unwrap();
        // The scene as phongc's own renderers take it, with this frame's lamps as lights.
        let mut scene = base.clone();
        scene.lights.extend(
            lamps
                .iter()
                .enumerate()
                .map(|(i, l)| phongc::program::Light {
                    name: format!("lamp{i}"),
                    colors: phongc::program::LightColors::single(l.color),
                    source: phongc::program::LightSource::Point {
                        position: l.position,
                        attenuation: l.attenuation,
                        spot: None,
                    },
                    range: Some(l.range),
                }),
        );
        let theirs = phongc_render::render_gpu::<phongc_gpu::Rgba8>(&gpu, &scene, size, size)
            .unwrap()
            .image;
        let differing = differing_pixels(&ours, &theirs);
        assert_eq!(
            differing, 0,
            "frame {frame}, {count} lamps: {differing} pixels differ from phongc's renderer"
        );
        assert!(
            previous.as_ref() != Some(&ours),
            "frame {frame}: the lamps moved"
        );
        previous = Some(ours);
    }
}

/// What a host reads of a textured shader and its material without the compiler: the
/// sampler as phongc samples, the texture file, and an interleaved vertex of exactly the
/// inputs the shader reads (position, normal and UV: 32 bytes, at the offsets naga gives
/// the locations).
#[test]
fn a_textured_module_names_its_sampler_its_texture_and_an_interleaved_vertex() {
    use shaders::banded_phong as m;
    assert_eq!(m::SAMPLER.mag_filter, wgpu::FilterMode::Linear);
    assert_eq!(m::SAMPLER.address_mode_u, wgpu::AddressMode::Repeat);
    let texture = shaders::materials::BANDED
        .diffuse_texture
        .expect("textured kd");
    assert!(texture.ends_with("bands.png"), "{texture}");
    assert_eq!(
        shaders::materials::BANDED.diffuse,
        [0.8; 3],
        "the texture's scale"
    );
    // A shader outside a scene is `output = linear`: its colour map is uploaded as
    // stored, in half floats (the manifest's `texel_format`).
    assert_eq!(m::DIFFUSE_TEXTURE_FORMAT, "rgba16float");
    assert_eq!(std::mem::size_of::<m::Vertex>(), 32);
    let [Some(layout)] = m::interleaved_vertex_buffer_layouts() else {
        panic!("one buffer");
    };
    assert_eq!(layout.array_stride, 32);
    let locations: Vec<(u32, u64)> = layout
        .attributes
        .iter()
        .map(|a| (a.shader_location, a.offset))
        .collect();
    assert_eq!(locations, [(0, 0), (1, 12), (3, 24)]);
    // Every location the module reads, and no other.
    let read: Vec<u32> = m::VERTEX_INPUTS.iter().map(|i| i.0).collect();
    assert_eq!(read, [0, 1, 3]);
}
