//! χ² goodness-of-fit of a direction sampler against its claimed pdf, as
//! Mitsuba 3 (`chi2.py`) and pbrt-v4 (`bsdfs_test.cpp`) test their BSDFs.
//! Shared by glint-core's tests and the GPU sampler test.
//!
//! The whole sphere is binned in (θ, φ) (Mitsuba 3's `SphericalDomain`),
//! with bins concentrated about the lobe's centre (the mirror direction for
//! glossy lobes, the refracted one for transmission), so that a needle lobe
//! at grazing spans many bins. Expected counts come from adaptive
//! Gauss–Legendre cubature of `pdf · sin θ` per bin; cells whose expected count is below 5 are pooled;
//! and one extra cell holds the *invalid* samples (the sampler returned
//! nothing), with expected count `N · (1 − ∫ pdf)`: this also checks the
//! pdf's normalisation.

use glam::{DVec3, Vec3};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Binning of the whole sphere about N = +Z in spherical coordinates
/// (θ, φ). Each hemisphere has `n_theta` rows, so the horizon is a bin edge
/// (the pdf of a reflection or transmission lobe is discontinuous there and
/// smooth on either side). The edges are uniform in
/// `asinh((θ − θc)/w)` within the upper hemisphere and
/// `asinh((θ − θt)/w)` within the lower one, and in `asinh((φ − φc)/wφ)`:
/// about one bin per lobe width near the lobe's centre (θc, φc), or the
/// transmitted lobe's (θt, φc), geometrically wider away from it, so that a
/// needle lobe spans many bins even at grazing, where it is a thin sliver
/// along the horizon. A lobe's empty hemisphere has expected count 0 in
/// every cell, so its cells pool with the smallest cells: a reflection
/// sampler gets the statistic it got over the hemisphere alone, and
/// samples it sends below the horizon count against that pool (they are
/// found when they outnumber its expected count of about 5 by far).
#[derive(Clone, Copy, Debug)]
pub struct Chi2Binning {
    pub theta_c: f64,
    /// The lower hemisphere's centre θt (the horizon, π/2, for a lobe
    /// with nothing below: [`Chi2Binning::with_transmitted`] sets it).
    pub theta_t: f64,
    pub phi_c: f64,
    /// Angular scale of the lobe (radians).
    pub width: f64,
    /// θ rows per hemisphere.
    pub n_theta: usize,
    pub n_phi: usize,
}

/// The θ axis of the sphere: `upper` over [0, π/2], `lower` over [π/2, π],
/// `n` rows each.
#[derive(Clone, Copy, Debug)]
struct ThetaAxis {
    upper: AsinhAxis,
    lower: AsinhAxis,
}

impl ThetaAxis {
    fn rows(&self) -> usize {
        2 * self.upper.n
    }
    fn edge(&self, i: usize) -> f64 {
        if i <= self.upper.n {
            self.upper.edge(i)
        } else {
            self.lower.edge(i - self.upper.n)
        }
    }
    fn index(&self, theta: f64) -> usize {
        if theta <= PI / 2.0 {
            self.upper.index(theta)
        } else {
            self.upper.n + self.lower.index(theta)
        }
    }
}

/// A warp that is uniform in `asinh((x − c)/w)` over [lo, hi].
#[derive(Clone, Copy, Debug)]
struct AsinhAxis {
    c: f64,
    w: f64,
    s0: f64,
    s1: f64,
    n: usize,
}

impl AsinhAxis {
    fn new(c: f64, w: f64, lo: f64, hi: f64, n: usize) -> Self {
        Self {
            c,
            w,
            s0: ((lo - c) / w).asinh(),
            s1: ((hi - c) / w).asinh(),
            n,
        }
    }
    fn edge(&self, i: usize) -> f64 {
        let s = self.s0 + (self.s1 - self.s0) * i as f64 / self.n as f64;
        self.c + self.w * s.sinh()
    }
    fn index(&self, x: f64) -> usize {
        let t = (((x - self.c) / self.w).asinh() - self.s0) / (self.s1 - self.s0);
        ((t * self.n as f64).max(0.0) as usize).min(self.n - 1)
    }
}

impl Chi2Binning {
    /// Bins for a Phong lobe of exponent `alpha` about the direction
    /// `centre` (the mirror direction): the reflected lobe is about
    /// `2·sqrt(2/(α+2))` wide.
    pub fn for_lobe(centre: Vec3, alpha: f32) -> Self {
        let c = centre.normalize().as_dvec3();
        let width = (2.0 * (2.0 / (f64::from(alpha) + 2.0)).sqrt()).min(1.0);
        let theta_c = c.x.hypot(c.y).atan2(c.z);
        Self {
            theta_c,
            theta_t: theta_c.max(PI / 2.0),
            phi_c: c.y.atan2(c.x),
            width,
            n_theta: 40,
            n_phi: 80,
        }
    }

