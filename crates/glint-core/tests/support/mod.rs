//! What several of glint-core's test files need alike: the path of a
//! fixture, a camera with a square image, and an image's per-channel means.
//! Each test file uses a part of it.
#![allow(dead_code)]

use glint_core::camera::Camera;
use glint_core::film::Film;
use glint_core::glam::Vec3;

/// The path of `rel` under the repository's `tests/data/`.
pub fn test_data(rel: &str) -> String {
    format!("{}/../../tests/data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// A pinhole camera at `eye` looking at `target`, `fov` radians across a
/// square image.
pub fn square_camera(eye: Vec3, target: Vec3, up: Vec3, fov: f32) -> Camera {
    Camera::look_at(eye, target, up, fov, 1.0).expect("a valid camera")
}

/// Per-channel image mean over all pixels and its standard error.
pub fn channel_means(film: &Film) -> [(f64, f64); 3] {
    let (m, v) = (film.mean(), film.variance_of_mean());
    let n = m.len() as f64;
    [0, 1, 2].map(|ch| {
        let mean = m.iter().map(|x| f64::from(x[ch])).sum::<f64>() / n;
        let var = v.iter().map(|x| f64::from(x[ch])).sum::<f64>() / (n * n);
        (mean, var.sqrt())
    })
}
