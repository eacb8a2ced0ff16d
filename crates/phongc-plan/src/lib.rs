//! The lighting plan of phongc: for one checked shader, exactly which terms of the lighting equation (docs/language.md)
//! equation it evaluates, where (vertex or fragment stage), with which inputs, varyings and
//! uniform bindings. Zero terms are dropped here, so the code generator never emits them.
//!
//! The plan is plain data: code generation (`phongc-lower`) reads it and nothing else, and
//! reflection (`manifest.json`) is written from its [`Interface`].

#![warn(missing_docs)]

mod cutout;
mod evaluation;
mod fields;
pub mod frame;
mod handles;
mod interface;
mod key;
pub mod layout;
pub mod uber;

pub use cutout::{AlphaTest, AlphaTestMap};
pub use evaluation::{
    AlphaMapRead, AmbientTerm, ArgumentRef, BackEvaluation, BackSources, ClipTransform,
    DynamicLights, Evaluation, ExponentSource, LightColorRefs, LightEvaluation, LightSelection,
    LitEvaluation, ModulatedWiring, NormalMapRead, ShadeInput, Source, SpecularEvaluation,
    SpotCone, StageWiring, TextureRead, VertexValue, View,
};
pub use fields::{CameraField, Field, LightField, LightRecordField, LightsField, MaterialField};
pub use handles::{BindingRef, InputRef, MemberRef, VaryingRef};
pub use interface::{
    ALPHA_TEXTURE_BINDING, AMBIENT_TEXTURE_BINDING, Binding, BindingKind, CAMERA_BINDING,
    CLAMP_SAMPLER_BINDING, DIFFUSE_TEXTURE_BINDING, EMISSIVE_TEXTURE_BINDING, GROUP, Interface,
    LIGHT_LISTS_BINDING, LIGHT_RECORDS_BINDING, LIGHTS_BINDING, MATERIAL_BINDING,
    NORMAL_TEXTURE_BINDING, RecordStorage, SAMPLER_BINDING, SHININESS_TEXTURE_BINDING,
    SPECULAR_TEXTURE_BINDING, UNIFORM_RECORD_CAPACITY, Varying, VaryingInterpolation, VaryingValue,
    VertexAttribute, VertexFormat, VertexInput, light_record_layout,
};
pub use layout::{Member, MemberType, StructLayout};
pub use phongc_host::texture::Encoding;

pub use phongc_check::program::Output;
pub use phongc_check::{
    Addressing, Channel, LightColorForm, LightKind, PowerForm, SpecularForm, Viewer,
};
use phongc_check::{Coefficient as CheckedCoefficient, LightSet, Model, Shader};

/// The lights an equation sums over.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Lights {
    /// These kinds, in order, each with its own uniform members.
    Baked(Vec<LightKind>),
    /// Every light of a buffer the host fills at run time (docs/language.md, "Lights at run time"), held as `storage`
    /// says.
    Dynamic(RecordStorage),
}

impl Lights {
    /// Whether no light is summed.
    pub fn is_empty(&self) -> bool {
        matches!(self, Lights::Baked(kinds) if kinds.is_empty())
    }

    /// The baked kinds, in order; none for dynamic lights.
    pub fn baked(&self) -> &[LightKind] {
        match self {
            Lights::Baked(kinds) => kinds,
            Lights::Dynamic(_) => &[],
        }
    }

    /// How the run-time lights are held, for dynamic lights.
    pub fn dynamic(&self) -> Option<RecordStorage> {
        match self {
            Lights::Baked(_) => None,
            Lights::Dynamic(storage) => Some(*storage),
        }
    }
}

/// Where a coefficient's value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coefficient {
    /// A constant folded into the code.
    Constant([f32; 3]),
    /// A member of the material uniform.
    Uniform(MaterialMember),
    /// The interpolated vertex colour times a constant.
    VertexColor([f32; 3]),
    /// A texture sampled at the interpolated UV, times a constant.
    Texture(TextureSlot, Addressing, [f32; 3]),
}

