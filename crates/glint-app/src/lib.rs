//! glint-app: the material inspector. An eframe window whose wgpu device is
//! shared with glint-gpu: the accumulation is rendered and tonemapped on the
//! GPU and shown as a native egui texture (no CPU readback per frame). The
//! app holds no renderer logic: it edits materials and settings and calls
//! glint-gpu and glint-core.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use eframe::egui;
use glint_core::brdf::{ALPHA_MAX, Material, MisMode, eval_scattering};
use glint_core::file::{LoadOptions, load_scene};
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::scene::Scene;
use glint_gpu::{GpuContext, GpuRenderer, Specialization};

/// What `glint view` was asked to do.
#[derive(Clone, Debug, Default)]
pub struct ViewerOptions {
    pub scene: String,
    /// Render this many frames, then exit (for smoke tests).
    pub frames: Option<u32>,
    /// Save egui's screenshot of the last frame here.
    pub screenshot: Option<PathBuf>,
}

/// Time the GPU gets per UI frame: keeps the window responsive on the
/// software adapter while a pass is split over several frames.
const FRAME_BUDGET: Duration = Duration::from_millis(20);

/// Opens the inspector window. Errors are one line and say how to go on.
pub fn run(opts: ViewerOptions) -> Result<(), String> {
    if cfg!(target_os = "linux")
        && std::env::var_os("DISPLAY").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        return Err("no display (neither DISPLAY nor WAYLAND_DISPLAY is set): the viewer needs a desktop; use `glint render` for headless renders".into());
    }
    let scene = load_scene(&opts.scene, &LoadOptions::default())
        .map_err(|e| format!("cannot load scene '{}': {e}", opts.scene))?;
    let mut native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1200.0, 760.0])
            .with_title("glint"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    // eframe asks for WebGL2-level limits by default, which allow no compute:
    // request the adapter's own limits.
    if let egui_wgpu::WgpuSetup::CreateNew(setup) = &mut native.wgpu_options.wgpu_setup {
        setup.device_descriptor = Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
            label: Some("glint viewer"),
            required_limits: adapter.limits(),
            ..Default::default()
        });
    }
    let name = opts.scene.clone();
    eframe::run_native(
        "glint",
        native,
        Box::new(move |cc| match Inspector::new(cc, scene, name, opts) {
            Ok(app) => Ok(Box::new(app) as Box<dyn eframe::App>),
            Err(e) => Err(e.into()),
        }),
    )
    .map_err(|e| format!("the viewer could not start: {e}"))
}

/// The inspector's state: the scene, the GPU renderers and the UI settings.
pub struct Inspector {
    scene: Scene,
    scene_name: String,
    ctx: GpuContext,
    renderer: GpuRenderer,
    /// The second renderer of the A/B split view (another MIS mode).
    renderer_b: Option<GpuRenderer>,
    texture: Option<egui::TextureId>,
    texture_b: Option<egui::TextureId>,
    settings: TraceSettings,
    mis_b: MisMode,
    split: f32,
    exposure: f32,
    paused: bool,
    selected: usize,
    theta_in_deg: f32,
    width: u32,
    height: u32,
    last_pass: Instant,
    ms_per_pass: f64,
    frames: u32,
    opts: ViewerOptions,
    message: String,
    started: Instant,
}

impl Inspector {
    fn new(
        cc: &eframe::CreationContext<'_>,
        scene: Scene,
        scene_name: String,
        opts: ViewerOptions,
    ) -> Result<Self, String> {
        let rs = cc
            .wgpu_render_state
            .as_ref()
            .ok_or("eframe started without wgpu")?;
        let ctx = GpuContext::from_parts(rs.adapter.clone(), rs.device.clone(), rs.queue.clone());
        let height = 360;
        let width = ((height as f32 * scene.camera.aspect).round() as u32).max(1);
        let settings = TraceSettings::default();
        let renderer = GpuRenderer::new(
            &ctx,
            &scene,
            &settings,
            width,
            height,
            Specialization::Scene,
        )
        .map_err(|e| e.to_string())?;
        Ok(Self {
            scene,
            scene_name,
            ctx,
            renderer,
            renderer_b: None,
            texture: None,
            texture_b: None,
            settings,
            mis_b: MisMode::Equal,
            split: 0.5,
            exposure: 0.0,
            paused: false,
            selected: 0,
            theta_in_deg: 45.0,
            width,
            height,
            last_pass: Instant::now(),
            ms_per_pass: 0.0,
            frames: 0,
            opts,
            message: String::new(),
            started: Instant::now(),
        })
    }

