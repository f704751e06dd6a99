//! glint-gpu: the WGSL compute mirror of glint-core's path tracer on wgpu.
//!
//! - [`device`]: headless adapter selection (`GLINT_ADAPTER`) and device setup;
//! - [`shader`]: how `shaders/*.wgsl` are composed (concatenation in a fixed order);
//! - [`layout`]: the `#[repr(C)]` structs shared with WGSL (one source of truth);
//! - [`bindings`]: the path tracer's bindings by name, checked against the WGSL;
//! - [`renderer`]: scene upload, specialised pipelines, progressive passes,
//!   accumulation buffers and readback.

pub mod bindings;
pub mod compute;
pub mod device;
pub mod layout;
pub mod renderer;
pub mod shader;

pub use device::{GpuContext, GpuError};
pub use renderer::{GpuRenderer, Specialization, UploadedDisplay};
