//! The CPU reference traced in the background: the inspector's CPU
//! backend. A worker thread adds passes (one sample per pixel each, the
//! rows of a chunk in parallel on rayon's pool) to its own copy of the
//! scene, while the thread that owns the [`BackgroundRenderer`] (the UI)
//! edits, resets and reads the accumulation without waiting for a pass.
//!
//! The samples are [`crate::integrator::trace_pixel`]'s with the pass
//! indices [`crate::progressive::CpuRenderer`] gives them, added in the
//! same order, so the film after `n` passes is the one `glint render
//! --backend cpu --spp n` makes. After a reset, the preview comes first,
//! as on the GPU: one sample per [`PREVIEW_STRIDE`]² block at its centre
//! pixel, from the pass index [`PREVIEW_PASS`] no pass uses, shown until
//! the first pass reaches its rows and never accumulated.

use std::sync::{Arc, Condvar, Mutex, MutexGuard, OnceLock, PoisonError, RwLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use glam::Vec3;
use rayon::prelude::*;

use crate::camera::Camera;
use crate::film::{FeatureFilms, Film, finite_sample};
use crate::integrator::{Features, TraceSettings, trace_pixel, trace_pixel_with_features};
use crate::scene::{Scene, SceneChange};

/// Block size of the preview (glint-gpu's `PREVIEW_STRIDE`, the same).
pub const PREVIEW_STRIDE: u32 = 8;

/// The pass index of the preview's samples (`integrator.wgsl`'s
/// `PREVIEW_PASS`, the same): a stream no pass reaches.
pub const PREVIEW_PASS: u32 = u32::MAX;

/// How long a chunk of rows should take. An edit waits for the chunk in
/// flight (the worker holds the scene while it traces), and a reset
/// throws it away, so this bounds the edit's latency; shorter chunks cost
/// more synchronisation.
pub const CHUNK_BUDGET: Duration = Duration::from_millis(15);

/// What the display shows, in the terms of the display shader's
/// `DisplayParams` (glint-gpu): per pixel the linear radiance the display
/// tonemaps (the mean over the samples each row has), and the preview.
#[derive(Clone, Debug, Default)]
pub struct DisplayFrame {
    pub width: u32,
    pub height: u32,
    /// Whole passes in the film.
    pub passes: u32,
    /// Rows the pass in progress has reached.
    pub row_cursor: u32,
    /// Per pixel, row 0 at the top: the mean of its samples; during the
    /// first pass, rows it has not reached hold 0.
    pub mean: Vec<[f32; 4]>,
    /// The preview's blocks (row by row, `ceil(width / stride)` a row),
    /// empty when it is off.
    pub preview: Vec<[f32; 4]>,
    /// The preview's block size (1: no preview).
    pub preview_stride: u32,
    /// Rows of blocks the preview has traced.
    pub preview_rows: u32,
}

/// The passes' state, shared by the worker and the owner.
struct State {
    settings: TraceSettings,
    film: Film,
    /// The denoiser's features, where they are kept, and the pass in
    /// progress's.
    features: Option<FeatureFilms>,
    pass_features: Vec<Features>,
    /// The pass in progress: its samples for the rows before `cursor`.
    pass: Vec<Vec3>,
    pass_dropped: u64,
    cursor: u32,
    preview_on: bool,
    preview: Vec<Vec3>,
    preview_rows: u32,
    /// Counts resets: a chunk traced before the latest is thrown away.
    generation: u64,
    /// Counts what changed the display (chunks, resets).
    version: u64,
    rows_per_chunk: u32,
    /// When the last pass ended (or the accumulation restarted), and how
    /// long the last whole pass took, as the worker measured it.
    pass_began: Instant,
    last_pass: Option<Duration>,
    running: bool,
    /// The owner waits for a whole pass ([`BackgroundRenderer::complete_pass`]),
    /// paused or not.
    pass_wanted: bool,
    quit: bool,
}

impl State {
    fn preview_pending(&self) -> bool {
        self.preview_on && self.film.passes == 0 && self.preview_rows < self.preview_block_rows()
    }

    fn preview_block_rows(&self) -> u32 {
        self.film.height.div_ceil(PREVIEW_STRIDE)
    }

    fn preview_cols(&self) -> u32 {
        self.film.width.div_ceil(PREVIEW_STRIDE)
    }

    fn has_work(&self) -> bool {
        self.running || (self.pass_wanted && self.film.passes == 0)
    }
}

/// The niceness of the worker's threads (Linux's 0 to 19 scale, 0 the
/// default): a frame of the inspector (egui, drawn on lavapipe where the
/// adapter is a software one, on the same cores) takes the cores it needs
/// first, and the passes get the rest.
pub const WORKER_NICENESS: i32 = 10;

/// Lowers the calling thread's priority to [`WORKER_NICENESS`] (on Linux
/// the niceness is per thread; elsewhere nothing).
fn yield_to_the_ui() {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority only reads its arguments; who = 0 is the calling
    // thread, and a refusal leaves the priority as it was.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, WORKER_NICENESS);
    }
}

