//! χ² tests of `sample_brdf` against `pdf_brdf`, and negative tests that a
//! wrong pdf or a wrong treatment of invalid samples is caught.

use glint_core::brdf::{CookTorrance, Material, PhongNdf, half_vector, pdf_brdf, sample_brdf};
use glint_core::chi2::{Chi2Binning, Chi2Result, chi2_test, sidak};
use glint_core::glam::Vec3;
use glint_core::rng::SampleStream;
use rayon::prelude::*;

/// The Cook–Torrance parameters of a test material.
fn ct(m: &Material) -> CookTorrance {
    *m.model
        .as_cook_torrance()
        .expect("a Cook–Torrance material")
}

const SAMPLES: u32 = 1_000_000;
const ALPHAS: [f32; 6] = [1.0, 10.0, 100.0, 1e3, 1e4, 1e6];
const THETAS_DEG: [f32; 5] = [0.0, 30.0, 60.0, 85.0, 89.9];

/// The view direction at `theta_deg` from N, as an f32 vector whose norm is
/// 1 to ~1e-12 (searched over nearby z; θ moves by < 0.001°).
///
/// Why: near grazing the half vector of two almost opposite directions
/// amplifies any error in |V| by 1/(2 cos θV). At θV = 89.9° and α = 1e6 a
/// plain f32 `normalize` (|V| − 1 ≈ 3e-8) shifts the lobe's pdf integral by
/// ~1%, which 1M samples resolve: the test would measure the rounding of its
/// own input rather than the sampler. The renderer is not affected (the
/// sample weight `f/p` has D cancelled), and `pdf_brdf` documents it.
fn view(theta_deg: f32) -> Vec3 {
    let t = f64::from(theta_deg).to_radians();
    if t == 0.0 {
        return Vec3::Z;
    }
    let z0 = t.cos() as f32;
    let mut best = (f64::INFINITY, Vec3::ZERO);
    for k in -200_000i32..=200_000 {
        let z = f32::from_bits((z0.to_bits() as i32 + k) as u32);
        let x = (1.0 - f64::from(z).powi(2)).sqrt() as f32;
        let err = (f64::from(x).powi(2) + f64::from(z).powi(2) - 1.0).abs();
        if err < best.0 {
            best = (err, Vec3::new(x, 0.0, z));
        }
    }
    best.1
}

fn material(pd: f32, alpha: f32) -> Material {
    // |Kd| / (|Kd| + |Ks|) = pd with |Kd| + |Ks| = √3.
    Material::cook_torrance(Vec3::splat(pd), Vec3::splat(1.0 - pd), alpha)
}

/// Coloured materials with 0 < pd < 1 and unequal channels, where
/// `pd = |Kd| / (|Kd| + |Ks|)` differs from other plausible lobe choices
/// (by max component: 0.167 against 0.137 for the mirrors table; 0.571
/// against 0.547 for the second): a sampler whose lobe choice disagrees
/// with the pdf's mixture fails χ² on them (grey materials cannot tell).
fn coloured() -> [Material; 2] {
    [
        // The mirrors scene's table.
        Material::cook_torrance(Vec3::new(0.12, 0.09, 0.07), Vec3::splat(0.6), 3000.0),
        Material::cook_torrance(Vec3::new(0.8, 0.1, 0.1), Vec3::new(0.05, 0.3, 0.6), 30.0),
    ]
}

fn uniforms(seed: u32, i: u32) -> [f32; 3] {
    let mut s = SampleStream::new(seed, i, 0);
    [s.next_f32(), s.next_f32(), s.next_f32()]
}

fn binning_for(v: Vec3, mat: &Material) -> Chi2Binning {
    if ct(mat).ks == Vec3::ZERO {
        Chi2Binning::for_lobe(Vec3::Z, 0.0)
    } else {
        Chi2Binning::for_lobe(Vec3::new(-v.x, -v.y, v.z), ct(mat).alpha)
    }
}