/// Which texture binding a textured coefficient reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TextureSlot {
    /// kd's texture.
    Diffuse,
    /// ka's texture, where it is not kd's file.
    Ambient,
    /// ke's texture, where it is not kd's or ka's file.
    Emissive,
    /// ks's texture, where it is not kd's, ka's or ke's file.
    Specular,
    /// The normal map: a data texture, never shared with a colour map's binding (it is
    /// bound with linear texels).
    Normal,
    /// The shininess map: a data texture, as the normal map is.
    Shininess,
    /// The opacity map: a data texture too.
    Alpha,
}

/// A data map's file and addressing.
fn data_source(map: &phongc_check::program::DataMap) -> (&std::path::Path, Addressing) {
    (&map.path, map.addressing)
}

impl TextureSlot {
    /// The texture global's name in the generated code.
    pub fn binding_name(self) -> &'static str {
        match self {
            TextureSlot::Diffuse => "diffuse_texture",
            TextureSlot::Ambient => "ambient_texture",
            TextureSlot::Emissive => "emissive_texture",
            TextureSlot::Specular => "specular_texture",
            TextureSlot::Normal => "normal_texture",
            TextureSlot::Shininess => "shininess_texture",
            TextureSlot::Alpha => "alpha_texture",
        }
    }

    /// How its texels are encoded under a scene's `output`: a colour map is sRGB-encoded
    /// (decoded when sampled) for `srgb` and read as stored for `linear`; a data map
    /// (normal, height, shininess, opacity) is linear in both.
    pub fn encoding(self, output: Output) -> Encoding {
        match (self, output) {
            (TextureSlot::Normal | TextureSlot::Shininess | TextureSlot::Alpha, _) => {
                Encoding::Linear
            }
            (_, Output::Linear) => Encoding::Linear,
            (_, Output::Srgb) => Encoding::Srgb,
        }
    }

    /// Every slot, in the order a shared file takes the first of.
    pub const ALL: [TextureSlot; 4] = [
        TextureSlot::Diffuse,
        TextureSlot::Ambient,
        TextureSlot::Emissive,
        TextureSlot::Specular,
    ];

    /// The file this slot's binding samples for `material`: its coefficient's (kd's for
    /// `Diffuse`, …), which the coefficients after it that name the same file share;
    /// `None` where that coefficient is not a texture.
    pub fn file(self, material: &phongc_check::Material) -> Option<&std::path::Path> {
        self.source(material).map(|(path, _)| path)
    }

    /// What a UV outside [0, 1] samples in this slot's texture for `material` (repeat
    /// where the slot samples nothing): what a host whose samplers belong to textures
    /// (OpenGL, WebGL2) sets on the texture.
    pub fn addressing(self, material: &phongc_check::Material) -> Addressing {
        self.source(material)
            .map_or(Addressing::Repeat, |(_, addressing)| addressing)
    }

    /// The file and addressing of the map this slot samples for `material`.
    fn source(self, material: &phongc_check::Material) -> Option<(&std::path::Path, Addressing)> {
        let coefficient = match self {
            TextureSlot::Diffuse => &material.diffuse,
            TextureSlot::Ambient => &material.ambient,
            TextureSlot::Emissive => &material.emissive,
            TextureSlot::Specular => &material.specular,
            TextureSlot::Normal => {
                let bump = material.bump_map.as_ref().map(|b| &b.map);
                return material.normal_map.as_ref().or(bump).map(data_source);
            }
            TextureSlot::Shininess => {
                return material.shininess_map.as_ref().map(|s| data_source(&s.map));
            }
            TextureSlot::Alpha => return material.alpha_map.as_ref().map(|a| data_source(&a.map)),
        };
        match coefficient {
            CheckedCoefficient::Texture {
                path, addressing, ..
            } => Some((path, *addressing)),
            _ => None,
        }
    }

    /// Its binding number.
    pub fn binding(self) -> u32 {
        match self {
            TextureSlot::Diffuse => interface::DIFFUSE_TEXTURE_BINDING,
            TextureSlot::Ambient => interface::AMBIENT_TEXTURE_BINDING,
            TextureSlot::Emissive => interface::EMISSIVE_TEXTURE_BINDING,
            TextureSlot::Specular => interface::SPECULAR_TEXTURE_BINDING,
            TextureSlot::Normal => interface::NORMAL_TEXTURE_BINDING,
            TextureSlot::Shininess => interface::SHININESS_TEXTURE_BINDING,
            TextureSlot::Alpha => interface::ALPHA_TEXTURE_BINDING,
        }
    }
}

