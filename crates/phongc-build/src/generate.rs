//! The Rust source of the generated module.

use phongc::CompiledShader;
use phongc::plan::{BindingKind, Coefficient, Exponent, MemberType, StructLayout};
use std::fmt::Write;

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

/// The shader's name as a Rust module name: `demo.ball` → `demo_ball`, unique in the file
/// (a second `demo_ball` is `demo_ball_2`).
fn module_name(name: &str, taken: &mut phongc::UniqueNames) -> String {
    taken.claim(&name.replace('.', "_"))
}

fn uniform_struct(out: &mut String, name: &str, layout: &StructLayout) {
    let _ = writeln!(
        out,
        "    /// The `{}` uniform, laid out as naga lays it out (checked below).",
        layout.type_name
    );
    let _ = writeln!(out, "    #[repr(C)]");
    let _ = writeln!(
        out,
        "    #[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]"
    );
    let _ = writeln!(out, "    pub struct {name} {{");
    let (mut cursor, mut pads) = (0u32, Vec::new());
    let mut pad = |out: &mut String, from: u32, to: u32| {
        if to > from {
            let _ = writeln!(
                out,
                "        _pad{}: [u32; {}],",
                pads.len(),
                (to - from) / 4
            );
            pads.push((to - from) / 4);
        }
    };
    for member in &layout.members {
        pad(out, cursor, member.offset);
        let _ = writeln!(out, "        /// `{}` in WGSL.", member.ty.wgsl());
        let _ = writeln!(
            out,
            "        pub {}: {},",
            member.name(),
            rust_type(member.ty)
        );
        cursor = member.offset + member.ty.size();
    }
    pad(out, cursor, layout.size);
    let _ = writeln!(out, "    }}");
    // The padding is private: a value is made with `new`, every member named in order.
    let parameters: Vec<String> = layout
        .members
        .iter()
        .map(|m| format!("{}: {}", m.name(), rust_type(m.ty)))
        .collect();
    let mut fields: Vec<String> = layout.members.iter().map(|m| m.name()).collect();
    fields.extend(
        pads.iter()
            .enumerate()
            .map(|(i, n)| format!("_pad{i}: [0; {n}]")),
    );
    let _ = writeln!(out, "    impl {name} {{");
    let _ = writeln!(
        out,
        "        /// Every member, in the struct's order; the padding is zero."
    );
    let _ = writeln!(out, "        #[allow(clippy::too_many_arguments)]");
    let _ = writeln!(
        out,
        "        pub const fn new({}) -> Self {{ Self {{ {} }} }}",
        parameters.join(", "),
        fields.join(", ")
    );
    let _ = writeln!(out, "    }}");
    let _ = writeln!(
        out,
        "    const _: () = assert!(::core::mem::size_of::<{name}>() == {});",
        layout.size
    );
    for member in &layout.members {
        let _ = writeln!(
            out,
            "    const _: () = assert!(::core::mem::offset_of!({name}, {}) == {});",
            member.name(),
            member.offset
        );
    }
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

fn vertex_layouts(out: &mut String, shader: &CompiledShader) {
    let inputs = &shader.plan.interface().vertex_inputs;
    let n = inputs.len();
    let _ = writeln!(
        out,
        "    /// One attribute per vertex buffer, in `VERTEX_INPUTS` order."
    );
    let _ = writeln!(
        out,
        "    pub static VERTEX_ATTRIBUTES: [[wgpu::VertexAttribute; 1]; {n}] = ["
    );
    for input in inputs {
        let _ = writeln!(
            out,
            "        [wgpu::VertexAttribute {{ format: wgpu::VertexFormat::{:?}, offset: 0, shader_location: {} }}],",
            input.format, input.location
        );
    }
    let _ = writeln!(out, "    ];");
    let _ = writeln!(
        out,
        "    /// The vertex buffer layouts, one tightly packed buffer per input, bound in\n    \
         /// `VERTEX_INPUTS` order (slot i holds input i, whatever its location): what\n    \
         /// `wgpu::VertexState::buffers` takes."
    );
    let _ = writeln!(
        out,
        "    pub fn vertex_buffer_layouts() -> [Option<wgpu::VertexBufferLayout<'static>>; {n}] {{"
    );
    let _ = writeln!(out, "        [");
    for (i, input) in inputs.iter().enumerate() {
        let _ = writeln!(
            out,
            "            Some(wgpu::VertexBufferLayout {{ array_stride: {}, step_mode: wgpu::VertexStepMode::Vertex, attributes: &VERTEX_ATTRIBUTES[{i}] }}),",
            4 * input.format.components()
        );
    }
    let _ = writeln!(out, "        ]");
    let _ = writeln!(out, "    }}");
}

/// The interleaved alternative to one buffer per input: a `Pod` vertex of exactly the
/// inputs the shader reads, and its one-buffer layout.
fn interleaved_vertex(out: &mut String, shader: &CompiledShader) {
    let inputs = &shader.plan.interface().vertex_inputs;
    let _ = writeln!(
        out,
        "    /// One vertex of the inputs this shader reads, interleaved in one buffer (the\n    \
         /// alternative to one buffer per input): bind it with `interleaved_vertex_buffer_layouts()`."
    );
    let _ = writeln!(out, "    #[repr(C)]");
    let _ = writeln!(
        out,
        "    #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]"
    );
    let _ = writeln!(out, "    pub struct Vertex {{");
    for input in inputs {
        let _ = writeln!(out, "        /// `@location({})`.", input.location);
        let _ = writeln!(
            out,
            "        pub {}: [f32; {}],",
            input.name,
            input.format.components()
        );
    }
    let _ = writeln!(out, "    }}");
    let _ = writeln!(out, "    /// [`Vertex`]'s attributes at their offsets.");
    let _ = writeln!(
        out,
        "    pub static INTERLEAVED_ATTRIBUTES: [wgpu::VertexAttribute; {}] = [",
        inputs.len()
    );
    for input in inputs {
        let _ = writeln!(
            out,
            "        wgpu::VertexAttribute {{ format: wgpu::VertexFormat::{:?}, offset: ::core::mem::offset_of!(Vertex, {}) as u64, shader_location: {} }},",
            input.format, input.name, input.location
        );
    }
    let _ = writeln!(out, "    ];");
    let _ = writeln!(
        out,
        "    /// One buffer of [`Vertex`]es: what `wgpu::VertexState::buffers` takes."
    );
    let _ = writeln!(
        out,
        "    pub fn interleaved_vertex_buffer_layouts() -> [Option<wgpu::VertexBufferLayout<'static>>; 1] {{"
    );
    let _ = writeln!(
        out,
        "        [Some(wgpu::VertexBufferLayout {{ array_stride: ::core::mem::size_of::<Vertex>() as u64, step_mode: wgpu::VertexStepMode::Vertex, attributes: &INTERLEAVED_ATTRIBUTES }})]"
    );
    let _ = writeln!(out, "    }}");
}

/// A textured shader's samplers, as both of phongc's renderers sample (bilinear, level 0):
/// `SAMPLER` repeating, `CLAMP_SAMPLER` clamping to the edge, each where a binding has it.
fn sampler_descriptor(out: &mut String, shader: &CompiledShader) {
    let has = |addressing| {
        shader
            .plan
            .interface()
            .bindings
            .iter()
            .any(|b| b.kind == BindingKind::Sampler(addressing))
    };
    if has(phongc::plan::Addressing::Repeat) {
        out.push_str(SAMPLER_DESCRIPTOR);
    }
    if has(phongc::plan::Addressing::ClampToEdge) {
        out.push_str(
            &SAMPLER_DESCRIPTOR
                .replace("`texture_sampler`", "`clamp_sampler`")
                .replace("`repeat`", "clamped to the edge")
                .replace("pub const SAMPLER:", "pub const CLAMP_SAMPLER:")
                .replace(
                    "phongc material sampler",
                    "phongc clamping material sampler",
                )
                .replace("AddressMode::Repeat", "AddressMode::ClampToEdge"),
        );
    }
}

const SAMPLER_DESCRIPTOR: &str = r#"    /// The sampler `texture_sampler` is for: trilinear, `repeat`, as phongc's renderers and
    /// its CPU reference sample (with the texture bound as `Rgba8UnormSrgb`, decoded to
    /// linear before filtering, and its full mip chain uploaded:
    /// `phongc_host::texture::mip_chain`).
    pub const SAMPLER: wgpu::SamplerDescriptor<'static> = wgpu::SamplerDescriptor {
        label: Some("phongc material sampler"),
        address_mode_u: wgpu::AddressMode::Repeat,
        address_mode_v: wgpu::AddressMode::Repeat,
        address_mode_w: wgpu::AddressMode::Repeat,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        lod_min_clamp: 0.0,
        lod_max_clamp: 32.0,
        compare: None,
        anisotropy_clamp: 1,
        border_color: None,
    };
