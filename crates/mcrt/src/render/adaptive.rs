//! Adaptive sampling: a uniform pilot, then each pixel's share of the remaining samples set
//! by the error its neighbours showed in the pilot.
//!
//! **The pilot** takes `P` samples in every pixel (`P` even), in two halves. The difference
//! of the two half means estimates the error of a pixel's estimate, whatever the sampler
//! (with a stratified or low-discrepancy sampler each half is itself a well spread set, so
//! the difference follows the error of such a set, not the plain sample variance). Its size
//! relative to the pixel's value, `d = Σ_c (a_c − b_c)² / (m_c² + ε)` (ε = 0.01, as the
//! relMSE that `mcrt compare` reports), is the pixel's error signal.
//!
//! **The share** of pixel `i` is the largest `√d` among its eight neighbours, never its own,
//! floored at a tenth of the image's mean and capped at [`MAX_SHARE`] times the mean, then
//! scaled so that the shares average 1. The square root is the allocation that minimises
//! `Σ σ²_i / n_i` for a fixed `Σ n_i` (`n_i ∝ σ_i`).
//!
//! **Unbiased.** A pixel's sample count after the pilot depends only on other pixels'
//! samples, whose random numbers are independent of its own, so its mean over however many
//! samples it gets is an unbiased estimate of the pixel, as with a fixed count. (Pixels that
//! decide their own count from their own samples, the common form of adaptive sampling,
//! are biased: a pixel whose pilot happened to look noisy gets more samples and dilutes the
//! outlier it saw.) What neighbours see is a good signal for a pixel: the error of a render
//! lies along edges, silhouettes and highlights, which span several pixels.
//!
//! After the pilot the render advances a *level* `t` (samples per pixel on average beyond
//! the pilot) pass by pass; pixel `i` holds `P + ⌊t · share_i + ½⌋` samples at level `t`. That
//! count depends on `t` alone, not on how the passes split it, so an adaptive image, like a
//! uniform one, does not depend on the pass sizes or the thread count.

use crate::film::PixelSums;
use crate::sampling::MAX_SPP;

/// The largest `w_i / M_i` (see the module's text).
pub const MAX_SHARE: f64 = 64.0;
/// The uniform part of every share: no pixel gets less than this of the mean rate.
pub const MIN_SHARE: f64 = 0.1;
/// The ε of the relative error signal.
const EPSILON: f64 = 0.01;
/// The largest error signal told apart from larger ones (a relative error of a million).
const MAX_SIGNAL: f64 = 1e6;
/// One in the fixed point of the summed signals.
const FIXED_ONE: f64 = (1u64 << 24) as f64;

/// Memory adaptive sampling adds to a render of a `width × height` film, in bytes: what it
/// keeps of the film after the pilot's first half until the pilot ends, and the shares.
pub fn memory_bytes(width: u32, height: u32) -> u64 {
    width as u64 * height as u64 * (std::mem::size_of::<FirstHalf>() + std::mem::size_of::<f64>()) as u64
}

/// What the allocation reads of a pixel after the pilot's first half: its weight and sums
/// (32 bytes, where the whole [`PixelSums`] takes more than three times that).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FirstHalf {
    pub weight: f64,
    pub sum: [f64; 3],
}

impl FirstHalf {
    /// What the allocation keeps of each pixel of `film`.
    pub fn of(film: &[PixelSums]) -> Vec<FirstHalf> {
        film.iter().map(|p| FirstHalf { weight: p.weight, sum: p.sum }).collect()
    }
}

/// Each pixel's share of the samples after the pilot (row-major; mean 1).
#[derive(Clone, Debug, PartialEq)]
pub struct Allocation {
    pub pilot: u32,
    pub share: Vec<f64>,
}

