//! Samplers: the numbers one pixel sample draws, decision by decision.
//!
//! The state of a sample is a function of `(seed, pixel, sample index)` alone, so an image is
//! bit-identical for any thread count and tile order, and sample `k` of pixel `p` can be
//! recomputed on its own (`--debug-sample`). Integrators ask for the numbers of a decision
//! ([`Dim`]) at the vertex they are at ([`Sampler::start_vertex`]); [`dims`] fixes which
//! slot each decision reads, the same for every estimator. BSDFs and lights receive the
//! numbers, never the sampler.
//!
//! ```toml
//! [sampler]
//! type = "sobol"   # or "pmj", "stratified" (spp must be a square), "independent"
//! spp = 64
//! ```
//!
//! | sampler | each pattern over a pixel's samples | any spp, can go on |
//! |---|---|---|
//! | `independent` | independent uniform numbers | yes |
//! | `stratified` | jittered `√spp × √spp` grid, strata paired at random | square spp, planned |
//! | `sobol` | Owen-scrambled Sobol (0,2)-sequence, index shuffled per pattern | yes |
//! | `pmj` | progressive multi-jittered (0,2)-sequence from a table, shuffled per pattern | yes |

pub mod dims;
pub mod pmj;
pub mod sobol;
mod stratified;

pub use dims::Dim;
pub use stratified::permute;

use crate::names::{name_table, serde_by_name, Named};
use crate::sampling::rng::{hash_words, mix64, Pcg32};
use glam::Vec2;

/// Which sampler to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplerKind {
    Independent,
    Stratified,
    Sobol,
    Pmj,
}

name_table!(SamplerKind { Independent => "independent", Stratified => "stratified", Sobol => "sobol", Pmj => "pmj" });
serde_by_name!(SamplerKind);

impl SamplerKind {
    /// The sampler of a scene that names none: at equal time its error is the lowest of the
    /// four on the scenes measured (docs/benchmarks.md, "Samplers at equal time").
    pub const DEFAULT: SamplerKind = SamplerKind::Sobol;

    /// The sampler named `s` (`independent`, `stratified`, `sobol`, `pmj`).
    pub fn from_name(s: &str) -> Option<SamplerKind> {
        <Self as Named>::from_name(s)
    }

    /// The sampler's name, as [`SamplerKind::from_name`] reads it.
    pub fn name(self) -> &'static str {
        <Self as Named>::name(self)
    }

    /// Whether a pixel's samples follow one sequence that any count of samples can stop and
    /// go on in (every sampler but `stratified`, whose strata depend on the planned count).
    pub fn is_progressive(self) -> bool {
        self != SamplerKind::Stratified
    }
}

/// The sampler of one thread: its kind and the state of the pixel sample being drawn.
#[derive(Clone, Debug)]
pub struct Sampler {
    kind: SamplerKind,
    seed: u64,
    /// The planned count (the stratified sampler's strata).
    spp: u32,
    side: u32,
    pixel_key: u64,
    index: u32,
    /// `index` with its bits reversed (what the scrambles start from).
    rindex: u32,
    vertex: u32,
    /// Draws so far of each counted slot in this sample (low-discrepancy kinds).
    draws: [u32; dims::COUNTED],
    /// Draws so far of slots past the counted ones.
    deep: u32,
    rng: Pcg32,
}

impl Sampler {
    /// A sampler for renders with `spp` samples per pixel (the stratified sampler's plan;
    /// `spp` should be a square, which the scene layer checks).
    pub fn new(kind: SamplerKind, seed: u64, spp: u32) -> Self {
        let spp = spp.max(1);
        let side = (spp as f64).sqrt().round().max(1.0) as u32;
        Sampler {
            kind,
            seed,
            spp,
            side,
            pixel_key: 0,
            index: 0,
            rindex: 0,
            vertex: 1,
            draws: [0; dims::COUNTED],
            deep: 0,
            rng: Pcg32::new(seed, 0),
        }
    }

