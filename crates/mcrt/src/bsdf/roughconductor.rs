//! A rough conductor: the GGX microfacet BRDF (Walter et al. 2007), isotropic, one-sided.
//!
//! ```text
//! f_r(ωo, ωi) = R D(ω_h) G(ωo, ωi) F / (4 cos θ_o cos θ_i),   ω_h = (ωo + ωi) / |ωo + ωi|,
//! D(ω_h)  = α² / (π (sin² θ_h + α² cos² θ_h)²)          (GGX; ∫ D cos θ_h dω_h = 1),
//! G1(ω)   = 2 / (1 + sqrt(1 + α² tan² θ))               (Smith, for GGX),
//! G       = G1(ωo) G1(ωi)                               (separable, as Mitsuba 3),
//! ```
//!
//! with the roughness `α` and the tint `R` (`specular_reflectance`, default 1). The Fresnel
//! factor is `F = 1`: an idealised conductor that reflects everything at every angle (Mitsuba's
//! `roughconductor` with `material = "none"`). Black when `ωo` or `ωi` is below the surface.
//!
//! **Sampling** draws a microfacet normal from the distribution of normals visible from `ωo`
//! (Heitz 2018, "Sampling the GGX distribution of visible normals"),
//! `D_ωo(ω_h) = G1(ωo) max(0, ωo·ω_h) D(ω_h) / cos θ_o`, and reflects `ωo` about it,
//! `ωi = 2 (ωo·ω_h) ω_h - ωo`. The Jacobian of the reflection, `dω_h/dω_i = 1/(4 ωo·ω_h)`,
//! gives
//!
//! ```text
//! p(ωi) = D_ωo(ω_h) / (4 ωo·ω_h) = G1(ωo) D(ω_h) / (4 cos θ_o),
//! weight = f cos θ_i / p = R G1(ωi).
//! ```
//!
//! A reflected direction below the surface is rejected (`sample` returns `None`), so `pdf`
//! integrates to `1 - P(rejection) < 1` over the sphere; at normal incidence
//! `P(rejection) = P(θ_h > 45°) = α² / (1 + α²)`.
//!
//! **Albedo.** `ρ(ωo) = R E[G1(ωi)]` (the mean weight) has no closed form; `albedo` returns the
//! upper bound `R`: with `F = 1` a microfacet surface loses energy only through masking
//! (single scattering) and rejected directions.
//!
//! ```toml
//! [materials.metal]
//! type = "roughconductor"
//! alpha = 0.2
//! specular_reflectance = [0.95, 0.64, 0.54]
//! ```

use super::{BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughConductor {
    /// GGX roughness `α` (the scene loader requires `1e-4 ≤ α ≤ 1`).
    pub alpha: f32,
    pub specular_reflectance: Rgb,
}

impl RoughConductor {
    /// The GGX normal distribution `D(h)` (0 below the surface).
    #[inline]
    pub fn distribution(&self, h: Vec3) -> f32 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        // sin² θ_h + α² cos² θ_h, without the cancellation of 1 - cos² θ_h near the normal
        let d = h.x * h.x + h.y * h.y + a2 * h.z * h.z;
        a2 * FRAC_1_PI / (d * d)
    }

    /// Smith's masking function `G1(w)` for GGX (0 below the surface).
    #[inline]
    pub fn smith_g1(&self, w: Vec3) -> f32 {
        if w.z <= 0.0 {
            return 0.0;
        }
        let tan2 = (w.x * w.x + w.y * w.y) / (w.z * w.z);
        2.0 / (1.0 + (1.0 + self.alpha * self.alpha * tan2).sqrt())
    }

    /// The density of visible normals `D_wo(h) = G1(wo) max(0, wo·h) D(h) / cos θ_o`, per unit
    /// solid angle of `h`.
    #[inline]
    pub fn visible_normal_pdf(&self, wo: Vec3, h: Vec3) -> f32 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        self.smith_g1(wo) * wo.dot(h).max(0.0) * self.distribution(h) / wo.z
    }

    /// A normal drawn from `D_wo` (`wo` above the surface), by Heitz's method: stretch `wo` to
    /// the configuration of roughness 1, sample the projected area of the hemisphere seen from
    /// there (a disk, half of it foreshortened), and unstretch the normal.
    #[inline]
    pub fn sample_visible_normal(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let a = self.alpha;
        let v = Vec3::new(a * wo.x, a * wo.y, wo.z).normalize();
        let len2 = v.x * v.x + v.y * v.y;
        let t1 = if len2 > 0.0 { Vec3::new(-v.y, v.x, 0.0) / len2.sqrt() } else { Vec3::X };
        let t2 = v.cross(t1);
        // a uniform point on the unit disk, its upper half squeezed to the visible part
        let r = u.x.sqrt();
        let (s, c) = crate::sampling::warp::sin_cos_2pi(u.y);
        let p1 = r * c;
        let mut p2 = r * s;
        let blend = 0.5 * (1.0 + v.z);
        p2 = (1.0 - blend) * (1.0 - p1 * p1).max(0.0).sqrt() + blend * p2;
        let pz = (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
        let n = t1 * p1 + t2 * p2 + v * pz;
        Vec3::new(a * n.x, a * n.y, n.z.max(0.0)).normalize()
    }
}

impl BsdfModel for RoughConductor {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let h = (wo + wi).normalize();
        let d = self.distribution(h);
        let g = self.smith_g1(wo) * self.smith_g1(wi);
        self.specular_reflectance * (d * g / (4.0 * wo.z * wi.z))
    }

    #[inline]
    fn sample(&self, wo: Vec3, _u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let h = self.sample_visible_normal(wo, u);
        let wo_h = wo.dot(h);
        if wo_h.is_nan() || wo_h <= 0.0 {
            return None;
        }
        let wi = (h * (2.0 * wo_h) - wo).normalize();
        if wi.z <= 0.0 {
            return None;
        }
        // f and pdf from the half vector of (wo, wi), as eval and pdf compute them; their
        // ratio is R G1(wi) up to rounding, whatever the sampled h's own rounding
        let f = self.eval(wo, wi);
        let pdf = self.pdf(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let weight = self.specular_reflectance * self.smith_g1(wi);
        Some(BsdfSample { wi, f, pdf, lobe: Lobe::Glossy, eta: 1.0, weight })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let h = (wo + wi).normalize();
        self.smith_g1(wo) * self.distribution(h) / (4.0 * wo.z)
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    #[test]
    fn distribution_and_masking_limits() {
        let b = RoughConductor { alpha: 0.3, specular_reflectance: Rgb::WHITE };
        // D(n) = 1 / (π α²); G1 = 1 at normal incidence and 0 at grazing
        assert!((b.distribution(Vec3::Z) - 1.0 / (PI * 0.09)).abs() < 1e-4);
        assert!((b.smith_g1(Vec3::Z) - 1.0).abs() < 1e-7);
        assert!(b.smith_g1(Vec3::new(1.0, 0.0, 1e-6).normalize()) < 1e-4);
        assert_eq!(b.distribution(-Vec3::Z), 0.0);
    }

    #[test]
    fn visible_normals_face_the_viewer() {
        let b = RoughConductor { alpha: 0.5, specular_reflectance: Rgb::WHITE };
        let wo = Vec3::new(0.8, 0.0, 0.6);
        let mut r = crate::sampling::Pcg32::new(1, 2);
        for _ in 0..1000 {
            let h = b.sample_visible_normal(wo, Vec2::new(r.next_f32(), r.next_f32()));
            assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0 && wo.dot(h) >= -1e-6, "{h}");
        }
    }
}
