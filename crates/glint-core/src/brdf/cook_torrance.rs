//! The chapter's Cook–Torrance model (`../shared/seed/mirrors-chapter.txt`):
//!
//! ```text
//! f·cos = (N·L)·Kd/π + D(m)·G(L,V)·F(L,m) / (4·max(N·V, ε)),   m = normalize(L+V)
//! ```
//!
//! with the Phong NDF `D` and Smith `G` of [`PhongNdf`], and Schlick's `F`.
//! Sampled as the chapter's `SampleBRDF`: the diffuse lobe with probability
//! `pd = |Kd| / (|Kd| + |Ks|)`, else a microfacet normal from the NDF,
//! reflected; the pdf is the mixture. Mirrored by `shaders/brdf_cook_torrance.wgsl`
//! (`CookTorrance::eval_lobes` ↔ `cook_torrance_eval_lobes`, and so on); only
//! `+ − × ÷ sqrt` and [`crate::math`] are used on the paths the mirror must
//! reproduce bit for bit.
//!
//! | parameter | range | meaning |
//! | --- | --- | --- |
//! | `alpha` | 0 … 1e8, log | Phong exponent: 0 rough, 1e8 a mirror |
//! | `kd` | colour ≥ 0 | diffuse albedo (Lambertian lobe) |
//! | `ks` | colour ≥ 0 | specular colour at normal incidence (Schlick's F0) |

use glam::Vec3;
use std::f32::consts::PI;

use super::params::{Param, ParamKind, ParamMut, ParamValue, Scale};
use super::phong::{ALPHA_MAX, G1Form, PhongNdf, clamp_alpha};
use super::{BsdfContext, BsdfFlags, BsdfSample, Lobes, half_vector, reflected_sample};
use crate::sampling::{Frame, sample_cosine_hemisphere};

/// The denominator clamp of the chapter's `EvalScattering`: `4·max(N·V, ε)`.
pub const NV_EPSILON: f32 = 1.0e-4;

/// Diffuse colour `kd`, specular colour at normal incidence `ks` (Schlick's
/// F0) and Phong exponent `alpha`; `g1` is the trace's G1 form (not a
/// material parameter: [`Self::in_context`] stamps the trace's on each
/// hit's BSDF, as the GPU's `G1_FORM` override does).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CookTorrance {
    pub kd: Vec3,
    pub ks: Vec3,
    pub alpha: f32,
    pub g1: G1Form,
}

/// The parameters, in the order of [`CookTorrance::values`]: they name the
/// TOML keys, `glint brdf`'s flags and the inspector's widgets.
pub const PARAMS: &[Param] = &[
    Param {
        name: "alpha",
        label: "alpha (Phong exponent)",
        kind: ParamKind::Scalar {
            default: 1.0,
            min: 0.0,
            max: ALPHA_MAX,
            scale: Scale::Log,
        },
        doc: "Phong exponent (0 = rough … 1e8 = mirror; larger values clamp).",
    },
    Param {
        name: "kd",
        label: "Kd",
        kind: ParamKind::Colour { default: [0.0; 3] },
        doc: "Diffuse colour Kd, linear RGB.",
    },
    Param {
        name: "ks",
        label: "Ks",
        kind: ParamKind::Colour { default: [0.0; 3] },
        doc: "Specular colour at normal incidence Ks (Schlick's F0), linear RGB.",
    },
];

impl Default for CookTorrance {
    fn default() -> Self {
        Self::from_values(&super::params::defaults(PARAMS))
    }
}

impl CookTorrance {
    /// Values in [`PARAMS`] order.
    pub fn values(&self) -> Vec<ParamValue> {
        vec![
            ParamValue::Scalar(self.alpha),
            ParamValue::Colour(self.kd),
            ParamValue::Colour(self.ks),
        ]
    }

