// Mirror of glint-core::brdf::sheen, function for function and in the same
// order of operations: KHR_materials_sheen's Charlie distribution and its
// fitted visibility (Conty & Kulla 2017), and the lookup of its albedo
// table. See brdf/sheen.rs for the formulas and their sources.

struct CharlieSheen {
    alpha: f32,
}

fn charlie_sheen_from_roughness(roughness: f32) -> CharlieSheen {
    var r = SHEEN_ROUGHNESS_MIN;
    if (roughness > SHEEN_ROUGHNESS_MIN) {
        r = min(roughness, 1.0);
    }
    return CharlieSheen(r * r);
}

fn charlie_sheen_distribution(s: CharlieSheen, n: vec3<f32>, m: vec3<f32>) -> f32 {
    let c = dot3(m, n);
    if (c <= 0.0) {
        return 0.0;
    }
    let inv = 1.0 / s.alpha;
    let sin_t = sqrt(sin2_between(m, n));
    return (2.0 + inv) * pow_cos(sin_t, c * c, inv) / (2.0 * PI);
}

fn charlie_sheen_l(s: CharlieSheen, x: f32) -> f32 {
    let t = (1.0 - s.alpha) * (1.0 - s.alpha);
    let a = 21.5473 + 3.7772 * t;
    let b = 3.82987 - 0.50552 * t;
    let c = 0.19823 - 0.03022 * t;
    let d = -1.9776 + 0.70367 * t;
    let e = -4.32054 - 0.53913 * t;
    var x_c = 0.0;
    if (x > 0.0) {
        x_c = exp_glint(c * log_glint(x));
    }
    return a / (1.0 + b * x_c) + d * x + e;
}

fn charlie_sheen_lambda(s: CharlieSheen, c: f32) -> f32 {
    if (c < 0.5) {
        return exp_glint(charlie_sheen_l(s, c));
    }
    return exp_glint(2.0 * charlie_sheen_l(s, 0.5) - charlie_sheen_l(s, 1.0 - c));
}

fn charlie_sheen_visibility(s: CharlieSheen, n_dot_l: f32, n_dot_v: f32) -> f32 {
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0) {
        return 0.0;
    }
    let sum = 1.0 + charlie_sheen_lambda(s, n_dot_v) + charlie_sheen_lambda(s, n_dot_l);
    return 0.25 / (sum * (n_dot_v * n_dot_l));
}

fn sheen_albedo(n_dot_v: f32, roughness: f32) -> f32 {
    return albedo_lookup(SHEEN_ALBEDO_OFFSET, n_dot_v, roughness);
}
