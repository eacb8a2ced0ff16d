//! `manifest.json`: what each generated shader needs from the host, for engines and tools.

use crate::CompiledShader;
use phongc_emit::GlslStage;
use phongc_plan::{Binding, BindingKind, StructLayout};
use serde::Serialize;

#[derive(Serialize)]
struct Manifest {
    generator: String,
    glsl_version: &'static str,
    glsl_clip_space: &'static str,
    shaders: Vec<Entry>,
}

/// One shader's record.
#[derive(Serialize)]
pub(crate) struct Entry {
    name: String,
    variant_key: String,
    /// SHA-256 of the shader's generated WGSL, its canonical source.
    source_hash: String,
    files: Vec<FileRecord>,
    /// The shader whose files these are, for a scene object whose shader an earlier
    /// shader already wrote (docs/language.md, "The command line": identical shaders share one set of files).
    #[serde(skip_serializing_if = "Option::is_none")]
    files_of: Option<String>,
    entry_points: Vec<EntryPoint>,
    vertex_inputs: Vec<VertexInput>,
    bindings: Vec<BindingRecord>,
    uniform_layouts: Vec<Layout>,
    /// `true` for a two-sided shader, whose back faces the host must draw (no culling);
    /// absent otherwise, so that the records of one-sided shaders are as they were.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    two_sided: bool,
    /// For a translucent shader, its output alpha per face: the host draws it after the
    /// opaque objects, blended src-alpha / one-minus-src-alpha, without writing depth.
    /// For a cut-out (`cutoff` given), the alpha it tests: the host draws it with the
    /// opaque objects, writing depth, unblended (the shader discards what fails the test).
    /// Absent for an opaque one.
    #[serde(skip_serializing_if = "Option::is_none")]
    alpha: Option<AlphaRecord>,
    /// For a flat shader, the vertex of each triangle it is lit at (docs/language.md, "What a generated shader expects"): WebGPU's
    /// and Vulkan's first. A host whose flat varyings take the last (OpenGL ES, WebGL2,
    /// OpenGL's default) draws each triangle (a, b, c) as (b, c, a).
    #[serde(skip_serializing_if = "Option::is_none")]
    provoking_vertex: Option<&'static str>,
    /// For a shader with dynamic lights (docs/language.md, "Lights at run time"), how the host gives them; absent
    /// for baked lights.
    #[serde(skip_serializing_if = "Option::is_none")]
    dynamic_lights: Option<DynamicLightsRecord>,
    /// `"srgb"` for a shader of a scene with `output = srgb`: its image is stored
    /// sRGB-encoded, so the host draws into an sRGB target (`rgba8unorm-srgb`,
    /// `GL_FRAMEBUFFER_SRGB`), which encodes what the shader writes; absent for `linear`,
    /// I as it is (so that the records of linear shaders are as they were).
    #[serde(skip_serializing_if = "Option::is_none")]
    output: Option<&'static str>,
}

/// The format a texture binding of `encoding` is uploaded in, as the manifest names it.
pub fn texel_format(encoding: phongc_plan::Encoding) -> &'static str {
    match encoding {
        phongc_plan::Encoding::Srgb => "rgba8unorm-srgb",
        phongc_plan::Encoding::Linear => "rgba16float",
    }
}

/// How a dynamic shader reads its lights, per target.
#[derive(Serialize)]
struct DynamicLightsRecord {
    /// One light's record: `records_binding` is an array of these.
    record: Layout,
    /// The records' binding (the same number in every target).
    records_binding: u32,
    /// WGSL, SPIR-V, MSL, HLSL: a read-only storage buffer of any length, and the lists
    /// the shader visits.
    storage: StorageLights,
    /// GLSL: a uniform block of `capacity` records; every light up to `light_count` is
    /// visited (no lists).
    glsl: GlslLights,
}

#[derive(Serialize)]
struct StorageLights {
    /// `cluster` (per-pixel models: the fragment's cluster's list) or `object` (per-vertex
    /// models: the object's list, from `light_list_start` and `light_list_length`).
    selection: &'static str,
    /// The `array<u32>` binding holding the lists.
    lists_binding: u32,
}

#[derive(Serialize)]
struct GlslLights {
    /// The uniform block's type.
    block: &'static str,
    /// How many records it holds; the host helper refuses more.
    capacity: u32,
}

#[derive(Serialize)]
struct AlphaRecord {
    front: f32,
    back: f32,
    /// With an opacity map (`alpha_texture`): the channel each face's alpha is
    /// multiplied by: `"alpha"`, `"red"`, `"green"`, `"blue"` or `"luminance"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    map_channel: Option<&'static str>,
    /// A cut-out's threshold: fragments whose alpha is below it are discarded.
    #[serde(skip_serializing_if = "Option::is_none")]
    cutoff: Option<f32>,
}

/// A written file as the manifest lists it.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct FileRecord {
    name: String,
    sha256: String,
}

