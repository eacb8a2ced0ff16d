//! Leaving lights out of a list within an error budget (docs/language.md, "Lights at run
//! time"). A light without a range is OpenGL's: its attenuation never reaches zero, so
//! leaving it out of a cluster's (or an object's) list is an error, which must be bounded.
//! A list may leave out lights only while the sum of what they can add anywhere in its
//! region stays within the budget; it leaves out the dimmest first, so that as many as
//! possible are left out.

/// Half an 8-bit level of the [0, 1] output: the default budget, and what
/// [`crate::range`] leaves out.
pub const HALF_LEVEL: f64 = 0.5 / 255.0;

/// The most a light attenuated by (c, l, q) adds at `distance`, when before attenuation it
/// adds at most `brightest`: brightest / (c + l·d + q·d²), with the shaders' guards (the
/// denominator raised to 2⁻¹⁶; +inf, never left out, where it is not a number).
pub fn attenuated_bound(attenuation: [f64; 3], brightest: f64, distance: f64) -> f64 {
    let [c, l, q] = attenuation;
    let denominator = c + l * distance + q * distance * distance;
    if denominator.is_nan() {
        return f64::INFINITY;
    }
    let bound = brightest.max(0.0) / denominator.max(1.0 / 65536.0);
    if bound.is_nan() { f64::INFINITY } else { bound }
}

/// Buckets of bounds by their binary magnitude relative to the budget: 0 holds what is
/// below 2⁻⁴⁸ of it, the last what is above 2¹³ times it.
const BUCKETS: usize = 64;
const SMALLEST_EXPONENT: i32 = -48;

/// Chooses what a list leaves out; holds its scratch space between lists, so that a grid
/// of thousands of lists allocates once.
#[derive(Default)]
pub(crate) struct Selector {
    bucket: Vec<u8>,
    boundary: Vec<(f64, usize)>,
    kept_in_boundary: Vec<bool>,
}

impl Selector {
    /// Calls `keep(i)`, in increasing order of `i`, for each of `bounds` that the list
    /// keeps: the smallest bounds are left out, as many as fit in `budget` together (their
    /// sum is at most `budget`), and the rest kept. With a budget of 0 every light is
    /// kept, and one whose bound is not a number is never left out.
    pub(crate) fn select(&mut self, bounds: &[f64], budget: f64, mut keep: impl FnMut(usize)) {
        if budget.is_nan() || budget <= 0.0 {
            (0..bounds.len()).for_each(keep);
            return;
        }
        // The bounds summed per bucket, smallest bucket first: every bucket whose whole
        // sum still fits is left out, and the bucket where the budget runs out is sorted.
        let mut sums = [0.0f64; BUCKETS];
        self.bucket.clear();
        for &b in bounds {
            let k = bucket_of(b, budget);
            sums[k] += b;
            self.bucket.push(k as u8);
        }
        let mut left_out = 0.0;
        let mut boundary = BUCKETS;
        for (k, &sum) in sums.iter().enumerate() {
            if left_out + sum <= budget {
                left_out += sum;
            } else {
                boundary = k;
                break;
            }
        }
        // In the boundary bucket, the dimmest are left out while they fit; the rest kept.
        self.kept_in_boundary.clear();
        self.kept_in_boundary.resize(bounds.len(), false);
        if boundary < BUCKETS {
            self.boundary.clear();
            self.boundary.extend(
                bounds
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| usize::from(self.bucket[i]) == boundary)
                    .map(|(i, &b)| (b, i)),
            );
            self.boundary
                .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(b, i) in &self.boundary {
                if left_out + b <= budget {
                    left_out += b;
                } else {
                    self.kept_in_boundary[i] = true;
                }
            }
        }
        for (i, &k) in self.bucket.iter().enumerate() {
            let k = usize::from(k);
            if k > boundary || (k == boundary && self.kept_in_boundary[i]) {
                keep(i);
            }
        }
    }
}

/// The bucket of bound `b` against `budget`: by ⌊log₂(b / budget)⌋, clamped; a bound that
/// is not a number goes in the last.
fn bucket_of(b: f64, budget: f64) -> usize {
    if b.is_nan() || b < 0.0 {
        return BUCKETS - 1;
    }
    let ratio = b / budget;
    if ratio == 0.0 {
        return 0;
    }
    let exponent = ratio.log2().floor();
    let k = exponent - f64::from(SMALLEST_EXPONENT) + 1.0;
    k.clamp(0.0, (BUCKETS - 1) as f64) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kept(bounds: &[f64], budget: f64) -> Vec<usize> {
        let mut out = Vec::new();
        Selector::default().select(bounds, budget, |i| out.push(i));
        out
    }

    fn left_out_sum(bounds: &[f64], kept: &[usize]) -> f64 {
        (0..bounds.len())
            .filter(|i| !kept.contains(i))
            .map(|i| bounds[i])
            .sum()
    }

    #[test]
    fn the_dimmest_are_left_out_while_their_sum_fits_the_budget() {
        let bounds = [0.3, 0.05, 0.2, 0.01, 0.5, 0.04];
        // Ascending: 0.01, 0.04, 0.05 (sum 0.10), then 0.2 would make 0.30 > 0.25.
        assert_eq!(kept(&bounds, 0.25), [0, 2, 4]);
        assert_eq!(kept(&bounds, 0.0), [0, 1, 2, 3, 4, 5]);
        assert_eq!(kept(&bounds, 10.0), Vec::<usize>::new());
        assert_eq!(kept(&[f64::NAN, 0.0, f64::INFINITY], 1.0), [0, 2]);
    }

    /// Against the exact rule (sort everything, leave out the longest prefix that fits),
    /// on bounds spread over many magnitudes and on bounds all alike.
    #[test]
    fn bucketing_leaves_out_exactly_what_sorting_would() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..200 {
            let n = 1 + case * 7 % 300;
            let bounds: Vec<f64> = (0..n)
                .map(|_| match case % 3 {
                    0 => (next() * 40.0 - 30.0).exp2(),
                    1 => 1e-3 * (1.0 + next() * 1e-9),
                    _ => next() * 1e-3,
                })
                .collect();
            let budget = HALF_LEVEL * (1.0 + case as f64 / 20.0);
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by(|&a, &b| bounds[a].total_cmp(&bounds[b]).then(a.cmp(&b)));
            let mut sum = 0.0;
            let mut expected: Vec<usize> = Vec::new();
            let mut full = false;
            for &i in &order {
                if !full && sum + bounds[i] <= budget {
                    sum += bounds[i];
                } else {
                    full = true;
                    expected.push(i);
                }
            }
            expected.sort_unstable();
            let got = kept(&bounds, budget);
            assert!(left_out_sum(&bounds, &got) <= budget, "case {case}");
            assert_eq!(got, expected, "case {case}");
        }
    }

    #[test]
    fn a_bound_is_the_attenuation_at_the_distance_times_the_brightest() {
        assert_eq!(attenuated_bound([1.0, 0.0, 1.0], 2.0, 1.0), 1.0);
        assert_eq!(attenuated_bound([0.0, 0.0, 1.0], 1.0, 0.0), 65536.0);
        assert_eq!(attenuated_bound([1.0, 0.0, 0.0], 0.25, 1e9), 0.25);
        assert_eq!(
            attenuated_bound([f64::NAN, 0.0, 0.0], 1.0, 1.0),
            f64::INFINITY
        );
    }
}
