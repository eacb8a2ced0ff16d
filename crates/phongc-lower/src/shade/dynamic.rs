//! The run-time lights' loop (docs/language.md, "Lights at run time"): each light record the selection picks, read from
//! a buffer, lit by the same terms as a baked light of its kind.
//!
//! One formula serves every kind, so the loop has no branch on it: a directional light's
//! record holds L with w = 0, which is taken for `position − P` (unit: distance 1,
//! attenuation (1, 0, 0) gives 1), and a light without a cone has cos(cutoff) below every
//! cosine and exponent 0, so its spot factor is 1 (and the cone is not evaluated). A light
//! past its range, at the surface point itself, or named by a stale list entry (index ≥
//! count) adds nothing, and one past its range or stale costs no more than the test.

use super::{Shade, Surface};
use crate::builder::FunctionBuilder;
use naga::{BinaryOperator as Op, Expression, Handle, MathFunction as M};
use phongc_plan::{DynamicLights, LightSelection};

type Expr = Handle<Expression>;

use crate::terms::record::{AMBIENT, ATTENUATION, DIFFUSE, POSITION, SPECULAR, SPOT_DIRECTION};

impl Shade<'_> {
    /// The sum of the terms of every run-time light `lights` selects.
    pub(super) fn dynamic_lights(&mut self, lights: DynamicLights, at: &Surface) -> Expr {
        let t = self.cx.types;
        let uint = t.uint(&mut self.cx.module.types);
        let zero = self.f.float(0.0);
        let zero3 = self.f.splat3(zero);
        let sum = self.f.local("light_sum", t.vec3);
        self.f.store(sum, zero3);
        let p = self.argument(lights.surface);
        let count = self.load(lights.count);
        let count = self.f.uint_of(count);
        let count = self.f.name(count, "light_count");
        let (lists, range) = self.selected_range(lights.selection, lights.storage, count, p);
        FunctionBuilder::counted_loop(
            self,
            |s| &mut s.f,
            ("light_cursor", uint),
            range,
            |s, cursor| {
                let index = match lists {
                    Some(lists) => s.list_entry(lists, cursor),
                    None => cursor,
                };
                s.add_record_term(lights, (index, count), (p, sum), at);
            },
        );
        self.f.load(sum)
    }

    /// The lists' global (where the selection reads one) and the cursor's range.
    fn selected_range(
        &mut self,
        selection: LightSelection,
        storage: phongc_plan::RecordStorage,
        count: Expr,
        p: Expr,
    ) -> (Option<Handle<naga::GlobalVariable>>, (Expr, Expr)) {
        match selection {
            LightSelection::All => {
                let start = self.f.uint(0);
                let end = crate::terms::records_to_visit(&mut self.f, storage, count);
                (None, (start, end))
            }
            LightSelection::Object {
                lists,
                start,
                length,
            } => {
                let lists = self.cx.binding(lists);
                let start = self.load(start);
                let start = self.f.uint_of(start);
                let length = self.load(length);
                let length = self.f.uint_of(length);
                let end = self.f.add(start, length);
                (Some(lists), (start, end))
            }
            LightSelection::Cluster {
                lists,
                view_proj,
                grid,
                depth,
            } => {
                let lists = self.cx.binding(lists);
                let cluster = self.cluster(p, view_proj, grid, depth);
                let start = self.list_entry(lists, cluster);
                let one = self.f.uint(1);
                let next = self.f.add(cluster, one);
                let end = self.list_entry(lists, next);
                (Some(lists), (start, end))
            }
        }
    }

    /// The index of the cluster holding `p`, as `phongc_host::ClusterGrid::cluster_at`
    /// computes it: the tile of its projection, the slice of its depth (clip w), each
    /// clamped into the grid.
    fn cluster(
        &mut self,
        p: Expr,
        view_proj: phongc_plan::MemberRef,
        grid: phongc_plan::MemberRef,
        depth: phongc_plan::MemberRef,
    ) -> Expr {
        let t = self.cx.types;
        let view_proj = self.load(view_proj);
        let one = self.f.float(1.0);
        let p4 = self.f.compose(t.vec4, vec![p, one]);
        let clip = self.f.mul(view_proj, p4);
        let w = self.f.component(clip, 3);
        let grid = self.load(grid);
        let depth = self.load(depth);
        let cell = |s: &mut Self, value: Expr, n: Expr| {
            let cell = s.f.math1(M::Floor, value);
            let zero = s.f.float(0.0);
            let one = s.f.float(1.0);
            let last = s.f.sub(n, one);
            s.f.math(M::Clamp, cell, Some(zero), Some(last))
        };
        let tile = |s: &mut Self, axis: u32| {
            let ndc = s.f.component(clip, axis);
            let ndc = s.f.div(ndc, w);
            let one = s.f.float(1.0);
            let shifted = s.f.add(ndc, one);
            let n = s.f.component(grid, axis);
            let half = s.f.float(0.5);
            let scale = s.f.mul(half, n);
            let position = s.f.mul(shifted, scale);
            cell(s, position, n)
        };
        let x = tile(self, 0);
        let y = tile(self, 1);
        let near = self.f.component(depth, 0);
        let per_log = self.f.component(depth, 1);
        let ratio = self.f.div(w, near);
        let log = self.f.math1(M::Log, ratio);
        let slice = self.f.mul(log, per_log);
        let slices = self.f.component(grid, 2);
        let z = cell(self, slice, slices);
        let [across, down] = [0, 1].map(|axis| self.f.component(grid, axis));
        let row = self.f.mul(down, z);
        let row = self.f.add(y, row);
        let offset = self.f.mul(across, row);
        let cluster = self.f.add(x, offset);
        let cluster = self.f.uint_of(cluster);
        // A NaN position converts to whatever the target gives: keep it in the grid.
        let clusters = self.f.mul(across, down);
        let clusters = self.f.mul(clusters, slices);
        let clusters = self.f.uint_of(clusters);
        let one = self.f.uint(1);
        let last = self.f.sub(clusters, one);
        let cluster = self.f.math2(M::Min, cluster, last);
        self.f.name(cluster, "cluster")
    }

    /// `light_lists[at]`.
    fn list_entry(&mut self, lists: Handle<naga::GlobalVariable>, at: Expr) -> Expr {
        let lists = self.f.global(lists);
        let pointer = self.f.access(lists, at);
        self.f.load(pointer)
    }

    /// Member `member` of record `index`.
    fn record_member(&mut self, lights: DynamicLights, index: Expr, member: u32) -> Expr {
        let records = self.cx.binding(lights.records);
        crate::terms::record_member(&mut self.f, records, lights.storage, index, member)
    }

    /// Adds record `index`'s term at `p` to `sum`: nothing past its range, at the light,
    /// or for an index at or past `count`. The range is tested first, on d², so that a
    /// light that does not reach the point costs two loads and a comparison.
    fn add_record_term(
        &mut self,
        lights: DynamicLights,
        (index, count): (Expr, Expr),
        (p, sum): (Expr, Expr),
        at: &Surface,
    ) {
        let position = self.record_member(lights, index, POSITION);
        let attenuation = self.record_member(lights, index, ATTENUATION);
        let f = &mut self.f;
        let crate::terms::RecordReach {
            towards, reaches, ..
        } = crate::terms::record_reach(f, (position, attenuation), p);
        let listed = f.binary(Op::Less, index, count);
        let visit = f.binary(Op::LogicalAnd, reaches, listed);
        let visit = f.name(visit, "light_reaches");
        FunctionBuilder::if_with(
            self,
            |s| &mut s.f,
            visit,
            |s| {
                let term = s.record_term(lights, index, (towards, attenuation), at);
                let total = s.f.load(sum);
                let total = s.f.add(total, term);
                s.f.store(sum, total);
            },
        );
    }

    /// Record `index`'s term, `towards` = its position − P (or L) and `attenuation` its
    /// attenuation member already read.
    fn record_term(
        &mut self,
        lights: DynamicLights,
        index: Expr,
        (towards, attenuation): (Expr, Expr),
        at: &Surface,
    ) -> Expr {
        let t = self.cx.types;
        let [ambient, diffuse, specular] =
            [AMBIENT, DIFFUSE, SPECULAR].map(|member| self.record_member(lights, index, member));
        let (l, distance, distance2, usable) =
            crate::terms::direction_and_distance(self.cx, &mut self.f, towards, "light");
        let coefficients = self.f.xyz(attenuation);
        let factor = crate::terms::attenuation(
            self.cx,
            &mut self.f,
            coefficients,
            (distance, distance2),
            "light",
        );
        // Every record is windowed by its range: one without a range holds f32::MAX,
        // whose window is exactly 1.
        let range = self.f.component(attenuation, 3);
        let window = crate::terms::window(&mut self.f, distance2, range, "light");
        let factor = self.f.mul(factor, window);
        // The cone only for a spot light (cos(cutoff) above every cosine's floor): a
        // point or directional light's factor is 1, and its `pow` is not paid.
        let one = self.f.float(1.0);
        let spot = self.f.local("light_spot", t.f32);
        self.f.store(spot, one);
        let cos_cutoff = self.f.component(diffuse, 3);
        let floor = self.f.float(-1.0);
        let is_spot = self.f.binary(Op::GreaterEqual, cos_cutoff, floor);
        FunctionBuilder::if_with(
            self,
            |s| &mut s.f,
            is_spot,
            |s| {
                let axis = s.record_member(lights, index, SPOT_DIRECTION);
                let f = &mut s.f;
                let axis = f.xyz(axis);
                let exponent = f.component(specular, 3);
                let factor = crate::terms::spot(f, l, axis, cos_cutoff, exponent);
                f.store(spot, factor);
            },
        );
        let f = &mut self.f;
        let spot = f.load(spot);
        let factor = f.mul(factor, spot);
        let zero = f.float(0.0);
        let factor = f.select(usable, factor, zero);
        let factor = f.name(factor, "light_factor");
        let n_dot_l = self.f.dot(at.n, l);
        let n_dot_l = self.saturate(n_dot_l);
        let n_dot_l = self.f.name(n_dot_l, "light_n_dot_l");
        let highlight = self.highlights("light", at, (l, n_dot_l), None);
        let ambient = at.ka.map(|ka| {
            let color = self.f.xyz(ambient);
            self.f.mul(ka, color)
        });
        let diffuse = at.kd.map(|kd| {
            let color = self.f.xyz(diffuse);
            let term = self.f.mul(kd, color);
            self.f.mul(term, n_dot_l)
        });
        let specular = highlight.map(|(ks, highlight)| {
            let color = self.f.xyz(specular);
            let term = self.f.mul(ks, color);
            self.f.mul(term, highlight)
        });
        let reflectance = self.sum([ambient, diffuse, specular]);
        let term = self.f.mul(reflectance, factor);
        self.f.name(term, "light_term")
    }
}
