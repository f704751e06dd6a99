// Mirror of glint-core::brdf::ggx, function for function and in the same
// order of operations: glTF 2.0's GGX distribution, its height-correlated
// Smith visibility, G1, and the spherical-cap visible-normal sampler of
// Dupuy & Benyoub 2023. A Rust method `GgxNdf::name` is `ggx_ndf_name` here.
// See brdf/ggx.rs for the formulas and their sources.

fn clamp_ggx_alpha(alpha: f32) -> f32 {
    if (alpha > GGX_ALPHA_MIN) {
        return min(alpha, 1.0);
    }
    return GGX_ALPHA_MIN;
}

fn ggx_alpha_from_roughness(roughness: f32) -> f32 {
    let r = clamp(roughness, 0.0, 1.0);
    return clamp_ggx_alpha(r * r);
}

struct GgxNdf {
    alpha: f32,
}

fn ggx_ndf_distribution(ndf: GgxNdf, n: vec3<f32>, m: vec3<f32>) -> f32 {
    let m_dot_n = dot3(m, n);
    if (m_dot_n <= 0.0) {
        return 0.0;
    }
    let a2 = ndf.alpha * ndf.alpha;
    let t = a2 * (m_dot_n * m_dot_n) + sin2_between(m, n);
    return (a2 / PI) / (t * t);
}

fn ggx_ndf_lambda_root(ndf: GgxNdf, cos_t: f32) -> f32 {
    let a2 = ndf.alpha * ndf.alpha;
    return sqrt(a2 + (1.0 - a2) * (cos_t * cos_t));
}

fn ggx_ndf_visibility(ndf: GgxNdf, n_dot_l: f32, n_dot_v: f32) -> f32 {
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0) {
        return 0.0;
    }
    let s = n_dot_v * ggx_ndf_lambda_root(ndf, n_dot_l) + n_dot_l * ggx_ndf_lambda_root(ndf, n_dot_v);
    return 0.5 / s;
}

fn ggx_ndf_g1(ndf: GgxNdf, n_dot_v: f32) -> f32 {
    if (n_dot_v <= 0.0) {
        return 0.0;
    }
    return 2.0 * n_dot_v / (n_dot_v + ggx_ndf_lambda_root(ndf, n_dot_v));
}

fn ggx_ndf_pdf_visible_reflected_given_d(ndf: GgxNdf, d: f32, n_dot_v: f32) -> f32 {
    if (n_dot_v <= 0.0) {
        return 0.0;
    }
    return ggx_ndf_g1(ndf, n_dot_v) * d / (4.0 * n_dot_v);
}

// GgxNdf::sample_normal: a microfacet normal from D(m)(m·N) in `frame`.
fn ggx_ndf_sample_normal(ndf: GgxNdf, frame: Frame, u1: f32, u2: f32) -> vec3<f32> {
    let a2u = (ndf.alpha * ndf.alpha) * u1;
    let sin2 = clamp(a2u / ((1.0 - u1) + a2u), 0.0, 1.0);
    let cos_t = sqrt(1.0 - sin2);
    let sin_t = sqrt(sin2);
    let phi = TWO_PI * u2;
    let sc = sin_cos_glint(phi);
    return frame_to_world(frame, vec3<f32>(sin_t * sc.y, sin_t * sc.x, cos_t));
}

fn ggx_ndf_sample_visible_normal(ndf: GgxNdf, v_local: vec3<f32>, u1: f32, u2: f32) -> vec3<f32> {
    let a = ndf.alpha;
    let wi = unit_ggx(vec3<f32>(a * v_local.x, a * v_local.y, v_local.z));
    let phi = TWO_PI * u1;
    let hz = (1.0 - u2) * (1.0 + wi.z);
    let z = hz - wi.z;
    let sin_t = sqrt(clamp(1.0 - z * z, 0.0, 1.0));
    let sc = sin_cos_glint(phi);
    let hx = sin_t * sc.y + wi.x;
    let hy = sin_t * sc.x + wi.y;
    return unit_ggx(vec3<f32>(a * hx, a * hy, hz));
}

// The tables are `albedo_tables`, GGX's (from GGX_ALBEDO_OFFSET) then the
// sheen's (SHEEN_ALBEDO_OFFSET): a storage binding of the path tracer
// (pathtrace_bindings.wgsl) and of model_parity.wgsl, a one-entry stand-in
// in the other test kernels (brdf_albedo_tables_unbound.wgsl), which never
// evaluate a sheen or turn the compensation on.
const GGX_ALBEDO_OFFSET: u32 = 0u;

fn ggx_albedo(n_dot_v: f32, roughness: f32) -> f32 {
    return albedo_lookup(GGX_ALBEDO_OFFSET, n_dot_v, roughness);
}

fn albedo_lookup(offset: u32, n_dot_v: f32, roughness: f32) -> f32 {
    let cells = 32.0;
    let x = clamp(n_dot_v, 0.0, 1.0) * cells;
    let y = clamp(roughness, 0.0, 1.0) * cells;
    let i = min(floor(x), cells - 1.0);
    let j = min(floor(y), cells - 1.0);
    let fx = x - i;
    let fy = y - j;
    let k = offset + u32(i) * 33u + u32(j);
    let e00 = albedo_tables[k];
    let e01 = albedo_tables[k + 1u];
    let e10 = albedo_tables[k + 33u];
    let e11 = albedo_tables[k + 34u];
    let low = e00 + (e01 - e00) * fy;
    let high = e10 + (e11 - e10) * fy;
    return low + (high - low) * fx;
}

// ggx.rs's `normalize`: v / sqrt(v·v).
fn unit_ggx(v: vec3<f32>) -> vec3<f32> {
    return v / sqrt(dot3(v, v));
}
