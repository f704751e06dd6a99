//! An emissive sphere: a direction drawn uniformly in the cone it subtends
//! from the shading point, so the pdf is already in solid angle,
//! `1 / (2π (1 − cos θmax))`. Mirrored in `shaders/light_sphere.wgsl`.

use glam::Vec3;

use super::LightSample;
use crate::geometry::Sphere;
use crate::ray::{Ray, intersect_sphere};
use crate::sampling::{Frame, sample_uniform_cone};

/// Emitted power up to the constant π: luminance × surface area 4πr².
pub fn power(s: &Sphere, luminance: f32) -> f32 {
    luminance * 4.0 * std::f32::consts::PI * s.radius * s.radius
}

/// A direction uniform in the cone the sphere `s` of radiance `e` subtends
/// from `p` (none from inside); `pmf` is the probability with which it was
/// selected.
pub fn sample(s: &Sphere, e: Vec3, pmf: f32, p: Vec3, u: [f32; 2]) -> Option<LightSample> {
    let c = Vec3::from(s.center);
    let (one_minus_cos, axis, d_c) = cone(p, c, s.radius)?;
    let frame = Frame::from_normal(axis);
    let wi = frame.to_world(sample_uniform_cone(u[0], u[1], one_minus_cos));
    let ray = Ray { origin: p, dir: wi };
    let dist = intersect_sphere(&ray, s, 0.0, f32::INFINITY).unwrap_or(d_c - s.radius);
    let pdf = pmf / (2.0 * std::f32::consts::PI * one_minus_cos);
    Some(LightSample {
        wi,
        dist,
        radiance: e,
        pdf,
        delta: false,
    })
}

/// The solid-angle pdf of [`sample`] for any direction from `p` inside the
/// cone (the hit point does not matter).
pub fn pdf(s: &Sphere, pmf: f32, p: Vec3) -> f32 {
    match cone(p, Vec3::from(s.center), s.radius) {
        Some((one_minus_cos, _, _)) => pmf / (2.0 * std::f32::consts::PI * one_minus_cos),
        None => 0.0,
    }
}

/// The cone of directions a sphere subtends from `p`: (1 − cos θmax, axis,
/// distance to the centre), or `None` from inside it. `1 − cos θmax` is
/// computed as `sin²θmax / (1 + cos θmax)` to stay exact for far spheres.
fn cone(p: Vec3, c: Vec3, r: f32) -> Option<(f32, Vec3, f32)> {
    let d = c - p;
    let d2 = d.length_squared();
    if d2 <= r * r {
        return None;
    }
    let dist = d2.sqrt();
    let sin2 = r * r / d2;
    let cos = (1.0 - sin2).max(0.0).sqrt();
    Some((sin2 / (1.0 + cos), d / dist, dist))
}
