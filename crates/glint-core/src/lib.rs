//! glint-core: the CPU reference of glint.
//!
//! - [`brdf`]: the material seam (the BSDF contract and its lobe flags,
//!   models by tag, their parameter lists) and the chapter's Cook–Torrance
//!   model with the Phong NDF, its sampler and pdf; [`metallic_roughness`]:
//!   glTF's material as that model;
//! - [`mis`]: the MIS heuristics that weigh light against BRDF samples;
//! - [`math`]: the exp/log family and the trigonometry, written so the WGSL mirror can match them bit for bit;
//! - [`rng`]: counter-based random streams shared with the GPU;
//! - [`sampling`]: warps (hemisphere, cone, triangle) and frames;
//! - `chi2` (feature `chi2`, for tests): the χ² harness for samplers;
//! - [`geometry`] (the leaf: triangles, spheres), [`ray`], [`bvh`],
//!   [`camera`], [`light`], [`scene`]: what is rendered;
//! - [`builder`] (what the loaders share), [`io`] (glint's TOML, glTF,
//!   OBJ), [`builtin`]: loading scenes;
//! - [`integrator`], [`film`], [`progressive`]: the path tracer, its
//!   accumulation buffer and the progressive loop over passes;
//! - [`image_io`]: EXR/PNG output, written through [`atomic_write`];
//! - [`process`]: the process's resident memory.

pub mod atomic_write;
pub mod background;
pub mod brdf;
pub mod builder;
pub mod builtin;
pub mod bvh;
pub mod camera;
#[cfg(feature = "chi2")]
pub mod chi2;
pub mod coverage;
pub mod denoise;
pub mod error;
pub mod film;
pub mod geometry;
pub mod huge_pages;
pub mod image_io;
pub mod instance;
pub mod integrator;
pub mod io;
pub mod light;
pub mod math;
pub mod metallic_roughness;
pub mod metrics;
pub mod mis;
pub mod process;
pub mod progressive;
pub mod ray;
pub mod rng;
pub mod sampling;
pub mod scene;
pub mod texture;
pub mod tonemap;
pub mod transform;

pub use glam;
