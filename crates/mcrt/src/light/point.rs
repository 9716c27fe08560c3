//! Point lights: intensity `I` (W/sr) from a point; incident radiance is a delta,
//! `E = I cos θ / r²`. Never part of an MIS weight.
//!
//! ```toml
//! [[lights]]
//! type = "point"
//! position = [0, 1.9, 0]
//! intensity = [10, 10, 10]
//! ```

use super::LightSample;
use crate::math::{Rgb, Vec3};

#[derive(Clone, Debug)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Rgb,
}

impl PointLight {
    #[inline]
    pub fn sample_li(&self, x: Vec3) -> Option<LightSample> {
        point_sample(self.position, self.intensity, x)
    }

    /// Flux `4π · mean(I)`.
    pub fn power(&self) -> f32 {
        4.0 * std::f32::consts::PI * self.intensity.mean()
    }
}

/// The delta sample of intensity `intensity` at `position` seen from `x`: `I / r²` along the
/// direction to it (`None` at the light itself).
#[inline]
pub(super) fn point_sample(position: Vec3, intensity: Rgb, x: Vec3) -> Option<LightSample> {
    let d = position - x;
    let dist2 = d.length_squared();
    if dist2 <= 0.0 {
        return None;
    }
    let dist = dist2.sqrt();
    Some(LightSample { wi: d / dist, dist, p: position, n: Vec3::ZERO, li: intensity * (1.0 / dist2), pdf: 1.0, is_delta: true })
}
