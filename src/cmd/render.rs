//! `glint render`: a progressive render of a scene to EXR or PNG.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Args;
use glint_core::brdf::G1Form;
use glint_core::film::{FeatureFilms, Film, MAX_FILM_BYTES, MAX_SIDE, film_bytes};
use glint_core::geometry::NO_UV;
use glint_core::image_io::{auto_exposure, save_image, save_image_tonemapped};
use glint_core::integrator::{DEFAULT_MAX_DEPTH, DEFAULT_RR_DEPTH, TraceSettings};
use glint_core::io::{EnvironmentChoice, LoadOptions, load_scene};
use glint_core::light::{Environment, environment_map};
use glint_core::mis::MisMode;
use glint_gpu::GpuContext;
use glint_gpu::device::AdapterChoice;

use super::backend::{self, Backend};
use super::parse::Exposure;
use glint_core::progressive;
use indicatif::{ProgressBar, ProgressStyle};

/// Seconds between progress lines when stderr is not a terminal.
const LOG_EVERY_S: f64 = 5.0;

#[derive(Args)]
pub struct RenderArgs {
    /// A built-in scene (mirrors, mirrors-meshes, two-spheres, cornell) or a .toml, .gltf, .glb or .obj file.
    #[arg(default_value = "mirrors")]
    pub scene: String,
    /// Samples per pixel (default 64 when --time is not given).
    #[arg(long, conflicts_with = "time", allow_negative_numbers = true, value_parser = super::parse::count)]
    pub spp: Option<u32>,
    /// Render for this many seconds instead of a fixed spp.
    #[arg(long)]
    pub time: Option<f64>,
    /// Image width in pixels (default: from --height and the camera's
    /// aspect).
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse::count)]
    pub width: Option<u32>,
    /// Image height in pixels (default: from --width and the camera's
    /// aspect, or 256 when neither is given).
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse::count)]
    pub height: Option<u32>,
    /// How light sampling and BRDF sampling are combined: none (BRDF
    /// sampling only), equal (the chapter's 1/2 weights, fireflies),
    /// balance, power.
    #[arg(long, default_value = "power")]
    pub mis: MisMode,
    /// Path segments (Mitsuba's max_depth: 2 = direct light only) [default: 65].
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// Depth from which Russian roulette may end paths (unbiased).
    #[arg(long, default_value_t = DEFAULT_RR_DEPTH)]
    pub rr_depth: u32,
    /// Random seed of the per-pixel sample streams.
    #[arg(long, default_value_t = 0)]
    pub seed: u32,
    /// Firefly clamp on the indirect light of each pixel sample (0 = off;
    /// biased: `glint converge` measures what it removes) [default: 0].
    #[arg(long, allow_negative_numbers = true, value_parser = super::parse::non_negative)]
    pub clamp: Option<f32>,
    /// Smith G1 of the Phong lobes: fit (the chapter's rational fit) or
    /// exact (the closed form it fits).
    #[arg(long, default_value = "fit")]
    pub g1: G1Form,
    /// The near-mirror rule: skip light sampling at surfaces with Kd = 0 and
    /// alpha at or above this (0 = off; docs/speed-vs-accuracy.md measures it).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = super::parse::non_negative)]
    pub near_mirror_alpha: f32,
    /// Energy compensation of glTF's GGX lobes (Turquin 2019): the light
    /// single scattering loses between microfacets, returned (off: glTF's
    /// BRDF has none; docs/speed-vs-accuracy.md measures both).
    #[arg(long)]
    pub ggx_compensation: bool,
    /// Output image: .exr (linear float) or .png (sRGB).
    #[arg(long, default_value = "render.png")]
    pub out: PathBuf,
    /// PNG exposure in stops, or `auto`: the image's log-average luminance
    /// at middle grey 0.18 (the EXR is always linear and unscaled).
    #[arg(long, default_value = "0", allow_hyphen_values = true, value_parser = super::parse::exposure)]
    pub exposure: Exposure,
    /// The PNG's tone mapper, after the exposure: clamp (each channel held
    /// to 1), neutral (Khronos PBR Neutral), agx (AgX) or aces (Hill's ACES
    /// fit); docs/cli.md. The EXR stays linear.
    #[arg(long, default_value = "clamp", value_parser = super::parse::tonemap)]
    pub tonemap: glint_core::tonemap::Tonemap,
    /// The glTF camera to use (node or camera name), or `auto` to frame the
    /// scene's bounds (what a scene without a camera gets).
    #[arg(long)]
    pub camera: Option<String>,
    /// The scene of a glTF file with several (numbered from 0; the file's
    /// default scene otherwise).
    #[arg(long = "scene", id = "scene_index", value_name = "N")]
    pub scene_index: Option<usize>,
    /// Which glTF meshes drawn more than once are stored once, with
    /// instances: `auto` (where flattening would copy at least 65,536
    /// triangles), `always`, or `never` (every draw flattened).
    #[arg(long, value_enum, default_value = "auto")]
    pub instancing: InstancingArg,
    /// The BRDF of a glTF file's materials: `ggx`, glTF 2.0's own (GGX,
    /// height-correlated Smith, the metallic mix), or `phong`, the
    /// chapter's Cook–Torrance through Walter's Beckmann-to-Phong map, for
    /// comparison. Scene files keep the chapter's model.
    #[arg(long = "gltf-brdf", value_enum, default_value = "ggx")]
    pub gltf_brdf: GltfBrdfArg,
    /// An environment replacing the scene's own: an equirectangular .hdr or
    /// .exr map (its centre faces −Z, +Y up), a constant radiance R,G,B
    /// (linear), `studio` (glint's studio environment, a glTF file's
    /// default) or `none` (the scene's own lights alone); a scene without
    /// light then gets no studio lights, unless `none`.
    #[arg(long, value_parser = super::parse::env, value_name = "FILE|R,G,B|studio|none")]
    pub env: Option<super::parse::EnvArg>,
    /// How often a light sample goes to the environment when the scene has
    /// other lights too: `auto` (measured where the camera looks, at load),
    /// `half` (pbrt-v4's rule), `power` (by its power π·L·4πr², like every
    /// other emitter), or a probability in (0, 1).
    #[arg(long, value_parser = super::parse::env_share, default_value = "auto", value_name = "auto|half|power|P")]
    pub env_share: glint_core::light::EnvironmentShare,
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
    /// Write the image denoised by Intel Open Image Denoise 2.x (its `RT`
    /// filter, given the albedo and normal features): the library is
    /// loaded at run time (`scripts/install-oidn.sh`; docs/denoising.md).
    #[arg(long)]
    pub denoise: bool,
    /// Also write the denoiser's features beside `--out`: NAME-albedo.EXT
    /// and NAME-normal.EXT (in a PNG the normal as n/2 + 1/2, sRGB-encoded
    /// as every PNG; an EXR holds the values); with --denoise, NAME-raw.EXT
    /// too (the image before denoising).
    #[arg(long)]
    pub aux: bool,
}

