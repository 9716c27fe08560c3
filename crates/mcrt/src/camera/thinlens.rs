//! The thin-lens camera, as Mitsuba's `thinlens` sensor: a perspective camera whose rays
//! start on a disk of radius `aperture_radius` around its position and all pass through the
//! point the pinhole ray reaches at depth `focus_distance` (depth measured along the viewing
//! direction). A point on that plane is therefore seen at one film position through every
//! point of the lens; a point at depth `z` is spread over a disk of radius
//! `aperture_radius · |1/z − 1/focus_distance|` in units of the image plane at depth 1
//! (the thin-lens circle of confusion).
//!
//! The aperture point is `aperture_radius · concentric(lens)` in camera space (x, y), that
//! is `−x · right + y · up` in the world, as Mitsuba maps its aperture sample. An aperture
//! of radius 0 takes no sample and gives the perspective camera's rays bit for bit.

use super::Perspective;
use crate::math::{Ray, Vec2};
use crate::sampling::warp::square_to_uniform_disk_concentric;

#[derive(Clone, Debug)]
pub struct ThinLens {
    pinhole: Perspective,
    aperture_radius: f32,
    focus_distance: f32,
}

impl ThinLens {
    pub fn new(pinhole: Perspective, aperture_radius: f32, focus_distance: f32) -> Self {
        ThinLens { pinhole, aperture_radius, focus_distance }
    }

    /// The perspective camera it is around.
    pub fn pinhole(&self) -> &Perspective {
        &self.pinhole
    }

    /// Whether it takes an aperture sample (a radius above 0).
    #[inline(always)]
    pub fn has_lens(&self) -> bool {
        self.aperture_radius > 0.0
    }

    #[inline]
    pub fn generate_ray(&self, film: Vec2, lens: Vec2) -> Ray {
        if !self.has_lens() {
            return self.pinhole.generate_ray(film);
        }
        let p = &self.pinhole;
        let disk = square_to_uniform_disk_concentric(lens) * self.aperture_radius;
        let offset = p.right() * -disk.x + p.up() * disk.y;
        // the pinhole direction has depth 1 along forward: scaled, it reaches the focus plane
        let focus = p.direction(film) * self.focus_distance;
        let d = focus - offset;
        let len = d.length();
        let d = d / len;
        // depth along forward per unit of t: focus_distance / len (the offset is across it)
        let per_depth = len / self.focus_distance;
        let (near, far) = p.clip();
        Ray { o: p.origin + offset, d, t_min: near * per_depth, t_max: far * per_depth }
    }
}
