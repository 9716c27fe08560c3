//! The error function and its inverse, which the Beckmann microfacet distribution needs
//! (its slopes are Gaussian): `f64` versions for tables and tests, and `f32` ones for the
//! sampler, which runs once per sample and needs no more than single precision.

/// The complementary error function `erfc(x) = 1 - erf(x)`, to a relative error below
/// `1.2e-7` for every `x`: the Chebyshev-fitted form `t exp(-x² + P(t))`, `t = 1/(1 + |x|/2)`
/// (Numerical Recipes, `erfcc`), which keeps its relative accuracy in the far tail where
/// `1 - erf(x)` would cancel.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    const C: [f64; 10] =
        [-1.26551223, 1.00002368, 0.37409196, 0.09678418, -0.18628806, 0.27886807, -1.13520398, 1.48851587, -0.82215223, 0.17087277];
    let poly = C.iter().rev().fold(0.0, |acc, &c| acc * t + c);
    let r = t * (-z * z + poly).exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// The error function `erf(x) = 1 - erfc(x)`.
pub fn erf(x: f64) -> f64 {
    1.0 - erfc(x)
}

/// The inverse error function on `(-1, 1)` (`±∞` at `±1`): Giles' polynomial approximation
/// ("Approximating the erfinv function", 2010), refined by two Newton steps on [`erf`].
pub fn erfinv(y: f64) -> f64 {
    if y <= -1.0 {
        return f64::NEG_INFINITY;
    }
    if y >= 1.0 {
        return f64::INFINITY;
    }
    let w = -((1.0 - y) * (1.0 + y)).ln();
    let p = if w < 5.0 {
        let w = w - 2.5;
        [
            2.810_226_36e-8,
            3.432_739_39e-7,
            -3.523_387_7e-6,
            -4.391_506_54e-6,
            2.185_808_7e-4,
            -1.253_725_03e-3,
            -4.177_681_64e-3,
            2.466_407_27e-1,
            1.501_409_41,
        ]
        .iter()
        .fold(0.0, |acc, &c| acc * w + c)
    } else {
        let w = w.sqrt() - 3.0;
        [
            -2.002_142_57e-4,
            1.009_505_58e-4,
            1.349_343_22e-3,
            -3.673_428_44e-3,
            5.739_507_73e-3,
            -7.622_461_3e-3,
            9.438_870_47e-3,
            1.001_674_06,
            2.832_976_82,
        ]
        .iter()
        .fold(0.0, |acc, &c| acc * w + c)
    };
    let mut x = p * y;
    // Newton on erf(x) = y, whose derivative is 2/√π exp(-x²)
    for _ in 0..2 {
        let d = std::f64::consts::FRAC_2_SQRT_PI * (-x * x).exp();
        if d > 0.0 {
            x -= (erf(x) - y) / d;
        }
    }
    x
}

/// [`erfc`] in single precision: the same fit, evaluated in `f32` (relative error below
/// `4e-7 (1 + x²)`, from the rounding of the exponent `-x² + P`; for `x < 0` the result
/// `2 - erfc(|x|)` keeps only absolute accuracy).
#[inline]
pub fn erfc_f32(x: f32) -> f32 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    const C: [f32; 10] = [
        -1.265_512_2,
        1.000_023_7,
        0.374_091_96,
        0.096_784_18,
        -0.186_288_06,
        0.278_868_07,
        -1.135_204,
        1.488_515_9,
        -0.822_152_23,
        0.170_872_77,
    ];
    let poly = C.iter().rev().fold(0.0, |acc, &c| acc * t + c);
    let r = t * (-z * z + poly).exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// The inverse error function in single precision: Giles' polynomials alone, which were
