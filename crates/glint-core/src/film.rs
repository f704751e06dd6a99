//! The accumulation buffer of a progressive render: per-pixel f64 sums of
//! the samples and of their squares (for standard errors), one sample per
//! pixel per pass, with non-finite samples dropped and counted. The film
//! accumulates; what traces the samples is the renderer's
//! ([`crate::progressive::CpuRenderer`] on the CPU).

use glam::Vec3;
use rayon::prelude::*;

#[derive(Clone, Debug)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    pub sum: Vec<[f64; 3]>,
    pub sum_sq: Vec<[f64; 3]>,
    /// Samples taken per pixel (dropped ones included: they count as 0).
    pub passes: u32,
    /// Samples that evaluated to NaN/Inf and were replaced by 0.
    pub dropped: u64,
}

/// Largest image side glint renders.
pub const MAX_SIDE: u32 = 16384;

/// Largest accumulation buffer glint allocates (sums and squared sums in
/// f64: 48 bytes a pixel, so 4 GiB is about 9400² pixels). Checked before
/// allocating, with a message giving the estimate.
pub const MAX_FILM_BYTES: u64 = 4 << 30;

/// Bytes of accumulation a `width × height` film needs.
pub fn film_bytes(width: u32, height: u32) -> u64 {
    u64::from(width) * u64::from(height) * 48
}

/// The denoiser's features ([`crate::integrator::Features`]) accumulated
/// beside a film, one sample per pixel per pass as the radiance: their
/// means are the albedo and normal images a denoiser is given.
#[derive(Clone, Debug)]
pub struct FeatureFilms {
    pub albedo: Film,
    pub normal: Film,
}

impl FeatureFilms {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            albedo: Film::new(width, height),
            normal: Film::new(width, height),
        }
    }

    /// Adds one pass of features (row by row), non-finite ones dropped as
    /// the radiance's are.
    pub fn add_pass(&mut self, features: &[crate::integrator::Features]) {
        for (film, get) in [
            (
                &mut self.albedo,
                (|f: &crate::integrator::Features| f.albedo) as fn(&_) -> Vec3,
            ),
            (&mut self.normal, |f| f.normal),
        ] {
            let mut dropped = 0;
            let v: Vec<Vec3> = features
                .iter()
                .map(|f| {
                    let (c, d) = finite_sample(get(f));
                    dropped += d;
                    c
                })
                .collect();
            film.add_pass(&v, dropped);
        }
    }
}

/// A sample as the film takes it, and whether it was dropped: a
/// non-finite one counts as 0 (and is counted).
pub fn finite_sample(c: Vec3) -> (Vec3, u64) {
    if c.is_finite() {
        (c, 0)
    } else {
        (Vec3::ZERO, 1)
    }
}

fn add_sample(s: &mut [f64; 3], s2: &mut [f64; 3], c: Vec3) {
    for k in 0..3 {
        let v = f64::from(c[k]);
        s[k] += v;
        s2[k] += v * v;
    }
}

impl Film {
    pub fn new(width: u32, height: u32) -> Self {
        let n = (width as usize) * (height as usize);
        Self {
            width,
            height,
            sum: vec![[0.0; 3]; n],
            sum_sq: vec![[0.0; 3]; n],
            passes: 0,
            dropped: 0,
        }
    }

    /// Adds one pass: `radiance(x, y)` for every pixel (rows in parallel),
    /// a non-finite sample dropped and counted.
    pub fn accumulate_pass(&mut self, radiance: impl Fn(u32, u32) -> Vec3 + Sync) {
        let w = self.width;
        let dropped: u64 = self
            .sum
            .par_chunks_mut(w as usize)
            .zip(self.sum_sq.par_chunks_mut(w as usize))
            .enumerate()
            .map(|(y, (row, row_sq))| {
                let mut dropped = 0;
                for x in 0..w {
                    let (c, d) = finite_sample(radiance(x, y as u32));
                    dropped += d;
                    add_sample(&mut row[x as usize], &mut row_sq[x as usize], c);
                }
                dropped
            })
            .sum();
        self.dropped += dropped;
        self.passes += 1;
    }

