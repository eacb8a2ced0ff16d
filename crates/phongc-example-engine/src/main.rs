//! Renders the example engine's gallery to a PNG: `phongc-example-engine [out.png]`.

fn main() -> std::process::ExitCode {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "gallery.png".into());
    let (width, height) = (640, 360);
    let result = phongc_example_engine::render(width, height)
        .map_err(|e| e.to_string())
        .and_then(|data| {
            let image = phongc_image::Rgba8Image {
                width,
                height,
                data,
            };
            let png = image.to_png().map_err(|e| e.to_string())?;
            phongc::write_atomically(std::path::Path::new(&path), &png).map_err(|e| e.to_string())
        });
    match result {
        Ok(()) => {
            eprintln!("wrote {path}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
