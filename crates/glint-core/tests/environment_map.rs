//! The environment map proves itself: its convention, its sampler against
//! its pdf (χ²), closed forms that depend on which way it faces, a furnace,
//! and MIS modes that agree on a small bright sun.

use glint_core::brdf::Material;
use glint_core::camera::Camera;
use glint_core::chi2::{chi2_sf, pearson_pooled};
use glint_core::film::Film;
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::light::environment_map::{self, EnvironmentMap};
use glint_core::light::{EnvironmentLight, LightKind};
use glint_core::mis::MisMode;
use glint_core::progressive::render;
use glint_core::scene::{Scene, SceneParts, Sphere, Triangle};
use std::f64::consts::PI;

mod sky;
use sky::{Sun, sky_texel};

mod support;
use support::{channel_means, square_camera};

/// A `w × h` map from `f(u, v)` at texel centres.
fn map_of(w: u32, h: u32, rotate_deg: f32, f: impl Fn(f32, f32) -> [f32; 3]) -> EnvironmentMap {
    let texels = (0..w * h)
        .map(|k| {
            let (i, j) = (k % w, k / w);
            f((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32)
        })
        .collect();
    EnvironmentMap::new(w, h, texels, rotate_deg, "test".into())
}

/// A coloured sky over a darker ground, a bright sun at (u, v) = (0.7,
/// 0.3) and a dim patch, so rows, columns and colours all differ.
fn sky(rotate_deg: f32) -> EnvironmentMap {
    let sun = Sun {
        uv: (0.7, 0.3),
        radius: 0.03,
        radiance: [400.0, 350.0, 300.0],
    };
    map_of(48, 24, rotate_deg, |u, v| sky_texel(u, v, &sun))
}

/// The convention docs/scene-format.md states: the image's centre faces −Z, three
/// quarters across +X, a quarter −X, the edges +Z, the top +Y; a positive
/// rotation turns what faced −Z towards −X; `coordinates` inverts
/// `direction`.
#[test]
fn the_map_faces_where_the_readme_says() {
    let m = sky(0.0);
    let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-6;
    assert!(close(m.direction(0.5, 0.5), Vec3::NEG_Z));
    assert!(close(m.direction(0.75, 0.5), Vec3::X));
    assert!(close(m.direction(0.25, 0.5), Vec3::NEG_X));
    assert!(close(m.direction(0.0, 0.5), Vec3::Z));
    assert!(close(m.direction(0.3, 0.0), Vec3::Y));
    assert!(close(m.direction(0.3, 1.0), Vec3::NEG_Y));
    let turned = sky(90.0);
    assert!(close(turned.direction(0.5, 0.5), Vec3::NEG_X));
    assert!(close(turned.direction(0.75, 0.5), Vec3::NEG_Z));
    for (u, v) in [(0.1, 0.2), (0.6, 0.7), (0.93, 0.45)] {
        for map in [&m, &turned] {
            let (uu, vv) = map.coordinates(map.direction(u, v));
            assert!(
                (uu - u).abs() < 1e-5 && (vv - v).abs() < 1e-5,
                "({u}, {v}) → ({uu}, {vv})"
            );
        }
    }
}

/// Pearson's χ² of 2·10⁶ samples of the map's sampler (with a rotation)
/// against its solid-angle pdf, over 32 × 64 cells uniform in (cos θ, φ):
/// cells that do not line up with the texels' rows, so a pdf missing the
/// lat–long Jacobian 1/(2π² sin θ), or a sampler off by a texel, shows.
/// Expected counts integrate the pdf over each cell (128 × 128 midpoints in
/// (θ, φ) per cell, dω = sin θ dθ dφ: fewer leave the sun's edges
/// under-resolved, measured); the pdf integrates to 1 within 1e-3. Passes
/// at the 1% level (measured p = 0.31).
#[test]
fn sampler_matches_its_pdf_chi2() {
    // The sky with a sun 40× (not 400×) the sky, so that midpoint
    // quadrature of the piecewise-constant pdf resolves its edges to 1e-3.
    let sun = Sun {
        uv: (0.7, 0.3),
        radius: 0.05,
        radiance: [40.0, 35.0, 30.0],
    };
    let map = map_of(48, 24, 30.0, |u, v| sky_texel(u, v, &sun));
    let (nz, nphi, sub) = (32usize, 64usize, 128usize);
    let cell_of = |d: Vec3| {
        let z = ((d.y + 1.0) * 0.5 * nz as f32).clamp(0.0, nz as f32 - 1.0) as usize;
        let phi = d.z.atan2(d.x) + std::f32::consts::PI;
        let p =
            ((phi / std::f32::consts::TAU) * nphi as f32).clamp(0.0, nphi as f32 - 1.0) as usize;
        z * nphi + p
    };
    let mut expected = vec![0.0f64; nz * nphi];
    let dphi = 2.0 * PI / (nphi * sub) as f64;
    for cz in 0..nz {
        // The cell's θ range, sampled at midpoints in θ with dω = sin θ dθ
        // dφ, where p_ω·sin θ is bounded (midpoints in z are not, at the
        // poles).
        let z0 = -1.0 + 2.0 * cz as f64 / nz as f64;
        let z1 = z0 + 2.0 / nz as f64;
        let (t_hi, t_lo) = (z0.clamp(-1.0, 1.0).acos(), z1.clamp(-1.0, 1.0).acos());
        let dtheta = (t_hi - t_lo) / sub as f64;
        for a in 0..sub {
            let theta = t_lo + (a as f64 + 0.5) * dtheta;
            let (st, ct) = theta.sin_cos();
            for b in 0..nphi * sub {
                let phi = (b as f64 + 0.5) * dphi - PI;
                let d = Vec3::new((st * phi.cos()) as f32, ct as f32, (st * phi.sin()) as f32);
                let k = cz * nphi + b / sub;
                expected[k] += f64::from(environment_map::pdf(&map, 1.0, d)) * st * dtheta * dphi;
            }
        }
    }
    let total: f64 = expected.iter().sum();
    assert!((total - 1.0).abs() < 1e-3, "∫ pdf dω = {total}");
    let n = 2_000_000u32;
    let mut observed = vec![0.0f64; nz * nphi];
    let mut invalid = 0;
    for i in 0..n {
        let mut s = glint_core::rng::SampleStream::new(7, i, 0);
        let u = [s.next_f32(), s.next_f32()];
        match environment_map::sample(&map, Vec3::ONE, 1.0, u) {
            Some(ls) => observed[cell_of(ls.wi)] += 1.0,
            None => invalid += 1,
        }
    }
    assert_eq!(invalid, 0, "samples rejected");
    let mut cells: Vec<(f64, f64)> = expected
        .iter()
        .zip(&observed)
        .map(|(e, &o)| (e * f64::from(n), o))
        .collect();
    let (stat, dof) = pearson_pooled(&mut cells, 5.0);
    let p = chi2_sf(stat, dof);
    eprintln!("χ² = {stat:.1}, dof {dof}, p = {p:.3}");
    assert!(p > 0.01, "χ² = {stat:.1} with {dof} dof: p = {p:.2e}");
}

/// The pdf the MIS weight of an escaped ray uses equals the one the sample
/// reported, and the sample's radiance is the texel's (tinted) radiance
/// that a ray leaving along it sees.
#[test]
fn pdf_and_radiance_agree_with_the_sample() {
    let map = sky(-40.0);
    let tint = Vec3::new(0.5, 1.0, 2.0);
    let mut checked = 0;
    for i in 0..4096u32 {
        let u = [
            (i % 64) as f32 / 64.0 + 0.004,
            (i / 64) as f32 / 64.0 + 0.006,
        ];
        let Some(ls) = environment_map::sample(&map, tint, 0.25, u) else {
            continue;
        };
        let pdf = environment_map::pdf(&map, 0.25, ls.wi);
        assert!(
            (pdf - ls.pdf).abs() <= 1e-3 * ls.pdf,
            "pdf {pdf} ≠ sampled {}",
            ls.pdf
        );
        assert_eq!(ls.radiance, tint * map.lookup(ls.wi));
        checked += 1;
    }
    assert!(checked > 4000);
}

/// A scene of `triangles` and `spheres` (material 0: `kd` diffuse) under
/// `map`, seen by `camera`.
fn under_map(
    camera: Camera,
    kd: Vec3,
    spheres: Vec<Sphere>,
    triangles: Vec<Triangle>,
    map: EnvironmentMap,
) -> Scene {
    let env = EnvironmentLight {
        radiance: Vec3::ONE,
        radius: 2.0,
    };
    Scene::build(SceneParts {
        materials: vec![(
            "diffuse".into(),
            Material::cook_torrance(kd, Vec3::ZERO, 1.0),
        )],
        spheres,
        triangles,
        environment: Some(env),
        environment_map: Some(map),
        ..SceneParts::new(camera)
    })
    .expect("scene")
}

/// A single-sided square facing `normal` at the origin, seen head-on from
/// 1 m through a 0.2° view, so every pixel sees its centre.
fn facing(normal: Vec3) -> (Camera, Vec<Triangle>) {
    let frame = glint_core::sampling::Frame::from_normal(normal);
    let (t, b) = (frame.t, frame.b);
    let c = -(t + b) * 0.5;
    let tris = vec![
        Triangle::new([c, c + t, c + t + b], None, 0, false),
        Triangle::new([c, c + t + b, c + b], None, 0, false),
    ];
    let tris = tris
        .into_iter()
        .map(|tr| {
            if tr.area_normal().dot(normal) < 0.0 {
                Triangle::new(
                    [Vec3::from(tr.p0), Vec3::from(tr.p2), Vec3::from(tr.p1)],
                    None,
                    0,
                    false,
                )
            } else {
                tr
            }
        })
        .collect();
    let up = if normal.y.abs() > 0.9 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    let cam = Camera::look_at(normal, Vec3::ZERO, up, 0.2f32.to_radians(), 1.0).unwrap();
    (cam, tris)
}

/// Closed forms that depend on the map's orientation: a diffuse square
/// (Kd = (0.8, 0.5, 0.2)) facing a map that is L₁ on one hemisphere and
/// L₂ on the other sees only L₁ (the square occludes nothing it faces):
/// `L_out = Kd·L₁`. The halves are the top rows (+Y) against the bottom,
/// and the columns u ∈ [0.5, 1) (+X) against the rest, for squares facing
/// +Y, −Y, +X and −X; and a rotation of 180° swaps ±X. Each pixel mean is
/// held to 4 standard errors in every MIS mode (the light sampler draws
/// the hemisphere behind as often as the bright one when it is brighter,
/// so the noise is real); a map read upside down or mirrored, or a
/// rotation the wrong way, gives the other half's radiance.
#[test]
fn hemispheres_light_the_faces_that_see_them() {
    let kd = Vec3::new(0.8, 0.5, 0.2);
    let (top, bottom) = (Vec3::new(1.0, 2.0, 0.5), Vec3::new(0.2, 0.1, 0.4));
    let by_row = |rot: f32| map_of(16, 8, rot, |_, v| if v < 0.5 { top } else { bottom }.into());
    let by_column = |rot: f32| {
        map_of(16, 8, rot, |u, _| {
            if u >= 0.5 { top } else { bottom }.into()
        })
    };
    let cases = [
        ("+Y under the top half", Vec3::Y, by_row(0.0), top),
        ("−Y over the bottom half", Vec3::NEG_Y, by_row(0.0), bottom),
        ("+X facing u ≥ ½", Vec3::X, by_column(0.0), top),
        ("−X facing u < ½", Vec3::NEG_X, by_column(0.0), bottom),
        (
            "+X with the map turned 180°",
            Vec3::X,
            by_column(180.0),
            bottom,
        ),
    ];
    for mis in MisMode::ALL {
        let s = TraceSettings {
            mis,
            seed: 17,
            ..Default::default()
        };
        for (what, n, map, l) in &cases {
            let (cam, tris) = facing(*n);
            let scene = under_map(cam, kd, vec![], tris, map.clone());
            assert_eq!(scene.lights().kinds_mask(), LightKind::EnvironmentMap.bit());
            let film = render(&scene, &s, 4, 4, 1024);
            assert_shows_kd_times_l(&film, kd, *l, &format!("{what}, mis {}", mis.name()));
        }
    }
}

/// Asserts that every channel of the film's mean is Kd·L within 4 of its
/// standard errors (the furnace's closed form).
fn assert_shows_kd_times_l(film: &Film, kd: Vec3, l: Vec3, what: &str) {
    for (c, (mean, se)) in channel_means(film).into_iter().enumerate() {
        let want = f64::from(kd[c] * l[c]);
        eprintln!("{what}, ch {c}: {mean:.5} ± {se:.5} vs {want:.5}");
        assert!(
            (mean - want).abs() < 4.0 * se.max(1e-6),
            "{what}, channel {c}: {mean} ± {se} vs Kd·L = {want}"
        );
    }
}

/// The furnace with a map: a convex diffuse sphere under a map of constant
/// L shows exactly Kd·L wherever it is seen, in every MIS mode, as under
/// the constant environment (the map's power, sampler and Jacobian must
/// all be right for this to hold; 4 standard errors).
#[test]
fn furnace_under_a_constant_map_shows_kd_times_l() {
    let kd = Vec3::new(0.8, 0.5, 0.2);
    let l = Vec3::new(1.0, 2.0, 0.5);
    let cam = square_camera(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        Vec3::Y,
        6f32.to_radians(),
    );
    let ball = Sphere {
        center: [0.0; 3],
        radius: 0.5,
        material: 0,
        ..Default::default()
    };
    for mis in MisMode::ALL {
        let scene = under_map(
            cam,
            kd,
            vec![ball],
            vec![],
            map_of(32, 16, 25.0, |_, _| l.into()),
        );
        let s = TraceSettings {
            mis,
            seed: 3,
            ..Default::default()
        };
        let film = render(&scene, &s, 8, 8, 256);
        assert_shows_kd_times_l(&film, kd, l, &format!("furnace, mis {}", mis.name()));
    }
}

/// A small bright sun (1/1000 of the sphere at 10⁴ × the sky): BRDF
/// sampling alone rarely finds it, light sampling nearly always does. All
/// four modes must estimate the same image of a glossy ball on a diffuse
/// floor: per-channel image means within 4 combined standard errors of
/// the power heuristic's; and balance and power must beat BRDF sampling
/// alone (none) on variance, which is what the map's importance sampling
/// is for (measured, summed variance of the green pixel means: none 4.2e3,
/// equal 1.1e3, balance 20.5, power 20.9).
#[test]
fn mis_modes_agree_under_a_small_sun() {
    let sun = |u: f32, v: f32| (u - 0.6).powi(2) + (v - 0.3).powi(2) < 0.015f32.powi(2);
    let map = map_of(128, 64, 0.0, |u, v| {
        if sun(u, v) {
            [3000.0, 2800.0, 2500.0]
        } else if v < 0.5 {
            [0.2, 0.3, 0.5]
        } else {
            [0.1, 0.08, 0.05]
        }
    });
    let cam = square_camera(
        Vec3::new(0.0, 0.8, 3.0),
        Vec3::ZERO,
        Vec3::Y,
        35f32.to_radians(),
    );
    let floor = {
        let c = Vec3::new(-2.0, -0.5, -2.0);
        let (u, v) = (Vec3::Z * 4.0, Vec3::X * 4.0);
        vec![
            Triangle::new([c, c + u, c + u + v], None, 0, false),
            Triangle::new([c, c + u + v, c + v], None, 0, false),
        ]
    };
    let ball = Sphere {
        center: [0.0; 3],
        radius: 0.5,
        material: 1,
        ..Default::default()
    };
    let env = EnvironmentLight {
        radiance: Vec3::ONE,
        radius: 3.0,
    };
    let scene = Scene::build(SceneParts {
        materials: vec![
            (
                "floor".into(),
                Material::cook_torrance(Vec3::new(0.6, 0.5, 0.4), Vec3::ZERO, 1.0),
            ),
            (
                "ball".into(),
                Material::cook_torrance(Vec3::new(0.3, 0.2, 0.1), Vec3::splat(0.4), 80.0),
            ),
        ],
        spheres: vec![ball],
        triangles: floor,
        environment: Some(env),
        environment_map: Some(map),
        ..SceneParts::new(cam)
    })
    .unwrap();
    let films: Vec<(MisMode, Film)> = MisMode::ALL
        .iter()
        .map(|&mis| {
            let s = TraceSettings {
                mis,
                seed: 23,
                ..Default::default()
            };
            (mis, render(&scene, &s, 24, 24, 256))
        })
        .collect();
    let reference = channel_means(&films[3].1);
    let var = |f: &Film| {
        f.variance_of_mean()
            .iter()
            .map(|x| f64::from(x[1]))
            .sum::<f64>()
    };
    for (mis, film) in &films {
        for (c, ((a, sa), (b, sb))) in channel_means(film).into_iter().zip(reference).enumerate() {
            let z = (a - b) / (sa * sa + sb * sb).sqrt().max(1e-12);
            eprintln!(
                "{} ch {c}: {a:.5} ± {sa:.5} vs power {b:.5} (z = {z:.2})",
                mis.name()
            );
            assert!(
                z.abs() < 4.0,
                "{}: channel {c}: {a} vs {b} (z = {z:.1})",
                mis.name()
            );
        }
    }
    let v: Vec<f64> = films.iter().map(|(_, f)| var(f)).collect();
    eprintln!(
        "summed variance of the mean: none {:.3e}, equal {:.3e}, balance {:.3e}, power {:.3e}",
        v[0], v[1], v[2], v[3]
    );
    assert!(
        v[2] < v[0] && v[3] < v[0],
        "importance sampling the map does not pay: {v:?}"
    );
}
