//! The chapter's Cook–Torrance BRDF (`../shared/seed/mirrors-chapter.txt`):
//!
//! ```text
//! f·cos = (N·L)·Kd/π + D(m)·G(L,V)·F(L,m) / (4·max(N·V, ε)),   m = normalize(L+V)
//! ```
//!
//! with the Phong NDF `D`, Smith `G = G1(L)·G1(V)` from Walter et al. 2007's
//! rational fit, and Schlick's `F`. This is the reference that
//! `shaders/brdf.wgsl` mirrors function for function, in the same order of
//! operations; only `+ − × ÷ sqrt` and [`crate::math`] are used on the paths
//! the mirror must reproduce bit for bit.
//!
//! Numerical forms (the literal chapter code loses all accuracy for large
//! alpha in f32, and has 0/0 and pow(0,0) traps):
//! - `cos^α θ = exp(α/2 · log1p(−sin²θ))` with `sin²θ = |m × N|²` (and
//!   `exp(α · log cos θ)` towards the horizon);
//! - the sampler draws `sin²θm = −expm1(2/(α+2) · ln ξ)` instead of
//!   `cos θm = ξ^{1/(α+2)}`;
//! - alpha is clamped to [0, [`ALPHA_MAX`]].

use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};
use std::f32::consts::PI;

use crate::math;
use crate::sampling::{Frame, sample_cosine_hemisphere};

/// Largest Phong exponent the model distinguishes. Above it a lobe is this
/// one: 0.008° wide, a mirror at any resolution a user renders, and still
/// exact in f32 (peak D ≈ 1.6e7, sin θ ≈ 1e-4 resolved by f32 directions).
pub const ALPHA_MAX: f32 = 1.0e8;

/// The denominator clamp of the chapter's `EvalScattering`: `4·max(N·V, ε)`.
pub const NV_EPSILON: f32 = 1.0e-4;

/// Walter et al. 2007, eq. 27: the rational G1 fit is used for `a < 1.6`;
/// at and above it G1 = 1 (the fit reaches 0.99998 there, a step of 2e-5).
pub const G1_FIT_LIMIT: f32 = 1.6;

/// A material of the chapter: diffuse colour `kd`, specular colour at normal
/// incidence `ks` (Schlick's F0), Phong exponent `alpha` and emitted radiance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    pub kd: Vec3,
    pub ks: Vec3,
    pub alpha: f32,
    #[serde(default)]
    pub emission: Vec3,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            kd: Vec3::splat(0.5),
            ks: Vec3::ZERO,
            alpha: 1.0,
            emission: Vec3::ZERO,
        }
    }
}

impl Material {
    /// The alpha the BRDF uses: NaN and negatives become 0, values above
    /// [`ALPHA_MAX`] become `ALPHA_MAX`.
    pub fn alpha_clamped(&self) -> f32 {
        clamp_alpha(self.alpha)
    }

    /// Probability of choosing the diffuse lobe, `pd = |Kd| / (|Kd| + |Ks|)`
    /// (the chapter's `SampleBRDF`). `None` when both are black: nothing is
    /// scattered and the path ends (the literal form is 0/0).
    pub fn diffuse_probability(&self) -> Option<f32> {
        let lkd = self.kd.length();
        let s = lkd + self.ks.length();
        if s > 0.0 { Some(lkd / s) } else { None }
    }

    /// Whether a value a user or file gave is unusable: NaN/Inf or negative
    /// colours, alpha or emission. Returns the offending field.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let bad = |v: Vec3| !v.is_finite() || v.min_element() < 0.0;
        if bad(self.kd) {
            Some("kd")
        } else if bad(self.ks) {
            Some("ks")
        } else if !self.alpha.is_finite() || self.alpha < 0.0 {
            Some("alpha")
        } else if bad(self.emission) {
            Some("emission")
        } else {
            None
        }
    }
}

/// See [`Material::alpha_clamped`].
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

