//! glint's check against a peer: the CPU render of `cornell-variant.gltf`
//! against Mitsuba 3's converged reference (65536 spp), with the test and
//! tolerances that `tests/data/cornell-variant/README.md` suggests.

use std::path::Path;

use glam::Vec3;
use glint_core::builder::EnvironmentChoice;
use glint_core::image_io::read_exr;
use glint_core::integrator::TraceSettings;
use glint_core::io::{LoadOptions, load_scene};
use glint_core::light::{Environment, EnvironmentShare};
use glint_core::progressive::render;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/cornell-variant");
const W: u32 = 160;
const H: u32 = 120;

fn mask() -> Vec<bool> {
    let img = image::open(Path::new(DIR).join("light-mask.png"))
        .expect("light-mask.png")
        .to_luma8();
    assert_eq!((img.width(), img.height()), (W, H));
    img.pixels().map(|p| p.0[0] > 127).collect()
}

fn channel_means(px: &[[f32; 3]], mask: &[bool]) -> [f64; 3] {
    let mut s = [0.0f64; 3];
    let mut n = 0.0;
    for (p, &m) in px.iter().zip(mask) {
        if !m {
            for k in 0..3 {
                s[k] += f64::from(p[k]);
            }
            n += 1.0;
        }
    }
    s.map(|v| v / n)
}

/// 8×8 block means of blocks touching no masked pixel: (block index, RGB).
fn block_means(px: &[[f32; 3]], mask: &[bool]) -> Vec<(usize, [f64; 3])> {
    let mut out = Vec::new();
    for by in 0..(H / 8) as usize {
        for bx in 0..(W / 8) as usize {
            let mut s = [0.0f64; 3];
            let mut touched = false;
            for y in by * 8..by * 8 + 8 {
                for x in bx * 8..bx * 8 + 8 {
                    let i = y * W as usize + x;
                    touched |= mask[i];
                    for k in 0..3 {
                        s[k] += f64::from(px[i][k]);
                    }
                }
            }
            if !touched {
                out.push((by * 20 + bx, s.map(|v| v / 64.0)));
            }
        }
    }
    out
}

/// The README's test, with the channel means held to 4 standard errors of
/// the noise instead of its 0.5%, and every unmasked 8×8 block within
/// 0.001 + 3% per channel. A 1024-spp
/// Mitsuba render uses 20% of the block tolerance; at 512 spp the block
/// noise is ~1.4× that, still well inside; path truncation to 8 bounces,
/// gamma, a specular lobe or a mirrored image fail it.
#[test]
fn cpu_render_matches_mitsuba_reference() {
    let scene_path = Path::new(DIR).join("cornell-variant.gltf");
    let scene = load_scene(scene_path.to_str().unwrap(), &no_environment()).expect("scene loads");
    assert!(
        scene.warnings().is_empty(),
        "unexpected warnings: {:?}",
        scene.warnings()
    );
    assert_eq!(
        scene.triangles().len(),
        40,
        "the README counts 40 world-space triangles"
    );
    let film = render(
        &scene,
        &TraceSettings {
            seed: 1,
            ..Default::default()
        },
        W,
        H,
        512,
    );
    let img = film.mean();
    assert_eq!(film.dropped, 0);

    let (rw, rh, reference) =
        read_exr(&Path::new(DIR).join("reference.exr")).expect("reference.exr");
    assert_eq!((rw, rh), (W, H));
    let mask = mask();
    assert_eq!(mask.iter().filter(|&&m| m).count(), 174);

    let ours = channel_means(&img, &mask);
    let theirs = channel_means(&reference, &mask);
    // The channel means agree to ~0.01%, far inside the README's 0.5%, so
    // the bound comes from the noise instead: 4 standard errors of the
    // difference. Ours is the per-pixel variance of the mean summed over the
    // unmasked pixels (pixels are independent); the reference's is half the
    // difference of its two independent 32768-spp halves (one degree of
    // freedom, and ~10× below ours at 512 spp). Measured: 1.7e-5, 1.0e-5,
    // 1.1e-5 (0.02% of the means) and |t| ≤ 0.63; scaling the render by
    // 1.001 fails (green at 4.7 standard errors), where the README's 0.5%
    // let five times that pass.
    let var = film.variance_of_mean();
    let unmasked = mask.iter().filter(|&&m| !m).count() as f64;
    let (_, _, half_a) = read_exr(&Path::new(DIR).join("reference-halfA.exr")).expect("half A");
    let (_, _, half_b) = read_exr(&Path::new(DIR).join("reference-halfB.exr")).expect("half B");
    let (ma, mb) = (channel_means(&half_a, &mask), channel_means(&half_b, &mask));
    for k in 0..3 {
        let se_ours = var
            .iter()
            .zip(&mask)
            .filter(|(_, m)| !**m)
            .map(|(v, _)| f64::from(v[k]))
            .sum::<f64>()
            .sqrt()
            / unmasked;
        let se_ref = 0.5 * (ma[k] - mb[k]).abs();
        let se = se_ours.hypot(se_ref);
        let t = (ours[k] - theirs[k]) / se;
        eprintln!(
            "channel {k}: {:.6} vs reference {:.6}, ± {se:.2e} (ours {se_ours:.2e}, reference {se_ref:.2e}), t = {t:.2}",
            ours[k], theirs[k]
        );
        assert!(
            t.abs() < 4.0,
            "channel {k}: mean {:.5} vs reference {:.5} is {t:.1} standard errors ({se:.2e}) apart",
            ours[k],
            theirs[k]
        );
    }
    let ob = block_means(&img, &mask);
    let rb = block_means(&reference, &mask);
    assert_eq!(ob.len(), 296);
    let mut worst = 0.0f64;
    for ((i, o), (_, r)) in ob.iter().zip(&rb) {
        for k in 0..3 {
            let tol = 0.001 + 0.03 * r[k];
            let used = (o[k] - r[k]).abs() / tol;
            worst = worst.max(used);
            assert!(
                used <= 1.0,
                "block {i} channel {k}: {:.5} vs reference {:.5} (tolerance {tol:.5})",
                o[k],
                r[k]
            );
        }
    }
    eprintln!(
        "cornell-variant: channel means {ours:.5?} vs {theirs:.5?}; worst block uses {:.0}% of its tolerance",
        100.0 * worst
    );
}

