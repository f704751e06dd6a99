//! A view: one renderer of the scene under one MIS mode (the WGSL mirror
//! on the GPU, or the CPU reference on a worker thread: a [`Tracer`]), its
//! display texture in egui, and the noise it has converged to. The A/B
//! split view is two views.

use std::time::Duration;

use eframe::egui;
use glint_core::background::BackgroundRenderer;
use glint_core::camera::Camera;
use glint_core::film::{FeatureFilms, Film};
use glint_core::integrator::TraceSettings;
use glint_core::metrics::estimated_relmse;
use glint_core::mis::MisMode;
use glint_core::scene::{Scene, SceneChange};
use glint_core::tonemap::Tonemap;
use glint_gpu::{GpuContext, GpuRenderer, Specialization, UploadedDisplay};

/// How long a frame waits for the CPU's preview after an edit, so that
/// the frame shows it: the GPU traces its preview whole within the frame
/// whatever the budget (1/64 of a pass: about 4 ms for 360² on two cores
/// here), and this bounds the wait where a preview is slow.
pub const PREVIEW_WAIT: Duration = Duration::from_millis(100);

/// How often the window is redrawn for the CPU backend while nobody
/// interacts (input redraws it at once): its passes run on the cores that
/// draw the window, so a frame they do not need is a pass's time lost.
pub const CPU_REFRESH: Duration = Duration::from_millis(100);

/// Which renderer traces the inspector's views (`glint view --backend`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Backend {
    /// The CPU where the adapter is a software one (the WGSL mirror on
    /// lavapipe runs at about a fifth of the CPU reference's speed on the
    /// same cores: docs/inspector.md), else the GPU.
    #[default]
    Auto,
    Cpu,
    Gpu,
}

impl Backend {
    /// The backend `self` picks on `ctx`'s adapter: [`Backend::Cpu`] or
    /// [`Backend::Gpu`].
    pub fn resolve(self, ctx: &GpuContext) -> Backend {
        match self {
            Backend::Auto if ctx.is_software() => Backend::Cpu,
            Backend::Auto => Backend::Gpu,
            b => b,
        }
    }
}

/// A view's renderer: the GPU's, or the CPU reference adding passes on a
/// worker thread with its accumulation uploaded to the same display
/// shader. One interface, so the inspector does not ask which.
pub enum Tracer {
    Gpu(Box<GpuRenderer>),
    Cpu {
        renderer: BackgroundRenderer,
        display: Box<UploadedDisplay>,
    },
}

impl Tracer {
    /// A renderer of `scene` under `settings` at `width × height`, with
    /// the preview after each reset; `backend` is resolved.
    fn new(
        backend: Backend,
        ctx: &GpuContext,
        scene: &Scene,
        settings: &TraceSettings,
        (width, height): (u32, u32),
        features: bool,
    ) -> Result<Self, String> {
        match backend.resolve(ctx) {
            Backend::Cpu => {
                let new = match features {
                    true => BackgroundRenderer::with_features,
                    false => BackgroundRenderer::new,
                };
                Ok(Tracer::Cpu {
                    renderer: new(scene.clone(), settings, width, height, true),
                    display: Box::new(UploadedDisplay::new(ctx, width, height)),
                })
            }
            _ => {
                let new = match features {
                    true => GpuRenderer::with_features,
                    false => GpuRenderer::new,
                };
                let mut r = new(ctx, scene, settings, width, height, Specialization::Scene)
                    .map_err(|e| e.to_string())?;
                r.set_preview(true);
                Ok(Tracer::Gpu(Box::new(r)))
            }
        }
    }

    /// The GPU renderer, when it is one (tests read its buffers).
    #[cfg(test)]
    pub fn gpu(&self) -> Option<&GpuRenderer> {
        match self {
            Tracer::Gpu(r) => Some(r),
            Tracer::Cpu { .. } => None,
        }
    }

    /// Whole passes accumulated since the last reset.
    pub fn passes(&self) -> u32 {
        match self {
            Tracer::Gpu(r) => r.passes,
            Tracer::Cpu { renderer, .. } => renderer.passes(),
        }
    }

