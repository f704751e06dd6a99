//! The f32 BRDF against an independent f64 oracle at the extremes users drag
//! the sliders to, and a NaN/Inf sweep over everything else.
//!
//! The oracle takes the same f32 inputs and evaluates the chapter's
//! formulas on them in f64 with f64 `exp`/`ln_1p`/`powf`: it shares no code
//! with glint-core, and measures the f32 *evaluation* error. (The
//! conditioning of the inputs themselves, e.g. an f32 unit vector's norm
//! error amplified by 1/(2 N·V) in the half vector at grazing, is a property
//! of the problem; `pdf_brdf`'s documentation states it.) Relative errors are measured where the oracle's
//! value exceeds 1e-6 of the lobe's peak; below that, the absolute error
//! must stay under 1e-6 of the peak (values there are invisible).

use glint_core::brdf::{
    CookTorrance, Material, PhongNdf, eval_scattering, fresnel_schlick, pdf_brdf, sample_brdf,
};
use glint_core::glam::{DVec3, Vec3};
use glint_core::rng::SampleStream;
use std::f64::consts::PI;

/// The Cook–Torrance parameters of a test material.
fn ct(m: &Material) -> CookTorrance {
    *m.model
        .as_cook_torrance()
        .expect("a Cook–Torrance material")
}

const ALPHAS: [f32; 9] = [0.0, 1e-6, 1.0, 10.0, 1e3, 1e5, 1e6, 1e7, 1e8];
const GRAZING_NV: [f32; 3] = [1e-8, 1e-4, 1e-2];

mod oracle {
    use super::*;

    pub fn d(n: DVec3, m: DVec3, alpha: f64) -> f64 {
        let c = m.dot(n);
        if c <= 0.0 {
            return 0.0;
        }
        let s2 = m.cross(n).length_squared().min(1.0);
        let p = if alpha == 0.0 {
            1.0
        } else if s2 < 0.5 {
            (0.5 * alpha * (-s2).ln_1p()).exp()
        } else {
            c.powf(alpha)
        };
        (alpha + 2.0) / (2.0 * PI) * p
    }

    pub fn g1(n: DVec3, v: DVec3, m: DVec3, alpha: f64) -> f64 {
        let c = v.dot(n);
        if c <= 0.0 || v.dot(m) <= 0.0 {
            return 0.0;
        }
        let s = v.cross(n).length_squared().min(1.0).sqrt();
        if s == 0.0 {
            return 1.0;
        }
        let a = (0.5 * alpha + 1.0).sqrt() * c.min(1.0) / s;
        if a >= 1.6 {
            1.0
        } else {
            (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
        }
    }

    pub fn f(l: DVec3, m: DVec3, ks: DVec3) -> DVec3 {
        let d = l.dot(m).abs().min(1.0);
        ks + (DVec3::ONE - ks) * (1.0 - d).powi(5)
    }

    pub fn pd(mat: &Material) -> Option<f64> {
        let kd = ct(mat).kd.as_dvec3().length();
        let s = kd + ct(mat).ks.as_dvec3().length();
        (s > 0.0).then(|| kd / s)
    }

    pub fn eval(n: DVec3, l: DVec3, v: DVec3, mat: &Material, alpha: f64) -> DVec3 {
        let (nl, nv) = (n.dot(l), n.dot(v));
        if nl <= 0.0 || nv <= 0.0 {
            return DVec3::ZERO;
        }
        let diffuse = nl * ct(mat).kd.as_dvec3() / PI;
        let h = l + v;
        if ct(mat).ks == Vec3::ZERO || h.length_squared() <= 1e-12 {
            return diffuse;
        }
        let m = h.normalize();
        let g = g1(n, l, m, alpha) * g1(n, v, m, alpha);
        diffuse + f(l, m, ct(mat).ks.as_dvec3()) * d(n, m, alpha) * g / (4.0 * nv.max(1e-4))
    }

    pub fn pdf(n: DVec3, l: DVec3, v: DVec3, mat: &Material, alpha: f64) -> f64 {
        let Some(pd) = pd(mat) else { return 0.0 };
        if n.dot(l) <= 0.0 || n.dot(v) <= 0.0 {
            return 0.0;
        }
        let h = l + v;
        let spec = if h.length_squared() <= 1e-12 {
            0.0
        } else {
            let m = h.normalize();
            let (mn, vm) = (m.dot(n), v.dot(m));
            if mn <= 0.0 || vm <= 0.0 {
                0.0
            } else {
                d(n, m, alpha) * mn / (4.0 * vm)
            }
        };
        pd * n.dot(l) / PI + (1.0 - pd) * spec
    }

    pub fn sample_sin2(xi: f64, alpha: f64) -> f64 {
        1.0 - xi.powf(2.0 / (alpha + 2.0))
    }
}

/// Worst error of one function, with the input that produced it.
#[derive(Default)]
struct Worst {
    rel: f64,
    at: String,
    count: usize,
}

impl Worst {
    fn add(&mut self, got: f64, want: f64, peak: f64, at: impl FnOnce() -> String) {
        assert!(got.is_finite(), "non-finite result {got} at {}", at());
        self.count += 1;
        let floor = 1e-6 * peak;
        let err = if want.abs() > floor {
            (got - want).abs() / want.abs()
        } else {
            (got - want).abs() / peak.max(1e-30) * 1e-0
        };
        if err > self.rel {
            self.rel = err;
            self.at = at();
        }
    }