    fn rebuild(&mut self) {
        match GpuRenderer::new(
            &self.ctx,
            &self.scene,
            &self.settings,
            self.width,
            self.height,
            Specialization::Scene,
        ) {
            Ok(r) => self.renderer = r,
            Err(e) => self.message = e.to_string(),
        }
        if self.renderer_b.is_some() {
            self.renderer_b = self.renderer_for(self.mis_b);
        }
        // New renderers own new display textures.
        self.texture = None;
        self.texture_b = None;
    }

    /// The split view's second renderer: the current settings with another
    /// MIS mode. A failure is shown in the panel and leaves no renderer.
    fn renderer_for(&mut self, mis: MisMode) -> Option<GpuRenderer> {
        let s = TraceSettings {
            mis,
            ..self.settings
        };
        match GpuRenderer::new(
            &self.ctx,
            &self.scene,
            &s,
            self.width,
            self.height,
            Specialization::Scene,
        ) {
            Ok(r) => Some(r),
            Err(e) => {
                self.message = e.to_string();
                None
            }
        }
    }

    fn set_material(&mut self, m: Material) {
        match self.scene.set_material(self.selected, m) {
            Ok(()) => {
                self.renderer.set_material(self.selected, &m);
                if let Some(b) = &mut self.renderer_b {
                    b.set_material(self.selected, &m);
                }
            }
            Err(e) => self.message = e.to_string(),
        }
    }

    fn register(
        frame: &eframe::Frame,
        r: &mut GpuRenderer,
        exposure: f32,
        id: &mut Option<egui::TextureId>,
    ) {
        let Some(rs) = frame.wgpu_render_state() else {
            return;
        };
        let view = r.update_display(exposure).create_view(&Default::default());
        let mut renderer = rs.renderer.write();
        match *id {
            Some(tid) => renderer.update_egui_texture_from_wgpu_texture(
                &rs.device,
                &view,
                wgpu::FilterMode::Nearest,
                tid,
            ),
            None => {
                *id = Some(renderer.register_native_texture(
                    &rs.device,
                    &view,
                    wgpu::FilterMode::Nearest,
                ))
            }
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading(format!("glint — {}", self.scene_name));
        ui.separator();
        ui.label("Materials (click one, or click the image)");
        egui::ScrollArea::vertical()
            .max_height(140.0)
            .show(ui, |ui| {
                for i in 0..self.scene.materials.len() {
                    let name = self.scene.material_names[i].clone();
                    if ui.selectable_label(self.selected == i, name).clicked() {
                        self.selected = i;
                    }
                }
            });
        let mut m = self.scene.materials[self.selected];
        let before = m;
        ui.add(
            egui::Slider::new(&mut m.alpha, 0.0..=ALPHA_MAX)
                .logarithmic(true)
                .text("alpha (Phong exponent)"),
        );
        color_strength(ui, "Kd", &mut m.kd);
        color_strength(ui, "Ks", &mut m.ks);
        if m != before {
            self.set_material(m);
        }
        ui.separator();
        let mut mis = self.settings.mis;
        mis_combo(ui, "MIS", &mut mis);
        let mut depth = self.settings.max_depth;
        ui.add(egui::Slider::new(&mut depth, 1..=65).text("max depth"));
        if mis != self.settings.mis || depth != self.settings.max_depth {
            self.settings.mis = mis;
            self.settings.max_depth = depth;
            self.rebuild();
        }
        let mut split = self.renderer_b.is_some();
        ui.checkbox(&mut split, "A/B split view");
        if split {
            let mut mis_b = self.mis_b;
            mis_combo(ui, "right half MIS", &mut mis_b);
            if mis_b != self.mis_b || self.renderer_b.is_none() {
                self.mis_b = mis_b;
                self.renderer_b = self.renderer_for(mis_b);
                self.renderer.reset();
                self.texture_b = None;
            }
            ui.add(egui::Slider::new(&mut self.split, 0.0..=1.0).text("divider"));
        } else if self.renderer_b.is_some() {
            self.renderer_b = None;
            self.texture_b = None;
        }
        ui.add(egui::Slider::new(&mut self.exposure, -8.0..=8.0).text("exposure (stops)"));
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.paused, "pause");
            if ui.button("reset").clicked() {
                self.renderer.reset();
                if let Some(b) = &mut self.renderer_b {
                    b.reset();
                }
            }
        });
        ui.separator();
        let sps = f64::from(self.width * self.height) / (self.ms_per_pass / 1e3).max(1e-9);
        ui.label(format!(
            "{} passes ({} spp) · {:.0} ms/pass · {:.2} M samples/s\n{}×{} on {}",
            self.renderer.passes,
            self.renderer.passes,
            self.ms_per_pass,
            sps / 1e6,
            self.width,
            self.height,
            self.ctx.adapter_name
        ));
        if !self.message.is_empty() {
            ui.colored_label(egui::Color32::LIGHT_RED, &self.message);
        }
        ui.separator();
        ui.add(egui::Slider::new(&mut self.theta_in_deg, 0.0..=89.0).text("incidence θ (°)"));
        self.lobe_plot(ui);
    }

    /// f·cos in the plane of incidence for the selected material, as a
    /// polar curve (x = f·cos·sin θ, y = f·cos·cos θ) — from glint-core.
    fn lobe_plot(&self, ui: &mut egui::Ui) {
        let m = self.scene.materials[self.selected];
        let t = self.theta_in_deg.to_radians();
        let v = Vec3::new(t.sin(), 0.0, t.cos());
        let pts: Vec<[f64; 2]> = (0..=360)
            .map(|i| {
                let a = -std::f32::consts::FRAC_PI_2 + std::f32::consts::PI * i as f32 / 360.0;
                let l = Vec3::new(a.sin(), 0.0, a.cos());
                let f = eval_scattering(Vec3::Z, l, v, &m).element_sum() / 3.0;
                let r = f64::from(f).min(1e3);
                [r * f64::from(a.sin()), r * f64::from(a.cos())]
            })
            .collect();
        egui_plot::Plot::new("lobe")
            .height(200.0)
            .data_aspect(1.0)
            .show(ui, |p| {
                p.line(egui_plot::Line::new(
                    "f·cos",
                    egui_plot::PlotPoints::from(pts),
                ));
            });
    }
}