/// The members of the material uniform (for shaders without a baked material).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MaterialMember {
    /// ke
    Emissive,
    /// ka
    Ambient,
    /// kd
    Diffuse,
    /// ks
    Specular,
}

impl MaterialMember {
    /// The member's name in the uniform struct.
    pub fn name(self) -> &'static str {
        match self {
            MaterialMember::Emissive => "emissive",
            MaterialMember::Ambient => "ambient",
            MaterialMember::Diffuse => "diffuse",
            MaterialMember::Specular => "specular",
        }
    }
}

/// The specular exponent n.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exponent {
    /// n = 0: the highlight is 1 wherever N·L > 0 (docs/language.md, "The lighting equation"), so no `pow` is emitted.
    Zero,
    /// A constant n > 0.
    Constant(f32),
    /// The material uniform's `shininess`, decided at run time.
    Uniform,
    /// A shininess map's channel (linear) times this constant.
    Texture(TextureSlot, Addressing, f32, Channel),
}

/// The specular term, when the shader has one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularTerm {
    /// ks.
    pub coefficient: Coefficient,
    /// Reflect (R·V) or halfway (N·H).
    pub form: SpecularForm,
    /// n.
    pub exponent: Exponent,
    /// How xⁿ is computed.
    pub power: PowerForm,
    /// Where V comes from.
    pub viewer: Viewer,
}

/// The stage in which the lighting equation is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Per vertex (flat, Gouraud); the colour is passed to the fragment stage.
    Vertex,
    /// Per fragment (Phong, Blinn, unlit).
    Fragment,
}

/// What one shader computes: which terms of the lighting equation (docs/language.md) it keeps and where it evaluates them.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    /// Where the equation is evaluated.
    pub stage: Stage,
    /// How the vertex-stage colour is interpolated (flat takes the provoking vertex).
    pub color_interpolation: VaryingInterpolation,
    /// ke, if non-zero.
    pub emissive: Option<Coefficient>,
    /// ka (times the scene's ambient colour), if non-zero.
    pub ambient: Option<Coefficient>,
    /// The unlit model's solid colour kd, added as is.
    pub unlit: Option<Coefficient>,
    /// kd, if non-zero and there are lights.
    pub diffuse: Option<Coefficient>,
    /// The specular term, if ks is non-zero and there are lights.
    pub specular: Option<SpecularTerm>,
    /// The lights the equation sums over; empty when no lit term remains.
    pub lights: Lights,
    /// One colour per light, or ambient, diffuse and specular colours.
    pub light_colors: LightColorForm,
    /// Two-sided lighting: back faces lit with N negated.
    pub two_sided: Option<TwoSided>,
    /// GL_SEPARATE_SPECULAR_COLOR where it changes the result (Gouraud with a specular
    /// term): the specular sum and the rest are clamped and interpolated apart.
    pub separate_specular: bool,
    /// The output alpha where a baked material's is below 1; `None`: opaque (alpha 1).
    pub alpha: Option<Alpha>,
    /// The normal or height map, for a shader lit per fragment whose (front) material
    /// has one.
    pub normal_map: Option<SurfaceMap>,
    /// Its scene's `output`: how its colour textures are encoded (their bindings) and
    /// whether the target it draws into encodes to sRGB (the manifest's `target`). The
    /// code is the same under both.
    pub output: Output,
}

