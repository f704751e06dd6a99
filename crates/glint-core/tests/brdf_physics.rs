//! Physics of the reference BRDF: the sampler's weight is eval/pdf,
//! reciprocity, the energy balance the chapter's model really has, and the
//! G1 fit against the exact Smith G1.

use glint_core::brdf::{
    G1_FIT_LIMIT, Material, PhongNdf, directional_albedo, eval_scattering, pdf_brdf, sample_brdf,
};
use glint_core::glam::{DVec3, Vec3};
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
    // Schlick's F → 1 at grazing the sum exceeds 1: for a sharp lobe
    // (alpha = 1e4) V·m → 0 at grazing, so F ≈ 1, the specular part is
    // ≈ 0.93 and the diffuse part 0.5. Held to 4 standard errors
    // (σ ≈ 2.9e-3) of the independent quadrature (1.42666; measured
    // 1.42694), where this once allowed ±0.04 around a guess of 1.45.
    let mat = Material::cook_torrance(Vec3::splat(0.5), Vec3::splat(0.5), 1e4);
    let (a, se) = directional_albedo(&mat, 89.9f32.to_radians(), N_ALBEDO, 41);
    let q = albedo_by_quadrature(
        DVec3::splat(0.5),
        DVec3::splat(0.5),
        1e4,
        f64::from(89.9f32.to_radians()),
    );
    eprintln!(
        "Kd=Ks=0.5 alpha=1e4 grazing albedo {} ± {} (quadrature {:.5})",
        a.total().x,
        se.x,
        q.x
    );
    assert!(
        (f64::from(a.total().x) - q.x).abs() < 4.0 * f64::from(se.x),
        "Kd=Ks=0.5 grazing albedo {} ± {}, quadrature {:.5}",
        a.total().x,
        se.x,
        q.x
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
    // The cut to 1 at a = 1.6, through the library: just below it the fit
    // (1.000057 there, not yet the cut) is within 1e-4 of 1, so the step is
    // < 1e-4; just above it G1 is exactly 1.
    let at = |a: f64| {
        let theta = (k / a).atan();
        let v = Vec3::new(theta.sin() as f32, 0.0, theta.cos() as f32);
        f64::from(PhongNdf::new(alpha).g1(n, v, n))
    };
    let below = at(f64::from(G1_FIT_LIMIT) * (1.0 - 1e-4));
    assert!(
        below != 1.0 && (below - 1.0).abs() < 1e-4,
        "G1 just below a = 1.6 is {below}"
    );
    assert_eq!(at(f64::from(G1_FIT_LIMIT) * (1.0 + 1e-4)), 1.0);
}

