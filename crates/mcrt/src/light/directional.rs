//! Directional lights (a sun): parallel light of irradiance `E` (W/m² on a surface facing
//! it) travelling along `direction`, as Mitsuba's `directional`. The radiance arriving at
//! any point is a delta in the direction `-direction` that delivers `E` per unit area
//! perpendicular to the beam. Shadow rays run towards a point beyond the scene's bounding
//! sphere (set when the scene is built).
//!
//! ```toml
//! [[lights]]
//! type = "directional"
//! direction = [-1, -2, -0.5]
//! irradiance = [3, 2.8, 2.5]
//! ```

use super::LightSample;
use crate::math::{Rgb, Vec3};

#[derive(Clone, Debug)]
pub struct DirectionalLight {
    /// The unit direction the light travels in.
    pub direction: Vec3,
    pub irradiance: Rgb,
    /// The scene's bounding sphere.
    pub center: Vec3,
    pub radius: f32,
}

impl DirectionalLight {
    pub fn new(direction: Vec3, irradiance: Rgb) -> DirectionalLight {
        DirectionalLight { direction: direction.normalize(), irradiance, center: Vec3::ZERO, radius: 1.0 }
    }

    #[inline]
    pub fn sample_li(&self, x: Vec3) -> Option<LightSample> {
        let r = self.radius.max((x - self.center).length());
        let wi = -self.direction;
        let dist = 2.0 * r;
        Some(LightSample { wi, dist, p: x + wi * dist, n: Vec3::ZERO, li: self.irradiance, pdf: 1.0, is_delta: true })
    }

    /// Flux through the scene's bounding sphere: `π r² mean(E)`.
    pub fn power(&self) -> f32 {
        std::f32::consts::PI * self.radius * self.radius * self.irradiance.mean()
    }
}
