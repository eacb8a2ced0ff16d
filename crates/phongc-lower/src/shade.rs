//! `fn shade(…) -> vec3<f32>`: the equation of docs/language.md for the terms the plan keeps.

use crate::builder::FunctionBuilder;
use crate::module::ModuleContext;
use crate::terms::Extent;
use naga::{BinaryOperator as Op, Expression, Function, Handle, MathFunction as M, Span};
use phongc_plan::{
    ArgumentRef, BackSources, Channel, Evaluation, ExponentSource, LightColorRefs, LightEvaluation,
    MemberRef, PowerForm, ShadeInput, Source, SpecularEvaluation, SpecularForm, SpotCone,
    TextureRead, View,
};

type Expr = Handle<Expression>;

mod dynamic;

struct Shade<'a> {
    cx: &'a mut ModuleContext,
    f: FunctionBuilder,
    /// `shade`'s arguments, by [`ArgumentRef`].
    arguments: Vec<Expr>,
    /// For a two-sided shader, whether the face is a front face (its last parameter).
    facing: Option<Expr>,
    /// The back faces' own terms, where their material is not the front's.
    back: Option<BackSources>,
    /// Each texture read sampled so far, RGB or (where its alpha is wanted: a shininess
    /// map's `alpha` channel) RGBA: ka and kd of one file sample it once.
    texels: Vec<(TextureRead, bool, Expr)>,
    /// Which mip level textures are read at: the fragment's own, or level 0 per vertex.
    level: crate::terms::Level,
    /// Which coefficients it reads.
    factor: Factor,
}

/// Which coefficients a `shade` function reads: every one (the whole colour), or in a
/// per-vertex shader those of one part of it, the part's texture being applied per
/// fragment (`phongc_plan::ModulatedPart`).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Factor {
    /// Every coefficient as it is.
    Any,
    /// Those that are not a texture times a colour: the plain part.
    Plain,
    /// Those that are this texture read times a colour, as the colour alone.
    Texture(TextureRead),
}

