//! `glint`: the command-line tool (BRDF tables, renders, convergence studies).

mod cmd;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "glint",
    version,
    about = "A progressive path tracer for tweaking Cook–Torrance materials"
)]
struct Cli {
    /// Without a command, glint opens the viewer on the built-in `mirrors` scene.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Tell what a material does: directional albedo per view angle.
    Brdf(cmd::brdf::BrdfArgs),
    /// Render a scene to EXR or PNG.
    Render(cmd::render::RenderArgs),
    /// Measure error against time and spp for a sweep of settings.
    Converge(cmd::converge::ConvergeArgs),
    /// Open the material inspector on a scene.
    View(ViewArgs),
}

#[derive(clap::Args)]
struct ViewArgs {
    /// A built-in scene or a .toml, .gltf, .glb or .obj file.
    #[arg(default_value = "mirrors")]
    scene: String,
    /// Render this many frames, then exit (smoke tests).
    #[arg(long)]
    frames: Option<u32>,
    /// With --frames: save a screenshot of the window (PNG) before exiting.
    #[arg(long, requires = "frames")]
    screenshot: Option<std::path::PathBuf>,
    /// With --frames: edit the selected material's alpha every frame for
    /// the first half (as a slider drag does), then print the frame rate
    /// while editing and the edit-to-screen times.
    #[arg(long, requires = "frames")]
    sweep_alpha: bool,
    /// The BRDF of glTF files' materials: `ggx`, glTF 2.0's own, or
    /// `phong`, the chapter's model through Walter's map, for comparison.
    #[arg(long = "gltf-brdf", value_enum, default_value = "ggx")]
    gltf_brdf: cmd::render::GltfBrdfArg,
    /// Energy compensation of glTF's GGX lobes (Turquin 2019; off: glTF's
    /// BRDF has none).
    #[arg(long)]
    ggx_compensation: bool,
    /// Which renderer traces: `cpu`, the reference on worker threads;
    /// `gpu`, the WGSL mirror; `auto`, the CPU where the only adapter is
    /// a software one (lavapipe: the mirror runs at a fifth of the CPU's
    /// speed there), else the GPU.
    #[arg(long, value_enum, default_value = "auto")]
    backend: ViewBackend,
    /// Start with the denoiser on (Open Image Denoise: docs/denoising.md).
    #[arg(long)]
    denoise: bool,
    /// Start with the denoiser on and the raw | denoised split.
    #[arg(long)]
    denoise_split: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ViewBackend {
    Auto,
    Cpu,
    Gpu,
}

fn view(args: ViewArgs) -> anyhow::Result<()> {
    glint_app::run(glint_app::ViewerOptions {
        scene: args.scene,
        frames: args.frames,
        screenshot: args.screenshot,
        sweep_alpha: args.sweep_alpha,
        gltf_brdf: args.gltf_brdf.into(),
        ggx_compensation: args.ggx_compensation,
        backend: match args.backend {
            ViewBackend::Auto => glint_app::Backend::Auto,
            ViewBackend::Cpu => glint_app::Backend::Cpu,
            ViewBackend::Gpu => glint_app::Backend::Gpu,
        },
        denoise: args.denoise,
        denoise_split: args.denoise_split,
    })
    .map_err(anyhow::Error::msg)
}

fn main() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // Mesa's Vulkan drivers print "XDG_RUNTIME_DIR is invalid" error
        // lines on headless machines without one; they are harmless noise.
        // SAFETY: no other thread exists yet.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    let cli = Cli::parse();
    let result = match cli.command {
        None => view(ViewArgs {
            scene: "mirrors".into(),
            frames: None,
            screenshot: None,
            sweep_alpha: false,
            gltf_brdf: cmd::render::GltfBrdfArg::Ggx,
            ggx_compensation: false,
            backend: ViewBackend::Auto,
            denoise: false,
            denoise_split: false,
        }),
        Some(Command::View(args)) => view(args),
        Some(Command::Brdf(args)) => cmd::brdf::run(&args),
        Some(Command::Render(args)) => cmd::render::run(&args),
        Some(Command::Converge(args)) => cmd::converge::run(&args),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
