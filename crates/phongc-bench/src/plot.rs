//! The time-against-error plot: one panel per material, each model's curve over the
//! tessellations (exact power; the other power forms as hollow points), and the Pareto
//! front as a dashed black line.

use crate::BenchError;
use crate::config::{MATERIALS, Shading};
use crate::measure::Row;
use crate::report::on_front;
use phongc::program::PowerForm;
use plotters::prelude::*;
use std::sync::OnceLock;

/// Where the labels' font is looked for (Debian's `fonts-dejavu-core`).
pub const FONT_PATH: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

const WIDTH: u32 = 1400;
const HEIGHT: u32 = 560;

fn register_font() -> Result<(), BenchError> {
    static FONT: OnceLock<Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let bytes = std::fs::read(FONT_PATH).map_err(|e| format!("{FONT_PATH}: {e}"))?;
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes.leak())
            .map_err(|_| format!("{FONT_PATH}: not a readable font"))
    })
    .clone()
    .map_err(BenchError::Font)
}

/// One colour per shading, in `Shading::ALL` order (the Tableau 10 palette).
const COLOURS: [RGBColor; 9] = [
    RGBColor(31, 119, 180),
    RGBColor(174, 199, 232),
    RGBColor(23, 190, 207),
    RGBColor(255, 127, 14),
    RGBColor(255, 187, 120),
    RGBColor(188, 189, 34),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
];

/// A log axis from `lo` to `hi` labelled at 1, 2 and 5 times powers of ten (plotters'
/// own choice on a log axis shorter than a decade is one label, or a crowd).
fn log_axis(
    lo: f64,
    hi: f64,
) -> plotters::coord::combinators::WithKeyPoints<plotters::coord::combinators::LogCoord<f64>> {
    let labels = log_ticks(lo, hi, &[1.0, 2.0, 5.0]);
    let grid = log_ticks(lo, hi, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    (lo..hi)
        .log_scale()
        .with_key_points(labels)
        .with_light_points(grid)
}

/// `steps` times every power of ten, within `lo..=hi`.
fn log_ticks(lo: f64, hi: f64, steps: &[f64]) -> Vec<f64> {
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    (first..=last)
        .flat_map(|e| steps.iter().map(move |s| s * 10f64.powi(e)))
        .filter(|v| (lo..=hi).contains(v))
        .collect()
}

/// An axis label: three significant digits, no trailing zeros (a log axis's ticks are
/// products like 0.30000000000000004).
fn tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

fn plot_error(e: impl std::fmt::Display) -> BenchError {
    BenchError::Plot(e.to_string())
}

/// The plot as PNG bytes.
pub fn plot(rows: &[Row]) -> Result<Vec<u8>, BenchError> {
    register_font()?;
    let mut rgb = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        let panels = root.split_evenly((1, MATERIALS.len()));
        for (panel, material) in panels.iter().zip(MATERIALS) {
            let of_material: Vec<(usize, &Row)> = rows
                .iter()
                .enumerate()
                .filter(|(_, r)| r.config.material == material)
                .collect();
            if of_material.is_empty() {
                continue;
            }
            let (mut t0, mut t1, mut e0, mut e1) = (f64::MAX, 0.0f64, f64::MAX, 0.0f64);
            for (_, r) in &of_material {
                t0 = t0.min(r.gpu_ms);
                t1 = t1.max(r.gpu_ms);
                e0 = e0.min(r.rmse.max(1e-3));
                e1 = e1.max(r.rmse.max(1e-3));
            }
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("{material}: RMSE against the analytic sphere vs frame time"),
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(log_axis(t0 * 0.9, t1 * 1.1), log_axis(e0 * 0.8, e1 * 1.25))
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .x_desc("GPU frame time, ms (median, warm)")
                .y_desc("RMSE, 8-bit levels")
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(plot_error)?;
            for (shading, c) in Shading::ALL.into_iter().zip(COLOURS) {
                let points: Vec<(f64, f64)> = of_material
                    .iter()
                    .filter(|(_, r)| {
                        r.config.shading == shading && r.config.power == PowerForm::Exact
                    })
                    .map(|(_, r)| (r.gpu_ms, r.rmse.max(1e-3)))
                    .collect();
                chart
                    .draw_series(LineSeries::new(points.clone(), c.stroke_width(2)))
                    .map_err(plot_error)?
                    .label(shading.name())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 18, y)], c.stroke_width(2))
                    });
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, 4, c.filled())))
                    .map_err(plot_error)?;
                let others = of_material
                    .iter()
                    .filter(|(_, r)| {
                        r.config.shading == shading && r.config.power != PowerForm::Exact
                    })
                    .map(|(_, r)| Circle::new((r.gpu_ms, r.rmse.max(1e-3)), 4, c.stroke_width(1)));
                chart.draw_series(others).map_err(plot_error)?;
            }
            let mut front: Vec<(f64, f64)> = of_material
                .iter()
                .filter(|(i, _)| on_front(rows, *i))
                .map(|(_, r)| (r.gpu_ms, r.rmse.max(1e-3)))
                .collect();
            front.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart
                .draw_series(DashedLineSeries::new(front, 6, 4, BLACK.stroke_width(2)))
                .map_err(plot_error)?
                .label("Pareto front (any power form)")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.stroke_width(2)));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(plot_error)?;
        }
        root.present().map_err(plot_error)?;
    }
    let mut image = phongc_image::Rgba8Image::filled(WIDTH, HEIGHT, [255; 4]);
    for (i, px) in rgb.chunks_exact(3).enumerate() {
        let i = i as u32;
        image.set(i % WIDTH, i / WIDTH, [px[0], px[1], px[2], 255]);
    }
    image.to_png().map_err(plot_error)
}

#[cfg(test)]
mod tests {
    use super::{log_ticks, tick};

    #[test]
    fn a_log_axis_shorter_than_a_decade_gets_several_labels() {
        let labels: Vec<String> = log_ticks(0.17, 2.2, &[1.0, 2.0, 5.0])
            .into_iter()
            .map(tick)
            .collect();
        assert_eq!(labels, ["0.2", "0.5", "1", "2"]);
    }

    #[test]
    fn ticks_have_three_significant_digits_and_no_float_noise() {
        assert_eq!(tick(0.1 + 0.2), "0.3");
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(12.5), "12.5");
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(1234.0), "1234");
        assert_eq!(tick(0.0012345), "0.00123");
        assert_eq!(tick(0.0), "0");
    }
}
