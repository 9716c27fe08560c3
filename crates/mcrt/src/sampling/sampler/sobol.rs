//! The Sobol sampler: the first two dimensions of Sobol's sequence, Owen-scrambled by hashing,
//! padded from one pattern to the next.
//!
//! Each pattern (a slot of [`super::dims`] and its draw) is the 2D Sobol (0,2)-sequence with
//! three scrambles keyed by `(seed, pixel, slot, draw)`:
//! - the sample index is shuffled by a nested uniform scramble of its bits, most significant
//!   first. Indices below `2^k` then map onto one aligned block of `2^k` Sobol points, which
//!   is again a (0,k,2)-net, and patterns of different slots are paired at random;
//! - each coordinate is Owen-scrambled (every bit flipped by a hash of the bits above it),
//!   which keeps the net and randomises the points inside their strata.
//!
//! So any prefix of `2^k` samples of a pixel is, in every pattern, stratified in every
//! elementary interval of area `2^-k` (`1 × 2^-k`, `2^-1 × 2^-(k-1)`, …), any sample count
//! works, and a render that goes on keeps the sequence's properties. The scrambles follow
//! Burley, "Practical Hash-based Owen Scrambling" (JCGT 2020): the nested scramble of a word is
//! a hash in which bit j depends only on the bits below it, applied to the reversed word.

/// The generator matrix of Sobol's second dimension (primitive polynomial x + 1, m₁ = 1:
/// m_k = 2 m_{k−1} ⊕ m_{k−1}), column k = the direction number of index bit k, most
/// significant bit first.
const fn second_dimension() -> [u32; 32] {
    let mut v = [0u32; 32];
    let mut m: u64 = 1;
    let mut k = 1;
    while k <= 32 {
        if k > 1 {
            m ^= m << 1;
        }
        v[k - 1] = (m << (32 - k)) as u32;
        k += 1;
    }
    v
}

/// The second dimension's columns combined per index byte, each entry bit-reversed:
/// `REVERSED[b][x]` is the reversed xor of the columns of the bits set in `x` at byte `b` of
/// the index. The scrambles work on reversed words, so the table saves a reversal per sample.
const REVERSED: [[u32; 256]; 4] = {
    let v = second_dimension();
    let mut t = [[0u32; 256]; 4];
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            let mut acc = 0u32;
            let mut bit = 0;
            while bit < 8 {
                if x & (1 << bit) != 0 {
                    acc ^= v[8 * b + bit];
                }
                bit += 1;
            }
            t[b][x] = acc.reverse_bits();
            x += 1;
        }
        b += 1;
    }
    t
};

/// Sobol's first dimension at index `i` as a 32-bit fraction (the van der Corput sequence).
#[cfg(test)]
fn sobol_0(i: u32) -> u32 {
    i.reverse_bits()
}

/// Sobol's second dimension at index `i`, bit-reversed.
#[inline(always)]
fn sobol_1_reversed(i: u32) -> u32 {
    REVERSED[0][(i & 0xff) as usize]
        ^ REVERSED[1][((i >> 8) & 0xff) as usize]
        ^ REVERSED[2][((i >> 16) & 0xff) as usize]
        ^ REVERSED[3][(i >> 24) as usize]
}

/// Sobol's second dimension at index `i` as a 32-bit fraction.
#[cfg(test)]
fn sobol_1(i: u32) -> u32 {
    sobol_1_reversed(i).reverse_bits()
}

/// A keyed bijection of 32-bit words in which bit j of the result is bit j of `v` flipped by
/// a function of the key and of the bits of `v` below j: additions of the key, multiplications
/// by odd numbers and `v ^= v · even` all have that form. On a reversed word it is a nested
/// uniform (Owen) scramble.
#[inline(always)]
pub fn lower_bits_hash(mut v: u32, key: u32) -> u32 {
    v = v.wrapping_add(key);
    v ^= v.wrapping_mul(0x2f6b_a4d6);
    v = v.wrapping_mul((key >> 15) | 1);
    v ^= v.wrapping_mul(0x9c1e_57b2);
    v = v.wrapping_add(key.rotate_left(13));
    v ^= v.wrapping_mul(0x46a5_3d0c);
    v
}

/// The nested uniform (Owen) scramble of `x`'s bits keyed by `key`: bit j, counted from the
/// most significant, is flipped by a hash of the key and of the bits above it. (The samplers
/// fuse the reversals into their reversed-domain arithmetic; this is the plain form.)
#[cfg(test)]
fn owen_scramble(x: u32, key: u32) -> u32 {
    lower_bits_hash(x.reverse_bits(), key).reverse_bits()
}

/// A 32-bit fraction as a float in `[0, 1)`.
#[inline(always)]
pub fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Two reversed words `(x, y)` reversed back, as fractions in `[0, 1)`: one 64-bit reversal
/// does both (the halves trade places).
#[inline(always)]
pub fn unreverse_pair(x: u32, y: u32) -> (f32, f32) {
    let r = (((x as u64) << 32) | y as u64).reverse_bits();
    (to_unit(r as u32), to_unit((r >> 32) as u32))
}

/// The three keys of a pattern (index shuffle, first and second coordinate) from its 64-bit
/// key.
#[inline(always)]
pub fn keys(key: u64) -> (u32, u32, u32) {
    let (lo, hi) = (key as u32, (key >> 32) as u32);
    (lo, hi, lo.wrapping_mul(0x8f1b_bcdd) ^ hi.rotate_left(11))
}

