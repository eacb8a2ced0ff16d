//! The checked program: every name resolved, every value typed, in range and folded to a
//! constant. Later stages never see syntax or report user errors.

use phongc_front::Span;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A linear RGB triple; components are ≥ 0 (they may exceed 1 for bright lights).
pub type Rgb = [f64; 3];

/// A 3-component vector (positions, directions).
pub type Vec3 = [f64; 3];

/// Everything a set of `.phong` files defines, with the built-in library.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Program {
    /// Every material, built-in ones first, each with inheritance applied.
    pub materials: Vec<Material>,
    /// The `shader` blocks, in source order. A scene object's shader is not stored but
    /// derived from the object when asked for ([`Program::shaders`]), so that it cannot
    /// disagree with the object.
    pub declared_shaders: Vec<Shader>,
    /// Every scene.
    pub scenes: Vec<Scene>,
}

impl Program {
    /// The material called `name`.
    pub fn material(&self, name: &str) -> Option<&Material> {
        self.materials.iter().find(|m| m.name == name)
    }

    /// The scene called `name`.
    pub fn scene(&self, name: &str) -> Option<&Scene> {
        self.scenes.iter().find(|s| s.name == name)
    }

    /// How many shaders the program generates: one per `shader` block and one per scene
    /// object.
    pub fn shader_count(&self) -> usize {
        self.declared_shaders.len() + self.scenes.iter().map(|s| s.objects.len()).sum::<usize>()
    }

    /// The place of object `object` of scene `scene` (indices into `scenes` and its
    /// `objects`) in [`Program::shaders`]' order.
    pub fn object_shader_index(&self, scene: usize, object: usize) -> usize {
        let before: usize = self.scenes[..scene].iter().map(|s| s.objects.len()).sum();
        self.declared_shaders.len() + before + object
    }

    /// Every shader the program generates, in program order: the `shader` blocks, then
    /// each scene's objects' shaders ([`Scene::object_shader`]).
    pub fn shaders(&self) -> impl Iterator<Item = Shader> + '_ {
        self.declared_shaders.iter().cloned().chain(
            self.scenes
                .iter()
                .flat_map(|scene| scene.objects.iter().map(|o| scene.object_shader(o))),
        )
    }

    /// The shaders at `range` of [`Program::shaders`]' order, deriving only those.
    pub fn shaders_in(&self, range: std::ops::Range<usize>) -> Vec<Shader> {
        let mut shaders = Vec::with_capacity(range.len());
        let declared = self.declared_shaders.len();
        let end = range.end.min(declared);
        shaders.extend(
            self.declared_shaders
                .get(range.start.min(end)..end)
                .unwrap_or_default()
                .iter()
                .cloned(),
        );
        let mut first = declared;
        for scene in &self.scenes {
            let objects = first..first + scene.objects.len();
            let (start, end) = (range.start.max(objects.start), range.end.min(objects.end));
            if start < end {
                shaders.extend(
                    scene.objects[start - first..end - first]
                        .iter()
                        .map(|o| scene.object_shader(o)),
                );
            }
            first = objects.end;
        }
        shaders
    }
}

/// A material's coefficients, inheritance applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Its name.
    pub name: String,
    /// Whether it comes from the built-in library.
    pub builtin: bool,
    /// ke.
    pub emissive: Coefficient,
    /// ka.
    pub ambient: Coefficient,
    /// kd.
    pub diffuse: Coefficient,
    /// ks.
    pub specular: Coefficient,
    /// n, ≥ 0.
    pub shininess: f64,
    /// Opacity in [0, 1], 1 opaque (docs/language.md, "A tour of the language"; OpenGL's diffuse alpha).
    pub alpha: f64,
    /// The tangent-space normal map that perturbs the shading normal, if any: each texel
    /// a direction in the frame of the mesh's MikkTSpace tangent (red), bitangent (green,
    /// up the image) and normal (blue), stored linearly as 0.5 + 0.5 · n.
    pub normal_map: Option<DataMap>,
    /// The height map that perturbs the shading normal where there is no normal map.
    pub bump_map: Option<BumpMap>,
    /// The map the opacity is read from, if any: alpha = `alpha` × its channel (MTL's
    /// `map_d`, multiplied by `d`), per fragment in every model.
    pub alpha_map: Option<ScalarMap>,
    /// A cut-out's threshold c in [0, 1] (`alpha_cutoff`, docs/language.md "Cut-outs"): a
    /// fragment whose alpha is below c is discarded and the rest drawn opaque, with depth
    /// written (OpenGL's `glAlphaFunc(GL_GEQUAL, c)`, glTF's `MASK`). `None`: alpha blends.
    pub alpha_cutoff: Option<f64>,
    /// The map n is read from, if any: n = `shininess` × its channel (red unless one is
    /// named; linear; MTL's `map_Ns`, multiplied by `Ns`).
    pub shininess_map: Option<ScalarMap>,
}

