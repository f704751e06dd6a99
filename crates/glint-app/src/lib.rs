//! glint-app: the material inspector. An eframe window whose wgpu device is
//! shared with glint-gpu: the accumulation is rendered and tonemapped on the
//! GPU and shown as a native egui texture (no CPU readback per frame). The
//! app holds no renderer logic: it edits materials and settings and calls
//! glint-gpu and glint-core.

mod plots;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use eframe::egui;
use glint_core::brdf::{Material, Param, ParamKind, ParamMut, ParamValue, Scale};
use glint_core::file::{LoadOptions, load_scene, save_scene_text, tweaks_toml};
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::metrics::estimated_relmse;
use glint_core::mis::MisMode;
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
    /// With `frames`: edit the selected material's alpha every frame for the
    /// first half of the frames (as dragging its slider does), then leave it,
    /// and print the frame rate while editing and the edit-to-screen times.
    pub sweep_alpha: bool,
}

/// Time the GPU gets per UI frame while nothing moves: a pass is split over
/// several frames and the window stays responsive on the software adapter.
const FRAME_BUDGET: Duration = Duration::from_millis(20);

/// While the user drags or has just edited, the GPU gets what is left of
/// this frame time after the UI's own cost (measured), down to a single
/// workgroup row of the image: the frame rate first, convergence after.
const INTERACTIVE_FRAME: Duration = Duration::from_micros(33_333);

/// How long after an edit the inspector counts as interactive.
const INTERACTION_HOLD: Duration = Duration::from_millis(500);

/// Rows of the inspector's render; the width follows the camera's aspect.
const RENDER_HEIGHT: u32 = 360;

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
            .with_title("glint")
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    request_adapter_limits(&mut native.wgpu_options.wgpu_setup, "glint viewer");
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

/// Makes a wgpu setup that creates its device ask for the adapter's own
/// limits: eframe's default limits are WebGL2-level and allow no compute.
/// For [`run`] and for test harnesses of the [`Inspector`].
pub fn request_adapter_limits(setup: &mut egui_wgpu::WgpuSetup, label: &'static str) {
    if let egui_wgpu::WgpuSetup::CreateNew(s) = setup {
        s.device_descriptor = Arc::new(move |adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
            label: Some(label),
            required_limits: adapter.limits(),
            ..Default::default()
        });
    }
}

/// Edit-to-screen latencies, measured for `--sweep-alpha` and the status.
#[derive(Default)]
struct Latency {
    /// The last edit not yet seen on screen, and whether the frame that
    /// shows its first rows has been drawn.
    edit: Option<Instant>,
    rows_drawn: bool,
    /// The last edit whose first complete pass has not been drawn yet.
    pass_pending: Option<Instant>,
    /// The last edit whose whole-image preview has not been drawn yet.
    preview_pending: Option<Instant>,
    /// Edit → its preview covering the whole image registered, in ms.
    preview_ms: Recent,
    /// Edit → the frame after the one that drew its first rows began (that
    /// frame has been painted), in ms.
    first_rows_ms: Recent,
    /// Edit → its first complete pass registered for display, in ms.
    first_pass_ms: Recent,
}

/// The last [`Recent::KEEP`] values of a measurement: an inspector left
/// open for hours keeps a bounded history.
#[derive(Default)]
struct Recent(std::collections::VecDeque<f64>);

impl Recent {
    const KEEP: usize = 4096;

    fn push(&mut self, x: f64) {
        if self.0.len() == Self::KEEP {
            self.0.pop_front();
        }
        self.0.push_back(x);
    }

    fn last(&self) -> Option<&f64> {
        self.0.back()
    }

    fn median(&self) -> Option<f64> {
        let mut v: Vec<f64> = self.0.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    }
}

/// The estimated relMSE of one renderer's accumulation against time since
/// the last reset, read back at passes 1, 2, 3, 5, 8, … (cheap: a few
/// readbacks per doubling).
#[derive(Default)]
struct NoiseTrace {
    points: Vec<[f64; 2]>,
    next_probe: u32,
}

impl NoiseTrace {
    fn restart(&mut self) {
        self.points.clear();
        self.next_probe = 1;
    }

