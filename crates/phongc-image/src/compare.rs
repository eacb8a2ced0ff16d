/// How far one image is from another, over the pixels that are compared.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Pixels compared.
    pub compared: usize,
    /// Pixels left out (next to a silhouette, or background in both).
    pub excluded: usize,
    /// The largest per-channel difference, in 8-bit levels.
    pub max_abs: u8,
    /// The mean per-channel difference, in 8-bit levels.
    pub mean_abs: f64,
    /// The share of compared pixels with some channel more than 1 level off.
    pub share_over_one: f64,
    /// Peak signal-to-noise ratio in dB over the compared pixels (infinite if identical).
    pub psnr: f64,
    /// Per pixel, the largest channel difference (0 for excluded pixels).
    pub per_pixel: Vec<u8>,
}

/// Compares two RGBA8 images of the same size over the pixels where `include` is true
/// (RGB channels only).
pub fn compare(a: &[u8], b: &[u8], include: &[bool]) -> Comparison {
    compare_by(include, |i, c| a[4 * i + c].abs_diff(b[4 * i + c]))
}

/// The statistics of `difference(pixel, channel)`, in 8-bit levels, over the pixels
/// where `include` is true (channels 0 to 2): what [`compare`] gives for a plain
/// difference, for comparisons that measure a difference their own way.
pub fn compare_by(include: &[bool], difference: impl Fn(usize, usize) -> u8) -> Comparison {
    let mut per_pixel = vec![0u8; include.len()];
    let (mut compared, mut sum, mut squares, mut over_one, mut max_abs) =
        (0usize, 0u64, 0u64, 0usize, 0u8);
    for (i, &wanted) in include.iter().enumerate() {
        if !wanted {
            continue;
        }
        compared += 1;
        let mut worst = 0u8;
        for c in 0..3 {
            let d = difference(i, c);
            worst = worst.max(d);
            sum += u64::from(d);
            squares += u64::from(d) * u64::from(d);
        }
        per_pixel[i] = worst;
        max_abs = max_abs.max(worst);
        if worst > 1 {
            over_one += 1;
        }
    }
    let channels = (compared * 3).max(1) as f64;
    let mse = squares as f64 / channels;
    Comparison {
        compared,
        excluded: include.len() - compared,
        max_abs,
        mean_abs: sum as f64 / channels,
        share_over_one: over_one as f64 / compared.max(1) as f64,
        psnr: if mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0 * 255.0 / mse).log10()
        },
        per_pixel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_count_only_included_pixels() {
        let a = [10, 10, 10, 255, 0, 0, 0, 255, 50, 50, 50, 255];
        let b = [11, 10, 10, 255, 9, 0, 0, 255, 50, 53, 50, 255];
        let c = compare(&a, &b, &[true, false, true]);
        assert_eq!((c.compared, c.excluded, c.max_abs), (2, 1, 3));
        assert_eq!(c.per_pixel, [1, 0, 3]);
        assert!((c.mean_abs - 4.0 / 6.0).abs() < 1e-12);
        assert_eq!(c.share_over_one, 0.5);
        let expected_psnr = 10.0 * (255.0f64 * 255.0 / (10.0 / 6.0)).log10();
        assert!((c.psnr - expected_psnr).abs() < 1e-9);
    }
}
