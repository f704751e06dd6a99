//! The exp/log family the BRDF needs and the sin/cos/atan2/acos that the
//! samplers' azimuths and the environment map's lat–long mapping need,
//! written once with `+ − × ÷`,
//! `sqrt` and bit operations only, so that `shaders/math.wgsl` can repeat
//! them operation for operation and match bit for bit (GPU
//! `exp`/`log`/`pow`/`sin`/`atan2`/`acos` differ from Rust's by up to ~60
//! ULP on lavapipe; `+ − × ÷ sqrt` are exact and no FMA is contracted
//! there). Never use `mul_add` here: the mirror cannot follow it.
//!
//! Accuracy (measured against f64 in this file's tests and in
//! `crates/glint-core/tests/brdf_extremes.rs`): a few ULP over the ranges
//! used.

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

/// π/2 in three parts for Cody–Waite reduction (Cephes' `DP1..DP3` of
/// π/4, doubled): `P1` has 8 significant bits and `P2` 11, so `k·P1` and
/// `k·P2` are exact for |k| < 2^13.
const FRAC_PI_2_P1: f32 = 1.570_312_5;
const FRAC_PI_2_P2: f32 = 4.837_513e-4;
const FRAC_PI_2_P3: f32 = 7.549_79e-8;
const FRAC_PI_2: f32 = std::f32::consts::FRAC_PI_2;
const FRAC_PI_4: f32 = std::f32::consts::FRAC_PI_4;
const PI: f32 = std::f32::consts::PI;
/// tan(π/8): above it `atan` is reduced by `atan a = π/4 + atan((a−1)/(a+1))`.
const TAN_PI_8: f32 = 0.414_213_57;

/// sin r for |r| ≤ π/4: Cephes `sinf`'s minimax polynomial (Moshier 1989),
/// `r + r³·(s₁ + r²·(s₂ + r²·s₃))`.
fn sin_reduced(r: f32) -> f32 {
    let z = r * r;
    let p = -1.951_529_6e-4;
    let p = 8.332_161e-3 + z * p;
    let p = -1.666_665_5e-1 + z * p;
    r + r * z * p
}

/// cos r for |r| ≤ π/4: Cephes `cosf`'s minimax polynomial,
/// `1 − r²/2 + r⁴·(c₁ + r²·(c₂ + r²·c₃))`.
fn cos_reduced(r: f32) -> f32 {
    let z = r * r;
    let p = 2.443_315_7e-5;
    let p = -1.388_731_6e-3 + z * p;
    let p = 4.166_664_6e-2 + z * p;
    (1.0 - 0.5 * z) + z * z * p
}

