//! The orthographic camera, as Mitsuba's `orthographic` sensor: parallel rays along the
//! viewing direction. In camera space the film spans x in [−1, 1] across its width and y in
//! [−1/a, 1/a] across its height (a = width / height), on the near plane; the scale of
//! `to_world` stretches that extent (a scale of 2 on x views 4 units across). Rays start on
//! the near plane and end `far_clip − near_clip` further (in camera-space depth).

use super::CameraFrame;
use crate::math::{Ray, Vec2, Vec3};

#[derive(Clone, Debug)]
pub struct Orthographic {
    /// The film's centre on the near plane.
    centre: Vec3,
    forward: Vec3,
    /// Half the film's width and height, as world vectors.
    half_x: Vec3,
    half_y: Vec3,
    inv_w: f32,
    inv_h: f32,
    t_max: f32,
}

impl Orthographic {
    /// `frame` with the scale of its `to_world` in `right` and `up`; `depth_scale` is the
    /// length of its z column (world distance per unit of camera depth).
    pub fn new(frame: &CameraFrame, depth_scale: f32, width: u32, height: u32, near: f32, far: f32) -> Self {
        let aspect = width as f32 / height as f32;
        Orthographic {
            centre: frame.origin + frame.forward * (near * depth_scale),
            forward: frame.forward,
            half_x: frame.right,
            half_y: frame.up / aspect,
            inv_w: 1.0 / width as f32,
            inv_h: 1.0 / height as f32,
            t_max: (far - near) * depth_scale,
        }
    }

    #[inline]
    pub fn generate_ray(&self, film: Vec2) -> Ray {
        let sx = 2.0 * film.x * self.inv_w - 1.0;
        let sy = 1.0 - 2.0 * film.y * self.inv_h;
        Ray { o: self.centre + self.half_x * sx + self.half_y * sy, d: self.forward, t_min: 0.0, t_max: self.t_max }
    }

    pub fn forward(&self) -> Vec3 {
        self.forward
    }
}
