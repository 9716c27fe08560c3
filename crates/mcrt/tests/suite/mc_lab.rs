//! The 1-D Monte Carlo lab (`mcrt::mc`): densities, estimators and their exact moments.
//!
//! Every random test has a fixed seed, so it always passes or always fails; the thresholds
//! below come from the sampling distribution of the statistic tested, with the family-wise
//! false-alarm probability stated beside each, so that a correct implementation passes for
//! almost every seed and a wrong one fails by a wide margin.
//!
//! - Z-tests of the mean use the standard error from the *exact* variance (by quadrature),
//!   so they do not rely on the empirical variance being right.
//! - The empirical variance is tested against the exact one with the standard deviation of
//!   the sample variance, `Var[s²] ≈ (μ₄ − σ⁴)/n`, where the fourth central moment `μ₄` is also
//!   computed exactly.

use mcrt::mc::stats::{integrate, ks_critical, ks_statistic, sidak, z_two_sided};
use mcrt::mc::{analytic, estimate, mis_weights, Density, Estimate, Estimator, Integrand, MisParams, Moments};
use mcrt::sampling::mis::Heuristic;
use mcrt::sampling::Pcg32;
use rayon::prelude::*;
use std::sync::OnceLock;

/// Samples per estimator in the z-tests: at `10⁶` the standard error is 0.03–0.5 % of `∫f`
/// on every case here, and one run takes about 0.1 s.
const SAMPLES: u64 = 1_000_000;
/// The z threshold of the mean and variance tests (see [`check_z_threshold`]).
const Z: f64 = 4.5;
/// The family-wise false-alarm probability that the threshold [`Z`] must at least give.
const ALPHA_FAMILY: f64 = 1e-3;

const HEURISTICS: [Heuristic; 4] = [Heuristic::Average, Heuristic::Balance, Heuristic::Power, Heuristic::Max];

/// The (integrand, MIS parameters) cases: each built-in with one sample per technique, and
/// `bimodal` with unequal counts and β = 3, which tests the `1/nᵢ` factors, `cᵢ = nᵢ/Σn`
/// and the exponent.
fn cases() -> Vec<(Integrand, MisParams)> {
    let mut v: Vec<(Integrand, MisParams)> = Integrand::builtins().into_iter().map(|ig| (ig, MisParams::default())).collect();
    v.push((Integrand::builtin("bimodal").unwrap(), MisParams { n1: 3, n2: 1, beta: 3.0 }));
    v
}

/// One estimator run on one case, with its exact moments.
struct Run {
    ig: Integrand,
    params: MisParams,
    r: Estimate,
    mo: Moments,
}

impl Run {
    fn what(&self) -> String {
        format!("{} {} (n1={}, n2={}, beta={})", self.ig.name, self.r.estimator.name(), self.params.n1, self.params.n2, self.params.beta)
    }
}

/// Every estimator on every case, [`SAMPLES`] samples each, seed 7: computed once (in
/// parallel) and shared by the tests of the mean and of the variance.
fn runs() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        // the extra cases differ in n1, n2 and β only, which the single techniques ignore
        let mis = |p: &MisParams, e: &Estimator| *p == MisParams::default() || matches!(e, Estimator::Mis(_) | Estimator::OneSample(_));
        let jobs: Vec<(Integrand, MisParams, Estimator)> = cases()
            .into_iter()
            .flat_map(|(ig, p)| Estimator::ALL.into_iter().filter(move |e| mis(&p, e)).map(move |e| (ig.clone(), p, e)))
            .collect();
        jobs.into_par_iter()
            .map(|(ig, params, est)| {
                let r = estimate(est, &ig, &params, SAMPLES, 7).unwrap();
                let mo = analytic(est, &ig, &params).unwrap();
                Run { ig, params, r, mo }
            })
            .collect()
    })
}

/// Every density the built-ins use, and a few more at the edges of their parameter ranges.
fn densities() -> Vec<Density> {
    let mut v: Vec<Density> = Integrand::builtins().iter().flat_map(|ig| [ig.p1, ig.p2]).collect();
    v.extend([
        Density::linear(-1.0).unwrap(),
        Density::linear(1.0).unwrap(),
        Density::laplace(0.0, 0.1).unwrap(),
        Density::laplace(1.0, 2.0).unwrap(),
        Density::cauchy(1.0, 0.05).unwrap(),
        Density::power(0.5).unwrap(),
        Density::step(0.9, 0.1).unwrap(),
    ]);
    v
}

