//! Renders the example engine's gallery to a PNG: `phongc-example-engine [out.png]`; or
//! its lamps, 400 of them moving, frame after frame: `phongc-example-engine lamps [FRAMES]
//! [out.png]` (the last frame is written; each frame's time goes to stderr).

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (width, height) = (640, 360);
    let result = match args.first().map(String::as_str) {
        Some("lamps") => lamps(&args[1..], (width, height)),
        _ => phongc_example_engine::render(width, height)
            .map_err(|e| e.to_string())
            .map(|data| (data, args.first().cloned().unwrap_or("gallery.png".into()))),
    }
    .and_then(|(data, path)| {
        let image = phongc_image::Rgba8Image {
            width,
            height,
            data,
        };
        let png = image.to_png().map_err(|e| e.to_string())?;
        write_atomically(std::path::Path::new(&path), &png)
            .map_err(|e| format!("could not write {path}: {e}"))?;
        Ok(path)
    });
    match result {
        Ok(path) => {
            eprintln!("wrote {path}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// Draws `FRAMES` (default 30) frames of 400 moving lamps; returns the last one.
fn lamps(args: &[String], (width, height): (u32, u32)) -> Result<(Vec<u8>, String), String> {
    let frames: u32 = match args.first() {
        Some(n) => n.parse().map_err(|_| format!("not a frame count: {n:?}"))?,
        None => 30,
    };
    let path = args.get(1).cloned().unwrap_or("lamps.png".into());
    let mut engine = phongc_example_engine::lamps::LampsRenderer::new(width, height)
        .map_err(|e| e.to_string())?;
    let mut last = Vec::new();
    for frame in 0..frames.max(1) {
        let start = std::time::Instant::now();
        last = engine
            .frame(&phongc_example_engine::lamps::lamps_at(frame, 400))
            .map_err(|e| e.to_string())?;
        eprintln!(
            "frame {frame}: {:.1} ms",
            start.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok((last, path))
}

/// Writes `bytes` beside `path` and renames them over it: a reader sees the old image or
/// the new one, never a part.
fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut temporary = path.as_os_str().to_owned();
    temporary.push(".tmp");
    std::fs::write(&temporary, bytes)?;
    std::fs::rename(&temporary, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&temporary);
    })
}
