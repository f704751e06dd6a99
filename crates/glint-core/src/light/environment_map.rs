//! An environment map: radiance from an equirectangular (latitude–longitude)
//! image, importance-sampled in proportion to luminance × sin θ with a
//! piecewise-constant 2D distribution (pbrt-v4's `PiecewiseConstant2D`:
//! a marginal CDF over rows, a conditional CDF over each row's columns).
//! Mirrored in `shaders/light_environment_map.wgsl`.
//!
//! **Convention** (+Y up): image column `u ∈ [0, 1)` left to right is the
//! azimuth `φ = 2π(u − ½)` from −Z towards +X, row `v ∈ [0, 1)` top to
//! bottom is the polar angle `θ = πv` from +Y, so
//! `d = (sin θ sin φ, cos θ, −sin θ cos φ)`: the image's centre faces −Z
//! (what the default camera looks at), three quarters across faces +X, a
//! quarter across −X, the left and right edges +Z, the top row +Y. Seen
//! from inside, the image is not mirrored. `rotate_deg` turns the map
//! about +Y by that angle (counter-clockwise seen from above: a positive
//! angle moves what faced −Z towards −X).
//!
//! Texels are looked up by nearest neighbour, so the radiance is exactly
//! the piecewise-constant function the sampler draws from. The angles go
//! through `math::{sin_cos, atan2, acos}`, which the WGSL repeats bit for
//! bit (the adapter's own trigonometry is not Rust's to the last bit).

use glam::Vec3;
use std::f32::consts::PI;
use std::sync::Arc;

use super::{LightSample, luminance};
use crate::math;

/// An equirectangular environment map and its sampling distribution. The
/// arrays are shared, so a copy (a scene's, with another rotation) is cheap.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    pub width: u32,
    pub height: u32,
    /// Linear RGB radiance, row-major from the top row (+Y).
    pub texels: Arc<[[f32; 3]]>,
    /// The sampling density before normalisation, `luminance × sin θ` at
    /// each row's centre.
    pub func: Arc<[f32]>,
    /// `height + 1` entries from 0 to 1: row `j` is drawn with probability
    /// `marginal_cdf[j + 1] − marginal_cdf[j]`.
    pub marginal_cdf: Arc<[f32]>,
    /// `width + 1` entries per row, each from 0 to 1.
    pub conditional_cdf: Arc<[f32]>,
    /// `∫∫ func du dv` over [0, 1]² (the mean of `func`).
    pub integral: f32,
    /// The rotation about +Y in degrees, and its cos and sin.
    pub rotate_deg: f32,
    pub rotation: [f32; 2],
    /// Where it was read from (what a saved scene names).
    pub source: String,
}

/// `(1 / n) · Σ f` and the normalised running sum of `f` (n + 1 entries),
/// uniform where `f` sums to 0 (pbrt-v4's `PiecewiseConstant1D`), in f64.
fn cdf(f: impl Iterator<Item = f64> + Clone, n: usize) -> (f64, Vec<f32>) {
    let total: f64 = f.clone().sum();
    let mut out = Vec::with_capacity(n + 1);
    out.push(0.0);
    let mut acc = 0.0;
    for (i, x) in f.enumerate() {
        acc += x;
        out.push(if total > 0.0 {
            (acc / total) as f32
        } else {
            (i + 1) as f32 / n as f32
        });
    }
    out[n] = 1.0;
    (total / n as f64, out)
}

impl EnvironmentMap {
    /// The map of a `width × height` image (row-major from the top), turned
    /// by `rotate_deg` about +Y.
    pub fn new(
        width: u32,
        height: u32,
        texels: Vec<[f32; 3]>,
        rotate_deg: f32,
        source: String,
    ) -> Self {
        let (w, h) = (width as usize, height as usize);
        assert_eq!(texels.len(), w * h, "texel count");
        let mut func = Vec::with_capacity(w * h);
        for j in 0..h {
            let sin_theta = (PI * (j as f32 + 0.5) / height as f32).sin();
            for t in &texels[j * w..(j + 1) * w] {
                func.push(luminance(Vec3::from(*t)).max(0.0) * sin_theta);
            }
        }
        let mut conditional_cdf = Vec::with_capacity(h * (w + 1));
        let mut row_means = Vec::with_capacity(h);
        for j in 0..h {
            let (mean, c) = cdf(func[j * w..(j + 1) * w].iter().map(|&x| f64::from(x)), w);
            row_means.push(mean);
            conditional_cdf.extend(c);
        }
        let (integral, marginal_cdf) = cdf(row_means.iter().copied(), h);
        let mut map = Self {
            width,
            height,
            texels: texels.into(),
            func: func.into(),
            marginal_cdf: marginal_cdf.into(),
            conditional_cdf: conditional_cdf.into(),
            integral: integral as f32,
            rotate_deg: 0.0,
            rotation: [1.0, 0.0],
            source,
        };
        map.set_rotation(rotate_deg);
        map
    }

