//! Statistics for the lab: a running mean and variance, adaptive quadrature for the analytic
//! moments, and the critical values the tests compare against.
//!
//! - [`Welford`]: mean `F = (1/N) Σ Yᵢ` and unbiased variance `s² = Σ (Yᵢ − F)² / (N−1)`,
//!   updated in one pass without cancellation (Welford 1962), so a constant `Yᵢ` gives exactly 0.
//! - [`integrate`]: adaptive Gauss–Kronrod (7/15 points) between given break points.
//! - [`normal_quantile`], [`sidak`]: two-sided z thresholds with Šidák's correction
//!   `α₁ = 1 − (1 − α)^(1/m)` for `m` tests.
//! - [`ks_statistic`], [`ks_critical`]: Kolmogorov–Smirnov distance of a sample to a CDF and
//!   its critical value at level `α`.

/// Running mean and variance of a stream of values (no storage per value).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Welford {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Welford {
    #[inline]
    pub fn push(&mut self, y: f64) {
        self.n += 1;
        let d = y - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (y - self.mean);
    }

    pub fn count(&self) -> u64 {
        self.n
    }

    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// The unbiased sample variance `Σ (Yᵢ − F)² / (N−1)` (0 for fewer than two values).
    pub fn variance(&self) -> f64 {
        if self.n < 2 {
            0.0
        } else {
            self.m2 / (self.n - 1) as f64
        }
    }
}