"#;

/// `create_shader_module`, `vertex_state`, `fragment_state` and `primitive_state`: what a
/// render pipeline descriptor takes of the shader (wgsl_to_wgpu has the first three).
fn pipeline_helpers(out: &mut String) {
    out.push_str(PIPELINE_HELPERS);
}

const PIPELINE_HELPERS: &str = r#"    /// The shader module, from [`WGSL`].
    pub fn create_shader_module(device: &wgpu::Device) -> wgpu::ShaderModule {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(NAME),
            source: wgpu::ShaderSource::Wgsl(::std::borrow::Cow::Borrowed(WGSL)),
        })
    }
    /// The pipeline's vertex stage: [`VERTEX_ENTRY`] of `module`, reading `buffers`
    /// (usually `&vertex_buffer_layouts()`).
    pub fn vertex_state<'a>(
        module: &'a wgpu::ShaderModule,
        buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    ) -> wgpu::VertexState<'a> {
        wgpu::VertexState { module, entry_point: Some(VERTEX_ENTRY), compilation_options: Default::default(), buffers }
    }
    /// The pipeline's fragment stage: [`FRAGMENT_ENTRY`] of `module`, writing `targets`.
    /// For a [`TRANSLUCENT`] shader blend them with `wgpu::BlendState::ALPHA_BLENDING`.
    pub fn fragment_state<'a>(
        module: &'a wgpu::ShaderModule,
        targets: &'a [Option<wgpu::ColorTargetState>],
    ) -> wgpu::FragmentState<'a> {
        wgpu::FragmentState { module, entry_point: Some(FRAGMENT_ENTRY), compilation_options: Default::default(), targets }
    }
    /// Triangle lists, counter-clockwise front faces (clockwise where the object's
    /// transform `mirrors`, an odd number of negative scales), back faces culled unless
    /// the shader is [`TWO_SIDED`].
    pub fn primitive_state(mirrors: bool) -> wgpu::PrimitiveState {
        wgpu::PrimitiveState {
            front_face: if mirrors { wgpu::FrontFace::Cw } else { wgpu::FrontFace::Ccw },
            cull_mode: if TWO_SIDED { None } else { Some(wgpu::Face::Back) },
            ..Default::default()
        }
    }
