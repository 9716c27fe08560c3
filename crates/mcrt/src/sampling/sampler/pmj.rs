//! The progressive multi-jittered sampler: pmj02 sequences (Christensen, Kensler and
//! Kilpatrick, "Progressive Multi-Jittered Sample Sequences", EGSR 2018), generated once per
//! process into a table of [`SETS`] sequences of [`LEN`] points.
//!
//! A pmj02 sequence is a (0,2)-sequence in base 2 built point by point at random: every
//! aligned block of `2^k` points (the first `2^k` among them) has one point in each elementary
//! interval of area `2^-k`, so each prefix of `4^k` points is multi-jittered (one point per
//! cell of the `2^k × 2^k` grid and per row and column of the `4^k` grid). Unlike Sobol's
//! sequence, whose points are a linear function of the index bits, each point here is drawn
//! at random among the positions the earlier points of its blocks leave free.
//!
//! The points are generated one by one. Point `i` goes into the subquadrant the progressive
//! multi-jittered construction gives it (see [`place`]) and there takes, bit by bit (most
//! significant first, each bit in random order), the first position whose elementary
//! intervals of every shape are free in every aligned block `i` belongs to; a depth-first
//! search backs out of dead ends, and a sequence that cannot be completed would be drawn again
//! (with the subquadrant rule none has been: see the tests).
//!
//! A pattern (a slot of [`super::dims`] and its draw in a pixel) picks a sequence of the
//! table, shuffles its index by a nested scramble of the index bits (aligned blocks stay
//! aligned blocks, so every prefix of `2^k` shuffled points is still a (0,k,2)-net) and
//! Owen-scrambles the coordinates. Past [`LEN`] samples, each further block of `LEN` comes from
//! another sequence of the table.

use super::sobol::{keys, lower_bits_hash, to_unit, unreverse_pair};
use crate::sampling::rng::{mix64, Pcg32};
use std::sync::OnceLock;

/// log2 of the points per sequence.
pub const LOG_LEN: u32 = 12;
/// Points per sequence.
pub const LEN: usize = 1 << LOG_LEN;
/// Sequences in the table.
pub const SETS: usize = 8;

/// The table: `SETS` sequences of `LEN` points, each coordinate a 32-bit fraction stored
/// bit-reversed (the scrambles work on reversed words), and each sequence stored in the order
/// of its reversed `LOG_LEN`-bit indices (so the index shuffle needs no reversal either).
fn table() -> &'static [(u32, u32)] {
    static TABLE: OnceLock<Vec<(u32, u32)>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = vec![(0, 0); SETS * LEN];
        for s in 0..SETS {
            for (i, (x, y)) in generate(LOG_LEN, 0x706d_6a30_3200 + s as u64).into_iter().enumerate() {
                let r = (i as u32).reverse_bits() >> (32 - LOG_LEN);
                t[s * LEN + r as usize] = (x.reverse_bits(), y.reverse_bits());
            }
        }
        t
    })
}

/// Which elementary intervals the points of the current aligned blocks occupy: for block
/// size `2^k` and shape `j` (x cut in `2^j`, y in `2^(k-j)`), one flag per interval.
struct Occupancy {
    /// `cells[k][j]`: `2^k` flags.
    cells: Vec<Vec<Vec<bool>>>,
}

impl Occupancy {
    fn new(log_len: u32) -> Self {
        Occupancy { cells: (0..=log_len).map(|k| (0..=k).map(|_| vec![false; 1 << k]).collect()).collect() }
    }

    #[inline]
    fn cell(k: u32, j: u32, x: u32, y: u32) -> usize {
        let cx = (x as u64 >> (32 - j)) as usize;
        let cy = (y as u64 >> (32 - (k - j))) as usize;
        (cx << (k - j)) | cy
    }

    fn free(&self, k: u32, j: u32, x: u32, y: u32) -> bool {
        !self.cells[k as usize][j as usize][Self::cell(k, j, x, y)]
    }

    fn mark(&mut self, levels: u32, x: u32, y: u32) {
        for k in 1..=levels {
            for j in 0..=k {
                self.cells[k as usize][j as usize][Self::cell(k, j, x, y)] = true;
            }
        }
    }

    /// Forgets the blocks that start at point `i` (every block size whose alignment `i` has).
    fn start_blocks(&mut self, i: usize, levels: u32) {
        for k in 1..=levels {
            if i.is_multiple_of(1 << k) {
                for c in &mut self.cells[k as usize] {
                    c.fill(false);
                }
            }
        }
    }
}

