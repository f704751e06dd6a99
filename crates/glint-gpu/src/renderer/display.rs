//! The display: the accumulation tonemapped on the GPU into the texture
//! the inspector registers with egui (`shaders/display.wgsl`), and its
//! readback for tests and screenshots.

use super::{GpuRenderer, PARAMS_USAGE, PREVIEW_STRIDE};
use crate::device::GpuError;
use crate::layout::DisplayParams;
use glint_core::tonemap::Tonemap;

/// The tonemapped texture the inspector registers with egui.
pub(super) struct Display {
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
}

impl GpuRenderer {
    /// Tonemaps the accumulation (mean × 2^exposure, sRGB) into an
    /// `Rgba8Unorm` texture on the GPU, without a CPU round trip, and returns
    /// it. Display-only: the accumulation is untouched. Rows the pass in
    /// progress has reached are divided by one more sample; during the first
    /// pass after a reset, the rows it has not reached show the preview's
    /// blocks where it has reached them and else keep the previous image, so
    /// an edit sweeps over the old picture instead of black.
    pub fn update_display(&mut self, exposure: f32) -> &wgpu::Texture {
        self.update_display_tonemapped(exposure, Tonemap::Clamp)
    }

    /// [`Self::update_display`] through the tone mapper `tonemap`
    /// (`display_tonemap.wgsl`, glint-core's `Tonemap` bit for bit).
    pub fn update_display_tonemapped(&mut self, exposure: f32, tonemap: Tonemap) -> &wgpu::Texture {
        if self.display.is_none() {
            self.display = Some(self.create_display());
        }
        let d = self.display.as_ref().expect("created above");
        let p = DisplayParams {
            width: self.width,
            height: self.height,
            passes: self.passes,
            scale: exposure.exp2(),
            row_cursor: self.sweep.cursor,
            preview_stride: if self.preview_on { PREVIEW_STRIDE } else { 1 },
            preview_rows: if self.preview_on {
                self.preview_sweep.cursor
            } else {
                0
            },
            tonemap: tonemap as u32,
        };
        self.ctx
            .queue
            .write_buffer(&d.params, 0, bytemuck::bytes_of(&p));
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&d.pipeline);
            pass.set_bind_group(0, &d.bind_group, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(8), self.height.div_ceil(8), 1);
        }
        self.ctx.queue.submit([enc.finish()]);
        &d.texture
    }

    fn create_display(&self) -> Display {
        let device = &self.ctx.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("display"),
            source: wgpu::ShaderSource::Wgsl(crate::shader::display_source().into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("tonemap"),
            layout: None,
            module: &module,
            entry_point: Some("tonemap"),
            compilation_options: Default::default(),
            cache: None,
        });
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("display params"),
            size: size_of::<DisplayParams>() as u64,
            // Storage, not uniform: see `PARAMS_USAGE`.
            usage: PARAMS_USAGE,
            mapped_at_creation: false,
        });
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("display"),
            size: wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("display"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: self.accum.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: self.preview_buf.as_entire_binding(),
                },
            ],
        });
        Display {
            pipeline,
            params,
            texture,
            bind_group,
        }
    }

    /// Reads the display texture back (for tests and screenshots).
    pub fn read_display(&self) -> Result<Vec<u8>, GpuError> {
        let Some(d) = &self.display else {
            return Err(GpuError::Wgpu(
                "no display texture yet: call update_display".into(),
            ));
        };
        let row = (self.width * 4).div_ceil(256) * 256;
        let staging = self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("display readback"),
            size: u64::from(row) * u64::from(self.height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.copy_texture_to_buffer(
            d.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: None,
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
        self.ctx.queue.submit([enc.finish()]);
        let view = self.ctx.read_mapped(&staging)?;
        let mut out = Vec::with_capacity((self.width * self.height * 4) as usize);
        for y in 0..self.height as usize {
            out.extend_from_slice(
                &view[y * row as usize..y * row as usize + self.width as usize * 4],
            );
        }
        Ok(out)
    }
}