/// A map of one number per texel: an opacity map (docs/language.md, "Real assets", MTL's `map_d`) or a shininess
/// map (`map_Ns`), read from one channel of the image.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarMap {
    /// The image, read linearly.
    pub map: DataMap,
    /// Which channel holds the number.
    pub channel: Channel,
}

/// The former name of [`ScalarMap`], when only opacity maps read one channel.
#[deprecated(
    since = "0.1.0",
    note = "renamed `ScalarMap`: shininess maps read one channel too"
)]
pub type AlphaMap = ScalarMap;

/// The former name of [`Channel`].
#[deprecated(
    since = "0.1.0",
    note = "renamed `Channel`: shininess maps read one channel too"
)]
pub type AlphaChannel = Channel;

/// The channel of an RGBA texel a scalar map reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    /// The image's alpha (`alpha = texture(…)`; an MTL `map_d` image with transparency;
    /// `-imfchan m`).
    Alpha,
    /// Its red channel: a grey mask without an alpha channel (MTL's scalar `map_d`,
    /// `texture(…, red)`), and a shininess map unless another is named.
    Red,
    /// Its green channel (`-imfchan g`, `texture(…, green)`).
    Green,
    /// Its blue channel (`-imfchan b`, `texture(…, blue)`).
    Blue,
    /// Its luminance (`-imfchan l`, `texture(…, luminance)`), as Bourke's MTL reads a
    /// scalar or bump map by default: [`Channel::LUMINANCE`] weighs R, G and B; a grey
    /// map's luminance is its grey.
    Luminance,
}

impl Channel {
    /// The weights of R, G and B in [`Channel::Luminance`]: Rec. 709's (sRGB's
    /// primaries), applied to the texels as stored, as Blender turns an image into a
    /// number. They sum to 1.
    pub const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

    /// The channel's index in an RGBA texel; none for the luminance, which weighs three.
    pub fn component(self) -> Option<usize> {
        match self {
            Channel::Red => Some(0),
            Channel::Green => Some(1),
            Channel::Blue => Some(2),
            Channel::Alpha => Some(3),
            Channel::Luminance => None,
        }
    }

    /// Its name in the language (`texture("mask.png", red)`) and the manifest.
    pub fn keyword(self) -> &'static str {
        match self {
            Channel::Red => "red",
            Channel::Green => "green",
            Channel::Blue => "blue",
            Channel::Alpha => "alpha",
            Channel::Luminance => "luminance",
        }
    }

    /// Every channel: RGBA order, then the luminance.
    pub const ALL: [Channel; 5] = [
        Channel::Red,
        Channel::Green,
        Channel::Blue,
        Channel::Alpha,
        Channel::Luminance,
    ];
}

/// A height map (docs/language.md, "Real assets", MTL's `bump` with `-bm`): one channel, linear, is a height
/// along the normal; the normal tilts against its slope per unit of UV, times `scale`.
#[derive(Clone, Debug, PartialEq)]
pub struct BumpMap {
    /// The image.
    pub map: DataMap,
    /// The height's scale.
    pub scale: f64,
    /// The channel that holds the height: red in the language unless another is named,
    /// the luminance in MTL unless `-imfchan` names another (Bourke's default).
    pub channel: Channel,
}

/// A data texture (docs/language.md, "Real assets"): linear texels, not a colour.
#[derive(Clone, Debug, PartialEq)]
pub struct DataMap {
    /// The image file.
    pub path: Arc<Path>,
    /// What a UV outside [0, 1] samples.
    pub addressing: Addressing,
}

impl Material {
    /// Its colour coefficients: ke, ka, kd, ks.
    pub fn coefficients(&self) -> [&Coefficient; 4] {
        [&self.emissive, &self.ambient, &self.diffuse, &self.specular]
    }

    /// Its data maps (read linearly): the normal, shininess, height and opacity maps it
    /// has.
    pub fn data_maps(&self) -> impl Iterator<Item = &DataMap> {
        let bump = self.bump_map.as_ref().map(|b| &b.map);
        let alpha = self.alpha_map.as_ref().map(|a| &a.map);
        let shininess = self.shininess_map.as_ref().map(|s| &s.map);
        self.normal_map
            .iter()
            .chain(shininess)
            .chain(bump)
            .chain(alpha)
    }

