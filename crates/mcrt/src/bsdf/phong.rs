//! The energy-conserving modified Phong BRDF (Lafortune & Willems 1994), one-sided: black
//! when `wo` or `wi` is below the surface.
//!
//! ```text
//! f_r(ωo, ωi) = k_d / π + k_s (n + 2) / (2π) cos^n α,    cos α = max(0, ωi · ω_r),
//! ```
//!
//! where `ω_r = (-ωo.x, -ωo.y, ωo.z)` is the mirror reflection of `ωo` about the normal and `n`
//! the exponent. The factor `(n + 2)/(2π)` makes the glossy lobe reflect exactly `k_s` of the
//! light arriving along the normal, so `max(k_d + k_s) ≤ 1` (checked per channel when a scene
//! is loaded) keeps the BRDF from creating energy.
//!
//! **Sampling** (the lecture's importance sampling of a sum of lobes). With
//! `P_d = max(k_d) / (max(k_d) + max(k_s))` (maxima over the channels; `P_d = 1` for a black
//! material), `u_lobe < P_d` picks the diffuse lobe, which draws a cosine-weighted direction
//! (`p_d(ωi) = cos θ_i / π`); otherwise the glossy lobe draws `ωi` around `ω_r` with
//! `warp::square_to_cosine_power` (`p_s(ωi) = (n + 1)/(2π) cos^n α`). The density of a
//! direction is the mixture
//!
//! ```text
//! p(ωi) = P_d cos θ_i / π + (1 - P_d) (n + 1)/(2π) cos^n α      (0 below the surface),
//! ```
//!
//! and every sample carries `f`, `p` and `weight = f cos θ_i / p` of the whole mixture, so
//! both lobes' samples are valid for MIS. The glossy lobe is a cone around `ω_r`, and away
//! from normal incidence part of it lies below the surface: such a direction is rejected
//! (`sample` returns `None`), with probability `(1 - P_d) ∫_{θ_i > π/2} p_s dω`. This is
//! why `pdf` integrates to less than 1 over the sphere, and why the albedo falls below
//! `k_d + k_s` away from the normal.
//!
//! **Ideal sampling.** When the density is proportional to `f cos θ_i`, every sample's weight
//! equals the directional albedo `ρ(ωo)` (zero variance). That is possible here only for the
//! diffuse part: with `k_s = 0` the sampler is pure cosine sampling and `weight = k_d` exactly
//! for every sample; with a glossy part the weight varies from sample to sample.
//!
//! **Albedo.** `ρ(ωo) = k_d + k_s ∫_{θ_i < π/2} (n + 2)/(2π) cos^n α cos θ_i dω_i` has no simple
//! closed form away from the normal; `albedo` returns the upper bound `k_d + k_s`, which is
//! exact at normal incidence (the lobe is then whole and centred on the normal).
//!
//! ```toml
//! [materials.plastic]
//! type = "phong"
//! kd = [0.5, 0.3, 0.2]
//! ks = 0.3
//! exponent = 40
//! ```

use super::{reflect, BsdfModel, BsdfSample, Lobe};
use crate::math::{Frame, Rgb, Vec2, Vec3};
use crate::sampling::warp;
use std::f32::consts::{FRAC_1_PI, PI};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phong {
    /// Diffuse reflectance `k_d`.
    pub kd: Rgb,
    /// Glossy reflectance `k_s`.
    pub ks: Rgb,
    /// Phong exponent `n > 0`.
    pub exponent: f32,
}

impl Phong {
    /// The probability `P_d` that `sample` picks the diffuse lobe.
    #[inline]
    pub fn diffuse_probability(&self) -> f32 {
        let (d, s) = (self.kd.max_component(), self.ks.max_component());
        if d + s > 0.0 {
            d / (d + s)
        } else {
            1.0
        }
    }

    /// `cos^n α` of the glossy lobe (0 outside it).
    #[inline]
    fn lobe(&self, wo: Vec3, wi: Vec3) -> f32 {
        let c = wi.dot(reflect(wo));
        if c > 0.0 {
            c.min(1.0).powf(self.exponent)
        } else {
            0.0
        }
    }

    #[inline]
    fn f(&self, cos_n: f32) -> Rgb {
        self.kd * FRAC_1_PI + self.ks * ((self.exponent + 2.0) * 0.5 * FRAC_1_PI * cos_n)
    }

    #[inline]
    fn mixture_pdf(&self, p_d: f32, wi: Vec3, cos_n: f32) -> f32 {
        p_d * wi.z * FRAC_1_PI + (1.0 - p_d) * (self.exponent + 1.0) / (2.0 * PI) * cos_n
    }
}

impl BsdfModel for Phong {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        self.f(self.lobe(wo, wi))
    }

    #[inline]
    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let p_d = self.diffuse_probability();
        let (wi, lobe) = if u_lobe < p_d {
            let mut wi = warp::square_to_cosine_hemisphere(u);
            if wi.z <= 0.0 {
                // u on the square's edge maps to the horizon: lift it just above, as `Diffuse` does
                wi = Vec3::new(wi.x, wi.y, 1e-6).normalize();
            }
            (wi, Lobe::Diffuse)
        } else {
            let local = warp::square_to_cosine_power(u, self.exponent);
            (Frame::from_normal(reflect(wo)).to_world(local).normalize(), Lobe::Glossy)
        };
        if wi.z <= 0.0 {
            // the glossy lobe reaches below the surface: the sample is lost
            return None;
        }
        let cos_n = self.lobe(wo, wi);
        let pdf = self.mixture_pdf(p_d, wi, cos_n);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let f = self.f(cos_n);
        // with no glossy part this is cosine sampling of kd/π: the weight is kd exactly
        let weight = if self.ks.is_black() { self.kd } else { f * (wi.z / pdf) };
        Some(BsdfSample { wi, f, pdf, lobe, eta: 1.0, weight })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        self.mixture_pdf(self.diffuse_probability(), wi, self.lobe(wo, wi))
    }

    /// The upper bound `k_d + k_s` (exact at normal incidence); see the module docs.
    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z <= 0.0 {
            Rgb::BLACK
        } else {
            self.kd + self.ks
        }
    }

    fn is_delta(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lobe_probability() {
        let p = Phong { kd: Rgb::new(0.6, 0.2, 0.1), ks: Rgb::splat(0.2), exponent: 10.0 };
        assert!((p.diffuse_probability() - 0.75).abs() < 1e-6);
        let black = Phong { kd: Rgb::BLACK, ks: Rgb::BLACK, exponent: 10.0 };
        assert_eq!(black.diffuse_probability(), 1.0);
        let glossy = Phong { kd: Rgb::BLACK, ks: Rgb::splat(0.5), exponent: 10.0 };
        assert_eq!(glossy.diffuse_probability(), 0.0);
    }

    #[test]
    fn peak_of_the_lobe_is_the_mirror_direction() {
        let p = Phong { kd: Rgb::BLACK, ks: Rgb::WHITE, exponent: 20.0 };
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let peak = p.eval(wo, reflect(wo));
        assert!((peak.r - 22.0 / (2.0 * PI)).abs() < 1e-5, "{peak:?}");
        assert!(p.eval(wo, Vec3::new(0.0, 0.6, 0.8)).r < peak.r);
    }
}
