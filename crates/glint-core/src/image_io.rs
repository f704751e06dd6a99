//! Image output: EXR (linear f32) and PNG (sRGB with an exposure), chosen by
//! the file extension; EXR input for reference images. Files are written
//! through [`crate::atomic_write`], so a failed write never leaves a
//! truncated file where a good one was.

use std::path::{Path, PathBuf};

use crate::atomic_write::{WriteError, write_atomic};

#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{path}: unsupported image extension: use .exr (linear float) or .png (sRGB)")]
    Extension { path: PathBuf },
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error("{path}: cannot read EXR: {message}")]
    Read { path: PathBuf, message: String },
}

/// Linear to sRGB transfer (IEC 61966-2-1).
pub fn linear_to_srgb(x: f32) -> f32 {
    if x <= 0.003_130_8 {
        12.92 * x.max(0.0)
    } else {
        1.055 * x.min(1.0).powf(1.0 / 2.4) - 0.055
    }
}

/// 8-bit sRGB bytes of a linear image scaled by 2^exposure, clipped to 1.
pub fn to_srgb8(pixels: &[[f32; 3]], exposure: f32) -> Vec<u8> {
    let scale = exposure.exp2();
    pixels
        .iter()
        .flat_map(|p| p.map(|c| (linear_to_srgb(c * scale) * 255.0 + 0.5).clamp(0.0, 255.0) as u8))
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
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => Ok(write_atomic(path, |tmp| {
            let bytes = to_srgb8(pixels, exposure);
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
            let w = width as usize;
            exr::prelude::write_rgb_file(tmp, w, height as usize, |x, y| {
                let p = pixels[y * w + x];
                (p[0], p[1], p[2])
            })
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