    /// Mutable values in [`PARAMS`] order.
    pub fn values_mut(&mut self) -> Vec<ParamMut<'_>> {
        vec![
            ParamMut::Scalar(&mut self.alpha),
            ParamMut::Colour(&mut self.kd),
            ParamMut::Colour(&mut self.ks),
        ]
    }

    fn from_values(values: &[ParamValue]) -> Self {
        let mut m = Self {
            kd: Vec3::ZERO,
            ks: Vec3::ZERO,
            alpha: 0.0,
            g1: G1Form::Fit,
        };
        for (slot, v) in m.values_mut().into_iter().zip(values) {
            slot.set(*v);
        }
        m
    }

    /// The model under the trace's context: its G1 form.
    pub fn in_context(self, ctx: &BsdfContext) -> Self {
        Self { g1: ctx.g1, ..self }
    }

    /// Its lobes: diffuse reflection where `Kd ≠ 0`, glossy reflection
    /// where `Ks ≠ 0`; a lone Phong lobe at or above the context's
    /// near-mirror alpha counts as specular. A black material has none.
    pub fn lobes(&self, ctx: &BsdfContext) -> BsdfFlags {
        let near_mirror = ctx.near_mirror_alpha > 0.0 && self.alpha >= ctx.near_mirror_alpha;
        BsdfFlags::reflection(self.kd != Vec3::ZERO, self.ks != Vec3::ZERO, near_mirror)
    }

    /// The alpha the BRDF uses (see [`clamp_alpha`]).
    pub fn alpha_clamped(&self) -> f32 {
        clamp_alpha(self.alpha)
    }

    /// Probability of choosing the diffuse lobe, `pd = |Kd| / (|Kd| + |Ks|)`
    /// (the chapter's `SampleBRDF`). `None` when both are black: nothing is
    /// scattered and the path ends (the literal form is 0/0).
    #[inline]
    pub fn diffuse_probability(&self) -> Option<f32> {
        let lkd = self.kd.length();
        let s = lkd + self.ks.length();
        if s > 0.0 { Some(lkd / s) } else { None }
    }

    /// The chapter's `EvalScattering`, lobe by lobe: `(N·L)·Kd/π` and
    /// `D·G·F / (4·max(N·V, ε))`. Zero when L or V is below the surface.
    ///
    /// `Ks = 0` switches the specular lobe off (Schlick's F would still rise
    /// to 1 at grazing): that is what a Lambertian material means, what the
    /// Cornell reference requires, and what keeps eval consistent with the
    /// sampler, which never picks the specular lobe when `|Ks| = 0`.
    pub fn eval_lobes(&self, n: Vec3, l: Vec3, v: Vec3) -> Lobes {
        self.eval_pdf_parts::<true, false>(n, l, v).0
    }

    /// The chapter's `pdfBrdf`: the mixture
    /// `pd·(N·L)/π + (1 − pd)·D(m)(m·N)/(4 V·m)` in solid angle. It is 0
    /// where [`Self::sample`] never goes: L below the surface, `|L + V| ≈ 0`,
    /// m behind N, or a black material. It is *not* renormalised for the
    /// specular samples that the sampler rejects, so its integral over the
    /// sphere is the probability of a valid sample.
    ///
    /// Conditioning: near grazing the half vector of L and V amplifies an
    /// error in |V| (or |L|) by 1/(2 N·V); with f32 unit vectors (|V| − 1
    /// up to 3e-8) the pdf of a needle lobe (α = 1e6) at θV = 89.9° is then
    /// uncertain by ~1%. The eval shares the same half vector, so the sample
    /// weight `f/p` (where D cancels) is unaffected.
    #[inline]
    pub fn pdf(&self, n: Vec3, l: Vec3, v: Vec3) -> f32 {
        self.eval_pdf_parts::<false, true>(n, l, v).1
    }

    /// [`Self::eval_lobes`] and [`Self::pdf`] together, sharing the half
    /// vector and `D` (Mitsuba 3's `eval_pdf`): bit for bit the values of
    /// the two (`tests::eval_pdf_is_eval_and_pdf`). `D` is skipped where
    /// neither needs it (`Ks = 0` makes `pd = 1` exactly, so the specular
    /// pdf term is `0 · p`).
    #[inline]
    pub fn eval_pdf_lobes(&self, n: Vec3, l: Vec3, v: Vec3) -> (Lobes, f32) {
        self.eval_pdf_parts::<true, true>(n, l, v)
    }

    /// The one body of eval, pdf and eval+pdf (`cook_torrance_eval_pdf_lobes`
    /// in WGSL): `EVAL` and `PDF` only skip the work of the part not asked
    /// for (returned as 0), so each part has the same value in all three.
    #[inline(always)]
    fn eval_pdf_parts<const EVAL: bool, const PDF: bool>(
        &self,
        n: Vec3,
        l: Vec3,
        v: Vec3,
    ) -> (Lobes, f32) {
        let n_dot_l = l.dot(n);
        let n_dot_v = v.dot(n);
        if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
            return (Lobes::default(), 0.0);
        }
        let diffuse = n_dot_l * (self.kd / PI);
        // A black material scatters nothing; eval alone needs no pd for
        // that (both of its lobes are then 0 anyway).
        let pd = if PDF {
            match self.diffuse_probability() {
                Some(pd) => pd,
                None => return (Lobes::default(), 0.0),
            }
        } else {
            0.0
        };
        let p_diffuse = n_dot_l / PI;
        let diffuse_only = (
            Lobes {
                diffuse,
                specular: Vec3::ZERO,
            },
            pd * p_diffuse,
        );
        if self.ks == Vec3::ZERO {
            return diffuse_only;
        }
        let Some(m) = half_vector(l, v) else {
            return diffuse_only;
        };
        let ndf = PhongNdf::with_g1(self.alpha, self.g1);
        let d = ndf.distribution(n, m);
        let specular = if EVAL {
            let g = ndf.smith_g(n, l, v, m);
            let f = fresnel_schlick(l, m, self.ks);
            let denom = 4.0 * n_dot_v.max(NV_EPSILON);
            f * (d * g) / denom
        } else {
            Vec3::ZERO
        };
        let pdf = if PDF {
            let p_specular = ndf.pdf_reflected_given_d(d, n, m, v);
            pd * p_diffuse + (1.0 - pd) * p_specular
        } else {
            0.0
        };
        (Lobes { diffuse, specular }, pdf)
    }

    /// The chapter's `SampleBRDF`, with `u` three uniforms in [0, 1):
    /// chooses the diffuse lobe with probability `pd`, else draws m from the
    /// Phong NDF and reflects V about it (`L = 2(V·m)m − V`). A specular
    /// draw with `V·m ≤ 0` or `L·N ≤ 0` is *invalid*: it returns `None`
    /// (zero contribution, no resampling), the one unbiased treatment, and
    /// the reason [`Self::pdf`] integrates to less than 1. `None` also for a
    /// black material and for V below the surface.
    pub fn sample(&self, n: Vec3, v: Vec3, u: [f32; 3]) -> Option<BsdfSample> {
        let pd = self.diffuse_probability()?;
        if v.dot(n) <= 0.0 {
            return None;
        }
        let frame = Frame::from_normal(n);
        let (l, flags) = if u[0] < pd {
            (
                frame.to_world(sample_cosine_hemisphere(u[1], u[2])),
                BsdfFlags::DIFFUSE_REFLECTION,
            )
        } else {
            let m = PhongNdf::new(self.alpha).sample_normal(&frame, u[1], u[2]);
            let v_dot_m = v.dot(m);
            if v_dot_m <= 0.0 {
                return None;
            }
            (2.0 * v_dot_m * m - v, BsdfFlags::GLOSSY_REFLECTION)
        };
        if l.dot(n) <= 0.0 {
            return None;
        }
        reflected_sample(l, self.eval_pdf_lobes(n, l, v), flags)
    }
}

