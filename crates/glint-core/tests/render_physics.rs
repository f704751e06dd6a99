//! The CPU renderer proves itself on small images: a furnace with a known
//! answer, direct lighting with a closed form, MIS modes that agree in the
//! mean and differ in variance, and bit-reproducibility.

use glint_core::brdf::Material;
use glint_core::camera::Camera;
use glint_core::film::Film;
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::io::{Instancing, LoadOptions, load_scene};
use glint_core::mis::MisMode;
use glint_core::progressive::render;
use glint_core::scene::{Scene, SceneParts, Sphere, Triangle};

mod support;
use support::{
    GLASS_FURNACES, GLASS_W, SLAB_SPP, SLAB_W, channel_means, check_glass_furnace, check_slab,
    glass_furnace, glass_scene, glass_settings, pixels_where, square_camera, test_data,
};

fn quad(c: Vec3, u: Vec3, v: Vec3, m: u32) -> [Triangle; 2] {
    [
        Triangle::new([c, c + u, c + u + v], None, m, false),
        Triangle::new([c, c + u + v, c + v], None, m, false),
    ]
}

/// The closed box [-1,1]³ with inward-facing walls of one material.
fn closed_box(m: u32) -> Vec<Triangle> {
    let (x, y, z) = (Vec3::X * 2.0, Vec3::Y * 2.0, Vec3::Z * 2.0);
    let lo = Vec3::splat(-1.0);
    let mut t = Vec::new();
    t.extend(quad(lo, z, x, m)); // floor, +y
    t.extend(quad(Vec3::new(-1.0, 1.0, -1.0), x, z, m)); // ceiling, -y
    t.extend(quad(lo, x, y, m)); // back, +z
    t.extend(quad(Vec3::new(-1.0, -1.0, 1.0), y, x, m)); // front, -z
    t.extend(quad(lo, y, z, m)); // left, +x
    t.extend(quad(Vec3::new(1.0, -1.0, -1.0), z, y, m)); // right, -x
    t
}

/// Mean of the green channel over all pixels, and its standard error
/// (one channel: in grey scenes the three are the same samples, and their
/// errors are not independent).
fn image_mean(film: &Film) -> (f64, f64) {
    let (m, v) = (film.mean(), film.variance_of_mean());
    let n = m.len() as f64;
    let mean = m.iter().map(|x| f64::from(x[1])).sum::<f64>() / n;
    let var: f64 = v.iter().map(|x| f64::from(x[1])).sum::<f64>() / (n * n);
    (mean, var.sqrt())
}

/// Nori's furnace: in a closed room of albedo a whose walls all emit Le,
/// every pixel converges to Le / (1 − a). 8 cases (2 albedos × 4 MIS
/// modes); |t| < 3.2 is the two-sided 1% level Šidák-corrected for 8 tests.
#[test]
fn furnace_converges_to_le_over_one_minus_albedo() {
    let le = 0.5f32;
    for a in [0.5f32, 0.8] {
        for mis in MisMode::ALL {
            let mat = Material::cook_torrance(Vec3::splat(a), Vec3::ZERO, 1.0)
                .with_emission(Vec3::splat(le));
            let cam = square_camera(
                Vec3::new(0.1, 0.2, 0.5),
                Vec3::new(-0.3, -0.2, -1.0),
                Vec3::Y,
                1.2,
            );
            let scene = Scene::new(
                cam,
                vec![("wall".into(), mat)],
                vec![],
                closed_box(0),
                vec![],
            )
            .unwrap();
            let film = render(
                &scene,
                &TraceSettings {
                    mis,
                    seed: 41,
                    ..Default::default()
                },
                16,
                16,
                128,
            );
            let (mean, se) = image_mean(&film);
            let expect = f64::from(le / (1.0 - a));
            let t = (mean - expect) / se;
            assert!(
                t.abs() < 3.2,
                "a={a} mis={}: mean {mean:.5} ± {se:.5}, expected {expect:.5} (t = {t:.2})",
                mis.name()
            );
        }
    }
}

/// Rendered `mean ± se` against a closed form `expect`: within 4 standard
/// errors.
fn within_4_se(what: &str, mis: MisMode, mean: f64, se: f64, expect: f64) {
    eprintln!(
        "{what}, mis {}: {mean:.5} ± {se:.5} vs {expect:.5}",
        mis.name()
    );
    assert!(
        (mean - expect).abs() < 4.0 * se,
        "{what}, mis {}: {mean:.5} ± {se:.5} vs {expect:.5}",
        mis.name()
    );
}

fn looking_down_at_origin() -> Camera {
    // A narrow view of the plane's point under the light: 0.2° across.
    square_camera(
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::ZERO,
        Vec3::Z,
        0.2f32.to_radians(),
    )
}

/// Irradiance at a point at distance c below the corner of a parallel
/// a×b rectangle of radiance L: E = L·(A/√(1+A²)·atan(B/√(1+A²)) +
/// B/√(1+B²)·atan(A/√(1+B²)))/2, A = a/c, B = b/c (the point-to-rectangle
/// form factor, Howell's catalogue C-12, times π L; → πL/4 for an
/// infinite quadrant).
fn irradiance_corner(a: f64, b: f64, c: f64, l: f64) -> f64 {
    let (aa, bb) = (a / c, b / c);
    let (sa, sb) = ((1.0 + aa * aa).sqrt(), (1.0 + bb * bb).sqrt());
    0.5 * l * (aa / sa * (bb / sa).atan() + bb / sb * (aa / sb).atan())
}