// Gauss–Kronrod 7/15 nodes on [-1, 1] (the positive half; the last node is 0) and weights.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss weights of the 7-point rule, at the odd Kronrod nodes `XGK[1], XGK[3], XGK[5], 0`.
const WG: [f64; 4] = [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// The 15-point Kronrod estimate on `[a, b]` and its difference from the 7-point Gauss one.
fn gk15(g: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let g0 = g(c);
    let (mut k, mut gs) = (WGK[7] * g0, WG[3] * g0);
    for i in 0..7 {
        let s = g(c - h * XGK[i]) + g(c + h * XGK[i]);
        k += WGK[i] * s;
        if i % 2 == 1 {
            gs += WG[i / 2] * s;
        }
    }
    (k * h, (k - gs).abs() * h)
}

/// A panel of the adaptive quadrature, ordered by its error estimate.
struct Panel {
    a: f64,
    b: f64,
    value: f64,
    err: f64,
}

impl PartialEq for Panel {
    fn eq(&self, o: &Self) -> bool {
        self.err.total_cmp(&o.err).is_eq()
    }
}
impl Eq for Panel {}
impl PartialOrd for Panel {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Panel {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.err.total_cmp(&o.err)
    }
}

/// Panels the quadrature starts with between two break points.
const START_PANELS: usize = 16;
/// The most bisections one call makes: bounds its cost at about `30 · MAX_SPLITS` evaluations.
const MAX_SPLITS: usize = 2000;

/// `∫₀¹ g(x) dx` by globally adaptive Gauss–Kronrod quadrature (7/15 points): the interval is
/// cut at `breaks` (points in `(0, 1)` where `g` jumps or has a kink), each piece into 16
/// panels, and the panel with the largest error estimate is halved until the estimates add up
/// to less than `1e-10 ∫|g|` (or after [`MAX_SPLITS`] halvings: a function computed in `f32`,
/// such as an MIS weight, is only smooth to about `1e-7` of its value, and then that is the
/// accuracy). `g` must be finite on `[0, 1]`.
pub fn integrate(g: impl Fn(f64) -> f64, breaks: &[f64]) -> f64 {
    let mut pts = Vec::with_capacity(breaks.len() + 2);
    pts.push(0.0);
    pts.extend(breaks.iter().copied().filter(|&b| b > 0.0 && b < 1.0));
    pts.push(1.0);
    pts.sort_by(f64::total_cmp);
    pts.dedup();
    let mut heap = std::collections::BinaryHeap::with_capacity(pts.len() * START_PANELS + 2 * MAX_SPLITS);
    let mut scale = 0.0;
    for w in pts.windows(2) {
        for i in 0..START_PANELS {
            let a = w[0] + (w[1] - w[0]) * i as f64 / START_PANELS as f64;
            let b = w[0] + (w[1] - w[0]) * (i + 1) as f64 / START_PANELS as f64;
            let (value, err) = gk15(&g, a, b);
            scale += gk15(&|x| g(x).abs(), a, b).0;
            heap.push(Panel { a, b, value, err });
        }
    }
    let tol = 1e-10 * scale;
    let mut total_err: f64 = heap.iter().map(|p| p.err).sum();
    for _ in 0..MAX_SPLITS {
        if total_err <= tol {
            break;
        }
        let Some(p) = heap.pop() else { break };
        let m = 0.5 * (p.a + p.b);
        let (l, r) = (gk15(&g, p.a, m), gk15(&g, m, p.b));
        total_err += l.1 + r.1 - p.err;
        heap.push(Panel { a: p.a, b: m, value: l.0, err: l.1 });
        heap.push(Panel { a: m, b: p.b, value: r.0, err: r.1 });
    }
    heap.iter().map(|p| p.value).sum()
}

/// The standard normal quantile `Φ⁻¹(p)`, `0 < p < 1` (Acklam's rational approximation,
/// relative error below `1.2e-9`).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] =
        [-3.969683028665376e1, 2.209460984245205e2, -2.759285104469687e2, 1.38357751867269e2, -3.066479806614716e1, 2.506628277459239];
    const B: [f64; 5] = [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] =
        [-7.784894002430293e-3, -3.223964580411365e-1, -2.400758277161838, -2.549732539343734, 4.374664141464968, 2.938163982698783];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    const LOW: f64 = 0.02425;
    let tail = |q: f64| {
        let r = (-2.0 * q.ln()).sqrt();
        (((((C[0] * r + C[1]) * r + C[2]) * r + C[3]) * r + C[4]) * r + C[5]) / ((((D[0] * r + D[1]) * r + D[2]) * r + D[3]) * r + 1.0)
    };
    if p < LOW {
        tail(p)
    } else if p > 1.0 - LOW {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// The per-test level that keeps the family-wise level at `alpha` over `m` independent tests
/// (Šidák): `1 − (1 − α)^(1/m)`.
pub fn sidak(alpha: f64, m: usize) -> f64 {
    -((-alpha).ln_1p() / m.max(1) as f64).exp_m1()
}

/// The two-sided z threshold of level `alpha`: `P(|Z| > z) = α` for a standard normal `Z`.
pub fn z_two_sided(alpha: f64) -> f64 {
    normal_quantile(1.0 - 0.5 * alpha)
}

/// The Kolmogorov–Smirnov statistic `D = sup |Fₙ(x) − P(x)|` of `sorted` (ascending) against
/// the CDF `cdf`.
pub fn ks_statistic(sorted: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let n = sorted.len() as f64;
    sorted.iter().enumerate().fold(0.0f64, |d, (i, &x)| {
        let p = cdf(x);
        d.max(p - i as f64 / n).max((i + 1) as f64 / n - p)
    })
}

/// The Kolmogorov distribution's tail `P(K > t) = 2 Σ_{k≥1} (−1)^(k−1) e^(−2k²t²)`.
pub fn kolmogorov_sf(t: f64) -> f64 {
    if t < 0.2 {
        return 1.0;
    }
    let s: f64 = (1..=100u32)
        .map(|k| {
            let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
            let k = k as f64;
            sign * (-2.0 * k * k * t * t).exp()
        })
        .sum();
    (2.0 * s).clamp(0.0, 1.0)
}

/// The critical value of `D` for `n` samples at level `alpha`: the `t` with
/// `P(K > t) = α`, divided by Stephens' `√n + 0.12 + 0.11/√n` (accurate for `n ≥ 35`).
pub fn ks_critical(alpha: f64, n: usize) -> f64 {
    let (mut lo, mut hi) = (0.2f64, 10.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if kolmogorov_sf(mid) > alpha {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let sn = (n as f64).sqrt();
    0.5 * (lo + hi) / (sn + 0.12 + 0.11 / sn)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_two_pass() {
        let ys = [1.0, 4.0, 2.5, -3.0, 7.25];
        let mut w = Welford::default();
        ys.iter().for_each(|&y| w.push(y));
        let m = ys.iter().sum::<f64>() / 5.0;
        let v = ys.iter().map(|y| (y - m) * (y - m)).sum::<f64>() / 4.0;
        assert!((w.mean() - m).abs() < 1e-14 && (w.variance() - v).abs() < 1e-13);
        let mut c = Welford::default();
        (0..1000).for_each(|_| c.push(0.1));
        assert_eq!(c.variance(), 0.0);
    }

    #[test]
    fn quadrature_is_exact_enough() {
        let pi = std::f64::consts::PI;
        // a narrow Lorentzian: ∫₀¹ 1/(1+((x−0.3)/0.001)²) = 0.001 (atan 700 + atan 300)
        let want = 0.001 * (700f64.atan() + 300f64.atan());
        let got = integrate(|x| 1.0 / (1.0 + ((x - 0.3) / 0.001).powi(2)), &[]);
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
        // a jump at a break point and a kink at another
        let got = integrate(|x| if x < 0.37 { 2.0 } else { (x - 0.37).abs() + (x - 0.8).abs() }, &[0.37, 0.8]);
        let want = 0.74 + (0.63f64.powi(2) + 0.43f64.powi(2) + 0.2f64.powi(2)) / 2.0;
        assert!((got - want).abs() < 1e-13, "{got} vs {want}");
        assert!((integrate(|x| (pi * x).sin(), &[]) - 2.0 / pi).abs() < 1e-15);
    }

    #[test]
    fn quantiles_and_critical_values() {
        assert!((z_two_sided(0.05) - 1.959_963_985).abs() < 1e-8);
        assert!((normal_quantile(1e-6) + 4.753_424_309).abs() < 1e-8);
        assert!((sidak(0.01, 1) - 0.01).abs() < 1e-15);
        assert!((1.0 - (1.0 - sidak(0.01, 20)).powi(20) - 0.01).abs() < 1e-14);
        // the asymptotic critical values of the Kolmogorov distribution
        assert!((kolmogorov_sf(1.358_099) - 0.05).abs() < 1e-5);
        assert!((kolmogorov_sf(1.949_475) - 0.001).abs() < 1e-7);
        assert!((ks_critical(0.001, 10_000) * (100.0 + 0.12 + 0.0011) - 1.949_475).abs() < 1e-5);
    }
}
