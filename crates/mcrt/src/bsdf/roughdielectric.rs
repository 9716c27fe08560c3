//! A rough dielectric interface (frosted glass): microfacet reflection and refraction
//! (Walter et al. 2007), two-sided, in Mitsuba 3's form.
//!
//! The interior (index `η_int`) lies below the surface, the exterior (`η_ext`) above it. With
//! `η` the relative index across the interface seen from `ωo` (`η_int/η_ext` from outside,
//! its inverse from inside), a pair of directions on the same side is a reflection and one
//! across the surface a refraction, with the generalised half vector
//!
//! ```text
//! m = ±(ωo + ωi) / |ωo + ωi|         (reflection)
//! m = ±(ωo + η ωi) / |ωo + η ωi|     (refraction)
//! ```
//!
//! turned to the upper hemisphere, and `F = F(ωo·m)` the dielectric Fresnel factor at that
//! microfacet ([`super::fresnel`], from whichever side `ωo` is). With `D` and the masking
//! `G = G1(ωo, m) G1(ωi, m)` of [`super::microfacet`],
//!
//! ```text
//! f_r = R F D G / (4 |cos θ_o| |cos θ_i|),
//! f_t = T (1 - F) D G |ωo·m| |ωi·m| / (|cos θ_o| |cos θ_i| (ωo·m + η ωi·m)²),
//! ```
//!
//! where `f_t` carries the radiance scale `1/η²` (cancelling the `η²` of the refraction's
//! Jacobian), as in the smooth [`super::Dielectric`]. `R` and `T` are the tints
//! `specular_reflectance` and `specular_transmittance` (default 1).
//!
//! **Sampling.** A microfacet normal `m` is drawn from `ωo` (flipped to the upper side) with
//! [`Microfacet::sample`]; then `u_lobe < F(ωo·m)` reflects `ωo` about `m`, otherwise it is
//! refracted through `m` by Snell's law (total internal reflection always reflects). The
//! density is the microfacet density times the lobe's probability and the Jacobian of the
//! mapping from `m` to `ωi`:
//!
//! ```text
//! p(ωi) = F p_m(m) / (4 |ωi·m|)                              (reflection)
//! p(ωi) = (1 - F) p_m(m) η² |ωi·m| / (ωo·m + η ωi·m)²        (refraction)
//! ```
//!
//! and `weight = f |cos θ_i| / p`. A direction that lands on the wrong side (a reflection
//! through the surface, a refraction that stays) is rejected. As in Mitsuba, sampling all
//! normals (`sample_visible = false`) uses a roughness widened by `1.2 - 0.2 sqrt|cos θ_o|`
//! (Walter et al.'s remedy for the weights at grazing angles) in both the sampler and the pdf,
//! so the two stay consistent; the weight is `f |cos θ_i| / p` with that pdf (Mitsuba's own
//! weight formula there assumes the unwidened density, so its sample weights differ from its
//! `eval / pdf`; mcrt's do not).
//!
//! **Albedo.** No closed form; `albedo` returns the upper bound `max(R, T)` per channel,
//! without the radiance scale (as the smooth dielectric's does).
//!
//! ```toml
//! [materials.frosted]
//! type = "roughdielectric"
//! distribution = "ggx"
//! alpha = 0.2
//! int_ior = 1.5
//! ```

use super::fresnel::fresnel_dielectric;
use super::microfacet::Microfacet;
use super::{BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDielectric {
    pub microfacet: Microfacet,
    /// Index of refraction below the surface (inside).
    pub int_ior: f32,
    /// Index of refraction above the surface (outside).
    pub ext_ior: f32,
    pub specular_reflectance: Rgb,
    pub specular_transmittance: Rgb,
}

/// The Fresnel reflectance at a microfacet seen with `cos = ωo·m` (either sign) for the
/// relative index `eta = η_int/η_ext`, and the cosine of the refracted direction (of the
/// opposite sign).
#[inline]
fn fresnel_signed(cos: f32, eta: f32) -> (f32, f32) {
    if cos >= 0.0 {
        let (f, t) = fresnel_dielectric(cos, eta);
        (f, -t)
    } else {
        fresnel_dielectric(-cos, 1.0 / eta)
    }
}

impl RoughDielectric {
    #[inline]
    fn eta(&self) -> f32 {
        self.int_ior / self.ext_ior
    }

    /// The distribution that samples from `wo`: widened when it samples all normals.
    #[inline]
    fn sampling_distribution(&self, wo: Vec3) -> Microfacet {
        let mut m = self.microfacet;
        if !m.sample_visible {
            let s = 1.2 - 0.2 * wo.z.abs().sqrt();
            m.alpha_u *= s;
            m.alpha_v *= s;
        }
        m
    }

    /// The generalised half vector of `(wo, wi)` (upper hemisphere), whether the pair is a
    /// reflection, and `η` seen from `wo`; `None` for a degenerate pair.
    #[inline]
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, bool, f32)> {
        if wo.z == 0.0 || wi.z == 0.0 || wo.z.is_nan() {
            return None;
        }
        let reflect = wo.z * wi.z > 0.0;
        let eta = if wo.z > 0.0 { self.eta() } else { 1.0 / self.eta() };
        let m = if reflect { wo + wi } else { wo + wi * eta };
        let len = m.length();
        if len.is_nan() || len <= 0.0 {
            return None;
        }
        let m = m / len;
        Some((if m.z < 0.0 { -m } else { m }, reflect, eta))
    }
}

