//! Polygons into triangles by ear clipping, so that concave faces are not filled over
//! their notches (a fan from the first corner is only right for convex polygons).

/// A 3D point or vector in f64.
pub(crate) type P3 = [f64; 3];

pub(crate) fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn cross(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The polygon's normal by Newell's method: its direction follows the winding, its length
/// is twice the area of the polygon projected onto its plane; zero for a degenerate one.
pub(crate) fn newell_normal(points: &[P3]) -> P3 {
    let mut n = [0.0; 3];
    for (i, &a) in points.iter().enumerate() {
        let b = points[(i + 1) % points.len()];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    n
}

/// Appends `points.len() − 2` triangles to `out`, as corner indices into `points`, each
/// wound like the polygon. Convex polygons come out as the fan from corner 0; a concave
/// polygon's triangles stay inside it. Self-intersecting or degenerate polygons still get
/// `len − 2` triangles, none of them guaranteed meaningful.
pub(crate) fn triangulate(points: &[P3], out: &mut Vec<[u32; 3]>) {
    let n = points.len();
    if n < 3 {
        return;
    }
    if n == 3 {
        out.push([0, 1, 2]);
        return;
    }
    let normal = newell_normal(points);
    // Project onto the plane that drops the normal's largest axis, oriented so that the
    // polygon's own winding has positive area.
    let axis = (0..3)
        .max_by(|&a, &b| normal[a].abs().total_cmp(&normal[b].abs()))
        .unwrap_or(2);
    if normal[axis] == 0.0 || !normal[axis].is_finite() {
        fan(n, out);
        return;
    }
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let sign = normal[axis].signum();
    let flat: Vec<[f64; 2]> = points.iter().map(|p| [p[u], sign * p[v]]).collect();
    ear_clip(&flat, out);
}

fn fan(n: usize, out: &mut Vec<[u32; 3]>) {
    out.extend((1..n - 1).map(|i| [0, i as u32, i as u32 + 1]));
}

/// Twice the signed area of a → b → c (positive when counter-clockwise).
fn turn(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `p` blocks the counter-clockwise ear a, b, c: inside it or on its edges (a
/// vertex on an edge means the polygon's boundary enters the ear), unless it repeats a
/// corner, as bridged polygons repeat positions.
fn blocks(p: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    p != a
        && p != b
        && p != c
        && turn(a, b, p) >= 0.0
        && turn(b, c, p) >= 0.0
        && turn(c, a, p) >= 0.0
}

/// Strictly inside a counter-clockwise triangle.
#[cfg(test)]
fn strictly_inside(p: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    turn(a, b, p) > 0.0 && turn(b, c, p) > 0.0 && turn(c, a, p) > 0.0
}

/// Ear clipping of a polygon with positive (counter-clockwise) area, O(n²).
fn ear_clip(points: &[[f64; 2]], out: &mut Vec<[u32; 3]>) {
    let n = points.len();
    let mut next: Vec<usize> = (1..=n).map(|i| i % n).collect();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut remaining = n;
    let mut current = 1 % n;
    // Corners examined since the last ear was cut; after a whole round with no ear the
    // polygon is degenerate or self-intersecting and the least bad corner is cut instead.
    let mut since_cut = 0;
    while remaining > 3 {
        let (a, b, c) = (prev[current], current, next[current]);
        let is_ear = turn(points[a], points[b], points[c]) > 0.0 && {
            let mut k = next[c];
            let mut blocked = false;
            while k != a {
                if blocks(points[k], points[a], points[b], points[c]) {
                    blocked = true;
                    break;
                }
                k = next[k];
            }
            !blocked
        };
        if is_ear || since_cut >= remaining {
            let b = if is_ear {
                b
            } else {
                most_convex(points, &next, &prev, current, remaining)
            };
            let (a, c) = (prev[b], next[b]);
            out.push([a as u32, b as u32, c as u32]);
            next[a] = c;
            prev[c] = a;
            remaining -= 1;
            current = c;
            since_cut = 0;
        } else {
            current = next[current];
            since_cut += 1;
        }
    }
    let b = current;
    out.push([prev[b] as u32, b as u32, next[b] as u32]);
}

/// The remaining corner with the largest turn, for polygons that have no proper ear.
fn most_convex(
    points: &[[f64; 2]],
    next: &[usize],
    prev: &[usize],
    start: usize,
    remaining: usize,
) -> usize {
    let mut best = start;
    let mut best_turn = f64::NEG_INFINITY;
    let mut k = start;
    for _ in 0..remaining {
        let t = turn(points[prev[k]], points[k], points[next[k]]);
        if t > best_turn {
            best_turn = t;
            best = k;
        }
        k = next[k];
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area2(points: &[P3], tris: &[[u32; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| points[i as usize]);
                cross(sub(b, a), sub(c, a))[2]
            })
            .sum()
    }

    fn polygon_area2(points: &[P3]) -> f64 {
        newell_normal(points)[2]
    }

    #[test]
    fn convex_polygons_are_the_fan_from_the_first_corner() {
        let square: Vec<P3> = vec![[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.]];
        let mut out = Vec::new();
        triangulate(&square, &mut out);
        assert_eq!(out, vec![[0, 1, 2], [0, 2, 3]]);
        let hexagon: Vec<P3> = (0..6)
            .map(|i| {
                let a = f64::from(i) * std::f64::consts::TAU / 6.0;
                [a.cos(), a.sin(), 0.0]
            })
            .collect();
        let mut out = Vec::new();
        triangulate(&hexagon, &mut out);
        assert_eq!(out, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]);
    }

    #[test]
    fn a_concave_quad_is_split_along_its_inner_diagonal() {
        // A dart: corner 2 points inwards, so the fan's diagonal 0–2 lies outside.
        let dart: Vec<P3> = vec![[0., 0., 0.], [2., 1., 0.], [0., 0.5, 0.], [-2., 1., 0.]];
        let mut out = Vec::new();
        triangulate(&dart, &mut out);
        assert_eq!(out.len(), 2);
        // Every triangle is counter-clockwise (none folds over) and the areas add up.
        for t in &out {
            let [a, b, c] = t.map(|i| dart[i as usize]);
            assert!(cross(sub(b, a), sub(c, a))[2] > 0.0, "{t:?} folds over");
        }
        assert!((area2(&dart, &out) - polygon_area2(&dart)).abs() < 1e-12);
    }

    /// A ring of 66 corners (an annulus cut open and bridged), the shape a fan fills in.
    fn ring(corners: usize) -> Vec<P3> {
        let half = corners / 2;
        let mut points = Vec::new();
        for i in 0..half {
            let a = std::f64::consts::TAU * i as f64 / (half - 1) as f64;
            points.push([2.0 * a.cos(), 2.0 * a.sin(), 0.0]);
        }
        for i in (0..half).rev() {
            let a = std::f64::consts::TAU * i as f64 / (half - 1) as f64;
            points.push([a.cos(), a.sin(), 0.0]);
        }
        points
    }

    #[test]
    fn a_ring_keeps_its_hole() {
        let points = ring(66);
        let mut out = Vec::new();
        triangulate(&points, &mut out);
        assert_eq!(out.len(), 64);
        assert!((area2(&points, &out) - polygon_area2(&points)).abs() < 1e-9);
        // No triangle covers the centre of the hole.
        for t in &out {
            let [a, b, c] = t.map(|i| {
                let p = points[i as usize];
                [p[0], p[1]]
            });
            assert!(
                !strictly_inside([0.0, 0.0], a, b, c),
                "{t:?} covers the hole"
            );
        }
    }

    #[test]
    fn a_notch_whose_corner_lies_on_an_ear_edge_is_not_covered() {
        // A square with a rectangular notch cut from its side, with collinear corners
        // along the other sides (wallhole.obj, a real model, has this face): the notch's
        // inner corner lies exactly on the edge of a candidate ear.
        let points: Vec<P3> = [
            (0., -4.),
            (5., -4.),
            (5., -6.),
            (0., -6.),
            (0., -10.),
            (5., -10.),
            (10., -10.),
            (10., -5.),
            (10., 0.),
            (5., 0.),
            (0., 0.),
        ]
        .iter()
        .map(|&(y, z)| [10.0, y, z])
        .collect();
        let normal = newell_normal(&points);
        let mut out = Vec::new();
        triangulate(&points, &mut out);
        assert_eq!(out.len(), 9);
        for t in &out {
            let [a, b, c] = t.map(|i| points[i as usize]);
            assert!(
                dot(cross(sub(b, a), sub(c, a)), normal) >= 0.0,
                "{t:?} folds over"
            );
        }
    }

    #[test]
    fn clockwise_and_tilted_polygons_keep_their_winding() {
        // The dart, clockwise and rotated out of the XY plane.
        let dart: Vec<P3> = [[0., 0.], [-2., 1.], [0., 0.5], [2., 1.]]
            .iter()
            .map(|&[x, y]| [x, 0.6 * y, 0.8 * y])
            .collect();
        let normal = newell_normal(&dart);
        let mut out = Vec::new();
        triangulate(&dart, &mut out);
        for t in &out {
            let [a, b, c] = t.map(|i| dart[i as usize]);
            assert!(dot(cross(sub(b, a), sub(c, a)), normal) > 0.0);
        }
    }

    #[test]
    fn degenerate_polygons_still_give_n_minus_2_triangles() {
        let line: Vec<P3> = (0..5).map(|i| [f64::from(i), 0.0, 0.0]).collect();
        let mut out = Vec::new();
        triangulate(&line, &mut out);
        assert_eq!(out.len(), 3);
        let bow_tie: Vec<P3> = vec![[0., 0., 0.], [1., 1., 0.], [1., 0., 0.], [0., 1., 0.]];
        let mut out = Vec::new();
        triangulate(&bow_tie, &mut out);
        assert_eq!(out.len(), 2);
    }

    proptest::proptest! {
        /// Star-shaped polygons (any radius per corner, angles increasing) are simple, so
        /// ear clipping must cover exactly their area with counter-clockwise triangles.
        #[test]
        fn star_polygons_are_covered_exactly(radii in proptest::collection::vec(0.1f64..10.0, 3..40)) {
            let n = radii.len();
            let points: Vec<P3> = radii.iter().enumerate().map(|(i, r)| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [r * a.cos(), r * a.sin(), 0.0]
            }).collect();
            let mut out = Vec::new();
            triangulate(&points, &mut out);
            proptest::prop_assert_eq!(out.len(), n - 2);
            let scale: f64 = radii.iter().map(|r| r * r).sum();
            proptest::prop_assert!((area2(&points, &out) - polygon_area2(&points)).abs() <= 1e-9 * scale);
            for t in &out {
                let [a, b, c] = t.map(|i| points[i as usize]);
                proptest::prop_assert!(cross(sub(b, a), sub(c, a))[2] >= -1e-12 * scale);
            }
        }
    }
}
