//! Physics of the reference BRDF: the sampler's weight is eval/pdf,
//! reciprocity, the energy balance the chapter's model really has, and the
//! G1 fit against the exact Smith G1.

use glint_core::brdf::{
    G1_FIT_LIMIT, Material, PhongNdf, directional_albedo, eval_scattering, pdf_brdf, sample_brdf,
};
use glint_core::glam::Vec3;
use glint_core::rng::SampleStream;
use statrs::function::erf::erf;

fn random_dir(r: &mut SampleStream) -> Vec3 {
    let z = r.next_f32();
    let phi = std::f32::consts::TAU * r.next_f32();
    let s = (1.0 - z * z).max(0.0).sqrt();
    Vec3::new(s * phi.cos(), s * phi.sin(), z)
}

fn spec(alpha: f32) -> Material {
    Material::cook_torrance(Vec3::ZERO, Vec3::ONE, alpha)
}

#[test]
fn sample_weight_is_eval_over_pdf() {
    let n = Vec3::Z;
    let mut checked = 0;
    for (k, alpha) in [0.0f32, 1.0, 30.0, 1e3, 1e6].into_iter().enumerate() {
        let mat =
            Material::cook_torrance(Vec3::new(0.6, 0.3, 0.1), Vec3::new(0.3, 0.5, 0.9), alpha);
        for i in 0..20_000u32 {
            let mut r = SampleStream::new(17, i, k as u32);
            let v = random_dir(&mut r);
            let u = [r.next_f32(), r.next_f32(), r.next_f32()];
            let Some(s) = sample_brdf(n, v, &mat, u) else {
                continue;
            };
            let pdf = pdf_brdf(n, s.l, v, &mat);
            let w = eval_scattering(n, s.l, v, &mat) / pdf;
            // Same f32 operations in the same order: equal to rounding.
            assert!((s.pdf - pdf).abs() <= 1e-6 * pdf, "pdf {} vs {pdf}", s.pdf);
            assert!((s.weight - w).abs().max_element() <= 1e-5 * w.max_element().max(1e-6));
            checked += 1;
        }
    }
    assert!(checked > 50_000);
}

/// f(L, V) = f(V, L) for the BRDF without the cosine, wherever the
/// chapter's max(N·V, ε) clamp is inactive (N·V, N·L > ε = 1e-4): the
/// only asymmetric piece. Tolerance 5e-5 relative: f32 roundings in a
/// different order, amplified by the division by N·L ≥ 1e-3; any
/// non-reciprocal term (G1 of one direction only, 1/N·L in place of 1/N·V)
/// is off by more than 1e-2.
#[test]
fn brdf_is_reciprocal() {
    let n = Vec3::Z;
    let mut worst = 0.0f32;
    for (k, alpha) in [0.0f32, 2.0, 50.0, 1e4].into_iter().enumerate() {
        let mat =
            Material::cook_torrance(Vec3::new(0.5, 0.2, 0.1), Vec3::new(0.04, 0.5, 1.0), alpha);
        for i in 0..50_000u32 {
            let mut r = SampleStream::new(23, i, k as u32);
            let (l, v) = (random_dir(&mut r), random_dir(&mut r));
            if l.z < 1e-3 || v.z < 1e-3 {
                continue;
            }
            let f_lv = eval_scattering(n, l, v, &mat) / l.z;
            let f_vl = eval_scattering(n, v, l, &mat) / v.z;
            let scale = f_lv.max_element().max(1e-6);
            let err = (f_lv - f_vl).abs().max_element() / scale;
            worst = worst.max(err);
        }
    }
    assert!(
        worst < 5e-5,
        "reciprocity violated: worst relative difference {worst:e}"
    );
}

const THETAS: [f32; 7] = [0.0, 30.0, 60.0, 80.0, 85.0, 89.0, 89.9];
const N_ALBEDO: u32 = 400_000;

/// Furnace of the specular lobe (Kd = 0, Ks = 1, so F = 1): with alpha ≥ 20
/// it never reflects more than it receives. Bound: 1 + 5σ of the estimate.
#[test]
fn specular_albedo_at_most_one_for_alpha_from_20() {
    for alpha in [20.0f32, 50.0, 100.0, 1e3, 1e4, 1e6] {
        for th in THETAS {
            let (a, se) = directional_albedo(&spec(alpha), th.to_radians(), N_ALBEDO, 31);
            assert!(
                a.specular.x <= 1.0 + 5.0 * se.x,
                "alpha {alpha} θ {th}: albedo {} ± {}",
                a.specular.x,
                se.x
            );
        }
    }
}

