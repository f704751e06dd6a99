//! `glint brdf`: directional albedo of a material, lobe by lobe.

use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use glint_core::brdf::{ALPHA_MAX, Material, directional_albedo};
use glint_core::glam::Vec3;

use super::parse;

#[derive(Clone, Copy, ValueEnum)]
pub enum Format {
    Table,
    Csv,
    Json,
}

#[derive(Args)]
pub struct BrdfArgs {
    /// Phong exponent (0 = rough … 1e8 = mirror; larger values clamp).
    #[arg(long, value_parser = parse::non_negative)]
    alpha: f32,
    /// Diffuse colour Kd, linear RGB.
    #[arg(long, value_parser = parse::rgb)]
    kd: Vec3,
    /// Specular colour at normal incidence Ks (Schlick's F0), linear RGB.
    #[arg(long, value_parser = parse::rgb)]
    ks: Vec3,
    /// View angles from the normal, in degrees.
    #[arg(long, value_delimiter = ',', value_parser = parse::view_angle, default_value = "0,30,60,85")]
    theta: Vec<f32>,
    /// Importance samples per angle.
    #[arg(long, default_value_t = 1_000_000)]
    samples: u32,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    seed: u32,
    #[arg(long, value_enum, default_value = "table")]
    format: Format,
}

struct Row {
    theta: f32,
    channel: &'static str,
    diffuse: f32,
    specular: f32,
    total: f32,
    stderr: f32,
}

pub fn run(args: &BrdfArgs) -> Result<()> {
    if args.samples < 2 {
        bail!(
            "--samples {} is too few: give at least 2 (1e6 gives ~1e-3 standard error)",
            args.samples
        );
    }
    if args.alpha > ALPHA_MAX {
        eprintln!(
            "note: alpha {} is above the maximum {ALPHA_MAX:e} and is treated as {ALPHA_MAX:e}",
            args.alpha
        );
    }
    let mat = Material {
        kd: args.kd,
        ks: args.ks,
        alpha: args.alpha,
        emission: Vec3::ZERO,
    };
    let mut rows = Vec::new();
    for &theta in &args.theta {
        let (lobes, se) = directional_albedo(&mat, theta.to_radians(), args.samples, args.seed);
        for (c, channel) in ["r", "g", "b"].into_iter().enumerate() {
            rows.push(Row {
                theta,
                channel,
                diffuse: lobes.diffuse[c],
                specular: lobes.specular[c],
                total: lobes.total()[c],
                stderr: se[c],
            });
        }
    }
    match args.format {
        Format::Csv => {
            println!("theta_v_deg,channel,diffuse,specular,total,stderr");
            for r in &rows {
                println!(
                    "{},{},{:.6},{:.6},{:.6},{:.6}",
                    r.theta, r.channel, r.diffuse, r.specular, r.total, r.stderr
                );
            }
        }
        Format::Json => {
            let items: Vec<String> = rows
                .iter()
                .map(|r| {
                    format!(
                        "{{\"theta_v_deg\":{},\"channel\":\"{}\",\"diffuse\":{},\"specular\":{},\"total\":{},\"stderr\":{}}}",
                        r.theta, r.channel, r.diffuse, r.specular, r.total, r.stderr
                    )
                })
                .collect();
            println!("[{}]", items.join(","));
        }
        Format::Table => {
            println!(
                "directional albedo, alpha = {}, Kd = {:?}, Ks = {:?}, {} samples per angle",
                args.alpha,
                args.kd.to_array(),
                args.ks.to_array(),
                args.samples
            );
            println!(
                "{:>8} {:>3} {:>9} {:>9} {:>9} {:>9}",
                "θv (°)", "ch", "diffuse", "specular", "total", "± stderr"
            );
            for r in &rows {
                println!(
                    "{:>8} {:>3} {:>9.4} {:>9.4} {:>9.4} {:>9.4}",
                    r.theta, r.channel, r.diffuse, r.specular, r.total, r.stderr
                );
            }
        }
    }
    Ok(())
}
