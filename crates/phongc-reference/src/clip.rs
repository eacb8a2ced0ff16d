//! Clipping in clip space, as Vulkan requires: 0 ≤ z ≤ w (depth clamping is off) and
//! −w ≤ x, y ≤ w. The x and y planes are moved out to a guard band, as GPUs do: a
//! triangle that crosses the viewport's side is rasterized whole (pixels outside are
//! simply not visited), and only vertices far outside are cut off, so that screen
//! coordinates stay small enough for exact fixed-point edge functions.

use glam::{DVec3, DVec4};

/// A clip-space vertex and its barycentric coordinates over the triangle it came from.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClipVertex {
    pub clip: DVec4,
    pub bary: DVec3,
}

impl ClipVertex {
    fn lerp(self, other: ClipVertex, t: f64) -> ClipVertex {
        ClipVertex {
            clip: self.clip.lerp(other.clip, t),
            bary: self.bary.lerp(other.bary, t),
        }
    }
}

/// The guard band: |x| ≤ gx·w and |y| ≤ gy·w.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GuardBand {
    pub gx: f64,
    pub gy: f64,
}

impl GuardBand {
    /// A band `margin` pixels beyond each side of a `width` × `height` viewport.
    pub fn around(width: u32, height: u32, margin: f64) -> Self {
        GuardBand {
            gx: 1.0 + 2.0 * margin / f64::from(width),
            gy: 1.0 + 2.0 * margin / f64::from(height),
        }
    }

    /// The signed distances of `c` to each plane; inside where all are ≥ 0.
    fn distances(self, c: DVec4) -> [f64; 6] {
        [
            c.z,
            c.w - c.z,
            self.gx * c.w - c.x,
            self.gx * c.w + c.x,
            self.gy * c.w - c.y,
            self.gy * c.w + c.y,
        ]
    }

    /// Whether the triangle needs no clipping (the common case, tested first).
    pub fn contains(self, vertices: &[DVec4; 3]) -> bool {
        vertices
            .iter()
            .all(|&v| self.distances(v).iter().all(|&d| d >= 0.0))
    }

    /// The triangle clipped to the planes, as a convex polygon of 0 or 3 to 9 vertices
    /// (Sutherland–Hodgman). Non-finite vertices clip away.
    pub fn clip(self, triangle: [ClipVertex; 3]) -> Vec<ClipVertex> {
        let mut polygon = triangle.to_vec();
        let mut next = Vec::with_capacity(9);
        for plane in 0..6 {
            next.clear();
            for i in 0..polygon.len() {
                let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
                let (da, db) = (self.distances(a.clip)[plane], self.distances(b.clip)[plane]);
                if da >= 0.0 {
                    next.push(a);
                }
                if (da >= 0.0) != (db >= 0.0) {
                    let t = da / (da - db);
                    if t.is_finite() {
                        next.push(a.lerp(b, t));
                    }
                }
            }
            std::mem::swap(&mut polygon, &mut next);
            if polygon.len() < 3 {
                return Vec::new();
            }
        }
        polygon
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f64, y: f64, z: f64, w: f64, corner: usize) -> ClipVertex {
        let mut bary = DVec3::ZERO;
        bary[corner] = 1.0;
        ClipVertex {
            clip: DVec4::new(x, y, z, w),
            bary,
        }
    }

    #[test]
    fn a_vertex_far_outside_is_cut_at_the_guard_band_and_keeps_its_barycentrics() {
        let band = GuardBand { gx: 2.0, gy: 2.0 };
        let far = [
            vertex(0.0, 0.0, 0.5, 1.0, 0),
            vertex(1e30, 0.0, 0.5, 1.0, 1),
            vertex(0.0, 0.5, 0.5, 1.0, 2),
        ];
        assert!(!band.contains(&far.map(|v| v.clip)));
        let polygon = band.clip(far);
        assert_eq!(polygon.len(), 4);
        for v in &polygon {
            assert!(v.clip.x <= 2.0 * v.clip.w + 1e-9);
            // Barycentrics stay a partition of unity and reproduce the position.
            assert!((v.bary.element_sum() - 1.0).abs() < 1e-12);
            let x = v.bary.y * 1e30;
            assert!((x - v.clip.x).abs() <= 1e-9 * x.abs().max(1.0), "{v:?}");
        }
    }

    #[test]
    fn near_and_far_planes_clip_and_nan_vertices_vanish() {
        let band = GuardBand { gx: 2.0, gy: 2.0 };
        let crossing = [
            vertex(0.0, 0.0, -1.0, 1.0, 0),
            vertex(0.5, 0.0, 2.0, 1.0, 1),
            vertex(0.0, 0.5, 0.5, 1.0, 2),
        ];
        let polygon = band.clip(crossing);
        assert!(polygon.len() >= 3);
        assert!(
            polygon
                .iter()
                .all(|v| v.clip.z >= -1e-12 && v.clip.z <= v.clip.w + 1e-12)
        );
        let broken = [
            vertex(f64::NAN, 0.0, 0.5, 1.0, 0),
            vertex(f64::NAN, 0.0, 0.5, 1.0, 1),
            vertex(f64::NAN, 0.5, 0.5, 1.0, 2),
        ];
        assert!(band.clip(broken).is_empty());
    }
}
