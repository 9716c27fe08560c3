//! The chi-square goodness-of-fit test over a list of cells with observed and expected counts.
//!
//! Cells whose expected count is below [`MIN_EXPECTED`] are pooled into one cell (smallest
//! first, until the pool reaches that count), since the chi-square approximation of the
//! statistic's distribution needs expected counts of about five or more. An observation in a
//! cell whose expected count is exactly zero makes the test fail outright (`p = 0`): the sampler
//! produced something the pdf says is impossible.

use crate::special::chi2_sf;
use std::fmt;

/// Expected count below which cells are pooled.
pub const MIN_EXPECTED: f64 = 5.0;

/// One cell of a chi-square test, for reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub label: String,
    pub observed: f64,
    pub expected: f64,
}

impl Cell {
    /// The cell's term `(O - E)² / E` of the statistic (infinite for `E = 0 < O`).
    pub fn contribution(&self) -> f64 {
        if self.expected > 0.0 {
            (self.observed - self.expected).powi(2) / self.expected
        } else if self.observed > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    }
}

/// The outcome of a chi-square test.
#[derive(Clone, Debug)]
pub struct Chi2Result {
    /// What was tested (shown in failure messages).
    pub name: String,
    pub statistic: f64,
    /// Degrees of freedom: terms of the statistic minus one (the total is fixed).
    pub dof: usize,
    pub p_value: f64,
    /// Number of samples drawn.
    pub samples: u64,
    /// Cells before pooling, and how many of them were pooled.
    pub cells: usize,
    pub pooled: usize,
    /// Observations in cells the pdf gives zero probability, and samples that were not finite.
    pub impossible: f64,
    pub invalid: u64,
    /// The cells that contribute most to the statistic, largest first.
    pub worst: Vec<Cell>,
}

impl Chi2Result {
    /// True when the p-value is at least the Šidák-corrected level for `n_tests` tests.
    pub fn passes(&self, alpha: f64, n_tests: usize) -> bool {
        self.p_value >= sidak_alpha(alpha, n_tests)
    }

    /// Panics with the full report unless [`Chi2Result::passes`]. Prints the summary line
    /// either way (shown by `cargo test -- --nocapture`).
    #[track_caller]
    pub fn assert_passes(&self, alpha: f64, n_tests: usize) {
        let level = sidak_alpha(alpha, n_tests);
        println!("{}", self.to_string().lines().next().unwrap_or_default());
        assert!(self.p_value >= level, "chi-square test rejected the null hypothesis (p < {level:.3e}):\n{self}");
    }
}

impl fmt::Display for Chi2Result {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: chi2 = {:.3} with {} dof, p = {:.4e}; {} samples, {} cells ({} pooled)",
            self.name, self.statistic, self.dof, self.p_value, self.samples, self.cells, self.pooled
        )?;
        if self.impossible > 0.0 {
            writeln!(f, "  {} samples fell in cells of zero expected count", self.impossible)?;
        }
        if self.invalid > 0 {
            writeln!(f, "  {} samples were not finite", self.invalid)?;
        }
        writeln!(f, "  largest terms (observed / expected):")?;
        for c in &self.worst {
            writeln!(f, "    {:<40} {:>12.1} / {:>12.3}  -> {:.3}", c.label, c.observed, c.expected, c.contribution())?;
        }
        Ok(())
    }
}

/// The per-test level `1 - (1 - alpha)^(1/n)` that keeps the probability of any false
/// rejection among `n` independent tests at `alpha` (Šidák).
pub fn sidak_alpha(alpha: f64, n_tests: usize) -> f64 {
    assert!(alpha > 0.0 && alpha < 1.0, "alpha must be in (0, 1), got {alpha}");
    assert!(n_tests > 0, "n_tests must be positive");
    // -expm1(ln1p(-alpha) / n) is 1 - (1 - alpha)^(1/n) without cancellation
    -((-alpha).ln_1p() / n_tests as f64).exp_m1()
}

/// Panics unless `p_value >= 1 - (1 - alpha)^(1/n_tests)`.
#[track_caller]
pub fn assert_chi2(p_value: f64, alpha: f64, n_tests: usize) {
    let level = sidak_alpha(alpha, n_tests);
    assert!(
        p_value >= level,
        "chi-square test failed: p = {p_value:.4e} < {level:.4e} (alpha = {alpha} Šidák-corrected for {n_tests} tests)"
    );
}

