// Mirror of glint-core::brdf (mod.rs): the material seam. The model
// functions dispatch on `Material.model` to the model's file
// (brdf_cook_torrance.wgsl, brdf_gltf_pbr.wgsl, brdf_dielectric.wgsl); an unknown tag scatters nothing. A WGSL
// Material is its model's tag and payload, so Rust's model_eval_pdf and
// model_sample are eval_pdf and sample_brdf here; the bsdf_* functions are
// brdf::Bsdf's. The contract every model follows is in mod.rs's doc
// comment; the lobe flags are brdf_flags.wgsl; the MIS weights are in
// mis.wgsl.

// The BSDF context (brdf::BsdfContext, from TraceSettings): the G1 form of
// every Phong lobe (phong::G1Form: 0 the chapter's fit, 1 the closed form
// it fits) and the near-mirror alpha (0: off).
override G1_FORM: u32 = 0u;
override NEAR_MIRROR_ALPHA: f32 = 0.0;
// brdf::BsdfContext::ggx_compensation: 1 on (Turquin 2019), 0 off.
override GGX_COMPENSATION: u32 = 0u;
// The scene's model kinds, a bit per MODEL_* tag (Scene::model_kinds_mask):
// a model the scene lacks has its arms compiled out of every dispatch
// (the chapter's is always in: emitters and defaults use it).
override MODEL_KINDS: u32 = 0xffffffffu;
override HAS_GLTF_PBR: bool = (MODEL_KINDS & (1u << MODEL_GLTF_PBR)) != 0u;
override HAS_DIELECTRIC: bool = (MODEL_KINDS & (1u << MODEL_DIELECTRIC)) != 0u;
override HAS_GLTF_TRANSMISSION: bool = (MODEL_KINDS & GLTF_TRANSMISSION_FEATURE) != 0u;

// (m, 1) or (0, 0) where |L + V| is too small to give a direction.
fn half_vector(l: vec3<f32>, v: vec3<f32>) -> vec4<f32> {
    let h = l + v;
    let len2 = length_sq3(h);
    if (len2 > 1.0e-12) {
        return vec4<f32>(h / sqrt(len2), 1.0);
    }
    return vec4<f32>(0.0);
}

struct Lobes {
    diffuse: vec3<f32>,
    specular: vec3<f32>,
}

// A model's `eval_pdf_lobes`: Rust's `(Lobes, f32)`.
struct LobesPdf {
    lobes: Lobes,
    pdf: f32,
}

// brdf::BsdfSample; `valid` is Rust's `Some`.
struct BsdfSample {
    l: vec3<f32>,
    pdf: f32,
    weight: vec3<f32>,
    flags: u32,
    eta: f32,
    valid: bool,
}

fn invalid_sample() -> BsdfSample {
    return BsdfSample(vec3<f32>(0.0), 0.0, vec3<f32>(0.0), 0u, 1.0, false);
}

// brdf::reflected_sample: `l` drawn with the lobe `flags`, given its eval
// and pdf there; invalid where the pdf is not positive and finite or the
// weight is not finite.
fn reflected_sample(l: vec3<f32>, lp: LobesPdf, flags: u32) -> BsdfSample {
    return scattered_sample(l, lp, flags, 1.0);
}

// brdf::scattered_sample: the same crossing the relative index `eta`.
fn scattered_sample(l: vec3<f32>, lp: LobesPdf, flags: u32, eta: f32) -> BsdfSample {
    let pdf = lp.pdf;
    if (!(pdf > 0.0 && pdf < f32_inf())) {
        return invalid_sample();
    }
    let weight = (lp.lobes.diffuse + lp.lobes.specular) / pdf;
    if (!is_finite3(weight)) {
        return invalid_sample();
    }
    return BsdfSample(l, pdf, weight, flags, eta, true);
}

// brdf::Bsdf: the material's model under the context (the G1_FORM and
// NEAR_MIRROR_ALPHA overrides) and its lobes.
struct Bsdf {
    mat: Material,
    flags: u32,
}

fn bsdf_new(mat: Material) -> Bsdf {
    return Bsdf(mat, model_lobes(mat));
}

// Bsdf::at_hit (brdf::HitShading): the coat's own shading normal at this
// hit (0: the shading normal) for the models with a coat, and whether V is
// on the front of the surface for the dielectric.
fn bsdf_at_hit(b: Bsdf, nc: vec3<f32>, front: bool) -> Bsdf {
    switch b.mat.model {
        case MODEL_GLTF_PBR: {
            if (HAS_GLTF_PBR) {
                return Bsdf(gltf_pbr_material_at_hit(b.mat, nc, front), b.flags);
            }
        }
        case MODEL_DIELECTRIC: {
            if (HAS_DIELECTRIC) {
                return Bsdf(dielectric_material_at_hit(b.mat, front), b.flags);
            }
        }
        default: {
            return b;
        }
    }
    // A model compiled out (not in MODEL_KINDS) takes nothing from the hit.
    return b;
}

