// Mirror of glint-core::brdf::dielectric, function for function and in the
// same order of operations: a rough dielectric interface with the Phong NDF
// of brdf_phong.wgsl (Walter et al. 2007), its exact Fresnel, Snell's
// refraction, its sampler and its pdf. A Rust method `RoughDielectric::name`
// is `dielectric_name` here. See brdf/dielectric.rs for the formulas and
// their sources.

struct RoughDielectric {
    alpha: f32,
    ior: f32,
    transmittance: vec3<f32>,
    attenuation_color: vec3<f32>,
    attenuation_distance: f32,
    // The trace's G1 form (G1_FORM), as RoughDielectric::g1.
    g1: u32,
    // MICROFACET_PHONG or MICROFACET_GGX (RoughDielectric::microfacet).
    microfacet: u32,
    // Thin-walled: no bending (RoughDielectric::thin).
    thin: bool,
    // The hit's side (RoughDielectric::entering).
    entering: bool,
}

// The material's payload as `Model::gpu_payload` packs it (PARAMS order:
// alpha, ior, transmittance, attenuation colour and distance, then the
// hit's side), under the context's G1 form (`RoughDielectric::in_context`):
// the chapter's Phong, never thin.
fn dielectric_from_material(mat: Material) -> RoughDielectric {
    let p = mat.payload;
    return RoughDielectric(p[0], p[1], vec3<f32>(p[2], p[3], p[4]), vec3<f32>(p[5], p[6], p[7]), p[8], G1_FORM, MICROFACET_PHONG, false, p[DIELECTRIC_ENTERING_WORD] != 0.0);
}

// absorption_of_attenuation: Beer-Lambert's sigma = -ln(c)/d per channel.
fn absorption_channel(c: f32, d: f32) -> f32 {
    if (c >= 1.0) {
        return 0.0;
    }
    if (c > 0.0) {
        return -log_glint(c) / d;
    }
    return F32_MAX;
}

fn absorption_of_attenuation(colour: vec3<f32>, distance: f32) -> vec3<f32> {
    let d = clamp(distance, ATTENUATION_DISTANCE_MIN, ATTENUATION_DISTANCE_MAX);
    return vec3<f32>(absorption_channel(colour.x, d), absorption_channel(colour.y, d), absorption_channel(colour.z, d));
}

// beer_lambert: e^(-sigma t) per channel, 1 where sigma = 0.
fn beer_lambert_channel(s: f32, t: f32) -> f32 {
    if (s > 0.0) {
        return exp_glint(-(s * t));
    }
    return 1.0;
}

fn beer_lambert(sigma: vec3<f32>, t: f32) -> vec3<f32> {
    return vec3<f32>(beer_lambert_channel(sigma.x, t), beer_lambert_channel(sigma.y, t), beer_lambert_channel(sigma.z, t));
}

// Model::at_hit for this model: the payload's side set.
fn dielectric_material_at_hit(mat: Material, front: bool) -> Material {
    var m = mat;
    m.payload[DIELECTRIC_ENTERING_WORD] = select(0.0, 1.0, front);
    return m;
}

fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let c = min(cos_i, 1.0);
    let sin2_t = (1.0 - c * c) / (eta * eta);
    if (sin2_t >= 1.0) {
        return 1.0;
    }
    let cos_t = sqrt(1.0 - sin2_t);
    let rs = (c - eta * cos_t) / (c + eta * cos_t);
    let rp = (eta * c - cos_t) / (eta * c + cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

// Rust's `refract`: (L, 1), or (0, 0) past the critical angle.
fn dielectric_refract(v: vec3<f32>, m: vec3<f32>, eta: f32) -> vec4<f32> {
    let cos_i = dot3(v, m);
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0) {
        return vec4<f32>(0.0);
    }
    let cos_t = sqrt(1.0 - sin2_t);
    return vec4<f32>(-v / eta + (cos_i / eta - cos_t) * m, 1.0);
}

