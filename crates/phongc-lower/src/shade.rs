//! `fn shade(…) -> vec3<f32>`: SPEC §2's equation for the terms the plan keeps.

use crate::builder::FunctionBuilder;
use crate::module::ModuleContext;
use naga::{BinaryOperator as Op, Expression, Function, Handle, MathFunction as M, Span};
use phongc_plan::{
    CameraField, Coefficient, Exponent, Field, LightField, LightKind, LightingPlan, LightsField,
    MaterialField, PowerForm, SpecularForm, SpecularTerm, Viewer,
};

type Expr = Handle<Expression>;

/// The arguments `shade` takes, each present only when the plan needs it.
#[derive(Clone, Copy)]
pub(crate) struct ShadeSignature {
    pub function: Handle<Function>,
    pub world_position: bool,
    pub world_normal: bool,
    pub vertex_color: bool,
    pub uv: bool,
}

struct Shade<'a> {
    cx: &'a mut ModuleContext,
    f: FunctionBuilder,
    vertex_color: Option<Expr>,
    uv: Option<Expr>,
    /// Whether directional lights come with a per-frame H.
    constant_halfway: bool,
    /// Per light: is it directional.
    directional: Vec<bool>,
}

impl Shade<'_> {
    /// The value of a coefficient; `name` names its constant.
    fn coefficient(&mut self, c: Coefficient, name: &str) -> Expr {
        match c {
            Coefficient::Constant(v) => {
                let constant = self.cx.vec3_constant(name, v);
                self.f.constant(constant)
            }
            Coefficient::Uniform(member) => self.load(Field::Material(member.into())),
            Coefficient::VertexColor(scale) => {
                let Some(color) = self.vertex_color else {
                    unreachable!("a vertex-colour coefficient implies the vertex colour")
                };
                self.scaled(color, scale, name)
            }
            Coefficient::Texture(slot, scale) => {
                let texel = self.sample(slot);
                let texel = self.f.name(texel, &format!("{name}_texel"));
                self.scaled(texel, scale, name)
            }
        }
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

    /// The RGB of texture `slot` at the UV.
    fn sample(&mut self, slot: phongc_plan::TextureSlot) -> Expr {
        let (Some(uv), Some(sampler)) = (self.uv, self.cx.sampler) else {
            unreachable!("a textured coefficient implies the UV and the sampler")
        };
        let Some(&(_, texture)) = self.cx.textures.iter().find(|(s, _)| *s == slot) else {
            unreachable!("a textured coefficient implies its texture binding")
        };
        crate::terms::sample_rgb(&mut self.f, texture, sampler, uv)
    }

    fn load(&mut self, field: Field) -> Expr {
        let (global, member) = self.cx.member(field);
        self.f.load_member(global, member)
    }

    fn light(&mut self, index: usize, field: LightField) -> Expr {
        self.load(Field::light(index, field))
    }

    fn camera(&mut self, field: CameraField) -> Expr {
        self.load(Field::Camera(field))
    }

    fn normalize(&mut self, v: Expr) -> Expr {
        let function = self.cx.safe_normalize();
        self.f.call(function, vec![v])
    }

    fn saturate(&mut self, x: Expr) -> Expr {
        self.f.math1(M::Saturate, x)
    }

    /// The guarded attenuation of point light `index`.
    fn attenuation(&mut self, index: usize, to_light: Expr) -> Expr {
        let coefficients = self.light(index, LightField::Attenuation);
        crate::terms::attenuation(
            self.cx,
            &mut self.f,
            coefficients,
            to_light,
            &format!("light{index}"),
        )
    }

    /// max(0, R·V)^n or max(0, N·H)^n, zero where N·L <= 0.
    fn highlight(
        &mut self,
        index: usize,
        s: SpecularTerm,
        n: Expr,
        l: Expr,
        v: Expr,
        n_dot_l: Expr,
    ) -> Expr {
        let cosine = match s.form {
            SpecularForm::Reflect => {
                let minus_l = self.f.negate(l);
                let r = self.f.math2(M::Reflect, minus_l, n);
                let r = self.f.name(r, &format!("light{index}_reflected"));
                let r_dot_v = self.f.dot(r, v);
                self.saturate(r_dot_v)
            }
            SpecularForm::Halfway => {
                let h = match self.constant_halfway {
                    // Directional light, infinite viewer: H was computed once per frame.
                    true if self.directional[index] => self.light(index, LightField::Halfway),
                    _ => {
                        let l_plus_v = self.f.add(l, v);
                        self.normalize(l_plus_v)
                    }
                };
                let h = self.f.name(h, &format!("light{index}_halfway"));
                let n_dot_h = self.f.dot(n, h);
                self.saturate(n_dot_h)
            }
        };
        let cosine = self
            .f
            .name(cosine, &format!("light{index}_specular_cosine"));
        let f = &mut self.f;
        let zero = f.float(0.0);
        let lit = f.binary(Op::Greater, n_dot_l, zero);
        let highlight = match s.exponent {
            Exponent::Zero => {
                let (one, zero) = (f.float(1.0), f.float(0.0));
                f.select(lit, one, zero)
            }
            Exponent::Constant(value) if s.power == PowerForm::Squaring => {
                let power = crate::terms::squaring(f, cosine, value);
                let zero = f.float(0.0);
                f.select(lit, power, zero)
            }
            Exponent::Constant(value) if s.power == PowerForm::Schlick => {
                let exponent = f.float(value);
                let power = crate::terms::schlick(f, cosine, exponent);
                let zero = f.float(0.0);
                f.select(lit, power, zero)
            }
            Exponent::Constant(value) => {
                let exponent = f.float(value);
                let power = f.math2(M::Pow, cosine, exponent);
                // `pow` only sees a strictly positive base, and only where N·L > 0.
                let smaller = f.math2(M::Min, n_dot_l, cosine);
                let zero = f.float(0.0);
                let positive = f.binary(Op::Greater, smaller, zero);
                let zero = f.float(0.0);
                f.select(positive, power, zero)
            }
            Exponent::Uniform => {
                let (global, member) = self.cx.member(Field::Material(MaterialField::Shininess));
                let exponent = f.load_member(global, member);
                match s.power {
                    PowerForm::Schlick => crate::terms::runtime_schlick(f, exponent, cosine, lit),
                    // `squaring` needs n at generation time: the checker rejects it here.
                    PowerForm::Exact | PowerForm::Squaring => {
                        crate::terms::runtime_highlight(f, exponent, cosine, lit)
                    }
                }
            }
        };
        f.name(highlight, &format!("light{index}_highlight"))
    }
}