// Bsdf::absorption (Model::absorption): Beer-Lambert's sigma of the
// volume behind the point; 0 but for the dielectric and glTF's glass.
fn bsdf_absorption(b: Bsdf) -> vec3<f32> {
    switch b.mat.model {
        case MODEL_GLTF_PBR: {
            if (HAS_GLTF_PBR) {
                return gltf_pbr_absorption(gltf_pbr_from_material(b.mat));
            }
        }
        case MODEL_DIELECTRIC: {
            if (HAS_DIELECTRIC) {
                return dielectric_absorption(dielectric_from_material(b.mat));
            }
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
    return vec3<f32>(0.0);
}

fn bsdf_eval_pdf(b: Bsdf, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> vec4<f32> {
    return eval_pdf(n, l, v, b.mat);
}

fn bsdf_sample(b: Bsdf, n: vec3<f32>, v: vec3<f32>, u: vec3<f32>) -> BsdfSample {
    var s = sample_brdf(n, v, b.mat, u);
    if (s.valid && !bsdf_flags_is_non_specular(b.flags)) {
        s.flags = bsdf_flags_as_specular(s.flags);
    }
    return s;
}

// Model::lobes under the context.
fn model_lobes(mat: Material) -> u32 {
    switch mat.model {
        case MODEL_COOK_TORRANCE: {
            return cook_torrance_lobes(cook_torrance_from_material(mat));
        }
        case MODEL_GLTF_PBR: {
            if (HAS_GLTF_PBR) {
                return gltf_pbr_lobes(gltf_pbr_from_material(mat));
            }
        }
        case MODEL_DIELECTRIC: {
            if (HAS_DIELECTRIC) {
                return dielectric_lobes(dielectric_from_material(mat));
            }
        }
        default: {
            return 0u;
        }
    }
    // A model compiled out (not in MODEL_KINDS) scatters nothing.
    return 0u;
}

fn eval_scattering_lobes(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, mat: Material) -> Lobes {
    switch mat.model {
        case MODEL_COOK_TORRANCE: {
            return cook_torrance_eval_lobes(cook_torrance_from_material(mat), n, l, v);
        }
        case MODEL_GLTF_PBR: {
            if (HAS_GLTF_PBR) {
                return gltf_pbr_eval_lobes(gltf_pbr_from_material(mat), n, l, v);
            }
        }
        case MODEL_DIELECTRIC: {
            if (HAS_DIELECTRIC) {
                return dielectric_eval_lobes(dielectric_from_material(mat), n, l, v);
            }
        }
        default: {
            return Lobes(vec3<f32>(0.0), vec3<f32>(0.0));
        }
    }
    // A model compiled out (not in MODEL_KINDS) scatters nothing.
    return Lobes(vec3<f32>(0.0), vec3<f32>(0.0));
}

fn eval_scattering(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, mat: Material) -> vec3<f32> {
    let lobes = eval_scattering_lobes(n, l, v, mat);
    return lobes.diffuse + lobes.specular;
}

fn pdf_brdf(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, mat: Material) -> f32 {
    switch mat.model {
        case MODEL_COOK_TORRANCE: {
            return cook_torrance_pdf(cook_torrance_from_material(mat), n, l, v);
        }
        case MODEL_GLTF_PBR: {
            if (HAS_GLTF_PBR) {
                return gltf_pbr_pdf(gltf_pbr_from_material(mat), n, l, v);
            }
        }
        case MODEL_DIELECTRIC: {
            if (HAS_DIELECTRIC) {
                return dielectric_pdf(dielectric_from_material(mat), n, l, v);
            }
        }
        default: {
            return 0.0;
        }
    }
    // A model compiled out (not in MODEL_KINDS) scatters nothing.
    return 0.0;
}

// Rust's `eval_pdf`: (f·cos, pdf) as (xyz, w).
fn eval_pdf(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, mat: Material) -> vec4<f32> {
    switch mat.model {
        case MODEL_COOK_TORRANCE: {
            let lp = cook_torrance_eval_pdf_lobes(cook_torrance_from_material(mat), n, l, v);
            return vec4<f32>(lp.lobes.diffuse + lp.lobes.specular, lp.pdf);
        }
        case MODEL_GLTF_PBR: {
            if (HAS_GLTF_PBR) {
                let lp = gltf_pbr_eval_pdf_lobes(gltf_pbr_from_material(mat), n, l, v);
                return vec4<f32>(lp.lobes.diffuse + lp.lobes.specular, lp.pdf);
            }
        }
        case MODEL_DIELECTRIC: {
            if (HAS_DIELECTRIC) {
                let lp = dielectric_eval_pdf_lobes(dielectric_from_material(mat), n, l, v);
                return vec4<f32>(lp.lobes.diffuse + lp.lobes.specular, lp.pdf);
            }
        }
        default: {
            return vec4<f32>(0.0);
        }
    }
    // A model compiled out (not in MODEL_KINDS) scatters nothing.
    return vec4<f32>(0.0);
}

fn sample_brdf(n: vec3<f32>, v: vec3<f32>, mat: Material, u: vec3<f32>) -> BsdfSample {
    switch mat.model {
        case MODEL_COOK_TORRANCE: {
            return cook_torrance_sample(cook_torrance_from_material(mat), n, v, u);
        }
        case MODEL_GLTF_PBR: {
            if (HAS_GLTF_PBR) {
                return gltf_pbr_sample(gltf_pbr_from_material(mat), n, v, u);
            }
        }
        case MODEL_DIELECTRIC: {
            if (HAS_DIELECTRIC) {
                return dielectric_sample(dielectric_from_material(mat), n, v, u);
            }
        }
        default: {
            return invalid_sample();
        }
    }
    // A model compiled out (not in MODEL_KINDS) scatters nothing.
    return invalid_sample();
}
