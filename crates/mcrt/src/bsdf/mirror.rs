//! A perfect mirror: the delta BRDF of ideal specular reflection, one-sided (black from below).
//!
//! ```text
//! f_r(ωo, ωi) = R δ(ωi - ω_r) / cos θ_i,    ω_r = (-ωo.x, -ωo.y, ωo.z),
//! ```
//!
//! so that `L_o(ωo) = R L_i(ω_r)`. `R` is the reflectance per channel (default 1).
//!
//! **Sampling** is deterministic: `ωi = ω_r`, flagged [`Lobe::Specular`], with the discrete
//! probability `pdf = 1` and `weight = R` (the lobe's throughput); `f` is reported as
//! `R / cos θ_i` so that `weight = f cos θ_i / pdf` still holds. `eval` and `pdf` are 0 for
//! any pair of directions (the delta cannot be hit by a direction chosen elsewhere), and the
//! albedo is `ρ(ωo) = R` above the surface.
//!
//! ```toml
//! [materials.mirror]
//! type = "mirror"
//! reflectance = 0.9
//! ```

use super::{reflect, BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    pub reflectance: Rgb,
}

impl BsdfModel for Mirror {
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
        Some(BsdfSample { wi, f: self.reflectance / wi.z, pdf: 1.0, lobe: Lobe::Specular, eta: 1.0, weight: self.reflectance })
    }

    #[inline]
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z <= 0.0 {
            Rgb::BLACK
        } else {
            self.reflectance
        }
    }

    fn is_delta(&self) -> bool {
        true
    }
}