    /// Work within `budget` on the GPU (the CPU works on its own thread
    /// and is asked to run or pause; a preview it owes is waited for, at
    /// most [`PREVIEW_WAIT`]); true when a pass was completed.
    pub fn advance(&mut self, budget: Duration, running: bool) -> Result<bool, String> {
        match self {
            Tracer::Gpu(r) if running => r.advance(budget).map_err(|e| e.to_string()),
            Tracer::Gpu(_) => Ok(false),
            Tracer::Cpu { renderer, .. } => {
                renderer.set_running(running);
                renderer.wait_for_preview(PREVIEW_WAIT);
                Ok(renderer.advance())
            }
        }
    }

    /// Finishes the pass in progress (the GPU's) or waits for a whole
    /// pass (the CPU's film holds whole passes only).
    pub fn complete_pass(&mut self) -> Result<(), String> {
        match self {
            Tracer::Gpu(r) => r.complete_pass().map_err(|e| e.to_string()),
            Tracer::Cpu { renderer, .. } => renderer.complete_pass(),
        }
    }

    /// The accumulation and its features (where kept). The GPU's rows
    /// the pass in progress has reached hold a sample more: call it
    /// between passes ([`Tracer::holds_whole_passes`]).
    pub fn film_and_features(&self) -> Result<(Film, Option<FeatureFilms>), String> {
        match self {
            Tracer::Gpu(r) => {
                let film = r.readback().map_err(|e| e.to_string())?;
                Ok((film, r.read_features().map_err(|e| e.to_string())?))
            }
            Tracer::Cpu { renderer, .. } => Ok(renderer.film_and_features()),
        }
    }

    /// Whether [`Tracer::readback`] now has the same samples in every
    /// pixel: always on the CPU (its film holds whole passes), between
    /// passes on the GPU.
    pub fn holds_whole_passes(&self) -> bool {
        match self {
            Tracer::Gpu(r) => r.between_passes(),
            Tracer::Cpu { .. } => true,
        }
    }

    /// How long the last pass took where the renderer measures it itself
    /// (the CPU's worker; the GPU's passes end within a frame, timed there).
    pub fn last_pass_time(&self) -> Option<Duration> {
        match self {
            Tracer::Gpu(_) => None,
            Tracer::Cpu { renderer, .. } => renderer.last_pass_time(),
        }
    }

    /// The accumulation.
    pub fn readback(&self) -> Result<Film, String> {
        match self {
            Tracer::Gpu(r) => r.readback().map_err(|e| e.to_string()),
            Tracer::Cpu { renderer, .. } => Ok(renderer.film()),
        }
    }

    /// Hands an edit of `scene` to the renderer; false when it needs a new
    /// one ([`GpuRenderer::apply`], [`BackgroundRenderer::apply`]).
    pub fn apply(&mut self, scene: &Scene, change: &SceneChange) -> bool {
        match self {
            Tracer::Gpu(r) => r.apply(scene, change),
            Tracer::Cpu { renderer, .. } => renderer.apply(scene, change),
        }
    }

    pub fn set_camera(&mut self, camera: &Camera) {
        match self {
            Tracer::Gpu(r) => r.set_camera(camera),
            Tracer::Cpu { renderer, .. } => renderer.set_camera(*camera),
        }
    }

    /// Turns the environment map by `deg` (whose cos and sin are
    /// `rotation`).
    pub fn set_environment_rotation(&mut self, deg: f32, rotation: [f32; 2]) {
        match self {
            Tracer::Gpu(r) => r.set_environment_rotation(rotation),
            Tracer::Cpu { renderer, .. } => renderer.set_environment_rotation(deg),
        }
    }

    pub fn reset(&mut self) {
        match self {
            Tracer::Gpu(r) => r.reset(),
            Tracer::Cpu { renderer, .. } => renderer.reset(),
        }
    }

    /// Whether the preview of the current accumulation covers the image.
    pub fn preview_done(&self) -> bool {
        match self {
            Tracer::Gpu(r) => r.preview_done(),
            Tracer::Cpu { renderer, .. } => renderer.preview_done(),
        }
    }

