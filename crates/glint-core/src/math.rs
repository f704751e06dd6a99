//! The exp/log family the BRDF needs, written once with `+ − × ÷` and bit
//! operations only, so that `shaders/math.wgsl` can repeat it operation for
//! operation and match bit for bit (GPU `exp`/`log`/`pow` differ from Rust's
//! by up to ~60 ULP on lavapipe; `+ − × ÷ sqrt` are exact and no FMA is
//! contracted there). Never use `mul_add` here: the mirror cannot follow it.
//!
//! Accuracy (measured against f64 in `crates/glint-core/tests/brdf_extremes.rs`): a few ULP over
//! the ranges used by the BRDF.

/// ln 2 split for Cody–Waite range reduction: `LN2_HI` has its low 12 bits
/// zero, so `k · LN2_HI` is exact for |k| < 2^12.
const LN2_HI: f32 = 0.693_145_75;
const LN2_LO: f32 = 1.428_606_8e-6;
const LOG2_E: f32 = std::f32::consts::LOG2_E;

/// Below this `exp` returns 0: the results would be subnormal, which GPUs
/// flush to zero, so the reference flushes too.
pub const EXP_MIN_ARG: f32 = -87.0;
/// Above this `exp` returns +inf (2^127 · e^0.35 would overflow the scaling).
pub const EXP_MAX_ARG: f32 = 88.0;

/// e^r for |r| ≤ ln2/2, Taylor series to degree 7 (truncation < 6e-9,
/// below half an ULP of the result).
fn exp_reduced(r: f32) -> f32 {
    let p = 1.0 / 5040.0;
    let p = 1.0 / 720.0 + r * p;
    let p = 1.0 / 120.0 + r * p;
    let p = 1.0 / 24.0 + r * p;
    let p = 1.0 / 6.0 + r * p;
    let p = 0.5 + r * p;
    let p = 1.0 + r * p;
    1.0 + r * p
}

/// 2^k for integer k in [−126, 127], built from the exponent bits.
fn exp2_int(k: i32) -> f32 {
    f32::from_bits(((k + 127) as u32) << 23)
}

/// e^x: x = k·ln2 + r, e^x = 2^k · e^r (Cody & Waite 1980).
pub fn exp(x: f32) -> f32 {
    if x.is_nan() {
        return x;
    }
    if x < EXP_MIN_ARG {
        return 0.0;
    }
    if x > EXP_MAX_ARG {
        return f32::INFINITY;
    }
    let k = (x * LOG2_E + 0.5).floor();
    let r = (x - k * LN2_HI) - k * LN2_LO;
    exp_reduced(r) * exp2_int(k as i32)
}

/// e^x − 1 without cancellation for small |x|: Taylor series to degree 8 for
/// |x| < ln2/2 (truncation < 1e-9 relative), `exp(x) − 1` beyond, where the
/// subtraction loses at most one bit.
pub fn expm1(x: f32) -> f32 {
    if x.is_nan() {
        return x;
    }
    if x.abs() < 0.346_573_6 {
        let p = 1.0 / 40320.0;
        let p = 1.0 / 5040.0 + x * p;
        let p = 1.0 / 720.0 + x * p;
        let p = 1.0 / 120.0 + x * p;
        let p = 1.0 / 24.0 + x * p;
        let p = 1.0 / 6.0 + x * p;
        let p = 0.5 + x * p;
        let p = 1.0 + x * p;
        return x * p;
    }
    exp(x) - 1.0
}

/// ln(1 + f) for f in [√½ − 1, √2 − 1] as 2·atanh(z), z = f / (2 + f),
/// odd series to z^11 (|z| ≤ 0.172, truncation < 1e-10 relative).
fn log1p_reduced(f: f32) -> f32 {
    let z = f / (2.0 + f);
    let w = z * z;
    let p = 1.0 / 11.0;
    let p = 1.0 / 9.0 + w * p;
    let p = 1.0 / 7.0 + w * p;
    let p = 1.0 / 5.0 + w * p;
    let p = 1.0 / 3.0 + w * p;
    let p = 1.0 + w * p;
    2.0 * z * p
}

