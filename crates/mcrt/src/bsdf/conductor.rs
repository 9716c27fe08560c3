//! A smooth conductor: the delta BRDF of specular reflection off a metal, one-sided (black
//! from below).
//!
//! ```text
//! f_r(ωo, ωi) = R F(cos θ_o) δ(ωi - ω_r) / cos θ_i,    ω_r = (-ωo.x, -ωo.y, ωo.z),
//! ```
//!
//! so that `L_o(ωo) = R F L_i(ω_r)`. `F` is the conductor Fresnel factor of the complex index
//! `η + i k` ([`super::fresnel`]), or 1 without one (the lecture's perfect `mirror`, Mitsuba's
//! `material = "none"`); `R` is the tint `specular_reflectance` (default 1).
//!
//! **Sampling** is deterministic: `ωi = ω_r`, flagged [`Lobe::Specular`], with the discrete
//! probability `pdf = 1` and `weight = R F`; `f` is reported as `R F / cos θ_i` so that
//! `weight = f cos θ_i / pdf` still holds. `eval` and `pdf` are 0 for any pair of directions
//! (the delta cannot be hit by a direction chosen elsewhere), and the albedo is
//! `ρ(ωo) = R F(cos θ_o)` above the surface.
//!
//! ```toml
//! [materials.mirror]
//! type = "mirror"        # F = 1
//! reflectance = 0.9
//!
//! [materials.gold]
//! type = "conductor"
//! material = "Au"        # or eta = [...] and k = [...]
//! ```

use super::fresnel::ComplexIor;
use super::{reflect, BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    /// The complex index of refraction, or `None` for `F = 1`.
    pub ior: Option<ComplexIor>,
    pub specular_reflectance: Rgb,
}

impl Conductor {
    /// The perfect mirror of reflectance `r` (`F = 1`).
    pub fn mirror(r: Rgb) -> Conductor {
        Conductor { ior: None, specular_reflectance: r }
    }

    /// `R F(cos θ)`, the fraction of light reflected at `cos θ ≥ 0`.
    #[inline]
    pub fn reflectance_at(&self, cos_t: f32) -> Rgb {
        ComplexIor::tinted(&self.ior, self.specular_reflectance, cos_t)
    }
}

impl BsdfModel for Conductor {
    #[inline]
    fn eval(&self, _wo: Vec3, _wi: Vec3) -> Rgb {
        Rgb::BLACK
    }

    #[inline]
    fn sample(&self, wo: Vec3, _u_lobe: f32, _u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = reflect(wo);
        let weight = self.reflectance_at(wo.z);
        Some(BsdfSample { wi, f: weight / wi.z, pdf: 1.0, lobe: Lobe::Specular, eta: 1.0, weight })
    }

    #[inline]
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z <= 0.0 {
            Rgb::BLACK
        } else {
            self.reflectance_at(wo.z)
        }
    }

    fn is_delta(&self) -> bool {
        true
    }
}
