//! The lights without a range in each cluster's list: each light's bound over the
//! cluster (over the surfaces' parts of it, where surfaces are known), and what the
//! budget leaves out.

use super::{ClusterGrid, ClusterLight, ClusterParts, FrustumCamera, LeftOut, MARGIN, Reach};
use crate::{Aabb, RegionView, Surface};
use glam::{DVec3, DVec4};

impl ClusterGrid {
    /// Adds to `pairs` the (cluster, light) pairs of `fading`, the lights without a
    /// range: in each cluster, those `budget` does not leave out.
    pub(super) fn fading_pairs(
        &self,
        camera: &FrustumCamera,
        lights: &[ClusterLight],
        fading: &[u32],
        surfaces: (Option<&[ClusterParts]>, Option<&[Surface]>),
        (pairs, budget): (&mut Vec<(u32, u32)>, f64),
    ) {
        let b = &FadingBounds::new(camera, lights, fading, surfaces);
        let with_part = |c: usize| b.parts.is_none_or(|parts| !parts[c].is_empty());
        if budget.is_nan() || budget <= 0.0 {
            for c in (0..self.len()).filter(|&c| with_part(c)) {
                pairs.extend(b.fading.iter().map(|&i| (c as u32, i)));
            }
            return;
        }
        let in_view = b.in_view();
        let mut selector = crate::budget::Selector::default();
        let mut bounds = vec![0.0; b.fading.len()];
        for z in 0..self.slices {
            for y in 0..self.tiles_y {
                for x in 0..self.tiles_x {
                    if self.cluster_bounds(b, &in_view, (x, y, z), &mut bounds) {
                        let c = self.cluster(x, y, z);
                        selector.select(&bounds, budget, |k| pairs.push((c as u32, b.fading[k])));
                    }
                }
            }
        }
    }

    /// Each fading light's bound over cluster (`x`, `y`, `z`), into `bounds`; false
    /// where the cluster has no surface's part (no pixel reads its list).
    fn cluster_bounds(
        &self,
        b: &FadingBounds<'_>,
        in_view: &[(Option<DVec3>, ClusterLight)],
        (x, y, z): (u32, u32, u32),
        bounds: &mut [f64],
    ) -> bool {
        let camera = b.camera;
        let (sx, sy) = (camera.tan_half_fov_y * camera.aspect, camera.tan_half_fov_y);
        let (z0, z1) = (self.slice_start(camera, z), self.slice_start(camera, z + 1));
        // The point a shader shades may lie outside its cluster by f32 rounding of its
        // cluster (see `MARGIN`): each box is taken that much nearer.
        let slack = MARGIN * (1.0 + z1);
        let c = self.cluster(x, y, z);
        match b.parts {
            None => {
                let (lo, hi) = self.cluster_box(x, y, (z0, z1), (sx, sy));
                for (bound, (position, light)) in bounds.iter_mut().zip(in_view) {
                    let distance =
                        position.map_or(1.0, |p| (p.clamp(lo, hi).distance(p) - slack).max(0.0));
                    *bound = light.bound_at(distance);
                }
                true
            }
            Some(parts) if parts[c].is_empty() => false,
            Some(parts) => {
                let views: Vec<(RegionView<'_>, &Aabb)> = parts[c]
                    .iter()
                    .map(|(s, part)| (RegionView::new(&b.surfaces[*s], part, b.eye), part))
                    .collect();
                for (bound, (_, light)) in bounds.iter_mut().zip(in_view) {
                    *bound = views
                        .iter()
                        .map(|(view, part)| light.bound_in(view, part))
                        .fold(0.0, f64::max);
                }
                true
            }
        }
    }

    /// What the list of cluster `cluster` (see [`ClusterGrid::cluster`]) leaves out, as
    /// [`ClusterGrid::build`] (`surfaces` `None`) or [`ClusterGrid::build_for`] builds it:
    /// for saying what a pixel's list did not visit, and what that can cost.
    pub fn left_out(
        &self,
        camera: &FrustumCamera,
        lights: &[ClusterLight],
        surfaces: Option<&[Surface]>,
        budget: f64,
        cluster: usize,
    ) -> LeftOut {
        let fading: Vec<u32> = (0..lights.len() as u32)
            .filter(|&i| matches!(lights[i as usize].reach, Reach::Fading { .. }))
            .collect();
        let parts = surfaces.map(|s| self.surface_parts(camera, s));
        let b = FadingBounds::new(camera, lights, &fading, (parts.as_deref(), surfaces));
        let (x, y, z) = self.coordinates(cluster);
        let mut bounds = vec![0.0; fading.len()];
        if cluster >= self.len() || !self.cluster_bounds(&b, &b.in_view(), (x, y, z), &mut bounds) {
            return LeftOut::default();
        }
        LeftOut::of(&fading, &bounds, budget)
    }
}

/// What bounding the lights without a range needs: the camera, every light, which of
/// them fade, and the surfaces' parts per cluster (where surfaces are known).
struct FadingBounds<'a> {
    camera: &'a FrustumCamera,
    lights: &'a [ClusterLight],
    fading: &'a [u32],
    parts: Option<&'a [ClusterParts]>,
    surfaces: &'a [Surface],
    /// The camera's position in world space.
    eye: DVec3,
}

impl<'a> FadingBounds<'a> {
    fn new(
        camera: &'a FrustumCamera,
        lights: &'a [ClusterLight],
        fading: &'a [u32],
        (parts, surfaces): (Option<&'a [ClusterParts]>, Option<&'a [Surface]>),
    ) -> Self {
        FadingBounds {
            camera,
            lights,
            fading,
            parts,
            surfaces: surfaces.unwrap_or_default(),
            eye: camera.view.inverse().transform_point3(DVec3::ZERO),
        }
    }

    /// Each fading light with its position in view space.
    fn in_view(&self) -> Vec<(Option<DVec3>, ClusterLight)> {
        self.fading
            .iter()
            .map(|&i| {
                let light = self.lights[i as usize];
                let position = light
                    .position
                    .map(|p| (self.camera.view * DVec4::from((DVec3::from(p), 1.0))).truncate());
                (position, light)
            })
            .collect()
    }
}
