//! The 1-D Monte Carlo integration lab: estimators of `F = ∫₀¹ f(x) dx` side by side, on
//! integrands whose integral is known, with their empirical and their exact variances.
//!
//! # Estimators
//! With `N` samples, `Xᵢ` independent:
//!
//! | name | estimator | variance of one unit |
//! |---|---|---|
//! | `uniform` | `F = (1/N) Σ f(Xᵢ)`, `Xᵢ ~ U[0,1]` | `∫ f² − F²` |
//! | `p1`, `p2` | `F = (1/N) Σ f(Xᵢ) / p(Xᵢ)`, `Xᵢ ~ p` | `∫ f²/p − F²` |
//! | `mis-H` | `F = Σᵢ (1/nᵢ) Σⱼ wᵢ(Xᵢⱼ) f(Xᵢⱼ) / pᵢ(Xᵢⱼ)`, `Xᵢⱼ ~ pᵢ`, per round | `Σᵢ (1/nᵢ) [∫ wᵢ² f²/pᵢ − (∫ wᵢ f)²]` |
//! | `one-sample-H` | `F = wᵢ(X) f(X) / (cᵢ pᵢ(X))`, `i` drawn with `cᵢ = nᵢ/(n1+n2)`, `X ~ pᵢ` | `∫ Σᵢ wᵢ² f² / (cᵢ pᵢ) − F²` |
//!
//! A round of multi-sample MIS (Veach & Guibas 1995) draws `n1` samples from `p1` and `n2`
//! from `p2`; `N` samples make `N/(n1+n2)` rounds, and the rounds are averaged. The weights
//! `wᵢ` come from [`Heuristic`](crate::sampling::mis::Heuristic) with `qᵢ = nᵢ pᵢ(x)`:
//! `H` is `average` (`wᵢ = 1/2`), `balance` (`qᵢ / Σ q`), `power` (`qᵢ^β / Σ q^β`) or `max`
//! (1 for the largest `qᵢ`). All of them sum to 1 at every `x`, so every estimator is unbiased.
//!
//! Variances are reported per sample (`N · se²`): a multi-sample round's variance is
//! multiplied by `n1 + n2`, so all rows compare the same number of samples. The exact moments
//! ([`analytic`]) are integrals over `[0, 1]` by adaptive Gauss–Kronrod quadrature, cut at the
//! kinks of `f`, `p1`, `p2` and at the points where `n1 p1 = n2 p2`.
//!
//! # Modules
//! - [`integrands`]: the built-in `f` with `p1` and `p2` (`bimodal`, `power`, `step`);
//! - [`densities`]: densities on `[0, 1]` with CDFs and exact inverse-CDF samplers;
//! - [`estimators`]: [`estimate`] (seeded, allocation-free per sample) and [`analytic`];
//! - [`stats`]: running mean and variance, quadrature, normal and Kolmogorov–Smirnov
//!   critical values.
//!
//! The command line is `mcrt integrate`; `docs/integrate.md` walks through its output.

pub mod densities;
pub mod estimators;
pub mod integrands;
pub mod stats;

pub use densities::Density;
pub use estimators::{analytic, estimate, mis_weight, mis_weights, Estimate, Estimator, MisParams, Moments};
pub use integrands::{Function, Integrand};