/// ln(x) for x > 0: x = 2^e · m with m in [√½, √2), ln x = e·ln2 + ln(m),
/// where m − 1 is exact (Sterbenz). ln(0) = −inf, ln(x < 0) = NaN.
pub fn log(x: f32) -> f32 {
    if x.is_nan() || x < 0.0 {
        return f32::NAN;
    }
    if x == 0.0 {
        return f32::NEG_INFINITY;
    }
    if x == f32::INFINITY {
        return x;
    }
    let bits = x.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if e == -127 {
        // Subnormal input: GPUs flush these to zero.
        return f32::NEG_INFINITY;
    }
    if m > std::f32::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let ef = e as f32;
    ef * LN2_HI + (ef * LN2_LO + log1p_reduced(m - 1.0))
}

/// ln(1 + x) for x ≥ −1, accurate for tiny |x| (where `log(1 + x)` would
/// lose every digit): the series directly for x in [√½ − 1, √2 − 1], else
/// `log(1 + x)`, whose rounding of 1 + x costs under an ULP there.
pub fn log1p(x: f32) -> f32 {
    if x.is_nan() || x < -1.0 {
        return f32::NAN;
    }
    if x > -0.292_893_2 && x < 0.414_213_57 {
        return log1p_reduced(x);
    }
    log(1.0 + x)
}

/// erf(x) for x ≥ 0 by Abramowitz & Stegun 7.1.26 (|error| ≤ 1.5e-7):
/// `1 − t·(a₁ + t·(a₂ + t·(a₃ + t·(a₄ + t·a₅))))·e^(−x²)`, `t = 1/(1 + p·x)`,
/// with [`exp`]; 1 from x = 4 on (erf(4) rounds to 1 in f32). Mirrored
/// in `shaders/math.wgsl` (`erf_glint`).
pub fn erf(x: f32) -> f32 {
    if x >= 4.0 {
        return 1.0;
    }
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let p = 1.061_405_4;
    let p = -1.453_152_1 + t * p;
    let p = 1.421_413_8 + t * p;
    let p = -0.284_496_72 + t * p;
    let p = 0.254_829_6 + t * p;
    1.0 - t * p * exp(-(x * x))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f32, b: f64) -> f64 {
        let b32 = b as f32;
        let ulp = (b32.abs().max(f32::MIN_POSITIVE) * f32::EPSILON) as f64;
        (a as f64 - b).abs() / ulp
    }

    /// 4 ULP: Horner without FMA rounds at each of ~8 steps, of which the
    /// last two dominate; a wrong coefficient or reduction costs thousands.
    #[test]
    fn exp_log_family_within_4_ulp_of_f64() {
        let mut worst = [0.0f64; 4];
        for i in 0..200_001 {
            let t = i as f64 / 200_000.0;
            let x = (-87.0 + 175.0 * t) as f32;
            worst[0] = worst[0].max(ulps(exp(x), (x as f64).exp()));
            let y = (-1.0 + 2.0 * t) as f32;
            worst[1] = worst[1].max(ulps(expm1(y), (y as f64).exp_m1()));
            let z = (10f64).powf(-30.0 + 60.0 * t) as f32;
            worst[2] = worst[2].max(ulps(log(z), (z as f64).ln()));
            let w = (-1.0 + 0.999_999 * (10f64).powf(-8.0 * t)) as f32;
            worst[3] = worst[3].max(ulps(log1p(w), (w as f64).ln_1p()));
            let w2 = (10f64).powf(-20.0 + 21.0 * t) as f32;
            worst[3] = worst[3].max(ulps(log1p(-w2), (-(w2 as f64)).ln_1p()));
        }
        assert!(
            worst.iter().all(|&u| u <= 4.0),
            "worst ULP exp, expm1, log, log1p: {worst:?}"
        );
    }

    #[test]
    fn special_values() {
        assert_eq!(exp(-1000.0), 0.0);
        assert_eq!(exp(1000.0), f32::INFINITY);
        assert_eq!(log(0.0), f32::NEG_INFINITY);
        assert!(log(-1.0).is_nan());
        assert_eq!(log1p(-1.0), f32::NEG_INFINITY);
        assert_eq!(expm1(0.0), 0.0);
        assert_eq!(exp(0.0), 1.0);
    }
}