/// (sin x, cos x) for |x| ≤ 2^13·π/2: x = k·π/2 + r with |r| ≤ π/4
/// (Cody & Waite 1980, π/2 in three parts), then the quadrant `k mod 4`
/// picks ±sin r or ±cos r (Cephes `sinf`/`cosf`).
pub fn sin_cos(x: f32) -> (f32, f32) {
    let k = (x * std::f32::consts::FRAC_2_PI + 0.5).floor();
    let r = ((x - k * FRAC_PI_2_P1) - k * FRAC_PI_2_P2) - k * FRAC_PI_2_P3;
    let (s, c) = (sin_reduced(r), cos_reduced(r));
    match (k as i32) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin x, as [`sin_cos`].
pub fn sin(x: f32) -> f32 {
    sin_cos(x).0
}

/// atan a for 0 ≤ a ≤ 1: `π/4 + atan((a−1)/(a+1))` above tan(π/8), then
/// Cephes `atanf`'s polynomial `t + t³·(a₁ + t²·(a₂ + t²·(a₃ + t²·a₄)))`
/// on |t| ≤ tan(π/8).
fn atan_unit(a: f32) -> f32 {
    let (base, t) = if a > TAN_PI_8 {
        (FRAC_PI_4, (a - 1.0) / (a + 1.0))
    } else {
        (0.0, a)
    };
    let z = t * t;
    let p = 8.053_744_6e-2;
    let p = -1.387_768_5e-1 + z * p;
    let p = 1.997_771_1e-1 + z * p;
    let p = -3.333_295e-1 + z * p;
    base + (t + t * z * p)
}

/// The angle of (x, y) from +x in (−π, π] (0 for the origin): atan of
/// min/max over [0, 1] ([`atan_unit`]), reflected into its octant.
pub fn atan2(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ay > ax { (ax, ay) } else { (ay, ax) };
    if !(hi > 0.0) {
        return 0.0;
    }
    let mut t = atan_unit(lo / hi);
    if ay > ax {
        t = FRAC_PI_2 - t;
    }
    if x < 0.0 {
        t = PI - t;
    }
    if y < 0.0 { -t } else { t }
}

/// asin a for |a| ≤ ½ given `z = a²`: Cephes `asinf`'s polynomial
/// `a + a·z·(q₁ + z·(q₂ + z·(q₃ + z·(q₄ + z·q₅))))`. The caller passes
/// z: where a = √z it is z itself, exact, and the GPU's compiler would
/// otherwise fold `√z·√z` to z and differ from a rounded square.
fn asin_reduced(a: f32, z: f32) -> f32 {
    let p = 4.216_32e-2;
    let p = 2.418_131_2e-2 + z * p;
    let p = 4.547_002_5e-2 + z * p;
    let p = 7.495_300_5e-2 + z * p;
    let p = 1.666_675_2e-1 + z * p;
    a + a * z * p
}

/// acos x for x in [−1, 1] (Cephes `acosf`): `2·asin √((1−x)/2)` above ½,
/// `π − 2·asin √((1+x)/2)` below −½, `π/2 − asin x` between; √ is exact
/// on both sides.
pub fn acos(x: f32) -> f32 {
    if x > 0.5 {
        let z = 0.5 * (1.0 - x);
        return 2.0 * asin_reduced(z.sqrt(), z);
    }
    if x < -0.5 {
        let z = 0.5 * (1.0 + x);
        return PI - 2.0 * asin_reduced(z.sqrt(), z);
    }
    FRAC_PI_2 - asin_reduced(x, x * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f32, b: f64) -> f64 {
        ulps_floor(a, b, f32::MIN_POSITIVE)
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

    /// ULPs of `a` from `b`, with the ULP of `max(|b|, floor)`: near a
    /// zero of sin or cos the reduction's absolute error (~1e-8 · 2^-23 of
    /// π/2's three parts) is what is measured, not a relative one.
    fn ulps_floor(a: f32, b: f64, floor: f32) -> f64 {
        let ulp = ((b as f32).abs().max(floor) * f32::EPSILON) as f64;
        (a as f64 - b).abs() / ulp
    }

    /// sin and cos over [−4π, 4π] (the lat–long map uses [−π, π]) and
    /// atan2 over the whole circle, acos over [−1, 1], against f64 of the
    /// same f32 inputs. Measured worst: sin 0.98, cos 1.04, atan2 1.82,
    /// acos 1.18 ULP; bound 4 ULP (with a floor of 2^-10 near zeros of sin and
    /// cos, where f32 inputs themselves sit ~1e-8 from the zero). A
    /// coefficient off in its fourth digit, a wrong quadrant or octant, or
    /// a reduction missing its third part costs far more.
    #[test]
    fn trigonometry_within_4_ulp_of_f64() {
        let mut worst = [0.0f64; 4];
        for i in 0..400_001 {
            let t = i as f64 / 400_000.0;
            let x = (-4.0 * std::f64::consts::PI + 8.0 * std::f64::consts::PI * t) as f32;
            let (s, c) = sin_cos(x);
            let xd = x as f64;
            worst[0] = worst[0].max(ulps_floor(s, xd.sin(), 1.0 / 1024.0));
            worst[1] = worst[1].max(ulps_floor(c, xd.cos(), 1.0 / 1024.0));
            let phi = 2.0 * std::f64::consts::PI * t;
            let (y, xx) = (
                (phi.sin() * (1.0 + t)) as f32,
                (phi.cos() * (1.0 + t)) as f32,
            );
            worst[2] = worst[2].max(ulps(atan2(y, xx), (y as f64).atan2(xx as f64)));
            let w = (-1.0 + 2.0 * t) as f32;
            worst[3] = worst[3].max(ulps(acos(w), (w as f64).acos()));
        }
        eprintln!("worst ULP sin, cos, atan2, acos: {worst:?}");
        assert!(
            worst.iter().all(|&u| u <= 4.0),
            "worst ULP sin, cos, atan2, acos: {worst:?}"
        );
    }

    /// The special angles exactly where f32 can hold them, and the axes.
    #[test]
    fn trigonometry_at_the_axes() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(atan2(0.0, 1.0), 0.0);
        assert_eq!(atan2(1.0, 0.0), FRAC_PI_2);
        assert_eq!(atan2(0.0, -1.0), PI);
        assert_eq!(atan2(-1.0, 0.0), -FRAC_PI_2);
        assert_eq!(atan2(1.0, 1.0), FRAC_PI_4);
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert_eq!(acos(1.0), 0.0);
        assert_eq!(acos(-1.0), PI);
        assert_eq!(acos(0.0), FRAC_PI_2);
        assert_eq!(sin(FRAC_PI_2), 1.0);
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
