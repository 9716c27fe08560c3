//! The film: per-pixel sums of samples, of their squares, and sample counts, in `f64`.
//!
//! With the box filter a pixel's value is the plain mean of the samples taken in it,
//! `I = (1/n) Σ L_k`; the variance of that mean is estimated from the same sums as
//! `Var[I] ≈ (Σ L_k² / n - I²) / (n - 1)`. Sums rather than means are stored so that
//! independent renders merge exactly, and so that a render can stop after any pass.

use crate::math::Rgb;

/// The accumulated samples of one pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSums {
    pub sum: [f64; 3],
    pub sum_sq: [f64; 3],
    pub count: u64,
}

impl PixelSums {
    #[inline]
    pub fn add(&mut self, l: Rgb) {
        for c in 0..3 {
            let v = l[c] as f64;
            self.sum[c] += v;
            self.sum_sq[c] += v * v;
        }
        self.count += 1;
    }

    /// The pixel's mean (black for no samples).
    #[inline]
    pub fn mean(&self) -> [f64; 3] {
        if self.count == 0 {
            return [0.0; 3];
        }
        let n = self.count as f64;
        [self.sum[0] / n, self.sum[1] / n, self.sum[2] / n]
    }

    /// The estimated variance of the pixel mean, per channel (0 below two samples).
    pub fn variance_of_mean(&self) -> [f64; 3] {
        if self.count < 2 {
            return [0.0; 3];
        }
        let n = self.count as f64;
        let m = self.mean();
        let mut v = [0.0; 3];
        for c in 0..3 {
            v[c] = ((self.sum_sq[c] / n - m[c] * m[c]) * n / (n - 1.0)).max(0.0) / n;
        }
        v
    }

    pub fn merge(&mut self, o: &PixelSums) {
        for c in 0..3 {
            self.sum[c] += o.sum[c];
            self.sum_sq[c] += o.sum_sq[c];
        }
        self.count += o.count;
    }
}

/// A `width × height` film, row-major, pixel (0,0) top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<PixelSums>,
}

impl Film {
    pub fn new(width: u32, height: u32) -> Self {
        Film { width, height, pixels: vec![PixelSums::default(); width as usize * height as usize] }
    }

    /// The image of pixel means as interleaved linear RGB `f32`.
    pub fn mean_rgb(&self) -> Vec<f32> {
        self.pixels.iter().flat_map(|p| p.mean().map(to_f32)).collect()
    }

    /// Per-channel variance of each pixel mean, interleaved. (A variance beyond the range of
    /// `f32`, which samples near `f32::MAX` give, is stored as `f32::MAX`, not as infinity.)
    pub fn variance_rgb(&self) -> Vec<f32> {
        self.pixels.iter().flat_map(|p| p.variance_of_mean().map(to_f32)).collect()
    }

    /// Samples per pixel, as `f32`.
    pub fn count_f32(&self) -> Vec<f32> {
        self.pixels.iter().map(|p| p.count as f32).collect()
    }

    /// Mean of each channel over the whole image.
    pub fn channel_means(&self) -> [f64; 3] {
        let mut acc = [0.0; 3];
        for p in &self.pixels {
            let m = p.mean();
            for c in 0..3 {
                acc[c] += m[c];
            }
        }
        acc.map(|v| v / self.pixels.len().max(1) as f64)
    }
}

/// A film value as `f32`, saturated at `f32::MAX` (a plain cast overflows to infinity, and
/// no image holds infinities).
#[inline]
pub(crate) fn to_f32(v: f64) -> f32 {
    v.min(f32::MAX as f64) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_samples_give_finite_images() {
        // samples 0 and 1e30 (finite in f32): the variance of the mean, 2.5e59, is far
        // beyond f32, and a plain cast would store infinity
        let mut film = Film::new(1, 1);
        film.pixels[0].add(Rgb::splat(0.0));
        film.pixels[0].add(Rgb::splat(1e30));
        assert!(film.pixels[0].variance_of_mean()[0] > f32::MAX as f64);
        assert!(film.variance_rgb().iter().all(|v| *v == f32::MAX));
        assert!(film.mean_rgb().iter().all(|v| (*v - 5e29).abs() <= 5e29 * 1e-6));
    }

    #[test]
    fn mean_and_variance_of_known_samples() {
        let mut p = PixelSums::default();
        for v in [1.0f32, 2.0, 3.0, 6.0] {
            p.add(Rgb::splat(v));
        }
        assert_eq!(p.mean(), [3.0; 3]);
        // sample variance (1/(n-1)) Σ (x - 3)² = (4 + 1 + 0 + 9)/3 = 14/3; of the mean: /4
        for v in p.variance_of_mean() {
            assert!((v - 14.0 / 12.0).abs() < 1e-12);
        }
    }
}