/// The search for one point: `m` bits of x then `m` bits of y, most significant first.
struct Search<'a> {
    occ: &'a Occupancy,
    /// The block levels the point belongs to (1..=m).
    m: u32,
    rng: &'a mut Pcg32,
    /// Bits of x and of y fixed in advance (the subquadrant), most significant first.
    fixed: (u32, u32),
    fixed_len: u32,
    /// Steps taken; a search that runs too long gives up (the sequence is redrawn).
    steps: u32,
}

impl Search<'_> {
    /// Whether x's first `a` bits fit: its 1D interval in the block of `2^a` points is free.
    fn x_fits(&self, x: u32, a: u32) -> bool {
        self.occ.free(a, a, x, 0)
    }

    /// Whether y's first `b` bits fit with x: for every block level `k ≥ b`, the interval of
    /// shape `(k − b, b)` is free.
    fn y_fits(&self, x: u32, y: u32, b: u32) -> bool {
        (b.max(1)..=self.m).all(|k| self.occ.free(k, k - b, x, y))
    }

    fn x_bits(&mut self, x: u32, a: u32) -> Option<(u32, u32)> {
        self.steps += 1;
        if self.steps > 1 << 16 {
            return None;
        }
        if a == self.m {
            return self.y_bits(x, 0, 0);
        }
        let first = self.rng.next_u32() & 1;
        let choices = if a < self.fixed_len { [(self.fixed.0 >> (31 - a)) & 1; 2] } else { [first, first ^ 1] };
        for b in choices {
            let nx = x | (b << (31 - a));
            if self.x_fits(nx, a + 1) {
                if let Some(p) = self.x_bits(nx, a + 1) {
                    return Some(p);
                }
            }
        }
        None
    }

    fn y_bits(&mut self, x: u32, y: u32, b: u32) -> Option<(u32, u32)> {
        self.steps += 1;
        if self.steps > 1 << 16 {
            return None;
        }
        if b == self.m {
            return Some((x, y));
        }
        let first = self.rng.next_u32() & 1;
        let choices = if b < self.fixed_len { [(self.fixed.1 >> (31 - b)) & 1; 2] } else { [first, first ^ 1] };
        for bit in choices {
            let ny = y | (bit << (31 - b));
            if self.y_fits(x, ny, b + 1) {
                if let Some(p) = self.y_bits(x, ny, b + 1) {
                    return Some(p);
                }
            }
        }
        None
    }
}

/// A position for point `i` (`m` = the level of the prefix it completes) in the subquadrant
/// the progressive multi-jittered construction gives it: point `i = N + t` of the step from `N`
/// to `2N` points is the partner of point `t`. From `4^k` points on, it goes into the cell of
/// the `2^k` grid that `t` is in, in the subquadrant diagonally opposite `t`'s; from `2·4^k`, into
/// one of the two subquadrants beside `t`'s, the one across x for every point of the step or
/// the one across y for every point (one random choice per step: choosing per cell leads to
/// dead ends, as Christensen et al. observed).
fn place(occ: &Occupancy, pts: &[(u32, u32)], i: usize, m: u32, swap_x: bool, rng: &mut Pcg32) -> Option<(u32, u32)> {
    if i == 0 {
        return Some((0, 0));
    }
    let t = i - (1 << (m - 1));
    let (px, py) = pts[t];
    let k = (m - 1) / 2;
    let keep = |v: u32| if k == 0 { 0 } else { v & !(u32::MAX >> k) };
    let bit = 1u32 << (31 - k);
    let options = if (m - 1).is_multiple_of(2) {
        vec![(keep(px) | (!px & bit), keep(py) | (!py & bit))]
    } else {
        let a = (keep(px) | (!px & bit), keep(py) | (py & bit));
        let b = (keep(px) | (px & bit), keep(py) | (!py & bit));
        // one choice for the whole step
        if swap_x {
            vec![a]
        } else {
            vec![b]
        }
    };
    for fixed in options {
        let mut search = Search { occ, m, rng, fixed, fixed_len: k + 1, steps: 0 };
        if let Some(p) = search.x_bits(0, 0) {
            return Some(p);
        }
    }
    None
}

