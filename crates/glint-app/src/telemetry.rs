//! What the inspector measures about itself: the frame budget the GPU gets,
//! the time per pass, edit-to-screen latencies, and the status line that
//! shows them.

use std::time::{Duration, Instant};

/// Time the GPU gets per UI frame while nothing moves: a pass is split over
/// several frames and the window stays responsive on the software adapter.
pub const FRAME_BUDGET: Duration = Duration::from_millis(20);

/// While the user drags or has just edited, the GPU gets what is left of
/// this frame time after the UI's own cost (measured), down to a single
/// workgroup row of the image: the frame rate first, convergence after.
pub const INTERACTIVE_FRAME: Duration = Duration::from_micros(33_333);

/// How long after an edit the inspector counts as interactive.
pub const INTERACTION_HOLD: Duration = Duration::from_millis(500);

/// The last [`Recent::KEEP`] values of a measurement: an inspector left
/// open for hours keeps a bounded history.
#[derive(Default)]
pub struct Recent(std::collections::VecDeque<f64>);

impl Recent {
    pub const KEEP: usize = 4096;

    pub fn push(&mut self, x: f64) {
        if self.0.len() == Self::KEEP {
            self.0.pop_front();
        }
        self.0.push_back(x);
    }

    pub fn last(&self) -> Option<&f64> {
        self.0.back()
    }

    pub fn median(&self) -> Option<f64> {
        let mut v: Vec<f64> = self.0.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    }
}

/// Edit-to-screen latencies, measured for `--sweep-alpha` and the status.
#[derive(Default)]
pub struct Latency {
    /// The last edit not yet seen on screen, and whether the frame that
    /// shows its first rows has been drawn.
    pub edit: Option<Instant>,
    pub rows_drawn: bool,
    /// The last edit whose first complete pass has not been drawn yet.
    pub pass_pending: Option<Instant>,
    /// The last edit whose whole-image preview has not been drawn yet.
    pub preview_pending: Option<Instant>,
    /// Edit → its preview covering the whole image registered, in ms.
    pub preview_ms: Recent,
    /// Edit → the frame after the one that drew its first rows began (that
    /// frame has been painted), in ms.
    pub first_rows_ms: Recent,
    /// Edit → its first complete pass registered for display, in ms.
    pub first_pass_ms: Recent,
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// The frame clock, pass timing and latencies of one inspector.
pub struct Telemetry {
    pub latency: Latency,
    /// When the last pass completed, and the time the last one took.
    last_pass: Instant,
    pub ms_per_pass: f64,
    /// Samples the main view has dropped as non-finite.
    pub dropped: u64,
    /// When the last frame began, the GPU time it spent, and the smoothed
    /// cost of a frame without that GPU time (UI, tonemap, present).
    last_frame: Option<Instant>,
    gpu_ms: f64,
    ui_ms: f64,
}

impl Default for Telemetry {
    fn default() -> Self {
        Self {
            latency: Latency::default(),
            last_pass: Instant::now(),
            ms_per_pass: 0.0,
            dropped: 0,
            last_frame: None,
            gpu_ms: 0.0,
            ui_ms: 0.0,
        }
    }
}

impl Telemetry {
    /// The accumulation restarted now: every latency starts counting.
    pub fn restarted(&mut self, now: Instant) {
        let l = &mut self.latency;
        l.edit = Some(now);
        l.rows_drawn = false;
        l.pass_pending = Some(now);
        l.preview_pending = Some(now);
        self.last_pass = now;
        self.ms_per_pass = 0.0;
    }

    /// A frame begins: the edit whose first rows the last frame drew has
    /// now been painted.
    pub fn frame_begins(&mut self) {
        if self.latency.rows_drawn {
            if let Some(t) = self.latency.edit.take() {
                self.latency.first_rows_ms.push(ms_since(t));
            }
            self.latency.rows_drawn = false;
        }
    }

    /// The GPU time of this frame: [`INTERACTIVE_FRAME`] less the UI's
    /// measured cost while `interacting`, else [`FRAME_BUDGET`].
    pub fn budget(&mut self, now: Instant, interacting: bool) -> Duration {
        if let Some(last) = self.last_frame.replace(now) {
            let others = ((now - last).as_secs_f64() * 1e3 - self.gpu_ms).max(0.0);
            self.ui_ms = 0.8 * self.ui_ms + 0.2 * others;
        }
        if interacting {
            INTERACTIVE_FRAME
                .saturating_sub(Duration::from_secs_f64(self.ui_ms / 1e3))
                .min(FRAME_BUDGET)
        } else {
            FRAME_BUDGET
        }
    }

    /// The GPU work of the frame that began at `frame_start` is done.
    pub fn gpu_done(&mut self, frame_start: Instant) {
        self.gpu_ms = ms_since(frame_start);
    }

    /// A pass completed; `measured` is its time where the renderer
    /// measured it (the CPU's worker: frames may see several passes at
    /// once), else the time since the last one is.
    pub fn pass_done(&mut self, measured: Option<Duration>) {
        self.ms_per_pass =
            measured.map_or_else(|| ms_since(self.last_pass), |d| d.as_secs_f64() * 1e3);
        self.last_pass = Instant::now();
        if let Some(t) = self.latency.pass_pending.take() {
            self.latency.first_pass_ms.push(ms_since(t));
        }
    }

    /// The GPU drew rows this frame; `preview_done` when they cover the
    /// whole image.
    pub fn rows_drawn(&mut self, preview_done: bool) {
        if self.latency.edit.is_some() {
            self.latency.rows_drawn = true;
        }
        if preview_done && let Some(t) = self.latency.preview_pending.take() {
            self.latency.preview_ms.push(ms_since(t));
        }
    }

    /// The status line: passes, speed, dropped samples, size and adapter,
    /// and the last edit's latencies ("…" until the edit has reached them).
    pub fn status(&self, passes: u32, (width, height): (u32, u32), adapter: &str) -> String {
        let speed = if self.ms_per_pass > 0.0 {
            let sps = f64::from(width * height) / (self.ms_per_pass / 1e3);
            format!(
                "{:.0} ms/pass · {:.2} M samples/s",
                self.ms_per_pass,
                sps / 1e6
            )
        } else {
            "first pass in progress".into()
        };
        let l = &self.latency;
        let ms = |pending: bool, v: Option<&f64>| match v.filter(|_| !pending) {
            Some(t) => format!("{t:.0} ms"),
            None => "…".into(),
        };
        format!(
            "{passes} spp · {speed} · {} dropped (NaN/Inf)\n{width}×{height} on {adapter}\nlast edit: preview {}, first rows {}, full pass {}",
            self.dropped,
            ms(l.preview_pending.is_some(), l.preview_ms.last()),
            ms(l.edit.is_some(), l.first_rows_ms.last()),
            ms(l.pass_pending.is_some(), l.first_pass_ms.last()),
        )
    }
}
