use super::{Outcome, compile_scene_file, write_png};
use crate::cli::CompareArgs;
use crate::error::CliError;
use phongc_gpu::Gpu;

pub fn run(args: CompareArgs) -> Result<Outcome, CliError> {
    let start = std::time::Instant::now();
    let Some(compilation) = compile_scene_file(&args.scene)? else {
        return Ok(Outcome::ProgramErrors);
    };
    let scene = phongc_render::find_scene(&compilation, args.scene.scene.as_deref())?;
    let (width, height) = (args.scene.size.width, args.scene.size.height);
    let gpu = Gpu::new().map_err(phongc_render::RenderError::from)?;
    let check = phongc_render::cross_check(&gpu, scene, width, height)?;
    if let Some(path) = &args.heatmap {
        let map = phongc_image::heatmap(&check.levels, &check.mask, width, height);
        write_png(path, &map)?;
    }
    let l = &check.levels;
    let c = &check.coverage;
    let failures = check.failures();
    let pass = failures.is_empty();
    if args.json {
        let report = serde_json::json!({
            "scene": scene.name,
            "size": [width, height],
            "adapter": gpu.adapter,
            "compared_pixels": l.compared,
            "covered_pixels": c.covered,
            "compared_share": c.compared_share(),
            "coverage_mismatched_pixels": c.mismatched,
            "coverage_unexplained_pixels": c.unexplained,
            "fragile_pixels": c.fragile,
            "lod_undecided_pixels": c.lod_undecided,
            "max_abs_levels": l.max_abs,
            "mean_abs_levels": l.mean_abs,
            "share_over_one_level": l.share_over_one,
            "blended_pixels": check.blended,
            "unblended_share_over_one_level": check.unblended_share_over_one,
            "psnr_db": if l.psnr.is_finite() { serde_json::json!(l.psnr) } else { serde_json::json!("inf") },
            "float_target_max_levels": check.float_max_levels,
            "float_target_mean_levels": check.float_mean_levels,
            "within_tolerance": pass,
            "failures": failures.iter().map(ToString::to_string).collect::<Vec<_>>(),
            "wall_ms": start.elapsed().as_secs_f64() * 1e3,
        });
        crate::report::stdout(&(serde_json::to_string_pretty(&report).unwrap_or_default() + "\n"));
    } else {
        crate::report::stdout(&format!(
            "scene `{}` at {width}x{height} on {}\n\
             compared pixels: {} of {} covered ({:.2}%; the same triangle in both)\n\
             coverage:        {} pixels show different triangles, {} of them unexplained by rounding ({} fragile)\n\
             not judged:      {} pixels whose texture level of detail a device may choose\n\
             max abs error:   {} levels\n\
             mean abs error:  {:.4} levels\n\
             pixels > 1 level: {:.4}%{}\n\
             PSNR:            {:.2} dB\n\
             float target:    max {:.4}, mean {:.4} levels\n\
             {}\n",
            scene.name,
            gpu.adapter,
            l.compared,
            c.covered,
            100.0 * c.compared_share(),
            c.mismatched,
            c.unexplained,
            c.fragile,
            c.lod_undecided,
            l.max_abs,
            l.mean_abs,
            100.0 * l.share_over_one,
            blended_note(&check),
            l.psnr,
            check.float_max_levels,
            check.float_mean_levels,
            verdict(&failures)
        ));
    }
    Ok(if pass {
        Outcome::Success
    } else {
        Outcome::OverTolerance
    })
}

/// Where translucent fragments are blended, the share the bound holds: the unblended
/// pixels' (blended ones are held to the largest difference alone).
fn blended_note(check: &phongc_render::CrossCheck) -> String {
    if check.blended == 0 {
        return String::new();
    }
    format!(
        " ({:.4}% of the {} not blended; the {} blended are held to the largest difference)",
        100.0 * check.unblended_share_over_one,
        check.levels.compared - check.blended,
        check.blended
    )
}

fn verdict(failures: &[phongc_render::Failure]) -> String {
    let bounds = format!(
        "{}, no coverage difference that rounding does not explain",
        phongc_render::describe(&phongc_render::Bound::CROSS_CHECK)
    );
    if failures.is_empty() {
        return format!("within tolerance ({bounds})");
    }
    let mut text = format!("OVER TOLERANCE ({bounds}):");
    for failure in failures {
        text += &format!("\n  - {failure}");
    }
    text
}
