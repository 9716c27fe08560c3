//! Microfacet distributions: the normals of a rough surface, GGX or Beckmann, isotropic or
//! anisotropic, with Smith's masking and the samplers of normals that the rough BSDFs use.
//!
//! With the roughness `α_u` along the shading frame's x axis and `α_v` along y, and a
//! microfacet normal `m` above the surface:
//!
//! ```text
//! s² = (m_x/α_u)² + (m_y/α_v)²   (= tan² θ_m in the unit-roughness configuration, times cos² θ_m)
//! GGX:       D(m) = 1 / (π α_u α_v (s² + m_z²)²)
//! Beckmann:  D(m) = exp(-s²/m_z²) / (π α_u α_v m_z⁴)
//! ```
//!
//! both normalised as `∫ D(m) cos θ_m dω_m = 1`. Smith's masking of a direction `v`, with
//! `a² = m_z² / ((α_u v_x)² + (α_v v_y)²)` the squared cotangent of `v` in its azimuth's
//! roughness, is `G1 = 1 / (1 + Λ)`:
//!
//! ```text
//! GGX:       Λ = (sqrt(1 + 1/a²) - 1) / 2,  i.e. G1 = 2 / (1 + sqrt(1 + 1/a²))
//! Beckmann:  Λ = (erf(a) - 1)/2 + exp(-a²) / (2 a √π)
//! ```
//!
//! and `G1(v, m) = 0` when `v` sees the back of `m` (`(v·m) v_z ≤ 0`). The BSDFs use the
//! separable `G = G1(ωo, m) G1(ωi, m)`, and, as Mitsuba 3 does, Walter et al.'s rational fit
//! of the Beckmann `G1`, `(3.535 a + 2.181 a²) / (1 + 2.276 a + 2.577 a²)` for `a < 1.6` and 1
//! beyond (at most 0.31% from the exact value, near grazing), so that their values are
//! Mitsuba's.
//!
//! **Sampling** ([`Microfacet::sample`]) draws `m` from one of two densities, per unit solid
//! angle of `m`, which [`Microfacet::pdf`] returns:
//! - all normals, `p(m) = D(m) cos θ_m` (`sample_visible = false`): unit-roughness slopes of
//!   radius `sqrt(u/(1-u))` (GGX) or `sqrt(-ln(1-u))` (Beckmann) at a uniform azimuth,
//!   stretched by `(α_u, α_v)`;
//! - the normals visible from `ωo`, `p(m) = G1(ωo) max(0, ωo·m) D(m) / cos θ_o` (the default):
//!   for GGX, Heitz's 2018 construction (stretch `ωo` to unit roughness, sample the projected
//!   hemisphere, unstretch); for Beckmann, the slopes of the unit-roughness configuration
//!   (Heitz and d'Eon 2014): with `μ` the cotangent of the stretched `ωo`, the slope along its
//!   azimuth has the density `∝ (μ - x) exp(-x²)` on `x < μ`, whose CDF
//!   `μ √π/2 erfc(-x) + exp(-x²)/2` is inverted by safeguarded Newton steps on its logarithm
//!   (in `f32`, to a relative error of the CDF of 1e-6: three steps on average), and the
//!   slope across it is Gaussian, `erfinv(2u - 1)`.
//!
//!   The visible density uses the *exact* `G1(ωo)` (for Beckmann, with `erf`): it is the
//!   density the sampler draws, so the sample weights stay unbiased; it differs from
//!   Mitsuba's pdf (which takes the rational fit) by at most 0.31%, near grazing.

use crate::math::special::{erfc_f32, erfinv_f32};
use crate::math::{Vec2, Vec3};
use crate::sampling::warp::sin_cos_2pi;
use std::f32::consts::FRAC_1_PI;

/// The shape of the distribution of normals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distribution {
    Ggx,
    Beckmann,
}

crate::names::name_table!(Distribution { Ggx => "ggx", Beckmann => "beckmann" });

