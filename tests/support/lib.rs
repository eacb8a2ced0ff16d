//! Helpers shared by the workspace tests.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// The Vulkan device the GPU tests render on; fails the test with the install command
/// when there is none (GPU tests never skip).
pub fn gpu() -> phongc_gpu::Gpu {
    phongc_gpu::Gpu::new().unwrap_or_else(|e| {
        panic!(
            "this test needs a Vulkan adapter: {e}\n\
             On Debian: apt-get install mesa-vulkan-drivers libvulkan1 (the README's test command does)"
        )
    })
}

/// The program `text`, compiled as a file of `dir` (its relative paths resolve there);
/// fails the test with the diagnostics where the program has errors.
pub fn compile_in(dir: &Path, text: String) -> phongc::Compilation {
    let compilation = phongc::compile(vec![phongc::Source {
        name: "scene.phong".into(),
        text,
        dir: dir.to_path_buf(),
    }]);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    compilation
}

/// The scene `scene` of the program `text`, checked as a file of `dir` ([`compile_in`]).
pub fn scene_in(dir: &Path, text: String, scene: &str) -> phongc::program::Scene {
    let compilation = compile_in(dir, text);
    let found = compilation.program().and_then(|p| p.scene(scene).cloned());
    found.unwrap_or_else(|| panic!("no scene `{scene}`"))
}

/// What `phongc build` writes for the program `text` of `dir` ([`compile_in`]), every
/// target, and its manifest parsed.
pub fn build_in(dir: &Path, text: String) -> (Vec<phongc::OutputFile>, serde_json::Value) {
    let files = compile_in(dir, text)
        .build_outputs(&phongc::BuildOptions::new(phongc::Targets::ALL))
        .expect("builds");
    let manifest = files.iter().find(|f| f.name == "manifest.json").unwrap();
    let manifest = serde_json::from_slice(&manifest.bytes).expect("a JSON manifest");
    (files, manifest)
}

/// `scene` drawn by phongc's renderer at `size`², RGBA8 rows from the top.
pub fn gpu_image(gpu: &phongc_gpu::Gpu, scene: &phongc::program::Scene, size: u32) -> Vec<u8> {
    phongc_render::render_gpu::<phongc_gpu::Rgba8>(gpu, scene, size, size)
        .unwrap_or_else(|e| panic!("{}: {e}", scene.name))
        .image
}

/// An external tool the tests run; fails the test with the install command when missing.
pub fn tool(name: &str, package: &str) -> Command {
    let found = std::env::var_os("PATH")
        .map(|paths| std::env::split_paths(&paths).any(|dir| dir.join(name).is_file()))
        .unwrap_or(false);
    assert!(
        found,
        "`{name}` is not on PATH: install it with `apt-get install {package}` \
         (the README's test command does this)"
    );
    Command::new(name)
}

/// Source text with one span marked `⟦…⟧`, and that span's byte range in the unmarked text.
pub fn marked(source: &str) -> (String, std::ops::Range<usize>) {
    let start = source
        .find('⟦')
        .unwrap_or_else(|| panic!("no ⟦ in {source:?}"));
    let end = source
        .find('⟧')
        .unwrap_or_else(|| panic!("no ⟧ in {source:?}"));
    let text = source.replace(['⟦', '⟧'], "");
    (text, start..end - '⟦'.len_utf8())
}

/// A small deterministic generator (xorshift64), so the randomised tests repeat exactly.
pub struct XorShift(pub u64);

impl XorShift {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A number in `0..n`.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// A number in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A number in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}
pub mod accuracy;

/// A `phongc serve` started by a test: where it listens and the secret its API requires.
#[derive(Clone, Debug)]
pub struct Server(pub phongc_serve::Listening);

impl Server {
    /// The address it listens on.
    pub fn address(&self) -> std::net::SocketAddr {
        self.0.address
    }

    /// The run's secret.
    pub fn token(&self) -> &str {
        self.0.token.as_ref().map_or("", |t| t.as_str())
    }

    /// The page's address with the secret and `query` (`file=a.phong&size=128`).
    pub fn page(&self, query: &str) -> String {
        match query {
            "" => self.0.url(),
            _ => format!("{}&{query}", self.0.url()),
        }
    }
}

/// Starts `phongc serve` on `dir` (any free port on 127.0.0.1, its secret required) for
/// the rest of the test process.
pub fn serve(dir: &Path) -> Server {
    serve_with(
        dir,
        phongc_serve::ServeOptions {
            port: 0,
            ..Default::default()
        },
    )
}

/// [`serve`] with `options`.
pub fn serve_with(dir: &Path, options: phongc_serve::ServeOptions) -> Server {
    let (tx, rx) = std::sync::mpsc::channel();
    let dir = dir.to_path_buf();
    std::thread::spawn(move || {
        let result = phongc_serve::serve(&dir, &options, |listening| {
            let _ = tx.send(listening.clone());
        });
        panic!("the server stopped: {result:?}");
    });
    Server(
        rx.recv_timeout(std::time::Duration::from_secs(30))
            .expect("the server listens"),
    )
}
