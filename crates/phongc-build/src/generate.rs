//! The Rust source of the generated module.

use phongc::CompiledShader;
use phongc::plan::{BindingKind, Coefficient, Exponent, MemberType, StructLayout};
use std::fmt::Write;

mod blocks;
mod program;
mod values;
mod wgpu;

use blocks::*;
use program::*;
use wgpu::*;

/// The Rust type of a uniform member: WGSL's `mat3x3<f32>` columns are 16 bytes apart.
fn rust_type(ty: MemberType) -> &'static str {
    match ty {
        MemberType::F32 => "f32",
        MemberType::Vec3 => "[f32; 3]",
        MemberType::Vec4 => "[f32; 4]",
        MemberType::Mat3x3 => "[[f32; 4]; 3]",
        MemberType::Mat4x4 => "[[f32; 4]; 4]",
    }
}

/// The `Shader` enum: one variant per module, so that an engine picks a scene object's
/// module with a `match` on its `shader`.
fn shader_enum(out: &mut String, shaders: &[CompiledShader], names: &[(String, String)]) {
    let _ = writeln!(
        out,
        "\n/// Every shader of the program, one variant per module: a scene object's `shader` is\n\
         /// one, so an engine picks the module that draws it with a `match`."
    );
    let _ = writeln!(out, "#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]");
    let _ = writeln!(out, "pub enum Shader {{");
    for (shader, (module, variant)) in shaders.iter().zip(names) {
        let _ = writeln!(out, "    /// `{}`: the module [`{module}`].", shader.name());
        let _ = writeln!(out, "    {variant},");
    }
    let _ = writeln!(out, "}}");
    let _ = writeln!(out, "#[allow(dead_code)]");
    let _ = writeln!(out, "impl Shader {{");
    let _ = writeln!(out, "    /// Every shader, in the modules' order.");
    let all: Vec<String> = names.iter().map(|(_, v)| format!("Shader::{v}")).collect();
    let _ = writeln!(
        out,
        "    pub const ALL: [Shader; {}] = [{}];",
        names.len(),
        all.join(", ")
    );
    let _ = writeln!(
        out,
        "    /// Its name in the program (`<scene>.<object>` for a scene object's): its module's `NAME`."
    );
    let _ = writeln!(out, "    pub const fn name(self) -> &'static str {{");
    let _ = writeln!(out, "        match self {{");
    for (module, variant) in names {
        let _ = writeln!(out, "            Shader::{variant} => {module}::NAME,");
    }
    let _ = writeln!(out, "        }}");
    let _ = writeln!(out, "    }}");
    let _ = writeln!(out, "}}");
}

fn material_constants(out: &mut String, shader: &CompiledShader) {
    let plan = &shader.plan;
    let constant = |c: Option<Coefficient>| match c {
        Some(Coefficient::Constant(v)) => Some(v),
        None => Some([0.0; 3]),
        _ => None,
    };
    let mut lines = Vec::new();
    for (name, value) in [
        ("EMISSIVE", constant(plan.equation.emissive)),
        ("AMBIENT", constant(plan.equation.ambient)),
        (
            "DIFFUSE",
            constant(plan.equation.diffuse.or(plan.equation.unlit)),
        ),
        (
            "SPECULAR",
            constant(plan.equation.specular.map(|s| s.coefficient)),
        ),
    ] {
        if let Some([r, g, b]) = value {
            lines.push(format!(
                "        pub const {name}: [f32; 3] = [{r:?}, {g:?}, {b:?}];"
            ));
        }
    }
    match plan.equation.specular.map(|s| s.exponent) {
        Some(Exponent::Constant(n)) => {
            lines.push(format!("        pub const SHININESS: f32 = {n:?};"))
        }
        Some(Exponent::Zero) => lines.push("        pub const SHININESS: f32 = 0.0;".into()),
        _ => {}
    }
    if plan.equation.needs_material_uniform() || lines.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "    /// The baked material's coefficients as the shader uses them (zero where dropped)."
    );
    let _ = writeln!(out, "    pub mod material {{");
    for line in lines {
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(out, "    }}");
}