fn mis_combo(ui: &mut egui::Ui, label: &str, mis: &mut MisMode) {
    egui::ComboBox::from_label(label)
        .selected_text(mis.name())
        .show_ui(ui, |ui| {
            for mode in MisMode::ALL {
                ui.selectable_value(mis, mode, mode.name());
            }
        });
}

fn color_strength(ui: &mut egui::Ui, label: &str, c: &mut Vec3) {
    let strength = c.max_element();
    let mut rgb = if strength > 0.0 {
        (*c / strength).to_array()
    } else {
        [0.0; 3]
    };
    let mut s = strength;
    ui.horizontal(|ui| {
        ui.label(label);
        ui.color_edit_button_rgb(&mut rgb);
        ui.add(egui::Slider::new(&mut s, 0.0..=1.0).text("strength"));
    });
    let new = Vec3::from_array(rgb) * s;
    if (new - *c).abs().max_element() > 1e-7 {
        *c = new;
    }
}

impl eframe::App for Inspector {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if !self.paused {
            let t0 = Instant::now();
            match self.renderer.advance(FRAME_BUDGET) {
                Ok(done) => {
                    if done {
                        self.ms_per_pass = self.last_pass.elapsed().as_secs_f64() * 1e3;
                        self.last_pass = Instant::now();
                    }
                }
                Err(e) => self.message = e.to_string(),
            }
            if let Some(b) = &mut self.renderer_b {
                let _ = b.advance(FRAME_BUDGET.saturating_sub(t0.elapsed()));
            }
        }
        Self::register(frame, &mut self.renderer, self.exposure, &mut self.texture);
        if let Some(b) = &mut self.renderer_b {
            Self::register(frame, b, self.exposure, &mut self.texture_b);
        }
        egui::Panel::right("inspector")
            .min_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            let avail = ui.available_size();
            let aspect = self.width as f32 / self.height as f32;
            let size = if avail.x / avail.y > aspect {
                egui::vec2(avail.y * aspect, avail.y)
            } else {
                egui::vec2(avail.x, avail.x / aspect)
            };
            let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
            if let Some(tid) = self.texture {
                let full = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                match self.texture_b {
                    Some(bid) => {
                        let x = rect.left() + rect.width() * self.split;
                        let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.bottom()));
                        let right = egui::Rect::from_min_max(egui::pos2(x, rect.top()), rect.max);
                        let uv_l = egui::Rect::from_min_max(full.min, egui::pos2(self.split, 1.0));
                        let uv_r = egui::Rect::from_min_max(egui::pos2(self.split, 0.0), full.max);
                        ui.painter().image(tid, left, uv_l, egui::Color32::WHITE);
                        ui.painter().image(bid, right, uv_r, egui::Color32::WHITE);
                        ui.painter().vline(
                            x,
                            rect.y_range(),
                            egui::Stroke::new(2.0, egui::Color32::YELLOW),
                        );
                    }
                    None => {
                        ui.painter().image(tid, rect, full, egui::Color32::WHITE);
                    }
                }
            }
            if let Some(pos) = response
                .interact_pointer_pos()
                .filter(|_| response.clicked())
            {
                let u = (pos.x - rect.left()) / rect.width();
                let v = (pos.y - rect.top()) / rect.height();
                let ray = self.scene.camera.ray(u, v, aspect);
                if let Some(hit) = self.scene.intersect(&ray, 0.0, f32::INFINITY) {
                    self.selected = self.scene.surface(&ray, &hit).material as usize;
                }
            }
        });
        self.frames += 1;
        if let Some(n) = self.opts.frames {
            if self.frames == n {
                let secs = self.started.elapsed().as_secs_f64();
                println!(
                    "frames={n} seconds={secs:.2} fps={:.1} passes={}",
                    f64::from(n) / secs,
                    self.renderer.passes
                );
                match self.opts.screenshot.clone() {
                    Some(path) => {
                        let c = ctx.clone();
                        let cb =
                            egui::ScreenshotCallback::new(move |image: Arc<egui::ColorImage>| {
                                let [w, h] = image.size;
                                let bytes: Vec<u8> =
                                    image.pixels.iter().flat_map(|p| p.to_array()).collect();
                                if let Err(e) = glint_core::image_io::save_rgba8(
                                    &path, w as u32, h as u32, &bytes,
                                ) {
                                    eprintln!("error: {e}");
                                }
                                c.send_viewport_cmd(egui::ViewportCommand::Close);
                            });
                        ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(cb));
                    }
                    None => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
                }
            }
        }
        ctx.request_repaint();
    }
}