"#;

/// The bind group layout, a typed bind group constructor and the pipeline layout of group
/// 0, from the plan's bindings: what wgsl_to_wgpu and wgsl_bindgen derive from WGSL.
fn bind_group(out: &mut String, shader: &CompiledShader) {
    let bindings = &shader.plan.interface().bindings;
    let _ = writeln!(
        out,
        "    /// Group 0's layout entries, in binding order (every binding visible to both stages)."
    );
    let _ = writeln!(
        out,
        "    pub const BIND_GROUP_LAYOUT_ENTRIES: [wgpu::BindGroupLayoutEntry; {}] = [",
        bindings.len()
    );
    for binding in bindings {
        let ty = match &binding.kind {
            BindingKind::Uniform(layout) => format!(
                "wgpu::BindingType::Buffer {{ ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: wgpu::BufferSize::new({}) }}",
                layout.size
            ),
            BindingKind::Texture(..) => "wgpu::BindingType::Texture { sample_type: wgpu::TextureSampleType::Float { filterable: true }, view_dimension: wgpu::TextureViewDimension::D2, multisampled: false }".to_string(),
            BindingKind::Sampler(_) => {
                "wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)".to_string()
            }
            BindingKind::LightRecords(phongc::plan::RecordStorage::Storage)
            | BindingKind::LightLists => "wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Storage { read_only: true }, has_dynamic_offset: false, min_binding_size: None }".to_string(),
            BindingKind::LightRecords(phongc::plan::RecordStorage::Uniform) => "wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None }".to_string(),
        };
        let _ = writeln!(
            out,
            "        wgpu::BindGroupLayoutEntry {{ binding: {}, visibility: wgpu::ShaderStages::VERTEX_FRAGMENT, ty: {ty}, count: None }},",
            binding.binding
        );
    }
    let _ = writeln!(out, "    ];");
    let _ = writeln!(out, "    /// Group 0's layout.");
    let _ = writeln!(
        out,
        "    pub fn create_bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {{"
    );
    let _ = writeln!(
        out,
        "        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {{ label: Some(NAME), entries: &BIND_GROUP_LAYOUT_ENTRIES }})"
    );
    let _ = writeln!(out, "    }}");
    let _ = writeln!(
        out,
        "    /// The pipeline layout: group 0 alone, no immediates."
    );
    let _ = writeln!(
        out,
        "    pub fn create_pipeline_layout(device: &wgpu::Device, bind_group_layout: &wgpu::BindGroupLayout) -> wgpu::PipelineLayout {{"
    );
    let _ = writeln!(
        out,
        "        device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {{ label: Some(NAME), bind_group_layouts: &[Some(bind_group_layout)], immediate_size: 0 }})"
    );
    let _ = writeln!(out, "    }}");
    let _ = writeln!(
        out,
        "    /// What group 0 binds: one field per binding, typed by its kind."
    );
    let _ = writeln!(out, "    pub struct BindGroupResources<'a> {{");
    for binding in bindings {
        let (doc, ty) = match &binding.kind {
            BindingKind::Uniform(layout) => (
                format!("A buffer holding [`{}`].", layout.type_name),
                "wgpu::BufferBinding<'a>",
            ),
            BindingKind::Texture(_, encoding) => (
                match encoding {
                    phongc::plan::Encoding::Srgb => "An sRGB-encoded RGBA8 2D texture (`Rgba8UnormSrgb`: the sampler decodes it to linear) with its full mip chain (`phongc_host::texture::mip_chain`, `Encoding::Srgb`).",
                    phongc::plan::Encoding::Linear => "A 2D texture read as stored, a data map or a colour map under `output = linear`, as `Rgba16Float` (`phongc_host::texture::half_float_texels` of each level of `phongc_host::texture::mip_chain`, `Encoding::Linear`).",
                }
                .to_string(),
                "&'a wgpu::TextureView",
            ),
            BindingKind::Sampler(addressing) => (
                format!(
                    "A filtering sampler: trilinear, {}.",
                    match addressing {
                        phongc::plan::Addressing::Repeat => "repeat (`SAMPLER`)",
                        phongc::plan::Addressing::ClampToEdge =>
                            "clamped to the edge (`CLAMP_SAMPLER`)",
                    }
                ),
                "&'a wgpu::Sampler",
            ),
            BindingKind::LightRecords(_) => (
                "A storage buffer of the lights' 96-byte records (`phongc_host::LightRecord`, `phongc_host::storage_bytes`).".to_string(),
                "wgpu::BufferBinding<'a>",
            ),
            BindingKind::LightLists => (
                "A storage buffer of `u32` light lists (`phongc_gpu::SceneLights::lists`).".to_string(),
                "wgpu::BufferBinding<'a>",
            ),
        };
        let _ = writeln!(out, "        /// {doc}");
        let _ = writeln!(out, "        pub {}: {ty},", binding.name);
    }
    let _ = writeln!(out, "    }}");
    let _ = writeln!(
        out,
        "    /// Group 0's bind group, with `layout` from [`create_bind_group_layout`]."
    );
    let _ = writeln!(
        out,
        "    pub fn create_bind_group(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, resources: BindGroupResources<'_>) -> wgpu::BindGroup {{"
    );
    let _ = writeln!(
        out,
        "        device.create_bind_group(&wgpu::BindGroupDescriptor {{ label: Some(NAME), layout, entries: &["
    );
    for binding in bindings {
        let resource = match &binding.kind {
            BindingKind::Uniform(_) | BindingKind::LightRecords(_) | BindingKind::LightLists => {
                format!("wgpu::BindingResource::Buffer(resources.{})", binding.name)
            }
            BindingKind::Texture(..) => format!(
                "wgpu::BindingResource::TextureView(resources.{})",
                binding.name
            ),
            BindingKind::Sampler(_) => {
                format!("wgpu::BindingResource::Sampler(resources.{})", binding.name)
            }
        };
        let _ = writeln!(
            out,
            "            wgpu::BindGroupEntry {{ binding: {}, resource: {resource} }},",
            binding.binding
        );
    }
    let _ = writeln!(out, "        ] }})");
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
    /// The scenes' vertex data: `(file name, bytes)`, each to be written into
    /// `$OUT_DIR/phongc_meshes/` before the source is compiled.
    pub mesh_files: Vec<(String, Vec<u8>)>,
}

