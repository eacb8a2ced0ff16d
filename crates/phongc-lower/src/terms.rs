//! Pieces of SPEC §2 shared by the specialised `shade` and the uber-shader: the guarded
//! attenuation and the highlight with an exponent known only at run time.

use crate::builder::FunctionBuilder;
use crate::guards;
use crate::module::ModuleContext;
use naga::{BinaryOperator as Op, Expression, Handle, MathFunction as M};

type Expr = Handle<Expression>;

/// 1 / max(c + l·d + q·d², MIN), or 0 where the denominator is not finite and ≥ 0;
/// `coefficients` is (c, l, q) and d = |to_light|.
pub(crate) fn attenuation(
    cx: &mut ModuleContext,
    f: &mut FunctionBuilder,
    coefficients: Expr,
    to_light: Expr,
    name: &str,
) -> Expr {
    let min = cx.scalar_constant(
        "MIN_ATTENUATION_DENOMINATOR",
        guards::MIN_ATTENUATION_DENOMINATOR,
    );
    let max = cx.scalar_constant("MAX_FINITE", guards::MAX_COMPONENT);
    let d2 = f.dot(to_light, to_light);
    let d = f.math1(M::Sqrt, d2);
    let (c, l, q) = (
        f.component(coefficients, 0),
        f.component(coefficients, 1),
        f.component(coefficients, 2),
    );
    let ld = f.mul(l, d);
    let qd2 = f.mul(q, d2);
    let sum = f.add(c, ld);
    let denominator = f.add(sum, qd2);
    let denominator = f.name(denominator, &format!("{name}_denominator"));
    let (min, max) = (f.constant(min), f.constant(max));
    let raised = f.math2(M::Max, denominator, min);
    let one = f.float(1.0);
    let inverse = f.div(one, raised);
    let zero = f.float(0.0);
    let non_negative = f.binary(Op::GreaterEqual, denominator, zero);
    let finite = f.binary(Op::LessEqual, denominator, max);
    let valid = f.binary(Op::LogicalAnd, non_negative, finite);
    let zero = f.float(0.0);
    let attenuation = f.select(valid, inverse, zero);
    f.name(attenuation, &format!("{name}_attenuation"))
}

/// spec_l for an exponent read at run time: 0 where N·L <= 0 (`lit` false), 1 for n <= 0,
/// else cosineⁿ with `pow` only seeing a positive base.
pub(crate) fn runtime_highlight(
    f: &mut FunctionBuilder,
    exponent: Expr,
    cosine: Expr,
    lit: Expr,
) -> Expr {
    let power = f.math2(M::Pow, cosine, exponent);
    let zero = f.float(0.0);
    let positive = f.binary(Op::Greater, cosine, zero);
    let zero = f.float(0.0);
    let guarded = f.select(positive, power, zero);
    spec_rules(f, exponent, guarded, lit)
}

/// SPEC §2's rules around xⁿ when n is only known at run time: 1 for n <= 0 (the limit of
/// xⁿ), and 0 where N·L <= 0 (`lit` false).
fn spec_rules(f: &mut FunctionBuilder, n: Expr, power: Expr, lit: Expr) -> Expr {
    let zero = f.float(0.0);
    let matte = f.binary(Op::LessEqual, n, zero);
    let one = f.float(1.0);
    let raised = f.select(matte, one, power);
    let zero = f.float(0.0);
    f.select(lit, raised, zero)
}

/// The RGB of `texture` at `uv`: level 0 in either stage, so the vertex and fragment
/// stages sample alike and no derivatives are needed (the sampler is bilinear).
pub(crate) fn sample_rgb(
    f: &mut FunctionBuilder,
    texture: Handle<naga::GlobalVariable>,
    sampler: Handle<naga::GlobalVariable>,
    uv: Expr,
) -> Expr {
    let image = f.global(texture);
    let sampler = f.global(sampler);
    let level = f.float(0.0);
    let rgba = f.append(Expression::ImageSample {
        image,
        sampler,
        gather: None,
        coordinate: uv,
        array_index: None,
        offset: None,
        level: naga::SampleLevel::Exact(level),
        depth_ref: None,
        clamp_to_edge: false,
    });
    f.xyz(rgba)
}

/// xᵐ for m = round(n) ≥ 1 (ties to even, as WGSL rounds) by repeated squaring: ⌊log₂ m⌋ squarings and one
/// multiplication per further set bit. x ∈ [0, 1], so no product overflows.
pub(crate) fn squaring(f: &mut FunctionBuilder, x: Expr, n: f32) -> Expr {
    let m = n.round_ties_even().max(1.0) as u32;
    // x^(2^k) for the lowest set bit k, then one more squaring per higher bit and a
    // multiplication for each set one.
    let mut square = x;
    for _ in 0..m.trailing_zeros() {
        square = f.mul(square, square);
    }
    let mut result = square;
    let mut bits = m >> m.trailing_zeros() >> 1;
    while bits != 0 {
        square = f.mul(square, square);
        if bits & 1 == 1 {
            result = f.mul(result, square);
        }
        bits >>= 1;
    }
    result
}

/// Schlick's x / (n − n·x + x) for n > 0 and x ∈ [0, 1]: the denominator is at least
/// min(n, 1)·… > 0 unless x = 0, where it is n; it is raised to the smallest normal f32
/// so that no input divides by zero.
pub(crate) fn schlick(f: &mut FunctionBuilder, x: Expr, n: Expr) -> Expr {
    let nx = f.mul(n, x);
    let difference = f.sub(n, nx);
    let denominator = f.add(difference, x);
    let smallest = f.float(f32::MIN_POSITIVE);
    let denominator = f.math2(M::Max, denominator, smallest);
    f.div(x, denominator)
}

/// Schlick's approximation with n read at run time: 0 where `lit` is false, 1 for n <= 0.
pub(crate) fn runtime_schlick(f: &mut FunctionBuilder, n: Expr, x: Expr, lit: Expr) -> Expr {
    let approximation = schlick(f, x, n);
    spec_rules(f, n, approximation, lit)
}
