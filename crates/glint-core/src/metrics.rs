//! Error of an image against a reference: what `glint converge` records.

/// Error metrics of an image against a reference (all pixels, all channels).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorMetrics {
    /// Root mean squared error.
    pub rmse: f64,
    /// Relative MSE, mean of (x − r)² / (r² + ε) with ε = [`RELMSE_EPSILON`].
    pub relmse: f64,
    /// Fraction of pixels whose error exceeds 10× the median pixel error.
    pub firefly_fraction: f64,
    /// 99.9th percentile of the per-pixel error (mean |x − r| over channels).
    pub p999: f64,
    /// (mean(x) − mean(r)) / mean(r): the relative bias of the image mean.
    pub relative_bias: f64,
}

/// The usual small epsilon of relMSE (Rousselle et al. 2011 use 1e-2 on
/// HDR images in [0, 1]-ish ranges: dark pixels do not dominate).
pub const RELMSE_EPSILON: f64 = 1e-2;

/// Value at quantile `q` in [0, 1] (nearest rank) of `v` (sorted in place).
pub fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
    v[k]
}

pub fn compare(image: &[[f32; 3]], reference: &[[f32; 3]]) -> ErrorMetrics {
    assert_eq!(
        image.len(),
        reference.len(),
        "image and reference differ in size"
    );
    let n = image.len().max(1) as f64;
    let (mut se, mut rel, mut sx, mut sr) = (0.0, 0.0, 0.0, 0.0);
    let mut pixel_err = Vec::with_capacity(image.len());
    for (x, r) in image.iter().zip(reference) {
        let mut e = 0.0;
        for c in 0..3 {
            let (a, b) = (f64::from(x[c]), f64::from(r[c]));
            let d = a - b;
            se += d * d;
            rel += d * d / (b * b + RELMSE_EPSILON);
            sx += a;
            sr += b;
            e += d.abs() / 3.0;
        }
        pixel_err.push(e);
    }
    let median = quantile(&mut pixel_err, 0.5);
    let fireflies = pixel_err
        .iter()
        .filter(|&&e| e > 10.0 * median && e > 0.0)
        .count() as f64;
    let p999 = quantile(&mut pixel_err, 0.999);
    ErrorMetrics {
        rmse: (se / (3.0 * n)).sqrt(),
        relmse: rel / (3.0 * n),
        firefly_fraction: fireflies / n,
        p999,
        relative_bias: if sr != 0.0 { (sx - sr) / sr } else { 0.0 },
    }
}

/// What a reference's own noise adds to [`ErrorMetrics::relmse`] and to
/// the MSE: `E[(x − r)²] = E[(x − truth)²] + Var(r)` for an independent
/// reference, so subtracting these gives unbiased estimates of the error
/// against the truth. Returns (relMSE part, MSE part).
pub fn reference_noise(reference: &[[f32; 3]], variance_of_mean: &[[f32; 3]]) -> (f64, f64) {
    let n = (reference.len() * 3).max(1) as f64;
    let (mut rel, mut mse) = (0.0, 0.0);
    for (r, v) in reference.iter().zip(variance_of_mean) {
        for c in 0..3 {
            let b = f64::from(r[c]);
            rel += f64::from(v[c]) / (b * b + RELMSE_EPSILON);
            mse += f64::from(v[c]);
        }
    }
    (rel / n, mse / n)
}

/// Standard error of the relative bias estimate, from the per-pixel
/// variance of the image's mean (the reference's own noise not included).
pub fn relative_bias_stderr(variance_of_mean: &[[f32; 3]], reference: &[[f32; 3]]) -> f64 {
    let var: f64 = variance_of_mean
        .iter()
        .flatten()
        .map(|&v| f64::from(v))
        .sum();
    let sr: f64 = reference.iter().flatten().map(|&v| f64::from(v)).sum();
    if sr != 0.0 { var.sqrt() / sr } else { 0.0 }
}