/// `Z` is at least the Šidák-corrected two-sided threshold for `m` tests at family-wise level
/// [`ALPHA_FAMILY`], so a correct implementation fails one of the `m` tests with probability
/// below `ALPHA_FAMILY` (at Z = 4.5 each test has level 6.8e-6, so the 41 runs of [`runs`] give 2.8e-4).
fn check_z_threshold(m: usize) {
    let z_sidak = z_two_sided(sidak(ALPHA_FAMILY, m));
    assert!(Z >= z_sidak, "Z = {Z} is below the Šidák threshold {z_sidak} for {m} tests");
}

#[test]
fn densities_integrate_to_one_and_cdfs_integrate_the_pdfs() {
    // Quadrature (adaptive Gauss–Kronrod, cut at the kink) is accurate to ~1e-12 on these
    // smooth pieces; a wrong normalisation constant or a CDF that is not ∫ p is off by far
    // more than 1e-9.
    for d in densities() {
        let kinks: Vec<f64> = d.kink().into_iter().collect();
        let total = integrate(|x| d.pdf(x), &kinks);
        assert!((total - 1.0).abs() < 1e-9, "{}: ∫ p = {total}", d.label());
        for i in 1..20 {
            let x = i as f64 / 20.0;
            let mut b = kinks.clone();
            b.push(x);
            let want = integrate(|t| if t < x { d.pdf(t) } else { 0.0 }, &b);
            assert!((d.cdf(x) - want).abs() < 1e-9, "{}: P({x}) = {} but ∫₀ˣ p = {want}", d.label(), d.cdf(x));
        }
        assert_eq!(d.pdf(-0.1), 0.0);
        assert_eq!(d.pdf(1.1), 0.0);
    }
}

#[test]
fn samplers_follow_their_cdfs() {
    // Kolmogorov–Smirnov: D = sup |Fₙ − P| over 10⁵ samples, against the critical value of
    // the Kolmogorov distribution at level 1e-3, Šidák-corrected over the densities (so a
    // correct sampler fails with probability < 1e-3 for the whole test). The critical value is
    // about 0.0069: a sampler whose CDF is off by 1 % of the mass anywhere fails. Together
    // with the test above (P = ∫ p, ∫ p = 1) this shows that the samples follow p.
    let ds = densities();
    let n = 100_000;
    let crit = ks_critical(sidak(1e-3, ds.len()), n);
    assert!(crit < 0.01);
    let mut xs = vec![0.0; n];
    for (k, d) in ds.iter().enumerate() {
        let mut rng = Pcg32::new(2024, k as u64);
        for x in xs.iter_mut() {
            *x = d.sample(mcrt::mc::estimators::next_open01(&mut rng));
            assert!((0.0..=1.0).contains(x));
        }
        xs.sort_by(f64::total_cmp);
        let dist = ks_statistic(&xs, |x| d.cdf(x));
        assert!(dist < crit, "{}: KS distance {dist} >= critical {crit}", d.label());
    }
}

#[test]
fn every_estimator_is_unbiased() {
    // z-test: |F − ∫f| < Z se, se = √(Var/units) from the exact variance. At 10⁶ samples se
    // is 0.03–0.5 % of ∫f, so a bias of 2.5 % (a weight that does not sum to one, a pdf off by
    // a constant, c p replaced by p) fails on every estimator. Also the exact mean of each estimator
    // (∫ Σ wᵢ f by quadrature) equals ∫ f; quadrature of the f32 weights is good to ~1e-7.
    let runs = runs();
    check_z_threshold(runs.len());
    for run in runs {
        let exact = run.ig.exact();
        assert!((run.mo.mean - exact).abs() < 1e-6 * exact, "{}: exact mean {} != {exact}", run.what(), run.mo.mean);
        let se = run.mo.std_error(run.r.units);
        let err = (run.r.mean - exact).abs();
        if se == 0.0 {
            assert!(err < 1e-12 * exact, "{}: zero-variance estimate {} != {exact}", run.what(), run.r.mean);
        } else {
            assert!(err < Z * se, "{}: |{} - {exact}| = {:.2} se", run.what(), run.r.mean, err / se);
        }
    }
}

