//! The GGX (Trowbridge–Reitz) microfacet distribution as glTF 2.0 defines
//! its metallic-roughness BRDF (the specification's Appendix B.3.2, after
//! Walter et al. 2007 §5.2 and Heitz 2014), with the height-correlated
//! Smith visibility and the visible-normal sampler of Dupuy & Benyoub 2023
//! ("Sampling Visible GGX Normals with Spherical Caps"). Mirrored by
//! `shaders/brdf_ggx.wgsl` (`GgxNdf::distribution` ↔
//! `ggx_ndf_distribution`, and so on).
//!
//! ```text
//! D(m)   = α² / (π·((N·m)²·(α² − 1) + 1)²)
//! V(L,V) = 1 / (2·(N·V·√(α² + (1 − α²)(N·L)²) + N·L·√(α² + (1 − α²)(N·V)²)))
//! G1(V)  = 2·N·V / (N·V + √(α² + (1 − α²)(N·V)²))
//! ```
//!
//! `V = G2 / (4·N·L·N·V)` with the height-correlated
//! `G2 = 1 / (1 + Λ(L) + Λ(V))`; the spec writes it with `|N·L|` and
//! `|N·V|`, and both are positive wherever it is used.
//!
//! Numerical forms: D's denominator is `α²·cos²θm + sin²θm` with
//! `sin²θm = |m × N|²` (the literal `cos²(α² − 1) + 1` cancels to 0 at the
//! pole for small α: `α² − 1` rounds to −1 in f32 below α ≈ 2.4e-4);
//! α is held to [`GGX_ALPHA_MIN`, 1]. D is written `(α²/π) / t²`: the
//! software adapter's compiler rewrites `α² / (π·t²)` into that order (a
//! quotient by a product with a constant), so the literal form differed
//! from the CPU's by 1–2 ULP.

use glam::Vec3;
use std::f32::consts::PI;

use super::phong::sin2_between;
use crate::sampling::Frame;

/// The smallest GGX α the model distinguishes (glTF roughness 0.01): a
/// smoother surface is this one. Its peak D is `1/(π·α²)` ≈ 3.2e7 and its
/// lobe is ~1e-4 rad wide, both resolved by f32 directions (6e-8); the
/// Phong model's `ALPHA_MAX` = 1e8 is the same width (Beckmann
/// `√(2/(α+2))` = 1.4e-4). `tests/brdf_extremes.rs` measures D, V and the
/// sampler against an f64 oracle down to it.
pub const GGX_ALPHA_MIN: f32 = 1.0e-4;

/// NaN and values below [`GGX_ALPHA_MIN`] become it; values above 1 become 1.
pub fn clamp_ggx_alpha(alpha: f32) -> f32 {
    if alpha > GGX_ALPHA_MIN {
        alpha.min(1.0)
    } else {
        GGX_ALPHA_MIN
    }
}

/// glTF's `α = roughness²`, the roughness clamped to [0, 1] first.
pub fn ggx_alpha_from_roughness(roughness: f32) -> f32 {
    let r = roughness.clamp(0.0, 1.0);
    clamp_ggx_alpha(r * r)
}

/// The isotropic GGX distribution of width `alpha` (clamped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GgxNdf {
    pub alpha: f32,
}

impl GgxNdf {
    pub fn new(alpha: f32) -> Self {
        Self {
            alpha: clamp_ggx_alpha(alpha),
        }
    }

    /// `D(m) = α² / (π·(α²·cos²θm + sin²θm)²)`; 0 for m below the surface.
    pub fn distribution(&self, n: Vec3, m: Vec3) -> f32 {
        let m_dot_n = m.dot(n);
        if m_dot_n <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        let t = a2 * (m_dot_n * m_dot_n) + sin2_between(m, n);
        (a2 / PI) / (t * t)
    }