    /// Starts sample `index` of pixel `(x, y)`, at the camera.
    #[inline]
    pub fn start_pixel_sample(&mut self, x: u32, y: u32, index: u32) {
        let pixel = ((y as u64) << 32) | x as u64;
        self.index = index;
        self.vertex = 1;
        if self.kind == SamplerKind::Independent {
            let h = hash_words(&[self.seed, pixel, index as u64]);
            self.rng = Pcg32::new(h, hash_words(&[h, 0x5851f42d4c957f2d]));
            return;
        }
        self.rindex = index.reverse_bits();
        self.pixel_key = hash_words(&[self.seed, pixel]);
        // sobol and pmj count only the slots they stratify; past those they draw from `rng`
        let counted = if self.kind == SamplerKind::Stratified { dims::COUNTED } else { dims::LOW_DISCREPANCY as usize };
        self.draws[..counted].fill(0);
        self.deep = 0;
        if self.kind != SamplerKind::Independent {
            let h = hash_words(&[self.pixel_key, index as u64]);
            self.rng = Pcg32::new(h, mix64(h ^ 0xda942042e4dd58b5));
        }
    }

    /// The path has reached vertex `v` (1 = where the camera ray ends): the decisions drawn
    /// next are those of that vertex.
    #[inline(always)]
    pub fn start_vertex(&mut self, v: u32) {
        self.vertex = v;
    }

    /// The key of the next draw of `slot` in this sample.
    #[inline(always)]
    fn key(&mut self, slot: u32) -> u64 {
        let r = match self.draws.get_mut(slot as usize) {
            Some(c) => {
                *c += 1;
                *c - 1
            }
            None => {
                self.deep += 1;
                u32::MAX - self.deep
            }
        };
        mix64(self.pixel_key.wrapping_add((((r as u64) << 32) | slot as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)))
    }

    #[inline(always)]
    fn draw_1d(&mut self, slot: u32) -> f32 {
        match self.kind {
            SamplerKind::Independent => self.rng.next_f32(),
            SamplerKind::Stratified => {
                let key = self.key(slot);
                stratified::sample_1d(&mut self.rng, self.index, self.spp, key)
            }
            _ if slot >= dims::LOW_DISCREPANCY => self.rng.next_f32(),
            SamplerKind::Sobol => sobol::sample_1d(self.rindex, self.key(slot)),
            SamplerKind::Pmj => pmj::sample_1d(self.index, self.rindex, self.key(slot)),
        }
    }

    #[inline(always)]
    fn draw_2d(&mut self, slot: u32) -> Vec2 {
        let (a, b) = match self.kind {
            SamplerKind::Independent => {
                let a = self.rng.next_f32();
                (a, self.rng.next_f32())
            }
            SamplerKind::Stratified => {
                let key = self.key(slot);
                stratified::sample_2d(&mut self.rng, self.index, self.spp, self.side, key)
            }
            _ if slot >= dims::LOW_DISCREPANCY => {
                let a = self.rng.next_f32();
                (a, self.rng.next_f32())
            }
            SamplerKind::Sobol => sobol::sample_2d(self.rindex, self.key(slot)),
            SamplerKind::Pmj => pmj::sample_2d(self.index, self.rindex, self.key(slot)),
        };
        Vec2::new(a, b)
    }

    /// The number of decision `d` at the current vertex.
    #[inline(always)]
    pub fn get_1d(&mut self, d: Dim) -> f32 {
        self.draw_1d(dims::slot(self.vertex, d))
    }

    /// The two numbers of decision `d` at the current vertex.
    #[inline(always)]
    pub fn get_2d(&mut self, d: Dim) -> Vec2 {
        self.draw_2d(dims::slot(self.vertex, d))
    }

    /// The position of the sample inside its pixel, in `[0,1)^2`.
    #[inline]
    pub fn pixel_2d(&mut self) -> Vec2 {
        self.draw_2d(dims::PIXEL)
    }

    /// The point on the lens, in `[0,1)^2`.
    #[inline]
    pub fn lens_2d(&mut self) -> Vec2 {
        self.draw_2d(dims::LENS)
    }
}