/// Schlick 1994: `F = Ks + (1 − Ks)·(1 − |L·m|)^5`.
pub fn fresnel_schlick(l: Vec3, m: Vec3, ks: Vec3) -> Vec3 {
    let t = 1.0 - l.dot(m).abs().min(1.0);
    let t2 = t * t;
    let t5 = t2 * t2 * t;
    ks + (Vec3::ONE - ks) * t5
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SampleStream;

    /// The lobes and pdf exactly as the chapter's separate `EvalScattering`
    /// and `pdfBrdf` compute them (each with its own half vector and `D`).
    fn separate(ct: &CookTorrance, n: Vec3, l: Vec3, v: Vec3) -> (Lobes, f32) {
        let (n_dot_l, n_dot_v) = (l.dot(n), v.dot(n));
        if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
            return (Lobes::default(), 0.0);
        }
        let diffuse = n_dot_l * (ct.kd / PI);
        let ndf = PhongNdf::with_g1(ct.alpha, ct.g1);
        let specular = match half_vector(l, v) {
            Some(m) if ct.ks != Vec3::ZERO => {
                fresnel_schlick(l, m, ct.ks) * (ndf.distribution(n, m) * ndf.smith_g(n, l, v, m))
                    / (4.0 * n_dot_v.max(NV_EPSILON))
            }
            _ => Vec3::ZERO,
        };
        let pdf = match ct.diffuse_probability() {
            None => 0.0,
            Some(pd) => {
                let p_specular = half_vector(l, v).map_or(0.0, |m| ndf.pdf_reflected(n, m, v));
                pd * (n_dot_l / PI) + (1.0 - pd) * p_specular
            }
        };
        (Lobes { diffuse, specular }, pdf)
    }

    /// The combined eval+pdf changes no bit of either, over coloured,
    /// diffuse, black and pure-specular materials at every alpha decade and
    /// random directions (both hemispheres). Breaking the sharing (e.g.
    /// reusing D for the wrong m, or dropping `(1 − pd)`) fails here.
    #[test]
    fn eval_pdf_is_eval_and_pdf() {
        let mats = [
            (Vec3::new(0.8, 0.5, 0.2), Vec3::new(0.04, 0.3, 0.9)),
            (Vec3::new(0.8, 0.5, 0.2), Vec3::ZERO),
            (Vec3::ZERO, Vec3::new(0.9, 0.6, 0.3)),
            (Vec3::ZERO, Vec3::ZERO),
        ];
        let mut checked = 0;
        for alpha in [0.0, 1e-6, 1.0, 30.0, 1e3, 1e5, 1e8, 1e9] {
            for (kd, ks) in mats {
                let ct = CookTorrance {
                    kd,
                    ks,
                    alpha,
                    g1: G1Form::Fit,
                };
                for i in 0..2000 {
                    let mut r = SampleStream::new(5, i, 0);
                    let mut dir = || {
                        let z = 2.0 * r.next_f32() - 1.0;
                        let phi = 2.0 * PI * r.next_f32();
                        let s = (1.0 - z * z).max(0.0).sqrt();
                        Vec3::new(s * phi.cos(), s * phi.sin(), z)
                    };
                    let (l, v) = (dir(), dir());
                    let (got, want) = (
                        ct.eval_pdf_lobes(Vec3::Z, l, v),
                        separate(&ct, Vec3::Z, l, v),
                    );
                    assert_eq!(
                        got.0.diffuse.to_array().map(f32::to_bits),
                        want.0.diffuse.to_array().map(f32::to_bits),
                        "{ct:?} {l} {v}"
                    );
                    assert_eq!(
                        got.0.specular.to_array().map(f32::to_bits),
                        want.0.specular.to_array().map(f32::to_bits),
                        "{ct:?} {l} {v}"
                    );
                    assert_eq!(got.1.to_bits(), want.1.to_bits(), "{ct:?} {l} {v}");
                    checked += usize::from(got.1 > 0.0);
                }
            }
        }
        // Both directions up in 1/4 of the 64 000 draws, a black material in
        // 1/4 of those: ~12 000, fewer where a needle lobe has no density
        // (measured 10 270). The bound says the sweep is not vacuous.
        assert!(checked > 9_000, "only {checked} inputs had a non-zero pdf");
    }

    /// The lobes by hand: Kd gives diffuse reflection, Ks glossy
    /// reflection; under the near-mirror rule (alpha ≥ 1000 here) a lone
    /// Phong lobe is specular, and its samples are flagged specular by the
    /// BSDF, while one beside a diffuse lobe stays glossy (light sampling
    /// still pays there). Drawn lobes carry η = 1. Swapping a flag, or
    /// applying the rule with Kd ≠ 0, fails here.
    #[test]
    fn lobes_follow_the_parameters_and_the_near_mirror_rule() {
        use crate::brdf::{Bsdf, BsdfContext, Model};
        let rule = BsdfContext {
            near_mirror_alpha: 1000.0,
            ..BsdfContext::default()
        };
        let (c, z) = (Vec3::new(0.6, 0.3, 0.1), Vec3::ZERO);
        let lobes = |kd, ks, alpha, ctx: &BsdfContext| {
            let ct = CookTorrance {
                kd,
                ks,
                alpha,
                g1: G1Form::Fit,
            };
            ct.lobes(ctx)
        };
        let off = BsdfContext::default();
        let plastic = BsdfFlags::DIFFUSE_REFLECTION | BsdfFlags::GLOSSY_REFLECTION;
        assert_eq!(lobes(c, c, 1e4, &off), plastic);
        assert_eq!(lobes(c, z, 1e4, &rule), BsdfFlags::DIFFUSE_REFLECTION);
        assert_eq!(lobes(z, c, 999.0, &rule), BsdfFlags::GLOSSY_REFLECTION);
        assert_eq!(lobes(z, c, 1000.0, &rule), BsdfFlags::SPECULAR_REFLECTION);
        assert_eq!(lobes(z, c, 1e4, &off), BsdfFlags::GLOSSY_REFLECTION);
        assert_eq!(lobes(c, c, 1e4, &rule), plastic);
        assert_eq!(lobes(z, z, 1.0, &off), BsdfFlags::EMPTY);
        assert_eq!(lobes(z, z, 1e4, &rule), BsdfFlags::EMPTY);

        let v = Vec3::new(0.3, 0.0, 1.0).normalize();
        let drawn = |kd, ks, ctx: &BsdfContext| {
            let bsdf = Bsdf::new(
                Model::CookTorrance(CookTorrance {
                    kd,
                    ks,
                    alpha: 1e4,
                    g1: G1Form::Exact,
                }),
                ctx,
            );
            let mut seen = Vec::new();
            for i in 0..64 {
                let mut r = SampleStream::new(9, i, 0);
                let u = [r.next_f32(), r.next_f32(), r.next_f32()];
                if let Some(s) = bsdf.sample(Vec3::Z, v, u) {
                    assert_eq!(s.eta, 1.0);
                    if !seen.contains(&s.flags) {
                        seen.push(s.flags);
                    }
                }
            }
            seen.sort_by_key(|f| f.0);
            seen
        };
        assert_eq!(drawn(z, c, &rule), [BsdfFlags::SPECULAR_REFLECTION]);
        assert_eq!(drawn(z, c, &off), [BsdfFlags::GLOSSY_REFLECTION]);
        assert_eq!(
            drawn(c, c, &rule),
            [BsdfFlags::DIFFUSE_REFLECTION, BsdfFlags::GLOSSY_REFLECTION]
        );
        // The context's G1 form reaches the model.
        let bsdf = Bsdf::new(
            Model::CookTorrance(CookTorrance::default()),
            &BsdfContext {
                g1: G1Form::Exact,
                ..off
            },
        );
        assert_eq!(bsdf.model().as_cook_torrance().unwrap().g1, G1Form::Exact);
    }

    /// The declared defaults are the TOML defaults the loaders used before
    /// the parameter list existed.
    #[test]
    fn defaults_come_from_the_parameter_list() {
        let d = CookTorrance::default();
        assert_eq!((d.kd, d.ks, d.alpha), (Vec3::ZERO, Vec3::ZERO, 1.0));
        assert_eq!(PARAMS.len(), d.values().len());
        for (p, v) in PARAMS.iter().zip(d.values()) {
            assert_eq!(p.kind.default(), v, "{}", p.name);
        }
    }
}