fn dielectric_is_smooth(d: RoughDielectric) -> bool {
    if (d.microfacet == MICROFACET_GGX) {
        return d.alpha <= GGX_ALPHA_MIN;
    }
    return clamp_alpha(d.alpha) >= ALPHA_MAX;
}

fn dielectric_eta(d: RoughDielectric) -> f32 {
    let ior = max(d.ior, DIELECTRIC_IOR_MIN);
    if (d.entering || d.thin) {
        return ior;
    }
    return 1.0 / ior;
}

fn dielectric_absorption(d: RoughDielectric) -> vec3<f32> {
    if (d.thin) {
        return vec3<f32>(0.0);
    }
    return absorption_of_attenuation(d.attenuation_color, d.attenuation_distance);
}

fn dielectric_distribution(d: RoughDielectric, n: vec3<f32>, m: vec3<f32>) -> f32 {
    if (d.microfacet == MICROFACET_GGX) {
        return ggx_ndf_distribution(GgxNdf(clamp_ggx_alpha(d.alpha)), n, m);
    }
    return phong_ndf_distribution(phong_ndf_new(d.alpha, d.g1), n, m);
}

fn dielectric_g1(d: RoughDielectric, n: vec3<f32>, w: vec3<f32>, m: vec3<f32>) -> f32 {
    if (d.microfacet == MICROFACET_GGX) {
        let w_dot_n = dot3(w, n);
        if (w_dot_n <= 0.0 || dot3(w, m) <= 0.0) {
            return 0.0;
        }
        return ggx_ndf_g1(GgxNdf(clamp_ggx_alpha(d.alpha)), min(w_dot_n, 1.0));
    }
    return phong_ndf_g1(phong_ndf_new(d.alpha, d.g1), n, w, m);
}

fn dielectric_sample_normal(d: RoughDielectric, frame: Frame, u1: f32, u2: f32) -> vec3<f32> {
    if (d.microfacet == MICROFACET_GGX) {
        return ggx_ndf_sample_normal(GgxNdf(clamp_ggx_alpha(d.alpha)), frame, u1, u2);
    }
    return phong_ndf_sample_normal(phong_ndf_new(d.alpha, d.g1), frame, u1, u2);
}

fn dielectric_lobes(d: RoughDielectric) -> u32 {
    if (dielectric_is_smooth(d)) {
        return BSDF_SPECULAR | BSDF_REFLECTION | BSDF_TRANSMISSION;
    }
    return BSDF_GLOSSY | BSDF_REFLECTION | BSDF_TRANSMISSION;
}

