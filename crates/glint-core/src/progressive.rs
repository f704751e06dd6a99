//! The progressive loop: a renderer adds one sample per pixel per pass
//! ([`Progressive`]); [`CpuRenderer`] is the CPU reference's, glint-gpu's
//! `GpuRenderer` the WGSL mirror's, and [`run`] drives either. The command
//! line's `render` and `converge` run it; the inspector spreads the GPU's
//! passes over frames with its own scheduler.

use std::borrow::Cow;
use std::time::Instant;

use anyhow::Result;
use glam::Vec3;
use rayon::prelude::*;

use crate::film::{FeatureFilms, Film, finite_sample};
use crate::integrator::{Features, TraceSettings, trace_pixel, trace_pixel_with_features};
use crate::scene::Scene;

/// A renderer that adds one sample per pixel per pass.
pub trait Progressive {
    fn add_pass(&mut self) -> Result<()>;
    /// Passes completed.
    fn passes(&self) -> u32;
    /// The accumulation as a [`Film`]: borrowed on the CPU, read back from
    /// the GPU.
    fn film(&self) -> Result<Cow<'_, Film>>;
    /// The accumulation as a [`Film`], without a copy where there is one.
    fn into_film(self: Box<Self>) -> Result<Film>;
    /// The denoiser's features' accumulation ([`Features`]), where the
    /// renderer keeps them (made to: `CpuRenderer::with_features`,
    /// glint-gpu's `GpuRenderer::with_features`).
    fn features(&self) -> Result<Option<FeatureFilms>>;
}

/// The CPU reference: the integrator's samples accumulated in a film.
pub struct CpuRenderer<'a> {
    film: Film,
    features: Option<FeatureFilms>,
    scene: &'a Scene,
    settings: TraceSettings,
}

impl<'a> CpuRenderer<'a> {
    /// A renderer of `scene` at `width × height`, no pass yet.
    pub fn new(scene: &'a Scene, settings: &TraceSettings, width: u32, height: u32) -> Self {
        Self {
            film: Film::new(width, height),
            features: None,
            scene,
            settings: *settings,
        }
    }

    /// [`CpuRenderer::new`] that also accumulates the denoiser's
    /// [`Features`]; the radiance is the same.
    pub fn with_features(
        scene: &'a Scene,
        settings: &TraceSettings,
        width: u32,
        height: u32,
    ) -> Self {
        Self {
            features: Some(FeatureFilms::new(width, height)),
            ..Self::new(scene, settings, width, height)
        }
    }

    /// Adds pass number `passes` of one sample per pixel (`trace_pixel`'s
    /// seeds depend on it), in parallel over rows.
    pub fn add_pass(&mut self) {
        let (w, h, pass) = (self.film.width, self.film.height, self.film.passes);
        let (scene, settings) = (self.scene, &self.settings);
        let Some(features) = self.features.as_mut() else {
            self.film
                .accumulate_pass(|x, y| trace_pixel(scene, settings, x, y, w, h, pass));
            return;
        };
        let traced: Vec<(Vec3, Features)> = (0..h)
            .into_par_iter()
            .flat_map_iter(|y| {
                (0..w).map(move |x| trace_pixel_with_features(scene, settings, x, y, w, h, pass))
            })
            .collect();
        let mut dropped = 0;
        let radiance: Vec<Vec3> = traced
            .iter()
            .map(|&(c, _)| {
                let (c, d) = finite_sample(c);
                dropped += d;
                c
            })
            .collect();
        self.film.add_pass(&radiance, dropped);
        let f: Vec<Features> = traced.into_iter().map(|(_, f)| f).collect();
        features.add_pass(&f);
    }

    /// The accumulation.
    pub fn into_film(self) -> Film {
        self.film
    }
}

impl Progressive for CpuRenderer<'_> {
    fn add_pass(&mut self) -> Result<()> {
        CpuRenderer::add_pass(self);
        Ok(())
    }
    fn passes(&self) -> u32 {
        self.film.passes
    }
    fn film(&self) -> Result<Cow<'_, Film>> {
        Ok(Cow::Borrowed(&self.film))
    }
    fn into_film(self: Box<Self>) -> Result<Film> {
        Ok(self.film)
    }
    fn features(&self) -> Result<Option<FeatureFilms>> {
        Ok(self.features.clone())
    }
}

/// Renders `spp` passes of `scene` on the CPU into a new film.
pub fn render(scene: &Scene, settings: &TraceSettings, width: u32, height: u32, spp: u32) -> Film {
    let mut r = CpuRenderer::new(scene, settings, width, height);
    for _ in 0..spp {
        r.add_pass();
    }
    r.into_film()
}

/// Adds passes until `after_pass` returns false (at least one pass); it
/// sees the renderer and the seconds spent in passes so far, its own time
/// (progress bar, readbacks) excluded. Returns those seconds.
pub fn run(
    r: &mut dyn Progressive,
    mut after_pass: impl FnMut(&dyn Progressive, f64) -> Result<bool>,
) -> Result<f64> {
    let mut seconds = 0.0;
    loop {
        let t0 = Instant::now();
        r.add_pass()?;
        seconds += t0.elapsed().as_secs_f64();
        if !after_pass(r, seconds)? {
            return Ok(seconds);
        }
    }
}
