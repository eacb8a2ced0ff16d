//! The command-line grammar.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Compile .phong materials into validated lighting shaders (WGSL, GLSL, SPIR-V, MSL, HLSL).
#[derive(Parser)]
#[command(
    name = "phongc",
    version,
    propagate_version = true,
    after_help = "Examples:\n  \
        phongc check shaders\n  \
        phongc build shaders -o out\n  \
        phongc render shaders/scenes/lights.phong -o lights.png\n  \
        phongc compare shaders/scenes/lights.phong --heatmap diff.png\n\n\
        Error codes are explained in docs/errors.md."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Parse and check files, generate every shader for every target and validate it.
    #[command(after_help = "Examples:\n  \
        phongc check                      every .phong file below the current directory\n  \
        phongc check shaders/examples     one directory\n  \
        phongc check --deny-warnings a.phong b.phong\n  \
        cat a.phong | phongc check -      standard input")]
    Check(CheckArgs),
    /// Write every shader and scene object as WGSL, GLSL and SPIR-V (MSL and HLSL with -t), with manifest.json.
    #[command(after_help = "Examples:\n  \
        phongc build shaders -o out                       WGSL, GLSL 450 and SPIR-V\n  \
        phongc build a.phong -o out -t wgsl,spirv\n  \
        phongc build a.phong -o out -t glsl --glsl-version 300es\n  \
        phongc build a.phong -o out -t msl,hlsl\n\n\
        A rebuild removes the files the previous build listed in manifest.json and this one\n\
        does not write; a failed build leaves the directory as it was.\n\n\
        With --watch, an edit (saved in place or by rename) rebuilds within a moment; an\n\
        output whose bytes did not change is left untouched, times included.")]
    Build(BuildArgs),
    /// List the built-in materials with their coefficients.
    #[command(after_help = "Examples:\n  \
        phongc materials\n  \
        phongc materials --json")]
    Materials(MaterialsArgs),
    /// Write the materials of an MTL library as .phong materials.
    #[command(after_help = "Examples:\n  \
        phongc import model.mtl > model.phong     beside the MTL: its texture paths are relative to it\n  \
        phongc import model.mtl -o model.phong\n\n\
        An object with `material = mtl` takes a program material named as its part's MTL\n\
        material (as an identifier: `Material.001` becomes `Material_001`) in place of the\n\
        library's: import, edit the .phong file, and the object shows the edit.")]
    Import(ImportArgs),
    /// Serve a page to author a program on: edit its files, see diagnostics, outputs and images.
    #[command(after_help = "Examples:\n  \
        phongc serve                    the current directory, on http://127.0.0.1:8080\n  \
        phongc serve shaders --port 9000\n  \
        phongc serve shaders --port 0   any free port (the address is printed)\n\n\
        The server listens on 127.0.0.1 only and reads and writes nothing outside PATH.\n\
        Open the address it prints: it carries a secret for this run, which the API\n\
        requires (--no-token turns that off, for scripts). Requests that name the server\n\
        by any other host than 127.0.0.1, localhost or [::1] with its port, and changes\n\
        from another site, are refused. Edits are checked as they are typed, unsaved;\n\
        Save writes the file atomically and refuses to replace a file that changed since\n\
        the page read it. At most one check or image per core is made at once; past a\n\
        short queue the server answers 503 (Retry-After).")]
    Serve(ServeArgs),
    /// Run the language server for .phong files on standard input and output (for editors).
    #[command(
        after_help = "Editors start it themselves; see README.md for VS Code, Neovim and Helix.\n\
        It serves the .phong files under the workspace folders the editor names, with\n\
        the open documents' unsaved texts in place of theirs."
    )]
    Lsp(LspArgs),
    /// Render a scene to PNG on the GPU (wgpu) or with the CPU reference.
    #[command(after_help = "Examples:\n  \
        phongc render shaders/scenes/lights.phong -o lights.png\n  \
        phongc render scenes.phong --scene gallery --size 1024x768\n  \
        phongc render scenes.phong --device cpu -o reference.png")]
    Render(RenderArgs),
    /// Render a scene on the GPU and on the CPU and report how far apart they are.
    #[command(after_help = "Examples:\n  \
        phongc compare shaders/scenes/lights.phong\n  \
        phongc compare scenes.phong --scene gallery --heatmap diff.png\n  \
        phongc compare scenes.phong --json\n\n\
        Exits 1 when the images are further apart than the tolerance it prints.")]
    Compare(CompareArgs),
    /// Explain one pixel: the surface it shows and the lighting equation with its numbers
    /// filled in, from the CPU reference, beside the GPU's value there.
    #[command(after_help = "Examples:\n  \
        phongc explain shaders/scenes/stage.phong --pixel 256,300\n  \
        phongc explain scenes.phong --scene gallery --size 640x480 --pixel 10,20 --json\n  \
        phongc explain scenes.phong --pixel 0,0 --no-gpu     the reference alone\n\n\
        Exits 1 for a pixel outside the image or a scene the file does not have.")]
    Explain(ExplainArgs),
    /// Measure run time against error for every model, power form and tessellation.
    #[command(after_help = "Examples:\n  \
        phongc bench --quick              a smaller grid, under 30 s on 2 cores\n  \
        phongc bench -o results           results/bench.csv and results/bench.png")]
    Bench(BenchArgs),
}

