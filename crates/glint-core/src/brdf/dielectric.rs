//! A rough dielectric interface with the chapter's Phong NDF: glass, water
//! or amber, reflecting and refracting (Walter et al. 2007, "Microfacet
//! Models for Refraction through Rough Surfaces", the paper the chapter's
//! G1 fit comes from). With `η = η_t/η_i` the relative index across the
//! interface seen from V (the material's `ior` where V is outside, its
//! reciprocal inside: [`RoughDielectric::entering`]):
//!
//! ```text
//! reflection (N·L > 0):    f·cos = F(V·h)·D(h)·G / (4·N·V),            h = normalize(L + V)
//! transmission (N·L < 0):  f·cos = T·|V·h|·|L·h|·(1 − F(V·h))·D(h)·G / (N·V·(V·h + η·L·h)²),
//!                          h = ±normalize(V + η·L) (towards N)
//! ```
//!
//! with `F` the exact dielectric Fresnel [`fresnel_dielectric`] (1 past the
//! critical angle), `G = G1(V)·G1(L)` the chapter's Smith G1 about `h`
//! (`L` seen from below for transmission), `T` the transmittance tint.
//! The transmitted radiance carries pbrt-v4's `TransportMode::Radiance`
//! scale `1/η²`, which cancels Walter's `η²` (eq. 21). Sampled by drawing
//! `h` from `D(h)·(h·N)` and reflecting with probability `F(V·h)`, else
//! refracting; the pdf is `F·D·(h·N)/(4·V·h)` or `(1 − F)·D·(h·N)·η²·|L·h|
//! / (V·h + η·L·h)²` (Walter eqs. 38, 14 and 17).
//!
//! At `alpha ≥` [`ALPHA_MAX`] the interface is smooth: a specular pair
//! (eval and pdf 0, samples carry the lobe's probability), reflected with
//! probability `F(N·V)`, else refracted by Snell's law with weight `T/η²`.
//! Mirrored by `shaders/brdf_dielectric.wgsl`, function for function.
//!
//! | parameter | range | meaning |
//! | --- | --- | --- |
//! | `alpha` | 0 … 1e8 | Phong exponent of the interface's roughness (1e8: smooth) |
//! | `ior` | 1.01 … 4 | index of refraction inside (the side the normal points away from) |
//! | `transmittance` | colour ≥ 0 | tint of the refracted light |
//! | `attenuation_color` | colour in [0, 1] | the colour white light keeps after `attenuation_distance` inside |
//! | `attenuation_distance` | > 0 | that distance, in scene units |
//!
//! The inside absorbs by Beer–Lambert, `σ = −ln(attenuation_color) /
//! attenuation_distance` per channel ([`RoughDielectric::absorption`]), as
//! KHR_materials_volume defines it; the integrator attenuates the path
//! segments inside by `e^{−σ·t}`.
//!
//! The same interface serves glTF's transmission ([`super::GltfPbr`]) with
//! glTF's GGX distribution in place of the chapter's Phong
//! ([`Microfacet`]; `D(h)·(h·N)` sampled alike), and, thin-walled
//! (KHR_materials_volume's thickness 0), without bending: the transmitted
//! direction is the reflected one mirrored through the surface's plane,
//! `L = R − 2(R·N)N`, weighed by `1 − F` with no radiance scale.

use glam::Vec3;

use super::ggx::{GGX_ALPHA_MIN, GgxNdf};
use super::params::{Param, ParamKind, ParamMut, ParamValue, Scale};
use super::phong::{ALPHA_MAX, G1Form, PhongNdf, clamp_alpha};
use super::{BsdfContext, BsdfFlags, BsdfSample, Lobes, half_vector, scattered_sample};
use crate::sampling::Frame;

