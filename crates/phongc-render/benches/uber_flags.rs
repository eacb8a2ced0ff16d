//! Does the uber-shader's frame time on this driver depend on which `if` blocks its flags
//! select? One sphere(64, 32) at 512², the flat or the Phong path, with 0, 1 or 8
//! directional lights (`light_count` guards each of the 8 light slots), against the
//! specialised shader in the same run (for 0 lights it keeps the scene's one light: a lit
//! specialised shader has at least one); medians of 21 interleaved warm frames. On a driver
//! that skips an `if` whose uniform condition is false, the uber-shader gets cheaper with
//! fewer lights and on the flat path.
//!
//! Run: `cargo bench -p phongc-render --bench uber_flags`.

use phongc_gpu::{Gpu, Rgba8, SceneRenderer};
use std::time::Instant;
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
fn ms(r: &SceneRenderer<'_, Rgba8>) -> f64 {
    let s = Instant::now();
    r.draw().unwrap();
    s.elapsed().as_secs_f64() * 1e3
}
fn main() {
    let gpu = Gpu::new().unwrap();
    let uber = phongc::compile_uber().unwrap();
    for model in ["flat", "phong"] {
        for lights in [0usize, 1, 8] {
            let mut text = String::from("scene e { camera { eye = (0, 0, 3) }\n");
            for i in 0..lights.max(1) {
                text += &format!(" light l{i} {{ direction = (-1, -1, -{}) }}\n", i + 1);
            }
            text += &format!(
                " object o {{ mesh = sphere(64, 32); material = ruby; model = {model} }} }}"
            );
            let c = phongc::compile_str("e.phong", &text);
            let mut scene = c.program().unwrap().scenes[0].clone();
            if lights == 0 {
                scene.lights.clear();
            }
            let spec = phongc_render::scene_renderer::<Rgba8>(
                &gpu,
                &c.program().unwrap().scenes[0],
                512,
                512,
            )
            .unwrap();
            let u = phongc_render::uber_renderer(&gpu, &scene, &uber, 512, 512).unwrap();
            for _ in 0..3 {
                ms(&spec);
                ms(&u);
            }
            let (mut a, mut b) = (vec![], vec![]);
            for _ in 0..21 {
                a.push(ms(&spec));
                b.push(ms(&u));
            }
            println!(
                "{model} lights={lights}: specialised {:.2} ms, uber {:.2} ms",
                median(a),
                median(b)
            );
        }
    }
}
