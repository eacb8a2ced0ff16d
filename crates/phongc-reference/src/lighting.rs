//! docs/language.md, "The lighting equation", in f64:
//!
//! ```text
//! I = ke + ka * ambient
//!       + Σ_l att_l * spot_l * (ka * ambient_l + kd * diffuse_l * max(0, N·L) + ks * specular_l * spec_l)
//! spec_l = 0 where N·L <= 0, else max(0, R·V)^n (reflect) or max(0, N·H)^n (halfway),
//! and 1 for n = 0; point lights are attenuated by att_l = 1 / (c + l·d + q·d²), times
//! the window clamp(1 − (d/R)⁴, 0, 1)² where the light has a range R; a spot light's
//! spot_l = 0 where −L·D < cos(cutoff), else max(0, −L·D)^e (1 for e = 0), D the unit
//! axis; I is clamped. `color = c` is diffuse_l = specular_l = c, ambient_l = 0.
//! ```
//!
//! Degenerate input (docs/language.md, "The lighting equation" asks for a defined result, the same on GPU and CPU):
//! - a direction is unusable when its squared length is below f32's smallest normal
//!   number or above 1e38 (as an f32), or NaN: it normalizes to zero, so an
//!   unusable normal leaves emissive + ambient, and an unusable L or H contributes nothing;
//! - a point or spot light gives nothing at a point where L is unusable (the light's own
//!   position), its ambient colour included;
//! - dot products are clamped to [0, 1];
//! - the attenuation denominator is raised to 2⁻¹⁶, and a denominator that is negative or
//!   above 1e38 (or NaN) gives attenuation 0.

use crate::sampling::{Footprint, Pick, Textures, reported_lod, sample_channel, sample_mipmapped};
use glam::{DVec2, DVec3};
use phongc_check::{
    Coefficient, Light, LightSource, Material, Model, Object, PowerForm, SpecularForm, Spot, Viewer,
};

/// The smallest |v|² of a usable direction (f32's smallest normal).
const SMALLEST_USABLE: f64 = 1.175_494_350_822_287_5e-38;
/// The largest |v|² of a usable direction, and the largest usable attenuation
/// denominator: 1e38 as an f32.
const LARGEST_USABLE: f64 = 1e38_f32 as f64;
/// Attenuation denominators are raised to this (2⁻¹⁶).
const SMALLEST_DENOMINATOR: f64 = 1.0 / 65536.0;

/// What the equation needs from the scene, besides the material.
#[derive(Clone, Copy, Debug)]
pub struct Environment<'a> {
    /// The scene's ambient colour.
    pub ambient: DVec3,
    /// The lights, in order.
    pub lights: &'a [Light],
    /// Local or infinite viewer.
    pub viewer: Viewer,
    /// The eye position (local viewer).
    pub eye: DVec3,
    /// eye − target (infinite viewer).
    pub view_vector: DVec3,
    /// The textures the materials name.
    pub textures: &'a Textures,
    /// Which of the texels the LOD rules allow a colour map's sample gives.
    pub pick: Pick,
    /// The same for a shininess map (apart: the colour falls as n rises).
    pub exponent_pick: Pick,
}

/// A point of a surface, in world space.
#[derive(Clone, Copy, Debug, Default)]
pub struct SurfacePoint {
    /// P.
    pub position: DVec3,
    /// The (not necessarily unit) normal.
    pub normal: DVec3,
    /// The mesh's vertex colour there.
    pub vertex_color: DVec3,
    /// The mesh's texture coordinates there.
    pub uv: DVec2,
    /// The texture coordinates over the fragment's 2 × 2 quad, for the level of detail;
    /// `None` in the vertex stage, which samples level 0.
    pub footprint: Option<Footprint>,
}