    /// Whether it samples a texture: a colour map or a data map.
    pub fn is_textured(&self) -> bool {
        self.data_maps().next().is_some()
            || self
                .coefficients()
                .into_iter()
                .any(|c| matches!(c, Coefficient::Texture { .. }))
    }
}

/// A colour coefficient that may come from the mesh's per-vertex colour or a texture.
#[derive(Clone, Debug, PartialEq)]
pub enum Coefficient {
    /// A constant colour.
    Constant(Rgb),
    /// The vertex colour times a constant colour.
    VertexColor(Rgb),
    /// A texture sampled at the mesh's UVs, times a constant colour.
    Texture {
        /// The image file (PNG, JPEG or TGA), resolved relative to the file that names it.
        path: Arc<Path>,
        /// The constant colour it is multiplied by.
        scale: Rgb,
        /// What a UV outside [0, 1] samples.
        addressing: Addressing,
    },
}

/// What a texture coordinate outside [0, 1] samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Addressing {
    /// The texture repeats (the language's, and MTL's, default).
    #[default]
    Repeat,
    /// The edge texels extend (MTL's `-clamp on`).
    ClampToEdge,
}

impl Coefficient {
    /// The constant colour factor: the colour itself, or what the vertex colour or the
    /// texture is multiplied by.
    pub fn factor(&self) -> Rgb {
        match self {
            Coefficient::Constant(c) | Coefficient::VertexColor(c) => *c,
            Coefficient::Texture { scale, .. } => *scale,
        }
    }
}

/// The lighting models of docs/language.md, "The lighting equation".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    /// Once per triangle, at the provoking vertex.
    Flat,
    /// Once per vertex, colours interpolated.
    Gouraud,
    /// Once per pixel, normals interpolated.
    Phong,
    /// Phong with the halfway vector by default.
    Blinn,
    /// Emissive plus diffuse, no lights.
    Unlit,
}

impl Model {
    /// Whether the equation is evaluated per pixel (Phong, Blinn-Phong): a dynamic
    /// shader of it reads its cluster's light list; the per-vertex models read their
    /// object's.
    pub fn is_per_pixel(self) -> bool {
        matches!(self, Model::Phong | Model::Blinn)
    }
}

/// How the specular term is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SpecularForm {
    /// max(0, R·V)^n.
    Reflect,
    /// max(0, N·H)^n.
    Halfway,
}

/// How xⁿ of the specular term is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PowerForm {
    /// `pow(x, n)`.
    #[default]
    Exact,
    /// Repeated squaring: multiplications for the integer nearest n (exact for an integer
    /// shininess; needs n known when the shader is generated).
    Squaring,
    /// Schlick's approximation x / (n − n·x + x): one division, no `pow`.
    Schlick,
}

/// The kinds of light a shader handles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightKind {
    /// The same direction everywhere.
    Directional,
    /// At a position, attenuated with distance.
    Point {
        /// Whether a `range` windows its attenuation to exactly zero (docs/language.md,
        /// "The lighting equation").
        windowed: bool,
    },
    /// A point light limited to a cone (GL's spot cutoff other than 180).
    Spot {
        /// As for a point light.
        windowed: bool,
    },
}

impl LightKind {
    /// A point light without a range: OpenGL's.
    pub const POINT: LightKind = LightKind::Point { windowed: false };
    /// A spot light without a range: OpenGL's.
    pub const SPOT: LightKind = LightKind::Spot { windowed: false };

    /// Whether the light is at a position (point or spot), so L depends on the surface.
    pub fn is_positional(self) -> bool {
        !matches!(self, LightKind::Directional)
    }

    /// Whether a range windows the light's attenuation.
    pub fn is_windowed(self) -> bool {
        matches!(
            self,
            LightKind::Point { windowed: true } | LightKind::Spot { windowed: true }
        )
    }

    /// Whether the light has a cone.
    pub fn is_spot(self) -> bool {
        matches!(self, LightKind::Spot { .. })
    }
}

/// Which lights a shader sums over.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum LightSet {
    /// Lights baked into the shader: these kinds, in order, at most [`crate::MAX_LIGHTS`].
    Baked(Vec<LightKind>),
    /// Any number of lights of every kind, read from a buffer at run time (docs/language.md, "Lights at run time"):
    /// the shader does not depend on them.
    Dynamic,
}