/// A distribution of microfacet normals (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    pub distribution: Distribution,
    /// The roughness along the shading frame's x axis.
    pub alpha_u: f32,
    /// The roughness along its y axis.
    pub alpha_v: f32,
    /// Sample the normals visible from `ωo` (true) or all of them by `D cos θ_m`.
    pub sample_visible: bool,
}

impl Microfacet {
    /// An isotropic distribution sampled by its visible normals.
    pub fn isotropic(distribution: Distribution, alpha: f32) -> Microfacet {
        Microfacet { distribution, alpha_u: alpha, alpha_v: alpha, sample_visible: true }
    }

    /// The distribution of normals `D(m)` (0 below the surface).
    #[inline]
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let (x, y) = (m.x / self.alpha_u, m.y / self.alpha_v);
        let (s2, z2) = (x * x + y * y, m.z * m.z);
        let norm = FRAC_1_PI / (self.alpha_u * self.alpha_v);
        match self.distribution {
            Distribution::Ggx => {
                let t = s2 + z2;
                norm / (t * t)
            }
            Distribution::Beckmann => norm * (-s2 / z2).exp() / (z2 * z2),
        }
    }

    /// `1/a²`, the squared tangent of `v` in its azimuth's roughness.
    #[inline]
    fn alpha2_tan2(&self, v: Vec3) -> f32 {
        let (x, y) = (self.alpha_u * v.x, self.alpha_v * v.y);
        (x * x + y * y) / (v.z * v.z)
    }

    /// Smith's masking `G1(v, m)` as the BSDFs evaluate it (Beckmann by the rational fit);
    /// 0 when `v` sees the back of `m`.
    #[inline]
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let t2 = self.alpha2_tan2(v);
        match self.distribution {
            Distribution::Ggx => 2.0 / (1.0 + (1.0 + t2).sqrt()),
            Distribution::Beckmann => {
                let a = 1.0 / t2.sqrt();
                if a >= 1.6 {
                    1.0
                } else {
                    (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
                }
            }
        }
    }

    /// The separable shadowing-masking `G1(ωo, m) G1(ωi, m)`.
    #[inline]
    pub fn g(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        self.g1(wo, m) * self.g1(wi, m)
    }

    /// The exact `G1(v)` of a direction above the surface (for Beckmann from `erf`), which
    /// the visible-normal density needs.
    #[inline]
    fn g1_exact(&self, v: Vec3) -> f32 {
        match self.distribution {
            Distribution::Ggx => 2.0 / (1.0 + (1.0 + self.alpha2_tan2(v)).sqrt()),
            Distribution::Beckmann => {
                let a = 1.0 / self.alpha2_tan2(v).sqrt();
                if a > 8.0 {
                    return 1.0;
                }
                // Λ is small where its two terms cancel; G1 = 1/(1 + Λ) needs it only to
                // absolute precision
                const SQRT_PI: f32 = 1.772_453_9;
                let lambda = 0.5 * ((-a * a).exp() / (a * SQRT_PI) - erfc_f32(a));
                1.0 / (1.0 + lambda.max(0.0))
            }
        }
    }

    /// The density per unit solid angle with which [`sample`](Self::sample) draws `m`, seen
    /// from `wo` (above the surface).
    #[inline]
    pub fn pdf(&self, wo: Vec3, m: Vec3) -> f32 {
        if self.sample_visible {
            if wo.z <= 0.0 {
                return 0.0;
            }
            self.g1_exact(wo) * wo.dot(m).max(0.0) * self.d(m) / wo.z
        } else {
            self.d(m) * m.z.max(0.0)
        }
    }

    /// The density of `wi` when `wo` (above the surface) is reflected about a normal drawn
    /// by [`sample`](Self::sample): `pdf(wo, m) / (4 wo·m)` at the half vector `m` (0 when
    /// `wo` does not face it). The callers check that both directions are above.
    #[inline]
    pub fn reflection_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let m = (wo + wi).normalize();
        let wo_m = wo.dot(m);
        if wo_m <= 0.0 {
            return 0.0;
        }
        self.pdf(wo, m) / (4.0 * wo_m)
    }

    /// A microfacet normal, from `u ∈ [0, 1)²`, seen from `wo` above the surface.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Vec3 {
        if !self.sample_visible {
            let r2 = match self.distribution {
                Distribution::Ggx => u.x / (1.0 - u.x),
                Distribution::Beckmann => -(1.0 - u.x).ln(),
            };
            let (s, c) = sin_cos_2pi(u.y);
            let r = r2.sqrt();
            return self.unstretch(r * c, r * s);
        }
        match self.distribution {
            Distribution::Ggx => self.sample_ggx_visible(wo, u),
            Distribution::Beckmann => self.sample_beckmann_visible(wo, u),
        }
    }

    /// The normal of unit-roughness slopes `(x, y)`, stretched to the distribution's
    /// roughness.
    #[inline]
    fn unstretch(&self, x: f32, y: f32) -> Vec3 {
        Vec3::new(-self.alpha_u * x, -self.alpha_v * y, 1.0).normalize()
    }

    /// Heitz 2018: a uniform point of the unit disk, its half away from `wo` squeezed to the
    /// part of the hemisphere `wo` sees, lifted onto the hemisphere and unstretched.
    #[inline]
    fn sample_ggx_visible(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let v = Vec3::new(self.alpha_u * wo.x, self.alpha_v * wo.y, wo.z).normalize();
        let len2 = v.x * v.x + v.y * v.y;
        let t1 = if len2 > 0.0 { Vec3::new(-v.y, v.x, 0.0) / len2.sqrt() } else { Vec3::X };
        let t2 = v.cross(t1);
        let r = u.x.sqrt();
        let (s, c) = sin_cos_2pi(u.y);
        let p1 = r * c;
        let mut p2 = r * s;
        let blend = 0.5 * (1.0 + v.z);
        p2 = (1.0 - blend) * (1.0 - p1 * p1).max(0.0).sqrt() + blend * p2;
        let pz = (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
        let n = t1 * p1 + t2 * p2 + v * pz;
        Vec3::new(self.alpha_u * n.x, self.alpha_v * n.y, n.z.max(0.0)).normalize()
    }

    /// `f(i, j, n)` for the visible Beckmann normal `n` that [`Self::sample`] gives for the
    /// numbers `(xs[i], ys[j])`, bit for bit, with one slope inversion per `x` and one per
    /// `y` (the slopes of the unit-roughness configuration are independent): for tables
    /// integrated over the square.
    pub fn beckmann_visible_grid(&self, wo: Vec3, xs: &[f32], ys: &[f32], mut f: impl FnMut(usize, usize, Vec3)) {
        let v = Vec3::new(self.alpha_u * wo.x, self.alpha_v * wo.y, wo.z).normalize();
        let sin_t = (v.x * v.x + v.y * v.y).sqrt();
        let (cos_p, sin_p) = if sin_t > 0.0 { (v.x / sin_t, v.y / sin_t) } else { (1.0, 0.0) };
        let sy: Vec<f32> = ys.iter().map(|&y| erfinv_f32(2.0 * y - 1.0)).collect();
        for (i, &x) in xs.iter().enumerate() {
            let sx = if sin_t > 0.0 { beckmann_visible_slope(v.z / sin_t, x) } else { erfinv_f32(2.0 * x - 1.0) };
            for (j, &sy) in sy.iter().enumerate() {
                f(i, j, self.unstretch(cos_p * sx - sin_p * sy, sin_p * sx + cos_p * sy));
            }
        }
    }

    /// Beckmann's visible slopes in the unit-roughness configuration, turned to the azimuth
    /// of the stretched `wo` and unstretched (module docs).
    fn sample_beckmann_visible(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let v = Vec3::new(self.alpha_u * wo.x, self.alpha_v * wo.y, wo.z).normalize();
        let sin_t = (v.x * v.x + v.y * v.y).sqrt();
        let (cos_p, sin_p) = if sin_t > 0.0 { (v.x / sin_t, v.y / sin_t) } else { (1.0, 0.0) };
        let sy = erfinv_f32(2.0 * u.y - 1.0);
        let sx = if sin_t > 0.0 { beckmann_visible_slope(v.z / sin_t, u.x) } else { erfinv_f32(2.0 * u.x - 1.0) };
        self.unstretch(cos_p * sx - sin_p * sy, sin_p * sx + cos_p * sy)
    }
}

