//! A smooth dielectric interface (glass, water): delta reflection and refraction, two-sided.
//!
//! The interior (index `η_int`, default 1.5) lies below the surface, the exterior (`η_ext`,
//! default 1) above it; `ωo.z < 0` means the ray arrived from inside. With `η` the relative
//! index across the interface as seen from `ωo` (`η = η_int/η_ext` from outside,
//! `η_ext/η_int` from inside) and `cos θ_t = sqrt(1 - (1 - cos² θ_o)/η²)`, the unpolarised
//! Fresnel reflectance is
//!
//! ```text
//! F = (r_s² + r_p²) / 2,   r_s = (cos θ_o - η cos θ_t) / (cos θ_o + η cos θ_t),
//!                          r_p = (η cos θ_o - cos θ_t) / (η cos θ_o + cos θ_t),
//! ```
//!
//! with `F = 1` (total internal reflection) when `sin θ_o > η`; at normal incidence
//! `F = ((η - 1)/(η + 1))²`. The BSDF is a sum of two deltas,
//!
//! ```text
//! f(ωo, ωi) = R F δ(ωi - ω_r) / |cos θ_i| + T (1 - F) / η² δ(ωi - ω_t) / |cos θ_i|,
//! ```
//!
//! with the mirror direction `ω_r = (-ωo.x, -ωo.y, ωo.z)` and the refracted direction
//! `ω_t = (-ωo.x/η, -ωo.y/η, -sign(cos θ_o) cos θ_t)` (Snell: `sin θ_t = sin θ_o / η`, on the
//! other side). `R` and `T` are the tints `specular_reflectance` and `specular_transmittance`
//! (default 1; not physical, as in Mitsuba).
//!
//! **Sampling** is the lecture's random choice of interaction: `u_lobe < F` reflects (discrete
//! probability `pdf = F`, `weight = R`), otherwise the ray refracts (`pdf = 1 - F`,
//! `weight = T / η²`); both are [`Lobe::Specular`], `eval` and `pdf` are 0 for any pair of
//! directions. The sample's `eta` is the relative index along the sampled direction, as in
//! Mitsuba: `η` for refraction (`η_int/η_ext` entering, `η_ext/η_int` leaving), 1 for
//! reflection.
//!
//! **Radiance scaling.** mcrt transports radiance, and radiance is compressed by `(η_t/η_i)²`
//! when light crosses into a denser medium; seen from the camera, the refracted sample's
//! weight is therefore multiplied by `(1/η)²` (Mitsuba's radiance mode). A path that enters
//! and leaves the same medium gets `η²` and `1/η²`, which cancel.
//!
//! **Albedo.** `albedo(ωo) = F R + (1 - F) T`, the fraction of energy scattered (1 with the
//! default tints). It leaves out the radiance scale `1/η²`, which redistributes radiance
//! between media rather than absorbing any, so that Russian roulette "by reflectance" does not
//! kill paths for entering glass.
//!
//! ```toml
//! [materials.glass]
//! type = "dielectric"
//! int_ior = 1.5
//! ext_ior = 1.0
//! ```

use super::fresnel::fresnel_dielectric;
use super::{reflect, BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    /// Index of refraction below the surface (inside).
    pub int_ior: f32,
    /// Index of refraction above the surface (outside).
    pub ext_ior: f32,
    pub specular_reflectance: Rgb,
    pub specular_transmittance: Rgb,
}

impl Dielectric {
    /// The relative index `η` across the interface as seen from `wo`.
    #[inline]
    pub fn relative_ior(&self, wo: Vec3) -> f32 {
        if wo.z >= 0.0 {
            self.int_ior / self.ext_ior
        } else {
            self.ext_ior / self.int_ior
        }
    }

    /// The Fresnel reflectance seen from `wo` (either side).
    #[inline]
    pub fn fresnel(&self, wo: Vec3) -> f32 {
        fresnel_dielectric(wo.z.abs(), self.relative_ior(wo)).0
    }
}

impl BsdfModel for Dielectric {
    #[inline]
    fn eval(&self, _wo: Vec3, _wi: Vec3) -> Rgb {
        Rgb::BLACK
    }

    #[inline]
    fn sample(&self, wo: Vec3, u_lobe: f32, _u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 || wo.z.is_nan() {
            return None;
        }
        let eta = self.relative_ior(wo);
        let (f_r, cos_t) = fresnel_dielectric(wo.z.abs(), eta);
        if u_lobe < f_r {
            let wi = reflect(wo);
            let weight = self.specular_reflectance;
            return Some(BsdfSample { wi, f: weight * (f_r / wi.z.abs()), pdf: f_r, lobe: Lobe::Specular, eta: 1.0, weight });
        }
        let inv_eta = 1.0 / eta;
        let wi = Vec3::new(-wo.x * inv_eta, -wo.y * inv_eta, -cos_t.copysign(wo.z));
        let pdf = 1.0 - f_r;
        let weight = self.specular_transmittance * (inv_eta * inv_eta);
        Some(BsdfSample { wi, f: weight * (pdf / cos_t), pdf, lobe: Lobe::Specular, eta, weight })
    }

    #[inline]
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    /// `F R + (1 - F) T`, without the radiance scale `1/η²` (see the module docs).
    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z == 0.0 || wo.z.is_nan() {
            return Rgb::BLACK;
        }
        let f_r = self.fresnel(wo);
        self.specular_reflectance * f_r + self.specular_transmittance * (1.0 - f_r)
    }

    fn is_delta(&self) -> bool {
        true
    }
}
