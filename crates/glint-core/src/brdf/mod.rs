//! The material seam. A material is its emitted radiance plus a scattering
//! *model*, one of a closed set dispatched by tag (pbrt-v4's `BxDF`); each
//! model lives in its own file with its parameter list: the chapter's
//! Cook–Torrance with the Phong NDF ([`cook_torrance`], [`phong`]), and
//! glTF 2.0's metallic-roughness BRDF with GGX and its clear-coat and
//! sheen layers ([`gltf_pbr`], [`ggx`], [`sheen`]).
//! `shaders/brdf.wgsl` mirrors this dispatch with a `switch` on
//! `Material.model`, and each model file has its WGSL twin named after it
//! (`brdf_cook_torrance.wgsl`, `brdf_phong.wgsl`, `brdf_gltf_pbr.wgsl`,
//! `brdf_ggx.wgsl`, `brdf_sheen.wgsl`), function for function, in the same order of
//! operations.
//!
//! At a hit the integrator turns the material into a [`Bsdf`] (the model
//! with the trace's [`BsdfContext`] applied) and asks it for its lobe
//! [`BsdfFlags`]; it never asks which model it is.
//!
//! The contract every model follows (Falcor's `IBxDF`, pbrt-v4's `BxDF`,
//! Mitsuba 3's `BSDF`), over the whole sphere of directions:
//! - all vectors are unit and in world space; `v` points to the viewer and
//!   `l` to the light, both away from the surface; `n` is the shading
//!   normal on the viewer's side of the geometric surface (the integrator
//!   flips it there, so a model is two-sided unless it looks at η);
//! - `l` may be anywhere: above `n` is reflection, below it transmission,
//!   and a model gives 0 (value and pdf) for the lobes it does not have, as
//!   its [`BsdfFlags`] say;
//! - `eval` returns `f·cos = f(l, v)·|N·L|`, the cosine included, and for
//!   transmission the radiance scale `1/η²` across the interface (pbrt-v4's
//!   `TransportMode::Radiance`);
//! - pdfs are per unit solid angle of `l`; a sample's `weight` is
//!   `eval / pdf`, and a sampler may reject a draw (`None`: zero
//!   contribution), so a pdf may integrate to less than 1;
//! - a sample carries the flags of the lobe it was drawn from and the
//!   relative index of refraction η it crossed (1 for reflection);
//! - a delta lobe (`SPECULAR`) gives 0 from `eval` and `pdf`, and its
//!   samples carry the probability of choosing it as their `pdf`. The one
//!   exception is the near-mirror rule ([`BsdfContext`]): the Phong lobe
//!   it flags specular keeps its finite `eval` and `pdf`, which is
//!   unbiased because the rule applies only where that lobe is the
//!   surface's only one (no light sample then weighs against it).
//!
//! Adding a model: `docs/extending.md`.

use glam::{DVec3, Vec3};

pub mod cook_torrance;
pub mod dielectric;
pub mod flags;
pub mod ggx;
pub mod ggx_albedo;
pub mod gltf_pbr;
pub mod params;
pub mod phong;
pub mod sheen;
pub mod sheen_albedo;

pub use cook_torrance::{CookTorrance, NV_EPSILON, fresnel_schlick};
pub use dielectric::{MicrofacetKind, RoughDielectric, beer_lambert, fresnel_dielectric};
pub use flags::BsdfFlags;
pub use ggx::{GGX_ALPHA_MIN, GgxNdf};
pub use gltf_pbr::GltfPbr;
pub use params::{Param, ParamKind, ParamMut, ParamValue, Scale};
pub use phong::{ALPHA_MAX, G1_FIT_LIMIT, G1Form, PhongNdf, SQRT_PI, clamp_alpha};
pub use sheen::{CharlieSheen, SHEEN_ROUGHNESS_MIN};

