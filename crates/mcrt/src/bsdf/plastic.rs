//! Smooth plastic: a Lambertian base under a smooth dielectric coating (Mitsuba's `plastic`),
//! one-sided.
//!
//! Light meeting the coating is reflected specularly with the Fresnel reflectance
//! `F(cos θ)` of the relative index `η = η_int/η_ext` ([`super::fresnel`]); the rest enters,
//! scatters diffusely in the base of reflectance `ρ`, and leaves through the coating with
//! `1 - F` on the way out, some of it reflected back inside and scattered again. Summing
//! those internal bounces with the fraction `F_dr` of diffuse light the coating reflects from
//! inside (`fresnel_diffuse_reflectance(1/η)`),
//!
//! ```text
//! ρ' = ρ / (1 - F_dr)          (the default: Mitsuba's linear approximation)
//! ρ' = ρ / (1 - ρ F_dr)        (nonlinear = true: the exact geometric series, which
//!                               also darkens and saturates the colour)
//! f(ωo, ωi) = R_s F(cos θ_o) δ(ωi - ω_r) / cos θ_i
//!           + ρ' (1 - F(cos θ_o)) (1 - F(cos θ_i)) / (π η²),
//! ```
//!
//! with the mirror direction `ω_r`, the tint `R_s` (`specular_reflectance`, default 1) and the
//! radiance scale `1/η²` of light leaving the denser coating. Black below the surface.
//!
//! **Sampling** picks the specular lobe with probability
//! `P_s = F_o w / (F_o w + (1 - F_o)(1 - w))`, `F_o = F(cos θ_o)`, where the weight
//! `w = mean(R_s) / (mean(ρ) + mean(R_s))` is fixed when the material is built (a texture's
//! mean for a textured `ρ`): then `ωi = ω_r`, [`Lobe::Specular`], `pdf = P_s`,
//! `weight = R_s F_o / P_s`. Otherwise it draws a cosine-weighted direction:
//! `pdf(ωo, ωi) = (1 - P_s) cos θ_i / π` (what [`BsdfModel::pdf`] returns, the delta lobe
//! being 0 there), `weight = f cos θ_i / pdf`.
//!
//! **Albedo.** `ρ(ωo) = R_s F_o + ρ' (1 - F_o) (1 - F_dr,ext) / η²`, with
//! `F_dr,ext = fresnel_diffuse_reflectance(η)` the cosine-weighted mean of `F` from outside;
//! `albedo` returns it with the diffuse term raised by 1%, more than the fit's error, so that
//! it is an upper bound within 1% of the exact value.
//!
//! ```toml
//! [materials.red_plastic]
//! type = "plastic"
//! diffuse_reflectance = [0.8, 0.1, 0.1]
//! int_ior = 1.49
//! ```

use super::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
use super::{reflect, BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp;
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plastic {
    pub diffuse_reflectance: Rgb,
    pub specular_reflectance: Rgb,
    /// `η_int / η_ext`.
    pub eta: f32,
    pub nonlinear: bool,
    /// The probability weight `w` of the specular lobe (module docs).
    pub specular_sampling_weight: f32,
}

impl Plastic {
    /// A plastic whose sampling weight follows from its (constant) reflectances.
    pub fn new(diffuse_reflectance: Rgb, specular_reflectance: Rgb, eta: f32, nonlinear: bool) -> Plastic {
        let w = specular_sampling_weight(diffuse_reflectance.mean(), specular_reflectance.mean());
        Plastic { diffuse_reflectance, specular_reflectance, eta, nonlinear, specular_sampling_weight: w }
    }

    /// `ρ'`, the base's reflectance with the internal bounces under the coating.
    #[inline]
    fn base(&self) -> Rgb {
        coated_base(self.diffuse_reflectance, fresnel_diffuse_reflectance(1.0 / self.eta), self.nonlinear)
    }

    #[inline]
    fn fresnel(&self, cos: f32) -> f32 {
        fresnel_dielectric(cos, self.eta).0
    }

    /// The probability of choosing the specular lobe at `F_o`.
    #[inline]
    fn specular_probability(&self, f_o: f32) -> f32 {
        let w = self.specular_sampling_weight;
        let (s, d) = (f_o * w, (1.0 - f_o) * (1.0 - w));
        if s + d > 0.0 {
            s / (s + d)
        } else {
            0.0
        }
    }
}

/// A base of reflectance `d` under a coating that reflects the fraction `r` of diffuse
/// light back from inside: `d / (1 - r)` (Mitsuba's linear form) or, `nonlinear`, the sum of
/// the bounces `d / (1 - d r)` per channel.
#[inline]
pub fn coated_base(d: Rgb, r: f32, nonlinear: bool) -> Rgb {
    if nonlinear {
        Rgb::new(d.r / (1.0 - d.r * r), d.g / (1.0 - d.g * r), d.b / (1.0 - d.b * r))
    } else {
        d / (1.0 - r)
    }
}

/// `mean(R_s) / (mean(ρ) + mean(R_s))` (1 where both are 0).
pub fn specular_sampling_weight(diffuse_mean: f32, specular_mean: f32) -> f32 {
    let sum = diffuse_mean + specular_mean;
    if sum > 0.0 {
        specular_mean / sum
    } else {
        1.0
    }
}

impl BsdfModel for Plastic {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let t = (1.0 - self.fresnel(wo.z)) * (1.0 - self.fresnel(wi.z));
        self.base() * (t * FRAC_1_PI / (self.eta * self.eta))
    }

    #[inline]
    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let f_o = self.fresnel(wo.z);
        let p_s = self.specular_probability(f_o);
        if u_lobe < p_s {
            let wi = reflect(wo);
            let weight = self.specular_reflectance * (f_o / p_s);
            return Some(BsdfSample { wi, f: weight * (p_s / wi.z), pdf: p_s, lobe: Lobe::Specular, eta: 1.0, weight });
        }
        let wi = warp::square_to_cosine_hemisphere(u);
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = (1.0 - p_s) * wi.z * FRAC_1_PI;
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let f = self.eval(wo, wi);
        Some(BsdfSample { wi, f, pdf, lobe: Lobe::Diffuse, eta: 1.0, weight: f * (wi.z / pdf) })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        (1.0 - self.specular_probability(self.fresnel(wo.z))) * wi.z * FRAC_1_PI
    }

    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z <= 0.0 {
            return Rgb::BLACK;
        }
        let f_o = self.fresnel(wo.z);
        // 1% over the fit, whose error is below that, so that the value bounds the albedo
        let out = (1.0 - fresnel_diffuse_reflectance(self.eta)) * 1.01;
        self.specular_reflectance * f_o + self.base() * ((1.0 - f_o) * out / (self.eta * self.eta))
    }

    fn is_delta(&self) -> bool {
        false
    }
}