/// A diffuse plane (Kd = 0.5) under (i) an emitting sphere of radius r at
/// height d, where L_out = Kd·Le·(r/d)², (ii) a square emitter of side s
/// at height h, where E is four corner rectangles, and (iii) both kinds at
/// once with unequal power. Rendered radiance must lie within 4 standard
/// errors (normal approximation; 12 cases).
#[test]
fn direct_lighting_matches_closed_forms() {
    let kd = 0.5f32;
    let le = 4.0f32;
    let plane = |m: u32| {
        quad(
            Vec3::new(-50.0, 0.0, -50.0),
            Vec3::Z * 100.0,
            Vec3::X * 100.0,
            m,
        )
    };
    for mis in MisMode::ALL {
        let floor = Material::cook_torrance(Vec3::splat(kd), Vec3::ZERO, 1.0);
        let light =
            Material::cook_torrance(Vec3::ZERO, Vec3::ZERO, 1.0).with_emission(Vec3::splat(le));
        let settings = TraceSettings {
            mis,
            seed: 3,
            ..Default::default()
        };

        let (r, d) = (0.5f32, 2.0f32);
        let sphere = Sphere {
            center: [0.0, d, 0.0],
            radius: r,
            material: 1,
            ..Default::default()
        };
        let scene = Scene::new(
            looking_down_at_origin(),
            vec![("floor".into(), floor), ("light".into(), light)],
            vec![sphere],
            plane(0).to_vec(),
            vec![],
        )
        .unwrap();
        let film = render(&scene, &settings, 4, 4, 4096);
        let (mean, se) = image_mean(&film);
        let expect = f64::from(kd * le * (r / d).powi(2));
        within_4_se("sphere light", mis, mean, se, expect);

        let (s, h) = (1.0f32, 1.5f32);
        let mut floor_and_quad = plane(0).to_vec();
        floor_and_quad.extend(quad(
            Vec3::new(-s / 2.0, h, -s / 2.0),
            Vec3::X * s,
            Vec3::Z * s,
            1,
        ));
        let scene = Scene::new(
            looking_down_at_origin(),
            vec![("floor".into(), floor), ("light".into(), light)],
            vec![],
            floor_and_quad.clone(),
            vec![],
        )
        .unwrap();
        let film = render(&scene, &settings, 4, 4, 4096);
        let (mean, se) = image_mean(&film);
        let e = 4.0
            * irradiance_corner(
                f64::from(s) / 2.0,
                f64::from(s) / 2.0,
                f64::from(h),
                f64::from(le),
            );
        let expect = f64::from(kd) / std::f64::consts::PI * e;
        within_4_se("quad light", mis, mean, se, expect);

        // (iii) Both kinds at once, of unequal power: the quad (power 4)
        // and an off-axis sphere of radius 0.2 and radiance 25 (power
        // 25·4π·0.04 ≈ 12.6) at c = (1, 1.2, 0.5), which neither hides
        // the other from the origin (20° apart, the sphere 7° wide):
        // E = E_quad + π·Le·(r/D)²·cos θ with D = |c|, cos θ = c_y / D.
        // A light choice whose pmf and cdf disagree, or that weighs the
        // emitters equally, biases this (it is what single-emitter scenes
        // cannot see).
        let (rs, les, c) = (0.2f32, 25.0f32, Vec3::new(1.0, 1.2, 0.5));
        let bulb =
            Material::cook_torrance(Vec3::ZERO, Vec3::ZERO, 1.0).with_emission(Vec3::splat(les));
        let scene = Scene::new(
            looking_down_at_origin(),
            vec![
                ("floor".into(), floor),
                ("light".into(), light),
                ("bulb".into(), bulb),
            ],
            vec![Sphere {
                center: c.into(),
                radius: rs,
                material: 2,
                ..Default::default()
            }],
            floor_and_quad,
            vec![],
        )
        .unwrap();
        assert_eq!(scene.lights().lights.len(), 3);
        let film = render(&scene, &settings, 4, 4, 4096);
        let (mean, se) = image_mean(&film);
        let d = f64::from(c.length());
        let e_sphere = std::f64::consts::PI
            * f64::from(les)
            * (f64::from(rs) / d).powi(2)
            * (f64::from(c.y) / d);
        let expect = f64::from(kd) / std::f64::consts::PI * (e + e_sphere);
        within_4_se("quad + sphere", mis, mean, se, expect);
    }
}

const W: u32 = 48;
const H: u32 = 48;
const SPP: u32 = 256;

fn mirrors_films() -> (Scene, Vec<(MisMode, Film)>) {
    let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let films = MisMode::ALL
        .iter()
        .enumerate()
        .map(|(k, &mis)| {
            (
                mis,
                render(
                    &scene,
                    &TraceSettings {
                        mis,
                        seed: 100 + k as u32,
                        ..Default::default()
                    },
                    W,
                    H,
                    SPP,
                ),
            )
        })
        .collect();
    (scene, films)
}

/// Pixels whose primary ray (through the centre) hits one of `materials`.
fn region(scene: &Scene, materials: &[&str]) -> Vec<usize> {
    let ids: Vec<u32> = materials
        .iter()
        .map(|m| scene.material_index(m).unwrap() as u32)
        .collect();
    pixels_where(scene, W as usize, H as usize, |ray| {
        scene
            .intersect(ray, 0.0, f32::INFINITY)
            .is_some_and(|hit| ids.contains(&scene.surface(ray, &hit).material))
    })
}

