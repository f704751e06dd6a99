//! Tone mapping: how the display turns linear radiance (already scaled by
//! 2^exposure) into display-linear values in [0, 1], which the sRGB
//! transfer then encodes ([`crate::image_io::to_srgb8_with`]). One written
//! definition per operator, mirrored function for function by
//! `shaders/display.wgsl` (the inspector's texture), with glint's own `exp`
//! and `log` ([`crate::math`]) for every power so that the two agree bit
//! for bit.
//!
//! - `clamp`: each channel held to [0, 1] (the default; what glint did
//!   before there was a choice).
//! - `neutral`: the Khronos PBR Neutral operator (KhronosGroup/ToneMapping,
//!   `PBR_Neutral/pbrNeutral.glsl`): colours below 0.76 pass unchanged
//!   (after a small black offset), brighter ones are compressed towards 1
//!   and desaturated; what model-viewer and the glTF Sample Viewer show.
//! - `agx`: Troy Sobotka's AgX, as Benjamin Wrensch's minimal
//!   implementation writes it ("Minimal AgX Implementation", 2023, the
//!   sixth-order fit of its default contrast curve): an inset matrix, log2
//!   encoding over [−12.47393, 4.026069] EV, the curve, the outset matrix,
//!   and the 2.2 display EOTF back to linear (as three.js does).
//! - `aces`: Stephen Hill's fit of the ACES RRT+ODT (BakingLab
//!   `ACES.hlsl`, `ACESFitted`): sRGB → ACES-ish input matrix, the rational
//!   fit, the output matrix, clamped to [0, 1].

use glam::Vec3;

use crate::math::{exp, log};

/// The display's tone-mapping operator (`TONEMAP_*` in
/// `shaders/display.wgsl`).
#[repr(u32)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tonemap {
    #[default]
    Clamp = 0,
    Neutral = 1,
    Agx = 2,
    Aces = 3,
}

impl Tonemap {
    pub const ALL: [Tonemap; 4] = [
        Tonemap::Clamp,
        Tonemap::Neutral,
        Tonemap::Agx,
        Tonemap::Aces,
    ];

    /// The name `--tonemap` and the inspector use.
    pub fn name(self) -> &'static str {
        match self {
            Tonemap::Clamp => "clamp",
            Tonemap::Neutral => "neutral",
            Tonemap::Agx => "agx",
            Tonemap::Aces => "aces",
        }
    }

    /// The operator applied to one linear colour.
    pub fn apply(self, c: Vec3) -> Vec3 {
        match self {
            Tonemap::Clamp => c.clamp(Vec3::ZERO, Vec3::ONE),
            Tonemap::Neutral => pbr_neutral(c),
            Tonemap::Agx => agx(c),
            Tonemap::Aces => aces_fitted(c),
        }
    }
}

impl std::str::FromStr for Tonemap {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| format!("unknown tone mapper '{s}': use clamp, neutral, agx or aces"))
    }
}

/// `m·c` for a row-major 3 × 3 matrix, each row summed left to right.
fn mul(m: &[[f32; 3]; 3], c: Vec3) -> Vec3 {
    let row = |r: &[f32; 3]| r[0] * c.x + r[1] * c.y + r[2] * c.z;
    Vec3::new(row(&m[0]), row(&m[1]), row(&m[2]))
}

/// `x^p` for `x > 0` as `e^{p·ln x}`, 0 for `x ≤ 0`.
fn pow_pos(x: f32, p: f32) -> f32 {
    if x > 0.0 { exp(p * log(x)) } else { 0.0 }
}

/// The Khronos PBR Neutral operator (reference GLSL, constants as published:
/// start of compression 0.8 − 0.04, written 0.76 so that both sides round
/// it alike, desaturation 0.15).
pub fn pbr_neutral(c: Vec3) -> Vec3 {
    const START_COMPRESSION: f32 = 0.76;
    const DESATURATION: f32 = 0.15;
    let x = c.min_element();
    let offset = if x < 0.08 { x - 6.25 * (x * x) } else { 0.04 };
    let c = c - Vec3::splat(offset);
    let peak = c.max_element();
    if peak < START_COMPRESSION {
        return c;
    }
    let d = 1.0 - START_COMPRESSION;
    let new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION);
    let c = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    c * (1.0 - g) + Vec3::splat(new_peak * g)
}

/// AgX's inset matrix (rows; the reference's GLSL columns).
const AGX_INSET: [[f32; 3]; 3] = [
    [0.842_479_06, 0.078_433_6, 0.079_223_745],
    [0.042_328_242, 0.878_468_6, 0.079_166_13],
    [0.042_375_655, 0.078_433_6, 0.879_143],
];

/// AgX's outset matrix (rows; the reference's GLSL columns).
const AGX_OUTSET: [[f32; 3]; 3] = [
    [1.196_879, -0.098_020_88, -0.099_029_74],
    [-0.052_896_85, 1.151_903_1, -0.098_961_18],
    [-0.052_971_635, -0.098_043_45, 1.151_073_7],
];

const AGX_MIN_EV: f32 = -12.473_93;
const AGX_MAX_EV: f32 = 4.026_069;

/// AgX's default contrast curve, the reference's sixth-order fit.
fn agx_contrast(x: f32) -> f32 {
    let x2 = x * x;
    let x4 = x2 * x2;
    15.5 * (x4 * x2) - 40.14 * (x4 * x) + 31.96 * x4 - 6.868 * (x2 * x) + 0.4298 * x2 + 0.1191 * x
        - 0.002_32
}

