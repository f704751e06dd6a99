//! glint-app: the material inspector. An eframe window whose wgpu device is
//! shared with glint-gpu: the accumulation is rendered and tonemapped on the
//! GPU and shown as a native egui texture (no CPU readback per frame). The
//! app holds no renderer logic: it edits materials and settings and calls
//! glint-gpu and glint-core.

//!
//! Its rooms: [`document`] (the scene, its paths, saving and recovery; no
//! egui), [`view`] (one renderer under one MIS mode, its texture and noise
//! trace; the A/B split is two views), [`panel`] (the widgets, built from
//! the model's parameter list), [`viewport`] (the image, picking, the
//! divider), [`telemetry`] (frame budget, latencies, the status line) and
//! [`script`] (`--frames`, `--sweep-alpha`, `--screenshot`). The
//! [`Inspector`] here ties them together frame by frame.

mod denoise;
mod document;
mod panel;
mod plots;
mod script;
mod telemetry;
#[cfg(test)]
mod tests;
mod view;
mod viewport;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use eframe::egui;
use glint_core::brdf::{Material, ParamValue};
use glint_core::camera::Orbit;
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::mis::MisMode;
use glint_core::scene::{Scene, SceneChange};
use glint_core::texture::MaterialTextures;
use glint_gpu::GpuContext;

use document::Document;
use script::Script;
use telemetry::{INTERACTION_HOLD, Telemetry};
pub use view::Backend;
use view::View;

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
    /// The BRDF of glTF files' materials (this scene's and those opened
    /// later): glTF's own GGX, or the chapter's model (`--gltf-brdf`).
    pub gltf_brdf: glint_core::io::GltfBrdf,
    /// The GGX energy compensation (`--ggx-compensation`).
    pub ggx_compensation: bool,
    /// Which renderer traces (`--backend`).
    pub backend: Backend,
    /// Start with the denoiser on (`--denoise`), and its raw | denoised
    /// split (`--denoise-split`).
    pub denoise: bool,
    pub denoise_split: bool,
}

/// Rows of the inspector's render; the width follows the camera's aspect.
const RENDER_HEIGHT: u32 = 360;

/// The exposure slider's range, in stops.
const EXPOSURE_STOPS: std::ops::RangeInclusive<f32> = -8.0..=8.0;

/// Opens the inspector window. Errors are one line and say how to go on.
pub fn run(opts: ViewerOptions) -> Result<(), String> {
    if cfg!(target_os = "linux")
        && std::env::var_os("DISPLAY").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        return Err("no display (neither DISPLAY nor WAYLAND_DISPLAY is set): the viewer needs a desktop; use `glint render` for headless renders".into());
    }
    let scene = Document::load(&opts.scene, opts.gltf_brdf)
        .map_err(|e| format!("cannot load scene '{}': {e}", opts.scene))?;
    if opts.denoise || opts.denoise_split {
        // Asked for on the command line: a missing library stops here.
        glint_core::denoise::Oidn::load().map_err(|e| e.to_string())?;
    }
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