/// `v` scaled to unit length, or zero when `v` has no usable direction.
pub fn direction(v: DVec3) -> DVec3 {
    let length2 = v.length_squared();
    // `contains` is false for NaN, whichever component holds it.
    if !(SMALLEST_USABLE..=LARGEST_USABLE).contains(&length2) {
        return DVec3::ZERO;
    }
    v / length2.sqrt()
}

fn coefficient(
    (c, name): (&Coefficient, &'static str),
    point: &SurfacePoint,
    env: &Environment<'_>,
    trace: &mut impl Trace,
) -> DVec3 {
    match c {
        Coefficient::Constant(rgb) => DVec3::from(*rgb),
        Coefficient::VertexColor(rgb) => DVec3::from(*rgb) * point.vertex_color,
        Coefficient::Texture {
            path,
            scale,
            addressing,
        } => {
            let chain = env.textures.colour(path);
            let texel = chain.map_or(DVec3::ZERO, |chain| {
                sample_mipmapped(
                    chain,
                    point.uv,
                    *addressing,
                    point.footprint.as_ref(),
                    env.pick,
                )
            });
            trace.texel(|| {
                let (lod, level) = reported_lod(chain, point.footprint.as_ref());
                TexelSample {
                    coefficient: name,
                    file: path.display().to_string(),
                    uv: point.uv.to_array(),
                    lod,
                    level,
                    value: rgb(texel),
                }
            });
            DVec3::from(*scale) * texel
        }
    }
}

/// docs/language.md's "Real assets" normal from a map: the tangent-space normal `m` (a normal map's texel
/// 2 · rgb − 1, or a height map's tilt) in the frame of the interpolated tangent,
/// bitangent and normal, none of them normalized first (MikkTSpace's per-pixel rule);
/// [`direction`] normalizes the sum where it is used.
pub fn mapped_normal(m: DVec3, tangent: DVec3, bitangent: DVec3, normal: DVec3) -> DVec3 {
    m.x * tangent + m.y * bitangent + m.z * normal
}

/// n at `point`, and the power form it is raised with: the material's shininess, or
/// (docs/language.md, "Real assets", MTL's `map_Ns`) that times its shininess map's channel, read linearly,
/// raised exactly where the form is repeated squaring (which needs n when the code is
/// generated).
fn exponent(
    material: &Material,
    power: PowerForm,
    (point, env): (&SurfacePoint, &Environment<'_>),
    trace: &mut impl Trace,
) -> (f64, PowerForm) {
    let Some(map) = &material.shininess_map else {
        return (material.shininess, power);
    };
    let chain = env
        .textures
        .get(&map.map.path, phongc_scene::Encoding::Linear);
    let number = chain.map_or(0.0, |chain| {
        sample_channel(
            chain,
            point.uv,
            map.map.addressing,
            point.footprint.as_ref(),
            env.exponent_pick,
            map.channel,
        )
    });
    trace.texel(|| {
        let (lod, level) = reported_lod(chain, point.footprint.as_ref());
        TexelSample {
            coefficient: "n",
            file: map.map.path.display().to_string(),
            uv: point.uv.to_array(),
            lod,
            level,
            value: [number; 3],
        }
    });
    let power = match power {
        PowerForm::Squaring => PowerForm::Exact,
        other => other,
    };
    (material.shininess * number, power)
}

/// The attenuation of a point light `distance` away.
fn attenuation(coefficients: [f64; 3], distance: f64) -> f64 {
    let [c, l, q] = coefficients;
    let denominator = c + l * distance + q * distance * distance;
    if (0.0..=LARGEST_USABLE).contains(&denominator) {
        1.0 / denominator.max(SMALLEST_DENOMINATOR)
    } else {
        0.0
    }
}

/// A range's window at `distance`: clamp(1 − (d/R)⁴, 0, 1)², 0 from R on.
fn window(distance: f64, range: f64) -> f64 {
    let x = distance / range;
    let inside = 1.0 - x * x * x * x;
    if inside > 0.0 { inside * inside } else { 0.0 }
}

/// spot_l of a spot light's cone for the direction `l` towards the light (zero where
/// there is none: at the light's own position).
fn spot_factor(spot: &Spot, l: DVec3) -> f64 {
    let cosine = -l.dot(direction(DVec3::from(spot.direction)));
    if cosine < spot.cutoff_degrees.to_radians().cos() {
        0.0
    } else if spot.exponent == 0.0 {
        1.0
    } else {
        cosine.max(0.0).powf(spot.exponent)
    }
}

/// spec_l for one light, given N·L (already clamped) and the specular cosine x:
/// xⁿ exactly, x to the nearest integer power (`squaring`), or Schlick's
/// x / (n − n·x + x).
fn highlight(n_dot_l: f64, cosine: f64, shininess: f64, power: PowerForm) -> f64 {
    if n_dot_l <= 0.0 {
        0.0
    } else if shininess == 0.0 {
        1.0
    } else if cosine > 0.0 {
        match power {
            PowerForm::Exact => cosine.powf(shininess),
            PowerForm::Squaring => cosine.powi(shininess.round_ties_even().max(1.0) as i32),
            PowerForm::Schlick => cosine / (shininess - shininess * cosine + cosine),
        }
    } else {
        0.0
    }
}

/// [`shade`] with `object`'s material, model, specular form and power form.
pub fn shade_object(object: &Object, env: &Environment<'_>, point: &SurfacePoint) -> DVec3 {
    shade(
        &object.material,
        object.model,
        object.specular,
        object.power,
        env,
        point,
    )
}

/// The lit colour I at a surface point, clamped to [0, 1] per channel.
pub fn shade(
    material: &Material,
    model: Model,
    specular: SpecularForm,
    power: PowerForm,
    env: &Environment<'_>,
    point: &SurfacePoint,
) -> DVec3 {
    let [primary, secondary] = sums(material, model, specular, power, env, point);
    output(primary + secondary)
}

/// OpenGL's primary and secondary colours at a surface point (GL_SEPARATE_SPECULAR_COLOR):
/// I without the specular sum, and the specular sum, each clamped to [0, 1].
pub fn shade_parts(
    material: &Material,
    model: Model,
    specular: SpecularForm,
    power: PowerForm,
    env: &Environment<'_>,
    point: &SurfacePoint,
) -> [DVec3; 2] {
    sums(material, model, specular, power, env, point).map(output)
}

/// I's two sums, unclamped: everything but the specular terms, and the specular terms.
fn sums(
    material: &Material,
    model: Model,
    specular: SpecularForm,
    power: PowerForm,
    env: &Environment<'_>,
    point: &SurfacePoint,
) -> [DVec3; 2] {
    sums_traced(material, (model, specular, power), env, point, &mut NoTrace)
}

/// What [`sums_traced`] reports of its evaluation: nothing for a render, every term for
/// [`explain`]. The closures are called only by a trace that keeps what they give.
trait Trace {
    fn coefficients(&mut self, terms: impl FnOnce() -> Coefficients);
    fn light(&mut self, term: impl FnOnce() -> LightTerm);
    fn texel(&mut self, sample: impl FnOnce() -> TexelSample);
}

struct NoTrace;

impl Trace for NoTrace {
    fn coefficients(&mut self, _: impl FnOnce() -> Coefficients) {}
    fn light(&mut self, _: impl FnOnce() -> LightTerm) {}
    fn texel(&mut self, _: impl FnOnce() -> TexelSample) {}
}

#[derive(Default)]
struct Recorder {
    coefficients: Option<Coefficients>,
    lights: Vec<LightTerm>,
    texels: Vec<TexelSample>,
}

impl Trace for Recorder {
    fn coefficients(&mut self, terms: impl FnOnce() -> Coefficients) {
        self.coefficients = Some(terms());
    }
    fn light(&mut self, term: impl FnOnce() -> LightTerm) {
        self.lights.push(term());
    }
    fn texel(&mut self, sample: impl FnOnce() -> TexelSample) {
        self.texels.push(sample());
    }
}

/// A texture a coefficient was sampled from, at a point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TexelSample {
    /// Which coefficient: `ke`, `ka`, `kd` or `ks`; `n` for a shininess map.
    pub coefficient: &'static str,
    /// The file, as the program resolved it.
    pub file: String,
    /// The texture coordinates.
    pub uv: [f64; 2],
    /// The level of detail λ the reference samples at (the middle of what the pixel's
    /// quad allows; 0 in a vertex stage): trilinear between the levels on either side,
    /// level 0 alone where λ ≤ 0 (the texture magnified).
    pub lod: f64,
    /// The level sampled: λ clamped to the texture's levels (see
    /// [`crate::sampling::reported_lod`]).
    pub level: f64,
    /// The filtered texel, linear (before the coefficient's scale); a shininess map's
    /// channel, the number n is multiplied by, in all three.
    pub value: [f64; 3],
}

fn rgb(v: DVec3) -> [f64; 3] {
    v.to_array()
}

/// [`sums`], each term reported to `trace` as it is added.
fn sums_traced(
    material: &Material,
    (model, specular, power): (Model, SpecularForm, PowerForm),
    env: &Environment<'_>,
    point: &SurfacePoint,
    trace: &mut impl Trace,
) -> [DVec3; 2] {
    let ke = coefficient((&material.emissive, "ke"), point, env, trace);
    let kd = coefficient((&material.diffuse, "kd"), point, env, trace);
    if model == Model::Unlit {
        trace.coefficients(|| Coefficients {
            ke: rgb(ke),
            kd: rgb(kd),
            ..Coefficients::default()
        });
        return [ke + kd, DVec3::ZERO];
    }
    let ka = coefficient((&material.ambient, "ka"), point, env, trace);
    let ks = coefficient((&material.specular, "ks"), point, env, trace);
    let (shininess, power) = exponent(material, power, (point, env), trace);
    let n = direction(point.normal);
    let v = direction(match env.viewer {
        Viewer::Local => env.eye - point.position,
        Viewer::Infinite => env.view_vector,
    });
    let mut total = ke + ka * env.ambient;
    trace.coefficients(|| Coefficients {
        ke: rgb(ke),
        ka: rgb(ka),
        kd: rgb(kd),
        ks: rgb(ks),
        shininess,
        n: rgb(n),
        v: rgb(v),
        scene_ambient: rgb(ka * env.ambient),
    });
    let mut specular_sum = DVec3::ZERO;
    for (index, light) in env.lights.iter().enumerate() {
        let skipped = |why: Skipped| LightTerm {
            light: index,
            skipped: Some(why),
            ..LightTerm::default()
        };
        let (l, attenuated, parts) = match light.source {
            LightSource::Directional { direction: d } => {
                (direction(-DVec3::from(d)), 1.0, (None, 1.0, 1.0, 1.0))
            }
            LightSource::Point {
                position,
                attenuation: coefficients,
                spot,
            } => {
                let to_light = DVec3::from(position) - point.position;
                let distance = to_light.length();
                // From its range on a windowed light adds exactly nothing: skipped.
                let windowed = light.range.map_or(1.0, |range| window(distance, range));
                if windowed == 0.0 {
                    trace.light(|| skipped(Skipped::PastItsRange));
                    continue;
                }
                let l = direction(to_light);
                if l == DVec3::ZERO {
                    // At the light itself (or too far for a direction): no direction, so
                    // nothing from this light, its own ambient included.
                    trace.light(|| skipped(Skipped::NoDirection));
                    continue;
                }
                let cone = spot.map_or(1.0, |spot| spot_factor(&spot, l));
                let falloff = attenuation(coefficients, distance);
                (
                    l,
                    falloff * windowed * cone,
                    (Some(distance), falloff, windowed, cone),
                )
            }
        };
        let raw_n_dot_l = n.dot(l);
        let n_dot_l = raw_n_dot_l.clamp(0.0, 1.0);
        let cosine = match specular {
            SpecularForm::Reflect => (2.0 * raw_n_dot_l * n - l).dot(v),
            SpecularForm::Halfway => n.dot(direction(l + v)),
        }
        .clamp(0.0, 1.0);
        let spec = highlight(n_dot_l, cosine, shininess, power);
        let colors = light.colors;
        let lit = attenuated
            * (ka * DVec3::from(colors.ambient) + kd * DVec3::from(colors.diffuse) * n_dot_l);
        let highlit = attenuated * ks * DVec3::from(colors.specular) * spec;
        total += lit;
        specular_sum += highlit;
        trace.light(|| {
            let (distance, falloff, windowed, cone) = parts;
            LightTerm {
                light: index,
                skipped: None,
                l: rgb(l),
                distance,
                attenuation: falloff,
                window: windowed,
                cone,
                n_dot_l,
                cosine,
                highlight: spec,
                ambient: rgb(attenuated * ka * DVec3::from(colors.ambient)),
                diffuse: rgb(attenuated * kd * DVec3::from(colors.diffuse) * n_dot_l),
                specular: rgb(highlit),
                added: rgb(lit),
            }
        });
    }
    [total, specular_sum]
}

/// The equation's inputs at a point, as [`explain`] reports them.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Coefficients {
    /// ke, sampled where it is a texture.
    pub ke: [f64; 3],
    /// ka.
    pub ka: [f64; 3],
    /// kd.
    pub kd: [f64; 3],
    /// ks.
    pub ks: [f64; 3],
    /// n (times a shininess map's texel where there is one).
    pub shininess: f64,
    /// N: the normal at unit length (zero where it has no direction).
    pub n: [f64; 3],
    /// V, towards the eye (or the camera's direction for an infinite viewer).
    pub v: [f64; 3],
    /// ka · the scene's ambient colour.
    pub scene_ambient: [f64; 3],
}