impl Shade<'_> {
    /// The value of a coefficient; `name` names its constant.
    fn coefficient(&mut self, c: Source, name: &str) -> Expr {
        match c {
            Source::Constant(v) => {
                let constant = self.cx.vec3_constant(name, v);
                self.f.constant(constant)
            }
            Source::Uniform(member) => self.load(member),
            Source::VertexColor(color, scale) => {
                let color = self.argument(color);
                self.scaled(color, scale, name)
            }
            Source::Texture(read, scale) => {
                let texel = self.texel(read, name);
                self.scaled(texel, scale, name)
            }
        }
    }

    /// The normal a tangent-space normal map gives: its texel's 2 · rgb − 1 in the frame
    /// of the interpolated tangent, bitangent and `normal` (MikkTSpace's per-pixel rule:
    /// none normalized before the sum), not yet normalized.
    fn mapped_normal(&mut self, map: phongc_plan::NormalMapRead, normal: Expr) -> Expr {
        let m = match map.height {
            None => {
                let texel = self.texel(map.read, "NORMAL_MAP");
                let two = self.f.float(2.0);
                let one = self.f.float(1.0);
                let one = self.f.splat3(one);
                let scaled = self.f.mul(texel, two);
                self.f.sub(scaled, one)
            }
            Some(height) => self.height_slope(map.read, height),
        };
        let m = self.f.name(m, "tangent_space_normal");
        let (tangent, bitangent) = (self.argument(map.tangent), self.argument(map.bitangent));
        let along = |s: &mut Self, axis: u32, v: Expr| {
            let c = s.f.component(m, axis);
            s.f.mul(v, c)
        };
        let x = along(self, 0, tangent);
        let y = along(self, 1, bitangent);
        let z = along(self, 2, normal);
        let sum = self.f.add(x, y);
        let sum = self.f.add(sum, z);
        self.f.name(sum, "mapped_normal")
    }

    /// A height map's tangent-space normal (−s · ∂h/∂x, −s · ∂h/∂y, 1): the slopes per
    /// texel of level 0 by central differences of the height's channel, y up the image
    /// (the bitangent's way; v runs down).
    fn height_slope(
        &mut self,
        read: phongc_plan::TextureRead,
        height: phongc_plan::Height,
    ) -> Expr {
        let (scale, channel) = (height.scale, height.channel);
        let t = self.cx.types;
        let texture = self.cx.binding(read.texture);
        let sampler = self.cx.binding(read.sampler);
        let uv = self.argument(read.uv);
        let image = self.f.global(texture);
        let zero = self.f.append(Expression::Literal(naga::Literal::I32(0)));
        let size = self.f.append(Expression::ImageQuery {
            image,
            query: naga::ImageQuery::Size { level: Some(zero) },
        });
        let size = self.f.append(Expression::As {
            expr: size,
            kind: naga::ScalarKind::Float,
            convert: Some(4),
        });
        let one = self.f.float(1.0);
        let ones = self.f.splat2(one);
        let texel = self.f.div(ones, size);
        let texel = self.f.name(texel, "height_texel");
        let (dx, dy) = (self.f.component(texel, 0), self.f.component(texel, 1));
        let zero = self.f.float(0.0);
        let step_x = self.f.compose(t.vec2, vec![dx, zero]);
        let step_y = self.f.compose(t.vec2, vec![zero, dy]);
        let level = self.level;
        let rgba = channel == Channel::Alpha;
        let height = |s: &mut Self, at: Expr| {
            let texel = crate::terms::sample_texel(&mut s.f, texture, sampler, at, level, rgba);
            crate::terms::channel_of(&mut s.f, t.vec3, texel, rgba, channel)
        };
        let (right, left) = (self.f.add(uv, step_x), self.f.sub(uv, step_x));
        let (down, up) = (self.f.add(uv, step_y), self.f.sub(uv, step_y));
        let [hr, hl, hd, hu] = [right, left, down, up].map(|at| height(self, at));
        let half = self.f.float(-0.5 * scale);
        let dx = self.f.sub(hr, hl);
        let dy = self.f.sub(hu, hd);
        let x = self.f.mul(dx, half);
        let y = self.f.mul(dy, half);
        let one = self.f.float(1.0);
        self.f.compose(t.vec3, vec![x, y, one])
    }

    /// Samples each face's shininess map, so that every light reads the same texel and
    /// no sample is taken inside a light loop (implicit derivatives need uniform control
    /// flow).
    fn shininess_texels(&mut self, lit: &phongc_plan::LitEvaluation) {
        let back = self.back.and_then(|b| b.specular);
        for specular in lit.specular.into_iter().chain(back) {
            if let ExponentSource::Texture(read, _, channel) = specular.exponent {
                self.texel_with(read, channel);
            }
        }
    }

    /// The number a shininess map holds: its texel's `channel`.
    fn scalar_texel(&mut self, read: TextureRead, channel: Channel) -> Expr {
        let texel = self.texel_with(read, channel);
        let rgba = channel == Channel::Alpha;
        crate::terms::channel_of(&mut self.f, self.cx.types.vec3, texel, rgba, channel)
    }

    /// The texel of `read` that holds `channel`: RGB, or RGBA where the channel is the
    /// alpha.
    fn texel_with(&mut self, read: TextureRead, channel: Channel) -> Expr {
        self.sampled(read, "SHININESS", channel == Channel::Alpha)
    }

    /// The RGB `read` samples, sampled once per shader.
    fn texel(&mut self, read: TextureRead, name: &str) -> Expr {
        self.sampled(read, name, false)
    }

    /// What `read` samples, RGB or RGBA, sampled once per shader.
    fn sampled(&mut self, read: TextureRead, name: &str, rgba: bool) -> Expr {
        let cached = self
            .texels
            .iter()
            .find(|&&(r, a, _)| r == read && a == rgba);
        if let Some(&(_, _, texel)) = cached {
            return texel;
        }
        let texture = self.cx.binding(read.texture);
        let sampler = self.cx.binding(read.sampler);
        let uv = self.argument(read.uv);
        let texel = crate::terms::sample_texel(&mut self.f, texture, sampler, uv, self.level, rgba);
        let texel = self.f.name(texel, &format!("{name}_texel"));
        self.texels.push((read, rgba, texel));
        texel
    }

    /// A term of both sides: the front's value on front faces and the back material's on
    /// back faces (zero on a side without it). A one-sided shader, or a two-sided one with
    /// one material, takes the front's as it is.
    fn sided(&mut self, front: Option<Source>, back: Option<Source>, name: &str) -> Option<Expr> {
        let (front, back) = (self.kept(front), self.kept(back));
        let (Some(facing), Some(_)) = (self.facing, self.back) else {
            return front.map(|(c, suffix)| self.coefficient(c, &format!("{name}{suffix}")));
        };
        if front.is_none() && back.is_none() {
            return None;
        }
        let value = |c: Option<(Source, &str)>, name: &str, s: &mut Self| match c {
            Some((c, suffix)) => s.coefficient(c, &format!("{name}{suffix}")),
            None => {
                let zero = s.f.float(0.0);
                s.f.splat3(zero)
            }
        };
        let front = value(front, name, self);
        let back = value(back, &format!("BACK_{name}"), self);
        Some(self.f.select(facing, front, back))
    }

    /// A coefficient as this function reads it, with the suffix of its constant's name: a
    /// modulated part's texture times a colour is the colour alone (`_SCALE`), and a
    /// coefficient of another part is absent.
    fn kept(&self, c: Option<Source>) -> Option<(Source, &'static str)> {
        match (self.factor, c?) {
            (Factor::Any, c) => Some((c, "")),
            (Factor::Plain, Source::Texture(..)) => None,
            (Factor::Plain, c) => Some((c, "")),
            (Factor::Texture(texture), Source::Texture(read, scale)) if read == texture => {
                Some((Source::Constant(scale), "_SCALE"))
            }
            (Factor::Texture(_), _) => None,
        }
    }

    fn argument(&self, argument: ArgumentRef) -> Expr {
        self.arguments[argument.index()]
    }

    /// `value * scale`, with the scale a named constant; `value` itself for a unit scale.
    fn scaled(&mut self, value: Expr, scale: [f32; 3], name: &str) -> Expr {
        if scale == [1.0; 3] {
            return value;
        }
        let constant = self.cx.vec3_constant(&format!("{name}_SCALE"), scale);
        let scale = self.f.constant(constant);
        self.f.mul(value, scale)
    }

    fn load(&mut self, member: MemberRef) -> Expr {
        crate::entry::load(self.cx, &mut self.f, member)
    }

    fn normalize(&mut self, v: Expr, extent: Extent) -> Expr {
        crate::terms::normalize(self.cx, &mut self.f, v, extent)
    }

    fn saturate(&mut self, x: Expr) -> Expr {
        self.f.math1(M::Saturate, x)
    }

    /// The guarded attenuation of point light `index`.
    fn attenuation(&mut self, index: usize, member: MemberRef, distance: (Expr, Expr)) -> Expr {
        let coefficients = self.load(member);
        crate::terms::attenuation(
            self.cx,
            &mut self.f,
            coefficients,
            distance,
            &format!("light{index}"),
        )
    }

    /// max(0, R·V) or max(0, N·H): the cosine the highlight raises to its power.
    fn specular_cosine(
        &mut self,
        prefix: &str,
        form: SpecularForm,
        halfway: Option<MemberRef>,
        Incidence { n, l, v, .. }: Incidence,
    ) -> Expr {
        let cosine = match form {
            SpecularForm::Reflect => {
                let minus_l = self.f.negate(l);
                let r = self.f.math2(M::Reflect, minus_l, n);
                let r = self.f.name(r, &format!("{prefix}_reflected"));
                let r_dot_v = match v {
                    Some(v) => self.f.dot(r, v),
                    // The plan declares V for the reflect form (tests/wiring.rs); were it
                    // absent, it would count as the zero vector, as an unusable V does.
                    None => self.f.float(0.0),
                };
                self.saturate(r_dot_v)
            }
            SpecularForm::Halfway => {
                let h = match (halfway, v) {
                    // Directional light, infinite viewer: H was computed once per frame.
                    (Some(member), _) => self.load(member),
                    (None, Some(v)) => {
                        let l_plus_v = self.f.add(l, v);
                        // L and V are unit or zero: |L + V|² ≤ 4 cannot overflow.
                        self.normalize(l_plus_v, Extent::AtMostTwo)
                    }
                    // No V (see above): H = normalize(L + 0) = L, already unit or zero.
                    (None, None) => l,
                };
                let h = self.f.name(h, &format!("{prefix}_halfway"));
                let n_dot_h = self.f.dot(n, h);
                self.saturate(n_dot_h)
            }
        };
        self.f.name(cosine, &format!("{prefix}_specular_cosine"))
    }

    /// `cosine`^n, zero where N·L <= 0 (`lit` is N·L > 0).
    fn highlight(&mut self, prefix: &str, s: SpecularEvaluation, cosine: Expr, lit: Expr) -> Expr {
        // A map's n, sampled before any light (`shininess_texels`): here it is read again.
        let mapped = match s.exponent {
            ExponentSource::Texture(read, scale, channel) => {
                let number = self.scalar_texel(read, channel);
                let scale = self.f.float(scale);
                Some(self.f.mul(number, scale))
            }
            _ => None,
        };
        let f = &mut self.f;
        let highlight = match s.exponent {
            ExponentSource::Texture(..) => {
                let exponent = mapped.unwrap_or_else(|| f.float(0.0));
                let exponent = f.name(exponent, &format!("{prefix}_shininess"));
                match s.power {
                    PowerForm::Schlick => crate::terms::runtime_schlick(f, exponent, cosine, lit),
                    // The plan raises a map's n exactly.
                    PowerForm::Exact | PowerForm::Squaring => {
                        crate::terms::runtime_highlight(f, exponent, cosine, lit)
                    }
                }
            }
            ExponentSource::Zero => {
                let (one, zero) = (f.float(1.0), f.float(0.0));
                f.select(lit, one, zero)
            }
            ExponentSource::Constant(value) if s.power == PowerForm::Squaring => {
                let power = crate::terms::squaring(f, cosine, value);
                let zero = f.float(0.0);
                f.select(lit, power, zero)
            }
            ExponentSource::Constant(value) if s.power == PowerForm::Schlick => {
                let exponent = f.float(value);
                let power = crate::terms::schlick(f, cosine, exponent);
                let zero = f.float(0.0);
                f.select(lit, power, zero)
            }
            ExponentSource::Constant(value) => {
                let exponent = f.float(value);
                // The cosine is saturated and n > 0, so `pow` is defined even at 0.
                let power = f.math2(M::Pow, cosine, exponent);
                let zero = f.float(0.0);
                f.select(lit, power, zero)
            }
            ExponentSource::Uniform(member) => {
                let exponent = crate::entry::load(self.cx, f, member);
                match s.power {
                    PowerForm::Schlick => crate::terms::runtime_schlick(f, exponent, cosine, lit),
                    // `squaring` needs n at generation time: the checker rejects it here.
                    PowerForm::Exact | PowerForm::Squaring => {
                        crate::terms::runtime_highlight(f, exponent, cosine, lit)
                    }
                }
            }
        };
        f.name(highlight, &format!("{prefix}_highlight"))
    }
}

