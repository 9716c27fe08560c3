//! The stratified sampler: jittered samples on a `sqrt(spp) x sqrt(spp)` grid in every 2D
//! dimension (and `spp` strata in every 1D dimension).
//!
//! Sample `i` of a pixel falls in stratum `π_d(i)` of dimension `d`, where `π_d` is a
//! pseudo-random permutation of `0..spp` keyed by (seed, pixel, d): each dimension is stratified
//! on its own, and the pairing between dimensions is random (as in pbrt's stratified sampler).
//! The soft-shadow series of the lecture (1, 9, 36 spp on an area light) comes from this.

use crate::sampling::rng::Pcg32;

/// Sample `index` of the 1D pattern keyed by `key`: jittered in stratum `π(index)` of `spp`,
/// or independent once the index runs past `spp` (samples beyond the planned count).
#[inline]
pub fn sample_1d(rng: &mut Pcg32, index: u32, spp: u32, key: u64) -> f32 {
    let j = rng.next_f32();
    if index >= spp {
        return j;
    }
    let s = permute(index, spp, key);
    ((s as f32 + j) / spp as f32).min(crate::math::ONE_BELOW)
}

/// Sample `index` of the 2D pattern keyed by `key`: jittered in cell `π(index)` of the
/// `side × side` grid (`side² = spp`), or independent past the planned count.
#[inline]
pub fn sample_2d(rng: &mut Pcg32, index: u32, spp: u32, side: u32, key: u64) -> (f32, f32) {
    let jx = rng.next_f32();
    let jy = rng.next_f32();
    if index >= spp || side * side != spp {
        return (jx, jy);
    }
    let s = permute(index, spp, key);
    let (sx, sy) = (s % side, s / side);
    let inv = 1.0 / side as f32;
    (((sx as f32 + jx) * inv).min(crate::math::ONE_BELOW), ((sy as f32 + jy) * inv).min(crate::math::ONE_BELOW))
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
    let k2 = crate::sampling::rng::mix64(key) as u32;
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
        use crate::sampling::sampler::{Dim, Sampler, SamplerKind};
        let spp = 36;
        let mut s = Sampler::new(SamplerKind::Stratified, 7, spp);
        let mut hit2 = vec![0; spp as usize];
        let mut hit1 = vec![0; spp as usize];
        for i in 0..spp {
            s.start_pixel_sample(3, 4, i);
            let u = s.get_2d(Dim::BsdfDir);
            hit2[(u.x * 6.0) as usize + 6 * (u.y * 6.0) as usize] += 1;
            let v = s.get_1d(Dim::Roulette);
            hit1[(v * spp as f32) as usize] += 1;
        }
        assert!(hit2.iter().all(|&c| c == 1), "{hit2:?}");
        assert!(hit1.iter().all(|&c| c == 1), "{hit1:?}");
    }
}
