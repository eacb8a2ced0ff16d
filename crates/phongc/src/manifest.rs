//! `manifest.json`: what each generated shader needs from the host, for engines and tools.

use crate::CompiledShader;
use phongc_emit::GlslStage;
use phongc_plan::{Binding, BindingKind, StructLayout};
use serde::{Deserialize, Serialize};

/// What one of a shader's files holds: its name is the shader's with this extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FileKind {
    /// `<name>.wgsl`
    Wgsl,
    /// `<name>.vert`
    GlslVertex,
    /// `<name>.frag`
    GlslFragment,
    /// `<name>.spv`
    Spirv,
    /// `<name>.metal`
    Msl,
    /// `<name>.hlsl`
    Hlsl,
}

impl FileKind {
    /// The extension of a file of this kind.
    pub fn extension(self) -> &'static str {
        match self {
            FileKind::Wgsl => "wgsl",
            FileKind::GlslVertex => "vert",
            FileKind::GlslFragment => "frag",
            FileKind::Spirv => "spv",
            FileKind::Msl => "metal",
            FileKind::Hlsl => "hlsl",
        }
    }

    /// `shader`'s file of this kind.
    pub fn file_name(self, shader: &str) -> String {
        format!("{shader}.{}", self.extension())
    }
}

/// `manifest.json` whole, as a host reads it (`serde_json::from_slice`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// `phongc <version>`.
    pub generator: String,
    /// The GLSL dialect written (`450`, `330`, `300es`).
    pub glsl_version: String,
    /// The GLSL clip space (`opengl`, `wgpu-gl`).
    pub glsl_clip_space: String,
    /// Every shader, in program order.
    pub shaders: Vec<ShaderRecord>,
}

impl Manifest {
    /// The record of the shader named `name`, if the manifest has one.
    pub fn shader(&self, name: &str) -> Option<&ShaderRecord> {
        self.shaders.iter().find(|s| s.name == name)
    }
}

impl ShaderRecord {
    /// Its file of `kind`, if one was written (by it, or by the shader `files_of` names).
    pub fn file(&self, kind: FileKind) -> Option<&FileRecord> {
        let owner = self.files_of.as_deref().unwrap_or(&self.name);
        let name = kind.file_name(owner);
        self.files.iter().find(|f| f.name == name)
    }
}

/// One shader's record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShaderRecord {
    /// The shader's name (`<scene>.<object>` for a scene object's).
    pub name: String,
    /// Its variant key: shaders with the same one are the same code.
    pub variant_key: String,
    /// SHA-256 of the shader's generated WGSL, its canonical source.
    pub source_hash: String,
    /// The files that hold it.
    pub files: Vec<FileRecord>,
    /// The shader whose files these are, for a scene object whose shader an earlier
    /// shader already wrote (docs/language.md, "The command line": identical shaders share one set of files).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub files_of: Option<String>,
    /// The vertex and fragment entry points.
    pub entry_points: Vec<EntryPoint>,
    /// What each vertex attribute location holds.
    pub vertex_inputs: Vec<VertexInput>,
    /// Every binding of group 0.
    pub bindings: Vec<BindingRecord>,
    /// Each uniform struct's layout (the storage targets').
    pub uniform_layouts: Vec<UniformLayout>,
    /// `true` for a two-sided shader, whose back faces the host must draw (no culling);
    /// absent otherwise, so that the records of one-sided shaders are as they were.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub two_sided: bool,
    /// For a translucent shader, its output alpha per face: the host draws it after the
    /// opaque objects, blended src-alpha / one-minus-src-alpha, without writing depth.
    /// For a cut-out (`cutoff` given), the alpha it tests: the host draws it with the
    /// opaque objects, writing depth, unblended (the shader discards what fails the test).
    /// Absent for an opaque one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<AlphaRecord>,
    /// For a flat shader, the vertex of each triangle it is lit at (docs/language.md, "What a generated shader expects"): WebGPU's
    /// and Vulkan's first. A host whose flat varyings take the last (OpenGL ES, WebGL2,
    /// OpenGL's default) draws each triangle (a, b, c) as (b, c, a).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provoking_vertex: Option<String>,
    /// For a shader with dynamic lights (docs/language.md, "Lights at run time"), how the host gives them; absent
    /// for baked lights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic_lights: Option<DynamicLightsRecord>,
    /// `"srgb"` for a shader of a scene with `output = srgb`: its image is stored
    /// sRGB-encoded, so the host draws into an sRGB target (`rgba8unorm-srgb`,
    /// `GL_FRAMEBUFFER_SRGB`), which encodes what the shader writes; absent for `linear`,
    /// I as it is (so that the records of linear shaders are as they were).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output: Option<String>,
}

