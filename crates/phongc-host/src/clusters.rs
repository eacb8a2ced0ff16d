//! Per-cluster light lists: the view frustum cut into screen tiles × depth slices
//! (exponential in depth, as Olsson, Billeter and Assarsson's clustered shading), and for
//! each cluster the lights whose range reaches it. Built on the host each frame; a
//! per-pixel shader finds its cluster from its screen position and depth and loops over
//! that list alone.

use glam::{DMat4, DVec3, DVec4};

/// The view a frame is drawn from: a perspective camera, right-handed, looking down −Z
/// in view space (the camera phongc's scenes and shaders use).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrustumCamera {
    /// World to view space.
    pub view: DMat4,
    /// tan(fov_y / 2).
    pub tan_half_fov_y: f64,
    /// Width / height.
    pub aspect: f64,
    /// The near plane's distance, > 0.
    pub near: f64,
    /// The far plane's distance, > near.
    pub far: f64,
}

impl FrustumCamera {
    /// A camera at `eye` looking at `target`, `fov_y_degrees` the vertical field of view.
    pub fn look_at(
        eye: [f64; 3],
        target: [f64; 3],
        up: [f64; 3],
        fov_y_degrees: f64,
        aspect: f64,
        near: f64,
        far: f64,
    ) -> Self {
        FrustumCamera {
            view: glam::dcamera::rh::view::look_at_mat4(eye.into(), target.into(), up.into()),
            tan_half_fov_y: (fov_y_degrees.to_radians() / 2.0).tan(),
            aspect,
            near,
            far,
        }
    }
}

/// How the frustum is cut: `tiles_x` × `tiles_y` screen tiles, `slices` depth slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ClusterGrid {
    /// Tiles across the screen (x).
    pub tiles_x: u32,
    /// Tiles down the screen (y).
    pub tiles_y: u32,
    /// Depth slices from near to far.
    pub slices: u32,
}

impl Default for ClusterGrid {
    /// 16 × 8 tiles × 32 slices: 4,096 clusters.
    fn default() -> Self {
        ClusterGrid {
            tiles_x: 16,
            tiles_y: 8,
            slices: 32,
        }
    }
}

/// A light as the grid sees it: where it is and how far it reaches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterLight {
    /// World position (unused for a light that reaches everywhere).
    pub position: [f64; 3],
    /// How far it reaches ([`crate::range`]); `None`: everywhere (a directional or an
    /// unattenuated light).
    pub range: Option<f64>,
}

impl ClusterLight {
    /// A light at `position` that reaches `range`.
    pub fn at(position: [f64; 3], range: f64) -> Self {
        ClusterLight {
            position,
            range: Some(range),
        }
    }

    /// A light in every cluster's list.
    pub fn everywhere() -> Self {
        ClusterLight {
            position: [0.0; 3],
            range: None,
        }
    }
}

/// Each cluster's lights, as flat arrays a GPU buffer takes: cluster `c`'s light indices
/// are `indices[offsets[c]..offsets[c + 1]]`, in increasing order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClusterLists {
    /// The grid the lists are for.
    pub grid: ClusterGrid,
    /// Where each cluster's list starts in `indices`, and one past the last.
    pub offsets: Vec<u32>,
    /// Light indices, cluster after cluster.
    pub indices: Vec<u32>,
}

impl ClusterLists {
    /// The lists as a dynamic shader reads them from its `u32` lists buffer: each
    /// cluster's start, then one past the last's end (offset by their own count, so they
    /// index the same buffer), then the light indices.
    pub fn shader_lists(&self) -> Vec<u32> {
        let base = self.offsets.len() as u32;
        let mut lists: Vec<u32> = self.offsets.iter().map(|o| o + base).collect();
        lists.extend(&self.indices);
        lists
    }

    /// The lights of cluster `cluster` (see [`ClusterGrid::cluster`]).
    pub fn lights_of(&self, cluster: usize) -> &[u32] {
        &self.indices[self.offsets[cluster] as usize..self.offsets[cluster + 1] as usize]
    }
}

impl ClusterGrid {
    /// How many clusters there are.
    pub fn len(&self) -> usize {
        (self.tiles_x * self.tiles_y * self.slices) as usize
    }