/// Phong NDF (Walter et al. 2007, eq. 30; the chapter's `DistributionPhong`):
/// `D(m) = χ⁺(m·N) · (α+2)/(2π) · (m·N)^α`.
pub fn distribution_phong(n: Vec3, m: Vec3, alpha: f32) -> f32 {
    let alpha = clamp_alpha(alpha);
    let m_dot_n = m.dot(n);
    if m_dot_n <= 0.0 {
        return 0.0;
    }
    let sin2 = sin2_between(m, n);
    (alpha + 2.0) / (2.0 * PI) * pow_cos(m_dot_n, sin2, alpha)
}

/// Smith G1 for the Phong NDF through Walter et al. 2007's rational fit to
/// the Beckmann G1 (eq. 27, with `a = sqrt(α/2 + 1) / tan θv`, §5.2):
/// `G1 = χ⁺(v·m / v·N) · (3.535a + 2.181a²) / (1 + 2.276a + 2.577a²)` for
/// `a < 1.6`, else 1. `tan θv = sin/cos` with sin from the cross product;
/// G1 = 1 at normal incidence and 0 for v below the surface or behind m.
pub fn geometry_phong_g1(n: Vec3, v: Vec3, m: Vec3, alpha: f32) -> f32 {
    let alpha = clamp_alpha(alpha);
    let v_dot_n = v.dot(n);
    if v_dot_n <= 0.0 || v.dot(m) <= 0.0 {
        return 0.0;
    }
    let sin_v = sin2_between(v, n).sqrt();
    if sin_v == 0.0 {
        return 1.0;
    }
    let a = (0.5 * alpha + 1.0).sqrt() * v_dot_n.min(1.0) / sin_v;
    if a >= G1_FIT_LIMIT {
        return 1.0;
    }
    // Horner form: no sum of two products, which a GPU compiler may fuse.
    (a * (3.535 + 2.181 * a)) / (1.0 + a * (2.276 + 2.577 * a))
}

/// Smith's separable masking–shadowing, `G(L, V) = G1(L) · G1(V)`
/// (the chapter's `GeometrySmith`; Walter et al. 2007, eq. 23).
pub fn geometry_smith(n: Vec3, l: Vec3, v: Vec3, m: Vec3, alpha: f32) -> f32 {
    geometry_phong_g1(n, l, m, alpha) * geometry_phong_g1(n, v, m, alpha)
}

/// Schlick 1994: `F = Ks + (1 − Ks)·(1 − |L·m|)^5`.
pub fn fresnel_schlick(l: Vec3, m: Vec3, ks: Vec3) -> Vec3 {
    let t = 1.0 - l.dot(m).abs().min(1.0);
    let t2 = t * t;
    let t5 = t2 * t2 * t;
    ks + (Vec3::ONE - ks) * t5
}

/// The half vector `m = normalize(L + V)`, or `None` where `|L + V|` is
/// too small to give a direction (L ≈ −V).
pub fn half_vector(l: Vec3, v: Vec3) -> Option<Vec3> {
    let h = l + v;
    let len2 = h.length_squared();
    if len2 > 1.0e-12 {
        Some(h / len2.sqrt())
    } else {
        None
    }
}

/// The two lobes of `f·cos`, kept apart for albedo tables and plots.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lobes {
    pub diffuse: Vec3,
    pub specular: Vec3,
}

impl Lobes {
    pub fn total(&self) -> Vec3 {
        self.diffuse + self.specular
    }
}