    /// The same bins with the lower hemisphere's centred on `t`, the
    /// direction of a transmitted lobe (below the surface, in the plane of
    /// incidence, as refraction keeps it).
    pub fn with_transmitted(self, t: Vec3) -> Self {
        let d = t.normalize().as_dvec3();
        Self {
            theta_t: d.x.hypot(d.y).atan2(d.z).max(PI / 2.0),
            ..self
        }
    }

    fn axes(&self) -> (ThetaAxis, AsinhAxis) {
        // Out of the plane of incidence a reflected lobe is narrower by
        // V·m ≈ |cos θc| (the Jacobian dω_L = 4 (V·m) dω_m), and an azimuth
        // step covers sin θc of arc.
        let (s, c) = self.theta_c.sin_cos();
        let wphi = (self.width * c.abs() / s.max(1e-12)).clamp(1e-9, 1.0);
        let h = PI / 2.0;
        let theta = ThetaAxis {
            upper: AsinhAxis::new(self.theta_c.min(h), self.width, 0.0, h, self.n_theta),
            lower: AsinhAxis::new(self.theta_t, self.width, h, PI, self.n_theta),
        };
        (theta, AsinhAxis::new(0.0, wphi, -PI, PI, self.n_phi))
    }

    fn cells(&self) -> usize {
        2 * self.n_theta * self.n_phi
    }

    fn cell_of(&self, l: Vec3) -> Option<usize> {
        let d = l.as_dvec3();
        if !d.is_finite() || d == DVec3::ZERO {
            return None;
        }
        let (at, ap) = self.axes();
        let theta = d.x.hypot(d.y).atan2(d.z);
        let phi = wrap_pi(d.y.atan2(d.x) - self.phi_c);
        Some(at.index(theta) * self.n_phi + ap.index(phi))
    }
}

fn wrap_pi(x: f64) -> f64 {
    let mut y = x;
    while y >= PI {
        y -= 2.0 * PI;
    }
    while y < -PI {
        y += 2.0 * PI;
    }
    y
}

/// Outcome of one χ² test.
#[derive(Clone, Debug)]
pub struct Chi2Result {
    pub statistic: f64,
    pub dof: usize,
    pub p_value: f64,
    /// ∫ pdf over the sphere, by cubature.
    pub pdf_integral: f64,
    pub invalid_observed: u64,
    pub invalid_expected: f64,
}

const GL5_X: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683,
    0.0,
    0.538_469_310_105_683,
    0.906_179_845_938_664,
];
const GL5_W: [f64; 5] = [
    0.236_926_885_056_189,
    0.478_628_670_499_366,
    0.568_888_888_888_889,
    0.478_628_670_499_366,
    0.236_926_885_056_189,
];

fn gauss_rect(f: &dyn Fn(f64, f64) -> f64, t0: f64, t1: f64, p0: f64, p1: f64) -> f64 {
    let (ct, ht) = (0.5 * (t0 + t1), 0.5 * (t1 - t0));
    let (cp, hp) = (0.5 * (p0 + p1), 0.5 * (p1 - p0));
    let mut s = 0.0;
    for (xi, wi) in GL5_X.iter().zip(GL5_W) {
        for (xj, wj) in GL5_X.iter().zip(GL5_W) {
            s += wi * wj * f(ct + ht * xi, cp + hp * xj);
        }
    }
    s * ht * hp
}

/// Adaptive cubature: split into quadrants until two levels agree to `tol`
/// (absolute, in probability), which resolves the horizon's discontinuity
/// and needle peaks inside a bin.
fn adaptive(f: &dyn Fn(f64, f64) -> f64, r: [f64; 4], coarse: f64, tol: f64, depth: u32) -> f64 {
    let [t0, t1, p0, p1] = r;
    let (tm, pm) = (0.5 * (t0 + t1), 0.5 * (p0 + p1));
    let quads = [
        [t0, tm, p0, pm],
        [tm, t1, p0, pm],
        [t0, tm, pm, p1],
        [tm, t1, pm, p1],
    ];
    let parts: Vec<f64> = quads
        .iter()
        .map(|q| gauss_rect(f, q[0], q[1], q[2], q[3]))
        .collect();
    let fine: f64 = parts.iter().sum();
    if depth == 0 || (fine - coarse).abs() <= tol {
        return fine;
    }
    quads
        .iter()
        .zip(parts)
        .map(|(q, c)| adaptive(f, *q, c, 0.25 * tol, depth - 1))
        .sum()
}

