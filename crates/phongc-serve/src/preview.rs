//! Previews of the shaders whose coefficients a host sets at run time (a `shader` block
//! without a material: ka, kd, ks, ke and n come from its material uniform): a sphere
//! under lights of the shader's kinds, drawn with the shader itself and the coefficients
//! of the page's controls, beside the CPU reference of the same scene.

use phongc::program::{LightColorForm, LightKind, LightSet, Shader};
use phongc::vocabulary::Keyword as _;
use phongc_front::ast::{Block, Expr, File};
use phongc_front::{BlockKind, PrintError};
use serde::Deserialize;

/// The scene every preview is, by name.
pub const SCENE: &str = "phongc_preview";

/// The page's coefficients for the material uniform.
#[derive(Clone, Debug, Deserialize)]
pub struct Coefficients {
    /// ke.
    #[serde(default)]
    pub emissive: [f64; 3],
    /// ka.
    #[serde(default = "ambient")]
    pub ambient: [f64; 3],
    /// kd.
    #[serde(default = "diffuse")]
    pub diffuse: [f64; 3],
    /// ks.
    #[serde(default = "specular")]
    pub specular: [f64; 3],
    /// n.
    #[serde(default = "shininess")]
    pub shininess: f64,
}

fn ambient() -> [f64; 3] {
    [0.1, 0.1, 0.1]
}
fn diffuse() -> [f64; 3] {
    [0.6, 0.4, 0.3]
}
fn specular() -> [f64; 3] {
    [0.5, 0.5, 0.5]
}
fn shininess() -> f64 {
    32.0
}

/// A preview request: which shader, with what coefficients.
#[derive(Clone, Debug, Deserialize)]
pub struct Preview {
    /// The `shader` block's name.
    pub shader: String,
    /// Its material uniform's values.
    #[serde(default = "default_coefficients")]
    pub coefficients: Coefficients,
}

fn default_coefficients() -> Coefficients {
    Coefficients {
        emissive: [0.0; 3],
        ambient: ambient(),
        diffuse: diffuse(),
        specular: specular(),
        shininess: shininess(),
    }
}

/// The lights of a preview: one of each kind the shader bakes, in its order (every kind
/// for dynamic lights), placed so that each lights the sphere's front.
fn lights(shader: &Shader) -> Vec<Block> {
    let kinds = match &shader.lights {
        LightSet::Baked(kinds) => kinds.clone(),
        LightSet::Dynamic => vec![LightKind::Directional, LightKind::POINT, LightKind::SPOT],
    };
    let separate = shader.light_colors == LightColorForm::Separate;
    kinds
        .iter()
        .enumerate()
        .map(|(i, kind)| {
            let name = format!("l{i}");
            let light = Block::new(BlockKind::Light, Some(&name));
            let light = match kind {
                LightKind::Directional => light.with("direction", Expr::vector([-1.0, -1.0, -1.0])),
                LightKind::Point { .. } => light
                    .with("position", Expr::vector([2.0 - i as f64, 2.0, 3.0]))
                    .with("attenuation", Expr::vector([1.0, 0.05, 0.0])),
                LightKind::Spot { .. } => light
                    .with("position", Expr::vector([0.0, 3.0, 2.0]))
                    .with("spot_direction", Expr::vector([0.0, -3.0, -2.0]))
                    .with("spot_cutoff", Expr::number(35.0))
                    .with("spot_exponent", Expr::number(6.0)),
            };
            // A windowed kind's light has a range, well past the sphere it lights.
            let light = light.with_some("range", kind.is_windowed().then(|| Expr::number(12.0)));
            let c = [[1.0, 0.95, 0.9], [0.5, 0.6, 0.9], [0.9, 0.8, 0.5]][i % 3];
            if separate {
                light
                    .with("ambient", Expr::rgb([0.05; 3]))
                    .with("diffuse", Expr::rgb(c))
                    .with("specular", Expr::rgb([1.0; 3]))
            } else {
                light.with("color", Expr::rgb(c))
            }
        })
        .collect()
}

/// The `.phong` text of `shader`'s preview scene with `c`: a material and a scene whose
/// one object is lit by the equation the shader evaluates. Coefficients the language
/// cannot write (not finite) are an error.
pub fn source(shader: &Shader, c: &Coefficients) -> Result<String, PrintError> {
    let material_name = format!("{SCENE}_material");
    // Numbers are written with every digit f64 has, so the reference reads exactly these.
    let material = Block::new(BlockKind::Material, Some(&material_name))
        .with("emissive", Expr::rgb(c.emissive))
        .with("ambient", Expr::rgb(c.ambient))
        .with("diffuse", Expr::rgb(c.diffuse))
        .with("specular", Expr::rgb(c.specular))
        .with("shininess", Expr::number(c.shininess));
    let ball = Block::new(BlockKind::Object, Some("ball"))
        .with(
            "mesh",
            Expr::call("sphere", vec![Expr::number(48.0), Expr::number(24.0)]),
        )
        .with("material", Expr::name(material_name))
        .with("model", Expr::name(shader.model.keyword()))
        .with("specular", Expr::name(shader.specular.keyword()))
        .with("power", Expr::name(shader.power.keyword()))
        .with("two_sided", Expr::boolean(shader.two_sided))
        .with("separate_specular", Expr::boolean(shader.separate_specular));
    let camera = Block::new(BlockKind::Camera, None)
        .with("eye", Expr::vector([0.0, 0.0, 3.0]))
        .with("target", Expr::vector([0.0; 3]))
        .with("fov", Expr::number(45.0));
    let scene = lights(shader).into_iter().fold(
        Block::new(BlockKind::Scene, Some(SCENE))
            .with("ambient", Expr::rgb([0.2; 3]))
            .with("viewer", Expr::name(shader.viewer.keyword()))
            .nest(camera),
        Block::nest,
    );
    phongc_front::print(&File {
        blocks: vec![material, scene.nest(ball)],
    })
}

/// The declared shaders a preview can be drawn for: those without a material.
pub fn previewable(program: &phongc::program::Program) -> Vec<String> {
    program
        .declared_shaders
        .iter()
        .filter(|s| s.material.is_none())
        .map(|s| s.name.clone())
        .collect()
}