#[cfg(test)]
mod tests {
    //! The real inspector in egui_kittest's headless harness, on the
    //! software adapter: passes accumulate, an edit resets the accumulation
    //! which then grows again, the MIS switch and the split view rebuild
    //! renderers, and the reset button works through the UI.

    use super::*;
    use egui_kittest::Harness;
    use egui_kittest::kittest::Queryable;

    fn harness() -> Harness<'static, Inspector> {
        let mut setup = egui_kittest::wgpu::default_wgpu_setup();
        if let egui_wgpu::WgpuSetup::CreateNew(s) = &mut setup {
            s.device_descriptor = Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
                label: Some("glint kittest"),
                required_limits: adapter.limits(),
                ..Default::default()
            });
        }
        let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
        Harness::builder()
            .with_size(egui::vec2(1200.0, 760.0))
            .wgpu_setup(setup)
            .build_eframe(move |cc| {
                Inspector::new(cc, scene, "mirrors".into(), ViewerOptions::default())
                    .expect("inspector")
            })
    }

    fn run_until_passes(h: &mut Harness<'static, Inspector>, n: u32) {
        for _ in 0..400 {
            if h.state().renderer.passes >= n {
                return;
            }
            h.step();
        }
        panic!("the accumulation did not reach {n} passes");
    }

    #[test]
    fn edits_reset_the_accumulation_and_it_grows_again() {
        let mut h = harness();
        run_until_passes(&mut h, 2);
        let metal = h.state().scene.material_index("metal").unwrap();
        let before = h.state().scene.materials[metal];
        {
            let app = h.state_mut();
            app.selected = metal;
            let mut m = before;
            m.alpha = 50.0;
            app.set_material(m);
            assert_eq!(
                app.renderer.passes, 0,
                "a material edit resets the accumulation"
            );
            assert_eq!(app.scene.materials[metal].alpha, 50.0);
        }
        run_until_passes(&mut h, 1);
        // MIS switch: a new pipeline, accumulation from zero.
        h.state_mut().settings.mis = MisMode::Equal;
        h.state_mut().rebuild();
        assert_eq!(h.state().renderer.passes, 0);
        run_until_passes(&mut h, 1);
        // The reset button, through the UI.
        h.get_by_label("reset").click();
        h.step();
        assert!(
            h.state().renderer.passes <= 1,
            "reset did not restart the accumulation"
        );
        // Split view: the toggle creates the second renderer.
        h.get_by_label("A/B split view").click();
        h.step();
        h.step();
        assert!(
            h.state().renderer_b.is_some(),
            "split view did not start a second renderer"
        );
    }
}