/// AgX: inset, log2 over its EV range, the contrast curve, outset, and the
/// 2.2 EOTF back to display-linear.
pub fn agx(c: Vec3) -> Vec3 {
    let v = mul(&AGX_INSET, c);
    let encode = |x: f32| {
        // log2 of a non-positive value is the range's floor.
        let ev = if x > 0.0 {
            log(x) * std::f32::consts::LOG2_E
        } else {
            AGX_MIN_EV
        };
        agx_contrast((ev.clamp(AGX_MIN_EV, AGX_MAX_EV) - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV))
    };
    let v = mul(
        &AGX_OUTSET,
        Vec3::new(encode(v.x), encode(v.y), encode(v.z)),
    );
    Vec3::new(pow_pos(v.x, 2.2), pow_pos(v.y, 2.2), pow_pos(v.z, 2.2))
}

/// Hill's ACES input matrix (sRGB → the RRT's space), rows.
const ACES_INPUT: [[f32; 3]; 3] = [
    [0.597_19, 0.354_58, 0.048_23],
    [0.076_00, 0.908_34, 0.015_66],
    [0.028_40, 0.133_83, 0.837_77],
];

/// Hill's ACES output matrix (back to sRGB), rows.
const ACES_OUTPUT: [[f32; 3]; 3] = [
    [1.604_75, -0.531_08, -0.073_67],
    [-0.102_08, 1.108_13, -0.006_05],
    [-0.003_27, -0.072_76, 1.076_02],
];

/// Hill's rational fit of the RRT and ODT.
fn rrt_and_odt_fit(v: f32) -> f32 {
    let a = v * (v + 0.024_578_6) - 0.000_090_537;
    let b = v * (0.983_729 * v + 0.432_951) + 0.238_081;
    a / b
}

/// Hill's ACES fit (`ACESFitted`), clamped to [0, 1].
pub fn aces_fitted(c: Vec3) -> Vec3 {
    let v = mul(&ACES_INPUT, c);
    let v = Vec3::new(
        rrt_and_odt_fit(v.x),
        rrt_and_odt_fit(v.y),
        rrt_and_odt_fit(v.z),
    );
    mul(&ACES_OUTPUT, v).clamp(Vec3::ZERO, Vec3::ONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each operator against its reference implementation, evaluated in
    /// f64 from the published code (the PBR Neutral GLSL, the minimal AgX
    /// GLSL with its matrices as columns and three.js's 2.2 EOTF, Hill's
    /// `ACESFitted`) at mid grey, white, a bright orange, a saturated red,
    /// a highlight 16× white and a dark blue. Bound 2e-5: f32 rounding of
    /// the matrices and the sixth-order curve (measured ≤ 6e-6). A swapped
    /// matrix (AgX's rows for its columns), Neutral's offset dropped or
    /// ACES without its output matrix each fail by > 1e-3.
    #[test]
    fn operators_match_their_reference_implementations() {
        let inputs = [
            [0.18, 0.18, 0.18],
            [1.0, 1.0, 1.0],
            [4.0, 2.0, 0.5],
            [0.9, 0.3, 0.05],
            [16.0, 16.0, 16.0],
            [0.01, 0.02, 0.04],
        ];
        let neutral = [
            [0.14, 0.14, 0.14],
            [0.8690909, 0.8690909, 0.8690909],
            [0.9832558, 0.6399514, 0.3824731],
            [0.8333454, 0.2585031, 0.0189854],
            [0.9962694, 0.9962694, 0.9962694],
            [0.000625, 0.010625, 0.030625],
        ];
        let aces = [
            [0.1055912, 0.1055912, 0.1055902],
            [0.6191154, 0.6191154, 0.6191092],
            [0.9369276, 0.8111868, 0.5224194],
            [0.6128239, 0.2287499, 0.0316677],
            [0.9899353, 0.9899353, 0.9899254],
            [0.0010178, 0.003206, 0.0087728],
        ];
        let agx_ref = [
            [0.2144674, 0.2145327, 0.2145367],
            [0.589977, 0.5902072, 0.5902215],
            [0.8910261, 0.7577887, 0.493517],
            [0.6137799, 0.3278572, 0.109185],
            [0.994749, 0.9952024, 0.9952306],
            [0.0068862, 0.0186814, 0.0481021],
        ];
        for (t, want) in [
            (Tonemap::Neutral, neutral),
            (Tonemap::Aces, aces),
            (Tonemap::Agx, agx_ref),
        ] {
            for (c, w) in inputs.iter().zip(want) {
                let got = t.apply(Vec3::from(*c));
                let err = (got - Vec3::from(w)).abs().max_element();
                assert!(err < 2e-5, "{} of {c:?}: {got} ≠ {w:?} ({err:e})", t.name());
            }
        }
        assert_eq!(
            Tonemap::Clamp.apply(Vec3::new(-1.0, 0.5, 3.0)),
            Vec3::new(0.0, 0.5, 1.0)
        );
    }

    /// Every operator keeps black black (to the reference's own floor:
    /// AgX lifts it to 1e-4 as its curve's constant term does), maps to
    /// [0, 1] from black to 1e4, is finite there, and never darkens as the
    /// input brightens (grey ramp).
    #[test]
    fn operators_are_bounded_and_monotone_on_grey() {
        for t in Tonemap::ALL {
            let mut last = -1.0f32;
            for k in 0..=400 {
                let x = if k == 0 {
                    0.0
                } else {
                    1e-4 * 10f32.powf(k as f32 / 50.0)
                };
                let y = t.apply(Vec3::splat(x));
                assert!(
                    y.is_finite() && y.min_element() >= 0.0 && y.max_element() <= 1.0 + 1e-6,
                    "{} at {x}: {y}",
                    t.name()
                );
                assert!(
                    y.x >= last - 1e-6,
                    "{} darkens at {x}: {} after {last}",
                    t.name(),
                    y.x
                );
                last = y.x;
            }
        }
    }
}
