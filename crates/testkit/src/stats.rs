//! Running mean and variance (Welford), and the z-test of an estimator's mean.
//!
//! The z-test compares a Monte Carlo mean with an analytic value in units of its standard
//! error, estimated from the same samples: `z = (mean - expected) / se`, `se = s / sqrt(n)`.
//! For `n` in the thousands and more the mean is normal to a good approximation (central limit
//! theorem, for estimators of finite variance), so `|z| > 5` has probability about `6e-7` for a
//! correct estimator.

use std::fmt;

/// Mean and variance of a stream of values, by Welford's update (stable in `f64`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeanVar {
    n: u64,
    mean: f64,
    /// Sum of squared deviations from the running mean.
    m2: f64,
}

impl MeanVar {
    pub fn new() -> Self {
        Self::default()
    }

    #[inline]
    pub fn add(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    /// Combines two accumulators (Chan et al.'s pairwise update).
    pub fn merge(&mut self, o: &MeanVar) {
        if o.n == 0 {
            return;
        }
        if self.n == 0 {
            *self = *o;
            return;
        }
        let n = self.n + o.n;
        let d = o.mean - self.mean;
        self.mean += d * o.n as f64 / n as f64;
        self.m2 += o.m2 + d * d * self.n as f64 * o.n as f64 / n as f64;
        self.n = n;
    }

    pub fn count(&self) -> u64 {
        self.n
    }

    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// The unbiased sample variance (0 below two values).
    pub fn variance(&self) -> f64 {
        if self.n < 2 {
            0.0
        } else {
            self.m2 / (self.n - 1) as f64
        }
    }

    /// The standard error of the mean, `sqrt(variance / n)`.
    pub fn std_error(&self) -> f64 {
        if self.n == 0 {
            f64::INFINITY
        } else {
            (self.variance() / self.n as f64).sqrt()
        }
    }

    /// The z-test of this mean against `expected`.
    pub fn z_test(&self, expected: f64) -> ZTest {
        ZTest { mean: self.mean, se: self.std_error(), expected, n: self.n }
    }
}

impl Extend<f64> for MeanVar {
    fn extend<I: IntoIterator<Item = f64>>(&mut self, iter: I) {
        for x in iter {
            self.add(x);
        }
    }
}

impl FromIterator<f64> for MeanVar {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        let mut m = MeanVar::new();
        m.extend(iter);
        m
    }
}

/// A mean, its standard error and the value it estimates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZTest {
    pub mean: f64,
    pub se: f64,
    pub expected: f64,
    /// Number of samples (0 when unknown).
    pub n: u64,
}

impl ZTest {
    /// Mean and standard error of `samples`.
    pub fn from_samples(samples: &[f64], expected: f64) -> Self {
        samples.iter().copied().collect::<MeanVar>().z_test(expected)
    }

    /// `(mean - expected) / se`; with `se = 0` it is 0 for an exact match, else infinite.
    pub fn z(&self) -> f64 {
        z_score(self.mean, self.se, self.expected)
    }

    #[track_caller]
    pub fn assert(&self, z_max: f64) {
        assert!(self.z().abs() < z_max, "z-test failed: {self}, |z| >= {z_max}");
    }
}

impl fmt::Display for ZTest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rel = if self.expected != 0.0 { (self.mean - self.expected) / self.expected } else { f64::NAN };
        write!(
            f,
            "mean = {:.8e}, expected = {:.8e} (relative error {:.3e}), standard error = {:.3e}, z = {:.3}",
            self.mean,
            self.expected,
            rel,
            self.se,
            self.z()
        )?;
        if self.n > 0 {
            write!(f, ", n = {}", self.n)?;
        }
        Ok(())
    }
}

/// `(mean - expected) / se`; with `se = 0` it is 0 for an exact match, else infinite (NaN
/// inputs give NaN, which fails every test).
pub fn z_score(mean: f64, se: f64, expected: f64) -> f64 {
    let d = mean - expected;
    if se > 0.0 {
        d / se
    } else if d == 0.0 {
        0.0
    } else if d.is_nan() || se.is_nan() {
        f64::NAN
    } else {
        f64::INFINITY
    }
}