/// `phongc bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// A smaller grid at 128 × 128 (under 30 s on 2 cores).
    #[arg(long)]
    pub quick: bool,
    /// Where to write bench.csv and bench.png.
    #[arg(
        short = 'o',
        long = "output",
        visible_alias = "out",
        value_name = "DIR",
        default_value = "phongc-bench"
    )]
    pub out: PathBuf,
}

/// Inputs and warning handling shared by the commands that compile.
#[derive(Args)]
pub struct InputArgs {
    /// .phong files, or directories searched for them recursively (default: .); `-` reads
    /// standard input.
    pub paths: Vec<PathBuf>,
    /// Treat warnings as errors.
    #[arg(long)]
    pub deny_warnings: bool,
    #[command(flatten)]
    pub auto: AutoArgs,
}

/// Where `model = auto` keeps what it measured.
#[derive(Args, Clone, Default)]
pub struct AutoArgs {
    /// The directory for `model = auto`'s measurements (default: $PHONGC_CACHE_DIR, else
    /// $XDG_CACHE_HOME/phongc, else ~/.cache/phongc).
    #[arg(long, value_name = "DIR")]
    pub auto_cache: Option<PathBuf>,
    /// Measure every `model = auto` object again; read and write no cache.
    #[arg(long, conflicts_with = "auto_cache")]
    pub no_auto_cache: bool,
}

impl AutoArgs {
    /// The cache directory to use, if any.
    pub fn cache_dir(&self) -> Option<PathBuf> {
        if self.no_auto_cache {
            return None;
        }
        let env = |name| {
            std::env::var_os(name)
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        };
        self.auto_cache
            .clone()
            .or_else(|| env("PHONGC_CACHE_DIR"))
            .or_else(|| env("XDG_CACHE_HOME").map(|d| d.join("phongc")))
            .or_else(|| env("HOME").map(|d| d.join(".cache/phongc")))
    }
}

impl InputArgs {
    pub fn paths(&self) -> Vec<PathBuf> {
        if self.paths.is_empty() {
            vec![PathBuf::from(".")]
        } else {
            self.paths.clone()
        }
    }
}

#[derive(Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub input: InputArgs,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TargetArg {
    Wgsl,
    Glsl,
    Spirv,
    /// Metal Shading Language 2.0 (`.metal`).
    Msl,
    /// HLSL, shader model 5.1 (`.hlsl`).
    Hlsl,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum GlslVersionArg {
    #[value(name = "450")]
    V450,
    #[value(name = "330")]
    V330,
    #[value(name = "300es")]
    Es300,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum GlslClipSpaceArg {
    /// OpenGL's: no y flip, clip z as the host's projection gives it, counter-clockwise
    /// front faces.
    Opengl,
    /// WebGPU's clip space converted as wgpu's GL backend expects (y negated, z from
    /// [0, 1] to [-1, 1]): for hosts that render through wgpu's GL backend.
    WgpuGl,
}

#[derive(Args)]
pub struct BuildArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// The output directory (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Which targets to write.
    #[arg(short, long, value_delimiter = ',', default_value = "wgsl,glsl,spirv")]
    pub targets: Vec<TargetArg>,
    /// The GLSL dialect.
    #[arg(long, default_value = "450")]
    pub glsl_version: GlslVersionArg,
    /// The clip space the GLSL vertex stage writes (WGSL and SPIR-V keep WebGPU's).
    #[arg(long, default_value = "opengl")]
    pub glsl_clip_space: GlslClipSpaceArg,
    /// Flush every output file and the directory to disk before finishing (build tools do
    /// not; the renames already keep readers from half-written files).
    #[arg(long)]
    pub sync: bool,
    /// Print each shader with its variant key.
    #[arg(short, long)]
    pub verbose: bool,
    /// Build, then build again whenever a .phong file or an asset the program reads
    /// changes, generating only the variants that changed, until interrupted.
    #[arg(long)]
    pub watch: bool,
}

