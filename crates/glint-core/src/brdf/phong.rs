//! The Phong microfacet distribution (Walter et al. 2007, §5.2; the
//! chapter's `DistributionPhong`), with its Smith masking from the rational
//! G1 fit and its importance sampler. Mirrored by `shaders/brdf_phong.wgsl`
//! (`PhongNdf::distribution` ↔ `phong_distribution`, and so on).
//!
//! Numerical forms (the literal chapter code loses all accuracy for large
//! alpha in f32, and has 0/0 and pow(0,0) traps):
//! - `cos^α θ = exp(α/2 · log1p(−sin²θ))` with `sin²θ = |m × N|²` (and
//!   `exp(α · log cos θ)` towards the horizon);
//! - the sampler draws `sin²θm = −expm1(2/(α+2) · ln ξ)` instead of
//!   `cos θm = ξ^{1/(α+2)}`;
//! - alpha is clamped to [0, [`ALPHA_MAX`]].

use glam::Vec3;
use std::f32::consts::PI;

use crate::math;
use crate::sampling::Frame;

/// Largest Phong exponent the model distinguishes. Above it a lobe is this
/// one: 0.008° wide, a mirror at any resolution a user renders, and still
/// exact in f32 (peak D ≈ 1.6e7, sin θ ≈ 1e-4 resolved by f32 directions).
pub const ALPHA_MAX: f32 = 1.0e8;

/// Walter et al. 2007, eq. 27: the rational G1 fit is used for `a < 1.6`;
/// at and above it G1 = 1 (the fit reaches 0.99998 there, a step of 2e-5).
pub const G1_FIT_LIMIT: f32 = 1.6;

/// NaN and negatives become 0, values above [`ALPHA_MAX`] become `ALPHA_MAX`.
pub fn clamp_alpha(alpha: f32) -> f32 {
    if alpha > 0.0 {
        alpha.min(ALPHA_MAX)
    } else {
        0.0
    }
}

/// `sin²θ` between unit vectors as `|a × b|²`, clamped to [0, 1]: unlike
/// `1 − (a·b)²` it keeps full relative precision near θ = 0.
pub fn sin2_between(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length_squared().min(1.0)
}

/// `cos^α θ`, from whichever of `cos θ` and `sin²θ` is accurate:
/// `exp(α/2 · log1p(−sin²θ))` near the pole (where `cos θ` rounds to 1),
/// `exp(α · log(cos θ))` towards the horizon (where `1 − sin²θ` cancels).
/// `cos^0 = 1` everywhere (the literal `pow(0, 0)` is 1 in Rust but 0 on
/// GPUs) and, for α > 0, 0 at and beyond the horizon.
pub fn pow_cos(cos: f32, sin2: f32, alpha: f32) -> f32 {
    if alpha == 0.0 {
        return 1.0;
    }
    if cos <= 0.0 || sin2 >= 1.0 {
        return 0.0;
    }
    if sin2 < 0.5 {
        math::exp(0.5 * alpha * math::log1p(-sin2))
    } else {
        math::exp(alpha * math::log(cos))
    }
}

/// Which Smith G1 the Phong NDF uses: both evaluate Walter et al. 2007's
/// Beckmann-equivalent masking at `a = sqrt(α/2 + 1) / tan θv` (§5.2; the
/// Phong NDF's own Smith integral has no closed form).
#[repr(u32)]
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum G1Form {
    /// The chapter's rational fit (eq. 27), 1 from `a = 1.6` on.
    #[default]
    Fit = 0,
    /// The closed form it fits (eq. 25):
    /// `G1 = 2 / (1 + erf(a) + e^(−a²)/(a·√π))`, with erf to 1.5e-7.
    Exact = 1,
}

impl G1Form {
    pub const ALL: [G1Form; 2] = [G1Form::Fit, G1Form::Exact];

    pub fn name(self) -> &'static str {
        match self {
            G1Form::Fit => "fit",
            G1Form::Exact => "exact",
        }
    }

    /// Index shared with the GPU (`G1_FORM` override constant).
    pub fn index(self) -> u32 {
        self as u32
    }
}

impl std::str::FromStr for G1Form {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "fit" => Ok(G1Form::Fit),
            "exact" => Ok(G1Form::Exact),
            _ => Err(format!(
                "unknown G1 form '{s}': expected fit (the chapter's rational fit) or exact (the closed form it fits)"
            )),
        }
    }
}

/// Walter et al. 2007, eq. 25: `G1 = 2 / (1 + erf(a) + e^(−a²)/(a·√π))`
/// ([`math::erf`]); 1 from `a = 4` on, where it rounds to 1 in f32, and 0
/// at `a = 0` (grazing).
pub fn g1_exact(a: f32) -> f32 {
    if a >= 4.0 {
        return 1.0;
    }
    if !(a > 0.0) {
        return 0.0;
    }
    2.0 / (1.0 + math::erf(a) + math::exp(-(a * a)) / (a * SQRT_PI))
}

/// √π, for [`g1_exact`].
pub const SQRT_PI: f32 = 1.772_453_9;

