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
        Backend::Cpu => Box::new(CpuRenderer::new(scene, settings, width, height)),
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