/// χ² of `sample` against `pdf`, in the cells of `mat`'s lobe seen from `v`.
fn chi2_in_lobe(
    v: Vec3,
    mat: &Material,
    sample: &(dyn Fn(u32) -> Option<Vec3> + Sync),
    pdf: &(dyn Fn(Vec3) -> f32 + Sync),
) -> Chi2Result {
    chi2_test(sample, pdf, &binning_for(v, mat), SAMPLES)
}

fn run_case(mat: Material, theta_deg: f32, seed: u32) -> Chi2Result {
    let n = Vec3::Z;
    let v = view(theta_deg);
    chi2_in_lobe(
        v,
        &mat,
        &|i| sample_brdf(n, v, &mat, uniforms(seed, i)).map(|s| s.l),
        &|l| pdf_brdf(n, l, v, &mat),
    )
}

/// Every case of the issue: alpha × θ_V × pd ∈ {0, 0.5}, plus pure diffuse
/// (pd = 1, where alpha plays no part) and the coloured materials of
/// [`coloured`] per θ_V. The family rejects a
/// correct sampler with probability 0.01 (Šidák-corrected per case).
#[test]
fn sample_brdf_matches_pdf_brdf_chi2() {
    let mut cases = Vec::new();
    for &alpha in &ALPHAS {
        for &theta in &THETAS_DEG {
            for pd in [0.0, 0.5] {
                cases.push((material(pd, alpha), theta));
            }
        }
    }
    for &theta in &THETAS_DEG {
        cases.push((material(1.0, 1.0), theta));
        for mat in coloured() {
            cases.push((mat, theta));
        }
    }
    let level = sidak(0.01, cases.len());
    let results: Vec<_> = cases
        .par_iter()
        .enumerate()
        .map(|(k, (mat, theta))| (*mat, *theta, run_case(*mat, *theta, 1000 + k as u32)))
        .collect();
    assert_family_passes("chi2", &results, level, |mat, theta| {
        format!(
            "alpha={} theta={theta} pd={:.1}",
            ct(mat).alpha,
            ct(mat).diffuse_probability().unwrap()
        )
    });
}

/// Fails with every case of a χ² family whose p-value is below `level`
/// (described by `case`), and prints the family's p-value range.
fn assert_family_passes<M>(
    family: &str,
    results: &[(M, f32, Chi2Result)],
    level: f64,
    case: impl Fn(&M, f32) -> String,
) {
    let mut failures = Vec::new();
    let (mut p_min, mut p_max) = (1.0f64, 0.0f64);
    for (m, theta, r) in results {
        p_min = p_min.min(r.p_value);
        p_max = p_max.max(r.p_value);
        if r.p_value < level {
            failures.push(format!(
                "{}: p={:.3e} chi2={:.1} dof={} invalid {}/{:.0}",
                case(m, *theta),
                r.p_value,
                r.statistic,
                r.dof,
                r.invalid_observed,
                r.invalid_expected
            ));
        }
    }
    eprintln!(
        "{family}: {} cases, p in [{p_min:.3e}, {p_max:.3}], per-case level {level:.2e}",
        results.len()
    );
    assert!(
        failures.is_empty(),
        "χ² rejects (level {level:.2e}):\n{}",
        failures.join("\n")
    );
}

/// At grazing incidence nearly half the specular draws are invalid, and the
/// invalid cell's expected count comes from ∫pdf: check both are large and
/// agree, so the normalisation check is not vacuous.
#[test]
fn invalid_cell_is_exercised_at_grazing() {
    let r = run_case(material(0.0, 1.0), 89.9, 7);
    let frac = r.invalid_observed as f64 / f64::from(SAMPLES);
    assert!(
        frac > 0.3,
        "expected many invalid samples at 89.9°, got {frac}"
    );
    // 5σ of a binomial count with p ≈ 0.5 and N = 1e6 is ≈ 2500.
    assert!(
        (r.invalid_observed as f64 - r.invalid_expected).abs() < 2500.0,
        "invalid observed {} vs expected {:.0} (∫pdf = {:.5})",
        r.invalid_observed,
        r.invalid_expected,
        r.pdf_integral
    );
}