/// [`generate_with_materials`] for `program`'s materials, with a `scenes` module holding
/// every scene of `program` (camera, lights, objects and their meshes) where it has any.
pub fn generate_program(
    shaders: &[CompiledShader],
    program: &phongc::program::Program,
    extras: Extras,
) -> Result<Generated, phongc::Error> {
    let mut source = generate_with_materials(shaders, &program.materials, extras)?;
    let mut mesh_files = Vec::new();
    if !program.scenes.is_empty() {
        mesh_files = crate::scenes::scenes_module(&mut source, &program.scenes, shaders)
            .into_iter()
            .map(|f| (f.name, f.bytes))
            .collect();
    }
    Ok(Generated { source, mesh_files })
}

/// Every material's coefficients, one constant each, named in upper case.
fn materials_module(out: &mut String, materials: &[phongc::program::Material]) {
    use phongc::program::Coefficient as C;
    // A user material shadows a built-in one of its name: the last one counts.
    let mut named: Vec<(String, &phongc::program::Material)> = Vec::new();
    for m in materials {
        named.retain(|(_, earlier)| earlier.name != m.name);
        named.push((String::new(), m));
    }
    let mut taken = phongc::UniqueNames::new();
    for (constant, m) in &mut named {
        *constant = taken.claim(&m.name.to_uppercase());
    }
    let rgb = |c: [f64; 3]| format!("[{:?}, {:?}, {:?}]", c[0] as f32, c[1] as f32, c[2] as f32);
    let texture = |c: &C| match c {
        C::Texture { path, .. } => format!("Some({:?})", path.display().to_string()),
        _ => "None".to_string(),
    };
    out.push_str(MATERIAL_TYPE);
    for (constant, m) in named {
        let _ = writeln!(
            out,
            "    /// `{}`{}.",
            m.name,
            if m.builtin { " (built in)" } else { "" }
        );
        let _ = writeln!(
            out,
            "    pub const {constant}: Coefficients = Coefficients {{ emissive: {}, ambient: {}, diffuse: {}, specular: {}, shininess: {:?}, alpha: {:?}, emissive_texture: {}, ambient_texture: {}, diffuse_texture: {}, specular_texture: {}, vertex_color: {} }};",
            rgb(m.emissive.factor()),
            rgb(m.ambient.factor()),
            rgb(m.diffuse.factor()),
            rgb(m.specular.factor()),
            m.shininess as f32,
            m.alpha as f32,
            texture(&m.emissive),
            texture(&m.ambient),
            texture(&m.diffuse),
            texture(&m.specular),
            [&m.emissive, &m.ambient, &m.diffuse, &m.specular]
                .iter()
                .any(|c| matches!(c, C::VertexColor(_))),
        );
    }
    let _ = writeln!(out, "}}");
}

