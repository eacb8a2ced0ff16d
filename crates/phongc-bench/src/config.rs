//! What is measured: the grid of models, power forms, tessellations and materials.

use phongc::program::{PowerForm, SpecularForm, Viewer};

/// A lighting model as the benchmark varies it (Blinn also with an infinite viewer).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BenchModel {
    /// Flat, reflect form.
    Flat,
    /// Gouraud, reflect form.
    Gouraud,
    /// Phong, reflect form.
    Phong,
    /// Phong with the halfway form, local viewer.
    Blinn,
    /// Blinn with an infinite viewer: H is computed once per frame.
    BlinnInfinite,
}

impl BenchModel {
    /// Every model, cheapest first.
    pub const ALL: [BenchModel; 5] = [
        BenchModel::Flat,
        BenchModel::Gouraud,
        BenchModel::Phong,
        BenchModel::Blinn,
        BenchModel::BlinnInfinite,
    ];

    /// Its name in tables.
    pub fn name(self) -> &'static str {
        match self {
            BenchModel::Flat => "flat",
            BenchModel::Gouraud => "gouraud",
            BenchModel::Phong => "phong",
            BenchModel::Blinn => "blinn",
            BenchModel::BlinnInfinite => "blinn-infinite",
        }
    }

    fn keyword(self) -> &'static str {
        match self {
            BenchModel::BlinnInfinite => "blinn",
            other => other.name(),
        }
    }

    /// The viewer it uses.
    pub fn viewer(self) -> Viewer {
        match self {
            BenchModel::BlinnInfinite => Viewer::Infinite,
            _ => Viewer::Local,
        }
    }

    /// The specular form it uses.
    pub fn specular(self) -> SpecularForm {
        match self {
            BenchModel::Blinn | BenchModel::BlinnInfinite => SpecularForm::Halfway,
            _ => SpecularForm::Reflect,
        }
    }
}

/// The name of a power form in tables and in the language.
pub fn power_name(power: PowerForm) -> &'static str {
    match power {
        PowerForm::Exact => "exact",
        PowerForm::Squaring => "squaring",
        PowerForm::Schlick => "schlick",
    }
}

/// The dull and the shiny material (built-in names).
pub const MATERIALS: [&str; 2] = ["red_rubber", "chrome"];

/// One measured configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The model.
    pub model: BenchModel,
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
        let viewer = match self.model.viewer() {
            Viewer::Local => "local",
            Viewer::Infinite => "infinite",
        };
        format!(
            "scene bench {{\n ambient = rgb(0.2, 0.2, 0.2)\n viewer = {viewer}\n\
             camera {{ eye = (0, 0, 3.2); fov = 45 }}\n\
             light sun {{ direction = (-1, -1.2, -1.5) }}\n\
             light lamp {{ position = (2, 1.5, 2.5); color = rgb(0.5, 0.5, 0.5) }}\n\
             object ball {{ mesh = sphere({}, {}); material = {}; model = {}; power = {} }}\n}}",
            self.slices,
            self.stacks,
            self.material,
            self.model.keyword(),
            power_name(self.power)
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
        for model in BenchModel::ALL {
            for &power in powers {
                for &(slices, stacks) in tessellations {
                    configs.push(Config {
                        model,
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
        frames: if quick { 5 } else { 15 },
        configs,
    }
}