/// `Material.model` of [`ModelKind::CookTorrance`], shared with WGSL.
pub const MODEL_COOK_TORRANCE: u32 = 0;
/// `Material.model` of [`ModelKind::GltfPbr`], shared with WGSL.
pub const MODEL_GLTF_PBR: u32 = 1;
/// `Material.model` of [`ModelKind::Dielectric`], shared with WGSL.
pub const MODEL_DIELECTRIC: u32 = 2;

/// The scattering models, by the tag the GPU material carries.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// The chapter's Cook–Torrance with the Phong NDF ([`CookTorrance`]).
    CookTorrance = MODEL_COOK_TORRANCE,
    /// glTF 2.0's metallic-roughness BRDF with GGX ([`GltfPbr`]).
    GltfPbr = MODEL_GLTF_PBR,
    /// A rough dielectric interface with the Phong NDF, reflecting and
    /// refracting ([`RoughDielectric`]).
    Dielectric = MODEL_DIELECTRIC,
}

impl ModelKind {
    pub const ALL: &[ModelKind] = &[
        ModelKind::CookTorrance,
        ModelKind::GltfPbr,
        ModelKind::Dielectric,
    ];

    /// The name scene files and `glint brdf --model` use.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::CookTorrance => "cook-torrance",
            ModelKind::GltfPbr => "gltf-pbr",
            ModelKind::Dielectric => "dielectric",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|k| k.name() == name)
    }

    pub fn params(self) -> &'static [Param] {
        match self {
            ModelKind::CookTorrance => cook_torrance::PARAMS,
            ModelKind::GltfPbr => gltf_pbr::PARAMS,
            ModelKind::Dielectric => dielectric::PARAMS,
        }
    }

    /// The model with every parameter at its declared default.
    pub fn default_model(self) -> Model {
        match self {
            ModelKind::CookTorrance => Model::CookTorrance(CookTorrance::default()),
            ModelKind::GltfPbr => Model::GltfPbr(GltfPbr::default()),
            ModelKind::Dielectric => Model::Dielectric(RoughDielectric::default()),
        }
    }
}

/// A scattering model with its parameter values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    CookTorrance(CookTorrance),
    GltfPbr(GltfPbr),
    Dielectric(RoughDielectric),
}

impl Model {
    pub fn kind(&self) -> ModelKind {
        match self {
            Model::CookTorrance(_) => ModelKind::CookTorrance,
            Model::GltfPbr(_) => ModelKind::GltfPbr,
            Model::Dielectric(_) => ModelKind::Dielectric,
        }
    }