const MATERIAL_TYPE: &str = r#"
/// Every material of the program, the built-in library's included, for the shaders whose
/// coefficients come from their `Material` uniform (`Material::new(m.emissive, m.ambient,
/// m.diffuse, m.specular, m.shininess)` where its members are these).
#[allow(dead_code, clippy::all)]
pub mod materials {
    /// A material's coefficients, in f32 as the shaders take them.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Coefficients {
        /// ke (times `emissive_texture` or the vertex colour, where it has one).
        pub emissive: [f32; 3],
        /// ka (times `ambient_texture` or the vertex colour, where it has one).
        pub ambient: [f32; 3],
        /// kd (times `diffuse_texture` or the vertex colour, where it has one).
        pub diffuse: [f32; 3],
        /// ks (times `specular_texture` or the vertex colour, where it has one).
        pub specular: [f32; 3],
        /// n.
        pub shininess: f32,
        /// The output alpha.
        pub alpha: f32,
        /// ke's texture: the image's path as the program resolved it (relative to the
        /// working directory of the build).
        pub emissive_texture: Option<&'static str>,
        /// ka's texture.
        pub ambient_texture: Option<&'static str>,
        /// kd's texture.
        pub diffuse_texture: Option<&'static str>,
        /// ks's texture.
        pub specular_texture: Option<&'static str>,
        /// Whether a coefficient is the vertex colour times its constant.
        pub vertex_color: bool,
    }
    impl Coefficients {
        /// What a uniform-material shader's `Material` block takes of them
        /// (`blocks::MaterialBlock::from_values`).
        pub const fn values(&self) -> super::blocks::MaterialValues {
            super::blocks::MaterialValues {
                emissive: self.emissive,
                ambient: self.ambient,
                diffuse: self.diffuse,
                specular: self.specular,
                shininess: self.shininess,
            }
        }
    }
