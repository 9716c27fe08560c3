//! A constant environment: radiance `L` arrives from every direction that escapes the scene.
//! Sampled uniformly over the sphere of directions, `p(ω) = 1/(4π)` (as Mitsuba's `constant`).
//!
//! ```toml
//! background = [0.5, 0.5, 0.5]
//! ```

use super::LightSample;
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp;

#[derive(Clone, Debug)]
pub struct ConstantBackground {
    pub radiance: Rgb,
}

impl ConstantBackground {
    #[inline]
    pub fn le(&self, _dir: Vec3) -> Rgb {
        self.radiance
    }

    #[inline]
    pub fn sample_li(&self, u: Vec2) -> Option<LightSample> {
        let wi = warp::square_to_uniform_sphere(u);
        Some(LightSample {
            wi,
            dist: f32::INFINITY,
            p: Vec3::ZERO,
            n: Vec3::ZERO,
            li: self.radiance,
            pdf: warp::uniform_sphere_pdf(),
            is_delta: false,
        })
    }

    #[inline]
    pub fn pdf_li(&self, _wi: Vec3) -> f32 {
        warp::uniform_sphere_pdf()
    }

    /// Flux into a sphere of radius `r` around the scene: `π · 4π r² · mean(L)`.
    pub fn power(&self, r: f32) -> f32 {
        let pi = std::f32::consts::PI;
        pi * 4.0 * pi * r * r * self.radiance.mean()
    }
}
