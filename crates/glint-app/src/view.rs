//! A view: one GPU renderer of the scene under one MIS mode, its display
//! texture in egui, and the noise it has converged to. The A/B split view
//! is two views.

use eframe::egui;
use glint_core::integrator::TraceSettings;
use glint_core::metrics::estimated_relmse;
use glint_core::mis::MisMode;
use glint_core::scene::Scene;
use glint_gpu::{GpuContext, GpuError, GpuRenderer, Specialization};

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
    pub fn probe(&mut self, r: &GpuRenderer, seconds: f64) -> Option<u64> {
        if r.passes < self.next_probe.max(1) {
            return None;
        }
        self.next_probe = (r.passes + 1).max(r.passes * 3 / 2);
        let film = r.readback().ok()?;
        let e = estimated_relmse(&film.mean(), &film.variance_of_mean());
        self.points.push([seconds, e]);
        Some(film.dropped)
    }
}

pub struct View {
    pub renderer: GpuRenderer,
    /// The renderer's display texture as egui knows it.
    pub texture: Option<egui::TextureId>,
    pub noise: NoiseTrace,
}

impl View {
    /// A view as the inspector uses it: specialised to the scene, with the
    /// preview after each reset, under `settings` with MIS `mis`.
    pub fn new(
        ctx: &GpuContext,
        scene: &Scene,
        settings: &TraceSettings,
        mis: MisMode,
        (width, height): (u32, u32),
    ) -> Result<Self, GpuError> {
        let s = TraceSettings { mis, ..*settings };
        let mut renderer = GpuRenderer::new(ctx, scene, &s, width, height, Specialization::Scene)?;
        renderer.set_preview(true);
        let mut noise = NoiseTrace::default();
        noise.restart();
        Ok(Self {
            renderer,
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
        tonemap: glint_core::tonemap::Tonemap,
        stale: &mut Vec<egui::TextureId>,
    ) {
        let Some(rs) = frame.wgpu_render_state() else {
            return;
        };
        let view = self
            .renderer
            .update_display_tonemapped(exposure, tonemap)
            .create_view(&Default::default());
        let mut renderer = rs.renderer.write();
        for stale in stale.drain(..) {
            renderer.free_texture(&stale);
        }
        match self.texture {
            Some(tid) => renderer.update_egui_texture_from_wgpu_texture(
                &rs.device,
                &view,
                wgpu::FilterMode::Nearest,
                tid,
            ),
            None => {
                self.texture = Some(renderer.register_native_texture(
                    &rs.device,
                    &view,
                    wgpu::FilterMode::Nearest,
                ))
            }
        }
    }
}
