//! KHR_materials_sheen's lobe: the "Charlie" distribution of Conty & Kulla
//! 2017 ("Production Friendly Microfacet Sheen BRDF") with its fitted
//! Smith Λ, as the extension's implementation notes define them, and the
//! directional albedo the layers beneath it are scaled by. Mirrored by
//! `shaders/brdf_sheen.wgsl` (`CharlieSheen::distribution` ↔
//! `charlie_sheen_distribution`, and so on).
//!
//! ```text
//! f_sheen·cos = sheen_colour·D(H)·V(L, V)·(N·L)
//! D(m)   = (2 + 1/α)·sin^(1/α)θm / (2π),  α = sheen_roughness²
//! V      = 1 / ((1 + Λ(N·V) + Λ(N·L))·4·N·V·N·L)
//! Λ(c)   = e^l(c) for c < ½, e^(2·l(½) − l(1 − c)) otherwise
//! l(x)   = a/(1 + b·x^c) + d·x + e, each of a…e mixed between its
//!          r = 0 and r = 1 fit by (1 − α)²
//! ```
//!
//! The fitted Λ is not Smith's Λ of this D at grazing views: for sheen
//! roughness below 0.25 the lobe's albedo passes 1 when `N·V` is below
//! ~1/32 (6.2 at `N·V` = 1e-3 and roughness 1/32, 1.6 at `N·V` = 1/32, by
//! the quadrature of `scripts/sheen-albedo-table.py`). That is the extension's BRDF, and
//! glint renders it as defined; `tests/gltf_brdf.rs` measures where it
//! conserves energy, and the albedo scaling of the layers beneath is held
//! to [0, 1].

use glam::Vec3;
use std::f32::consts::PI;

use super::phong::{pow_cos, sin2_between};
use crate::math;

/// The smallest sheen roughness the model distinguishes, 1/32 (`α` =
/// 1/1024): below it the lobe is a rim of fibres narrower than ~0.03 rad
/// at the horizon, which the albedo table's 33 roughness nodes no longer
/// resolve. Its first column is this roughness.
pub const SHEEN_ROUGHNESS_MIN: f32 = 1.0 / 32.0;

/// The Charlie sheen lobe of width `alpha` = roughness².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CharlieSheen {
    pub alpha: f32,
}

impl CharlieSheen {
    /// The lobe of a sheen roughness, held to [`SHEEN_ROUGHNESS_MIN`, 1]
    /// (NaN becomes the floor).
    pub fn from_roughness(roughness: f32) -> Self {
        let r = if roughness > SHEEN_ROUGHNESS_MIN {
            roughness.min(1.0)
        } else {
            SHEEN_ROUGHNESS_MIN
        };
        Self { alpha: r * r }
    }

    /// `D(m) = (2 + 1/α)·sin^(1/α)θm / (2π)`, normalised as a distribution
    /// of projected area (∫ D·cos θm dω = 1); 0 for m below the surface.
    /// The power is [`pow_cos`] of the complementary angle: `sin θm` is
    /// `cos(π/2 − θm)`, whose "sin²" is `cos²θm`, exact near the horizon
    /// where the lobe peaks.
    pub fn distribution(&self, n: Vec3, m: Vec3) -> f32 {
        let cos = m.dot(n);
        if cos <= 0.0 {
            return 0.0;
        }
        let inv = 1.0 / self.alpha;
        let sin = sin2_between(m, n).sqrt();
        (2.0 + inv) * pow_cos(sin, cos * cos, inv) / (2.0 * PI)
    }

    /// Conty & Kulla's fit `l(x) = a/(1 + b·x^c) + d·x + e` of `ln Λ`, its
    /// five coefficients mixed between the r = 0 and r = 1 fits by
    /// `t = (1 − α)²` (the extension writes `mix(r1, r0, t)`; here `r1 +
    /// (r0 − r1)·t`, the differences written out so that both backends
    /// round the same literals). `x^c` is 0 at `x` = 0.
    fn l(&self, x: f32) -> f32 {
        let t = (1.0 - self.alpha) * (1.0 - self.alpha);
        let a = 21.5473 + 3.7772 * t;
        let b = 3.82987 - 0.50552 * t;
        let c = 0.19823 - 0.03022 * t;
        let d = -1.9776 + 0.70367 * t;
        let e = -4.32054 - 0.53913 * t;
        let x_c = if x > 0.0 {
            math::exp(c * math::log(x))
        } else {
            0.0
        };
        a / (1.0 + b * x_c) + d * x + e
    }

    /// The fitted `Λ(cos)` for `cos` in [0, 1]: `e^l(cos)` below ½, the
    /// fit reflected about ½ above (`e^(2·l(½) − l(1 − cos))`).
    pub fn lambda(&self, cos: f32) -> f32 {
        if cos < 0.5 {
            math::exp(self.l(cos))
        } else {
            math::exp(2.0 * self.l(0.5) - self.l(1.0 - cos))
        }
    }

    /// `V = 1 / ((1 + Λ(N·V) + Λ(N·L))·4·N·V·N·L)` for `N·L`, `N·V` > 0 (0
    /// otherwise), written `¼ / (s·(N·V·N·L))`.
    pub fn visibility(&self, n_dot_l: f32, n_dot_v: f32) -> f32 {
        if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
            return 0.0;
        }
        let s = 1.0 + self.lambda(n_dot_v) + self.lambda(n_dot_l);
        0.25 / (s * (n_dot_v * n_dot_l))
    }
}

/// The directional albedo `E(N·V, sheen roughness)` of the Charlie lobe
/// with a white sheen colour ([`super::sheen_albedo::SHEEN_ALBEDO`],
/// written by `scripts/sheen-albedo-table.py`), bilinear between the
/// table's nodes as [`super::ggx::ggx_albedo`].
pub fn sheen_albedo(n_dot_v: f32, roughness: f32) -> f32 {
    super::ggx::albedo_lookup(&super::sheen_albedo::SHEEN_ALBEDO, n_dot_v, roughness)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// D is normalised as a distribution of projected area, ∫ D(m)·(N·m)
    /// dω = 1, from the roughness floor to 1 (midpoint rule over θm, fine
    /// enough for the narrowest rim; bound 1e-3 from the grid). A D with
    /// `1/α` for `2 + 1/α`, or without its `2π`, fails by far.
    #[test]
    fn projected_area_integrates_to_one() {
        for r in [SHEEN_ROUGHNESS_MIN, 0.1, 0.3, 0.6, 1.0] {
            let sheen = CharlieSheen::from_roughness(r);
            let steps = 100_000;
            let mut sum = 0.0f64;
            for i in 0..steps {
                let theta = (i as f64 + 0.5) / steps as f64 * std::f64::consts::FRAC_PI_2;
                let m = Vec3::new(theta.sin() as f32, 0.0, theta.cos() as f32);
                let d = f64::from(sheen.distribution(Vec3::Z, m));
                sum += d * theta.cos() * theta.sin();
            }
            let integral =
                sum * 2.0 * std::f64::consts::PI * std::f64::consts::FRAC_PI_2 / steps as f64;
            assert!(
                (integral - 1.0).abs() < 1e-3,
                "roughness {r}: ∫D cos = {integral}"
            );
        }
    }
}