/// What every light's term reads at the surface point.
struct Surface {
    n: Expr,
    v: Option<Expr>,
    kd: Option<Expr>,
    ks: Option<Expr>,
    position: Option<Expr>,
}

impl Shade<'_> {
    /// ke, ka · ambient and the unlit colour, where the plan keeps them.
    fn constant_terms(&mut self, plan: &LightingPlan, total: &mut Option<Expr>) {
        if let Some(c) = plan.emissive {
            let ke = self.coefficient(c, "EMISSIVE");
            accumulate(&mut self.f, total, ke);
        }
        if let Some(c) = plan.ambient {
            let ka = self.coefficient(c, "AMBIENT");
            let ambient = self.load(Field::Lights(LightsField::Ambient));
            let term = self.f.mul(ka, ambient);
            let term = self.f.name(term, "ambient_term");
            accumulate(&mut self.f, total, term);
        }
        if let Some(c) = plan.unlit {
            let color = self.coefficient(c, "UNLIT_COLOR");
            accumulate(&mut self.f, total, color);
        }
    }

    /// V: towards the eye (local) or the host's view direction (infinite).
    fn view_vector(&mut self, viewer: Viewer, position: Option<Expr>) -> Expr {
        let towards_viewer = match viewer {
            Viewer::Local => {
                let Some(p) = position else {
                    unreachable!("a local viewer implies the world position")
                };
                let eye = self.camera(CameraField::EyePosition);
                self.f.sub(eye, p)
            }
            Viewer::Infinite => {
                // Already a unit vector, computed once per frame by the host.
                let v = self.camera(CameraField::ViewDirection);
                return self.f.name(v, "v");
            }
        };
        let v = self.normalize(towards_viewer);
        self.f.name(v, "v")
    }

    /// Light `i`'s term: its radiance (attenuated for a point light) times the diffuse
    /// and specular reflectance.
    fn light_term(&mut self, plan: &LightingPlan, i: usize, kind: LightKind, at: &Surface) -> Expr {
        let (l, attenuation) = match kind {
            // L is the same everywhere: a unit vector computed once per frame.
            LightKind::Directional => (self.light(i, LightField::ToLight), None),
            LightKind::Point => {
                let Some(p) = at.position else {
                    unreachable!("a point light implies the world position")
                };
                let position = self.light(i, LightField::Position);
                let to_light = self.f.sub(position, p);
                let to_light = self.f.name(to_light, &format!("light{i}_to_light"));
                let l = self.normalize(to_light);
                (l, Some(self.attenuation(i, to_light)))
            }
        };
        let l = self.f.name(l, &format!("light{i}_l"));
        let n_dot_l = self.f.dot(at.n, l);
        let n_dot_l = self.saturate(n_dot_l);
        let n_dot_l = self.f.name(n_dot_l, &format!("light{i}_n_dot_l"));
        let mut reflectance = None;
        if let Some(kd) = at.kd {
            let term = self.f.mul(kd, n_dot_l);
            accumulate(&mut self.f, &mut reflectance, term);
        }
        if let (Some(ks), Some(spec), Some(v)) = (at.ks, plan.specular, at.v) {
            let highlight = self.highlight(i, spec, at.n, l, v, n_dot_l);
            let term = self.f.mul(ks, highlight);
            accumulate(&mut self.f, &mut reflectance, term);
        }
        let Some(reflectance) = reflectance else {
            unreachable!("a lit plan has a diffuse or a specular term")
        };
        let mut radiance = self.light(i, LightField::Color);
        if let Some(attenuation) = attenuation {
            radiance = self.f.mul(radiance, attenuation);
        }
        let term = self.f.mul(radiance, reflectance);
        self.f.name(term, &format!("light{i}_term"))
    }
}

