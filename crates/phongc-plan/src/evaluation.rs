//! The plan's equation as the code generator emits it: every term with a handle for each
//! value it reads (a uniform member, a binding, an argument of `shade`), and every stage
//! with the source of each value it passes on.
//!
//! It is made with the interface by one walk ([`wire`]), so each handle names something
//! the interface declares, and each decision that brings several values (a point light:
//! its position, colour, attenuation and the surface position) is one enum variant that
//! holds all of them. The lowering matches on these types and never asks whether a value
//! exists.

use crate::fields::{CameraField, Field, LightField, LightsField, MaterialField};
use crate::handles::{BindingRef, InputRef, InterfaceBuilder, MemberRef, Uniform, VaryingRef};
use crate::interface::{
    Interface, RecordStorage, VaryingInterpolation, VaryingValue, VertexAttribute,
};
use crate::layout::MemberType;

mod wiring;

use crate::{
    Coefficient, Equation, Exponent, LightColorForm, LightKind, Lights, PowerForm, SpecularForm,
    Stage, TextureSlot, Viewer,
};
pub(crate) use wiring::wire;

/// One of `shade`'s parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ShadeInput {
    /// The world (camera-relative) position.
    WorldPosition,
    /// The world normal, not normalized.
    WorldNormal,
    /// The mesh's vertex colour.
    VertexColor,
    /// Texture coordinates.
    Uv,
    /// The world tangent (MikkTSpace's, transformed with the model matrix), for a normal
    /// map.
    WorldTangent,
    /// The world bitangent (the sign times N × T in object space, then transformed), for
    /// a normal map.
    WorldBitangent,
}

impl ShadeInput {
    /// Its name in the generated code (the same as the varying that carries it).
    pub fn name(self) -> &'static str {
        self.varying().name()
    }

    /// The varying that carries it to the fragment stage.
    pub fn varying(self) -> VaryingValue {
        match self {
            ShadeInput::WorldPosition => VaryingValue::WorldPosition,
            ShadeInput::WorldNormal => VaryingValue::WorldNormal,
            ShadeInput::VertexColor => VaryingValue::VertexColor,
            ShadeInput::Uv => VaryingValue::Uv,
            ShadeInput::WorldTangent => VaryingValue::WorldTangent,
            ShadeInput::WorldBitangent => VaryingValue::WorldBitangent,
        }
    }
}

/// One of `shade`'s arguments: its position in [`Evaluation::parameters`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ArgumentRef(u32);

impl ArgumentRef {
    /// Its position among `shade`'s parameters.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// How the vertex stage reaches clip space.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ClipTransform {
    /// Through the world position, which the stage also passes on or shades with:
    /// `view_proj · (model · position)`.
    ViaWorld {
        /// Object → world.
        model: MemberRef,
        /// World → clip.
        view_proj: MemberRef,
    },
    /// `model_view_proj · position`: nothing reads the world position.
    Direct {
        /// Object → clip.
        model_view_proj: MemberRef,
    },
}

/// A value the vertex stage computes from its inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VertexValue {
    /// `(model · position).xyz`, with `model` the object → world matrix.
    WorldPosition(MemberRef),
    /// `normal_matrix · normal`, normalized where `unit`.
    WorldNormal {
        /// The normal attribute.
        normal: InputRef,
        /// The normal matrix.
        matrix: MemberRef,
        /// Scaled to unit length at the vertex: in a shader with a normal map, whose
        /// frame's three vectors must keep the lengths a baker gave them (unit at the
        /// vertices), however the model matrix scales (it stretches tangents by s and
        /// shrinks normals by 1/s).
        unit: bool,
    },
    /// A vertex attribute passed on as it is (the vertex colour, the UV).
    Attribute(InputRef),
    /// `mat3(model) · tangent.xyz`, normalized (see `WorldNormal::unit`).
    WorldTangent {
        /// The tangent attribute (xyz and the bitangent's sign).
        tangent: InputRef,
        /// The object → world matrix.
        model: MemberRef,
    },
    /// `mat3(model) · (tangent.w · normal × tangent.xyz)`, normalized: a surface
    /// direction, so it transforms as the tangent does, a mirroring transform included.
    WorldBitangent {
        /// The normal attribute.
        normal: InputRef,
        /// The tangent attribute.
        tangent: InputRef,
        /// The object → world matrix.
        model: MemberRef,
    },
}

