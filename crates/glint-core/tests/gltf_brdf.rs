//! glTF 2.0's BRDF ([`GltfPbr`]) against what it must be: its GGX pieces
//! against an f64 oracle written from the spec's Appendix B down to the α
//! floor and at grazing, its directional albedo by the sampler against a
//! quadrature of its eval, reciprocity, a white furnace, and no NaN over
//! the extreme sweep; and its clear-coat and sheen layers: the Charlie
//! sheen against its f64 oracle, its albedo table against the sampler,
//! the coat's Fresnel weight over black, and energy over white.

use glint_core::brdf::{
    GGX_ALPHA_MIN, GgxNdf, GltfPbr, Material, Model, directional_albedo, eval_scattering, pdf_brdf,
    sample_brdf,
};
use glint_core::glam::{DVec3, Vec3};
use glint_core::rng::SampleStream;
use std::f64::consts::PI;

fn material(g: GltfPbr) -> Material {
    Material {
        model: Model::GltfPbr(g),
        emission: Vec3::ZERO,
    }
}

/// glTF's BRDF with these factors and the defaults for the rest (ior 1.5,
/// specular 1, white specular colour).
fn gltf(base: Vec3, metallic: f32, roughness: f32) -> GltfPbr {
    GltfPbr {
        base_color: base,
        metallic,
        roughness,
        ..GltfPbr::default()
    }
}

fn metal(base: Vec3, roughness: f32) -> GltfPbr {
    gltf(base, 1.0, roughness)
}

fn dielectric(base: Vec3, roughness: f32) -> GltfPbr {
    gltf(base, 0.0, roughness)
}

/// glTF 2.0 Appendix B.3.2 in f64, literally: `D = α²/(π((N·H)²(α²−1)+1)²)`
/// (computed with `sin²` to keep it exact at the pole) and the
/// height-correlated `V`.
mod oracle {
    use super::*;

    pub fn d(n: DVec3, m: DVec3, alpha: f64) -> f64 {
        let c = m.dot(n);
        if c <= 0.0 {
            return 0.0;
        }
        let s2 = m.cross(n).length_squared();
        let a2 = alpha * alpha;
        let t = a2 * c * c + s2;
        a2 / (PI * t * t)
    }

    pub fn v(nl: f64, nv: f64, alpha: f64) -> f64 {
        let a2 = alpha * alpha;
        let gl = nv * (nl * nl * (1.0 - a2) + a2).sqrt();
        let gv = nl * (nv * nv * (1.0 - a2) + a2).sqrt();
        0.5 / (gl + gv)
    }

    pub fn g1(nv: f64, alpha: f64) -> f64 {
        let a2 = alpha * alpha;
        2.0 * nv / (nv + (a2 + (1.0 - a2) * nv * nv).sqrt())
    }
}

fn rel(got: f32, want: f64) -> f64 {
    let got = f64::from(got);
    if want == 0.0 {
        got.abs()
    } else {
        (got - want).abs() / want.abs()
    }
}

/// D, V and G1 in f32 against the f64 oracle from α's floor (1e-4) to 1,
/// microfacet normals from the pole out to 60° and N·V, N·L from 1e-6
/// (grazing) to 1. Bounds from the measured worst: D within 2e-6 (its
/// denominator's `α²cos² + sin²` is two rounded products and a sum,
/// squared), V and G1 within 1e-6 (square roots of sums of products). The
/// literal `(N·H)²(α²−1)+1` of D, in f32, is 0 at the pole for α below
/// 2.4e-4 (D infinite) and fails here.
#[test]
fn ggx_matches_the_f64_oracle_at_the_extremes() {
    let (mut wd, mut wv, mut wg) = (0.0f64, 0.0f64, 0.0f64);
    for alpha in [GGX_ALPHA_MIN, 2e-4, 1e-3, 0.01, 0.1, 0.5, 1.0] {
        let ndf = GgxNdf::new(alpha);
        let a = f64::from(ndf.alpha);
        for k in 0..200 {
            // sin θm from 0 through multiples of α to sin 60°.
            let s = (f64::from(k) / 200.0).powi(3) * 0.866;
            let m = DVec3::new(s, 0.0, (1.0 - s * s).sqrt());
            let mf = m.as_vec3();
            let got = ndf.distribution(Vec3::Z, mf);
            let want = oracle::d(DVec3::Z, mf.as_dvec3(), a);
            wd = wd.max(rel(got, want));
        }
        for nl in [1e-6f32, 1e-4, 0.01, 0.3, 0.7, 1.0] {
            for nv in [1e-6f32, 1e-4, 0.01, 0.3, 0.7, 1.0] {
                let got = ndf.visibility(nl, nv);
                wv = wv.max(rel(got, oracle::v(f64::from(nl), f64::from(nv), a)));
            }
            wg = wg.max(rel(ndf.g1(nl), oracle::g1(f64::from(nl), a)));
        }
    }
    eprintln!("GGX worst rel error: D {wd:.2e}, V {wv:.2e}, G1 {wg:.2e}");
    assert!(wd < 2e-6, "D worst rel error {wd:e}");
    assert!(wv < 1e-6, "V worst rel error {wv:e}");
    assert!(wg < 1e-6, "G1 worst rel error {wg:e}");
}