/// All four modes estimate the same image: 8×8-block means agree with the
/// power heuristic's within 4 combined standard errors in ≥ 97% of blocks
/// and within 8 everywhere (equal weights are heavy-tailed, so their
/// variance estimate is itself noisy), and the overall means within 4σ.
/// Meanwhile balance and power have lower variance than equal weights on
/// the reflective sphere and table, as the chapter shows.
#[test]
fn mis_modes_agree_in_mean_and_differ_in_variance() {
    let (scene, films) = mirrors_films();
    let power = &films[3].1;
    let blocks = |f: &Film| -> Vec<(f64, f64)> {
        let (m, v) = (f.mean(), f.variance_of_mean());
        let mut out = Vec::new();
        for by in 0..(H / 8) as usize {
            for bx in 0..(W / 8) as usize {
                let (mut s, mut var) = (0.0, 0.0);
                for y in by * 8..by * 8 + 8 {
                    for x in bx * 8..bx * 8 + 8 {
                        let i = y * W as usize + x;
                        s += f64::from(m[i][1]);
                        var += f64::from(v[i][1]);
                    }
                }
                out.push((s / 64.0, var.sqrt() / 64.0));
            }
        }
        out
    };
    let pb = blocks(power);
    for (mis, film) in &films[..3] {
        let b = blocks(film);
        let z: Vec<f64> = b
            .iter()
            .zip(&pb)
            .map(|(a, p)| (a.0 - p.0).abs() / (a.1 * a.1 + p.1 * p.1).sqrt())
            .collect();
        let within = z.iter().filter(|&&z| z < 4.0).count() as f64 / z.len() as f64;
        let worst = z.iter().cloned().fold(0.0, f64::max);
        assert!(
            within >= 0.97 && worst < 8.0,
            "mis {} vs power: {:.0}% of blocks within 4σ, worst {worst:.1}σ",
            mis.name(),
            100.0 * within
        );
        let (ma, sa) = image_mean(film);
        let (mp, sp) = image_mean(power);
        let zt = (ma - mp).abs() / (sa * sa + sp * sp).sqrt();
        assert!(
            zt < 4.0,
            "mis {}: image mean {ma:.5} vs power {mp:.5} ({zt:.1}σ)",
            mis.name()
        );
    }
    let glossy = region(&scene, &["metal", "table"]);
    assert!(
        glossy.len() > 100,
        "the sphere and table cover {} pixels",
        glossy.len()
    );
    let region_var = |f: &Film| -> f64 {
        let v = f.variance_of_mean();
        glossy
            .iter()
            .map(|&i| v[i].iter().map(|&c| f64::from(c)).sum::<f64>())
            .sum::<f64>()
            / glossy.len() as f64
    };
    let (ve, vb, vp) = (
        region_var(&films[1].1),
        region_var(&films[2].1),
        region_var(&films[3].1),
    );
    eprintln!("variance on sphere+table: equal {ve:.3e}, balance {vb:.3e}, power {vp:.3e}");
    assert!(
        vb < ve && vp < ve,
        "variance: equal {ve:.3e}, balance {vb:.3e}, power {vp:.3e}"
    );
}

#[test]
fn same_seed_is_bit_identical_and_another_differs() {
    let scene = load_scene("two-spheres", &LoadOptions::default()).unwrap();
    let s = TraceSettings {
        seed: 5,
        ..Default::default()
    };
    let a = render(&scene, &s, 24, 24, 4);
    let b = render(&scene, &s, 24, 24, 4);
    assert_eq!(a.sum, b.sum, "same seed, different image");
    let c = render(&scene, &TraceSettings { seed: 6, ..s }, 24, 24, 4);
    assert_ne!(a.sum, c.sum, "different seeds gave the same image");
}

/// The environment furnace: a convex diffuse sphere (Kd = (0.8, 0.5, 0.2))
/// under a constant coloured environment L = (1, 2, 0.5) sees only the
/// environment, so every pixel it covers converges to Kd·L exactly and
/// every other pixel shows L itself, in every MIS mode (the environment is
/// then the only light: next-event samples and escaped BRDF rays weigh
/// each other). The mean over the covered pixels, per channel, must lie
/// within 4 standard errors of Kd·L (12 channel × mode cases; measured
/// |t| ≤ 0.5 here). Dropping the escaped ray's MIS weight, or the light
/// sample's, biases the mean by up to 2× and fails at once.
#[test]
fn environment_furnace_shows_kd_times_l() {
    let kd = Vec3::new(0.8, 0.5, 0.2);
    let l = Vec3::new(1.0, 2.0, 0.5);
    let toml = format!(
        "[camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 30\n\
         [environment]\nradiance = [{}, {}, {}]\n\
         [materials.ball]\nkd = [{}, {}, {}]\n\
         [[spheres]]\ncenter = [0, 0, 0]\nradius = 0.5\nmaterial = \"ball\"\n",
        l.x, l.y, l.z, kd.x, kd.y, kd.z
    );
    let scene = glint_core::io::scene_from_toml(&toml, "furnace", &glint_core::io::Source::Builtin)
        .expect("scene");
    assert!(scene.environment().is_some() && scene.lights().lights.len() == 1);
    let (w, h) = (32usize, 32usize);
    for mis in MisMode::ALL {
        let s = TraceSettings {
            mis,
            seed: 31,
            ..Default::default()
        };
        let film = render(&scene, &s, w as u32, h as u32, 64);
        let (m, v) = (film.mean(), film.variance_of_mean());
        // Pixels whose centre ray passes within 0.4 of the centre: well
        // inside the sphere's rim (rim pixels mix sphere and background).
        let covered = pixels_where(&scene, w, h, |ray| {
            (ray.origin + ray.dir * (-ray.origin.dot(ray.dir))).length() < 0.4
        });
        assert!(covered.len() > 100, "{} covered pixels", covered.len());
        // A corner pixel sees the environment alone: exactly L.
        assert_eq!(m[0], l.to_array(), "{mis:?}: a background pixel is L");
        for ch in 0..3 {
            let n = covered.len() as f64;
            let mean = covered.iter().map(|&i| f64::from(m[i][ch])).sum::<f64>() / n;
            // Without light sampling a Lambertian's BRDF sample weighs Kd
            // exactly, so the variance is 0: allow float rounding there.
            let se =
                ((covered.iter().map(|&i| f64::from(v[i][ch])).sum::<f64>()).sqrt() / n).max(1e-6);
            let want = f64::from(kd[ch] * l[ch]);
            let t = (mean - want) / se;
            eprintln!("{mis:?} ch {ch}: {mean:.5} vs {want:.5}, t = {t:.2}");
            assert!(
                t.abs() < 4.0,
                "{mis:?} channel {ch}: {mean} vs Kd·L = {want} (t = {t:.1})"
            );
        }
    }
}

