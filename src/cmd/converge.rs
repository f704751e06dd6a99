//! `glint converge`: what each speed/accuracy choice costs in time and buys
//! in error, measured against a reference on one scene.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use glint_core::brdf::G1Form;
use glint_core::denoise::{DenoiserInputs, Oidn};
use glint_core::film::Film;
use glint_core::image_io::{read_exr, save_image, save_image_tonemapped};
use glint_core::integrator::TraceSettings;
use glint_core::io::{LoadOptions, load_scene};
use glint_core::light::EnvironmentShare;
use glint_core::metrics::{ErrorMetrics, compare, reference_noise, relative_bias_stderr};
use glint_core::mis::MisMode;
use glint_core::scene::Scene;
use glint_gpu::GpuContext;
use glint_gpu::device::AdapterChoice;

use super::backend::{self, Backend};
use glint_core::progressive;

use super::plot::{Series, error_plot};
use super::preset::Preset;

#[derive(Args)]
pub struct ConvergeArgs {
    /// A built-in scene or a .toml, .gltf, .glb or .obj file.
    #[arg(default_value = "mirrors")]
    pub scene: String,
    /// A reference image (linear EXR) instead of rendering and caching one.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Samples per pixel of the reference glint renders (power heuristic,
    /// unbiased depth), cached in the output folder.
    #[arg(long, default_value_t = 8192)]
    pub reference_spp: u32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 64, allow_negative_numbers = true, value_parser = super::parse::count)]
    pub width: u32,
    /// Image height in pixels (default: from the width and the camera's
    /// aspect).
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse::count)]
    pub height: Option<u32>,
    /// MIS modes to sweep.
    #[arg(long, value_delimiter = ',', default_value = "equal,balance,power")]
    pub mis: Vec<MisMode>,
    #[arg(long, value_delimiter = ',', value_enum, default_value = "cpu")]
    pub backend: Vec<Backend>,
    /// Path segments to sweep (Mitsuba's max_depth: 2 = direct light only).
    #[arg(long, value_delimiter = ',', default_value = "65")]
    pub max_depth: Vec<u32>,
    /// Depths from which Russian roulette may end paths, to sweep.
    #[arg(long, value_delimiter = ',', default_value = "5")]
    pub rr_depth: Vec<u32>,
    /// Firefly clamps to sweep (0 = off).
    #[arg(long, value_delimiter = ',', default_value = "0", allow_negative_numbers = true, value_parser = super::parse::non_negative)]
    pub clamp: Vec<f32>,
    /// Smith G1 forms to sweep: fit (the chapter's rational fit), exact
    /// (the closed form it fits).
    #[arg(long, value_delimiter = ',', default_value = "fit")]
    pub g1: Vec<G1Form>,
    /// Near-mirror thresholds to sweep: no light sampling at a surface with
    /// Kd = 0 and alpha at or above it (0 = off).
    #[arg(long, value_delimiter = ',', default_value = "0", allow_negative_numbers = true, value_parser = super::parse::non_negative)]
    pub near_mirror_alpha: Vec<f32>,
    /// Energy compensation of glTF's GGX lobes in every configuration
    /// (Turquin 2019; off: glTF's BRDF has none).
    #[arg(long)]
    pub ggx_compensation: bool,
    /// Measure only the pixels whose centre ray first hits this material
    /// (e.g. `metal`, the seed's α = 5000 sphere), not the whole image.
    #[arg(long)]
    pub region: Option<String>,
    /// An environment replacing the scene's own (as `render --env`).
    #[arg(long, value_parser = super::parse::env, value_name = "FILE|R,G,B|studio|none")]
    pub env: Option<super::parse::EnvArg>,
    /// Environment shares of the light samples to sweep (`auto`, `half`,
    /// `power` or probabilities in (0, 1); as `render --env-share`).
    #[arg(long, value_delimiter = ',', value_parser = super::parse::env_share, default_value = "auto")]
    pub env_share: Vec<EnvironmentShare>,
    /// Presets to measure (each replaces the MIS/depth/clamp sweep for its row).
    #[arg(long, value_delimiter = ',', value_enum)]
    pub preset: Vec<Preset>,
    /// The ladder of samples per pixel is 1, 2, 4, … up to this.
    #[arg(long, default_value_t = 1024)]
    pub spp_max: u32,
    /// Random seed of the measured renders (the reference's is derived
    /// from it, so the two never share samples).
    #[arg(long, default_value_t = 1)]
    pub seed: u32,
    /// Where the CSV, the table, the plot and the cached reference go.
    #[arg(long, default_value = "converge")]
    pub out_dir: PathBuf,
    /// File stem of the CSV, table and plot (default: converge-SCENE).
    #[arg(long)]
    pub name: Option<String>,
    /// Also denoise every ladder point with Open Image Denoise (its
    /// features kept) and measure it beside the raw image: relMSE, HDR-FLIP
    /// (NVIDIA's flip-evaluator) and the bias of the mean, in
    /// STEM-denoise.csv, the table and the plot, with a raw | denoised |
    /// reference picture per point (`scripts/install-oidn.sh --flip`).
    #[arg(long)]
    pub denoise: bool,
}