/// The rough dielectric's parameters; `g1` is the trace's (as
/// [`super::CookTorrance::g1`]) and `entering` the hit's (stamped by
/// [`super::Bsdf::at_hit`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDielectric {
    pub alpha: f32,
    pub ior: f32,
    pub transmittance: Vec3,
    pub attenuation_color: Vec3,
    pub attenuation_distance: f32,
    pub g1: G1Form,
    /// The distribution `alpha` is the width of: the chapter's Phong
    /// (exponent, the model "dielectric") or glTF's GGX (α, glTF's
    /// transmission). Not a parameter.
    pub microfacet: MicrofacetKind,
    /// Thin-walled: light crosses without bending (glTF's transmission
    /// without a volume). Not a parameter.
    pub thin: bool,
    /// V is outside (on the side the geometric normal points to): the
    /// light crosses into the material, `η = ior`; else `η = 1/ior`. Not
    /// a material parameter: the payload carries it at [`ENTERING_WORD`].
    pub entering: bool,
}

/// Where [`RoughDielectric::entering`] sits in the GPU material's payload,
/// past the parameters (`DIELECTRIC_ENTERING_WORD` in
/// `shaders/common.wgsl`): 1 entering, 0 leaving.
pub const ENTERING_WORD: usize = 9;

/// The smallest `ior`: an index-matched interface (1) is no interface.
pub const IOR_MIN: f32 = 1.01;

pub const PARAMS: &[Param] = &[
    Param {
        name: "alpha",
        label: "alpha (Phong exponent)",
        kind: ParamKind::Scalar {
            default: ALPHA_MAX,
            min: 0.0,
            max: ALPHA_MAX,
            scale: Scale::Log,
        },
        doc: "Phong exponent of the interface (0 = rough … 1e8 = smooth glass; larger values clamp).",
    },
    Param {
        name: "ior",
        label: "ior",
        kind: ParamKind::Scalar {
            default: 1.5,
            min: IOR_MIN,
            max: 4.0,
            scale: Scale::Linear,
        },
        doc: "Index of refraction of the inside (glass 1.5, water 1.33, amber 1.55).",
    },
    Param {
        name: "transmittance",
        label: "transmittance",
        kind: ParamKind::Colour { default: [1.0; 3] },
        doc: "Tint of the refracted light, linear RGB (1: clear).",
    },
    ATTENUATION_COLOR,
    ATTENUATION_DISTANCE,
];

/// The volume's attenuation colour, declared once for every model with a
/// volume (this one and glTF's glass).
pub const ATTENUATION_COLOR: Param = Param {
    name: "attenuation_color",
    label: "attenuation colour",
    kind: ParamKind::Colour { default: [1.0; 3] },
    doc: "Colour white light keeps after attenuation_distance inside the volume, linear RGB (1: no absorption; Beer–Lambert, KHR_materials_volume).",
};

/// The distance [`ATTENUATION_COLOR`] is measured at.
pub const ATTENUATION_DISTANCE: Param = Param {
    name: "attenuation_distance",
    label: "attenuation distance",
    kind: ParamKind::Scalar {
        default: 1.0,
        min: ATTENUATION_DISTANCE_MIN,
        max: ATTENUATION_DISTANCE_MAX,
        scale: Scale::Log,
    },
    doc: "Distance inside the volume, in scene units, after which light keeps attenuation_color.",
};

/// The shortest attenuation distance: a parameter the user gives, kept
/// clear of 0 (where `σ = −ln c / d` is not a number).
pub const ATTENUATION_DISTANCE_MIN: f32 = 1.0e-6;
/// The longest: beyond it a volume's absorption is below f32's resolution
/// over any scene's size, and the parameter is treated as it.
pub const ATTENUATION_DISTANCE_MAX: f32 = 1.0e6;