/// The glass furnace on the CPU: `support::check_glass_furnace` says what
/// it measures and why its bounds are what they are.
#[test]
fn glass_furnace_shows_the_environment_through_a_clear_sphere() {
    for (alpha, spp) in GLASS_FURNACES {
        let scene = glass_furnace(alpha);
        let film = render(&scene, &glass_settings(), GLASS_W, GLASS_W, spp);
        if let Err(e) = check_glass_furnace(&scene, &film, alpha) {
            panic!("{e}");
        }
    }
}

/// The slab's closed form on the CPU (`support::check_slab`).
#[test]
fn smooth_slab_transmits_its_closed_form() {
    let scene = glass_scene("slab.toml", &[]);
    let film = render(&scene, &glass_settings(), SLAB_W, SLAB_W, SLAB_SPP);
    if let Err(e) = check_slab(&film) {
        panic!("{e}");
    }
}

/// Punctual lights against their closed forms at the origin of a coloured
/// diffuse plane (Kd = (0.8, 0.5, 0.2)), `L_out = Kd/π · E`:
/// - a point light of intensity I at c: `E = I·cos θ / |c|²`, cos θ = c_y/|c|;
/// - a directional light of illuminance E travelling along d: `E·(−d_y)`;
/// - a spot 1 m above the origin (inner 20°, outer 30°) tilted by θ from
///   straight down: full intensity at θ = 10°, `I·t²` at θ = 25° with
///   `t = (cos 25° − cos 30°)/(cos 20° − cos 30°)`, nothing at θ = 35°
///   (the extension's falloff; the cone edges);
/// - all of them with a quad emitter, of unequal power, at once.
///
/// A single delta light is deterministic: the closed form is taken at the
/// point the shadow ray leaves from (lifted by RAY_EPS), and the pixel's
/// only variation is its 0.2° footprint (±1.7 mm, whose first-order change
/// cancels over the symmetric footprint); measured ≤ 1.4e-5 relative over
/// seeds 1–6, so the bound is 5e-5, in every MIS mode. Between the spot's
/// cones the falloff is steep (d ln t²/dθ = 21 per radian at 25°), so E
/// varies by ±3.7% across the footprint and 256 jittered samples average
/// it to ≤ 3.5e-4 (measured, seeds 1–6): bound 2e-3 there (with MIS off, the delta is still
/// light-sampled: BRDF rays never hit it). The mix selects one light per
/// sample and is held to 4 standard errors. An inverse-square law with the
/// wrong power, a missing cos θ, a spot falloff that is linear or ignores a
/// cone, or a delta weighted by MIS fails these.
#[test]
fn punctual_lights_match_closed_forms() {
    use glint_core::light::PunctualLight;
    let kd = Vec3::new(0.8, 0.5, 0.2);
    let floor = Material::cook_torrance(kd, Vec3::ZERO, 1.0);
    // A 4 × 4 plane: the scene's bounding radius (2.9) sets a directional
    // light's power, and so its share of the light choice in the mix.
    let plane = quad(Vec3::new(-2.0, 0.0, -2.0), Vec3::Z * 4.0, Vec3::X * 4.0, 0);
    let scene_with = |lights: Vec<PunctualLight>, extra: Vec<Triangle>| {
        let mut tris = plane.to_vec();
        tris.extend(extra);
        let lamp = Material::cook_torrance(Vec3::ZERO, Vec3::ZERO, 1.0)
            .with_emission(Vec3::new(4.0, 3.0, 2.0));
        Scene::build(SceneParts {
            materials: vec![("floor".into(), floor), ("lamp".into(), lamp)],
            triangles: tris,
            punctual_lights: lights,
            ..SceneParts::new(looking_down_at_origin())
        })
        .unwrap()
    };
    let pi = std::f64::consts::PI;
    // Shadow rays leave from the point lifted by RAY_EPS along the normal.
    let eps = f64::from(glint_core::integrator::RAY_EPS);
    let c = Vec3::new(0.6, 1.5, -0.3);
    let intensity = Vec3::new(3.0, 2.0, 1.0);
    let point = PunctualLight::point(c, intensity);
    let cl = c.as_dvec3() - glam::DVec3::Y * eps;
    let e_point = intensity.as_dvec3() * (cl.y / cl.length().powi(3));
    let d = Vec3::new(-0.3, -1.0, 0.2).normalize();
    let illuminance = Vec3::new(2.0, 1.0, 0.5);
    let directional = PunctualLight::directional(d, illuminance);
    let e_directional = illuminance.as_dvec3() * f64::from(-d.y);
    let (inner, outer) = (20f32.to_radians(), 30f32.to_radians());
    let spot_tilted = |deg: f32| {
        let t = deg.to_radians();
        let axis = Vec3::new(t.sin(), -t.cos(), 0.0);
        PunctualLight::spot(Vec3::Y, axis, intensity, inner, outer)
    };
    let t25 = (f64::from(25f32.to_radians().cos()) - f64::from(outer.cos()))
        / (f64::from(inner.cos()) - f64::from(outer.cos()));
    let singles = [
        ("point", point, e_point, 5e-5),
        ("directional", directional, e_directional, 5e-5),
        (
            "spot inside the inner cone",
            spot_tilted(10.0),
            intensity.as_dvec3() / (1.0 - eps).powi(2),
            5e-5,
        ),
        (
            "spot between the cones",
            spot_tilted(25.0),
            intensity.as_dvec3() * (t25 * t25 / (1.0 - eps).powi(2)),
            2e-3,
        ),
        (
            "spot outside the outer cone",
            spot_tilted(35.0),
            glam::DVec3::ZERO,
            0.0,
        ),
    ];
    for mis in MisMode::ALL {
        let settings = TraceSettings {
            mis,
            seed: 5,
            ..Default::default()
        };
        for (what, light, e, bound) in singles {
            let film = render(&scene_with(vec![light], vec![]), &settings, 4, 4, 16);
            for (ch, (mean, _)) in channel_means(&film).into_iter().enumerate() {
                let want = f64::from(kd[ch]) / pi * e[ch];
                let rel = (mean - want).abs() / want.max(1e-30);
                eprintln!(
                    "{what}, mis {}, ch {ch}: {mean:.6} vs {want:.6} ({rel:.1e})",
                    mis.name()
                );
                assert!(
                    rel < bound || (want == 0.0 && mean == 0.0),
                    "{what}, mis {}, channel {ch}: {mean} vs Kd/π·E = {want}",
                    mis.name()
                );
            }
        }
        // Everything at once, with a quad emitter of radiance (4, 3, 2),
        // side 1 at height 2 centred above the origin (four corner
        // rectangles, as in direct_lighting_matches_closed_forms).
        let lamp = quad(Vec3::new(-0.5, 2.0, -0.5), Vec3::X, Vec3::Z, 1).to_vec();
        let mixed = scene_with(vec![point, directional, spot_tilted(25.0)], lamp);
        assert_eq!(mixed.lights().lights.len(), 5);
        let film = render(&mixed, &settings, 4, 4, 4096);
        for (ch, (mean, se)) in channel_means(&film).into_iter().enumerate() {
            let le = [4.0, 3.0, 2.0][ch];
            let e_quad = 4.0 * irradiance_corner(0.5, 0.5, 2.0, le);
            let e_spot = f64::from(intensity[ch]) * t25 * t25 / (1.0 - eps).powi(2);
            let e = e_point[ch] + e_directional[ch] + e_spot + e_quad;
            within_4_se(
                &format!("punctual + quad, ch {ch}"),
                mis,
                mean,
                se,
                f64::from(kd[ch]) / pi * e,
            );
        }
    }
}

