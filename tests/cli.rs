//! The `glint` binary as a user runs it: output formats, the GPU backend
//! headless on the software adapter, and one-line errors for bad input.

use std::path::PathBuf;
use std::process::{Command, Output};

use glint_core::image_io::read_exr;

fn glint(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_glint"));
    cmd.args(args);
    if std::env::var_os("GLINT_ADAPTER").is_none() {
        cmd.env("GLINT_ADAPTER", "software");
    }
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // Mesa's Vulkan loader prints an error line without one.
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("glint runs")
}

fn out_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("glint-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn brdf_prints_the_csv_table() {
    let o = glint(
        &[
            "brdf",
            "--alpha",
            "100",
            "--kd",
            "0,0,0",
            "--ks",
            "1,1,1",
            "--format",
            "csv",
            "--samples",
            "20000",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "theta_v_deg,channel,diffuse,specular,total,reflected,transmitted,stderr"
    );
    assert_eq!(
        lines.len(),
        1 + 4 * 3,
        "one row per angle and channel:\n{text}"
    );
    let row: Vec<&str> = lines[1].split(',').collect();
    assert_eq!((row[0], row[1]), ("0", "r"));
    let total: f32 = row[4].parse().unwrap();
    assert!(
        (total - 1.0).abs() < 1e-3,
        "alpha 100, Ks = 1 at normal incidence reflects everything: {total}"
    );
    let (reflected, transmitted): (f32, f32) = (row[5].parse().unwrap(), row[6].parse().unwrap());
    assert!(
        (reflected - total).abs() < 1e-6 && transmitted == 0.0,
        "an opaque material reflects all it scatters: {text}"
    );
}

/// `glint brdf --model dielectric` splits smooth glass's light into the
/// reflected and the transmitted flux: at normal incidence R = 0.04 (the
/// Fresnel reflectance of ior 1.5) and R + T = 1, each to 3 standard
/// errors of the sampled Fresnel choice (20 000 samples: ±0.0042 on R).
/// Counting the transmitted radiance (with its 1/η²) as flux, or delta
/// samples by their eval (0), fails it.
#[test]
fn brdf_prints_the_reflected_and_transmitted_albedo_of_glass() {
    let o = glint(
        &[
            "brdf",
            "--model",
            "dielectric",
            "--format",
            "csv",
            "--theta",
            "0",
            "--samples",
            "20000",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let row: Vec<f32> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .skip(5)
        .take(2)
        .map(|x| x.parse().unwrap())
        .collect();
    let (r, t) = (row[0], row[1]);
    assert!((r - 0.04).abs() < 0.0042, "R = {r}:\n{text}");
    assert!((r + t - 1.0).abs() < 1e-5, "R + T = {}:\n{text}", r + t);
}

fn last_line_fields(text: &str) -> (u32, f64, f64) {
    let last = text.lines().last().unwrap_or_default();
    let mut spp = None;
    let mut secs = None;
    let mut sps = None;
    for kv in last.split_whitespace() {
        match kv.split_once('=') {
            Some(("spp", v)) => spp = v.parse().ok(),
            Some(("seconds", v)) => secs = v.parse().ok(),
            Some(("samples_per_second", v)) => sps = v.parse().ok(),
            _ => {}
        }
    }
    (spp.expect(last), secs.expect(last), sps.expect(last))
}

/// `glint render mirrors --backend gpu --spp 16` on the software adapter:
/// the image is not black, has no NaN, and matches the CPU render (same
/// seed) to 1% in the mean; both print the same machine-readable last line.
#[test]
fn gpu_render_headless_matches_cpu() {
    let dir = out_dir();
    let mut means = Vec::new();
    for backend in ["cpu", "gpu"] {
        let out = dir.join(format!("mirrors-{backend}.exr"));
        let o = glint(
            &[
                "render",
                "mirrors",
                "--backend",
                backend,
                "--spp",
                "16",
                "--width",
                "64",
                "--out",
                out.to_str().unwrap(),
            ],
            &[],
        );
        assert!(o.status.success(), "{backend}: {}", stderr(&o));
        let text = stdout(&o);
        if backend == "gpu" {
            assert!(
                text.contains("adapter: "),
                "the adapter's name is printed:\n{text}"
            );
        }
        let (spp, secs, sps) = last_line_fields(&text);
        assert_eq!(spp, 16);
        assert!(secs > 0.0 && (sps - 64.0 * 64.0 * 16.0 / secs).abs() <= 0.01 * sps + 1.0);
        let (w, h, px) = read_exr(&out).unwrap();
        assert_eq!((w, h), (64, 64));
        assert!(
            px.iter().flatten().all(|v| v.is_finite()),
            "{backend}: NaN/Inf pixels"
        );
        let mean = px.iter().flatten().map(|&v| f64::from(v)).sum::<f64>() / (px.len() * 3) as f64;
        assert!(mean > 0.01, "{backend}: image is black ({mean})");
        means.push(mean);
    }
    let rel = (means[0] - means[1]).abs() / means[0];
    assert!(
        rel < 0.01,
        "CPU mean {} vs GPU mean {} ({:.2}%)",
        means[0],
        means[1],
        100.0 * rel
    );
}

#[test]
fn missing_adapter_is_a_one_line_error_with_a_fix() {
    let out = out_dir().join("never.png");
    let o = glint(
        &[
            "render",
            "cornell",
            "--backend",
            "gpu",
            "--spp",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
        &[("GLINT_ADAPTER", "no-such-adapter-xyz")],
    );
    assert!(!o.status.success());
    let err = stderr(&o);
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains("no GPU adapter matches GLINT_ADAPTER=no-such-adapter-xyz"),
        "{err}"
    );
    assert!(
        lines[0].contains("found: ") && lines[0].contains("apt-get install mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists());
}

/// lavapipe caps a storage binding at 128 MiB: a 4096² accumulation buffer
/// (256 MiB of f32 RGBA) is refused before allocation, naming the buffer.
#[test]
fn gpu_buffer_over_the_adapter_limit_is_a_clear_error() {
    let out = out_dir().join("huge.png");
    let o = glint(
        &[
            "render",
            "cornell",
            "--backend",
            "gpu",
            "--width",
            "4096",
            "--height",
            "4096",
            "--spp",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("GPU buffer 'accum' needs 268435456 bytes") && err.contains("limit"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_arguments_are_refused_clearly() {
    let dir = out_dir();
    let png = dir.join("x.png");
    let cases: [(&[&str], &str); 16] = [
        (
            &[
                "render",
                "cornell",
                "--width",
                "12000",
                "--height",
                "9000",
                "--out",
                png.to_str().unwrap(),
            ],
            "accumulation memory",
        ),
        (
            &[
                "render",
                "mirrors",
                "--spp",
                "0",
                "--out",
                png.to_str().unwrap(),
            ],
            "give a whole number ≥ 1",
        ),
        // A negative count is a value to refuse, not clap's "use `-- -1`".
        (
            &[
                "render",
                "mirrors",
                "--spp",
                "-1",
                "--out",
                png.to_str().unwrap(),
            ],
            "-1 is out of range: give a whole number ≥ 1",
        ),
        (
            &[
                "render",
                "mirrors",
                "--exposure",
                "nan",
                "--out",
                png.to_str().unwrap(),
            ],
            "must be a finite number of stops",
        ),
        (
            &[
                "render",
                "mirrors",
                "--camera",
                "Foo",
                "--out",
                png.to_str().unwrap(),
            ],
            "only glTF files have named cameras",
        ),
        (
            &[
                "render",
                concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/tests/bad-inputs/gltf-no-light.gltf"
                ),
                "--camera",
                "Foo",
                "--out",
                png.to_str().unwrap(),
            ],
            "no camera named 'Foo' (it has '#0'; `--camera auto` frames the scene)",
        ),
        (
            &[
                "render",
                concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/tests/bad-inputs/two-scenes-and-a-skin.gltf"
                ),
                "--scene",
                "5",
                "--out",
                png.to_str().unwrap(),
            ],
            "--scene 5: the file has 2 scene(s), numbered from 0",
        ),
        // Checked before rendering: the render is not lost to a bad path.
        (
            &["render", "mirrors", "--out", "/nonexistent-glint-dir/x.png"],
            "the directory /nonexistent-glint-dir does not exist",
        ),
        (
            &[
                "render",
                "mirrors",
                "--width",
                "0",
                "--out",
                png.to_str().unwrap(),
            ],
            "out of range",
        ),
        (&["render", "mirrors", "--out", "x.jpg"], "use a .png"),
        (
            &[
                "render",
                "mirrors",
                "--clamp",
                "nan",
                "--out",
                png.to_str().unwrap(),
            ],
            "NaN is out of range: give a finite number ≥ 0 (0 = off)",
        ),
        (
            &[
                "render",
                "mirrors",
                "--near-mirror-alpha",
                "-5",
                "--out",
                png.to_str().unwrap(),
            ],
            "-5 is out of range: give a finite number ≥ 0",
        ),
        (
            &["converge", "mirrors", "--width", "0"],
            "0 is out of range: give a whole number ≥ 1",
        ),
        (
            &["converge", "mirrors", "--clamp", "0,-1"],
            "-1 is out of range: give a finite number ≥ 0",
        ),
        (
            &["render", "nowhere.toml", "--out", png.to_str().unwrap()],
            "nowhere.toml",
        ),
        (
            &["brdf", "--alpha", "nan", "--kd", "0,0,0", "--ks", "1,1,1"],
            "finite",
        ),
    ];
    for (args, needle) in cases {
        let o = glint(args, &[]);
        assert!(!o.status.success(), "{args:?} succeeded");
        let err = stderr(&o);
        assert!(
            err.contains(needle),
            "{args:?}: '{err}' does not say '{needle}'"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// Every flag of every subcommand has a description in its `--help`, and `render --help` says
/// what a newcomer asked about: `--height` and the `--mis` values.
#[test]
fn every_flag_is_documented() {
    for cmd in ["brdf", "render", "converge", "view"] {
        let o = glint(&[cmd, "--help"], &[]);
        assert!(o.status.success(), "{cmd} --help failed");
        let text = stdout(&o);
        let lines: Vec<&str> = text.lines().collect();
        let mut flags = 0;
        for (i, line) in lines.iter().enumerate() {
            let t = line.trim_start();
            let is_flag = line.starts_with("  ")
                && (t.starts_with("--") || (t.starts_with('-') && t.get(2..4) == Some(", ")));
            if is_flag {
                flags += 1;
                // The text follows the flag after two spaces (short
                // layout) or on the next line (long layout).
                // A bare "[default: …]" is no description.
                let text = |s: &str| !s.is_empty() && !s.starts_with('-') && !s.starts_with('[');
                let same_line = t.split_once("  ").map_or("", |(_, r)| r.trim());
                let next = lines.get(i + 1).map_or("", |s| s.trim());
                assert!(
                    text(same_line) || (same_line.is_empty() && text(next)),
                    "{cmd}: `{t}` has no description"
                );
            }
        }
        assert!(flags >= 3, "{cmd}: only {flags} flags found in\n{text}");
    }
    let render = stdout(&glint(&["render", "--help"], &[]));
    for needle in [
        "--height <HEIGHT>",
        "Image height in pixels",
        "none (BRDF sampling only)",
        "equal",
        "balance",
        "power",
        ".obj",
    ] {
        assert!(render.contains(needle), "render --help lacks '{needle}'");
    }
}

/// Off a terminal (a CI log, a pipe) a render longer than 5 s prints a
/// progress line with its percentage and the time left.
#[test]
fn a_piped_render_reports_its_progress() {
    let png = out_dir().join("progress.png");
    let o = glint(
        &[
            "render",
            "cornell",
            "--time",
            "6",
            "--width",
            "16",
            "--height",
            "12",
            "--out",
            png.to_str().unwrap(),
        ],
        &[],
    );
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("render: "))
        .unwrap_or_else(|| panic!("no progress line in '{err}'"));
    // "render: N spp, P% after S s, about L s left", at S = 5 of 6 s.
    let percent: f64 = line
        .split_once(", ")
        .and_then(|(_, rest)| rest.split_once('%'))
        .and_then(|(p, _)| p.parse().ok())
        .unwrap_or_else(|| panic!("no percentage in '{line}'"));
    assert!((70.0..100.0).contains(&percent), "{line}");
    assert!(
        line.contains(" after 5 s, about ") && line.ends_with(" s left"),
        "{line}"
    );
}

/// `--exposure auto` picks the PNG's exposure from the image and says
/// which: the PNG is the one `--exposure` with those stops gives (to the
/// printed rounding, under one 8-bit step on average), and on the Cornell
/// box, whose lit half sits below middle grey, it brightens the image.
#[test]
fn an_auto_exposure_is_chosen_from_the_image_and_said() {
    let dir = out_dir();
    let render = |exposure: &str, name: &str| {
        let png = dir.join(name);
        let o = glint(
            &[
                "render",
                "cornell",
                "--spp",
                "8",
                "--width",
                "32",
                "--height",
                "24",
                "--exposure",
                exposure,
                "--out",
                png.to_str().unwrap(),
            ],
            &[],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        (image::open(&png).unwrap().to_rgb8().into_raw(), stderr(&o))
    };
    let (auto, err) = render("auto", "auto.png");
    let stops: f32 = err
        .lines()
        .find_map(|l| l.strip_prefix("exposure auto: "))
        .and_then(|rest| rest.split_once(" stops"))
        .and_then(|(s, _)| s.parse().ok())
        .unwrap_or_else(|| panic!("no 'exposure auto: N stops' line in '{err}'"));
    assert!(stops > 0.5, "{err}");
    let (fixed, _) = render(&format!("{stops}"), "fixed.png");
    let (zero, _) = render("0", "zero.png");
    let mean_diff = |a: &[u8], b: &[u8]| {
        a.iter()
            .zip(b)
            .map(|(&x, &y)| (f64::from(x) - f64::from(y)).abs())
            .sum::<f64>()
            / a.len() as f64
    };
    assert!(mean_diff(&auto, &fixed) < 1.0, "{err}");
    assert!(
        auto.iter().map(|&x| u64::from(x)).sum::<u64>()
            > zero.iter().map(|&x| u64::from(x)).sum::<u64>() + 8 * auto.len() as u64,
        "auto exposure did not brighten the image: {err}"
    );
}

/// `--denoise` writes the image Open Image Denoise makes of the render and
/// its features (`.ci/run` installs the library: a missing one fails
/// here), and `--aux` the raw image and the features beside it: the
/// albedo in [0, 1], the normals of unit length or 0, the denoised image
/// another than the raw one and smoother (its pixel-to-pixel differences
/// less than half the raw's; measured 0.17×).
#[test]
fn render_denoise_writes_the_denoised_image_and_the_features() {
    let dir = out_dir();
    let out = dir.join("denoised.exr");
    let args = [
        "render",
        "mirrors",
        "--spp",
        "4",
        "--width",
        "96",
        "--denoise",
        "--aux",
    ];
    let o = glint(
        &[&args[..], &["--out", out.to_str().unwrap()]].concat(),
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("denoised in"), "{}", stdout(&o));
    let read = |what: &str| {
        let p = match what {
            "" => out.clone(),
            w => dir.join(format!("denoised-{w}.exr")),
        };
        read_exr(&p)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
            .2
    };
    let (denoised, raw, albedo, normal) = (read(""), read("raw"), read("albedo"), read("normal"));
    assert!(albedo.iter().flatten().all(|c| (0.0..=1.0).contains(c)));
    for n in &normal {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!(len <= 1.0 + 1e-5, "normal {n:?}");
    }
    let roughness = |img: &[[f32; 3]]| -> f64 {
        img.windows(2)
            .map(|p| {
                (0..3)
                    .map(|c| f64::from((p[1][c] - p[0][c]).abs()))
                    .sum::<f64>()
            })
            .sum()
    };
    let (rd, rr) = (roughness(&denoised), roughness(&raw));
    eprintln!("pixel-to-pixel differences: denoised {rd:.1}, raw {rr:.1}");
    assert!(
        denoised != raw && rd < rr / 2.0,
        "denoised {rd} against raw {rr}"
    );
}

/// Without the library `--denoise` is a one-line error that says how to
/// get it, before any rendering (GLINT_OIDN, when set, is the only place
/// looked in).
#[test]
fn render_denoise_without_the_library_says_how_to_get_it() {
    let out = out_dir().join("never.png");
    let o = glint(
        &[
            "render",
            "mirrors",
            "--spp",
            "1",
            "--denoise",
            "--out",
            out.to_str().unwrap(),
        ],
        &[("GLINT_OIDN", "/nonexistent/libOpenImageDenoise.so.2")],
    );
    let err = stderr(&o);
    assert!(!o.status.success());
    assert!(
        err.contains("Open Image Denoise") && err.contains("scripts/install-oidn.sh"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!out.exists());
}