/// The threads that trace the chunks' rows, one per core, at
/// [`WORKER_NICENESS`]: shared by every background renderer (the split
/// view's two share the cores rather than ask for twice as many), made
/// once and kept.
fn row_pool() -> &'static rayon::ThreadPool {
    static POOL: OnceLock<rayon::ThreadPool> = OnceLock::new();
    POOL.get_or_init(|| {
        rayon::ThreadPoolBuilder::new()
            .thread_name(|i| format!("glint cpu rows {i}"))
            .start_handler(|_| yield_to_the_ui())
            .build()
            .expect("the CPU backend's threads could not start")
    })
}

struct Shared {
    /// The worker's copy of the scene, read for the length of a chunk.
    scene: RwLock<Scene>,
    state: Mutex<State>,
    /// Signalled when work appears (for the worker) and when a chunk is
    /// stored (for an owner waiting on a pass).
    changed: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// One chunk of work: rows of the preview's blocks or of a pass.
#[derive(Clone, Copy)]
enum Chunk {
    Preview { rows: (u32, u32) },
    Pass { pass: u32, rows: (u32, u32) },
}

/// The CPU reference adding passes on a worker thread; see the module
/// documentation. Dropping it stops the worker.
pub struct BackgroundRenderer {
    shared: Arc<Shared>,
    worker: Option<JoinHandle<()>>,
    pub width: u32,
    pub height: u32,
    /// Passes seen by [`Self::advance`].
    seen_passes: u32,
    /// The version [`Self::display_frame`] last returned.
    shown_version: Option<u64>,
}

impl BackgroundRenderer {
    /// A renderer of its own copy of `scene` at `width × height`, tracing
    /// from now on (the preview first when `preview`).
    pub fn new(
        scene: Scene,
        settings: &TraceSettings,
        width: u32,
        height: u32,
        preview: bool,
    ) -> Self {
        Self::build(scene, settings, (width, height), preview, false)
    }

    /// [`BackgroundRenderer::new`] that also accumulates the denoiser's
    /// features ([`Self::film_and_features`]); the radiance is the same.
    pub fn with_features(
        scene: Scene,
        settings: &TraceSettings,
        width: u32,
        height: u32,
        preview: bool,
    ) -> Self {
        Self::build(scene, settings, (width, height), preview, true)
    }

    fn build(
        scene: Scene,
        settings: &TraceSettings,
        (width, height): (u32, u32),
        preview: bool,
        features: bool,
    ) -> Self {
        let n = (width as usize) * (height as usize);
        let state = State {
            settings: *settings,
            film: Film::new(width, height),
            features: features.then(|| FeatureFilms::new(width, height)),
            pass_features: if features {
                vec![Features::default(); n]
            } else {
                Vec::new()
            },
            pass: vec![Vec3::ZERO; n],
            pass_dropped: 0,
            cursor: 0,
            preview_on: preview,
            preview: vec![
                Vec3::ZERO;
                (width.div_ceil(PREVIEW_STRIDE) * height.div_ceil(PREVIEW_STRIDE))
                    as usize
            ],
            preview_rows: 0,
            generation: 0,
            version: 0,
            rows_per_chunk: 1,
            pass_began: Instant::now(),
            last_pass: None,
            running: true,
            pass_wanted: false,
            quit: false,
        };
        let shared = Arc::new(Shared {
            scene: RwLock::new(scene),
            state: Mutex::new(state),
            changed: Condvar::new(),
        });
        let worker = {
            let shared = Arc::clone(&shared);
            std::thread::Builder::new()
                .name("glint cpu passes".into())
                .spawn(move || {
                    yield_to_the_ui();
                    work(&shared)
                })
                .expect("the CPU backend's worker thread could not start")
        };
        Self {
            shared,
            worker: Some(worker),
            width,
            height,
            seen_passes: 0,
            shown_version: None,
        }
    }