/// The chapter pairs a Phong NDF with the Beckmann G1 fit, which is not its
/// own Smith G1: rough lobes gain energy at grazing. Independent quadrature
/// found the maxima 1.34 (alpha 0), 1.25 (1), 1.08 (5), 1.03 (10), at
/// θV → 90°. If the excess vanished, the model would not be the chapter's.
/// Ranges are ±0.015 around those figures (σ ≈ 1.5e-3 at 4e5 samples).
#[test]
fn rough_lobes_gain_energy_at_grazing_as_the_model_predicts() {
    for (alpha, expect) in [(0.0f32, 1.336), (1.0, 1.247), (5.0, 1.080), (10.0, 1.028)] {
        let (a, se) = directional_albedo(&spec(alpha), 89.9f32.to_radians(), N_ALBEDO, 37);
        assert!(
            (a.specular.x - expect).abs() < 0.015,
            "alpha {alpha}: grazing albedo {} ± {} (expected ≈ {expect})",
            a.specular.x,
            se.x
        );
        let (n0, _) = directional_albedo(&spec(alpha), 0.0, N_ALBEDO, 37);
        assert!(
            n0.specular.x < 1.0,
            "alpha {alpha}: normal-incidence albedo {} should be < 1",
            n0.specular.x
        );
    }
    // Kd = Ks = 0.5: the diffuse lobe has no (1 − F) coupling, so once
    // Schlick's F → 1 at grazing the sum reaches ≈ 1.45: for a sharp lobe
    // (alpha = 1e4) V·m → 0 at grazing, so F ≈ 1, the specular part is
    // ≈ 0.93 and the diffuse part 0.5. Measured 1.427 ± 0.003.
    let mat = Material::cook_torrance(Vec3::splat(0.5), Vec3::splat(0.5), 1e4);
    let (a, se) = directional_albedo(&mat, 89.9f32.to_radians(), N_ALBEDO, 41);
    eprintln!(
        "Kd=Ks=0.5 alpha=1e4 grazing albedo {} ± {}",
        a.total().x,
        se.x
    );
    assert!(
        (a.total().x - 1.45).abs() < 0.04,
        "Kd=Ks=0.5 grazing albedo {} ± {}",
        a.total().x,
        se.x
    );
}

/// Exact Smith G1 of the Beckmann distribution (Walter et al. 2007, eq. 25).
fn g1_beckmann_exact(a: f64) -> f64 {
    2.0 / (1.0 + erf(a) + (-a * a).exp() / (a * std::f64::consts::PI.sqrt()))
}

/// The rational fit (Walter et al. 2007, eq. 27) through the public G1,
/// against the exact Beckmann G1, over a from 1e-3 to 10. Its worst error
/// is ≈ 3e-3 (assert within [1e-3, 4e-3]: an exact G1 or a wrong fit both
/// fail); the cut to 1 at a = 1.6 is a step of < 1e-4.
#[test]
fn g1_fit_error_against_exact_beckmann() {
    let n = Vec3::Z;
    let alpha = 30.0f32;
    let k = (0.5 * alpha as f64 + 1.0).sqrt();
    let mut worst = (0.0f64, 0.0f64);
    for i in 1..=20_000 {
        let a = 1e-3 * (1e4f64).powf(i as f64 / 20_000.0);
        let theta = (k / a).atan();
        let v = Vec3::new(theta.sin() as f32, 0.0, theta.cos() as f32);
        let g = f64::from(PhongNdf::new(alpha).g1(n, v, n));
        let err = (g - g1_beckmann_exact(a)).abs();
        if err > worst.0 {
            worst = (err, a);
        }
    }
    eprintln!(
        "G1 fit: worst abs error {:.3e} at a = {:.3}",
        worst.0, worst.1
    );
    assert!(
        worst.0 > 1e-3 && worst.0 < 4e-3,
        "G1 fit worst error {:.3e} at a = {:.3}",
        worst.0,
        worst.1
    );
    let a = f64::from(G1_FIT_LIMIT) - 1e-6;
    let below = (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a);
    assert!(
        (below - 1.0).abs() < 1e-4,
        "step at a = 1.6 is {}",
        below - 1.0
    );
}
