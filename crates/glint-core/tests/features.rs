//! The denoiser's features (`integrator::Features`): the albedo and
//! normal at a path's first non-specular vertex, against what they must be
//! where that is known exactly or in the mean, and the radiance untouched.

use glint_core::brdf::directional_albedo;
use glint_core::film::{FeatureFilms, Film};
use glint_core::integrator::TraceSettings;
use glint_core::io::{LoadOptions, Source, load_scene, scene_from_toml};
use glint_core::progressive::{CpuRenderer, Progressive, render};
use glint_core::scene::Scene;

mod support;
use support::{glass_scene, glass_settings};

/// A wall of `material` (TOML fields) filling an orthographic camera's
/// view along its normal +Z, under a grey environment.
fn wall(material: &str) -> Scene {
    let toml = format!(
        r#"
[camera]
position = [0.0, 0.0, 3.0]
look_at = [0.0, 0.0, 0.0]
yfov_deg = 30.0
ortho_half_height = 0.5

[environment]
radiance = [0.5, 0.5, 0.5]

[materials.wall]
{material}

[[boxes]]
min = [-4.0, -4.0, -0.5]
max = [4.0, 4.0, 0.0]
material = "wall"
"#
    );
    scene_from_toml(&toml, "wall.toml", &Source::Builtin).expect("the wall")
}

fn features(scene: &Scene, s: &TraceSettings, w: u32, spp: u32) -> (Film, FeatureFilms) {
    let mut r = CpuRenderer::with_features(scene, s, w, w);
    for _ in 0..spp {
        r.add_pass();
    }
    let f = Progressive::features(&r).unwrap().expect("kept");
    (r.into_film(), f)
}

/// Keeping the features changes no random number of the radiance: the
/// film equals `render`'s bit for bit (the chapter's room: glossy, mirror
/// and diffuse vertices, a lamp).
#[test]
fn features_leave_the_radiance_as_it_is() {
    let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let s = TraceSettings::default();
    let (film, f) = features(&scene, &s, 24, 3);
    let want = render(&scene, &s, 24, 24, 3);
    assert!(film.sum == want.sum && film.sum_sq == want.sum_sq);
    assert_eq!(f.albedo.passes, 3);
    assert!(f.albedo.sum.iter().any(|a| a != &[0.0; 3]));
}

/// A Lambertian wall (Ks = 0: the diffuse lobe drawn with probability 1,
/// weight `f·cos/pdf = Kd`): every sample's albedo is Kd to f32 rounding
/// (the weight's (Kd/π)·cos/(cos/π) is within 1 ulp: 1e-7 here) and its
/// normal the wall's, +Z. A feature taken after the sample's weight was
/// applied to the throughput, or at the camera's side of the normal, fails.
#[test]
fn a_diffuse_walls_features_are_its_kd_and_normal() {
    let scene = wall("kd = [0.8, 0.4, 0.2]\nks = [0.0, 0.0, 0.0]\nalpha = 1.0");
    let (_, f) = features(&scene, &TraceSettings::default(), 16, 2);
    for (a, n) in f.albedo.mean().iter().zip(f.normal.mean()) {
        let kd = [0.8f32, 0.4, 0.2];
        assert!((0..3).all(|c| (a[c] - kd[c]).abs() <= 1e-7), "albedo {a:?}");
        assert_eq!(n, [0.0, 0.0, 1.0]);
    }
}

/// A glossy coloured wall seen along its normal: the mean albedo is the
/// directional albedo ρ(0°) that `glint brdf` measures, within 4σ of the
/// sum of both estimates' standard errors (their noise; measured:
/// −0.45σ, −0.52σ, +0.19σ). A weight missing its lobe
/// probability (the mixture's pdf) is off by a factor of two.
#[test]
fn a_glossy_walls_albedo_converges_to_its_directional_albedo() {
    let scene = wall("kd = [0.5, 0.3, 0.1]\nks = [0.4, 0.3, 0.3]\nalpha = 20.0");
    let (_, f) = features(&scene, &TraceSettings::default(), 32, 64);
    let mean = f.albedo.mean();
    let n = mean.len() as f64;
    let (lobes, stderr) = directional_albedo(&scene.materials()[0], 0.0, 1 << 18, 7);
    let rho = lobes.diffuse + lobes.specular;
    for c in 0..3 {
        let m: f64 = mean.iter().map(|a| f64::from(a[c])).sum::<f64>() / n;
        let var: f64 = f
            .albedo
            .variance_of_mean()
            .iter()
            .map(|v| f64::from(v[c]))
            .sum::<f64>()
            / (n * n);
        let sigma = var.sqrt() + f64::from(stderr[c]);
        let z = (m - f64::from(rho[c])) / sigma;
        eprintln!("channel {c}: {m:.5} against {:.5}: {z:.2}σ", rho[c]);
        assert!(
            z.abs() < 4.0,
            "channel {c}: mean albedo {m:.5} against ρ(0°) {:.5} ({z:.1}σ)",
            rho[c]
        );
    }
}

/// The smooth glass furnace (every vertex a delta: a clear sphere under a
/// uniform environment): no path has a non-specular vertex, so each one's
/// albedo is the environment through its chain, which is its radiance,
/// and its normal is 0. Taking the features at a delta vertex fails it.
#[test]
fn behind_delta_glass_the_albedo_is_the_environment_through_it() {
    let scene = glass_scene("furnace.toml", &[]);
    let (film, f) = features(&scene, &glass_settings(), 16, 4);
    assert!(f.albedo.sum == film.sum, "the albedo is not the radiance");
    assert!(f.normal.sum.iter().all(|n| n == &[0.0; 3]));
}
