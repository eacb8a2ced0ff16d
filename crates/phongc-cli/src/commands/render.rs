use super::{Outcome, compile_scene_file, write_png};
use crate::cli::{DeviceArg, RenderArgs};
use crate::error::CliError;
use phongc_gpu::{Gpu, Rgba8};
use phongc_image::Rgba8Image;

pub fn run(args: RenderArgs) -> Result<Outcome, CliError> {
    let Some(compilation) = compile_scene_file(&args.scene)? else {
        return Ok(Outcome::ProgramErrors);
    };
    let scene = phongc_render::find_scene(&compilation, args.scene.scene.as_deref())?;
    let (width, height) = (args.scene.size.width, args.scene.size.height);
    let start = std::time::Instant::now();
    let (image, device) = match args.device {
        DeviceArg::Gpu => {
            let gpu = Gpu::new().map_err(phongc_render::RenderError::from)?;
            let render = phongc_render::render_gpu::<Rgba8>(&gpu, scene, width, height)?;
            (
                Rgba8Image {
                    width,
                    height,
                    data: render.image,
                },
                gpu.adapter,
            )
        }
        DeviceArg::Cpu => {
            let frame = phongc_reference::render(scene, width, height)
                .map_err(phongc_render::RenderError::from)?;
            (
                phongc_render::frame_rgba8(&frame),
                "the CPU reference".to_string(),
            )
        }
    };
    write_png(&args.output, &image)?;
    eprintln!(
        "rendered scene `{}` ({width}x{height}) on {device} in {:.1} ms: {}",
        scene.name,
        start.elapsed().as_secs_f64() * 1e3,
        args.output.display()
    );
    Ok(Outcome::Success)
}
