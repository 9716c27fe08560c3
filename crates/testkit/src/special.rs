//! Special functions for p-values: `ln Γ`, the regularized incomplete gamma functions and the
//! chi-square survival function.
//!
//! `P(a, x) = γ(a, x) / Γ(a)` and `Q(a, x) = 1 - P(a, x)` are evaluated as in Numerical Recipes
//! (§6.2): by the series `P = e^{-x} x^a / Γ(a+1) Σ_n x^n / ((a+1)…(a+n))` when `x < a + 1`,
//! else by the continued fraction for `Q` (modified Lentz). Each is used where it converges
//! fast, and the other is obtained as one minus it.

/// Relative accuracy at which the series and the continued fraction stop.
const EPS: f64 = 1e-15;
/// Stand-in for zero in Lentz's method.
const FPMIN: f64 = 1e-300;
/// Iteration cap; both expansions need `O(sqrt(a))` terms for the arguments of chi-square tests.
const MAX_ITER: usize = 100_000;

/// Lanczos coefficients for `g = 7`, `n = 9` (relative error below `1e-15`).
const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// `ln Γ(x)` for `x > 0` (Lanczos approximation; reflection below 1/2).
pub fn ln_gamma(x: f64) -> f64 {
    assert!(x > 0.0, "ln_gamma: argument must be positive, got {x}");
    if x < 0.5 {
        // Γ(x) Γ(1-x) = π / sin(πx)
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = LANCZOS[0];
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    let t = x + LANCZOS_G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// `e^{-x} x^a / Γ(a)`, the common prefactor of both expansions.
fn prefactor(a: f64, x: f64) -> f64 {
    (-x + a * x.ln() - ln_gamma(a)).exp()
}

/// `P(a, x)` by its series (converges for all `x`, fast for `x < a + 1`).
fn p_series(a: f64, x: f64) -> f64 {
    let mut ap = a;
    let mut del = 1.0 / a;
    let mut sum = del;
    for _ in 0..MAX_ITER {
        ap += 1.0;
        del *= x / ap;
        sum += del;
        if del.abs() < sum.abs() * EPS {
            break;
        }
    }
    sum * prefactor(a, x)
}

/// `Q(a, x)` by its continued fraction (fast for `x > a + 1`), modified Lentz.
fn q_continued_fraction(a: f64, x: f64) -> f64 {
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / FPMIN;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..MAX_ITER {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = b + an / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    prefactor(a, x) * h
}

/// The regularized lower incomplete gamma function `P(a, x)`, `a > 0`, `x >= 0`.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    1.0 - gamma_q(a, x)
}

/// The regularized upper incomplete gamma function `Q(a, x) = Γ(a, x) / Γ(a)`, `a > 0`, `x >= 0`.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    assert!(a > 0.0, "gamma_q: a must be positive, got {a}");
    assert!(x >= 0.0, "gamma_q: x must be non-negative, got {x}");
    if x == 0.0 {
        1.0
    } else if x.is_infinite() {
        0.0
    } else if x < a + 1.0 {
        (1.0 - p_series(a, x)).max(0.0)
    } else {
        q_continued_fraction(a, x).clamp(0.0, 1.0)
    }
}

/// The survival function of the chi-square distribution with `dof` degrees of freedom:
/// `P(X >= x) = Q(dof / 2, x / 2)`, the p-value of a chi-square statistic `x`.
pub fn chi2_sf(x: f64, dof: usize) -> f64 {
    assert!(dof > 0, "chi2_sf: needs at least one degree of freedom");
    if x.is_nan() {
        return 0.0;
    }
    gamma_q(dof as f64 / 2.0, (x / 2.0).max(0.0))
}

#[cfg(test)]
// reference values are quoted to the digits they were computed with
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn ln_gamma_known_values() {
        // reference values from 30-digit arithmetic
        let cases = [
            (1.0, 0.0),
            (2.0, 0.0),
            (0.5, 0.572_364_942_924_700_087),
            (10.0, 12.801_827_480_081_469_6),
            (100.0, 359.134_205_369_575_398_8),
            (0.1, 2.252_712_651_734_205_9),
            (1000.5, 5_908.674_175_848_677_5),
        ];
        for (x, want) in cases {
            let got = ln_gamma(x);
            assert!((got - want).abs() <= 1e-13 * want.abs().max(1.0), "ln_gamma({x}) = {got}, want {want}");
        }
    }

    #[test]
    fn gamma_q_known_values() {
        // (a, x, Q(a, x)), reference values from 30-digit arithmetic; they cover both
        // branches (series for x < a + 1, continued fraction above)
        let cases = [
            (0.5, 1.0, 0.157_299_207_050_285_130_7), // erfc(1)
            (5.0, 3.7, 0.687_219_365_371_992_366_6),
            (50.0, 40.0, 0.929_664_933_340_605_045_6),
            (50.0, 60.0, 0.084_406_681_093_691_829_6),
            (0.5, 0.01, 0.887_537_083_981_715_106_6),
            (2.5, 20.0, 1.493_367_900_050_395_2e-7),
            (400.0, 300.0, 0.999_999_977_933_479_857_1),
        ];
        for (a, x, want) in cases {
            let got = gamma_q(a, x);
            assert!(close(got, want, 1e-10), "Q({a}, {x}) = {got:e}, want {want:e}");
            assert!((gamma_p(a, x) - (1.0 - want)).abs() < 1e-12);
        }
    }

    #[test]
    fn gamma_q_of_integer_order_is_a_poisson_tail() {
        // Q(n, x) = e^{-x} Σ_{k<n} x^k / k!
        for n in [1usize, 2, 3, 7, 20, 60] {
            for x in [0.1f64, 1.0, 2.5, 9.0, 30.0, 75.0] {
                let mut term = (-x).exp();
                let mut sum = 0.0;
                for k in 0..n {
                    if k > 0 {
                        term *= x / k as f64;
                    }
                    sum += term;
                }
                let got = gamma_q(n as f64, x);
                assert!((got - sum).abs() <= 1e-12 + 1e-10 * sum, "Q({n}, {x}) = {got:e}, want {sum:e}");
            }
        }
    }

    #[test]
    fn chi2_quantiles() {
        // (dof, x, upper tail probability), 30-digit reference values
        let cases = [
            (1, 3.841_458_820_694_124, 0.05),
            (10, 18.307_038_053_275_146, 0.05),
            (100, 124.342_113_404_004_07, 0.05),
            (6, 22.457_744_484_825_323, 0.001),
            (230, 260.0, 0.084_883_580_535_098_879_7),
            (50, 50.0, 0.473_398_468_556_349_356_7),
            (3, 0.5, 0.918_891_411_654_675_859_4),
            (1, 1e-4, 0.992_021_287_370_736_792_4),
        ];
        for (dof, x, want) in cases {
            let got = chi2_sf(x, dof);
            assert!(close(got, want, 1e-10), "chi2_sf({x}, {dof}) = {got}, want {want}");
        }
        // two degrees of freedom: an exponential tail
        for x in [0.3, 4.0, 40.0] {
            assert!(close(chi2_sf(x, 2), (-x / 2.0f64).exp(), 1e-12));
        }
        assert_eq!(chi2_sf(0.0, 5), 1.0);
        assert_eq!(chi2_sf(f64::INFINITY, 5), 0.0);
    }
}