    /// Reads the film back when `r` has reached the next probe; returns
    /// the samples the renderer has dropped as non-finite so far.
    fn probe(&mut self, r: &GpuRenderer, seconds: f64) -> Option<u64> {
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

/// The inspector's state: the scene, the GPU renderers and the UI settings.
pub struct Inspector {
    scene: Scene,
    /// What the scene was loaded from: a built-in name or a path.
    scene_name: String,
    ctx: GpuContext,
    renderer: GpuRenderer,
    /// The second renderer of the A/B split view (another MIS mode).
    renderer_b: Option<GpuRenderer>,
    texture: Option<egui::TextureId>,
    texture_b: Option<egui::TextureId>,
    /// Display textures of replaced renderers, freed from egui-wgpu at the
    /// next frame (each holds its renderer's display texture alive).
    stale_textures: Vec<egui::TextureId>,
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
    /// When the accumulation last restarted (the noise plot's zero).
    restarted: Instant,
    noise_a: NoiseTrace,
    noise_b: NoiseTrace,
    dropped: u64,
    albedo: plots::AlbedoCurve,
    latency: Latency,
    /// Frames drawn while `--sweep-alpha` was editing, and when the first
    /// and the last of them began.
    sweep_frames: u32,
    sweep_span: Option<(Instant, Instant)>,
    image_path: String,
    scene_path: String,
    /// The device is gone: no more GPU work; the scene is kept and saved.
    lost: bool,
    /// Where the noise plot was drawn (masked in the snapshot test).
    noise_plot_rect: egui::Rect,
    /// When the last frame began, the GPU time it spent, and the smoothed
    /// cost of a frame without that GPU time (UI, tonemap, present).
    last_frame: Option<Instant>,
    gpu_ms: f64,
    ui_ms: f64,
}

impl Inspector {
    /// The inspector over eframe's wgpu device: what [`run`] opens, and
    /// what a test harness (egui_kittest) builds.
    pub fn new(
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
        let (width, height) = render_size(&scene);
        let settings = TraceSettings::default();
        let renderer = inspector_renderer(&ctx, &scene, &settings, width, height)
            .map_err(|e| e.to_string())?;
        let selected = scene.material_index("metal").unwrap_or(0);
        let mut app = Self {
            scene,
            scene_name,
            ctx,
            renderer,
            renderer_b: None,
            texture: None,
            texture_b: None,
            stale_textures: Vec::new(),
            settings,
            mis_b: MisMode::Equal,
            split: 0.5,
            exposure: 0.0,
            paused: false,
            selected,
            theta_in_deg: 45.0,
            width,
            height,
            last_pass: Instant::now(),
            ms_per_pass: 0.0,
            frames: 0,
            opts,
            message: String::new(),
            started: Instant::now(),
            restarted: Instant::now(),
            noise_a: NoiseTrace::default(),
            noise_b: NoiseTrace::default(),
            dropped: 0,
            albedo: plots::AlbedoCurve::default(),
            latency: Latency::default(),
            sweep_frames: 0,
            sweep_span: None,
            image_path: "glint.exr".into(),
            scene_path: "glint-tweak.toml".into(),
            lost: false,
            noise_plot_rect: egui::Rect::NOTHING,
            last_frame: None,
            gpu_ms: 0.0,
            ui_ms: 0.0,
        };
        app.restarted();
        Ok(app)
    }

    /// Passes accumulated since the last reset.
    pub fn passes(&self) -> u32 {
        self.renderer.passes
    }

    /// The accumulation starts again (edit, MIS switch, reset, new scene).
    fn restarted(&mut self) {
        let now = Instant::now();
        self.restarted = now;
        self.noise_a.restart();
        self.noise_b.restart();
        self.latency.edit = Some(now);
        self.latency.rows_drawn = false;
        self.latency.pass_pending = Some(now);
        self.latency.preview_pending = Some(now);
        self.last_pass = now;
        self.ms_per_pass = 0.0;
    }

    /// New renderers for the current scene and settings.
    fn rebuild(&mut self) {
        match self.renderer_for(self.settings.mis) {
            Some(r) => self.install(r),
            None => self.restarted(),
        }
    }

    /// Makes `r` the main renderer (and rebuilds the split view's).
    fn install(&mut self, r: GpuRenderer) {
        self.renderer = r;
        if self.renderer_b.is_some() {
            self.renderer_b = self.renderer_for(self.mis_b);
        }
        // New renderers own new display textures.
        retire(&mut self.stale_textures, &mut self.texture);
        retire(&mut self.stale_textures, &mut self.texture_b);
        self.restarted();
    }

    /// The split view's second renderer: the current settings with another
    /// MIS mode. A failure is shown in the panel and leaves no renderer.
    fn renderer_for(&mut self, mis: MisMode) -> Option<GpuRenderer> {
        let s = TraceSettings {
            mis,
            ..self.settings
        };
        match inspector_renderer(&self.ctx, &self.scene, &s, self.width, self.height) {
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
                self.restarted();
            }
            Err(e) => self.message = e.to_string(),
        }
    }

    fn reset(&mut self) {
        self.renderer.reset();
        if let Some(b) = &mut self.renderer_b {
            b.reset();
        }
        self.restarted();
    }

    /// Opens another scene; one that fails to load leaves the current one.
    fn open(&mut self, path: &Path) {
        let spec = path.to_string_lossy().into_owned();
        let opened = load_scene(&spec, &LoadOptions::default())
            .map_err(|e| e.to_string())
            .and_then(|scene| {
                let (w, h) = render_size(&scene);
                inspector_renderer(&self.ctx, &scene, &self.settings, w, h)
                    .map(|r| (scene, r, w, h))
                    .map_err(|e| e.to_string())
            });
        match opened {
            Ok((scene, r, w, h)) => {
                self.message = format!("opened {spec}");
                for warning in &scene.warnings {
                    self.message.push_str(&format!("\nwarning: {warning}"));
                }
                self.scene = scene;
                self.scene_name = spec;
                (self.width, self.height) = (w, h);
                self.selected = 0;
                self.install(r);
            }
            Err(e) => self.message = format!("cannot open {spec}: {e} (kept the current scene)"),
        }
    }

    /// What a saved tweak names as its base: a built-in name as it is, a
    /// file by its absolute path (the saved file may live elsewhere).
    fn base_spec(&self) -> String {
        if glint_core::builtin::scene(&self.scene_name).is_some() {
            return self.scene_name.clone();
        }
        std::fs::canonicalize(&self.scene_name)
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_else(|_| self.scene_name.clone())
    }

    fn save_scene(&mut self, path: &Path) -> Result<(), String> {
        save_scene_text(path, &tweaks_toml(&self.base_spec(), &self.scene))
            .map_err(|e| e.to_string())
    }

    fn save_image(&mut self) {
        let path = PathBuf::from(&self.image_path);
        // Every pixel with the same sample count: finish the pass first.
        let result = self
            .renderer
            .complete_pass()
            .and_then(|()| self.renderer.readback())
            .map_err(|e| e.to_string())
            .and_then(|film| {
                glint_core::image_io::save_image(
                    &path,
                    film.width,
                    film.height,
                    &film.mean(),
                    self.exposure,
                )
                .map_err(|e| e.to_string())
            });
        self.message = match result {
            Ok(()) => format!(
                "saved {} ({} spp, MIS {})",
                path.display(),
                self.renderer.passes,
                self.settings.mis.name()
            ),
            Err(e) => format!("cannot save the image: {e}"),
        };
    }

    /// Reports a lost device once and saves the tweaks next to the scene
    /// path, so the work survives even if the window cannot go on.
    fn on_device_lost(&mut self, e: String) {
        self.lost = true;
        let recovery = Path::new(&self.scene_path).with_file_name("glint-recovered.toml");
        let saved = match self.save_scene(&recovery) {
            Ok(()) => format!("your materials are saved in {}", recovery.display()),
            Err(s) => format!("saving your materials failed too: {s}"),
        };
        self.message = format!("{e}; {saved}");
        eprintln!("error: {}", self.message);
    }

    fn register(
        frame: &eframe::Frame,
        r: &mut GpuRenderer,
        exposure: f32,
        id: &mut Option<egui::TextureId>,
        stale: &mut Vec<egui::TextureId>,
    ) {
        let Some(rs) = frame.wgpu_render_state() else {
            return;
        };
        let view = r.update_display(exposure).create_view(&Default::default());
        let mut renderer = rs.renderer.write();
        for stale in stale.drain(..) {
            renderer.free_texture(&stale);
        }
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
        ui.label("drop a .toml, .gltf or .glb here to open it");
        ui.separator();
        ui.label("Materials (click one, or click the image)");
        egui::ScrollArea::vertical()
            .max_height(90.0)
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
        for (p, v) in m.model.params().iter().zip(m.model.values_mut()) {
            param_widget(ui, p, v);
        }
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
                retire(&mut self.stale_textures, &mut self.texture_b);
                self.restarted();
            }
            ui.add(egui::Slider::new(&mut self.split, 0.0..=1.0).text("divider"));
        } else if self.renderer_b.is_some() {
            self.renderer_b = None;
            retire(&mut self.stale_textures, &mut self.texture_b);
        }
        ui.add(egui::Slider::new(&mut self.exposure, -8.0..=8.0).text("exposure (stops)"));
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.paused, "pause");
            if ui.button("reset").clicked() {
                self.reset();
            }
        });
        ui.separator();
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.image_path);
            if ui.button("save image").clicked() {
                self.save_image();
            }
        });
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.scene_path);
            if ui.button("save scene").clicked() {
                let path = PathBuf::from(&self.scene_path);
                self.message = match self.save_scene(&path) {
                    Ok(()) => format!(
                        "saved {0}: `glint render {0}` renders this tweak",
                        path.display()
                    ),
                    Err(e) => format!("cannot save the scene: {e}"),
                };
            }
        });
        ui.separator();
        self.status(ui);
        ui.separator();
        ui.add(egui::Slider::new(&mut self.theta_in_deg, 0.0..=89.0).text("incidence θ (°)"));
        let m = self.scene.materials[self.selected];
        plots::lobe(ui, &m, self.theta_in_deg.to_radians());
        self.albedo.show(ui, &m);
        let mut curves = vec![(
            format!("A: {}", self.settings.mis.name()),
            self.noise_a.points.as_slice(),
        )];
        if self.renderer_b.is_some() {
            curves.push((
                format!("B: {}", self.mis_b.name()),
                self.noise_b.points.as_slice(),
            ));
        }
        self.noise_plot_rect = plots::noise(ui, &curves);
    }

    fn status(&self, ui: &mut egui::Ui) {
        let speed = if self.ms_per_pass > 0.0 {
            let sps = f64::from(self.width * self.height) / (self.ms_per_pass / 1e3);
            format!(
                "{:.0} ms/pass · {:.2} M samples/s",
                self.ms_per_pass,
                sps / 1e6
            )
        } else {
            "first pass in progress".into()
        };
        let mut text = format!(
            "{} spp · {speed} · {} dropped (NaN/Inf)\n{}×{} on {}",
            self.renderer.passes, self.dropped, self.width, self.height, self.ctx.adapter_name
        );
        // Each figure is "…" until the last edit has reached it.
        let l = &self.latency;
        let ms = |pending: bool, v: Option<&f64>| match v.filter(|_| !pending) {
            Some(t) => format!("{t:.0} ms"),
            None => "…".into(),
        };
        text.push_str(&format!(
            "\nlast edit: preview {}, first rows {}, full pass {}",
            ms(l.preview_pending.is_some(), l.preview_ms.last()),
            ms(l.edit.is_some(), l.first_rows_ms.last()),
            ms(l.pass_pending.is_some(), l.first_pass_ms.last()),
        ));
        ui.label(text);
        if !self.message.is_empty() {
            ui.colored_label(egui::Color32::LIGHT_RED, &self.message);
        }
    }

    /// One frame of GPU work: passes within the frame budget, the noise
    /// probes and the display textures.
    fn render_frame(&mut self, frame: &eframe::Frame, budget: Duration) {
        if let Err(e) = self.ctx.check_lost() {
            self.on_device_lost(e.to_string());
            return;
        }
        if !self.paused {
            let t0 = Instant::now();
            match self.renderer.advance(budget) {
                Ok(done) => {
                    if done {
                        self.ms_per_pass = self.last_pass.elapsed().as_secs_f64() * 1e3;
                        self.last_pass = Instant::now();
                        if let Some(t) = self.latency.pass_pending.take() {
                            self.latency
                                .first_pass_ms
                                .push(t.elapsed().as_secs_f64() * 1e3);
                        }
                    }
                }
                Err(e) => self.message = e.to_string(),
            }
            if let Some(b) = &mut self.renderer_b {
                if let Err(e) = b.advance(budget.saturating_sub(t0.elapsed())) {
                    self.message = e.to_string();
                }
            }
            let t = self.restarted.elapsed().as_secs_f64();
            if let Some(d) = self.noise_a.probe(&self.renderer, t) {
                self.dropped = d;
            }
            if let Some(b) = &self.renderer_b {
                self.noise_b.probe(b, t);
            }
            if self.latency.edit.is_some() {
                self.latency.rows_drawn = true;
            }
            if self.renderer.preview_done() || self.renderer.passes > 0 {
                if let Some(t) = self.latency.preview_pending.take() {
                    self.latency
                        .preview_ms
                        .push(t.elapsed().as_secs_f64() * 1e3);
                }
            }
        }
        if let Err(e) = self.ctx.check_lost() {
            self.on_device_lost(e.to_string());
            return;
        }
        Self::register(
            frame,
            &mut self.renderer,
            self.exposure,
            &mut self.texture,
            &mut self.stale_textures,
        );
        if let Some(b) = &mut self.renderer_b {
            Self::register(
                frame,
                b,
                self.exposure,
                &mut self.texture_b,
                &mut self.stale_textures,
            );
        }
    }

    /// `--sweep-alpha`: the edit a slider drag makes, once a frame.
    fn sweep(&mut self) {
        let Some(n) = self.opts.frames.filter(|_| self.opts.sweep_alpha) else {
            return;
        };
        if self.frames < n / 2 {
            let mut m = self.scene.materials[self.selected];
            let alpha = 10f32.powf(1.0 + 3.0 * (self.frames % 30) as f32 / 30.0);
            if m.model.set("alpha", ParamValue::Scalar(alpha)) {
                self.set_material(m);
            }
            self.sweep_frames += 1;
            let now = Instant::now();
            self.sweep_span = Some((self.sweep_span.map_or(now, |s| s.0), now));
        }
    }

    fn image(&mut self, ui: &mut egui::Ui) {
        let avail = ui.available_size();
        let aspect = self.width as f32 / self.height as f32;
        let size = if avail.x / avail.y > aspect {
            egui::vec2(avail.y * aspect, avail.y)
        } else {
            egui::vec2(avail.x, avail.x / aspect)
        };
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
        if let Some(tid) = self.texture.filter(|_| !self.lost) {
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
    }

    /// `--frames N`: after N frames, print the figures and close (with a
    /// screenshot when asked).
    fn finish(&mut self, ctx: &egui::Context) {
        let Some(n) = self.opts.frames.filter(|&n| self.frames == n) else {
            return;
        };
        let secs = self.started.elapsed().as_secs_f64();
        println!(
            "frames={n} seconds={secs:.2} fps={:.1} passes={} resident_mb={}",
            f64::from(n) / secs,
            self.renderer.passes,
            glint_core::process::resident_bytes()
                .map_or("unknown".into(), |b| format!("{:.0}", b as f64 / 1e6))
        );
        if self.opts.sweep_alpha {
            println!(
                "editing: frames={} fps={:.1} edit_to_first_rows_ms_median={:.0} edit_to_preview_ms={} edit_to_full_pass_ms={}",
                self.sweep_frames,
                self.sweep_span.map_or(f64::NAN, |(a, b)| {
                    f64::from(self.sweep_frames.saturating_sub(1)) / (b - a).as_secs_f64().max(1e-9)
                }),
                self.latency.first_rows_ms.median().unwrap_or(f64::NAN),
                self.latency
                    .preview_ms
                    .last()
                    .map_or("not reached".into(), |p| format!("{p:.0}")),
                self.latency
                    .first_pass_ms
                    .last()
                    .map_or("not reached".into(), |p| format!("{p:.0}"))
            );
        }
        match self.opts.screenshot.clone() {
            Some(path) => {
                let c = ctx.clone();
                let cb = egui::ScreenshotCallback::new(move |image: Arc<egui::ColorImage>| {
                    let [w, h] = image.size;
                    let bytes: Vec<u8> = image.pixels.iter().flat_map(|p| p.to_array()).collect();
                    if let Err(e) =
                        glint_core::image_io::save_rgba8(&path, w as u32, h as u32, &bytes)
                    {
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

/// A renderer as the inspector uses it: specialised to the scene, with the
/// preview after each reset.
fn inspector_renderer(
    ctx: &GpuContext,
    scene: &Scene,
    settings: &TraceSettings,
    width: u32,
    height: u32,
) -> Result<GpuRenderer, glint_gpu::GpuError> {
    let mut r = GpuRenderer::new(ctx, scene, settings, width, height, Specialization::Scene)?;
    r.set_preview(true);
    Ok(r)
}

/// Moves a display texture's id to the list freed at the next frame.
fn retire(stale: &mut Vec<egui::TextureId>, id: &mut Option<egui::TextureId>) {
    if let Some(t) = id.take() {
        stale.push(t);
    }
}

/// The inspector's render size: [`RENDER_HEIGHT`] rows at the camera's aspect.
fn render_size(scene: &Scene) -> (u32, u32) {
    let aspect = scene.camera.aspect;
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect.clamp(0.1, 10.0)
    } else {
        1.0
    };
    let width = ((RENDER_HEIGHT as f32 * aspect).round() as u32).max(1);
    (width, RENDER_HEIGHT)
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

/// The widget of one model parameter, from its declaration: a slider over
/// its range (logarithmic where it spans decades) or a colour.
fn param_widget(ui: &mut egui::Ui, p: &Param, v: ParamMut<'_>) {
    match (p.kind, v) {
        (
            ParamKind::Scalar {
                min, max, scale, ..
            },
            ParamMut::Scalar(x),
        ) => {
            ui.add(
                egui::Slider::new(x, min..=max)
                    .logarithmic(scale == Scale::Log)
                    .text(p.label),
            )
            .on_hover_text(p.doc);
        }
        (_, ParamMut::Colour(c)) => color_strength(ui, p.label, c),
        // A model's values follow its list's kinds (glint-core's
        // `defaults_come_from_the_parameter_list`).
        (ParamKind::Colour { .. }, ParamMut::Scalar(_)) => {}
    }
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
        ui.add(egui::Slider::new(&mut s, 0.0..=1.0).text(format!("{label} strength")));
    });
    let new = Vec3::from_array(rgb) * s;
    if (new - *c).abs().max_element() > 1e-7 {
        *c = new;
    }
}

impl eframe::App for Inspector {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if self.latency.rows_drawn {
            if let Some(t) = self.latency.edit.take() {
                self.latency
                    .first_rows_ms
                    .push(t.elapsed().as_secs_f64() * 1e3);
            }
            self.latency.rows_drawn = false;
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(path) = dropped.first() {
            self.open(path);
            if dropped.len() > 1 {
                self.message.push_str(&format!(
                    "\n{} files were dropped: only the first is opened",
                    dropped.len()
                ));
            }
        }
        self.sweep();
        let now = Instant::now();
        if let Some(last) = self.last_frame.replace(now) {
            let others = ((now - last).as_secs_f64() * 1e3 - self.gpu_ms).max(0.0);
            self.ui_ms = 0.8 * self.ui_ms + 0.2 * others;
        }
        let interacting =
            ctx.input(|i| i.pointer.any_down()) || self.restarted.elapsed() < INTERACTION_HOLD;
        let budget = if interacting {
            INTERACTIVE_FRAME
                .saturating_sub(Duration::from_secs_f64(self.ui_ms / 1e3))
                .min(FRAME_BUDGET)
        } else {
            FRAME_BUDGET
        };
        if !self.lost {
            self.render_frame(frame, budget);
        }
        self.gpu_ms = now.elapsed().as_secs_f64() * 1e3;
        // The panels are not filled: the clear colour is their fill. On the
        // software adapter egui's frame time is fragment-bound, and the fills
        // would shade every pixel of the window once more.
        let style = ctx.global_style();
        egui::Panel::right("inspector")
            .min_size(330.0)
            .frame(egui::Frame::side_top_panel(&style).fill(egui::Color32::TRANSPARENT))
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::central_panel(&style).fill(egui::Color32::TRANSPARENT))
            .show(ui, |ui| self.image(ui));
        self.frames += 1;
        self.finish(&ctx);
        ctx.request_repaint();
    }
}

#[cfg(test)]
mod tests {
    //! The real inspector in egui_kittest's headless harness, on the
    //! software adapter. Edits go through the widgets (accesskit actions
    //! and clicks), and each test checks what reached the GPU renderer.

    use super::*;
    use egui::accesskit::Role;
    use egui_kittest::kittest::Queryable;
    use egui_kittest::{Harness, SnapshotOptions};

    /// The Phong exponent of a (Cook–Torrance) material.
    fn alpha(m: &Material) -> f32 {
        m.model.as_cook_torrance().expect("Cook–Torrance").alpha
    }

    fn harness() -> Harness<'static, Inspector> {
        harness_and_render_state().0
    }

    /// The harness, and the egui-wgpu render state it draws with (which
    /// holds the textures the inspector registers).
    fn harness_and_render_state() -> (Harness<'static, Inspector>, egui_wgpu::RenderState) {
        let mut setup = egui_kittest::wgpu::default_wgpu_setup();
        request_adapter_limits(&mut setup, "glint kittest");
        let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
        let rs =
            egui_kittest::wgpu::create_render_state(setup, egui_wgpu::RendererOptions::PREDICTABLE);
        let h = Harness::builder()
            .with_size(egui::vec2(1200.0, 760.0))
            .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
                rs.clone(),
            ))
            .build_eframe(move |cc| {
                Inspector::new(cc, scene, "mirrors".into(), ViewerOptions::default())
                    .expect("inspector")
            });
        (h, rs)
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

    /// A file dropped on the window, as winit would hand it to egui.
    #[derive(Debug)]
    struct Dropped(PathBuf);

    impl egui::DroppedFile for Dropped {
        fn path(&self) -> &Path {
            &self.0
        }
        fn bytes(&self) -> Result<Vec<u8>, String> {
            std::fs::read(&self.0).map_err(|e| e.to_string())
        }
    }

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("glint-app-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn alpha_slider_reaches_the_gpu_resets_and_the_accumulation_grows() {
        let mut h = harness();
        run_until_passes(&mut h, 2);
        h.get_by_label("blue").click();
        h.step();
        // "metal" is scrolled out of the list's view: an accesskit click.
        h.get_by_label("metal").click_accesskit();
        h.step();
        let metal = h.state().scene.material_index("metal").unwrap();
        assert_eq!(h.state().selected, metal, "clicking a material selects it");
        h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
            .set_value_accesskit(50.0);
        h.step();
        let app = h.state();
        assert_eq!(alpha(&app.scene.materials[metal]), 50.0);
        let gpu = app.renderer.read_materials().unwrap();
        assert_eq!(
            gpu[metal].scalar0, 50.0,
            "the GPU's material buffer was not updated"
        );
        assert!(
            app.renderer.passes == 0,
            "the edit did not reset the accumulation ({} passes)",
            app.renderer.passes
        );
        run_until_passes(&mut h, 2);
        // Display-only: exposure does not reset the accumulation.
        let passes = h.state().renderer.passes;
        h.get_by_role_and_label(Role::Slider, "exposure (stops)")
            .set_value_accesskit(1.0);
        h.step();
        assert_eq!(h.state().exposure, 1.0);
        assert!(
            h.state().renderer.passes >= passes,
            "exposure reset the accumulation"
        );
    }

    #[test]
    fn mis_switch_split_view_and_reset_through_the_ui() {
        let mut h = harness();
        run_until_passes(&mut h, 1);
        h.get_by_label("MIS").click();
        h.run_steps(3);
        h.get_by_label("equal").click();
        h.step();
        assert_eq!(h.state().settings.mis, MisMode::Equal);
        assert!(
            h.state().renderer.passes <= 1,
            "the MIS switch kept the old accumulation"
        );
        run_until_passes(&mut h, 1);
        h.get_by_label("reset").click();
        h.step();
        assert!(
            h.state().renderer.passes <= 1,
            "reset did not restart the accumulation"
        );
        h.get_by_label("A/B split view").click();
        h.step();
        h.step();
        assert!(
            h.state().renderer_b.is_some(),
            "split view did not start a second renderer"
        );
        run_until_passes(&mut h, 3);
        let a = &h.state().noise_a.points;
        assert!(a.len() >= 2, "the noise plot has no points: {a:?}");
        assert!(
            a.iter()
                .all(|p| p[0] > 0.0 && p[1].is_finite() && p[1] > 0.0),
            "{a:?}"
        );
    }

    /// A replaced renderer's display texture is unregistered from egui-wgpu
    /// (it holds the old renderer's texture alive): after a MIS switch, and
    /// when the split view is switched off.
    #[test]
    fn replaced_display_textures_are_freed() {
        let (mut h, rs) = harness_and_render_state();
        h.run_steps(2);
        let registered = |id: egui::TextureId| rs.renderer.read().texture(&id).is_some();
        let first = h.state().texture.expect("a display texture");
        assert!(registered(first));
        h.get_by_label("MIS").click();
        h.run_steps(3);
        h.get_by_label("equal").click();
        h.run_steps(2);
        let second = h.state().texture.expect("a display texture");
        assert_ne!(first, second, "the MIS switch kept the old renderer");
        assert!(registered(second));
        assert!(
            !registered(first),
            "the replaced renderer's texture is still registered"
        );
        h.get_by_label("A/B split view").click();
        h.run_steps(2);
        let b = h.state().texture_b.expect("the split view's texture");
        assert!(registered(b));
        h.get_by_label("A/B split view").click();
        h.run_steps(2);
        assert!(h.state().texture_b.is_none());
        assert!(
            !registered(b),
            "the split view's texture is still registered after closing it"
        );
    }

    /// Save image and scene through the buttons; the saved scene loads back
    /// with the tweak; dropping a broken file keeps the scene and says why;
    /// dropping the saved tweak opens it.
    #[test]
    fn save_and_drag_and_drop() {
        let dir = temp_dir("save");
        let mut h = harness();
        run_until_passes(&mut h, 1);
        let metal = h.state().scene.material_index("metal").unwrap();
        h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
            .set_value_accesskit(321.0);
        h.step();
        run_until_passes(&mut h, 2);
        let scene_path = dir.join("tweak.toml");
        let image_path = dir.join("shot.exr");
        h.state_mut().scene_path = scene_path.to_string_lossy().into_owned();
        h.state_mut().image_path = image_path.to_string_lossy().into_owned();
        h.step();
        h.get_by_label("save scene").scroll_to_me();
        h.step();
        h.get_by_label("save scene").click();
        h.step();
        h.get_by_label("save image").click();
        h.step();
        let saved = load_scene(scene_path.to_str().unwrap(), &LoadOptions::default()).unwrap();
        assert_eq!(
            alpha(&saved.materials[metal]),
            321.0,
            "{}",
            h.state().message
        );
        let (w, hh, px) = glint_core::image_io::read_exr(&image_path).unwrap();
        assert_eq!((w, hh), (h.state().width, h.state().height));
        assert!(px.iter().flatten().all(|c| c.is_finite()));
        assert!(
            px.iter().flatten().any(|&c| c > 0.0),
            "the saved image is black"
        );

        let broken = dir.join("broken.toml");
        std::fs::write(&broken, "camera = [").unwrap();
        h.input_mut().dropped_files.push(Arc::new(Dropped(broken)));
        h.step();
        let app = h.state();
        assert_eq!(app.scene_name, "mirrors");
        assert!(
            app.message.contains("malformed TOML")
                && app.message.contains("kept the current scene"),
            "{}",
            app.message
        );
        h.input_mut()
            .dropped_files
            .push(Arc::new(Dropped(scene_path.clone())));
        h.step();
        assert_eq!(h.state().scene_name, scene_path.to_string_lossy());
        assert_eq!(alpha(&h.state().scene.materials[metal]), 321.0);
        run_until_passes(&mut h, 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A device lost mid-session (destroyed here, as a driver reset would)
    /// stops GPU work, says so in the panel, keeps the scene and saves the
    /// materials to a recovery file; the UI keeps running.
    #[test]
    fn device_lost_is_reported_and_the_tweak_saved() {
        let dir = temp_dir("lost");
        let mut h = harness();
        run_until_passes(&mut h, 1);
        let metal = h.state().scene.material_index("metal").unwrap();
        h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
            .set_value_accesskit(77.0);
        h.step();
        h.state_mut().scene_path = dir.join("x.toml").to_string_lossy().into_owned();
        h.state().ctx.device.destroy();
        h.step();
        h.step();
        let app = h.state();
        assert!(app.lost);
        assert!(app.message.contains("was lost"), "{}", app.message);
        let rec = dir.join("glint-recovered.toml");
        let saved = load_scene(rec.to_str().unwrap(), &LoadOptions::default()).unwrap();
        assert_eq!(alpha(&saved.materials[metal]), 77.0);
        assert_eq!(alpha(&app.scene.materials[metal]), 77.0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The whole window after exactly two passes, paused. Masked: the
    /// status line and the noise plot (they show timings). The threshold is
    /// egui's default colour tolerance (0.6) with 64 pixels allowed over it:
    /// lavapipe renders the same image bit for bit on this machine, and the
    /// allowance covers a few path-traced pixels whose paths could branch
    /// differently if another CPU's llvmpipe code rounds differently; any
    /// layout, text or plot change moves thousands of pixels.
    #[test]
    fn window_snapshot() {
        let mut h = harness();
        run_until_passes(&mut h, 2);
        h.state_mut().paused = true;
        h.step();
        h.step();
        assert_eq!(h.state().renderer.passes, 2);
        // The status line's width follows its text: mask to the window edge.
        let status = h.get_by_label_contains("ms/pass").rect();
        h.mask(egui::Rect::from_min_max(
            status.min - egui::vec2(2.0, 2.0),
            egui::pos2(1200.0, status.max.y + 2.0),
        ));
        let noise = h.state().noise_plot_rect;
        h.mask(noise.expand(2.0));
        h.snapshot_options(
            "inspector",
            &SnapshotOptions::new().threshold(0.6).max_failed_pixels(64),
        );
    }
}