/// The vectors of one light at the surface point.
#[derive(Clone, Copy)]
struct Incidence {
    n: Expr,
    l: Expr,
    /// V, where the plan reads it.
    v: Option<Expr>,
}

/// What every light's term reads at the surface point.
struct Surface {
    n: Expr,
    /// ka, for the lights' own ambient colours.
    ka: Option<Expr>,
    kd: Option<Expr>,
    /// ks, the specular term and V (where it is read).
    specular: Option<(Expr, SpecularEvaluation, Option<Expr>)>,
    /// A two-sided shader's facing and back specular term, where its exponent is not the
    /// front's: the highlight is then computed for each side and chosen by the face.
    back_specular: Option<(Expr, SpecularEvaluation)>,
}

impl Shade<'_> {
    /// ke, ka · ambient and the unlit colour, where the plan keeps them; returns ka.
    fn constant_terms(&mut self, e: &Evaluation, total: &mut Option<Expr>) -> Option<Expr> {
        let back = self.back;
        let ke = self.sided(e.emissive, back.and_then(|b| b.emissive), "EMISSIVE");
        if let Some(ke) = ke {
            accumulate(&mut self.f, total, ke);
        }
        let back_ambient = back.and_then(|b| b.ambient);
        let mut ka = None;
        if let Some(ambient) = e.ambient.or(back_ambient).map(|a| a.ambient) {
            let k = self.sided(
                e.ambient.map(|a| a.coefficient),
                back_ambient.map(|a| a.coefficient),
                "AMBIENT",
            );
            if let Some(k) = k {
                ka = Some(k);
                let ambient = self.load(ambient);
                let term = self.f.mul(k, ambient);
                let term = self.f.name(term, "ambient_term");
                accumulate(&mut self.f, total, term);
            }
        }
        let unlit = self.sided(e.unlit, back.and_then(|b| b.unlit), "UNLIT_COLOR");
        if let Some(color) = unlit {
            accumulate(&mut self.f, total, color);
        }
        ka
    }

    /// V: towards the eye (local) or the host's view direction (infinite).
    fn view_vector(&mut self, view: View) -> Expr {
        let towards_viewer = match view {
            View::Local { eye, position } => {
                let p = self.argument(position);
                let eye = self.load(eye);
                self.f.sub(eye, p)
            }
            View::Infinite { direction } => {
                // Already a unit vector, computed once per frame by the host.
                let v = self.load(direction);
                return self.f.name(v, "v");
            }
        };
        let v = self.normalize(towards_viewer, Extent::Unbounded);
        self.f.name(v, "v")
    }

    /// Light `i`'s term: its radiance (attenuated for a point light, in the cone for a spot
    /// light) times the diffuse and specular reflectance, and with separate colours the
    /// ambient reflectance of its own ambient colour.
    fn light_term(&mut self, i: usize, light: LightEvaluation, at: &Surface) -> Expr {
        let (l, factor, colors, halfway) = match light {
            LightEvaluation::Dynamic(lights) => return self.dynamic_lights(lights, at),
            // L is the same everywhere: a unit vector computed once per frame.
            LightEvaluation::Directional {
                to_light,
                halfway,
                colors,
            } => (self.load(to_light), None, colors, halfway),
            LightEvaluation::Point {
                position,
                colors,
                attenuation,
                surface,
                spot,
                window,
            } => {
                let p = self.argument(surface);
                let position = self.load(position);
                let to_light = self.f.sub(position, p);
                let to_light = self.f.name(to_light, &format!("light{i}_to_light"));
                let name = format!("light{i}");
                let (l, d, d2, usable) =
                    crate::terms::direction_and_distance(self.cx, &mut self.f, to_light, &name);
                let mut factor = self.attenuation(i, attenuation, (d, d2));
                if let Some(range) = window {
                    let range = self.load(range);
                    let window = crate::terms::window(&mut self.f, d2, range, &name);
                    factor = self.f.mul(factor, window);
                }
                if let Some(cone) = spot {
                    let spot = self.spot(i, l, cone);
                    factor = self.f.mul(factor, spot);
                }
                // The light's own ambient does not vanish with L: at the light itself
                // (L unusable) it must be selected away (see `terms`).
                if let LightColorRefs::Separate {
                    ambient: Some(_), ..
                } = colors
                {
                    let zero = self.f.float(0.0);
                    factor = self.f.select(usable, factor, zero);
                }
                (l, Some(factor), colors, None)
            }
        };
        let l = self.f.name(l, &format!("light{i}_l"));
        let n_dot_l = self.f.dot(at.n, l);
        let n_dot_l = self.saturate(n_dot_l);
        let n_dot_l = self.f.name(n_dot_l, &format!("light{i}_n_dot_l"));
        // kd · N·L before the highlight, in the order the lecture's one-colour term has
        // always been emitted.
        let single_diffuse = match colors {
            LightColorRefs::Single(_) => at.kd.map(|kd| self.f.mul(kd, n_dot_l)),
            LightColorRefs::Separate { .. } => None,
        };
        let highlight = self.highlights(&format!("light{i}"), at, (l, n_dot_l), halfway);
        let term = match colors {
            LightColorRefs::Single(color) => {
                let diffuse = single_diffuse;
                let specular = highlight.map(|(ks, highlight)| self.f.mul(ks, highlight));
                let reflectance = self.sum([diffuse, specular]);
                let mut radiance = self.load(color);
                if let Some(factor) = factor {
                    radiance = self.f.mul(radiance, factor);
                }
                self.f.mul(radiance, reflectance)
            }
            LightColorRefs::Separate {
                ambient,
                diffuse,
                specular,
            } => {
                let ambient = self.reflected(at.ka, ambient, None);
                let diffuse = self.reflected(at.kd, diffuse, Some(n_dot_l));
                let specular = match highlight {
                    Some((ks, highlight)) => self.reflected(Some(ks), specular, Some(highlight)),
                    None => None,
                };
                let reflectance = self.sum([ambient, diffuse, specular]);
                match factor {
                    Some(factor) => self.f.mul(reflectance, factor),
                    None => reflectance,
                }
            }
        };
        self.f.name(term, &format!("light{i}_term"))
    }

    /// ks and the highlight of a light whose unit (or zero) L gives `n_dot_l`, where the
    /// surface has a specular term; `halfway` is a per-frame H.
    fn highlights(
        &mut self,
        prefix: &str,
        at: &Surface,
        (l, n_dot_l): (Expr, Expr),
        halfway: Option<MemberRef>,
    ) -> Option<(Expr, Expr)> {
        let (ks, spec, v) = at.specular?;
        let incidence = Incidence { n: at.n, l, v };
        let cosine = self.specular_cosine(prefix, spec.form, halfway, incidence);
        let zero = self.f.float(0.0);
        let lit = self.f.binary(Op::Greater, n_dot_l, zero);
        let front = self.highlight(prefix, spec, cosine, lit);
        let highlight = match at.back_specular {
            Some((facing, back)) => {
                // Both faces see the same N (already chosen by the facing), L and V:
                // the cosine is computed once, only the power differs.
                let cosine = if back.form == spec.form {
                    cosine
                } else {
                    self.specular_cosine(prefix, back.form, halfway, incidence)
                };
                let back = self.highlight(prefix, back, cosine, lit);
                self.f.select(facing, front, back)
            }
            None => front,
        };
        Some((ks, highlight))
    }

    /// `k · color_l · weight`: a coefficient times a light's colour, weighted by N·L or the
    /// highlight; absent when either the coefficient or the colour is.
    fn reflected(
        &mut self,
        k: Option<Expr>,
        color: Option<MemberRef>,
        weight: Option<Expr>,
    ) -> Option<Expr> {
        let (k, color) = (k?, color?);
        let color = self.load(color);
        let product = self.f.mul(k, color);
        Some(match weight {
            Some(w) => self.f.mul(product, w),
            None => product,
        })
    }

    /// The sum of the terms present; zero when none is (a plan keeps its lights only with
    /// a term to reflect, so this is never emitted for a planned shader).
    fn sum<const N: usize>(&mut self, terms: [Option<Expr>; N]) -> Expr {
        let mut total = None;
        for term in terms.into_iter().flatten() {
            accumulate(&mut self.f, &mut total, term);
        }
        match total {
            Some(total) => total,
            None => {
                let zero = self.f.float(0.0);
                self.f.splat3(zero)
            }
        }
    }

    /// Spot light `i`'s factor in its cone.
    fn spot(&mut self, i: usize, l: Expr, cone: SpotCone) -> Expr {
        let direction = self.load(cone.direction);
        let cos_cutoff = self.load(cone.cos_cutoff);
        let exponent = self.load(cone.exponent);
        let spot = crate::terms::spot(&mut self.f, l, direction, cos_cutoff, exponent);
        self.f.name(spot, &format!("light{i}_spot"))
    }
}

