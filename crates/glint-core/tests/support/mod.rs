//! What several of glint-core's test files need alike: the path of a
//! fixture, a camera with a square image, an image's per-channel means,
//! and the glass checks both backends pass (render_physics.rs, and
//! glint-gpu's gpu_parity.rs, which includes this file).
//! Each test file uses a part of it.
#![allow(dead_code)]

use glint_core::camera::Camera;
use glint_core::film::Film;
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::scene::Scene;

/// The path of `rel` under the repository's `tests/data/`.
pub fn test_data(rel: &str) -> String {
    format!("{}/../../tests/data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// A pinhole camera at `eye` looking at `target`, `fov` radians across a
/// square image.
pub fn square_camera(eye: Vec3, target: Vec3, up: Vec3, fov: f32) -> Camera {
    Camera::look_at(eye, target, up, fov, 1.0).expect("a valid camera")
}

/// Per-channel image mean over all pixels and its standard error.
pub fn channel_means(film: &Film) -> [(f64, f64); 3] {
    let (m, v) = (film.mean(), film.variance_of_mean());
    let n = m.len() as f64;
    [0, 1, 2].map(|ch| {
        let mean = m.iter().map(|x| f64::from(x[ch])).sum::<f64>() / n;
        let var = v.iter().map(|x| f64::from(x[ch])).sum::<f64>() / (n * n);
        (mean, var.sqrt())
    })
}

/// A scene of `tests/data/glass/` with each `(from, to)` text replaced.
pub fn glass_scene(file: &str, edits: &[(&str, &str)]) -> Scene {
    let path = test_data(&format!("glass/{file}"));
    let mut toml = std::fs::read_to_string(&path).expect("the glass scene");
    for (from, to) in edits {
        assert!(toml.contains(from), "{path} has no '{from}'");
        toml = toml.replace(from, to);
    }
    glint_core::io::scene_from_toml(&toml, &path, &glint_core::io::Source::Builtin).expect("scene")
}

/// The glass scenes' trace: the defaults with a fixed seed.
pub fn glass_settings() -> TraceSettings {
    TraceSettings {
        seed: 41,
        ..Default::default()
    }
}

/// The glass furnaces (tests/data/glass/furnace.toml): smooth (alpha 1e8)
/// and rough (alpha 100), with their samples per pixel, at GLASS_W².
pub const GLASS_FURNACES: [(f32, u32); 2] = [(1e8, 64), (100.0, 256)];
pub const GLASS_W: u32 = 32;

/// The furnace's sphere at Phong exponent `alpha`.
pub fn glass_furnace(alpha: f32) -> Scene {
    glass_scene(
        "furnace.toml",
        &[("alpha = 1e8", &format!("alpha = {alpha:e}"))],
    )
}

/// The environment's radiance in furnace.toml.
pub const FURNACE_L: Vec3 = Vec3::new(1.0, 2.0, 0.5);

/// The glass furnace: a closed, clear dielectric sphere (ior 1.5) under a
/// uniform environment L shows L at every pixel it covers (the pixels
/// whose centre ray passes within 0.45 of its centre, 0.5 its radius).
/// Smooth, within 4 standard errors of the mean over them (measured
/// 1.00001 of L on the CPU). Rough (alpha 100), it loses what single
/// scattering loses at each crossing (its microfacets' masked light):
/// measured 0.992 ± 0.002 of L, held to [0.97, 1 + 4σ]. Without the 1/η²
/// radiance scale the smooth sphere shows 2.25 L and fails; η taken from
/// the wrong side (the material's ior inside as outside) darkens it to
/// 0.20 of L and fails.
pub fn check_glass_furnace(scene: &Scene, film: &Film, alpha: f32) -> Result<(), String> {
    let (w, h) = (film.width as usize, film.height as usize);
    let (m, v) = (film.mean(), film.variance_of_mean());
    let covered = pixels_where(scene, w, h, |ray| {
        (ray.origin + ray.dir * (-ray.origin.dot(ray.dir))).length() < 0.45
    });
    if covered.len() <= 100 {
        return Err(format!("{} covered pixels", covered.len()));
    }
    for ch in 0..3 {
        let n = covered.len() as f64;
        let mean = covered.iter().map(|&i| f64::from(m[i][ch])).sum::<f64>() / n;
        let se = ((covered.iter().map(|&i| f64::from(v[i][ch])).sum::<f64>()).sqrt() / n).max(1e-6);
        let want = f64::from(FURNACE_L[ch]);
        let ratio = mean / want;
        eprintln!(
            "glass furnace alpha {alpha:e} ch {ch}: {mean:.5} vs {want:.5} ({ratio:.4} ± {:.4})",
            se / want
        );
        if alpha >= 1e8 {
            let t = (mean - want) / se;
            if t.abs() >= 4.0 {
                return Err(format!(
                    "smooth glass, channel {ch}: {mean} vs L = {want} (t = {t:.1})"
                ));
            }
        } else if !(ratio > 0.97 && mean < want + 4.0 * se) {
            return Err(format!("rough glass, channel {ch}: {ratio:.4} of L"));
        }
    }
    Ok(())
}

/// The slab's image size and samples per pixel.
pub const SLAB_W: u32 = 24;
pub const SLAB_SPP: u32 = 256;

/// The transmittance of a smooth slab at normal incidence, light passing
/// once and after every even number of internal reflections: `(1 − R)²·a
/// / (1 − R²·a²)` with `R = ((η − 1)/(η + 1))²` and `a = e^{−σd}` what one
/// crossing of the inside leaves.
pub fn slab_transmittance(ior: f64, a: f64) -> f64 {
    let r = ((ior - 1.0) / (ior + 1.0)).powi(2);
    (1.0 - r).powi(2) * a / (1.0 - r * r * a * a)
}

/// A smooth slab of ior 4 (R = 0.36) and thickness 0.5 in front of a
/// white lamp, seen by an orthographic camera along its normal
/// (tests/data/glass/slab.toml), against the closed form of its
/// transmittance ([`slab_transmittance`]), per channel: red unabsorbed
/// (0.4706), green and blue keeping 0.6 and 0.25 of the light per crossing
/// (0.2578, 0.1032). Each sample is a random walk of Fresnel choices, so
/// the bound is 4 standard errors (~1 % here; seeds 7, 41 and 99 gave t
/// of −0.8 to +1.4 on the CPU). It fails without Beer–Lambert (green at
/// 0.47), and a single pass `(1 − R)²·a` (0.4096 in red, 13 % low) fails.
pub fn check_slab(film: &Film) -> Result<(), String> {
    for (ch, ((mean, se), a)) in channel_means(film)
        .into_iter()
        .zip([1.0, 0.6, 0.25])
        .enumerate()
    {
        let want = slab_transmittance(4.0, a);
        eprintln!("slab channel {ch}: {mean:.5} ± {se:.5}, closed form {want:.5}");
        if (mean - want).abs() >= 4.0 * se.max(1e-6) {
            return Err(format!(
                "slab channel {ch}: {mean} vs the closed form {want} (±{se})"
            ));
        }
    }
    Ok(())
}

/// The pixels of a `w × h` image whose ray through the pixel centre
/// satisfies `keep`, by index.
pub fn pixels_where(
    scene: &Scene,
    w: usize,
    h: usize,
    keep: impl Fn(&glint_core::ray::Ray) -> bool,
) -> Vec<usize> {
    let aspect = w as f32 / h as f32;
    (0..w * h)
        .filter(|&i| {
            let (x, y) = (i % w, i / w);
            let ray = scene.camera().ray(
                (x as f32 + 0.5) / w as f32,
                (y as f32 + 0.5) / h as f32,
                aspect,
            );
            keep(&ray)
        })
        .collect()
}