/// The chapter's `EvalScattering`, lobe by lobe: `(N·L)·Kd/π` and
/// `D·G·F / (4·max(N·V, ε))`. Zero when L or V is below the surface.
///
/// `Ks = 0` switches the specular lobe off (Schlick's F would still rise to
/// 1 at grazing): that is what a Lambertian material means, what the
/// Cornell reference requires, and what keeps eval consistent with the
/// sampler, which never picks the specular lobe when `|Ks| = 0`.
pub fn eval_scattering_lobes(n: Vec3, l: Vec3, v: Vec3, mat: &Material) -> Lobes {
    let n_dot_l = l.dot(n);
    let n_dot_v = v.dot(n);
    if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
        return Lobes::default();
    }
    let diffuse = n_dot_l * (mat.kd / PI);
    if mat.ks == Vec3::ZERO {
        return Lobes {
            diffuse,
            specular: Vec3::ZERO,
        };
    }
    let Some(m) = half_vector(l, v) else {
        return Lobes {
            diffuse,
            specular: Vec3::ZERO,
        };
    };
    let alpha = mat.alpha_clamped();
    let d = distribution_phong(n, m, alpha);
    let g = geometry_smith(n, l, v, m, alpha);
    let f = fresnel_schlick(l, m, mat.ks);
    let denom = 4.0 * n_dot_v.max(NV_EPSILON);
    Lobes {
        diffuse,
        specular: f * (d * g) / denom,
    }
}

/// `f(L, V)·(N·L)`, the chapter's `EvalScattering`.
pub fn eval_scattering(n: Vec3, l: Vec3, v: Vec3, mat: &Material) -> Vec3 {
    eval_scattering_lobes(n, l, v, mat).total()
}

/// Solid-angle pdf of the specular strategy: the NDF's pdf of m,
/// `D(m)·(m·N)`, times the reflection Jacobian `1 / (4·|V·m|)`
/// (Walter et al. 2007, eqs. 14 and 38).
pub fn pdf_specular(n: Vec3, m: Vec3, v: Vec3, alpha: f32) -> f32 {
    let m_dot_n = m.dot(n);
    let v_dot_m = v.dot(m);
    if m_dot_n <= 0.0 || v_dot_m <= 0.0 {
        return 0.0;
    }
    distribution_phong(n, m, alpha) * m_dot_n / (4.0 * v_dot_m)
}

/// The chapter's `pdfBrdf`: the mixture `pd·(N·L)/π + (1 − pd)·D(m)(m·N)/(4 V·m)`
/// in solid angle. It is 0 where [`sample_brdf`] never goes: L below the
/// surface, `|L + V| ≈ 0`, m behind N, or a black material. It is *not*
/// renormalised for the specular samples that [`sample_brdf`] rejects, so
/// its integral over the sphere is the probability of a valid sample.
///
/// Conditioning: near grazing the half vector of L and V amplifies an error
/// in |V| (or |L|) by 1/(2 N·V); with f32 unit vectors (|V| − 1 up to 3e-8)
/// the pdf of a needle lobe (α = 1e6) at θV = 89.9° is then uncertain by
/// ~1%. [`eval_scattering`] shares the same half vector, so the sample
/// weight `f/p` (where D cancels) is unaffected.
pub fn pdf_brdf(n: Vec3, l: Vec3, v: Vec3, mat: &Material) -> f32 {
    let Some(pd) = mat.diffuse_probability() else {
        return 0.0;
    };
    let n_dot_l = l.dot(n);
    if n_dot_l <= 0.0 || v.dot(n) <= 0.0 {
        return 0.0;
    }
    let p_diffuse = n_dot_l / PI;
    let p_specular = match half_vector(l, v) {
        Some(m) => pdf_specular(n, m, v, mat.alpha_clamped()),
        None => 0.0,
    };
    pd * p_diffuse + (1.0 - pd) * p_specular
}

/// Which lobe [`sample_brdf`] drew from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lobe {
    Diffuse,
    Specular,
}

/// A direction drawn by [`sample_brdf`]: `weight = eval_scattering / pdf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrdfSample {
    pub l: Vec3,
    pub pdf: f32,
    pub weight: Vec3,
    pub lobe: Lobe,
}

