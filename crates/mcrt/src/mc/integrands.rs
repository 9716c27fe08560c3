//! The built-in integrands on `[0, 1]`, each with a closed-form integral and two densities
//! `p1`, `p2` chosen so that each is good where the other is bad.
//!
//! | name | `f(x)` | `∫₀¹ f` | `p1` | `p2` |
//! |---|---|---|---|---|
//! | `bimodal` | `6 / (1 + ((x−0.2)/0.02)²) + 12 x² (1−x)` | `0.12 (atan 40 + atan 10) + 1` | Cauchy at 0.2, `w = 0.025` | Laplace at 0.7, `s = 0.25` |
//! | `power` | `x³` | `1/4` | `4 x³` (zero variance) | uniform |
//! | `step` | `4` on `[0, 0.3)`, `0.5` on `[0.3, 1]` | `1.55` | 80 % of the mass on `[0, 0.25)` | `0.2 + 1.6 x` |
//!
//! In `bimodal` the narrow peak near 0.2 holds a quarter of the integral and the broad bump
//! (a Beta(3, 2) density, mode 2/3) the rest; `p1` follows the peak and is small under the
//! bump, `p2` follows the bump and is small under the peak. In `step`, `p1` puts its mass on
//! the high part but breaks too early (at 0.25, not 0.3), `p2` rises where `f` is low.

use super::densities::{fmt_g, Density};

/// An integrand on `[0, 1]` with a closed-form integral.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Function {
    /// `a / (1 + ((x−c)/w)²) + b x² (1−x)`: a Lorentzian peak plus a broad bump.
    PeakBump { a: f64, c: f64, w: f64, b: f64 },
    /// `xᵏ`, `k > −1`.
    Power { k: f64 },
    /// `hi` on `[0, b)`, `lo` on `[b, 1]`.
    Step { b: f64, hi: f64, lo: f64 },
}

impl Function {
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        if !(0.0..=1.0).contains(&x) {
            return 0.0;
        }
        match *self {
            Function::PeakBump { a, c, w, b } => {
                let y = (x - c) / w;
                a / (1.0 + y * y) + b * x * x * (1.0 - x)
            }
            Function::Power { k } => x.powf(k),
            Function::Step { b, hi, lo } => {
                if x < b {
                    hi
                } else {
                    lo
                }
            }
        }
    }

    /// `∫₀¹ f(x) dx` in closed form.
    pub fn integral(&self) -> f64 {
        match *self {
            Function::PeakBump { a, c, w, b } => a * w * (((1.0 - c) / w).atan() + (c / w).atan()) + b / 12.0,
            Function::Power { k } => 1.0 / (k + 1.0),
            Function::Step { b, hi, lo } => hi * b + lo * (1.0 - b),
        }
    }

    /// The point in `(0, 1)` where `f` jumps, if any.
    pub fn kink(&self) -> Option<f64> {
        match *self {
            Function::Step { b, .. } => Some(b),
            _ => None,
        }
    }

    pub fn formula(&self) -> String {
        match *self {
            Function::PeakBump { a, c, w, b } => format!("{} / (1 + ((x-{c})/{w})^2) + {} x^2 (1-x)", fmt_g(a), fmt_g(b)),
            Function::Power { k } => format!("x^{}", fmt_g(k)),
            Function::Step { b, hi, lo } => format!("{} on [0,{b}), {} on [{b},1]", fmt_g(hi), fmt_g(lo)),
        }
    }
}

/// A test case of the lab: `f` and the two densities to sample it with.
#[derive(Clone, Debug, PartialEq)]
pub struct Integrand {
    pub name: &'static str,
    pub summary: &'static str,
    pub f: Function,
    pub p1: Density,
    pub p2: Density,
}

/// The names of the built-in integrands, in `--list` order.
pub const NAMES: &[&str] = &["bimodal", "power", "step"];

impl Integrand {
    /// A built-in integrand by name (see [`NAMES`]).
    pub fn builtin(name: &str) -> Option<Integrand> {
        // the constants below are valid parameters, so the constructors cannot fail
        let ok = |d: crate::Result<Density>| d.expect("built-in density parameters are valid");
        Some(match name {
            "bimodal" => Integrand {
                name: "bimodal",
                summary: "a narrow peak near 0.2 and a broad bump near 0.7; p1 follows the peak, p2 the bump",
                f: Function::PeakBump { a: 6.0, c: 0.2, w: 0.02, b: 12.0 },
                p1: ok(Density::cauchy(0.2, 0.025)),
                p2: ok(Density::laplace(0.7, 0.25)),
            },
            "power" => Integrand {
                name: "power",
                summary: "x^3; p1 = f / (integral of f) has zero variance, p2 is uniform",
                f: Function::Power { k: 3.0 },
                p1: ok(Density::power(3.0)),
                p2: Density::UNIFORM,
            },
            "step" => Integrand {
                name: "step",
                summary: "a discontinuous step; p1 covers the high part but breaks too early, p2 rises towards the low part",
                f: Function::Step { b: 0.3, hi: 4.0, lo: 0.5 },
                p1: ok(Density::step(0.25, 0.8)),
                p2: ok(Density::linear(0.8)),
            },
            _ => return None,
        })
    }

    /// All built-in integrands.
    pub fn builtins() -> Vec<Integrand> {
        NAMES.iter().filter_map(|n| Integrand::builtin(n)).collect()
    }

    #[inline]
    pub fn f(&self, x: f64) -> f64 {
        self.f.eval(x)
    }

    /// The exact value of `∫₀¹ f`.
    pub fn exact(&self) -> f64 {
        self.f.integral()
    }

    /// The density of technique `i` (1 or 2).
    pub fn density(&self, i: usize) -> &Density {
        if i == 1 {
            &self.p1
        } else {
            &self.p2
        }
    }

    /// Points in `(0, 1)` where `f`, `p1` or `p2` is not smooth, sorted.
    pub fn kinks(&self) -> Vec<f64> {
        let mut k: Vec<f64> = [self.f.kink(), self.p1.kink(), self.p2.kink()].into_iter().flatten().collect();
        k.sort_by(f64::total_cmp);
        k.dedup();
        k
    }
}
