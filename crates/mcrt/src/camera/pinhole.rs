//! The perspective pinhole camera, as Mitsuba's `perspective` sensor.
//!
//! `look_at(origin, target, up)`: `forward = normalize(target - origin)`, the image's +x runs
//! along `normalize(forward × up)`, the image's top along the up vector. `fov` is the *full*
//! opening angle along `fov_axis` (`x` = width, `y` = height, `smaller` = the smaller side).
//! A film position `(x, y)` in pixels (pixel (0,0) top-left, covering `[0,1)²`) maps to the
//! direction `forward + (2x/W - 1) tan(fov_x/2) right + (1 - 2y/H) tan(fov_y/2) up`. Rays
//! start at the near plane and end at the far plane (distances along `forward`).
//!
//! ```toml
//! [camera]
//! origin = [0, 0, 3.9]
//! target = [0, 0, 0]
//! up = [0, 1, 0]
//! fov = 39.3077          # degrees, full angle
//! fov_axis = "smaller"   # x | y | smaller
//! ```

use crate::math::{Ray, Vec2, Vec3};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FovAxis {
    X,
    Y,
    #[default]
    Smaller,
}

#[derive(Clone, Debug)]
pub struct Pinhole {
    pub origin: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_x: f32,
    tan_y: f32,
    inv_w: f32,
    inv_h: f32,
    near: f32,
    far: f32,
}

impl Pinhole {
    /// `None` when `forward` and `up` are parallel or zero.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        origin: Vec3,
        target: Vec3,
        up: Vec3,
        fov_deg: f32,
        axis: FovAxis,
        width: u32,
        height: u32,
        near: f32,
        far: f32,
    ) -> Option<Self> {
        let forward = (target - origin).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let up = right.cross(forward);
        let t = (0.5 * fov_deg.to_radians()).tan();
        let aspect = width as f32 / height as f32;
        let along_x = match axis {
            FovAxis::X => true,
            FovAxis::Y => false,
            FovAxis::Smaller => width <= height,
        };
        let (tan_x, tan_y) = if along_x { (t, t / aspect) } else { (t * aspect, t) };
        Some(Pinhole { origin, forward, right, up, tan_x, tan_y, inv_w: 1.0 / width as f32, inv_h: 1.0 / height as f32, near, far })
    }

    /// The primary ray through film position `film` (in pixels), with unit direction.
    #[inline]
    pub fn generate_ray(&self, film: Vec2) -> Ray {
        let sx = 2.0 * film.x * self.inv_w - 1.0;
        let sy = 1.0 - 2.0 * film.y * self.inv_h;
        let d = self.forward + self.right * (sx * self.tan_x) + self.up * (sy * self.tan_y);
        let len = d.length();
        let d = d / len;
        // distance along forward = t * cos; cos = 1/len
        Ray { o: self.origin, d, t_min: self.near * len, t_max: self.far * len }
    }

    pub fn forward(&self) -> Vec3 {
        self.forward
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn image_axes_follow_the_convention() {
        let c = Pinhole::new(Vec3::new(0.0, 0.0, 3.9), Vec3::ZERO, Vec3::Y, 90.0, FovAxis::X, 200, 100, 0.0, 100.0).unwrap();
        let centre = c.generate_ray(Vec2::new(100.0, 50.0));
        assert!((centre.d - (-Vec3::Z)).length() < 1e-6);
        // right edge, middle row: 45 degrees to +x
        let r = c.generate_ray(Vec2::new(200.0, 50.0));
        assert!((r.d - Vec3::new(1.0, 0.0, -1.0).normalize()).length() < 1e-6);
        // top row: towards +y, half the tangent for a 2:1 film
        let t = c.generate_ray(Vec2::new(100.0, 0.0));
        assert!((t.d - Vec3::new(0.0, 0.5, -1.0).normalize()).length() < 1e-6);
    }
}
