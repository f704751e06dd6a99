//! The one progressive-render loop of the command line: `render` and
//! `converge` add passes to whichever backend through [`Progressive`].

use std::borrow::Cow;
use std::time::Instant;

use anyhow::{Context, Result};
use glint_core::film::Film;
use glint_core::integrator::TraceSettings;
use glint_core::scene::Scene;
use glint_gpu::{GpuContext, GpuRenderer, Specialization};

use super::render::Backend;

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
}

/// The CPU reference: a film over its scene.
struct Cpu<'a> {
    film: Film,
    scene: &'a Scene,
    settings: TraceSettings,
}

impl Progressive for Cpu<'_> {
    fn add_pass(&mut self) -> Result<()> {
        self.film.add_pass(self.scene, &self.settings);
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
}

impl Progressive for GpuRenderer {
    fn add_pass(&mut self) -> Result<()> {
        Ok(GpuRenderer::add_pass(self)?)
    }
    fn passes(&self) -> u32 {
        self.passes
    }
    fn film(&self) -> Result<Cow<'_, Film>> {
        Ok(Cow::Owned(self.readback()?))
    }
    fn into_film(self: Box<Self>) -> Result<Film> {
        Ok(self.readback()?)
    }
}

/// The renderer `backend` names for `scene` at `width × height` (the GPU
/// one specialised to the scene, on `gpu`).
pub fn open<'a>(
    backend: Backend,
    scene: &'a Scene,
    settings: &TraceSettings,
    width: u32,
    height: u32,
    gpu: Option<&GpuContext>,
) -> Result<Box<dyn Progressive + 'a>> {
    Ok(match backend {
        Backend::Cpu => Box::new(Cpu {
            film: Film::new(width, height),
            scene,
            settings: *settings,
        }),
        Backend::Gpu => {
            let ctx = gpu.context("the GPU backend needs a GPU context")?;
            Box::new(GpuRenderer::new(
                ctx,
                scene,
                settings,
                width,
                height,
                Specialization::Scene,
            )?)
        }
    })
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
