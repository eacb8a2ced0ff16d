use super::*;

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
    let lists = grid.build(&cam, &lights);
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
                        let r = light.range.unwrap();
                        if DVec3::from(p).distance(DVec3::from(light.position)) <= r {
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
    let behind = grid.build(&cam, &[ClusterLight::at([1.0, 2.0, 20.0], 1.0)]);
    assert!(behind.indices.is_empty());
}

/// A short-range light is in few clusters: the lists follow what a pixel needs.
#[test]
fn a_short_range_light_reaches_few_clusters() {
    let cam = camera();
    let grid = ClusterGrid::default();
    let lists = grid.build(&cam, &[ClusterLight::at([0.0, 0.0, 0.0], 0.3)]);
    let reached = lists.indices.len();
    assert!(
        (1..=24).contains(&reached),
        "{reached} of {} clusters",
        grid.len()
    );
}