/// What the generated module holds beyond WGSL, SPIR-V and the structs.
#[derive(Clone, Copy, Debug, Default)]
pub struct Extras {
    /// `vertex_buffer_layouts()` (the `wgpu` feature).
    pub wgpu: bool,
    /// `MSL: &str`, Metal Shading Language 2.0 (the `msl` feature).
    pub msl: bool,
    /// `HLSL: &str`, shader model 5.1 (the `hlsl` feature).
    pub hlsl: bool,
}

impl Extras {
    /// As the crate's features select.
    pub fn from_features() -> Self {
        Extras {
            wgpu: cfg!(feature = "wgpu"),
            msl: cfg!(feature = "msl"),
            hlsl: cfg!(feature = "hlsl"),
        }
    }
}

/// The Rust source of the module for `shaders`, with the `extras` asked for.
pub fn generate(shaders: &[CompiledShader], extras: Extras) -> Result<String, phongc::Error> {
    generate_with_materials(shaders, &[], extras)
}

/// [`generate`], with a `materials` module holding every one of `materials` (a uniform-
/// material shader's `Material` takes their coefficients; a textured one names its files).
pub fn generate_with_materials(
    shaders: &[CompiledShader],
    materials: &[phongc::program::Material],
    extras: Extras,
) -> Result<String, phongc::Error> {
    let mut out = generate_shaders(shaders, extras)?;
    if !materials.is_empty() {
        materials_module(&mut out, materials);
    }
    Ok(out)
}

/// The module for a whole program, and the files it includes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Generated {
    /// The Rust source.
    pub source: String,
    /// The scenes' vertex data and textures: `(file name, bytes)`, each to be written
    /// into `$OUT_DIR/phongc_data/` before the source is compiled.
    pub data_files: Vec<(String, Vec<u8>)>,
    /// The files besides the `.phong` sources that the module was made from (each OBJ and
    /// texture of a scene): a build script reruns when one changes.
    pub inputs: Vec<std::path::PathBuf>,
}

/// [`generate_with_materials`] for `program`'s materials, with a `scenes` module holding
/// every scene of `program` (camera, lights, objects and their meshes) where it has any.
pub fn generate_program(
    shaders: &[CompiledShader],
    program: &phongc::program::Program,
    extras: Extras,
) -> Result<Generated, crate::BuildError> {
    let mut source = generate_with_materials(shaders, &program.materials, extras)?;
    let mut generated = Generated {
        source: String::new(),
        data_files: Vec::new(),
        inputs: Vec::new(),
    };
    if !program.scenes.is_empty() {
        let data = crate::scenes::scenes_module(&mut source, program, shaders, extras.wgpu)
            .map_err(crate::BuildError::Texture)?;
        generated.data_files = data.files.into_iter().map(|f| (f.name, f.bytes)).collect();
        generated.inputs = data.inputs;
    }
    generated.source = source;
    Ok(generated)
}

/// The shader modules and the shared blocks.
fn generate_shaders(shaders: &[CompiledShader], extras: Extras) -> Result<String, phongc::Error> {
    let mut out = String::from(
        "// @generated by phongc-build. Do not edit: change the .phong files instead.\n",
    );
    out.push_str(LAST_VERTEX_ORDER);
    let blocks = Blocks::of(shaders);
    blocks.write(&mut out);
    if shaders
        .iter()
        .any(|s| s.plan.equation.lights.dynamic().is_some())
    {
        light_records(&mut out);
    }
    if extras.wgpu {
        vertex_types(&mut out, shaders);
    }
    let names = crate::names::shader_names(shaders);
    for (shader, (module, _)) in shaders.iter().zip(&names) {
        let _ = writeln!(out, "\n/// The shader `{}`.", shader.name());
        // The shader's own name, kept as written (`mill_Material` from an MTL): no warning
        // in the crate that includes it.
        let _ = writeln!(out, "#[allow(dead_code, non_snake_case, clippy::all)]");
        let _ = writeln!(out, "pub mod {module} {{");
        constants(&mut out, shader);
        sources(&mut out, shader, extras)?;
        bindings(&mut out, shader, &blocks);
        material_constants(&mut out, shader);
        if extras.wgpu {
            vertex_layouts(&mut out, shader);
            interleaved_vertex(&mut out, shader);
            sampler_descriptor(&mut out, shader);
            pipeline_helpers(&mut out);
            bind_group(&mut out, shader);
        }
        let _ = writeln!(out, "}}");
    }
    shader_enum(&mut out, shaders, &names);
    Ok(out)
}

