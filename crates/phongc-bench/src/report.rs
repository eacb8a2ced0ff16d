//! The results as a markdown table, as CSV, and their Pareto front.

use crate::measure::Row;
use phongc::vocabulary::Keyword as _;
use std::fmt::Write;

/// Whether row `i` is on the Pareto front of `rows` with the same material: no other row
/// is at least as fast and at least as accurate (RMSE) and better in one of the two.
pub fn on_front(rows: &[Row], i: usize) -> bool {
    let r = &rows[i];
    !rows.iter().any(|o| {
        o.config.material == r.config.material
            && o.gpu_ms <= r.gpu_ms
            && o.rmse <= r.rmse
            && (o.gpu_ms < r.gpu_ms || o.rmse < r.rmse)
    })
}

/// The table for stdout.
pub fn markdown(rows: &[Row]) -> String {
    let mut out = String::from(
        "| material | shading | power | sphere | RMSE (levels) | max | > 1 level | GPU frame ms | CPU ms/frame | Pareto |\n\
         |---|---|---|---|---:|---:|---:|---:|---:|---|\n",
    );
    for (i, r) in rows.iter().enumerate() {
        let c = &r.config;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {}×{} | {:.3} | {:.1} | {:.2}% | {:.2} | {:.2} | {} |",
            c.material,
            c.shading.name(),
            c.power.keyword(),
            c.slices,
            c.stacks,
            r.rmse,
            r.max,
            100.0 * r.over_one,
            r.gpu_ms,
            r.cpu_ms,
            if on_front(rows, i) { "●" } else { "" }
        );
    }
    out
}

/// The same as CSV, one row per configuration.
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "material,model,specular,viewer,power,slices,stacks,rmse_levels,max_levels,share_over_1_level,compared_pixels,gpu_frame_ms,cpu_ms_per_frame,pareto\n",
    );
    for (i, r) in rows.iter().enumerate() {
        let c = &r.config;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.6},{:.3},{:.6},{},{:.4},{:.4},{}",
            c.material,
            c.shading.model.keyword(),
            c.shading.specular.keyword(),
            c.shading.viewer.keyword(),
            c.power.keyword(),
            c.slices,
            c.stacks,
            r.rmse,
            r.max,
            r.over_one,
            r.compared,
            r.gpu_ms,
            r.cpu_ms,
            on_front(rows, i)
        );
    }
    out
}
