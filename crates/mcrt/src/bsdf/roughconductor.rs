//! A rough conductor: the microfacet BRDF (Cook–Torrance, with Walter et al. 2007's
//! normalisation) of a metal, one-sided.
//!
//! ```text
//! f_r(ωo, ωi) = R F(ωo·m) D(m) G1(ωo, m) G1(ωi, m) / (4 cos θ_o cos θ_i),
//! m = (ωo + ωi) / |ωo + ωi|,
//! ```
//!
//! with the distribution of normals `D` and the masking `G1` of [`super::microfacet`] (GGX or
//! Beckmann, isotropic `alpha` or anisotropic `alpha_u` along the shading frame's x axis and
//! `alpha_v` along y), the conductor Fresnel factor `F` of [`super::fresnel`] (or `F = 1`
//! without a complex index: Mitsuba's `material = "none"`) and the tint `R`
//! (`specular_reflectance`, default 1). Black when `ωo` or `ωi` is below the surface.
//!
//! **Sampling** draws a microfacet normal `m` with the density `p_m(m)` of
//! [`Microfacet::sample`] (the normals visible from `ωo`, or all of them) and reflects `ωo`
//! about it, `ωi = 2 (ωo·m) m - ωo`. The Jacobian of the reflection, `dω_m/dω_i =
//! 1/(4 ωo·m)`, gives
//!
//! ```text
//! p(ωi) = p_m(m) / (4 ωo·m);   for visible normals p(ωi) = G1(ωo) D(m) / (4 cos θ_o)
//!                              and weight = f cos θ_i / p = R F G1(ωi, m) (GGX).
//! ```
//!
//! A reflected direction below the surface is rejected (`sample` returns `None`), so `pdf`
//! integrates to `1 - P(rejection) < 1` over the sphere; at normal incidence with isotropic
//! GGX `P(rejection) = P(θ_m > 45°) = α² / (1 + α²)`.
//!
//! **Albedo.** `ρ(ωo)` has no closed form; `albedo` returns the upper bound `R`
//! (`F ≤ 1`, and a microfacet surface loses energy through masking and rejected directions).
//!
//! ```toml
//! [materials.metal]
//! type = "roughconductor"
//! distribution = "ggx"         # or "beckmann"
//! alpha = 0.2                  # or alpha_u and alpha_v
//! material = "Cu"              # or eta = [...] and k = [...]; none: F = 1
//! ```

use super::fresnel::ComplexIor;
use super::microfacet::Microfacet;
use super::{BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughConductor {
    pub microfacet: Microfacet,
    /// The complex index of refraction, or `None` for `F = 1`.
    pub ior: Option<ComplexIor>,
    pub specular_reflectance: Rgb,
}

impl RoughConductor {
    /// `R F` at `cos θ = ωo·m`.
    #[inline]
    fn tint(&self, cos_t: f32) -> Rgb {
        ComplexIor::tinted(&self.ior, self.specular_reflectance, cos_t)
    }
}

impl BsdfModel for RoughConductor {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let m = (wo + wi).normalize();
        let d = self.microfacet.d(m);
        if d == 0.0 {
            return Rgb::BLACK;
        }
        let g = self.microfacet.g(wo, wi, m);
        self.tint(wo.dot(m)) * (d * g / (4.0 * wo.z * wi.z))
    }

    #[inline]
    fn sample(&self, wo: Vec3, _u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let m = self.microfacet.sample(wo, u);
        let wo_m = wo.dot(m);
        if wo_m.is_nan() || wo_m <= 0.0 {
            return None;
        }
        let wi = (m * (2.0 * wo_m) - wo).normalize();
        if wi.z <= 0.0 {
            return None;
        }
        // f and pdf from the half vector of (wo, wi), as eval and pdf compute them, whatever
        // the sampled m's own rounding
        let f = self.eval(wo, wi);
        let pdf = self.pdf(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let weight = f * (wi.z / pdf);
        Some(BsdfSample { wi, f, pdf, lobe: Lobe::Glossy, eta: 1.0, weight })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        self.microfacet.reflection_pdf(wo, wi)
    }

    /// The upper bound `R` (see the module docs).
    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z <= 0.0 {
            Rgb::BLACK
        } else {
            self.specular_reflectance
        }
    }

    fn is_delta(&self) -> bool {
        false
    }
}