/// A part of a per-vertex (flat or Gouraud) shader's colour that a colour texture
/// multiplies per fragment, as OpenGL's `GL_MODULATE` applies a texture: the vertex stage
/// sums the terms whose coefficient is that texture times a colour, the texel taken as
/// white, and the fragment stage multiplies the interpolated sum by the texel at its UV.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ModulatedPart {
    /// The texture: a colour slot (diffuse, ambient, emissive or specular).
    pub slot: TextureSlot,
    /// How it is sampled (one file read by two coefficients with two addressings is two
    /// parts).
    pub addressing: Addressing,
    /// Whether it sums the specular terms (separate specular, which sums them apart)
    /// rather than the others.
    pub specular: bool,
}

/// A map the per-pixel normal is read from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceMap {
    /// What a UV outside [0, 1] samples.
    pub addressing: Addressing,
    /// `None`: a tangent-space normal map. `Some(h)`: a height map, the normal tilted
    /// against its slope per texel of level 0 times h's scale.
    pub height: Option<Height>,
}

/// How a height map is read: the channel that holds the height, and its scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Height {
    /// The slope's factor (MTL's `-bm`).
    pub scale: f32,
    /// The channel (or the luminance) that holds the height.
    pub channel: Channel,
}

/// The alpha of a translucent or cut-out shader, per face (docs/language.md "Alpha": the
/// material's `alpha`, OpenGL's diffuse alpha).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alpha {
    /// A front face's.
    pub front: f32,
    /// A back face's (a two-sided shader's back material's; else the front's).
    pub back: f32,
    /// The opacity map both faces' alpha is multiplied by, if any.
    pub map: Option<AlphaMapTerm>,
    /// A cut-out's threshold (docs/language.md "Cut-outs"): fragments whose alpha is
    /// below it are discarded and the rest written opaque (alpha 1), the shader drawn
    /// with the opaque ones. `None`: the alpha is written, to be blended.
    pub cutoff: Option<f32>,
}

impl Alpha {
    /// Whether the host blends it (src-alpha / one-minus-src-alpha, no depth written,
    /// after the opaque shaders): translucent, not a cut-out.
    pub fn blends(&self) -> bool {
        self.cutoff.is_none()
    }
}

/// An opacity map: its addressing and the channel that holds the opacity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct AlphaMapTerm {
    /// What a UV outside [0, 1] samples.
    pub addressing: Addressing,
    /// Alpha or red.
    pub channel: Channel,
}

/// Two-sided lighting (GL_LIGHT_MODEL_TWO_SIDE): back faces are drawn and lit with N
/// negated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoSided {
    /// The back faces' own terms, where their material is not the front's; `None`: the
    /// front's terms.
    pub back: Option<FaceTerms>,
}

/// The coefficients of one side of a two-sided shader: [`Equation`]'s terms of that name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceTerms {
    /// ke, if non-zero.
    pub emissive: Option<Coefficient>,
    /// ka, if non-zero.
    pub ambient: Option<Coefficient>,
    /// The unlit model's colour.
    pub unlit: Option<Coefficient>,
    /// kd, if non-zero and lit.
    pub diffuse: Option<Coefficient>,
    /// The specular term, if ks is non-zero and lit.
    pub specular: Option<SpecularTerm>,
}

/// Everything needed to generate one shader: its equation, the interface the host
/// provides, and the equation resolved against that interface.
#[derive(Clone, Debug, PartialEq)]
pub struct LightingPlan {
    /// The output name.
    pub name: String,
    /// What the shader computes.
    pub equation: Equation,
    /// Made together with `evaluation`, whose handles point into it.
    interface: Interface,
    evaluation: Evaluation,
}

impl LightingPlan {
    /// Inputs, varyings and bindings.
    pub fn interface(&self) -> &Interface {
        &self.interface
    }

    /// The equation with a handle into [`LightingPlan::interface`] for every value it
    /// reads: what the code generator follows.
    pub fn evaluation(&self) -> &Evaluation {
        &self.evaluation
    }

    /// A key that is equal for two plans exactly when they generate the same code.
    pub fn variant_key(&self) -> String {
        key::variant_key(self)
    }

    /// The loop over run-time lights, for a shader with dynamic lights.
    pub fn dynamic_lights(&self) -> Option<DynamicLights> {
        let lit = self.evaluation.lit.as_ref()?;
        lit.lights.iter().find_map(|light| match light {
            LightEvaluation::Dynamic(lights) => Some(*lights),
            _ => None,
        })
    }