/// A pdf without the reflection Jacobian 1/(4 V·m) must be rejected: the
/// statistic is then off by orders of magnitude, far below any level.
#[test]
fn chi2_rejects_pdf_missing_jacobian() {
    let n = Vec3::Z;
    for (alpha, theta) in [(10.0, 30.0), (1e3, 60.0)] {
        let mat = material(0.0, alpha);
        let v = view(theta);
        let wrong_pdf = |l: Vec3| {
            let Some(m) = half_vector(l, v) else {
                return 0.0;
            };
            if l.z <= 0.0 || m.z <= 0.0 {
                return 0.0;
            }
            PhongNdf::new(alpha).distribution(n, m) * m.z
        };
        let r = chi2_in_lobe(
            v,
            &mat,
            &|i| sample_brdf(n, v, &mat, uniforms(5, i)).map(|s| s.l),
            &wrong_pdf,
        );
        assert!(
            r.p_value < 1e-6,
            "missing Jacobian not detected at alpha={alpha}: p = {}",
            r.p_value
        );
    }
}

/// A sampler that redraws until it gets a valid direction (renormalising
/// the pdf implicitly) must be rejected where invalid draws are common.
#[test]
fn chi2_rejects_sampler_that_resamples_invalid_draws() {
    let n = Vec3::Z;
    let mat = material(0.0, 10.0);
    let v = view(60.0);
    let resampling = |i: u32| {
        for attempt in 0..64 {
            if let Some(s) = sample_brdf(n, v, &mat, uniforms(11 + attempt, i)) {
                return Some(s.l);
            }
        }
        None
    };
    let r = chi2_in_lobe(v, &mat, &resampling, &|l| pdf_brdf(n, l, v, &mat));
    assert!(
        r.p_value < 1e-6,
        "resampling of invalid draws not detected: p = {}",
        r.p_value
    );
}

/// The harness bins the whole sphere, so a lobe below the surface (a
/// transmitted one) is tested as a reflected one is: a cosine lobe about
/// −N and the uniform sphere pass against their pdfs, with the lower
/// hemisphere's cells binned (over 1 000 degrees of freedom, where a
/// harness that counted every sample below the horizon as invalid has
/// one); a uniform lower hemisphere claimed to be that cosine lobe, the
/// error a hemisphere-only harness could not see, is rejected.
#[test]
fn chi2_over_the_sphere_tests_lobes_below_the_surface() {
    use glint_core::sampling::{sample_cosine_hemisphere, sample_uniform_sphere};
    use std::f32::consts::PI;
    // Bins about N above and about -N below.
    let below = Chi2Binning::for_lobe(Vec3::Z, 0.0).with_transmitted(-Vec3::Z);
    let down = |l: Vec3| Vec3::new(l.x, l.y, -l.z);
    let cosine_below = |l: Vec3| (-l.z).max(0.0) / PI;
    type Sampler<'a> = &'a (dyn Fn(u32) -> Option<Vec3> + Sync);
    type Pdf<'a> = &'a (dyn Fn(Vec3) -> f32 + Sync);
    let cases: [(&str, Sampler, Pdf); 2] = [
        (
            "cosine lobe about -N",
            &|i| {
                let u = uniforms(21, i);
                Some(down(sample_cosine_hemisphere(u[0], u[1])))
            },
            &cosine_below,
        ),
        (
            "uniform sphere",
            &|i| {
                let u = uniforms(22, i);
                Some(sample_uniform_sphere(u[0], u[1]))
            },
            &|_| 0.25 / PI,
        ),
    ];
    for (name, sample, pdf) in cases {
        let r = chi2_test(sample, pdf, &below, SAMPLES);
        // Two fixed-seed tests of a correct sampler, level 0.01 together.
        assert!(
            r.p_value > sidak(0.01, 2),
            "{name}: p = {:.2e} (χ² {:.0}, dof {})",
            r.p_value,
            r.statistic,
            r.dof
        );
        assert!(r.dof > 1000, "{name}: only {} degrees of freedom", r.dof);
        assert!(
            (r.pdf_integral - 1.0).abs() < 1e-4,
            "{name}: ∫pdf = {}",
            r.pdf_integral
        );
    }
    let r = chi2_test(
        &|i| {
            let u = uniforms(23, i);
            let l = sample_uniform_sphere(u[0], u[1]);
            Some(Vec3::new(l.x, l.y, -l.z.abs()))
        },
        &cosine_below,
        &below,
        SAMPLES,
    );
    assert!(
        r.p_value < 1e-6,
        "a uniform lower hemisphere passed as a cosine lobe: p = {}",
        r.p_value
    );
}

