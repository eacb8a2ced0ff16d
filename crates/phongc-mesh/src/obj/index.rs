//! A parsed file's faces as one indexed mesh: triangulated, grouped by part, a vertex per
//! distinct (position, uv, normal source).

use super::smooth::SmoothSlots;
use super::*;

impl Parsed {
    pub(super) fn finish(mut self) -> Result<ObjFile, ObjError> {
        if self.faces.is_empty() {
            let count = |kind| {
                self.warnings
                    .iter()
                    .find(|w| w.kind == kind)
                    .map_or(0, |w| w.count)
            };
            return Err(ObjError {
                line: None,
                kind: ObjErrorKind::NoFaces {
                    lines: count(ObjWarningKind::Lines),
                    points: count(ObjWarningKind::Points),
                },
            });
        }
        self.check_indices()?;
        let mut triangles = self.triangles();
        // Grouped by part, each part's triangles in file order.
        if self.parts.len() > 1 {
            triangles.sort_by_key(|t| self.faces[t[0] as usize].part);
        }
        let parts = self.part_ranges(&triangles);
        let mut smoothing = self
            .faces
            .iter()
            .map(|f| f.smoothing)
            .filter(|&s| s != FACETED);
        let first = smoothing.next();
        let single_group = smoothing.all(|s| Some(s) == first);
        let mut slots = SmoothSlots::new(single_group, self.positions.len());
        let mut sums: Vec<P3> = Vec::new();
        let corner_slots = self.accumulate_smooth_normals(&triangles, &mut slots, &mut sums);
        let splits = self
            .corners
            .iter()
            .any(|c| c.uv != NONE || c.normal != NONE)
            || self.faces.iter().any(|f| f.smoothing == FACETED)
            || slots.has_opposed();
        if single_group && !splits {
            return Ok(self.one_vertex_per_position(&triangles, &slots, &sums, parts));
        }
        let mesh = self.indexed_mesh(&triangles, &corner_slots, &mut slots, &mut sums);
        Ok(ObjFile {
            mesh,
            warnings: self.warnings,
            parts,
            mtllibs: self.mtllibs,
        })
    }

    /// Each part's range of indices, for triangles grouped by part.
    fn part_ranges(&self, triangles: &[[u32; 4]]) -> Vec<MeshPart> {
        let mut counts = vec![0u32; self.parts.len()];
        for t in triangles {
            counts[self.faces[t[0] as usize].part as usize] += 3;
        }
        let mut start = 0;
        self.parts
            .iter()
            .zip(counts)
            .map(|((material, line), count)| {
                let part = MeshPart {
                    material: material.clone(),
                    line: *line,
                    indices: start..start + count,
                };
                start += count;
                part
            })
            .collect()
    }

    fn point(&self, corner: &Corner) -> P3 {
        self.positions[corner.position as usize].map(f64::from)
    }

    /// Every face triangulated: each triangle as its face and three global corner
    /// indices, each face's in a row.
    fn triangles(&self) -> Vec<[u32; 4]> {
        let point = |corner: &Corner| self.point(corner);
        let mut triangles: Vec<[u32; 4]> = Vec::with_capacity(self.corners.len());
        let mut local = Vec::new();
        let mut points: Vec<P3> = Vec::new();
        for (f, face) in self.faces.iter().enumerate() {
            let corners = &self.corners[face.start as usize..(face.start + face.len) as usize];
            local.clear();
            if corners.len() == 3 {
                local.push([0, 1, 2]);
            } else {
                points.clear();
                points.extend(corners.iter().map(point));
                triangulate(&points, &mut local);
            }
            triangles.extend(local.iter().map(|t| {
                [
                    f as u32,
                    face.start + t[0],
                    face.start + t[1],
                    face.start + t[2],
                ]
            }));
        }
        triangles
    }

    /// Adds each smooth triangle's angle-weighted normal to the sum of every corner of it
    /// that has no `vn`, per (position, smoothing group, orientation) slot; returns the
    /// slot of each triangle corner ([`NONE`] where it has a `vn` or the triangle none).
    fn accumulate_smooth_normals(
        &self,
        triangles: &[[u32; 4]],
        slots: &mut SmoothSlots,
        sums: &mut Vec<P3>,
    ) -> Vec<u32> {
        let point = |corner: &Corner| self.point(corner);
        let mut corner_slots = vec![NONE; triangles.len() * 3];
        for (t, &[f, c0, c1, c2]) in triangles.iter().enumerate() {
            let face = &self.faces[f as usize];
            if face.smoothing == FACETED {
                continue;
            }
            let corners = [c0, c1, c2].map(|c| self.corners[c as usize]);
            if corners.iter().all(|c| c.normal != NONE) {
                continue;
            }
            let Some((normal, angles)) =
                weighted_corners(point(&corners[0]), point(&corners[1]), point(&corners[2]))
            else {
                continue;
            };
            for (k, (corner, angle)) in corners.iter().zip(angles).enumerate() {
                if corner.normal == NONE {
                    let slot = slots.oriented(corner.position, face.smoothing, normal, sums);
                    corner_slots[3 * t + k] = slot;
                    let sum = &mut sums[slot as usize];
                    for k in 0..3 {
                        sum[k] += angle * normal[k];
                    }
                }
            }
        }
        corner_slots
    }

