//! glint-core: the CPU reference of glint.
//!
//! - [`brdf`]: the chapter's Cook–Torrance BRDF, its sampler, pdf and MIS weights;
//! - [`math`]: the exp/log family, written so the WGSL mirror can match it bit for bit;
//! - [`rng`]: counter-based random streams shared with the GPU;
//! - [`sampling`]: warps (hemisphere, cone, triangle) and frames.

pub mod brdf;
pub mod chi2;
pub mod math;
pub mod rng;
pub mod sampling;

pub use glam;
