use super::{Outcome, compile_scene_file, write_png};
use crate::cli::CompareArgs;
use crate::error::CliError;
use phongc_gpu::Gpu;

/// The cross-check's tolerance, in 8-bit levels: every compared pixel within
/// `MAX_LEVELS`, and at least `MIN_SHARE_WITHIN_ONE` of them within one level.
pub const MAX_LEVELS: u8 = 2;
/// See [`MAX_LEVELS`].
pub const MIN_SHARE_WITHIN_ONE: f64 = 0.999;

pub fn run(args: CompareArgs) -> Result<Outcome, CliError> {
    let start = std::time::Instant::now();
    let Some((compilation, shaders)) = compile_scene_file(&args.scene.file)? else {
        return Ok(Outcome::ProgramErrors);
    };
    let scene = phongc_render::find_scene(&compilation, args.scene.scene.as_deref())?;
    let (width, height) = (args.scene.size.width, args.scene.size.height);
    let gpu = Gpu::new().map_err(phongc_render::RenderError::from)?;
    let check = phongc_render::cross_check(&gpu, scene, &shaders, width, height)?;
    if let Some(path) = &args.heatmap {
        let map = phongc_image::heatmap(&check.levels, &check.mask, width, height);
        write_png(path, &map)?;
    }
    let l = &check.levels;
    let within = 1.0 - l.share_over_one;
    let pass = l.max_abs <= MAX_LEVELS && within >= MIN_SHARE_WITHIN_ONE;
    if args.json {
        let report = serde_json::json!({
            "scene": scene.name,
            "size": [width, height],
            "adapter": gpu.adapter,
            "compared_pixels": l.compared,
            "excluded_pixels": l.excluded,
            "max_abs_levels": l.max_abs,
            "mean_abs_levels": l.mean_abs,
            "share_over_one_level": l.share_over_one,
            "psnr_db": if l.psnr.is_finite() { serde_json::json!(l.psnr) } else { serde_json::json!("inf") },
            "float_target_max_levels": check.float_max_levels,
            "float_target_mean_levels": check.float_mean_levels,
            "within_tolerance": pass,
            "wall_ms": start.elapsed().as_secs_f64() * 1e3,
        });
        crate::report::stdout(&(serde_json::to_string_pretty(&report).unwrap_or_default() + "\n"));
    } else {
        crate::report::stdout(&format!(
            "scene `{}` at {width}x{height} on {}\n\
             compared pixels: {} (excluded next to silhouettes: {})\n\
             max abs error:   {} levels\n\
             mean abs error:  {:.4} levels\n\
             pixels > 1 level: {:.4}%\n\
             PSNR:            {:.2} dB\n\
             float target:    max {:.4}, mean {:.4} levels\n\
             {}\n",
            scene.name,
            gpu.adapter,
            l.compared,
            l.excluded,
            l.max_abs,
            l.mean_abs,
            100.0 * l.share_over_one,
            l.psnr,
            check.float_max_levels,
            check.float_mean_levels,
            if pass {
                "within tolerance (≤ 2 levels everywhere, ≤ 1 level on ≥ 99.9%)".to_string()
            } else {
                "OVER TOLERANCE (≤ 2 levels everywhere, ≤ 1 level on ≥ 99.9%)".to_string()
            }
        ));
    }
    Ok(if pass {
        Outcome::Success
    } else {
        Outcome::ProgramErrors
    })
}