    /// Fails unless the worst relative error met is below `bound`.
    fn assert_below(&self, bound: f64, what: &str) {
        assert!(
            self.rel < bound,
            "{what} worst rel error {:.3e} at {} ({} points)",
            self.rel,
            self.at,
            self.count
        );
    }
}

fn dir(sin2: f64, phi: f64) -> DVec3 {
    let s = sin2.sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), (1.0 - sin2).max(0.0).sqrt())
}

/// Microfacet normals from the lobe's peak out to its tail: sin²θ in
/// multiples of 1/(α+2), plus fixed angles and the horizon.
fn sin2_ladder(alpha: f32) -> Vec<f64> {
    let scale = 1.0 / (f64::from(alpha) + 2.0);
    let mut v: Vec<f64> = [0.0, 1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0]
        .iter()
        .map(|k| (k * scale).min(1.0))
        .collect();
    v.extend([1e-12, 1e-6, 0.01, 0.25, 0.5, 0.9, 0.999, 1.0]);
    v
}

fn materials() -> Vec<(&'static str, Vec3, Vec3)> {
    vec![
        ("black", Vec3::ZERO, Vec3::ZERO),
        ("diffuse", Vec3::new(0.8, 0.5, 0.2), Vec3::ZERO),
        ("specular", Vec3::ZERO, Vec3::new(0.9, 0.6, 0.3)),
        ("ks=1", Vec3::splat(0.2), Vec3::ONE),
    ]
}

#[test]
fn distribution_phong_matches_f64_oracle() {
    let n = Vec3::Z;
    let mut worst = Worst::default();
    for &alpha in &ALPHAS {
        let peak = (f64::from(alpha) + 2.0) / (2.0 * PI);
        for s2 in sin2_ladder(alpha) {
            for phi in [0.0, 1.0, 2.5] {
                let m = dir(s2, phi).as_vec3();
                let got = f64::from(PhongNdf::new(alpha).distribution(n, m));
                let want = oracle::d(DVec3::Z, m.as_dvec3(), f64::from(alpha));
                worst.add(got, want, peak, || format!("alpha={alpha} sin2={s2:e}"));
            }
        }
    }
    // Bound: 1e-5. exp(α/2·log1p(−s²)) has an argument of up to ~87 whose
    // f32 rounding (6e-8 relative) becomes 87·6e-8 ≈ 5e-6 in the result;
    // the literal pow(cos, α) is off by 90% at α = 1e8.
    worst.assert_below(1e-5, "D");
    eprintln!(
        "distribution_phong: worst rel error {:.3e} at {}",
        worst.rel, worst.at
    );
}