/// Why a light adds nothing at a point without being evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Skipped {
    /// The point is at or past the light's range: its window is 0.
    PastItsRange,
    /// The point is where the light is: L has no direction.
    NoDirection,
}

/// One light's part of the equation at a point (docs/language.md, "Why is this pixel
/// this colour?").
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct LightTerm {
    /// The light's index in the scene.
    pub light: usize,
    /// Why it was not evaluated, where it was not (every other field is then zero).
    pub skipped: Option<Skipped>,
    /// L, towards the light.
    pub l: [f64; 3],
    /// The distance to a point or spot light.
    pub distance: Option<f64>,
    /// 1 / (c + l·d + q·d²) (1 for a directional light).
    pub attenuation: f64,
    /// The range's window (1 without a range).
    pub window: f64,
    /// The spot cone's factor (1 without a cone).
    pub cone: f64,
    /// N·L, clamped to [0, 1].
    pub n_dot_l: f64,
    /// R·V or N·H, clamped to [0, 1].
    pub cosine: f64,
    /// spec_l: the cosine raised to n in the object's power form.
    pub highlight: f64,
    /// attenuation · window · cone · ka · ambient_l.
    pub ambient: [f64; 3],
    /// attenuation · window · cone · kd · diffuse_l · N·L.
    pub diffuse: [f64; 3],
    /// attenuation · window · cone · ks · specular_l · spec_l: what the specular sum gains.
    pub specular: [f64; 3],
    /// What the first sum gains: the ambient and diffuse terms, as the equation adds them
    /// (its rounding, not the two above summed).
    pub added: [f64; 3],
}

