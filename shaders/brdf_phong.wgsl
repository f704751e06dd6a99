// Mirror of glint-core::brdf::phong, function for function and in the same
// order of operations: the Phong microfacet distribution, its Smith masking
// from Walter et al. 2007's rational G1 fit, and its sampler. A Rust method
// `PhongNdf::name` is `phong_ndf_name` here. See brdf/phong.rs for the formulas and
// their sources.

fn clamp_alpha(alpha: f32) -> f32 {
    if (alpha > 0.0) {
        return min(alpha, ALPHA_MAX);
    }
    return 0.0;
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

struct PhongNdf {
    alpha: f32,
    g1: u32,
}

fn phong_ndf_new(alpha: f32, g1: u32) -> PhongNdf {
    return PhongNdf(clamp_alpha(alpha), g1);
}

// phong::g1_exact: Walter et al. 2007, eq. 25.
fn g1_exact(a: f32) -> f32 {
    if (a >= 4.0) {
        return 1.0;
    }
    if (!(a > 0.0)) {
        return 0.0;
    }
    return 2.0 / (1.0 + erf_glint(a) + exp_glint(-(a * a)) / (a * SQRT_PI));
}

fn phong_ndf_distribution(ndf: PhongNdf, n: vec3<f32>, m: vec3<f32>) -> f32 {
    let m_dot_n = dot3(m, n);
    if (m_dot_n <= 0.0) {
        return 0.0;
    }
    let sin2 = sin2_between(m, n);
    return (ndf.alpha + 2.0) / TWO_PI * pow_cos(m_dot_n, sin2, ndf.alpha);
}

fn phong_ndf_g1(ndf: PhongNdf, n: vec3<f32>, v: vec3<f32>, m: vec3<f32>) -> f32 {
    let v_dot_n = dot3(v, n);
    if (v_dot_n <= 0.0 || dot3(v, m) <= 0.0) {
        return 0.0;
    }
    let sin_v = sqrt(sin2_between(v, n));
    if (sin_v == 0.0) {
        return 1.0;
    }
    let a = sqrt(0.5 * ndf.alpha + 1.0) * min(v_dot_n, 1.0) / sin_v;
    if (ndf.g1 == G1_EXACT) {
        return g1_exact(a);
    }
    if (a >= G1_FIT_LIMIT) {
        return 1.0;
    }
    // Horner form, as in phong.rs.
    return (a * (3.535 + 2.181 * a)) / (1.0 + a * (2.276 + 2.577 * a));
}

fn phong_ndf_smith_g(ndf: PhongNdf, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, m: vec3<f32>) -> f32 {
    return phong_ndf_g1(ndf, n, l, m) * phong_ndf_g1(ndf, n, v, m);
}

fn phong_ndf_pdf_reflected(ndf: PhongNdf, n: vec3<f32>, m: vec3<f32>, v: vec3<f32>) -> f32 {
    return phong_ndf_pdf_reflected_given_d(ndf, phong_ndf_distribution(ndf, n, m), n, m, v);
}

fn phong_ndf_pdf_reflected_given_d(ndf: PhongNdf, d: f32, n: vec3<f32>, m: vec3<f32>, v: vec3<f32>) -> f32 {
    let m_dot_n = dot3(m, n);
    let v_dot_m = dot3(v, m);
    if (m_dot_n <= 0.0 || v_dot_m <= 0.0) {
        return 0.0;
    }
    return d * m_dot_n / (4.0 * v_dot_m);
}

// PhongNdf::sample_normal: a microfacet normal from D(m)(m·N) in `frame`.
fn phong_ndf_sample_normal(ndf: PhongNdf, frame: Frame, u1: f32, u2: f32) -> vec3<f32> {
    let sin2 = phong_ndf_sample_sin2(ndf, 1.0 - u1);
    let cos_t = sqrt(1.0 - sin2);
    let sin_t = sqrt(sin2);
    let phi = TWO_PI * u2;
    let sc = sin_cos_glint(phi);
    return frame_to_world(frame, vec3<f32>(sin_t * sc.y, sin_t * sc.x, cos_t));
}

fn phong_ndf_sample_sin2(ndf: PhongNdf, xi: f32) -> f32 {
    let s = -expm1_glint(2.0 / (ndf.alpha + 2.0) * log_glint(xi));
    return clamp(s, 0.0, 1.0);
}
