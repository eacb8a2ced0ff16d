//! What the `wgpu` feature adds to each module: vertex buffer layouts, the sampler
//! descriptors, the pipeline helpers and the typed bind group.

use super::*;

pub(super) fn vertex_layouts(out: &mut String, shader: &CompiledShader) {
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

/// The name of the shared vertex type of `shader`'s inputs: their names joined, in
/// CamelCase (`PositionNormalUv`).
pub(super) fn vertex_type_name(shader: &CompiledShader) -> String {
    let inputs: Vec<&str> = shader
        .plan
        .interface()
        .vertex_inputs
        .iter()
        .map(|input| input.name)
        .collect();
    crate::names::upper_camel(&inputs.join("_"))
}

/// The `vertices` module: one interleaved vertex type per distinct set of inputs, so one
/// vertex buffer serves every shader that reads the same inputs.
pub(super) fn vertex_types(out: &mut String, shaders: &[CompiledShader]) {
    let mut written: Vec<String> = Vec::new();
    let _ = writeln!(
        out,
        "\n/// One interleaved vertex type per distinct set of inputs the shaders read: each shader's\n\
         /// module re-exports its own as `Vertex`, so shaders of the same inputs share one type."
    );
    let _ = writeln!(out, "#[allow(dead_code, clippy::all)]");
    let _ = writeln!(out, "pub mod vertices {{");
    for shader in shaders {
        let name = vertex_type_name(shader);
        if written.contains(&name) {
            continue;
        }
        let inputs = &shader.plan.interface().vertex_inputs;
        let _ = writeln!(
            out,
            "    /// One vertex of these inputs, interleaved in one buffer (the alternative to one\n    \
             /// buffer per input): bind it with a module's `interleaved_vertex_buffer_layouts()`."
        );
        let _ = writeln!(out, "    #[repr(C)]");
        let _ = writeln!(
            out,
            "    #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]"
        );
        let _ = writeln!(out, "    pub struct {name} {{");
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
        let _ = writeln!(out, "    impl {name} {{");
        let _ = writeln!(out, "        /// Its attributes at their offsets.");
        let _ = writeln!(
            out,
            "        pub const ATTRIBUTES: [wgpu::VertexAttribute; {}] = [",
            inputs.len()
        );
        for input in inputs {
            let _ = writeln!(
                out,
                "            wgpu::VertexAttribute {{ format: wgpu::VertexFormat::{:?}, offset: ::core::mem::offset_of!({name}, {}) as u64, shader_location: {} }},",
                input.format, input.name, input.location
            );
        }
        let _ = writeln!(out, "        ];");
        let _ = writeln!(out, "    }}");
        written.push(name);
    }
    let _ = writeln!(out, "}}");
}

/// A module's interleaved vertex: the shared type of its inputs, and its layout.
pub(super) fn interleaved_vertex(out: &mut String, shader: &CompiledShader) {
    let name = vertex_type_name(shader);
    let _ = writeln!(
        out,
        "    /// One vertex of the inputs this shader reads, interleaved in one buffer (shared by every\n    \
         /// shader of the same inputs): bind it with `interleaved_vertex_buffer_layouts()`."
    );
    let _ = writeln!(out, "    pub use super::vertices::{name} as Vertex;");
    let _ = writeln!(out, "    /// [`Vertex`]'s attributes at their offsets.");
    let _ = writeln!(
        out,
        "    pub static INTERLEAVED_ATTRIBUTES: [wgpu::VertexAttribute; {}] = Vertex::ATTRIBUTES;",
        shader.plan.interface().vertex_inputs.len()
    );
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
pub(super) fn sampler_descriptor(out: &mut String, shader: &CompiledShader) {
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

pub(super) const SAMPLER_DESCRIPTOR: &str = r#"    /// The sampler `texture_sampler` is for: trilinear, `repeat`, as phongc's renderers and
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
pub(super) fn pipeline_helpers(out: &mut String) {
    out.push_str(PIPELINE_HELPERS);
}

pub(super) const PIPELINE_HELPERS: &str = r#"    /// The shader module, from [`WGSL`].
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
pub(super) fn bind_group(out: &mut String, shader: &CompiledShader) {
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
