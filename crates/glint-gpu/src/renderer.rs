//! The GPU path tracer: uploads a glint-core scene as it is, builds a
//! pipeline specialised for it, and adds progressive passes (one sample per
//! pixel each) to f32 accumulation buffers on the GPU, Kahan-compensated so
//! that they keep converging past 2^24 samples per pixel.
//!
//! A pass is split into dispatches of whole rows, sized from the measured
//! time per row so that no dispatch runs for more than [`DISPATCH_BUDGET`]
//! (real GPUs reset a driver after ~2 s; lavapipe simply stalls). Timing uses
//! the CPU clock around submit + `poll(wait)`: lavapipe's timestamp queries
//! are meaningless.

use std::time::{Duration, Instant};

use bytemuck::Pod;
use glint_core::brdf::Material;
use glint_core::film::Film;
use glint_core::integrator::TraceSettings;
use glint_core::scene::Scene;
use wgpu::util::DeviceExt;

use crate::device::{GpuContext, GpuError};
use crate::layout::{
    DisplayParams, GpuMaterial, GpuParams, Light, MaterialTextures, PunctualLight, Sphere,
    TextureInfo, Triangle, TriangleUvs,
};
use crate::shader::pathtrace_source_for;

/// `@workgroup_size` of `pathtrace_pass` (checked against the WGSL by
/// naga in `tests/layout.rs`): dispatches cover whole multiples of
/// `PATHTRACE_GROUP[1]` rows.
pub const PATHTRACE_GROUP: [u32; 2] = [16, 4];
const ROWS: u32 = PATHTRACE_GROUP[1];

/// Block size of the preview: after a reset, when enabled, one sample per
/// 8 × 8 block covers the whole image in 1/64 of a pass (~17 ms for 360²
/// on lavapipe) before pass 0, so every edit shows the whole image at once.
pub const PREVIEW_STRIDE: u32 = 8;

/// Usage of the small parameter buffers rewritten before every dispatch
/// (`Params`) or frame (`DisplayParams`): read-only storage, never uniform.
/// Mesa's lavapipe 22.3 (Debian 12's software adapter) inlines the uniform
/// values that reach an `if` or a loop bound into a newly compiled shader
/// variant at every dispatch whose uniform descriptors were bound (wgpu
/// binds them in every pass), and never frees the variants (later Mesa
/// caches them). With `var<uniform>` params the process grew by megabytes a
/// second without bound; storage buffers are never inlined.
/// `tests/memory.rs` holds the renderer to flat memory.
const PARAMS_USAGE: wgpu::BufferUsages =
    wgpu::BufferUsages::STORAGE.union(wgpu::BufferUsages::COPY_DST);

/// Longest a single dispatch should run.
pub const DISPATCH_BUDGET: Duration = Duration::from_millis(100);

/// Whether the pipeline is specialised to the scene (the default) or keeps
/// every code path (for measuring what specialisation buys).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Specialization {
    Scene,
    Generic,
}

pub struct GpuRenderer {
    ctx: GpuContext,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    params_buf: wgpu::Buffer,
    material_buf: wgpu::Buffer,
    material_textures_buf: wgpu::Buffer,
    light_buf: wgpu::Buffer,
    accum: wgpu::Buffer,
    accum_sq: wgpu::Buffer,
    accum_c: wgpu::Buffer,
    params: GpuParams,
    pub width: u32,
    pub height: u32,
    pub passes: u32,
    /// The pass in progress: its next row and the measured cost of a row.
    sweep: RowSweep,
    /// The preview after a reset (rows of `PREVIEW_STRIDE`-pixel blocks).
    preview_sweep: RowSweep,
    preview_on: bool,
    preview_buf: wgpu::Buffer,
    /// Longest dispatch so far.
    pub max_dispatch: Duration,
    display: Option<Display>,
}

/// Progress of a sweep of dispatches down the image (a pass, or the
/// preview) and the measured cost of one of its rows, from which the next
/// dispatch is sized.
#[derive(Clone, Copy, Debug)]
struct RowSweep {
    /// Rows done (the next dispatch starts here).
    cursor: u32,
    rows: u32,
    per_dispatch: u32,
    row_seconds: f64,
}

impl RowSweep {
    fn new(rows: u32) -> Self {
        Self {
            cursor: 0,
            rows,
            per_dispatch: ROWS,
            row_seconds: 0.0,
        }
    }

    fn done(&self) -> bool {
        self.cursor >= self.rows
    }