/// The near-mirror rule (`TraceSettings::near_mirror_alpha`) is unbiased:
/// on the mirrors room, skipping light sampling at the α = 5000 metal
/// sphere (Kd = 0) leaves the sphere's mean radiance, and the whole
/// image's, within 4 combined standard errors of always sampling (two
/// independent seeds). It does change the estimator there (the sphere's
/// pixels differ), and nowhere else it applies: the rule is off for
/// materials with a diffuse lobe, so the walls agree to within noise too.
/// Dropping the emission a skipped vertex's BRDF ray hits (weight 0
/// instead of 1) fails at 28σ. Weighting it by MIS instead of 1 is a bias
/// this test cannot see (measured z = −1.4): at α = 5000 the BRDF's pdf
/// towards the lamp dwarfs the light sampler's, so that weight is ≈ 1,
/// which is why the rule costs no variance there.
#[test]
fn the_near_mirror_rule_is_unbiased() {
    let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let metal = scene.material_index("metal").unwrap();
    assert_eq!(
        scene.materials()[metal]
            .model
            .as_cook_torrance()
            .unwrap()
            .kd,
        Vec3::ZERO
    );
    let film = |rule: f32, seed: u32| {
        let s = TraceSettings {
            seed,
            near_mirror_alpha: rule,
            ..Default::default()
        };
        render(&scene, &s, W, H, SPP)
    };
    let (on, off) = (film(1000.0, 31), film(0.0, 32));
    let sphere = region(&scene, &["metal"]);
    assert!(sphere.len() > 50, "{} sphere pixels", sphere.len());
    let all: Vec<usize> = (0..(W * H) as usize).collect();
    for (what, pixels) in [("sphere", &sphere), ("image", &all)] {
        let stats = |f: &Film| {
            let (m, v) = (f.mean(), f.variance_of_mean());
            let n = pixels.len() as f64;
            let mean = pixels.iter().map(|&i| f64::from(m[i][1])).sum::<f64>() / n;
            let var = pixels.iter().map(|&i| f64::from(v[i][1])).sum::<f64>() / (n * n);
            (mean, var)
        };
        let ((a, va), (b, vb)) = (stats(&on), stats(&off));
        let z = (a - b) / (va + vb).sqrt();
        eprintln!("{what}: rule {a:.5} vs always {b:.5} (z = {z:.2})");
        assert!(z.abs() < 4.0, "{what}: the rule moves the mean by {z:.1}σ");
    }
    let (mo, mf) = (on.mean(), off.mean());
    assert!(
        sphere.iter().any(|&i| mo[i] != mf[i]),
        "the rule changed nothing on the sphere"
    );
}

