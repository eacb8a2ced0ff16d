//! The example engine, built on phongc-build's generated bindings: its render matches the
//! CPU reference within the cross-check tolerance, and the bindings equal what the
//! compiler reports at run time (so the compile-time layout asserts checked the real thing).

use phongc_example_engine::shaders;

#[test]
fn the_engine_renders_what_the_cpu_reference_renders() {
    let (width, height) = (320, 180);
    let gpu = phongc_example_engine::render(width, height)
        .unwrap_or_else(|e| panic!("this test needs a Vulkan adapter: {e}"));
    let scene = phongc_example_engine::scene().unwrap();
    let frame = phongc_reference::render(&scene, width, height).unwrap();
    let cpu = phongc_render::frame_rgba8(&frame);
    // The engine draws no primitive ids, so it is compared where the reference's answer
    // does not depend on rounding (which is where the id-based cross-check finds the two
    // renderers drawing the same triangle).
    let mask = phongc_render::reference_mask(&frame);
    let c = phongc_image::compare(&gpu, &cpu.data, &mask);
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
    use phongc_render::tolerance::{MAX_LEVELS, MIN_COMPARED_SHARE, MIN_SHARE_WITHIN_ONE};
    assert!(
        c.compared as f64 >= MIN_COMPARED_SHARE * covered as f64 && c.compared > 5000,
        "only {} of {covered} pixels compared",
        c.compared
    );
    assert!(
        c.max_abs <= MAX_LEVELS,
        "a pixel is {} levels off",
        c.max_abs
    );
    assert!(
        1.0 - c.share_over_one >= MIN_SHARE_WITHIN_ONE,
        "{:.4}% over 1 level",
        100.0 * c.share_over_one
    );
}

#[test]
fn generated_bindings_equal_the_compilers_reflection() {
    let compilation = phongc::compile_str("gallery.phong", phongc_example_engine::SCENE_SOURCE);
    let compiled = compilation.shaders().unwrap();
    let find = |name: &str| compiled.iter().find(|s| s.name() == name).unwrap();
    macro_rules! check {
        ($m:ident) => {{
            let shader = find(shaders::$m::NAME);
            assert_eq!(shaders::$m::WGSL, shader.wgsl().unwrap());
            assert_eq!(shaders::$m::SPIRV, shader.spirv().unwrap().as_slice());
            assert_eq!(shaders::$m::VARIANT_KEY, shader.plan.variant_key());
            let interface = shader.plan.interface();
            let inputs: Vec<(u32, &str, u32)> = interface
                .vertex_inputs
                .iter()
                .map(|v| (v.location, v.name, v.format.components()))
                .collect();
            assert_eq!(shaders::$m::VERTEX_INPUTS, inputs.as_slice());
            let size =
                |binding: u32| interface.binding(binding).unwrap().layout().unwrap().size as usize;
            assert_eq!(
                std::mem::size_of::<shaders::$m::Camera>(),
                size(shaders::$m::CAMERA_BINDING)
            );
            assert_eq!(
                std::mem::size_of::<shaders::$m::Lights>(),
                size(shaders::$m::LIGHTS_BINDING)
            );
            // The WGSL the engine hands to wgpu is valid.
            let module = naga::front::wgsl::parse_str(shaders::$m::WGSL).unwrap();
            naga::valid::Validator::new(Default::default(), Default::default())
                .validate(&module)
                .unwrap();
        }};
    }
    check!(gallery_ball);
    check!(gallery_ring);
    check!(gallery_block);
    check!(fixed_function_light);
    const { assert!(shaders::fixed_function_light::TWO_SIDED) };
    const { assert!(shaders::fixed_function_light::TRANSLUCENT) };
    const { assert!(!shaders::gallery_ball::TWO_SIDED && !shaders::gallery_ball::TRANSLUCENT) };
    assert_eq!(shaders::gallery_ball::material::SHININESS, 76.8);
    assert_eq!(shaders::gallery_ring::vertex_buffer_layouts().len(), 2);
}
