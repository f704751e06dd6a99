//! Image output: EXR (linear f32) and PNG (sRGB with an exposure), chosen by
//! the file extension; EXR input for reference images. Files are written
//! through [`crate::atomic_write`], so a failed write never leaves a
//! truncated file where a good one was.

use std::path::{Path, PathBuf};

use crate::atomic_write::{WriteError, write_atomic};
use crate::tonemap::Tonemap;

#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{path}: unsupported image extension: use .exr (linear float) or .png (sRGB)")]
    Extension { path: PathBuf },
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error("{path}: cannot read EXR: {message}")]
    Read { path: PathBuf, message: String },
}

/// Linear to sRGB transfer (IEC 61966-2-1), the power `x^(1/2.4)` as
/// `e^{ln x / 2.4}` with glint's own `exp` and `log` ([`crate::math`]), so
/// that the inspector's display shader (`display.wgsl`) gives the same
/// bytes.
pub fn linear_to_srgb(x: f32) -> f32 {
    if x <= 0.003_130_8 {
        12.92 * x.max(0.0)
    } else {
        1.055 * crate::math::exp(crate::math::log(x.min(1.0)) / 2.4) - 0.055
    }
}

/// Middle grey: the key an exposure maps an image's log-average luminance
/// to (Reinhard et al. 2002, "Photographic tone reproduction for digital
/// images", §3: "a = 0.18" for a normal-key image).
pub const MIDDLE_GREY: f32 = 0.18;

/// What [`auto_exposure`] chose and from what.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AutoExposure {
    /// `log2(MIDDLE_GREY / log_average)`.
    pub stops: f32,
    /// `L̄ = exp(mean ln L)` (Reinhard et al.'s eq. 1) over the lit pixels
    /// from the median to the 98th percentile of their luminance `L`
    /// (Rec. 709).
    pub log_average: f32,
    /// Pixels with a finite luminance > 0.
    pub lit: usize,
}

/// "+1.09 stops (log-average luminance 0.0845 of 26633 lit pixels at 0.18)".
impl std::fmt::Display for AutoExposure {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "{:+.2} stops (log-average luminance {:.4} of {} lit pixels at {MIDDLE_GREY})",
            self.stops, self.log_average, self.lit
        )
    }
}

/// The share of the lit pixels, by luminance, that [`auto_exposure`]
/// averages: the dim half is left out, where Monte Carlo noise and faintly
/// lit surfaces would drag the average down, and so are the brightest 2%
/// (and at least the brightest pixel), which are mostly emitters seen
/// directly. (A histogram window like a game engine's eye adaptation,
/// e.g. Unreal's 80–98%.)
pub const AUTO_EXPOSURE_BAND: (f64, f64) = (0.5, 0.98);

/// The exposure in stops that maps the log-average luminance of `pixels`
/// (linear RGB) to [`MIDDLE_GREY`], over the lit pixels in
/// [`AUTO_EXPOSURE_BAND`]. Black pixels (where rays saw nothing) and
/// non-finite ones do not count, so a lit object on black is exposed for
/// itself. `None` when no pixel is lit.
pub fn auto_exposure(pixels: &[[f32; 3]]) -> Option<AutoExposure> {
    let mut lit: Vec<f32> = pixels
        .iter()
        .map(|p| crate::light::luminance(glam::Vec3::from_array(*p)))
        .filter(|l| *l > 0.0 && l.is_finite())
        .collect();
    if lit.is_empty() {
        return None;
    }
    lit.sort_by(f32::total_cmp);
    let last = (lit.len() - 1) as f64;
    let (lo, hi) = AUTO_EXPOSURE_BAND;
    let hi = (last * hi).floor() as usize;
    let band = &lit[((last * lo).ceil() as usize).min(hi)..=hi];
    let mean_ln = band.iter().map(|&l| f64::from(l).ln()).sum::<f64>() / band.len() as f64;
    let log_average = mean_ln.exp() as f32;
    Some(AutoExposure {
        stops: (MIDDLE_GREY / log_average).log2(),
        log_average,
        lit: lit.len(),
    })
}