/// The format a texture binding of `encoding` is uploaded in, as the manifest names it.
pub fn texel_format(encoding: phongc_plan::Encoding) -> &'static str {
    match encoding {
        phongc_plan::Encoding::Srgb => "rgba8unorm-srgb",
        phongc_plan::Encoding::Linear => "rgba16float",
    }
}

/// How a dynamic shader reads its lights, per target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DynamicLightsRecord {
    /// One light's record: `records_binding` is an array of these.
    pub record: UniformLayout,
    /// The records' binding (the same number in every target).
    pub records_binding: u32,
    /// WGSL, SPIR-V, MSL, HLSL: a read-only storage buffer of any length, and the lists
    /// the shader visits.
    pub storage: StorageLights,
    /// GLSL: a uniform block of `capacity` records; every light up to `light_count` is
    /// visited (no lists).
    pub glsl: GlslLights,
}

/// How a storage target (WGSL, SPIR-V, MSL, HLSL) reads its lights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StorageLights {
    /// `cluster` (per-pixel models: the fragment's cluster's list) or `object` (per-vertex
    /// models: the object's list, from `light_list_start` and `light_list_length`).
    pub selection: String,
    /// The `array<u32>` binding holding the lists.
    pub lists_binding: u32,
}

/// How a GLSL stage reads its lights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GlslLights {
    /// The uniform block's type.
    pub block: String,
    /// How many records it holds; the host helper refuses more.
    pub capacity: u32,
}

/// A translucent shader's or a cut-out's alpha.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlphaRecord {
    /// The front faces' alpha.
    pub front: f32,
    /// The back faces' alpha (a two-sided shader's back material).
    pub back: f32,
    /// With an opacity map (`alpha_texture`): the channel each face's alpha is
    /// multiplied by: `"alpha"`, `"red"`, `"green"`, `"blue"` or `"luminance"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map_channel: Option<String>,
    /// A cut-out's threshold: fragments whose alpha is below it are discarded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cutoff: Option<f32>,
}

/// A written file as the manifest lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FileRecord {
    /// Its name in the output directory.
    pub name: String,
    /// SHA-256 of its bytes.
    pub sha256: String,
}

/// An entry point of the shader's modules.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EntryPoint {
    /// Its function's name.
    pub name: String,
    /// `vertex` or `fragment`.
    pub stage: String,
}

/// A vertex attribute the shader reads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VertexInput {
    /// Its `@location`.
    pub location: u32,
    /// What it holds: `position`, `normal`, `color`, `uv` or `tangent`.
    pub name: String,
    /// Its format, as wgpu names it (`float32x3`).
    pub format: String,
    /// The attribute's name in the GLSL vertex stage; null where no GLSL was written.
    pub glsl_name: Option<String>,
}

/// What each GLSL stage declares for a binding; null where the stage does not.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GlslBinding {
    /// The vertex stage's name for it.
    pub vertex: Option<String>,
    /// The fragment stage's name for it.
    pub fragment: Option<String>,
}

/// One binding of the shader.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BindingRecord {
    /// Its group (always 0).
    pub group: u32,
    /// Its binding number.
    pub binding: u32,
    /// Its name in the WGSL (`camera`, `diffuse_texture`).
    pub name: String,
    /// `uniform`, `texture`, `sampler` or `storage`.
    pub kind: String,
    /// Its WGSL type.
    #[serde(rename = "type")]
    pub type_name: String,
    /// Bytes, for a uniform buffer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<u32>,
    /// For a texture, the format to bind it as: a colour map is sRGB-encoded, decoded to
    /// linear by the sampler; a normal map is linear, as half floats (8-bit texels may be
    /// filtered in 8-bit arithmetic). Either with its full mip chain
    /// (`phongc_host::texture::mip_chain`), sampled trilinearly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub texel_format: Option<String>,
    /// For a sampler that clamps to the edge, `"clamp-to-edge"` (a sampler without it
    /// repeats).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub address_mode: Option<String>,
    /// The uniform block or combined sampler each GLSL stage declares for it; null where
    /// no GLSL was written.
    pub glsl: Option<GlslBinding>,
}

/// A uniform struct's layout, as naga lays it out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UniformLayout {
    /// Its type's name.
    pub name: String,
    /// Its size in bytes.
    pub size: u32,
    /// Its alignment in bytes.
    pub align: u32,
    /// Its members, in order.
    pub fields: Vec<LayoutField>,
}

