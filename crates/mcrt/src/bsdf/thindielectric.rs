//! A thin dielectric sheet (a window pane, a soap film): two parallel smooth interfaces so
//! close that light leaves where it entered, two-sided and delta.
//!
//! With `r = F(|cos θ_o|)` the Fresnel reflectance of one interface (relative index
//! `η = η_int/η_ext`, [`super::fresnel`]), light bounces between the two faces any number of
//! times; summing the geometric series of the reflected and transmitted parts,
//!
//! ```text
//! R = r + (1 - r)² r (1 + r² + r⁴ + …) = 2r / (1 + r),    T = 1 - R,
//! ```
//!
//! reflected into the mirror direction `(-ωo.x, -ωo.y, ωo.z)` and transmitted straight
//! through (`ωi = -ωo`: the two refractions cancel), without any radiance scale (the ray
//! leaves into the medium it came from). `specular_reflectance` and `specular_transmittance`
//! tint the two (default 1).
//!
//! **Sampling** chooses by `u_lobe < R`: reflection with the discrete probability `R` and
//! `weight = specular_reflectance`, else transmission with `1 - R` and
//! `weight = specular_transmittance`; both [`Lobe::Specular`], with `eta = 1`. `eval` and
//! `pdf` are 0; `albedo(ωo) = R · specular_reflectance + T · specular_transmittance`.
//!
//! ```toml
//! [materials.window]
//! type = "thindielectric"
//! int_ior = 1.5
//! ```

use super::fresnel::fresnel_dielectric;
use super::{reflect, BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinDielectric {
    pub int_ior: f32,
    pub ext_ior: f32,
    pub specular_reflectance: Rgb,
    pub specular_transmittance: Rgb,
}

impl ThinDielectric {
    /// `R = 2r / (1 + r)`, the sheet's reflectance seen from `wo`.
    #[inline]
    pub fn reflectance(&self, wo: Vec3) -> f32 {
        let r = fresnel_dielectric(wo.z.abs(), self.int_ior / self.ext_ior).0;
        2.0 * r / (1.0 + r)
    }
}

impl BsdfModel for ThinDielectric {
    #[inline]
    fn eval(&self, _wo: Vec3, _wi: Vec3) -> Rgb {
        Rgb::BLACK
    }

    #[inline]
    fn sample(&self, wo: Vec3, u_lobe: f32, _u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 || wo.z.is_nan() {
            return None;
        }
        let r = self.reflectance(wo);
        let (wi, pdf, weight) =
            if u_lobe < r { (reflect(wo), r, self.specular_reflectance) } else { (-wo, 1.0 - r, self.specular_transmittance) };
        Some(BsdfSample { wi, f: weight * (pdf / wi.z.abs()), pdf, lobe: Lobe::Specular, eta: 1.0, weight })
    }

    #[inline]
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z == 0.0 || wo.z.is_nan() {
            return Rgb::BLACK;
        }
        let r = self.reflectance(wo);
        self.specular_reflectance * r + self.specular_transmittance * (1.0 - r)
    }

    fn is_delta(&self) -> bool {
        true
    }
}