    /// Whether the grid has no cluster.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The index of the cluster at tile (`x`, `y`) (x from the left, y from the bottom)
    /// and slice `z` (from the near plane).
    pub fn cluster(&self, x: u32, y: u32, z: u32) -> usize {
        (x + self.tiles_x * (y + self.tiles_y * z)) as usize
    }

    /// `(tiles across, tiles down, slices)` and `(near, slices / ln(far / near), 0)`: the
    /// dynamic shaders' `cluster_grid` and `cluster_depth` uniforms for `camera`.
    pub fn uniforms(&self, camera: &FrustumCamera) -> ([f32; 3], [f32; 3]) {
        let per_log = f64::from(self.slices) / (camera.far / camera.near).ln();
        (
            [self.tiles_x, self.tiles_y, self.slices].map(|n| n as f32),
            [camera.near as f32, per_log as f32, 0.0],
        )
    }

    /// The depth (distance along −Z in view space) where slice `k` starts: near ·
    /// (far / near)^(k / slices).
    pub fn slice_start(&self, camera: &FrustumCamera, k: u32) -> f64 {
        camera.near * (camera.far / camera.near).powf(f64::from(k) / f64::from(self.slices))
    }

    /// The cluster a shader at normalized device coordinates (`ndc_x`, `ndc_y`) in
    /// [−1, 1] and view depth `depth` reads, as it computes it; `None` outside the
    /// frustum.
    pub fn cluster_at(
        &self,
        camera: &FrustumCamera,
        ndc_x: f64,
        ndc_y: f64,
        depth: f64,
    ) -> Option<usize> {
        if !(depth >= camera.near && depth <= camera.far) {
            return None;
        }
        let tile = |ndc: f64, n: u32| {
            let t = tile_position(ndc, n);
            (t >= 0.0 && t < f64::from(n) + 1.0).then(|| (t as u32).min(n - 1))
        };
        let z = self.slice_of(camera, depth);
        Some(self.cluster(tile(ndc_x, self.tiles_x)?, tile(ndc_y, self.tiles_y)?, z))
    }

    /// The slice holding view depth `depth`, clamped into the grid.
    fn slice_of(&self, camera: &FrustumCamera, depth: f64) -> u32 {
        let slice = ((depth / camera.near).ln() / (camera.far / camera.near).ln()
            * f64::from(self.slices))
        .floor();
        (slice.max(0.0) as u32).min(self.slices - 1)
    }

    /// Every cluster's lights for `camera`: a light with a range is listed in each
    /// cluster whose view-space bounding box its range sphere touches (so never missing
    /// from a cluster it reaches; sometimes listed in a corner it misses), a light
    /// without one in every cluster.
    pub fn build(&self, camera: &FrustumCamera, lights: &[ClusterLight]) -> ClusterLists {
        let clusters = self.len();
        // (cluster, light) pairs in light order; a stable counting sort by cluster then
        // keeps each list in light order.
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (index, light) in lights.iter().enumerate() {
            let index = index as u32;
            match light.range {
                None => pairs.extend((0..clusters as u32).map(|c| (c, index))),
                Some(range) => self.reached(camera, light.position, range, |c| {
                    pairs.push((c as u32, index))
                }),
            }
        }
        let mut offsets = vec![0u32; clusters + 1];
        for &(c, _) in &pairs {
            offsets[c as usize + 1] += 1;
        }
        for c in 0..clusters {
            offsets[c + 1] += offsets[c];
        }
        let mut next = offsets.clone();
        let mut indices = vec![0u32; pairs.len()];
        for (c, light) in pairs {
            indices[next[c as usize] as usize] = light;
            next[c as usize] += 1;
        }
        ClusterLists {
            grid: *self,
            offsets,
            indices,
        }
    }