    pub fn params(&self) -> &'static [Param] {
        self.kind().params()
    }

    /// Values in [`Self::params`] order.
    pub fn values(&self) -> Vec<ParamValue> {
        match self {
            Model::CookTorrance(m) => m.values(),
            Model::GltfPbr(m) => m.values(),
            Model::Dielectric(m) => m.values(),
        }
    }

    /// Mutable values in [`Self::params`] order.
    pub fn values_mut(&mut self) -> Vec<ParamMut<'_>> {
        match self {
            Model::CookTorrance(m) => m.values_mut(),
            Model::GltfPbr(m) => m.values_mut(),
            Model::Dielectric(m) => m.values_mut(),
        }
    }

    /// Sets the parameter called `name`; false when the model has none of
    /// that name and kind.
    pub fn set(&mut self, name: &str, v: ParamValue) -> bool {
        let i = self.params().iter().position(|p| p.name == name);
        match i.and_then(|i| self.values_mut().into_iter().nth(i)) {
            Some(slot) => slot.set(v),
            None => false,
        }
    }

    /// The parameters as the GPU material's payload holds them: the
    /// values in [`Self::params`] order, a colour as three words (its
    /// red, green, blue), then the model's per-hit inputs (glTF's coat
    /// normal at [`gltf_pbr::COAT_NORMAL_WORD`], the side V is on at its
    /// and the dielectric's `ENTERING_WORD`), the rest 0. The model's
    /// WGSL file reads them back in `MODEL_from_material`.
    pub fn gpu_payload(&self) -> [f32; MATERIAL_PAYLOAD_WORDS] {
        let mut words = [0.0; MATERIAL_PAYLOAD_WORDS];
        let mut i = 0;
        for (p, v) in self.params().iter().zip(self.values()) {
            let w: &[f32] = match &v {
                ParamValue::Scalar(x) => std::slice::from_ref(x),
                ParamValue::Colour(c) => c.as_ref(),
            };
            let n = p.kind.words();
            words[i..i + n].copy_from_slice(&w[..n]);
            i += n;
        }
        match self {
            Model::GltfPbr(m) => {
                let at = gltf_pbr::COAT_NORMAL_WORD;
                words[at..at + 3].copy_from_slice(&m.coat_normal.to_array());
                words[gltf_pbr::ENTERING_WORD] = f32::from(u8::from(m.entering));
            }
            Model::Dielectric(m) => {
                words[dielectric::ENTERING_WORD] = f32::from(u8::from(m.entering));
            }
            Model::CookTorrance(_) => {}
        }
        words
    }

    /// The model with the trace's context applied (the Phong lobes' G1
    /// form).
    pub fn in_context(self, ctx: &BsdfContext) -> Self {
        match self {
            Model::CookTorrance(m) => Model::CookTorrance(m.in_context(ctx)),
            Model::GltfPbr(m) => Model::GltfPbr(m.in_context(ctx)),
            Model::Dielectric(m) => Model::Dielectric(m.in_context(ctx)),
        }
    }

    /// The model at a hit ([`HitShading`]): glTF's coat takes its own
    /// normal ([`GltfPbr::coat_normal`]), glTF's glass and the dielectric
    /// the side V is on ([`RoughDielectric::entering`]); the chapter's
    /// model takes nothing.
    pub fn at_hit(self, hit: &HitShading) -> Self {
        match self {
            Model::CookTorrance(m) => Model::CookTorrance(m),
            Model::GltfPbr(m) => Model::GltfPbr(GltfPbr {
                coat_normal: hit.coat_normal,
                entering: hit.front,
                ..m
            }),
            Model::Dielectric(m) => Model::Dielectric(RoughDielectric {
                entering: hit.front,
                ..m
            }),
        }
    }

    /// Beer–Lambert's absorption coefficient σ (per unit length, per
    /// channel) of the volume a closed mesh of this material bounds, which
    /// the integrator applies to the path segments inside: the
    /// dielectric's ([`RoughDielectric::absorption`]) and glTF's glass's
    /// ([`GltfPbr::absorption`]); 0 for the chapter's model and a thin
    /// wall.
    pub fn absorption(&self) -> Vec3 {
        match self {
            Model::Dielectric(m) => m.absorption(),
            Model::GltfPbr(m) => m.absorption(),
            Model::CookTorrance(_) => Vec3::ZERO,
        }
    }

    /// The lobes these parameters give under `ctx`.
    pub fn lobes(&self, ctx: &BsdfContext) -> BsdfFlags {
        match self {
            Model::CookTorrance(m) => m.lobes(ctx),
            Model::GltfPbr(m) => m.lobes(ctx),
            Model::Dielectric(m) => m.lobes(ctx),
        }
    }

    /// The model a GPU material's tag and payload hold, the inverse of
    /// [`Self::gpu_payload`]; `None` for a tag no model has.
    pub fn from_gpu(tag: u32, payload: &[f32; MATERIAL_PAYLOAD_WORDS]) -> Option<Self> {
        let kind = ModelKind::ALL.iter().copied().find(|k| *k as u32 == tag)?;
        let mut model = kind.default_model();
        let mut i = 0;
        for slot in model.values_mut() {
            match slot {
                ParamMut::Scalar(x) => {
                    *x = payload[i];
                    i += 1;
                }
                ParamMut::Colour(c) => {
                    *c = Vec3::new(payload[i], payload[i + 1], payload[i + 2]);
                    i += 3;
                }
            }
        }
        match &mut model {
            Model::GltfPbr(m) => {
                let at = gltf_pbr::COAT_NORMAL_WORD;
                m.coat_normal = Vec3::from_slice(&payload[at..at + 3]);
                m.entering = payload[gltf_pbr::ENTERING_WORD] != 0.0;
            }
            Model::Dielectric(m) => m.entering = payload[dielectric::ENTERING_WORD] != 0.0,
            Model::CookTorrance(_) => {}
        }
        Some(model)
    }

    /// The Cook–Torrance parameters, when that is the model.
    pub fn as_cook_torrance(&self) -> Option<&CookTorrance> {
        match self {
            Model::CookTorrance(m) => Some(m),
            _ => None,
        }
    }

    pub fn as_cook_torrance_mut(&mut self) -> Option<&mut CookTorrance> {
        match self {
            Model::CookTorrance(m) => Some(m),
            _ => None,
        }
    }

    /// The glTF parameters, when that is the model.
    pub fn as_gltf_pbr(&self) -> Option<&GltfPbr> {
        match self {
            Model::GltfPbr(m) => Some(m),
            _ => None,
        }
    }

    /// The value of the parameter called `name`.
    pub fn get(&self, name: &str) -> Option<ParamValue> {
        let i = self.params().iter().position(|p| p.name == name)?;
        self.values().get(i).copied()
    }
}