/// One configuration of the sweep.
#[derive(Clone, Debug)]
struct Config {
    label: String,
    backend: Backend,
    settings: TraceSettings,
    spp_max: u32,
    env_share: EnvironmentShare,
}

/// One point of a configuration's convergence curve.
#[derive(Clone, Debug)]
struct Point {
    spp: u32,
    seconds: f64,
    m: ErrorMetrics,
    bias_stderr: f64,
}

fn backend_name(b: Backend) -> &'static str {
    match b {
        Backend::Cpu => "cpu",
        Backend::Gpu => "gpu",
    }
}

fn configs(args: &ConvergeArgs) -> Vec<Config> {
    let mut out = Vec::new();
    for &backend in &args.backend {
        if !args.preset.is_empty() {
            for &p in &args.preset {
                let (settings, spp) = p.settings(args.seed);
                out.push(Config {
                    label: format!("{} preset {}", backend_name(backend), p.name()),
                    backend,
                    settings,
                    spp_max: spp,
                    env_share: args.env_share[0],
                });
            }
            continue;
        }
        for &mis in &args.mis {
            for &max_depth in &args.max_depth {
                for &rr_depth in &args.rr_depth {
                    for &clamp in &args.clamp {
                        for &g1 in &args.g1 {
                            for (&near_mirror_alpha, &env_share) in args
                                .near_mirror_alpha
                                .iter()
                                .flat_map(|a| args.env_share.iter().map(move |s| (a, s)))
                            {
                                let mut label = format!("{} {}", backend_name(backend), mis.name());
                                if args.env_share.len() > 1 || env_share != EnvironmentShare::Auto {
                                    write!(
                                        label,
                                        " env-share {}",
                                        super::parse::env_share_name(env_share)
                                    )
                                    .ok();
                                }
                                if args.max_depth.len() > 1 || max_depth != 65 {
                                    write!(label, " depth {max_depth}").ok();
                                }
                                if args.rr_depth.len() > 1 || rr_depth != 5 {
                                    write!(label, " rr {rr_depth}").ok();
                                }
                                if clamp > 0.0 {
                                    write!(label, " clamp {clamp}").ok();
                                }
                                if args.g1.len() > 1 || g1 != G1Form::Fit {
                                    write!(label, " g1 {}", g1.name()).ok();
                                }
                                if args.near_mirror_alpha.len() > 1 || near_mirror_alpha > 0.0 {
                                    write!(label, " near-mirror {near_mirror_alpha}").ok();
                                }
                                let settings = TraceSettings {
                                    mis,
                                    max_depth,
                                    rr_depth,
                                    seed: args.seed,
                                    clamp,
                                    g1,
                                    near_mirror_alpha,
                                    ggx_compensation: args.ggx_compensation,
                                };
                                out.push(Config {
                                    label,
                                    backend,
                                    settings,
                                    spp_max: args.spp_max,
                                    env_share,
                                });
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

/// Linear RGB pixels, row-major.
type Image = Vec<[f32; 3]>;

/// A reference image and the variance of its mean (zero when read from a file).
fn reference(
    args: &ConvergeArgs,
    scene: &Scene,
    name: &str,
    w: u32,
    h: u32,
) -> Result<(Image, Image)> {
    if let Some(p) = &args.reference {
        let (rw, rh, px) = read_exr(p)?;
        if (rw, rh) != (w, h) {
            bail!(
                "reference {} is {rw}×{rh}, the sweep renders {w}×{h}: pass --width {rw} --height {rh}",
                p.display()
            );
        }
        return Ok((px, vec![[0.0; 3]; (w * h) as usize]));
    }
    // The cache key includes a hash of the scene's source and of `--env`,
    // so an edited scene or another environment never reuses a stale
    // reference.
    let stem = args.out_dir.join(format!(
        "reference-{name}-{:08x}-{w}x{h}-{}spp",
        scene_hash(
            &args.scene,
            &args
                .env
                .as_ref()
                .map_or(String::new(), |e| format!("{e:?}"))
        ),
        args.reference_spp
    ));
    let (img, var) = (
        stem.with_extension("exr"),
        stem.with_extension("variance.exr"),
    );
    if img.exists() && var.exists() {
        println!("using the cached reference {}", img.display());
        return Ok((read_exr(&img)?.2, read_exr(&var)?.2));
    }
    println!(
        "rendering a reference: {w}×{h}, {} spp, power heuristic, unbiased depth …",
        args.reference_spp
    );
    let t0 = Instant::now();
    let settings = TraceSettings {
        seed: 0x5eed_0000 ^ args.seed,
        ..Default::default()
    };
    let film = glint_core::progressive::render(scene, &settings, w, h, args.reference_spp);
    println!(
        "reference took {:.1} s; cached as {}",
        t0.elapsed().as_secs_f64(),
        img.display()
    );
    let (mean, v) = (film.mean(), film.variance_of_mean());
    save_image(&img, w, h, &mean, 0.0)?;
    save_image(&var, w, h, &v, 0.0)?;
    Ok((mean, v))
}

/// FNV-1a of the scene's source text (built-in) or file bytes, then of
/// `extra`.
fn scene_hash(spec: &str, extra: &str) -> u32 {
    let mut bytes: Vec<u8> = match glint_core::builtin::scene(spec) {
        Some((_, text)) => text.as_bytes().to_vec(),
        None => std::fs::read(spec).unwrap_or_default(),
    };
    bytes.extend_from_slice(extra.as_bytes());
    bytes.iter().fold(0x811c_9dc5u32, |h, &b| {
        (h ^ u32::from(b)).wrapping_mul(0x0100_0193)
    })
}

/// The pixels whose ray through the pixel centre first hits `material`.
fn region_pixels(scene: &Scene, material: &str, w: u32, h: u32) -> Result<Vec<usize>> {
    let Some(m) = scene.material_index(material) else {
        bail!(
            "--region {material}: the scene has no such material (it has: {})",
            scene.material_names().join(", ")
        );
    };
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (u, v) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            let ray = scene.camera().ray(u, v, w as f32 / h as f32);
            if let Some(hit) = scene.intersect_camera_ray(&ray)
                && scene.surface(&ray, &hit).material as usize == m
            {
                out.push((y * w + x) as usize);
            }
        }
    }
    if out.is_empty() {
        bail!("--region {material}: no pixel's centre ray hits it at {w}×{h}");
    }
    println!("region '{material}': {} of {} pixels", out.len(), w * h);
    Ok(out)
}

fn is_ladder(spp: u32, max: u32) -> bool {
    spp.is_power_of_two() || spp == max
}

/// The pixels of `v` that `region` keeps (all without one).
fn pick(v: &[[f32; 3]], region: Option<&[usize]>) -> Vec<[f32; 3]> {
    match region {
        Some(r) => r.iter().map(|&i| v[i]).collect(),
        None => v.to_vec(),
    }
}

/// What a sweep's points are measured against: the reference image, the
/// variance of its mean, and the pixels compared (all without a region).
struct Reference<'a> {
    mean: &'a [[f32; 3]],
    variance: &'a [[f32; 3]],
    region: Option<&'a [usize]>,
}

/// The error of `image` against the reference, with the reference's own
/// noise removed from the squared errors (unbiased against the truth;
/// floored at 1e-12 so that log plots stay finite).
fn image_metrics(image: &[[f32; 3]], r: &Reference) -> ErrorMetrics {
    let region = r.region;
    let (reference, ref_var) = (&pick(r.mean, region)[..], &pick(r.variance, region)[..]);
    let mut m = compare(&pick(image, region), reference);
    let (rel_noise, mse_noise) = reference_noise(reference, ref_var);
    m.relmse = (m.relmse - rel_noise).max(1e-12);
    m.rmse = (m.rmse * m.rmse - mse_noise).max(1e-24).sqrt();
    m
}

fn point(film: &Film, r: &Reference, seconds: f64) -> Point {
    let region = r.region;
    let (reference, ref_var) = (&pick(r.mean, region)[..], &pick(r.variance, region)[..]);
    let m = image_metrics(&film.mean(), r);
    let se = relative_bias_stderr(&pick(&film.variance_of_mean(), region), reference);
    let se_ref = relative_bias_stderr(ref_var, reference);
    Point {
        spp: film.passes,
        seconds,
        m,
        bias_stderr: (se * se + se_ref * se_ref).sqrt(),
    }
}

/// A ladder point denoised: the time to it (the passes' and the
/// denoise's), its error, and both images (for FLIP and the pictures).
struct Denoised {
    spp: u32,
    seconds: f64,
    m: ErrorMetrics,
    raw: Image,
    denoised: Image,
}

fn run_config(
    c: &Config,
    scene: &Scene,
    gpu: Option<&GpuContext>,
    (w, h): (u32, u32),
    r: &Reference,
    oidn: Option<&Oidn>,
) -> Result<(Vec<Point>, Vec<Denoised>)> {
    let mut points = Vec::new();
    let mut denoised = Vec::new();
    let opts = backend::Options {
        features: oidn.is_some(),
        ..backend::Options::default()
    };
    let mut renderer = backend::open(c.backend, scene, &c.settings, (w, h), gpu, opts)?;
    progressive::run(renderer.as_mut(), |g, seconds| {
        if is_ladder(g.passes(), c.spp_max) {
            let film = g.film()?;
            points.push(point(&film, r, seconds));
            if let (Some(oidn), Some(f)) = (oidn, g.features()?) {
                let inputs = DenoiserInputs::new(&film, &f);
                let t0 = Instant::now();
                let image = inputs.denoise(oidn)?;
                denoised.push(Denoised {
                    spp: film.passes,
                    seconds: seconds + t0.elapsed().as_secs_f64(),
                    m: image_metrics(&image, r),
                    raw: inputs.color,
                    denoised: image,
                });
            }
        }
        Ok(g.passes() < c.spp_max)
    })?;
    Ok((points, denoised))
}

/// The Python that runs FLIP: `GLINT_FLIP_PYTHON`, else the one of the
/// virtual environment beside the loaded OIDN (`.oidn/lib/…` →
/// `.oidn/venv/bin/python`).
fn flip_python(oidn: &Oidn) -> PathBuf {
    match std::env::var_os("GLINT_FLIP_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => oidn
            .path()
            .parent()
            .and_then(Path::parent)
            .map(|d| d.join("venv").join("bin").join("python"))
            .unwrap_or_else(|| PathBuf::from("python3")),
    }
}

/// Fails, before any rendering, where FLIP's Python cannot import
/// flip-evaluator and numpy.
fn check_flip(oidn: &Oidn) -> Result<()> {
    let python = flip_python(oidn);
    let ok = std::process::Command::new(&python)
        .args(["-c", "import flip_evaluator, numpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        bail!(
            "--denoise measures FLIP with {}, which cannot import flip_evaluator and numpy: run scripts/install-oidn.sh --flip, or set GLINT_FLIP_PYTHON to a Python that has them",
            python.display()
        );
    }
    Ok(())
}

/// NVIDIA's FLIP (the pip package flip-evaluator, in `.oidn/venv` from
/// `scripts/install-oidn.sh --flip`, or the Python `GLINT_FLIP_PYTHON`
/// names): mean HDR-FLIP of each test image against the reference, all
/// under the exposures FLIP picks for the reference. The images go to it
/// as raw little-endian f32 RGB.
fn flip(
    oidn: &Oidn,
    dir: &Path,
    (w, h): (u32, u32),
    reference: &[[f32; 3]],
    tests: &[&[[f32; 3]]],
) -> Result<Vec<f64>> {
    const SCRIPT: &str = r#"
import sys, numpy as np, flip_evaluator as flip
w, h = int(sys.argv[1]), int(sys.argv[2])
load = lambda p: np.fromfile(p, dtype="<f4").reshape(h, w, 3)
ref = load(sys.argv[3])
params = {}
for t in sys.argv[4:]:
    _, mean, params = flip.evaluate(ref, load(t), "HDR", applyMagma=False, parameters=params)
    print(mean)
"#;
    let python = flip_python(oidn);
    let raw = |name: String, img: &[[f32; 3]]| -> Result<PathBuf> {
        let p = dir.join(name);
        let bytes: Vec<u8> = img.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        std::fs::write(&p, bytes)?;
        Ok(p)
    };
    let mut args = vec![raw("flip-reference.f32".into(), reference)?];
    for (i, t) in tests.iter().enumerate() {
        args.push(raw(format!("flip-test-{i}.f32"), t)?);
    }
    let out = std::process::Command::new(&python)
        .args(["-c", SCRIPT, &w.to_string(), &h.to_string()])
        .args(&args)
        .output()
        .with_context(|| format!("FLIP needs {}: run scripts/install-oidn.sh --flip, or set GLINT_FLIP_PYTHON to a Python with flip-evaluator and numpy", python.display()))?;
    for p in &args {
        let _ = std::fs::remove_file(p);
    }
    if !out.status.success() {
        bail!(
            "FLIP ({}) failed: {}; scripts/install-oidn.sh --flip installs flip-evaluator",
            python.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let means: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .context("FLIP printed something else than its means")?;
    if means.len() != tests.len() {
        bail!(
            "FLIP printed {} means for {} images",
            means.len(),
            tests.len()
        );
    }
    Ok(means)
}

/// `--denoise`'s report: STEM-denoise.csv, a raw | denoised | reference
/// picture per ladder point (STEM-strip-Nspp.png), and the table's section
/// (per point: relMSE and FLIP raw and denoised, the bias of each image's
/// mean against the raw's ±σ), which it returns.
fn denoise_report(
    oidn: &Oidn,
    args: &ConvergeArgs,
    stem: &str,
    (w, h): (u32, u32),
    r: &Reference,
    runs: &[(Config, Vec<Point>, Vec<Denoised>)],
) -> Result<String> {
    let tests: Vec<&[[f32; 3]]> = runs
        .iter()
        .flat_map(|(_, _, d)| d.iter().flat_map(|d| [&d.raw[..], &d.denoised[..]]))
        .collect();
    let reference = pick(r.mean, None);
    let flips = flip(oidn, &args.out_dir, (w, h), &reference, &tests)?;
    let mut flips = flips.chunks_exact(2);
    let mut csv = String::from(
        "config,spp,seconds_raw,seconds_denoised,relmse_raw,relmse_denoised,flip_raw,flip_denoised,relative_bias_raw,relative_bias_denoised,bias_stderr_raw\n",
    );
    let mut md = format!(
        "\n### Denoised (Open Image Denoise, {})\n\n| config | spp | relMSE raw | relMSE denoised | FLIP raw | FLIP denoised | bias raw | bias denoised (±σ of the raw mean) |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
        oidn.path().display()
    );
    for (c, points, denoised) in runs {
        for (p, d) in points.iter().zip(denoised) {
            let f = flips.next().context("a FLIP pair per point")?;
            writeln!(
                csv,
                "{},{},{:.6},{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                c.label,
                d.spp,
                p.seconds,
                d.seconds,
                p.m.relmse,
                d.m.relmse,
                f[0],
                f[1],
                p.m.relative_bias,
                d.m.relative_bias,
                p.bias_stderr
            )
            .ok();
            writeln!(
                md,
                "| {} | {} | {:.2e} | {:.2e} | {:.4} | {:.4} | {:+.2}% | {:+.2}% ± {:.2}% |",
                c.label,
                d.spp,
                p.m.relmse,
                d.m.relmse,
                f[0],
                f[1],
                100.0 * p.m.relative_bias,
                100.0 * d.m.relative_bias,
                100.0 * p.bias_stderr
            )
            .ok();
            // The picture: raw | denoised | reference, side by side.
            let mut strip = Vec::with_capacity((3 * w * h) as usize);
            for y in 0..h as usize {
                for img in [&d.raw[..], &d.denoised[..], &reference[..]] {
                    strip.extend_from_slice(&img[y * w as usize..(y + 1) * w as usize]);
                }
            }
            let label = c.label.replace(' ', "-");
            let png = args
                .out_dir
                .join(format!("{stem}-{label}-strip-{}spp.png", d.spp));
            save_image_tonemapped(
                &png,
                3 * w,
                h,
                &strip,
                0.0,
                glint_core::tonemap::Tonemap::Clamp,
            )?;
        }
    }
    std::fs::write(args.out_dir.join(format!("{stem}-denoise.csv")), csv)?;
    md.push_str("\nFLIP: mean HDR-FLIP (NVIDIA, flip-evaluator) against the reference, under the exposures FLIP picks for it; relMSE as above. The denoised image's time adds its denoise to the passes'.\n");
    Ok(md)
}

/// Time at which relMSE first reaches `target`, interpolated log-log
/// between the ladder points around the crossing.
fn time_to(points: &[Point], target: f64) -> Option<f64> {
    let first = points.first()?;
    if first.m.relmse <= target {
        return Some(first.seconds);
    }
    for w in points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if b.m.relmse <= target && a.m.relmse > target && b.m.relmse > 0.0 {
            let t = (target.ln() - a.m.relmse.ln()) / (b.m.relmse.ln() - a.m.relmse.ln());
            return Some((a.seconds.ln() + t * (b.seconds.ln() - a.seconds.ln())).exp());
        }
    }
    None
}

/// One CSV row per point of configuration `c`.
fn csv_rows(csv: &mut String, name: &str, c: &Config, points: &[Point]) {
    for p in points {
        let s = &c.settings;
        writeln!(
            csv,
            "{name},{},{},{},{},{},{},{},{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
            c.label,
            backend_name(c.backend),
            s.mis.name(),
            s.max_depth,
            s.rr_depth,
            s.clamp,
            p.spp,
            p.seconds,
            p.m.rmse,
            p.m.relmse,
            p.m.firefly_fraction,
            p.m.p999,
            p.m.relative_bias,
            p.bias_stderr
        )
        .ok();
    }
}

/// The Markdown table's row of configuration `c`: the time to each relMSE
/// target (measured, or extrapolated as 1/N when unbiased), the last
/// point's relMSE, fireflies and bias, and the samples per second.
fn table_row(c: &Config, points: &[Point], w: u32, h: u32) -> String {
    let last = points.last().expect("run_config returns points");
    let biased = last.m.relative_bias.abs() > 4.0 * last.bias_stderr;
    // Not reached: for an unbiased setting relMSE falls as 1/N, so the
    // time scales as relMSE_last / target from the last point.
    let fmt_t = |target: f64| match time_to(points, target) {
        Some(t) => format!("{t:.2} s"),
        None if !biased => format!(
            "≈ {:.1} s (extrapolated 1/N)",
            last.seconds * last.m.relmse / target
        ),
        None => format!("never (biased; {:.1e} at {} spp)", last.m.relmse, last.spp),
    };
    let sps = f64::from(w) * f64::from(h) * f64::from(last.spp) / last.seconds.max(1e-9);
    let mut row = String::new();
    writeln!(
        row,
        "| {} | {} | {} | {:.2e} | {:.2}% | {:+.2}% ± {:.2}%{} | {:.2e} |",
        c.label,
        fmt_t(1e-2),
        fmt_t(1e-3),
        last.m.relmse,
        100.0 * last.m.firefly_fraction,
        100.0 * last.m.relative_bias,
        100.0 * last.bias_stderr,
        if biased { " **biased**" } else { "" },
        sps
    )
    .ok();
    row
}

pub fn run(args: &ConvergeArgs) -> Result<()> {
    if args.spp_max == 0 || args.reference_spp == 0 {
        bail!("--spp-max and --reference-spp must be at least 1");
    }
    let opts = LoadOptions {
        environment: super::render::environment_choice(args.env.as_ref())?,
        ..LoadOptions::default()
    };
    let scene = load_scene(&args.scene, &opts)
        .with_context(|| format!("cannot load scene '{}'", args.scene))?;
    let w = args.width;
    let h = args
        .height
        .unwrap_or(((w as f32 / scene.camera().aspect).round() as u32).max(1));
    if w == 0 || h == 0 || w > 4096 || h > 4096 {
        bail!("{w}×{h} is out of range for a convergence study: use 1..=4096 (64 is typical)");
    }
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("cannot create {}", args.out_dir.display()))?;
    let name: String = Path::new(&args.scene)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| args.scene.clone());
    let (reference, ref_var) = reference(args, &scene, &name, w, h)?;
    let region = match &args.region {
        Some(material) => Some(region_pixels(&scene, material, w, h)?),
        None => None,
    };
    // The denoiser and FLIP's Python before any rendering: a missing one
    // is an error now.
    let oidn = match args.denoise {
        true => {
            let oidn = Oidn::load()?;
            check_flip(&oidn)?;
            Some(oidn)
        }
        false => None,
    };
    let gpu = if args.backend.contains(&Backend::Gpu) {
        let ctx = GpuContext::new(&AdapterChoice::from_env(AdapterChoice::Any))?;
        println!("adapter: {}", ctx.adapter_description());
        Some(ctx)
    } else {
        None
    };

    let mut csv = String::from(
        "scene,config,backend,mis,max_depth,rr_depth,clamp,spp,seconds,rmse,relmse,firefly_fraction,p999,relative_bias,bias_stderr\n",
    );
    let mut table = format!(
        "| {name} ({w}×{h}) | time to relMSE 1e-2 | time to relMSE 1e-3 | relMSE at max spp | fireflies | bias (±1σ) | samples/s |\n| --- | --- | --- | --- | --- | --- | --- |\n"
    );
    let mut series = Vec::new();
    let mut denoised_runs = Vec::new();
    for c in configs(args) {
        let against = Reference {
            mean: &reference,
            variance: &ref_var,
            region: region.as_deref(),
        };
        let shared;
        let scene = if c.env_share == scene.environment_share() {
            &scene
        } else {
            let mut s = scene.clone();
            s.set_environment_share(c.env_share);
            shared = s;
            &shared
        };
        let (points, denoised) =
            run_config(&c, scene, gpu.as_ref(), (w, h), &against, oidn.as_ref())?;
        let last = points.last().context("no points")?;
        csv_rows(&mut csv, &name, &c, &points);
        table.push_str(&table_row(&c, &points, w, h));
        println!(
            "{}: {} spp in {:.2} s, relMSE {:.3e}, bias {:+.3}% ± {:.3}%",
            c.label,
            last.spp,
            last.seconds,
            last.m.relmse,
            100.0 * last.m.relative_bias,
            100.0 * last.bias_stderr
        );
        series.push(Series {
            label: c.label.clone(),
            points_time: points.iter().map(|p| (p.seconds, p.m.relmse)).collect(),
            points_spp: points
                .iter()
                .map(|p| (f64::from(p.spp), p.m.relmse))
                .collect(),
        });
        if !denoised.is_empty() {
            series.push(Series {
                label: format!("{} denoised", c.label),
                points_time: denoised.iter().map(|d| (d.seconds, d.m.relmse)).collect(),
                points_spp: denoised
                    .iter()
                    .map(|d| (f64::from(d.spp), d.m.relmse))
                    .collect(),
            });
            denoised_runs.push((c, points, denoised));
        }
    }
    writeln!(
        table,
        "\nReference: {}. relMSE uses ε = 1e-2, with the reference's own noise subtracted (unbiased against the truth); fireflies = pixels whose error exceeds 10× the median; bias = relative error of the image mean, **biased** where it exceeds 4σ.",
        match &args.reference {
            Some(p) => p.display().to_string(),
            None => format!("glint, {} spp, power heuristic, unbiased depth", args.reference_spp),
        }
    )
    .ok();
    let stem = args
        .name
        .clone()
        .unwrap_or_else(|| format!("converge-{name}"));
    let csv_path = args.out_dir.join(format!("{stem}.csv"));
    let md_path = args.out_dir.join(format!("{stem}.md"));
    std::fs::write(&csv_path, csv)?;
    if let Some(oidn) = &oidn {
        let against = Reference {
            mean: &reference,
            variance: &ref_var,
            region: region.as_deref(),
        };
        let section = denoise_report(oidn, args, &stem, (w, h), &against, &denoised_runs)?;
        table.push_str(&section);
    }
    std::fs::write(&md_path, &table)?;
    let plot = args.out_dir.join(&stem);
    error_plot(
        &format!("{name}: relMSE against time and samples ({w}×{h})"),
        &series,
        &plot,
    )?;
    println!("{table}");
    println!(
        "wrote {}, {}, {}",
        csv_path.display(),
        md_path.display(),
        plot.with_extension("png").display()
    );
    Ok(())
}
