//! Rough plastic: a Lambertian base under a rough dielectric coating (Mitsuba's
//! `roughplastic`), one-sided.
//!
//! The coating reflects by the microfacet BRDF of [`super::roughconductor`] with the
//! dielectric Fresnel factor `F(ωo·m)` of `η = η_int/η_ext`; what it lets through reaches the
//! base, scatters diffusely and leaves, weakened by the coating's rough transmittance on the
//! way in and out:
//!
//! ```text
//! f(ωo, ωi) = R_s F(ωo·m) D(m) G1(ωo, m) G1(ωi, m) / (4 cos θ_o cos θ_i)
//!           + ρ'' T(cos θ_o) T(cos θ_i) / (π η²),
//! ρ'' = ρ / (1 - R_int)    or    ρ / (1 - ρ R_int)   (nonlinear = true),
//! ```
//!
//! where `T(cos θ)` is the fraction of light from `θ` that the rough interface transmits
//! (the mean weight `(1 - F) G1` of its refracted visible-normal samples) and `R_int` the
//! fraction of diffuse light it reflects back from inside. Both are tabulated when the
//! material is built, as Mitsuba does: `T` at 64 cosines `max(1e-6, j/63)`, interpolated
//! linearly, and `R_int = 2 mean_j(μ_j R(μ_j))` over the same cosines (Mitsuba's definition,
//! kept so the two agree), each expectation by the tensor Gauss–Legendre rule on the unit
//! square of the visible-normal sampler (32² nodes, 128² where the relative index is below
//! 1). The tables depend only on the distribution, `α` and `η`, and are shared by every
//! material with the same three.
//!
//! **Sampling** picks the specular lobe with probability
//! `P_s = (1 - T_o) w / ((1 - T_o) w + T_o (1 - w))`, `T_o = T(cos θ_o)` and `w` the
//! specular sampling weight of [`super::Plastic`]: a microfacet reflection as the rough
//! conductor samples it, or else a cosine-weighted direction. The pdf is the mixture
//! `P_s p_spec(ωi) + (1 - P_s) cos θ_i / π` and the weight `f cos θ_i / pdf` (one-sample MIS
//! between the lobes).
//!
//! **Albedo.** The upper bound `R_s + ρ''` (no closed form).
//!
//! ```toml
//! [materials.satin]
//! type = "roughplastic"
//! distribution = "ggx"
//! alpha = 0.2
//! diffuse_reflectance = [0.1, 0.3, 0.7]
//! ```

use super::fresnel::fresnel_dielectric;
use super::microfacet::{Distribution, Microfacet};
use super::{BsdfModel, BsdfSample, Lobe};
use crate::math::special::gauss_legendre;
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp;
use std::f32::consts::FRAC_1_PI;
use std::sync::Mutex;

/// The coating's transmittance at 64 cosines and its internal diffuse reflectance.
#[derive(Debug, PartialEq)]
pub struct CoatingTable {
    pub transmittance: [f32; COSINES],
    pub internal_reflectance: f32,
}

const COSINES: usize = 64;

impl CoatingTable {
    /// `T(cos θ)`, linear between the tabulated cosines.
    #[inline]
    pub fn transmittance(&self, cos: f32) -> f32 {
        let x = cos.clamp(0.0, 1.0) * (COSINES - 1) as f32;
        let i = (x as usize).min(COSINES - 2);
        let t = x - i as f32;
        self.transmittance[i] * (1.0 - t) + self.transmittance[i + 1] * t
    }