/// Where the sheen's albedo table starts in [`albedo_tables`]
/// (`SHEEN_ALBEDO_OFFSET` in `shaders/common.wgsl`).
pub const SHEEN_ALBEDO_OFFSET: usize = ggx::ALBEDO_NODES * ggx::ALBEDO_NODES;

/// The GPU's `albedo_tables` binding: GGX's albedo table
/// ([`ggx_albedo::GGX_ALBEDO`]) then the sheen's
/// ([`sheen_albedo::SHEEN_ALBEDO`], from [`SHEEN_ALBEDO_OFFSET`]).
pub fn albedo_tables() -> Vec<f32> {
    [ggx_albedo::GGX_ALBEDO, sheen_albedo::SHEEN_ALBEDO].concat()
}

/// The words of the GPU material's payload (`MATERIAL_PAYLOAD_WORDS` in
/// `shaders/common.wgsl`): room for any model's parameter list, a colour
/// taking three, and its per-hit inputs (glint-gpu's layout test checks
/// every model fits); 28 keeps the GPU material a multiple of 16 bytes.
pub const MATERIAL_PAYLOAD_WORDS: usize = 28;

/// What the trace tells every BSDF it builds, beside the material's own
/// parameters (Mitsuba 3's `BSDFContext`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BsdfContext {
    /// The Smith G1 form of every Phong lobe.
    pub g1: G1Form,
    /// The near-mirror rule: a Phong lobe with `alpha ≥` this that is its
    /// surface's only lobe (no diffuse) counts as specular, so no light is
    /// sampled there and an emitter its ray hits gets MIS weight 1. 0 = off.
    /// Unbiased either way: it trades shadow rays for variance.
    pub near_mirror_alpha: f32,
    /// Energy compensation of every GGX lobe (Turquin 2019): what
    /// single scattering loses, returned. Off by default, as glTF's BRDF
    /// has none.
    pub ggx_compensation: bool,
}

/// What a model may take from the hit beside its material (pbrt-v4's
/// `SurfaceInteraction` as a `BSDF` sees it), given on the viewer's side:
/// `bsdf_at_hit` in WGSL.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HitShading {
    /// The clear coat's own shading normal (`ZERO`: the shading normal).
    pub coat_normal: Vec3,
    /// V is on the front of the surface (the side its geometric normal
    /// points to: outside a closed mesh).
    pub front: bool,
}

