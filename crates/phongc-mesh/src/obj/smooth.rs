//! Where each corner's smooth normal is summed: per position and smoothing group, and
//! per orientation, so that the twin faces of a double-sided shell never cancel.

use super::*;

/// Where a (position, smoothing group)'s normal sum is kept: indexed by position alone
/// when the file has one smoothing group (the common case), hashed otherwise; and, for
/// faces that face away from that sum (a double-sided shell: each face has a twin wound
/// the other way on the same vertices), further sums, so that opposite faces never
/// cancel each other to a zero normal.
pub(super) struct SmoothSlots {
    single: bool,
    pub(super) by_position: Vec<u32>,
    hashed: HashMap<(u32, u32), u32, BuildHasherDefault<MixHasher>>,
    opposed: HashMap<(u32, u32), Vec<u32>, BuildHasherDefault<MixHasher>>,
}

impl SmoothSlots {
    pub(super) fn new(single: bool, positions: usize) -> Self {
        SmoothSlots {
            single,
            by_position: if single {
                vec![NONE; positions]
            } else {
                Vec::new()
            },
            hashed: HashMap::default(),
            opposed: HashMap::default(),
        }
    }

    /// The slot a face of unit-or-weighted `normal` adds to at (`position`, `group`): the
    /// first slot whose sum it does not face away from (at most 90° from it), a new one
    /// where it faces away from all of them.
    pub(super) fn oriented(
        &mut self,
        position: u32,
        group: u32,
        normal: P3,
        sums: &mut Vec<P3>,
    ) -> u32 {
        let agrees = |slot: u32, sums: &[P3]| {
            let sum = sums[slot as usize];
            sum[0] * normal[0] + sum[1] * normal[1] + sum[2] * normal[2] >= 0.0
        };
        let first = self.get(position, group, sums);
        if agrees(first, sums) {
            return first;
        }
        let others = self.opposed.entry((position, group)).or_default();
        if let Some(&slot) = others.iter().find(|&&slot| agrees(slot, sums)) {
            return slot;
        }
        sums.push([0.0; 3]);
        let slot = (sums.len() - 1) as u32;
        others.push(slot);
        slot
    }

    /// Whether some position has faces in more than one orientation.
    pub(super) fn has_opposed(&self) -> bool {
        !self.opposed.is_empty()
    }

    pub(super) fn get(&mut self, position: u32, group: u32, sums: &mut Vec<P3>) -> u32 {
        let mut fresh = || {
            sums.push([0.0; 3]);
            (sums.len() - 1) as u32
        };
        if self.single {
            let slot = &mut self.by_position[position as usize];
            if *slot == NONE {
                *slot = fresh();
            }
            *slot
        } else {
            *self.hashed.entry((position, group)).or_insert_with(fresh)
        }
    }
}