/// 8-bit sRGB bytes of a linear image scaled by 2^exposure, clipped to 1.
pub fn to_srgb8(pixels: &[[f32; 3]], exposure: f32) -> Vec<u8> {
    to_srgb8_with(pixels, exposure, Tonemap::Clamp)
}

/// 8-bit sRGB bytes of a linear image scaled by 2^exposure and tone mapped
/// by `tonemap` ([`crate::tonemap`]).
pub fn to_srgb8_with(pixels: &[[f32; 3]], exposure: f32, tonemap: Tonemap) -> Vec<u8> {
    let scale = exposure.exp2();
    pixels
        .iter()
        .flat_map(|p| {
            let c = tonemap.apply(glam::Vec3::from(*p) * scale);
            c.to_array()
                .map(|c| (linear_to_srgb(c) * 255.0 + 0.5).clamp(0.0, 255.0) as u8)
        })
        .collect()
}

/// Writes `pixels` (row 0 at the top) as EXR or PNG by extension.
pub fn save_image(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[[f32; 3]],
    exposure: f32,
) -> Result<(), ImageError> {
    save_image_tonemapped(path, width, height, pixels, exposure, Tonemap::Clamp)
}

/// [`save_image`] with a PNG's tone mapper (an EXR stays linear: neither
/// the exposure nor the tone mapper touch it).
pub fn save_image_tonemapped(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[[f32; 3]],
    exposure: f32,
    tonemap: Tonemap,
) -> Result<(), ImageError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => Ok(write_atomic(path, |tmp| {
            let bytes = to_srgb8_with(pixels, exposure, tonemap);
            image::save_buffer_with_format(
                tmp,
                &bytes,
                width,
                height,
                image::ColorType::Rgb8,
                image::ImageFormat::Png,
            )
            .map_err(|e| e.to_string())
        })?),
        Some("exr") => Ok(write_atomic(path, |tmp| {
            use exr::prelude::*;
            let w = width as usize;
            let channels = SpecificChannels::rgb(|Vec2(x, y)| {
                let p: [f32; 3] = pixels[y * w + x];
                (p[0], p[1], p[2])
            });
            // The crate's default (RLE, 64² tiles) with the tiles in
            // increasing order: compressed in parallel they would otherwise
            // land in the file in whatever order they finish, so the same
            // image made different files and `cmp` could not compare renders.
            let encoding = Encoding {
                line_order: LineOrder::Increasing,
                ..Encoding::FAST_LOSSLESS
            };
            Image::from_encoded_channels((w, height as usize), encoding, channels)
                .write()
                .to_file(tmp)
                .map_err(|e| e.to_string())
        })?),
        _ => Err(ImageError::Extension {
            path: path.to_path_buf(),
        }),
    }
}

/// Reads an RGB(A) EXR as linear f32 pixels, row 0 at the top.
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<[f32; 3]>), ImageError> {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0.0f32; 3]; res.width() * res.height()]),
        |(w, px), pos, (r, g, b, _a): (f32, f32, f32, f32)| px[pos.y() * *w + pos.x()] = [r, g, b],
    )
    .map_err(|e| ImageError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let size = image.layer_data.size;
    let (_, px) = image.layer_data.channel_data.pixels;
    Ok((size.width() as u32, size.height() as u32, px))
}

/// Writes 8-bit RGBA pixels (row 0 at the top) as a PNG, via a temporary
/// file and a rename (screenshots of the inspector).
pub fn save_rgba8(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), ImageError> {
    Ok(write_atomic(path, |tmp| {
        image::save_buffer_with_format(
            tmp,
            rgba,
            width,
            height,
            image::ColorType::Rgba8,
            image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string())
    })?)
}

#[cfg(test)]
mod tests {
    use super::{MIDDLE_GREY, auto_exposure, read_exr, save_image};