#[derive(Serialize)]
struct EntryPoint {
    name: &'static str,
    stage: &'static str,
}

#[derive(Serialize)]
struct VertexInput {
    location: u32,
    name: &'static str,
    format: &'static str,
    /// The attribute's name in the GLSL vertex stage; null where no GLSL was written.
    glsl_name: Option<String>,
}

/// What each GLSL stage declares for a binding; null where the stage does not.
#[derive(Serialize)]
struct GlslBinding {
    vertex: Option<String>,
    fragment: Option<String>,
}

#[derive(Serialize)]
struct BindingRecord {
    group: u32,
    binding: u32,
    name: &'static str,
    kind: &'static str,
    #[serde(rename = "type")]
    type_name: String,
    /// Bytes, for a uniform buffer.
    #[serde(skip_serializing_if = "Option::is_none")]
    size: Option<u32>,
    /// For a texture, the format to bind it as: a colour map is sRGB-encoded, decoded to
    /// linear by the sampler; a normal map is linear, as half floats (8-bit texels may be
    /// filtered in 8-bit arithmetic). Either with its full mip chain
    /// (`phongc_host::texture::mip_chain`), sampled trilinearly.
    #[serde(skip_serializing_if = "Option::is_none")]
    texel_format: Option<&'static str>,
    /// For a sampler that clamps to the edge, `"clamp-to-edge"` (a sampler without it
    /// repeats).
    #[serde(skip_serializing_if = "Option::is_none")]
    address_mode: Option<&'static str>,
    /// The uniform block or combined sampler each GLSL stage declares for it; null where
    /// no GLSL was written.
    glsl: Option<GlslBinding>,
}

#[derive(Serialize)]
struct Layout {
    name: String,
    size: u32,
    align: u32,
    fields: Vec<Field>,
}

#[derive(Serialize)]
struct Field {
    name: String,
    #[serde(rename = "type")]
    ty: &'static str,
    offset: u32,
    size: u32,
}

fn sha256(bytes: &[u8]) -> String {
    crate::staging::sha256_hex(bytes)
}

fn layout(l: &StructLayout) -> Layout {
    Layout {
        name: l.type_name.clone(),
        size: l.size,
        align: l.align,
        fields: l
            .members
            .iter()
            .map(|m| Field {
                name: m.name(),
                ty: m.ty.wgsl(),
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
        name: b.name,
        kind: b.kind.name(),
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
            BindingKind::Texture(_, encoding) => Some(texel_format(encoding)),
            _ => None,
        },
        address_mode: (b.kind == BindingKind::Sampler(phongc_plan::Addressing::ClampToEdge))
            .then_some("clamp-to-edge"),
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
) -> Entry {
    let interface = shader.plan.interface();
    Entry {
        name: shader.name().to_string(),
        variant_key: shader.plan.variant_key(),
        source_hash: sha256(wgsl.as_bytes()),
        files,
        files_of,
        entry_points: vec![
            EntryPoint {
                name: phongc_lower::VERTEX_ENTRY,
                stage: "vertex",
            },
            EntryPoint {
                name: phongc_lower::FRAGMENT_ENTRY,
                stage: "fragment",
            },
        ],
        vertex_inputs: interface
            .vertex_inputs
            .iter()
            .map(|v| VertexInput {
                location: v.location,
                name: v.name,
                format: v.format.name(),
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
            map_channel: a.map.map(|m| m.channel.keyword()),
            cutoff: a.cutoff,
        }),
        provoking_vertex: (shader.plan.equation.color_interpolation
            == phongc_plan::VaryingInterpolation::Flat)
            .then_some("first"),
        dynamic_lights: shader
            .plan
            .dynamic_lights()
            .map(|lights| DynamicLightsRecord {
                record: layout(&phongc_plan::light_record_layout()),
                records_binding: phongc_plan::LIGHT_RECORDS_BINDING,
                storage: StorageLights {
                    selection: lights.selection.name(),
                    lists_binding: phongc_plan::LIGHT_LISTS_BINDING,
                },
                glsl: GlslLights {
                    block: "LightRecords",
                    capacity: phongc_plan::UNIFORM_RECORD_CAPACITY,
                },
            }),
        output: (shader.plan.equation.output == phongc_plan::Output::Srgb).then_some("srgb"),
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
            glsl_version: version.name(),
            glsl_clip_space: clip_space.name(),
            shaders: Vec::new(),
        };
        // Serialising plain structs of strings and integers cannot fail.
        let text = serde_json::to_string_pretty(&header).unwrap_or_default();
        // `"shaders": []\n}` → `"shaders": [`: entries follow.
        out.write_all(text.trim_end_matches(['\n', '}', ']', ' ']).as_bytes())?;
        Ok(Document { out, entries: 0 })
    }

    pub fn push(&mut self, entry: Entry) -> std::io::Result<()> {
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