    /// Rows of the next dispatch with `left` seconds of budget: whole
    /// workgroup rows, at least one, at most what keeps a dispatch under
    /// [`DISPATCH_BUDGET`].
    fn next_rows(&self, left: f64) -> u32 {
        let fit = ((left / self.row_seconds.max(1e-9)).min(f64::from(u32::MAX)) as u32 / ROWS
            * ROWS)
            .max(ROWS);
        self.per_dispatch.min(fit).min(self.rows - self.cursor)
    }

    /// Records a dispatch of `n` rows that took `dt`.
    fn record(&mut self, n: u32, dt: Duration) {
        self.cursor += n;
        self.row_seconds = dt.as_secs_f64() / f64::from(n.div_ceil(ROWS) * ROWS);
        let fit = (DISPATCH_BUDGET.as_secs_f64() / self.row_seconds.max(1e-9)) as u32;
        self.per_dispatch = (fit / ROWS * ROWS).clamp(ROWS, self.rows.div_ceil(ROWS) * ROWS);
    }
}

/// The tonemapped texture the inspector registers with egui.
struct Display {
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
}

fn storage<T: Pod + Default>(
    ctx: &GpuContext,
    name: &'static str,
    data: &[T],
    usage: wgpu::BufferUsages,
) -> Result<wgpu::Buffer, GpuError> {
    let dummy = [T::default()];
    let data: &[T] = if data.is_empty() { &dummy } else { data };
    let bytes: &[u8] = bytemuck::cast_slice(data);
    check_size(ctx, name, bytes.len() as u64)?;
    Ok(ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(name),
            contents: bytes,
            usage: wgpu::BufferUsages::STORAGE | usage,
        }))
}

fn check_size(ctx: &GpuContext, name: &'static str, size: u64) -> Result<(), GpuError> {
    let limits = ctx.device.limits();
    let limit = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if size > limit {
        return Err(GpuError::BufferTooLarge {
            buffer: name,
            size,
            limit,
            adapter: ctx.adapter_name.clone(),
        });
    }
    Ok(())
}