/// Walter et al. 2007, eq. 27 in f64, with `a = sqrt(α/2 + 1) / tan θ`
/// (§5.2): the rational G1 fit, typed from the paper (not glint's code).
fn g1_walter(alpha: f64, nv: f64, vm: f64) -> f64 {
    if nv <= 0.0 || vm <= 0.0 {
        return 0.0;
    }
    let sin = (1.0 - nv * nv).max(0.0).sqrt();
    if sin == 0.0 {
        return 1.0;
    }
    let a = (0.5 * alpha + 1.0).sqrt() * nv / sin;
    if a >= 1.6 {
        1.0
    } else {
        (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
    }
}

/// Directional albedo of the chapter's model by deterministic quadrature
/// (see [`albedo_matches_independent_quadrature`]): Kd plus the specular
/// lobe integrated over m on a 600 × 256 midpoint grid in (u, φ), with
/// `cos θm = u^{1/(α+2)}`, where the integrand is `F·G·|V·m| / (N·V · m·N)`.
fn albedo_by_quadrature(kd: DVec3, ks: DVec3, alpha: f64, theta_v: f64) -> DVec3 {
    let v = DVec3::new(theta_v.sin(), 0.0, theta_v.cos());
    let (nu, nphi) = (600, 256);
    let mut spec = DVec3::ZERO;
    for i in 0..nu {
        let u = (i as f64 + 0.5) / nu as f64;
        let cos_m = u.powf(1.0 / (alpha + 2.0));
        let sin_m = (1.0 - cos_m * cos_m).max(0.0).sqrt();
        for j in 0..nphi {
            let phi = std::f64::consts::TAU * (j as f64 + 0.5) / nphi as f64;
            let m = DVec3::new(sin_m * phi.cos(), sin_m * phi.sin(), cos_m);
            let vm = v.dot(m);
            if vm <= 0.0 {
                continue;
            }
            let l = 2.0 * vm * m - v;
            if l.z <= 0.0 {
                continue;
            }
            let lm = l.dot(m);
            let f = ks + (DVec3::ONE - ks) * (1.0 - lm.abs().min(1.0)).powi(5);
            let g = g1_walter(alpha, l.z, lm) * g1_walter(alpha, v.z, vm);
            spec += f * (g * vm / (v.z.max(1e-4) * cos_m));
        }
    }
    kd + spec / (nu * nphi) as f64
}

/// An independent check of the BRDF's *value*: directional albedo by
/// deterministic quadrature, from Walter et al. 2007's definitions typed
/// here in f64, against glint's Monte Carlo albedo (its own sampler and
/// eval) for coloured Kd, Ks < 1 (Schlick's F exercised), rough to sharp
/// lobes and four view angles.
///
/// The quadrature: the diffuse lobe integrates to Kd exactly; the specular
/// one is written over the half vector m, `∫ f_s cos dL = ∫ f_s cos ·
/// 4|V·m| dm` (eq. 14), and m is mapped from a midpoint grid on (u, φ) by
/// the inverse CDF of `D(m)(m·N)`, `cos θm = u^{1/(α+2)}` (eq. 35), which
/// leaves the smooth `F·G·|V·m| / (N·V · m·N)` (D cancels) with L below the
/// surface counting 0, on 600 × 256 midpoints. The Monte Carlo standard
/// error is 1e-5…2e-3; the bound is 4 of them plus 1e-4 (for the
/// sharp lobes, whose standard error falls to 0 at normal incidence).
/// Measured: |t| ≤ 1.9 where the standard error exceeds 1e-4 (the 48
/// values share one seed, so they move together), within 1e-4 elsewhere;
/// 20M samples of `glint brdf` agree with the quadrature to 1.2σ (1.8e-4).
/// A Schlick exponent of 4 fails it at t = 9.9.
#[test]
fn albedo_matches_independent_quadrature() {
    let kd = DVec3::new(0.3, 0.2, 0.1);
    let ks = DVec3::new(0.9, 0.6, 0.3);
    let mut worst = 0.0f64;
    for alpha in [1.0f32, 10.0, 100.0, 1e4] {
        let mat = Material::cook_torrance(kd.as_vec3(), ks.as_vec3(), alpha);
        for theta_deg in [0.0f32, 30.0, 60.0, 85.0] {
            let theta = theta_deg.to_radians();
            let want = albedo_by_quadrature(kd, ks, f64::from(alpha), f64::from(theta));
            let (got, se) = directional_albedo(&mat, theta, N_ALBEDO, 53);
            for k in 0..3 {
                let (g, w, s) = (f64::from(got.total()[k]), want[k], f64::from(se[k]));
                // Where the standard error is below the quadrature's 1e-4
                // (sharp lobes), the absolute term decides.
                let t = (g - w) / s.max(1e-12);
                if s > 1e-4 {
                    worst = worst.max(t.abs());
                }
                assert!(
                    (g - w).abs() < 4.0 * s + 1e-4,
                    "alpha {alpha} θv {theta_deg}° channel {k}: Monte Carlo {g:.5} ± {s:.5}, quadrature {w:.5} (t = {t:.1})"
                );
            }
        }
    }
    eprintln!("albedo vs quadrature: worst |t| = {worst:.2} where the standard error exceeds 1e-4");
}
