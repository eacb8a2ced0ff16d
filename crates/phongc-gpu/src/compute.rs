//! Running a cross-check compute module over a buffer of samples.

use crate::{Gpu, GpuError};
use std::borrow::Cow;
use wgpu::util::DeviceExt;

/// Evaluates `module`'s `cs_main` for every sample (`SAMPLE_FLOATS` f32s each, a multiple
/// of `WORKGROUP_SIZE` samples) with the given uniform buffers, and returns one RGBA per
/// sample.
pub fn run_samples(
    gpu: &Gpu,
    module: &naga::Module,
    uniforms: &[(u32, Vec<u8>)],
    samples: &[f32],
) -> Result<Vec<[f32; 4]>, GpuError> {
    let device = &gpu.device;
    let count = samples.len() / phongc::compute::SAMPLE_FLOATS;
    if count == 0 || !count.is_multiple_of(phongc::compute::WORKGROUP_SIZE as usize) {
        return Err(GpuError::Validation(format!(
            "{count} samples is not a positive multiple of {}",
            phongc::compute::WORKGROUP_SIZE
        )));
    }
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let (pipeline, bind_group_layout) = pipeline(device, module, uniforms);
    let init = |label, contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
    };
    let uniform_buffers: Vec<(u32, wgpu::Buffer)> = uniforms
        .iter()
        .map(|(binding, bytes)| {
            (
                *binding,
                init("uniforms", bytes, wgpu::BufferUsages::UNIFORM),
            )
        })
        .collect();
    let sample_buffer = init(
        "samples",
        bytemuck::cast_slice(samples),
        wgpu::BufferUsages::STORAGE,
    );
    let size = (count * 16) as u64;
    let results = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut entries: Vec<wgpu::BindGroupEntry<'_>> = uniform_buffers
        .iter()
        .map(|(binding, buffer)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    entries.push(wgpu::BindGroupEntry {
        binding: phongc::compute::SAMPLES_BINDING,
        resource: sample_buffer.as_entire_binding(),
    });
    entries.push(wgpu::BindGroupEntry {
        binding: phongc::compute::RESULTS_BINDING,
        resource: results.as_entire_binding(),
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("cross-check"),
        layout: &bind_group_layout,
        entries: &entries,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups((count as u32) / phongc::compute::WORKGROUP_SIZE, 1, 1);
    }
    encoder.copy_buffer_to_buffer(&results, 0, &readback, 0, size);
    gpu.queue.submit([encoder.finish()]);
    if let Some(error) = pollster::block_on(scope.pop()) {
        return Err(GpuError::Validation(error.to_string()));
    }
    let values: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&gpu.read_buffer(&readback)?);
    Ok(values)
}

/// The compute pipeline of `module` and its bind group layout: the uniforms at their
/// bindings, the samples and the results.
fn pipeline(
    device: &wgpu::Device,
    module: &naga::Module,
    uniforms: &[(u32, Vec<u8>)],
) -> (wgpu::ComputePipeline, wgpu::BindGroupLayout) {
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("cross-check"),
        source: wgpu::ShaderSource::Naga(Cow::Owned(module.clone())),
    });
    // An explicit layout: a uniform the compute entry point does not read (the camera,
    // where `shade` needs no V) is still bound, as the interface declares it.
    let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let mut layout_entries: Vec<wgpu::BindGroupLayoutEntry> = uniforms
        .iter()
        .map(|(binding, _)| buffer(*binding, wgpu::BufferBindingType::Uniform))
        .collect();
    layout_entries.push(buffer(
        phongc::compute::SAMPLES_BINDING,
        wgpu::BufferBindingType::Storage { read_only: true },
    ));
    layout_entries.push(buffer(
        phongc::compute::RESULTS_BINDING,
        wgpu::BufferBindingType::Storage { read_only: false },
    ));
    let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("cross-check"),
        entries: &layout_entries,
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("cross-check"),
        bind_group_layouts: &[Some(&bind_group_layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("cross-check"),
        layout: Some(&pipeline_layout),
        module: &shader,
        entry_point: Some(phongc::compute::ENTRY),
        compilation_options: Default::default(),
        cache: None,
    });
    (pipeline, bind_group_layout)
}