/// fitted for `f32` (absolute error below `1e-6` on `(-1, 1)`; `±∞` at `±1`).
#[inline]
pub fn erfinv_f32(y: f32) -> f32 {
    if y <= -1.0 {
        return f32::NEG_INFINITY;
    }
    if y >= 1.0 {
        return f32::INFINITY;
    }
    let w = -((1.0 - y) * (1.0 + y)).ln();
    let p = if w < 5.0 {
        let w = w - 2.5;
        [
            2.810_226_4e-8f32,
            3.432_739_4e-7,
            -3.523_387_7e-6,
            -4.391_506_5e-6,
            2.185_808_7e-4,
            -1.253_725e-3,
            -4.177_681_6e-3,
            0.246_640_73,
            1.501_409_4,
        ]
        .iter()
        .fold(0.0, |acc, &c| acc * w + c)
    } else {
        let w = w.sqrt() - 3.0;
        [
            -2.002_142_6e-4f32,
            1.009_505_6e-4,
            1.349_343_2e-3,
            -3.673_428_4e-3,
            5.739_507_7e-3,
            -7.622_461e-3,
            9.438_870_5e-3,
            1.001_674,
            2.832_976_8,
        ]
        .iter()
        .fold(0.0, |acc, &c| acc * w + c)
    };
    p * y
}

/// The nodes and weights of the `n`-point Gauss–Legendre rule on `[-1, 1]` (exact for
/// polynomials of degree `2n - 1`): the roots of the Legendre polynomial `P_n`, found by
/// Newton's method from Tricomi's estimate `cos(π (i - 1/4) / (n + 1/2))`, with the weights
/// `2 / ((1 - x²) P_n'(x)²)`. In ascending order of the node.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 1..=n {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            // (p1, p0) = (P_n, P_{n-1}), also for n = 1
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let step = p1 / dp;
            x -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out.reverse();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_matches_known_values() {
        // erf(0.5), erf(1), erf(2) and erfc(3), erfc(5) to 10 digits
        for (x, v) in [(0.5, 0.520_499_877_8), (1.0, 0.842_700_792_9), (2.0, 0.995_322_265_0)] {
            assert!((erf(x) - v).abs() < 2e-7, "erf({x}) = {}", erf(x));
            assert!((erf(-x) + v).abs() < 2e-7);
        }
        for (x, v) in [(3.0, 2.209_049_699_9e-5), (5.0, 1.537_459_794_4e-12)] {
            assert!((erfc(x) / v - 1.0).abs() < 2e-7, "erfc({x}) = {}", erfc(x));
        }
        assert!((erfc(0.0) - 1.0).abs() < 2e-7);
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1usize, 2, 5, 32, 128] {
            let rule = gauss_legendre(n);
            assert_eq!(rule.len(), n);
            assert!((rule.iter().map(|r| r.1).sum::<f64>() - 2.0).abs() < 1e-12, "n = {n}");
            // ∫ x^k over [-1, 1] = 2/(k+1) for even k, exact up to degree 2n - 1
            for k in (0..2 * n).step_by(2).take(20) {
                let q: f64 = rule.iter().map(|&(x, w)| w * x.powi(k as i32)).sum();
                assert!((q - 2.0 / (k as f64 + 1.0)).abs() < 1e-12, "n = {n}, k = {k}: {q}");
            }
            assert!(rule.windows(2).all(|w| w[0].0 < w[1].0));
        }
    }

    #[test]
    fn erfinv_inverts_erf() {
        for i in -999..=999 {
            let y = i as f64 / 1000.0;
            let x = erfinv(y);
            assert!((erf(x) - y).abs() < 1e-9 * (1.0 + 1.0 / (1.0 - y.abs())), "erf(erfinv({y})) = {}", erf(x));
        }
        assert!(erfinv(0.0).abs() < 1e-7);
        assert_eq!(erfinv(1.0), f64::INFINITY);
    }

    #[test]
    fn single_precision_versions_agree_with_double() {
        for i in -4000..=4000 {
            let x = i as f64 / 500.0;
            let (a, b) = (erfc_f32(x as f32) as f64, erfc(x));
            // relative for x ≥ 0 (the far tail included), absolute (of 2) below
            let tol = if x >= 0.0 { 4e-7 * (1.0 + x * x) * b } else { 1e-6 };
            assert!((a - b).abs() <= tol, "erfc({x}): {a} against {b}");
        }
        for i in -9999..=9999 {
            let y = i as f64 / 10000.0;
            let (a, b) = (erfinv_f32(y as f32) as f64, erfinv(y as f32 as f64));
            assert!((a - b).abs() <= 1e-6 * (1.0 + b.abs()), "erfinv({y}): {a} against {b}");
        }
        assert_eq!(erfinv_f32(1.0), f32::INFINITY);
    }
}
