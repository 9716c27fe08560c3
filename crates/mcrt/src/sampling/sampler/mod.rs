//! Samplers: the stream of numbers one pixel sample draws from.
//!
//! The state of a sample is a function of `(seed, pixel, sample index)` alone, so an image is
//! bit-identical for any thread count and tile order, and sample `k` of pixel `p` can be
//! recomputed on its own (`--debug-sample`). Integrators call `next_1d` / `next_2d`; BSDFs
//! and lights receive the numbers, never the sampler.
//!
//! ```toml
//! [sampler]
//! type = "independent"   # or "stratified" (spp must be a square)
//! spp = 64
//! ```

mod independent;
mod stratified;

pub use independent::IndependentSampler;
pub use stratified::StratifiedSampler;

use crate::names::{name_table, serde_by_name, Named};
use glam::Vec2;

/// Which sampler to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplerKind {
    Independent,
    Stratified,
}

name_table!(SamplerKind { Independent => "independent", Stratified => "stratified" });
serde_by_name!(SamplerKind);

impl SamplerKind {
    /// The sampler named `s` (`independent`, `stratified`).
    pub fn from_name(s: &str) -> Option<SamplerKind> {
        <Self as Named>::from_name(s)
    }

    /// The sampler's name, as [`SamplerKind::from_name`] reads it.
    pub fn name(self) -> &'static str {
        <Self as Named>::name(self)
    }
}

/// A sampler of one of the kinds above (static dispatch).
#[derive(Clone, Debug)]
pub enum Sampler {
    Independent(IndependentSampler),
    Stratified(StratifiedSampler),
}

impl Sampler {
    /// A sampler for renders with `spp` samples per pixel.
    pub fn new(kind: SamplerKind, seed: u64, spp: u32) -> Self {
        match kind {
            SamplerKind::Independent => Sampler::Independent(IndependentSampler::new(seed)),
            SamplerKind::Stratified => Sampler::Stratified(StratifiedSampler::new(seed, spp)),
        }
    }

    /// Starts sample `index` of pixel `(x, y)`.
    #[inline]
    pub fn start_pixel_sample(&mut self, x: u32, y: u32, index: u32) {
        match self {
            Sampler::Independent(s) => s.start_pixel_sample(x, y, index),
            Sampler::Stratified(s) => s.start_pixel_sample(x, y, index),
        }
    }

    #[inline(always)]
    pub fn next_1d(&mut self) -> f32 {
        match self {
            Sampler::Independent(s) => s.next_1d(),
            Sampler::Stratified(s) => s.next_1d(),
        }
    }

    #[inline(always)]
    pub fn next_2d(&mut self) -> Vec2 {
        match self {
            Sampler::Independent(s) => s.next_2d(),
            Sampler::Stratified(s) => s.next_2d(),
        }
    }

    /// The position of the sample inside its pixel, in `[0,1)^2`.
    #[inline]
    pub fn pixel_2d(&mut self) -> Vec2 {
        self.next_2d()
    }
}