impl Allocation {
    /// The shares of a `width`-pixel-wide film from its pilot: `half` holds the sums of the
    /// first half of the pilot's samples, `whole` those of the whole pilot.
    pub fn from_pilot(width: usize, half: &[FirstHalf], whole: &[PixelSums], pilot: u32) -> Self {
        let height = half.len() / width.max(1);
        let signal: Vec<f64> = half
            .iter()
            .zip(whole)
            .map(|(a, w)| {
                // the second half's weight and mean, from the whole's sums less the first's
                let nb = w.weight - a.weight;
                if a.weight <= 0.0 || nb <= 0.0 {
                    return 0.0;
                }
                let m = w.mean();
                let d: f64 = (0..3)
                    .map(|c| {
                        let (ma, mb) = (a.sum[c] / a.weight, (w.sum[c] - a.sum[c]) / nb);
                        (ma - mb) * (ma - mb) / (m[c] * m[c] + EPSILON)
                    })
                    .sum();
                d.sqrt()
            })
            .collect();
        let share = shares(width, height, &signal);
        Allocation { pilot, share }
    }

    /// The samples pixel `i` holds at level `t`.
    #[inline]
    pub fn count(&self, i: usize, t: u32) -> u32 {
        let extra = (t as f64 * self.share[i] + 0.5).floor();
        self.pilot.saturating_add(extra.min(MAX_SPP as f64) as u32).min(MAX_SPP)
    }

    /// The samples the whole image takes from level `levels.start` to `levels.end`.
    pub fn samples(&self, levels: std::ops::Range<u32>) -> u64 {
        (0..self.share.len()).map(|i| (self.count(i, levels.end) - self.count(i, levels.start)) as u64).sum()
    }
}

/// The neighbours of pixel `(x, y)` in a `width × height` image, by index.
fn neighbours(width: usize, height: usize, x: usize, y: usize) -> impl Iterator<Item = usize> {
    (-1i64..=1).flat_map(move |dy| (-1i64..=1).map(move |dx| (dx, dy))).filter_map(move |(dx, dy)| {
        let (nx, ny) = (x as i64 + dx, y as i64 + dy);
        let inside = nx >= 0 && ny >= 0 && nx < width as i64 && ny < height as i64;
        (inside && (dx, dy) != (0, 0)).then(|| ny as usize * width + nx as usize)
    })
}

