//! `glint`: the command-line tool (BRDF tables, renders).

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
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Brdf(args) => cmd::brdf::run(&args),
        Command::Render(args) => cmd::render::run(&args),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