#[test]
fn geometry_and_fresnel_match_f64_oracle() {
    let n = Vec3::Z;
    let mut wg = Worst::default();
    let mut wf = Worst::default();
    let mut nvs: Vec<f32> = GRAZING_NV.to_vec();
    nvs.extend([0.1, 0.5, 0.9, 0.999, 1.0]);
    for &alpha in &ALPHAS {
        for &nv in &nvs {
            let v = Vec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv);
            for &m in &[
                Vec3::Z,
                Vec3::new(0.1, 0.0, 1.0).normalize(),
                Vec3::new(-0.3, 0.2, 1.0).normalize(),
            ] {
                let got = f64::from(PhongNdf::new(alpha).g1(n, v, m));
                let want = oracle::g1(DVec3::Z, v.as_dvec3(), m.as_dvec3(), f64::from(alpha));
                wg.add(got, want, 1.0, || format!("alpha={alpha} nv={nv:e}"));
                let ks = Vec3::new(0.04, 0.5, 1.0);
                let fg = fresnel_schlick(v, m, ks).as_dvec3();
                let fw = oracle::f(v.as_dvec3(), m.as_dvec3(), ks.as_dvec3());
                for c in 0..3 {
                    wf.add(fg[c], fw[c], 1.0, || format!("nv={nv:e} channel {c}"));
                }
            }
        }
    }
    // Bounds: G1 is a rational function of a = sqrt(α/2+1)·cot θ: a few
    // ULP (1e-6). F is a polynomial in 1 − |L·m| computed from f32
    // directions: 1e-5 (the dot product's rounding at grazing).
    wg.assert_below(1e-6, "G1");
    wf.assert_below(1e-5, "F");
    eprintln!(
        "geometry_phong_g1: {:.3e} at {}; fresnel_schlick: {:.3e} at {}",
        wg.rel, wg.at, wf.rel, wf.at
    );
}

/// eval and pdf at the extremes: every alpha, grazing and normal V, every
/// material class, and L spread from the mirror direction into the tail.
#[test]
fn eval_pdf_and_sampler_match_f64_oracle() {
    let n = Vec3::Z;
    let (mut we, mut wp, mut ws, mut ww) = (
        Worst::default(),
        Worst::default(),
        Worst::default(),
        Worst::default(),
    );
    let mut nvs: Vec<f32> = GRAZING_NV.to_vec();
    nvs.extend([0.3, 0.8, 1.0]);
    for &alpha in &ALPHAS {
        let a64 = f64::from(alpha);
        let peak_d = (a64 + 2.0) / (2.0 * PI);
        for (name, kd, ks) in materials() {
            let mat = Material::cook_torrance(kd, ks, alpha);
            for &nv in &nvs {
                let v = Vec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv);
                // Peaks: eval ≈ D·F/(4 max(nv, ε)), pdf ≈ D/(4 V·m) with V·m ≥ N·V.
                let peak_e = peak_d / (4.0 * f64::from(nv).max(1e-4)) + 1.0;
                let peak_p = peak_d / (4.0 * f64::from(nv)) + 1.0;
                for s2 in sin2_ladder(alpha) {
                    for phi in [0.0, 1.3, 3.0] {
                        // L = reflect(V, m) for m at (s2, phi): covers the lobe.
                        let m = dir(s2 * 0.25, phi);
                        let vd = v.as_dvec3();
                        let l = (2.0 * vd.dot(m) * m - vd).as_vec3();
                        let at = || format!("{name} alpha={alpha} nv={nv:e} sin2={s2:e} phi={phi}");
                        let ge = eval_scattering(n, l, v, &mat).as_dvec3();
                        let oe = oracle::eval(DVec3::Z, l.as_dvec3(), vd, &mat, a64);
                        for c in 0..3 {
                            we.add(ge[c], oe[c], peak_e, at);
                        }
                        let gp = f64::from(pdf_brdf(n, l, v, &mat));
                        let op = oracle::pdf(DVec3::Z, l.as_dvec3(), vd, &mat, a64);
                        wp.add(gp, op, peak_p, at);
                    }
                }
                // The sampler: sin²θm against the f64 form, and the weight
                // against the oracle's eval/pdf at the f32 direction drawn.
                for i in 0..2000u32 {
                    let mut r = SampleStream::new(99, i, 0);
                    let u = [r.next_f32(), r.next_f32(), r.next_f32()];
                    let xi = 1.0 - u[1];
                    let s2 = f64::from(PhongNdf::new(alpha).sample_sin2(xi));
                    ws.add(s2, oracle::sample_sin2(f64::from(xi), a64), 1.0, || {
                        format!("sin2 alpha={alpha} xi={xi:e}")
                    });
                    if let Some(s) = sample_brdf(n, v, &mat, u) {
                        assert!(s.pdf.is_finite() && s.pdf > 0.0 && s.weight.is_finite());
                        let vd = v.as_dvec3();
                        let op = oracle::pdf(DVec3::Z, s.l.as_dvec3(), vd, &mat, a64);
                        let ow = oracle::eval(DVec3::Z, s.l.as_dvec3(), vd, &mat, a64) / op;
                        let gw = s.weight.as_dvec3();
                        for c in 0..3 {
                            ww.add(gw[c], ow[c], ow.max_element().max(1e-3), || {
                                format!("{name} alpha={alpha} nv={nv:e} draw {i}")
                            });
                        }
                    } else if name == "black" {
                        // 0/0 lobe choice: the path ends.
                    }
                }
            }
        }
    }
    eprintln!(
        "eval_scattering {:.3e} at {}\npdf_brdf {:.3e} at {}\nsample sin2 {:.3e} at {}\nsample weight {:.3e} at {}",
        we.rel, we.at, wp.rel, wp.at, ws.rel, ws.at, ww.rel, ww.at
    );
    // Bounds: 2e-5 for eval and pdf (the D bound plus the rounding of the
    // half vector's normalisation and of G1·F), 1e-6 for the sampler's
    // sin²θm (the expm1/log routines only; the literal cos = ξ^{1/(α+2)} is
    // wrong by ~100% at α = 1e8) and 5e-5 for the weight eval/pdf, a quotient
    // of two such values. Measured figures are printed above and quoted in
    // docs/validation.md.
    we.assert_below(2e-5, "eval_scattering");
    wp.assert_below(2e-5, "pdf_brdf");
    ws.assert_below(1e-6, "sample_phong_sin2");
    ww.assert_below(5e-5, "sample weight");
}