/// Beer–Lambert's absorption coefficient of a volume whose light keeps
/// `colour` after `distance`, `σ = −ln(c)/d` per channel (KHR_materials_volume),
/// with `c` held to [0, 1] and `d` to [`ATTENUATION_DISTANCE_MIN`,
/// `ATTENUATION_DISTANCE_MAX`]: 0 for white, `f32::MAX` for a black
/// channel. Mirrored by `absorption_of_attenuation` in WGSL.
pub fn absorption_of_attenuation(colour: Vec3, distance: f32) -> Vec3 {
    let d = distance.clamp(ATTENUATION_DISTANCE_MIN, ATTENUATION_DISTANCE_MAX);
    let sigma = |c: f32| {
        if c >= 1.0 {
            0.0
        } else if c > 0.0 {
            -crate::math::log(c) / d
        } else {
            f32::MAX
        }
    };
    Vec3::new(sigma(colour.x), sigma(colour.y), sigma(colour.z))
}

/// The fraction of light Beer–Lambert leaves after a distance `t` through
/// absorption `sigma`, `e^{−σ·t}` per channel (1 where σ = 0, at any t,
/// and 0 where σ > 0 and t is infinite). Mirrored by `beer_lambert` in
/// WGSL.
pub fn beer_lambert(sigma: Vec3, t: f32) -> Vec3 {
    let f = |s: f32| {
        if s > 0.0 {
            crate::math::exp(-(s * t))
        } else {
            1.0
        }
    };
    Vec3::new(f(sigma.x), f(sigma.y), f(sigma.z))
}

/// The microfacet distribution of a [`RoughDielectric`] (`alpha` its
/// width): its `D`, the Smith `G1` of a direction about a microfacet, and
/// the draw of a microfacet normal from `D(m)·(m·N)`.
/// Its tags are `MICROFACET_PHONG` and `MICROFACET_GGX` in WGSL.
#[repr(u32)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MicrofacetKind {
    /// The chapter's Phong NDF with its G1 ([`PhongNdf`]).
    #[default]
    Phong = 0,
    /// glTF's GGX with its separable Smith G1 ([`GgxNdf`]).
    Ggx = 1,
}

impl Default for RoughDielectric {
    fn default() -> Self {
        let mut m = Self {
            alpha: 0.0,
            ior: 0.0,
            transmittance: Vec3::ZERO,
            attenuation_color: Vec3::ZERO,
            attenuation_distance: 0.0,
            g1: G1Form::Fit,
            microfacet: MicrofacetKind::Phong,
            thin: false,
            entering: true,
        };
        for (slot, v) in m
            .values_mut()
            .into_iter()
            .zip(super::params::defaults(PARAMS))
        {
            slot.set(v);
        }
        m
    }
}