/// `sin²θm` of a microfacet normal drawn from the Phong NDF's
/// `D(m)(m·N)` (Walter et al. 2007, eq. 35: `cos θm = ξ^{1/(α+2)}`), as
/// `1 − ξ^{2/(α+2)} = −expm1(2/(α+2) · ln ξ)` for ξ in (0, 1]: exact to a
/// few ULP for any alpha, where the literal form rounds cos θm to 1 from
/// alpha ≈ 1e4 on and the lobe collapses.
pub fn sample_phong_sin2(xi: f32, alpha: f32) -> f32 {
    let alpha = clamp_alpha(alpha);
    let s = -math::expm1(2.0 / (alpha + 2.0) * math::log(xi));
    s.clamp(0.0, 1.0)
}

/// The chapter's `SampleBRDF`, with `u` three uniforms in [0, 1): chooses
/// the diffuse lobe with probability `pd`, else draws m from the Phong NDF
/// and reflects V about it (`L = 2(V·m)m − V`). A specular draw with
/// `V·m ≤ 0` or `L·N ≤ 0` is *invalid*: it returns `None` (zero
/// contribution, no resampling), the one unbiased treatment, and the reason
/// [`pdf_brdf`] integrates to less than 1. `None` also for a black material
/// and for V below the surface.
pub fn sample_brdf(n: Vec3, v: Vec3, mat: &Material, u: [f32; 3]) -> Option<BrdfSample> {
    let pd = mat.diffuse_probability()?;
    if v.dot(n) <= 0.0 {
        return None;
    }
    let frame = Frame::from_normal(n);
    let (l, lobe) = if u[0] < pd {
        (
            frame.to_world(sample_cosine_hemisphere(u[1], u[2])),
            Lobe::Diffuse,
        )
    } else {
        let sin2 = sample_phong_sin2(1.0 - u[1], mat.alpha);
        let cos_t = (1.0 - sin2).sqrt();
        let sin_t = sin2.sqrt();
        let phi = 2.0 * PI * u[2];
        let m = frame.to_world(Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t));
        let v_dot_m = v.dot(m);
        if v_dot_m <= 0.0 {
            return None;
        }
        (2.0 * v_dot_m * m - v, Lobe::Specular)
    };
    if l.dot(n) <= 0.0 {
        return None;
    }
    let pdf = pdf_brdf(n, l, v, mat);
    if !(pdf > 0.0 && pdf.is_finite()) {
        return None;
    }
    let weight = eval_scattering(n, l, v, mat) / pdf;
    if !weight.is_finite() {
        return None;
    }
    Some(BrdfSample {
        l,
        pdf,
        weight,
        lobe,
    })
}

/// Directional albedo `∫ f·cos dL` of each lobe for view angle `theta_v`
/// (radians from N), estimated with [`sample_brdf`] from `samples` draws of
/// a fixed-seed stream (sums in f64). Returns the mean of each lobe and the
/// standard error of the total.
pub fn directional_albedo(mat: &Material, theta_v: f32, samples: u32, seed: u32) -> (Lobes, Vec3) {
    let n = Vec3::Z;
    let v = Vec3::new(theta_v.sin(), 0.0, theta_v.cos()).normalize();
    let (mut sd, mut ss, mut s2) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for i in 0..samples {
        let mut rng = crate::rng::SampleStream::new(seed, i, 0);
        let u = [rng.next_f32(), rng.next_f32(), rng.next_f32()];
        if let Some(s) = sample_brdf(n, v, mat, u) {
            let lobes = eval_scattering_lobes(n, s.l, v, mat);
            let d = (lobes.diffuse / s.pdf).as_dvec3();
            let sp = (lobes.specular / s.pdf).as_dvec3();
            sd += d;
            ss += sp;
            s2 += (d + sp) * (d + sp);
        }
    }
    let n_s = f64::from(samples.max(2));
    let mean = Lobes {
        diffuse: (sd / n_s).as_vec3(),
        specular: (ss / n_s).as_vec3(),
    };
    let m = (sd + ss) / n_s;
    let var = (s2 / n_s - m * m).max(DVec3::ZERO) * (n_s / (n_s - 1.0));
    (mean, (var / n_s).map(f64::sqrt).as_vec3())
}
