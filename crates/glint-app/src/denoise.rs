//! The inspector's denoiser: Open Image Denoise over the main view's
//! accumulation and its features, on a thread of its own (a denoise of the
//! 360² render takes ~0.25 s on two cores here: never in a frame), its
//! result shown through the same display shader as the raw image, alone
//! or beside it (the raw | denoised split).

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};

use eframe::egui;
use glint_core::background::DisplayFrame;
use glint_core::denoise::{DenoiserInputs, Oidn};
use glint_core::film::{FeatureFilms, Film};
use glint_core::tonemap::Tonemap;
use glint_gpu::{GpuContext, UploadedDisplay};

/// A denoise asked for: the accumulation restarted `generation` times
/// before, at `passes` spp.
struct Job {
    generation: u64,
    passes: u32,
    inputs: DenoiserInputs,
}

/// What came back.
struct Done {
    generation: u64,
    passes: u32,
    image: Result<Vec<[f32; 3]>, String>,
    seconds: f64,
}

/// The denoiser's state in the inspector.
pub struct Denoiser {
    oidn: Arc<Oidn>,
    jobs: Sender<Job>,
    done: Receiver<Done>,
    /// A job is out: the next waits for it (the newest passes win).
    in_flight: bool,
    /// Counts restarts: a denoise of an older accumulation is dropped.
    generation: u64,
    display: UploadedDisplay,
    /// The latest denoised image for this accumulation, and its spp.
    frame: Option<DisplayFrame>,
    pub shown_passes: Option<u32>,
    pub last_seconds: f64,
    pub texture: Option<egui::TextureId>,
    /// The raw | denoised split (else the denoised image alone).
    pub split: bool,
    pub error: Option<String>,
    /// The spp whose denoise failed: not asked for again.
    failed_passes: Option<u32>,
    /// The thread is gone (it panicked): nothing more is asked of it.
    stopped: bool,
}

impl Denoiser {
    /// Loads the library (an error says how to get it) and starts the
    /// denoiser's thread, for images of `size`.
    pub fn new(ctx: &GpuContext, (width, height): (u32, u32)) -> Result<Self, String> {
        let oidn = Arc::new(Oidn::load().map_err(|e| e.to_string())?);
        let (jobs, jobs_rx) = channel::<Job>();
        let (done_tx, done) = channel::<Done>();
        let worker = Arc::clone(&oidn);
        std::thread::Builder::new()
            .name("glint denoiser".into())
            .spawn(move || {
                for job in jobs_rx {
                    let t0 = std::time::Instant::now();
                    let image = job.inputs.denoise(&worker).map_err(|e| e.to_string());
                    let reply = Done {
                        generation: job.generation,
                        passes: job.passes,
                        image,
                        seconds: t0.elapsed().as_secs_f64(),
                    };
                    if done_tx.send(reply).is_err() {
                        return;
                    }
                }
            })
            .map_err(|e| format!("the denoiser's thread could not start: {e}"))?;
        Ok(Self {
            oidn,
            jobs,
            done,
            in_flight: false,
            generation: 0,
            display: UploadedDisplay::new(ctx, width, height),
            frame: None,
            shown_passes: None,
            last_seconds: 0.0,
            texture: None,
            split: false,
            error: None,
            failed_passes: None,
            stopped: false,
        })
    }

    /// Whether a denoise is out.
    pub fn busy(&self) -> bool {
        self.in_flight
    }

    /// Where the library was loaded from.
    pub fn library(&self) -> String {
        self.oidn.path().display().to_string()
    }

    /// The accumulation restarted: what is shown is stale, and a denoise
    /// in flight will be dropped.
    pub fn restarted(&mut self) {
        self.generation += 1;
        self.frame = None;
        self.shown_passes = None;
        self.failed_passes = None;
        if !self.stopped {
            self.error = None;
        }
    }

    /// Asks for a denoise of `film` and its `features` when none is out
    /// and it has more passes than the one shown.
    pub fn offer(&mut self, film: &Film, features: &FeatureFilms) {
        let done = self.shown_passes.max(self.failed_passes);
        if self.in_flight || film.passes == 0 || done >= Some(film.passes) {
            return;
        }
        let job = Job {
            generation: self.generation,
            passes: film.passes,
            inputs: DenoiserInputs::new(film, features),
        };
        self.in_flight = self.jobs.send(job).is_ok();
    }

    /// Takes a finished denoise of the current accumulation.
    pub fn poll(&mut self) {
        loop {
            let done = match self.done.try_recv() {
                Ok(done) => done,
                Err(std::sync::mpsc::TryRecvError::Empty) => return,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    self.stopped = true;
                    self.in_flight = true;
                    self.error = Some("the denoiser's thread stopped: turn it off and on".into());
                    return;
                }
            };
            self.in_flight = false;
            if done.generation != self.generation {
                continue;
            }
            match done.image {
                Ok(image) => {
                    let (w, h) = (self.display_width(), self.display_height());
                    self.frame = Some(DisplayFrame {
                        width: w,
                        height: h,
                        passes: done.passes,
                        row_cursor: 0,
                        mean: image.iter().map(|c| [c[0], c[1], c[2], 1.0]).collect(),
                        preview: Vec::new(),
                        preview_stride: 1,
                        preview_rows: 0,
                    });
                    self.shown_passes = Some(done.passes);
                    self.last_seconds = done.seconds;
                    self.error = None;
                }
                Err(e) => {
                    self.failed_passes = Some(done.passes);
                    self.error = Some(e);
                }
            }
        }
    }

    fn display_width(&self) -> u32 {
        self.display.width()
    }

    fn display_height(&self) -> u32 {
        self.display.height()
    }

    /// Whether a denoised image of the current accumulation is there.
    pub fn ready(&self) -> bool {
        self.shown_passes.is_some()
    }

    /// Tonemaps the latest denoised image into its texture (uploading it
    /// when new) and registers it with egui-wgpu.
    pub fn register(&mut self, frame: &eframe::Frame, exposure: f32, tonemap: Tonemap) {
        let Some(rs) = frame.wgpu_render_state() else {
            return;
        };
        if !self.ready() {
            return;
        }
        let new = self.frame.take();
        let view = self
            .display
            .update(new.as_ref(), exposure, tonemap)
            .create_view(&Default::default());
        let mut renderer = rs.renderer.write();
        crate::view::show_in_egui(&mut renderer, &rs.device, &view, &mut self.texture);
    }

    /// The denoised texture's bytes (tests).
    #[cfg(test)]
    pub fn read_display(&self) -> Result<Vec<u8>, String> {
        self.display.read_display().map_err(|e| e.to_string())
    }

    /// Frees its texture from egui-wgpu (the denoiser is turned off).
    pub fn retire(&mut self, stale: &mut Vec<egui::TextureId>) {
        if let Some(t) = self.texture.take() {
            stale.push(t);
        }
    }
}
