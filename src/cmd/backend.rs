//! Which renderer the command line's `render` and `converge` drive through
//! glint-core's progressive loop: the CPU reference or the GPU mirror.

use anyhow::{Context, Result};
use clap::ValueEnum;
use glint_core::integrator::TraceSettings;
use glint_core::progressive::{CpuRenderer, Progressive};
use glint_core::scene::Scene;
use glint_gpu::{GpuContext, GpuRenderer, Specialization};

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Backend {
    /// glint-core, the reference (rayon over rows).
    Cpu,
    /// glint-gpu, the WGSL mirror (adapter chosen by GLINT_ADAPTER).
    Gpu,
}

/// What a renderer is asked for besides its settings.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Accumulate the denoiser's features beside the radiance.
    pub features: bool,
    /// The GPU's pipeline specialised to the scene, or generic.
    pub spec: Specialization,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            features: false,
            spec: Specialization::Scene,
        }
    }
}

/// The renderer `backend` names for `scene` at `width × height` (the GPU
/// one on `gpu`), as `opts` asks.
pub fn open<'a>(
    backend: Backend,
    scene: &'a Scene,
    settings: &TraceSettings,
    (width, height): (u32, u32),
    gpu: Option<&GpuContext>,
    opts: Options,
) -> Result<Box<dyn Progressive + 'a>> {
    Ok(match (backend, opts.features) {
        (Backend::Cpu, false) => Box::new(CpuRenderer::new(scene, settings, width, height)),
        (Backend::Cpu, true) => {
            Box::new(CpuRenderer::with_features(scene, settings, width, height))
        }
        (Backend::Gpu, features) => {
            let ctx = gpu.context("the GPU backend needs a GPU context")?;
            let new = if features {
                GpuRenderer::with_features
            } else {
                GpuRenderer::new
            };
            let r = new(ctx, scene, settings, width, height, opts.spec)?;
            println!(
                "GPU scene data: {:.1} MB ({:.1} bytes per stored triangle)",
                r.scene_bytes() as f64 / 1e6,
                r.scene_bytes() as f64 / scene.triangles().len().max(1) as f64
            );
            Box::new(r)
        }
    })
}