    /// Whole passes in the accumulation.
    pub fn passes(&self) -> u32 {
        self.shared.lock().film.passes
    }

    /// Rows the pass in progress has reached.
    pub fn row_cursor(&self) -> u32 {
        self.shared.lock().cursor
    }

    /// How long the last whole pass took, measured by the worker (not at
    /// the owner's frames, which may see several passes at once).
    pub fn last_pass_time(&self) -> Option<Duration> {
        self.shared.lock().last_pass
    }

    /// Whether a pass was completed since the last call.
    pub fn advance(&mut self) -> bool {
        let passes = self.passes();
        let done = passes > self.seen_passes;
        self.seen_passes = passes;
        done
    }

    /// Whether the preview of the current accumulation covers the image.
    pub fn preview_done(&self) -> bool {
        let s = self.shared.lock();
        s.preview_on && s.preview_rows >= s.preview_block_rows()
    }

    /// Waits, at most `timeout`, for a pending preview (after a reset):
    /// the frame that follows an edit can show it, as the GPU's does (it
    /// traces its preview within the frame). True when it is done, or
    /// none is pending.
    pub fn wait_for_preview(&self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        let mut s = self.shared.lock();
        while s.running && s.preview_pending() {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return false;
            }
            s = self
                .shared
                .changed
                .wait_timeout(s, left)
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        }
        true
    }

    /// Pauses or resumes the worker (a pass in progress stays).
    pub fn set_running(&mut self, running: bool) {
        let mut s = self.shared.lock();
        s.running = running;
        drop(s);
        self.shared.changed.notify_all();
    }

    /// Clears the accumulation; the next pass is pass 0 again, after the
    /// preview. The chunk in flight is thrown away.
    pub fn reset(&mut self) {
        let mut s = self.shared.lock();
        reset(&mut s);
        drop(s);
        self.seen_passes = 0;
        self.shared.changed.notify_all();
    }

    /// Applies an edit of `scene` (the document this renderer's copy was
    /// made from) that `scene` reported as `change` ([`Scene::follow`]),
    /// and resets. False, changing nothing, when emitters appeared or
    /// went: a new renderer is needed.
    pub fn apply(&mut self, scene: &Scene, change: &SceneChange) -> bool {
        if *change == SceneChange::NONE {
            return true;
        }
        let followed = self.edit(|mine| mine.follow(scene, change));
        if followed {
            self.reset();
        }
        followed
    }

    /// Moves the camera and resets.
    pub fn set_camera(&mut self, camera: Camera) {
        self.edit(|mine| mine.set_camera(camera));
        self.reset();
    }

    /// Turns the environment map by `deg` degrees and resets.
    pub fn set_environment_rotation(&mut self, deg: f32) {
        self.edit(|mine| mine.set_environment_rotation(deg));
        self.reset();
    }

    /// Edits the worker's copy of the scene, waiting for the chunk in
    /// flight (at most about [`CHUNK_BUDGET`]).
    fn edit<T>(&mut self, f: impl FnOnce(&mut Scene) -> T) -> T {
        let mut scene = self
            .shared
            .scene
            .write()
            .unwrap_or_else(PoisonError::into_inner);
        f(&mut scene)
    }

