//! The `scenes` module: every scene's camera, colours, lights and objects as the program
//! gives them, and each object's mesh as vertex data, so that an engine draws a scene with
//! no compiler at run time.

use phongc::CompiledShader;
use phongc::plan::BindingKind;
use phongc::program::{LightSource, Object};
use std::fmt::Write;

/// A file the module includes: its name in the data directory and its bytes.
pub(crate) struct DataFile {
    /// `<hash>.<attribute>` (a mesh's) or `<hash>.rgba` (a texture's level 0): identical
    /// data is one file however many objects use it.
    pub name: String,
    /// A vertex attribute's values, little-endian, or RGBA8 texels.
    pub bytes: Vec<u8>,
}

/// What the `scenes` module includes: its data files, and the files it was made from
/// besides the `.phong` sources (each OBJ and texture), for cargo to watch.
pub(crate) struct SceneData {
    /// The files to write into [`DATA_DIR`].
    pub files: Vec<DataFile>,
    /// The OBJ and texture files read, each once.
    pub inputs: Vec<std::path::PathBuf>,
    /// Each texture decoded so far (`None`: the white texel): its data file's name and
    /// its size, so that a file several objects sample is decoded once.
    decoded: std::collections::HashMap<Option<std::path::PathBuf>, (String, u32, u32)>,
}

/// The directory of `OUT_DIR` the meshes' and textures' data are written to.
pub(crate) const DATA_DIR: &str = "phongc_data";

fn f64s(v: [f64; 3]) -> String {
    format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2])
}

fn bytes<const N: usize>(values: &[[f32; N]]) -> Vec<u8> {
    values
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect()
}

