//! glTF's `alphaMode`: how much of a surface is there. A ray meets a
//! surface, or passes through it as if it were not there, decided per hit
//! for every ray (camera, bounce and shadow rays alike):
//!
//! - `OPAQUE`: always met;
//! - `MASK`: met where the alpha (the base colour factor's alpha times the
//!   base colour texture's at the hit) is at least `alphaCutoff` (glTF
//!   2.0 §3.9.5);
//! - `BLEND`: met with probability alpha, passed with probability
//!   1 − alpha: stochastic transparency (Enderton et al. 2010), which in a
//!   path tracer is the exact expected value of the blend, `α·L_surface +
//!   (1 − α)·L_behind`, over samples.
//!
//! The decision is a function of the ray and the hit alone (a hash of the
//! triangle and the bits of the hit distance and direction), so it needs
//! no random stream and is the same on both backends bit for bit
//! (`shaders/coverage.wgsl`). A scene without a non-opaque material stores
//! no coverage and its GPU pipeline compiles none of this (`HAS_COVERAGE`).

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::rng::pcg_hash;
use crate::texture::{NO_TEXTURE, Textures, interpolate_uv, sample_slot};

/// [`Coverage::mode`]: always met.
pub const ALPHA_OPAQUE: u32 = 0;
/// [`Coverage::mode`]: met where alpha ≥ the cutoff.
pub const ALPHA_MASK: u32 = 1;
/// [`Coverage::mode`]: met with probability alpha.
pub const ALPHA_BLEND: u32 = 2;

/// A material's coverage, as stored and uploaded (`Coverage` in
/// `shaders/common.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Coverage {
    pub mode: u32,
    pub cutoff: f32,
    /// The base colour factor's alpha.
    pub alpha: f32,
    /// The base colour texture, whose alpha multiplies `alpha`, or
    /// [`NO_TEXTURE`].
    pub texture: u32,
}

impl Default for Coverage {
    fn default() -> Self {
        Self::OPAQUE
    }
}

impl Coverage {
    pub const OPAQUE: Self = Self {
        mode: ALPHA_OPAQUE,
        cutoff: 0.5,
        alpha: 1.0,
        texture: NO_TEXTURE,
    };

    pub fn is_opaque(&self) -> bool {
        self.mode == ALPHA_OPAQUE
    }

    /// Whether no ray ever meets it: a mask whose alpha can never reach the
    /// cutoff, or a blend of alpha 0, without a texture to say otherwise
    /// (what the light choice leaves out).
    pub fn is_invisible(&self) -> bool {
        self.texture == NO_TEXTURE
            && match self.mode {
                ALPHA_MASK => self.alpha < self.cutoff,
                ALPHA_BLEND => self.alpha <= 0.0,
                _ => false,
            }
    }

    /// The alpha at a hit whose base-colour UVs are `uvs`, barycentrics
    /// `(b0, b1, b2)`: the factor times the texture's alpha there.
    pub fn alpha_at(&self, textures: &Textures, uvs: &[[f32; 2]; 3], b: Vec3) -> f32 {
        if self.texture == NO_TEXTURE {
            return self.alpha;
        }
        let uv = interpolate_uv(uvs, b.x, b.y, b.z);
        self.alpha * sample_slot(textures, self.texture, uv).w
    }

    /// Whether a ray meets the surface where its alpha is `alpha`;
    /// `u ∈ [0, 1)` is the hit's own uniform ([`hit_uniform`]).
    pub fn meets(&self, alpha: f32, u: f32) -> bool {
        match self.mode {
            ALPHA_MASK => alpha >= self.cutoff,
            ALPHA_BLEND => u < alpha,
            _ => true,
        }
    }
}

/// A uniform in [0, 1) for the hit of triangle `triangle` at distance `t`
/// along direction `dir`: the random streams' PCG hash ([`pcg_hash`],
/// Jarzynski & Olano 2020) chained over the bits, so a ray's decision at a
/// surface is fixed, independent of the path's random stream, and the same
/// in WGSL.
pub fn hit_uniform(triangle: u32, t: f32, dir: Vec3) -> f32 {
    let mut h = pcg_hash(triangle ^ 0x9e37_79b9);
    for bits in [
        t.to_bits(),
        dir.x.to_bits(),
        dir.y.to_bits(),
        dir.z.to_bits(),
    ] {
        h = pcg_hash(h ^ bits);
    }
    crate::rng::u32_to_unit_f32(h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hit uniform is uniform: over 100 000 hits (triangles, distances
    /// and directions varied as a ray's would be) a 20-bin histogram passes
    /// χ² at 1e-3, and a blend of alpha 0.3 meets 30% of them (within 4
    /// standard errors).
    #[test]
    fn the_hit_uniform_is_uniform() {
        let n = 100_000u32;
        let mut bins = [0u32; 20];
        let blend = Coverage {
            mode: ALPHA_BLEND,
            alpha: 0.3,
            ..Coverage::OPAQUE
        };
        let mut met = 0u32;
        for i in 0..n {
            let t = 1.0 + (i % 977) as f32 * 0.013;
            let dir = Vec3::new((i % 31) as f32 - 15.0, 3.0, (i % 17) as f32).normalize();
            let u = hit_uniform(i % 64, t, dir);
            assert!((0.0..1.0).contains(&u));
            bins[(u * 20.0) as usize] += 1;
            met += u32::from(blend.meets(0.3, u));
        }
        let expect = f64::from(n) / 20.0;
        let chi2: f64 = bins
            .iter()
            .map(|&b| (f64::from(b) - expect).powi(2) / expect)
            .sum();
        let p = crate::chi2::chi2_sf(chi2, 19);
        assert!(p > 1e-3, "χ² = {chi2}, p = {p}: {bins:?}");
        let frac = f64::from(met) / f64::from(n);
        let se = (0.3f64 * 0.7 / f64::from(n)).sqrt();
        assert!((frac - 0.3).abs() < 4.0 * se, "{frac}");
    }

    #[test]
    fn a_mask_meets_at_and_above_its_cutoff() {
        let mask = Coverage {
            mode: ALPHA_MASK,
            cutoff: 0.5,
            alpha: 0.4,
            ..Coverage::OPAQUE
        };
        assert!(mask.is_invisible());
        assert!(!mask.meets(0.4999, 0.0) && mask.meets(0.5, 0.99));
        assert!(Coverage::OPAQUE.meets(0.0, 0.99) && !Coverage::OPAQUE.is_invisible());
    }
}
