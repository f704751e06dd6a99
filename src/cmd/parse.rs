//! Parsers for command-line values, with errors that say how to fix them.

use glint_core::glam::Vec3;

/// `r,g,b` as three finite, non-negative numbers.
pub fn rgb(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!(
            "'{s}' is not a colour: expected three numbers r,g,b such as 0.5,0.5,0.5"
        ));
    }
    let mut c = [0.0f32; 3];
    for (i, p) in parts.iter().enumerate() {
        let v: f32 = p
            .parse()
            .map_err(|_| format!("'{p}' in '{s}' is not a number"))?;
        if !v.is_finite() || v < 0.0 {
            return Err(format!(
                "colour component {v} in '{s}' must be finite and ≥ 0"
            ));
        }
        c[i] = v;
    }
    Ok(Vec3::from_array(c))
}

/// What `--env` names: a constant radiance, an environment map file,
/// glint's studio environment, or none at all.
#[derive(Clone, Debug, PartialEq)]
pub enum EnvArg {
    Constant(Vec3),
    Map(std::path::PathBuf),
    Studio,
    None,
}

/// `--env`: an `.hdr`/`.exr` file, `r,g,b`, `studio` or `none`.
pub fn env(s: &str) -> Result<EnvArg, String> {
    let lower = s.to_ascii_lowercase();
    if lower == "none" {
        return Ok(EnvArg::None);
    }
    if lower == glint_core::light::studio::STUDIO_ENVIRONMENT_NAME {
        return Ok(EnvArg::Studio);
    }
    if lower.ends_with(".hdr") || lower.ends_with(".exr") {
        return Ok(EnvArg::Map(s.into()));
    }
    rgb(s).map(EnvArg::Constant).map_err(|e| {
        format!("{e}, an equirectangular .hdr or .exr environment map, `studio` or `none`")
    })
}

/// `--exposure`: stops, or chosen from the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exposure {
    Stops(f32),
    /// [`glint_core::image_io::auto_exposure`].
    Auto,
}

/// `--exposure`: a finite number of stops, or `auto`.
pub fn exposure(s: &str) -> Result<Exposure, String> {
    if s.trim().eq_ignore_ascii_case("auto") {
        return Ok(Exposure::Auto);
    }
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(Exposure::Stops(v)),
        _ => Err(format!(
            "'{s}' must be a finite number of stops (e.g. -1, 0, 2.5) or auto"
        )),
    }
}

/// A tone mapper by name (`glint_core::tonemap::Tonemap`).
pub fn tonemap(s: &str) -> Result<glint_core::tonemap::Tonemap, String> {
    s.trim().parse()
}

/// A finite number ≥ `min` (NaN and Inf rejected).
pub fn at_least(s: &str, min: f32) -> Result<f32, String> {
    let v: f32 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if !v.is_finite() || v < min {
        return Err(format!("{s} must be a finite number ≥ {min}"));
    }
    Ok(v)
}

/// An angle in degrees in [0, 90).
pub fn view_angle(s: &str) -> Result<f32, String> {
    let v: f32 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not an angle in degrees"))?;
    if !(0.0..90.0).contains(&v) {
        return Err(format!("view angle {v}° must be in [0, 90)"));
    }
    Ok(v)
}

/// A finite number ≥ 0 (`--clamp`, `--near-mirror-alpha`: 0 is off).
pub fn non_negative(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(v) => Err(format!(
            "{v} is out of range: give a finite number ≥ 0 (0 = off)"
        )),
        Err(_) => Err(format!("'{s}' is not a number ≥ 0 (0 = off)")),
    }
}

/// `--env-share`: `auto`, `half`, `power` or a probability strictly between
/// 0 and 1.
pub fn env_share(s: &str) -> Result<glint_core::light::EnvironmentShare, String> {
    use glint_core::light::EnvironmentShare;
    match s.trim().to_ascii_lowercase().as_str() {
        "auto" => return Ok(EnvironmentShare::Auto),
        "half" => return Ok(EnvironmentShare::Half),
        "power" => return Ok(EnvironmentShare::Power),
        _ => {}
    }
    match s.trim().parse::<f32>() {
        Ok(p) if p > 0.0 && p < 1.0 => Ok(EnvironmentShare::Fixed(p)),
        _ => Err(format!(
            "'{s}' is not an environment share: give `auto`, `half`, `power` or a probability between 0 and 1 (exclusive)"
        )),
    }
}

/// The name `--env-share` takes for it.
pub fn env_share_name(share: glint_core::light::EnvironmentShare) -> String {
    use glint_core::light::EnvironmentShare;
    match share {
        EnvironmentShare::Auto => "auto".into(),
        EnvironmentShare::Half => "half".into(),
        EnvironmentShare::Power => "power".into(),
        EnvironmentShare::Fixed(p) => format!("{p}"),
    }
}

/// A whole number ≥ 1 (samples, pixels): "-1" gets this message rather than
/// clap's advice to write `-- -1`.
pub fn count(s: &str) -> Result<u32, String> {
    match s.trim().parse::<i64>() {
        Ok(v) if v >= 1 && v <= i64::from(u32::MAX) => Ok(v as u32),
        Ok(v) => Err(format!("{v} is out of range: give a whole number ≥ 1")),
        Err(_) => Err(format!("'{s}' is not a whole number ≥ 1")),
    }
}