/// The Phong NDF of exponent `alpha` (already clamped by [`PhongNdf::new`])
/// and the form of its Smith G1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhongNdf {
    pub alpha: f32,
    pub g1: G1Form,
}

impl PhongNdf {
    pub fn new(alpha: f32) -> Self {
        Self::with_g1(alpha, G1Form::Fit)
    }

    pub fn with_g1(alpha: f32, g1: G1Form) -> Self {
        Self {
            alpha: clamp_alpha(alpha),
            g1,
        }
    }

    /// Walter et al. 2007, eq. 30:
    /// `D(m) = χ⁺(m·N) · (α+2)/(2π) · (m·N)^α`.
    pub fn distribution(&self, n: Vec3, m: Vec3) -> f32 {
        let m_dot_n = m.dot(n);
        if m_dot_n <= 0.0 {
            return 0.0;
        }
        let sin2 = sin2_between(m, n);
        (self.alpha + 2.0) / (2.0 * PI) * pow_cos(m_dot_n, sin2, self.alpha)
    }

    /// Smith G1 through Walter et al. 2007's rational fit to the Beckmann
    /// G1 (eq. 27, with `a = sqrt(α/2 + 1) / tan θv`, §5.2):
    /// `G1 = χ⁺(v·m / v·N) · (3.535a + 2.181a²) / (1 + 2.276a + 2.577a²)`
    /// for `a < 1.6`, else 1; or, for [`G1Form::Exact`], the closed form
    /// [`g1_exact`]. `tan θv = sin/cos` with sin from the cross
    /// product; G1 = 1 at normal incidence and 0 for v below the surface or
    /// behind m.
    pub fn g1(&self, n: Vec3, v: Vec3, m: Vec3) -> f32 {
        let v_dot_n = v.dot(n);
        if v_dot_n <= 0.0 || v.dot(m) <= 0.0 {
            return 0.0;
        }
        let sin_v = sin2_between(v, n).sqrt();
        if sin_v == 0.0 {
            return 1.0;
        }
        let a = (0.5 * self.alpha + 1.0).sqrt() * v_dot_n.min(1.0) / sin_v;
        if self.g1 == G1Form::Exact {
            return g1_exact(a);
        }
        if a >= G1_FIT_LIMIT {
            return 1.0;
        }
        // Horner form: no sum of two products, which a GPU compiler may fuse.
        (a * (3.535 + 2.181 * a)) / (1.0 + a * (2.276 + 2.577 * a))
    }

    /// Smith's separable masking–shadowing, `G(L, V) = G1(L) · G1(V)`
    /// (the chapter's `GeometrySmith`; Walter et al. 2007, eq. 23).
    pub fn smith_g(&self, n: Vec3, l: Vec3, v: Vec3, m: Vec3) -> f32 {
        self.g1(n, l, m) * self.g1(n, v, m)
    }

    /// Solid-angle pdf of `L = reflect(V, m)` with m drawn from `D(m)(m·N)`:
    /// `D(m)·(m·N) / (4·|V·m|)`, the reflection Jacobian (Walter et al.
    /// 2007, eqs. 14 and 38).
    pub fn pdf_reflected(&self, n: Vec3, m: Vec3, v: Vec3) -> f32 {
        self.pdf_reflected_given_d(self.distribution(n, m), n, m, v)
    }

    /// [`Self::pdf_reflected`] with `d = D(m)` already evaluated.
    pub fn pdf_reflected_given_d(&self, d: f32, n: Vec3, m: Vec3, v: Vec3) -> f32 {
        let m_dot_n = m.dot(n);
        let v_dot_m = v.dot(m);
        if m_dot_n <= 0.0 || v_dot_m <= 0.0 {
            return 0.0;
        }
        d * m_dot_n / (4.0 * v_dot_m)
    }

    /// `sin²θm` of a microfacet normal drawn from `D(m)(m·N)` (Walter et
    /// al. 2007, eq. 35: `cos θm = ξ^{1/(α+2)}`), as
    /// `1 − ξ^{2/(α+2)} = −expm1(2/(α+2) · ln ξ)` for ξ in (0, 1]: exact to
    /// a few ULP for any alpha, where the literal form rounds cos θm to 1
    /// from alpha ≈ 1e4 on and the lobe collapses.
    pub fn sample_sin2(&self, xi: f32) -> f32 {
        let s = -math::expm1(2.0 / (self.alpha + 2.0) * math::log(xi));
        s.clamp(0.0, 1.0)
    }

    /// A microfacet normal drawn from `D(m)(m·N)` in `frame` (N its z) from
    /// two uniforms: `sin²θm` from [`Self::sample_sin2`] at `1 − u1`, `φ =
    /// 2π·u2`.
    pub fn sample_normal(&self, frame: &Frame, u1: f32, u2: f32) -> Vec3 {
        let sin2 = self.sample_sin2(1.0 - u1);
        let cos_t = (1.0 - sin2).sqrt();
        let sin_t = sin2.sqrt();
        let phi = 2.0 * PI * u2;
        let (sin_phi, cos_phi) = math::sin_cos(phi);
        frame.to_world(Vec3::new(sin_t * cos_phi, sin_t * sin_phi, cos_t))
    }
}
