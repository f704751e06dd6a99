//! Every real glTF asset of `tests/data/gltf` (unmodified Khronos samples,
//! licences in its README) opens with no argument but its path and renders
//! finite and not black on both backends: framed when it has no camera,
//! lit by glint's studio environment, and by its own punctual lights and
//! emitters besides when it has them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use glint_core::image_io::read_exr;

fn assets() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&root)
        .expect("tests/data/gltf")
        .flat_map(|d| std::fs::read_dir(d.unwrap().path()).into_iter().flatten())
        .map(|f| f.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "gltf" || e == "glb"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_real_asset_renders_finite_and_lit_on_both_backends() {
    let files = assets();
    assert_eq!(
        files.len(),
        21,
        "the twenty-one assets of tests/data/gltf: {files:?}"
    );
    let out = std::env::temp_dir().join(format!("glint-assets-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    for file in &files {
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        for backend in ["cpu", "gpu"] {
            let exr = out.join(format!("{name}-{backend}.exr"));
            let o = glint_render(file, backend, (48, 36, 4), &exr);
            let (stdout, stderr) = (
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&o.stderr),
            );
            assert!(o.status.success(), "{name} ({backend}) failed:\n{stderr}");
            let (w, h, px) = read_exr(&exr).unwrap();
            assert_eq!((w, h), (48, 36));
            assert!(
                px.iter().flatten().all(|c| c.is_finite()),
                "{name} ({backend}): non-finite pixels"
            );
            let mean = px.iter().flatten().map(|&c| f64::from(c)).sum::<f64>() / px.len() as f64;
            // A dim asset under its own lights is still far above 1e-3.
            assert!(mean > 1e-3, "{name} ({backend}) is black: mean {mean}");
            if name == "LightsPunctualLamp" {
                // Five point lights and the 524 triangles (of 6000) under
                // which the 2048² emissive texture has a texel above black:
                // the bulb, and specks of JPEG ringing elsewhere, each
                // weighed by its texels' power; and the studio environment.
                // (536 when the texture was halved to fit one binding.)
                assert!(
                    stdout.contains(" 530 emitters")
                        && stderr.contains("its own lights and emitters add to it"),
                    "the lamp is lit by its five point lights, its emissive texture and the studio environment:\n{stdout}\n{stderr}"
                );
            }
            if name == "Box" {
                assert!(
                    stderr.contains("no camera in the scene")
                        && stderr.contains("studio environment")
                        && stderr.contains("no light of its own"),
                    "{stderr}"
                );
            }
        }
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// `glint render FILE` with no other argument than the size and sample
/// count, the backend and the output, on the software adapter unless the
/// caller's environment names one.
fn glint_render(
    file: &Path,
    backend: &str,
    (width, height, spp): (u32, u32, u32),
    out: &Path,
) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_glint"));
    cmd.arg("render")
        .arg(file)
        .args([
            "--width",
            &width.to_string(),
            "--height",
            &height.to_string(),
        ])
        .args(["--spp", &spp.to_string(), "--backend", backend])
        .arg("--out")
        .arg(out);
    if std::env::var_os("GLINT_ADAPTER").is_none() {
        cmd.env("GLINT_ADAPTER", "software");
    }
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    cmd.output().expect("glint runs")
}

/// [`glint_render`] at 320 × 240 and 8 spp, read back.
fn render(file: &Path, backend: &str, out: &Path) -> (usize, usize, Vec<[f32; 3]>) {
    let o = glint_render(file, backend, (320, 240, 8), out);
    assert!(
        o.status.success(),
        "{} ({backend}) failed:\n{}",
        file.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    let (w, h, px) = read_exr(out).unwrap();
    (w as usize, h as usize, px)
}

/// Each pixel's mean over the 3 × 3 block about it (clamped at the edges).
fn box_filtered(w: usize, h: usize, px: &[[f32; 3]]) -> Vec<[f32; 3]> {
    let at = |x: isize, y: isize| {
        let (x, y) = (x.clamp(0, w as isize - 1), y.clamp(0, h as isize - 1));
        px[y as usize * w + x as usize]
    };
    (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as isize, (i / w) as isize);
            let mut sum = [0.0f32; 3];
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let c = at(x + dx, y + dy);
                    for k in 0..3 {
                        sum[k] += c[k] / 9.0;
                    }
                }
            }
            sum
        })
        .collect()
}

