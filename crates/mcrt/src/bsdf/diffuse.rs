//! The Lambertian BRDF `f_r = ρ/π`, one-sided as in Mitsuba: black when `wo` or `wi` is
//! below the surface.
//!
//! Sampling is the lecture's "ideal" importance sampling: cosine-weighted directions,
//! `p(ωi) = cos θ_i / π`, so the throughput update `f cos θ_i / p = ρ` is the albedo itself.
//!
//! ```toml
//! [materials.white]
//! type = "diffuse"
//! reflectance = [0.885809, 0.698859, 0.666422]
//! ```

use super::{BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp;
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diffuse {
    pub reflectance: Rgb,
}

impl BsdfModel for Diffuse {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        self.reflectance * FRAC_1_PI
    }

    #[inline]
    fn sample(&self, wo: Vec3, _u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let mut wi = warp::square_to_cosine_hemisphere(u);
        if wi.z <= 0.0 {
            // the concentric map reaches the circle's edge for u on the square's edge: lift
            // the direction just above the horizon rather than fail
            wi = Vec3::new(wi.x, wi.y, 1e-6).normalize();
        }
        let pdf = warp::cosine_hemisphere_pdf(wi);
        if pdf <= 0.0 {
            return None;
        }
        Some(BsdfSample { wi, f: self.reflectance * FRAC_1_PI, pdf, lobe: Lobe::Diffuse, eta: 1.0, weight: self.reflectance })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        warp::cosine_hemisphere_pdf(wi)
    }

    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z <= 0.0 {
            Rgb::BLACK
        } else {
            self.reflectance
        }
    }

    fn is_delta(&self) -> bool {
        false
    }
}
