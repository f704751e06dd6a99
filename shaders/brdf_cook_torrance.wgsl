// Mirror of glint-core::brdf::cook_torrance, function for function and in
// the same order of operations: the chapter's Cook–Torrance model (Phong D
// and Smith G from brdf_phong.wgsl, Schlick F), its sampler and its pdf. A Rust
// method `CookTorrance::name` is `cook_torrance_name` here. See
// brdf/cook_torrance.rs for the formulas and their sources.

struct CookTorrance {
    kd: vec3<f32>,
    ks: vec3<f32>,
    alpha: f32,
    // The trace's G1 form (G1_FORM), as CookTorrance::g1.
    g1: u32,
}

// The material's payload as `Model::gpu_payload` packs it (PARAMS order:
// alpha, kd, ks), under the context's G1 form (`CookTorrance::in_context`).
fn cook_torrance_from_material(mat: Material) -> CookTorrance {
    let p = mat.payload;
    return CookTorrance(vec3<f32>(p[1], p[2], p[3]), vec3<f32>(p[4], p[5], p[6]), p[0], G1_FORM);
}

// Material::cook_torrance(kd, ks, alpha).with_emission(emission).
fn cook_torrance_material(kd: vec3<f32>, ks: vec3<f32>, alpha: f32, emission: vec3<f32>) -> Material {
    var p: array<f32, MATERIAL_PAYLOAD_WORDS>;
    p[0] = alpha;
    p[1] = kd.x;
    p[2] = kd.y;
    p[3] = kd.z;
    p[4] = ks.x;
    p[5] = ks.y;
    p[6] = ks.z;
    return Material(emission, MODEL_COOK_TORRANCE, p);
}

fn cook_torrance_lobes(ct: CookTorrance) -> u32 {
    let near_mirror = NEAR_MIRROR_ALPHA > 0.0 && ct.alpha >= NEAR_MIRROR_ALPHA;
    return bsdf_flags_reflection(any(ct.kd != vec3<f32>(0.0)), any(ct.ks != vec3<f32>(0.0)), near_mirror);
}

fn cook_torrance_diffuse_probability(ct: CookTorrance) -> f32 {
    // Callers check `cook_torrance_lobe_sum(ct) > 0` first (0/0: the path ends).
    let lkd = length3(ct.kd);
    let s = lkd + length3(ct.ks);
    return lkd / s;
}

fn cook_torrance_lobe_sum(ct: CookTorrance) -> f32 {
    return length3(ct.kd) + length3(ct.ks);
}

fn cook_torrance_eval_lobes(ct: CookTorrance, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> Lobes {
    return cook_torrance_eval_pdf_lobes(ct, n, l, v).lobes;
}

fn cook_torrance_pdf(ct: CookTorrance, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> f32 {
    return cook_torrance_eval_pdf_lobes(ct, n, l, v).pdf;
}

fn cook_torrance_eval_pdf_lobes(ct: CookTorrance, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> LobesPdf {
    let n_dot_l = dot3(l, n);
    let n_dot_v = dot3(v, n);
    let none = LobesPdf(Lobes(vec3<f32>(0.0), vec3<f32>(0.0)), 0.0);
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0) {
        return none;
    }
    let diffuse = n_dot_l * (ct.kd / PI);
    if (!(cook_torrance_lobe_sum(ct) > 0.0)) {
        return none;
    }
    let pd = cook_torrance_diffuse_probability(ct);
    let p_diffuse = n_dot_l / PI;
    let diffuse_only = LobesPdf(Lobes(diffuse, vec3<f32>(0.0)), pd * p_diffuse);
    if (all(ct.ks == vec3<f32>(0.0))) {
        return diffuse_only;
    }
    let hm = half_vector(l, v);
    if (hm.w == 0.0) {
        return diffuse_only;
    }
    let m = hm.xyz;
    let ndf = phong_ndf_new(ct.alpha, ct.g1);
    let d = phong_ndf_distribution(ndf, n, m);
    let g = phong_ndf_smith_g(ndf, n, l, v, m);
    let f = fresnel_schlick(l, m, ct.ks);
    let denom = 4.0 * max(n_dot_v, NV_EPSILON);
    let p_specular = phong_ndf_pdf_reflected_given_d(ndf, d, n, m, v);
    return LobesPdf(Lobes(diffuse, f * (d * g) / denom), pd * p_diffuse + (1.0 - pd) * p_specular);
}

fn cook_torrance_sample(ct: CookTorrance, n: vec3<f32>, v: vec3<f32>, u: vec3<f32>) -> BsdfSample {
    if (!(cook_torrance_lobe_sum(ct) > 0.0)) {
        return invalid_sample();
    }
    let pd = cook_torrance_diffuse_probability(ct);
    if (dot3(v, n) <= 0.0) {
        return invalid_sample();
    }
    let frame = frame_from_normal(n);
    var l: vec3<f32>;
    var flags: u32;
    if (u.x < pd) {
        l = frame_to_world(frame, sample_cosine_hemisphere(u.y, u.z));
        flags = BSDF_DIFFUSE | BSDF_REFLECTION;
    } else {
        let m = phong_ndf_sample_normal(phong_ndf_new(ct.alpha, ct.g1), frame, u.y, u.z);
        let v_dot_m = dot3(v, m);
        if (v_dot_m <= 0.0) {
            return invalid_sample();
        }
        l = 2.0 * v_dot_m * m - v;
        flags = BSDF_GLOSSY | BSDF_REFLECTION;
    }
    if (dot3(l, n) <= 0.0) {
        return invalid_sample();
    }
    return reflected_sample(l, cook_torrance_eval_pdf_lobes(ct, n, l, v), flags);
}

fn fresnel_schlick(l: vec3<f32>, m: vec3<f32>, ks: vec3<f32>) -> vec3<f32> {
    let t = 1.0 - min(abs(dot3(l, m)), 1.0);
    let t2 = t * t;
    let t5 = t2 * t2 * t;
    return ks + (vec3<f32>(1.0) - ks) * t5;
}
