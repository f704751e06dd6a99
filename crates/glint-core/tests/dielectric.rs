//! The rough dielectric's interface physics against closed forms: the
//! exact Fresnel reflectance against an f64 oracle of the Fresnel
//! equations, and `R + T = 1` against the transmittance computed from the
//! transmission amplitudes, on both sides of the interface and past the
//! critical angle; and its directional albedo, reflected plus transmitted
//! flux, for a smooth and rough interface.

use glint_core::brdf::dielectric::refract;
use glint_core::brdf::{Material, Model, RoughDielectric, fresnel_dielectric, sample_brdf};
use glint_core::glam::Vec3;
use glint_core::rng::SampleStream;

/// The Fresnel equations in f64 for light from index 1 into index `eta`
/// at `cos_i`: `(R, T)` from the reflection amplitudes `r_s = (cos_i −
/// η·cos_t)/(cos_i + η·cos_t)`, `r_p = (η·cos_i − cos_t)/(η·cos_i +
/// cos_t)` and, independently, the transmission amplitudes `t_s =
/// 2·cos_i/(cos_i + η·cos_t)`, `t_p = 2·cos_i/(η·cos_i + cos_t)` with `T =
/// η·cos_t/cos_i · (t_s² + t_p²)/2` (Born & Wolf §1.5); total reflection
/// (1, 0) past the critical angle.
fn fresnel_f64(cos_i: f64, eta: f64) -> (f64, f64) {
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return (1.0, 0.0);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let ts = 2.0 * cos_i / (cos_i + eta * cos_t);
    let tp = 2.0 * cos_i / (eta * cos_i + cos_t);
    (
        0.5 * (rs * rs + rp * rp),
        eta * cos_t / cos_i * 0.5 * (ts * ts + tp * tp),
    )
}

/// `fresnel_dielectric` agrees with the f64 oracle (at the same f32
/// inputs) at 2001 angles from normal to grazing, for water, glass and
/// diamond from outside and inside: to `2e-6 + 4e-7/cos θt` absolute, the
/// second term the problem's conditioning near the critical angle, which
/// amplifies f32's rounding of `sin²θt` (measured up to 0.7 of that bound,
/// 1.3e-5 at cos θt = 0.02); the oracle's own `R
/// + T` is 1 to 1e-12, so `1 − R` is the transmitted flux; and past the
/// critical angle it is exactly 1. Schlick in its place is 0.02 off at 60°
/// for glass, and a swapped `r_p` fails.
#[test]
fn fresnel_matches_the_f64_oracle_and_r_plus_t_is_one() {
    let mut worst = 0.0f64;
    let mut total_reflections = 0;
    for ior in [1.33f64, 1.5, 2.42] {
        for eta in [ior, 1.0 / ior] {
            for k in 0..=2000 {
                // The oracle at the f32 inputs the renderer sees.
                let (c32, e32) = ((f64::from(k) / 2000.0) as f32, eta as f32);
                let (cos_i, eta) = (f64::from(c32).max(1e-9), f64::from(e32));
                let (r, t) = fresnel_f64(cos_i, eta);
                assert!(
                    (r + t - 1.0).abs() < 1e-12,
                    "R + T = {} at {cos_i}, η {eta}",
                    r + t
                );
                let got = f64::from(fresnel_dielectric(c32, e32));
                if t == 0.0 {
                    total_reflections += 1;
                    assert_eq!(got, 1.0, "total reflection at cos {cos_i}, η {eta}");
                    continue;
                }
                // Near the critical angle cos θt = √(1 − sin²θt) turns the
                // f32 rounding of sin²θt (~6e-8) into an error of ~3e-8/cos θt,
                // which R's slope there (~10) amplifies: the conditioning of
                // the problem, not of the formula. The bound is 2e-6 plus
                // that, 4e-7/cos θt; `worst` is the error over the bound.
                let cos_t = (1.0 - (1.0 - cos_i * cos_i) / (eta * eta)).sqrt();
                worst = worst.max((got - r).abs() / (2e-6 + 4e-7 / cos_t));
            }
        }
    }
    eprintln!("worst |R − R_f64| / bound = {worst:.3}, {total_reflections} totally reflected");
    assert!(worst < 1.0, "Fresnel off by {worst} of its bound");
    assert!(
        total_reflections > 1000,
        "the battery missed total reflection"
    );
}

/// The interface conserves flux. Light arriving from V leaves as
/// reflected radiance and as transmitted radiance scaled by `1/η²`
/// (radiance transport), so the sampled estimate of `∫ (f_r + η²·f_t)·cos
/// dL` (each transmitted weight times η²) is the flux fraction scattered:
/// 1 for the smooth interface at every angle and on both sides (its
/// samples' probabilities are F and 1 − F, 1 past the critical angle), and
/// for a rough one (alpha 100) at most 1, less the light its microfacets
/// mask (measured 1.0000 at normal incidence, 0.951 at 80° from outside);
/// 200 000 draws, 4σ. A transmitted weight without `1/η²`, or a
/// reflection chosen with 1 − F, fails.
#[test]
fn the_interface_conserves_flux() {
    let n = Vec3::Z;
    for (alpha, entering, theta) in [
        (1e8f32, true, 0.0f32),
        (1e8, true, 60.0),
        (1e8, false, 30.0),
        (1e8, false, 60.0),
        (100.0, true, 0.0),
        (100.0, true, 80.0),
        (100.0, false, 30.0),
    ] {
        let d = RoughDielectric {
            alpha,
            ior: 1.5,
            entering,
            ..RoughDielectric::default()
        };
        let mat = Material {
            model: Model::Dielectric(d),
            emission: Vec3::ZERO,
        };
        let (s, c) = theta.to_radians().sin_cos();
        let v = Vec3::new(s, 0.0, c);
        let draws = 200_000u32;
        let (mut sum, mut sum2) = (0.0f64, 0.0f64);
        for i in 0..draws {
            let mut r = SampleStream::new(51, i, 0);
            let u = [r.next_f32(), r.next_f32(), r.next_f32()];
            if let Some(b) = sample_brdf(n, v, &mat, u) {
                let flux = f64::from(b.weight.x) * f64::from(b.eta * b.eta);
                sum += flux;
                sum2 += flux * flux;
            }
        }
        let mean = sum / f64::from(draws);
        let se = ((sum2 / f64::from(draws) - mean * mean).max(0.0) / f64::from(draws)).sqrt();
        eprintln!("alpha {alpha:e} entering {entering} θ {theta}: {mean:.5} ± {se:.5}");
        if alpha >= 1e8 {
            // Each sample's flux is exactly 1: no noise at all.
            assert!((mean - 1.0).abs() < 1e-5, "smooth: {mean}");
            let through = refract(v, n, d.eta());
            assert_eq!(through.is_none(), !entering && theta > 41.9);
        } else {
            assert!(mean < 1.0 + 4.0 * se && mean > 0.9, "rough: {mean} ± {se}");
        }
    }
}