    /// Turns the map to `rotate_deg` about +Y.
    pub fn set_rotation(&mut self, rotate_deg: f32) {
        let r = rotate_deg.to_radians();
        self.rotate_deg = rotate_deg;
        self.rotation = [r.cos(), r.sin()];
    }

    /// The words the GPU reads (`environment_map` in
    /// `shaders/light_environment_map.wgsl`): texels, func, marginal CDF,
    /// conditional CDFs.
    pub fn gpu_words(&self) -> Vec<f32> {
        let mut out = Vec::with_capacity(
            self.texels.len() * 4 + self.marginal_cdf.len() + self.conditional_cdf.len(),
        );
        out.extend(self.texels.iter().flatten());
        out.extend(self.func.iter());
        out.extend(self.marginal_cdf.iter());
        out.extend(self.conditional_cdf.iter());
        out
    }

    /// The direction of map coordinates `(u, v)`, in the world.
    pub fn direction(&self, u: f32, v: f32) -> Vec3 {
        let phi = 2.0 * PI * (u - 0.5);
        let theta = PI * v;
        let (sin_phi, cos_phi) = math::sin_cos(phi);
        let (sin_theta, cos_theta) = math::sin_cos(theta);
        let local = Vec3::new(sin_theta * sin_phi, cos_theta, -(sin_theta * cos_phi));
        let [c, s] = self.rotation;
        Vec3::new(
            c * local.x + s * local.z,
            local.y,
            c * local.z - s * local.x,
        )
    }

    /// The map coordinates `(u, v)` of world direction `dir` (unit).
    pub fn coordinates(&self, dir: Vec3) -> (f32, f32) {
        let [c, s] = self.rotation;
        let x = c * dir.x - s * dir.z;
        let z = s * dir.x + c * dir.z;
        let u = 0.5 + math::atan2(x, -z) / (2.0 * PI);
        let v = math::acos(dir.y.clamp(-1.0, 1.0)) / PI;
        (u, v)
    }

    /// The texel index holding `(u, v)`.
    pub fn texel_index(&self, u: f32, v: f32) -> usize {
        let i = ((u * self.width as f32) as u32).min(self.width - 1);
        let j = ((v * self.height as f32) as u32).min(self.height - 1);
        (j * self.width + i) as usize
    }

    /// Radiance arriving along −`dir`, before the tint.
    pub fn lookup(&self, dir: Vec3) -> Vec3 {
        let (u, v) = self.coordinates(dir);
        Vec3::from(self.texels[self.texel_index(u, v)])
    }

    /// Emitted power up to the constant π, as the other kinds: `r² ·
    /// ∫ L dω` with `∫ L dω = 2π² · integral` (dω = 2π² sin θ du dv), times
    /// the tint's luminance; a constant map of L gives the constant
    /// environment's `4π r² L`.
    pub fn power(&self, tint_luminance: f32, radius: f32) -> f32 {
        tint_luminance * 2.0 * PI * PI * self.integral * radius * radius
    }

    /// `p_ω = (func / integral) / (2π² sin θ)` at row coordinate `v`: the
    /// (u, v) density over the Jacobian of the lat–long map.
    pub fn pdf_uv_to_solid_angle(&self, func: f32, v: f32) -> f32 {
        let sin_theta = math::sin(PI * v);
        if !(sin_theta > 0.0) || !(self.integral > 0.0) {
            return 0.0;
        }
        (func / self.integral) / (2.0 * PI * PI * sin_theta)
    }
}

/// A direction drawn from `map` with density ∝ luminance × sin θ in (u, v),
/// its radiance tinted by `e`; `pmf` is the probability with which the map
/// was selected. `None` at the poles (sin θ = 0) or for a black map.
pub fn sample(map: &EnvironmentMap, e: Vec3, pmf: f32, u: [f32; 2]) -> Option<LightSample> {
    let (w, h) = (map.width as usize, map.height as usize);
    let j = find_interval(&map.marginal_cdf, u[1]);
    let v = (j as f32 + offset_in(&map.marginal_cdf, j, u[1])) / h as f32;
    let row = &map.conditional_cdf[j * (w + 1)..(j + 1) * (w + 1)];
    let i = find_interval(row, u[0]);
    let uu = (i as f32 + offset_in(row, i, u[0])) / w as f32;
    let k = j * w + i;
    let pdf = map.pdf_uv_to_solid_angle(map.func[k], v);
    if !(pdf > 0.0) {
        return None;
    }
    Some(LightSample {
        wi: map.direction(uu, v),
        dist: f32::INFINITY,
        radiance: e * Vec3::from(map.texels[k]),
        pdf: pmf * pdf,
        delta: false,
    })
}

