//! Pieces of the lighting equation (docs/language.md) shared by the specialised `shade` and the uber-shader: the guarded
//! attenuation and the highlight with an exponent known only at run time.

use crate::builder::FunctionBuilder;
use crate::guards;
use crate::module::ModuleContext;
use naga::{BinaryOperator as Op, Expression, Handle, MathFunction as M};
use phongc_plan::Channel;

type Expr = Handle<Expression>;

/// How long a vector to normalize can be, from what the plan knows of it.
#[derive(Clone, Copy)]
pub(crate) enum Extent {
    /// The sum of two unit-or-zero vectors (L + V): |v|² ≤ 4, finite.
    AtMostTwo,
    /// Anything the interface can receive, non-finite included.
    Unbounded,
}

/// `|v|² ≥ MIN_LENGTH_SQUARED` and, for an unbounded `v`, `≤ MAX_LENGTH_SQUARED`: ordered
/// comparisons, false for NaN. `&`, not `&&`: both sides are plain comparisons.
fn usable(cx: &mut ModuleContext, f: &mut FunctionBuilder, length2: Expr, extent: Extent) -> Expr {
    let min = cx.scalar_constant("MIN_LENGTH_SQUARED", guards::MIN_LENGTH_SQUARED);
    let min = f.constant(min);
    let above = f.binary(Op::GreaterEqual, length2, min);
    match extent {
        Extent::AtMostTwo => above,
        Extent::Unbounded => {
            let max = cx.scalar_constant("MAX_LENGTH_SQUARED", guards::MAX_LENGTH_SQUARED);
            let max = f.constant(max);
            let below = f.binary(Op::LessEqual, length2, max);
            f.binary(Op::And, above, below)
        }
    }
}

/// `v` scaled to unit length, or zero where it is unusable (see [`guards`]).
pub(crate) fn normalize(
    cx: &mut ModuleContext,
    f: &mut FunctionBuilder,
    v: Expr,
    extent: Extent,
) -> Expr {
    let length2 = f.dot(v, v);
    let usable = usable(cx, f, length2, extent);
    let inverse = f.math1(M::InverseSqrt, length2);
    let unit = f.mul(v, inverse);
    let zero = f.float(0.0);
    let zero = f.splat3(zero);
    f.select(usable, unit, zero)
}

/// A point light's L and distance from one `inverseSqrt` of d²: (L, d, d², usable), with
/// L zero where `to_light` is unusable. d is then whatever `inverseSqrt(0)` gives (SPIR-V
/// leaves it undefined) times 0, so the attenuation is not to be trusted there: the
/// diffuse and specular terms are 0 anyway (N·L = 0), and a term that does not vanish
/// with L (the light's own ambient) is selected by `usable`.
pub(crate) fn direction_and_distance(
    cx: &mut ModuleContext,
    f: &mut FunctionBuilder,
    to_light: Expr,
    name: &str,
) -> (Expr, Expr, Expr, Expr) {
    let d2 = f.dot(to_light, to_light);
    let d2 = f.name(d2, &format!("{name}_distance_squared"));
    let usable = usable(cx, f, d2, Extent::Unbounded);
    let inverse = f.math1(M::InverseSqrt, d2);
    let unit = f.mul(to_light, inverse);
    let zero = f.float(0.0);
    let zero3 = f.splat3(zero);
    let l = f.select(usable, unit, zero3);
    let d = f.mul(d2, inverse);
    (l, d, d2, usable)
}

/// A spot light's factor: 0 where −L·D < cos(cutoff), else max(0, −L·D)^e, with 1 for
/// e <= 0 (the limit, as for the specular exponent). `inside` is an ordered comparison,
/// false for NaN; the base is saturated, so `pow` sees [0, 1] and e > 0.
pub(crate) fn spot(
    f: &mut FunctionBuilder,
    l: Expr,
    direction: Expr,
    cos_cutoff: Expr,
    exponent: Expr,
) -> Expr {
    let minus_l = f.negate(l);
    let cosine = f.dot(minus_l, direction);
    let inside = f.binary(Op::GreaterEqual, cosine, cos_cutoff);
    let base = f.math1(M::Saturate, cosine);
    runtime_highlight(f, exponent, base, inside)
}

/// I clamped to [0, 1] per channel, with NaN to 0: `select(0, min(I, 1), I > 0)`, an
/// ordered comparison, because `clamp`'s result for NaN is undefined.
pub(crate) fn output(f: &mut FunctionBuilder, total: Expr) -> Expr {
    let zero = f.float(0.0);
    let zero = f.splat3(zero);
    let positive = f.binary(Op::Greater, total, zero);
    let one = f.float(1.0);
    let one = f.splat3(one);
    let capped = f.math2(M::Min, total, one);
    let zero = f.float(0.0);
    let zero = f.splat3(zero);
    f.select(positive, capped, zero)
}