    /// One output vertex per distinct (position, uv, normal source): a `vn`, a faceted
    /// face's normal, or a smoothing slot's sum.
    fn indexed_mesh(
        &self,
        triangles: &[[u32; 4]],
        corner_slots: &[u32],
        slots: &mut SmoothSlots,
        sums: &mut Vec<P3>,
    ) -> MeshData {
        let point = |corner: &Corner| self.point(corner);
        let faceted: Vec<P3> = self
            .faces
            .iter()
            .map(|face| {
                if face.smoothing != FACETED {
                    return [0.0; 3];
                }
                let corners = &self.corners[face.start as usize..(face.start + face.len) as usize];
                let points: Vec<P3> = corners.iter().map(point).collect();
                unit_or_zero(newell_normal(&points))
            })
            .collect();
        let mut mesh = MeshData {
            origin: self.origin.unwrap_or_default(),
            ..MeshData::default()
        };
        let mut vertex_of: HashMap<(u32, u32, u64), u32, BuildHasherDefault<MixHasher>> =
            HashMap::default();
        let mut output_index =
            |face: u32, c: u32, slot: u32, mesh: &mut MeshData, slots: &mut SmoothSlots| {
                let corner = self.corners[c as usize];
                let smoothing = self.faces[face as usize].smoothing;
                let (key, normal) = if corner.normal != NONE {
                    (
                        u64::from(corner.normal),
                        self.normals[corner.normal as usize],
                    )
                } else if smoothing == FACETED {
                    (
                        1 << 32 | u64::from(face),
                        faceted[face as usize].map(|x| x as f32),
                    )
                } else {
                    // A degenerate triangle added to no sum: its corner takes the position's.
                    let slot = match slot {
                        NONE => slots.get(corner.position, smoothing, sums),
                        slot => slot,
                    };
                    (
                        2 << 32 | u64::from(slot),
                        unit_or_zero(sums[slot as usize]).map(|x| x as f32),
                    )
                };
                *vertex_of
                    .entry((corner.position, corner.uv, key))
                    .or_insert_with(|| {
                        let p = corner.position as usize;
                        mesh.positions.push(self.positions[p]);
                        mesh.normals.push(normal);
                        mesh.colors
                            .push(self.colors.get(p).copied().unwrap_or([1.0; 3]));
                        mesh.uvs.push(if corner.uv == NONE {
                            [0.0; 2]
                        } else {
                            self.uvs[corner.uv as usize]
                        });
                        (mesh.positions.len() - 1) as u32
                    })
            };
        mesh.indices.reserve(triangles.len() * 3);
        for (t, &[f, c0, c1, c2]) in triangles.iter().enumerate() {
            for (k, c) in [c0, c1, c2].into_iter().enumerate() {
                let index = output_index(f, c, corner_slots[3 * t + k], &mut mesh, slots);
                mesh.indices.push(index);
            }
        }
        mesh
    }
}

impl Parsed {
    /// The mesh of a file whose corners are positions alone, smoothed together (most
    /// scans): its vertices are the `v` lines, in order, without a lookup per corner.
    fn one_vertex_per_position(
        self,
        triangles: &[[u32; 4]],
        slots: &SmoothSlots,
        sums: &[P3],
        parts: Vec<MeshPart>,
    ) -> ObjFile {
        let n = self.positions.len();
        let normals = slots
            .by_position
            .iter()
            .map(|&slot| match slot {
                NONE => [0.0; 3],
                slot => unit_or_zero(sums[slot as usize]).map(|x| x as f32),
            })
            .collect();
        let indices = triangles
            .iter()
            .flat_map(|&[_, a, b, c]| [a, b, c].map(|k| self.corners[k as usize].position))
            .collect();
        ObjFile {
            mesh: MeshData {
                positions: self.positions,
                normals,
                colors: if self.colors.is_empty() {
                    vec![[1.0; 3]; n]
                } else {
                    self.colors
                },
                uvs: vec![[0.0; 2]; n],
                indices,
                origin: self.origin.unwrap_or_default(),
                tangents: Vec::new(),
            },
            warnings: self.warnings,
            parts,
            mtllibs: self.mtllibs,
        }
    }
}
