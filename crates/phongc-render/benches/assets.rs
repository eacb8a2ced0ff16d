//! What real assets cost (issue 23): decoding a texture and generating its mip chain, per
//! megapixel, as `check` (its header) and both renderers (its texels, its levels) do; and the frame time of a real asset with its
//! colour map against the same asset without it, and of a multi-material asset drawn part
//! by part against the same mesh in one material. Medians of interleaved warm frames at
//! 512², in one run, reading the image back included.
//!
//! Run: `cargo bench -p phongc-render --bench assets` (`-- quick` for fewer repeats).

use phongc_gpu::{Gpu, Rgba8};
use std::path::{Path, PathBuf};
use std::time::Instant;

const SIZE: u32 = 512;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/corpus")
}

/// A `side`² image of smooth gradients and noise (what photographs compress like).
fn test_image(side: u32) -> image::RgbaImage {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    image::RgbaImage::from_fn(side, side, |x, y| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let noise = (state >> 59) as u8;
        let r = ((x * 255) / side) as u8;
        let g = ((y * 255) / side) as u8;
        image::Rgba([r.wrapping_add(noise), g, r ^ g, 255])
    })
}

fn time_ms(repeats: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..repeats)
            .map(|_| {
                let s = Instant::now();
                f();
                s.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    )
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let repeats = if quick { 3 } else { 11 };
    let dir = std::env::temp_dir().join(format!("phongc-bench-assets-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");

    println!(
        "| image | size | header (check) | decode | per megapixel | mip chain | per megapixel |"
    );
    println!("|---|---|---|---|---|---|---|");
    let side = 2048;
    let generated = test_image(side);
    let png = dir.join("noise.png");
    let jpeg = dir.join("noise.jpg");
    generated.save(&png).expect("writes the PNG");
    image::DynamicImage::ImageRgba8(generated)
        .into_rgb8()
        .save(&jpeg)
        .expect("writes the JPEG");
    let files = [
        (png, format!("{side}² PNG (generated)")),
        (jpeg, format!("{side}² JPEG (generated)")),
        (
            corpus().join("mtl/fuze uv.jpg"),
            "fuze uv.jpg (corpus)".into(),
        ),
    ];
    for (path, name) in &files {
        let (w, h) = phongc_mesh::texture::texture_size(path).expect("an image");
        let header = time_ms(repeats, || {
            phongc_mesh::texture::texture_size(path).expect("an image");
        });
        let decode = time_ms(repeats, || {
            phongc_mesh::texture::load_texture(path).expect("decodes");
        });
        let texture = phongc_mesh::texture::load_texture(path).expect("decodes");
        let mips = time_ms(repeats, || {
            phongc_mesh::texture::mip_chain(&texture, phongc_mesh::texture::Encoding::Srgb);
        });
        let megapixels = f64::from(w) * f64::from(h) / 1e6;
        println!(
            "| {name} | {w}×{h} | {header:.3} ms | {decode:.1} ms | {:.1} ms | {mips:.1} ms | {:.1} ms |",
            decode / megapixels,
            mips / megapixels
        );
    }

    let gpu = Gpu::new().expect("a Vulkan adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let sources = phongc::load_sources(&[corpus().join("mtl/assets.phong")]).expect("readable");
    let compilation = phongc::compile(sources);
    let program = compilation.program().expect("the assets check");
    let textured = program
        .scene("fuze_label_phong")
        .expect("the scene")
        .clone();
    // The same asset without its map: kd the map's mean colour.
    let mut plain = textured.clone();
    for object in &mut plain.objects {
        object.material.diffuse = phongc::program::Coefficient::Constant([0.6, 0.3, 0.3]);
        object.material.ambient = phongc::program::Coefficient::Constant([0.12, 0.06, 0.06]);
    }
    // The same with a normal map too (a generated 1024² height field's normals).
    let normal_map = dir.join("normals.png");
    normal_image(1024)
        .save(&normal_map)
        .expect("writes the normal map");
    let mut normal_mapped = textured.clone();
    for object in &mut normal_mapped.objects {
        object.material.normal_map = Some(phongc::program::DataMap {
            path: normal_map.as_path().into(),
            addressing: phongc::program::Addressing::Repeat,
        });
    }
    // The same with n from a map (the normal map's red channel: any smooth data).
    let mut shininess_mapped = textured.clone();
    for object in &mut shininess_mapped.objects {
        object.material.shininess = object.material.shininess.max(1.0) * 2.0;
        object.material.shininess_map = Some(phongc::program::ScalarMap {
            map: phongc::program::DataMap {
                path: normal_map.as_path().into(),
                addressing: phongc::program::Addressing::Repeat,
            },
            channel: phongc::program::Channel::Red,
        });
    }
    // The same with a height map instead (the normal map's red channel: smooth data).
    let mut bump_mapped = textured.clone();
    for object in &mut bump_mapped.objects {
        object.material.bump_map = Some(phongc::program::BumpMap {
            map: phongc::program::DataMap {
                path: normal_map.as_path().into(),
                addressing: phongc::program::Addressing::Repeat,
            },
            scale: 4.0,
            channel: phongc::program::Channel::Red,
        });
    }
    // The same with an opacity map (the normal map's alpha: opaque everywhere, so the
    // image is the same and only the blending and the extra read cost).
    let mut alpha_mapped = textured.clone();
    for object in &mut alpha_mapped.objects {
        object.material.alpha_map = Some(phongc::program::ScalarMap {
            map: phongc::program::DataMap {
                path: normal_map.as_path().into(),
                addressing: phongc::program::Addressing::Repeat,
            },
            channel: phongc::program::Channel::Alpha,
        });
    }
    // Gouraud: the colour map applied per fragment to the parts lit per vertex
    // (GL_MODULATE), against the same without it; and with an opacity map read per
    // fragment too.
    let gouraud = |scene: &phongc::program::Scene| {
        let mut scene = scene.clone();
        for object in &mut scene.objects {
            object.model = phongc::program::Model::Gouraud;
        }
        scene
    };
    let (textured_gouraud, plain_gouraud, alpha_mapped_gouraud) =
        (gouraud(&textured), gouraud(&plain), gouraud(&alpha_mapped));
    let parts = program
        .scene("cornell_mtl_phong")
        .expect("the scene")
        .clone();
    // The same mesh in one material, one draw.
    let mut whole = parts.clone();
    let mesh = phongc::program::Mesh::Obj(phongc::program::ObjMesh {
        path: corpus().join("cornell_box.obj"),
        data: std::sync::Arc::new(
            phongc_mesh::read_obj(&corpus().join("cornell_box.obj"))
                .expect("the Cornell box")
                .mesh,
        ),
    });
    whole.objects.truncate(1);
    whole.objects[0].mesh = mesh;
    whole.objects[0].name = "box".into();

    let frames = if quick { 5 } else { 41 };
    println!();
    println!("| scene | draws | median frame | against |");
    println!("|---|---|---|---|");
    for (name, a, b) in [
        ("fuze with its colour map / without", &textured, &plain),
        (
            "fuze with its colour map and a normal map / colour map only",
            &normal_mapped,
            &textured,
        ),
        (
            "fuze with its colour map and a height (bump) map / colour map only",
            &bump_mapped,
            &textured,
        ),
        (
            "fuze with its colour map and an opacity map / colour map only",
            &alpha_mapped,
            &textured,
        ),
        (
            "fuze with its colour map and a shininess map / colour map only",
            &shininess_mapped,
            &textured,
        ),
        (
            "fuze Gouraud with its colour map (per fragment) / without",
            &textured_gouraud,
            &plain_gouraud,
        ),
        (
            "fuze Gouraud with its colour map and an opacity map / colour map only",
            &alpha_mapped_gouraud,
            &textured_gouraud,
        ),
        ("Cornell box part by part / in one material", &parts, &whole),
    ] {
        let ra = phongc_render::scene_renderer::<Rgba8>(&gpu, a, SIZE, SIZE).expect("renders");
        let rb = phongc_render::scene_renderer::<Rgba8>(&gpu, b, SIZE, SIZE).expect("renders");
        let (mut ta, mut tb) = (Vec::new(), Vec::new());
        for i in 0..frames + 2 {
            let s = Instant::now();
            ra.draw().expect("draws");
            let a_ms = s.elapsed().as_secs_f64() * 1e3;
            let s = Instant::now();
            rb.draw().expect("draws");
            let b_ms = s.elapsed().as_secs_f64() * 1e3;
            // The first two of each are warm-up.
            if i >= 2 {
                ta.push(a_ms);
                tb.push(b_ms);
            }
        }
        let (ma, mb) = (median(ta), median(tb));
        println!(
            "| {name} | {} / {} | {ma:.2} ms / {mb:.2} ms | {:.2}× |",
            a.objects.len(),
            b.objects.len(),
            ma / mb
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A `side`² tangent-space normal map of a smooth height field (sine bumps).
fn normal_image(side: u32) -> image::RgbaImage {
    let tau = std::f64::consts::TAU;
    image::RgbaImage::from_fn(side, side, |x, y| {
        let (u, v) = (
            (f64::from(x) + 0.5) / f64::from(side),
            1.0 - (f64::from(y) + 0.5) / f64::from(side),
        );
        let (a, k) = (0.01, 16.0);
        let n = [
            -a * tau * k * (tau * k * u).cos() * (tau * k * v).sin(),
            -a * tau * k * (tau * k * u).sin() * (tau * k * v).cos(),
            1.0,
        ];
        let length = n.iter().map(|c| c * c).sum::<f64>().sqrt();
        let [r, g, b] = n.map(|c| ((c / length + 1.0) / 2.0 * 255.0).round() as u8);
        image::Rgba([r, g, b, 255])
    })
}