/// 1 / max(c + l·d + q·d², MIN), or 0 where the denominator is not finite and ≥ 0;
/// `coefficients` is (c, l, q).
pub(crate) fn attenuation(
    cx: &mut ModuleContext,
    f: &mut FunctionBuilder,
    coefficients: Expr,
    (d, d2): (Expr, Expr),
    name: &str,
) -> Expr {
    let min = cx.scalar_constant(
        "MIN_ATTENUATION_DENOMINATOR",
        guards::MIN_ATTENUATION_DENOMINATOR,
    );
    let max = cx.scalar_constant("MAX_FINITE", guards::MAX_ATTENUATION_DENOMINATOR);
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
    let valid = f.binary(Op::And, non_negative, finite);
    let zero = f.float(0.0);
    let attenuation = f.select(valid, inverse, zero);
    f.name(attenuation, &format!("{name}_attenuation"))
}

/// A range's window clamp(1 − (d/R)⁴, 0, 1)², from d² and R: 1 at the light, exactly 0
/// from R on, and 0 where d²/R² is not a number (the comparison is ordered, so no
/// `min`/`max` sees a NaN). A light without a range holds f32::MAX: R² is +inf, d²/R² is
/// 0 and the window exactly 1.
pub(crate) fn window(f: &mut FunctionBuilder, d2: Expr, range: Expr, name: &str) -> Expr {
    let range2 = f.mul(range, range);
    let x2 = f.div(d2, range2);
    let x4 = f.mul(x2, x2);
    let one = f.float(1.0);
    let inside = f.sub(one, x4);
    let zero = f.float(0.0);
    let positive = f.binary(Op::Greater, inside, zero);
    let inside = f.select(positive, inside, zero);
    let window = f.mul(inside, inside);
    f.name(window, &format!("{name}_window"))
}

/// spec_l for an exponent read at run time: 0 where N·L <= 0 (`lit` false), 1 for n <= 0,
/// else cosineⁿ. `pow`'s result is undefined only for a negative base (the cosine is
/// saturated) or a zero base with n <= 0, which the n <= 0 rule replaces.
pub(crate) fn runtime_highlight(
    f: &mut FunctionBuilder,
    exponent: Expr,
    cosine: Expr,
    lit: Expr,
) -> Expr {
    let power = f.math2(M::Pow, cosine, exponent);
    spec_rules(f, exponent, power, lit)
}

/// docs/language.md's "The lighting equation" rules around xⁿ when n is only known at run time: 1 for n <= 0 (the limit of
/// xⁿ), and 0 where N·L <= 0 (`lit` false).
fn spec_rules(f: &mut FunctionBuilder, n: Expr, power: Expr, lit: Expr) -> Expr {
    let zero = f.float(0.0);
    let matte = f.binary(Op::LessEqual, n, zero);
    let one = f.float(1.0);
    let raised = f.select(matte, one, power);
    let zero = f.float(0.0);
    f.select(lit, raised, zero)
}

/// Which mip level a sample reads.
#[derive(Clone, Copy)]
pub(crate) enum Level {
    /// The level of detail of the fragment's own UV derivatives (fragment stage only).
    Implicit,
    /// Level 0: the vertex stage, which has no derivatives.
    Zero,
    /// The level of detail of these UV derivatives (∂uv/∂x, ∂uv/∂y): a function called from
    /// both stages, given zero in the vertex stage.
    Gradient(Expr, Expr),
}

/// The RGB of `texture` at `uv`, trilinear at `level` (the sampler filters linearly
/// between levels).
pub(crate) fn sample_rgb(
    f: &mut FunctionBuilder,
    texture: Handle<naga::GlobalVariable>,
    sampler: Handle<naga::GlobalVariable>,
    uv: Expr,
    level: Level,
) -> Expr {
    let rgba = sample_rgba(f, texture, sampler, uv, level);
    f.xyz(rgba)
}

/// What `texture` holds at `uv`: RGBA where `rgba`, else RGB ([`sample_rgb`]).
pub(crate) fn sample_texel(
    f: &mut FunctionBuilder,
    texture: Handle<naga::GlobalVariable>,
    sampler: Handle<naga::GlobalVariable>,
    uv: Expr,
    level: Level,
    rgba: bool,
) -> Expr {
    if rgba {
        sample_rgba(f, texture, sampler, uv, level)
    } else {
        sample_rgb(f, texture, sampler, uv, level)
    }
}

