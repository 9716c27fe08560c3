//! The estimators of `∫₀¹ f`, each run from a seed ([`estimate`]) and each with its exact
//! moments by quadrature ([`analytic`]).
//!
//! A *unit* is what one term of the final average costs: one sample for the plain, the
//! importance-sampled and the one-sample MIS estimators, and one round of `n1 + n2` samples for
//! the multi-sample MIS estimator. `N` samples make `N / (n1+n2)` rounds (the remainder is not
//! drawn). Variances are reported *per sample*, `N · se²`, i.e. the unit's variance times its
//! number of samples, so that every estimator is compared at the same number of samples.

use super::integrands::Integrand;
use super::stats::{integrate, Welford};
use crate::names::Named;
use crate::sampling::mis::Heuristic;
use crate::sampling::Pcg32;
use crate::{Error, Result};

/// One of the estimators of the lab.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Estimator {
    /// `F = (1/N) Σ f(Xᵢ)`, `Xᵢ` uniform.
    Uniform,
    /// `F = (1/N) Σ f(Xᵢ) / p1(Xᵢ)`, `Xᵢ ~ p1`.
    P1,
    /// `F = (1/N) Σ f(Xᵢ) / p2(Xᵢ)`, `Xᵢ ~ p2`.
    P2,
    /// Multi-sample MIS: `F = Σᵢ (1/nᵢ) Σⱼ wᵢ(Xᵢⱼ) f(Xᵢⱼ) / pᵢ(Xᵢⱼ)` per round.
    Mis(Heuristic),
    /// One-sample MIS: pick `i` with `cᵢ = nᵢ/(n1+n2)`, `X ~ pᵢ`, `F = wᵢ(X) f(X) / (cᵢ pᵢ(X))`.
    OneSample(Heuristic),
}

/// The name of `h`, from its name table.
pub fn heuristic_name(h: Heuristic) -> &'static str {
    h.name()
}

impl Estimator {
    /// Every estimator, in the order of the CLI's table.
    pub const ALL: [Estimator; 11] = [
        Estimator::Uniform,
        Estimator::P1,
        Estimator::P2,
        Estimator::Mis(Heuristic::Average),
        Estimator::Mis(Heuristic::Balance),
        Estimator::Mis(Heuristic::Power),
        Estimator::Mis(Heuristic::Max),
        Estimator::OneSample(Heuristic::Average),
        Estimator::OneSample(Heuristic::Balance),
        Estimator::OneSample(Heuristic::Power),
        Estimator::OneSample(Heuristic::Max),
    ];

    /// The name used on the command line: `uniform`, `p1`, `p2`, `mis-balance`,
    /// `one-sample-power`, …
    pub fn name(&self) -> String {
        match self {
            Estimator::Uniform => "uniform".into(),
            Estimator::P1 => "p1".into(),
            Estimator::P2 => "p2".into(),
            Estimator::Mis(h) => format!("mis-{}", heuristic_name(*h)),
            Estimator::OneSample(h) => format!("one-sample-{}", heuristic_name(*h)),
        }
    }

    /// The estimator called `name` (see [`Estimator::name`]).
    pub fn parse(name: &str) -> Option<Estimator> {
        Estimator::ALL.into_iter().find(|e| e.name() == name)
    }

    /// Samples per unit: `n1 + n2` for multi-sample MIS, else 1.
    pub fn samples_per_unit(&self, params: &MisParams) -> u64 {
        match self {
            Estimator::Mis(_) => params.n1 as u64 + params.n2 as u64,
            _ => 1,
        }
    }

    /// The random-number stream of this estimator, so that its result does not depend on
    /// which other estimators run.
    fn stream(&self) -> u64 {
        Estimator::ALL.iter().position(|e| e == self).unwrap_or(0) as u64 + 1
    }
}

/// The sample counts and the power heuristic's exponent of the MIS estimators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MisParams {
    /// Samples from `p1` per round (multi-sample), or the weight of `p1` in `c1` (one-sample).
    pub n1: u32,
    pub n2: u32,
    /// The exponent β of the power heuristic.
    pub beta: f32,
}