/// Where the equation is evaluated, and how its inputs get there.
#[derive(Clone, Debug, PartialEq)]
pub enum StageWiring {
    /// Per vertex: `shade` is called with vertex values, and its result is the one varying.
    Vertex {
        /// `shade`'s arguments, in parameter order.
        arguments: Vec<(ShadeInput, VertexValue)>,
        /// The varying carrying the lit colour.
        color: VaryingRef,
        /// For a two-sided shader, the varying carrying the back faces' colour.
        back_color: Option<VaryingRef>,
        /// With separate specular, the varyings carrying the specular sums (front, and
        /// back for a two-sided shader); `color` and `back_color` then hold the rest.
        specular_color: Option<(VaryingRef, Option<VaryingRef>)>,
        /// The parts that a colour texture multiplies per fragment, each in varyings of
        /// its own; `color` and `specular_color` then hold the terms no texture
        /// multiplies.
        modulated: Vec<ModulatedWiring>,
        /// With an opacity map or a modulated part, the varying that carries the UV
        /// argument to the fragment stage, which samples those textures at each fragment.
        uv: Option<VaryingRef>,
    },
    /// Per fragment: the vertex stage writes each varying, and `shade` reads them.
    Fragment {
        /// What the vertex stage writes into each varying, in the interface's order.
        varyings: Vec<(VaryingRef, VertexValue)>,
        /// `shade`'s arguments, in parameter order.
        arguments: Vec<(ShadeInput, VaryingRef)>,
    },
}

/// A modulated part of a per-vertex shader ([`crate::ModulatedPart`]): its texture and
/// the varyings its sums travel in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ModulatedWiring {
    /// The part.
    pub part: crate::ModulatedPart,
    /// The texture that multiplies it per fragment (at the UV passed on in
    /// `StageWiring::Vertex::uv`); the vertex stage's coefficients that read it sum into
    /// the part, the texel taken as white.
    pub texture: TextureRead,
    /// The varying carrying the front faces' sum.
    pub color: VaryingRef,
    /// For a two-sided shader, the back faces'.
    pub back_color: Option<VaryingRef>,
}

/// A coefficient's value, with what it reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// A constant folded into the code.
    Constant([f32; 3]),
    /// A member of the material uniform.
    Uniform(MemberRef),
    /// The vertex colour argument times a constant.
    VertexColor(ArgumentRef, [f32; 3]),
    /// A texture sampled at the UV argument, times a constant.
    Texture(TextureRead, [f32; 3]),
}

/// What sampling a texture reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TextureRead {
    /// The texture.
    pub texture: BindingRef,
    /// The sampler.
    pub sampler: BindingRef,
    /// The UV argument.
    pub uv: ArgumentRef,
}

/// A tangent-space normal map read: the texel's (x, y, z) = 2 · rgb − 1 in the frame of
/// the interpolated tangent, bitangent and normal, their sum normalized (MikkTSpace's
/// per-pixel rule: none of the three is normalized first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalMapRead {
    /// The map (linear texels), sampled at the UV.
    pub read: TextureRead,
    /// The world tangent.
    pub tangent: ArgumentRef,
    /// The world bitangent.
    pub bitangent: ArgumentRef,
    /// `None`: the map holds tangent-space normals. `Some(h)`: heights in h's channel,
    /// whose slope per texel of level 0 (central differences, the bitangent's way up the
    /// image) tilts the normal: (−s · ∂h/∂x, −s · ∂h/∂y, 1) in the same frame, s h's
    /// scale.
    pub height: Option<crate::Height>,
}

/// ka · the scene's ambient colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientTerm {
    /// ka.
    pub coefficient: Source,
    /// The scene's ambient colour.
    pub ambient: MemberRef,
}

/// Where V comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// normalize(eye − P).
    Local {
        /// The eye.
        eye: MemberRef,
        /// P.
        position: ArgumentRef,
    },
    /// The host's per-frame unit vector.
    Infinite {
        /// V.
        direction: MemberRef,
    },
}

/// n, with what it reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExponentSource {
    /// n = 0.
    Zero,
    /// A constant n > 0.
    Constant(f32),
    /// The material uniform's `shininess`.
    Uniform(MemberRef),
    /// A shininess map's channel times this constant.
    Texture(TextureRead, f32, crate::Channel),
}

/// The specular term, with what it reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularEvaluation {
    /// ks.
    pub coefficient: Source,
    /// Reflect or halfway.
    pub form: SpecularForm,
    /// n.
    pub exponent: ExponentSource,
    /// How xⁿ is computed.
    pub power: PowerForm,
    /// V, where a light reads it: not when every light's H is a per-frame uniform
    /// (halfway form, infinite viewer, directional lights only).
    pub view: Option<View>,
}

/// One light of the sum, with the members it reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightEvaluation {
    /// L is a per-frame uniform.
    Directional {
        /// L.
        to_light: MemberRef,
        /// H, where it is the same everywhere (halfway form, infinite viewer).
        halfway: Option<MemberRef>,
        /// The colours.
        colors: LightColorRefs,
    },
    /// L and the attenuation come from the light's position and the surface point.
    Point {
        /// The light's position.
        position: MemberRef,
        /// The colours.
        colors: LightColorRefs,
        /// (constant, linear, quadratic).
        attenuation: MemberRef,
        /// The surface point.
        surface: ArgumentRef,
        /// The cone, for a spot light.
        spot: Option<SpotCone>,
        /// The range R, for a windowed light: the attenuation is multiplied by
        /// clamp(1 − (d/R)⁴, 0, 1)².
        window: Option<MemberRef>,
    },
    /// Every run-time light the selection picks: a loop over the light records.
    Dynamic(DynamicLights),
}