/// The number `channel` reads from `texel` (an RGBA sample where `rgba`, else its RGB):
/// one component, or the luminance, [`Channel::LUMINANCE`]'s weighted sum of R, G and B.
pub(crate) fn channel_of(
    f: &mut FunctionBuilder,
    vec3: naga::Handle<naga::Type>,
    texel: Expr,
    rgba: bool,
    channel: Channel,
) -> Expr {
    if let Some(component) = channel.component() {
        return f.component(texel, component as u32);
    }
    let rgb = if rgba { f.xyz(texel) } else { texel };
    let weights = Channel::LUMINANCE.map(|w| f.float(w as f32));
    let weights = f.compose(vec3, weights.to_vec());
    f.dot(rgb, weights)
}

/// [`sample_rgb`] with the alpha.
pub(crate) fn sample_rgba(
    f: &mut FunctionBuilder,
    texture: Handle<naga::GlobalVariable>,
    sampler: Handle<naga::GlobalVariable>,
    uv: Expr,
    level: Level,
) -> Expr {
    let image = f.global(texture);
    let sampler = f.global(sampler);
    let level = match level {
        Level::Implicit => naga::SampleLevel::Auto,
        Level::Zero => naga::SampleLevel::Exact(f.float(0.0)),
        Level::Gradient(x, y) => naga::SampleLevel::Gradient { x, y },
    };
    f.append(Expression::ImageSample {
        image,
        sampler,
        gather: None,
        coordinate: uv,
        array_index: None,
        offset: None,
        level,
        depth_ref: None,
        clamp_to_edge: false,
    })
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

/// The members' indices in a light record.
pub(crate) mod record {
    use phongc_plan::LightRecordField as F;
    pub const POSITION: u32 = F::Position.index();
    pub const AMBIENT: u32 = F::Ambient.index();
    pub const DIFFUSE: u32 = F::Diffuse.index();
    pub const SPECULAR: u32 = F::Specular.index();
    pub const ATTENUATION: u32 = F::Attenuation.index();
    pub const SPOT_DIRECTION: u32 = F::SpotDirection.index();
}

/// What the range test of a light record gives: its place, its kind (1 at a position, 0
/// directional), position − P (or L), and whether it reaches P.
pub(crate) struct RecordReach {
    pub place: Expr,
    pub kind: Expr,
    pub towards: Expr,
    pub reaches: Expr,
}

/// A record's range test at `p`, from its `position` and `attenuation` members, on d² so
/// that a light that does not reach costs this alone. A directional light's L is taken as
/// it is, not as L − P·0 (an infinite P would make that NaN where the light still
/// reaches); a light without a range holds f32::MAX, whose square is +inf: it reaches.
pub(crate) fn record_reach(
    f: &mut FunctionBuilder,
    (position, attenuation): (Expr, Expr),
    p: Expr,
) -> RecordReach {
    let kind = f.component(position, 3);
    let place = f.xyz(position);
    let offset = f.sub(place, p);
    let zero = f.float(0.0);
    let directional = f.binary(Op::Equal, kind, zero);
    let towards = f.select(directional, place, offset);
    let towards = f.name(towards, "light_towards");
    let distance2 = f.dot(towards, towards);
    let range = f.component(attenuation, 3);
    let range2 = f.mul(range, range);
    let reaches = f.binary(Op::LessEqual, distance2, range2);
    RecordReach {
        place,
        kind,
        towards,
        reaches,
    }
}

/// Member `member` (`phongc_plan::LightRecordField::ALL` order) of light record `index` in
/// `records`, held as `storage` says: a storage buffer's array, or a uniform block's one
/// array member.
pub(crate) fn record_member(
    f: &mut FunctionBuilder,
    records: Handle<naga::GlobalVariable>,
    storage: phongc_plan::RecordStorage,
    index: Expr,
    member: u32,
) -> Expr {
    let records = f.global(records);
    let array = match storage {
        phongc_plan::RecordStorage::Uniform => f.component(records, 0),
        phongc_plan::RecordStorage::Storage => records,
    };
    let record = f.access(array, index);
    let pointer = f.component(record, member);
    f.load(pointer)
}

/// The records a loop over every light visits: `count` (a `u32`), at most a uniform
/// array's capacity.
pub(crate) fn records_to_visit(
    f: &mut FunctionBuilder,
    storage: phongc_plan::RecordStorage,
    count: Expr,
) -> Expr {
    match storage {
        phongc_plan::RecordStorage::Uniform => {
            let capacity = f.uint(phongc_plan::UNIFORM_RECORD_CAPACITY);
            f.math2(M::Min, count, capacity)
        }
        phongc_plan::RecordStorage::Storage => count,
    }
}
