// Mirror of glint-core::math: exp/log/expm1/log1p and sin/cos/atan2/acos from + − × ÷ and bit
// operations only, in the same order, so results match Rust bit for bit on
// adapters where those operations are IEEE-exact and no FMA is contracted
// (lavapipe). NaN inputs are not handled here: the Rust side never feeds them.

const LN2_HI: f32 = 6.93145752e-1;
const LN2_LO: f32 = 1.42860677e-6;
const LOG2_E: f32 = 1.44269502;
const EXP_MIN_ARG: f32 = -87.0;
const EXP_MAX_ARG: f32 = 88.0;
const SQRT_2: f32 = 1.41421354;

// 1/k! as the f32 values Rust's constant folding produces.
const INV_FACT_2: f32 = 0.5;
const INV_FACT_3: f32 = 1.66666672e-1;
const INV_FACT_4: f32 = 4.16666679e-2;
const INV_FACT_5: f32 = 8.33333377e-3;
const INV_FACT_6: f32 = 1.38888892e-3;
const INV_FACT_7: f32 = 1.98412701e-4;
const INV_FACT_8: f32 = 2.48015876e-5;
const INV_3: f32 = 3.33333343e-1;
const INV_5: f32 = 2.00000003e-1;
const INV_7: f32 = 1.42857149e-1;
const INV_9: f32 = 1.11111112e-1;
const INV_11: f32 = 9.09090936e-2;

fn exp_reduced(r: f32) -> f32 {
    var p = INV_FACT_7;
    p = INV_FACT_6 + r * p;
    p = INV_FACT_5 + r * p;
    p = INV_FACT_4 + r * p;
    p = INV_FACT_3 + r * p;
    p = INV_FACT_2 + r * p;
    p = 1.0 + r * p;
    return 1.0 + r * p;
}

fn exp2_int(k: i32) -> f32 {
    return bitcast<f32>(u32(k + 127) << 23u);
}

fn exp_glint(x: f32) -> f32 {
    if (x < EXP_MIN_ARG) {
        return 0.0;
    }
    if (x > EXP_MAX_ARG) {
        return bitcast<f32>(0x7f800000u);
    }
    let k = floor(x * LOG2_E + 0.5);
    let r = (x - k * LN2_HI) - k * LN2_LO;
    return exp_reduced(r) * exp2_int(i32(k));
}

fn expm1_glint(x: f32) -> f32 {
    if (abs(x) < 3.46573591e-1) {
        var p = INV_FACT_8;
        p = INV_FACT_7 + x * p;
        p = INV_FACT_6 + x * p;
        p = INV_FACT_5 + x * p;
        p = INV_FACT_4 + x * p;
        p = INV_FACT_3 + x * p;
        p = INV_FACT_2 + x * p;
        p = 1.0 + x * p;
        return x * p;
    }
    return exp_glint(x) - 1.0;
}

fn log1p_reduced(f: f32) -> f32 {
    let z = f / (2.0 + f);
    let w = z * z;
    var p = INV_11;
    p = INV_9 + w * p;
    p = INV_7 + w * p;
    p = INV_5 + w * p;
    p = INV_3 + w * p;
    p = 1.0 + w * p;
    return 2.0 * z * p;
}

fn log_glint(x: f32) -> f32 {
    if (x < 0.0) {
        return bitcast<f32>(0x7fc00000u);
    }
    if (x == 0.0) {
        return bitcast<f32>(0xff800000u);
    }
    let bits = bitcast<u32>(x);
    if (bits == 0x7f800000u) {
        return x;
    }
    var e = i32((bits >> 23u) & 0xffu) - 127;
    var m = bitcast<f32>((bits & 0x007fffffu) | 0x3f800000u);
    if (e == -127) {
        return bitcast<f32>(0xff800000u);
    }
    if (m > SQRT_2) {
        m = m * 0.5;
        e = e + 1;
    }
    let ef = f32(e);
    return ef * LN2_HI + (ef * LN2_LO + log1p_reduced(m - 1.0));
}

fn log1p_glint(x: f32) -> f32 {
    if (x < -1.0) {
        return bitcast<f32>(0x7fc00000u);
    }
    if (x > -2.92893201e-1 && x < 4.14213568e-1) {
        return log1p_reduced(x);
    }
    return log_glint(1.0 + x);
}

