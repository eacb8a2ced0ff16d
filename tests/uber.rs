//! The uber-shader (one shader, every feature behind run-time flags) renders every shipped
//! scene like the specialised shaders: within 1 level (of 255) on every pixel.
//!
//! Both renders run on the same device with the same vertex positions and matrices, so
//! coverage is identical and every pixel is compared. The two shaders evaluate the same
//! equation with the same f32 guards, in a different order (the uber-shader computes H
//! per pixel where the specialised one may take it per frame from the host, and sums terms
//! it does not know are zero), so their float results differ by a few ULP; after rounding
//! to 8 bits that is at most 1 level where a value lies next to a rounding boundary.

use phongc_gpu::{ColorFormat, GpuImage};
use phongc_tests::{gpu, repo_root};

fn rgba8(image: GpuImage) -> Vec<u8> {
    match image {
        GpuImage::Rgba8(bytes) => bytes,
        GpuImage::Rgba32Float(_) => unreachable!("rendered to Rgba8"),
    }
}

#[test]
fn uber_shader_renders_every_shipped_scene_within_one_level() {
    let gpu = gpu();
    let uber = phongc::compile_uber().expect("the uber-shader validates");
    let files = phongc::phong_files(&[repo_root().join("shaders")]).unwrap();
    let mut scenes = 0;
    for file in files {
        let compilation =
            phongc::compile(phongc::load_sources(std::slice::from_ref(&file)).unwrap());
        let shaders = compilation.shaders().unwrap();
        for scene in &compilation.program().unwrap().scenes {
            let (size, format) = (256, ColorFormat::Rgba8);
            let specialised =
                phongc_render::render_gpu(&gpu, scene, &shaders, size, size, format).unwrap();
            let specialised = rgba8(specialised.image);
            let uber_image = phongc_render::uber_renderer(&gpu, scene, &uber, size, size, format)
                .unwrap()
                .draw()
                .unwrap();
            let uber_image = rgba8(uber_image);
            let worst = specialised
                .iter()
                .zip(&uber_image)
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap_or(0);
            let lit = specialised
                .chunks(4)
                .filter(|p| p[..3] != [0, 0, 0])
                .count();
            println!(
                "{:<16} max {worst} levels over {lit} non-black pixels",
                scene.name
            );
            assert!(lit > 1000, "{}: only {lit} pixels drawn", scene.name);
            assert!(
                worst <= 1,
                "{}: uber-shader differs by {worst} levels",
                scene.name
            );
            scenes += 1;
        }
    }
    assert!(scenes >= 9, "only {scenes} scenes found");
}