    /// Adds one pass traced elsewhere (`samples` row by row, already
    /// through [`finite_sample`], `dropped` of them non-finite): the sums
    /// are those [`Film::accumulate_pass`] makes of the same samples.
    pub fn add_pass(&mut self, samples: &[Vec3], dropped: u64) {
        assert_eq!(samples.len(), self.sum.len(), "a pass covers the film");
        for ((s, s2), &c) in self.sum.iter_mut().zip(&mut self.sum_sq).zip(samples) {
            add_sample(s, s2, c);
        }
        self.dropped += dropped;
        self.passes += 1;
    }

    /// The image: sum / passes, row 0 at the top.
    pub fn mean(&self) -> Vec<[f32; 3]> {
        let n = f64::from(self.passes.max(1));
        self.sum.iter().map(|s| s.map(|v| (v / n) as f32)).collect()
    }

    /// Per-pixel variance of the mean (sample variance / passes).
    pub fn variance_of_mean(&self) -> Vec<[f32; 3]> {
        let n = f64::from(self.passes.max(2));
        self.sum
            .iter()
            .zip(&self.sum_sq)
            .map(|(s, s2)| {
                let mut out = [0.0f32; 3];
                for k in 0..3 {
                    let m = s[k] / n;
                    out[k] = (((s2[k] / n - m * m).max(0.0)) * n / (n - 1.0) / n) as f32;
                }
                out
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SampleStream;

    /// `variance_of_mean`, on which every nσ bound of the suite rests, is
    /// checked on synthetic passes of known variance: channel k of every
    /// pixel gets `n` uniform samples on [0, k+1), variance (k+1)²/12.
    /// (1) The mean of the per-pixel estimates is σ²/n: over 4096 pixels of
    /// 16 passes its relative standard error is √(2/15)/64 = 0.6%, so 3% is
    /// 5σ. (2) The z-scores (mean − μ)/√(variance of mean) spread with the
    /// Student-t standard deviation √(15/13) = 1.074 (its estimate has a
    /// standard error of 0.012 here; ±0.06 is 5σ). Scaling the variance by
    /// 9 moves (1) by 800% and (2) to 0.36; forgetting the n/(n−1)
    /// correction moves (1) by 6.7%.
    #[test]
    fn variance_of_mean_matches_synthetic_passes() {
        let (w, h, n) = (64u32, 64u32, 16u32);
        let mut film = Film::new(w, h);
        for (i, (s, s2)) in film.sum.iter_mut().zip(&mut film.sum_sq).enumerate() {
            let mut r = SampleStream::new(99, i as u32, 0);
            for _ in 0..n {
                for k in 0..3 {
                    let x = f64::from(r.next_f32()) * (k + 1) as f64;
                    s[k] += x;
                    s2[k] += x * x;
                }
            }
        }
        film.passes = n;
        let (mean, var) = (film.mean(), film.variance_of_mean());
        let pixels = f64::from(w * h);
        for k in 0..3 {
            let scale = (k + 1) as f64;
            let want = scale * scale / 12.0 / f64::from(n);
            let got = var.iter().map(|v| f64::from(v[k])).sum::<f64>() / pixels;
            assert!(
                (got / want - 1.0).abs() < 0.03,
                "channel {k}: mean variance of the mean {got:e}, expected {want:e}"
            );
            let mu = 0.5 * scale;
            let z: Vec<f64> = mean
                .iter()
                .zip(&var)
                .map(|(m, v)| (f64::from(m[k]) - mu) / f64::from(v[k]).sqrt())
                .collect();
            let zm = z.iter().sum::<f64>() / pixels;
            let sd = (z.iter().map(|x| (x - zm) * (x - zm)).sum::<f64>() / (pixels - 1.0)).sqrt();
            let t_sd = (15.0f64 / 13.0).sqrt();
            assert!(
                (sd - t_sd).abs() < 0.06,
                "channel {k}: z-scores spread {sd:.3}, Student-t(15) gives {t_sd:.3}"
            );
        }
    }
}