/// The inspector's state: the document, the GPU views and the settings.
pub struct Inspector {
    doc: Document,
    ctx: GpuContext,
    /// The renderer the views trace with ([`Backend::Cpu`] or
    /// [`Backend::Gpu`]: resolved from the adapter).
    backend: Backend,
    /// The trace settings; `settings.mis` is the main view's MIS mode.
    settings: TraceSettings,
    /// The BRDF of glTF files' materials, for the files opened later.
    gltf_brdf: glint_core::io::GltfBrdf,
    /// The main view, and the split view's second one (another MIS mode).
    a: View,
    b: Option<View>,
    /// The split view's MIS mode (kept while the split is off).
    mis_b: MisMode,
    /// The divider, as a fraction of the width.
    split: f32,
    exposure: f32,
    /// The display's tone mapper (and a saved PNG's).
    tonemap: glint_core::tonemap::Tonemap,
    paused: bool,
    /// The render size (width, height).
    size: (u32, u32),
    theta_in_deg: f32,
    albedo: plots::AlbedoCurve,
    /// Display textures of replaced views, freed from egui-wgpu at the next
    /// frame (each holds its renderer's display texture alive).
    stale_textures: Vec<egui::TextureId>,
    message: String,
    /// What the last click on the image hit (`Document::pick`).
    picked: String,
    /// When the accumulation last restarted (the noise plot's zero).
    restarted: Instant,
    /// When the edit being applied began: its latencies count from there,
    /// the renderers' share of applying it included (the CPU backend
    /// waits for the chunk in flight).
    edit_began: Option<Instant>,
    telemetry: Telemetry,
    script: Script,
    /// The device is gone: no more GPU work; the scene is kept and saved.
    lost: bool,
    /// Open Image Denoise over the main view, when turned on (the views
    /// then keep the denoiser's features).
    denoiser: Option<denoise::Denoiser>,
    /// Where the noise plot was drawn (masked in the snapshot test).
    noise_plot_rect: egui::Rect,
    /// The camera controls' state (the scene's camera is its `camera()`).
    orbit: Orbit,
    /// Whether the window was fitted to its monitor yet.
    fitted: bool,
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
        let size = render_size(&scene);
        let (scene_camera, scene_centre) = (scene.camera(), centre(&scene));
        let settings = TraceSettings {
            ggx_compensation: opts.ggx_compensation,
            ..TraceSettings::default()
        };
        let backend = opts.backend.resolve(&ctx);
        let opts_denoise = (opts.denoise, opts.denoise_split);
        let a = View::new(
            backend,
            &ctx,
            &scene,
            (&settings, settings.mis),
            size,
            false,
        )?;
        let mut app = Self {
            doc: Document::new(scene, scene_name),
            ctx,
            backend,
            settings,
            gltf_brdf: opts.gltf_brdf,
            a,
            b: None,
            mis_b: MisMode::Equal,
            split: 0.5,
            exposure: 0.0,
            tonemap: glint_core::tonemap::Tonemap::Clamp,
            paused: false,
            size,
            theta_in_deg: 45.0,
            albedo: plots::AlbedoCurve::default(),
            stale_textures: Vec::new(),
            message: String::new(),
            picked: String::new(),
            restarted: Instant::now(),
            edit_began: None,
            telemetry: Telemetry::default(),
            script: Script::new(opts),
            lost: false,
            denoiser: None,
            noise_plot_rect: egui::Rect::NOTHING,
            orbit: Orbit::around(&scene_camera, scene_centre),
            fitted: false,
        };
        app.restarted();
        if opts_denoise.0 || opts_denoise.1 {
            app.set_denoise(true);
            if let Some(d) = &mut app.denoiser {
                d.split = opts_denoise.1;
            }
        }
        Ok(app)
    }

    /// Passes accumulated since the last reset.
    pub fn passes(&self) -> u32 {
        self.a.tracer.passes()
    }

    /// The accumulation starts again (edit, MIS switch, reset, new scene).
    fn restarted(&mut self) {
        let now = self.edit_began.take().unwrap_or_else(Instant::now);
        self.restarted = now;
        self.a.noise.restart();
        if let Some(b) = &mut self.b {
            b.noise.restart();
        }
        if let Some(d) = &mut self.denoiser {
            d.restarted();
        }
        self.telemetry.restarted(now);
    }

    /// A view of the current scene and settings under `mis`, keeping the
    /// denoiser's features when it is the `main` view and the denoiser is
    /// on. A failure is shown in the panel and gives no view.
    fn view_for(&mut self, mis: MisMode, main: bool) -> Option<View> {
        let features = main && self.denoiser.is_some();
        match View::new(
            self.backend,
            &self.ctx,
            &self.doc.scene,
            (&self.settings, mis),
            self.size,
            features,
        ) {
            Ok(v) => Some(v),
            Err(e) => {
                self.message = e;
                None
            }
        }
    }

    /// New views for the current scene and settings.
    fn rebuild(&mut self) {
        match self.view_for(self.settings.mis, true) {
            Some(v) => self.install(v),
            None => self.restarted(),
        }
    }

    /// Makes `v` the main view (and rebuilds the split view's).
    fn install(&mut self, v: View) {
        self.a.retire_texture(&mut self.stale_textures);
        self.a = v;
        if let Some(mut b) = self.b.take() {
            b.retire_texture(&mut self.stale_textures);
            self.b = self.view_for(self.mis_b, false);
        }
        self.restarted();
    }

    /// Turns the split view on (a new second view under `mis_b`, and the
    /// main view restarted with it) or off.
    fn set_view_b(&mut self, on: bool) {
        if let Some(mut b) = self.b.take() {
            b.retire_texture(&mut self.stale_textures);
        }
        if on {
            self.b = self.view_for(self.mis_b, false);
            self.a.tracer.reset();
            self.restarted();
        }
    }

    /// Turns the denoiser on (loading Open Image Denoise: a missing library
    /// says how to get it, and the toggle stays off) or off; the views are
    /// made again, keeping the features or not.
    pub(crate) fn set_denoise(&mut self, on: bool) {
        if on == self.denoiser.is_some() {
            return;
        }
        if on {
            match denoise::Denoiser::new(&self.ctx, self.size) {
                Ok(d) => {
                    self.message = format!("denoising with {}", d.library());
                    self.denoiser = Some(d);
                }
                Err(e) => {
                    self.message = e;
                    return;
                }
            }
        } else if let Some(mut d) = self.denoiser.take() {
            d.retire(&mut self.stale_textures);
        }
        self.rebuild();
    }

    fn set_material(&mut self, m: Material) {
        self.edit(|doc| doc.set_material(m));
    }

    /// The selected textured material's factors (and emission) from the
    /// panel; `factors_only` turns its textures off or on again.
    pub(crate) fn set_factors(&mut self, mt: MaterialTextures, emission: Vec3) {
        self.edit(|doc| doc.set_factors(mt, emission));
    }

    pub(crate) fn set_factors_only(&mut self, on: bool) {
        self.edit(|doc| doc.set_factors_only(on));
    }

    /// Applies an edit of the document (the selected material, the
    /// environment) and, when it is taken, hands what changed to the
    /// views; a refused one says why.
    fn edit(&mut self, edit: impl FnOnce(&mut Document) -> Result<SceneChange, String>) {
        self.edit_began = Some(Instant::now());
        match edit(&mut self.doc) {
            Ok(change) => self.scene_changed(&change),
            Err(e) => self.message = e,
        }
        self.edit_began = None;
    }

    /// Hands what an edit changed to both views (`Tracer::apply`);
    /// they are rebuilt when emitters appeared or went.
    fn scene_changed(&mut self, change: &SceneChange) {
        if *change == SceneChange::NONE {
            return;
        }
        let scene = &self.doc.scene;
        let applied = std::iter::once(&mut self.a.tracer)
            .chain(self.b.as_mut().map(|b| &mut b.tracer))
            .all(|r| r.apply(scene, change));
        if !applied {
            self.rebuild();
            return;
        }
        self.restarted();
    }

    /// Moves the camera of the scene and of both views; the accumulation
    /// restarts and the preview shows, as after a material edit.
    fn set_camera(&mut self, orbit: Orbit) {
        let Some(camera) = orbit.camera() else {
            return;
        };
        self.edit_began = Some(Instant::now());
        self.orbit = orbit;
        self.doc.scene.set_camera(camera);
        self.a.tracer.set_camera(&camera);
        if let Some(b) = &mut self.b {
            b.tracer.set_camera(&camera);
        }
        self.restarted();
    }

    /// Frames the scene's bounds as a file without a camera is framed.
    pub(crate) fn frame_scene(&mut self) {
        let scene = &self.doc.scene;
        let framed = scene
            .bounding_sphere()
            .and_then(|(c, r)| glint_core::builder::framing_camera(c, r).map(|cam| (cam, c)));
        if let Some((mut cam, c)) = framed {
            cam.aspect = self.doc.scene.camera().aspect;
            self.set_camera(Orbit::around(&cam, c));
        }
    }

    /// Sets the environment's radiance (a map's tint) in the scene and both
    /// views; a refused edit says why.
    pub(crate) fn set_environment_radiance(&mut self, radiance: Vec3) {
        self.edit(|doc| {
            doc.scene
                .set_environment_radiance(radiance)
                .map_err(|e| e.to_string())
        });
    }

    /// Turns the environment map of the scene and of both views.
    pub(crate) fn set_environment_rotation(&mut self, deg: f32) {
        let Some(rotation) = self.doc.scene.set_environment_rotation(deg) else {
            return;
        };
        self.edit_began = Some(Instant::now());
        self.a.tracer.set_environment_rotation(deg, rotation);
        if let Some(b) = &mut self.b {
            b.tracer.set_environment_rotation(deg, rotation);
        }
        self.restarted();
    }

    fn reset(&mut self) {
        self.a.tracer.reset();
        if let Some(b) = &mut self.b {
            b.tracer.reset();
        }
        self.restarted();
    }

    /// Opens another scene; one that fails to load leaves the current one.
    fn open(&mut self, path: &Path) {
        let spec = path.to_string_lossy().into_owned();
        let opened = Document::load(&spec, self.gltf_brdf).and_then(|scene| {
            let size = render_size(&scene);
            let mis = self.settings.mis;
            let features = self.denoiser.is_some();
            let settings = (&self.settings, mis);
            View::new(self.backend, &self.ctx, &scene, settings, size, features)
                .map(|v| (scene, v, size))
        });
        match opened {
            Ok((scene, v, size)) => {
                self.message = format!("opened {spec}");
                for warning in scene.warnings() {
                    self.message.push_str(&format!("\nwarning: {warning}"));
                }
                self.orbit = Orbit::around(&scene.camera(), centre(&scene));
                self.doc.replace(scene, spec);
                if self.size != size
                    && let Some(mut d) = self.denoiser.take()
                {
                    // The denoiser's display is sized to the render.
                    d.retire(&mut self.stale_textures);
                    match denoise::Denoiser::new(&self.ctx, size) {
                        Ok(d) => self.denoiser = Some(d),
                        Err(e) => self.message.push_str(&format!("\n{e}")),
                    }
                }
                self.size = size;
                self.install(v);
            }
            Err(e) => self.message = format!("cannot open {spec}: {e} (kept the current scene)"),
        }
    }

    /// Sets the exposure from the accumulation, as `glint render --exposure
    /// auto` does (`glint_core::image_io::auto_exposure`), within the
    /// slider's range. The pass in progress is finished first, so every
    /// pixel has the same sample count.
    pub(crate) fn auto_exposure(&mut self) {
        let film = match self.whole_passes() {
            Ok(film) => film,
            Err(e) => {
                self.message = format!("cannot read the image back: {e}");
                return;
            }
        };
        self.message = match glint_core::image_io::auto_exposure(&film.mean()) {
            Some(a) => {
                let (lo, hi) = (*EXPOSURE_STOPS.start(), *EXPOSURE_STOPS.end());
                self.exposure = a.stops.clamp(lo, hi);
                if self.exposure == a.stops {
                    format!("exposure auto: {a}")
                } else {
                    format!(
                        "exposure auto: {a}; the slider stops at {:+}",
                        self.exposure
                    )
                }
            }
            None => "exposure auto: no pixel has light yet".into(),
        };
    }

    /// The accumulation with the pass in progress finished first, so that
    /// every pixel has the same sample count.
    fn whole_passes(&mut self) -> Result<glint_core::film::Film, String> {
        let r = &mut self.a.tracer;
        r.complete_pass().and_then(|()| r.readback())
    }

    fn save_image(&mut self) {
        let path = PathBuf::from(&self.doc.image_path);
        let result = self.whole_passes().and_then(|film| {
            glint_core::image_io::save_image_tonemapped(
                &path,
                film.width,
                film.height,
                &film.mean(),
                self.exposure,
                self.tonemap,
            )
            .map_err(|e| e.to_string())
        });
        self.message = match result {
            Ok(()) => format!(
                "saved {} ({} spp, MIS {})",
                path.display(),
                self.a.tracer.passes(),
                self.settings.mis.name()
            ),
            Err(e) => format!("cannot save the image: {e}"),
        };
    }

    /// Reports a lost device once and saves the tweaks next to the scene
    /// path, so the work survives even if the window cannot go on.
    fn on_device_lost(&mut self, e: String) {
        self.lost = true;
        let recovery = self.doc.recovery_path();
        let saved = match self.doc.save_tweaks(&recovery) {
            Ok(()) => format!("your materials are saved in {}", recovery.display()),
            Err(s) => format!("saving your materials failed too: {s}"),
        };
        self.message = format!("{e}; {saved}");
        eprintln!("error: {}", self.message);
    }

    /// One frame's work: the GPU's passes within the frame budget (the
    /// CPU's run on their own thread), the noise probes and the display
    /// textures.
    fn render_frame(&mut self, frame: &eframe::Frame, budget: std::time::Duration) {
        if let Err(e) = self.ctx.check_lost() {
            self.on_device_lost(e.to_string());
            return;
        }
        let running = !self.paused;
        let t0 = Instant::now();
        let completed = match self.a.tracer.advance(budget, running) {
            Ok(done) => done,
            Err(e) => {
                self.message = e;
                false
            }
        };
        if completed {
            self.telemetry.pass_done(self.a.tracer.last_pass_time());
        }
        self.offer_denoise(completed);
        if let Some(b) = &mut self.b
            && let Err(e) = b
                .tracer
                .advance(budget.saturating_sub(t0.elapsed()), running)
        {
            self.message = e;
        }
        if running {
            let t = self.restarted.elapsed().as_secs_f64();
            if let Some(d) = self.a.noise.probe(&self.a.tracer, t) {
                self.telemetry.dropped = d;
            }
            if let Some(b) = &mut self.b {
                b.noise.probe(&b.tracer, t);
            }
            let r = &self.a.tracer;
            self.telemetry
                .rows_drawn(r.preview_done() || r.passes() > 0);
        }
        if let Err(e) = self.ctx.check_lost() {
            self.on_device_lost(e.to_string());
            return;
        }
        self.a
            .register(frame, self.exposure, self.tonemap, &mut self.stale_textures);
        if let Some(b) = &mut self.b {
            b.register(frame, self.exposure, self.tonemap, &mut self.stale_textures);
        }
        if let Some(d) = &mut self.denoiser {
            d.poll();
            d.register(frame, self.exposure, self.tonemap);
        }
    }

    /// Hands the main view's accumulation to the denoiser when it has
    /// passes the shown image lacks and none is being denoised: between
    /// passes (`completed`: the GPU's pass just ended; the CPU's film
    /// always holds whole passes).
    fn offer_denoise(&mut self, completed: bool) {
        let Some(d) = &mut self.denoiser else {
            return;
        };
        let passes = self.a.tracer.passes();
        let wanted = !d.busy() && passes > 0 && d.shown_passes < Some(passes);
        if !wanted || !(completed || self.a.tracer.holds_whole_passes()) {
            return;
        }
        match self.a.tracer.film_and_features() {
            Ok((film, Some(features))) => d.offer(&film, &features),
            Ok((_, None)) => {}
            Err(e) => self.message = e,
        }
    }

    /// The textures the image shows: the main view's (and the split
    /// view's); with the denoiser, its image alone, or the raw and the
    /// denoised side by side.
    fn shown_textures(&self) -> (Option<egui::TextureId>, Option<egui::TextureId>) {
        if self.lost {
            return (None, None);
        }
        match &self.denoiser {
            Some(d) if d.ready() && d.texture.is_some() => match d.split {
                true => (self.a.texture, d.texture),
                false => (d.texture, None),
            },
            _ => (self.a.texture, self.b.as_ref().and_then(|b| b.texture)),
        }
    }

    /// `--sweep-alpha`: the edit a slider drag makes, once a frame.
    fn sweep(&mut self) {
        if let Some(alpha) = self.script.sweep_alpha() {
            let mut m = self.doc.material();
            if m.model.set("alpha", ParamValue::Scalar(alpha)) {
                self.set_material(m);
            }
        }
    }

    fn image(&mut self, ui: &mut egui::Ui) {
        let aspect = self.size.0 as f32 / self.size.1 as f32;
        let (a, b) = self.shown_textures();
        let input = viewport::show(ui, a, b, self.split, aspect);
        if let Some((u, v)) = input.clicked {
            let scene = &self.doc.scene;
            let ray = scene.camera().ray(u, v, aspect);
            if let Some(hit) = scene.intersect_camera_ray(&ray) {
                self.doc.selected = scene.surface(&ray, &hit).material as usize;
                self.picked = self.doc.pick(&ray, &hit);
            }
        }
        if input.moves_camera() && !self.lost {
            let mut orbit = self.orbit;
            // A drag across the image's height turns the camera by 180°.
            let turn = std::f32::consts::PI;
            orbit.rotate(-input.orbit.x * turn, input.orbit.y * turn);
            orbit.pan(-input.pan.x, input.pan.y);
            orbit.zoom(0.9f32.powf(input.zoom));
            self.set_camera(orbit);
        }
        if ui.input(|i| i.key_pressed(egui::Key::F)) && !self.lost {
            self.frame_scene();
        }
    }

    /// Shrinks the window to fit the monitor it opened on (once its size
    /// is known): 1200×760 does not fit a 1280×800 screen with its bars.
    fn fit_to_monitor(&mut self, ctx: &egui::Context) {
        if self.fitted {
            return;
        }
        let (monitor, inner) = ctx.input(|i| (i.viewport().monitor_size, i.viewport().inner_rect));
        let (Some(monitor), Some(inner)) = (monitor, inner) else {
            return;
        };
        self.fitted = true;
        let fit = window_size_for(monitor);
        if inner.width() > fit.x || inner.height() > fit.y {
            ctx.send_viewport_cmd(egui::ViewportCommand::InnerSize(fit.min(inner.size())));
        }
    }
}