/// glTF's BRDF ([`glint_core::brdf::GltfPbr`]): its four-lobe sampler (a
/// cosine lobe, a GGX visible normal of the base or of the clear coat
/// reflected, or a uniform direction for the sheen, chosen by the albedo
/// estimates) against its mixture pdf over the whole sphere, for a
/// coloured metal, a coloured dielectric and a half-metal with a tinted
/// specular at roughness 0 (the α floor), 0.05, 0.3 and 1, and for a
/// smooth coat, a sheen at its roughness floor and both over a metal, from
/// normal to grazing view, and for a coat with its own normal tilted
/// towards and away from the view. Cells are sized for the narrowest GGX lobe
/// (width 2α, as a Phong lobe of exponent 2/α² − 2). The family rejects a
/// correct sampler with probability 0.01. A pdf with D·(N·m)/(4 V·m) (the
/// full-NDF pdf) in place of the visible-normal pdf, the lobe choice
/// swapped, the coat drawn with the base's α or about the base's normal,
/// or the sheen's density without its probability, fails.
#[test]
fn gltf_brdf_sampler_matches_its_pdf_chi2() {
    use glint_core::brdf::{GltfPbr, Model};
    let mats = [
        (Vec3::new(0.95, 0.64, 0.54), 1.0, 1.0, Vec3::ONE),
        (Vec3::new(0.8, 0.3, 0.1), 0.0, 1.0, Vec3::ONE),
        (Vec3::new(0.5, 0.6, 0.7), 0.5, 0.7, Vec3::new(1.0, 2.0, 0.5)),
    ];
    let mut cases = Vec::new();
    for (base, metallic, specular, colour) in mats {
        for roughness in [0.0f32, 0.05, 0.3, 1.0] {
            for theta in [0.0f32, 45.0, 80.0, 89.0] {
                let m = GltfPbr {
                    base_color: base,
                    metallic,
                    roughness,
                    ior: 1.5,
                    specular,
                    specular_color: colour,
                    ..GltfPbr::default()
                };
                cases.push((m, theta));
            }
        }
    }
    // The layers: a smooth coat over a rough dielectric, a coloured sheen
    // at its roughness floor and a rough one, and both over a metal.
    let dielectric = GltfPbr {
        base_color: Vec3::new(0.8, 0.3, 0.1),
        metallic: 0.0,
        roughness: 0.6,
        ..GltfPbr::default()
    };
    for layered in [
        GltfPbr {
            clearcoat: 1.0,
            clearcoat_roughness: 0.05,
            ..dielectric
        },
        GltfPbr {
            sheen_color: Vec3::new(0.9, 0.5, 0.2),
            sheen_roughness: 0.0,
            ..dielectric
        },
        GltfPbr {
            clearcoat: 0.5,
            clearcoat_roughness: 0.3,
            sheen_color: Vec3::splat(0.7),
            sheen_roughness: 0.6,
            base_color: Vec3::new(0.95, 0.64, 0.54),
            metallic: 1.0,
            roughness: 0.2,
            ..GltfPbr::default()
        },
    ] {
        for theta in [0.0f32, 45.0, 80.0, 89.0] {
            cases.push((layered, theta));
        }
    }
    // A coat with its own normal (a clearcoatNormalTexture's), tilted 20°
    // towards the view and 60° away from it (V below the coat from 45° on:
    // the coat's lobe is then never drawn).
    for (tilt, towards) in [(20.0f32, 1.0f32), (60.0, -1.0)] {
        let (st, ct) = tilt.to_radians().sin_cos();
        let coated = GltfPbr {
            clearcoat: 1.0,
            clearcoat_roughness: 0.3,
            coat_normal: Vec3::new(towards * st, 0.0, ct),
            ..dielectric
        };
        for theta in [0.0f32, 45.0, 80.0, 89.0] {
            cases.push((coated, theta));
        }
    }
    let level = sidak(0.01, cases.len());
    let n = Vec3::Z;
    let results: Vec<_> = cases
        .par_iter()
        .enumerate()
        .map(|(k, (g, theta))| {
            let mat = Material {
                model: Model::GltfPbr(*g),
                emission: Vec3::ZERO,
            };
            let v = view(*theta);
            // Bins fine enough for the narrowest GGX lobe (the coat's where
            // it is narrower).
            let alpha = if g.clearcoat > 0.0 {
                g.ndf().alpha.min(g.coat_ndf().alpha)
            } else {
                g.ndf().alpha
            };
            let phong = (2.0 / (alpha * alpha) - 2.0).clamp(0.0, 1e8);
            // Centred on the coat's mirror direction where it has its own
            // normal and V is above it.
            let nc = g.coat_normal_or(n);
            let mirror = if nc.dot(v) > 0.0 {
                2.0 * nc.dot(v) * nc - v
            } else {
                Vec3::new(-v.x, -v.y, v.z)
            };
            let binning = Chi2Binning::for_lobe(mirror, phong);
            let r = chi2_test(
                &|i| sample_brdf(n, v, &mat, uniforms(2000 + k as u32, i)).map(|s| s.l),
                &|l| pdf_brdf(n, l, v, &mat),
                &binning,
                SAMPLES,
            );
            (*g, *theta, r)
        })
        .collect();
    assert_family_passes("gltf-pbr chi2", &results, level, |g, theta| {
        format!(
            "roughness={} metallic={} clearcoat={} coat normal={} sheen={} theta={theta}",
            g.roughness, g.metallic, g.clearcoat, g.coat_normal, g.sheen_color
        )
    });
}

