//! Per-cluster light lists: the view frustum cut into screen tiles × depth slices
//! (exponential in depth, as Olsson, Billeter and Assarsson's clustered shading), and for
//! each cluster the windowed lights whose range reaches it and the lights without a range
//! that its error budget does not leave out (`budget.rs`). Built on the host each frame; a
//! per-pixel shader finds its cluster from its screen position and depth and loops over
//! that list alone.

use crate::{Aabb, Colors, RegionView, Surface};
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

impl ClusterGrid {
    /// The finer grid: 32 × 32 tiles × 64 slices, 65,536 clusters.
    pub const FINE: ClusterGrid = ClusterGrid {
        tiles_x: 32,
        tiles_y: 32,
        slices: 64,
    };

    /// The grid for a frame of `lights`: [`ClusterGrid::FINE`] for many windowed lights
    /// (256 or more) and few without a range (64 or fewer), the default otherwise. A finer
    /// grid gives each cluster's list fewer of the lights that miss its points (1,024
    /// windowed lights on the benchmark's floor: a mean list of 14.3 against 28.1, the
    /// frame 1.7× faster on lavapipe), and costs the host time per cluster whatever the
    /// lights, and for each light without a range one bound per cluster (BENCHMARKS.md,
    /// "Many lights").
    pub fn for_lights(lights: &[ClusterLight]) -> ClusterGrid {
        let fading = lights
            .iter()
            .filter(|l| matches!(l.reach, Reach::Fading { .. }))
            .count();
        if lights.len() - fading >= 256 && fading <= 64 {
            ClusterGrid::FINE
        } else {
            ClusterGrid::default()
        }
    }
}

/// A light as the grid sees it: where it is and how it falls off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterLight {
    /// World position; `None` for a directional light.
    pub position: Option<[f64; 3]>,
    /// How it falls off with distance.
    pub reach: Reach,
}

/// How a light falls off, as a list sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reach {
    /// A windowed light: it adds exactly nothing from this range on, so it is listed
    /// exactly where its sphere touches, and leaving it out elsewhere costs nothing.
    Within(f64),
    /// OpenGL's light, without a range: at distance d its term is at most its colours'
    /// (times the coefficients it meets, and N·L and the highlight where a [`Surface`]
    /// tells them) over c + l·d + q·d², and a list may leave it out within its budget.
    Fading {
        /// (constant, linear, quadratic); (1, 0, 0) for a directional light.
        attenuation: [f64; 3],
        /// Its ambient, diffuse and specular colours.
        colors: Colors,
        /// L for a directional light (unit); unused for a light at a position.
        to_light: [f64; 3],
    },
}

impl ClusterLight {
    /// A windowed light at `position` that reaches `range`.
    pub fn at(position: [f64; 3], range: f64) -> Self {
        ClusterLight {
            position: Some(position),
            reach: Reach::Within(range),
        }
    }

    /// A light at `position` without a range, attenuated by (c, l, q), of ambient,
    /// diffuse and specular `colors`.
    pub fn fading(position: [f64; 3], attenuation: [f64; 3], colors: Colors) -> Self {
        ClusterLight {
            position: Some(position),
            reach: Reach::Fading {
                attenuation,
                colors,
                to_light: [0.0; 3],
            },
        }
    }

    /// A directional light of `colors` whose L is `to_light` (any length but zero).
    pub fn directional(to_light: [f64; 3], colors: Colors) -> Self {
        let l = DVec3::from(to_light).try_normalize().unwrap_or(DVec3::Z);
        ClusterLight {
            position: None,
            reach: Reach::Fading {
                attenuation: [1.0, 0.0, 0.0],
                colors,
                to_light: l.to_array(),
            },
        }
    }

    /// A light in every list, whatever the budget.
    pub fn everywhere() -> Self {
        ClusterLight::directional([0.0, 0.0, 1.0], [[f64::INFINITY; 3]; 3])
    }

    /// The most the light adds at a point `distance` from it to any surface whose
    /// coefficients are at most 1 (0 for a windowed light from its range on).
    pub fn bound_at(&self, distance: f64) -> f64 {
        match self.reach {
            Reach::Within(range) if distance >= range => 0.0,
            Reach::Within(_) => f64::INFINITY,
            Reach::Fading {
                attenuation,
                colors,
                ..
            } => {
                let brightest = (0..3)
                    .map(|c| colors.iter().map(|k| k[c].max(0.0)).sum::<f64>())
                    .fold(0.0, f64::max);
                let distance = if self.position.is_some() {
                    distance
                } else {
                    1.0
                };
                crate::attenuated_bound(attenuation, brightest, distance)
            }
        }
    }