/// The scattering at one surface point: the model with the trace's
/// context applied, and its lobes (pbrt-v4's `BSDF`). Made by
/// [`Material::bsdf`] at each hit; `eval_pdf` and `sample` follow the
/// module's contract.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bsdf {
    model: Model,
    flags: BsdfFlags,
}

impl Bsdf {
    pub fn new(model: Model, ctx: &BsdfContext) -> Self {
        let flags = model.lobes(ctx);
        Self {
            model: model.in_context(ctx),
            flags,
        }
    }

    /// The same at a hit ([`Model::at_hit`]): what a model takes from
    /// the point beside its material.
    pub fn at_hit(self, hit: &HitShading) -> Self {
        Self {
            model: self.model.at_hit(hit),
            ..self
        }
    }

    /// Beer–Lambert's σ of the volume behind this point ([`Model::absorption`]).
    pub fn absorption(&self) -> Vec3 {
        self.model.absorption()
    }

    /// The lobes this point has.
    pub fn flags(&self) -> BsdfFlags {
        self.flags
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    /// [`eval_scattering`] and [`pdf_brdf`] at once.
    pub fn eval_pdf(&self, n: Vec3, l: Vec3, v: Vec3) -> (Vec3, f32) {
        model_eval_pdf(&self.model, n, l, v)
    }

    /// A direction from the model's sampler. A BSDF whose lobes all count
    /// as specular (the near-mirror rule) flags its samples specular too.
    pub fn sample(&self, n: Vec3, v: Vec3, u: [f32; 3]) -> Option<BsdfSample> {
        let mut s = model_sample(&self.model, n, v, u)?;
        if !self.flags.is_non_specular() {
            s.flags = s.flags.as_specular();
        }
        Some(s)
    }
}

/// A material: a scattering model and the radiance it emits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub model: Model,
    pub emission: Vec3,
}

impl Default for Material {
    fn default() -> Self {
        Self::cook_torrance(Vec3::splat(0.5), Vec3::ZERO, 1.0)
    }
}

impl Material {
    /// The chapter's material: Cook–Torrance with diffuse colour `kd`,
    /// specular colour `ks` and Phong exponent `alpha`, not emitting.
    pub fn cook_torrance(kd: Vec3, ks: Vec3, alpha: f32) -> Self {
        Self {
            model: Model::CookTorrance(CookTorrance {
                kd,
                ks,
                alpha,
                g1: G1Form::Fit,
            }),
            emission: Vec3::ZERO,
        }
    }

    /// A pure emitter of `radiance` that scatters nothing (black Kd and
    /// Ks): the studio's lights and the environment's radiance.
    pub fn emitter(radiance: Vec3) -> Self {
        Self::cook_torrance(Vec3::ZERO, Vec3::ZERO, 1.0).with_emission(radiance)
    }

    pub fn with_emission(self, emission: Vec3) -> Self {
        Self { emission, ..self }
    }

    /// The BSDF this material gives under the trace's context.
    pub fn bsdf(&self, ctx: &BsdfContext) -> Bsdf {
        Bsdf::new(self.model, ctx)
    }

    /// Whether a value a user or file gave is unusable: NaN/Inf or negative
    /// colours, a scalar NaN/Inf or below its minimum, or a bad emission.
    /// Returns the offending field.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let params = self.model.params();
        if let Some((p, _)) = params
            .iter()
            .zip(self.model.values())
            .find(|(p, v)| p.is_invalid(*v))
        {
            return Some(p.name);
        }
        if !self.emission.is_finite() || self.emission.min_element() < 0.0 {
            return Some("emission");
        }
        None
    }

    /// Notes for values the model clamps (a scalar above its maximum).
    pub fn clamp_notes(&self) -> Vec<String> {
        self.model
            .params()
            .iter()
            .zip(self.model.values())
            .filter_map(|(p, v)| p.above_max_note(v))
            .collect()
    }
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

