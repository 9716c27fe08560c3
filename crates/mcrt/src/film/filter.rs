//! Reconstruction filters, as Mitsuba's `rfilter` plugins: separable, `f(dx) · f(dy)` for a
//! sample at offset `(dx, dy)` from a pixel's centre, and zero beyond the radius.
//!
//! - `box`: 1 within half a pixel (radius 0.5): each sample counts in its own pixel only;
//! - `tent`: `1 − |x|/r` (radius `r`, 1 by default);
//! - `gaussian`: `exp(−x²/(2σ²)) − exp(−r²/(2σ²))`, clamped at 0, with `r = 4σ`
//!   (σ = `stddev`, 0.5 by default), so that it falls to zero at its radius.
//!
//! A filtered pixel is the weighted mean `Σ w L / Σ w` of the samples within the radius of
//! its centre (Mitsuba's film divides by its weight channel the same way; the weights need
//! not integrate to 1).

/// A reconstruction filter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Filter {
    /// Each sample in its own pixel, weight 1 (the plain mean).
    #[default]
    Box,
    Tent {
        radius: f32,
    },
    /// Made by [`Filter::gaussian`], which computes `alpha = −1/(2σ²)` and the value
    /// `bias = exp(alpha r²)` subtracted so that it reaches zero at its radius.
    Gaussian {
        stddev: f32,
        alpha: f32,
        bias: f32,
    },
}

/// Why adaptive sampling refuses every filter but the box: its counts and its proof of
/// unbiasedness take each pixel's samples to stay in that pixel (said by the render loop and by
/// the scene's checks alike).
pub const ADAPTIVE_NEEDS_BOX: &str = "works with the box filter only (each pixel's samples stay in it)";

impl Filter {
    /// The gaussian of standard deviation `stddev` pixels (radius `4 stddev`).
    pub fn gaussian(stddev: f32) -> Filter {
        let alpha = -1.0 / (2.0 * stddev * stddev);
        let r = 4.0 * stddev;
        Filter::Gaussian { stddev, alpha, bias: (alpha * r * r).exp() }
    }

    /// The filter names read from scene files.
    pub const NAMES: &'static [&'static str] = &["box", "tent", "gaussian"];

    /// How far from a pixel's centre a sample still counts, in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            Filter::Box => 0.5,
            Filter::Tent { radius } => radius,
            Filter::Gaussian { stddev, .. } => 4.0 * stddev,
        }
    }

    /// The one-dimensional filter at offset `x` (pixels) from a pixel's centre.
    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        match *self {
            Filter::Box => {
                if x.abs() <= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
            Filter::Tent { radius } => (1.0 - x.abs() / radius).max(0.0),
            Filter::Gaussian { alpha, bias, .. } => ((alpha * x * x).exp() - bias).max(0.0),
        }
    }

    /// Whether it is the box filter, whose samples stay in their own pixels.
    #[inline(always)]
    pub fn is_box(&self) -> bool {
        matches!(self, Filter::Box)
    }

    /// The rows (or columns) beyond a pixel's own that its samples may reach.
    pub fn margin(&self) -> u32 {
        (self.radius() + 0.5).ceil() as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ f over its support, by the midpoint rule on 200 000 intervals (exact to ~1e-9 for
    /// these smooth or piecewise-linear functions).
    fn integral(f: &Filter) -> f64 {
        let r = f.radius() as f64;
        let n = 200_000;
        let h = 2.0 * r / n as f64;
        (0..n).map(|i| f.eval((-r + (i as f64 + 0.5) * h) as f32) as f64 * h).sum()
    }

    #[test]
    fn each_filter_integrates_to_its_known_value() {
        // box: width 1; tent of radius r: r (a triangle of height 1, base 2r)
        assert!((integral(&Filter::Box) - 1.0).abs() < 1e-4);
        assert!((integral(&Filter::Tent { radius: 1.0 }) - 1.0).abs() < 1e-6);
        assert!((integral(&Filter::Tent { radius: 2.5 }) - 2.5).abs() < 1e-5);
        // gaussian: σ√(2π) erf(r/(σ√2)) − 2r e^{−r²/(2σ²)}; with r = 4σ, erf(2√2) = 0.9999366575
        // and e^{−8} = 3.3546e-4
        for s in [0.5f64, 1.0] {
            let want = s * (2.0 * std::f64::consts::PI).sqrt() * 0.999_936_657_5 - 2.0 * 4.0 * s * (-8.0f64).exp();
            let got = integral(&Filter::gaussian(s as f32));
            assert!((got - want).abs() < 1e-5 * want, "σ = {s}: {got} vs {want}");
        }
    }

    #[test]
    fn filters_match_mitsuba_at_sample_points() {
        // Mitsuba 3.9: tent at 0, 0.25, 0.5, 1: 1, 0.75, 0.5, 0; box at 0.25, 0.5, 1: 1, 1, 0
        let t = Filter::Tent { radius: 1.0 };
        assert_eq!([0.0, 0.25, 0.5, 1.0, 1.5].map(|x| t.eval(x)), [1.0, 0.75, 0.5, 0.0, 0.0]);
        assert_eq!([0.25, 0.5, 1.0].map(|x| Filter::Box.eval(x)), [1.0, 1.0, 0.0]);
        // gaussian σ = 0.5: exp(−2x²) − exp(−8) at 0.5 = 0.606195 (Mitsuba's tabulated
        // value: 0.606423), zero at the radius 2
        let g = Filter::gaussian(0.5);
        assert!((g.eval(0.5) - ((-0.5f32).exp() - (-8.0f32).exp())).abs() < 1e-6);
        assert_eq!(g.eval(2.0), 0.0);
        assert_eq!(g.radius(), 2.0);
        assert_eq!((Filter::Box.margin(), t.margin(), g.margin()), (1, 2, 3));
    }
}
