//! The fixed allocation of a sample's dimensions to the decisions of a path.
//!
//! Every number a pixel sample draws is asked for by what it decides: the film position, the
//! lens point, and at each vertex of the path the light (choice and point), the BSDF lobe, the
//! BSDF direction, the Russian roulette and the one-sample MIS strategy. Each decision at each
//! vertex has its own slot, whatever else was drawn before it:
//!
//! | slot | decision | numbers |
//! |---|---|---|
//! | 0 | film position inside the pixel | 2 |
//! | 1 | lens point (cameras with an aperture) | 2 |
//! | 2 + 5 (v − 1) + 0 | light at vertex v: the choice by the first number (rescaled to the chosen light's interval, which then with the second places the point on it) | 2 |
//! | 2 + 5 (v − 1) + 1 | BSDF lobe (drawn only for a BSDF with several) | 1 |
//! | 2 + 5 (v − 1) + 2 | BSDF direction (also uniform and cosine directions) | 2 |
//! | 2 + 5 (v − 1) + 3 | Russian roulette | 1 |
//! | 2 + 5 (v − 1) + 4 | strategy of one-sample MIS; the choice among resampled light candidates | 1 |
//!
//! Vertex v = 1 is where the camera ray ends. So a light sample of `direct` and of `path` at
//! the first vertex read the same slots, a path that skips its roulette at a vertex does not
//! shift the numbers of the next one, and a camera without a lens leaves slot 1 unused.
//!
//! A decision taken several times at one vertex of one sample (several light samples per
//! pixel sample, the branches of distribution ray tracing) gets the slot's draw `r = 0, 1,
//! …`; each draw is a pattern of its own over the pixel's samples (keyed by slot and `r`).
//! The low-discrepancy samplers key every pattern by `(pixel, slot, r)`: within one pattern
//! the samples of a pixel are well spread, and different patterns are paired at random
//! (padding, as in pbrt-v4's padded Sobol sampler). They do so for the camera and the first
//! two vertices ([`LOW_DISCREPANCY`]); deeper vertices draw independent numbers.

/// What a number decides at a vertex of a path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    Light = 0,
    BsdfLobe = 1,
    BsdfDir = 2,
    Roulette = 3,
    Strategy = 4,
}

/// Decisions per vertex.
pub const PER_VERTEX: u32 = 5;
/// The slot of the film position.
pub const PIXEL: u32 = 0;
/// The slot of the lens point.
pub const LENS: u32 = 1;
/// Slots whose draws are counted one by one (vertices 1 to 10); deeper vertices give each
/// draw a key of its own.
pub const COUNTED: usize = 2 + 10 * PER_VERTEX as usize;

/// Slots past these (vertex 3 and deeper) draw independent numbers with `sobol` and `pmj`.
/// The light that reaches a pixel after two bounces is smooth and dim, so stratifying it gains
/// little, and the numbers of the deeper vertices are much of the sampler's cost. At 10 s on `cbox.xml`
/// (256², 2 threads, two seeds each), the relMSE was 4.6e-4 with every vertex
/// low-discrepancy, 4.4e-4 with vertices 1–3, 4.0e-4 with 1–2 and 4.2e-4 with vertex 1 only.
pub const LOW_DISCREPANCY: u32 = 2 + 2 * PER_VERTEX;

/// The slot of decision `d` at vertex `v` (v ≥ 1; 0 is read as 1).
#[inline(always)]
pub fn slot(v: u32, d: Dim) -> u32 {
    2 + v.saturating_sub(1) * PER_VERTEX + d as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_are_distinct_and_follow_the_table() {
        let mut seen = std::collections::HashSet::new();
        assert!(seen.insert(PIXEL) && seen.insert(LENS));
        let dims = [Dim::Light, Dim::BsdfLobe, Dim::BsdfDir, Dim::Roulette, Dim::Strategy];
        for v in 1..=12 {
            for d in dims {
                assert!(seen.insert(slot(v, d)), "slot of {d:?} at {v} repeats");
            }
        }
        assert_eq!(slot(1, Dim::Light), 2);
        assert_eq!(slot(2, Dim::Light), 7);
        assert_eq!(slot(10, Dim::Strategy) as usize, COUNTED - 1);
    }
}