impl Default for MisParams {
    fn default() -> Self {
        MisParams { n1: 1, n2: 1, beta: 2.0 }
    }
}

impl MisParams {
    pub fn validate(&self) -> Result<()> {
        if self.n1 == 0 || self.n2 == 0 {
            return Err(Error::Invalid(format!("mis: n1 and n2 must be at least 1, got {} and {}", self.n1, self.n2)));
        }
        if !(self.beta.is_finite() && self.beta > 0.0) {
            return Err(Error::Invalid(format!("mis: beta must be a positive finite number, got {}", self.beta)));
        }
        Ok(())
    }

    /// The one-sample selection probabilities `cᵢ = nᵢ / (n1 + n2)`.
    pub fn c(&self) -> [f64; 2] {
        let s = self.n1 as f64 + self.n2 as f64;
        [self.n1 as f64 / s, self.n2 as f64 / s]
    }
}

/// The MIS weights `[w1(x), w2(x)]` of heuristic `h` given `p1(x)`, `p2(x)`, with
/// `qᵢ = nᵢ pᵢ(x)` ([`Heuristic::weight`]).
#[inline]
pub fn mis_weights(h: Heuristic, params: &MisParams, p1: f64, p2: f64) -> [f64; 2] {
    [mis_weight(h, params, 0, p1, p2), mis_weight(h, params, 1, p1, p2)]
}

/// The weight of technique `k` (0 for `p1`, 1 for `p2`) alone; see [`mis_weights`].
#[inline]
pub fn mis_weight(h: Heuristic, params: &MisParams, k: usize, p1: f64, p2: f64) -> f64 {
    let q = [params.n1 as f32 * p1 as f32, params.n2 as f32 * p2 as f32];
    h.weight(k, &q, params.beta) as f64
}

/// `f/p`, with `0/0 = 0` (a sample where both vanish contributes nothing).
#[inline]
fn ratio(f: f64, p: f64) -> f64 {
    if f == 0.0 {
        0.0
    } else {
        f / p
    }
}

/// A uniform number in the open interval `(0, 1)` with 52 random bits: `(k + ½) / 2⁵²`.
#[inline]
pub fn next_open01(rng: &mut Pcg32) -> f64 {
    let hi = (rng.next_u32() >> 6) as u64;
    let lo = (rng.next_u32() >> 6) as u64;
    (((hi << 26) | lo) as f64 + 0.5) * (1.0 / 4_503_599_627_370_496.0)
}

/// The result of running an estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub estimator: Estimator,
    /// The estimate `F`: the mean of the units.
    pub mean: f64,
    /// The unbiased empirical variance of one unit.
    pub unit_variance: f64,
    pub units: u64,
    pub samples_per_unit: u64,
}

impl Estimate {
    /// The number of samples drawn.
    pub fn samples(&self) -> u64 {
        self.units * self.samples_per_unit
    }

    /// The empirical variance per sample, `N · se²`.
    pub fn variance_per_sample(&self) -> f64 {
        self.unit_variance * self.samples_per_unit as f64
    }

    /// The standard error of the estimate from the empirical variance, `√(s² / units)`.
    pub fn std_error(&self) -> f64 {
        (self.unit_variance / self.units as f64).sqrt()
    }
}