    /// The display texture, tonemapped from the accumulation as it is.
    pub fn update_display(&mut self, exposure: f32, tonemap: Tonemap) -> &wgpu::Texture {
        match self {
            Tracer::Gpu(r) => r.update_display_tonemapped(exposure, tonemap),
            Tracer::Cpu { renderer, display } => {
                let frame = renderer.display_frame();
                display.update(frame.as_ref(), exposure, tonemap)
            }
        }
    }

    /// The display texture's bytes (tests).
    #[cfg(test)]
    pub fn read_display(&self) -> Result<Vec<u8>, String> {
        match self {
            Tracer::Gpu(r) => r.read_display(),
            Tracer::Cpu { display, .. } => display.read_display(),
        }
        .map_err(|e| e.to_string())
    }
}

/// The estimated relMSE of one renderer's accumulation against time since
/// the last reset, read back at passes 1, 2, 3, 5, 8, … (cheap: a few
/// readbacks per doubling).
#[derive(Default)]
pub struct NoiseTrace {
    pub points: Vec<[f64; 2]>,
    next_probe: u32,
}

impl NoiseTrace {
    pub fn restart(&mut self) {
        self.points.clear();
        self.next_probe = 1;
    }

    /// Reads the film back when `r` has reached the next probe; returns
    /// the samples the renderer has dropped as non-finite so far.
    pub fn probe(&mut self, r: &Tracer, seconds: f64) -> Option<u64> {
        let passes = r.passes();
        if passes < self.next_probe.max(1) {
            return None;
        }
        self.next_probe = (passes + 1).max(passes * 3 / 2);
        let film = r.readback().ok()?;
        let e = estimated_relmse(&film.mean(), &film.variance_of_mean());
        self.points.push([seconds, e]);
        Some(film.dropped)
    }
}

pub struct View {
    pub tracer: Tracer,
    /// The renderer's display texture as egui knows it.
    pub texture: Option<egui::TextureId>,
    pub noise: NoiseTrace,
}

impl View {
    /// A view as the inspector uses it: on `backend`, with the preview
    /// after each reset (the GPU's specialised to the scene), under
    /// `settings` with MIS `mis`, keeping the denoiser's features when
    /// `features`.
    pub fn new(
        backend: Backend,
        ctx: &GpuContext,
        scene: &Scene,
        (settings, mis): (&TraceSettings, MisMode),
        size: (u32, u32),
        features: bool,
    ) -> Result<Self, String> {
        let s = TraceSettings { mis, ..*settings };
        let tracer = Tracer::new(backend, ctx, scene, &s, size, features)?;
        let mut noise = NoiseTrace::default();
        noise.restart();
        Ok(Self {
            tracer,
            texture: None,
            noise,
        })
    }

    /// Moves the display texture's id to `stale`, freed at the next frame
    /// (each holds its renderer's display texture alive).
    pub fn retire_texture(&mut self, stale: &mut Vec<egui::TextureId>) {
        if let Some(t) = self.texture.take() {
            stale.push(t);
        }
    }

    /// Tonemaps the accumulation into the display texture and registers it
    /// with egui-wgpu (first frees the `stale` textures of replaced views).
    pub fn register(
        &mut self,
        frame: &eframe::Frame,
        exposure: f32,
        tonemap: Tonemap,
        stale: &mut Vec<egui::TextureId>,
    ) {
        let Some(rs) = frame.wgpu_render_state() else {
            return;
        };
        let view = self
            .tracer
            .update_display(exposure, tonemap)
            .create_view(&Default::default());
        let mut renderer = rs.renderer.write();
        for stale in stale.drain(..) {
            renderer.free_texture(&stale);
        }
        show_in_egui(&mut renderer, &rs.device, &view, &mut self.texture);
    }
}

/// Points egui's texture `id` at `view`, registering it the first time.
pub fn show_in_egui(
    renderer: &mut egui_wgpu::Renderer,
    device: &wgpu::Device,
    view: &wgpu::TextureView,
    id: &mut Option<egui::TextureId>,
) {
    match *id {
        Some(tid) => renderer.update_egui_texture_from_wgpu_texture(
            device,
            view,
            wgpu::FilterMode::Nearest,
            tid,
        ),
        None => {
            *id = Some(renderer.register_native_texture(device, view, wgpu::FilterMode::Nearest))
        }
    }
}