/// The rough dielectric ([`glint_core::brdf::RoughDielectric`]): a Phong
/// microfacet normal, reflected with probability F(V·m) or refracted,
/// against its pdf over the whole sphere (the lower hemisphere's bins
/// centred on the refracted direction), at alpha 10, 100 and 1000, from
/// outside glass (η = 1.5) and from inside it (η = 1/1.5, whose critical
/// angle is 41.8°: at 60° and 80° most draws are totally reflected), from
/// normal to grazing view. The family rejects a correct sampler with
/// probability 0.01. A transmitted pdf without the refraction Jacobian's
/// `η²` (of `η²·|L·h|/(V·h + η·L·h)²`) fails every case (p = 0).
#[test]
fn dielectric_sampler_matches_its_pdf_chi2() {
    use glint_core::brdf::dielectric::refract;
    use glint_core::brdf::{Model, RoughDielectric};
    let mut cases = Vec::new();
    for alpha in [10.0f32, 100.0, 1000.0] {
        for entering in [true, false] {
            for theta in [0.0f32, 30.0, 60.0, 80.0] {
                let d = RoughDielectric {
                    alpha,
                    ior: 1.5,
                    transmittance: Vec3::new(0.9, 0.7, 0.4),
                    entering,
                    ..RoughDielectric::default()
                };
                cases.push((d, theta));
            }
        }
    }
    let level = sidak(0.01, cases.len());
    let n = Vec3::Z;
    let results: Vec<_> = cases
        .par_iter()
        .enumerate()
        .map(|(k, (d, theta))| {
            let mat = Material {
                model: Model::Dielectric(*d),
                emission: Vec3::ZERO,
            };
            let v = view(*theta);
            let through = refract(v, n, d.eta()).unwrap_or(-n);
            let binning = Chi2Binning::for_lobe(Vec3::new(-v.x, -v.y, v.z), d.alpha)
                .with_transmitted(through);
            let r = chi2_test(
                &|i| sample_brdf(n, v, &mat, uniforms(3000 + k as u32, i)).map(|s| s.l),
                &|l| pdf_brdf(n, l, v, &mat),
                &binning,
                SAMPLES,
            );
            (*d, *theta, r)
        })
        .collect();
    assert_family_passes("dielectric chi2", &results, level, |d, theta| {
        format!("alpha={} eta={} theta={theta}", d.alpha, d.eta())
    });
}