/// Runs `est` on `ig` with `samples` samples from the random stream of `(seed, est)`.
/// Deterministic, and allocation-free after the set-up.
pub fn estimate(est: Estimator, ig: &Integrand, params: &MisParams, samples: u64, seed: u64) -> Result<Estimate> {
    params.validate()?;
    let spu = est.samples_per_unit(params);
    let units = samples / spu;
    if units == 0 {
        return Err(Error::Invalid(format!("{}: needs at least {spu} samples, got {samples}", est.name())));
    }
    let mut rng = Pcg32::new(seed, est.stream());
    let mut acc = Welford::default();
    let (p1, p2) = (&ig.p1, &ig.p2);
    match est {
        Estimator::Uniform => {
            for _ in 0..units {
                acc.push(ig.f(next_open01(&mut rng)));
            }
        }
        Estimator::P1 | Estimator::P2 => {
            let p = if est == Estimator::P1 { p1 } else { p2 };
            for _ in 0..units {
                let x = p.sample(next_open01(&mut rng));
                acc.push(ratio(ig.f(x), p.pdf(x)));
            }
        }
        Estimator::Mis(h) => {
            let (inv1, inv2) = (1.0 / params.n1 as f64, 1.0 / params.n2 as f64);
            for _ in 0..units {
                let mut y = 0.0;
                for _ in 0..params.n1 {
                    let x = p1.sample(next_open01(&mut rng));
                    let (q1, q2) = (p1.pdf(x), p2.pdf(x));
                    y += inv1 * mis_weight(h, params, 0, q1, q2) * ratio(ig.f(x), q1);
                }
                for _ in 0..params.n2 {
                    let x = p2.sample(next_open01(&mut rng));
                    let (q1, q2) = (p1.pdf(x), p2.pdf(x));
                    y += inv2 * mis_weight(h, params, 1, q1, q2) * ratio(ig.f(x), q2);
                }
                acc.push(y);
            }
        }
        Estimator::OneSample(h) => {
            let c = params.c();
            for _ in 0..units {
                let i = if next_open01(&mut rng) < c[0] { 0 } else { 1 };
                let x = ig.density(i + 1).sample(next_open01(&mut rng));
                let (q1, q2) = (p1.pdf(x), p2.pdf(x));
                let w = mis_weight(h, params, i, q1, q2);
                acc.push(w * ratio(ig.f(x), c[i] * [q1, q2][i]));
            }
        }
    }
    Ok(Estimate { estimator: est, mean: acc.mean(), unit_variance: acc.variance(), units: acc.count(), samples_per_unit: spu })
}

/// The exact moments of one unit of an estimator, by quadrature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moments {
    /// `E[Y]`; equal to `∫ f` for an unbiased estimator.
    pub mean: f64,
    /// `Var[Y]` of one unit.
    pub variance: f64,
    /// The fourth central moment `E[(Y − E Y)⁴]` of one unit.
    pub fourth: f64,
    pub samples_per_unit: u64,
}

impl Moments {
    /// The variance per sample, `Var[Y] · samples_per_unit`.
    pub fn variance_per_sample(&self) -> f64 {
        self.variance * self.samples_per_unit as f64
    }

    /// The standard error of the mean of `units` units, `√(Var[Y] / units)`.
    pub fn std_error(&self, units: u64) -> f64 {
        (self.variance / units as f64).sqrt()
    }

    /// The standard deviation of the unbiased sample variance `s²` of `units` units:
    /// `Var[s²] = μ₄/n − σ⁴ (n−3) / (n (n−1))`.
    pub fn variance_std_dev(&self, units: u64) -> f64 {
        let n = units as f64;
        (self.fourth / n - self.variance * self.variance * (n - 3.0) / (n * (n - 1.0))).max(0.0).sqrt()
    }
}