/// `tests/data/single-sided/single-sided.gltf` (its `make.py` says what it
/// holds) under a constant environment L, scene `index`.
fn single_sided(index: usize, l: Vec3) -> Scene {
    let path = &test_data("single-sided/single-sided.gltf");
    load_scene(
        path,
        &LoadOptions {
            environment: glint_core::io::EnvironmentChoice::Replace(
                glint_core::light::Environment::constant(l),
            ),
            scene: Some(index),
            ..LoadOptions::default()
        },
    )
    .unwrap()
}

/// The pixels of a `w × h` image whose ray through the centre first meets
/// material `name`, back faces included.
fn first_hits(scene: &Scene, w: usize, h: usize, name: &str) -> Vec<usize> {
    let id = scene.material_index(name).unwrap() as u32;
    pixels_where(scene, w, h, |ray| {
        scene
            .intersect(ray, 0.0, f32::INFINITY)
            .is_some_and(|hit| scene.surface(ray, &hit).material == id)
    })
}

/// glTF's back-face culling (`doubleSided: false`) for what the viewer
/// sees, and only that. Against closed forms under a constant environment
/// L and Lambertian quads of Kd = (0.8, 0.5, 0.2):
/// - a camera ray through the back of a single-sided quad passes it and
///   sees the environment: exactly L, every sample; through the back of
///   a double-sided one it sees the quad, lit by the whole hemisphere
///   behind it: Kd·L (within 4 standard errors);
/// - rays from surfaces see back faces: a floor under a single-sided roof
///   whose back faces it is lit only through the 1-in-20 gap at the
///   horizon, under 10% of the Kd·L it would show if the roof let light
///   through (measured 2.0%).
///
/// Culling every ray, or none, fails one half; the loader's flag
/// (`camera_culls_back` on the single-sided materials' triangles only) is
/// checked first.
#[test]
fn camera_rays_pass_the_back_of_single_sided_faces_and_light_does_not() {
    let kd = Vec3::new(0.8, 0.5, 0.2);
    let l = Vec3::new(0.2, 0.3, 0.4);
    let window = single_sided(0, l);
    for t in window.triangles().triangles() {
        let name = &window.material_names()[t.material as usize];
        assert_eq!(t.camera_culls_back, u32::from(name == "window"), "{name}");
    }
    let (w, h) = (24usize, 24usize);
    for mis in [MisMode::Power, MisMode::None] {
        let s = TraceSettings {
            mis,
            seed: 5,
            ..Default::default()
        };
        let film = render(&window, &s, w as u32, h as u32, 64);
        let (m, v) = (film.mean(), film.variance_of_mean());
        for (name, culled) in [("window", true), ("wall", false)] {
            let px = first_hits(&window, w, h, name);
            assert!(px.len() > 20, "{name}: {} pixels", px.len());
            for ch in 0..3 {
                let n = px.len() as f64;
                let mean = px.iter().map(|&i| f64::from(m[i][ch])).sum::<f64>() / n;
                if culled {
                    assert!(
                        px.iter().all(|&i| m[i][ch] == l[ch]),
                        "{mis:?}: through the window's back: {mean} vs L = {}",
                        l[ch]
                    );
                } else {
                    let se =
                        (px.iter().map(|&i| f64::from(v[i][ch])).sum::<f64>().sqrt() / n).max(1e-6);
                    let want = f64::from(kd[ch] * l[ch]);
                    assert!(
                        ((mean - want) / se).abs() < 4.0,
                        "{mis:?}: the wall's back, channel {ch}: {mean} ± {se} vs Kd·L = {want}"
                    );
                }
            }
        }
    }
    let roof = single_sided(1, l);
    let s = TraceSettings {
        seed: 6,
        ..Default::default()
    };
    let film = render(&roof, &s, 16, 16, 64);
    let floor = first_hits(&roof, 16, 16, "floor");
    assert_eq!(floor.len(), 16 * 16, "the camera sees only the floor");
    let m = film.mean();
    let mean = floor.iter().map(|&i| f64::from(m[i][1])).sum::<f64>() / floor.len() as f64;
    let open = f64::from(kd.y * l.y);
    eprintln!(
        "floor under the roof: {mean:.5} ({:.1}% of Kd·L)",
        100.0 * mean / open
    );
    assert!(
        mean < 0.1 * open,
        "the roof let light through: {mean} vs {open}"
    );
}

/// The pixels of a `w × h` image all of whose footprint (the centre and
/// the four corners) first meets material `name`, whatever its coverage.
fn covered_by(scene: &Scene, w: usize, h: usize, name: &str) -> Vec<usize> {
    let id = scene.material_index(name).unwrap() as u32;
    let aspect = w as f32 / h as f32;
    (0..w * h)
        .filter(|&i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            [(0.5, 0.5), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                .iter()
                .all(|&(dx, dy)| {
                    let ray = scene
                        .camera()
                        .ray((x + dx) / w as f32, (y + dy) / h as f32, aspect);
                    scene
                        .nearest_hit(&ray, 0.0, f32::INFINITY)
                        .is_some_and(|hit| scene.surface(&ray, &hit).material == id)
                })
        })
        .collect()
}

