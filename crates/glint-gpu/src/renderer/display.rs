//! The display: an accumulation tonemapped on the GPU into the texture
//! the inspector registers with egui (`shaders/display.wgsl`), and its
//! readback for tests and screenshots. The GPU renderer's display reads
//! its accumulation where it is; [`UploadedDisplay`] is the same display
//! over an accumulation traced elsewhere (the inspector's CPU backend,
//! `glint_core::background`), uploaded.

use super::{GpuRenderer, PARAMS_USAGE, PREVIEW_STRIDE};
use crate::device::{GpuContext, GpuError};
use crate::layout::DisplayParams;
use glint_core::background::DisplayFrame;
use glint_core::tonemap::Tonemap;

/// The tonemapped texture the inspector registers with egui, and the
/// pipeline that fills it from an accumulation buffer and a preview buffer.
pub(super) struct Display {
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    width: u32,
    height: u32,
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
            self.display = Some(Display::new(
                &self.ctx,
                self.width,
                self.height,
                &self.accum,
                &self.preview_buf,
            ));
        }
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
        let d = self.display.as_ref().expect("created above");
        d.update(&self.ctx, &p)
    }

    /// Reads the display texture back (for tests and screenshots).
    pub fn read_display(&self) -> Result<Vec<u8>, GpuError> {
        match &self.display {
            Some(d) => d.read(&self.ctx),
            None => Err(GpuError::Wgpu(
                "no display texture yet: call update_display".into(),
            )),
        }
    }
}

impl Display {
    /// The display of `accum` (per pixel the sums of its samples, rgb and
    /// the dropped count) and `preview` (per preview block its sample) at
    /// `width × height`.
    fn new(
        ctx: &GpuContext,
        width: u32,
        height: u32,
        accum: &wgpu::Buffer,
        preview: &wgpu::Buffer,
    ) -> Self {
        let device = &ctx.device;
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
                width,
                height,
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
                    resource: accum.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: preview.as_entire_binding(),
                },
            ],
        });
        Display {
            pipeline,
            params,
            texture,
            bind_group,
            width,
            height,
        }
    }

    /// Runs the tonemap under `p` and returns the texture.
    fn update(&self, ctx: &GpuContext, p: &DisplayParams) -> &wgpu::Texture {
        ctx.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(p));
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(8), self.height.div_ceil(8), 1);
        }
        ctx.queue.submit([enc.finish()]);
        &self.texture
    }

    /// Reads the display texture back (for tests and screenshots).
    fn read(&self, ctx: &GpuContext) -> Result<Vec<u8>, GpuError> {
        let row = (self.width * 4).div_ceil(256) * 256;
        let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("display readback"),
            size: u64::from(row) * u64::from(self.height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.copy_texture_to_buffer(
            self.texture.as_image_copy(),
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
        ctx.queue.submit([enc.finish()]);
        let view = ctx.read_mapped(&staging)?;
        let mut out = Vec::with_capacity((self.width * self.height * 4) as usize);
        for y in 0..self.height as usize {
            out.extend_from_slice(
                &view[y * row as usize..y * row as usize + self.width as usize * 4],
            );
        }
        Ok(out)
    }
}

/// The display over an accumulation traced elsewhere: the inspector's CPU
/// backend uploads what it shows ([`DisplayFrame`]: the means, the rows of
/// the pass in progress and the preview) and the same shader tonemaps it.
/// The means go up as sums of one sample, so the texture holds the bytes
/// the PNG writer makes of the same means.
pub struct UploadedDisplay {
    ctx: GpuContext,
    accum: wgpu::Buffer,
    preview: wgpu::Buffer,
    display: Display,
    /// The last frame's parameters (a new exposure re-runs the tonemap
    /// without a new frame).
    params: Option<DisplayParams>,
}

impl UploadedDisplay {
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> Self {
        let buffer = |label, bytes: u64| {
            ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes.max(16),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let pixels = u64::from(width) * u64::from(height);
        let blocks =
            u64::from(width.div_ceil(PREVIEW_STRIDE)) * u64::from(height.div_ceil(PREVIEW_STRIDE));
        let accum = buffer("uploaded accumulation", pixels * 16);
        let preview = buffer("uploaded preview", blocks * 16);
        let display = Display::new(ctx, width, height, &accum, &preview);
        Self {
            ctx: ctx.clone(),
            accum,
            preview,
            display,
            params: None,
        }
    }

    /// Uploads `frame` when there is a new one and tonemaps the latest
    /// under `exposure` and `tonemap` into the texture, which it returns.
    pub fn update(
        &mut self,
        frame: Option<&DisplayFrame>,
        exposure: f32,
        tonemap: Tonemap,
    ) -> &wgpu::Texture {
        if let Some(f) = frame {
            let q = &self.ctx.queue;
            q.write_buffer(&self.accum, 0, bytemuck::cast_slice(&f.mean));
            if !f.preview.is_empty() {
                q.write_buffer(&self.preview, 0, bytemuck::cast_slice(&f.preview));
            }
            // Means are sums of one sample: after whole passes every row
            // has one, during the first the rows it reached have.
            let first = f.passes == 0;
            self.params = Some(DisplayParams {
                width: f.width,
                height: f.height,
                passes: if first { 0 } else { 1 },
                scale: 1.0,
                row_cursor: if first { f.row_cursor } else { 0 },
                preview_stride: f.preview_stride,
                preview_rows: f.preview_rows,
                tonemap: 0,
            });
        }
        match self.params {
            Some(mut p) => {
                p.scale = exposure.exp2();
                p.tonemap = tonemap as u32;
                self.display.update(&self.ctx, &p)
            }
            None => &self.display.texture,
        }
    }

    /// Reads the texture back (for tests and screenshots).
    pub fn read_display(&self) -> Result<Vec<u8>, GpuError> {
        self.display.read(&self.ctx)
    }

    pub fn width(&self) -> u32 {
        self.display.width
    }

    pub fn height(&self) -> u32 {
        self.display.height
    }
}