/// Fails before any rendering when `out` cannot be written: its directory
/// must exist and take a file (a probe file is created and removed).
fn check_writable(out: &std::path::Path) -> Result<()> {
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        bail!(
            "--out {}: the directory {} does not exist: create it, or write elsewhere",
            out.display(),
            dir.display()
        );
    }
    let probe = dir.join(format!(".glint-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("--out {}: cannot write in {}", out.display(), dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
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
    // (0 is refused by the flags' parser.)
    for (flag, v) in [("--width", args.width), ("--height", args.height)] {
        if let Some(v) = v.filter(|&v| v > MAX_SIDE) {
            bail!("{flag} {v} is out of range: give 1..={MAX_SIDE} pixels");
        }
    }
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE {
        bail!("image size {w}×{h} is out of range: width and height must be in 1..={MAX_SIDE}");
    }
    // The denoiser's features are two more films of the same size.
    let films = if args.denoise || args.aux { 3 } else { 1 };
    let bytes = films * film_bytes(w, h);
    if bytes > MAX_FILM_BYTES {
        bail!(
            "a {w}×{h} render{} needs {:.1} GiB of accumulation memory, over glint's limit of {} GiB: render fewer pixels",
            if films > 1 {
                " with the denoiser's features"
            } else {
                ""
            },
            bytes as f64 / f64::from(1u32 << 30),
            MAX_FILM_BYTES >> 30
        );
    }
    Ok((w, h))
}

pub fn run(args: &RenderArgs) -> Result<()> {
    check_args(args)?;
    // The adapter first: a glTF scene its bindings cannot hold is refused
    // from the file's counts, before the load makes it.
    let gpu = match args.backend {
        Backend::Gpu => {
            let ctx = GpuContext::new(&AdapterChoice::from_env(AdapterChoice::Any))?;
            println!("adapter: {}", ctx.adapter_description());
            Some(ctx)
        }
        Backend::Cpu => None,
    };
    let t_load = Instant::now();
    let mut scene = load_scene(
        &args.scene,
        &LoadOptions {
            camera: args.camera.clone(),
            environment: environment_choice(args.env.as_ref())?,
            scene: args.scene_index,
            instancing: args.instancing.into(),
            gltf_brdf: args.gltf_brdf.into(),
            triangle_capacity: gpu.as_ref().map(GpuContext::triangle_capacity),
        },
    )
    .with_context(|| format!("cannot load scene '{}'", args.scene))?;
    if args.env_share != scene.environment_share() {
        scene.set_environment_share(args.env_share);
    }
    for w in scene.warnings() {
        eprintln!("warning: {w}");
    }
    let (width, height) = image_size(args, scene.camera().aspect)?;
    let bvh_nodes = scene.bvh().map_or(0, |b| b.binary_nodes);
    let instanced = match scene.instances() {
        Some(i) => format!(
            " ({} stored, {} instances of {} meshes)",
            scene.triangles().len(),
            i.instances.len(),
            i.meshes.len()
        ),
        None => String::new(),
    };
    println!(
        "scene {}: {} triangles{instanced}, {} spheres, {} emitters, {} BVH nodes; loaded in {:.3} s",
        args.scene,
        scene.drawn_triangles(),
        scene.spheres().len(),
        scene.lights().lights.len(),
        bvh_nodes,
        t_load.elapsed().as_secs_f64()
    );
    if !scene.triangles().is_empty() {
        println!(
            "CPU triangle data: {:.1} MB ({:.1} bytes per stored triangle: faces, vertices, BVH)",
            scene.triangle_bytes() as f64 / 1e6,
            scene.triangle_bytes() as f64 / scene.triangles().len() as f64
        );
    }
    if !scene.textures().is_empty() {
        let textured = scene
            .triangles()
            .faces
            .iter()
            .filter(|f| f.uvs != NO_UV)
            .count();
        println!(
            "CPU texture data: {:.1} MB of texels, {:.1} MB of UVs ({:.1} bytes per textured triangle)",
            scene.textures().bytes() as f64 / 1e6,
            scene.triangle_uvs().bytes() as f64 / 1e6,
            scene.triangle_uvs().bytes() as f64 / textured.max(1) as f64
        );
    }
    let lights = scene.lights();
    if let Some(env) = lights.lights.get(lights.environment as usize)
        && lights.lights.len() > 1
    {
        println!(
            "light samples: {:.3} to the environment ({}), the rest to {} other emitters by power",
            env.pmf,
            super::parse::env_share_name(scene.environment_share()),
            lights.lights.len() - 1
        );
    }
    let (settings, target_spp) = trace_settings(args);
    let budget = args.time.map(Duration::from_secs_f64);

    // The denoiser is loaded before the render: a missing library is an
    // error now, not after the render.
    let oidn = match args.denoise {
        true => Some(glint_core::denoise::Oidn::load()?),
        false => None,
    };
    let bar = progress_bar(budget, target_spp);
    let opts = backend::Options {
        features: args.denoise || args.aux,
        spec: match args.no_specialize {
            true => glint_gpu::Specialization::Generic,
            false => glint_gpu::Specialization::Scene,
        },
    };
    let mut renderer = backend::open(
        args.backend,
        &scene,
        &settings,
        (width, height),
        gpu.as_ref(),
        opts,
    )?;
    // Off a terminal (a CI log, a pipe) a line every few seconds says the
    // render is alive, with its progress and an estimate of the time left.
    let log_lines = !std::io::stderr().is_terminal();
    let mut next_line = LOG_EVERY_S;
    let seconds = progressive::run(renderer.as_mut(), |r, seconds| {
        let passes = r.passes();
        bar.set_message(format!("{passes} spp"));
        if log_lines && seconds >= next_line {
            next_line = seconds + LOG_EVERY_S;
            let done = match budget {
                Some(d) => seconds / d.as_secs_f64(),
                None => f64::from(passes) / f64::from(target_spp),
            }
            .clamp(1e-9, 1.0);
            eprintln!(
                "render: {passes} spp, {:.0}% after {seconds:.0} s, about {:.0} s left",
                100.0 * done,
                seconds * (1.0 - done) / done
            );
        }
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
    let features = renderer.features()?;
    let film = renderer.into_film()?;
    bar.finish_and_clear();
    let mean = film.mean();
    match (&oidn, &features) {
        (Some(oidn), Some(f)) => {
            let inputs = glint_core::denoise::DenoiserInputs::new(&film, f);
            let t0 = Instant::now();
            let denoised = inputs.denoise(oidn)?;
            println!(
                "denoised in {:.3} s by {}",
                t0.elapsed().as_secs_f64(),
                oidn.path().display()
            );
            // One exposure for both (`auto`'s from the raw image), so
            // that the denoised and raw PNGs compare side by side.
            let exposure = png_exposure(args, &mean);
            let size = (width, height);
            write_image(args, &args.out, &denoised, film.passes, size, exposure)?;
            if args.aux {
                let raw = beside(&args.out, "raw");
                write_image(args, &raw, &mean, film.passes, size, exposure)?;
            }
        }
        _ => {
            let exposure = png_exposure(args, &mean);
            write_image(
                args,
                &args.out,
                &mean,
                film.passes,
                (width, height),
                exposure,
            )?
        }
    }
    if let (true, Some(f)) = (args.aux, &features) {
        write_features(args, &film, f)?;
    }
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

/// Refuses arguments that would render nothing or write nowhere.
fn check_args(args: &RenderArgs) -> Result<()> {
    if args.spp == Some(0) {
        bail!("--spp 0 renders nothing: give at least 1");
    }
    if let Some(t) = args.time
        && !(t.is_finite() && t > 0.0)
    {
        bail!("--time {t} must be a positive number of seconds");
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
    check_writable(&args.out)?;
    Ok(())
}

/// The trace settings and the samples per pixel the arguments ask for:
/// each flag given explicitly, else the preset's value, else the default.
fn trace_settings(args: &RenderArgs) -> (TraceSettings, u32) {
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
        g1: args.g1,
        near_mirror_alpha: args.near_mirror_alpha,
        ggx_compensation: args.ggx_compensation,
    };
    let target_spp = args
        .spp
        .or(preset_spp.filter(|_| args.time.is_none()))
        .unwrap_or(if args.time.is_some() { u32::MAX } else { 64 });
    (settings, target_spp)
}

/// A progress bar on a terminal (of the time budget or the spp), hidden
/// elsewhere.
fn progress_bar(budget: Option<Duration>, target_spp: u32) -> ProgressBar {
    if std::io::stderr().is_terminal() {
        let b = match budget {
            Some(d) => ProgressBar::new(d.as_millis() as u64),
            None => ProgressBar::new(u64::from(target_spp)),
        };
        b.set_style(
            ProgressStyle::with_template(
                "{bar:40} {percent:>3}% {msg} [{elapsed_precise}, {eta} left]",
            )
            .expect("valid template"),
        );
        b
    } else {
        ProgressBar::hidden()
    }
}

/// Saves `pixels` (an image of `passes` spp) to `out` (a PNG at
/// `exposure` stops); where that fails the render is kept as a linear EXR
/// in the temporary directory, and the error says where.
fn write_image(
    args: &RenderArgs,
    out: &std::path::Path,
    pixels: &[[f32; 3]],
    passes: u32,
    (width, height): (u32, u32),
    exposure: f32,
) -> Result<()> {
    if let Err(e) = save_image_tonemapped(out, width, height, pixels, exposure, args.tonemap) {
        // The render is not lost: keep it as a linear EXR where a file can
        // be written, and say where.
        let keep = std::env::temp_dir().join(format!("glint-render-{}.exr", std::process::id()));
        return match save_image(&keep, width, height, pixels, 0.0) {
            Ok(()) => Err(anyhow::Error::from(e).context(format!(
                "cannot write {}; the render ({passes} spp) is kept in {}",
                out.display(),
                keep.display()
            ))),
            Err(e2) => Err(anyhow::Error::from(e).context(format!(
                "cannot write {}, nor keep the render in {} ({e2})",
                out.display(),
                keep.display()
            ))),
        };
    }
    Ok(())
}

/// `out` with `-what` before its extension.
fn beside(out: &std::path::Path, what: &str) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(Default::default, |s| s.to_string_lossy());
    let ext = out
        .extension()
        .map_or_else(Default::default, |s| s.to_string_lossy());
    out.with_file_name(format!("{stem}-{what}.{ext}"))
}

/// `--aux`: the features as the denoiser is given them, beside `--out`
/// (the albedo held to [0, 1], the normal as n/2 + 1/2 in a PNG, which is
/// sRGB-encoded as every PNG, and as it is in an EXR), unscaled.
fn write_features(args: &RenderArgs, film: &Film, f: &FeatureFilms) -> Result<()> {
    let png = !args
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    let inputs = glint_core::denoise::DenoiserInputs::new(film, f);
    let (w, h) = (inputs.width, inputs.height);
    let albedo = inputs.albedo;
    let normal: Vec<[f32; 3]> = inputs
        .normal
        .into_iter()
        .map(|n| if png { n.map(|c| c * 0.5 + 0.5) } else { n })
        .collect();
    for (what, px) in [("albedo", albedo), ("normal", normal)] {
        let path = beside(&args.out, what);
        save_image(&path, w, h, &px, 0.0)
            .with_context(|| format!("cannot write the {what} feature to {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The PNG's exposure in stops: `--exposure`'s, or for `auto` the one
/// [`auto_exposure`] picks from `pixels`, said on stderr (0, with a
/// warning, for an image with no light). An EXR needs none.
fn png_exposure(args: &RenderArgs, pixels: &[[f32; 3]]) -> f32 {
    let png = args
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    match args.exposure {
        Exposure::Stops(stops) => stops,
        Exposure::Auto if !png => 0.0,
        Exposure::Auto => match auto_exposure(pixels) {
            Some(a) => {
                eprintln!("exposure auto: {a}");
                a.stops
            }
            None => {
                eprintln!("warning: --exposure auto: no pixel received light; exposure 0");
                0.0
            }
        },
    }
}

/// The environment `--env` chooses, a map read and decoded (a warning if
/// it had to be downsampled to fit the GPU); the scene's own without it.
pub fn environment_choice(arg: Option<&super::parse::EnvArg>) -> Result<EnvironmentChoice> {
    use super::parse::EnvArg;
    let env = match arg {
        None => return Ok(EnvironmentChoice::Own),
        Some(EnvArg::None) => return Ok(EnvironmentChoice::None),
        Some(EnvArg::Studio) => glint_core::light::studio::studio_environment(),
        Some(EnvArg::Constant(c)) => Environment::constant(*c),
        Some(EnvArg::Map(path)) => map_environment(path)?,
    };
    Ok(EnvironmentChoice::Replace(env))
}

/// The environment of map file `path`.
fn map_environment(path: &std::path::Path) -> Result<Environment> {
    let bytes = std::fs::read(path)
        .with_context(|| format!("--env {}: cannot read the map", path.display()))?;
    let name = path.display().to_string();
    let (map, warning) =
        environment_map::decode(&bytes, &name, 0.0).map_err(|e| anyhow::anyhow!("--env {e}"))?;
    if let Some(w) = warning {
        eprintln!("warning: {w}");
    }
    Ok(Environment {
        radiance: glint_core::glam::Vec3::ONE,
        map: Some(map),
    })
}

/// `--gltf-brdf`.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum GltfBrdfArg {
    Ggx,
    Phong,
}

impl From<GltfBrdfArg> for glint_core::io::GltfBrdf {
    fn from(a: GltfBrdfArg) -> Self {
        match a {
            GltfBrdfArg::Ggx => Self::Ggx,
            GltfBrdfArg::Phong => Self::Phong,
        }
    }
}

/// `--instancing`.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum InstancingArg {
    Auto,
    Always,
    Never,
}

impl From<InstancingArg> for glint_core::io::Instancing {
    fn from(a: InstancingArg) -> Self {
        match a {
            InstancingArg::Auto => Self::Auto,
            InstancingArg::Always => Self::Always,
            InstancingArg::Never => Self::Never,
        }
    }
}