fn accumulate(f: &mut FunctionBuilder, total: &mut Option<Expr>, term: Expr) {
    *total = Some(match *total {
        None => term,
        Some(sum) => f.add(sum, term),
    });
}

/// The type of `shade`'s parameter `input`.
pub(crate) fn parameter_type(cx: &ModuleContext, input: ShadeInput) -> naga::Handle<naga::Type> {
    cx.types.vector(input.varying().format())
}

/// A `shade` function of a module: the terms it sums, and its name.
#[derive(Clone, Copy)]
pub(crate) struct ShadeFunction<'a> {
    /// The terms by kind.
    pub part: Part,
    /// The terms by coefficient.
    pub factor: Factor,
    /// Its name in the generated code.
    pub name: &'a str,
}

impl ShadeFunction<'static> {
    /// The function for `part` of every coefficient, named as the one-part module's.
    pub fn whole(part: Part) -> Self {
        ShadeFunction {
            part,
            factor: Factor::Any,
            name: part.function_name(),
        }
    }
}

/// Which part of the equation a `shade` function sums.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Part {
    /// All of it.
    All,
    /// Everything but the specular sum (GL_SEPARATE_SPECULAR_COLOR's primary colour).
    Primary,
    /// The specular sum alone (its secondary colour).
    Secondary,
}