impl LightSet {
    /// Whether the shader sums over no light at all.
    pub fn is_empty(&self) -> bool {
        matches!(self, LightSet::Baked(kinds) if kinds.is_empty())
    }

    /// The baked kinds; none for dynamic lights.
    pub fn baked(&self) -> &[LightKind] {
        match self {
            LightSet::Baked(kinds) => kinds,
            LightSet::Dynamic => &[],
        }
    }
}

/// How a shader takes its lights' colours (docs/language.md, "A tour of the language").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LightColorForm {
    /// One colour per light, for diffuse and specular (the lecture's `color_l`).
    #[default]
    Single,
    /// Ambient, diffuse and specular colours per light (GL_AMBIENT, GL_DIFFUSE,
    /// GL_SPECULAR).
    Separate,
}

/// Where the viewer is for V.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Viewer {
    /// V = normalize(eye − P).
    Local,
    /// V = normalize(eye − target), the same everywhere.
    Infinite,
}

/// Why a shader exists.
#[derive(Clone, Debug, PartialEq)]
pub enum ShaderOrigin {
    /// A `shader` block.
    Declared,
    /// An object of a scene.
    SceneObject {
        /// The scene's name.
        scene: String,
        /// The object's name.
        object: String,
    },
}

/// One shader to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct Shader {
    /// Its output name: the `shader` block's name, or `<scene>.<object>`.
    pub name: String,
    /// Where it comes from.
    pub origin: ShaderOrigin,
    /// The baked material, or `None` for coefficients from a uniform buffer.
    pub material: Option<Material>,
    /// The lighting model.
    pub model: Model,
    /// The specular form (meaningless for `unlit`).
    pub specular: SpecularForm,
    /// How the specular power is computed.
    pub power: PowerForm,
    /// The lights it handles: baked kinds, or dynamic.
    pub lights: LightSet,
    /// How its lights' colours are given (always separate for dynamic lights).
    pub light_colors: LightColorForm,
    /// Whether back faces are drawn and lit, with N negated (GL_LIGHT_MODEL_TWO_SIDE).
    pub two_sided: bool,
    /// The back faces' material where it is not the front's (only when two-sided).
    pub back_material: Option<Material>,
    /// Whether the specular sum is kept apart from the rest until the fragment stage
    /// (GL_SEPARATE_SPECULAR_COLOR): for Gouraud, each is clamped and interpolated alone.
    pub separate_specular: bool,
    /// The viewer.
    pub viewer: Viewer,
    /// How its colour textures are read and its image stored: its scene's `output`
    /// ([`Output::Linear`] outside a scene).
    pub output: Output,
    /// Where it is defined.
    pub span: Span,
}

/// How a scene's colours are stored (docs/language.md, "Colour"): what a colour texture's
/// texels mean and what the image's values are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Output {
    /// Colour textures are read as stored and I is written as it is: OpenGL with
    /// `GL_RGBA8` textures and a plain framebuffer, the classic look.
    #[default]
    Linear,
    /// Colour textures are decoded from sRGB to linear light before filtering, the
    /// equation is evaluated in linear light, and I is encoded to sRGB (IEC 61966-2-1)
    /// when it is stored: OpenGL with `GL_SRGB8_ALPHA8` and `GL_FRAMEBUFFER_SRGB`, the
    /// look of Blender, three.js and Bevy.
    Srgb,
}

/// A scene to render.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Its name.
    pub name: String,
    /// The ambient colour.
    pub ambient: Rgb,
    /// The background colour.
    pub background: Rgb,
    /// The viewer mode of every object's shader.
    pub viewer: Viewer,
    /// How its colour textures are read and its image stored (`output`).
    pub output: Output,
    /// The camera.
    pub camera: Camera,
    /// The lights, in order; at most [`crate::MAX_SCENE_LIGHTS`].
    pub lights: Vec<Light>,
    /// How much of a pixel, in 8-bit levels, a dynamic shader's light list may leave out
    /// of the lights without a range ([`crate::DEFAULT_LIGHT_BUDGET`] unless the scene
    /// says; 0: none is ever left out).
    pub light_budget: f64,
    /// The objects, in order.
    pub objects: Vec<Object>,
    /// Where it is defined.
    pub span: Span,
}

/// A perspective camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Where the eye is.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// Which way is up; not parallel to the view direction.
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_degrees: f64,
    /// Near plane distance, > 0.
    pub near: f64,
    /// Far plane distance, > near.
    pub far: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: [0.0, 0.0, 3.0],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov_degrees: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

