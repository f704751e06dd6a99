//! glTF 2.0's own metallic-roughness BRDF (the specification's Appendix B,
//! with `KHR_materials_ior` and `KHR_materials_specular`), beside the
//! chapter's model: what the Khronos Sample Viewer, Blender and three.js
//! render glTF assets with.
//!
//! ```text
//! f·cos = (N·L)·[ (1 − m)·((1 − s·max(Fd))·base/π + s·Fd·D·V) + m·Fm·D·V ]
//! Fd = F0 + (1 − F0)·(1 − |V·H|)⁵,  F0 = min(((ior − 1)/(ior + 1))²·specular_colour, 1)
//! Fm = base + (1 − base)·(1 − |V·H|)⁵
//! ```
//!
//! with `m` the metalness, `s` the specular factor, `H = normalize(L + V)`
//! and the GGX `D` and height-correlated `V` of [`GgxNdf`] at `α =
//! roughness²`. The dielectric term is KHR_materials_specular's
//! `fresnel_mix` (the diffuse base weighed by `1 − s·max(Fd)`), the metal
//! term Appendix B's `conductor_fresnel`, and the two are mixed by the
//! metalness. `ior = 0` gives `F0 = specular_colour` (the extension's
//! specular-glossiness conversion).
//!
//! With the context's energy compensation on (`--ggx-compensation`, off by
//! default: the spec's BRDF has none) each specular term is scaled by
//! `1 + F0·(1 − E)/E` (Turquin 2019, "Practical multiple scattering
//! compensation for microfacet models"), `E` the GGX lobe's albedo with
//! F = 1 at `N·V` ([`ggx_albedo`]), `F0` the dielectric's F0 or the base
//! colour: a white metal then reflects all it receives. The GPU reads the
//! same table from a storage binding.
//!
//! Two layers go over it, as their extensions define them (outermost
//! first):
//!
//! ```text
//! f·cos = (1 − wc)·(f_sheen·cos + s_sheen·f_base·cos) + wc·Dc·Vc·(Nc·L)
//! wc = clearcoat·(0.04 + 0.96·(1 − Nc·V)⁵)            (KHR_materials_clearcoat's fresnel_coat)
//! s_sheen = min(1 − max(sheen_colour)·E(N·V), 1 − max(sheen_colour)·E(N·L))
//! ```
//!
//! with `Dc`, `Vc` GGX at `α = clearcoat_roughness²` about the coat's own
//! normal `Nc` (its clearcoatNormalTexture's, else the vertex normal:
//! [`GltfPbr::coat_normal`]; 0 where L or V is below it) and `f_sheen` the
//! Charlie lobe of [`super::sheen`] (KHR_materials_sheen, its albedo
//! scaling `s_sheen` with the table [`sheen_albedo`], held to [0, 1]). The
//! coat's Fresnel weight depends on `N·V` alone, as the extension defines
//! it, so a coated material is not reciprocal; the rest is.
//!
//! KHR_materials_transmission replaces a share `τ = (1 − m)·transmission`
//! of the material with glass (KHR_materials_ior's index, the base colour
//! its tint):
//!
//! ```text
//! f·cos = (1 − τ)·f_opaque·cos + τ·f_glass·cos
//! ```
//!
//! with `f_opaque` all of the above and `f_glass` the rough dielectric of
//! [`super::dielectric`] over GGX at `α = roughness²`: its exact Fresnel
//! (not Schlick's, so that light leaving a volume meets total internal
//! reflection), refracting where KHR_materials_volume's thickness is
//! above 0, thin-walled (no bending) at 0, absorbing inside by its
//! attenuation colour and distance. As the spec defines the mix for a
//! metalness of 0 (`mix(diffuse, btdf, transmission)` under one Fresnel
//! mix); where a material is both metallic and transmissive the metal's
//! share is `m·(1 − τ)` rather than `m`, and the coat and the sheen lie
//! over the opaque share only (docs/model.md, "glTF's transmission").
//!
//! Sampled as a four-lobe mixture: a cosine lobe, a GGX visible normal of
//! the base reflected (Dupuy & Benyoub 2023), one of the coat, or a
//! uniform direction for the sheen (whose `f·cos` does not vanish at
//! grazing `L`), chosen with the probabilities
//! [`GltfPbr::lobe_probabilities`] estimates from each lobe's albedo at
//! `N·V` (the glass drawn first, with probability `τ`, or 1 where the
//! opaque share scatters nothing); the pdf is the exact mixture. Mirrored by
//! `shaders/brdf_gltf_pbr.wgsl`, function for function.
//!
//! | parameter | range | meaning |
//! | --- | --- | --- |
//! | `base_color` | colour ≥ 0 | diffuse albedo of the dielectric, F0 of the metal |
//! | `metallic` | 0 … 1 | the mix of metal over dielectric |
//! | `roughness` | 0 … 1 | `α = roughness²` (held to `GGX_ALPHA_MIN` and above) |
//! | `ior` | 0 … 10 | the dielectric's F0 `((ior − 1)/(ior + 1))²` (1.5: 0.04) |
//! | `specular` | 0 … 1 | the dielectric's specular strength |
//! | `specular_color` | colour ≥ 0 | the dielectric's F0 tint |
//! | `clearcoat` | 0 … 1 | the clear coat's strength (KHR_materials_clearcoat) |
//! | `clearcoat_roughness` | 0 … 1 | the coat's GGX `α = clearcoat_roughness²` |
//! | `sheen_color` | colour ≥ 0 | the sheen's colour; black: no sheen (KHR_materials_sheen) |
//! | `sheen_roughness` | 0 … 1 | the sheen's `α = sheen_roughness²` (held to 1/32 and above) |
//! | `transmission` | 0 … 1 | the share of glass (KHR_materials_transmission) |
//! | `thickness` | ≥ 0 | 0: a thin wall; above: the mesh bounds a volume (KHR_materials_volume) |
//! | `attenuation_color` | colour in [0, 1] | what the volume leaves of white light after `attenuation_distance` |
//! | `attenuation_distance` | > 0 | that distance, in scene units |

use glam::Vec3;
use std::f32::consts::PI;

use super::dielectric::{ATTENUATION_COLOR, ATTENUATION_DISTANCE, MicrofacetKind, RoughDielectric};
use super::ggx::{GgxNdf, ggx_albedo, ggx_alpha_from_roughness};
use super::params::{Param, ParamKind, ParamMut, ParamValue, Scale};
use super::phong::G1Form;
use super::sheen::{CharlieSheen, sheen_albedo};
use super::{BsdfContext, BsdfFlags, BsdfSample, Lobes, half_vector, scattered_sample};
use crate::sampling::{Frame, sample_cosine_hemisphere, sample_uniform_cone};