    /// `√(α² + (1 − α²)·cos²θ)`, the term Λ and both visibilities share.
    fn lambda_root(&self, cos: f32) -> f32 {
        let a2 = self.alpha * self.alpha;
        (a2 + (1.0 - a2) * (cos * cos)).sqrt()
    }

    /// The height-correlated Smith visibility `V = G2 / (4·N·L·N·V)` of glTF
    /// 2.0 Appendix B.3.2, for `N·L`, `N·V` > 0 (0 otherwise).
    pub fn visibility(&self, n_dot_l: f32, n_dot_v: f32) -> f32 {
        if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
            return 0.0;
        }
        let s = n_dot_v * self.lambda_root(n_dot_l) + n_dot_l * self.lambda_root(n_dot_v);
        0.5 / s
    }

    /// Smith's masking of one direction, `G1 = 2·N·V / (N·V + √(α² + (1 −
    /// α²)(N·V)²))`: what the visible-normal pdf weighs D with.
    pub fn g1(&self, n_dot_v: f32) -> f32 {
        if n_dot_v <= 0.0 {
            return 0.0;
        }
        2.0 * n_dot_v / (n_dot_v + self.lambda_root(n_dot_v))
    }

    /// The solid-angle pdf of `L = reflect(V, m)` when m is drawn from the
    /// visible normals of V, `G1(V)·D(m) / (4·N·V)` (Heitz 2018, eq. 17),
    /// given `d = D(m)`; 0 for V or m below the surface.
    pub fn pdf_visible_reflected_given_d(&self, d: f32, n_dot_v: f32) -> f32 {
        if n_dot_v <= 0.0 {
            return 0.0;
        }
        self.g1(n_dot_v) * d / (4.0 * n_dot_v)
    }

    /// A microfacet normal from `D(m)·(m·N)` about `frame`'s normal (Walter
    /// et al. 2007, eqs. 35–36): `tan²θ = α²·u₁/(1 − u₁)`, written as
    /// `sin²θ = α²·u₁/((1 − u₁) + α²·u₁)`, and `φ = 2π·u₂`. What the rough
    /// dielectric draws, whose transmission the visible normals of V do
    /// not serve.
    pub fn sample_normal(&self, frame: &Frame, u1: f32, u2: f32) -> Vec3 {
        let a2u = (self.alpha * self.alpha) * u1;
        let sin2 = (a2u / ((1.0 - u1) + a2u)).clamp(0.0, 1.0);
        let cos_t = (1.0 - sin2).sqrt();
        let sin_t = sin2.sqrt();
        let phi = 2.0 * PI * u2;
        let (sin_phi, cos_phi) = crate::math::sin_cos(phi);
        frame.to_world(Vec3::new(sin_t * cos_phi, sin_t * sin_phi, cos_t))
    }

    /// A visible normal of `v_local` (V in the frame of N, `z > 0`) from
    /// two uniforms: the spherical-cap sampler of Dupuy & Benyoub 2023
    /// (listing 3, isotropic). V is stretched to the unit-roughness
    /// configuration, a direction drawn uniformly on the cap of the unit
    /// sphere above `−V`'s plane, and the sum of the two unstretched.
    pub fn sample_visible_normal(&self, v_local: Vec3, u1: f32, u2: f32) -> Vec3 {
        let a = self.alpha;
        let wi = normalize(Vec3::new(a * v_local.x, a * v_local.y, v_local.z));
        let phi = 2.0 * PI * u1;
        // The cap's z and the sum's z = z + wi.z, the latter written as
        // the one product it is (the software adapter's compiler folds
        // `(p − w) + w` into `p`, so the literal sum was not bit-exact).
        let hz = (1.0 - u2) * (1.0 + wi.z);
        let z = hz - wi.z;
        let sin_t = (1.0 - z * z).clamp(0.0, 1.0).sqrt();
        let (sin_phi, cos_phi) = crate::math::sin_cos(phi);
        let hx = sin_t * cos_phi + wi.x;
        let hy = sin_t * sin_phi + wi.y;
        normalize(Vec3::new(a * hx, a * hy, hz))
    }
}

