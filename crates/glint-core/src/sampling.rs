//! Warps from uniform numbers to directions and points, with their pdfs.

use glam::Vec3;
use std::f32::consts::PI;

/// An orthonormal frame around a unit normal, built without branches on
/// near-parallel axes (Duff et al. 2017, "Building an Orthonormal Basis,
/// Revisited", JCGT 6(1), listing 3).
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub t: Vec3,
    pub b: Vec3,
    pub n: Vec3,
}

impl Frame {
    pub fn from_normal(n: Vec3) -> Self {
        let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let t = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let bb = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { t, b: bb, n }
    }

    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.t * v.x + self.b * v.y + self.n * v.z
    }

    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.t), v.dot(self.b), v.dot(self.n))
    }
}

/// Cosine-weighted direction about +Z (Malley's method, the chapter's
/// `SampleLobe(N, sqrt(e1), e2)`): `cos θ = sqrt(1 − u1)`, pdf `cos θ / π`.
/// `1 − u1` is in (0, 1], so the direction is never on the horizon.
pub fn sample_cosine_hemisphere(u1: f32, u2: f32) -> Vec3 {
    let cos_t = (1.0 - u1).sqrt();
    let sin_t = u1.sqrt();
    let phi = 2.0 * PI * u2;
    Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t)
}

/// Uniform direction in the cone `cos θ ≥ cos_max` about +Z, pdf
/// `1 / (2π (1 − cos_max))` (pbrt-v4 §A.5.4). `one_minus_cos_max` is passed
/// directly to stay exact for tiny cones.
pub fn sample_uniform_cone(u1: f32, u2: f32, one_minus_cos_max: f32) -> Vec3 {
    let one_minus_cos = u1 * one_minus_cos_max;
    let cos_t = 1.0 - one_minus_cos;
    let sin_t = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let phi = 2.0 * PI * u2;
    Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t)
}

/// Uniform barycentrics on a triangle (Heitz 2019's low-distortion map
/// would also do; this is the classic square-root one, pbrt-v4 §A.5.5):
/// returns (b0, b1) with the point `b0·p0 + b1·p1 + (1 − b0 − b1)·p2`.
pub fn sample_uniform_triangle(u1: f32, u2: f32) -> (f32, f32) {
    let su = u1.sqrt();
    (1.0 - su, u2 * su)
}