/// The window size for a monitor of `monitor` points: 1200×760 where it
/// fits, else 90% of the width and 85% of the height (room for the title
/// bar and a task bar).
pub fn window_size_for(monitor: egui::Vec2) -> egui::Vec2 {
    egui::vec2(1200.0, 760.0).min(egui::vec2(monitor.x * 0.9, monitor.y * 0.85))
}

/// The centre of the scene's bounds (the origin for a scene without any).
fn centre(scene: &Scene) -> glint_core::glam::Vec3 {
    scene
        .bounding_sphere()
        .map_or(glint_core::glam::Vec3::ZERO, |(c, _)| c)
}

/// The inspector's render size: [`RENDER_HEIGHT`] rows at the camera's aspect.
fn render_size(scene: &Scene) -> (u32, u32) {
    let aspect = scene.camera().aspect;
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect.clamp(0.1, 10.0)
    } else {
        1.0
    };
    let width = ((RENDER_HEIGHT as f32 * aspect).round() as u32).max(1);
    (width, RENDER_HEIGHT)
}

impl eframe::App for Inspector {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.telemetry.frame_begins();
        self.fit_to_monitor(&ctx);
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
        let interacting =
            ctx.input(|i| i.pointer.any_down()) || self.restarted.elapsed() < INTERACTION_HOLD;
        let budget = self.telemetry.budget(now, interacting);
        if !self.lost {
            self.render_frame(frame, budget);
        }
        self.telemetry.gpu_done(now);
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
        self.script.frames += 1;
        self.script
            .finish(&ctx, self.a.tracer.passes(), &self.telemetry);
        match (&self.a.tracer, interacting) {
            (view::Tracer::Cpu { .. }, false) => ctx.request_repaint_after(view::CPU_REFRESH),
            _ => ctx.request_repaint(),
        }
    }
}