/// The Khronos visual tests pass as their READMEs define it, on both
/// backends with no argument but the path (and the image size):
/// - TextureSettingsTest and NegativeScaleTest show no red X and their
///   green checks. A red X pixel is one whose 3 × 3 box mean has red
///   over 0.2 and over three times its green and blue (the box keeps the
///   X's strokes and drops single pixels that a bounce off the culled X
///   tints); a check pixel the same for green. Before back-face culling
///   for camera rays, TextureSettingsTest's "single sided" row showed its
///   X (9 red pixels at this size) and NegativeScaleTest's "back" column
///   its two (36); the checks measure 701 and 32 pixels, so the bounds
///   are half that.
/// - VertexColorTest's "Test" row shows its red, green and blue checks
///   and none of the cyan, magenta and yellow X marks it draws where
///   COLOR_0 is ignored: a pixel of those is one whose box mean has two
///   channels over 0.2 and the third under a third of both (measured
///   247, 216 and 219 pixels with COLOR_0 ignored, 0 now; red and green
///   checks 750 and 745 pixels, so the bounds are half that).
/// - UnlitTest's two boxes show exactly their base colours (orange
///   (1, 0.218, 0) and blue (0, 0.218, 1)), unshaded: a lit surface never
///   returns the colour to the last bit.
#[test]
fn the_visual_tests_pass_on_both_backends() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf");
    let out = std::env::temp_dir().join(format!("glint-visual-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let red = |c: &[f32; 3]| c[0] > 0.2 && c[1] * 3.0 < c[0] && c[2] * 3.0 < c[0];
    let green = |c: &[f32; 3]| c[1] > 0.2 && c[0] * 3.0 < c[1] && c[2] * 3.0 < c[1];
    for backend in ["cpu", "gpu"] {
        for (name, min_green) in [("TextureSettingsTest", 350), ("NegativeScaleTest", 16)] {
            let file = root.join(name).join(format!("{name}.gltf"));
            let (w, h, px) = render(&file, backend, &out.join(format!("{name}-{backend}.exr")));
            let px = box_filtered(w, h, &px);
            let (reds, greens) = (
                px.iter().filter(|c| red(c)).count(),
                px.iter().filter(|c| green(c)).count(),
            );
            eprintln!("{name} ({backend}): {reds} red X pixels, {greens} green check pixels");
            assert_eq!(reds, 0, "{name} ({backend}) shows a red X");
            assert!(
                greens > min_green,
                "{name} ({backend}): {greens} check pixels"
            );
        }
        let file = root.join("VertexColorTest/VertexColorTest.gltf");
        let (w, h, px) = render(&file, backend, &out.join(format!("vc-{backend}.exr")));
        let px = box_filtered(w, h, &px);
        let pair = |c: &[f32; 3], a: usize, b: usize, o: usize| {
            c[a] > 0.2 && c[b] > 0.2 && c[o] * 3.0 < c[a].min(c[b])
        };
        let xs = px
            .iter()
            .filter(|c| pair(c, 1, 2, 0) || pair(c, 0, 2, 1) || pair(c, 0, 1, 2))
            .count();
        let checks = px
            .iter()
            .filter(|c| red(c))
            .count()
            .min(px.iter().filter(|c| green(c)).count());
        eprintln!("VertexColorTest ({backend}): {xs} X pixels, {checks} check pixels");
        assert_eq!(xs, 0, "VertexColorTest ({backend}) shows its X marks");
        assert!(
            checks > 370,
            "VertexColorTest ({backend}): {checks} check pixels"
        );
        let file = root.join("UnlitTest/UnlitTest.gltf");
        let (w, h, px) = render(&file, backend, &out.join(format!("unlit-{backend}.exr")));
        let g = 0.217_637_64f32;
        for colour in [[1.0, g, 0.0], [0.0, g, 1.0]] {
            let n = px.iter().filter(|c| **c == colour).count();
            eprintln!("UnlitTest ({backend}): {n} pixels of exactly {colour:?}");
            assert!(
                n > w * h / 50,
                "UnlitTest ({backend}): {n} pixels of {colour:?}"
            );
        }
    }
    std::fs::remove_dir_all(&out).unwrap();
}