/// FNV-1a: stable across runs and platforms.
fn hash(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Writes `program`'s scenes as the `scenes` module into `out` (with each texture's
/// `create_view` where `wgpu`); returns the data it includes. `shaders` are `program`'s,
/// in its order (`Compilation::shaders`). Fails where a texture cannot be read.
///
/// # Panics
///
/// If `shaders` are not `program`'s: an object's shader is taken by its index.
pub(crate) fn scenes_module(
    out: &mut String,
    program: &phongc::program::Program,
    shaders: &[CompiledShader],
    wgpu: bool,
) -> Result<SceneData, phongc_scene::TextureError> {
    let mut data = SceneData {
        files: Vec::new(),
        inputs: Vec::new(),
        decoded: Default::default(),
    };
    let names = crate::names::shader_names(shaders);
    out.push_str(SCENE_TYPES);
    if wgpu {
        out.push_str(TEXTURE_UPLOAD);
    }
    for (s, scene) in program.scenes.iter().enumerate() {
        let _ = writeln!(out, "    /// The scene `{}`.", scene.name);
        let _ = writeln!(
            out,
            "    pub const {}: Scene = Scene {{",
            scene.name.to_uppercase()
        );
        let _ = writeln!(out, "        name: {:?},", scene.name);
        let c = &scene.camera;
        let _ = writeln!(
            out,
            "        camera: Camera {{ eye: {}, target: {}, up: {}, fov_y_degrees: {:?}, near: {:?}, far: {:?} }},",
            f64s(c.eye),
            f64s(c.target),
            f64s(c.up),
            c.fov_degrees,
            c.near,
            c.far
        );
        let _ = writeln!(out, "        ambient: {},", f64s(scene.ambient));
        let _ = writeln!(out, "        background: {},", f64s(scene.background));
        let _ = writeln!(
            out,
            "        infinite_viewer: {},",
            scene.viewer == phongc::program::Viewer::Infinite
        );
        let _ = writeln!(out, "        lights: &[");
        for light in &scene.lights {
            light_item(out, light);
        }
        let _ = writeln!(out, "        ],");
        let _ = writeln!(out, "        light_budget: {:?},", scene.light_budget);
        let _ = writeln!(
            out,
            "        srgb_target: {},",
            scene.output == phongc::program::Output::Srgb
        );
        let _ = writeln!(out, "        objects: &[");
        for (o, object) in scene.objects.iter().enumerate() {
            let index = program.object_shader_index(s, o);
            let name = phongc::program::object_shader_name(&scene.name, &object.name);
            let shader = shaders
                .get(index)
                .filter(|shader| shader.name() == name)
                .unwrap_or_else(|| panic!("`{name}` is not shader {index} of the shaders given"));
            object_item(out, object, &names[index].1, shader, &mut data)?;
        }
        let _ = writeln!(out, "        ],");
        let _ = writeln!(out, "    }};");
    }
    let _ = writeln!(out, "}}");
    Ok(data)
}

fn light_item(out: &mut String, light: &phongc::program::Light) {
    let colors = light.colors;
    let source = match light.source {
        LightSource::Directional { direction } => {
            format!(
                "LightSource::Directional {{ direction: {} }}",
                f64s(direction)
            )
        }
        LightSource::Point {
            position,
            attenuation,
            spot,
        } => format!(
            "LightSource::Point {{ position: {}, attenuation: {}, spot: {} }}",
            f64s(position),
            f64s(attenuation),
            match spot {
                None => "None".to_string(),
                Some(s) => format!(
                    "Some(Cone {{ direction: {}, cutoff_degrees: {:?}, exponent: {:?} }})",
                    f64s(s.direction),
                    s.cutoff_degrees,
                    s.exponent
                ),
            }
        ),
    };
    let _ = writeln!(
        out,
        "            Light {{ name: {:?}, colors: LightColors {{ ambient: {}, diffuse: {}, specular: {} }}, source: {source}, range: {:?} }},",
        light.name,
        f64s(colors.ambient),
        f64s(colors.diffuse),
        f64s(colors.specular),
        light.range
    );
}

fn object_item(
    out: &mut String,
    object: &Object,
    variant: &str,
    shader: &CompiledShader,
    data: &mut SceneData,
) -> Result<(), phongc_scene::TextureError> {
    let t = &object.transform;
    let _ = writeln!(out, "            Object {{");
    let _ = writeln!(out, "                name: {:?},", object.name);
    let _ = writeln!(out, "                shader: super::Shader::{variant},");
    let _ = writeln!(
        out,
        "                transform: Transform {{ translate: {}, rotate_degrees: {}, scale: {} }},",
        // Where the transform puts the mesh's origin: its positions are relative to it.
        f64s(phongc_scene::object_translate(object)),
        f64s(t.rotate_degrees),
        f64s(t.scale)
    );
    let _ = writeln!(
        out,
        "                translucent: {},",
        object.is_translucent()
    );
    let _ = writeln!(out, "                textures: &[");
    for binding in &shader.plan.interface().bindings {
        let BindingKind::Texture(slot, encoding) = binding.kind else {
            continue;
        };
        texture_item(
            out,
            binding.binding,
            slot.file(&object.material),
            encoding,
            data,
        )?;
    }
    let _ = writeln!(out, "                ],");
    if let phongc::program::Mesh::Obj(obj) = &object.mesh {
        add_input(data, &obj.path);
    }
    let mesh = phongc_scene::object_mesh(object);
    let attributes = [
        ("positions", bytes(&mesh.positions)),
        ("normals", bytes(&mesh.normals)),
        ("colors", bytes(&mesh.colors)),
        ("uvs", bytes(&mesh.uvs)),
        ("tangents", bytes(&mesh.tangents)),
        (
            "indices",
            mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect(),
        ),
    ];
    let _ = writeln!(out, "                mesh: Mesh {{");
    for (attribute, bytes) in attributes {
        // A mesh without tangents (no normal map is drawn on it) has none to include.
        if bytes.is_empty() {
            let _ = writeln!(out, "                    {attribute}: &[],");
            continue;
        }
        let name = format!("{:016x}.{attribute}", hash(&bytes));
        let _ = writeln!(
            out,
            "                    {attribute}: include_bytes!(concat!(env!(\"OUT_DIR\"), \"/{DATA_DIR}/{name}\")),"
        );
        include_once(&mut data.files, name, bytes);
    }
    let _ = writeln!(
        out,
        "                    vertex_count: {},",
        mesh.positions.len()
    );
    let _ = writeln!(
        out,
        "                    index_count: {},",
        mesh.indices.len()
    );
    let _ = writeln!(out, "                }},");
    let _ = writeln!(out, "            }},");
    Ok(())
}

/// One entry of an object's `textures`: the file decoded here, at build time, as both
/// renderers decode it (white where the binding samples no file), so that the engine
/// needs neither the file nor a decoder at run time.
fn texture_item(
    out: &mut String,
    binding: u32,
    path: Option<&std::path::Path>,
    encoding: phongc::plan::Encoding,
    data: &mut SceneData,
) -> Result<(), phongc_scene::TextureError> {
    let key = path.map(std::path::Path::to_path_buf);
    let (name, width, height) = match data.decoded.get(&key) {
        Some(decoded) => decoded.clone(),
        None => {
            let texture = match path {
                Some(path) => {
                    add_input(data, path);
                    phongc_scene::load_texture(path)?
                }
                None => phongc_scene::Texture {
                    width: 1,
                    height: 1,
                    texels: vec![[255; 4]],
                },
            };
            let bytes: Vec<u8> = texture.texels.iter().flatten().copied().collect();
            let name = format!("{:016x}.rgba", hash(&bytes));
            include_once(&mut data.files, name.clone(), bytes);
            let decoded = (name, texture.width, texture.height);
            data.decoded.insert(key, decoded.clone());
            decoded
        }
    };
    let _ = writeln!(
        out,
        "                    Texture {{ binding: {binding}, path: {:?}, width: {width}, height: {height}, encoding: Encoding::{encoding:?}, texels: include_bytes!(concat!(env!(\"OUT_DIR\"), \"/{DATA_DIR}/{name}\")) }},",
        path.map(|p| p.display().to_string()),
    );
    Ok(())
}

fn include_once(files: &mut Vec<DataFile>, name: String, bytes: Vec<u8>) {
    if !files.iter().any(|f| f.name == name) {
        files.push(DataFile { name, bytes });
    }
}

fn add_input(data: &mut SceneData, path: &std::path::Path) {
    if !data.inputs.iter().any(|p| p == path) {
        data.inputs.push(path.to_path_buf());
    }
}

/// With the `wgpu` feature: each texture uploaded as the shaders read it.
const TEXTURE_UPLOAD: &str = r#"
    impl Texture {
        /// The texture on `device`, with its full mip chain, in the format its binding
        /// reads (`Rgba8UnormSrgb` for a colour map, `Rgba16Float` for the rest): the view
        /// for the object's `BindGroupResources`.
        pub fn create_view(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
            let levels = phongc_host::texture::upload_levels(&self.image(), self.encoding);
            let extent = |width, height| wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: self.path,
                size: extent(self.width, self.height),
                mip_level_count: levels.len() as u32,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: match self.encoding {
                    Encoding::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
                    Encoding::Linear => wgpu::TextureFormat::Rgba16Float,
                },
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            for (mip_level, level) in (0..).zip(&levels) {
                queue.write_texture(
                    wgpu::TexelCopyTextureInfo { mip_level, ..texture.as_image_copy() },
                    &level.bytes,
                    wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(level.bytes_per_row),
                        rows_per_image: Some(level.height),
                    },
                    extent(level.width, level.height),
                );
            }
            texture.create_view(&Default::default())
        }
    }