fn accumulate(f: &mut FunctionBuilder, total: &mut Option<Expr>, term: Expr) {
    *total = Some(match *total {
        None => term,
        Some(sum) => f.add(sum, term),
    });
}

pub(crate) fn build(cx: &mut ModuleContext, plan: &LightingPlan) -> ShadeSignature {
    let t = cx.types;
    let lit = plan.is_lit();
    let signature_flags = (
        plan.needs_position(),
        lit,
        plan.needs_vertex_color(),
        plan.needs_uv(),
    );
    let mut f = FunctionBuilder::new("shade");
    let world_position = signature_flags
        .0
        .then(|| f.argument("world_position", t.vec3, None));
    let world_normal = signature_flags
        .1
        .then(|| f.argument("world_normal", t.vec3, None));
    let vertex_color = signature_flags
        .2
        .then(|| f.argument("vertex_color", t.vec3, None));
    let uv = signature_flags.3.then(|| f.argument("uv", t.vec2, None));
    f.set_result(t.vec3, None);
    let mut s = Shade {
        cx,
        f,
        vertex_color,
        uv,
        constant_halfway: plan.halfway_is_constant(),
        directional: plan
            .lights
            .iter()
            .map(|k| *k == LightKind::Directional)
            .collect(),
    };

    let mut total = None;
    s.constant_terms(plan, &mut total);
    if let Some(normal) = world_normal {
        let n = s.normalize(normal);
        let n = s.f.name(n, "n");
        let v = plan
            .specular
            .map(|spec| s.view_vector(spec.viewer, world_position));
        let kd = plan.diffuse.map(|c| {
            let kd = s.coefficient(c, "DIFFUSE");
            s.f.name(kd, "kd")
        });
        let ks = plan.specular.map(|spec| {
            let ks = s.coefficient(spec.coefficient, "SPECULAR");
            s.f.name(ks, "ks")
        });
        let surface = Surface {
            n,
            v,
            kd,
            ks,
            position: world_position,
        };
        for (i, kind) in plan.lights.iter().enumerate() {
            let term = s.light_term(plan, i, *kind, &surface);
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
    let zero = s.f.float(0.0);
    let zero = s.f.splat3(zero);
    let one = s.f.float(1.0);
    let one = s.f.splat3(one);
    let clamped = s.f.math(M::Clamp, total, Some(zero), Some(one));
    let function = s.f.finish_returning(clamped);
    let handle = s.cx.module.functions.append(function, Span::UNDEFINED);
    ShadeSignature {
        function: handle,
        world_position: signature_flags.0,
        world_normal: signature_flags.1,
        vertex_color: signature_flags.2,
        uv: signature_flags.3,
    }
}