    /// Calls `found` with each cluster whose box the sphere at `position` (world) of
    /// radius `range` touches.
    fn reached(
        &self,
        camera: &FrustumCamera,
        position: [f64; 3],
        range: f64,
        mut found: impl FnMut(usize),
    ) {
        let centre = (camera.view * DVec4::from((DVec3::from(position), 1.0))).truncate();
        let depth = -centre.z;
        // A shader finds its cluster in f32: a point within rounding of a cluster's face
        // may land in the neighbour. The sphere grows by more than that rounding (about
        // 1e-7 of the depth), so a light that reaches a point is in either cluster's list.
        let range = range * (1.0 + MARGIN) + MARGIN * depth.abs();
        let (near, far) = (
            (depth - range).max(camera.near),
            (depth + range).min(camera.far),
        );
        // Not `near > far` alone: a NaN position reaches nothing.
        if near.partial_cmp(&far).is_none_or(|o| o.is_gt()) {
            return;
        }
        let (sx, sy) = (camera.tan_half_fov_y * camera.aspect, camera.tan_half_fov_y);
        for z in self.slice_of(camera, near)..=self.slice_of(camera, far) {
            let (z0, z1) = (self.slice_start(camera, z), self.slice_start(camera, z + 1));
            // The part of the sphere's depth range in this slice bounds its NDC extent:
            // x / d is monotonic in d, so the extremes are at the two depths.
            let (d0, d1) = (z0.max(depth - range), z1.min(depth + range));
            if d0.partial_cmp(&d1).is_none_or(|o| o.is_gt()) {
                continue;
            }
            let extent = |lo: f64, hi: f64, scale: f64| {
                let at = |v: f64, d: f64| v / (d * scale);
                let lows = [at(lo, d0), at(lo, d1)];
                let highs = [at(hi, d0), at(hi, d1)];
                (lows[0].min(lows[1]), highs[0].max(highs[1]))
            };
            // The tiles an NDC interval touches (none where it is off screen).
            let tiles = |(lo, hi): (f64, f64), n: u32| {
                let first = tile_position(lo, n).max(0.0) as u32;
                let last = tile_position(hi, n).min(f64::from(n) - 1.0);
                (last >= 0.0)
                    .then_some(first..=last as u32)
                    .into_iter()
                    .flatten()
            };
            let xs = extent(centre.x - range, centre.x + range, sx);
            let ys = extent(centre.y - range, centre.y + range, sy);
            if xs.1 < -1.0 || xs.0 > 1.0 || ys.1 < -1.0 || ys.0 > 1.0 {
                continue;
            }
            for y in tiles(ys, self.tiles_y) {
                for x in tiles(xs, self.tiles_x) {
                    let (lo, hi) = self.cluster_box(x, y, (z0, z1), (sx, sy));
                    let nearest = centre.clamp(lo, hi);
                    if nearest.distance_squared(centre) <= range * range {
                        found(self.cluster(x, y, z));
                    }
                }
            }
        }
    }

    /// The view-space box around the frustum piece of tile (`x`, `y`) between depths
    /// `z0` and `z1`.
    fn cluster_box(
        &self,
        x: u32,
        y: u32,
        (z0, z1): (f64, f64),
        (sx, sy): (f64, f64),
    ) -> (DVec3, DVec3) {
        let ndc = |t: u32, n: u32| -1.0 + 2.0 * f64::from(t) / f64::from(n);
        let (x0, x1) = (ndc(x, self.tiles_x), ndc(x + 1, self.tiles_x));
        let (y0, y1) = (ndc(y, self.tiles_y), ndc(y + 1, self.tiles_y));
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for d in [z0, z1] {
            for nx in [x0, x1] {
                for ny in [y0, y1] {
                    let corner = DVec3::new(nx * d * sx, ny * d * sy, -d);
                    lo = lo.min(corner);
                    hi = hi.max(corner);
                }
            }
        }
        (lo, hi)
    }
}

/// How much a light's sphere grows, relative to its range and depth, against the shader's
/// f32 rounding of its cluster.
const MARGIN: f64 = 1e-4;

/// Where NDC coordinate `ndc` falls among `n` tiles across [−1, 1], unclamped: tile `t`
/// covers [t, t + 1).
fn tile_position(ndc: f64, n: u32) -> f64 {
    ((ndc + 1.0) / 2.0 * f64::from(n)).floor()
}

#[cfg(test)]
mod tests;