/// The equation evaluated at a point, every term as it was added: the reference's own
/// evaluation ([`shade`] runs the same code), so the terms sum to its colour exactly.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Evaluation {
    /// The coefficients, N and V.
    pub coefficients: Coefficients,
    /// Each light's terms, in scene order.
    pub lights: Vec<LightTerm>,
    /// Each texture sampled for a coefficient.
    pub texels: Vec<TexelSample>,
    /// ke + ka · ambient + each light's `added`, in that order, unclamped (unlit: ke + kd).
    pub primary: [f64; 3],
    /// Each light's `specular`, summed in order, unclamped.
    pub specular_sum: [f64; 3],
    /// I: the two sums added, clamped to [0, 1] per channel.
    pub color: [f64; 3],
    /// What a vertex stage passes on (docs/language.md, "The lighting equation"): with a
    /// separate specular colour each sum clamped apart, else I and zero.
    pub parts: [[f64; 3]; 2],
}

/// The evaluation [`shade`] makes at `point` (and [`shade_parts`], whose parts are
/// `parts` with `separate_specular`), term by term.
pub fn explain(
    material: &Material,
    (model, specular, power): (Model, SpecularForm, PowerForm),
    separate_specular: bool,
    env: &Environment<'_>,
    point: &SurfacePoint,
) -> Evaluation {
    let mut recorder = Recorder::default();
    let [primary, specular_sum] = sums_traced(
        material,
        (model, specular, power),
        env,
        point,
        &mut recorder,
    );
    let color = output(primary + specular_sum);
    let parts = if separate_specular {
        [output(primary), output(specular_sum)]
    } else {
        [color, DVec3::ZERO]
    };
    Evaluation {
        coefficients: recorder.coefficients.unwrap_or_default(),
        lights: recorder.lights,
        texels: recorder.texels,
        primary: rgb(primary),
        specular_sum: rgb(specular_sum),
        color: rgb(color),
        parts: parts.map(rgb),
    }
}