    /// The same shader with its dynamic lights held as `storage` says (the GLSL targets'
    /// [`RecordStorage::Uniform`]); `None` for a shader without dynamic lights, which
    /// every target takes as it is.
    pub fn with_record_storage(&self, storage: RecordStorage) -> Option<LightingPlan> {
        self.equation.lights.dynamic()?;
        let mut equation = self.equation.clone();
        equation.lights = Lights::Dynamic(storage);
        let (interface, evaluation) = evaluation::wire(&equation);
        Some(LightingPlan {
            name: self.name.clone(),
            equation,
            interface,
            evaluation,
        })
    }
}

impl Equation {
    /// Whether any per-light term is evaluated (so normals are needed).
    pub fn is_lit(&self) -> bool {
        !self.lights.is_empty()
    }

    /// The back faces' own terms, if they have any.
    pub fn back(&self) -> Option<&FaceTerms> {
        self.two_sided.as_ref().and_then(|t| t.back.as_ref())
    }

    /// The specular term of either side (the form, viewer and power are the shader's, the
    /// same on both).
    pub fn any_specular(&self) -> Option<SpecularTerm> {
        self.specular
            .or_else(|| self.back().and_then(|b| b.specular))
    }

    /// Whether either side has a diffuse term.
    pub fn any_diffuse(&self) -> bool {
        self.diffuse.is_some() || self.back().is_some_and(|b| b.diffuse.is_some())
    }

    /// Whether either side has an ambient term.
    pub fn any_ambient(&self) -> bool {
        self.ambient.is_some() || self.back().is_some_and(|b| b.ambient.is_some())
    }

    /// Whether the world-space position is needed by the equation.
    pub fn needs_position(&self) -> bool {
        self.has_positional_light()
            || self
                .any_specular()
                .is_some_and(|s| s.viewer == Viewer::Local)
    }

    /// Whether a light's L depends on the surface point (a point or spot light).
    fn has_positional_light(&self) -> bool {
        match &self.lights {
            Lights::Baked(kinds) => kinds.iter().any(|k| k.is_positional()),
            Lights::Dynamic(_) => true,
        }
    }

    /// Whether each light reflects its own ambient colour (ka · ambient_l).
    pub fn has_light_ambient(&self) -> bool {
        self.light_colors == LightColorForm::Separate && self.any_ambient()
    }

    /// The parts of a per-vertex shader's colour that a colour texture multiplies per
    /// fragment, in order (the plain part, the terms no texture multiplies, is the
    /// `color` varying's); none for a shader evaluated per fragment.
    pub fn modulated_parts(&self) -> Vec<ModulatedPart> {
        if self.stage != Stage::Vertex {
            return Vec::new();
        }
        let back = self.back().copied();
        let others = [
            self.emissive,
            self.ambient,
            self.diffuse,
            back.and_then(|b| b.emissive),
            back.and_then(|b| b.ambient),
            back.and_then(|b| b.diffuse),
        ]
        .map(|c| (c, false));
        let specular = [
            self.specular.map(|s| s.coefficient),
            back.and_then(|b| b.specular).map(|s| s.coefficient),
        ]
        .map(|c| (c, self.separate_specular));
        let mut parts: Vec<ModulatedPart> = others
            .into_iter()
            .chain(specular)
            .filter_map(|(c, specular)| match c {
                Some(Coefficient::Texture(slot, addressing, _)) => Some(ModulatedPart {
                    slot,
                    addressing,
                    specular,
                }),
                _ => None,
            })
            .collect();
        // The specular parts last; by binding, repeating before clamping.
        parts.sort_by_key(|p| (p.specular, p.slot, p.addressing));
        parts.dedup();
        parts
    }

    /// Whether a per-vertex shader's fragment stage samples a texture (an opacity map, a
    /// modulated part), so that its vertex stage passes the UV on.
    pub fn passes_uv_on(&self) -> bool {
        self.stage == Stage::Vertex
            && (self.alpha_map().is_some() || !self.modulated_parts().is_empty())
    }

