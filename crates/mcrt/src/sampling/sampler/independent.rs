//! The independent sampler: every number is an independent uniform variate.

use crate::sampling::rng::{hash_words, Pcg32};
use glam::Vec2;

/// Uniform random numbers from a PCG32 stream keyed by (seed, pixel, sample index).
#[derive(Clone, Debug)]
pub struct IndependentSampler {
    seed: u64,
    rng: Pcg32,
}

impl IndependentSampler {
    pub fn new(seed: u64) -> Self {
        IndependentSampler { seed, rng: Pcg32::new(seed, 0) }
    }

    #[inline]
    pub fn start_pixel_sample(&mut self, x: u32, y: u32, index: u32) {
        let pixel = ((y as u64) << 32) | x as u64;
        let h = hash_words(&[self.seed, pixel, index as u64]);
        self.rng = Pcg32::new(h, hash_words(&[h, 0x5851f42d4c957f2d]));
    }

    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        self.rng.next_f32()
    }

    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        let a = self.rng.next_f32();
        let b = self.rng.next_f32();
        Vec2::new(a, b)
    }
}
