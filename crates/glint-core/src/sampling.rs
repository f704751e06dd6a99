//! Warps from uniform numbers to directions and points, with their pdfs.

use glam::Vec3;
use std::f32::consts::PI;

use crate::math;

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
    let (sin_phi, cos_phi) = math::sin_cos(phi);
    Vec3::new(sin_t * cos_phi, sin_t * sin_phi, cos_t)
}

/// Uniform direction in the cone `cos θ ≥ cos_max` about +Z, pdf
/// `1 / (2π (1 − cos_max))` (pbrt-v4 §A.5.4). `one_minus_cos_max` is passed
/// directly to stay exact for tiny cones.
pub fn sample_uniform_cone(u1: f32, u2: f32, one_minus_cos_max: f32) -> Vec3 {
    let one_minus_cos = u1 * one_minus_cos_max;
    let cos_t = 1.0 - one_minus_cos;
    let sin_t = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let phi = 2.0 * PI * u2;
    let (sin_phi, cos_phi) = math::sin_cos(phi);
    Vec3::new(sin_t * cos_phi, sin_t * sin_phi, cos_t)
}

/// Uniform direction on the unit sphere (pbrt-v4 §A.5.2): `z = 1 − 2u1`,
/// pdf `1 / (4π)`.
pub fn sample_uniform_sphere(u1: f32, u2: f32) -> Vec3 {
    let z = 1.0 - 2.0 * u1;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u2;
    let (sin_phi, cos_phi) = math::sin_cos(phi);
    Vec3::new(r * cos_phi, r * sin_phi, z)
}

/// Uniform barycentrics on a triangle (Heitz 2019's low-distortion map
/// would also do; this is the classic square-root one, pbrt-v4 §A.5.5):
/// returns (b0, b1) with the point `b0·p0 + b1·p1 + (1 − b0 − b1)·p2`.
pub fn sample_uniform_triangle(u1: f32, u2: f32) -> (f32, f32) {
    let su = u1.sqrt();
    (1.0 - su, u2 * su)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Midpoints of an n × n grid over the unit square: a deterministic
    /// quadrature whose error for smooth integrands is O(1/n²).
    fn grid(n: u32) -> impl Iterator<Item = (f32, f32)> {
        (0..n * n).map(move |k| {
            let (i, j) = (k % n, k / n);
            ((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32)
        })
    }

    /// The frame is orthonormal and right-handed for every normal,
    /// including n.z = ±0, where the construction switches sign, and ±Z.
    #[test]
    fn frames_are_orthonormal() {
        for (u1, u2) in grid(64) {
            let n = sample_uniform_cone(u1, u2, 2.0).normalize();
            for n in [
                n,
                Vec3::X,
                Vec3::new(0.6, 0.8, -0.0),
                Vec3::new(1e-7, -1e-7, -1.0).normalize(),
                Vec3::Z,
                -Vec3::Z,
            ] {
                let f = Frame::from_normal(n);
                for (a, b) in [(f.t, f.b), (f.b, f.n), (f.t, f.n)] {
                    assert!(a.dot(b).abs() < 1e-5, "{n}: not orthogonal");
                }
                for v in [f.t, f.b] {
                    assert!((v.length() - 1.0).abs() < 1e-5, "{n}: not unit");
                }
                assert!(
                    (f.t.cross(f.b) - n).length() < 1e-5,
                    "{n}: not right-handed"
                );
                let v = Vec3::new(0.3, -0.5, 0.8);
                assert!((f.to_local(f.to_world(v)) - v).length() < 1e-5);
            }
        }
    }

    /// Closed forms of each warp's moments: E[cos θ] = 2/3 under the
    /// cosine-weighted hemisphere (∫ cos θ · cos θ/π dω), E[1 − cos θ] = m/2
    /// in a cone with 1 − cos θmax = m, and the centroid (1/3, 1/3) for
    /// triangle barycentrics. On a 512² grid the quadrature error is ~1e-6
    /// (relative, for the cone: f32 resolves 1 − cos θ to ~1e-5 of m = 0.01);
    /// 1e-4 is a hundred times that, and a uniform-hemisphere warp (E = 1/2)
    /// fails by a thousand.
    #[test]
    fn warps_have_their_closed_form_moments() {
        let n = 512;
        let count = f64::from(n * n);
        let mean = |f: &dyn Fn(f32, f32) -> f64| grid(n).map(|(a, b)| f(a, b)).sum::<f64>() / count;
        let cos = mean(&|a, b| {
            let d = sample_cosine_hemisphere(a, b);
            assert!((d.length() - 1.0).abs() < 1e-5 && d.z > 0.0);
            f64::from(d.z)
        });
        assert!(
            (cos - 2.0 / 3.0).abs() < 1e-4,
            "cosine hemisphere: E[cos θ] = {cos}"
        );
        for m in [0.01f32, 0.5, 2.0] {
            let c = mean(&|a, b| {
                let d = sample_uniform_cone(a, b, m);
                assert!(1.0 - d.z <= m * (1.0 + 1e-5), "outside the cone");
                f64::from(1.0 - d.z)
            });
            let want = f64::from(m) / 2.0;
            assert!(
                (c - want).abs() < 1e-4 * want,
                "cone {m}: E[1 − cos θ] = {c}, not {want}"
            );
        }
        // Azimuth: the hemisphere's and the cone's x and y average to 0,
        // and the cosine lobe's E[x²] = E[y²] = E[sin²θ]/2 = 1/4; the
        // sphere's coordinates average to 0 with second moments 1/3. An
        // azimuth over half the circle, or z drawn uniformly in [0, 1],
        // fails by far more than 1e-4.
        for k in 0..2 {
            let m1 = mean(&|a, b| f64::from(sample_cosine_hemisphere(a, b)[k]));
            let m2 = mean(&|a, b| f64::from(sample_cosine_hemisphere(a, b)[k]).powi(2));
            let c1 = mean(&|a, b| f64::from(sample_uniform_cone(a, b, 0.5)[k]));
            assert!(
                m1.abs() < 1e-4 && (m2 - 0.25).abs() < 1e-4 && c1.abs() < 1e-4,
                "azimuth {k}: cosine E = {m1}, E² = {m2}; cone E = {c1}"
            );
        }
        for k in 0..3 {
            let m1 = mean(&|a, b| f64::from(sample_uniform_sphere(a, b)[k]));
            let m2 = mean(&|a, b| f64::from(sample_uniform_sphere(a, b)[k]).powi(2));
            assert!(
                m1.abs() < 1e-4 && (m2 - 1.0 / 3.0).abs() < 1e-4,
                "sphere axis {k}: E = {m1}, E² = {m2}"
            );
        }
        let b0 = mean(&|a, b| f64::from(sample_uniform_triangle(a, b).0));
        let b1 = mean(&|a, b| f64::from(sample_uniform_triangle(a, b).1));
        assert!(
            (b0 - 1.0 / 3.0).abs() < 1e-4 && (b1 - 1.0 / 3.0).abs() < 1e-4,
            "({b0}, {b1})"
        );
    }
}