/// `phongc import`.
#[derive(Args)]
pub struct ImportArgs {
    /// The MTL material library.
    #[arg(value_name = "FILE.mtl")]
    pub library: PathBuf,
    /// Write the .phong text to FILE (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `phongc lsp`.
#[derive(Args)]
pub struct LspArgs {
    /// Accepted for the clients that pass it: standard input and output are the only
    /// transport.
    #[arg(long)]
    pub stdio: bool,
}

/// `phongc serve`.
#[derive(Args)]
pub struct ServeArgs {
    /// The directory whose .phong, OBJ and MTL files the page edits.
    #[arg(value_name = "PATH", default_value = ".")]
    pub dir: PathBuf,
    /// The port on 127.0.0.1 (0: any free port).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Do not require the run's secret: any program on this machine may then drive the
    /// API (Host and Origin are still checked).
    #[arg(long)]
    pub no_token: bool,
}

#[derive(Args)]
pub struct MaterialsArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// An image size `WIDTHxHEIGHT`.
#[derive(Clone, Copy, Debug)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

/// The largest image side accepted: 8192 pixels (a 256 MiB float image).
const MAX_SIDE: u32 = 8192;

fn parse_size(text: &str) -> Result<Size, String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{text}` is not WIDTHxHEIGHT, e.g. 512x512"))?;
    let side = |s: &str| match s.trim().parse::<u32>() {
        Ok(v) if (1..=MAX_SIDE).contains(&v) => Ok(v),
        _ => Err(format!("`{s}` is not a size from 1 to {MAX_SIDE}")),
    };
    Ok(Size {
        width: side(w)?,
        height: side(h)?,
    })
}

#[derive(Clone, Copy, ValueEnum)]
pub enum DeviceArg {
    /// The generated shaders through wgpu on a Vulkan adapter (lavapipe without a GPU).
    Gpu,
    /// The CPU reference evaluator.
    Cpu,
}

/// Which scene of which file, at which size.
#[derive(Args)]
pub struct SceneArgs {
    /// The .phong file holding the scene (`-`: standard input).
    pub file: PathBuf,
    /// The scene to render (default: the file's only scene).
    #[arg(long)]
    pub scene: Option<String>,
    /// Image size.
    #[arg(long, value_parser = parse_size, default_value = "512x512")]
    pub size: Size,
    #[command(flatten)]
    pub auto: AutoArgs,
}

#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The PNG to write.
    #[arg(short, long, default_value = "out.png")]
    pub output: PathBuf,
    /// Where to render.
    #[arg(long, default_value = "gpu")]
    pub device: DeviceArg,
}

#[derive(Args)]
pub struct ExplainArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The pixel, X,Y from the top left.
    #[arg(long, value_parser = parse_pixel)]
    pub pixel: [u32; 2],
    /// Print the record as JSON.
    #[arg(long)]
    pub json: bool,
    /// Leave out the GPU's value (no Vulkan adapter needed).
    #[arg(long)]
    pub no_gpu: bool,
}

fn parse_pixel(text: &str) -> Result<[u32; 2], String> {
    let (x, y) = text
        .split_once(',')
        .ok_or_else(|| format!("`{text}` is not X,Y, e.g. 256,300"))?;
    let coordinate = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| format!("`{s}` is not a pixel coordinate (0 or more)"))
    };
    Ok([coordinate(x)?, coordinate(y)?])
}

#[derive(Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Also write a PNG heatmap of the differences (with a legend).
    #[arg(long, value_name = "PATH")]
    pub heatmap: Option<PathBuf>,
    /// Print the figures as JSON.
    #[arg(long)]
    pub json: bool,
}