/// The exact Fresnel reflectance of a dielectric interface for unpolarised
/// light arriving at `cos_i > 0` from the side of index 1 to the side of
/// index `eta`: `(r_s² + r_p²)/2` with `r_s = (cos_i − η·cos_t)/(cos_i +
/// η·cos_t)`, `r_p = (η·cos_i − cos_t)/(η·cos_i + cos_t)` and Snell's
/// `sin²θ_t = (1 − cos²θ_i)/η²`; 1 past the critical angle (total internal
/// reflection, `sin²θ_t ≥ 1`).
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let c = cos_i.min(1.0);
    let sin2_t = (1.0 - c * c) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (c - eta * cos_t) / (c + eta * cos_t);
    let rp = (eta * c - cos_t) / (eta * c + cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// `v` (on `m`'s side, `V·m > 0`) refracted through the interface of
/// normal `m` into the side of relative index `eta`: `L = −V/η + (V·m/η −
/// cos_t)·m`; `None` past the critical angle.
pub fn refract(v: Vec3, m: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = v.dot(m);
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(-v / eta + (cos_i / eta - cos_t) * m)
}

impl RoughDielectric {
    /// Values in [`PARAMS`] order.
    pub fn values(&self) -> Vec<ParamValue> {
        vec![
            ParamValue::Scalar(self.alpha),
            ParamValue::Scalar(self.ior),
            ParamValue::Colour(self.transmittance),
            ParamValue::Colour(self.attenuation_color),
            ParamValue::Scalar(self.attenuation_distance),
        ]
    }

    /// Mutable values in [`PARAMS`] order.
    pub fn values_mut(&mut self) -> Vec<ParamMut<'_>> {
        vec![
            ParamMut::Scalar(&mut self.alpha),
            ParamMut::Scalar(&mut self.ior),
            ParamMut::Colour(&mut self.transmittance),
            ParamMut::Colour(&mut self.attenuation_color),
            ParamMut::Scalar(&mut self.attenuation_distance),
        ]
    }

    /// The model under the trace's context: its G1 form.
    pub fn in_context(self, ctx: &BsdfContext) -> Self {
        Self { g1: ctx.g1, ..self }
    }

    /// Whether the interface is smooth (Phong `alpha ≥ ALPHA_MAX`, GGX
    /// `alpha ≤ GGX_ALPHA_MIN`, glTF's roughness 0.01 and below): a
    /// specular pair.
    pub fn is_smooth(&self) -> bool {
        match self.microfacet {
            MicrofacetKind::Phong => clamp_alpha(self.alpha) >= ALPHA_MAX,
            MicrofacetKind::Ggx => self.alpha <= GGX_ALPHA_MIN,
        }
    }

    /// The relative index `η = η_t/η_i` seen from V: `ior` entering,
    /// `1/ior` leaving (a thin wall is entered from either side), the
    /// `ior` held to [`IOR_MIN`] and above.
    pub fn eta(&self) -> f32 {
        let ior = self.ior.max(IOR_MIN);
        if self.entering || self.thin {
            ior
        } else {
            1.0 / ior
        }
    }

    /// Beer–Lambert's σ of the inside ([`absorption_of_attenuation`]);
    /// none for a thin wall, which has no inside.
    pub fn absorption(&self) -> Vec3 {
        if self.thin {
            Vec3::ZERO
        } else {
            absorption_of_attenuation(self.attenuation_color, self.attenuation_distance)
        }
    }

    /// `D(m)` of the distribution.
    fn distribution(&self, n: Vec3, m: Vec3) -> f32 {
        match self.microfacet {
            MicrofacetKind::Phong => self.phong().distribution(n, m),
            MicrofacetKind::Ggx => self.ggx().distribution(n, m),
        }
    }

    /// Smith's `G1` of `w` about the microfacet `m`: 0 where `w` is below
    /// the surface or the microfacet (GGX's `χ⁺`, as the Phong G1 has it).
    fn g1(&self, n: Vec3, w: Vec3, m: Vec3) -> f32 {
        match self.microfacet {
            MicrofacetKind::Phong => self.phong().g1(n, w, m),
            MicrofacetKind::Ggx => {
                let w_dot_n = w.dot(n);
                if w_dot_n <= 0.0 || w.dot(m) <= 0.0 {
                    return 0.0;
                }
                self.ggx().g1(w_dot_n.min(1.0))
            }
        }
    }

    /// A microfacet normal from `D(m)·(m·N)` about `frame`'s normal.
    fn sample_normal(&self, frame: &Frame, u1: f32, u2: f32) -> Vec3 {
        match self.microfacet {
            MicrofacetKind::Phong => self.phong().sample_normal(frame, u1, u2),
            MicrofacetKind::Ggx => self.ggx().sample_normal(frame, u1, u2),
        }
    }

    /// Glossy reflection and transmission, or the specular pair when
    /// smooth.
    pub fn lobes(&self, _ctx: &BsdfContext) -> BsdfFlags {
        if self.is_smooth() {
            BsdfFlags::SPECULAR_REFLECTION.union(BsdfFlags::SPECULAR_TRANSMISSION)
        } else {
            BsdfFlags::GLOSSY_REFLECTION.union(BsdfFlags::GLOSSY_TRANSMISSION)
        }
    }

    fn phong(&self) -> PhongNdf {
        PhongNdf::with_g1(self.alpha, self.g1)
    }

    fn ggx(&self) -> GgxNdf {
        GgxNdf::new(self.alpha)
    }

    /// `f·|cos|`, all in [`Lobes::specular`].
    pub fn eval_lobes(&self, n: Vec3, l: Vec3, v: Vec3) -> Lobes {
        self.eval_pdf_lobes(n, l, v).0
    }

    /// The solid-angle pdf of [`Self::sample`] (0 for the smooth pair).
    pub fn pdf(&self, n: Vec3, l: Vec3, v: Vec3) -> f32 {
        self.eval_pdf_lobes(n, l, v).1
    }

    /// Eval and pdf together: the reflected lobe above the surface, the
    /// transmitted one below it (module doc). Zero for V below the
    /// surface, L in its plane, a half vector that does not exist and the
    /// smooth interface.
    pub fn eval_pdf_lobes(&self, n: Vec3, l: Vec3, v: Vec3) -> (Lobes, f32) {
        let none = (Lobes::default(), 0.0);
        let n_dot_v = v.dot(n);
        let n_dot_l = l.dot(n);
        if n_dot_v <= 0.0 || n_dot_l == 0.0 || self.is_smooth() {
            return none;
        }
        let eta = self.eta();
        if n_dot_l > 0.0 || self.thin {
            // A thin wall's transmission is the reflection mirrored below.
            let lr = if n_dot_l > 0.0 {
                l
            } else {
                l - (2.0 * n_dot_l) * n
            };
            let Some(h) = half_vector(lr, v) else {
                return none;
            };
            let v_dot_h = v.dot(h);
            let d = self.distribution(n, h);
            let f = fresnel_dielectric(v_dot_h, eta);
            let g = self.g1(n, lr, h) * self.g1(n, v, h);
            let share = if n_dot_l > 0.0 { f } else { 1.0 - f };
            let value = share * (d * g) / (4.0 * n_dot_v);
            // Phong's reflected pdf holds for any D sampled by D(m)·(m·N).
            let pdf = share * self.phong().pdf_reflected_given_d(d, n, h, v);
            let specular = if n_dot_l > 0.0 {
                Vec3::splat(value)
            } else {
                self.transmittance * value
            };
            return (
                Lobes {
                    diffuse: Vec3::ZERO,
                    specular,
                },
                pdf,
            );
        }
        // The generalised half vector (Walter eq. 16), turned towards N.
        let Some(h) = half_vector(eta * l, v) else {
            return none;
        };
        let h = if h.dot(n) < 0.0 { -h } else { h };
        let v_dot_h = v.dot(h);
        let l_dot_h = l.dot(h);
        // V and L on opposite sides of the microfacet, as refraction has them.
        if v_dot_h <= 0.0 || l_dot_h >= 0.0 {
            return none;
        }
        let d = self.distribution(n, h);
        let f = fresnel_dielectric(v_dot_h, eta);
        let g = self.g1(n, v, h) * self.g1(-n, l, -h);
        let denom = v_dot_h + eta * l_dot_h;
        let denom2 = denom * denom;
        let value = (v_dot_h * -l_dot_h) * ((1.0 - f) * (d * g)) / (n_dot_v * denom2);
        let pdf = (1.0 - f) * (d * h.dot(n)) * (eta * eta * -l_dot_h) / denom2;
        (
            Lobes {
                diffuse: Vec3::ZERO,
                specular: self.transmittance * value,
            },
            pdf,
        )
    }

    /// A direction from three uniforms: `u[1]`, `u[2]` draw a microfacet
    /// normal from `D(m)·(m·N)` (the normal itself when smooth), `u[0] <
    /// F(V·m)` reflects V about it, else V is refracted (mirrored through
    /// the plane, thin-walled). A reflection below the surface or a
    /// transmission above it is invalid (`None`, no resampling), as is V
    /// below the surface.
    pub fn sample(&self, n: Vec3, v: Vec3, u: [f32; 3]) -> Option<BsdfSample> {
        let n_dot_v = v.dot(n);
        if n_dot_v <= 0.0 {
            return None;
        }
        let eta = self.eta();
        if self.is_smooth() {
            let f = fresnel_dielectric(n_dot_v, eta);
            if u[0] < f {
                return Some(BsdfSample {
                    l: 2.0 * n_dot_v * n - v,
                    pdf: f,
                    weight: Vec3::ONE,
                    flags: BsdfFlags::SPECULAR_REFLECTION,
                    eta: 1.0,
                });
            }
            if self.thin {
                return Some(BsdfSample {
                    l: -v,
                    pdf: 1.0 - f,
                    weight: self.transmittance,
                    flags: BsdfFlags::SPECULAR_TRANSMISSION,
                    eta: 1.0,
                });
            }
            let l = refract(v, n, eta)?;
            return Some(BsdfSample {
                l,
                pdf: 1.0 - f,
                weight: self.transmittance / (eta * eta),
                flags: BsdfFlags::SPECULAR_TRANSMISSION,
                eta,
            });
        }
        let m = self.sample_normal(&Frame::from_normal(n), u[1], u[2]);
        let v_dot_m = v.dot(m);
        if v_dot_m <= 0.0 {
            return None;
        }
        let f = fresnel_dielectric(v_dot_m, eta);
        let (l, flags, eta_crossed) = if u[0] < f {
            let l = 2.0 * v_dot_m * m - v;
            if l.dot(n) <= 0.0 {
                return None;
            }
            (l, BsdfFlags::GLOSSY_REFLECTION, 1.0)
        } else if self.thin {
            let r = 2.0 * v_dot_m * m - v;
            let r_dot_n = r.dot(n);
            if r_dot_n <= 0.0 {
                return None;
            }
            (r - (2.0 * r_dot_n) * n, BsdfFlags::GLOSSY_TRANSMISSION, 1.0)
        } else {
            let l = refract(v, m, eta)?;
            if l.dot(n) >= 0.0 {
                return None;
            }
            (l, BsdfFlags::GLOSSY_TRANSMISSION, eta)
        };
        scattered_sample(l, self.eval_pdf_lobes(n, l, v), flags, eta_crossed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Normal incidence gives `((η − 1)/(η + 1))²` (0.04 for glass), the
    /// critical angle of glass seen from inside (`sin θ = 1/1.5`) splits
    /// partial from total reflection, and grazing reflects everything.
    #[test]
    fn fresnel_limits() {
        assert!((fresnel_dielectric(1.0, 1.5) - 0.04).abs() < 1e-7);
        assert!((fresnel_dielectric(1.0, 1.0 / 1.5) - 0.04).abs() < 1e-7);
        let critical = (1.0f32 - (1.0 / 1.5f32).powi(2)).sqrt();
        assert!(fresnel_dielectric(critical + 1e-3, 1.0 / 1.5) < 1.0);
        assert_eq!(fresnel_dielectric(critical - 1e-3, 1.0 / 1.5), 1.0);
        assert!((fresnel_dielectric(0.0, 1.5) - 1.0).abs() < 1e-6);
    }

    /// Snell's law holds for the refracted direction (`sin θ_t = sin θ_i
    /// / η`), it is unit and below the interface, and none exists past the
    /// critical angle.
    #[test]
    fn refraction_obeys_snell() {
        for (theta, eta) in [(30.0f32, 1.5f32), (60.0, 1.33), (20.0, 1.0 / 1.5)] {
            let (s, c) = theta.to_radians().sin_cos();
            let v = Vec3::new(s, 0.0, c);
            let l = refract(v, Vec3::Z, eta).unwrap();
            assert!((l.length() - 1.0).abs() < 1e-6 && l.z < 0.0);
            assert!((l.x.abs() - s / eta).abs() < 1e-6, "{l}");
            assert!(l.x < 0.0, "through the normal, to the other side");
        }
        let (s, c) = 50.0f32.to_radians().sin_cos();
        assert_eq!(refract(Vec3::new(s, 0.0, c), Vec3::Z, 1.0 / 1.5), None);
    }
}
