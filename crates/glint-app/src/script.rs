//! The scripted run of `glint view --frames N [--sweep-alpha]
//! [--screenshot F]`: a fixed number of frames, an alpha sweep over the
//! first half (as dragging the slider does), the figures printed at the
//! end, and the window closed (after a screenshot when asked).

use std::sync::Arc;
use std::time::Instant;

use eframe::egui;

use crate::ViewerOptions;
use crate::telemetry::Telemetry;

pub struct Script {
    opts: ViewerOptions,
    started: Instant,
    /// Frames drawn so far.
    pub frames: u32,
    /// Frames drawn while the sweep was editing, and when the first and
    /// the last of them began.
    sweep_frames: u32,
    sweep_span: Option<(Instant, Instant)>,
}

impl Script {
    pub fn new(opts: ViewerOptions) -> Self {
        Self {
            opts,
            started: Instant::now(),
            frames: 0,
            sweep_frames: 0,
            sweep_span: None,
        }
    }

    /// `--sweep-alpha`: the alpha to set this frame (a log sweep over
    /// 10 … 1e4 every 30 frames) during the first half of the frames.
    pub fn sweep_alpha(&mut self) -> Option<f32> {
        let n = self.opts.frames.filter(|_| self.opts.sweep_alpha)?;
        if self.frames >= n / 2 {
            return None;
        }
        self.sweep_frames += 1;
        let now = Instant::now();
        self.sweep_span = Some((self.sweep_span.map_or(now, |s| s.0), now));
        Some(10f32.powf(1.0 + 3.0 * (self.frames % 30) as f32 / 30.0))
    }

    /// After `--frames N`: prints the figures and closes the window (with
    /// a screenshot when asked). `passes` is the main view's.
    pub fn finish(&self, ctx: &egui::Context, passes: u32, telemetry: &Telemetry) {
        let latency = &telemetry.latency;
        let Some(n) = self.opts.frames.filter(|&n| self.frames == n) else {
            return;
        };
        let secs = self.started.elapsed().as_secs_f64();
        println!(
            "frames={n} seconds={secs:.2} fps={:.1} passes={passes} last_pass_ms={:.0} resident_mb={}",
            f64::from(n) / secs,
            telemetry.ms_per_pass,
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
                latency.first_rows_ms.median().unwrap_or(f64::NAN),
                latency
                    .preview_ms
                    .last()
                    .map_or("not reached".into(), |p| format!("{p:.0}")),
                latency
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
