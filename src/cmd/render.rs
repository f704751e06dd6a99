//! `glint render`: a progressive render of a scene to EXR or PNG.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use glint_core::file::{LoadOptions, load_scene};
use glint_core::film::{MAX_FILM_BYTES, MAX_SIDE, film_bytes};
use glint_core::image_io::save_image;
use glint_core::integrator::{DEFAULT_MAX_DEPTH, DEFAULT_RR_DEPTH, TraceSettings};
use glint_core::mis::MisMode;
use glint_gpu::GpuContext;
use glint_gpu::device::AdapterChoice;

use super::progressive;
use indicatif::{ProgressBar, ProgressStyle};

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Backend {
    /// glint-core, the reference (rayon over rows).
    Cpu,
    /// glint-gpu, the WGSL mirror (adapter chosen by GLINT_ADAPTER).
    Gpu,
}

#[derive(Args)]
pub struct RenderArgs {
    /// A built-in scene (mirrors, mirrors-meshes, two-spheres, cornell) or a .toml/.gltf/.glb file.
    #[arg(default_value = "mirrors")]
    pub scene: String,
    /// Samples per pixel (default 64 when --time is not given).
    #[arg(long, conflicts_with = "time")]
    pub spp: Option<u32>,
    /// Render for this many seconds instead of a fixed spp.
    #[arg(long)]
    pub time: Option<f64>,
    /// Image width (default: from --height and the camera's aspect, or 256 rows).
    #[arg(long)]
    pub width: Option<u32>,
    #[arg(long)]
    pub height: Option<u32>,
    /// How light sampling and BRDF sampling are combined.
    #[arg(long, default_value = "power")]
    pub mis: MisMode,
    /// Path segments (Mitsuba's max_depth: 2 = direct light only) [default: 65].
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// Depth from which Russian roulette may end paths (unbiased).
    #[arg(long, default_value_t = DEFAULT_RR_DEPTH)]
    pub rr_depth: u32,
    #[arg(long, default_value_t = 0)]
    pub seed: u32,
    /// Firefly clamp on the indirect light of each pixel sample (0 = off;
    /// biased: `glint converge` measures what it removes) [default: 0].
    #[arg(long)]
    pub clamp: Option<f32>,
    /// Output image: .exr (linear float) or .png (sRGB).
    #[arg(long, default_value = "render.png")]
    pub out: PathBuf,
    /// PNG exposure in stops (the EXR is always linear and unscaled).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub exposure: f32,
    /// The glTF camera to use (node or camera name), or `auto` to frame the
    /// scene's bounds (what a scene without a camera gets).
    #[arg(long)]
    pub camera: Option<String>,
    /// A constant environment radiance R,G,B (linear) replacing the scene's
    /// own; a scene without light then gets no studio lights.
    #[arg(long, value_parser = super::parse::rgb, value_name = "R,G,B")]
    pub env: Option<glint_core::glam::Vec3>,
    #[arg(long, value_enum, default_value = "cpu")]
    pub backend: Backend,
    /// A quality preset (draft, preview, final): sets spp, depth and clamp
    /// unless those are given explicitly.
    #[arg(long, value_enum)]
    pub preset: Option<super::preset::Preset>,
    /// GPU: keep every code path in the pipeline instead of specialising it
    /// to the scene (for measuring what specialisation buys).
    #[arg(long)]
    pub no_specialize: bool,
}

fn image_size(args: &RenderArgs, aspect: f32) -> Result<(u32, u32)> {
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let (w, h) = match (args.width, args.height) {
        (Some(w), Some(h)) => (w, h),
        (Some(w), None) => (w, ((w as f32 / aspect).round() as u32).max(1)),
        (None, Some(h)) => (((h as f32 * aspect).round() as u32).max(1), h),
        (None, None) => (((256.0 * aspect).round() as u32).max(1), 256),
    };
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE {
        bail!("image size {w}×{h} is out of range: width and height must be in 1..={MAX_SIDE}");
    }
    let bytes = film_bytes(w, h);
    if bytes > MAX_FILM_BYTES {
        bail!(
            "a {w}×{h} render needs {:.1} GiB of accumulation memory, over glint's limit of {} GiB: render fewer pixels",
            bytes as f64 / f64::from(1u32 << 30),
            MAX_FILM_BYTES >> 30
        );
    }
    Ok((w, h))
}