    /// The table of a coating (computed once per distribution, `α` and `η`).
    pub fn of(distribution: Distribution, alpha: f32, eta: f32) -> &'static CoatingTable {
        type Key = (Distribution, u32, u32);
        static TABLES: Mutex<Vec<(Key, &'static CoatingTable)>> = Mutex::new(Vec::new());
        let key = (distribution, alpha.to_bits(), eta.to_bits());
        let mut tables = TABLES.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, t)) = tables.iter().find(|(k, _)| *k == key) {
            return t;
        }
        // one table per distinct coating for the life of the process (a few hundred bytes)
        let table: &'static CoatingTable = Box::leak(Box::new(CoatingTable::compute(distribution, alpha, eta)));
        tables.push((key, table));
        table
    }

    fn compute(distribution: Distribution, alpha: f32, eta: f32) -> CoatingTable {
        let m = Microfacet { distribution, alpha_u: alpha, alpha_v: alpha, sample_visible: true };
        let cosines: Vec<f32> = (0..COSINES).map(|j| (j as f32 / (COSINES - 1) as f32).max(1e-6)).collect();
        let mut transmittance = [0.0; COSINES];
        use rayon::prelude::*;
        transmittance.par_iter_mut().zip(&cosines).for_each(|(t, &mu)| {
            *t = mean_over_normals(&m, mu, eta, |wi, n, f, cos_t, inv_eta| {
                // the refracted direction through n, and its masking
                let wt = n * (inv_eta * wi.dot(n) + cos_t) - wi * inv_eta;
                if wt.z * wi.z >= 0.0 {
                    0.0
                } else {
                    (1.0 - f) * m.g1(wt, n)
                }
            });
        });
        let inner: f64 = cosines
            .par_iter()
            .map(|&mu| {
                let r = mean_over_normals(&m, mu, 1.0 / eta, |wi, n, f, _, _| {
                    let wr = n * (2.0 * wi.dot(n)) - wi;
                    if wr.z <= 0.0 {
                        0.0
                    } else {
                        f * m.g1(wr, n)
                    }
                });
                mu as f64 * r as f64
            })
            .sum();
        CoatingTable { transmittance, internal_reflectance: (2.0 * inner / COSINES as f64) as f32 }
    }
}

/// `E[g]` over the normals visible from the direction of cosine `mu` (in the xz plane), by
/// the tensor Gauss–Legendre rule on the unit square of the visible-normal sampler; `g` gets
/// the direction, the normal, the Fresnel factor of `eta` at it, the cosine of the refracted
/// direction (opposite in sign to `wi·n`) and `η_t/η_i`.
fn mean_over_normals(m: &Microfacet, mu: f32, eta: f32, g: impl Fn(Vec3, Vec3, f32, f32, f32) -> f32) -> f32 {
    // the rules, computed once (their roots by Newton's method cost more than the integrals)
    static RULES: std::sync::OnceLock<[Vec<(f64, f64)>; 2]> = std::sync::OnceLock::new();
    let rules = RULES.get_or_init(|| [gauss_legendre(32), gauss_legendre(128)]);
    let nodes = &rules[if eta > 1.0 { 0 } else { 1 }];
    let wi = Vec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
    let mut sum = 0.0f64;
    let mut add = |i: usize, j: usize, n: Vec3| {
        let c = wi.dot(n);
        let (f, cos_t) = fresnel_dielectric(c.max(0.0), eta);
        sum += (nodes[i].1 * nodes[j].1 * 0.25) * g(wi, n, f, -cos_t, 1.0 / eta) as f64;
    };
    let us: Vec<f32> = nodes.iter().map(|&(x, _)| (0.5 * x + 0.5) as f32).collect();
    match m.distribution {
        Distribution::Ggx => {
            for (i, &ua) in us.iter().enumerate() {
                for (j, &ub) in us.iter().enumerate() {
                    add(i, j, ggx_visible_concentric(m.alpha_u, wi, Vec2::new(ua, ub)));
                }
            }
        }
        Distribution::Beckmann => m.beckmann_visible_grid(wi, &us, &us, add),
    }
    sum as f32
}