    /// Every coefficient the shader evaluates, on either side.
    fn coefficients(&self) -> impl Iterator<Item = Coefficient> {
        let back = self.back().copied();
        [
            self.emissive,
            self.ambient,
            self.unlit,
            self.diffuse,
            self.specular.map(|s| s.coefficient),
            back.and_then(|b| b.emissive),
            back.and_then(|b| b.ambient),
            back.and_then(|b| b.unlit),
            back.and_then(|b| b.diffuse),
            back.and_then(|b| b.specular).map(|s| s.coefficient),
        ]
        .into_iter()
        .flatten()
    }

    /// Whether H is the same everywhere for directional lights: halfway form with an
    /// infinite viewer. The host then passes it per light (`light<i>_halfway`).
    pub fn halfway_is_constant(&self) -> bool {
        self.any_specular()
            .is_some_and(|s| s.form == SpecularForm::Halfway && s.viewer == Viewer::Infinite)
    }

    /// Whether a specular term reads V: the reflect form always; the halfway form unless
    /// every light's H is the same everywhere.
    pub fn reads_view(&self) -> bool {
        self.any_specular().is_some_and(|s| {
            s.form == SpecularForm::Reflect
                || !self.halfway_is_constant()
                || self.has_positional_light()
        })
    }

    /// Whether the mesh's vertex colour is read.
    pub fn needs_vertex_color(&self) -> bool {
        self.coefficients()
            .any(|c| matches!(c, Coefficient::VertexColor(_)))
    }

    /// The texture slots read, in binding order.
    pub fn textures(&self) -> Vec<TextureSlot> {
        let mut slots: Vec<TextureSlot> = self
            .coefficients()
            .filter_map(|c| match c {
                Coefficient::Texture(slot, ..) => Some(slot),
                _ => None,
            })
            .collect();
        slots.extend(self.normal_map.map(|_| TextureSlot::Normal));
        slots.extend(self.shininess_maps().map(|_| TextureSlot::Shininess));
        slots.extend(self.alpha_map().map(|_| TextureSlot::Alpha));
        slots.sort_by_key(|s| s.binding());
        slots.dedup();
        slots
    }

    /// The samplers the textures read with: repeating first, then clamping.
    pub fn samplers(&self) -> Vec<Addressing> {
        let mut samplers: Vec<Addressing> = self
            .coefficients()
            .filter_map(|c| match c {
                Coefficient::Texture(_, addressing, _) => Some(addressing),
                _ => None,
            })
            .chain(self.normal_map.map(|m| m.addressing))
            .chain(self.shininess_maps())
            .chain(self.alpha_map().map(|a| a.addressing))
            .collect();
        samplers.sort_by_key(|a| *a != Addressing::Repeat);
        samplers.dedup();
        samplers
    }

    /// The opacity map, if any.
    pub fn alpha_map(&self) -> Option<AlphaMapTerm> {
        self.alpha.and_then(|a| a.map)
    }

    /// The addressing of each face's shininess map.
    fn shininess_maps(&self) -> impl Iterator<Item = Addressing> {
        let back = self.back().and_then(|b| b.specular);
        self.specular
            .into_iter()
            .chain(back)
            .filter_map(|s| match s.exponent {
                Exponent::Texture(_, addressing, ..) => Some(addressing),
                _ => None,
            })
    }

    /// Whether the mesh's texture coordinates are read.
    pub fn needs_uv(&self) -> bool {
        !self.textures().is_empty()
    }

    /// Whether the material uniform is read.
    pub fn needs_material_uniform(&self) -> bool {
        self.coefficients()
            .any(|c| matches!(c, Coefficient::Uniform(_)))
            || self
                .any_specular()
                .is_some_and(|s| s.exponent == Exponent::Uniform)
    }
}

fn to_f32(c: [f64; 3]) -> [f32; 3] {
    c.map(|x| x as f32)
}