/// A light of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// Its name.
    pub name: String,
    /// Its colours.
    pub colors: LightColors,
    /// What kind of light it is, with its geometry.
    pub source: LightSource,
    /// Its `range` R, where the scene gives one: its attenuation is multiplied by the
    /// window clamp(1 − (d/R)⁴, 0, 1)², so it adds exactly nothing from R on. `None`:
    /// OpenGL's light, which reaches everywhere.
    pub range: Option<f64>,
}

impl Light {
    /// The kind, for the shaders that handle this light.
    pub fn kind(&self) -> LightKind {
        let windowed = self.range.is_some();
        match self.source {
            LightSource::Directional { .. } => LightKind::Directional,
            LightSource::Point { spot: None, .. } => LightKind::Point { windowed },
            LightSource::Point { spot: Some(_), .. } => LightKind::Spot { windowed },
        }
    }
}

/// A light's ambient, diffuse and specular colours (GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightColors {
    /// Reflected by ka wherever the light reaches (attenuated, in the cone).
    pub ambient: Rgb,
    /// Reflected by kd.
    pub diffuse: Rgb,
    /// Reflected by ks.
    pub specular: Rgb,
}

impl LightColors {
    /// `color = c`: diffuse and specular c, ambient black.
    pub fn single(color: Rgb) -> Self {
        LightColors {
            ambient: [0.0; 3],
            diffuse: color,
            specular: color,
        }
    }

    /// The one colour, when these are `color = c`'s.
    pub fn as_single(&self) -> Option<Rgb> {
        (self.ambient == [0.0; 3] && self.diffuse == self.specular).then_some(self.diffuse)
    }

    /// The form a shader needs to take these colours.
    pub fn form(&self) -> LightColorForm {
        match self.as_single() {
            Some(_) => LightColorForm::Single,
            None => LightColorForm::Separate,
        }
    }
}

/// A spot light's cone (GL_SPOT_DIRECTION, GL_SPOT_CUTOFF, GL_SPOT_EXPONENT).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// The cone's axis, non-zero (not necessarily unit).
    pub direction: Vec3,
    /// Half the cone's angle in degrees, in [0, 90].
    pub cutoff_degrees: f64,
    /// How light falls off towards the cone's edge, in [0, 128].
    pub exponent: f64,
}

/// A light's geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightSource {
    /// Shines along `direction` (non-zero) everywhere.
    Directional {
        /// The direction the light travels.
        direction: Vec3,
    },
    /// Shines from `position`, attenuated by 1 / (c + l·d + q·d²), in a cone if it is a
    /// spot light.
    Point {
        /// Where it is.
        position: Vec3,
        /// (c, l, q), each ≥ 0, not all zero.
        attenuation: Vec3,
        /// The cone; `None` shines everywhere (GL's cutoff 180).
        spot: Option<Spot>,
    },
}

impl Scene {
    /// The shader that draws `object` of this scene, as every stage must derive it:
    /// named [`object_shader_name`], with the object's material, model, specular and
    /// power forms and the scene's light kinds and viewer.
    pub fn object_shader(&self, object: &Object) -> Shader {
        Shader {
            name: object_shader_name(&self.name, &object.name),
            origin: ShaderOrigin::SceneObject {
                scene: self.name.clone(),
                object: object.name.clone(),
            },
            material: Some(object.material.clone()),
            model: object.model,
            specular: object.specular,
            power: object.power,
            lights: if object.dynamic_lights {
                LightSet::Dynamic
            } else {
                LightSet::Baked(self.lights.iter().map(Light::kind).collect())
            },
            light_colors: if object.dynamic_lights
                || self
                    .lights
                    .iter()
                    .any(|l| l.colors.form() == LightColorForm::Separate)
            {
                LightColorForm::Separate
            } else {
                LightColorForm::Single
            },
            viewer: self.viewer,
            output: self.output,
            two_sided: object.two_sided,
            back_material: object.back_material.clone(),
            separate_specular: object.separate_specular,
            span: self.span,
        }
    }
}

/// The name of the shader of object `object` of scene `scene`: `<scene>.<object>`.
pub fn object_shader_name(scene: &str, object: &str) -> String {
    format!("{scene}.{object}")
}

impl Object {
    /// Whether it is drawn blended, after the opaque objects: a material (front or back)
    /// with alpha below 1, or an opacity map drawn, where it is not a cut-out.
    pub fn is_translucent(&self) -> bool {
        !self.is_cutout()
            && (self.alpha_mapped()
                || self.material.alpha < 1.0
                || self.back_material.as_ref().is_some_and(|m| m.alpha < 1.0))
    }

