//! Multiple importance sampling weights (Veach & Guibas 1995).
//!
//! With techniques `i = 1..n`, `n_i` samples each and densities `p_i`, the multi-sample
//! estimator is `F = sum_i 1/n_i sum_j w_i(X_ij) f(X_ij) / p_i(X_ij)`; it is unbiased whenever
//! `sum_i w_i(x) = 1` wherever `f(x) != 0`. The heuristics below take the values
//! `q_i = n_i p_i(x)` of all techniques and return the weight of technique `k`:
//!
//! | heuristic | `w_k` |
//! |---|---|
//! | average | `1/n` (the arithmetic average of the techniques' estimates, bad) |
//! | balance | `q_k / sum_i q_i` (near-optimal) |
//! | power(β) | `q_k^β / sum_i q_i^β` (β = 2 is Veach's choice) |
//! | max | 1 if `q_k` is the largest, else 0 (an exact tie is shared equally) |
//!
//! `[integrator] heuristic = "balance" | "power" | "max" | "average"`, `beta = 2`.

use crate::names::{name_table, serde_by_name};

/// A rule for combining several sampling techniques.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heuristic {
    Average,
    Balance,
    Power,
    Max,
}

name_table!(Heuristic { Average => "average", Balance => "balance", Power => "power", Max => "max" });
serde_by_name!(Heuristic);

impl Heuristic {
    /// Weight of technique `k` among techniques with `q_i = n_i p_i(x)` (`q[k] > 0`).
    pub fn weight(self, k: usize, q: &[f32], beta: f32) -> f32 {
        match self {
            Heuristic::Average => 1.0 / q.len() as f32,
            Heuristic::Balance => {
                let s: f32 = q.iter().sum();
                if s > 0.0 {
                    q[k] / s
                } else {
                    0.0
                }
            }
            Heuristic::Power => {
                let qmax = q.iter().cloned().fold(0.0f32, f32::max);
                if qmax <= 0.0 {
                    return 0.0;
                }
                // normalise by the largest value first so q^beta cannot overflow
                let s: f32 = q.iter().map(|&x| (x / qmax).powf(beta)).sum();
                (q[k] / qmax).powf(beta) / s
            }
            Heuristic::Max => {
                // the largest takes all; an exact tie is shared, so the weights sum to one
                let qmax = q.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
                if q[k] < qmax {
                    0.0
                } else {
                    1.0 / q.iter().filter(|&&x| x == qmax).count() as f32
                }
            }
        }
    }

    /// Two-technique form: weight of the technique with `q_a` against one with `q_b`
    /// (the same as `weight(0, &[q_a, q_b], beta)`). An exact tie under `max` gives 1/2 to
    /// each, so the weights of the two techniques, computed separately, still sum to one.
    #[inline]
    pub fn weight2(self, q_a: f32, q_b: f32, beta: f32) -> f32 {
        match self {
            Heuristic::Average => 0.5,
            Heuristic::Balance => {
                let s = q_a + q_b;
                if s > 0.0 {
                    q_a / s
                } else {
                    0.0
                }
            }
            Heuristic::Power if beta == 2.0 => {
                let (a, b) = (q_a * q_a, q_b * q_b);
                let s = a + b;
                if s > 0.0 && s.is_finite() {
                    a / s
                } else {
                    // squares that overflow or underflow: the scaled form
                    self.weight(0, &[q_a, q_b], beta)
                }
            }
            Heuristic::Power => self.weight(0, &[q_a, q_b], beta),
            Heuristic::Max => {
                if q_a > q_b {
                    1.0
                } else if q_a == q_b {
                    0.5
                } else {
                    0.0
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one() {
        let qs: [&[f32]; 6] = [&[1.0, 2.0], &[0.3, 0.3, 5.0], &[1e-20, 1e20], &[7.0], &[1e-25, 3e-25], &[2.5e30, 1e30]];
        for h in [Heuristic::Average, Heuristic::Balance, Heuristic::Power, Heuristic::Max] {
            for q in qs {
                for beta in [1.0, 2.0, 3.5] {
                    let s: f32 = (0..q.len()).map(|k| h.weight(k, q, beta)).sum();
                    assert!((s - 1.0).abs() < 1e-5, "{h:?} {q:?} {beta}: {s}");
                }
                if q.len() == 2 {
                    for beta in [1.5, 2.0, 4.0] {
                        let s = h.weight2(q[0], q[1], beta) + h.weight2(q[1], q[0], beta);
                        assert!((s - 1.0).abs() < 1e-5, "{h:?} {q:?}: weight2 sums to {s}");
                        assert!((h.weight2(q[0], q[1], beta) - h.weight(0, q, beta)).abs() < 1e-5);
                    }
                }
            }
        }
    }
}
