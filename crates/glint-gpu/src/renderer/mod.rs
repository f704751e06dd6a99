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
//!
//! The parts: `buffers` (the scene's and the passes' storage buffers),
//! `pipeline` (the specialised pipeline), `display` (the tonemapped
//! texture) and `readback` (buffers copied back), bound through the named
//! table of [`crate::bindings`].

mod buffers;
mod display;
mod pipeline;
mod readback;

use std::time::{Duration, Instant};

use glint_core::brdf::Material;
use glint_core::film::Film;
use glint_core::integrator::TraceSettings;
use glint_core::scene::{LightsChange, Scene, SceneChange};

use crate::bindings::bind_group;
use crate::device::{GpuContext, GpuError};
use crate::layout::{GpuMaterial, GpuParams, Light, MaterialTextures};
pub(crate) use buffers::triangle_words_per_binding;
use buffers::{PassBuffers, SceneBuffers};
use display::Display;
pub use display::UploadedDisplay;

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
    /// The denoiser's features' sums, where they are kept
    /// ([`GpuRenderer::with_features`]).
    features_buf: Option<wgpu::Buffer>,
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
    scene_bytes: u64,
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

impl GpuRenderer {
    pub fn new(
        ctx: &GpuContext,
        scene: &Scene,
        settings: &TraceSettings,
        width: u32,
        height: u32,
        spec: Specialization,
    ) -> Result<Self, GpuError> {
        Self::build(ctx, scene, settings, (width, height), spec, false)
    }

    /// [`GpuRenderer::new`] that also accumulates the denoiser's features
    /// (glint-core's `integrator::Features`: albedo and normal), read by
    /// [`GpuRenderer::read_features`]; the radiance is the same.
    pub fn with_features(
        ctx: &GpuContext,
        scene: &Scene,
        settings: &TraceSettings,
        width: u32,
        height: u32,
        spec: Specialization,
    ) -> Result<Self, GpuError> {
        Self::build(ctx, scene, settings, (width, height), spec, true)
    }

    fn build(
        ctx: &GpuContext,
        scene: &Scene,
        settings: &TraceSettings,
        (width, height): (u32, u32),
        spec: Specialization,
        features: bool,
    ) -> Result<Self, GpuError> {
        let scene_bufs = SceneBuffers::upload(ctx, scene)?;
        let scene_bytes = scene_bufs.bytes();
        let params = GpuParams::new(
            &scene.camera(),
            width,
            height,
            settings.seed,
            scene.lights(),
            (scene.environment(), scene.environment_map()),
        );
        let pass_bufs = PassBuffers::new(ctx, &params, features)?;
        let pipeline = pipeline::pathtrace_pipeline(ctx, scene, settings, spec, features);
        let bind_group = bind_group(
            &ctx.device,
            &pipeline.get_bind_group_layout(0),
            &buffers::bindings(&scene_bufs, &pass_bufs),
        );
        let mut r = Self {
            ctx: ctx.clone(),
            pipeline,
            bind_group,
            params_buf: pass_bufs.params,
            material_buf: scene_bufs.materials,
            material_textures_buf: scene_bufs.material_textures,
            light_buf: scene_bufs.lights,
            accum: pass_bufs.accum,
            accum_sq: pass_bufs.accum_sq,
            accum_c: pass_bufs.accum_c,
            features_buf: features.then_some(pass_bufs.features),
            params,
            width,
            height,
            passes: 0,
            sweep: RowSweep::new(height),
            preview_sweep: RowSweep::new(height.div_ceil(PREVIEW_STRIDE)),
            preview_on: false,
            preview_buf: pass_bufs.preview,
            max_dispatch: Duration::ZERO,
            display: None,
            scene_bytes,
        };
        r.reset();
        Ok(r)
    }

    pub fn adapter_name(&self) -> &str {
        &self.ctx.adapter_name
    }

    /// The bytes its copy of the scene takes on the GPU (every scene
    /// array it binds; not the accumulation).
    pub fn scene_bytes(&self) -> u64 {
        self.scene_bytes
    }