    /// Whether it is a cut-out: its (front) material has an `alpha_cutoff`, which serves
    /// both faces as its opacity map does. It is drawn with the opaque objects, with
    /// depth written, its fragments with alpha below the cutoff discarded.
    pub fn is_cutout(&self) -> bool {
        self.material.alpha_cutoff.is_some()
    }

    /// Whether its (front) material has an opacity map, which is read per fragment in
    /// every model, for both faces.
    pub fn alpha_mapped(&self) -> bool {
        self.material.alpha_map.is_some()
    }

    /// Its materials, front first, then the back one where it has one.
    pub fn materials(&self) -> impl Iterator<Item = &Material> {
        std::iter::once(&self.material).chain(self.back_material.as_ref())
    }

    /// Whether a material of it samples a texture.
    pub fn is_textured(&self) -> bool {
        self.materials().any(Material::is_textured)
    }

    /// Whether it is drawn with a normal or bump map: lit per fragment (Phong or Blinn-Phong; the
    /// per-vertex and unlit models have no per-pixel normal to perturb) by a front
    /// material with one, which serves both faces. Its mesh then carries MikkTSpace
    /// tangents.
    pub fn normal_mapped(&self) -> bool {
        self.model.is_per_pixel()
            && (self.material.normal_map.is_some() || self.material.bump_map.is_some())
    }
}

/// An object of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Its name.
    pub name: String,
    /// Its geometry.
    pub mesh: Mesh,
    /// Its material.
    pub material: Material,
    /// Its lighting model.
    pub model: Model,
    /// Its specular form.
    pub specular: SpecularForm,
    /// How its specular power is computed.
    pub power: PowerForm,
    /// Whether its back faces are drawn and lit, with N negated.
    pub two_sided: bool,
    /// Its back faces' material where it is not `material` (only when two-sided).
    pub back_material: Option<Material>,
    /// Whether its specular sum is interpolated apart (GL_SEPARATE_SPECULAR_COLOR).
    pub separate_specular: bool,
    /// Whether its shader reads the scene's lights at run time (`lights = dynamic`; the
    /// default in a scene with more than [`crate::MAX_LIGHTS`] lights).
    pub dynamic_lights: bool,
    /// For `model = auto`: the error budget in 8-bit levels. The facade replaces `model`
    /// and `power` by the cheapest choice it measures within it.
    pub auto: Option<f64>,
    /// Its placement.
    pub transform: Transform,
}

/// Scale, then rotate about X, Y, Z (degrees), then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation.
    pub translate: Vec3,
    /// Rotation in degrees about X, then Y, then Z.
    pub rotate_degrees: Vec3,
    /// Per-axis scale, non-zero.
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translate: [0.0; 3],
            rotate_degrees: [0.0; 3],
            scale: [1.0; 3],
        }
    }
}

/// An object's geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum Mesh {
    /// A unit sphere at the origin, poles on ±Y.
    Sphere {
        /// Divisions around Y, ≥ 3.
        slices: u32,
        /// Divisions from pole to pole, ≥ 2.
        stacks: u32,
    },
    /// A torus around the Y axis.
    Torus {
        /// Divisions around Y, ≥ 3.
        segments: u32,
        /// Divisions around the tube, ≥ 3.
        sides: u32,
        /// Distance from the centre to the tube's centre, > 0.
        major_radius: f64,
        /// The tube's radius, > 0.
        minor_radius: f64,
    },
    /// A cube of side 2, centred, one normal per face.
    Cube,
    /// A 2 × 2 square in the XZ plane, normal +Y.
    Plane,
    /// A Wavefront OBJ file, resolved relative to the `.phong` file and read by the
    /// checker: a program that checks has its triangles.
    Obj(ObjMesh),
}

/// A mesh read from an OBJ file.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjMesh {
    /// The file, relative to the working directory.
    pub path: PathBuf,
    /// Its triangles, shared by every object that names the file.
    pub data: Arc<phongc_mesh::MeshData>,
}

impl Mesh {
    /// The object-space point its positions are relative to
    /// ([`phongc_mesh::MeshData::origin`]): an OBJ's first vertex, zero for the built-in
    /// meshes.
    pub fn origin(&self) -> [f64; 3] {
        match self {
            Mesh::Obj(obj) => obj.data.origin,
            _ => [0.0; 3],
        }
    }
}