/// One pmj02 sequence of `2^log_len` points drawn with `seed`.
pub fn generate(log_len: u32, seed: u64) -> Vec<(u32, u32)> {
    let len = 1usize << log_len;
    let mut rng = Pcg32::new(seed, mix64(seed));
    'attempt: loop {
        let mut occ = Occupancy::new(log_len);
        let swaps = rng.next_u32();
        let mut pts = Vec::with_capacity(len);
        for i in 0..len {
            occ.start_blocks(i, log_len);
            // the point belongs to blocks of 2^k for every k up to the level of the whole prefix
            // it completes; its intervals are checked at the finest of them
            let m = if i == 0 { 0 } else { usize::BITS - i.leading_zeros() };
            let Some((x, y)) = place(&occ, &pts, i, m, swaps >> (m % 32) & 1 == 1, &mut rng) else { continue 'attempt };
            // the bits below the finest stratum are uniform jitter
            let fine = |v: u32, r: u32| if m >= 32 { v } else { v | (r >> m) };
            let (x, y) = (fine(x, rng.next_u32()), fine(y, rng.next_u32()));
            occ.mark(log_len, x, y);
            pts.push((x, y));
        }
        return pts;
    }
}

/// The point (reversed coordinates) of sample `index` of the pattern keyed by `key`, given
/// `rindex = index.reverse_bits()`, and the keys of its coordinates.
#[inline(always)]
fn lookup(index: u32, rindex: u32, key: u64) -> ((u32, u32), (u32, u32)) {
    let block = index >> LOG_LEN;
    let k = if block == 0 { key } else { mix64(key ^ block as u64) };
    let (ks, kx, ky) = keys(k);
    let set = (k >> 60) as usize % SETS;
    // the nested scramble of the index's low LOG_LEN bits, in the reversed order the table keeps
    let local = lower_bits_hash(rindex >> (32 - LOG_LEN), ks) & (LEN as u32 - 1);
    (table()[set * LEN + local as usize], (kx, ky))
}

/// Sample `index` of the 1D pattern keyed by `key` (the x coordinates of a pmj02 sequence
/// are a (0,1)-sequence), given `rindex = index.reverse_bits()`.
#[inline(always)]
pub fn sample_1d(index: u32, rindex: u32, key: u64) -> f32 {
    let ((x, _), (kx, _)) = lookup(index, rindex, key);
    to_unit(lower_bits_hash(x, kx).reverse_bits())
}

/// Sample `index` of the 2D pattern keyed by `key`, given `rindex = index.reverse_bits()`.
#[inline(always)]
pub fn sample_2d(index: u32, rindex: u32, key: u64) -> (f32, f32) {
    let ((x, y), (kx, ky)) = lookup(index, rindex, key);
    unreverse_pair(lower_bits_hash(x, kx), lower_bits_hash(y, ky))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::sampler::sobol::tests::is_02_net;

    #[test]
    fn every_aligned_block_of_a_generated_sequence_is_a_02_net() {
        let pts = generate(10, 5);
        for k in 0..=10u32 {
            for block in pts.chunks(1 << k) {
                assert!(is_02_net(block), "a block of 2^{k}");
            }
        }
    }

    #[test]
    fn the_table_holds_pmj02_sequences_and_shuffled_prefixes_stay_nets() {
        let t = table();
        assert_eq!(t.len(), SETS * LEN);
        for s in [0, SETS - 1] {
            let mut seq = vec![(0, 0); LEN];
            for (r, &(x, y)) in t[s * LEN..(s + 1) * LEN].iter().enumerate() {
                seq[(r as u32).reverse_bits() as usize >> (32 - LOG_LEN)] = (x.reverse_bits(), y.reverse_bits());
            }
            for k in [4u32, 9, LOG_LEN] {
                assert!(seq.chunks(1 << k).all(is_02_net), "set {s}, blocks of 2^{k}");
            }
        }
        for key in [3u64, 0xabcdef] {
            for m in [0u32, 3, 8, 12, 13] {
                let pts: Vec<_> = (0..1u32 << m)
                    .map(|i| {
                        let (x, y) = sample_2d(i, i.reverse_bits(), key);
                        (((x * 16_777_216.0) as u32) << 8, ((y * 16_777_216.0) as u32) << 8)
                    })
                    .collect();
                // past LEN points the blocks come from different sequences: check those
                let ok = if m <= LOG_LEN { is_02_net(&pts) } else { pts.chunks(LEN).all(is_02_net) };
                assert!(ok, "key {key}, 2^{m}");
            }
        }
    }

    #[test]
    fn sequences_of_different_seeds_differ() {
        assert_ne!(generate(6, 1), generate(6, 2));
    }
}
