// Mirror of glint-core::brdf, function for function and in the same order
// of operations: the chapter's Cook–Torrance BRDF (Phong D, Smith G from
// Walter et al. 2007's rational G1 fit, Schlick F), its sampler and its
// pdf (the MIS weights are in mis.wgsl). See brdf.rs for the formulas and
// their sources.

fn clamp_alpha(alpha: f32) -> f32 {
    if (alpha > 0.0) {
        return min(alpha, ALPHA_MAX);
    }
    return 0.0;
}

fn diffuse_probability(mat: Material) -> f32 {
    // Callers check `lobe_sum(mat) > 0` first (0/0: the path ends).
    let lkd = length3(mat.kd);
    let s = lkd + length3(mat.ks);
    return lkd / s;
}

fn lobe_sum(mat: Material) -> f32 {
    return length3(mat.kd) + length3(mat.ks);
}

fn sin2_between(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return min(length_sq3(cross3(a, b)), 1.0);
}

fn pow_cos(cos_t: f32, sin2: f32, alpha: f32) -> f32 {
    if (alpha == 0.0) {
        return 1.0;
    }
    if (cos_t <= 0.0 || sin2 >= 1.0) {
        return 0.0;
    }
    if (sin2 < 0.5) {
        return exp_glint(0.5 * alpha * log1p_glint(-sin2));
    }
    return exp_glint(alpha * log_glint(cos_t));
}

fn distribution_phong(n: vec3<f32>, m: vec3<f32>, alpha_in: f32) -> f32 {
    let alpha = clamp_alpha(alpha_in);
    let m_dot_n = dot3(m, n);
    if (m_dot_n <= 0.0) {
        return 0.0;
    }
    let sin2 = sin2_between(m, n);
    return (alpha + 2.0) / TWO_PI * pow_cos(m_dot_n, sin2, alpha);
}

fn geometry_phong_g1(n: vec3<f32>, v: vec3<f32>, m: vec3<f32>, alpha_in: f32) -> f32 {
    let alpha = clamp_alpha(alpha_in);
    let v_dot_n = dot3(v, n);
    if (v_dot_n <= 0.0 || dot3(v, m) <= 0.0) {
        return 0.0;
    }
    let sin_v = sqrt(sin2_between(v, n));
    if (sin_v == 0.0) {
        return 1.0;
    }
    let a = sqrt(0.5 * alpha + 1.0) * min(v_dot_n, 1.0) / sin_v;
    if (a >= G1_FIT_LIMIT) {
        return 1.0;
    }
    // Horner form, as in brdf.rs.
    return (a * (3.535 + 2.181 * a)) / (1.0 + a * (2.276 + 2.577 * a));
}

fn geometry_smith(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, m: vec3<f32>, alpha: f32) -> f32 {
    return geometry_phong_g1(n, l, m, alpha) * geometry_phong_g1(n, v, m, alpha);
}

fn fresnel_schlick(l: vec3<f32>, m: vec3<f32>, ks: vec3<f32>) -> vec3<f32> {
    let t = 1.0 - min(abs(dot3(l, m)), 1.0);
    let t2 = t * t;
    let t5 = t2 * t2 * t;
    return ks + (vec3<f32>(1.0) - ks) * t5;
}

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

fn eval_scattering_lobes(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, mat: Material) -> Lobes {
    let n_dot_l = dot3(l, n);
    let n_dot_v = dot3(v, n);
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0) {
        return Lobes(vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let diffuse = n_dot_l * (mat.kd / PI);
    if (all(mat.ks == vec3<f32>(0.0))) {
        return Lobes(diffuse, vec3<f32>(0.0));
    }
    let hm = half_vector(l, v);
    if (hm.w == 0.0) {
        return Lobes(diffuse, vec3<f32>(0.0));
    }
    let m = hm.xyz;
    let alpha = clamp_alpha(mat.alpha);
    let d = distribution_phong(n, m, alpha);
    let g = geometry_smith(n, l, v, m, alpha);
    let f = fresnel_schlick(l, m, mat.ks);
    let denom = 4.0 * max(n_dot_v, NV_EPSILON);
    return Lobes(diffuse, f * (d * g) / denom);
}

fn eval_scattering(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, mat: Material) -> vec3<f32> {
    let lobes = eval_scattering_lobes(n, l, v, mat);
    return lobes.diffuse + lobes.specular;
}

fn pdf_specular(n: vec3<f32>, m: vec3<f32>, v: vec3<f32>, alpha: f32) -> f32 {
    let m_dot_n = dot3(m, n);
    let v_dot_m = dot3(v, m);
    if (m_dot_n <= 0.0 || v_dot_m <= 0.0) {
        return 0.0;
    }
    return distribution_phong(n, m, alpha) * m_dot_n / (4.0 * v_dot_m);
}

fn pdf_brdf(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, mat: Material) -> f32 {
    if (!(lobe_sum(mat) > 0.0)) {
        return 0.0;
    }
    let pd = diffuse_probability(mat);
    let n_dot_l = dot3(l, n);
    if (n_dot_l <= 0.0 || dot3(v, n) <= 0.0) {
        return 0.0;
    }
    let p_diffuse = n_dot_l / PI;
    var p_specular = 0.0;
    let hm = half_vector(l, v);
    if (hm.w != 0.0) {
        p_specular = pdf_specular(n, hm.xyz, v, clamp_alpha(mat.alpha));
    }
    return pd * p_diffuse + (1.0 - pd) * p_specular;
}

struct BrdfSample {
    l: vec3<f32>,
    pdf: f32,
    weight: vec3<f32>,
    valid: bool,
}

fn sample_phong_sin2(xi: f32, alpha_in: f32) -> f32 {
    let alpha = clamp_alpha(alpha_in);
    let s = -expm1_glint(2.0 / (alpha + 2.0) * log_glint(xi));
    return clamp(s, 0.0, 1.0);
}

fn invalid_sample() -> BrdfSample {
    return BrdfSample(vec3<f32>(0.0), 0.0, vec3<f32>(0.0), false);
}

fn sample_brdf(n: vec3<f32>, v: vec3<f32>, mat: Material, u: vec3<f32>) -> BrdfSample {
    if (!(lobe_sum(mat) > 0.0)) {
        return invalid_sample();
    }
    let pd = diffuse_probability(mat);
    if (dot3(v, n) <= 0.0) {
        return invalid_sample();
    }
    let frame = frame_from_normal(n);
    var l: vec3<f32>;
    if (u.x < pd) {
        l = frame_to_world(frame, sample_cosine_hemisphere(u.y, u.z));
    } else {
        let sin2 = sample_phong_sin2(1.0 - u.y, mat.alpha);
        let cos_t = sqrt(1.0 - sin2);
        let sin_t = sqrt(sin2);
        let phi = TWO_PI * u.z;
        let m = frame_to_world(frame, vec3<f32>(sin_t * cos(phi), sin_t * sin(phi), cos_t));
        let v_dot_m = dot3(v, m);
        if (v_dot_m <= 0.0) {
            return invalid_sample();
        }
        l = 2.0 * v_dot_m * m - v;
    }
    if (dot3(l, n) <= 0.0) {
        return invalid_sample();
    }
    let pdf = pdf_brdf(n, l, v, mat);
    if (!(pdf > 0.0 && pdf < f32_inf())) {
        return invalid_sample();
    }
    let weight = eval_scattering(n, l, v, mat) / pdf;
    if (!is_finite3(weight)) {
        return invalid_sample();
    }
    return BrdfSample(l, pdf, weight, true);
}