#[test]
fn empirical_variance_matches_analytic() {
    // |s² − σ²| < Z sd(s²), sd(s²) = √(μ₄/n − σ⁴ (n−3)/(n(n−1))) with μ₄ exact; s² is a mean
    // of 10⁶ terms, near normal. The relative tolerance Z sd(s²)/σ² is at most ~5 % here
    // (bounded below), while a wrong variance formula (a missing 1/nᵢ or cᵢ, a weight squared
    // or not) is off by 25 % or more on these cases, so it cannot pass by accident.
    let runs = runs();
    check_z_threshold(runs.len());
    let mut worst_tol: f64 = 0.0;
    for run in runs {
        let (mo, r) = (&run.mo, &run.r);
        if mo.variance == 0.0 {
            continue; // the zero-variance case has its own test
        }
        let sd = mo.variance_std_dev(r.units);
        worst_tol = worst_tol.max(Z * sd / mo.variance);
        let d = (r.unit_variance - mo.variance).abs();
        assert!(d < Z * sd, "{}: empirical {} vs exact {} ({:.2} sd)", run.what(), r.unit_variance, mo.variance, d / sd);
    }
    assert!(worst_tol < 0.08, "the variance test is too loose to mean anything: {worst_tol}");
}

#[test]
fn importance_sampling_by_f_over_its_integral_has_zero_variance() {
    // f = x³, p1 = 4x³ = f / ∫f: every sample is f/p1 = 1/4 exactly (the same x³ is computed
    // in f and p1, and the factor 4 is exact), so the estimate is exact and the variance 0.
    let ig = Integrand::builtin("power").unwrap();
    let params = MisParams::default();
    let r = estimate(Estimator::P1, &ig, &params, SAMPLES, 3).unwrap();
    assert!(r.unit_variance <= 1e-30, "variance {}", r.unit_variance);
    assert!((r.mean - 0.25).abs() < 1e-15, "estimate {}", r.mean);
    let mo = analytic(Estimator::P1, &ig, &params).unwrap();
    assert!(mo.variance.abs() < 1e-15, "exact variance {}", mo.variance);
    // the other estimators of the same integrand do have variance
    let u = estimate(Estimator::Uniform, &ig, &params, SAMPLES, 3).unwrap();
    assert!(u.unit_variance > 0.05);
}

#[test]
fn mis_weights_sum_to_one() {
    // At 10⁴+1 points of every integrand, for several (n1, n2, β): w1 + w2 = 1 up to f32
    // rounding wherever a density is positive, each weight in [0, 1], and max is 0 or 1.
    for ig in Integrand::builtins() {
        for (n1, n2, beta) in [(1, 1, 2.0), (3, 1, 2.0), (1, 5, 3.0), (2, 2, 1.0), (1, 1, 0.5)] {
            let params = MisParams { n1, n2, beta };
            for i in 0..=10_000 {
                let x = i as f64 / 10_000.0;
                let (p1, p2) = (ig.p1.pdf(x), ig.p2.pdf(x));
                if p1 == 0.0 && p2 == 0.0 {
                    continue;
                }
                for h in HEURISTICS {
                    let w = mis_weights(h, &params, p1, p2);
                    assert!((w[0] + w[1] - 1.0).abs() < 1e-6, "{} {h:?} {params:?} x={x}: {w:?}", ig.name);
                    assert!(w.iter().all(|&v| (0.0..=1.0).contains(&v)));
                    if h == Heuristic::Max {
                        assert!(w[0] == 0.0 || w[0] == 1.0);
                    }
                }
            }
        }
    }
}

