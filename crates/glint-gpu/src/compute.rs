//! A one-shot compute kernel over an input and an output storage buffer:
//! how the parity and sampler tests run WGSL functions on the adapter.

use wgpu::util::DeviceExt;

use crate::device::{GpuContext, GpuError};

/// Runs `entry` of `source` (bindings: 0 = read-only input, 1 = read-write
/// output) over `invocations` threads in workgroups of 64, and returns the
/// output buffer's bytes.
pub fn run_kernel(
    ctx: &GpuContext,
    source: &str,
    entry: &str,
    input: &[u8],
    output_size: u64,
    invocations: u32,
) -> Result<Vec<u8>, GpuError> {
    run_kernel_with(ctx, source, entry, &[input], output_size, invocations)
}

/// [`run_kernel`] with several read-only inputs, bound at 0, 1, … in
/// order, and the output after them.
pub fn run_kernel_with(
    ctx: &GpuContext,
    source: &str,
    entry: &str,
    inputs: &[&[u8]],
    output_size: u64,
    invocations: u32,
) -> Result<Vec<u8>, GpuError> {
    run_kernel_specialised(ctx, source, entry, inputs, &[], output_size, invocations)
}

/// [`run_kernel_with`] with the pipeline's override `constants` set (the
/// renderer's specialisation, for kernels that test it).
pub fn run_kernel_specialised(
    ctx: &GpuContext,
    source: &str,
    entry: &str,
    inputs: &[&[u8]],
    constants: &[(&str, f64)],
    output_size: u64,
    invocations: u32,
) -> Result<Vec<u8>, GpuError> {
    let device = &ctx.device;
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(entry),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module: &module,
        entry_point: Some(entry),
        compilation_options: wgpu::PipelineCompilationOptions {
            constants,
            ..Default::default()
        },
        cache: None,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(GpuError::Wgpu(e.to_string()));
    }
    let input_bufs: Vec<wgpu::Buffer> = inputs
        .iter()
        .map(|input| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("kernel input"),
                contents: input,
                usage: wgpu::BufferUsages::STORAGE,
            })
        })
        .collect();
    let output_buf = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("kernel output"),
        size: output_size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("kernel readback"),
        size: output_size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(entry),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &input_bufs
            .iter()
            .chain([&output_buf])
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: b.as_entire_binding(),
            })
            .collect::<Vec<_>>(),
    });
    let groups = invocations.div_ceil(64);
    let max = device.limits().max_compute_workgroups_per_dimension;
    let mut enc = device.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        // 2D grid when one dimension is not enough; the kernel flattens it.
        let (x, y) = if groups <= max {
            (groups, 1)
        } else {
            (max, groups.div_ceil(max))
        };
        pass.dispatch_workgroups(x, y, 1);
    }
    enc.copy_buffer_to_buffer(&output_buf, 0, &staging, 0, output_size);
    ctx.queue.submit([enc.finish()]);
    ctx.read_mapped(&staging)
}