/// The shares of the pixels of a `width × height` image from their error signals.
///
/// The neighbourhood maxima are summed in fixed point (units of 2⁻²⁴, each capped at
/// [`MAX_SIGNAL`]), so that the sum without a pixel's signal is the same integer however
/// it is reached: removing a pixel's neighbours' terms and adding them back without it
/// leaves no rounding behind.
fn shares(width: usize, height: usize, signal: &[f64]) -> Vec<f64> {
    let n = signal.len();
    let xy = |i: usize| (i % width, i / width);
    let fixed: Vec<u64> = signal.iter().map(|&v| (v.clamp(0.0, MAX_SIGNAL) * FIXED_ONE).round() as u64).collect();
    // w_j (in fixed point), and w_j with pixel `skip`'s signal left out
    let w_without = |j: usize, skip: usize| {
        let (x, y) = xy(j);
        neighbours(width, height, x, y).filter(|&i| i != skip).map(|i| fixed[i]).max().unwrap_or(0)
    };
    let w: Vec<u64> = (0..n).map(|j| w_without(j, usize::MAX)).collect();
    let total: u128 = w.iter().map(|&v| v as u128).sum();
    (0..n)
        .map(|k| {
            let (x, y) = xy(k);
            // the sum of w without pixel k's signal: only its neighbours' w read it
            let sum = neighbours(width, height, x, y).fold(total, |s, j| s - w[j] as u128 + w_without(j, k) as u128);
            if sum == 0 {
                return 1.0;
            }
            let mean = sum as f64 / n as f64;
            MIN_SHARE + (1.0 - MIN_SHARE) * (w[k] as f64 / mean).min(MAX_SHARE)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rgb;

    fn lcg(s: &mut u64) -> f64 {
        *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*s >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Pilot sums of a `w × h` image: every pixel 8 samples (the first 4 its first half),
    /// of spread `noise(i)` around 1.
    fn pilot(w: usize, h: usize, seed: u64, noise: impl Fn(usize) -> f64) -> (Vec<PixelSums>, Vec<PixelSums>) {
        let mut s = seed;
        let (mut half, mut whole) = (vec![PixelSums::default(); w * h], vec![PixelSums::default(); w * h]);
        for i in 0..w * h {
            for k in 0..8 {
                let v = (1.0 + noise(i) * (lcg(&mut s) - 0.5)) as f32;
                whole[i].add(Rgb::splat(v));
                if k < 4 {
                    half[i].add(Rgb::splat(v));
                }
            }
        }
        (half, whole)
    }

    /// The property that keeps adaptive sampling unbiased: a pixel's share does not change,
    /// to the bit, whatever its own pilot samples were, while its neighbours' shares do.
    #[test]
    fn a_pixel_share_does_not_read_its_own_pilot() {
        let (w, h) = (9, 7);
        let (half, whole) = pilot(w, h, 3, |i| 0.1 + (i % 5) as f64 * 0.2);
        let before = Allocation::from_pilot(w, &FirstHalf::of(&half), &whole, 8);
        for k in [0, 4, w + 3, w * h - 1, 3 * w + 4] {
            let (mut half2, mut whole2) = (half.clone(), whole.clone());
            // pixel k's first half far from its second: a loud error signal
            half2[k].add(Rgb::splat(500.0));
            whole2[k].add(Rgb::splat(500.0));
            let after = Allocation::from_pilot(w, &FirstHalf::of(&half2), &whole2, 8);
            assert_eq!(after.share[k].to_bits(), before.share[k].to_bits(), "pixel {k} read its own pilot");
            let (x, y) = (k % w, k / w);
            let n = neighbours(w, h, x, y).next().unwrap();
            assert!(after.share[n] > before.share[n], "pixel {k}'s neighbour {n} did not see its signal");
        }
    }

    /// Shares follow the neighbours' error, average 1 and stay within their bounds; a
    /// uniform pilot gives every pixel share 1, and counts grow with the level.
    #[test]
    fn shares_go_where_the_neighbours_are_noisy() {
        let (w, h) = (16, 16);
        // a noisy column x = 8 in a nearly quiet image
        let (half, whole) = pilot(w, h, 5, |i| if i % 16 == 8 { 2.0 } else { 0.01 });
        let a = Allocation::from_pilot(w, &FirstHalf::of(&half), &whole, 8);
        let mean = a.share.iter().sum::<f64>() / a.share.len() as f64;
        assert!((mean - 1.0).abs() < 0.02, "mean share {mean}");
        // Columns 7 and 9 take the largest of three noisy neighbours, column 8 the largest
        // of two (above and below it), the rest only quiet ones (signal 200 times smaller):
        // the mean w is about (2 + r)/16 of the noisy columns' (r ≈ 0.85, the ratio of the
        // expected largest of two such signals to that of three), so their shares are about
        // 0.1 + 0.9 · 16/2.85 ≈ 5.2 beside it and 0.85 of that on it, the others 0.1 plus a
        // few hundredths. This seed gives 4.98, 4.45 and 4.98, and 0.12 to 0.14 elsewhere.
        let column = |x: usize| (0..h).map(|y| a.share[y * w + x]).sum::<f64>() / h as f64;
        assert!(column(7) > 4.0 && column(8) > 3.0 && column(9) > 4.0, "beside the noisy column: {:?}", a.share);
        assert!(column(2) < 0.2 && column(13) < 0.2, "far from it: {:?}", a.share);
        assert!(a.share.iter().all(|&s| (MIN_SHARE..=MIN_SHARE + (1.0 - MIN_SHARE) * MAX_SHARE).contains(&s)));
        let (half, whole) = pilot(w, h, 5, |_| 0.0);
        let flat = Allocation::from_pilot(w, &FirstHalf::of(&half), &whole, 8);
        assert!(flat.share.iter().all(|&s| s == 1.0), "{:?}", flat.share);
        assert_eq!((flat.count(0, 0), flat.count(0, 10)), (8, 18));
        assert_eq!(Allocation { pilot: 4, share: vec![0.25] }.count(0, 6), 4 + 2);
        assert!((0..50).all(|t| a.count(7 * 16 + 7, t) <= a.count(7 * 16 + 7, t + 1)));
    }
}