    /// The most the light adds to `surface` at any point of `region` seen from `eye`
    /// (0 for a windowed light whose sphere does not touch the region).
    pub fn bound_over(&self, surface: &Surface, region: &Aabb, eye: DVec3) -> f64 {
        self.bound_in(&RegionView::new(surface, region, eye), region)
    }

    /// [`ClusterLight::bound_over`] the region `view` is of (`region`), the view made once
    /// for every light.
    pub fn bound_in(&self, view: &RegionView<'_>, region: &Aabb) -> f64 {
        let distance = self
            .position
            .map_or(1.0, |p| region.distance(DVec3::from(p)));
        match self.reach {
            Reach::Within(range) if distance >= range => 0.0,
            Reach::Within(_) => f64::INFINITY,
            Reach::Fading {
                attenuation,
                colors,
                to_light,
            } => {
                let light = (self.position.map(DVec3::from), DVec3::from(to_light));
                let term = view.bound(light, &colors, distance);
                crate::attenuated_bound(attenuation, term, distance)
            }
        }
    }
}

/// The list of an object whose mesh lies inside the sphere at `centre` of `radius` (world
/// space): every windowed light whose sphere touches it, and the lights without a range
/// but those left out within `budget` (summed over what each can add at the sphere's
/// nearest point), in increasing order.
pub fn object_list(
    lights: &[ClusterLight],
    (centre, radius): ([f64; 3], f64),
    budget: f64,
) -> Vec<u32> {
    let centre = DVec3::from(centre);
    select(
        lights,
        budget,
        |light| {
            let distance = light
                .position
                .map_or(1.0, |p| (DVec3::from(p).distance(centre) - radius).max(0.0));
            match light.reach {
                Reach::Within(range) => distance <= range * (1.0 + MARGIN),
                Reach::Fading { .. } => false,
            }
        },
        |light| {
            light.bound_at(
                light
                    .position
                    .map_or(1.0, |p| (DVec3::from(p).distance(centre) - radius).max(0.0)),
            )
        },
    )
    .0
}

/// The list of the object `surface` is, seen from `eye` (per-vertex models read it): every
/// windowed light whose sphere touches the surface's box, and the lights without a range
/// but those left out within `budget`, each bounded over the box with the surface's
/// normals, coefficients and exponent.
pub fn surface_list(
    lights: &[ClusterLight],
    surface: &Surface,
    eye: [f64; 3],
    budget: f64,
) -> Vec<u32> {
    surface_selection(lights, surface, eye, budget).0
}

/// [`surface_list`], and what it leaves out (for saying what an object's list did not
/// visit, and what that can cost).
pub fn surface_selection(
    lights: &[ClusterLight],
    surface: &Surface,
    eye: [f64; 3],
    budget: f64,
) -> (Vec<u32>, LeftOut) {
    let region = surface.bounds.grown(MARGIN);
    let view = RegionView::new(surface, &region, DVec3::from(eye));
    select(
        lights,
        budget,
        |light| match (light.reach, light.position) {
            (Reach::Within(range), Some(p)) => {
                region.distance(DVec3::from(p)) <= range * (1.0 + MARGIN)
            }
            (Reach::Within(_), None) => true,
            (Reach::Fading { .. }, _) => false,
        },
        |light| light.bound_in(&view, &region),
    )
}

/// The indices of `lights` a list keeps, in increasing order: the windowed ones
/// `windowed_reaches`, and the others but those the budget leaves out by `bound`; and
/// what it leaves out.
fn select(
    lights: &[ClusterLight],
    budget: f64,
    windowed_reaches: impl Fn(&ClusterLight) -> bool,
    bound: impl Fn(&ClusterLight) -> f64,
) -> (Vec<u32>, LeftOut) {
    let mut list = Vec::new();
    let mut fading = Vec::new();
    let mut bounds = Vec::new();
    for (i, light) in lights.iter().enumerate() {
        match light.reach {
            Reach::Within(_) => {
                if windowed_reaches(light) {
                    list.push(i as u32);
                }
            }
            Reach::Fading { .. } => {
                fading.push(i as u32);
                bounds.push(bound(light));
            }
        }
    }
    let left_out = LeftOut::of(&fading, &bounds, budget);
    list.extend(
        fading
            .iter()
            .filter(|i| left_out.lights.binary_search(i).is_err()),
    );
    list.sort_unstable();
    (list, left_out)
}