/// Expected probability of every bin, integrating `pdf(L)·sin θ`.
pub fn bin_probabilities(pdf: &(dyn Fn(Vec3) -> f32 + Sync), binning: &Chi2Binning) -> Vec<f64> {
    let (at, ap) = binning.axes();
    let phi_c = binning.phi_c;
    let cells: Vec<(usize, usize)> = (0..at.rows())
        .flat_map(|i| (0..binning.n_phi).map(move |j| (i, j)))
        .collect();
    cells
        .par_iter()
        .map(|&(i, j)| {
            let f = |theta: f64, phi: f64| {
                let (st, ct) = theta.sin_cos();
                let (sp, cp) = (phi + phi_c).sin_cos();
                f64::from(pdf(DVec3::new(st * cp, st * sp, ct).as_vec3())) * st
            };
            let r = [at.edge(i), at.edge(i + 1), ap.edge(j), ap.edge(j + 1)];
            let coarse = gauss_rect(&f, r[0], r[1], r[2], r[3]);
            adaptive(&f, r, coarse, 1e-9, 5)
        })
        .collect()
}

/// Draws `samples` directions with `sample(i)` (`None` = invalid sample)
/// and compares their histogram with `pdf` by Pearson's χ².
pub fn chi2_test(
    sample: &(dyn Fn(u32) -> Option<Vec3> + Sync),
    pdf: &(dyn Fn(Vec3) -> f32 + Sync),
    binning: &Chi2Binning,
    samples: u32,
) -> Chi2Result {
    let n_cells = binning.cells();
    let chunk = 1u32 << 14;
    let (observed, invalid) = (0..samples.div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let mut hist = vec![0u64; n_cells];
            let mut invalid = 0u64;
            for i in c * chunk..((c + 1) * chunk).min(samples) {
                match sample(i).and_then(|l| binning.cell_of(l)) {
                    Some(k) => hist[k] += 1,
                    None => invalid += 1,
                }
            }
            (hist, invalid)
        })
        .reduce(
            || (vec![0u64; n_cells], 0),
            |(mut a, ia), (b, ib)| {
                a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
                (a, ia + ib)
            },
        );
    let probs = bin_probabilities(pdf, binning);
    let integral: f64 = probs.iter().sum();
    let n = f64::from(samples);
    let invalid_expected = (n * (1.0 - integral)).max(0.0);

    let mut cells: Vec<(f64, f64)> = probs
        .iter()
        .zip(&observed)
        .map(|(p, &o)| (p * n, o as f64))
        .collect();
    cells.push((invalid_expected, invalid as f64));
    let (statistic, dof) = pearson_pooled(&mut cells, 5.0);
    Chi2Result {
        statistic,
        dof,
        p_value: chi2_sf(statistic, dof),
        pdf_integral: integral,
        invalid_observed: invalid,
        invalid_expected,
    }
}

/// Pearson's statistic over `(expected, observed)` cells after pooling the
/// smallest cells together until the pool's expected count reaches
/// `min_expected`. Returns (χ², degrees of freedom).
pub fn pearson_pooled(cells: &mut [(f64, f64)], min_expected: f64) -> (f64, usize) {
    cells.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut pool_e, mut pool_o, mut start) = (0.0, 0.0, 0);
    while start < cells.len() && (cells[start].0 < min_expected || pool_e < min_expected) {
        pool_e += cells[start].0;
        pool_o += cells[start].1;
        start += 1;
    }
    let mut chi2 = 0.0;
    let mut k: usize = 0;
    if pool_e > 0.0 {
        chi2 += (pool_o - pool_e).powi(2) / pool_e;
        k += 1;
    } else if pool_o > 0.0 {
        // Samples where the pdf claims none can land: an outright failure.
        return (f64::INFINITY, 1);
    }
    for &(e, o) in &cells[start..] {
        chi2 += (o - e).powi(2) / e;
        k += 1;
    }
    (chi2, k.saturating_sub(1).max(1))
}

/// Upper tail `P(X² ≥ x)` of the χ² distribution with `dof` degrees of
/// freedom: the regularised upper incomplete gamma `Q(dof/2, x/2)`.
pub fn chi2_sf(x: f64, dof: usize) -> f64 {
    if !x.is_finite() {
        return 0.0;
    }
    statrs::function::gamma::gamma_ur(dof as f64 / 2.0, x / 2.0)
}

/// Per-test significance for `tests` tests that together reject a correct
/// sampler with probability `alpha` (Šidák 1967).
pub fn sidak(alpha: f64, tests: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / tests as f64)
}