#[test]
fn balance_is_near_optimal_and_average_is_bad() {
    // On `bimodal` each technique is bad somewhere (exact per-sample variances ≈ 3.5 for p2,
    // 33 for p1). Veach's theorem 9.2: for the multi-sample estimator (one round),
    // Var[balance] ≤ Var[any weights] + (1/min nᵢ − 1/Σ nᵢ) F². Using only p1's samples
    // (w1 = 1) is one such choice, with round variance Var[f/p1] / n1; so is using only p2's.
    // These are exact (quadrature) inequalities, the empirical ones have margins of more than
    // 10 standard deviations.
    for params in [MisParams::default(), MisParams { n1: 3, n2: 1, beta: 2.0 }] {
        let ig = Integrand::builtin("bimodal").unwrap();
        let f = ig.exact();
        let var = |e: Estimator| analytic(e, &ig, &params).unwrap();
        let bal = var(Estimator::Mis(Heuristic::Balance));
        let slack = (1.0 / params.n1.min(params.n2) as f64 - 1.0 / (params.n1 + params.n2) as f64) * f * f;
        for h in HEURISTICS {
            assert!(bal.variance <= var(Estimator::Mis(h)).variance + slack, "{params:?}: balance vs {h:?}");
        }
        let (v1, v2) = (var(Estimator::P1), var(Estimator::P2));
        assert!(bal.variance <= v1.variance / params.n1 as f64 + slack);
        assert!(bal.variance <= v2.variance / params.n2 as f64 + slack);
        // per sample, balance beats both techniques here, and average is far worse than balance
        let worse = v1.variance_per_sample().max(v2.variance_per_sample());
        let better = v1.variance_per_sample().min(v2.variance_per_sample());
        assert!(bal.variance_per_sample() < better);
        let avg = var(Estimator::Mis(Heuristic::Average));
        assert!(avg.variance_per_sample() > 10.0 * bal.variance_per_sample());
        // multi-sample balance is never worse than one-sample balance (Cauchy–Schwarz)
        assert!(bal.variance_per_sample() <= var(Estimator::OneSample(Heuristic::Balance)).variance_per_sample());

        // the same orderings, measured
        let run = |e: Estimator| estimate(e, &ig, &params, SAMPLES, 5).unwrap().variance_per_sample();
        let bal_emp = run(Estimator::Mis(Heuristic::Balance));
        assert!(bal_emp < worse / 2.0 && bal_emp < run(Estimator::P1) && bal_emp < run(Estimator::P2));
        assert!(run(Estimator::Mis(Heuristic::Average)) > 10.0 * bal_emp);
    }
}

#[test]
fn one_sample_and_multi_sample_mis_agree() {
    // For each heuristic and case: the multi-sample and the one-sample estimates are both
    // within Z se of the exact value (se from the exact variance; also part of the test of
    // every estimator) and within Z √(se₁² + se₂²) of each other. Šidák over the 3
    // comparisons × 4 heuristics × 4 cases.
    let runs = runs();
    let cases = cases();
    check_z_threshold(3 * HEURISTICS.len() * cases.len());
    for (ig, params) in &cases {
        let exact = ig.exact();
        for h in HEURISTICS {
            let find =
                |e: Estimator| runs.iter().find(|r| r.ig == *ig && r.params == *params && r.r.estimator == e).expect("every case is run");
            let (multi, one) = (find(Estimator::Mis(h)), find(Estimator::OneSample(h)));
            let (se_m, se_o) = (multi.mo.std_error(multi.r.units), one.mo.std_error(one.r.units));
            assert!((multi.r.mean - exact).abs() < Z * se_m, "{}", multi.what());
            assert!((one.r.mean - exact).abs() < Z * se_o, "{}", one.what());
            let d = (multi.r.mean - one.r.mean).abs();
            assert!(d < Z * se_m.hypot(se_o), "{} {h:?}: multi {} vs one-sample {}", ig.name, multi.r.mean, one.r.mean);
        }
    }
}

#[test]
fn runs_are_deterministic_and_checked() {
    let ig = Integrand::builtin("step").unwrap();
    let params = MisParams::default();
    let a = estimate(Estimator::OneSample(Heuristic::Power), &ig, &params, 10_000, 42).unwrap();
    let b = estimate(Estimator::OneSample(Heuristic::Power), &ig, &params, 10_000, 42).unwrap();
    assert_eq!(a, b);
    let c = estimate(Estimator::OneSample(Heuristic::Power), &ig, &params, 10_000, 43).unwrap();
    assert_ne!(a.mean, c.mean);
    // a round of multi-sample MIS needs n1 + n2 samples; the remainder is not drawn
    let p = MisParams { n1: 2, n2: 3, beta: 2.0 };
    assert!(estimate(Estimator::Mis(Heuristic::Balance), &ig, &p, 4, 0).is_err());
    let r = estimate(Estimator::Mis(Heuristic::Balance), &ig, &p, 12, 0).unwrap();
    assert_eq!((r.units, r.samples()), (2, 10));
    assert!(estimate(Estimator::P1, &ig, &MisParams { n1: 0, n2: 1, beta: 2.0 }, 10, 0).is_err());
    for e in Estimator::ALL {
        assert_eq!(Estimator::parse(&e.name()), Some(e));
    }
}