/// A direction drawn by [`sample_brdf`] (pbrt-v4's `BSDFSample`):
/// `weight = eval_scattering / pdf`, the flags of the lobe drawn, and the
/// relative index of refraction `eta` crossed (1 for reflection).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    pub l: Vec3,
    pub pdf: f32,
    pub weight: Vec3,
    pub flags: BsdfFlags,
    pub eta: f32,
}

/// A reflected direction `l` a model drew with the lobe `flags`, given its
/// eval and pdf there ([`scattered_sample`] with η = 1).
pub(crate) fn reflected_sample(
    l: Vec3,
    lobes_pdf: (Lobes, f32),
    flags: BsdfFlags,
) -> Option<BsdfSample> {
    scattered_sample(l, lobes_pdf, flags, 1.0)
}

/// A direction `l` a model drew with the lobe `flags`, crossing the
/// relative index `eta` (1 for reflection), given its eval and pdf there:
/// `None` where the pdf is not positive and finite or the weight
/// `eval/pdf` is not finite (the sampler's invalid draws).
pub(crate) fn scattered_sample(
    l: Vec3,
    (lobes, pdf): (Lobes, f32),
    flags: BsdfFlags,
    eta: f32,
) -> Option<BsdfSample> {
    if !(pdf > 0.0 && pdf.is_finite()) {
        return None;
    }
    let weight = lobes.total() / pdf;
    if !weight.is_finite() {
        return None;
    }
    Some(BsdfSample {
        l,
        pdf,
        weight,
        flags,
        eta,
    })
}

/// `f(L, V)·(N·L)` lobe by lobe, the chapter's `EvalScattering`.
pub fn eval_scattering_lobes(n: Vec3, l: Vec3, v: Vec3, mat: &Material) -> Lobes {
    match &mat.model {
        Model::CookTorrance(m) => m.eval_lobes(n, l, v),
        Model::GltfPbr(m) => m.eval_lobes(n, l, v),
        Model::Dielectric(m) => m.eval_lobes(n, l, v),
    }
}

/// `f(L, V)·(N·L)`, the chapter's `EvalScattering`.
pub fn eval_scattering(n: Vec3, l: Vec3, v: Vec3, mat: &Material) -> Vec3 {
    eval_scattering_lobes(n, l, v, mat).total()
}

/// The solid-angle pdf of [`sample_brdf`] drawing `l`, the chapter's
/// `pdfBrdf`.
#[inline]
pub fn pdf_brdf(n: Vec3, l: Vec3, v: Vec3, mat: &Material) -> f32 {
    match &mat.model {
        Model::CookTorrance(m) => m.pdf(n, l, v),
        Model::GltfPbr(m) => m.pdf(n, l, v),
        Model::Dielectric(m) => m.pdf(n, l, v),
    }
}

/// [`eval_scattering`] and [`pdf_brdf`] at once, for the light-sample path
/// (a model shares its work between them: the half vector and D).
#[inline]
pub fn eval_pdf(n: Vec3, l: Vec3, v: Vec3, mat: &Material) -> (Vec3, f32) {
    model_eval_pdf(&mat.model, n, l, v)
}

#[inline]
fn model_eval_pdf(model: &Model, n: Vec3, l: Vec3, v: Vec3) -> (Vec3, f32) {
    match model {
        Model::CookTorrance(m) => {
            let (lobes, pdf) = m.eval_pdf_lobes(n, l, v);
            (lobes.total(), pdf)
        }
        Model::GltfPbr(m) => {
            let (lobes, pdf) = m.eval_pdf_lobes(n, l, v);
            (lobes.total(), pdf)
        }
        Model::Dielectric(m) => {
            let (lobes, pdf) = m.eval_pdf_lobes(n, l, v);
            (lobes.total(), pdf)
        }
    }
}