"#;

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
    // `blocks` is the shared structs' module: a shader of that name becomes `blocks_2`.
    let mut taken = phongc::UniqueNames::new();
    taken.claim("blocks");
    for shader in shaders {
        let module = module_name(shader.name(), &mut taken);
        let _ = writeln!(out, "\n/// The shader `{}`.", shader.name());
        let _ = writeln!(out, "#[allow(dead_code, clippy::all)]");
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
    Ok(out)
}

/// The run-time lights' record and its writers, for a program with dynamic shaders:
/// phongc-host's, re-exported, with the shaders' layout of it checked at compile time.
fn light_records(out: &mut String) {
    let layout = phongc::plan::light_record_layout();
    let _ = writeln!(
        out,
        "\n/// The run-time lights of the dynamic shaders below (docs/language.md, Lights at run time): one record per light,\n\
         /// in a read-only storage buffer (WGSL, SPIR-V, MSL, HLSL) or, for GLSL, a uniform block\n\
         /// of [`lights::GLSL_CAPACITY`]. The record and its writers are `phongc_host`'s (a crate\n\
         /// whose program has dynamic shaders depends on phongc-host), so the records\n\
         /// `LightRecord::{{directional, point}}` build are uploaded as they are, and\n\
         /// `phongc_host::ClusterGrid` builds the per-cluster lists."
    );
    let _ = writeln!(out, "#[allow(dead_code, clippy::all)]");
    let _ = writeln!(out, "pub mod lights {{");
    let _ = writeln!(
        out,
        "    pub use phongc_host::{{LightRecord, OverCapacity, RECORD_SIZE, UNBOUNDED_RANGE, storage_bytes, uniform_bytes}};"
    );
    let constants = [
        (
            "How many records a GLSL shader's uniform block holds (16 KiB).",
            format!(
                "GLSL_CAPACITY: usize = {}",
                phongc::plan::UNIFORM_RECORD_CAPACITY
            ),
        ),
        (
            "The records' binding, in every target.",
            format!(
                "RECORDS_BINDING: u32 = {}",
                phongc::plan::LIGHT_RECORDS_BINDING
            ),
        ),
        (
            "The `u32` lists' binding (storage targets only): cluster offsets then light \
             indices, then each per-vertex object's list.",
            format!("LISTS_BINDING: u32 = {}", phongc::plan::LIGHT_LISTS_BINDING),
        ),
    ];
    for (doc, item) in constants {
        let _ = writeln!(out, "    /// {doc}");
        let _ = writeln!(out, "    pub const {item};");
    }
    // The shaders were generated for this layout: a phongc-host whose record differs
    // does not compile.
    let _ = writeln!(
        out,
        "    const _: () = assert!(RECORD_SIZE == {} && GLSL_CAPACITY == phongc_host::UNIFORM_CAPACITY);",
        layout.size
    );
    for m in &layout.members {
        let _ = writeln!(
            out,
            "    const _: () = assert!(::core::mem::offset_of!(LightRecord, {}) == {});",
            m.name(),
            m.offset
        );
    }
    let _ = writeln!(out, "}}");
}

/// The host helper for flat shaders on hosts whose flat varyings take the last vertex.
const LAST_VERTEX_ORDER: &str = "
/// Each triangle (a, b, c) of the triangle list `indices` as (b, c, a). A flat shader is lit
/// at each triangle's first vertex (its `PROVOKING_VERTEX`); a host whose flat varyings
/// take the last one (OpenGL ES and WebGL2, which have no `glProvokingVertex`, and
/// OpenGL's default) draws these indices instead.
#[allow(dead_code)]
pub fn last_vertex_order(indices: &[u32]) -> Vec<u32> {
    indices.chunks_exact(3).flat_map(|t| [t[1], t[2], t[0]]).collect()
}

/// A 3×3 matrix's columns (glam's `Mat3::to_cols_array_2d()`) as a `mat3x3<f32>` member
/// takes them: each column padded to 16 bytes (`normal_matrix`).
#[allow(dead_code)]
pub const fn mat3_columns(c: [[f32; 3]; 3]) -> [[f32; 4]; 3] {
    [
        [c[0][0], c[0][1], c[0][2], 0.0],
        [c[1][0], c[1][1], c[1][2], 0.0],
        [c[2][0], c[2][1], c[2][2], 0.0],
    ]
}
";

