//! The constant environment: radiance arriving from infinitely far away
//! along every ray that leaves the scene (a scene file's
//! `[environment] radiance`, `--env R,G,B`, or the studio's dim fill;
//! an image is [`super::environment_map`]);
//! sampled uniformly over the sphere, pdf `1 / (4π)`. Its radiance is the
//! emission of a material no surface uses (`Scene::environment`), so the
//! GPU reads it from the materials it already has and the inspector's
//! material edits reach it. Mirrored in `shaders/light_environment.wgsl`.

use glam::Vec3;
use std::f32::consts::PI;

use super::LightSample;
use crate::sampling::sample_uniform_sphere;

/// Emitted power up to the constant π, as the other kinds: a constant
/// environment of radiance `L` seen by a scene of bounding radius `r`
/// delivers `Φ = π · L · 4π r²` (pbrt-v4's `UniformInfiniteLight::Phi`).
pub fn power(luminance: f32, radius: f32) -> f32 {
    luminance * 4.0 * PI * radius * radius
}

/// A direction uniform over the sphere towards the environment of radiance
/// `e`; `pmf` is the probability with which it was selected. Never a delta.
pub fn sample(e: Vec3, pmf: f32, u: [f32; 2]) -> Option<LightSample> {
    Some(LightSample {
        wi: sample_uniform_sphere(u[0], u[1]),
        dist: f32::INFINITY,
        radiance: e,
        pdf: pmf / (4.0 * PI),
        delta: false,
    })
}

/// The radiance arriving along `-dir` from the environment whose constant
/// radiance is `e`.
pub fn radiance(e: Vec3, _dir: Vec3) -> Vec3 {
    e
}

/// The solid-angle pdf of [`sample`] for any direction.
pub fn pdf(pmf: f32) -> f32 {
    pmf / (4.0 * PI)
}