"#;

const SCENE_TYPES: &str = r#"
/// Every scene of the program as `phongc render` draws it: its camera, colours and lights,
/// and each object's transform, textures and mesh (the vertex data, included from
/// `OUT_DIR`). The matrices and per-frame vectors are `phongc_host`'s: `matrices::
/// camera_matrices`, `matrices::model_matrix`, `matrices::ShaderMatrices`, `frame`.
#[allow(dead_code, clippy::all)]
pub mod scenes {
    #[cfg(target_endian = "big")]
    compile_error!("the meshes' vertex data is little-endian, as every GPU reads it");

    /// A scene.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Scene {
        /// Its name in the program.
        pub name: &'static str,
        /// Its camera.
        pub camera: Camera,
        /// The ambient colour (each shader's `Lights::ambient`).
        pub ambient: [f64; 3],
        /// The colour the image is cleared to.
        pub background: [f64; 3],
        /// Whether its shaders take V as one direction towards the eye (`viewer =
        /// infinite`: `Camera::view_direction`) rather than from each point.
        pub infinite_viewer: bool,
        /// Its lights, in order: a baked shader's `Lights` holds them in this order.
        pub lights: &'static [Light],
        /// What a dynamic shader's light lists may leave out of a pixel of the lights
        /// without a range, in 8-bit levels (`phongc_host::ClusterGrid::build` takes it
        /// divided by 255).
        pub light_budget: f64,
        /// Whether its image is stored sRGB-encoded (`output = srgb`): drawn into an
        /// `Rgba8UnormSrgb` target, as each of its shaders' `SRGB_TARGET` says.
        pub srgb_target: bool,
        /// Its objects, in order: draw the opaque ones, then the translucent ones.
        pub objects: &'static [Object],
    }

    /// A perspective camera with WebGPU's conventions (`phongc_host::matrices::
    /// camera_matrices((eye, target, up), fov_y_degrees, width / height, (near, far))`).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Camera {
        /// Where the eye is.
        pub eye: [f64; 3],
        /// The point looked at.
        pub target: [f64; 3],
        /// Which way is up.
        pub up: [f64; 3],
        /// The vertical field of view, in degrees.
        pub fov_y_degrees: f64,
        /// The near plane's distance.
        pub near: f64,
        /// The far plane's distance.
        pub far: f64,
    }

    /// A light's colours, a spot light's cone and a light's geometry: phongc-host's, which
    /// builds the records and lists from them (`Light::host`).
    pub use phongc_host::{Cone, LightColors, LightSource};

    /// A light of a scene.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Light {
        /// Its name.
        pub name: &'static str,
        /// Its colours.
        pub colors: LightColors,
        /// Its geometry.
        pub source: LightSource,
        /// Its range: its attenuation is multiplied by clamp(1 − (d/R)⁴, 0, 1)², so it
        /// adds nothing from R on (`None`: OpenGL's light, which reaches everywhere).
        pub range: Option<f64>,
    }

    /// Scale, then rotate about X, Y, Z (degrees), then translate
    /// (`phongc_host::matrices::model_matrix(translate, rotate_degrees, scale)`), for the
    /// mesh's positions as given: an OBJ mesh's are relative to its first vertex, and
    /// `translate` is where the object's transform puts that vertex (computed in f64).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Transform {
        /// The translation.
        pub translate: [f64; 3],
        /// The rotations about X, then Y, then Z, in degrees.
        pub rotate_degrees: [f64; 3],
        /// The per-axis scale (`phongc_host::matrices::mirrors(scale)` for the winding).
        pub scale: [f64; 3],
    }

    impl Light {
        /// The light as phongc-host takes it (`phongc_host::FrameLights::build`,
        /// `phongc_host::Light::record`).
        pub fn host(&self) -> phongc_host::Light {
            phongc_host::Light { colors: self.colors, source: self.source, range: self.range }
        }
    }

    /// An object of a scene.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Object {
        /// Its name in the scene.
        pub name: &'static str,
        /// The shader that draws it: match on it to pick its module (`Shader::name` is
        /// the module's `NAME`, `<scene>.<object>`).
        pub shader: super::Shader,
        /// Its placement.
        pub transform: Transform,
        /// Whether it is drawn blended, after the opaque objects (its module's
        /// `TRANSLUCENT`).
        pub translucent: bool,
        /// What each texture binding of its shader samples, in binding order.
        pub textures: &'static [Texture],
        /// Its triangles.
        pub mesh: Mesh,
    }

    /// How a texture's channels encode their values (phongc-host's).
    pub use phongc_host::texture::Encoding;

    /// A texture of an object, decoded when the program was built and included in the
    /// binary (as its meshes are), so that it is found wherever the engine runs.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Texture {
        /// The binding that samples it (its module's `*_TEXTURE_BINDING`).
        pub binding: u32,
        /// The file, as the program named it (for messages); `None`: a white texel,
        /// where the binding's coefficient is not a texture for this object's material.
        pub path: Option<&'static str>,
        /// Width in texels.
        pub width: u32,
        /// Height in texels.
        pub height: u32,
        /// How its channels are read: the binding's format (`*_FORMAT`) follows from it.
        pub encoding: Encoding,
        /// Level 0: RGBA8 texels, rows from the top, as the file holds them.
        pub texels: &'static [u8],
    }

    impl Texture {
        /// Level 0 as phongc-host's image, for `phongc_host::texture::upload_levels`.
        pub fn image(&self) -> phongc_host::texture::Texture {
            phongc_host::texture::Texture {
                width: self.width,
                height: self.height,
                texels: self.texels.chunks_exact(4).map(|t| [t[0], t[1], t[2], t[3]]).collect(),
            }
        }
    }

    /// A mesh's vertex data: each attribute tightly packed, little-endian f32 (indices
    /// u32), ready for `wgpu::util::BufferInitDescriptor::contents`.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Mesh {
        /// Object-space positions, 3 × f32 per vertex.
        pub positions: &'static [u8],
        /// Object-space normals, 3 × f32 per vertex.
        pub normals: &'static [u8],
        /// Vertex colours, 3 × f32 per vertex (white where the mesh has none).
        pub colors: &'static [u8],
        /// Texture coordinates, 2 × f32 per vertex ((0, 0) at the image's top left).
        pub uvs: &'static [u8],
        /// MikkTSpace tangents, 4 × f32 per vertex (xyz, and w the bitangent's sign);
        /// empty unless a normal map is drawn on the mesh.
        pub tangents: &'static [u8],
        /// Three u32 indices per triangle, counter-clockwise from the front.
        pub indices: &'static [u8],
        /// How many vertices.
        pub vertex_count: u32,
        /// How many indices.
        pub index_count: u32,
    }

    impl Mesh {
        /// The data of the vertex input `name` (a `VERTEX_INPUTS` name); `None` for a name
        /// this module does not know.
        pub fn attribute(&self, name: &str) -> Option<&'static [u8]> {
            match name {
                "position" => Some(self.positions),
                "normal" => Some(self.normals),
                "color" => Some(self.colors),
                "uv" => Some(self.uvs),
                "tangent" => Some(self.tangents),
                _ => None,
            }
        }
    }
"#;