/// glTF's metallic-roughness parameters (their names are glTF's);
/// `energy_compensation` is the trace's (not a material parameter:
/// [`Self::in_context`] stamps the context's on each hit's BSDF, as the
/// GPU's `GGX_COMPENSATION` override does) and `coat_normal` the hit's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GltfPbr {
    pub base_color: Vec3,
    pub metallic: f32,
    pub roughness: f32,
    pub ior: f32,
    pub specular: f32,
    pub specular_color: Vec3,
    pub clearcoat: f32,
    pub clearcoat_roughness: f32,
    pub sheen_color: Vec3,
    pub sheen_roughness: f32,
    pub transmission: f32,
    pub thickness: f32,
    pub attenuation_color: Vec3,
    pub attenuation_distance: f32,
    pub energy_compensation: bool,
    /// The clear coat's own shading normal at this hit, on the viewer's
    /// side, or `ZERO` for the shading normal `n` the BSDF is given:
    /// KHR_materials_clearcoat's clearcoatNormalTexture, or the vertex
    /// normal where only the base is normal-mapped
    /// ([`super::Bsdf::at_hit`]). Not a material parameter: the
    /// payload carries it at [`COAT_NORMAL_WORD`].
    pub coat_normal: Vec3,
    /// V is on the front of the surface: the glass's η is the ior (else
    /// its reciprocal), as [`RoughDielectric::entering`]. The payload
    /// carries it at [`ENTERING_WORD`].
    pub entering: bool,
}

/// Where [`GltfPbr::coat_normal`] sits in the GPU material's payload, past
/// the parameters (`GLTF_PBR_COAT_NORMAL_WORD` in
/// `shaders/common.wgsl`).
pub const COAT_NORMAL_WORD: usize = 22;

/// Where [`GltfPbr::entering`] sits in the GPU material's payload, past the
/// coat normal (`GLTF_PBR_ENTERING_WORD` in `shaders/common.wgsl`).
pub const ENTERING_WORD: usize = 25;

/// The parameters, in the order of [`GltfPbr::values`]; defaults are
/// glTF's (a white rough metal, as an empty `pbrMetallicRoughness` is).
pub const PARAMS: &[Param] = &[
    Param {
        name: "base_color",
        label: "base colour",
        kind: ParamKind::Colour { default: [1.0; 3] },
        doc: "Base colour, linear RGB: the dielectric's diffuse albedo and the metal's F0.",
    },
    Param {
        name: "metallic",
        label: "metallic",
        kind: ParamKind::Scalar {
            default: 1.0,
            min: 0.0,
            max: 1.0,
            scale: Scale::Linear,
        },
        doc: "Metalness: 0 a dielectric, 1 a metal (larger values clamp).",
    },
    Param {
        name: "roughness",
        label: "roughness",
        kind: ParamKind::Scalar {
            default: 1.0,
            min: 0.0,
            max: 1.0,
            scale: Scale::Linear,
        },
        doc: "Perceptual roughness: GGX alpha = roughness² (0.01 and below are one mirror-like lobe).",
    },
    Param {
        name: "ior",
        label: "ior",
        kind: ParamKind::Scalar {
            default: 1.5,
            min: 0.0,
            max: 10.0,
            scale: Scale::Linear,
        },
        doc: "Index of refraction of the dielectric: F0 = ((ior − 1)/(ior + 1))² (1.5 gives 0.04).",
    },
    Param {
        name: "specular",
        label: "specular",
        kind: ParamKind::Scalar {
            default: 1.0,
            min: 0.0,
            max: 1.0,
            scale: Scale::Linear,
        },
        doc: "Strength of the dielectric's specular reflection (KHR_materials_specular).",
    },
    Param {
        name: "specular_color",
        label: "specular colour",
        kind: ParamKind::Colour { default: [1.0; 3] },
        doc: "Tint of the dielectric's F0, linear RGB (KHR_materials_specular).",
    },
    Param {
        name: "clearcoat",
        label: "clear coat",
        kind: ParamKind::Scalar {
            default: 0.0,
            min: 0.0,
            max: 1.0,
            scale: Scale::Linear,
        },
        doc: "Strength of a clear dielectric coat (ior 1.5) over the material (KHR_materials_clearcoat).",
    },
    Param {
        name: "clearcoat_roughness",
        label: "coat roughness",
        kind: ParamKind::Scalar {
            default: 0.0,
            min: 0.0,
            max: 1.0,
            scale: Scale::Linear,
        },
        doc: "Roughness of the clear coat: GGX alpha = clearcoat_roughness².",
    },
    Param {
        name: "sheen_color",
        label: "sheen colour",
        kind: ParamKind::Colour { default: [0.0; 3] },
        doc: "Colour of a velvet-like sheen over the base, linear RGB; black is none (KHR_materials_sheen).",
    },
    Param {
        name: "sheen_roughness",
        label: "sheen roughness",
        kind: ParamKind::Scalar {
            default: 0.0,
            min: 0.0,
            max: 1.0,
            scale: Scale::Linear,
        },
        doc: "Roughness of the sheen's fibres: Charlie alpha = sheen_roughness² (1/32 and below are one).",
    },
    Param {
        name: "transmission",
        label: "transmission",
        kind: ParamKind::Scalar {
            default: 0.0,
            min: 0.0,
            max: 1.0,
            scale: Scale::Linear,
        },
        doc: "Share of the dielectric that is glass, refracting light through the surface (KHR_materials_transmission).",
    },
    Param {
        name: "thickness",
        label: "thickness",
        kind: ParamKind::Scalar {
            default: 0.0,
            min: 0.0,
            max: 1.0e6,
            scale: Scale::Linear,
        },
        doc: "0: the glass is a thin wall (no bending); above 0 the mesh bounds a volume that refracts and absorbs (KHR_materials_volume; glint traces the real thickness).",
    },
    ATTENUATION_COLOR,
    ATTENUATION_DISTANCE,
];