/// The break points for quadrature of anything built from `f`, `p1`, `p2` and the MIS weights:
/// the kinks of `f` and the densities, and the points where `n1 p1 = n2 p2` (where the max
/// heuristic jumps), found by a scan of 4096 cells and bisection.
pub fn break_points(ig: &Integrand, params: &MisParams) -> Vec<f64> {
    let mut b = ig.kinks();
    let d = |x: f64| params.n1 as f64 * ig.p1.pdf(x) - params.n2 as f64 * ig.p2.pdf(x);
    const CELLS: usize = 4096;
    for i in 0..CELLS {
        let (mut lo, mut hi) = (i as f64 / CELLS as f64, (i + 1) as f64 / CELLS as f64);
        let (dlo, dhi) = (d(lo), d(hi));
        if (dlo > 0.0) != (dhi > 0.0) {
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (d(mid) > 0.0) == (dlo > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            b.push(0.5 * (lo + hi));
        }
    }
    b.sort_by(f64::total_cmp);
    b.dedup();
    b
}

/// Mean, variance and fourth central moment of `g(X)`, `X ~ p`, by quadrature
/// (`g p` is taken as 0 where `p = 0`).
fn moments_of(g: impl Fn(f64) -> f64, p: impl Fn(f64) -> f64, breaks: &[f64]) -> (f64, f64, f64) {
    let weighted = |k: i32, m: f64| {
        integrate(
            |x| {
                let px = p(x);
                if px == 0.0 {
                    0.0
                } else {
                    (g(x) - m).powi(k) * px
                }
            },
            breaks,
        )
    };
    let m = weighted(1, 0.0);
    (m, weighted(2, m), weighted(4, m))
}

/// The exact moments of one unit of `est` on `ig`:
///
/// - plain and importance sampling: `E = ∫ (f/p) p`, `Var = ∫ (f/p − E)² p`;
/// - multi-sample MIS with `gᵢ = wᵢ f / pᵢ`, `mᵢ = ∫ wᵢ f`, `vᵢ = ∫ (gᵢ − mᵢ)² pᵢ`:
///   `E = Σ mᵢ`, `Var = Σ vᵢ / nᵢ` (the `nᵢ` samples are independent), and the fourth moment
///   from the cumulants, `κ₄ = Σ κ₄(gᵢ) / nᵢ³`, `μ₄ = κ₄ + 3 Var²`;
/// - one-sample MIS with `gᵢ = wᵢ f / (cᵢ pᵢ)`: `E = Σ ∫ cᵢ pᵢ gᵢ = Σ ∫ wᵢ f`,
///   `Var = ∫ Σ wᵢ² f² / (cᵢ pᵢ) − E²`.
pub fn analytic(est: Estimator, ig: &Integrand, params: &MisParams) -> Result<Moments> {
    params.validate()?;
    let breaks = break_points(ig, params);
    let spu = est.samples_per_unit(params);
    let (p1, p2) = (&ig.p1, &ig.p2);
    let w = |h: Heuristic, k: usize, x: f64| mis_weight(h, params, k, p1.pdf(x), p2.pdf(x));
    let (mean, variance, fourth) = match est {
        Estimator::Uniform => moments_of(|x| ig.f(x), |_| 1.0, &breaks),
        Estimator::P1 => moments_of(|x| ratio(ig.f(x), p1.pdf(x)), |x| p1.pdf(x), &breaks),
        Estimator::P2 => moments_of(|x| ratio(ig.f(x), p2.pdf(x)), |x| p2.pdf(x), &breaks),
        Estimator::Mis(h) => {
            let (m1, v1, f1) = moments_of(|x| w(h, 0, x) * ratio(ig.f(x), p1.pdf(x)), |x| p1.pdf(x), &breaks);
            let (m2, v2, f2) = moments_of(|x| w(h, 1, x) * ratio(ig.f(x), p2.pdf(x)), |x| p2.pdf(x), &breaks);
            let (n1, n2) = (params.n1 as f64, params.n2 as f64);
            let var = v1 / n1 + v2 / n2;
            let kappa4 = (f1 - 3.0 * v1 * v1) / n1.powi(3) + (f2 - 3.0 * v2 * v2) / n2.powi(3);
            (m1 + m2, var, kappa4 + 3.0 * var * var)
        }
        Estimator::OneSample(h) => {
            let c = params.c();
            let g = |i: usize, x: f64| {
                let p = ig.density(i + 1).pdf(x);
                w(h, i, x) * ratio(ig.f(x), c[i] * p)
            };
            let dens = |i: usize, x: f64| c[i] * ig.density(i + 1).pdf(x);
            let term = |k: i32, m: f64| {
                (0..2)
                    .map(|i| {
                        integrate(
                            |x| {
                                let d = dens(i, x);
                                if d == 0.0 {
                                    0.0
                                } else {
                                    (g(i, x) - m).powi(k) * d
                                }
                            },
                            &breaks,
                        )
                    })
                    .sum::<f64>()
            };
            let m = term(1, 0.0);
            (m, term(2, m), term(4, m))
        }
    };
    Ok(Moments { mean, variance, fourth, samples_per_unit: spu })
}

/// The heuristics in the order of their name table.
pub fn heuristics() -> Vec<Heuristic> {
    Heuristic::all().collect()
}