/// The plan's form of a baked coefficient; `slot` is the texture binding it would read.
fn baked(c: &CheckedCoefficient, slot: TextureSlot) -> Option<Coefficient> {
    if c.factor() == [0.0; 3] {
        return None;
    }
    Some(match c {
        CheckedCoefficient::Constant(rgb) => Coefficient::Constant(to_f32(*rgb)),
        CheckedCoefficient::VertexColor(rgb) => Coefficient::VertexColor(to_f32(*rgb)),
        CheckedCoefficient::Texture {
            scale, addressing, ..
        } => Coefficient::Texture(slot, *addressing, to_f32(*scale)),
    })
}

/// The binding the coefficient of `slot` reads its texture from: the first of kd, ka, ke
/// and ks (in that order) that names the same file, so that one file is one binding (and
/// one upload) however many coefficients sample it.
fn texture_slot(material: &phongc_check::Material, slot: TextureSlot) -> TextureSlot {
    let file = slot.file(material);
    TextureSlot::ALL
        .into_iter()
        .find(|s| file.is_some() && s.file(material) == file)
        .unwrap_or(slot)
}

/// The coefficients of `material` (`None`: the material uniform) as `shader` evaluates
/// them: zero terms dropped, lit terms only with lights.
fn face_terms(shader: &Shader, material: Option<&phongc_check::Material>) -> FaceTerms {
    let has_lights = !shader.lights.is_empty() && shader.model != Model::Unlit;
    let (emissive, ambient, diffuse, specular_coefficient, exponent) = match material {
        Some(m) => (
            baked(&m.emissive, texture_slot(m, TextureSlot::Emissive)),
            baked(&m.ambient, texture_slot(m, TextureSlot::Ambient)),
            baked(&m.diffuse, TextureSlot::Diffuse),
            baked(&m.specular, texture_slot(m, TextureSlot::Specular)),
            match &m.shininess_map {
                _ if m.shininess == 0.0 => Exponent::Zero,
                Some(map) => Exponent::Texture(
                    TextureSlot::Shininess,
                    map.map.addressing,
                    m.shininess as f32,
                    map.channel,
                ),
                None => Exponent::Constant(m.shininess as f32),
            },
        ),
        None => (
            Some(Coefficient::Uniform(MaterialMember::Emissive)),
            Some(Coefficient::Uniform(MaterialMember::Ambient)),
            Some(Coefficient::Uniform(MaterialMember::Diffuse)),
            Some(Coefficient::Uniform(MaterialMember::Specular)),
            Exponent::Uniform,
        ),
    };
    let unlit = shader.model == Model::Unlit;
    FaceTerms {
        emissive,
        ambient: if unlit { None } else { ambient },
        unlit: if unlit { diffuse } else { None },
        diffuse: if has_lights && !unlit { diffuse } else { None },
        specular: specular_coefficient
            .filter(|_| has_lights)
            .map(|coefficient| SpecularTerm {
                coefficient,
                form: shader.specular,
                exponent,
                // Repeated squaring needs n when the code is generated: a shininess map's
                // n is raised exactly (the reference does the same).
                power: match exponent {
                    Exponent::Texture(..) if shader.power == PowerForm::Squaring => {
                        PowerForm::Exact
                    }
                    _ => shader.power,
                },
                viewer: shader.viewer,
            }),
    }
}

/// The map `material`'s per-pixel normal is read from: its normal map, else its height map.
fn surface_map(material: &phongc_check::Material) -> Option<SurfaceMap> {
    match (&material.normal_map, &material.bump_map) {
        (Some(n), _) => Some(SurfaceMap {
            addressing: n.addressing,
            height: None,
        }),
        (None, Some(b)) => Some(SurfaceMap {
            addressing: b.map.addressing,
            height: Some(Height {
                scale: b.scale as f32,
                channel: b.channel,
            }),
        }),
        (None, None) => None,
    }
}

