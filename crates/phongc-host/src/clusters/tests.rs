use super::*;

/// A light's colours whose term adds at most `b` (diffuse `b`, nothing else).
fn gray(b: f64) -> crate::Colors {
    [[0.0; 3], [b; 3], [0.0; 3]]
}

/// A small deterministic generator, so that failures reproduce.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn camera() -> FrustumCamera {
    FrustumCamera::look_at(
        [1.0, 2.0, 8.0],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        50.0,
        1.6,
        0.1,
        60.0,
    )
}

/// A view-space point inside cluster (x, y, z), and its world position.
fn point_in(
    grid: &ClusterGrid,
    cam: &FrustumCamera,
    (x, y, z): (u32, u32, u32),
    rng: &mut XorShift,
) -> ([f64; 3], (f64, f64, f64)) {
    let ndc = |t: u32, n: u32, u: f64| -1.0 + 2.0 * (f64::from(t) + u) / f64::from(n);
    let (nx, ny) = (
        ndc(x, grid.tiles_x, rng.next()),
        ndc(y, grid.tiles_y, rng.next()),
    );
    let (z0, z1) = (grid.slice_start(cam, z), grid.slice_start(cam, z + 1));
    let d = rng.range(z0, z1);
    let view = DVec3::new(
        nx * d * cam.tan_half_fov_y * cam.aspect,
        ny * d * cam.tan_half_fov_y,
        -d,
    );
    let world = cam.view.inverse() * DVec4::from((view, 1.0));
    (world.truncate().to_array(), (nx, ny, d))
}