/// The lights without a range a list leaves out within its budget.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LeftOut {
    /// Their indices, in increasing order.
    pub lights: Vec<u32>,
    /// The most they add together anywhere the list is read: the sum of their bounds,
    /// within the budget.
    pub bound: f64,
}

impl LeftOut {
    /// What the budget leaves out of `fading` (light indices, increasing), each bounded
    /// by the same element of `bounds`.
    fn of(fading: &[u32], bounds: &[f64], budget: f64) -> LeftOut {
        let mut kept = vec![false; fading.len()];
        crate::budget::Selector::default().select(bounds, budget, |k| kept[k] = true);
        let mut left_out = LeftOut::default();
        for (k, _) in kept.iter().enumerate().filter(|(_, kept)| !**kept) {
            left_out.lights.push(fading[k]);
            left_out.bound += bounds[k];
        }
        left_out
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

/// The most entries a dynamic shader's lists buffer may hold: per-object starts and
/// lengths reach the shader as f32s, exact up to 2²⁴.
pub const MAX_LIST_ENTRIES: usize = 1 << 24;

impl ClusterGrid {
    /// The most `u32`s [`ClusterLists::shader_lists`] can hold for `lights` lights on this
    /// grid (every cluster's start and the last end, and every light in every cluster):
    /// what to size a lists buffer for; at most [`MAX_LIST_ENTRIES`] can be read.
    pub fn max_list_entries(&self, lights: usize) -> usize {
        (self.len() + 1).saturating_add(self.len().saturating_mul(lights))
    }

    /// How many clusters there are.
    pub fn len(&self) -> usize {
        (self.tiles_x * self.tiles_y * self.slices) as usize
    }

    /// Whether the grid has no cluster.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The tile (x from the left, y from the bottom) and slice of cluster `cluster`: what
    /// [`ClusterGrid::cluster`] takes.
    pub fn coordinates(&self, cluster: usize) -> (u32, u32, u32) {
        let c = cluster as u32;
        (
            c % self.tiles_x,
            c / self.tiles_x % self.tiles_y,
            c / (self.tiles_x * self.tiles_y),
        )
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

    /// The cluster whose list a per-pixel shader reads at world point `p`: the tile of
    /// its projection and the slice of its depth, each clamped into the grid as the
    /// shader clamps them (so a point on the frustum's edge reads the edge's cluster).
    pub fn cluster_of_point(&self, camera: &FrustumCamera, p: [f64; 3]) -> usize {
        let view = (camera.view * DVec4::from((DVec3::from(p), 1.0))).truncate();
        let depth = -view.z;
        let tile = |v: f64, scale: f64, n: u32| {
            let t = tile_position(v / (depth * scale), n);
            // NaN converts to 0: in the grid, as the shader keeps it.
            (t.max(0.0) as u32).min(n - 1)
        };
        let (sx, sy) = (camera.tan_half_fov_y * camera.aspect, camera.tan_half_fov_y);
        self.cluster(
            tile(view.x, sx, self.tiles_x),
            tile(view.y, sy, self.tiles_y),
            self.slice_of(camera, depth),
        )
    }

    /// The slice holding view depth `depth`, clamped into the grid.
    fn slice_of(&self, camera: &FrustumCamera, depth: f64) -> u32 {
        let slice = ((depth / camera.near).ln() / (camera.far / camera.near).ln()
            * f64::from(self.slices))
        .floor();
        (slice.max(0.0) as u32).min(self.slices - 1)
    }

    /// Every cluster's lights for `camera`: a windowed light is listed in each cluster
    /// whose view-space bounding box its range sphere touches (so never missing from a
    /// cluster it reaches; sometimes listed in a corner it misses); a light without a
    /// range in every cluster but those that leave it out within `budget` (in the [0, 1]
    /// output's units; [`crate::HALF_LEVEL`] by default): a cluster leaves out the lights
    /// that can add the least at its box's nearest point (to a surface whose coefficients
    /// are at most 1, with N·L and the highlight at most 1), while their sum there stays
    /// within the budget.
    pub fn build(
        &self,
        camera: &FrustumCamera,
        lights: &[ClusterLight],
        budget: f64,
    ) -> ClusterLists {
        self.lists(camera, lights, None, budget)
    }

    /// [`ClusterGrid::build`] for `surfaces` (the per-pixel objects that read the
    /// lists): a cluster where no surface's box lies gets no list (no pixel reads it); in
    /// the others a windowed light is listed only where its sphere also touches a
    /// surface's part of the cluster, and a light without a range is bounded over those
    /// parts with each surface's normals, coefficients and exponent, seen from the eye.
    pub fn build_for(
        &self,
        camera: &FrustumCamera,
        lights: &[ClusterLight],
        surfaces: &[Surface],
        budget: f64,
    ) -> ClusterLists {
        self.lists(camera, lights, Some(surfaces), budget)
    }

    fn lists(
        &self,
        camera: &FrustumCamera,
        lights: &[ClusterLight],
        surfaces: Option<&[Surface]>,
        budget: f64,
    ) -> ClusterLists {
        let clusters = self.len();
        let parts = surfaces.map(|s| self.surface_parts(camera, s));
        let touches = |c: usize, position: [f64; 3], range: f64| {
            parts.as_ref().is_none_or(|parts| {
                parts[c]
                    .iter()
                    .any(|(_, part)| part.distance(DVec3::from(position)) <= range * (1.0 + MARGIN))
            })
        };
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        let mut fading = Vec::new();
        for (index, light) in lights.iter().enumerate() {
            let index = index as u32;
            match (light.reach, light.position) {
                (Reach::Within(range), Some(position)) => {
                    self.reached(camera, position, range, |c| {
                        if touches(c, position, range) {
                            pairs.push((c as u32, index))
                        }
                    })
                }
                // A windowed light with no position is nowhere in particular: everywhere.
                (Reach::Within(_), None) => pairs.extend(
                    (0..clusters)
                        .filter(|&c| parts.as_ref().is_none_or(|p| !p[c].is_empty()))
                        .map(|c| (c as u32, index)),
                ),
                (Reach::Fading { .. }, _) => fading.push(index),
            }
        }
        if !fading.is_empty() {
            let pairs_of = (&mut pairs, budget);
            self.fading_pairs(
                camera,
                lights,
                &fading,
                (parts.as_deref(), surfaces),
                pairs_of,
            );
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
        // Windowed lights came first: each list in light order again.
        for c in 0..clusters {
            indices[offsets[c] as usize..offsets[c + 1] as usize].sort_unstable();
        }
        ClusterLists {
            grid: *self,
            offsets,
            indices,
        }
    }

    /// For each cluster, the surfaces that may lie in it and the part of each in it: the
    /// world box of the cluster's frustum piece, grown by the shader's f32 rounding of
    /// its cluster (see `MARGIN`), met with the surface's box.
    fn surface_parts(&self, camera: &FrustumCamera, surfaces: &[Surface]) -> Vec<ClusterParts> {
        let to_world = camera.view.inverse();
        let (sx, sy) = (camera.tan_half_fov_y * camera.aspect, camera.tan_half_fov_y);
        let mut parts = vec![Vec::new(); self.len()];
        let whole = ClusterGrid {
            tiles_x: 1,
            tiles_y: 1,
            slices: self.slices,
        };
        for z in 0..self.slices {
            let (z0, z1) = (self.slice_start(camera, z), self.slice_start(camera, z + 1));
            let slack = MARGIN * (1.0 + z1);
            // Every piece of the slice, and so every part below, lies in the box around
            // the whole slice: where no surface meets that box, no cluster of it has a part.
            let slice = whole
                .piece_corners(0, 0, (z0, z1), (sx, sy))
                .map(|c| to_world.transform_point3(c).to_array());
            let meets = Aabb::around(slice).is_some_and(|slice| {
                let slice = slice.grown(2.0 * slack);
                surfaces
                    .iter()
                    .any(|s| slice.intersection(&s.bounds.grown(slack)).is_some())
            });
            if !meets {
                continue;
            }
            for y in 0..self.tiles_y {
                for x in 0..self.tiles_x {
                    let corners = self
                        .piece_corners(x, y, (z0, z1), (sx, sy))
                        .map(|c| to_world.transform_point3(c));
                    let Some(piece) = Aabb::around(corners.map(|c| c.to_array())) else {
                        continue;
                    };
                    let piece = piece.grown(slack);
                    let here = &mut parts[self.cluster(x, y, z)];
                    for (i, surface) in surfaces.iter().enumerate() {
                        let bounds = surface.bounds.grown(slack);
                        // A flat surface (a floor, a wall) meets the piece where its
                        // plane cuts the piece's edges: far less than the piece's box.
                        let slab = match flat_axis(&surface.bounds) {
                            Some(axis) => plane_cut(&corners, axis, surface.bounds.lo[axis]),
                            None => Some(piece),
                        };
                        if let Some(part) = slab
                            .map(|s| s.grown(slack))
                            .and_then(|s| s.intersection(&bounds))
                        {
                            here.push((i, part));
                        }
                    }
                }
            }
        }
        parts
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

    /// The eight view-space corners of the frustum piece of tile (`x`, `y`) between
    /// depths `z0` and `z1`.
    fn piece_corners(
        &self,
        x: u32,
        y: u32,
        (z0, z1): (f64, f64),
        (sx, sy): (f64, f64),
    ) -> [DVec3; 8] {
        let ndc = |t: u32, n: u32| -1.0 + 2.0 * f64::from(t) / f64::from(n);
        let (x0, x1) = (ndc(x, self.tiles_x), ndc(x + 1, self.tiles_x));
        let (y0, y1) = (ndc(y, self.tiles_y), ndc(y + 1, self.tiles_y));
        let mut corners = [DVec3::ZERO; 8];
        let mut k = 0;
        for d in [z0, z1] {
            for nx in [x0, x1] {
                for ny in [y0, y1] {
                    corners[k] = DVec3::new(nx * d * sx, ny * d * sy, -d);
                    k += 1;
                }
            }
        }
        corners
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
        let corners = self.piece_corners(x, y, (z0, z1), (sx, sy));
        corners.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), c| (lo.min(*c), hi.max(*c)),
        )
    }
}

/// The axis along which `bounds` has no thickness, if any (a plane's box).
fn flat_axis(bounds: &Aabb) -> Option<usize> {
    (0..3).find(|&k| bounds.hi[k] - bounds.lo[k] <= 1e-9 * (1.0 + bounds.lo[k].abs()))
}

/// The box around where the plane `x[axis] = at` cuts the frustum piece of `corners`
/// (`piece_corners` order: corner k has its depth, x and y sides in bits 2, 1, 0), if it
/// does: the points where the piece's twelve edges cross the plane.
fn plane_cut(corners: &[DVec3; 8], axis: usize, at: f64) -> Option<Aabb> {
    let mut crossings = Vec::with_capacity(12);
    for a in 0..8 {
        for bit in [1, 2, 4] {
            let b = a | bit;
            if b == a {
                continue;
            }
            let (p, q) = (corners[a], corners[b]);
            let (u, v) = (p[axis] - at, q[axis] - at);
            if u == 0.0 {
                crossings.push(p.to_array());
            }
            if v == 0.0 {
                crossings.push(q.to_array());
            }
            if (u < 0.0) != (v < 0.0) && u != 0.0 && v != 0.0 {
                let t = u / (u - v);
                let mut point = p + (q - p) * t;
                point[axis] = at;
                crossings.push(point.to_array());
            }
        }
    }
    Aabb::around(crossings)
}

/// The surfaces that may lie in one cluster, each with its part there: (surface index,
/// the part's box).
type ClusterParts = Vec<(usize, Aabb)>;

/// How much a light's sphere grows, relative to its range and depth, against the shader's
/// f32 rounding of its cluster.
const MARGIN: f64 = 1e-4;

/// Where NDC coordinate `ndc` falls among `n` tiles across [−1, 1], unclamped: tile `t`
/// covers [t, t + 1).
fn tile_position(ndc: f64, n: u32) -> f64 {
    ((ndc + 1.0) / 2.0 * f64::from(n)).floor()
}

mod fading;

#[cfg(test)]
mod tests;
