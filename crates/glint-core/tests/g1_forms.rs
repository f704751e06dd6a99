//! The two Smith G1 forms of the Phong lobe (`G1Form`): the exact closed
//! form of Walter et al. 2007, eq. 25, against an f64 evaluation with
//! statrs' erf, and the chapter's rational fit against it.

use glint_core::brdf::phong::g1_exact;
use glint_core::brdf::{G1Form, PhongNdf};
use glint_core::glam::Vec3;
use glint_core::math::erf;

/// `2 / (1 + erf(a) + e^(−a²)/(a√π))` in f64.
fn g1_f64(a: f64) -> f64 {
    2.0 / (1.0 + statrs::function::erf::erf(a) + (-a * a).exp() / (a * std::f64::consts::PI.sqrt()))
}

/// erf by Abramowitz & Stegun 7.1.26 is within its published 1.5e-7 of the
/// true erf plus f32 rounding (the f32 argument alone moves erf by up to
/// 1.1·2⁻²⁴·x; measured 4.1e-7 over [0, 6], bound 6e-7), and the exact G1
/// within 1e-6 relative of the f64 closed form at the same f32 argument
/// for a ∈ (0, 8] (measured 2.3e-7): 0 at grazing, 1 from a = 4 on. A wrong coefficient or
/// a dropped `e^(−a²)/(a√π)` term fails.
#[test]
fn exact_g1_is_walters_closed_form() {
    let (mut worst_erf, mut worst_g1) = (0f64, 0f64);
    for i in 0..=6000 {
        let x = i as f64 / 1000.0;
        worst_erf = worst_erf.max((f64::from(erf(x as f32)) - statrs::function::erf::erf(x)).abs());
    }
    for i in 1..=8000 {
        let a = i as f64 / 1000.0;
        let want = g1_f64(f64::from(a as f32));
        worst_g1 = worst_g1.max((f64::from(g1_exact(a as f32)) - want).abs() / want);
    }
    eprintln!("erf within {worst_erf:.2e}, exact G1 within {worst_g1:.2e} relative");
    assert!(worst_erf < 6e-7, "erf off by {worst_erf:e}");
    assert!(worst_g1 < 1e-6, "exact G1 off by {worst_g1:e} relative");
    assert_eq!(g1_exact(0.0), 0.0);
    assert_eq!(g1_exact(4.0), 1.0);
}

/// The chapter's rational fit stays within the 0.35% of the closed form
/// that Walter et al. 2007 quote for it (measured 0.313% at its worst, at
/// a = 1.34, just below its cut to 1 at 1.6), and the form reaches the BRDF: a Phong NDF
/// built with the exact form gives the closed form at a grazing view.
#[test]
fn the_fit_is_within_its_stated_error_of_the_exact_form() {
    let mut worst = (0f64, 0f64);
    let fit = PhongNdf::with_g1(2.0, G1Form::Fit);
    let exact = PhongNdf::with_g1(2.0, G1Form::Exact);
    let n = Vec3::Z;
    for i in 1..2000 {
        // a = sqrt(α/2 + 1)·cot θ with α = 2: a = √2·cot θ, θ near 90°.
        let theta = std::f32::consts::FRAC_PI_2 * (i as f32 / 2000.0);
        let v = Vec3::new(theta.sin(), 0.0, theta.cos());
        let (gf, ge) = (fit.g1(n, v, n), exact.g1(n, v, n));
        if ge > 1e-3 {
            let rel = f64::from((gf - ge).abs() / ge);
            if rel > worst.0 {
                worst = (rel, f64::from(2f32.sqrt() * theta.cos() / theta.sin()));
            }
        }
        let a = 2f32.sqrt() * v.z.min(1.0) / (1.0 - v.z * v.z).sqrt();
        assert!(
            (ge - g1_exact(a)).abs() <= 2e-6 * ge.max(1e-6),
            "θ {theta}: {ge} vs {}",
            g1_exact(a)
        );
    }
    eprintln!(
        "fit within {:.3}% of the exact form (worst at a = {:.3})",
        100.0 * worst.0,
        worst.1
    );
    assert!(
        worst.0 < 3.5e-3,
        "the fit is {:.3}% off at a = {:.3}",
        100.0 * worst.0,
        worst.1
    );
}
