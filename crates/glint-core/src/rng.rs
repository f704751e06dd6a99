//! Counter-based random numbers: every sample's numbers are a hash of
//! (seed, pixel, pass, dimension), so any pass can be recomputed exactly and
//! the GPU (`shaders/rng.wgsl`) draws the very same streams.

/// The PCG hash of Jarzynski & Olano 2020 ("Hash Functions for GPU
/// Rendering", JCGT 9(3)): one round of a PCG LCG step followed by its
/// RXS-M-XS output permutation. A bijection on u32.
pub fn pcg_hash(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// Uniform in [0, 1) from the top 24 bits (exactly representable).
pub fn u32_to_unit_f32(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// The random stream of one sample: `pcg(pcg(pcg(seed) ^ pixel) ^ pass)`
/// keys it, and dimension `d` is `pcg(key ^ pcg(d))`.
#[derive(Clone, Copy, Debug)]
pub struct SampleStream {
    key: u32,
    dim: u32,
}

impl SampleStream {
    pub fn new(seed: u32, pixel: u32, pass: u32) -> Self {
        let key = pcg_hash(pcg_hash(pcg_hash(seed) ^ pixel) ^ pass);
        Self { key, dim: 0 }
    }

    /// The value of dimension `dim` without advancing.
    pub fn at(&self, dim: u32) -> u32 {
        pcg_hash(self.key ^ pcg_hash(dim))
    }

    pub fn next_u32(&mut self) -> u32 {
        let x = self.at(self.dim);
        self.dim += 1;
        x
    }

    pub fn next_f32(&mut self) -> f32 {
        u32_to_unit_f32(self.next_u32())
    }

    pub fn dimension(&self) -> u32 {
        self.dim
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg_known_values_and_uniformity() {
        // Reference values of the published hash, computed by hand from its
        // definition; a changed constant or shift changes them.
        assert_eq!(pcg_hash(0), 129_708_002);
        let mut counts = [0u32; 16];
        let n = 1 << 20;
        for i in 0..n {
            counts[(SampleStream::new(7, i, 3).at(5) >> 28) as usize] += 1;
        }
        // χ² with 15 dof: P(χ² > 37.7) = 0.001.
        let e = n as f64 / 16.0;
        let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        assert!(
            chi2 < 37.7,
            "top nibble of the stream not uniform: χ² = {chi2}"
        );
    }
}
