//! Projectors (Mitsuba's `projector`): a point light that throws an image, as a camera seen
//! backwards. Placed by `to_world` at its origin, looking along its local +z, with the
//! image's width across local x (mirrored, as a camera's film) and its field of view
//! `fov_x`: a local direction `d` with `d.z > 0` meets the image at
//!
//! ```text
//! u = ½ - ½ d.x / (d.z tan(fov_x/2)),   v = ½ - ½ d.y / (d.z tan(fov_y/2))
//! ```
//!
//! (outside `[0, 1]²`, no light), and the image is the irradiance `π · scale · E(u, v)` it
//! casts on the plane at distance 1 across its axis (Mitsuba's factor π included). A point
//! at distance `r`, at the angle `θ` off the axis, so receives the delta of radiance
//! `π scale E(u, v) / (r² cos³ θ)`: the intensity towards it is the plane's irradiance times
//! `1/cos³ θ`, the plane's distance and slant.
//!
//! ```toml
//! [[lights]]
//! type = "projector"
//! to_world = [{ translate = [0, 2, 3] }, { rotate = { axis = [0, 1, 0], angle = 180 } }]
//! irradiance = { type = "bitmap", file = "slide.png" }
//! fov = 30
//! scale = 2
//! ```

use super::LightSample;
use crate::math::{Frame, Vec2, Vec3};
use crate::texture::Texture;

#[derive(Clone, Debug)]
pub struct Projector {
    pub position: Vec3,
    /// Its local axes: `n` the one it looks along.
    pub frame: Frame,
    pub irradiance: Texture,
    pub scale: f32,
    /// `tan(fov_x / 2)` and `tan(fov_y / 2)`.
    pub tan_x: f32,
    pub tan_y: f32,
}

impl Projector {
    /// The projector's sample towards the point `x`: the delta of radiance (module docs).
    #[inline]
    pub fn sample_li(&self, x: Vec3) -> Option<LightSample> {
        let d = x - self.position;
        let local = self.frame.to_local(d);
        if local.z <= 0.0 {
            return None;
        }
        let uv = Vec2::new(0.5 - 0.5 * local.x / (local.z * self.tan_x), 0.5 - 0.5 * local.y / (local.z * self.tan_y));
        if !(0.0..=1.0).contains(&uv.x) || !(0.0..=1.0).contains(&uv.y) {
            return None;
        }
        let dist2 = d.length_squared();
        let dist = dist2.sqrt();
        let cos = local.z / dist;
        let li = self.irradiance.eval(uv) * (std::f32::consts::PI * self.scale / (dist2 * cos * cos * cos));
        if li.is_black() {
            return None;
        }
        Some(LightSample { wi: -d / dist, dist, p: self.position, n: Vec3::ZERO, li, pdf: 1.0, is_delta: true })
    }

    /// Flux: the irradiance `π scale E` over the image's rectangle at distance 1, whose
    /// area is `4 tan(fov_x/2) tan(fov_y/2)` (the image's mean for `E`).
    pub fn power(&self) -> f32 {
        std::f32::consts::PI * self.scale * self.irradiance.mean().mean() * 4.0 * self.tan_x * self.tan_y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rgb;

    /// Mitsuba 3.9.1's projector of a constant irradiance 1 with fov 60 (on x) and scale 2,
    /// square: `π · 2` on its axis at distance 1; off the axis, `1/(r² cos³ θ)` times that;
    /// nothing behind it or outside the frame.
    #[test]
    fn a_constant_image_lights_the_plane_at_distance_one_evenly() {
        let t = (30.0f32).to_radians().tan();
        let p = Projector {
            position: Vec3::ZERO,
            frame: Frame { s: Vec3::X, t: Vec3::Y, n: Vec3::Z },
            irradiance: Texture::Constant(Rgb::WHITE),
            scale: 2.0,
            tan_x: t,
            tan_y: t,
        };
        let on_axis = p.sample_li(Vec3::Z).unwrap();
        assert!((on_axis.li.r - 2.0 * std::f32::consts::PI).abs() < 1e-5);
        // a point of the plane z = 1 receives the same irradiance: li · cos θ
        let x = Vec3::new(0.4, -0.3, 1.0);
        let ls = p.sample_li(x).unwrap();
        let cos = 1.0 / x.length();
        assert!((ls.li.r * cos - 2.0 * std::f32::consts::PI).abs() < 1e-4, "{}", ls.li.r * cos);
        assert!(p.sample_li(Vec3::new(0.0, 0.0, -1.0)).is_none());
        assert!(p.sample_li(Vec3::new(0.7, 0.0, 1.0)).is_none());
        assert!((p.power() - 2.0 * std::f32::consts::PI * 4.0 * t * t).abs() < 1e-4);
    }
}