impl Default for GltfPbr {
    fn default() -> Self {
        let mut m = Self {
            base_color: Vec3::ZERO,
            metallic: 0.0,
            roughness: 0.0,
            ior: 0.0,
            specular: 0.0,
            specular_color: Vec3::ZERO,
            clearcoat: 0.0,
            clearcoat_roughness: 0.0,
            sheen_color: Vec3::ZERO,
            sheen_roughness: 0.0,
            transmission: 0.0,
            thickness: 0.0,
            attenuation_color: Vec3::ZERO,
            attenuation_distance: 0.0,
            energy_compensation: false,
            coat_normal: Vec3::ZERO,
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

/// The reflectance at normal incidence of a dielectric of index `ior` in
/// air, `((ior − 1)/(ior + 1))²` (KHR_materials_ior); at glTF's default
/// 1.5 the core spec's literal 0.04 (the f32 square of 0.2 rounds to
/// 0.040000003), so an asset without the extension gets the spec's F0.
pub fn f0_of_ior(ior: f32) -> f32 {
    if ior == 1.5 {
        return 0.04;
    }
    let r = (ior - 1.0) / (ior + 1.0);
    r * r
}

/// Schlick's weight `(1 − c)⁵` for `c = |V·H|` or `N·V`, `c` held to 1.
fn schlick_weight(c: f32) -> f32 {
    let t = 1.0 - c.abs().min(1.0);
    let t2 = t * t;
    t2 * t2 * t
}

/// The mean of a colour's channels.
fn mean(c: Vec3) -> f32 {
    (c.x + c.y + c.z) / 3.0
}

impl GltfPbr {
    /// Values in [`PARAMS`] order.
    pub fn values(&self) -> Vec<ParamValue> {
        vec![
            ParamValue::Colour(self.base_color),
            ParamValue::Scalar(self.metallic),
            ParamValue::Scalar(self.roughness),
            ParamValue::Scalar(self.ior),
            ParamValue::Scalar(self.specular),
            ParamValue::Colour(self.specular_color),
            ParamValue::Scalar(self.clearcoat),
            ParamValue::Scalar(self.clearcoat_roughness),
            ParamValue::Colour(self.sheen_color),
            ParamValue::Scalar(self.sheen_roughness),
            ParamValue::Scalar(self.transmission),
            ParamValue::Scalar(self.thickness),
            ParamValue::Colour(self.attenuation_color),
            ParamValue::Scalar(self.attenuation_distance),
        ]
    }

    /// Mutable values in [`PARAMS`] order.
    pub fn values_mut(&mut self) -> Vec<ParamMut<'_>> {
        vec![
            ParamMut::Colour(&mut self.base_color),
            ParamMut::Scalar(&mut self.metallic),
            ParamMut::Scalar(&mut self.roughness),
            ParamMut::Scalar(&mut self.ior),
            ParamMut::Scalar(&mut self.specular),
            ParamMut::Colour(&mut self.specular_color),
            ParamMut::Scalar(&mut self.clearcoat),
            ParamMut::Scalar(&mut self.clearcoat_roughness),
            ParamMut::Colour(&mut self.sheen_color),
            ParamMut::Scalar(&mut self.sheen_roughness),
            ParamMut::Scalar(&mut self.transmission),
            ParamMut::Scalar(&mut self.thickness),
            ParamMut::Colour(&mut self.attenuation_color),
            ParamMut::Scalar(&mut self.attenuation_distance),
        ]
    }

    /// The model under the trace's context: its energy compensation.
    pub fn in_context(self, ctx: &BsdfContext) -> Self {
        Self {
            energy_compensation: ctx.ggx_compensation,
            ..self
        }
    }

    /// The metalness, specular factor and clear coat held to [0, 1].
    fn metallic_clamped(&self) -> f32 {
        self.metallic.clamp(0.0, 1.0)
    }

    fn specular_clamped(&self) -> f32 {
        self.specular.clamp(0.0, 1.0)
    }

    fn clearcoat_clamped(&self) -> f32 {
        self.clearcoat.clamp(0.0, 1.0)
    }

    /// The glass's share `τ = (1 − m)·transmission`, both held to [0, 1].
    pub fn transmission_weight(&self) -> f32 {
        (1.0 - self.metallic_clamped()) * self.transmission.clamp(0.0, 1.0)
    }

    /// The glass of its transmission: the rough dielectric over GGX at
    /// `α = roughness²` with the ior, the base colour as its tint, thin
    /// where the thickness is 0, on the hit's side.
    pub fn glass(&self) -> RoughDielectric {
        RoughDielectric {
            alpha: self.ndf().alpha,
            ior: self.ior,
            transmittance: self.base_color,
            attenuation_color: self.attenuation_color,
            attenuation_distance: self.attenuation_distance,
            g1: G1Form::Fit,
            microfacet: MicrofacetKind::Ggx,
            thin: self.thickness <= 0.0,
            entering: self.entering,
        }
    }

    /// The probability of drawing the glass at this view: `τ`, or 1 where
    /// the opaque share scatters nothing (no lobe probabilities), 0
    /// without transmission.
    pub fn glass_probability(&self, n_dot_v: f32, nc_dot_v: f32) -> f32 {
        let tau = self.transmission_weight();
        if tau <= 0.0 {
            0.0
        } else if tau >= 1.0 || self.lobe_probabilities(n_dot_v, nc_dot_v).is_none() {
            1.0
        } else {
            tau
        }
    }

    /// Whether it has a specular lobe: some metal, or a dielectric
    /// specular factor above 0 (KHR_materials_specular's 0 leaves the
    /// diffuse base alone).
    pub fn has_specular(&self) -> bool {
        self.metallic_clamped() > 0.0 || self.specular_clamped() > 0.0
    }

    /// Whether its diffuse base is its only lobe: no specular lobe
    /// ([`Self::has_specular`]), coat, sheen or glass. Such a material is
    /// Lambertian, and [`Self::sample`] and [`Self::eval_pdf_lobes`]
    /// compute that lobe alone ([`Self::lambertian_eval_pdf`]), as the
    /// Cornell variant's materials (`KHR_materials_specular` 0) need.
    pub fn is_lambertian(&self) -> bool {
        !self.has_specular()
            && !(self.clearcoat_clamped() > 0.0)
            && self.sheen().is_none()
            && self.transmission_weight() <= 0.0
    }

    /// A Lambertian material's ([`Self::is_lambertian`]) `f·cos =
    /// (N·L)·base/π` and pdf `(N·L)/π`: the general body's values where
    /// every other lobe's weight is 0, in its order of operations and so
    /// bit for bit the same (its diffuse probability is `x/x = 1` and its
    /// diffuse weight `(1 − 0)·(1 − 0·max(Fd)) = 1`). Zero where L or V is
    /// below the surface or the base is black (no lobe probabilities).
    fn lambertian_eval_pdf(&self, n_dot_l: f32, n_dot_v: f32) -> (Lobes, f32) {
        if n_dot_l <= 0.0 || n_dot_v <= 0.0 || !(mean(self.base_color) > 0.0) {
            return (Lobes::default(), 0.0);
        }
        let lobes = Lobes {
            diffuse: n_dot_l * (self.base_color / PI),
            specular: Vec3::ZERO,
        };
        (lobes, n_dot_l / PI)
    }

    /// The specular lobe's tint at this view, `(1 − m)·s·Fd + m·Fm`, each
    /// term scaled by Turquin 2019's `1 + F0·(1 − E)/E` (E its albedo with
    /// F = 1 at this view) where energy is compensated.
    fn specular_tint(&self, n_dot_v: f32, metallic: f32, s: f32, fd: Vec3, fm: Vec3) -> Vec3 {
        if self.energy_compensation {
            let e = ggx_albedo(n_dot_v, self.roughness);
            let k = (1.0 - e) / e;
            let f0 = self.dielectric_f0();
            (1.0 - metallic) * s * (fd * (Vec3::ONE + f0 * k))
                + metallic * (fm * (Vec3::ONE + self.base_color * k))
        } else {
            (1.0 - metallic) * s * fd + metallic * fm
        }
    }

    /// Beer–Lambert's σ of the volume its glass bounds (0 without
    /// transmission, or thin-walled).
    pub fn absorption(&self) -> Vec3 {
        if self.transmission_weight() > 0.0 {
            self.glass().absorption()
        } else {
            Vec3::ZERO
        }
    }

    /// The GGX distribution of its roughness.
    pub fn ndf(&self) -> GgxNdf {
        GgxNdf {
            alpha: ggx_alpha_from_roughness(self.roughness),
        }
    }

    /// The GGX distribution of its clear coat.
    pub fn coat_ndf(&self) -> GgxNdf {
        GgxNdf {
            alpha: ggx_alpha_from_roughness(self.clearcoat_roughness),
        }
    }

    /// Its sheen lobe, `None` where the sheen colour is black (the layer is
    /// off, as the extension says).
    pub fn sheen(&self) -> Option<CharlieSheen> {
        (self.sheen_color.max_element() > 0.0)
            .then(|| CharlieSheen::from_roughness(self.sheen_roughness))
    }

    /// The dielectric's F0, `min(f0(ior)·specular_colour, 1)`
    /// (KHR_materials_specular's `fresnel_mix`; [`f0_of_ior`]).
    pub fn dielectric_f0(&self) -> Vec3 {
        (f0_of_ior(self.ior) * self.specular_color).min(Vec3::ONE)
    }

    /// Schlick's F of the dielectric and of the metal for the weight `w`
    /// (`Fd = F0 + (1 − F0)·w`, `Fm = base + (1 − base)·w`).
    fn fresnels(&self, w: f32) -> (Vec3, Vec3) {
        let f0 = self.dielectric_f0();
        let fd = f0 + (Vec3::ONE - f0) * w;
        let fm = self.base_color + (Vec3::ONE - self.base_color) * w;
        (fd, fm)
    }

    /// The clear coat's normal where the shading normal is `n`
    /// ([`Self::coat_normal`]).
    pub fn coat_normal_or(&self, n: Vec3) -> Vec3 {
        if self.coat_normal == Vec3::ZERO {
            n
        } else {
            self.coat_normal
        }
    }

    /// KHR_materials_clearcoat's Fresnel weight of the coat seen from
    /// `N·V`, `0.04 + (1 − 0.04)·(1 − N·V)⁵` (its ior 1.5), written as
    /// Schlick's `w + F0·(1 − w)`: the software adapter's compiler
    /// rounds `0.04 + 0.96·w` (a constant plus a constant times) its own
    /// way, 1 ULP off the CPU's (which `1 − wc` amplified to ~2000 ULP at
    /// `N·V` = 1e-4), and this form exactly as written.
    pub fn coat_fresnel(&self, n_dot_v: f32) -> f32 {
        let w = schlick_weight(n_dot_v);
        w + 0.04 * (1.0 - w)
    }

    /// The coat's share of what is seen from `Nc·V` (`Nc` the coat's
    /// normal), `wc = clearcoat·`[`Self::coat_fresnel`]; 0 where V is
    /// below the coat (`Nc·V ≤ 0`, which only a coat normal tilted from
    /// the shading normal gives): the coat then neither reflects nor dims.
    pub fn coat_weight(&self, nc_dot_v: f32) -> f32 {
        if nc_dot_v > 0.0 {
            self.clearcoat_clamped() * self.coat_fresnel(nc_dot_v)
        } else {
            0.0
        }
    }

    /// KHR_materials_sheen's albedo scaling of the layers beneath the
    /// sheen, `min(1 − max(c)·E(N·V), 1 − max(c)·E(N·L))` with `c` the
    /// sheen colour and `E` [`sheen_albedo`], held to [0, 1] (where the
    /// fitted Λ lets E pass 1, at grazing views of a smooth sheen).
    pub fn sheen_albedo_scaling(&self, n_dot_l: f32, n_dot_v: f32) -> f32 {
        let c = self.sheen_color.max_element();
        let ev = sheen_albedo(n_dot_v, self.sheen_roughness);
        let el = sheen_albedo(n_dot_l, self.sheen_roughness);
        (1.0 - c * ev).min(1.0 - c * el).clamp(0.0, 1.0)
    }

    /// Its lobes: diffuse reflection where the dielectric part has a base
    /// colour, glossy reflection where there is metal, a specular factor,
    /// a coat or a sheen. Under the near-mirror rule a material whose GGX
    /// lobes (the base's, and the coat's if it has one) are each as narrow
    /// as a Phong lobe of exponent ≥ the context's (Walter's `αp = 2/α² −
    /// 2`), with no sheen, counts as specular. A black, non-specular
    /// material has none. With transmission, the glass's lobes join
    /// (alone at `τ = 1`).
    pub fn lobes(&self, ctx: &BsdfContext) -> BsdfFlags {
        let tau = self.transmission_weight();
        let opaque = if tau < 1.0 {
            self.opaque_lobes(ctx)
        } else {
            BsdfFlags::EMPTY
        };
        if tau > 0.0 {
            opaque.union(self.glass().lobes(ctx))
        } else {
            opaque
        }
    }

    /// The lobes of the opaque share.
    fn opaque_lobes(&self, ctx: &BsdfContext) -> BsdfFlags {
        let metallic = self.metallic_clamped();
        let has_coat = self.clearcoat_clamped() > 0.0;
        let has_sheen = self.sheen().is_some();
        let diffuse = metallic < 1.0 && self.base_color != Vec3::ZERO;
        let glossy = metallic > 0.0 || self.specular_clamped() > 0.0 || has_coat || has_sheen;
        let narrow =
            |a: f32| ctx.near_mirror_alpha > 0.0 && 2.0 / (a * a) - 2.0 >= ctx.near_mirror_alpha;
        let near_mirror =
            narrow(self.ndf().alpha) && (!has_coat || narrow(self.coat_ndf().alpha)) && !has_sheen;
        BsdfFlags::reflection(diffuse, glossy, near_mirror)
    }

    /// The probabilities of drawing each lobe at `N·V`, in proportion to
    /// its albedo estimate: the base's diffuse `(1 − s·max(Fd))·mean(base)`
    /// and specular `s·mean(Fd)`, mixed with the metal's `mean(Fm)` by the
    /// metalness (Schlick's F at `N·V`), both scaled by the sheen's
    /// `1 − max(c)·E(N·V)`; the sheen's `mean(c)·E(N·V)`; all beneath the
    /// coat's `1 − wc`; and the coat's `wc` (at the coat's `Nc·V`). `None`
    /// when all are 0: nothing is scattered.
    pub fn lobe_probabilities(&self, n_dot_v: f32, nc_dot_v: f32) -> Option<LobeProbabilities> {
        let metallic = self.metallic_clamped();
        let s = self.specular_clamped();
        let (fd, fm) = self.fresnels(schlick_weight(n_dot_v));
        let mut specular = (1.0 - metallic) * (s * mean(fd)) + metallic * mean(fm);
        let mut diffuse = (1.0 - metallic) * ((1.0 - s * fd.max_element()) * mean(self.base_color));
        let mut sheen = 0.0;
        if self.sheen().is_some() {
            let e = sheen_albedo(n_dot_v, self.sheen_roughness);
            let scale = (1.0 - self.sheen_color.max_element() * e).clamp(0.0, 1.0);
            specular *= scale;
            diffuse *= scale;
            sheen = mean(self.sheen_color) * e;
        }
        // The sum beneath the coat is taken once, and each share of it
        // scaled: the software adapter's compiler factors `u·a + u·b` into
        // `u·(a + b)`, so the sum of the scaled shares was not bit-exact.
        let coat = self.coat_weight(nc_dot_v);
        let under = 1.0 - coat;
        let total = under * (diffuse + specular + sheen) + coat;
        if total > 0.0 {
            Some(LobeProbabilities {
                diffuse: under * diffuse / total,
                specular: under * specular / total,
                clearcoat: coat / total,
                sheen: under * sheen / total,
            })
        } else {
            None
        }
    }

    /// `f·cos` lobe by lobe: the diffuse base (under the coat and the
    /// sheen) and the rest. Zero when L or V is below the surface.
    pub fn eval_lobes(&self, n: Vec3, l: Vec3, v: Vec3) -> Lobes {
        self.eval_pdf_parts::<true, false>(n, l, v, None).0
    }

    /// The solid-angle pdf of [`Self::sample`]: `pd·(N·L)/π +
    /// ps·G1(V)·D(H)/(4·N·V) + pc·G1c(V)·Dc(H)/(4·Nc·V) + psh/(2π)` (the
    /// coat's terms about its normal `Nc`), not renormalised for the
    /// reflected visible normals that land below the surface.
    pub fn pdf(&self, n: Vec3, l: Vec3, v: Vec3) -> f32 {
        self.eval_pdf_parts::<false, true>(n, l, v, None).1
    }

    /// [`Self::eval_lobes`] and [`Self::pdf`] together, sharing H and D:
    /// bit for bit the values of the two.
    pub fn eval_pdf_lobes(&self, n: Vec3, l: Vec3, v: Vec3) -> (Lobes, f32) {
        self.eval_pdf_parts::<true, true>(n, l, v, None)
    }

    /// The one body of eval, pdf and eval+pdf (`gltf_pbr_eval_pdf_lobes_given`
    /// in WGSL, which computes both): `EVAL` and `PDF` only skip work. The
    /// opaque share's (zero below the surface), mixed with the glass's by
    /// `τ` in value and by [`Self::glass_probability`] in pdf. `given` is
    /// [`Self::lobe_probabilities`] at this view where the caller has it
    /// ([`Self::sample`] chose its lobe by it), else it is computed.
    #[inline(always)]
    fn eval_pdf_parts<const EVAL: bool, const PDF: bool>(
        &self,
        n: Vec3,
        l: Vec3,
        v: Vec3,
        given: Option<LobeProbabilities>,
    ) -> (Lobes, f32) {
        if self.is_lambertian() {
            return self.lambertian_eval_pdf(l.dot(n), v.dot(n));
        }
        let opaque = self.opaque_eval_pdf_parts::<EVAL, PDF>(n, l, v, given);
        let tau = self.transmission_weight();
        if tau <= 0.0 {
            return opaque;
        }
        let n_dot_v = v.dot(n);
        if n_dot_v <= 0.0 {
            return (Lobes::default(), 0.0);
        }
        let p_glass = self.glass_probability(n_dot_v, v.dot(self.coat_normal_or(n)));
        let (glass, glass_pdf) = self.glass().eval_pdf_lobes(n, l, v);
        let lobes = Lobes {
            diffuse: (1.0 - tau) * opaque.0.diffuse,
            specular: (1.0 - tau) * opaque.0.specular + tau * glass.specular,
        };
        let pdf = (1.0 - p_glass) * opaque.1 + p_glass * glass_pdf;
        (lobes, pdf)
    }

    /// The opaque share's eval and pdf: everything but the glass.
    #[inline(always)]
    fn opaque_eval_pdf_parts<const EVAL: bool, const PDF: bool>(
        &self,
        n: Vec3,
        l: Vec3,
        v: Vec3,
        given: Option<LobeProbabilities>,
    ) -> (Lobes, f32) {
        let n_dot_l = l.dot(n);
        let n_dot_v = v.dot(n);
        if n_dot_l <= 0.0 || n_dot_v <= 0.0 {
            return (Lobes::default(), 0.0);
        }
        let nc = self.coat_normal_or(n);
        let (nc_dot_l, nc_dot_v) = (l.dot(nc), v.dot(nc));
        let Some(p) = given.or_else(|| self.lobe_probabilities(n_dot_v, nc_dot_v)) else {
            return (Lobes::default(), 0.0);
        };
        let Some(h) = half_vector(l, v) else {
            return (Lobes::default(), 0.0);
        };
        let metallic = self.metallic_clamped();
        let s = self.specular_clamped();
        let ndf = self.ndf();
        // Without a specular lobe (no metal, KHR_materials_specular's
        // factor 0) its D, visibility and tint are not computed: they would
        // be multiplied by a weight of 0.
        let has_specular = self.has_specular();
        let d = if has_specular {
            ndf.distribution(n, h)
        } else {
            0.0
        };
        let has_coat = self.clearcoat_clamped() > 0.0;
        let coat_ndf = self.coat_ndf();
        let dc = if has_coat {
            coat_ndf.distribution(nc, h)
        } else {
            0.0
        };
        let lobes = if EVAL {
            let (fd, fm) = self.fresnels(schlick_weight(v.dot(h)));
            let base = (1.0 - metallic) * (1.0 - s * fd.max_element());
            let mut diffuse = n_dot_l * (base * self.base_color / PI);
            let mut specular = if has_specular {
                let dv = d * ndf.visibility(n_dot_l, n_dot_v);
                n_dot_l * (dv * self.specular_tint(n_dot_v, metallic, s, fd, fm))
            } else {
                Vec3::ZERO
            };
            if let Some(sheen) = self.sheen() {
                let scale = self.sheen_albedo_scaling(n_dot_l, n_dot_v);
                let ds = sheen.distribution(n, h) * sheen.visibility(n_dot_l, n_dot_v);
                diffuse = scale * diffuse;
                specular = n_dot_l * (ds * self.sheen_color) + scale * specular;
            }
            if has_coat {
                let wc = self.coat_weight(nc_dot_v);
                // The coat reflects where L and V are both above it; its
                // sampler can still draw L below it (the pdf's term).
                let coat = if nc_dot_l > 0.0 && nc_dot_v > 0.0 {
                    nc_dot_l * (dc * coat_ndf.visibility(nc_dot_l, nc_dot_v))
                } else {
                    0.0
                };
                diffuse = (1.0 - wc) * diffuse;
                specular = (1.0 - wc) * specular + Vec3::splat(wc * coat);
            }
            Lobes { diffuse, specular }
        } else {
            Lobes::default()
        };
        let pdf = if PDF {
            let mut pdf = p.diffuse * (n_dot_l / PI);
            if has_specular {
                pdf += p.specular * ndf.pdf_visible_reflected_given_d(d, n_dot_v);
            }
            if has_coat {
                pdf += p.clearcoat * coat_ndf.pdf_visible_reflected_given_d(dc, nc_dot_v);
            }
            if self.sheen().is_some() {
                pdf += p.sheen / (2.0 * PI);
            }
            pdf
        } else {
            0.0
        };
        (lobes, pdf)
    }

    /// A direction from the glass or the four opaque lobes, `u` three
    /// uniforms in [0, 1): `u[0] <` [`Self::glass_probability`] draws the
    /// glass ([`RoughDielectric::sample`] with `u[0]` rescaled; a smooth
    /// glass's specular sample keeps its weight, `τ` over that
    /// probability); else [`Self::opaque_direction`] with `u[0]` rescaled
    /// past it. A rough draw's pdf and weight are the whole mixture's.
    pub fn sample(&self, n: Vec3, v: Vec3, u: [f32; 3]) -> Option<BsdfSample> {
        let n_dot_v = v.dot(n);
        if n_dot_v <= 0.0 {
            return None;
        }
        if self.is_lambertian() {
            let l = Frame::from_normal(n).to_world(sample_cosine_hemisphere(u[1], u[2]));
            let lobes = self.lambertian_eval_pdf(l.dot(n), n_dot_v);
            return scattered_sample(l, lobes, BsdfFlags::DIFFUSE_REFLECTION, 1.0);
        }
        let nc = self.coat_normal_or(n);
        let p_glass = self.glass_probability(n_dot_v, v.dot(nc));
        if u[0] < p_glass {
            let s = self.glass().sample(n, v, [u[0] / p_glass, u[1], u[2]])?;
            if s.flags.is_specular() {
                let tau = self.transmission_weight();
                return Some(BsdfSample {
                    pdf: p_glass * s.pdf,
                    weight: s.weight * (tau / p_glass),
                    ..s
                });
            }
            return scattered_sample(s.l, self.eval_pdf_lobes(n, s.l, v), s.flags, s.eta);
        }
        let u0 = if p_glass > 0.0 {
            (u[0] - p_glass) / (1.0 - p_glass)
        } else {
            u[0]
        };
        // The lobe probabilities the direction was drawn by, at this same
        // view, weigh its pdf too: computed once, not twice.
        let (l, flags, p) = self.opaque_direction(n, v, nc, [u0, u[1], u[2]])?;
        scattered_sample(
            l,
            self.eval_pdf_parts::<true, true>(n, l, v, Some(p)),
            flags,
            1.0,
        )
    }

    /// The opaque share's direction from four lobes (V above the surface),
    /// `u` three uniforms in [0, 1): `u[0]`
    /// picks the lobe by [`Self::lobe_probabilities`] (diffuse, specular,
    /// coat, sheen in that order), then the cosine lobe, a visible normal
    /// of the base's GGX or of the coat's (about its own normal) with V
    /// reflected (`L = 2(V·m)m − V`), or a uniform direction of the
    /// hemisphere. A reflection below the surface is invalid (`None`, no
    /// resampling), as are V below the surface and a material that
    /// scatters nothing. With the lobe probabilities it chose by.
    fn opaque_direction(
        &self,
        n: Vec3,
        v: Vec3,
        nc: Vec3,
        u: [f32; 3],
    ) -> Option<(Vec3, BsdfFlags, LobeProbabilities)> {
        let p = self.lobe_probabilities(v.dot(n), v.dot(nc))?;
        let frame = Frame::from_normal(n);
        // The last lobe with a probability takes what rounding leaves above
        // the sum.
        let (to_specular, to_coat) = (p.diffuse + p.specular, p.diffuse + p.specular + p.clearcoat);
        let (l, flags) = if u[0] < p.diffuse {
            (
                frame.to_world(sample_cosine_hemisphere(u[1], u[2])),
                BsdfFlags::DIFFUSE_REFLECTION,
            )
        } else if u[0] < to_coat || p.sheen == 0.0 {
            let (ndf, frame) = if u[0] < to_specular || p.clearcoat == 0.0 {
                (self.ndf(), frame)
            } else {
                (self.coat_ndf(), Frame::from_normal(nc))
            };
            let m = frame.to_world(ndf.sample_visible_normal(frame.to_local(v), u[1], u[2]));
            let v_dot_m = v.dot(m);
            if v_dot_m <= 0.0 {
                return None;
            }
            (2.0 * v_dot_m * m - v, BsdfFlags::GLOSSY_REFLECTION)
        } else {
            (
                frame.to_world(sample_uniform_cone(u[1], u[2], 1.0)),
                BsdfFlags::GLOSSY_REFLECTION,
            )
        };
        if l.dot(n) <= 0.0 {
            return None;
        }
        Some((l, flags, p))
    }
}

/// The lobe choice of [`GltfPbr::sample`] at one view: each ≥ 0, summing
/// to 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeProbabilities {
    pub diffuse: f32,
    pub specular: f32,
    pub clearcoat: f32,
    pub sheen: f32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::GGX_ALPHA_MIN;
    use crate::rng::SampleStream;

    fn materials() -> Vec<GltfPbr> {
        let mut out = Vec::new();
        for (base, metallic, specular, colour, ior) in [
            (Vec3::new(0.8, 0.5, 0.2), 0.0, 1.0, Vec3::ONE, 1.5),
            (Vec3::new(0.9, 0.6, 0.3), 1.0, 1.0, Vec3::ONE, 1.5),
            (
                Vec3::new(0.7, 0.7, 0.7),
                0.4,
                0.5,
                Vec3::new(1.0, 0.5, 2.0),
                1.8,
            ),
            (Vec3::ZERO, 0.0, 0.0, Vec3::ONE, 1.5),
            (Vec3::ZERO, 0.0, 1.0, Vec3::ONE, 0.0),
            (Vec3::new(0.5, 0.5, 0.5), 0.0, 0.0, Vec3::ONE, 1.5),
        ] {
            for roughness in [0.0, 0.01, 0.1, 0.3, 0.7, 1.0] {
                out.push(GltfPbr {
                    base_color: base,
                    metallic,
                    roughness,
                    ior,
                    specular,
                    specular_color: colour,
                    ..GltfPbr::default()
                });
            }
        }
        // The first material under a coat, a sheen and both.
        let plastic = out[2];
        for (clearcoat, sheen_color) in [
            (1.0, Vec3::ZERO),
            (0.0, Vec3::new(0.9, 0.5, 0.2)),
            (0.5, Vec3::splat(0.6)),
        ] {
            for roughness in [0.0, 0.3, 1.0] {
                out.push(GltfPbr {
                    clearcoat,
                    clearcoat_roughness: roughness,
                    sheen_color,
                    sheen_roughness: roughness,
                    ..plastic
                });
            }
        }
        out
    }

    /// The combined eval+pdf changes no bit of either, over dielectrics,
    /// metals, a mix, black and pure-diffuse materials at every roughness
    /// and random directions on the whole sphere. Reusing D for the wrong
    /// half vector, or a pdf term without its lobe's probability, fails.
    #[test]
    fn eval_pdf_is_eval_and_pdf() {
        let mut checked = 0;
        for m in materials() {
            for i in 0..2000 {
                let mut r = SampleStream::new(6, i, 0);
                let mut dir = || {
                    let z = 2.0 * r.next_f32() - 1.0;
                    let phi = 2.0 * PI * r.next_f32();
                    let s = (1.0 - z * z).max(0.0).sqrt();
                    Vec3::new(s * phi.cos(), s * phi.sin(), z)
                };
                let (l, v) = (dir(), dir());
                let (lobes, pdf) = m.eval_pdf_lobes(Vec3::Z, l, v);
                let (e, p) = (m.eval_lobes(Vec3::Z, l, v), m.pdf(Vec3::Z, l, v));
                assert_eq!(
                    lobes.diffuse.to_array().map(f32::to_bits),
                    e.diffuse.to_array().map(f32::to_bits),
                    "{m:?} {l} {v}"
                );
                assert_eq!(
                    lobes.specular.to_array().map(f32::to_bits),
                    e.specular.to_array().map(f32::to_bits),
                    "{m:?} {l} {v}"
                );
                assert_eq!(pdf.to_bits(), p.to_bits(), "{m:?} {l} {v}");
                checked += usize::from(pdf > 0.0);
            }
        }
        // Both directions up in 1/4 of the 90 000 draws, a black material
        // in 6 of 45: ~19 500. The bound says the sweep is not vacuous.
        assert!(checked > 16_000, "only {checked} inputs had a non-zero pdf");
    }

    /// A Lambertian material's shortcut ([`GltfPbr::is_lambertian`]) is
    /// the general body it skips, bit for bit: eval and pdf against
    /// [`GltfPbr::opaque_eval_pdf_parts`], and a sample against the
    /// general sampler's direction and eval (no glass: its probability is
    /// 0), over the Cornell variant's colours, black, a pure red and every
    /// roughness (which the diffuse lobe ignores), with tilted normals and
    /// L and V anywhere on the sphere. Exact, as the two compute the same
    /// operations; `f/π` written as `f·(1/π)`, or the pdf's `1/π` left
    /// out, fails. Any other lobe turns the shortcut off.
    #[test]
    fn the_lambertian_shortcut_is_the_general_body() {
        let bits = |(lobes, pdf): (Lobes, f32)| {
            let [a, b] = [lobes.diffuse, lobes.specular].map(|c| c.to_array().map(f32::to_bits));
            (a, b, pdf.to_bits())
        };
        let sample_bits = |s: Option<BsdfSample>| {
            s.map(|s| {
                (
                    s.l.to_array().map(f32::to_bits),
                    s.pdf.to_bits(),
                    s.weight.to_array().map(f32::to_bits),
                    s.flags,
                )
            })
        };
        let (mut scattered, mut sampled) = (0, 0);
        for (k, base) in [
            Vec3::new(0.3, 0.45, 0.75),
            Vec3::new(0.85, 0.45, 0.1),
            Vec3::splat(0.8),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::ZERO,
        ]
        .into_iter()
        .enumerate()
        {
            for roughness in [0.0, 0.5, 1.0] {
                let g = GltfPbr {
                    base_color: base,
                    metallic: 0.0,
                    roughness,
                    specular: 0.0,
                    ..GltfPbr::default()
                };
                assert!(g.is_lambertian(), "{g:?}");
                for i in 0..4000 {
                    let mut r = SampleStream::new(17, i, k as u32);
                    let mut dir = || {
                        let z = 2.0 * r.next_f32() - 1.0;
                        let phi = 2.0 * PI * r.next_f32();
                        let s = (1.0 - z * z).max(0.0).sqrt();
                        Vec3::new(s * phi.cos(), s * phi.sin(), z)
                    };
                    let (n, l, v) = (dir(), dir(), dir());
                    let fast = g.eval_pdf_lobes(n, l, v);
                    let general = g.opaque_eval_pdf_parts::<true, true>(n, l, v, None);
                    assert_eq!(bits(fast), bits(general), "{g:?} n {n} l {l} v {v}");
                    scattered += usize::from(fast.1 > 0.0);
                    let u = [r.next_f32(), r.next_f32(), r.next_f32()];
                    let fast = g.sample(n, v, u);
                    let general = g.opaque_direction(n, v, n, u).and_then(|(l, flags, p)| {
                        let lp = g.opaque_eval_pdf_parts::<true, true>(n, l, v, Some(p));
                        scattered_sample(l, lp, flags, 1.0)
                    });
                    assert_eq!(
                        sample_bits(fast),
                        sample_bits(general),
                        "{g:?} n {n} v {v} u {u:?}"
                    );
                    sampled += usize::from(fast.is_some());
                }
            }
        }
        // L and V both above N in 1/4 of 60 000 draws, V above in half of
        // them, black in 1 of 5: ~12 000 and ~24 000. Not vacuous.
        assert!(
            scattered > 10_000 && sampled > 20_000,
            "{scattered} evals, {sampled} samples"
        );
        let lambertian = GltfPbr {
            metallic: 0.0,
            specular: 0.0,
            ..GltfPbr::default()
        };
        for other in [
            GltfPbr {
                specular: 1e-3,
                ..lambertian
            },
            GltfPbr {
                metallic: 1e-3,
                ..lambertian
            },
            GltfPbr {
                clearcoat: 1e-3,
                ..lambertian
            },
            GltfPbr {
                sheen_color: Vec3::new(0.0, 1e-3, 0.0),
                ..lambertian
            },
            GltfPbr {
                transmission: 1e-3,
                ..lambertian
            },
        ] {
            assert!(!other.is_lambertian(), "{other:?}");
        }
    }

    /// The lobes by hand: a dielectric is diffuse and glossy, a metal
    /// glossy only, specular 0 leaves the diffuse lobe alone, a black
    /// dielectric without specular has none, and under the near-mirror
    /// rule (Phong 1000 ↔ GGX α ≈ 0.0447) a smooth metal is specular and
    /// a rough one glossy, and so is a smooth metal under a rough coat or
    /// a sheen; a coat or a sheen alone over black is glossy. Swapping a
    /// flag, ignoring the metalness or a layer, fails.
    #[test]
    fn lobes_follow_the_parameters() {
        let off = BsdfContext::default();
        let rule = BsdfContext {
            near_mirror_alpha: 1000.0,
            ..off
        };
        let m = |metallic, specular, roughness, base| GltfPbr {
            base_color: base,
            metallic,
            roughness,
            specular,
            ..GltfPbr::default()
        };
        let (c, z) = (Vec3::new(0.6, 0.3, 0.1), Vec3::ZERO);
        let plastic = BsdfFlags::DIFFUSE_REFLECTION | BsdfFlags::GLOSSY_REFLECTION;
        for (metallic, specular, roughness, base, ctx, want) in [
            (0.0, 1.0, 0.5, c, &off, plastic),
            (1.0, 1.0, 0.5, c, &off, BsdfFlags::GLOSSY_REFLECTION),
            (0.0, 0.0, 0.5, c, &off, BsdfFlags::DIFFUSE_REFLECTION),
            (0.0, 0.0, 0.5, z, &off, BsdfFlags::EMPTY),
            (1.0, 1.0, 0.2, c, &rule, BsdfFlags::SPECULAR_REFLECTION),
            (1.0, 1.0, 0.22, c, &rule, BsdfFlags::GLOSSY_REFLECTION),
            (0.0, 1.0, 0.0, c, &rule, plastic),
        ] {
            let g = m(metallic, specular, roughness, base);
            assert_eq!(g.lobes(ctx), want, "{g:?} under {ctx:?}");
        }
        let smooth_metal = m(1.0, 1.0, 0.2, c);
        let coat = |clearcoat, clearcoat_roughness| GltfPbr {
            clearcoat,
            clearcoat_roughness,
            ..smooth_metal
        };
        let sheen = GltfPbr {
            sheen_color: c,
            ..smooth_metal
        };
        let black = m(0.0, 0.0, 0.5, z);
        for (g, ctx, want) in [
            (coat(1.0, 0.1), &rule, BsdfFlags::SPECULAR_REFLECTION),
            (coat(1.0, 0.5), &rule, BsdfFlags::GLOSSY_REFLECTION),
            (coat(0.0, 0.5), &rule, BsdfFlags::SPECULAR_REFLECTION),
            (sheen, &rule, BsdfFlags::GLOSSY_REFLECTION),
            (
                GltfPbr {
                    clearcoat: 1.0,
                    ..black
                },
                &off,
                BsdfFlags::GLOSSY_REFLECTION,
            ),
            (
                GltfPbr {
                    sheen_color: c,
                    ..black
                },
                &off,
                BsdfFlags::GLOSSY_REFLECTION,
            ),
        ] {
            assert_eq!(g.lobes(ctx), want, "{g:?} under {ctx:?}");
        }
    }

    /// The declared defaults are glTF's: white base colour, metallic and
    /// roughness 1, ior 1.5, specular 1 and a white specular colour, no
    /// clear coat (factor 0, roughness 0) and no sheen (black, roughness 0).
    #[test]
    fn defaults_are_gltfs() {
        let d = GltfPbr::default();
        assert_eq!(
            (
                d.base_color,
                d.metallic,
                d.roughness,
                d.ior,
                d.specular,
                d.specular_color
            ),
            (Vec3::ONE, 1.0, 1.0, 1.5, 1.0, Vec3::ONE)
        );
        assert_eq!(
            (
                d.clearcoat,
                d.clearcoat_roughness,
                d.sheen_color,
                d.sheen_roughness
            ),
            (0.0, 0.0, Vec3::ZERO, 0.0)
        );
        assert!(d.sheen().is_none());
        assert!((d.dielectric_f0() - Vec3::splat(0.04)).abs().max_element() < 1e-8);
        assert_eq!(d.ndf().alpha, 1.0);
        let smooth = GltfPbr {
            roughness: 0.0,
            ..d
        };
        assert_eq!(smooth.ndf().alpha, GGX_ALPHA_MIN);
    }
}
