//! What is measured: the grid of models, power forms, tessellations and materials.

use phongc::program::{Model, PowerForm, SpecularForm, Viewer};
use phongc::vocabulary::Keyword as _;

/// Where and how the equation is evaluated, as the benchmark varies it: the model, the
/// specular form and the viewer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shading {
    /// Flat, Gouraud, Phong or Blinn.
    pub model: Model,
    /// Reflect or halfway.
    pub specular: SpecularForm,
    /// Local, or infinite (then a directional light's H is computed once per frame).
    pub viewer: Viewer,
}

impl Shading {
    /// Every shading measured: each per-vertex model with both specular forms (and the
    /// classic fixed-function halfway + infinite viewer), Phong, and Blinn with either viewer.
    pub const ALL: [Shading; 9] = [
        Shading::new(Model::Flat, SpecularForm::Reflect, Viewer::Local),
        Shading::new(Model::Flat, SpecularForm::Halfway, Viewer::Local),
        Shading::new(Model::Flat, SpecularForm::Halfway, Viewer::Infinite),
        Shading::new(Model::Gouraud, SpecularForm::Reflect, Viewer::Local),
        Shading::new(Model::Gouraud, SpecularForm::Halfway, Viewer::Local),
        Shading::new(Model::Gouraud, SpecularForm::Halfway, Viewer::Infinite),
        Shading::new(Model::Phong, SpecularForm::Reflect, Viewer::Local),
        Shading::new(Model::Blinn, SpecularForm::Halfway, Viewer::Local),
        Shading::new(Model::Blinn, SpecularForm::Halfway, Viewer::Infinite),
    ];

    const fn new(model: Model, specular: SpecularForm, viewer: Viewer) -> Self {
        Shading {
            model,
            specular,
            viewer,
        }
    }

    /// A short label: the model, then the specular form where it is not the model's
    /// default, then `infinite` for an infinite viewer (`gouraud/halfway/infinite`).
    pub fn name(self) -> String {
        let mut name = self.model.keyword().to_string();
        let default = if self.model == Model::Blinn {
            SpecularForm::Halfway
        } else {
            SpecularForm::Reflect
        };
        if self.specular != default {
            name.push('/');
            name.push_str(self.specular.keyword());
        }
        if self.viewer == Viewer::Infinite {
            name.push_str("/infinite");
        }
        name
    }
}

/// The dull and the shiny material (built-in names).
pub const MATERIALS: [&str; 2] = ["red_rubber", "chrome"];

/// One measured configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The model, specular form and viewer.
    pub shading: Shading,
    /// The specular power form.
    pub power: PowerForm,
    /// Sphere slices (around Y).
    pub slices: u32,
    /// Sphere stacks (pole to pole).
    pub stacks: u32,
    /// The built-in material.
    pub material: &'static str,
}

impl Config {
    /// The scene: the sphere alone, one directional and one point light, a local or
    /// infinite viewer. Lit from the upper left so that the highlight sits inside the
    /// silhouette.
    pub fn scene_text(&self) -> String {
        let viewer = self.shading.viewer.keyword();
        format!(
            "scene bench {{\n ambient = rgb(0.2, 0.2, 0.2)\n viewer = {viewer}\n\
             camera {{ eye = (0, 0, 3.2); fov = 45 }}\n\
             light sun {{ direction = (-1, -1.2, -1.5) }}\n\
             light lamp {{ position = (2, 1.5, 2.5); color = rgb(0.5, 0.5, 0.5) }}\n\
             object ball {{ mesh = sphere({}, {}); material = {}; model = {}; specular = {}; power = {} }}\n}}",
            self.slices,
            self.stacks,
            self.material,
            self.shading.model.keyword(),
            self.shading.specular.keyword(),
            self.power.keyword()
        )
    }
}

/// The whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Image side in pixels.
    pub size: u32,
    /// Warm frames timed per configuration (the median is reported).
    pub frames: usize,
    /// The configurations, in table order.
    pub configs: Vec<Config>,
}

/// The default grid, or a smaller one for `--quick` (under 30 s on 2 cores).
pub fn plan(quick: bool) -> Plan {
    let tessellations: &[(u32, u32)] = if quick {
        &[(8, 4), (32, 16), (128, 64)]
    } else {
        &[(8, 4), (16, 8), (32, 16), (64, 32), (128, 64), (256, 128)]
    };
    let powers: &[PowerForm] = if quick {
        &[PowerForm::Exact, PowerForm::Schlick]
    } else {
        &[PowerForm::Exact, PowerForm::Squaring, PowerForm::Schlick]
    };
    let mut configs = Vec::new();
    for material in MATERIALS {
        for shading in Shading::ALL {
            for &power in powers {
                for &(slices, stacks) in tessellations {
                    configs.push(Config {
                        shading,
                        power,
                        slices,
                        stacks,
                        material,
                    });
                }
            }
        }
    }
    Plan {
        size: if quick { 128 } else { 256 },
        frames: if quick { 5 } else { 25 },
        configs,
    }
}