fn dielectric_eval_lobes(d: RoughDielectric, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> Lobes {
    return dielectric_eval_pdf_lobes(d, n, l, v).lobes;
}

fn dielectric_pdf(d: RoughDielectric, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> f32 {
    return dielectric_eval_pdf_lobes(d, n, l, v).pdf;
}

fn dielectric_eval_pdf_lobes(d: RoughDielectric, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> LobesPdf {
    let none = LobesPdf(Lobes(vec3<f32>(0.0), vec3<f32>(0.0)), 0.0);
    let n_dot_v = dot3(v, n);
    let n_dot_l = dot3(l, n);
    if (n_dot_v <= 0.0 || n_dot_l == 0.0 || dielectric_is_smooth(d)) {
        return none;
    }
    let eta = dielectric_eta(d);
    if (n_dot_l > 0.0 || d.thin) {
        // A thin wall's transmission is the reflection mirrored below.
        var lr = l;
        if (!(n_dot_l > 0.0)) {
            lr = l - (2.0 * n_dot_l) * n;
        }
        let hm = half_vector(lr, v);
        if (hm.w == 0.0) {
            return none;
        }
        let h = hm.xyz;
        let v_dot_h = dot3(v, h);
        let dm = dielectric_distribution(d, n, h);
        let f = fresnel_dielectric(v_dot_h, eta);
        let g = dielectric_g1(d, n, lr, h) * dielectric_g1(d, n, v, h);
        let share = select(1.0 - f, f, n_dot_l > 0.0);
        let value = share * (dm * g) / (4.0 * n_dot_v);
        let pdf = share * phong_ndf_pdf_reflected_given_d(phong_ndf_new(d.alpha, d.g1), dm, n, h, v);
        var specular = d.transmittance * value;
        if (n_dot_l > 0.0) {
            specular = vec3<f32>(value);
        }
        return LobesPdf(Lobes(vec3<f32>(0.0), specular), pdf);
    }
    let hm = half_vector(eta * l, v);
    if (hm.w == 0.0) {
        return none;
    }
    var h = hm.xyz;
    if (dot3(h, n) < 0.0) {
        h = -h;
    }
    let v_dot_h = dot3(v, h);
    let l_dot_h = dot3(l, h);
    if (v_dot_h <= 0.0 || l_dot_h >= 0.0) {
        return none;
    }
    let dm = dielectric_distribution(d, n, h);
    let f = fresnel_dielectric(v_dot_h, eta);
    let g = dielectric_g1(d, n, v, h) * dielectric_g1(d, -n, l, -h);
    let denom = v_dot_h + eta * l_dot_h;
    let denom2 = denom * denom;
    let value = (v_dot_h * -l_dot_h) * ((1.0 - f) * (dm * g)) / (n_dot_v * denom2);
    let pdf = (1.0 - f) * (dm * dot3(h, n)) * (eta * eta * -l_dot_h) / denom2;
    return LobesPdf(Lobes(vec3<f32>(0.0), d.transmittance * value), pdf);
}

fn dielectric_sample(d: RoughDielectric, n: vec3<f32>, v: vec3<f32>, u: vec3<f32>) -> BsdfSample {
    let n_dot_v = dot3(v, n);
    if (n_dot_v <= 0.0) {
        return invalid_sample();
    }
    let eta = dielectric_eta(d);
    if (dielectric_is_smooth(d)) {
        let f = fresnel_dielectric(n_dot_v, eta);
        if (u.x < f) {
            return BsdfSample(2.0 * n_dot_v * n - v, f, vec3<f32>(1.0), BSDF_SPECULAR | BSDF_REFLECTION, 1.0, true);
        }
        if (d.thin) {
            return BsdfSample(-v, 1.0 - f, d.transmittance, BSDF_SPECULAR | BSDF_TRANSMISSION, 1.0, true);
        }
        let r = dielectric_refract(v, n, eta);
        if (r.w == 0.0) {
            return invalid_sample();
        }
        return BsdfSample(r.xyz, 1.0 - f, d.transmittance / (eta * eta), BSDF_SPECULAR | BSDF_TRANSMISSION, eta, true);
    }
    let m = dielectric_sample_normal(d, frame_from_normal(n), u.y, u.z);
    let v_dot_m = dot3(v, m);
    if (v_dot_m <= 0.0) {
        return invalid_sample();
    }
    let f = fresnel_dielectric(v_dot_m, eta);
    var l: vec3<f32>;
    var flags: u32;
    var eta_crossed = 1.0;
    if (u.x < f) {
        l = 2.0 * v_dot_m * m - v;
        if (dot3(l, n) <= 0.0) {
            return invalid_sample();
        }
        flags = BSDF_GLOSSY | BSDF_REFLECTION;
    } else if (d.thin) {
        let r = 2.0 * v_dot_m * m - v;
        let r_dot_n = dot3(r, n);
        if (r_dot_n <= 0.0) {
            return invalid_sample();
        }
        l = r - (2.0 * r_dot_n) * n;
        flags = BSDF_GLOSSY | BSDF_TRANSMISSION;
    } else {
        let r = dielectric_refract(v, m, eta);
        if (r.w == 0.0) {
            return invalid_sample();
        }
        l = r.xyz;
        if (dot3(l, n) >= 0.0) {
            return invalid_sample();
        }
        flags = BSDF_GLOSSY | BSDF_TRANSMISSION;
        eta_crossed = eta;
    }
    return scattered_sample(l, dielectric_eval_pdf_lobes(d, n, l, v), flags, eta_crossed);
}