/// No cluster misses a light that reaches one of its points: checked at random points of
/// every cluster against random lights, lights on slice and tile boundaries, lights
/// whose sphere only grazes the frustum, and lights beyond the far plane.
#[test]
fn a_cluster_lists_every_light_that_reaches_any_of_its_points() {
    let cam = camera();
    let grid = ClusterGrid {
        tiles_x: 8,
        tiles_y: 4,
        slices: 12,
    };
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let mut lights = vec![ClusterLight::everywhere()];
    for _ in 0..300 {
        let p = [
            rng.range(-12.0, 12.0),
            rng.range(-8.0, 8.0),
            rng.range(-60.0, 9.0),
        ];
        lights.push(ClusterLight::at(p, rng.range(0.05, 4.0)));
    }
    // On boundaries: each slice start, on the axis and at a tile corner.
    for k in 0..=grid.slices {
        let d = grid.slice_start(&cam, k);
        for (nx, ny) in [(0.0, 0.0), (0.25, 0.5), (-1.0, 1.0)] {
            let view = DVec3::new(
                nx * d * cam.tan_half_fov_y * cam.aspect,
                ny * d * cam.tan_half_fov_y,
                -d,
            );
            let world = (cam.view.inverse() * DVec4::from((view, 1.0))).truncate();
            lights.push(ClusterLight::at(world.to_array(), 0.3));
        }
    }
    // Grazing: centred outside the left side plane, reaching just past it.
    let d = 10.0;
    let side = DVec3::new(-d * cam.tan_half_fov_y * cam.aspect - 0.5, 0.0, -d);
    let side_world = (cam.view.inverse() * DVec4::from((side, 1.0))).truncate();
    lights.push(ClusterLight::at(side_world.to_array(), 0.6));
    let lists = grid.build(&cam, &lights, crate::HALF_LEVEL);
    assert_eq!(lists.offsets.len(), grid.len() + 1);
    let mut checked = 0;
    for z in 0..grid.slices {
        for y in 0..grid.tiles_y {
            for x in 0..grid.tiles_x {
                let cluster = grid.cluster(x, y, z);
                let listed = lists.lights_of(cluster);
                assert!(listed.windows(2).all(|w| w[0] < w[1]), "sorted");
                assert_eq!(
                    listed.first(),
                    Some(&0),
                    "the directional light is everywhere"
                );
                for _ in 0..40 {
                    let (p, (nx, ny, depth)) = point_in(&grid, &cam, (x, y, z), &mut rng);
                    assert_eq!(grid.cluster_at(&cam, nx, ny, depth), Some(cluster));
                    for (i, light) in lights.iter().enumerate().skip(1) {
                        let (Reach::Within(r), Some(at)) = (light.reach, light.position) else {
                            unreachable!("every light but the first is windowed")
                        };
                        if DVec3::from(p).distance(DVec3::from(at)) <= r {
                            assert!(
                                listed.contains(&(i as u32)),
                                "light {i} reaches cluster ({x}, {y}, {z})"
                            );
                            checked += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 1000, "only {checked} reaching samples");
    // The grazing light is listed somewhere, a light behind the camera nowhere.
    let grazing = (lights.len() - 1) as u32;
    assert!(lists.indices.contains(&grazing));
    let behind = grid.build(&cam, &[ClusterLight::at([1.0, 2.0, 20.0], 1.0)], 0.0);
    assert!(behind.indices.is_empty());
}

/// A short-range light is in few clusters: the lists follow what a pixel needs.
#[test]
fn a_short_range_light_reaches_few_clusters() {
    let cam = camera();
    let grid = ClusterGrid::default();
    let lists = grid.build(&cam, &[ClusterLight::at([0.0, 0.0, 0.0], 0.3)], 0.0);
    let reached = lists.indices.len();
    assert!(
        (1..=24).contains(&reached),
        "{reached} of {} clusters",
        grid.len()
    );
}

/// What a cluster leaves out of the lights without a range adds, at any of its points,
/// at most the budget: checked at random points of every cluster for lights built to be
/// worst cases (just past a cluster's edge, many dim ones, all at one point), and with a
/// budget of 0 nothing is left out.
#[test]
fn what_a_cluster_leaves_out_adds_at_most_the_budget_at_any_of_its_points() {
    let cam = camera();
    let grid = ClusterGrid {
        tiles_x: 8,
        tiles_y: 4,
        slices: 12,
    };
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    let short = [1.0, 0.0, 226.0];
    let mut scenes: Vec<(&str, Vec<ClusterLight>)> = Vec::new();
    // Lights just outside cluster faces: on slice starts, a hair nearer or farther.
    let mut edges = Vec::new();
    for k in 1..grid.slices {
        let d = grid.slice_start(&cam, k);
        for (nx, ny, dd) in [(0.0, 0.0, 1e-6), (0.25, -0.5, -1e-6), (0.8, 0.7, 0.0)] {
            let d = d * (1.0 + dd);
            let view = DVec3::new(
                nx * d * cam.tan_half_fov_y * cam.aspect,
                ny * d * cam.tan_half_fov_y,
                -d,
            );
            let world = (cam.view.inverse() * DVec4::from((view, 1.0))).truncate();
            edges.push(ClusterLight::fading(world.to_array(), short, gray(1.5)));
        }
    }
    scenes.push(("lights on cluster edges", edges));
    // Thousands of dim lights spread through the view, each far under the budget alone.
    let dim = (0..2048)
        .map(|_| {
            let p = [
                rng.range(-12.0, 12.0),
                rng.range(-8.0, 8.0),
                rng.range(-50.0, 8.0),
            ];
            ClusterLight::fading(p, [1.0, 0.0, 0.2], gray(0.002))
        })
        .collect();
    scenes.push(("2,048 dim lights", dim));
    // Every light at one point, and a few directional ones.
    let mut one_point: Vec<ClusterLight> = (0..300)
        .map(|_| ClusterLight::fading([0.5, 0.5, -3.0], [1.0, 0.5, 1.0], gray(0.01)))
        .collect();
    one_point.extend((0..3).map(|_| ClusterLight::directional([0.0, -1.0, 0.0], gray(0.0005))));
    scenes.push(("all lights at one point", one_point));
    for (what, lights) in &scenes {
        for budget in [crate::HALF_LEVEL, 4.0 * crate::HALF_LEVEL] {
            let lists = grid.build(&cam, lights, budget);
            let mut worst: f64 = 0.0;
            let mut left_out_somewhere = 0;
            for z in 0..grid.slices {
                for y in 0..grid.tiles_y {
                    for x in 0..grid.tiles_x {
                        let listed = lists.lights_of(grid.cluster(x, y, z));
                        left_out_somewhere += lights.len() - listed.len();
                        let mut out = vec![true; lights.len()];
                        for &i in listed {
                            out[i as usize] = false;
                        }
                        for _ in 0..4 {
                            let (p, _) = point_in(&grid, &cam, (x, y, z), &mut rng);
                            let cut: f64 = (0..lights.len())
                                .filter(|&i| out[i])
                                .map(|i| {
                                    let light = &lights[i];
                                    let d = light
                                        .position
                                        .map_or(1.0, |at| DVec3::from(at).distance(DVec3::from(p)));
                                    light.bound_at(d)
                                })
                                .sum();
                            worst = worst.max(cut);
                            assert!(
                                cut <= budget * (1.0 + 1e-9),
                                "{what}: {cut} left out at a point of cluster ({x}, {y}, {z}), budget {budget}"
                            );
                        }
                    }
                }
            }
            assert!(
                left_out_somewhere > 0,
                "{what}: nothing was left out anywhere"
            );
            println!("{what}: budget {budget:.2e}, worst cut at a point {worst:.2e}");
        }
        let all = grid.build(&cam, lights, 0.0);
        for c in 0..grid.len() {
            assert_eq!(
                all.lights_of(c).len(),
                lights.len(),
                "{what}: budget 0 keeps every light"
            );
        }
    }
}

/// An object's list: windowed lights whose sphere touches its sphere, and the budget's
/// rule for the rest.
#[test]
fn an_objects_list_leaves_out_within_the_budget_at_its_nearest_point() {
    let lights = [
        ClusterLight::at([3.0, 0.0, 0.0], 2.5),
        ClusterLight::at([5.0, 0.0, 0.0], 2.5),
        ClusterLight::fading([0.0, 10.0, 0.0], [1.0, 0.0, 1.0], gray(1.0)),
        ClusterLight::fading([0.0, 100.0, 0.0], [1.0, 0.0, 1.0], gray(1.0)),
        ClusterLight::directional([0.0, -1.0, 0.0], gray(1.0)),
    ];
    let list = crate::object_list(&lights, ([0.0; 3], 1.0), crate::HALF_LEVEL);
    // The light at 100 adds 1 / (1 + 99²) ≈ 1.0e-4 < half a level at the sphere; the one
    // at 10 adds 1 / 82, far more.
    assert_eq!(list, [0, 2, 4]);
    assert_eq!(
        crate::object_list(&lights, ([0.0; 3], 1.0), 0.0),
        [0, 2, 3, 4]
    );
}

/// Lists built for a surface: a floor under the bars' grid of lights without a range (a
/// 32 × 32 grid 0.12 above a 40 × 40 floor, attenuation (1, 0, 226)). At random floor
/// points, each in the cluster the shader finds for it, the lighting equation's terms of
/// the lights that cluster left out sum to at most the budget; clusters the floor does
/// not reach have no list; and the lists are short (the bound uses N·L and the
/// highlight).
#[test]
fn lists_for_a_surface_leave_out_at_most_the_budget_at_its_points() {
    use crate::{Aabb, Highlight, NormalCone, Power, Surface};
    let cam = FrustumCamera::look_at(
        [0.0, 12.0, 24.0],
        [0.0, 0.0, 2.0],
        [0.0, 1.0, 0.0],
        55.0,
        1.0,
        0.5,
        80.0,
    );
    let grid = ClusterGrid::default();
    let floor = Surface {
        bounds: Aabb {
            lo: [-20.0, 0.0, -20.0],
            hi: [20.0, 0.0, 20.0],
        },
        normals: NormalCone {
            axis: [0.0, 1.0, 0.0],
            spread: 0.0,
        },
        coefficients: [[0.0; 3], [0.55; 3], [0.7; 3]],
        shininess: 32.0,
        highlight: Highlight::Reflect(Power::Exact),
    };
    let step = 40.0 / 32.0;
    let attenuation = [1.0, 0.0, 226.0];
    let lights: Vec<ClusterLight> = (0..1024)
        .map(|i| {
            let (gx, gz) = ((i % 32) as f64, (i / 32) as f64);
            let at = [-20.0 + step * (gx + 0.5), 0.12, -20.0 + step * (gz + 0.5)];
            ClusterLight::fading(at, attenuation, [[0.0; 3], [1.0; 3], [1.0; 3]])
        })
        .collect();
    let budget = crate::HALF_LEVEL;
    let lists = grid.build_for(&cam, &lights, std::slice::from_ref(&floor), budget);
    let eye = DVec3::new(0.0, 12.0, 24.0);
    let mut rng = XorShift(0xba25);
    let (mut checked, mut worst) = (0, 0.0f64);
    let mut with_list = vec![false; grid.len()];
    for _ in 0..4000 {
        let p = DVec3::new(rng.range(-20.0, 20.0), 0.0, rng.range(-20.0, 20.0));
        let view = (cam.view * DVec4::from((p, 1.0))).truncate();
        let depth = -view.z;
        let ndc_x = view.x / (depth * cam.tan_half_fov_y * cam.aspect);
        let ndc_y = view.y / (depth * cam.tan_half_fov_y);
        let Some(c) = grid.cluster_at(&cam, ndc_x, ndc_y, depth) else {
            continue;
        };
        with_list[c] = true;
        let listed = lists.lights_of(c);
        let v = (eye - p).normalize();
        let cut: f64 = (0..lights.len())
            .filter(|i| listed.binary_search(&(*i as u32)).is_err())
            .map(|i| {
                let at = DVec3::from(lights[i].position.unwrap());
                let d = at.distance(p);
                let l = (at - p) / d;
                let colors = [[0.0; 3], [1.0; 3], [1.0; 3]];
                crate::surfaces::tests::term(&floor, &colors, DVec3::Y, l, v)
                    / (attenuation[0] + attenuation[2] * d * d)
            })
            .sum();
        worst = worst.max(cut);
        checked += 1;
        assert!(
            cut <= budget * (1.0 + 1e-9),
            "{cut} left out at {p} (cluster {c}), budget {budget}"
        );
        // What the cluster's list leaves out, as a pixel's probe reports it: the rest of
        // the lights, bounded within the budget, and above what they really add here.
        if checked < 64 {
            let left = grid.left_out(&cam, &lights, Some(std::slice::from_ref(&floor)), budget, c);
            let mut all: Vec<u32> = listed.iter().chain(&left.lights).copied().collect();
            all.sort_unstable();
            assert_eq!(all, (0..lights.len() as u32).collect::<Vec<_>>());
            assert!(left.bound <= budget, "{} over {budget}", left.bound);
            assert!(
                cut <= left.bound * (1.0 + 1e-9),
                "{cut} over {}",
                left.bound
            );
        }
    }
    assert!(checked > 2000, "only {checked} floor points in view");
    let listed: Vec<usize> = (0..grid.len()).map(|c| lists.lights_of(c).len()).collect();
    let read: Vec<usize> = (0..grid.len())
        .filter(|&c| with_list[c])
        .map(|c| listed[c])
        .collect();
    let mean = read.iter().sum::<usize>() as f64 / read.len() as f64;
    let empty = listed.iter().filter(|&&n| n == 0).count();
    println!(
        "bars: mean list over the floor's clusters {mean:.1}, worst cut {worst:.2e} (budget {budget:.2e}), {empty} of {} clusters without a list",
        grid.len()
    );
    assert!(
        mean < 100.0,
        "the lists are long: {mean:.1} lights on average where the floor is"
    );
    assert!(
        empty > grid.len() / 2,
        "only {empty} clusters without a list"
    );
}

/// The lists of lights that reach every cluster (directional ones, none left out) are as
/// long as `max_list_entries` says a buffer must be; fewer lights, or windowed ones, need
/// less.
#[test]
fn max_list_entries_is_the_longest_list_buffer() {
    let grid = ClusterGrid::default();
    let everywhere: Vec<ClusterLight> = (0..3)
        .map(|i| ClusterLight::directional([f64::from(i), 1.0, 1.0], gray(1.0)))
        .collect();
    let lists = grid.build(&camera(), &everywhere, 0.0);
    assert_eq!(lists.shader_lists().len(), grid.max_list_entries(3));
    let windowed = [ClusterLight::at([0.0, 0.0, 0.0], 1.0)];
    let lists = grid.build(&camera(), &windowed, 0.0);
    assert!(lists.shader_lists().len() < grid.max_list_entries(1));
    assert!(
        grid.max_list_entries(usize::MAX) == usize::MAX,
        "saturates, never wraps"
    );
}

/// Many windowed lights with few without a range get the fine grid; many without a range
/// (each one bound per cluster) or few lights at all, the default.
#[test]
fn the_grid_is_fine_for_many_windowed_lights_and_few_without_a_range() {
    let windowed = |n: usize| (0..n).map(|i| ClusterLight::at([i as f64, 0.0, 0.0], 1.0));
    let fading = |n: usize| {
        (0..n).map(|i| ClusterLight::fading([i as f64, 0.0, 0.0], [1.0, 0.0, 1.0], [[1.0; 3]; 3]))
    };
    let grid = |lights: Vec<ClusterLight>| ClusterGrid::for_lights(&lights);
    assert_eq!(
        grid(windowed(256).chain(fading(64)).collect()),
        ClusterGrid::FINE
    );
    assert_eq!(grid(windowed(255).collect()), ClusterGrid::default());
    assert_eq!(
        grid(windowed(4096).chain(fading(65)).collect()),
        ClusterGrid::default()
    );
    assert_eq!(grid(Vec::new()), ClusterGrid::default());
}