impl BsdfModel for RoughDielectric {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let Some((m, reflect, eta)) = self.half_vector(wo, wi) else { return Rgb::BLACK };
        let d = self.microfacet.d(m);
        let g = self.microfacet.g(wo, wi, m);
        if d == 0.0 || g == 0.0 {
            return Rgb::BLACK;
        }
        let (wo_m, wi_m) = (wo.dot(m), wi.dot(m));
        let (f, _) = fresnel_signed(wo_m, self.eta());
        let cos = (wo.z * wi.z).abs();
        if reflect {
            self.specular_reflectance * (f * d * g / (4.0 * cos))
        } else {
            let denom = wo_m + eta * wi_m;
            self.specular_transmittance * ((1.0 - f) * d * g * (wo_m * wi_m).abs() / (cos * denom * denom))
        }
    }

    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 || wo.z.is_nan() {
            return None;
        }
        let up = if wo.z > 0.0 { wo } else { -wo };
        let m = self.sampling_distribution(wo).sample(up, u);
        let wo_m = wo.dot(m);
        // a normal sampled among all of them may face away from wo: the microfacet is unseen
        if wo_m.is_nan() || wo_m * wo.z <= 0.0 {
            return None;
        }
        let (f, cos_t) = fresnel_signed(wo_m, self.eta());
        let wi = if u_lobe < f {
            let wi = m * (2.0 * wo_m) - wo;
            if wi.z * wo.z <= 0.0 {
                return None;
            }
            wi
        } else {
            // η_t/η_i along the refraction through m (from wo's side of the microfacet)
            let inv_eta = if wo_m >= 0.0 { 1.0 / self.eta() } else { self.eta() };
            let wi = m * (inv_eta * wo_m + cos_t) - wo * inv_eta;
            if wi.z * wo.z >= 0.0 {
                return None;
            }
            wi
        };
        let wi = wi.normalize();
        // f and pdf as eval and pdf compute them from the pair, whatever m's own rounding
        let value = self.eval(wo, wi);
        let pdf = self.pdf(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 || !pdf.is_finite() {
            return None;
        }
        let eta = if wi.z * wo.z > 0.0 {
            1.0
        } else if wo.z > 0.0 {
            self.eta()
        } else {
            1.0 / self.eta()
        };
        let weight = value * (wi.z.abs() / pdf);
        Some(BsdfSample { wi, f: value, pdf, lobe: Lobe::Glossy, eta, weight })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some((m, reflect, eta)) = self.half_vector(wo, wi) else { return 0.0 };
        let (wo_m, wi_m) = (wo.dot(m), wi.dot(m));
        if wo_m * wo.z <= 0.0 || wi_m * wi.z <= 0.0 {
            return 0.0;
        }
        let up = if wo.z > 0.0 { wo } else { -wo };
        let p_m = self.sampling_distribution(wo).pdf(up, m);
        let (f, _) = fresnel_signed(wo_m, self.eta());
        if reflect {
            f * p_m / (4.0 * wi_m.abs())
        } else {
            let denom = wo_m + eta * wi_m;
            (1.0 - f) * p_m * eta * eta * wi_m.abs() / (denom * denom)
        }
    }

    /// The upper bound `max(R, T)` (see the module docs).
    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z == 0.0 || wo.z.is_nan() {
            return Rgb::BLACK;
        }
        let (r, t) = (self.specular_reflectance, self.specular_transmittance);
        Rgb::new(r.r.max(t.r), r.g.max(t.g), r.b.max(t.b))
    }

    fn is_delta(&self) -> bool {
        false
    }
}