/// glTF's `alphaMode` against closed forms (`tests/data/alpha`, its
/// `make.py` says what it holds): an emitter of radiance Le seen through
/// black quads that reflect nothing shows
/// - through BLEND alpha 0.3: (1 − 0.3)·Le in expectation (each sample is
///   Le or 0; within 4 standard errors of the region's mean);
/// - through MASK alpha 0.4 (under the cutoff 0.5): Le, every sample;
/// - through MASK alpha 0.6: 0, every sample;
///
/// and the MASK alpha 0.2 emitter, which no ray meets, is no light. An
/// alpha ignored, a blend met with probability 1 − α, a cutoff compared
/// the wrong way or an invisible emitter left in the light set fails.
#[test]
fn alpha_modes_show_what_the_spec_says() {
    let path = &test_data("alpha/alpha.gltf");
    let opts = LoadOptions::own_light();
    let scene = load_scene(path, &opts).unwrap();
    let le = Vec3::new(1.0, 0.8, 0.6) * 2.0;
    assert_eq!(
        scene.lights().lights.len(),
        2,
        "the emitter's two triangles"
    );
    let (w, h) = (32usize, 32usize);
    for mis in [MisMode::Power, MisMode::None] {
        let s = TraceSettings {
            mis,
            seed: 8,
            ..Default::default()
        };
        let film = render(&scene, &s, w as u32, h as u32, 64);
        let (m, v) = (film.mean(), film.variance_of_mean());
        for (name, transmitted) in [("blend", 0.7f32), ("mask-off", 1.0), ("mask-on", 0.0)] {
            let px = covered_by(&scene, w, h, name);
            assert!(px.len() > 20, "{name}: {} pixels", px.len());
            for ch in 0..3 {
                let want = transmitted * le[ch];
                if name == "blend" {
                    let n = px.len() as f64;
                    let mean = px.iter().map(|&i| f64::from(m[i][ch])).sum::<f64>() / n;
                    let se = px.iter().map(|&i| f64::from(v[i][ch])).sum::<f64>().sqrt() / n;
                    eprintln!("{mis:?} blend ch {ch}: {mean:.4} ± {se:.4} vs {want}");
                    assert!(
                        ((mean - f64::from(want)) / se).abs() < 4.0,
                        "{mis:?} blend, channel {ch}: {mean} ± {se} vs {want}"
                    );
                } else {
                    assert!(
                        px.iter().all(|&i| m[i][ch] == want),
                        "{mis:?} {name}, channel {ch}: not {want} everywhere"
                    );
                }
            }
        }
    }
}

/// glTF's `COLOR_0` against closed forms (`tests/data/vertex-colors`, its
/// `make.py` says what it holds), under a constant environment L:
/// - a white-textured Lambertian quad whose vertex colour is c shows
///   Kd·L with Kd = c (base colour factor × texel × COLOR_0), within 4
///   standard errors per channel (with MIS off, a Lambertian's BRDF
///   sample weighs Kd exactly: the floor of 1e-6 allows its rounding);
/// - a MASK quad whose vertex alpha 0.3 is under the cutoff is never met:
///   exactly L, every sample.
///
/// Ignoring the colours shows the quad white (Kd·L with Kd = 1) and the
/// masked quad opaque; both fail.
#[test]
fn vertex_colours_multiply_the_base_colour_and_alpha() {
    let path = &test_data("vertex-colors/vertex-colors.gltf");
    let l = Vec3::new(0.5, 0.4, 0.3);
    let opts = LoadOptions {
        environment: glint_core::io::EnvironmentChoice::Replace(
            glint_core::light::Environment::constant(l),
        ),
        ..LoadOptions::default()
    };
    let scene = load_scene(path, &opts).unwrap();
    assert!(!scene.triangle_colors().is_empty(), "COLOR_0 is read");
    let c = Vec3::new(0.2, 0.6, 0.9);
    let (w, h) = (32usize, 32usize);
    for mis in [MisMode::Power, MisMode::None] {
        let s = TraceSettings {
            mis,
            seed: 12,
            ..Default::default()
        };
        let film = render(&scene, &s, w as u32, h as u32, 64);
        let (m, v) = (film.mean(), film.variance_of_mean());
        let tinted = covered_by(&scene, w, h, "tinted");
        let cut = covered_by(&scene, w, h, "cut");
        assert!(tinted.len() > 20 && cut.len() > 20);
        for ch in 0..3 {
            let n = tinted.len() as f64;
            let mean = tinted.iter().map(|&i| f64::from(m[i][ch])).sum::<f64>() / n;
            let se = (tinted
                .iter()
                .map(|&i| f64::from(v[i][ch]))
                .sum::<f64>()
                .sqrt()
                / n)
                .max(1e-6);
            let want = f64::from(c[ch] * l[ch]);
            assert!(
                ((mean - want) / se).abs() < 4.0,
                "{mis:?} tinted, channel {ch}: {mean} ± {se} vs c·L = {want}"
            );
            assert!(
                cut.iter().all(|&i| m[i][ch] == l[ch]),
                "{mis:?}: the masked quad, channel {ch}, is not L everywhere"
            );
        }
    }
}