/// `∫ f·cos dL` over the hemisphere by a midpoint rule in (cos θ, φ) in f64
/// sums of the f32 eval, on a grid fine for lobes of roughness ≥ 0.3.
fn albedo_by_quadrature(mat: &Material, theta_v: f64) -> DVec3 {
    let v = DVec3::new(theta_v.sin(), 0.0, theta_v.cos()).as_vec3();
    let (nt, np) = (600, 600);
    let mut sum = DVec3::ZERO;
    for i in 0..nt {
        let mu = (f64::from(i) + 0.5) / f64::from(nt);
        let s = (1.0 - mu * mu).sqrt();
        for j in 0..np {
            let phi = (f64::from(j) + 0.5) / f64::from(np) * 2.0 * PI;
            let l = DVec3::new(s * phi.cos(), s * phi.sin(), mu).as_vec3();
            sum += eval_scattering(Vec3::Z, l, v, mat).as_dvec3();
        }
    }
    // dω = dμ dφ; eval holds the cosine already.
    sum * (2.0 * PI / (f64::from(nt) * f64::from(np)))
}

/// The directional albedo the renderer's estimator sees (sample weights
/// eval/pdf, 400 000 draws) equals the quadrature of eval, within 4
/// standard errors plus the grid's error (1e-3), for a coloured metal, a
/// coloured dielectric and a half metal with a tinted specular, at
/// roughness 0.3, 0.6 and 1, the dielectric under a clear coat, under a
/// coloured sheen, and the metal under both, at three view angles. A weight that is not
/// eval/pdf, a pdf that does not integrate its sampler's density, or a
/// Fresnel term mixed differently in sample and eval, fails.
#[test]
fn sampled_albedo_matches_the_quadrature_of_eval() {
    let mats = [
        metal(Vec3::new(0.95, 0.64, 0.54), 0.3),
        dielectric(Vec3::new(0.8, 0.3, 0.1), 0.6),
        GltfPbr {
            base_color: Vec3::new(0.5, 0.6, 0.7),
            metallic: 0.5,
            roughness: 1.0,
            ior: 1.8,
            specular: 0.7,
            specular_color: Vec3::new(1.0, 2.0, 0.5),
            ..GltfPbr::default()
        },
        GltfPbr {
            clearcoat: 1.0,
            clearcoat_roughness: 0.3,
            ..dielectric(Vec3::new(0.8, 0.3, 0.1), 0.6)
        },
        GltfPbr {
            sheen_color: Vec3::new(0.9, 0.5, 0.2),
            sheen_roughness: 0.5,
            ..dielectric(Vec3::new(0.2, 0.3, 0.8), 0.6)
        },
        GltfPbr {
            clearcoat: 0.6,
            clearcoat_roughness: 0.4,
            sheen_color: Vec3::splat(0.6),
            sheen_roughness: 0.8,
            ..metal(Vec3::new(0.95, 0.64, 0.54), 0.3)
        },
    ];
    for g in mats {
        let mat = material(g);
        for theta in [0.0f64, 50.0, 80.0] {
            let t = theta.to_radians();
            let (mc, se) = directional_albedo(&mat, t as f32, 400_000, 11);
            let q = albedo_by_quadrature(&mat, t);
            let mc = mc.total().as_dvec3();
            for c in 0..3 {
                let bound = 4.0 * f64::from(se[c]) + 1e-3;
                assert!(
                    (mc[c] - q[c]).abs() < bound,
                    "{g:?} θ={theta}: sampled {mc} against quadrature {q} (bound {bound:.1e})"
                );
            }
        }
    }
}