/// The uniform structs of every shader, one Rust type per distinct layout: shaders whose
/// `Camera` blocks are the same share one `Camera` type, which each module re-exports.
struct Blocks<'a> {
    /// Each distinct layout with its Rust name, in order of first use.
    distinct: Vec<(String, &'a StructLayout)>,
}

impl<'a> Blocks<'a> {
    fn of(shaders: &'a [CompiledShader]) -> Self {
        let mut distinct: Vec<(String, &'a StructLayout)> = Vec::new();
        for shader in shaders {
            for layout in shader
                .plan
                .interface()
                .bindings
                .iter()
                .filter_map(|b| b.layout())
            {
                if !distinct.iter().any(|(_, l)| *l == layout) {
                    let mut name = block_name(layout);
                    // Two shapes whose hashes collide still get two names.
                    while distinct.iter().any(|(n, _)| *n == name) {
                        name.push('_');
                    }
                    distinct.push((name, layout));
                }
            }
        }
        Blocks { distinct }
    }

    /// The Rust name of `layout`'s type in the shared `blocks` module.
    fn name(&self, layout: &StructLayout) -> &str {
        self.distinct
            .iter()
            .find(|(_, l)| *l == layout)
            .map_or("", |(name, _)| name.as_str())
    }

    fn write(&self, out: &mut String) {
        if self.distinct.is_empty() {
            return;
        }
        let _ = writeln!(
            out,
            "\n/// Every distinct uniform struct of the shaders below, once: a shader module's\n\
             /// `Camera` is one of these, shared with every shader whose `Camera` is the same."
        );
        let _ = writeln!(
            out,
            "#[allow(dead_code, non_camel_case_types, clippy::all)]"
        );
        let _ = writeln!(out, "pub mod blocks {{");
        out.push_str(BLOCK_VALUES);
        for (name, layout) in &self.distinct {
            uniform_struct(out, name, layout);
            block_trait_impl(out, name, layout);
        }
        let _ = writeln!(out, "}}");
    }
}

/// `impl CameraBlock`, `LightsBlock` or `MaterialBlock` for one block: each member from
/// the value of its name (a light's from `lights[i]`, zero past the list's end).
fn block_trait_impl(out: &mut String, name: &str, layout: &StructLayout) {
    use phongc::plan::{Field, LightsField};
    // A block's members are all of its uniform: the first says which one it is.
    let (trait_name, values) = match layout.members.first().map(|m| m.field) {
        Some(Field::Camera(_)) => ("CameraBlock", "CameraValues"),
        Some(Field::Lights(_)) => ("LightsBlock", "LightsValues<'_>"),
        Some(Field::Material(_)) => ("MaterialBlock", "MaterialValues"),
        Some(Field::LightRecord(_)) | None => return,
    };
    let arguments: Vec<String> = layout
        .members
        .iter()
        .map(|m| match m.field {
            Field::Lights(LightsField::Light { index, field }) => format!(
                "v.lights.get({index}).map_or(Default::default(), |l| l.{})",
                field.name()
            ),
            Field::Camera(_) | Field::Lights(_) | Field::Material(_) | Field::LightRecord(_) => {
                format!("v.{}", m.name())
            }
        })
        .collect();
    let _ = writeln!(out, "    impl {trait_name} for {name} {{");
    let _ = writeln!(
        out,
        "        fn from_values(v: &{values}) -> Self {{ Self::new({}) }}",
        arguments.join(", ")
    );
    let _ = writeln!(out, "    }}");
}

/// The values any shader's blocks are filled from, and the traits the blocks implement,
/// so one function fills the `Camera` (or `Lights`, `Material`) of shaders of different
/// shapes.
const BLOCK_VALUES: &str = r#"    /// Everything a `Camera` block of any shader may hold; each shader's `Camera` takes the
    /// members it has ([`CameraBlock::from_values`]).
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct CameraValues {
        /// World → clip.
        pub view_proj: [[f32; 4]; 4],
        /// Object → clip (`view_proj · model`), for shaders that read no world position.
        pub model_view_proj: [[f32; 4]; 4],
        /// Object → world.
        pub model: [[f32; 4]; 4],
        /// The inverse transpose of `model`'s 3×3 (`super::mat3_columns`).
        pub normal_matrix: [[f32; 4]; 3],
        /// The eye, for a local viewer.
        pub eye_position: [f32; 3],
        /// normalize(eye − target), for an infinite viewer.
        pub view_direction: [f32; 3],
        /// A per-vertex dynamic shader's object list: its start in the lists buffer.
        pub light_list_start: f32,
        /// Its length.
        pub light_list_length: f32,
    }
    /// One baked light's values (`phongc_host::frame` computes L, H and the cone). The
    /// default is zero everywhere but `range`, which is `f32::MAX`: no window.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct LightValues {
        /// A directional light's L = −normalize(direction).
        pub to_light: [f32; 3],
        /// H = normalize(L + V), for a directional light, an infinite viewer and the halfway form.
        pub halfway: [f32; 3],
        /// Its one colour (diffuse and specular).
        pub color: [f32; 3],
        /// GL_AMBIENT.
        pub ambient: [f32; 3],
        /// GL_DIFFUSE.
        pub diffuse: [f32; 3],
        /// GL_SPECULAR.
        pub specular: [f32; 3],
        /// A point or spot light's position.
        pub position: [f32; 3],
        /// (constant, linear, quadratic).
        pub attenuation: [f32; 3],
        /// A spot light's unit axis.
        pub spot_direction: [f32; 3],
        /// cos(cutoff).
        pub spot_cos_cutoff: f32,
        /// The cone's exponent.
        pub spot_exponent: f32,
        /// A windowed light's range R: its attenuation is multiplied by
        /// clamp(1 − (d/R)⁴, 0, 1)² (`f32::MAX`: a light without one, window 1).
        pub range: f32,
    }
    impl Default for LightValues {
        fn default() -> Self {
            LightValues {
                to_light: [0.0; 3],
                halfway: [0.0; 3],
                color: [0.0; 3],
                ambient: [0.0; 3],
                diffuse: [0.0; 3],
                specular: [0.0; 3],
                position: [0.0; 3],
                attenuation: [0.0; 3],
                spot_direction: [0.0; 3],
                spot_cos_cutoff: 0.0,
                spot_exponent: 0.0,
                range: f32::MAX,
            }
        }
    }
    /// Everything a `Lights` block of any shader may hold.
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct LightsValues<'a> {
        /// The scene's ambient colour.
        pub ambient: [f32; 3],
        /// The baked lights, in the shader's order.
        pub lights: &'a [LightValues],
        /// A dynamic shader's record count.
        pub light_count: f32,
        /// A per-pixel dynamic shader's `phongc_host::ClusterGrid::uniforms`.
        pub cluster_grid: [f32; 3],
        /// Its depth mapping.
        pub cluster_depth: [f32; 3],
    }
    /// Everything a `Material` block holds (`super::materials` has every material's).
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct MaterialValues {
        /// ke.
        pub emissive: [f32; 3],
        /// ka.
        pub ambient: [f32; 3],
        /// kd.
        pub diffuse: [f32; 3],
        /// ks.
        pub specular: [f32; 3],
        /// n.
        pub shininess: f32,
    }
    /// A shader's `Camera` block, whatever its shape.
    pub trait CameraBlock: bytemuck::Pod {
        /// The block with the members it has, from `v`.
        fn from_values(v: &CameraValues) -> Self;
    }
    /// A shader's `Lights` block, whatever its shape.
    pub trait LightsBlock: bytemuck::Pod {
        /// The block with the members it has, from `v`.
        fn from_values(v: &LightsValues<'_>) -> Self;
    }
    /// A shader's `Material` block.
    pub trait MaterialBlock: bytemuck::Pod {
        /// The block from `v`.
        fn from_values(v: &MaterialValues) -> Self;
    }
"#;

/// `Camera_1a2b3c4d`: the WGSL type name and a hash of the layout, so that the name of a
/// shape stays the same however many other shapes a program has.
fn block_name(layout: &StructLayout) -> String {
    // FNV-1a over the layout's text: stable across runs and platforms.
    let mut text = format!("{}:{}:{}", layout.type_name, layout.size, layout.align);
    for m in &layout.members {
        let _ = write!(text, ";{}:{}:{}", m.name(), m.ty.wgsl(), m.offset);
    }
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{}_{:08x}", layout.type_name, hash as u32)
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
            "pub struct Vertex {\n        /// `@location(0)`.\n        pub position: [f32; 3],\n        /// `@location(1)`.\n        pub normal: [f32; 3],\n    }",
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