/// A direction from the model's sampler, the chapter's `SampleBRDF`, with
/// `u` three uniforms in [0, 1).
pub fn sample_brdf(n: Vec3, v: Vec3, mat: &Material, u: [f32; 3]) -> Option<BsdfSample> {
    model_sample(&mat.model, n, v, u)
}

fn model_sample(model: &Model, n: Vec3, v: Vec3, u: [f32; 3]) -> Option<BsdfSample> {
    match model {
        Model::CookTorrance(m) => m.sample(n, v, u),
        Model::GltfPbr(m) => m.sample(n, v, u),
        Model::Dielectric(m) => m.sample(n, v, u),
    }
}

/// Directional albedo `∫ f·cos dL` of each lobe for view angle `theta_v`
/// (radians from N), estimated with [`sample_brdf`] from `samples` draws of
/// a fixed-seed stream (sums in f64). Returns the mean of each lobe and the
/// standard error of the total ([`directional_albedo_by_side`] also splits
/// it into reflected and transmitted light).
pub fn directional_albedo(mat: &Material, theta_v: f32, samples: u32, seed: u32) -> (Lobes, Vec3) {
    let a = directional_albedo_by_side(mat, theta_v, samples, seed);
    (a.lobes, a.stderr)
}

/// What [`directional_albedo_by_side`] measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Albedo {
    /// `∫ f·|cos| dL` lobe by lobe (a transmitted lobe's with its `1/η²`
    /// radiance scale, as the contract's `eval`).
    pub lobes: Lobes,
    /// The fraction of the light arriving along V that leaves above the
    /// surface, and below it (the transmitted flux: `η²` undoes the
    /// radiance scale, so a smooth clear interface gives R + T = 1).
    pub reflected: Vec3,
    pub transmitted: Vec3,
    /// The standard error of the lobes' total.
    pub stderr: Vec3,
}

/// [`directional_albedo`] with the light split by side: a sample's weight
/// `f·|cos|/pdf` (a delta lobe's carried by the sample, its eval being 0)
/// counts as reflected where L is above the surface, and times `η²` as
/// transmitted where it is below.
pub fn directional_albedo_by_side(mat: &Material, theta_v: f32, samples: u32, seed: u32) -> Albedo {
    let n = Vec3::Z;
    let v = Vec3::new(theta_v.sin(), 0.0, theta_v.cos()).normalize();
    let (mut sd, mut ss, mut s2) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    let (mut sr, mut st) = (DVec3::ZERO, DVec3::ZERO);
    for i in 0..samples {
        let mut rng = crate::rng::SampleStream::new(seed, i, 0);
        let u = [rng.next_f32(), rng.next_f32(), rng.next_f32()];
        if let Some(s) = sample_brdf(n, v, mat, u) {
            let lobes = if s.flags.is_specular() {
                Lobes {
                    diffuse: Vec3::ZERO,
                    specular: s.weight * s.pdf,
                }
            } else {
                eval_scattering_lobes(n, s.l, v, mat)
            };
            let d = (lobes.diffuse / s.pdf).as_dvec3();
            let sp = (lobes.specular / s.pdf).as_dvec3();
            sd += d;
            ss += sp;
            s2 += (d + sp) * (d + sp);
            if s.l.dot(n) > 0.0 {
                sr += d + sp;
            } else {
                st += (d + sp) * f64::from(s.eta * s.eta);
            }
        }
    }
    let n_s = f64::from(samples.max(2));
    let mean = Lobes {
        diffuse: (sd / n_s).as_vec3(),
        specular: (ss / n_s).as_vec3(),
    };
    let m = (sd + ss) / n_s;
    let var = (s2 / n_s - m * m).max(DVec3::ZERO) * (n_s / (n_s - 1.0));
    Albedo {
        lobes: mean,
        reflected: (sr / n_s).as_vec3(),
        transmitted: (st / n_s).as_vec3(),
        stderr: (var / n_s).map(f64::sqrt).as_vec3(),
    }
}