/// Instancing stores a mesh drawn many times once, and draws what
/// flattening every draw into world-space triangles draws: SimpleInstancing
/// (125 rotated and scaled instances of one 12-triangle cube,
/// `EXT_mesh_gpu_instancing`) and NegativeScaleTest (meshes drawn both as
/// they are and mirrored, whose winding, culling and normals flip). The
/// same seeds trace the same paths except where a ray's rounding differs
/// between the instance's frame and the world, so the images are the same
/// pixel for pixel but for a few percent of pixels whose paths part
/// (measured at 4 spp: 91% and 98% of channels identical, the rest by
/// rounding; the image means agree to 2e-9 and 8e-10 relative, held to
/// 1e-4, which a few paths that part still meet).
/// A normal taken through the wrong matrix, a mirrored mesh wound the
/// flattened way, or an instance transform applied in the wrong order
/// changes most pixels and fails.
#[test]
fn instanced_meshes_render_as_their_flattened_copies() {
    for (name, instances, stored) in [
        ("SimpleInstancing", 125, 12),
        ("NegativeScaleTest", 6, 7724),
    ] {
        let path = format!(
            "{}/../../tests/data/gltf/{name}/{name}.gltf",
            env!("CARGO_MANIFEST_DIR")
        );
        let always = LoadOptions {
            instancing: Instancing::Always,
            ..LoadOptions::default()
        };
        let inst = load_scene(&path, &always).unwrap();
        let flat_opts = LoadOptions {
            instancing: Instancing::Never,
            ..LoadOptions::default()
        };
        let flat = load_scene(&path, &flat_opts).unwrap();
        assert_eq!(
            inst.instances().map(|i| i.instances.len()),
            Some(instances),
            "{name}"
        );
        assert_eq!(inst.triangles().len(), stored, "{name}: triangles stored");
        assert!(flat.instances().is_none());
        assert_eq!(
            inst.drawn_triangles(),
            flat.triangles().len() as u64,
            "{name}"
        );
        assert_eq!(
            inst.camera(),
            flat.camera(),
            "{name}: the same bounds frame both"
        );
        let s = TraceSettings::default();
        let (w, h) = (64, 48);
        let a = render(&inst, &s, w, h, 4).mean();
        let b = render(&flat, &s, w, h, 4).mean();
        let channels = a.len() * 3;
        let same = a
            .iter()
            .flatten()
            .zip(b.iter().flatten())
            .filter(|(x, y)| x == y)
            .count();
        let total = |m: &[[f32; 3]]| m.iter().flatten().map(|&x| f64::from(x)).sum::<f64>();
        let rel = (total(&a) - total(&b)).abs() / total(&b);
        eprintln!(
            "{name}: {same} of {channels} channels identical, means differ by {rel:.2e} relative"
        );
        assert!(
            same as f64 >= 0.8 * channels as f64,
            "{name}: {same} of {channels}"
        );
        assert!(rel < 1e-4, "{name}: means differ by {rel}");
    }
}

/// Khronos's AlphaBlendModeTest, judged as its README says: each MASK bar
/// (cutoff 0.25, the default 0.5 and 0.75) is cut where its green arrow
/// points, the arrows being geometry the asset's author placed (the
/// `GreenArrows` mesh: a triangle beside each bar, symmetric about its
/// tip, so that its vertices' mean height is the tip's). Camera rays straight at each bar's centre line,
/// 1 mm apart, meet the bar below the cut and pass through it above; the
/// highest that meets it must lie within 1.5 cm of the arrow (measured:
/// within 0.4 cm, about one texel of the 1.87 m bar's alpha ramp plus
/// the arrow's own asymmetry). A cutoff compared the wrong way keeps the
/// top of the bar and loses the bottom; an alpha from the wrong channel or
/// UV set, or a cutoff ignored, moves or removes the cut.
#[test]
fn alpha_blend_mode_test_cuts_at_its_arrows() {
    use glint_core::ray::{HitKind, Ray};
    let path = &test_data("gltf/AlphaBlendModeTest/AlphaBlendModeTest.gltf");
    let scene = load_scene(path, &LoadOptions::default()).unwrap();
    let material = |name: &str| scene.material_index(name).unwrap() as u32;
    let opaque = material("MatOpaque");
    for (name, x) in [
        ("MatCutoff25", 0.0f32),
        ("MatCutoffDefault", 1.5),
        ("MatCutoff75", 3.0),
    ] {
        let bar = material(name);
        // The arrow beside this bar: opaque triangles in the arrows' plane
        // (z = 0.005) just to the bar's right (its tip 5 cm from the bar's
        // edge, pointing at it).
        let arrow: Vec<Vec3> = scene
            .triangles()
            .triangles()
            .filter(|t| t.material == opaque)
            .map(|t| t.vertices())
            .filter(|v| {
                v.iter()
                    .all(|p| (p.z - 0.005).abs() < 1e-3 && p.x > x + 0.4 && p.x < x + 1.0)
            })
            .flatten()
            .collect();
        assert!(!arrow.is_empty(), "{name}: its arrow");
        let arrow_y = arrow.iter().map(|p| p.y).sum::<f32>() / arrow.len() as f32;
        let meets = |y: f32| {
            let ray = Ray {
                origin: Vec3::new(x, y, 5.0),
                dir: Vec3::NEG_Z,
            };
            scene.intersect_camera_ray(&ray).is_some_and(|h| {
                matches!(h.kind, HitKind::Triangle(i) if scene.triangles().faces[i as usize].material == bar)
            })
        };
        let heights: Vec<f32> = (0..1870).map(|k| 0.1 + 0.001 * k as f32).collect();
        let met: Vec<bool> = heights.iter().map(|&y| meets(y)).collect();
        // The bar's ramp: the longest run of heights that meet it (a
        // label strip at its top is opaque too, and its foot is a label).
        let (mut best, mut start) = ((0.0f32, 0.0f32), None);
        for (k, (&y, &m)) in heights.iter().zip(&met).enumerate() {
            match (m, start) {
                (true, None) => start = Some(y),
                (false, Some(y0)) => {
                    if heights[k - 1] - y0 > best.1 - best.0 {
                        best = (y0, heights[k - 1]);
                    }
                    start = None;
                }
                _ => {}
            }
        }
        let (foot, top) = best;
        let cut = (top - arrow_y).abs();
        eprintln!(
            "{name}: met from y = {foot:.4} to {top:.4}, its arrow at {arrow_y:.4} ({cut:.4} apart)"
        );
        assert!(top - foot > 0.3, "{name}: the bar is {foot}..{top}");
        assert!(cut < 0.015, "{name}: cut at {top}, the arrow at {arrow_y}");
    }
}
