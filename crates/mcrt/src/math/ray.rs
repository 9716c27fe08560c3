//! A ray `o + t d` with a parametric interval `[t_min, t_max]`.

use super::Vec3;

/// A ray with origin, direction and the interval of `t` in which hits count.
/// The direction need not be normalised; `t` is measured in units of `|d|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub o: Vec3,
    pub d: Vec3,
    pub t_min: f32,
    pub t_max: f32,
}

impl Ray {
    /// A ray over `[0, inf)`.
    #[inline]
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Ray { o, d, t_min: 0.0, t_max: f32::INFINITY }
    }

    /// A ray over `[0, t_max]`.
    #[inline]
    pub fn segment(o: Vec3, d: Vec3, t_max: f32) -> Self {
        Ray { o, d, t_min: 0.0, t_max }
    }

    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }
}
