//! The speed/accuracy study's own checks: a biased setting shows a bias
//! estimate well outside its noise, an unbiased one stays within it; and
//! `glint converge` writes its CSV, table and plot.

use std::process::Command;

use glint_core::integrator::TraceSettings;
use glint_core::io::{LoadOptions, load_scene};
use glint_core::metrics::{compare, relative_bias_stderr};
use glint_core::progressive::render;

/// Cornell box at 32×24: reference at 2048 spp; 256-spp renders with the
/// default (unbiased) settings, with direct light only (max depth 2: −28%
/// here, with the light's own pixels included; the Mitsuba reference's
/// README measures −44…−50% without them) and with a firefly
/// clamp far below the indirect light's range. Thresholds: unbiased within
/// 4σ of the combined noise (4σ: three settings tested, false alarm
/// < 2e-4); biased ones beyond 10σ.
#[test]
fn bias_estimate_separates_biased_from_unbiased_settings() {
    let scene = load_scene("cornell", &LoadOptions::default()).unwrap();
    let (w, h) = (32, 24);
    let reference = render(
        &scene,
        &TraceSettings {
            seed: 1000,
            ..Default::default()
        },
        w,
        h,
        2048,
    );
    let (r, rv) = (reference.mean(), reference.variance_of_mean());
    let se_ref = relative_bias_stderr(&rv, &r);
    let measure = |s: TraceSettings| {
        let f = render(&scene, &s, w, h, 256);
        let m = compare(&f.mean(), &r);
        let se = relative_bias_stderr(&f.variance_of_mean(), &r);
        (m.relative_bias, (se * se + se_ref * se_ref).sqrt())
    };
    let seed_7 = TraceSettings {
        seed: 7,
        ..Default::default()
    };
    let (b, se) = measure(seed_7);
    assert!(
        b.abs() < 4.0 * se,
        "unbiased settings show bias {b:+.4} ± {se:.4}"
    );
    let (b, se) = measure(TraceSettings {
        max_depth: 2,
        ..seed_7
    });
    assert!(
        b < -0.2 && b.abs() > 10.0 * se,
        "direct light only: bias {b:+.4} ± {se:.4}"
    );
    let (b, se) = measure(TraceSettings {
        clamp: 0.02,
        ..seed_7
    });
    assert!(
        b < 0.0 && b.abs() > 10.0 * se,
        "clamp 0.02: bias {b:+.4} ± {se:.4}"
    );
}

#[test]
fn converge_writes_csv_table_and_plot() {
    let dir = std::env::temp_dir().join(format!("glint-converge-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_glint"))
        .args([
            "converge",
            "cornell",
            "--width",
            "16",
            "--spp-max",
            "8",
            "--reference-spp",
            "64",
            "--mis",
            "equal,power",
        ])
        .args(["--max-depth", "2,65", "--out-dir", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("converge-cornell.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some(
            "scene,config,backend,mis,max_depth,rr_depth,clamp,spp,seconds,rmse,relmse,firefly_fraction,p999,relative_bias,bias_stderr"
        )
    );
    // 4 configurations × the ladder 1, 2, 4, 8.
    assert_eq!(lines.count(), 16);
    let md = std::fs::read_to_string(dir.join("converge-cornell.md")).unwrap();
    assert!(
        md.contains("| cpu power depth 2 |") && md.contains("**biased**"),
        "{md}"
    );
    let png = image::open(dir.join("converge-cornell.png")).unwrap();
    assert!(png.width() > 1000 && png.height() > 400);
    let cached = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .any(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.starts_with("reference-cornell-") && n.ends_with("-16x12-64spp.exr")
        });
    assert!(cached, "the reference is cached, keyed by the scene's hash");
}

/// `converge --denoise` measures the denoised image beside the raw one at
/// each ladder point (relMSE, FLIP through flip-evaluator, the bias of the
/// mean) and draws raw | denoised | reference; `.ci/run` installs the
/// library and FLIP, so a missing one fails here. At 4 spp the denoised
/// image's relMSE is below the raw one's (measured 80× lower on the
/// 128² study in docs/denoising.md; here at 48² well over 2×).
#[test]
fn converge_denoise_measures_the_denoiser() {
    let dir = std::env::temp_dir().join(format!("glint-converge-dn-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_glint"))
        .args(["converge", "mirrors", "--width", "48", "--spp-max", "4"])
        .args(["--reference-spp", "256", "--mis", "power", "--denoise"])
        .args(["--out-dir", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("converge-mirrors-denoise.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3, "the ladder 1, 2, 4: {csv}");
    for r in &rows {
        // spp, seconds raw and denoised, relMSE raw and denoised, FLIP raw
        // and denoised, biases.
        assert!(r[2] >= r[1], "the denoised time includes the passes'");
        assert!(
            (0.0..1.0).contains(&r[5]) && (0.0..1.0).contains(&r[6]),
            "FLIP {r:?}"
        );
    }
    let last = &rows[2];
    assert!(
        last[4] < last[3] / 2.0,
        "denoised relMSE {} against raw {}",
        last[4],
        last[3]
    );
    let md = std::fs::read_to_string(dir.join("converge-mirrors.md")).unwrap();
    assert!(md.contains("### Denoised"), "{md}");
    let strip = image::open(dir.join("converge-mirrors-cpu-power-strip-4spp.png")).unwrap();
    assert_eq!((strip.width(), strip.height()), (3 * 48, 48));
}