/// Panics unless `|mean - expected| < z_max · se`.
#[track_caller]
pub fn assert_z(mean: f64, se: f64, expected: f64, z_max: f64) {
    ZTest { mean, se, expected, n: 0 }.assert(z_max);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    #[test]
    fn welford_matches_two_pass() {
        let xs: Vec<f64> = (0..1000).map(|i| 1e6 + ((i * 7919) % 101) as f64 * 0.01).collect();
        let m: MeanVar = xs.iter().copied().collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (xs.len() - 1) as f64;
        assert_eq!(m.count(), 1000);
        assert!((m.mean() - mean).abs() < 1e-9);
        assert!((m.variance() - var).abs() < 1e-9 * var, "{} vs {var}", m.variance());
        assert!((m.std_error() - (var / 1000.0).sqrt()).abs() < 1e-9);
        // merging halves gives the whole
        let mut a: MeanVar = xs[..300].iter().copied().collect();
        let b: MeanVar = xs[300..].iter().copied().collect();
        a.merge(&b);
        assert_eq!(a.count(), 1000);
        assert!((a.mean() - mean).abs() < 1e-9 && (a.variance() - var).abs() < 1e-9 * var);
        let mut e = MeanVar::new();
        e.merge(&b);
        assert_eq!(e, b);
    }

    #[test]
    fn known_variance() {
        let m: MeanVar = [1.0, 2.0, 3.0, 6.0].into_iter().collect();
        assert_eq!(m.mean(), 3.0);
        assert!((m.variance() - 14.0 / 3.0).abs() < 1e-15);
        assert_eq!(MeanVar::new().variance(), 0.0);
    }

    #[test]
    fn z_test_of_uniform_mean() {
        // the mean of 10^5 uniforms is within 5 standard errors of 1/2 (fixed seed; P(|z| > 5)
        // is 6e-7 for any seed), and far from 0.51, which is 11 standard errors away
        let mut r = SplitMix64::new(21);
        let xs: Vec<f64> = (0..100_000).map(|_| r.next_f64()).collect();
        let t = ZTest::from_samples(&xs, 0.5);
        assert!((t.se - (1.0f64 / 12.0 / 1e5).sqrt()).abs() < 0.01 * t.se);
        t.assert(5.0);
        assert!(ZTest::from_samples(&xs, 0.51).z().abs() > 8.0);
    }

    #[test]
    #[should_panic(expected = "z-test failed")]
    fn assert_z_fails_far_from_the_mean() {
        assert_z(1.0, 0.01, 1.1, 5.0);
    }

    #[test]
    fn zero_standard_error() {
        assert_eq!(z_score(2.0, 0.0, 2.0), 0.0);
        assert!(z_score(2.0, 0.0, 2.0 + 1e-12).is_infinite());
        assert!(z_score(f64::NAN, 1.0, 0.0).is_nan());
        assert_z(0.5, 0.0, 0.5, 4.0);
    }

    #[test]
    #[should_panic(expected = "z-test failed")]
    fn nan_fails() {
        assert_z(f64::NAN, 1.0, 0.0, 5.0);
    }
}

/// The two-sided z threshold of a family of `n` tests at family-wise level `alpha`: the
/// Šidák-corrected level per test `a`, and `z` with `P(|Z| > z) = a` for a standard normal,
/// found by bisection on `P(|Z| > z) = Q(1/2, z²/2)` (regularized upper incomplete gamma).
pub fn z_sidak(alpha: f64, n: usize) -> f64 {
    let a = crate::sidak_alpha(alpha, n);
    let (mut lo, mut hi) = (0.0f64, 40.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if crate::gamma_q(0.5, 0.5 * mid * mid) > a {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod z_sidak_tests {
    #[test]
    fn known_normal_quantiles() {
        // two-sided 5% and 0.1% points of the standard normal
        assert!((super::z_sidak(0.05, 1) - 1.959964).abs() < 1e-5);
        assert!((super::z_sidak(1e-3, 1) - 3.290527).abs() < 1e-5);
        // more tests in the family push the threshold out
        assert!(super::z_sidak(1e-3, 100) > super::z_sidak(1e-3, 1));
    }
}