    /// Waits until the accumulation holds a whole pass (paused or not):
    /// [`Self::film`] then has the same sample count in every pixel, as
    /// it always has.
    pub fn complete_pass(&mut self) -> Result<(), String> {
        let mut s = self.shared.lock();
        s.pass_wanted = true;
        self.shared.changed.notify_all();
        while s.film.passes == 0 {
            if self.worker.as_ref().is_none_or(JoinHandle::is_finished) {
                return Err("the CPU backend's worker has stopped (see the error printed above): reopen the scene".into());
            }
            s = self
                .shared
                .changed
                .wait_timeout(s, Duration::from_millis(100))
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        }
        s.pass_wanted = false;
        Ok(())
    }

    /// The accumulation: whole passes only (the pass in progress is
    /// added when it is whole).
    pub fn film(&self) -> Film {
        self.shared.lock().film.clone()
    }

    /// The accumulation and its features (where kept), of the same passes.
    pub fn film_and_features(&self) -> (Film, Option<FeatureFilms>) {
        let s = self.shared.lock();
        (s.film.clone(), s.features.clone())
    }

    /// What the display shows now, when it changed since the last call
    /// (else `None`): whole passes' means, the rows of the pass in progress
    /// with one sample more, and the preview during the first pass.
    pub fn display_frame(&mut self) -> Option<DisplayFrame> {
        let s = self.shared.lock();
        if self.shown_version == Some(s.version) {
            return None;
        }
        self.shown_version = Some(s.version);
        let (w, passes) = (s.film.width as usize, s.film.passes);
        let in_pass = s.cursor as usize * w;
        let mean = s
            .film
            .sum
            .par_iter()
            .zip(&s.pass)
            .enumerate()
            .map(|(i, (sum, p))| {
                let (n, extra) = if i < in_pass {
                    (passes + 1, *p)
                } else {
                    (passes, Vec3::ZERO)
                };
                if n == 0 {
                    return [0.0; 4];
                }
                let n = f64::from(n);
                let m = |k: usize| ((sum[k] + f64::from(extra[k])) / n) as f32;
                [m(0), m(1), m(2), 1.0]
            })
            .collect();
        Some(DisplayFrame {
            width: s.film.width,
            height: s.film.height,
            passes,
            row_cursor: s.cursor,
            mean,
            preview: match s.preview_on {
                true => s.preview.iter().map(|c| [c.x, c.y, c.z, 1.0]).collect(),
                false => Vec::new(),
            },
            preview_stride: if s.preview_on { PREVIEW_STRIDE } else { 1 },
            preview_rows: s.preview_rows,
        })
    }
}

