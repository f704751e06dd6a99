// Mirror of glint-core::tonemap, function for function and in the same
// order of operations (powers through math.wgsl's exp_glint/log_glint):
// clamp, the Khronos PBR Neutral operator, AgX (Wrensch's minimal
// implementation) and Hill's ACES fit. See tonemap.rs for the sources.

const TONEMAP_CLAMP: u32 = 0u;
const TONEMAP_NEUTRAL: u32 = 1u;
const TONEMAP_AGX: u32 = 2u;
const TONEMAP_ACES: u32 = 3u;

// `m·c` for a row-major matrix, each row summed left to right.
fn tonemap_mul(r0: vec3<f32>, r1: vec3<f32>, r2: vec3<f32>, c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(r0.x * c.x + r0.y * c.y + r0.z * c.z, r1.x * c.x + r1.y * c.y + r1.z * c.z, r2.x * c.x + r2.y * c.y + r2.z * c.z);
}

fn pow_pos(x: f32, p: f32) -> f32 {
    if (x > 0.0) {
        return exp_glint(p * log_glint(x));
    }
    return 0.0;
}

fn pbr_neutral(c_in: vec3<f32>) -> vec3<f32> {
    let start_compression: f32 = 0.76;
    let desaturation: f32 = 0.15;
    let x = min(c_in.x, min(c_in.y, c_in.z));
    var offset = 0.04;
    if (x < 0.08) {
        offset = x - 6.25 * (x * x);
    }
    var c = c_in - vec3<f32>(offset);
    let peak = max(c.x, max(c.y, c.z));
    if (peak < start_compression) {
        return c;
    }
    let d = 1.0 - start_compression;
    let new_peak = 1.0 - d * d / (peak + d - start_compression);
    c = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return c * (1.0 - g) + vec3<f32>(new_peak * g);
}

const AGX_MIN_EV: f32 = -12.47393;
const AGX_MAX_EV: f32 = 4.026069;

fn agx_contrast(x: f32) -> f32 {
    let x2 = x * x;
    let x4 = x2 * x2;
    return 15.5 * (x4 * x2) - 40.14 * (x4 * x) + 31.96 * x4 - 6.868 * (x2 * x) + 0.4298 * x2 + 0.1191 * x - 0.00232;
}

fn agx_encode(x: f32) -> f32 {
    var ev = AGX_MIN_EV;
    if (x > 0.0) {
        ev = log_glint(x) * LOG2_E;
    }
    return agx_contrast((clamp(ev, AGX_MIN_EV, AGX_MAX_EV) - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV));
}

fn agx(c: vec3<f32>) -> vec3<f32> {
    let v = tonemap_mul(vec3<f32>(0.84247906, 0.0784336, 0.079223745), vec3<f32>(0.042328242, 0.8784686, 0.07916613), vec3<f32>(0.042375655, 0.0784336, 0.879143), c);
    let e = vec3<f32>(agx_encode(v.x), agx_encode(v.y), agx_encode(v.z));
    let o = tonemap_mul(vec3<f32>(1.196879, -0.09802088, -0.09902974), vec3<f32>(-0.05289685, 1.1519031, -0.09896118), vec3<f32>(-0.052971635, -0.09804345, 1.1510737), e);
    return vec3<f32>(pow_pos(o.x, 2.2), pow_pos(o.y, 2.2), pow_pos(o.z, 2.2));
}

fn rrt_and_odt_fit(v: f32) -> f32 {
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.432951) + 0.238081;
    return a / b;
}

fn aces_fitted(c: vec3<f32>) -> vec3<f32> {
    let v = tonemap_mul(vec3<f32>(0.59719, 0.35458, 0.04823), vec3<f32>(0.076, 0.90834, 0.01566), vec3<f32>(0.0284, 0.13383, 0.83777), c);
    let f = vec3<f32>(rrt_and_odt_fit(v.x), rrt_and_odt_fit(v.y), rrt_and_odt_fit(v.z));
    return clamp(tonemap_mul(vec3<f32>(1.60475, -0.53108, -0.07367), vec3<f32>(-0.10208, 1.10813, -0.00605), vec3<f32>(-0.00327, -0.07276, 1.07602), f), vec3<f32>(0.0), vec3<f32>(1.0));
}

// Tonemap::apply.
fn tonemap_apply(t: u32, c: vec3<f32>) -> vec3<f32> {
    switch t {
        case TONEMAP_NEUTRAL: {
            return pbr_neutral(c);
        }
        case TONEMAP_AGX: {
            return agx(c);
        }
        case TONEMAP_ACES: {
            return aces_fitted(c);
        }
        default: {
            return clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
        }
    }
}
