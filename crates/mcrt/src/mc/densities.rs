//! Densities on `[0, 1]`, each normalised exactly and sampled by its exact inverse CDF.
//!
//! | shape | `p(x)` | `P(x) = ∫₀ˣ p` | `P⁻¹(u)` |
//! |---|---|---|---|
//! | uniform | `1` | `x` | `u` |
//! | power(k) | `(k+1) xᵏ` | `xᵏ⁺¹` | `u^(1/(k+1))` |
//! | linear(t) | `(1−t) + 2t x` | `(1−t) x + t x²` | `2u / ((1−t) + √((1−t)² + 4tu))` |
//! | step(b, m) | `m/b` on `[0,b)`, `(1−m)/(1−b)` on `[b,1]` | piecewise linear | piecewise linear |
//! | laplace(c, s) | `e^(−|x−c|/s) / Z`, `Z = s (2 − e^(−c/s) − e^(−(1−c)/s))` | exponentials | logarithms |
//! | cauchy(c, w) | `1 / (w Z (1 + ((x−c)/w)²))`, `Z = atan((1−c)/w) + atan(c/w)` | `(atan((x−c)/w) + atan(c/w)) / Z` | `c + w tan(u Z − atan(c/w))` |
//!
//! The constants (`Z` and the like) are computed once, when the density is made, so `pdf` and
//! `sample` cost a few flops and at most one transcendental function.

use crate::{Error, Result};

/// A probability density on `[0, 1]` with its CDF and inverse CDF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Density {
    shape: Shape,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    Uniform,
    Power {
        k: f64,
    },
    Linear {
        t: f64,
    },
    Step {
        b: f64,
        m: f64,
    },
    /// `a = e^(−c/s)`, `e = e^(−(1−c)/s)`, `z = 2 − a − e` (the normalisation over `s`).
    Laplace {
        c: f64,
        s: f64,
        a: f64,
        e: f64,
        z: f64,
    },
    /// `a0 = atan(−c/w)`, `z = atan((1−c)/w) − a0`.
    Cauchy {
        c: f64,
        w: f64,
        a0: f64,
        z: f64,
    },
}

fn check(ok: bool, what: &str, reason: &str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::Invalid(format!("density: {what}: {reason}")))
    }
}

impl Density {
    /// `p(x) = 1`.
    pub const UNIFORM: Density = Density { shape: Shape::Uniform };

    /// `p(x) = (k+1) xᵏ`, `k > −1`.
    pub fn power(k: f64) -> Result<Density> {
        check(k.is_finite() && k > -1.0, "k", "must be a finite number above -1")?;
        Ok(Density { shape: Shape::Power { k } })
    }

    /// `p(x) = (1−t) + 2t x`, `−1 ≤ t ≤ 1` (t = 0 is uniform, t = ±1 vanishes at an end).
    pub fn linear(t: f64) -> Result<Density> {
        check(t.is_finite() && (-1.0..=1.0).contains(&t), "t", "must be in [-1, 1]")?;
        Ok(Density { shape: Shape::Linear { t } })
    }

    /// Mass `m` spread evenly on `[0, b)`, the rest evenly on `[b, 1]`.
    pub fn step(b: f64, m: f64) -> Result<Density> {
        check(b > 0.0 && b < 1.0, "b", "must be in (0, 1)")?;
        check(m > 0.0 && m < 1.0, "m", "must be in (0, 1)")?;
        Ok(Density { shape: Shape::Step { b, m } })
    }

    /// The two-sided exponential `e^(−|x−c|/s)` truncated to `[0, 1]` and normalised.
    pub fn laplace(c: f64, s: f64) -> Result<Density> {
        check((0.0..=1.0).contains(&c), "c", "must be in [0, 1]")?;
        check(s.is_finite() && s > 1e-3, "s", "must be a finite number above 0.001")?;
        let (a, e) = ((-c / s).exp(), (-(1.0 - c) / s).exp());
        Ok(Density { shape: Shape::Laplace { c, s, a, e, z: 2.0 - a - e } })
    }

    /// The Cauchy (Lorentzian) density centred at `c` with half-width `w`, truncated to
    /// `[0, 1]` and normalised.
    pub fn cauchy(c: f64, w: f64) -> Result<Density> {
        check((0.0..=1.0).contains(&c), "c", "must be in [0, 1]")?;
        check(w.is_finite() && w > 1e-4, "w", "must be a finite number above 0.0001")?;
        let a0 = (-c / w).atan();
        Ok(Density { shape: Shape::Cauchy { c, w, a0, z: ((1.0 - c) / w).atan() - a0 } })
    }

    /// `p(x)`; zero outside `[0, 1]`.
    #[inline]
    pub fn pdf(&self, x: f64) -> f64 {
        if !(0.0..=1.0).contains(&x) {
            return 0.0;
        }
        match self.shape {
            Shape::Uniform => 1.0,
            Shape::Power { k } => (k + 1.0) * x.powf(k),
            Shape::Linear { t } => (1.0 - t) + 2.0 * t * x,
            Shape::Step { b, m } => {
                if x < b {
                    m / b
                } else {
                    (1.0 - m) / (1.0 - b)
                }
            }
            Shape::Laplace { c, s, z, .. } => (-(x - c).abs() / s).exp() / (s * z),
            Shape::Cauchy { c, w, z, .. } => {
                let y = (x - c) / w;
                1.0 / (w * z * (1.0 + y * y))
            }
        }
    }

