//! The stratified sampler: jittered samples on a `sqrt(spp) x sqrt(spp)` grid in every 2D
//! dimension (and `spp` strata in every 1D dimension).
//!
//! Sample `i` of a pixel falls in stratum `π_d(i)` of dimension `d`, where `π_d` is a
//! pseudo-random permutation of `0..spp` keyed by (seed, pixel, d): each dimension is stratified
//! on its own, and the pairing between dimensions is random (as in pbrt's stratified sampler).
//! The soft-shadow series of the lecture (1, 9, 36 spp on an area light) comes from this.

use crate::sampling::rng::{hash_words, mix64, Pcg32};
use glam::Vec2;

#[derive(Clone, Debug)]
pub struct StratifiedSampler {
    seed: u64,
    spp: u32,
    side: u32,
    pixel_key: u64,
    index: u32,
    dim: u32,
    rng: Pcg32,
}

impl StratifiedSampler {
    /// `spp` should be a perfect square; the scene layer checks that and reports it.
    pub fn new(seed: u64, spp: u32) -> Self {
        let spp = spp.max(1);
        let side = (spp as f64).sqrt().round().max(1.0) as u32;
        StratifiedSampler { seed, spp, side, pixel_key: 0, index: 0, dim: 0, rng: Pcg32::new(seed, 0) }
    }

    #[inline]
    pub fn start_pixel_sample(&mut self, x: u32, y: u32, index: u32) {
        self.pixel_key = hash_words(&[self.seed, ((y as u64) << 32) | x as u64]);
        self.index = index;
        self.dim = 0;
        let h = hash_words(&[self.pixel_key, index as u64]);
        self.rng = Pcg32::new(h, mix64(h ^ 0xda942042e4dd58b5));
    }

    /// The stratum of this sample in the next dimension, or `None` once the index runs past
    /// `spp` (extra samples beyond the planned count are independent).
    #[inline]
    fn stratum(&mut self, n: u32) -> Option<u32> {
        self.dim += 1;
        if self.index >= self.spp || n != self.spp {
            return None;
        }
        Some(permute(self.index, n, hash_words(&[self.pixel_key, self.dim as u64])))
    }

    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        let j = self.rng.next_f32();
        match self.stratum(self.spp) {
            Some(s) => ((s as f32 + j) / self.spp as f32).min(1.0 - f32::EPSILON / 2.0),
            None => j,
        }
    }

    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        let jx = self.rng.next_f32();
        let jy = self.rng.next_f32();
        let side = self.side;
        match self.stratum(side * side) {
            Some(s) => {
                let (sx, sy) = (s % side, s / side);
                let inv = 1.0 / side as f32;
                Vec2::new(((sx as f32 + jx) * inv).min(1.0 - f32::EPSILON / 2.0), ((sy as f32 + jy) * inv).min(1.0 - f32::EPSILON / 2.0))
            }
            None => Vec2::new(jx, jy),
        }
    }
}

/// A pseudo-random permutation of `0..n` evaluated at `i`: a keyed bijection on the smallest
/// power-of-two range holding `n` (xor, odd multiply and xor-shift steps, each invertible),
/// walked until it lands below `n`.
pub fn permute(i: u32, n: u32, key: u64) -> u32 {
    if n <= 1 {
        return 0;
    }
    let bits = 32 - (n - 1).leading_zeros();
    let mask = if bits == 32 { u32::MAX } else { (1u32 << bits) - 1 };
    let k0 = key as u32;
    let k1 = (key >> 32) as u32 | 1;
    let k2 = mix64(key) as u32;
    let half = bits.div_ceil(2).max(1);
    let mut x = i;
    loop {
        x ^= k0 & mask;
        x = x.wrapping_mul(k1) & mask;
        x ^= x >> half;
        x ^= k2 & mask;
        x = x.wrapping_mul(k1 ^ 0x2a) & mask; // still odd: k1 is odd and 0x2a is even
        x ^= x >> half;
        if x < n {
            return x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_is_a_permutation() {
        for n in [2u32, 3, 9, 36, 100, 1000] {
            for key in [0u64, 1, 0xdeadbeef, u64::MAX] {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let p = permute(i, n, key) as usize;
                    assert!(!seen[p]);
                    seen[p] = true;
                }
            }
        }
    }

    #[test]
    fn each_stratum_gets_one_sample() {
        let spp = 36;
        let mut s = StratifiedSampler::new(7, spp);
        let mut hit2 = vec![0; spp as usize];
        let mut hit1 = vec![0; spp as usize];
        for i in 0..spp {
            s.start_pixel_sample(3, 4, i);
            let u = s.next_2d();
            hit2[(u.x * 6.0) as usize + 6 * (u.y * 6.0) as usize] += 1;
            let v = s.next_1d();
            hit1[(v * spp as f32) as usize] += 1;
        }
        assert!(hit2.iter().all(|&c| c == 1), "{hit2:?}");
        assert!(hit1.iter().all(|&c| c == 1), "{hit1:?}");
    }
}