/// The shuffled index of a sample, bit-reversed, from the reversed sample index
/// `rindex`: the nested scramble of the index bits, most significant first.
#[inline(always)]
fn shuffled_reversed(rindex: u32, ks: u32) -> u32 {
    lower_bits_hash(rindex, ks)
}

/// Sample `index` of the 1D pattern keyed by `key`, given `rindex = index.reverse_bits()`.
#[inline(always)]
pub fn sample_1d(rindex: u32, key: u64) -> f32 {
    let (ks, kx, _) = keys(key);
    // the van der Corput point of the shuffled index i' is reverse(i'): reversed, it is i'
    let i = shuffled_reversed(rindex, ks).reverse_bits();
    to_unit(lower_bits_hash(i, kx).reverse_bits())
}

/// Sample `index` of the 2D pattern keyed by `key`, given `rindex = index.reverse_bits()`.
#[inline(always)]
pub fn sample_2d(rindex: u32, key: u64) -> (f32, f32) {
    let (ks, kx, ky) = keys(key);
    let i = shuffled_reversed(rindex, ks).reverse_bits();
    unreverse_pair(lower_bits_hash(i, kx), lower_bits_hash(sobol_1_reversed(i), ky))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Each of the `2^m` elementary intervals of every shape `2^-k × 2^-(m-k)` holds exactly one
    /// of the points.
    pub(crate) fn is_02_net(points: &[(u32, u32)]) -> bool {
        let m = points.len().trailing_zeros();
        assert!(points.len().is_power_of_two());
        (0..=m).all(|k| {
            let mut seen = vec![false; points.len()];
            points.iter().all(|&(x, y)| {
                let (cx, cy) = ((x as u64) >> (32 - k), (y as u64) >> (32 - (m - k)));
                !std::mem::replace(&mut seen[(cx << (m - k) | cy) as usize], true)
            })
        })
    }

    #[test]
    fn second_dimension_starts_as_sobol_does() {
        // the first points of Sobol's second dimension in index order (not Gray-code order)
        let want = [0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875];
        for (i, w) in want.iter().enumerate() {
            assert_eq!(sobol_1(i as u32) as f64 / 2f64.powi(32), *w, "point {i}");
        }
    }

    #[test]
    fn every_aligned_block_is_a_02_net_before_and_after_scrambling() {
        for m in 0..=10u32 {
            for block in [0u32, 1, 5, 77] {
                let base = block << m;
                let plain: Vec<_> = (0..1u32 << m).map(|i| (sobol_0(base + i), sobol_1(base + i))).collect();
                assert!(is_02_net(&plain), "block {block} of 2^{m}");
                for key in [1u32, 0xdead_beef, 0x1234_5678] {
                    let s: Vec<_> = plain.iter().map(|&(x, y)| (owen_scramble(x, key), owen_scramble(y, key ^ 0x55))).collect();
                    assert!(is_02_net(&s), "scrambled block {block} of 2^{m}, key {key:x}");
                }
            }
        }
    }

    #[test]
    fn every_prefix_of_a_pattern_is_a_02_net() {
        for key in [0u64, 42, 0xfeed_f00d_1234_5678] {
            for m in 0..=12u32 {
                let pts: Vec<_> = (0..1u32 << m)
                    .map(|i| {
                        let (x, y) = sample_2d(i.reverse_bits(), key);
                        (((x * 16_777_216.0) as u32) << 8, ((y * 16_777_216.0) as u32) << 8)
                    })
                    .collect();
                assert!(is_02_net(&pts), "key {key:x}, 2^{m}");
            }
        }
    }

    #[test]
    fn the_scramble_is_a_bijection_flipping_the_top_bit_by_key() {
        let key = 0x9e37_79b9;
        let mut seen = std::collections::HashSet::new();
        for x in 0..1u32 << 16 {
            assert!(seen.insert(owen_scramble(x << 16, key) >> 16));
        }
        // over many keys the top bit of a scrambled 0 is 1 half of the time: binomial, n = 4096,
        // sd = 32; |count − 2048| < 160 is 5 sd
        let ones = (0..4096u32).filter(|&k| owen_scramble(0, crate::sampling::rng::mix64(k as u64) as u32) >> 31 == 1).count();
        assert!((ones as i64 - 2048).abs() < 160, "{ones}");
    }

    #[test]
    fn patterns_of_different_keys_are_uncorrelated() {
        // the correlation of the first coordinates of two slots over 4096 samples: under
        // independence its sd is 1/sqrt(4096) = 1/64; |r| < 5/64 is 5 sd
        let n = 4096;
        let a: Vec<f64> = (0..n).map(|i: u32| sample_2d(i.reverse_bits(), 11).0 as f64 - 0.5).collect();
        let b: Vec<f64> = (0..n).map(|i: u32| sample_2d(i.reverse_bits(), 12).0 as f64 - 0.5).collect();
        let r = a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>()
            / (a.iter().map(|x| x * x).sum::<f64>() * b.iter().map(|y| y * y).sum::<f64>()).sqrt();
        assert!(r.abs() < 5.0 / 64.0, "r = {r}");
    }
}