    /// The same image makes the same EXR file, byte for byte, and reads
    /// back bit for bit: 320 × 200 is 20 tiles, compressed in parallel,
    /// which with the crate's unordered default landed in the file in the
    /// order they finished (two saves of one render differed). Pixels of
    /// every magnitude, so RLE finds runs and non-runs.
    #[test]
    fn an_image_makes_the_same_exr_every_time() {
        let (w, h) = (320u32, 200u32);
        let pixels: Vec<[f32; 3]> = (0..w * h)
            .map(|i| {
                let h = crate::rng::pcg_hash(i);
                let x = if i % 7 == 0 {
                    0.0
                } else {
                    (h % 10_000) as f32 * 1e-3
                };
                [x, x * 0.5, (i / w) as f32]
            })
            .collect();
        let dir = std::env::temp_dir().join(format!("glint-exr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut files = Vec::new();
        for k in 0..4 {
            let path = dir.join(format!("same-{k}.exr"));
            save_image(&path, w, h, &pixels, 0.0).unwrap();
            files.push(std::fs::read(&path).unwrap());
        }
        let (rw, rh, back) = read_exr(&dir.join("same-0.exr")).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert!(files.iter().all(|f| *f == files[0]), "the four EXRs differ");
        assert_eq!((rw, rh), (w, h));
        assert!(
            back.iter()
                .zip(&pixels)
                .all(|(a, b)| a.map(f32::to_bits) == b.map(f32::to_bits)),
            "the EXR does not read back bit for bit"
        );
    }

    /// The exposure keys the geometric mean of the lit pixels' luminance
    /// from the median to the 98th percentile to middle grey: of 100 lit
    /// pixels, 50 faint ones (0.001) and 2 emitters (1000) are left out,
    /// and the 48 at 0.1 give log2(0.18 / 0.1). Black, NaN and infinite
    /// pixels are not lit; an image with none lit has no exposure.
    #[test]
    fn auto_exposure_keys_the_band_of_lit_pixels_to_middle_grey() {
        let grey = |x: f32| [x; 3];
        let mut image = vec![grey(0.0), [f32::NAN, 0.0, 0.0], [f32::INFINITY; 3]];
        image.extend([grey(0.001); 50]);
        image.extend([grey(0.1); 48]);
        image.extend([grey(1000.0); 2]);
        let a = auto_exposure(&image).unwrap();
        assert_eq!(a.lit, 100);
        assert!((a.log_average - 0.1).abs() < 1e-6, "{a:?}");
        assert!((a.stops - (MIDDLE_GREY / 0.1).log2()).abs() < 1e-5, "{a:?}");
        // The geometric mean, not the arithmetic: half the band at 0.02
        // and half at 0.5 give 0.1.
        let mut mixed = vec![grey(0.001); 50];
        mixed.extend([grey(0.02); 24]);
        mixed.extend([grey(0.5); 24]);
        mixed.extend([grey(1000.0); 2]);
        let m = auto_exposure(&mixed).unwrap();
        assert!((m.log_average - 0.1).abs() < 1e-6, "{m:?}");
        // A small image: its brightest pixel is still left out.
        let mut small = vec![grey(0.1); 9];
        small.push(grey(1000.0));
        let s = auto_exposure(&small).unwrap();
        assert!((s.log_average - 0.1).abs() < 1e-6, "{s:?}");
        let pair = auto_exposure(&[grey(0.1), grey(1000.0)]).unwrap();
        assert!((pair.log_average - 0.1).abs() < 1e-6, "{pair:?}");
        // Luminance, not a channel mean: pure green weighs 0.7152.
        let green = auto_exposure(&[[0.0, 1.0, 0.0]]).unwrap();
        assert!((green.log_average - 0.7152).abs() < 1e-6, "{green:?}");
        assert_eq!(auto_exposure(&[grey(0.0), [f32::NAN; 3]]), None);
    }
}