impl Drop for BackgroundRenderer {
    fn drop(&mut self) {
        self.shared.lock().quit = true;
        self.shared.changed.notify_all();
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

fn reset(s: &mut State) {
    s.pass_began = Instant::now();
    s.last_pass = None;
    s.film = Film::new(s.film.width, s.film.height);
    if let Some(f) = s.features.as_mut() {
        *f = FeatureFilms::new(s.film.width, s.film.height);
    }
    s.pass_dropped = 0;
    s.cursor = 0;
    s.preview_rows = 0;
    s.generation += 1;
    s.version += 1;
}

/// The worker: takes a chunk, traces it without the lock, and stores it
/// unless a reset came in between.
fn work(shared: &Shared) {
    loop {
        let (chunk, generation, settings, size) = {
            let mut s = shared.lock();
            while !s.quit && !s.has_work() {
                s = shared
                    .changed
                    .wait(s)
                    .unwrap_or_else(PoisonError::into_inner);
            }
            if s.quit {
                return;
            }
            let size = (s.film.width, s.film.height, s.features.is_some());
            (next_chunk(&s), s.generation, s.settings, size)
        };
        let t0 = Instant::now();
        let samples = {
            let scene = shared.scene.read().unwrap_or_else(PoisonError::into_inner);
            row_pool().install(|| trace_chunk(&scene, &settings, chunk, size))
        };
        let dt = t0.elapsed();
        let mut s = shared.lock();
        if s.generation != generation {
            continue;
        }
        store(&mut s, chunk, samples, dt);
        drop(s);
        shared.changed.notify_all();
    }
}

fn next_chunk(s: &State) -> Chunk {
    if s.preview_pending() {
        // The whole preview at once: it is what an edit shows first.
        return Chunk::Preview {
            rows: (s.preview_rows, s.preview_block_rows()),
        };
    }
    let end = (s.cursor + s.rows_per_chunk).min(s.film.height);
    Chunk::Pass {
        pass: s.film.passes,
        rows: (s.cursor, end),
    }
}

/// A traced chunk: its samples row by row (non-finite ones as 0), their
/// features where kept (a pass's chunk; else empty), and how many samples
/// were dropped.
struct Traced {
    samples: Vec<Vec3>,
    features: Vec<Features>,
    dropped: u64,
}

/// The chunk's samples for a `width × height` image, with their features
/// when `features`.
fn trace_chunk(
    scene: &Scene,
    settings: &TraceSettings,
    chunk: Chunk,
    (width, height, features): (u32, u32, bool),
) -> Traced {
    // Pixels of one row: a pass's, or the preview's blocks' centres.
    let (rows, stride, pass) = match chunk {
        Chunk::Preview { rows } => (rows, PREVIEW_STRIDE, PREVIEW_PASS),
        Chunk::Pass { pass, rows } => (rows, 1, pass),
    };
    let features = features && stride == 1;
    let cols = width.div_ceil(stride);
    let traced: Vec<Traced> = (rows.0..rows.1)
        .into_par_iter()
        .map(|gy| {
            let y = (gy * stride + stride / 2).min(height - 1);
            let mut row = Traced {
                samples: Vec::with_capacity(cols as usize),
                features: Vec::new(),
                dropped: 0,
            };
            for gx in 0..cols {
                let x = (gx * stride + stride / 2).min(width - 1);
                let c = if features {
                    let (c, f) =
                        trace_pixel_with_features(scene, settings, x, y, width, height, pass);
                    row.features.push(f);
                    c
                } else {
                    trace_pixel(scene, settings, x, y, width, height, pass)
                };
                let (c, d) = finite_sample(c);
                row.dropped += d;
                row.samples.push(c);
            }
            row
        })
        .collect();
    let mut out = Traced {
        samples: Vec::with_capacity(traced.len() * cols as usize),
        features: Vec::new(),
        dropped: 0,
    };
    for row in traced {
        out.samples.extend(row.samples);
        out.features.extend(row.features);
        out.dropped += row.dropped;
    }
    out
}

/// Stores a traced chunk: the preview's blocks, or a pass's rows (a pass
/// whole, it joins the film); the next chunk is sized from this one's time.
fn store(s: &mut State, chunk: Chunk, traced: Traced, dt: Duration) {
    let Traced {
        samples,
        features,
        dropped,
    } = traced;
    let w = s.film.width as usize;
    match chunk {
        Chunk::Preview { rows } => {
            let cols = s.preview_cols() as usize;
            s.preview[rows.0 as usize * cols..rows.1 as usize * cols].copy_from_slice(&samples);
            s.preview_rows = rows.1;
        }
        Chunk::Pass { rows, .. } => {
            let range = rows.0 as usize * w..rows.1 as usize * w;
            s.pass[range.clone()].copy_from_slice(&samples);
            if !features.is_empty() {
                s.pass_features[range].copy_from_slice(&features);
            }
            s.pass_dropped += dropped;
            s.cursor = rows.1;
            let per_row = dt.as_secs_f64() / f64::from(rows.1 - rows.0);
            s.rows_per_chunk =
                ((CHUNK_BUDGET.as_secs_f64() / per_row.max(1e-9)) as u32).clamp(1, s.film.height);
            if s.cursor >= s.film.height {
                let State {
                    film,
                    pass,
                    pass_dropped,
                    features,
                    pass_features,
                    ..
                } = s;
                film.add_pass(pass, *pass_dropped);
                if let Some(f) = features.as_mut() {
                    f.add_pass(pass_features);
                }
                s.pass_dropped = 0;
                s.cursor = 0;
                // A pass begins where the last ended, or at the reset (the
                // preview included, as on the GPU).
                let now = Instant::now();
                s.last_pass = Some(now - s.pass_began);
                s.pass_began = now;
            }
        }
    }
    s.version += 1;
}