/// I clamped to [0, 1] per channel, NaN to 0.
fn output(total: DVec3) -> DVec3 {
    DVec3::from_array(
        total
            .to_array()
            .map(|c| if c > 0.0 { c.min(1.0) } else { 0.0 }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn white(shininess: f64) -> Material {
        Material {
            name: "w".into(),
            builtin: false,
            emissive: phongc_check::Coefficient::Constant([0.0; 3]),
            ambient: Coefficient::Constant([0.1; 3]),
            diffuse: Coefficient::Constant([0.5; 3]),
            specular: phongc_check::Coefficient::Constant([0.5; 3]),
            shininess,
            alpha: 1.0,
            normal_map: None,
            shininess_map: None,
            bump_map: None,
            alpha_map: None,
            alpha_cutoff: None,
        }
    }

    fn env(lights: &[Light]) -> Environment<'_> {
        Environment {
            ambient: DVec3::ONE,
            lights,
            viewer: Viewer::Local,
            eye: DVec3::new(0.0, 0.0, 5.0),
            view_vector: DVec3::Z,
            textures: &NO_TEXTURES,
            pick: crate::sampling::Pick::Middle,
            exponent_pick: crate::sampling::Pick::Middle,
        }
    }

    static NO_TEXTURES: std::sync::LazyLock<Textures> = std::sync::LazyLock::new(Textures::default);

    fn overhead() -> Vec<Light> {
        vec![Light {
            name: "l".into(),
            colors: phongc_check::LightColors::single([1.0; 3]),
            range: None,
            source: LightSource::Directional {
                direction: [0.0, 0.0, -1.0],
            },
        }]
    }

    #[test]
    fn head_on_light_gives_ambient_plus_diffuse_plus_full_highlight() {
        let lights = overhead();
        let p = SurfacePoint {
            normal: DVec3::Z,
            ..Default::default()
        };
        let material = Material {
            specular: phongc_check::Coefficient::Constant([0.25; 3]),
            ..white(10.0)
        };
        let c = shade(
            &material,
            Model::Phong,
            SpecularForm::Reflect,
            PowerForm::Exact,
            &env(&lights),
            &p,
        );
        assert!(
            (c - DVec3::splat(0.1 + 0.5 + 0.25)).abs().max_element() < 1e-12,
            "{c:?}"
        );
    }

    #[test]
    fn degenerate_inputs_give_the_defined_results() {
        let lights = overhead();
        let e = env(&lights);
        for normal in [
            DVec3::ZERO,
            DVec3::splat(f64::NAN),
            // One NaN component: the largest magnitude, 1, would pass the range test.
            DVec3::new(f64::NAN, 0.0, 1.0),
            DVec3::new(1e-40, 0.0, 0.0),
            DVec3::splat(f64::INFINITY),
            // |N|² outside f32's normal range.
            DVec3::new(0.0, 0.0, 1e-30),
            DVec3::new(0.0, 0.0, 1e30),
        ] {
            let p = SurfacePoint {
                normal,
                ..Default::default()
            };
            let c = shade(
                &white(10.0),
                Model::Phong,
                SpecularForm::Halfway,
                PowerForm::Exact,
                &e,
                &p,
            );
            assert_eq!(c, DVec3::splat(0.1), "normal {normal:?}: ambient only");
        }
        // Large and small normals whose squared length is in f32's range are usable.
        for normal in [DVec3::new(0.0, 0.0, 1e18), DVec3::new(0.0, 0.0, 1e-18)] {
            let p = SurfacePoint {
                normal,
                ..Default::default()
            };
            let c = shade(
                &white(10.0),
                Model::Phong,
                SpecularForm::Reflect,
                PowerForm::Exact,
                &e,
                &p,
            );
            assert!(
                (c - DVec3::splat(1.0)).abs().max_element() < 1e-12,
                "{normal:?}: {c:?}"
            );
        }
        // n = 0: the highlight is 1 wherever N·L > 0, even where the cosine is 0.
        for power in [PowerForm::Exact, PowerForm::Squaring, PowerForm::Schlick] {
            assert_eq!(highlight(0.3, 0.0, 0.0, power), 1.0);
            assert_eq!(highlight(0.0, 1.0, 0.0, power), 0.0);
            // Every form is exact at x = 1 and 0 at x = 0.
            assert_eq!(highlight(0.5, 1.0, 10.0, power), 1.0);
            assert_eq!(highlight(0.5, 0.0, 10.0, power), 0.0);
        }
        // Squaring takes the nearest integer exponent; Schlick's is x / (n − n·x + x).
        assert_eq!(
            highlight(1.0, 0.5, 10.2, PowerForm::Squaring),
            0.5f64.powi(10)
        );
        assert_eq!(highlight(1.0, 0.5, 10.0, PowerForm::Schlick), 0.5 / 5.5);
        // L = −V: H is undefined, so the highlight vanishes (n > 0).
        assert_eq!(direction(DVec3::X + -DVec3::X), DVec3::ZERO);
        assert_eq!(attenuation([0.0, 0.0, 1.0], 0.0), 65536.0);
        assert_eq!(attenuation([1.0, 0.0, 1.0], f64::INFINITY), 0.0);
        // The window: 1 at the light, (1 − 1/16)² at half the range, 0 from it on.
        assert_eq!(window(0.0, 2.0), 1.0);
        assert_eq!(window(1.0, 2.0), (15.0f64 / 16.0).powi(2));
        assert_eq!(window(2.0, 2.0), 0.0);
        assert_eq!(window(3.0, 2.0), 0.0);
        assert_eq!(window(f64::INFINITY, 2.0), 0.0);
    }

    /// A spot light 2 above the origin, pointing down, with `cutoff` and `exponent`.
    fn spot_above(
        cutoff_degrees: f64,
        exponent: f64,
        colors: phongc_check::LightColors,
    ) -> Vec<Light> {
        vec![Light {
            name: "spot".into(),
            colors,
            source: LightSource::Point {
                position: [0.0, 0.0, 2.0],
                attenuation: [1.0, 0.0, 0.0],
                spot: Some(Spot {
                    direction: [0.0, 0.0, -3.0],
                    cutoff_degrees,
                    exponent,
                }),
            },
            range: None,
        }]
    }

    fn matte_at(lights: &[Light], position: DVec3) -> DVec3 {
        let material = Material {
            ambient: Coefficient::Constant([0.0; 3]),
            specular: phongc_check::Coefficient::Constant([0.0; 3]),
            ..white(10.0)
        };
        let p = SurfacePoint {
            position,
            normal: DVec3::Z,
            ..Default::default()
        };
        shade(
            &material,
            Model::Phong,
            SpecularForm::Reflect,
            PowerForm::Exact,
            &env(lights),
            &p,
        )
    }

    #[test]
    fn a_spot_light_lights_its_cone_with_the_exponent_and_nothing_outside() {
        let white = phongc_check::LightColors::single([1.0; 3]);
        // On the axis: −L·D = 1, so the factor is 1 for any exponent.
        let lights = spot_above(30.0, 128.0, white);
        assert!(
            (matte_at(&lights, DVec3::ZERO) - DVec3::splat(0.5))
                .abs()
                .max_element()
                < 1e-12
        );
        // 20° off the axis, inside a 30° cone: kd · N·L · cos(20°)^e.
        let off = DVec3::new(2.0 * 20f64.to_radians().tan(), 0.0, 0.0);
        let cos20 = 20f64.to_radians().cos();
        let lights = spot_above(30.0, 4.0, white);
        let expected = 0.5 * cos20 * cos20.powi(4);
        assert!((matte_at(&lights, off).x - expected).abs() < 1e-12);
        // Outside the cone: nothing.
        let lights = spot_above(15.0, 0.0, white);
        assert_eq!(matte_at(&lights, off), DVec3::ZERO);
        // Exponent 0: the whole light inside the cone.
        let lights = spot_above(30.0, 0.0, white);
        assert!((matte_at(&lights, off).x - 0.5 * cos20).abs() < 1e-12);
        // A light at the point it lights: L is zero, so −L·D = 0, outside any cone
        // narrower than 90°, and no N·L either way.
        let lights = spot_above(90.0, 0.0, white);
        assert_eq!(matte_at(&lights, DVec3::new(0.0, 0.0, 2.0)), DVec3::ZERO);
    }

    #[test]
    fn separate_light_colours_weight_each_term_and_ambient_is_attenuated() {
        let colors = phongc_check::LightColors {
            ambient: [0.5, 0.0, 0.0],
            diffuse: [0.0, 1.0, 0.0],
            specular: [0.0, 0.0, 1.0],
        };
        let lights = vec![Light {
            name: "l".into(),
            colors,
            source: LightSource::Point {
                position: [0.0, 0.0, 1.0],
                attenuation: [2.0, 0.0, 0.0],
                spot: None,
            },
            range: None,
        }];
        let p = SurfacePoint {
            normal: DVec3::Z,
            ..Default::default()
        };
        let material = Material {
            specular: phongc_check::Coefficient::Constant([0.25; 3]),
            ..white(10.0)
        };
        let c = shade(
            &material,
            Model::Phong,
            SpecularForm::Reflect,
            PowerForm::Exact,
            &env(&lights),
            &p,
        );
        // Beyond what the scene's ambient gives (the same shading without the light), and
        // halved by the attenuation: ka · ambient_l in red, kd · diffuse_l in green, and
        // ks · specular_l (head on: the full highlight) in blue.
        let base = shade(
            &material,
            Model::Phong,
            SpecularForm::Reflect,
            PowerForm::Exact,
            &env(&[]),
            &p,
        );
        let light = c - base;
        assert!(
            (light - DVec3::new(0.1 * 0.5, 0.5, 0.25) / 2.0)
                .abs()
                .max_element()
                < 1e-12,
            "{light:?}"
        );
    }
}