/// One member of a uniform struct.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayoutField {
    /// Its name.
    pub name: String,
    /// Its WGSL type.
    #[serde(rename = "type")]
    pub ty: String,
    /// Its offset in bytes.
    pub offset: u32,
    /// Its size in bytes.
    pub size: u32,
}

fn sha256(bytes: &[u8]) -> String {
    crate::staging::sha256_hex(bytes)
}

fn layout(l: &StructLayout) -> UniformLayout {
    UniformLayout {
        name: l.type_name.clone(),
        size: l.size,
        align: l.align,
        fields: l
            .members
            .iter()
            .map(|m| LayoutField {
                name: m.name(),
                ty: m.ty.wgsl().into(),
                offset: m.offset,
                size: m.ty.size(),
            })
            .collect(),
    }
}

fn binding(b: &Binding, glsl: Option<&[GlslStage; 2]>) -> BindingRecord {
    let declared = |stage: &GlslStage| {
        stage
            .names
            .resources
            .iter()
            .find(|(at, _)| *at == (b.group, b.binding))
            .map(|(_, name)| name.clone())
    };
    BindingRecord {
        glsl: glsl.map(|[vertex, fragment]| GlslBinding {
            vertex: declared(vertex),
            fragment: declared(fragment),
        }),
        group: b.group,
        binding: b.binding,
        name: b.name.into(),
        kind: b.kind.name().into(),
        type_name: match &b.kind {
            BindingKind::Uniform(layout) => layout.type_name.clone(),
            BindingKind::Texture(..) => "texture_2d<f32>".into(),
            BindingKind::Sampler(_) => "sampler".into(),
            BindingKind::LightRecords(phongc_plan::RecordStorage::Storage) => {
                "array<LightRecord>".into()
            }
            BindingKind::LightRecords(phongc_plan::RecordStorage::Uniform) => "LightRecords".into(),
            BindingKind::LightLists => "array<u32>".into(),
        },
        size: b.layout().map(|l| l.size),
        texel_format: match b.kind {
            BindingKind::Texture(_, encoding) => Some(texel_format(encoding).into()),
            _ => None,
        },
        address_mode: (b.kind == BindingKind::Sampler(phongc_plan::Addressing::ClampToEdge))
            .then(|| "clamp-to-edge".into()),
    }
}

impl FileRecord {
    /// How the manifest lists the file `name` holding `bytes`.
    pub(crate) fn new(name: &str, bytes: &[u8]) -> FileRecord {
        FileRecord {
            name: name.to_string(),
            sha256: sha256(bytes),
        }
    }
}

/// `shader`'s manifest record: its files (`files_of` names the shader that wrote them,
/// when not this one), its interface and its layouts.
pub(crate) fn entry(
    shader: &CompiledShader,
    wgsl: &str,
    files: Vec<FileRecord>,
    files_of: Option<String>,
    glsl: Option<&[GlslStage; 2]>,
) -> ShaderRecord {
    let interface = shader.plan.interface();
    ShaderRecord {
        name: shader.name().to_string(),
        variant_key: shader.plan.variant_key(),
        source_hash: sha256(wgsl.as_bytes()),
        files,
        files_of,
        entry_points: vec![
            EntryPoint {
                name: phongc_lower::VERTEX_ENTRY.into(),
                stage: "vertex".into(),
            },
            EntryPoint {
                name: phongc_lower::FRAGMENT_ENTRY.into(),
                stage: "fragment".into(),
            },
        ],
        vertex_inputs: interface
            .vertex_inputs
            .iter()
            .map(|v| VertexInput {
                location: v.location,
                name: v.name.into(),
                format: v.format.name().into(),
                glsl_name: glsl.and_then(|[vertex, _]| {
                    vertex
                        .names
                        .attributes
                        .iter()
                        .find(|(location, _)| *location == v.location)
                        .map(|(_, name)| name.clone())
                }),
            })
            .collect(),
        bindings: interface
            .bindings
            .iter()
            .map(|b| binding(b, glsl))
            .collect(),
        uniform_layouts: interface
            .bindings
            .iter()
            .filter_map(|b| b.layout().map(layout))
            .collect(),
        two_sided: shader.plan.equation.two_sided.is_some(),
        alpha: shader.plan.equation.alpha.map(|a| AlphaRecord {
            front: a.front,
            back: a.back,
            map_channel: a.map.map(|m| m.channel.keyword().into()),
            cutoff: a.cutoff,
        }),
        provoking_vertex: (shader.plan.equation.color_interpolation
            == phongc_plan::VaryingInterpolation::Flat)
            .then(|| "first".into()),
        dynamic_lights: shader
            .plan
            .dynamic_lights()
            .map(|lights| DynamicLightsRecord {
                record: layout(&phongc_plan::light_record_layout()),
                records_binding: phongc_plan::LIGHT_RECORDS_BINDING,
                storage: StorageLights {
                    selection: lights.selection.name().into(),
                    lists_binding: phongc_plan::LIGHT_LISTS_BINDING,
                },
                glsl: GlslLights {
                    block: "LightRecords".into(),
                    capacity: phongc_plan::UNIFORM_RECORD_CAPACITY,
                },
            }),
        output: (shader.plan.equation.output == phongc_plan::Output::Srgb).then(|| "srgb".into()),
    }
}