/// The directional albedo `E(N·V, roughness)` of the GGX lobe with F = 1
/// ([`super::ggx_albedo::GGX_ALBEDO`], written by
/// `scripts/ggx-albedo-table.py`), bilinear between the table's nodes. What
/// the energy compensation of [`super::GltfPbr`] divides by.
pub fn ggx_albedo(n_dot_v: f32, roughness: f32) -> f32 {
    albedo_lookup(&super::ggx_albedo::GGX_ALBEDO, n_dot_v, roughness)
}

/// Nodes per axis of an albedo table: `table[j·33 + i]` is E at `N·V =
/// j/32` and roughness `i/32`.
pub const ALBEDO_NODES: usize = 33;

/// A 33 × 33 albedo table read bilinearly at (`N·V`, roughness), each
/// clamped to [0, 1] (`albedo_lookup` in WGSL, with the table's offset in
/// the `albedo_tables` binding).
pub fn albedo_lookup(
    table: &[f32; ALBEDO_NODES * ALBEDO_NODES],
    n_dot_v: f32,
    roughness: f32,
) -> f32 {
    let cells = (ALBEDO_NODES - 1) as f32;
    let x = n_dot_v.clamp(0.0, 1.0) * cells;
    let y = roughness.clamp(0.0, 1.0) * cells;
    let i = x.floor().min(cells - 1.0);
    let j = y.floor().min(cells - 1.0);
    let (fx, fy) = (x - i, y - j);
    let k = i as usize * ALBEDO_NODES + j as usize;
    let (e00, e01) = (table[k], table[k + 1]);
    let (e10, e11) = (table[k + ALBEDO_NODES], table[k + ALBEDO_NODES + 1]);
    let low = e00 + (e01 - e00) * fy;
    let high = e10 + (e11 - e10) * fy;
    low + (high - low) * fx
}

/// `v / √(v·v)` (`unit_ggx` in WGSL): a quotient by the square root, as
/// [`super::half_vector`] normalises. glam's `normalize`, `v·(1/√(v·v))`,
/// is not bit-exact on the software adapter, whose compiler turns
/// `1/√x` into its reciprocal square root.
fn normalize(v: Vec3) -> Vec3 {
    v / v.dot(v).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// D is normalised as a distribution of projected area, ∫ D(m)·(N·m)
    /// dω = 1, at every α from the floor to 1 (midpoint rule over θm on a
    /// grid fine enough for the narrowest lobe; bound 1e-3 from the grid).
    /// A D missing its 1/π or its square fails by far.
    #[test]
    fn projected_area_integrates_to_one() {
        for alpha in [GGX_ALPHA_MIN, 1e-3, 0.01, 0.1, 0.5, 1.0] {
            let ndf = GgxNdf::new(alpha);
            // Substitute θ = atan(α·tan τ): the lobe's width becomes O(1).
            let steps = 200_000;
            let mut sum = 0.0f64;
            for i in 0..steps {
                let tau = (i as f64 + 0.5) / steps as f64 * std::f64::consts::FRAC_PI_2;
                let theta = (f64::from(ndf.alpha) * tau.tan()).atan();
                let dtheta = f64::from(ndf.alpha)
                    / (tau.cos().powi(2) + (f64::from(ndf.alpha) * tau.sin()).powi(2));
                let m = Vec3::new(theta.sin() as f32, 0.0, theta.cos() as f32);
                let d = f64::from(ndf.distribution(Vec3::Z, m));
                sum += d * theta.cos() * theta.sin() * dtheta;
            }
            let integral =
                sum * 2.0 * std::f64::consts::PI * std::f64::consts::FRAC_PI_2 / steps as f64;
            assert!(
                (integral - 1.0).abs() < 1e-3,
                "alpha {alpha}: ∫D cos = {integral}"
            );
        }
    }
}