pub fn run(args: &RenderArgs) -> Result<()> {
    if args.spp == Some(0) {
        bail!("--spp 0 renders nothing: give at least 1");
    }
    if let Some(t) = args.time {
        if !(t.is_finite() && t > 0.0) {
            bail!("--time {t} must be a positive number of seconds");
        }
    }
    if args.max_depth == Some(0) {
        bail!(
            "--max-depth 0 traces nothing: 1 shows emitters only, 2 direct light, the default {DEFAULT_MAX_DEPTH} is unbiased"
        );
    }
    let ext = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("png") | Some("exr")) {
        bail!(
            "--out {}: use a .png (sRGB) or .exr (linear float) file name",
            args.out.display()
        );
    }
    let t_load = Instant::now();
    let scene = load_scene(
        &args.scene,
        &LoadOptions {
            camera: args.camera.clone(),
            environment: args.env,
        },
    )
    .with_context(|| format!("cannot load scene '{}'", args.scene))?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let (width, height) = image_size(args, scene.camera.aspect)?;
    let bvh_nodes = scene.bvh.as_ref().map_or(0, |b| b.nodes.len());
    println!(
        "scene {}: {} triangles, {} spheres, {} emitters, {} BVH nodes; loaded in {:.3} s",
        args.scene,
        scene.triangles.len(),
        scene.spheres.len(),
        scene.lights.lights.len(),
        bvh_nodes,
        t_load.elapsed().as_secs_f64()
    );
    let (preset, preset_spp) = match args.preset {
        Some(p) => {
            let (s, spp) = p.settings(args.seed);
            (Some(s), Some(spp))
        }
        None => (None, None),
    };
    let settings = TraceSettings {
        mis: args.mis,
        max_depth: args
            .max_depth
            .or(preset.map(|p| p.max_depth))
            .unwrap_or(DEFAULT_MAX_DEPTH),
        rr_depth: preset.map_or(args.rr_depth, |p| p.rr_depth.min(args.rr_depth)),
        seed: args.seed,
        clamp: args.clamp.or(preset.map(|p| p.clamp)).unwrap_or(0.0),
    };
    let target_spp = args
        .spp
        .or(preset_spp.filter(|_| args.time.is_none()))
        .unwrap_or(if args.time.is_some() { u32::MAX } else { 64 });
    let budget = args.time.map(Duration::from_secs_f64);

    let bar = if std::io::stderr().is_terminal() {
        let b = match budget {
            Some(d) => ProgressBar::new(d.as_millis() as u64),
            None => ProgressBar::new(u64::from(target_spp)),
        };
        b.set_style(
            ProgressStyle::with_template("{bar:40} {msg} [{elapsed_precise}]")
                .expect("valid template"),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let gpu = match args.backend {
        Backend::Gpu => {
            let ctx = GpuContext::new(&AdapterChoice::from_env(AdapterChoice::Any))?;
            println!("adapter: {}", ctx.adapter_name);
            Some(ctx)
        }
        Backend::Cpu => None,
    };
    let mut renderer =
        progressive::open(args.backend, &scene, &settings, width, height, gpu.as_ref())?;
    let seconds = progressive::run(renderer.as_mut(), |r, seconds| {
        let passes = r.passes();
        bar.set_message(format!("{passes} spp"));
        Ok(match budget {
            Some(d) => {
                bar.set_position((seconds * 1e3) as u64);
                seconds < d.as_secs_f64() && passes < target_spp
            }
            None => {
                bar.set_position(u64::from(passes));
                passes < target_spp
            }
        })
    })?;
    let film = renderer.into_film()?;
    bar.finish_and_clear();
    save_image(&args.out, width, height, &film.mean(), args.exposure)?;
    if film.dropped > 0 {
        eprintln!(
            "warning: {} non-finite samples were dropped (counted as black)",
            film.dropped
        );
    }
    let backend = if args.backend == Backend::Gpu {
        "gpu"
    } else {
        "cpu"
    };
    println!(
        "wrote {} ({width}×{height}, {} spp, mis {}, {backend})",
        args.out.display(),
        film.passes,
        args.mis.name()
    );
    let sps = f64::from(width) * f64::from(height) * f64::from(film.passes) / seconds.max(1e-9);
    println!(
        "spp={} seconds={seconds:.3} samples_per_second={sps:.0}",
        film.passes
    );
    Ok(())
}