/// The solid-angle pdf with which [`sample`] draws direction `dir`, times
/// the selection `pmf`.
pub fn pdf(map: &EnvironmentMap, pmf: f32, dir: Vec3) -> f32 {
    let (u, v) = map.coordinates(dir);
    let k = map.texel_index(u, v);
    pmf * map.pdf_uv_to_solid_angle(map.func[k], v)
}

/// The largest `i < n − 1` with `cdf[i] ≤ u` (binary search; pbrt-v4's
/// `FindInterval`), for a CDF of `n` entries.
pub fn find_interval(cdf: &[f32], u: f32) -> usize {
    let (mut lo, mut hi) = (0usize, cdf.len() - 1);
    while lo + 1 < hi {
        let mid = (lo + hi) / 2;
        if cdf[mid] <= u {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Where `u` lies inside interval `i` of `cdf`, in [0, 1).
fn offset_in(cdf: &[f32], i: usize, u: f32) -> f32 {
    let d = cdf[i + 1] - cdf[i];
    if d > 0.0 {
        ((u - cdf[i]) / d).clamp(0.0, 1.0 - f32::EPSILON / 2.0)
    } else {
        0.0
    }
}

/// The most bytes a map's GPU words may take: wgpu's default (and
/// lavapipe's) storage-binding limit of 128 MiB.
pub const MAX_GPU_BYTES: usize = 128 << 20;

/// Reads an equirectangular `.hdr` (Radiance RGBE) or `.exr` image (the
/// image crate) as a map turned by `rotate_deg`. A map whose GPU words
/// would exceed [`MAX_GPU_BYTES`] is halved (2 × 2 box filter, which keeps
/// its mean radiance) until they fit; the warning names it.
pub fn decode(
    bytes: &[u8],
    name: &str,
    rotate_deg: f32,
) -> Result<(EnvironmentMap, Option<String>), String> {
    decode_within(bytes, name, rotate_deg, MAX_GPU_BYTES)
}

/// The image format a map's file name says, or why it cannot be one.
pub fn format_of(name: &str) -> Result<image::ImageFormat, String> {
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".hdr") {
        Ok(image::ImageFormat::Hdr)
    } else if lower.ends_with(".exr") {
        Ok(image::ImageFormat::OpenExr)
    } else {
        Err(format!(
            "{name}: an environment map must be an equirectangular .hdr or .exr image"
        ))
    }
}

/// [`decode`] with a limit of `max_bytes` for the map's GPU words.
pub fn decode_within(
    bytes: &[u8],
    name: &str,
    rotate_deg: f32,
    max_bytes: usize,
) -> Result<(EnvironmentMap, Option<String>), String> {
    let format = format_of(name)?;
    let img = image::load_from_memory_with_format(bytes, format)
        .map_err(|e| format!("{name}: cannot read the environment map: {e}"))?
        .into_rgb32f();
    let (mut w, mut h) = img.dimensions();
    if w < 2 || h < 1 {
        return Err(format!("{name}: the environment map is {w}×{h}: too small"));
    }
    let mut texels: Vec<[f32; 3]> = img.pixels().map(|p| p.0).collect();
    if let Some(i) = texels
        .iter()
        .position(|t| !t.iter().all(|c| c.is_finite() && *c >= 0.0))
    {
        return Err(format!(
            "{name}: texel ({}, {}) is {:?}: radiance must be finite and non-negative",
            i as u32 % w,
            i as u32 / w,
            texels[i]
        ));
    }
    let (w0, h0) = (w, h);
    let bytes_of = |w: u32, h: u32| 4 * (5 * w as usize * h as usize + 2 * h as usize + 1);
    while bytes_of(w, h) > max_bytes && w >= 2 && h >= 2 {
        (w, h, texels) = crate::texture::halve_box(w, h, &texels);
    }
    let warning = ((w, h) != (w0, h0)).then(|| {
        format!(
            "{name}: the {w0}×{h0} environment map exceeds the GPU's {} MiB binding limit and is downsampled to {w}×{h}",
            max_bytes >> 20
        )
    });
    Ok((
        EnvironmentMap::new(w, h, texels, rotate_deg, name.to_string()),
        warning,
    ))
}
