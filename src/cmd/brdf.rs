//! `glint brdf`: directional albedo of a material, lobe by lobe.

use anyhow::{Result, bail};
use clap::builder::PossibleValuesParser;
use clap::error::ErrorKind;
use clap::{Arg, ArgMatches, Args, ValueEnum};
use glint_core::brdf::{
    Material, Model, ModelKind, Param, ParamKind, ParamValue, directional_albedo_by_side,
};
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
    #[command(flatten)]
    material: ModelArgs,
    /// View angles from the normal, in degrees.
    #[arg(long, value_delimiter = ',', value_parser = parse::view_angle, default_value = "0,30,60,85")]
    theta: Vec<f32>,
    /// Importance samples per angle.
    #[arg(long, default_value_t = 1_000_000)]
    samples: u32,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    seed: u32,
    /// Output: an aligned table, CSV (one row per angle and channel) or JSON.
    #[arg(long, value_enum, default_value = "table")]
    format: Format,
}

/// `--model` and one flag per model parameter, built from the models'
/// parameter lists (`glint_core::brdf::Param`): the flag is the TOML key,
/// its help the parameter's doc, its default the declared default.
struct ModelArgs {
    model: Model,
}

/// Every model's parameters, each name once (models may share a name).
fn all_params() -> Vec<&'static Param> {
    let mut out: Vec<&'static Param> = Vec::new();
    for k in ModelKind::ALL {
        for p in k.params() {
            if !out.iter().any(|q| q.name == p.name) {
                out.push(p);
            }
        }
    }
    out
}

fn default_text(v: ParamValue) -> String {
    match v {
        ParamValue::Colour(c) => format!("{},{},{}", c.x, c.y, c.z),
        ParamValue::Scalar(x) => x.to_string(),
    }
}

impl clap::Args for ModelArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        let names: Vec<&'static str> = ModelKind::ALL.iter().map(|k| k.name()).collect();
        let mut cmd = cmd.arg(
            Arg::new("model")
                .long("model")
                .value_parser(PossibleValuesParser::new(names))
                .default_value(ModelKind::CookTorrance.name())
                .help("Scattering model"),
        );
        for p in all_params() {
            let help = format!("{} [default: {}]", p.doc, default_text(p.kind.default()));
            let arg = Arg::new(p.name).long(p.name).help(help);
            cmd = cmd.arg(match p.kind {
                ParamKind::Colour { .. } => arg.value_name("R,G,B").value_parser(parse::rgb),
                ParamKind::Scalar { min, .. } => arg
                    .value_name("X")
                    .value_parser(move |s: &str| parse::at_least(s, min)),
            });
        }
        cmd
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl clap::FromArgMatches for ModelArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let name = m
            .get_one::<String>("model")
            .map_or("cook-torrance", String::as_str);
        let kind = ModelKind::from_name(name).ok_or_else(|| {
            clap::Error::raw(ErrorKind::InvalidValue, format!("unknown model '{name}'\n"))
        })?;
        let mut model = kind.default_model();
        for p in all_params() {
            let v = match p.kind {
                ParamKind::Colour { .. } => {
                    m.get_one::<Vec3>(p.name).map(|c| ParamValue::Colour(*c))
                }
                ParamKind::Scalar { .. } => {
                    m.get_one::<f32>(p.name).map(|x| ParamValue::Scalar(*x))
                }
            };
            if let Some(v) = v
                && !model.set(p.name, v)
            {
                return Err(clap::Error::raw(
                    ErrorKind::ArgumentConflict,
                    format!("--{} is not a parameter of model {name}\n", p.name),
                ));
            }
        }
        Ok(Self { model })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

struct Row {
    theta: f32,
    channel: &'static str,
    diffuse: f32,
    specular: f32,
    total: f32,
    reflected: f32,
    transmitted: f32,
    stderr: f32,
}

pub fn run(args: &BrdfArgs) -> Result<()> {
    if args.samples < 2 {
        bail!(
            "--samples {} is too few: give at least 2 (1e6 gives ~1e-3 standard error)",
            args.samples
        );
    }
    let mat = Material {
        model: args.material.model,
        emission: Vec3::ZERO,
    };
    for note in mat.clamp_notes() {
        eprintln!("note: {note}");
    }
    let mut rows = Vec::new();
    for &theta in &args.theta {
        let a = directional_albedo_by_side(&mat, theta.to_radians(), args.samples, args.seed);
        for (c, channel) in ["r", "g", "b"].into_iter().enumerate() {
            rows.push(Row {
                theta,
                channel,
                diffuse: a.lobes.diffuse[c],
                specular: a.lobes.specular[c],
                total: a.lobes.total()[c],
                reflected: a.reflected[c],
                transmitted: a.transmitted[c],
                stderr: a.stderr[c],
            });
        }
    }
    match args.format {
        Format::Csv => {
            println!("theta_v_deg,channel,diffuse,specular,total,reflected,transmitted,stderr");
            for r in &rows {
                println!(
                    "{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
                    r.theta,
                    r.channel,
                    r.diffuse,
                    r.specular,
                    r.total,
                    r.reflected,
                    r.transmitted,
                    r.stderr
                );
            }
        }
        Format::Json => {
            let items: Vec<String> = rows
                .iter()
                .map(|r| {
                    format!(
                        "{{\"theta_v_deg\":{},\"channel\":\"{}\",\"diffuse\":{},\"specular\":{},\"total\":{},\"reflected\":{},\"transmitted\":{},\"stderr\":{}}}",
                        r.theta, r.channel, r.diffuse, r.specular, r.total, r.reflected, r.transmitted, r.stderr
                    )
                })
                .collect();
            println!("[{}]", items.join(","));
        }
        Format::Table => {
            let model = &mat.model;
            let values: Vec<String> = model
                .params()
                .iter()
                .zip(model.values())
                .map(|(p, v)| format!("{} = {}", p.name, default_text(v)))
                .collect();
            println!(
                "directional albedo, {}: {}, {} samples per angle",
                model.kind().name(),
                values.join(", "),
                args.samples
            );
            println!(
                "{:>8} {:>3} {:>9} {:>9} {:>9} {:>9} {:>11} {:>9}",
                "θv (°)",
                "ch",
                "diffuse",
                "specular",
                "total",
                "reflected",
                "transmitted",
                "± stderr"
            );
            for r in &rows {
                println!(
                    "{:>8} {:>3} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>11.4} {:>9.4}",
                    r.theta,
                    r.channel,
                    r.diffuse,
                    r.specular,
                    r.total,
                    r.reflected,
                    r.transmitted,
                    r.stderr
                );
            }
        }
    }
    Ok(())
}
