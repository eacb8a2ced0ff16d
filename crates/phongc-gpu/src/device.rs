/// A headless wgpu device on a Vulkan adapter.
pub struct Gpu {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    /// The adapter in words, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    pub adapter: String,
    /// Whether fragment shaders may read `primitive_index` (for the primitive-id pass).
    pub(crate) primitive_index: bool,
}

/// Why rendering on the GPU failed.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No Vulkan adapter is available.
    #[error(
        "no Vulkan adapter found ({0}).\n  = help: install a Vulkan driver; with no GPU, Mesa's \
         software driver lavapipe works: `apt-get install mesa-vulkan-drivers libvulkan1` \
         (`phongc render --device cpu` draws with the CPU reference instead; `compare` and \
         `bench` need the GPU)"
    )]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the Vulkan adapter could not create a device: {0}")]
    Device(String),
    /// The adapter cannot tell which primitive a fragment belongs to, which the
    /// cross-check needs.
    #[error(
        "the Vulkan adapter `{0}` has no `primitive_index` (Vulkan geometryShader), which the \
         cross-check needs to compare pixels by primitive; lavapipe has it"
    )]
    NoPrimitiveIndex(String),
    /// A material's texture could not be loaded.
    #[error("{0}")]
    Texture(#[from] phongc_scene::TextureError),
    /// wgpu reported a validation error (a bug in phongc).
    #[error("wgpu rejected the render setup (please report it): {0}")]
    Validation(String),
    /// More lights than a shader's uniform array of light records holds (its GLSL
    /// flavour), or than per-object lists address.
    #[error("{0}")]
    TooManyLights(String),
    /// Reading the image back failed.
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
    /// The scene and its shaders do not match (a bug in the caller).
    #[error("scene `{scene}` has {objects} objects but {shaders} shaders were given")]
    ShaderCount {
        /// The scene.
        scene: String,
        /// Its object count.
        objects: usize,
        /// The shaders given.
        shaders: usize,
    },
}

impl Gpu {
    /// Opens the first Vulkan adapter, preferring a real GPU to a software one.
    pub fn new() -> Result<Gpu, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        // FLOAT32_BLENDABLE: translucent objects are blended into the float target too.
        let features = adapter.features()
            & (wgpu::Features::PRIMITIVE_INDEX | wgpu::Features::FLOAT32_BLENDABLE);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("phongc"),
            required_features: features,
            required_limits: wgpu::Limits::default(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Gpu {
            device,
            queue,
            adapter: format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type),
            primitive_index: features.contains(wgpu::Features::PRIMITIVE_INDEX),
        })
    }
}

impl Gpu {
    /// Waits for the submitted work, maps `buffer` and returns its bytes.
    pub(crate) fn read_buffer(&self, buffer: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
        let slice = buffer.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        receiver
            .recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let bytes = slice
            .get_mapped_range()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .to_vec();
        buffer.unmap();
        Ok(bytes)
    }
}