/// The output alpha: a baked material's (a shader without one is opaque), per face; with
/// a cutoff, the test, where some fragment can fail it.
fn alpha(shader: &Shader) -> Option<Alpha> {
    let front = shader.material.as_ref().map_or(1.0, |m| m.alpha) as f32;
    let back = match (&shader.back_material, shader.two_sided) {
        (Some(m), true) => m.alpha as f32,
        _ => front,
    };
    let map = shader
        .material
        .as_ref()
        .and_then(|m| m.alpha_map.as_ref())
        .map(|a| AlphaMapTerm {
            addressing: a.map.addressing,
            channel: a.channel,
        });
    let cutoff = shader
        .material
        .as_ref()
        .and_then(|m| m.alpha_cutoff)
        .map(|c| c as f32);
    let needed = match cutoff {
        // Without a map, every fragment's alpha is the face's: all kept or all discarded.
        Some(c) => map.is_some() || front < c || back < c,
        None => front < 1.0 || back < 1.0 || map.is_some(),
    };
    needed.then_some(Alpha {
        front,
        back,
        map,
        cutoff,
    })
}

/// Plans a checked shader; dynamic lights are read from a storage buffer (WGSL, SPIR-V,
/// MSL, HLSL).
pub fn plan(shader: &Shader) -> LightingPlan {
    plan_with(shader, RecordStorage::Storage)
}

/// Plans a checked shader whose dynamic lights are held as `storage` says: the GLSL
/// targets take [`RecordStorage::Uniform`], having no storage buffers below GLSL 4.30
/// and none in WebGL2. A shader with baked lights plans the same either way.
pub fn plan_with(shader: &Shader, storage: RecordStorage) -> LightingPlan {
    let has_lights = !shader.lights.is_empty() && shader.model != Model::Unlit;
    let front = face_terms(shader, shader.material.as_ref());
    let two_sided = shader.two_sided.then(|| TwoSided {
        back: shader
            .back_material
            .as_ref()
            .map(|m| face_terms(shader, Some(m))),
    });
    let back = two_sided.and_then(|t| t.back);
    let reflects = |t: &FaceTerms| t.diffuse.is_some() || t.specular.is_some();
    let ambient_anywhere = front.ambient.is_some() || back.is_some_and(|b| b.ambient.is_some());
    let light_ambient =
        has_lights && shader.light_colors == LightColorForm::Separate && ambient_anywhere;
    let lights = if reflects(&front) || back.as_ref().is_some_and(reflects) || light_ambient {
        match &shader.lights {
            LightSet::Baked(kinds) => Lights::Baked(kinds.clone()),
            LightSet::Dynamic => Lights::Dynamic(storage),
        }
    } else {
        Lights::Baked(Vec::new())
    };
    // Without lights there are no light colours to take.
    let light_colors = if lights.is_empty() {
        LightColorForm::Single
    } else {
        shader.light_colors
    };
    let equation =
        Equation {
            stage: match shader.model {
                Model::Flat | Model::Gouraud => Stage::Vertex,
                Model::Phong | Model::Blinn | Model::Unlit => Stage::Fragment,
            },
            color_interpolation: if shader.model == Model::Flat {
                VaryingInterpolation::Flat
            } else {
                VaryingInterpolation::Perspective
            },
            emissive: front.emissive,
            ambient: front.ambient,
            unlit: front.unlit,
            diffuse: front.diffuse,
            specular: front.specular,
            lights: lights.clone(),
            light_colors,
            two_sided,
            // GL_SEPARATE_SPECULAR_COLOR changes only Gouraud, and only with a specular term.
            separate_specular: shader.separate_specular
                && shader.model == Model::Gouraud
                && (front.specular.is_some() || back.is_some_and(|b| b.specular.is_some())),
            alpha: alpha(shader),
            // Only a per-fragment lit model has a normal to perturb; the front material's map
            // serves both faces (a back face is lit with the perturbed normal negated).
            normal_map: shader.material.as_ref().and_then(surface_map).filter(|_| {
                matches!(shader.model, Model::Phong | Model::Blinn) && !lights.is_empty()
            }),
            output: shader.output,
        };
    let (interface, evaluation) = evaluation::wire(&equation);
    LightingPlan {
        name: shader.name.clone(),
        equation,
        interface,
        evaluation,
    }
}

#[cfg(test)]
mod tests;