    /// Clears the accumulation; the next pass is pass 0 again.
    pub fn reset(&mut self) {
        let mut enc = self.ctx.device.create_command_encoder(&Default::default());
        enc.clear_buffer(&self.accum, 0, None);
        enc.clear_buffer(&self.accum_sq, 0, None);
        enc.clear_buffer(&self.accum_c, 0, None);
        if let Some(f) = &self.features_buf {
            enc.clear_buffer(f, 0, None);
        }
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

    /// Whether no pass is in progress: a readback now has the same
    /// samples in every pixel.
    pub fn between_passes(&self) -> bool {
        self.sweep.cursor == 0
    }

    /// Whether the preview of the current accumulation covers the image.
    pub fn preview_done(&self) -> bool {
        self.preview_on && self.preview_sweep.done()
    }

    /// Updates one material (the material buffer only: no BVH or pipeline
    /// rebuild) and resets the accumulation.
    pub fn set_material(&mut self, index: usize, m: &Material) {
        self.write_material(index, m);
        self.reset();
    }

    /// Applies an edit of `scene` (what its edit method returned): the
    /// light set's new selection probabilities, then the edited material
    /// and its texture factors or the environment's radiance, and resets
    /// the accumulation once. Returns
    /// false, having applied nothing, when emitters appeared or went, or
    /// a material's model kind changed the scene's set of them: that needs
    /// a new renderer (the triangles hold their light indices, and the
    /// pipeline is specialised on the light and model kinds present).
    pub fn apply(&mut self, scene: &Scene, change: &SceneChange) -> bool {
        if change.models {
            return false;
        }
        match change.lights {
            LightsChange::Emitters => return false,
            LightsChange::Weights => {
                if !self.write_lights(&scene.lights().lights) {
                    return false;
                }
            }
            LightsChange::Unchanged => {}
        }
        if let Some(i) = change.material {
            self.write_material(i, &scene.materials()[i]);
            if let Some(mt) = scene.material_textures().get(i) {
                self.write_material_textures(i, mt);
            }
        }
        if change.environment {
            self.params.environment_radiance =
                scene.environment().map_or([0.0; 3], |e| e.radiance.into());
        }
        if *change != SceneChange::NONE {
            self.reset();
        }
        true
    }

    /// Replaces the light set's selection probabilities (an emission edit
    /// moved them) and resets the accumulation; `false`, changing nothing,
    /// when `lights` has another length than the buffer, which then needs
    /// a new renderer (its pipeline is specialised on the kinds present).
    pub fn set_lights(&mut self, lights: &[Light]) -> bool {
        let written = self.write_lights(lights);
        if written {
            self.reset();
        }
        written
    }

    /// Updates one material's texture factors and slots (a textured scene
    /// only) and resets the accumulation.
    pub fn set_material_textures(&mut self, index: usize, mt: &MaterialTextures) {
        self.write_material_textures(index, mt);
        self.reset();
    }

    fn write_material(&mut self, index: usize, m: &Material) {
        let g = GpuMaterial::from(m);
        self.ctx.queue.write_buffer(
            &self.material_buf,
            (index * size_of::<GpuMaterial>()) as u64,
            bytemuck::bytes_of(&g),
        );
    }

    /// [`Self::set_lights`] without the reset.
    fn write_lights(&mut self, lights: &[Light]) -> bool {
        if (std::mem::size_of_val(lights)) as u64 != self.light_buf.size() {
            return false;
        }
        self.ctx
            .queue
            .write_buffer(&self.light_buf, 0, bytemuck::cast_slice(lights));
        true
    }

    /// Writes one material's texture factors and slots where the scene is
    /// textured (an untextured scene's buffer holds one placeholder).
    fn write_material_textures(&mut self, index: usize, mt: &MaterialTextures) {
        if self.material_textures_buf.size() >= ((index + 1) * size_of::<MaterialTextures>()) as u64
        {
            self.ctx.queue.write_buffer(
                &self.material_textures_buf,
                (index * size_of::<MaterialTextures>()) as u64,
                bytemuck::bytes_of(mt),
            );
        }
    }

    /// Moves the camera (the inspector's orbit) and resets the
    /// accumulation; the image keeps its size and aspect.
    pub fn set_camera(&mut self, camera: &glint_core::camera::Camera) {
        let p = GpuParams::new(camera, 1, 1, 0, &Default::default(), (None, None));
        self.params.cam_position = p.cam_position;
        self.params.cam_forward = p.cam_forward;
        self.params.cam_up = p.cam_up;
        self.params.cam_right = p.cam_right;
        self.params.tan_half_fov = p.tan_half_fov;
        self.params.ortho_half_height = p.ortho_half_height;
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
    fn features(&self) -> anyhow::Result<Option<glint_core::film::FeatureFilms>> {
        Ok(self.read_features()?)
    }
}