/// A GGX normal visible from `wi` (in the xz plane, above the surface), isotropic `alpha`,
/// by Heitz's 2017 construction on the concentric map of the square onto the disk (Shirley
/// and Chiu): the parametrisation of the square that Mitsuba's tables integrate over. The
/// tables' Gauss–Legendre rule is not exact over it, nor over any other map, and the two
/// parametrisations give values some 1e-4 apart; this one keeps mcrt's model equal to
/// Mitsuba's. (The renderer's own sampler, [`Microfacet::sample`], draws the same
/// distribution through the polar map.)
fn ggx_visible_concentric(alpha: f32, wi: Vec3, u: Vec2) -> Vec3 {
    let v = Vec3::new(alpha * wi.x, alpha * wi.y, wi.z).normalize();
    let (cos_t, sin_t) = (v.z, (1.0 - v.z * v.z).max(0.0).sqrt());
    let (x, y) = (2.0 * u.x - 1.0, 2.0 * u.y - 1.0);
    let (px, py) = if x == 0.0 && y == 0.0 {
        (0.0, 0.0)
    } else if x.abs() < y.abs() {
        let phi = std::f32::consts::FRAC_PI_2 - std::f32::consts::FRAC_PI_4 * (x / y);
        (y * phi.cos(), y * phi.sin())
    } else {
        let phi = std::f32::consts::FRAC_PI_4 * (y / x);
        (x * phi.cos(), x * phi.sin())
    };
    // squeeze the half of the disk away from wi onto the part of the hemisphere it sees
    let s = 0.5 * (1.0 + cos_t);
    let py = (1.0 - s) * (1.0 - px * px).max(0.0).sqrt() + s * py;
    let pz = (1.0 - px * px - py * py).max(0.0).sqrt();
    // the slopes of that normal in the frame of wi, unstretched
    let norm = 1.0 / (sin_t * py + cos_t * pz);
    let (sx, sy) = ((cos_t * py - sin_t * pz) * norm, px * norm);
    Vec3::new(-alpha * sx, -alpha * sy, 1.0).normalize()
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughPlastic {
    /// Isotropic (`alpha_u = alpha_v`).
    pub microfacet: Microfacet,
    pub diffuse_reflectance: Rgb,
    pub specular_reflectance: Rgb,
    /// `η_int / η_ext`.
    pub eta: f32,
    pub nonlinear: bool,
    pub specular_sampling_weight: f32,
    pub table: &'static CoatingTable,
}

impl RoughPlastic {
    /// `ρ''`, the base's reflectance with the internal bounces under the coating.
    #[inline]
    fn base(&self) -> Rgb {
        super::plastic::coated_base(self.diffuse_reflectance, self.table.internal_reflectance, self.nonlinear)
    }

    #[inline]
    fn specular_probability(&self, wo: Vec3) -> f32 {
        let t = self.table.transmittance(wo.z);
        let w = self.specular_sampling_weight;
        let (s, d) = ((1.0 - t) * w, t * (1.0 - w));
        if s + d > 0.0 {
            s / (s + d)
        } else {
            0.0
        }
    }
}

impl BsdfModel for RoughPlastic {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let m = (wo + wi).normalize();
        let d = self.microfacet.d(m);
        let spec = if d > 0.0 {
            let f = fresnel_dielectric(wo.dot(m), self.eta).0;
            f * d * self.microfacet.g(wo, wi, m) / (4.0 * wo.z * wi.z)
        } else {
            0.0
        };
        let t = self.table.transmittance(wo.z) * self.table.transmittance(wi.z);
        self.specular_reflectance * spec + self.base() * (t * FRAC_1_PI / (self.eta * self.eta))
    }

    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let p_s = self.specular_probability(wo);
        let (wi, lobe) = if u_lobe < p_s {
            let m = self.microfacet.sample(wo, u);
            let wo_m = wo.dot(m);
            if wo_m.is_nan() || wo_m <= 0.0 {
                return None;
            }
            ((m * (2.0 * wo_m) - wo).normalize(), Lobe::Glossy)
        } else {
            (warp::square_to_cosine_hemisphere(u), Lobe::Diffuse)
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let f = self.eval(wo, wi);
        Some(BsdfSample { wi, f, pdf, lobe, eta: 1.0, weight: f * (wi.z / pdf) })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let p_s = self.specular_probability(wo);
        p_s * self.microfacet.reflection_pdf(wo, wi) + (1.0 - p_s) * wi.z * FRAC_1_PI
    }

    /// The upper bound `R_s + ρ''` (see the module docs).
    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z <= 0.0 {
            return Rgb::BLACK;
        }
        self.specular_reflectance + self.base()
    }

    fn is_delta(&self) -> bool {
        false
    }
}