/// The manifest, written entry by entry to `out`: its text is the same as serialising the
/// whole document at once, and nothing of it is held.
pub(crate) struct Document<'w> {
    out: &'w mut dyn std::io::Write,
    entries: usize,
}

impl<'w> Document<'w> {
    pub fn new(
        (version, clip_space): (phongc_emit::GlslVersion, phongc_emit::GlslClipSpace),
        out: &'w mut dyn std::io::Write,
    ) -> std::io::Result<Self> {
        let header = Manifest {
            generator: format!("phongc {}", env!("CARGO_PKG_VERSION")),
            glsl_version: version.name().into(),
            glsl_clip_space: clip_space.name().into(),
            shaders: Vec::new(),
        };
        // Serialising plain structs of strings and integers cannot fail.
        let text = serde_json::to_string_pretty(&header).unwrap_or_default();
        // `"shaders": []\n}` → `"shaders": [`: entries follow.
        out.write_all(text.trim_end_matches(['\n', '}', ']', ' ']).as_bytes())?;
        Ok(Document { out, entries: 0 })
    }

    pub fn push(&mut self, entry: ShaderRecord) -> std::io::Result<()> {
        let entry = serde_json::to_string_pretty(&entry).unwrap_or_default();
        let mut text = String::with_capacity(entry.len() + entry.len() / 8);
        text.push_str(if self.entries == 0 { "\n" } else { ",\n" });
        for (i, line) in entry.lines().enumerate() {
            if i > 0 {
                text.push('\n');
            }
            text.push_str("    ");
            text.push_str(line);
        }
        self.entries += 1;
        self.out.write_all(text.as_bytes())
    }

    pub fn finish(self) -> std::io::Result<()> {
        let end = if self.entries == 0 {
            "]\n}\n"
        } else {
            "\n  ]\n}\n"
        };
        self.out.write_all(end.as_bytes())?;
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A host reads every field `build` writes: the typed manifest serialises back to the
    /// same JSON, for shaders with every optional record (dynamic lights, alpha, a flat
    /// model's provoking vertex, sRGB output, two sides, textures, shared files).
    #[test]
    fn the_manifest_reads_back_into_its_types_whole() {
        let text = r#"
            material glass { diffuse = rgb(0.2, 0.4, 0.8); alpha = 0.5 }
            scene s {
                output = srgb
                camera { eye = (0, 0, 4) }
                light sun { direction = (0, 0, -1) }
                light lamp { position = (1, 1, 1); range = 4 }
                object a { mesh = cube; material = gold; model = flat }
                object b { mesh = sphere(8, 4); material = glass; two_sided = true }
                object c { mesh = cube; material = gold; model = flat }
            }
            scene d {
                camera { eye = (0, 0, 4) }
                light sun { direction = (0, 0, -1) }
                object ball { mesh = sphere(8, 4); material = ruby; model = phong; lights = dynamic }
            }
        "#;
        let compilation = crate::compile_str("m.phong", text);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        let files = compilation
            .build_outputs(&crate::BuildOptions::new(crate::Targets::ALL))
            .unwrap();
        let bytes = &files
            .iter()
            .find(|f| f.name == "manifest.json")
            .unwrap()
            .bytes;
        let manifest: Manifest = serde_json::from_slice(bytes).unwrap();
        let again = serde_json::to_value(&manifest).unwrap();
        let written: serde_json::Value = serde_json::from_slice(bytes).unwrap();
        assert_eq!(again, written);
        let a = manifest.shader("s.a").unwrap();
        assert_eq!(a.provoking_vertex.as_deref(), Some("first"));
        assert_eq!(a.output.as_deref(), Some("srgb"));
        let c = manifest.shader("s.c").unwrap();
        assert_eq!(c.files_of.as_deref(), Some("s.a"));
        assert_eq!(
            c.file(FileKind::GlslVertex).map(|f| f.name.as_str()),
            Some("s.a.vert")
        );
        assert!(manifest.shader("s.b").unwrap().alpha.is_some());
        assert!(manifest.shader("d.ball").unwrap().dynamic_lights.is_some());
    }
}
