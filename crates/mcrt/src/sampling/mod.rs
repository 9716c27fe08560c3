//! Random numbers and the maps from them to points and directions.
//!
//! - [`rng`]: PCG32 and the hash that derives a stream from (seed, pixel, sample index);
//! - [`sampler`]: the per-pixel-sample stream of numbers that integrators draw from;
//! - [`warp`]: maps from the unit square to hemispheres, spheres, disks, triangles, with pdfs;
//! - [`distrib`]: piecewise-constant 1D distributions (pick a triangle by area, a light by power);
//! - [`mis`]: the multiple-importance-sampling heuristics.

pub mod distrib;
pub mod mis;
pub mod rng;
pub mod sampler;
pub mod warp;

pub use distrib::Distribution1D;
pub use rng::Pcg32;
pub use sampler::{Dim, Sampler, SamplerKind};

/// Most samples per pixel one render may take (a scene's `spp`, `--spp`).
pub const MAX_SPP: u32 = 1 << 24;
