//! The cluster build's host time against light count: 1 to 4,096 short-range point
//! lights (and one directional light) scattered through the view, on the default grid
//! (16 × 8 × 32 = 4,096 clusters): windowed ones (`range`), and the same lights without
//! a range, left out by the default budget of half a level. Run: `cargo bench -p
//! phongc-host --bench clusters`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use phongc_host::{ClusterGrid, ClusterLight, FrustumCamera};
use std::hint::black_box;

fn lights(count: usize, windowed: bool) -> Vec<ClusterLight> {
    // A fixed scatter in a 20 × 10 × 40 box in front of the camera, each light reaching
    // 1 unit: attenuation (1, 0, 1) of a light whose brightest sum is a level, which is
    // under half a level from d = 1 on.
    let range =
        phongc_host::range([1.0, 0.0, 1.0], 2.0 * phongc_host::HALF_LEVEL).expect("attenuated");
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut all = vec![ClusterLight::everywhere()];
    all.extend((1..count).map(|_| {
        let at = [next() * 20.0 - 10.0, next() * 10.0 - 5.0, -next() * 40.0];
        match windowed {
            true => ClusterLight::at(at, range),
            false => ClusterLight::fading(
                at,
                [1.0, 0.0, 1.0],
                [[0.0; 3], [2.0 * phongc_host::HALF_LEVEL; 3], [0.0; 3]],
            ),
        }
    }));
    all
}

fn clusters(c: &mut Criterion) {
    let camera = FrustumCamera::look_at(
        [0.0, 0.0, 5.0],
        [0.0; 3],
        [0.0, 1.0, 0.0],
        45.0,
        16.0 / 9.0,
        0.1,
        100.0,
    );
    let grid = ClusterGrid::default();
    for (name, windowed) in [("cluster_build", true), ("cluster_build_budget", false)] {
        let mut group = c.benchmark_group(name);
        for count in [1, 8, 64, 256, 1024, 4096] {
            let lights = lights(count, windowed);
            let budget = phongc_host::HALF_LEVEL;
            let lists = grid.build(&camera, &lights, budget);
            let mean = lists.indices.len() as f64 / grid.len() as f64;
            let max = (0..grid.len())
                .map(|k| lists.lights_of(k).len())
                .max()
                .unwrap_or(0);
            eprintln!("{name}, {count} lights: {mean:.2} per cluster on average, at most {max}");
            group.bench_function(BenchmarkId::from_parameter(count), |b| {
                b.iter(|| black_box(grid.build(&camera, black_box(&lights), budget)))
            });
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(20);
    targets = clusters
}
criterion_main!(benches);
