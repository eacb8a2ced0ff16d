//! Everything a command can fail with, besides errors in the program (diagnostics).

/// A command's failure.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Reading inputs, compiling, writing outputs.
    #[error(transparent)]
    Phongc(#[from] phongc::Error),
    /// Rendering a scene.
    #[error(transparent)]
    Render(#[from] phongc_render::RenderError),
    /// The benchmark.
    #[error(transparent)]
    Bench(#[from] phongc_bench::BenchError),
    /// Creating the output directory.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The directory.
        path: std::path::PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// Encoding an image.
    #[error(transparent)]
    Image(#[from] phongc_image::ImageError),
    /// Serving the authoring page.
    #[error(transparent)]
    Serve(#[from] phongc_serve::ServeError),
    /// Probing a pixel.
    #[error(transparent)]
    Probe(#[from] phongc_reference::ProbeError),
    /// Reading a material library to import.
    #[error("{}: {source}", path.display())]
    Import {
        /// The library.
        path: std::path::PathBuf,
        /// Why it cannot be read.
        source: phongc::MtlError,
    },
}