// math::erf: Abramowitz & Stegun 7.1.26 for x >= 0, through exp_glint.
fn erf_glint(x: f32) -> f32 {
    if (x >= 4.0) {
        return 1.0;
    }
    let t = 1.0 / (1.0 + 0.3275911 * x);
    var p = 1.0614054;
    p = -1.4531521 + t * p;
    p = 1.4214138 + t * p;
    p = -0.28449672 + t * p;
    p = 0.2548296 + t * p;
    return 1.0 - t * p * exp_glint(-(x * x));
}

// math::sin_cos's π/2 in three parts (Cody–Waite) and the other constants
// of the trigonometry, as Rust's f32 values.
const FRAC_PI_2_P1: f32 = 1.5703125;
const FRAC_PI_2_P2: f32 = 4.837513e-4;
const FRAC_PI_2_P3: f32 = 7.54979e-8;
const FRAC_PI_2: f32 = 1.5707964;
const FRAC_PI_4: f32 = 7.853982e-1;
const FRAC_2_PI: f32 = 6.3661975e-1;
const TAN_PI_8: f32 = 4.1421357e-1;

// math::sin_reduced: Cephes sinf's polynomial for |r| <= π/4.
fn sin_reduced(r: f32) -> f32 {
    let z = r * r;
    var p = -1.9515296e-4;
    p = 8.332161e-3 + z * p;
    p = -1.6666655e-1 + z * p;
    return r + r * z * p;
}

// math::cos_reduced: Cephes cosf's polynomial for |r| <= π/4.
fn cos_reduced(r: f32) -> f32 {
    let z = r * r;
    var p = 2.4433157e-5;
    p = -1.3887316e-3 + z * p;
    p = 4.1666646e-2 + z * p;
    return (1.0 - 0.5 * z) + z * z * p;
}

// math::sin_cos: (sin x, cos x) by reduction to |r| <= π/4 and quadrant.
fn sin_cos_glint(x: f32) -> vec2<f32> {
    let k = floor(x * FRAC_2_PI + 0.5);
    let r = ((x - k * FRAC_PI_2_P1) - k * FRAC_PI_2_P2) - k * FRAC_PI_2_P3;
    let s = sin_reduced(r);
    let c = cos_reduced(r);
    switch (i32(k) & 3) {
        case 0: {
            return vec2<f32>(s, c);
        }
        case 1: {
            return vec2<f32>(c, -s);
        }
        case 2: {
            return vec2<f32>(-s, -c);
        }
        default: {
            return vec2<f32>(-c, s);
        }
    }
}

// math::sin.
fn sin_glint(x: f32) -> f32 {
    return sin_cos_glint(x).x;
}

// math::atan_unit: atan a for 0 <= a <= 1 (Cephes atanf).
fn atan_unit(a: f32) -> f32 {
    var base = 0.0;
    var t = a;
    if (a > TAN_PI_8) {
        base = FRAC_PI_4;
        t = (a - 1.0) / (a + 1.0);
    }
    let z = t * t;
    var p = 8.0537446e-2;
    p = -1.3877685e-1 + z * p;
    p = 1.9977711e-1 + z * p;
    p = -3.333295e-1 + z * p;
    return base + (t + t * z * p);
}

// math::atan2: the angle of (x, y) from +x in (−π, π], 0 at the origin.
fn atan2_glint(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let lo = select(ay, ax, ay > ax);
    let hi = select(ax, ay, ay > ax);
    if (!(hi > 0.0)) {
        return 0.0;
    }
    var t = atan_unit(lo / hi);
    if (ay > ax) {
        t = FRAC_PI_2 - t;
    }
    if (x < 0.0) {
        t = PI - t;
    }
    return select(t, -t, y < 0.0);
}

// math::asin_reduced: Cephes asinf's polynomial for |a| <= 1/2, z = a²
// (passed in: NIR folds sqrt(z) * sqrt(z) to z, where Rust rounds).
fn asin_reduced(a: f32, z: f32) -> f32 {
    var p = 4.21632e-2;
    p = 2.4181312e-2 + z * p;
    p = 4.5470025e-2 + z * p;
    p = 7.4953005e-2 + z * p;
    p = 1.6666752e-1 + z * p;
    return a + a * z * p;
}

// math::acos (Cephes acosf), for x in [−1, 1].
fn acos_glint(x: f32) -> f32 {
    if (x > 0.5) {
        let z = 0.5 * (1.0 - x);
        return 2.0 * asin_reduced(sqrt(z), z);
    }
    if (x < -0.5) {
        let z = 0.5 * (1.0 + x);
        return PI - 2.0 * asin_reduced(sqrt(z), z);
    }
    return FRAC_PI_2 - asin_reduced(x, x * x);
}