/// `f(L, V) = f(V, L)`: eval/(N·L) against eval with the directions
/// swapped/(N·V), over random pairs, all roughness and both specular
/// models of the mix, and a dielectric under a sheen (relative 1e-5: f32
/// rounding of the half vector and the two square roots of V). A diffuse
/// weight taken at N·V instead of V·H (Schlick's F at the view only), or
/// the sheen's albedo scaling at N·V alone (the extension's cheaper form),
/// breaks it. The clear coat is not reciprocal by its definition (its
/// Fresnel weight is at N·V) and is left out.
#[test]
fn gltf_brdf_is_reciprocal() {
    let mut checked = 0;
    for roughness in [0.05f32, 0.3, 0.7, 1.0] {
        for g in [
            metal(Vec3::new(0.9, 0.6, 0.3), roughness),
            dielectric(Vec3::new(0.2, 0.5, 0.8), roughness),
            GltfPbr {
                sheen_color: Vec3::new(0.8, 0.4, 0.2),
                sheen_roughness: roughness,
                ..dielectric(Vec3::new(0.2, 0.5, 0.8), 0.5)
            },
        ] {
            let mat = material(g);
            for i in 0..4000 {
                let mut r = SampleStream::new(31, i, 0);
                let mut up = || {
                    let z = r.next_f32().max(1e-3);
                    let phi = 2.0 * std::f32::consts::PI * r.next_f32();
                    let s = (1.0 - z * z).sqrt();
                    Vec3::new(s * phi.cos(), s * phi.sin(), z)
                };
                let (l, v) = (up(), up());
                let a = eval_scattering(Vec3::Z, l, v, &mat) / l.z;
                let b = eval_scattering(Vec3::Z, v, l, &mat) / v.z;
                let err = ((a - b).abs() / a.max(b).max(Vec3::splat(1e-30))).max_element();
                assert!(err < 1e-5, "{g:?} l={l} v={v}: {a} ≠ {b}");
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 48_000);
}

/// A white metal (base colour 1, so F = 1) in a white furnace: its albedo
/// is the single-scattering energy of GGX, 1 for a mirror and below it as
/// microfacets shadow each other. At roughness 1 (α = 1) D is `1/π` and
/// V is `1/(2(N·V + N·L))`, so at normal incidence the albedo has the
/// closed form `∫₀¹ μ/(1 + μ) dμ = 1 − ln 2 = 0.3069`: held to 4σ
/// (400 000 draws, measured 0.3056 ± 0.0006; a V missing its 1/2 gives
/// twice the value, a D missing its 1/π π times). Elsewhere: ≤ 1 + 4σ,
/// within 2e-3 of 1 at roughness
/// 0, and falling with roughness (measured in docs/speed-vs-accuracy.md,
/// "GGX's missing energy").
#[test]
fn a_white_metal_in_a_furnace_loses_what_single_scattering_ggx_loses() {
    let mut last = f32::INFINITY;
    let mut table = Vec::new();
    for roughness in [0.0f32, 0.25, 0.5, 0.75, 1.0] {
        let mat = material(metal(Vec3::ONE, roughness));
        let (a, se) = directional_albedo(&mat, 0.0, 400_000, 5);
        let e = a.total().x;
        table.push(format!("{roughness}: {e:.4} ± {:.4}", se.x));
        assert!(
            e <= 1.0 + 4.0 * se.x,
            "roughness {roughness}: albedo {e} > 1"
        );
        assert!(
            e < last + 4.0 * se.x,
            "roughness {roughness}: albedo {e} rose from {last}"
        );
        last = e;
        if roughness == 0.0 {
            assert!((e - 1.0).abs() < 2e-3, "a mirror's albedo {e}");
        }
        if roughness == 1.0 {
            let want = 1.0 - std::f32::consts::LN_2;
            assert!(
                (e - want).abs() < 4.0 * se.x,
                "roughness 1: albedo {e} ≠ 1 − ln 2 = {want} (σ {})",
                se.x
            );
        }
    }
    eprintln!("white metal, normal incidence: {}", table.join(", "));
}

/// No NaN or infinity from eval, pdf or a sample over the extremes: every
/// roughness from 0 to 1 (and NaN, negative, above 1), ior 0, 1 and 10,
/// specular colours up to 100, view and light from N·V = 1e-8 to 1 and
/// below the surface, and the uniforms' ends 0 and 1 − 2⁻²⁴; each bare and
/// under a clear coat and a white sheen of the same roughness.
#[test]
fn gltf_brdf_is_finite_at_the_extremes() {
    let one_minus = 1.0 - f32::EPSILON / 2.0;
    let mut n = 0;
    for (roughness, layered) in [0.0f32, 1e-8, 0.01, 0.5, 1.0, -1.0, 7.0, f32::NAN]
        .into_iter()
        .flat_map(|r| [(r, false), (r, true)])
    {
        for ior in [0.0f32, 1.0, 1.5, 10.0] {
            for (metallic, colour) in [
                (0.0, Vec3::ONE),
                (1.0, Vec3::ONE),
                (0.3, Vec3::splat(100.0)),
            ] {
                let mat = material(GltfPbr {
                    base_color: Vec3::new(1.0, 0.5, 0.0),
                    metallic,
                    roughness,
                    ior,
                    specular: 1.0,
                    specular_color: colour,
                    clearcoat: if layered { 1.0 } else { 0.0 },
                    clearcoat_roughness: roughness,
                    sheen_color: if layered { Vec3::ONE } else { Vec3::ZERO },
                    sheen_roughness: roughness,
                    ..GltfPbr::default()
                });
                for nv in [1e-8f32, 1e-4, 0.5, 1.0, -0.5] {
                    let v = Vec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv);
                    for nl in [1e-8f32, 1e-3, 0.5, 1.0, -0.2] {
                        for phi in [0.0f32, 3.1] {
                            let s = (1.0 - nl * nl).max(0.0).sqrt();
                            let l = Vec3::new(s * phi.cos(), s * phi.sin(), nl);
                            let e = eval_scattering(Vec3::Z, l, v, &mat);
                            let p = pdf_brdf(Vec3::Z, l, v, &mat);
                            assert!(
                                e.is_finite() && e.min_element() >= 0.0,
                                "eval {e} {mat:?} {l} {v}"
                            );
                            assert!(p.is_finite() && p >= 0.0, "pdf {p} {mat:?} {l} {v}");
                        }
                    }
                    for u in [
                        [0.0, 0.0, 0.0],
                        [one_minus; 3],
                        [0.5, 0.0, one_minus],
                        [one_minus, one_minus, 0.0],
                    ] {
                        if let Some(s) = sample_brdf(Vec3::Z, v, &mat, u) {
                            assert!(
                                s.weight.is_finite() && s.pdf.is_finite() && s.pdf > 0.0,
                                "{s:?} {mat:?}"
                            );
                            assert!(
                                s.l.is_finite() && (s.l.length() - 1.0).abs() < 1e-5,
                                "{s:?}"
                            );
                        }
                        n += 1;
                    }
                }
            }
        }
    }
    assert_eq!(n, 2 * 8 * 4 * 3 * 5 * 4);
}

/// The energy compensation (`--ggx-compensation`, Turquin 2019) on its
/// table of GGX's albedo. First the table itself: `ggx_albedo(N·V,
/// roughness)` between its nodes against the white metal's albedo by the
/// sampler (200 000 draws), within 4σ + 2e-3 (bilinear interpolation on
/// the 33 × 33 grid; a table read with its axes swapped is off by up to
/// 0.3). Then the compensated white metal in the furnace: it reflects what
/// it receives, 1 within 1% at every roughness and at normal and 60°
/// incidence (the table's interpolation and the Turquin factor's
/// approximation of the multiple-scattering lobe; measured worst in
/// docs/speed-vs-accuracy.md). A compensation that divides by E twice, or
/// not at all, fails.
#[test]
fn energy_compensation_returns_what_a_white_metal_loses() {
    use glint_core::brdf::BsdfContext;
    use glint_core::brdf::ggx::ggx_albedo;
    let on = BsdfContext {
        ggx_compensation: true,
        ..BsdfContext::default()
    };
    let mut table = Vec::new();
    for theta in [0.0f32, 60.0] {
        let mu = theta.to_radians().cos();
        for roughness in [0.3f32, 0.55, 0.8, 1.0] {
            let g = metal(Vec3::ONE, roughness);
            let (e, se) = directional_albedo(&material(g), theta.to_radians(), 200_000, 9);
            let looked_up = ggx_albedo(mu, roughness);
            assert!(
                (e.total().x - looked_up).abs() < 4.0 * se.x + 2e-3,
                "E(μ={mu}, r={roughness}): sampled {} against the table's {looked_up}",
                e.total().x
            );
            let (c, se) = directional_albedo(
                &material(g.in_context(&on)),
                theta.to_radians(),
                200_000,
                10,
            );
            let c = c.total().x;
            table.push(format!(
                "θ={theta} r={roughness}: {:.4} → {c:.4}",
                e.total().x
            ));
            assert!(
                (c - 1.0).abs() < 0.01 + 4.0 * se.x,
                "compensated white metal at θ={theta}, roughness {roughness}: albedo {c}"
            );
        }
    }
    eprintln!(
        "white metal, without → with compensation: {}",
        table.join(", ")
    );
}

/// KHR_materials_sheen's implementation notes in f64, literally: the
/// Charlie `D = (2 + 1/α)·sin^(1/α)θ / (2π)` and the fitted `Λ` with its
/// `mix` of the r = 0 and r = 1 coefficients.
mod sheen_oracle {
    /// D of a microfacet normal at `sin2 = sin²θm` (taken from the f32
    /// normal's own components, as `|m × N|²`: `1 − cos²` of an f32 unit
    /// vector is off by its norm's rounding, 6e-8, which near the pole is
    /// most of sin²).
    pub fn d(sin2: f64, alpha: f64) -> f64 {
        let inv = 1.0 / alpha;
        (2.0 + inv) * sin2.powf(inv * 0.5) / (2.0 * std::f64::consts::PI)
    }

    fn l(x: f64, alpha: f64) -> f64 {
        let t = (1.0 - alpha) * (1.0 - alpha);
        let mix = |r1: f64, r0: f64| r1 * (1.0 - t) + r0 * t;
        let a = mix(21.5473, 25.3245);
        let b = mix(3.82987, 3.32435);
        let c = mix(0.19823, 0.16801);
        let d = mix(-1.97760, -1.27393);
        let e = mix(-4.32054, -4.85967);
        a / (1.0 + b * x.powf(c)) + d * x + e
    }

    pub fn lambda(cos: f64, alpha: f64) -> f64 {
        if cos < 0.5 {
            l(cos, alpha).exp()
        } else {
            (2.0 * l(0.5, alpha) - l(1.0 - cos, alpha)).exp()
        }
    }
}

/// The Charlie sheen's D and Λ in f32 against the f64 oracle, from the
/// roughness floor (α = 1/1024) to 1, microfacet normals from 1e-3 rad off
/// the pole to the horizon and cosines from 1e-6 to 1. Bounds from the
/// measured worst (3.0e-5 and 2.1e-6): D within 1e-4 (its power
/// `sin^(1/α)` is `exp` of up to 512 times a logarithm, whose f32 rounding
/// the exponent scales), Λ within 1e-5 (`e^l` with |l| up to ~20: l's own
/// rounding times 20). A Λ with r0 and r1 swapped in the mix, or D with
/// `sin^(1/(2α))`, fails by far.
#[test]
fn sheen_matches_the_f64_oracle_at_the_extremes() {
    use glint_core::brdf::{CharlieSheen, SHEEN_ROUGHNESS_MIN};
    let (mut wd, mut wl) = (0.0f64, 0.0f64);
    for r in [SHEEN_ROUGHNESS_MIN, 0.1, 0.3, 0.5, 0.8, 1.0] {
        let sheen = CharlieSheen::from_roughness(r);
        let a = f64::from(sheen.alpha);
        for k in 0..400 {
            // θm from 1e-3 rad to the horizon, denser near it, where D peaks.
            let t = f64::from(k) / 399.0;
            let theta = 1e-3 + (std::f64::consts::FRAC_PI_2 - 1e-3) * (1.0 - (1.0 - t).powi(3));
            let m = DVec3::new(theta.sin(), 0.0, theta.cos()).as_vec3();
            let got = sheen.distribution(Vec3::Z, m);
            let sin2 = m.as_dvec3().cross(DVec3::Z).length_squared();
            let want = sheen_oracle::d(sin2, a);
            // Only where D is not negligible next to its peak.
            if want > 1e-6 * sheen_oracle::d(1.0, a) {
                wd = wd.max(rel(got, want));
            }
        }
        for cos in [1e-6f32, 1e-4, 0.01, 0.2, 0.49, 0.5, 0.51, 0.8, 0.999, 1.0] {
            wl = wl.max(rel(
                sheen.lambda(cos),
                sheen_oracle::lambda(f64::from(cos), a),
            ));
        }
    }
    eprintln!("Charlie sheen worst rel error: D {wd:.2e}, Λ {wl:.2e}");
    assert!(wd < 1e-4, "D worst rel error {wd:e}");
    assert!(wl < 1e-5, "Λ worst rel error {wl:e}");
}

/// The sheen's albedo table (`scripts/sheen-albedo-table.py`, by f64
/// quadrature) against the sampler: a white sheen over a black base, whose
/// albedo is the sheen lobe's alone, at four roughnesses between the
/// table's nodes and three views, 200 000 draws, within 4σ + 2e-3 (the
/// bilinear interpolation). A table read with its axes swapped, or a lobe
/// whose eval and table disagree on α = roughness², fails.
#[test]
fn sheen_albedo_table_matches_the_sampler() {
    use glint_core::brdf::sheen::sheen_albedo;
    let mut table = Vec::new();
    for theta in [0.0f32, 45.0, 75.0] {
        let mu = theta.to_radians().cos();
        for r in [0.3f32, 0.55, 0.8, 1.0] {
            let g = GltfPbr {
                base_color: Vec3::ZERO,
                metallic: 0.0,
                specular: 0.0,
                sheen_color: Vec3::ONE,
                sheen_roughness: r,
                ..GltfPbr::default()
            };
            let (e, se) = directional_albedo(&material(g), theta.to_radians(), 200_000, 12);
            let e = e.total().x;
            let looked_up = sheen_albedo(mu, r);
            table.push(format!("θ={theta} r={r}: {e:.4} (table {looked_up:.4})"));
            assert!(
                (e - looked_up).abs() < 4.0 * se.x + 2e-3,
                "E(μ={mu}, r={r}): sampled {e} ± {} against the table's {looked_up}",
                se.x
            );
        }
    }
    eprintln!("white sheen over black: {}", table.join(", "));
}

/// KHR_materials_clearcoat's layering over a black base reflects the
/// coat's Fresnel weight times its GGX albedo, `clearcoat·(0.04 + 0.96·(1
/// − N·V)⁵)·E(N·V, clearcoat_roughness)` (E the GGX table), at normal,
/// 60° and 80° incidence and two coat strengths, within 4σ + 1%·value
/// (the table's interpolation). A coat weighed by Fresnel at V·H instead,
/// or drawn with the base's roughness, fails.
#[test]
fn a_clear_coat_over_black_reflects_its_fresnel_weight() {
    use glint_core::brdf::ggx::ggx_albedo;
    for (clearcoat, coat_roughness) in [(1.0f32, 0.3f32), (0.5, 0.6)] {
        for theta in [0.0f32, 60.0, 80.0] {
            let mu = theta.to_radians().cos();
            let g = GltfPbr {
                base_color: Vec3::ZERO,
                metallic: 0.0,
                specular: 0.0,
                roughness: 1.0,
                clearcoat,
                clearcoat_roughness: coat_roughness,
                ..GltfPbr::default()
            };
            let (e, se) = directional_albedo(&material(g), theta.to_radians(), 200_000, 13);
            let e = e.total().x;
            let w = clearcoat * (0.04 + 0.96 * (1.0 - mu).powi(5));
            let want = w * ggx_albedo(mu, coat_roughness);
            assert!(
                (e - want).abs() < 4.0 * se.x + 0.01 * want,
                "coat {clearcoat} (roughness {coat_roughness}) at θ={theta}: albedo {e} ≠ {want}"
            );
        }
    }
}

/// A black base under a coat with its own normal `Nc` (a
/// clearcoatNormalTexture's) is that coat seen about `Nc`: wherever L and
/// V are above both normals, eval, pdf and the sampled direction are bit
/// for bit those of the same coat without its own normal evaluated with
/// `Nc` as the shading normal; nothing is reflected below either normal
/// (the coat's sampler may still draw L below `Nc`, with weight 0, and
/// the pdf counts it) or drawn below the shading normal. Over 20 000 random direction pairs, two coat
/// roughnesses and coat normals tilted 15° and 75°. The coat's D, its V,
/// its Fresnel weight, its pdf or its sampling frame taken about the
/// shading normal instead, fails.
#[test]
fn a_coat_with_its_own_normal_is_that_coat_seen_about_it() {
    use glint_core::brdf::{eval_pdf, sample_brdf};
    use glint_core::sampling::sample_uniform_sphere;
    let n = Vec3::Z;
    let mut above = 0;
    for (k, (clearcoat_roughness, tilt)) in [(0.1f32, 15.0f32), (0.5, 75.0)].into_iter().enumerate()
    {
        let (st, ct) = tilt.to_radians().sin_cos();
        let nc = Vec3::new(st * 0.6, st * 0.8, ct);
        let plain = GltfPbr {
            base_color: Vec3::ZERO,
            metallic: 0.0,
            specular: 0.0,
            clearcoat: 0.8,
            clearcoat_roughness,
            ..GltfPbr::default()
        };
        let tilted = material(GltfPbr {
            coat_normal: nc,
            ..plain
        });
        let plain = material(plain);
        for i in 0..10_000u32 {
            let mut r = SampleStream::new(70 + k as u32, i, 0);
            let mut u = || r.next_f32();
            let (l, v) = (
                sample_uniform_sphere(u(), u()),
                sample_uniform_sphere(u(), u()),
            );
            let uv = [u(), u(), u()];
            let bits = |(f, p): (Vec3, f32)| (f.to_array().map(f32::to_bits), p.to_bits());
            let got = eval_pdf(n, l, v, &tilted);
            let up = |d: Vec3| d.dot(n) > 0.0 && d.dot(nc) > 0.0;
            if up(l) && up(v) {
                above += 1;
                assert_eq!(bits(got), bits(eval_pdf(nc, l, v, &plain)), "L={l} V={v}");
            } else {
                assert_eq!(got.0, Vec3::ZERO, "below a normal: L={l} V={v}");
            }
            if v.dot(n) > 0.0 {
                let s = sample_brdf(n, v, &tilted, uv);
                if let Some(s) = s.filter(|s| s.l.dot(nc) <= 0.0) {
                    assert_eq!(s.weight, Vec3::ZERO, "drawn below the coat at V={v}");
                }
                let want = sample_brdf(nc, v, &plain, uv).filter(|s| s.l.dot(n) > 0.0);
                assert_eq!(
                    s.filter(|s| s.l.dot(nc) > 0.0)
                        .map(|s| (s.l, s.pdf, s.weight)),
                    want.map(|s| (s.l, s.pdf, s.weight)),
                    "sample at V={v}"
                );
            }
        }
    }
    // A direction is above two normals τ apart with probability
    // (180° − τ)/360°, so both are in ((180 − τ)/360)² of the pairs:
    // 0.21 under the 15° coat and 0.085 under the 75° one, ~2950 of
    // 20 000 (2904 drawn).
    assert!(above > 2_500, "only {above} pairs above both normals");
}

/// The coat's albedo over black is taken at its own normal's `Nc·V`:
/// `clearcoat·(0.04 + 0.96·(1 − Nc·V)⁵)·E(Nc·V)` for a coat normal tilted
/// from the shading normal, at views where the coat's lobe (roughness 0.2)
/// lies well above the surface (V at 80° under a coat tilted 50° towards
/// it, at 0° under 30°, at 85° under 10°: Nc·V = 0.87, 0.87 and 0.26, where
/// N·V = 0.17, 1 and 0.09 give Fresnel weights up to 16× apart), within
/// 4σ plus 1% of the value, the bound of the untilted test. A weight
/// taken at N·V fails.
#[test]
fn a_tilted_coat_over_black_reflects_its_fresnel_weight_at_its_own_normal() {
    use glint_core::brdf::ggx::ggx_albedo;
    for (theta, tilt) in [(80.0f32, 50.0f32), (0.0, 30.0), (85.0, 10.0)] {
        let (st, ct) = tilt.to_radians().sin_cos();
        let nc = Vec3::new(st, 0.0, ct);
        let g = GltfPbr {
            base_color: Vec3::ZERO,
            metallic: 0.0,
            specular: 0.0,
            clearcoat: 1.0,
            clearcoat_roughness: 0.2,
            coat_normal: nc,
            ..GltfPbr::default()
        };
        let (e, se) = directional_albedo(&material(g), theta.to_radians(), 200_000, 17);
        let e = e.total().x;
        let mu = (theta - tilt).to_radians().cos();
        let want = (0.04 + 0.96 * (1.0 - mu).powi(5)) * ggx_albedo(mu, 0.2);
        assert!(
            (e - want).abs() < 4.0 * se.x + 0.01 * want,
            "coat tilted {tilt}° seen at θ={theta}: albedo {e} ± {} ≠ {want}",
            se.x
        );
    }
}

/// Over a white Lambertian base (base colour 1, no specular) the layers
/// compose as their extensions say. A white sheen's albedo is its lobe's,
/// `E(N·V)`, plus the base's under the albedo scaling, `2∫ min(1 − E(N·V),
/// 1 − E(N·L))·(N·L) dN·L` (the Lambertian's albedo 1 weighed by the
/// scaling; E from the sheen's table, the integral a midpoint rule in this
/// test); a full clear coat over that mixes it with the coat's GGX albedo
/// by its Fresnel weight, `(1 − wc)·A + wc·E_ggx`. Sampled (200 000 draws)
/// against that, within 4σ + 3e-3 (the tables' bilinear interpolation),
/// at sheen roughness 0.5 and 1, at normal, 60° and 80° incidence; and
/// none reflects more than it receives (≤ 1 + 4σ). The min form takes
/// more than the sheen adds where L is grazing (measured 0.88 at normal
/// incidence for roughness 0.5). A sheen added without scaling the base,
/// or scaled at N·V alone, fails.
#[test]
fn layers_over_white_compose_as_their_extensions_say() {
    use glint_core::brdf::ggx::ggx_albedo;
    use glint_core::brdf::sheen::sheen_albedo;
    let mut table = Vec::new();
    for (sheen_roughness, clearcoat) in [(0.5f32, 0.0f32), (1.0, 0.0), (0.5, 1.0)] {
        for theta in [0.0f32, 60.0, 80.0] {
            let mu = theta.to_radians().cos();
            let g = GltfPbr {
                base_color: Vec3::ONE,
                metallic: 0.0,
                specular: 0.0,
                sheen_color: Vec3::ONE,
                sheen_roughness,
                clearcoat,
                clearcoat_roughness: 0.2,
                ..GltfPbr::default()
            };
            let ev = f64::from(sheen_albedo(mu, sheen_roughness));
            let steps = 4000;
            let scaled_base: f64 = (0..steps)
                .map(|i| {
                    let mu_l = (f64::from(i) + 0.5) / f64::from(steps);
                    let el = f64::from(sheen_albedo(mu_l as f32, sheen_roughness));
                    (1.0 - ev).min(1.0 - el).clamp(0.0, 1.0) * mu_l
                })
                .sum::<f64>()
                * 2.0
                / f64::from(steps);
            let sheen_layer = ev + scaled_base;
            let wc = f64::from(clearcoat) * (0.04 + 0.96 * (1.0 - f64::from(mu)).powi(5));
            let want = (1.0 - wc) * sheen_layer + wc * f64::from(ggx_albedo(mu, 0.2));
            let (e, se) = directional_albedo(&material(g), theta.to_radians(), 200_000, 14);
            let e = f64::from(e.total().x);
            let se = f64::from(se.x);
            table.push(format!(
                "sheen r={sheen_roughness} coat {clearcoat} θ={theta}: {e:.4} ± {se:.4} (want {want:.4})"
            ));
            assert!(e <= 1.0 + 4.0 * se, "{g:?} at θ={theta}: albedo {e} > 1");
            assert!(
                (e - want).abs() < 4.0 * se + 3e-3,
                "{g:?} at θ={theta}: albedo {e} ≠ {want}"
            );
        }
    }
    eprintln!("white layers over white: {}", table.join(", "));
}