/// The reference's background is black (its README's convention 6): the
/// asset's own light alone, not the studio environment glint gives a glTF
/// file by default.
fn no_environment() -> LoadOptions {
    LoadOptions::own_light()
}

/// The Cornell variant lit by a constant environment as well, which its
/// open side lets in: the scene of docs/speed-vs-accuracy.md, "Choosing
/// the environment".
fn open_to(radiance: f32, share: EnvironmentShare) -> glint_core::scene::Scene {
    let path = Path::new(DIR).join("cornell-variant.gltf");
    let opts = LoadOptions {
        environment: EnvironmentChoice::Replace(Environment::constant(Vec3::splat(radiance))),
        ..LoadOptions::default()
    };
    let mut scene = load_scene(path.to_str().unwrap(), &opts).expect("scene loads");
    scene.set_environment_share(share);
    scene
}

fn environment_pmf(scene: &glint_core::scene::Scene) -> f32 {
    let lights = scene.lights();
    lights.lights[lights.environment as usize].pmf
}

/// The automatic share follows what the camera sees: the box's inside,
/// which the environment reaches through the opening only, under a dim
/// environment (0.5: the pilot picks 0.02, where by power it would get
/// 0.92), and the environment's under a bright one (5: 0.7). The bounds
/// leave the pilot room either side; the power share, or a pilot that
/// modelled the first vertex's light samples without their MIS weights
/// (0.85), fails the first.
#[test]
fn the_automatic_environment_share_follows_the_receivers() {
    let dim = environment_pmf(&open_to(0.5, EnvironmentShare::Auto));
    let bright = environment_pmf(&open_to(5.0, EnvironmentShare::Auto));
    let by_power = environment_pmf(&open_to(0.5, EnvironmentShare::Power));
    assert!(dim <= 0.3, "dim environment: share {dim}");
    assert!(bright >= 0.5, "bright environment: share {bright}");
    assert!(by_power > 0.9, "by power: {by_power}");
}

/// The share changes the noise, not the picture: under the dim
/// environment, the automatic share, a tenth and the power share render
/// the same channel means (within 4 standard errors of their difference),
/// and the automatic one with at most half the power share's per-pixel
/// variance, the light and its border masked as the reference's README
/// asks (their anti-aliased edge is noise no share changes). Measured:
/// 0.264 of it here (32 spp), 0.26 at 256 spp over 4 seeds in
/// `scripts/noise-vs-mitsuba.py` (1.8× Mitsuba 3's RMSE by power, 0.92×
/// automatic); a pilot that kept the power share fails it.
#[test]
fn the_environment_share_changes_the_noise_not_the_mean() {
    let spp = 32;
    let keep: Vec<bool> = mask().iter().map(|&m| !m).collect();
    let settings = TraceSettings::default();
    let films = [
        EnvironmentShare::Auto,
        EnvironmentShare::Fixed(0.1),
        EnvironmentShare::Power,
    ]
    .map(|share| render(&open_to(0.5, share), &settings, W, H, spp));
    let stats = |f: &glint_core::film::Film| {
        let (mean, var) = (f.mean(), f.variance_of_mean());
        let kept = |img: &[[f32; 3]]| {
            img.iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(p, _)| p.map(f64::from))
                .collect::<Vec<_>>()
        };
        let (mean, var) = (kept(&mean), kept(&var));
        let n = mean.len() as f64;
        let m: [f64; 3] = std::array::from_fn(|k| mean.iter().map(|p| p[k]).sum::<f64>() / n);
        // The variance of the image mean, and the mean per-pixel variance.
        let vm: [f64; 3] = std::array::from_fn(|k| var.iter().map(|p| p[k]).sum::<f64>() / (n * n));
        let pixel = var.iter().map(|p| p[0] + p[1] + p[2]).sum::<f64>() / n;
        (m, vm, pixel)
    };
    let (m0, v0, auto) = stats(&films[0]);
    for f in &films[1..] {
        let (m, v, _) = stats(f);
        for k in 0..3 {
            let z = (m[k] - m0[k]) / (v[k] + v0[k]).sqrt();
            assert!(
                z.abs() < 4.0,
                "channel {k}: mean {} vs {} ({z:.1}σ)",
                m[k],
                m0[k]
            );
        }
    }
    let (_, _, power) = stats(&films[2]);
    eprintln!(
        "automatic share's per-pixel variance: {:.3} of the power share's",
        auto / power
    );
    assert!(
        auto < 0.5 * power,
        "automatic share's variance {auto:.3e}, by power {power:.3e}"
    );
}
