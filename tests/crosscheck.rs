//! Every scene shipped in `shaders/`, rendered with the generated shaders through wgpu on
//! a real Vulkan driver (lavapipe where there is no GPU) and with the CPU reference:
//! within 1 level (of 255) on ≥ 99.9% of the compared pixels and never more than 2.
//! The Rgba32Float target's distance from the f64 reference is reported as well.
//!
//! Pixels next to a silhouette, and for flat shading next to a triangle edge, are not
//! compared: there the two rasterizers may place an edge a fraction of a pixel apart and
//! the colour jumps (see `phongc_render::comparison_mask`).
//!
//! The 8-bit tolerance is the quantization itself: a value within the float error of a
//! rounding boundary may land on the other side (1 level). The float target's bound is
//! derived from f32 accuracy: the specular cosine x comes out of two normalizations
//! (`inverseSqrt` 2 ULP, division 2.5 ULP, products 0.5 ULP each), a dot product and an
//! interpolation, at most about 16 ULP of 1 (16 · 2⁻²³). `pow` turns an absolute error δ in
//! x into at most n · δ (d(xⁿ)/dx ≤ n on [0, 1]); each light's diffuse term and the
//! interpolation add about δ each. So per channel the float error is at most
//! 255 · 16 · 2⁻²³ · (n_max + 1 + 2 · lights) levels.

use phongc_gpu::Gpu;
use phongc_tests::repo_root;

fn gpu() -> Gpu {
    Gpu::new().unwrap_or_else(|e| {
        panic!(
            "this test needs a Vulkan adapter: {e}\n\
             On Debian: apt-get install mesa-vulkan-drivers libvulkan1 (the README's test command does)"
        )
    })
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
        let shaders = compilation.shaders().unwrap();
        for scene in &compilation.program().unwrap().scenes {
            let check = phongc_render::cross_check(&gpu, scene, &shaders, 512, 512)
                .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
            let l = &check.levels;
            println!(
                "{:<16} compared {:>6} px  max {} levels  >1 level {:.4}%  PSNR {:.1} dB  float target max {:.4} mean {:.6} levels",
                scene.name,
                l.compared,
                l.max_abs,
                100.0 * l.share_over_one,
                l.psnr,
                check.float_max_levels,
                check.float_mean_levels
            );
            assert!(
                l.compared > 1000,
                "{}: only {} pixels compared",
                scene.name,
                l.compared
            );
            assert!(
                l.max_abs <= 2,
                "{}: a pixel is {} levels off",
                scene.name,
                l.max_abs
            );
            assert!(
                l.share_over_one <= 0.001,
                "{}: {:.4}% of pixels over 1 level",
                scene.name,
                100.0 * l.share_over_one
            );
            let n_max = scene
                .objects
                .iter()
                .map(|o| o.material.shininess)
                .fold(0.0, f64::max);
            let bound = 255.0
                * 16.0
                * f64::from(f32::EPSILON)
                * (n_max + 1.0 + 2.0 * scene.lights.len() as f64);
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
