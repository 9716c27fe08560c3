//! The film: per-pixel sums of (weighted) samples, of their squares, and sample counts, in
//! `f64`, and the reconstruction filters ([`Filter`]) that weight them.
//!
//! With the box filter a pixel's value is the plain mean of the samples taken in it,
//! `I = (1/n) Σ L_k`; the variance of that mean is estimated from the same sums as
//! `Var[I] ≈ (Σ L_k² / n - I²) / (n - 1)`. Sums rather than means are stored so that
//! independent renders merge exactly, and so that a render can stop after any pass.
//!
//! With a wider filter a pixel is the weighted mean `I = Σ w_k L_k / W` (`W = Σ w_k`) of
//! the samples whose filter reaches it, wherever they were taken. Its variance is
//! estimated as that of a ratio of sums (the delta method over the samples' pairs
//! `(w_k, w_k L_k)`): `Var[I] ≈ Σ w_k² (L_k − I)² / W² · n/(n − 1)` with the effective
//! number of samples `n = W² / Σ w_k²`, which needs `Σ w² L²`, `Σ w² L` and `Σ w²` besides
//! `Σ w L` and `W`. With unit weights it is the box filter's formula. Neighbouring pixels
//! share samples, so their errors are correlated; the variance is still that of each
//! pixel's own estimate.

pub mod filter;

pub use filter::Filter;

use crate::math::Rgb;

/// The accumulated samples of one pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSums {
    /// `Σ w L` (the box filter: `Σ L`).
    pub sum: [f64; 3],
    /// `Σ w² L²`.
    pub sum_sq: [f64; 3],
    /// Samples taken in this pixel (whatever pixels their filter reached).
    pub count: u64,
    /// `W = Σ w`.
    pub weight: f64,
    /// `Σ w²`.
    pub weight_sq: f64,
    /// `Σ w² L`.
    pub sum_w2: [f64; 3],
    /// `Σ w a`, `a` being 1 where the camera ray hit a surface (for the alpha channel; kept
    /// only when the film asks for one).
    pub alpha: f64,
}

impl PixelSums {
    /// A sample of the box filter (weight 1), taken in this pixel.
    #[inline]
    pub fn add(&mut self, l: Rgb) {
        for c in 0..3 {
            let v = l[c] as f64;
            self.sum[c] += v;
            self.sum_sq[c] += v * v;
            self.sum_w2[c] += v;
        }
        self.count += 1;
        self.weight += 1.0;
        self.weight_sq += 1.0;
    }

    /// A sample of weight `w` (not counted in [`PixelSums::count`]), whose camera ray hit a
    /// surface if `hit` is 1.
    #[inline]
    pub fn add_weighted(&mut self, l: [f64; 3], w: f64, hit: f64) {
        let w2 = w * w;
        for (c, &v) in l.iter().enumerate() {
            self.sum[c] += w * v;
            self.sum_sq[c] += w2 * v * v;
            self.sum_w2[c] += w2 * v;
        }
        self.weight += w;
        self.weight_sq += w2;
        self.alpha += w * hit;
    }

    /// The pixel's mean (black without weight).
    #[inline]
    pub fn mean(&self) -> [f64; 3] {
        if self.weight <= 0.0 {
            return [0.0; 3];
        }
        let n = self.weight;
        [self.sum[0] / n, self.sum[1] / n, self.sum[2] / n]
    }

    /// The fraction of the weight whose camera rays hit a surface.
    pub fn alpha(&self) -> f64 {
        if self.weight <= 0.0 {
            return 0.0;
        }
        self.alpha / self.weight
    }

    /// The estimated variance of the pixel mean, per channel (0 below two samples' worth).
    pub fn variance_of_mean(&self) -> [f64; 3] {
        let m = self.mean();
        let mut v = [0.0; 3];
        if self.weight_sq == self.weight {
            // unit weights (the box filter): the plain sample variance of the mean
            let n = self.weight;
            if n < 2.0 {
                return [0.0; 3];
            }
            for c in 0..3 {
                v[c] = ((self.sum_sq[c] / n - m[c] * m[c]) * n / (n - 1.0)).max(0.0) / n;
            }
            return v;
        }
        let w = self.weight;
        let n = w * w / self.weight_sq;
        if n.is_nan() || n <= 1.0 {
            return [0.0; 3];
        }
        for c in 0..3 {
            // Σ w² (L − m)² = Σ w² L² − 2 m Σ w² L + m² Σ w²
            let dev = self.sum_sq[c] - 2.0 * m[c] * self.sum_w2[c] + m[c] * m[c] * self.weight_sq;
            v[c] = (dev / (w * w) * n / (n - 1.0)).max(0.0);
        }
        v
    }

    pub fn merge(&mut self, o: &PixelSums) {
        for c in 0..3 {
            self.sum[c] += o.sum[c];
            self.sum_sq[c] += o.sum_sq[c];
            self.sum_w2[c] += o.sum_w2[c];
        }
        self.count += o.count;
        self.weight += o.weight;
        self.weight_sq += o.weight_sq;
        self.alpha += o.alpha;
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

    /// The alpha of each pixel ([`PixelSums::alpha`]).
    pub fn alpha_f32(&self) -> Vec<f32> {
        self.pixels.iter().map(|p| to_f32(p.alpha())).collect()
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

    #[test]
    fn weighted_sums_reduce_to_the_plain_mean_for_equal_weights() {
        // the same four samples, each of weight 0.5: mean 3; the effective number of
        // samples is W²/Σw² = 4, and Σ w²(L − m)²/W² · n/(n − 1) = 0.25·14/4 · 4/3 = 14/12
        let mut p = PixelSums::default();
        for v in [1.0f64, 2.0, 3.0, 6.0] {
            p.add_weighted([v; 3], 0.5, 1.0);
        }
        assert_eq!(p.mean(), [3.0; 3]);
        assert_eq!(p.alpha(), 1.0);
        for v in p.variance_of_mean() {
            assert!((v - 14.0 / 12.0).abs() < 1e-12, "{v}");
        }
        // a sample of weight 0 changes nothing
        let before = p.variance_of_mean();
        p.add_weighted([100.0; 3], 0.0, 0.0);
        assert_eq!((p.mean(), p.variance_of_mean(), p.alpha()), ([3.0; 3], before, 1.0));
    }
}