/// The slope `x < μ` with `F(x) = u F(μ)`, where `F(x) = μ √π/2 erfc(-x) + exp(-x²)/2` is the
/// unnormalised CDF of the visible Beckmann slopes `(μ - x) exp(-x²)` at unit roughness
/// (`μ ≥ 0`).
///
/// Newton's method on `ln F(x) - ln(u F(μ))`, whose derivative is `(μ - x) exp(-x²) / F`,
/// converges in the Gaussian left tail, where Newton on `F` itself crawls; every step keeps
/// a bracket and falls back to bisection when it would leave it. It starts from a blend of
/// the two closed forms, `-sqrt(-ln u)` at `μ = 0` and the Gaussian quantile as `μ → ∞`,
/// and stops when the CDF is matched to a relative 1e-6 (or the step is below 1e-5).
fn beckmann_visible_slope(mu: f32, u: f32) -> f32 {
    const HALF_SQRT_PI: f32 = 0.886_226_9;
    let cdf = |x: f32, e: f32| mu * HALF_SQRT_PI * erfc_f32(-x) + 0.5 * e;
    // the mass below -9 or above 9 is below exp(-81)
    let (mut lo, mut hi) = (-9.0f32, mu.min(9.0));
    let ln_target = u.ln() + cdf(hi, (-hi * hi).exp()).ln();
    let w = mu / (1.0 + mu);
    let mut x = (1.0 - w) * -(-u.ln()).sqrt() + w * erfinv_f32(2.0 * u - 1.0).min(mu);
    if !(x > lo && x < hi) {
        x = 0.5 * (lo + hi);
    }
    for _ in 0..32 {
        let e = (-x * x).exp();
        let f = cdf(x, e);
        let r = f.ln() - ln_target;
        if r.abs() <= 1e-6 {
            return x;
        }
        if r > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let d = (mu - x) * e;
        let mut next = if d > 0.0 { x - r * f / d } else { f32::NAN };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - x).abs() <= 1e-5 * (1.0 + x.abs()) || hi - lo <= 1e-5 {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    fn cases() -> Vec<Microfacet> {
        let mut v = Vec::new();
        for distribution in [Distribution::Ggx, Distribution::Beckmann] {
            for (au, av) in [(0.3, 0.3), (0.05, 0.4), (0.7, 0.2)] {
                v.push(Microfacet { distribution, alpha_u: au, alpha_v: av, sample_visible: true });
            }
        }
        v
    }

    #[test]
    fn limits_at_the_normal() {
        for m in cases() {
            assert!((m.d(Vec3::Z) - 1.0 / (PI * m.alpha_u * m.alpha_v)).abs() < 1e-3 * m.d(Vec3::Z), "{m:?}");
            assert_eq!(m.g1(Vec3::Z, Vec3::Z), 1.0);
            assert!((m.g1_exact(Vec3::Z) - 1.0).abs() < 1e-7);
            assert_eq!(m.d(-Vec3::Z), 0.0);
        }
    }

    /// `∫ D cos θ_m dω = 1` by a midpoint rule in (cos θ, φ).
    #[test]
    fn distributions_are_normalised() {
        for m in cases() {
            let (nt, np) = (4000, 256);
            let mut sum = 0.0f64;
            for i in 0..nt {
                // cos θ concentrated near 1, where narrow lobes live: cos θ = 1 - t²
                let t = (i as f64 + 0.5) / nt as f64;
                let c = 1.0 - t * t;
                let dc = 2.0 * t / nt as f64;
                let s = (1.0 - c * c).max(0.0).sqrt();
                for j in 0..np {
                    let p = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / np as f64;
                    let h = Vec3::new((s * p.cos()) as f32, (s * p.sin()) as f32, c as f32);
                    sum += m.d(h) as f64 * c * dc * 2.0 * std::f64::consts::PI / np as f64;
                }
            }
            assert!((sum - 1.0).abs() < 2e-3, "{m:?}: {sum}");
        }
    }

    #[test]
    fn beckmann_fit_is_close_to_exact() {
        let m = Microfacet::isotropic(Distribution::Beckmann, 0.5);
        for i in 1..100 {
            let t = i as f32 / 100.0 * 1.5;
            let v = Vec3::new(t.sin(), 0.0, t.cos());
            let (fit, exact) = (m.g1(v, Vec3::Z), m.g1_exact(v));
            assert!((fit - exact).abs() <= 0.0032 * exact, "θ = {t}: {fit} against {exact}");
        }
    }

    #[test]
    fn visible_slopes_invert_their_cdf() {
        use crate::math::special::erfc;
        for mu in [0.0f32, 0.01, 0.3, 1.0, 4.0, 50.0] {
            let mut last = f32::NEG_INFINITY;
            for i in 1..200 {
                let u = i as f32 / 200.0;
                let x = beckmann_visible_slope(mu, u);
                assert!(x < mu && x >= last, "μ = {mu}, u = {u}: {x}");
                last = x;
                // the CDF in f64: the f32 solution reaches it to the f32 sampler's accuracy
                let (m, x) = (mu as f64, x as f64);
                let cdf = |x: f64| m * 0.5 * std::f64::consts::PI.sqrt() * erfc(-x) + 0.5 * (-x * x).exp();
                let err = (cdf(x) / cdf(m.min(9.0)) - u as f64).abs();
                assert!(err < 2e-6, "μ = {mu}, u = {u}: CDF off by {err}");
            }
        }
    }

    #[test]
    fn samples_face_the_viewer() {
        let mut r = crate::sampling::Pcg32::new(1, 2);
        for mut m in cases() {
            for vis in [true, false] {
                m.sample_visible = vis;
                for wo in [Vec3::Z, Vec3::new(0.8, 0.0, 0.6), Vec3::new(-0.3, 0.9, 0.1).normalize()] {
                    for _ in 0..500 {
                        let h = m.sample(wo, Vec2::new(r.next_f32(), r.next_f32()));
                        assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0, "{h}");
                        if vis {
                            assert!(wo.dot(h) >= -1e-6, "{m:?} {wo} {h}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_beckmann_grid_is_the_sampler_at_every_pair() {
        let xs = [0.001f32, 0.2, 0.5, 0.77, 0.999];
        let ys = [0.003f32, 0.4, 0.61, 0.95];
        for (au, av) in [(0.05f32, 0.05f32), (0.3, 0.3), (0.2, 0.6), (1.2, 1.2)] {
            let m = Microfacet { distribution: Distribution::Beckmann, alpha_u: au, alpha_v: av, sample_visible: true };
            for wo in [Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::new(-0.3, 0.5, 0.2).normalize(), Vec3::new(0.999, 0.0, 0.01).normalize()] {
                let mut seen = 0;
                m.beckmann_visible_grid(wo, &xs, &ys, |i, j, n| {
                    let expected = m.sample(wo, Vec2::new(xs[i], ys[j]));
                    assert_eq!(n.to_array().map(f32::to_bits), expected.to_array().map(f32::to_bits), "{au} {av} {wo:?} ({i}, {j})");
                    seen += 1;
                });
                assert_eq!(seen, xs.len() * ys.len());
            }
        }
    }
}