    /// `P(x) = ∫₀ˣ p(t) dt`, clamped to `[0, 1]` outside the interval.
    pub fn cdf(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return 0.0;
        }
        if x >= 1.0 {
            return 1.0;
        }
        match self.shape {
            Shape::Uniform => x,
            Shape::Power { k } => x.powf(k + 1.0),
            Shape::Linear { t } => (1.0 - t) * x + t * x * x,
            Shape::Step { b, m } => {
                if x < b {
                    m * x / b
                } else {
                    m + (1.0 - m) * (x - b) / (1.0 - b)
                }
            }
            Shape::Laplace { c, s, a, z, .. } => {
                if x < c {
                    (((x - c) / s).exp() - a) / z
                } else {
                    (2.0 - a - (-(x - c) / s).exp()) / z
                }
            }
            Shape::Cauchy { c, w, a0, z } => (((x - c) / w).atan() - a0) / z,
        }
    }

    /// The inverse CDF: maps a uniform `u ∈ [0, 1]` to a sample `x = P⁻¹(u) ∈ [0, 1]`.
    #[inline]
    pub fn sample(&self, u: f64) -> f64 {
        let x = match self.shape {
            Shape::Uniform => u,
            Shape::Power { k } => u.powf(1.0 / (k + 1.0)),
            // the root of t x² + (1−t) x − u = 0 in the form without cancellation
            Shape::Linear { t } => {
                let d = ((1.0 - t) * (1.0 - t) + 4.0 * t * u).max(0.0).sqrt();
                let den = (1.0 - t) + d;
                if den > 0.0 {
                    2.0 * u / den
                } else {
                    0.0
                }
            }
            Shape::Step { b, m } => {
                if u < m {
                    b * u / m
                } else {
                    b + (1.0 - b) * (u - m) / (1.0 - m)
                }
            }
            Shape::Laplace { c, s, a, e, z } => {
                let left = 1.0 - a; // the mass left of c, times z
                let v = u * z;
                if v < left {
                    c + s * (v + a).ln()
                } else {
                    // e^(−(x−c)/s) = 2 − a − v, which runs from 1 down to e
                    c - s * (2.0 - a - v).max(e).ln()
                }
            }
            Shape::Cauchy { c, w, a0, z } => c + w * (a0 + u * z).tan(),
        };
        x.clamp(0.0, 1.0)
    }

    /// The points in `(0, 1)` where `p` has a kink or a jump (for quadrature).
    pub fn kink(&self) -> Option<f64> {
        match self.shape {
            Shape::Step { b, .. } => Some(b),
            Shape::Laplace { c, .. } if c > 0.0 && c < 1.0 => Some(c),
            _ => None,
        }
    }

    /// The density as a formula, e.g. `p(x) = 4 x^3`.
    pub fn formula(&self) -> String {
        match self.shape {
            Shape::Uniform => "1".into(),
            Shape::Power { k } => format!("{} x^{}", fmt_g(k + 1.0), fmt_g(k)),
            Shape::Linear { t } => format!("{} + {} x", fmt_g(1.0 - t), fmt_g(2.0 * t)),
            Shape::Step { b, m } => format!("{} on [0,{b}), {} on [{b},1]", fmt_g(m / b), fmt_g((1.0 - m) / (1.0 - b))),
            Shape::Laplace { c, s, z, .. } => format!("exp(-|x-{c}|/{s}) / {}", fmt_g(s * z)),
            Shape::Cauchy { c, w, z, .. } => format!("1 / ({} (1 + ((x-{c})/{w})^2))", fmt_g(w * z)),
        }
    }

    /// A short name of the family and its parameters, e.g. `cauchy(c=0.2, w=0.025)`.
    pub fn label(&self) -> String {
        match self.shape {
            Shape::Uniform => "uniform".into(),
            Shape::Power { k } => format!("power(k={k})"),
            Shape::Linear { t } => format!("linear(t={t})"),
            Shape::Step { b, m } => format!("step(b={b}, m={m})"),
            Shape::Laplace { c, s, .. } => format!("laplace(c={c}, s={s})"),
            Shape::Cauchy { c, w, .. } => format!("cauchy(c={c}, w={w})"),
        }
    }
}

/// `v` with six significant digits and no trailing zeros (as C's `%g`, without exponents).
pub(crate) fn fmt_g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (5 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(Density::power(-1.0).is_err());
        assert!(Density::linear(1.5).is_err());
        assert!(Density::step(0.0, 0.5).is_err());
        assert!(Density::step(0.5, 1.0).is_err());
        assert!(Density::laplace(0.5, 0.0).is_err());
        assert!(Density::cauchy(2.0, 0.1).is_err());
        assert!(Density::cauchy(0.5, f64::NAN).is_err());
    }

    #[test]
    fn sample_inverts_cdf() {
        let ds = [
            Density::UNIFORM,
            Density::power(3.0).unwrap(),
            Density::linear(0.8).unwrap(),
            Density::linear(-1.0).unwrap(),
            Density::step(0.25, 0.8).unwrap(),
            Density::laplace(0.7, 0.25).unwrap(),
            Density::cauchy(0.2, 0.025).unwrap(),
        ];
        for d in ds {
            for i in 0..=1000 {
                let u = i as f64 / 1000.0;
                let x = d.sample(u);
                assert!((0.0..=1.0).contains(&x));
                assert!((d.cdf(x) - u).abs() < 1e-12, "{}: P(P^-1({u})) = {}", d.label(), d.cdf(x));
            }
        }
    }
}