impl GpuRenderer {
    pub fn new(
        ctx: &GpuContext,
        scene: &Scene,
        settings: &TraceSettings,
        width: u32,
        height: u32,
        spec: Specialization,
    ) -> Result<Self, GpuError> {
        let materials: Vec<GpuMaterial> = scene.materials.iter().map(GpuMaterial::from).collect();
        let copy_dst = wgpu::BufferUsages::COPY_DST;
        let material_buf = storage(
            ctx,
            "materials",
            &materials,
            copy_dst | wgpu::BufferUsages::COPY_SRC,
        )?;
        let tri_buf = storage::<Triangle>(ctx, "triangles", &scene.triangles, copy_dst)?;
        let wide = scene.bvh.as_ref().map(|b| &b.wide);
        let nodes = wide.map_or_else(Vec::new, |w| w.gpu_nodes());
        let node_buf = storage(ctx, "wide_nodes", &nodes, copy_dst)?;
        let leaves = wide.map_or(&[][..], |w| w.leaf_triangles());
        let leaf_buf = storage::<[u32; 2]>(ctx, "wide_leaves", leaves, copy_dst)?;
        let sphere_buf = storage::<Sphere>(ctx, "spheres", &scene.spheres, copy_dst)?;
        let light_buf = storage::<Light>(
            ctx,
            "lights",
            &scene.lights.lights,
            copy_dst | wgpu::BufferUsages::COPY_SRC,
        )?;
        let punctual_buf =
            storage::<PunctualLight>(ctx, "punctual_lights", &scene.punctual_lights, copy_dst)?;
        let env_words = scene
            .environment_map
            .as_ref()
            .map_or_else(Vec::new, |m| m.gpu_words());
        let env_buf = storage::<f32>(ctx, "environment_map", &env_words, copy_dst)?;
        let texel_buf = storage::<[f32; 4]>(ctx, "texels", &scene.textures.texels, copy_dst)?;
        let texture_info_buf =
            storage::<TextureInfo>(ctx, "texture_infos", &scene.textures.infos, copy_dst)?;
        let material_texture_buf = storage::<MaterialTextures>(
            ctx,
            "material_textures",
            &scene.material_textures,
            copy_dst | wgpu::BufferUsages::COPY_SRC,
        )?;
        let uv_buf = storage::<TriangleUvs>(ctx, "triangle_uvs", &scene.triangle_uvs, copy_dst)?;
        let n_pix = u64::from(width) * u64::from(height);
        check_size(ctx, "accum", n_pix * 16)?;
        let accum_usage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST;
        let accum = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("accum"),
            size: n_pix * 16,
            usage: accum_usage,
            mapped_at_creation: false,
        });
        let accum_sq = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("accum_sq"),
            size: n_pix * 16,
            usage: accum_usage,
            mapped_at_creation: false,
        });
        let accum_c = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("accum_c"),
            size: n_pix * 16,
            usage: accum_usage,
            mapped_at_creation: false,
        });
        let preview_px =
            u64::from(width.div_ceil(PREVIEW_STRIDE)) * u64::from(height.div_ceil(PREVIEW_STRIDE));
        let preview_buf = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("preview"),
            size: preview_px * 16,
            usage: accum_usage,
            mapped_at_creation: false,
        });
        let params = GpuParams::new(
            &scene.camera,
            width,
            height,
            settings.seed,
            &scene.lights,
            scene.environment_map.as_ref(),
        );
        let params_buf = ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("params"),
                contents: bytemuck::bytes_of(&params),
                usage: PARAMS_USAGE,
            });

        let module = ctx
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("pathtrace"),
                source: wgpu::ShaderSource::Wgsl(
                    pathtrace_source_for(wide.map_or(0, |w| w.depth())).into(),
                ),
            });
        let b = |v: bool| if v { 1.0 } else { 0.0 };
        let generic = spec == Specialization::Generic;
        let constants = [
            ("HAS_TRIANGLES", b(generic || !scene.triangles.is_empty())),
            ("HAS_SPHERES", b(generic || !scene.spheres.is_empty())),
            ("HAS_TEXTURES", b(!scene.textures.is_empty())),
            (
                "LIGHT_KINDS",
                f64::from(if generic {
                    u32::MAX
                } else {
                    scene.lights.kinds_mask()
                }),
            ),
            ("MIS_MODE", f64::from(settings.mis.index())),
            ("MAX_DEPTH", f64::from(settings.max_depth)),
            ("RR_DEPTH", f64::from(settings.rr_depth)),
            ("CLAMP", f64::from(settings.clamp)),
            ("NEAR_MIRROR_ALPHA", f64::from(settings.near_mirror_alpha)),
            ("G1_FORM", f64::from(settings.g1.index())),
        ];
        let pipeline = ctx
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("pathtrace"),
                layout: None,
                module: &module,
                entry_point: Some("pathtrace_pass"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                cache: None,
            });
        let layout = pipeline.get_bind_group_layout(0);
        let bufs = [
            &params_buf,
            &material_buf,
            &tri_buf,
            &node_buf,
            &sphere_buf,
            &light_buf,
            &accum,
            &accum_sq,
            &accum_c,
            &preview_buf,
            &punctual_buf,
            &env_buf,
            &texel_buf,
            &texture_info_buf,
            &material_texture_buf,
            &uv_buf,
            &leaf_buf,
        ];
        let entries: Vec<wgpu::BindGroupEntry> = bufs
            .iter()
            .enumerate()
            .map(|(i, buf)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: buf.as_entire_binding(),
            })
            .collect();
        let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("pathtrace"),
            layout: &layout,
            entries: &entries,
        });
        let mut r = Self {
            ctx: ctx.clone(),
            pipeline,
            bind_group,
            params_buf,
            material_buf,
            material_textures_buf: material_texture_buf.clone(),
            light_buf: light_buf.clone(),
            accum,
            accum_sq,
            accum_c,
            params,
            width,
            height,
            passes: 0,
            sweep: RowSweep::new(height),
            preview_sweep: RowSweep::new(height.div_ceil(PREVIEW_STRIDE)),
            preview_on: false,
            preview_buf,
            max_dispatch: Duration::ZERO,
            display: None,
        };
        r.reset();
        Ok(r)
    }

    pub fn adapter_name(&self) -> &str {
        &self.ctx.adapter_name
    }

    /// Clears the accumulation; the next pass is pass 0 again.
    pub fn reset(&mut self) {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.clear_buffer(&self.accum, 0, None);
        enc.clear_buffer(&self.accum_sq, 0, None);
        enc.clear_buffer(&self.accum_c, 0, None);
        self.ctx.queue.submit([enc.finish()]);
        self.passes = 0;
        self.sweep.cursor = 0;
        self.preview_sweep.cursor = 0;
    }

    /// Whether a reset starts with the preview (the inspector's choice; a
    /// batch render has no use for it). The accumulation never sees it.
    pub fn set_preview(&mut self, on: bool) {
        self.preview_on = on;
    }

    fn preview_pending(&self) -> bool {
        self.preview_on && self.passes == 0 && !self.preview_sweep.done()
    }

    /// Whether the preview of the current accumulation covers the image.
    pub fn preview_done(&self) -> bool {
        self.preview_on && self.preview_sweep.done()
    }

    /// The preview's samples, `ceil(width/8) × ceil(height/8)` RGBA.
    pub fn read_preview(&self) -> Result<Vec<[f32; 4]>, GpuError> {
        Ok(bytemuck::pod_collect_to_vec(
            &self.read_buffer(&self.preview_buf, self.preview_buf.size())?,
        ))
    }

    /// Updates one material (the material buffer only: no BVH or pipeline
    /// rebuild) and resets the accumulation.
    pub fn set_material(&mut self, index: usize, m: &Material) {
        let g = GpuMaterial::from(m);
        self.ctx.queue.write_buffer(
            &self.material_buf,
            (index * size_of::<GpuMaterial>()) as u64,
            bytemuck::bytes_of(&g),
        );
        self.reset();
    }

    /// Replaces the light set's selection probabilities (an emission edit
    /// moved them) and resets the accumulation; `false`, changing nothing,
    /// when `lights` has another length than the buffer, which then needs
    /// a new renderer (its pipeline is specialised on the kinds present).
    pub fn set_lights(&mut self, lights: &[Light]) -> bool {
        if (std::mem::size_of_val(lights)) as u64 != self.light_buf.size() {
            return false;
        }
        self.ctx
            .queue
            .write_buffer(&self.light_buf, 0, bytemuck::cast_slice(lights));
        self.reset();
        true
    }

    /// Updates one material's texture factors and slots (a textured scene
    /// only) and resets the accumulation.
    pub fn set_material_textures(&mut self, index: usize, mt: &MaterialTextures) {
        if self.material_textures_buf.size() >= ((index + 1) * size_of::<MaterialTextures>()) as u64
        {
            self.ctx.queue.write_buffer(
                &self.material_textures_buf,
                (index * size_of::<MaterialTextures>()) as u64,
                bytemuck::bytes_of(mt),
            );
        }
        self.reset();
    }

    /// Moves the camera (the inspector's orbit) and resets the
    /// accumulation; the image keeps its size and aspect.
    pub fn set_camera(&mut self, camera: &glint_core::camera::Camera) {
        let p = GpuParams::new(camera, 1, 1, 0, &Default::default(), None);
        self.params.cam_position = p.cam_position;
        self.params.cam_forward = p.cam_forward;
        self.params.cam_up = p.cam_up;
        self.params.cam_right = p.cam_right;
        self.params.tan_half_fov = p.tan_half_fov;
        self.reset();
    }

    /// Turns the environment map (`EnvironmentMap::rotation`'s cos and
    /// sin) and resets the accumulation.
    pub fn set_environment_rotation(&mut self, rotation: [f32; 2]) {
        self.params.env_rotation = rotation;
        self.reset();
    }

    /// Dispatches rows of the current pass until `budget` is spent (at least
    /// one dispatch) — how the inspector keeps its frame rate on slow
    /// adapters; a pending preview is traced whole first. Returns true when
    /// this call completed a pass.
    pub fn advance(&mut self, budget: Duration) -> Result<bool, GpuError> {
        let t0 = Instant::now();
        loop {
            let left = budget.saturating_sub(t0.elapsed()).as_secs_f64();
            if self.preview_pending() {
                // The whole preview at once, whatever the budget: it is what
                // an edit shows while a slider moves.
                while self.preview_pending() {
                    let n = self.preview_sweep.next_rows(f64::INFINITY);
                    let dt = self.dispatch_rows(self.preview_sweep.cursor, n, PREVIEW_STRIDE)?;
                    self.preview_sweep.record(n, dt);
                }
            } else {
                let n = self.sweep.next_rows(left);
                let dt = self.dispatch_rows(self.sweep.cursor, n, 1)?;
                self.sweep.record(n, dt);
                if self.sweep.done() {
                    self.sweep.cursor = 0;
                    self.passes += 1;
                    return Ok(true);
                }
            }
            if t0.elapsed() >= budget {
                return Ok(false);
            }
        }
    }

    /// Finishes the pass in progress, if any (a [`GpuRenderer::readback`]
    /// between passes has the same sample count in every pixel).
    pub fn complete_pass(&mut self) -> Result<(), GpuError> {
        if self.sweep.cursor > 0 || self.passes == 0 {
            self.add_pass()?;
        }
        Ok(())
    }

    /// Adds one sample per pixel, in dispatches of at most ~100 ms each.
    pub fn add_pass(&mut self) -> Result<(), GpuError> {
        while !self.advance(Duration::MAX)? {}
        Ok(())
    }

    /// Tonemaps the accumulation (mean × 2^exposure, sRGB) into an
    /// `Rgba8Unorm` texture on the GPU, without a CPU round trip, and returns
    /// it. Display-only: the accumulation is untouched. Rows the pass in
    /// progress has reached are divided by one more sample; during the first
    /// pass after a reset, the rows it has not reached show the preview's
    /// blocks where it has reached them and else keep the previous image, so
    /// an edit sweeps over the old picture instead of black.
    pub fn update_display(&mut self, exposure: f32) -> &wgpu::Texture {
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
            ..Default::default()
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

    /// One dispatch of `rows` rows from `row`: of the pass (`stride` 1) or
    /// of the preview's blocks (`stride` [`PREVIEW_STRIDE`]). Returns its time.
    fn dispatch_rows(&mut self, row: u32, rows: u32, stride: u32) -> Result<Duration, GpuError> {
        self.ctx.check_lost()?;
        self.params.pass_index = self.passes;
        self.params.row_offset = row;
        self.params.preview_stride = stride;
        self.ctx
            .queue
            .write_buffer(&self.params_buf, 0, bytemuck::bytes_of(&self.params));
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.dispatch_workgroups(
                self.width.div_ceil(stride).div_ceil(PATHTRACE_GROUP[0]),
                rows.div_ceil(ROWS),
                1,
            );
        }
        let t0 = Instant::now();
        self.ctx.queue.submit([enc.finish()]);
        self.wait()?;
        let dt = t0.elapsed();
        self.max_dispatch = self.max_dispatch.max(dt);
        Ok(dt)
    }

    fn wait(&self) -> Result<(), GpuError> {
        let polled = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        // A device lost during the dispatch is reported as such.
        self.ctx.check_lost()?;
        polled.map_err(|e| GpuError::Wgpu(e.to_string()))?;
        Ok(())
    }

    /// Copies `size` bytes of a `COPY_SRC` buffer back to the CPU.
    fn read_buffer(&self, src: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, GpuError> {
        self.ctx.check_lost()?;
        let staging = self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(src, 0, &staging, 0, size);
        self.ctx.queue.submit([enc.finish()]);
        self.ctx.read_mapped(&staging)
    }

    /// The materials as the GPU holds them (what an edit uploaded).
    pub fn read_materials(&self) -> Result<Vec<GpuMaterial>, GpuError> {
        let bytes = self.read_buffer(&self.material_buf, self.material_buf.size())?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// The light set as the GPU holds it.
    pub fn read_lights(&self) -> Result<Vec<Light>, GpuError> {
        let bytes = self.read_buffer(&self.light_buf, self.light_buf.size())?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// The texture factors and slots as the GPU holds them.
    pub fn read_material_textures(&self) -> Result<Vec<MaterialTextures>, GpuError> {
        let buf = &self.material_textures_buf;
        let bytes = self.read_buffer(buf, buf.size())?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }

    /// Copies the accumulation back: a [`Film`] with the GPU's f32 sums.
    /// Mid-pass, the rows the pass has reached hold one sample more than
    /// `passes`: call [`GpuRenderer::complete_pass`] first for an image.
    pub fn readback(&self) -> Result<Film, GpuError> {
        let size = u64::from(self.width) * u64::from(self.height) * 16;
        let read = |src: &wgpu::Buffer| -> Result<Vec<[f32; 4]>, GpuError> {
            Ok(bytemuck::pod_collect_to_vec(&self.read_buffer(src, size)?))
        };
        let sum = read(&self.accum)?;
        let sum_sq = read(&self.accum_sq)?;
        let mut film = Film::new(self.width, self.height);
        film.passes = self.passes;
        for (i, (s, s2)) in sum.iter().zip(&sum_sq).enumerate() {
            film.sum[i] = [s[0], s[1], s[2]].map(f64::from);
            film.sum_sq[i] = [s2[0], s2[1], s2[2]].map(f64::from);
            film.dropped += s[3] as u64;
        }
        Ok(film)
    }
}

/// The WGSL mirror in glint-core's progressive loop.
impl glint_core::progressive::Progressive for GpuRenderer {
    fn add_pass(&mut self) -> anyhow::Result<()> {
        Ok(GpuRenderer::add_pass(self)?)
    }
    fn passes(&self) -> u32 {
        self.passes
    }
    fn film(&self) -> anyhow::Result<std::borrow::Cow<'_, Film>> {
        Ok(std::borrow::Cow::Owned(self.readback()?))
    }
    fn into_film(self: Box<Self>) -> anyhow::Result<Film> {
        Ok(self.readback()?)
    }
}