impl Part {
    fn function_name(self) -> &'static str {
        match self {
            Part::All | Part::Primary => "shade",
            Part::Secondary => "shade_specular",
        }
    }
}

/// `shade` (or `shade_specular`, or a modulated part's function) for `e`, reading
/// textures as its stage can: at the fragment's own level of detail, or level 0 per
/// vertex.
pub(crate) fn build(
    cx: &mut ModuleContext,
    e: &Evaluation,
    function: ShadeFunction<'_>,
) -> Handle<Function> {
    let level = match e.stage {
        phongc_plan::StageWiring::Vertex { .. } => crate::terms::Level::Zero,
        phongc_plan::StageWiring::Fragment { .. } => crate::terms::Level::Implicit,
    };
    build_at(cx, e, function, level)
}

/// [`build`], reading textures at `level` (a compute stage has no derivatives).
pub(crate) fn build_at(
    cx: &mut ModuleContext,
    e: &Evaluation,
    ShadeFunction { part, factor, name }: ShadeFunction<'_>,
    level: crate::terms::Level,
) -> Handle<Function> {
    let t = cx.types;
    let mut f = FunctionBuilder::new(name);
    let arguments = e
        .parameters()
        .into_iter()
        .map(|input| {
            let ty = parameter_type(cx, input);
            f.argument(input.name(), ty, None)
        })
        .collect();
    let facing = e.two_sided.as_ref().map(|_| {
        let boolean = cx.types.boolean(&mut cx.module.types);
        f.argument("front_facing", boolean, None)
    });
    f.set_result(t.vec3, None);
    let back = e.two_sided.as_ref().and_then(|t| t.terms);
    let mut s = Shade {
        cx,
        f,
        arguments,
        facing,
        back,
        texels: Vec::new(),
        level,
        factor,
    };

    let mut total = None;
    let ka = match part {
        Part::All | Part::Primary => s.constant_terms(e, &mut total),
        Part::Secondary => None,
    };
    if let Some(lit) = &e.lit {
        let back_specular = back.and_then(|b| b.specular);
        let spec_of_part = match part {
            Part::Primary => None,
            Part::All | Part::Secondary => lit.specular.or(back_specular),
        };
        // Whether this function sums a specular term: only then does it read n and V.
        let has_specular = spec_of_part.is_some()
            && (s.kept(lit.specular.map(|f| f.coefficient)).is_some()
                || s.kept(back_specular.map(|b| b.coefficient)).is_some());
        if has_specular {
            s.shininess_texels(lit);
        }
        let mut normal = s.argument(lit.normal);
        if let Some(map) = lit.normal_map {
            normal = s.mapped_normal(map, normal);
        }
        let mut n = s.normalize(normal, Extent::Unbounded);
        if let Some(facing) = facing {
            // GL_LIGHT_MODEL_TWO_SIDE: a back face is lit with the normal negated.
            let flipped = s.f.negate(n);
            n = s.f.select(facing, n, flipped);
        }
        let n = s.f.name(n, "n");
        let v = lit
            .specular
            .or(back_specular)
            .filter(|_| has_specular)
            .and_then(|spec| spec.view)
            .map(|view| s.view_vector(view));
        let kd = match part {
            Part::Secondary => None,
            Part::All | Part::Primary => s
                .sided(lit.diffuse, back.and_then(|b| b.diffuse), "DIFFUSE")
                .map(|kd| s.f.name(kd, "kd")),
        };
        let specular = spec_of_part.and_then(|spec| {
            let ks = s.sided(
                lit.specular.map(|f| f.coefficient),
                back_specular.map(|b| b.coefficient),
                "SPECULAR",
            )?;
            Some((s.f.name(ks, "ks"), spec, v))
        });
        let back_specular = match (facing, lit.specular, back_specular) {
            (Some(facing), Some(front), Some(back)) if front.exponent != back.exponent => {
                Some((facing, back))
            }
            _ => None,
        };
        let surface = Surface {
            n,
            ka,
            kd,
            specular,
            back_specular,
        };
        for (i, &light) in lit.lights.iter().enumerate() {
            let term = s.light_term(i, light, &surface);
            accumulate(&mut s.f, &mut total, term);
        }
    }
    let total = match total {
        Some(sum) => sum,
        None => {
            let zero = s.f.float(0.0);
            s.f.splat3(zero)
        }
    };
    let clamped = crate::terms::output(&mut s.f, total);
    let function = s.f.finish_returning(clamped);
    s.cx.module.functions.append(function, Span::UNDEFINED)
}
