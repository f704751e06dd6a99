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
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Tell what a material does: directional albedo per view angle.
    Brdf(cmd::brdf::BrdfArgs),
    /// Render a scene to EXR or PNG.
    Render(cmd::render::RenderArgs),
    /// Measure error against time and spp for a sweep of settings.
    Converge(cmd::converge::ConvergeArgs),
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
        Command::Brdf(args) => cmd::brdf::run(&args),
        Command::Render(args) => cmd::render::run(&args),
        Command::Converge(args) => cmd::converge::run(&args),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