/// No NaN or Inf from any function for any direction pair on the sphere
/// (including below the horizon, L = −V, L = V = N) and any alpha,
/// including NaN, negative and huge alphas, which clamp.
#[test]
fn no_nan_or_inf_anywhere() {
    let n = Vec3::Z;
    let mut alphas = ALPHAS.to_vec();
    alphas.extend([f32::NAN, -1.0, 1e30, f32::INFINITY]);
    let mut dirs = vec![
        Vec3::Z,
        -Vec3::Z,
        Vec3::X,
        -Vec3::X,
        Vec3::new(1.0, 0.0, 1e-8).normalize(),
    ];
    for i in 0..400u32 {
        let mut r = SampleStream::new(3, i, 0);
        let z = 2.0 * r.next_f32() - 1.0;
        let phi = std::f32::consts::TAU * r.next_f32();
        let s = (1.0 - z * z).max(0.0).sqrt();
        dirs.push(Vec3::new(s * phi.cos(), s * phi.sin(), z));
    }
    let mut checked = 0u64;
    for &alpha in &alphas {
        for (_, kd, ks) in materials() {
            let mat = Material::cook_torrance(kd, ks, alpha);
            for (i, &v) in dirs.iter().enumerate().step_by(3) {
                for &l in dirs.iter().chain([-v, v].iter()) {
                    let e = eval_scattering(n, l, v, &mat);
                    let p = pdf_brdf(n, l, v, &mat);
                    let d = PhongNdf::new(alpha).distribution(n, l);
                    let g = PhongNdf::new(alpha).g1(n, v, l);
                    assert!(
                        e.is_finite() && e.min_element() >= 0.0,
                        "eval {e} alpha={alpha} v#{i}"
                    );
                    assert!(p.is_finite() && p >= 0.0, "pdf {p} alpha={alpha}");
                    // The chapter's G1 fit overshoots 1 by up to 6e-5 for
                    // a in (1.55, 1.6): faithful, and bounded here.
                    assert!(
                        d.is_finite() && d >= 0.0 && g.is_finite() && (0.0..=1.0001).contains(&g),
                        "D {d} G1 {g}"
                    );
                    checked += 1;
                }
                for k in 0..64u32 {
                    let mut r = SampleStream::new(5, k, i as u32);
                    let mut u = [r.next_f32(), r.next_f32(), r.next_f32()];
                    if k == 0 {
                        u = [0.0, 0.0, 0.0];
                    } else if k == 1 {
                        u = [0.999_999_94, 0.999_999_94, 0.999_999_94];
                    }
                    if let Some(s) = sample_brdf(n, v, &mat, u) {
                        assert!(
                            s.weight.is_finite()
                                && s.pdf.is_finite()
                                && s.pdf > 0.0
                                && s.l.is_finite()
                        );
                    }
                }
            }
        }
    }
    assert!(checked > 100_000);
}