/// An image's estimate of its own relMSE where no reference exists: the
/// mean over pixels and channels of `Var(x̄) / (x̄² + ε)` ([`RELMSE_EPSILON`]),
/// from the per-pixel variance of the mean. It falls as 1/N for an unbiased
/// renderer; heavy-tailed pixels (fireflies not drawn yet) make it an
/// underestimate, which is why `glint converge` measures against a reference.
pub fn estimated_relmse(mean: &[[f32; 3]], variance_of_mean: &[[f32; 3]]) -> f64 {
    let n = (3 * mean.len()).max(1) as f64;
    let total: f64 = mean
        .iter()
        .zip(variance_of_mean)
        .flat_map(|(m, v)| (0..3).map(move |c| (f64::from(m[c]), f64::from(v[c]))))
        .map(|(m, v)| v / (m * m + RELMSE_EPSILON))
        .sum();
    total / n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_synthetic_images_with_known_answers() {
        let reference = vec![[1.0f32, 1.0, 1.0]; 1000];
        // Every pixel off by +0.1: RMSE 0.1, relMSE 0.01/1.01, bias +10%, no fireflies.
        let shifted: Vec<[f32; 3]> = reference.iter().map(|p| p.map(|c| c + 0.1)).collect();
        let m = compare(&shifted, &reference);
        assert!((m.rmse - 0.1).abs() < 1e-6);
        assert!((m.relmse - 0.01 / 1.01).abs() < 1e-6);
        assert!((m.relative_bias - 0.1).abs() < 1e-6);
        assert_eq!(m.firefly_fraction, 0.0);
        // 2 fireflies of +100 among 998 pixels off by 0.01.
        let mut ff: Vec<[f32; 3]> = reference.iter().map(|p| p.map(|c| c + 0.01)).collect();
        ff[3] = [101.0; 3];
        ff[500] = [101.0; 3];
        let m = compare(&ff, &reference);
        assert!(
            (m.firefly_fraction - 0.002).abs() < 1e-9,
            "{}",
            m.firefly_fraction
        );
        assert!((m.p999 - 100.0).abs() < 1e-3, "{}", m.p999);
        let expect_rmse = ((998.0 * 1e-4 + 2.0 * 1e4) / 1000.0f64).sqrt();
        assert!((m.rmse - expect_rmse).abs() < 1e-4 * expect_rmse);
        // An identical image has zero error of every kind.
        assert_eq!(compare(&reference, &reference), ErrorMetrics::default());
    }

    /// `got` within 1e-6 of `want`, relative: f32 inputs (0.1 and 0.05 are
    /// not exact) summed in f64.
    fn close(got: f64, want: f64) {
        assert!((got - want).abs() <= 1e-6 * want.abs(), "{got} ≠ {want}");
    }

    /// relMSE at references other than 1, where r and r² differ: a
    /// three-pixel reference (0.5, 2, 0.1) grey, the image off by (+0.1,
    /// −0.4, +0.05) on every channel. By hand, relMSE = mean of d²/(r²+ε)
    /// = (0.01/0.26 + 0.16/4.01 + 0.0025/0.02) / 3 = 0.067 787 3; dividing
    /// by r + ε instead gives 0.040 646, with no ε 0.11; RMSE =
    /// sqrt((0.01 + 0.16 + 0.0025)/3) = 0.239 792; the bias
    /// (0.6 + 1.6 + 0.15 − 2.6)/2.6 = −0.096 154. Bound 1e-6
    /// relative: f32 inputs (0.1 and 0.05 are not exact) through f64 sums.
    #[test]
    fn relmse_rmse_and_bias_by_hand_at_several_values() {
        let reference = [[0.5f32; 3], [2.0; 3], [0.1; 3]];
        let image = [[0.6f32; 3], [1.6; 3], [0.15; 3]];
        let m = compare(&image, &reference);
        close(m.relmse, (0.01 / 0.26 + 0.16 / 4.01 + 0.0025 / 0.02) / 3.0);
        close(m.relmse, 0.067_787_26);
        close(m.rmse, ((0.01 + 0.16 + 0.0025) / 3.0f64).sqrt());
        close(m.relative_bias, (2.35 - 2.6) / 2.6);
        // Per-pixel errors 0.1, 0.4, 0.05: median 0.1, none above 10×.
        assert_eq!(m.firefly_fraction, 0.0);
        close(m.p999, 0.4);
    }

    /// The noise terms by hand on the same reference, with per-pixel
    /// variances of the mean (1e-3, 4e-2, 1e-4) on every channel:
    /// reference_noise's relMSE part = (1e-3/0.26 + 4e-2/4.01 + 1e-4/0.02)
    /// / 3 = 0.006 273 7 and its MSE part the mean variance 0.013 700;
    /// estimated_relmse of the reference as its own mean gives the same
    /// relMSE part (it is Var/(x̄²+ε) at x̄ = r); the bias's standard error
    /// is sqrt(3·(1e-3 + 4e-2 + 1e-4))/(3·2.6) = 0.045 018. Bound 1e-6
    /// relative, as above.
    #[test]
    fn noise_estimates_by_hand_at_several_values() {
        let reference = [[0.5f32; 3], [2.0; 3], [0.1; 3]];
        let var = [[1e-3f32; 3], [4e-2; 3], [1e-4; 3]];
        let rel = (1e-3 / 0.26 + 4e-2 / 4.01 + 1e-4 / 0.02) / 3.0;
        let (r, mse) = reference_noise(&reference, &var);
        close(r, rel);
        close(r, 0.006_273_74);
        close(mse, (1e-3 + 4e-2 + 1e-4) / 3.0);
        close(estimated_relmse(&reference, &var), rel);
        close(
            relative_bias_stderr(&var, &reference),
            (3.0f64 * (1e-3 + 4e-2 + 1e-4)).sqrt() / (3.0 * 2.6),
        );
        close(relative_bias_stderr(&var, &reference), 0.045_018_08);
    }

    #[test]
    fn quantiles_by_nearest_rank() {
        let mut v: Vec<f64> = (1..=1000).map(f64::from).collect();
        assert_eq!(quantile(&mut v, 0.5), 500.0);
        assert_eq!(quantile(&mut v, 0.999), 999.0);
        assert_eq!(quantile(&mut v, 1.0), 1000.0);
    }
}