/// The run-time lights' loop (docs/language.md, "Lights at run time"), with what it reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct DynamicLights {
    /// The light records.
    pub records: BindingRef,
    /// How they are held.
    pub storage: RecordStorage,
    /// How many records the host wrote.
    pub count: MemberRef,
    /// The surface point.
    pub surface: ArgumentRef,
    /// Which records a point visits.
    pub selection: LightSelection,
}

impl LightSelection {
    /// Its name in the manifest and the generated Rust: `all`, `cluster` or `object`.
    pub fn name(self) -> &'static str {
        match self {
            LightSelection::All => "all",
            LightSelection::Cluster { .. } => "cluster",
            LightSelection::Object { .. } => "object",
        }
    }
}

/// Which run-time lights a point visits; each is still skipped past its range, so the
/// image does not depend on the selection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightSelection {
    /// Every record, up to the count (a uniform array's).
    All,
    /// The list of the cluster holding the point: its tile from the point's projection,
    /// its slice from its depth (`phongc_host::ClusterGrid`).
    Cluster {
        /// The lists: cluster offsets, then light indices.
        lists: BindingRef,
        /// World → clip, to find the point's tile and depth.
        view_proj: MemberRef,
        /// (tiles across, tiles down, slices).
        grid: MemberRef,
        /// (near, slices / ln(far / near), 0).
        depth: MemberRef,
    },
    /// The object's own list (per-vertex models: the lights that reach its bounds).
    Object {
        /// The lists.
        lists: BindingRef,
        /// Where the object's list starts.
        start: MemberRef,
        /// How long it is.
        length: MemberRef,
    },
}

/// A light's colours, as the terms read them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightColorRefs {
    /// One colour for the diffuse and the specular term.
    Single(MemberRef),
    /// A colour for each term the equation keeps: ambient with ka, diffuse with kd,
    /// specular with ks.
    Separate {
        /// ambient_l.
        ambient: Option<MemberRef>,
        /// diffuse_l.
        diffuse: Option<MemberRef>,
        /// specular_l.
        specular: Option<MemberRef>,
    },
}

/// A spot light's cone: spot = 0 where −L·D < cos(cutoff), else max(0, −L·D)^e.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SpotCone {
    /// D, unit.
    pub direction: MemberRef,
    /// cos(cutoff).
    pub cos_cutoff: MemberRef,
    /// e.
    pub exponent: MemberRef,
}

/// The per-light part of the equation.
#[derive(Clone, Debug, PartialEq)]
pub struct LitEvaluation {
    /// The world normal argument.
    pub normal: ArgumentRef,
    /// The normal map that perturbs it, if any.
    pub normal_map: Option<NormalMapRead>,
    /// kd, if non-zero.
    pub diffuse: Option<Source>,
    /// The specular term, if ks is non-zero.
    pub specular: Option<SpecularEvaluation>,
    /// The lights, in order.
    pub lights: Vec<LightEvaluation>,
}

/// The plan's equation and stages, with a handle for everything they read.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The position attribute.
    pub position: InputRef,
    /// How it reaches clip space.
    pub clip: ClipTransform,
    /// The stage and what flows into it.
    pub stage: StageWiring,
    /// ke, if non-zero.
    pub emissive: Option<Source>,
    /// ka · ambient, if ka is non-zero.
    pub ambient: Option<AmbientTerm>,
    /// The unlit model's colour.
    pub unlit: Option<Source>,
    /// The lights' terms, if any remain (on either side).
    pub lit: Option<LitEvaluation>,
    /// Two-sided lighting: `shade` takes whether the face is a front face, and lights
    /// a back face with N negated.
    pub two_sided: Option<BackEvaluation>,
    /// The opacity map the fragment stage multiplies the output alpha by, if any.
    pub alpha_map: Option<AlphaMapRead>,
}

/// An opacity map read: the texel's channel at the fragment's UV (in every model: a
/// per-vertex one passes its UV argument on for it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct AlphaMapRead {
    /// The map, at the UV argument.
    pub read: TextureRead,
    /// Which channel.
    pub channel: crate::Channel,
}

/// How a two-sided shader lights back faces.
#[derive(Clone, Debug, PartialEq)]
pub struct BackEvaluation {
    /// The back faces' own coefficients, where their material is not the front's;
    /// `None`: the front's.
    pub terms: Option<BackSources>,
}

/// The back material's terms, with what they read; the lights, N and V are the front's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BackSources {
    /// ke, if non-zero.
    pub emissive: Option<Source>,
    /// ka · ambient, if ka is non-zero.
    pub ambient: Option<AmbientTerm>,
    /// The unlit model's colour.
    pub unlit: Option<Source>,
    /// kd, if non-zero.
    pub diffuse: Option<Source>,
    /// The specular term, if ks is non-zero.
    pub specular: Option<SpecularEvaluation>,
}

impl Evaluation {
    /// `shade`'s parameters, in order.
    pub fn parameters(&self) -> Vec<ShadeInput> {
        match &self.stage {
            StageWiring::Vertex { arguments, .. } => arguments.iter().map(|a| a.0).collect(),
            StageWiring::Fragment { arguments, .. } => arguments.iter().map(|a| a.0).collect(),
        }
    }
}
