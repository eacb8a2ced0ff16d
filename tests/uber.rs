//! The uber-shader (one shader, every feature behind run-time flags) renders every shipped
//! scene like the specialised shaders: within 1 level (of 255) on every pixel.
//!
//! Both renders run on the same device with the same vertex positions and matrices, so
//! coverage is identical and every pixel is compared. The two shaders evaluate the same
//! equation with the same f32 guards, in a different order (the uber-shader computes H
//! per pixel where the specialised one may take it per frame from the host, and sums terms
//! it does not know are zero), so their float results differ by a few ULP; after rounding
//! to 8 bits that is at most 1 level where a value lies next to a rounding boundary.

use phongc_gpu::Rgba8;
use phongc_tests::{gpu, repo_root};

#[test]
fn uber_shader_renders_every_shipped_scene_within_one_level() {
    let gpu = gpu();
    let uber = phongc::compile_uber().expect("the uber-shader validates");
    let files = phongc::phong_files(&[repo_root().join("shaders")]).unwrap();
    let (mut scenes, mut refused) = (0, 0);
    for file in files {
        let compilation =
            phongc::compile(phongc::load_sources(std::slice::from_ref(&file)).unwrap());
        for scene in &compilation.program().unwrap().scenes {
            let size = 256;
            let specialised = phongc_render::render_gpu::<Rgba8>(&gpu, scene, size, size)
                .unwrap()
                .image;
            // Its colour maps are bound read as stored: an `output = srgb` scene with maps is
            // refused, not drawn otherwise; so is a cut-out (it has no alpha test).
            let srgb_maps = scene.output == phongc::program::Output::Srgb
                && scene.objects.iter().any(|o| o.is_textured());
            let cutout = scene.objects.iter().any(|o| o.is_cutout());
            let uber_image =
                match phongc_render::uber_renderer::<Rgba8>(&gpu, scene, &uber, size, size) {
                    Ok(renderer) => renderer.draw().unwrap(),
                    Err(phongc_render::RenderError::UberUnsupported(_)) if srgb_maps || cutout => {
                        refused += 1;
                        continue;
                    }
                    Err(e) => panic!("{}: {e}", scene.name),
                };
            assert!(
                !srgb_maps && !cutout,
                "{}: an sRGB scene's maps drawn as stored, or a cut-out drawn whole",
                scene.name
            );
            // Same positions and matrices on one device: every pixel is compared, but for
            // those whose texture level of detail Vulkan leaves to the device (the uber-
            // shader passes its derivatives explicitly, the specialised ones take them
            // implicitly, and a device may compute the two differently).
            let every = if scene.objects.iter().any(|o| o.is_textured()) {
                let frame = phongc_reference::render(scene, size, size).unwrap();
                frame.lod_undecided.iter().map(|&u| !u).collect()
            } else {
                vec![true; (size * size) as usize]
            };
            let levels = phongc_image::compare(&specialised, &uber_image, &every);
            let lit = specialised
                .chunks(4)
                .filter(|p| p[..3] != [0, 0, 0])
                .count();
            println!(
                "{:<16} max {} levels over {lit} non-black pixels",
                scene.name, levels.max_abs
            );
            assert!(lit > 1000, "{}: only {lit} pixels drawn", scene.name);
            let failures = phongc_render::judge(
                &levels,
                every.len(),
                None,
                &phongc_render::Bound::SAME_IMAGE,
            );
            assert!(failures.is_empty(), "{}: {failures:?}", scene.name);
            scenes += 1;
        }
    }
    assert!(scenes >= 9, "only {scenes} scenes found");
    assert_eq!(
        refused, 2,
        "the shipped sRGB textured scene and the cut-out scene are refused"
    );
}
