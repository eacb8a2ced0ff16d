//! The cluster build's host time against light count: 1 to 4,096 short-range point
//! lights (and one directional light) scattered through the view, on the default grid
//! (16 × 8 × 32 = 4,096 clusters). Run: `cargo bench -p phongc-host --bench clusters`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use phongc_host::{ClusterGrid, ClusterLight, FrustumCamera};
use std::hint::black_box;

fn lights(count: usize) -> Vec<ClusterLight> {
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
        ClusterLight::at(
            [next() * 20.0 - 10.0, next() * 10.0 - 5.0, -next() * 40.0],
            range,
        )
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
    let mut group = c.benchmark_group("cluster_build");
    for count in [1, 8, 64, 256, 1024, 4096] {
        let lights = lights(count);
        let lists = grid.build(&camera, &lights);
        let mean = lists.indices.len() as f64 / grid.len() as f64;
        let max = (0..grid.len())
            .map(|k| lists.lights_of(k).len())
            .max()
            .unwrap_or(0);
        eprintln!("{count} lights: {mean:.2} per cluster on average, at most {max}");
        group.bench_function(BenchmarkId::from_parameter(count), |b| {
            b.iter(|| black_box(grid.build(&camera, black_box(&lights))))
        });
    }
    group.finish();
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
