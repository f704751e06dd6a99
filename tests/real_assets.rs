//! Every real glTF asset of `tests/data/gltf` (unmodified Khronos samples,
//! licences in its README) opens with no argument but its path and renders
//! finite and not black on both backends: framed when it has no camera,
//! lit by the studio when it has no light, by its own punctual lights when
//! it has them.

use std::path::{Path, PathBuf};
use std::process::Command;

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
        10,
        "the ten assets of tests/data/gltf: {files:?}"
    );
    let out = std::env::temp_dir().join(format!("glint-assets-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    for file in &files {
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        for backend in ["cpu", "gpu"] {
            let exr = out.join(format!("{name}-{backend}.exr"));
            let mut cmd = Command::new(env!("CARGO_BIN_EXE_glint"));
            cmd.arg("render")
                .arg(file)
                .args(["--width", "48", "--height", "36", "--spp", "4"])
                .args(["--backend", backend])
                .arg("--out")
                .arg(&exr);
            if std::env::var_os("GLINT_ADAPTER").is_none() {
                cmd.env("GLINT_ADAPTER", "software");
            }
            if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
                cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
            }
            let o = cmd.output().expect("glint runs");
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
                // Five point lights and the 536 triangles (of 6000) under
                // which the emissive texture has a texel above black: the
                // bulb, and specks of JPEG ringing elsewhere, each weighed
                // by its texels' power.
                assert!(
                    stdout.contains(" 541 emitters") && !stderr.contains("studio"),
                    "the lamp is lit by its five point lights and its emissive texture:\n{stdout}\n{stderr}"
                );
            }
            if name == "Box" {
                assert!(stderr.contains("no camera in the scene") && stderr.contains("studio"));
            }
        }
    }
    std::fs::remove_dir_all(&out).unwrap();
}