/// A Rust string literal of `text` that keeps its lines: a raw string with enough `#`s.
fn raw_string(text: &str) -> String {
    let mut hashes = String::from("#");
    while text.contains(&format!("\"{hashes}")) {
        hashes.push('#');
    }
    format!("r{hashes}\"{text}\"{hashes}")
}

/// The shader's name, key, flags and entry points, each with its doc comment.
fn constants(out: &mut String, shader: &CompiledShader) {
    let plan = &shader.plan;
    let flat = plan.equation.color_interpolation == phongc::plan::VaryingInterpolation::Flat;
    let items = [
        (
            "Its name in the program.",
            format!("NAME: &str = {:?}", shader.name()),
        ),
        (
            "Equal for two shaders exactly when their code is the same.",
            format!("VARIANT_KEY: &str = {:?}", plan.variant_key()),
        ),
        (
            "Whether back faces are drawn too (no culling) and lit as back faces.",
            format!("TWO_SIDED: bool = {}", plan.equation.two_sided.is_some()),
        ),
        (
            "Whether the image is stored sRGB-encoded (its scene's `output = srgb`): draw \
             into an `Rgba8UnormSrgb` target (OpenGL: `GL_FRAMEBUFFER_SRGB` over an \
             `GL_SRGB8_ALPHA8` buffer), which encodes what the shader writes; else into \
             `Rgba8Unorm`, I as it is.",
            format!(
                "SRGB_TARGET: bool = {}",
                plan.equation.output == phongc::plan::Output::Srgb
            ),
        ),
        (
            "Each texture binding's number and the format its texels are uploaded in, as \
             the manifest names it (`\"rgba8unorm-srgb\"`: sRGB-encoded, decoded when \
             sampled; `\"rgba16float\"`: read as stored, `half_float_texels`).",
            format!(
                "TEXTURE_FORMATS: &[(u32, &str)] = &[{}]",
                plan.interface()
                    .bindings
                    .iter()
                    .filter_map(|b| match b.kind {
                        phongc::plan::BindingKind::Texture(_, encoding) => Some(format!(
                            "({}, {:?})",
                            b.binding,
                            phongc::texel_format(encoding)
                        )),
                        _ => None,
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
        (
            "Whether it is drawn after the opaque shaders, blended src-alpha / \
             one-minus-src-alpha, without writing depth (a material alpha below 1).",
            format!(
                "TRANSLUCENT: bool = {}",
                plan.equation.alpha.is_some_and(|a| a.blends())
            ),
        ),
        (
            "For a cut-out (docs/language.md \"Cut-outs\"), the alpha below which its \
             fragments are discarded: drawn with the opaque shaders, writing depth.",
            format!(
                "ALPHA_CUTOFF: Option<f32> = {}",
                plan.equation
                    .alpha
                    .and_then(|a| a.cutoff)
                    .map_or("None".to_string(), |c| format!("Some({c:?})"))
            ),
        ),
        (
            "For a flat shader, the vertex of each triangle it is lit at (`\"first\"`, as \
             in WebGPU and Vulkan); hosts that take the last draw `super::last_vertex_order`.",
            format!(
                "PROVOKING_VERTEX: Option<&str> = {}",
                if flat { "Some(\"first\")" } else { "None" }
            ),
        ),
        (
            "For a shader with dynamic lights, the lists its storage targets visit: \
             `\"cluster\"` (per pixel: `super::lights`' cluster lists, `Lights::cluster_grid`) \
             or `\"object\"` (per vertex: `Camera::light_list_start` and `_length`); `None` \
             for baked lights.",
            format!(
                "DYNAMIC_LIGHTS: Option<&str> = {}",
                match plan.dynamic_lights() {
                    None => "None".to_string(),
                    Some(lights) => format!("Some({:?})", lights.selection.name()),
                }
            ),
        ),
        (
            "The vertex entry point.",
            format!("VERTEX_ENTRY: &str = {:?}", phongc::VERTEX_ENTRY),
        ),
        (
            "The fragment entry point.",
            format!("FRAGMENT_ENTRY: &str = {:?}", phongc::FRAGMENT_ENTRY),
        ),
    ];
    for (doc, item) in items {
        let _ = writeln!(out, "    /// {doc}");
        let _ = writeln!(out, "    pub const {item};");
    }
}

/// The shader's code: WGSL and SPIR-V, and MSL and HLSL where asked for.
fn sources(out: &mut String, shader: &CompiledShader, extras: Extras) -> Result<(), phongc::Error> {
    let _ = writeln!(out, "    /// WGSL source, both entry points.");
    let _ = writeln!(
        out,
        "    pub const WGSL: &str = {};",
        raw_string(&shader.wgsl()?)
    );
    let words = shader.spirv()?;
    let _ = writeln!(out, "    /// SPIR-V 1.0, both entry points.");
    let _ = writeln!(out, "    pub const SPIRV: &[u32] = &[");
    for chunk in words.chunks(8) {
        let line: Vec<String> = chunk.iter().map(|w| format!("0x{w:08x}")).collect();
        let _ = writeln!(out, "        {},", line.join(", "));
    }
    let _ = writeln!(out, "    ];");
    if extras.msl {
        let _ = writeln!(
            out,
            "    /// Metal Shading Language 2.0, both entry points."
        );
        let _ = writeln!(
            out,
            "    pub const MSL: &str = {};",
            raw_string(&shader.msl()?)
        );
    }
    if extras.hlsl {
        let _ = writeln!(out, "    /// HLSL, shader model 5.1, both entry points.");
        let _ = writeln!(
            out,
            "    pub const HLSL: &str = {};",
            raw_string(&shader.hlsl()?)
        );
    }
    Ok(())
}

/// The vertex inputs, each binding's number and each uniform's struct (a re-export of
/// its shared type in `blocks`).
fn bindings(out: &mut String, shader: &CompiledShader, blocks: &Blocks<'_>) {
    let interface = shader.plan.interface();
    let inputs: Vec<String> = interface
        .vertex_inputs
        .iter()
        .map(|v| format!("({}, {:?}, {})", v.location, v.name, v.format.components()))
        .collect();
    let _ = writeln!(
        out,
        "    /// `(location, name, f32 components)` of each vertex input."
    );
    let _ = writeln!(
        out,
        "    pub const VERTEX_INPUTS: &[(u32, &str, u32)] = &[{}];",
        inputs.join(", ")
    );
    for binding in &interface.bindings {
        let _ = writeln!(
            out,
            "    /// `@group({}) @binding({})` of `{}`.",
            binding.group, binding.binding, binding.name
        );
        let _ = writeln!(
            out,
            "    pub const {}_BINDING: u32 = {};",
            binding.name.to_uppercase(),
            binding.binding
        );
        // A texture's format, as phongc's renderers upload it (the manifest's
        // `texel_format`): what the host must create it in, with its full mip chain.
        if let BindingKind::Texture(_, encoding) = binding.kind {
            let _ = writeln!(
                out,
                "    /// The format `{}` is uploaded in, with its full mip chain (`phongc_host::texture::mip_chain`): {}.",
                binding.name,
                match encoding {
                    phongc::plan::Encoding::Srgb =>
                        "sRGB-encoded RGBA8, decoded to linear light by the sampler",
                    phongc::plan::Encoding::Linear =>
                        "linear half floats of the stored texels (c / 255)",
                }
            );
            let _ = writeln!(
                out,
                "    pub const {}_FORMAT: &str = {:?};",
                binding.name.to_uppercase(),
                phongc::texel_format(encoding)
            );
        }
        if let Some(layout) = binding.layout() {
            let _ = writeln!(
                out,
                "    /// The `{}` uniform (shared with every shader whose `{}` is the same).",
                layout.type_name, layout.type_name
            );
            let _ = writeln!(
                out,
                "    pub use super::blocks::{} as {};",
                blocks.name(layout),
                layout.type_name
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn generated(text: &str) -> String {
        let compilation = phongc::compile_str("t.phong", text);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        generate(&compilation.shaders().unwrap(), Extras::default()).unwrap()
    }

    /// A cut-out (docs/language.md "Cut-outs") is drawn with the opaque shaders, and its
    /// module says the cutoff; a translucent one blends.
    #[test]
    fn a_cut_out_is_not_translucent_and_gives_its_cutoff() {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/corpus/mtl/bush");
        let text = |material: &str| {
            let compilation = phongc::compile(vec![phongc::Source {
                name: "t.phong".into(),
                text: format!(
                    "material m {{ diffuse = texture(\"Leaves_TwistedTree_C.png\"); alpha = texture(\"Leaves_TwistedTree_C.png\"){material} }}\n\
                     scene s {{ object o {{ mesh = plane; material = m; model = phong }} }}\n"
                ),
                dir: dir.clone(),
            }]);
            assert!(
                !compilation.has_errors(),
                "{}",
                compilation.render_diagnostics()
            );
            generate(&compilation.shaders().unwrap(), Extras::default()).unwrap()
        };
        let cutout = text("; alpha_cutoff = 0.5");
        assert!(cutout.contains("TRANSLUCENT: bool = false"), "{cutout}");
        assert!(
            cutout.contains("ALPHA_CUTOFF: Option<f32> = Some(0.5)"),
            "{cutout}"
        );
        let blended = text("");
        assert!(blended.contains("TRANSLUCENT: bool = true"), "{blended}");
        assert!(
            blended.contains("ALPHA_CUTOFF: Option<f32> = None"),
            "{blended}"
        );
    }

    #[test]
    fn the_wgpu_feature_gets_typed_bind_group_helpers_one_field_per_binding() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scenes");
        let sources = phongc::load_sources(&[dir.join("textured.phong")]).unwrap();
        let compilation = phongc::compile(sources);
        let shaders = compilation.shaders().unwrap();
        let extras = Extras {
            wgpu: true,
            ..Extras::default()
        };
        let text = generate(&shaders, extras).unwrap();
        let globe = &text[text.find("pub mod textured_globe").unwrap()..];
        // The module ends where the next one's doc comment starts (the raw WGSL inside
        // it has lines of its own that are a lone `}`).
        let globe = &globe[..globe.find("\n}\n\n/// ").unwrap_or(globe.len())];
        for expected in [
            // ka and kd sample one file: one texture binding, no `ambient_texture`.
            "pub const BIND_GROUP_LAYOUT_ENTRIES: [wgpu::BindGroupLayoutEntry; 4]",
            "pub fn create_bind_group_layout(device: &wgpu::Device)",
            "pub fn create_pipeline_layout(",
            "pub camera: wgpu::BufferBinding<'a>,",
            "pub texture_sampler: &'a wgpu::Sampler,",
            "pub diffuse_texture: &'a wgpu::TextureView,",
            "wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(resources.diffuse_texture) }",
            "min_binding_size: wgpu::BufferSize::new(",
        ] {
            assert!(globe.contains(expected), "{expected} missing:\n{globe}");
        }
        assert!(!globe.contains("ambient_texture"), "{globe}");
        // Without the feature, none of it.
        let plain = generate(&shaders, Extras::default()).unwrap();
        assert!(!plain.contains("BIND_GROUP_LAYOUT_ENTRIES"));
    }

    #[test]
    fn structs_have_private_padding_a_const_constructor_and_the_helpers_a_host_needs() {
        let compilation = phongc::compile_str(
            "a.phong",
            "material shiny : jade { shininess = 40 }\n\
             shader s { material = ruby; model = phong; lights = [point] }\n\
             shader d { model = gouraud; lights = dynamic }",
        );
        let shaders = compilation.shaders().unwrap();
        let materials = &compilation.program().unwrap().materials;
        let extras = Extras {
            wgpu: true,
            ..Extras::default()
        };
        let text = generate_with_materials(&shaders, materials, extras).unwrap();
        for expected in [
            // No public padding: values are made with `new`.
            "        _pad0: [u32; 1],",
            "pub const fn new(view_proj: [[f32; 4]; 4], model: [[f32; 4]; 4]",
            "pub const fn mat3_columns(c: [[f32; 3]; 3]) -> [[f32; 4]; 3]",
            // The pipeline's parts.
            "pub fn create_shader_module(device: &wgpu::Device) -> wgpu::ShaderModule",
            "pub fn vertex_state<'a>(",
            "pub fn fragment_state<'a>(",
            "pub fn primitive_state(mirrors: bool) -> wgpu::PrimitiveState",
            "pub fn vertex_buffer_layouts() -> [Option<wgpu::VertexBufferLayout<'static>>; 2]",
            // One vertex type per input set, shared: each module names its own `Vertex`.
            "pub struct PositionNormal {\n        /// `@location(0)`.\n        pub position: [f32; 3],\n        /// `@location(1)`.\n        pub normal: [f32; 3],\n    }",
            "pub use super::vertices::PositionNormal as Vertex;",
            "pub fn interleaved_vertex_buffer_layouts()",
            // Every material, the library's and the program's.
            "pub const JADE: Coefficients = Coefficients { emissive: [0.0, 0.0, 0.0], ambient: [0.135, 0.2225, 0.1575]",
            "pub const SHINY: Coefficients = Coefficients {",
            "shininess: 40.0,",
            // One function fills any shader's blocks.
            "pub trait CameraBlock: bytemuck::Pod {",
            "pub trait LightsBlock: bytemuck::Pod {",
            "v.lights.get(0).map_or(Default::default(), |l| l.position)",
            "pub const fn values(&self) -> super::blocks::MaterialValues {",
            // The run-time lights.
            "pub mod lights {",
            "pub const GLSL_CAPACITY: usize = 170;",
            "pub const DYNAMIC_LIGHTS: Option<&str> = Some(\"object\");",
        ] {
            assert!(text.contains(expected), "{expected} missing");
        }
        assert!(!text.contains("pub _pad"), "public padding");
        // Every module of these inputs takes the one type.
        assert_eq!(text.matches("pub struct PositionNormal {").count(), 1);
        assert_eq!(
            text.matches("pub use super::vertices::PositionNormal as Vertex;")
                .count(),
            shaders
                .iter()
                .filter(|s| super::wgpu::vertex_type_name(s) == "PositionNormal")
                .count()
        );
    }

    #[test]
    fn msl_and_hlsl_are_emitted_when_asked_for() {
        let compilation = phongc::compile_str(
            "a.phong",
            "shader s { material = ruby; model = phong; lights = [point] }",
        );
        let shaders = compilation.shaders().unwrap();
        let plain = generate(&shaders, Extras::default()).unwrap();
        assert!(!plain.contains("pub const MSL") && !plain.contains("pub const HLSL"));
        let both = Extras {
            msl: true,
            hlsl: true,
            ..Extras::default()
        };
        let text = generate(&shaders, both).unwrap();
        // The constants hold the writers' own text.
        assert!(text.contains(&format!(
            "pub const MSL: &str = {};",
            raw_string(&shaders[0].msl().unwrap())
        )));
        assert!(text.contains(&format!(
            "pub const HLSL: &str = {};",
            raw_string(&shaders[0].hlsl().unwrap())
        )));
    }

    #[test]
    fn changing_the_viewer_changes_the_camera_struct() {
        let local = generated(
            "shader s { material = ruby; model = phong; lights = [point]; viewer = local }",
        );
        let infinite = generated(
            "shader s { material = ruby; model = phong; lights = [point]; viewer = infinite }",
        );
        // The shader's own struct, not the values every shape is filled from.
        let camera = |text: &str| {
            let body = text
                .split("pub struct Camera_")
                .nth(1)
                .expect("a Camera block");
            body[..body.find("\n    }").unwrap_or(body.len())].to_string()
        };
        assert!(camera(&local).contains("pub eye_position: [f32; 3],"));
        assert!(!camera(&local).contains("view_direction"));
        assert!(camera(&infinite).contains("pub view_direction: [f32; 3],"));
        assert!(local.contains(", eye_position) == 176"));
    }

    #[test]
    fn padding_fills_every_gap_and_the_tail() {
        let text = generated("shader s { model = gouraud; lights = [point] }");
        // Material: four vec3s at 0, 16, 32, 48 with shininess packed at 60: three pads.
        assert!(text.contains(
            "        _pad0: [u32; 1],\n        /// `vec3<f32>` in WGSL.\n        pub ambient"
        ));
        let material = text
            .split("pub struct Material_")
            .nth(1)
            .expect("a Material block");
        assert!(material.contains(", shininess) == 60"));
        assert!(material.contains(">() == 64"));
    }

    #[test]
    fn a_textured_shader_gets_its_sampler_and_texture_bindings_and_a_two_float_uv_buffer() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scenes");
        let compilation = phongc::compile(vec![phongc::Source {
            name: "t.phong".into(),
            text: "material t { diffuse = texture(\"bands.png\") }\n\
                   shader s { material = t; model = phong; lights = [directional] }"
                .into(),
            dir,
        }]);
        assert!(
            !compilation.has_errors(),
            "{}",
            compilation.render_diagnostics()
        );
        let extras = Extras {
            wgpu: true,
            ..Extras::default()
        };
        let text = generate(&compilation.shaders().unwrap(), extras).unwrap();
        assert!(
            text.contains("pub const TEXTURE_SAMPLER_BINDING: u32 = 3;"),
            "{text}"
        );
        assert!(text.contains("pub const DIFFUSE_TEXTURE_BINDING: u32 = 4;"));
        assert!(!text.contains("AMBIENT_TEXTURE_BINDING"));
        assert!(text.contains("(3, \"uv\", 2)"));
        assert!(
            text.contains("format: wgpu::VertexFormat::Float32x2, offset: 0, shader_location: 3")
        );
        assert!(text.contains("array_stride: 8,"));
    }

    #[test]
    fn scene_objects_get_module_names_and_baked_materials_their_constants() {
        let text = generated(
            "scene demo { light l { direction = (0, 0, -1) }\n object ball { mesh = cube; material = chrome; model = blinn } }",
        );
        assert!(text.contains("pub mod demo_ball {"));
        assert!(text.contains("pub const NAME: &str = \"demo.ball\";"));
        assert!(text.contains("pub const DIFFUSE: [f32; 3] = [0.4, 0.4, 0.4];"));
        assert!(text.contains("pub const SHININESS: f32 = 76.8;"));
    }

    /// Shaders whose uniform blocks have one layout share one Rust type; blocks whose
    /// layouts differ get two. The WGSL is a raw string that keeps its lines.
    #[test]
    fn identical_blocks_are_one_type_and_sources_keep_their_lines() {
        let text = generated(
            "shader a { material = ruby; model = phong; lights = [point] }\n\
             shader b { material = gold; model = phong; lights = [point] }\n\
             shader c { material = gold; model = phong; lights = [point]; viewer = infinite }",
        );
        let cameras = text.matches("    pub struct Camera_").count();
        assert_eq!(cameras, 2, "a and b share one Camera, c's differs");
        let reexports: Vec<&str> = text
            .lines()
            .filter(|l| l.trim_start().starts_with("pub use super::blocks::Camera_"))
            .collect();
        assert_eq!(reexports.len(), 3);
        assert_eq!(reexports[0], reexports[1]);
        assert_ne!(reexports[1], reexports[2]);
        assert!(text.contains("pub const WGSL: &str = r#\"struct Camera {\n"));
        assert_eq!(raw_string("a \"# b"), "r##\"a \"# b\"##");
    }

    /// docs/language.md, "What a generated shader expects": a flat shader says which vertex it is lit at, and the file carries the
    /// reordering a last-vertex host needs; a shader called `blocks` does not collide with
    /// the shared structs' module.
    #[test]
    fn flat_shaders_name_their_provoking_vertex() {
        let text = generated(
            "shader blocks { material = ruby; model = flat; lights = [point] }\n\
             shader smooth { material = ruby; model = phong; lights = [point] }",
        );
        let flat = &text[text.find("pub mod blocks_2 {").expect("renamed")..];
        assert!(flat.contains("pub const PROVOKING_VERTEX: Option<&str> = Some(\"first\");"));
        let smooth = &text[text.find("pub mod smooth {").unwrap()..];
        assert!(smooth.contains("pub const PROVOKING_VERTEX: Option<&str> = None;"));
        assert!(text.contains("pub fn last_vertex_order(indices: &[u32]) -> Vec<u32>"));
    }
}
