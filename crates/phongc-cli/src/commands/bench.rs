use super::Outcome;
use crate::cli::BenchArgs;
use crate::error::CliError;
use phongc_gpu::Gpu;

pub fn run(args: BenchArgs) -> Result<Outcome, CliError> {
    let start = std::time::Instant::now();
    let plan = phongc_bench::plan(args.quick);
    let gpu = Gpu::new().map_err(phongc_render::RenderError::from)?;
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::Io {
        path: args.out.clone(),
        source,
    })?;
    eprintln!(
        "benchmarking {} configurations at {}×{} on {}",
        plan.configs.len(),
        plan.size,
        plan.size,
        gpu.adapter
    );
    let bar = indicatif::ProgressBar::new(plan.configs.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} configurations, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let rows = phongc_bench::run(&gpu, &plan, |done| bar.set_position(done as u64));
    bar.finish_and_clear();
    let rows = rows?;
    print!("{}", phongc_bench::markdown(&rows));
    let csv = args.out.join("bench.csv");
    phongc::write_atomically(&csv, phongc_bench::csv(&rows).as_bytes())?;
    eprintln!("wrote {}", csv.display());
    match phongc_bench::plot(&rows) {
        Ok(png) => {
            let path = args.out.join("bench.png");
            phongc::write_atomically(&path, &png)?;
            eprintln!("wrote {}", path.display());
        }
        // The table and the CSV are the results; a missing font only costs the plot.
        Err(e @ phongc_bench::BenchError::Font(_)) => eprintln!("warning: no plot: {e}"),
        Err(e) => return Err(e.into()),
    }
    eprintln!("done in {:.1} s", start.elapsed().as_secs_f64());
    Ok(Outcome::Success)
}