/// glTF's transmission ([`glint_core::brdf::GltfPbr::glass`]): the rough
/// dielectric over GGX (`D(m)·(m·N)` sampled), alone (transmission 1) as a
/// volume from outside and inside (η = 1.5 and 1/1.5, past the critical
/// angle at 80°) and thin-walled (the reflection mirrored below), and half
/// of it over a coloured plastic (the mixture of the glass with the four
/// opaque lobes), at roughness 0.15 and 0.5 (smooth glass is a delta, not
/// a density), from normal to grazing view, against its pdf over the
/// whole sphere. The family rejects a correct sampler with probability
/// 0.01; measured p in [7.8e-3, 0.98] over the 30 cases. GGX's `D·cos`
/// draw with a wrong normalisation (`sin²θ = α²u/(1 + α²u)`) fails every
/// case (p = 0).
#[test]
fn gltf_transmission_sampler_matches_its_pdf_chi2() {
    use glint_core::brdf::dielectric::refract;
    use glint_core::brdf::{GltfPbr, Model};
    let glass = GltfPbr {
        base_color: Vec3::new(0.9, 0.7, 0.4),
        metallic: 0.0,
        ior: 1.5,
        transmission: 1.0,
        thickness: 1.0,
        ..GltfPbr::default()
    };
    let mut cases = Vec::new();
    for (g, sides) in [
        (glass, &[true, false][..]),
        (
            GltfPbr {
                thickness: 0.0,
                ..glass
            },
            &[true][..],
        ),
        (
            GltfPbr {
                transmission: 0.5,
                base_color: Vec3::new(0.8, 0.5, 0.2),
                ..glass
            },
            &[true, false][..],
        ),
    ] {
        for roughness in [0.15f32, 0.5] {
            for &entering in sides {
                for theta in [0.0f32, 45.0, 80.0] {
                    let m = GltfPbr {
                        roughness,
                        entering,
                        ..g
                    };
                    cases.push((m, theta));
                }
            }
        }
    }
    let level = sidak(0.01, cases.len());
    let n = Vec3::Z;
    let results: Vec<_> = cases
        .par_iter()
        .enumerate()
        .map(|(k, (g, theta))| {
            let mat = Material {
                model: Model::GltfPbr(*g),
                emission: Vec3::ZERO,
            };
            let v = view(*theta);
            let d = g.glass();
            let through = if d.thin {
                -v
            } else {
                refract(v, n, d.eta()).unwrap_or(-n)
            };
            let alpha = g.ndf().alpha;
            let phong = (2.0 / (alpha * alpha) - 2.0).clamp(0.0, 1e8);
            let binning =
                Chi2Binning::for_lobe(Vec3::new(-v.x, -v.y, v.z), phong).with_transmitted(through);
            let r = chi2_test(
                &|i| sample_brdf(n, v, &mat, uniforms(4000 + k as u32, i)).map(|s| s.l),
                &|l| pdf_brdf(n, l, v, &mat),
                &binning,
                SAMPLES,
            );
            (*g, *theta, r)
        })
        .collect();
    assert_family_passes("gltf transmission chi2", &results, level, |g, theta| {
        format!(
            "transmission={} thickness={} roughness={} entering={} theta={theta}",
            g.transmission, g.thickness, g.roughness, g.entering
        )
    });
}