/// Chi-square test of `cells` (observed and expected counts). `invalid` counts samples that
/// could not be binned (not finite); any makes the test fail.
pub fn chi2_test(name: &str, cells: Vec<Cell>, samples: u64, invalid: u64) -> Chi2Result {
    let n_cells = cells.len();
    let mut order: Vec<usize> = (0..n_cells).collect();
    order.sort_by(|&a, &b| cells[a].expected.total_cmp(&cells[b].expected));
    let mut statistic = 0.0;
    let mut terms = 0usize;
    let mut impossible = 0.0;
    let (mut pool_obs, mut pool_exp, mut pooled) = (0.0, 0.0, 0usize);
    for &i in &order {
        let c = &cells[i];
        assert!(c.expected >= 0.0 && c.expected.is_finite(), "cell {}: expected count {} is not a count", c.label, c.expected);
        if c.expected == 0.0 {
            impossible += c.observed;
        } else if c.expected < MIN_EXPECTED || (pool_exp > 0.0 && pool_exp < MIN_EXPECTED) {
            pool_obs += c.observed;
            pool_exp += c.expected;
            pooled += 1;
        } else {
            statistic += c.contribution();
            terms += 1;
        }
    }
    if pool_exp > 0.0 {
        statistic += (pool_obs - pool_exp) * (pool_obs - pool_exp) / pool_exp;
        terms += 1;
    }
    let dof = terms.saturating_sub(1);
    let p_value = if impossible > 0.0 || invalid > 0 {
        0.0
    } else if dof == 0 {
        // nothing to compare: a single term always matches the total
        1.0
    } else {
        chi2_sf(statistic, dof)
    };
    let mut worst: Vec<Cell> = cells;
    worst.sort_by(|a, b| b.contribution().total_cmp(&a.contribution()));
    worst.truncate(8);
    Chi2Result { name: name.to_string(), statistic, dof, p_value, samples, cells: n_cells, pooled, impossible, invalid, worst }
}

/// Chi-square test of counts of discrete outcomes against their probabilities (for example
/// which triangle of a mesh a sampler picked). Observations beyond `probs.len()` are not
/// allowed; probabilities need not sum to one exactly (the remainder is an outcome that must
/// not be observed).
pub fn chi2_counts(name: &str, observed: &[u64], probs: &[f64]) -> Chi2Result {
    assert_eq!(observed.len(), probs.len(), "one probability per outcome");
    let n: u64 = observed.iter().sum();
    let cells = observed
        .iter()
        .zip(probs)
        .enumerate()
        .map(|(i, (&o, &p))| Cell { label: format!("outcome {i}"), observed: o as f64, expected: n as f64 * p })
        .collect();
    chi2_test(name, cells, n, 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(o: f64, e: f64) -> Cell {
        Cell { label: String::new(), observed: o, expected: e }
    }

    #[test]
    fn sidak_level() {
        assert!((sidak_alpha(0.01, 1) - 0.01).abs() < 1e-15);
        // 1 - 0.99^(1/10)
        assert!((sidak_alpha(0.01, 10) - 0.001_004_528_708_249_949).abs() < 1e-15);
        assert!(sidak_alpha(0.01, 10) > 0.01 / 10.0, "Šidák is less conservative than Bonferroni");
    }

    #[test]
    fn statistic_and_pooling() {
        // three regular cells and two small ones that pool into (3 + 1) vs (2 + 3.5)
        let r = chi2_test("t", vec![cell(90.0, 100.0), cell(110.0, 100.0), cell(50.0, 40.0), cell(3.0, 2.0), cell(1.0, 3.5)], 254, 0);
        let want = 1.0 + 1.0 + 2.5 + (4.0 - 5.5f64).powi(2) / 5.5;
        assert!((r.statistic - want).abs() < 1e-12, "{}", r.statistic);
        assert_eq!(r.dof, 3);
        assert_eq!(r.pooled, 2);
        assert!((r.p_value - chi2_sf(want, 3)).abs() < 1e-15);
    }

    #[test]
    fn a_pool_below_the_minimum_absorbs_the_next_cell() {
        // 1 + 2 < 5, so the cell of 6 joins the pool: terms are (9 vs 9) and (20 vs 20)
        let r = chi2_test("t", vec![cell(2.0, 1.0), cell(1.0, 2.0), cell(6.0, 6.0), cell(20.0, 20.0)], 29, 0);
        assert_eq!(r.pooled, 3);
        assert_eq!(r.dof, 1);
        assert_eq!(r.statistic, 0.0);
    }

    #[test]
    fn observations_where_none_are_expected_fail() {
        let r = chi2_test("t", vec![cell(100.0, 100.0), cell(100.0, 100.0), cell(1.0, 0.0)], 201, 0);
        assert_eq!(r.p_value, 0.0);
        assert!(!r.passes(0.01, 1));
        let r = chi2_test("t", vec![cell(100.0, 100.0), cell(100.0, 100.0)], 200, 1);
        assert_eq!(r.p_value, 0.0);
    }

    #[test]
    fn discrete_counts() {
        let r = chi2_counts("dice", &[10, 20, 30, 40], &[0.1, 0.2, 0.3, 0.4]);
        assert_eq!((r.statistic, r.dof, r.p_value), (0.0, 3, 1.0));
        let r = chi2_counts("biased", &[100, 300], &[0.5, 0.5]);
        assert!((r.statistic - 100.0).abs() < 1e-12 && r.p_value < 1e-20);
        let r = chi2_counts("impossible", &[100, 100, 1], &[0.5, 0.5, 0.0]);
        assert_eq!(r.p_value, 0.0);
    }

    #[test]
    #[should_panic(expected = "chi-square test failed")]
    fn assert_chi2_panics_below_the_level() {
        assert_chi2(1e-4, 0.01, 5);
    }

    #[test]
    fn assert_chi2_accepts_above_the_level() {
        assert_chi2(0.0021, 0.01, 5);
    }
}
