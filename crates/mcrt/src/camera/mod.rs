//! Cameras: map a position on the film (and, for a lens, a point on the aperture) to a
//! primary ray. One file per kind, as Mitsuba's sensors: [`Perspective`] (a pinhole),
//! [`ThinLens`] (depth of field) and [`Orthographic`].
//!
//! Every kind is placed by a [`CameraFrame`]: `look_at(origin, target, up)` or a `to_world`
//! transform of Mitsuba's camera space (looking along +z, +y up, the image's +x along
//! camera −x).

mod orthographic;
mod perspective;
mod thinlens;

pub use orthographic::Orthographic;
pub use perspective::{focal_length_to_fov, FovAxis, Perspective, Projection, FILM_35MM_DIAGONAL};
pub use thinlens::ThinLens;

use crate::math::{Ray, Transform, Vec2, Vec3};

/// A camera of one of the kinds above (static dispatch).
#[derive(Clone, Debug)]
pub enum Camera {
    Perspective(Perspective),
    ThinLens(ThinLens),
    Orthographic(Orthographic),
}

impl Camera {
    /// Whether the camera takes a point on its aperture: the render loop then draws two
    /// more numbers right after the film position (and none otherwise, so that a pinhole
    /// image keeps every other sampler dimension where it was).
    #[inline(always)]
    pub fn has_lens(&self) -> bool {
        matches!(self, Camera::ThinLens(t) if t.has_lens())
    }

    /// The primary ray through film position `film` (pixels of the full film) and, for a
    /// camera with a lens, the aperture sample `lens` in `[0,1)²` (ignored otherwise).
    #[inline(always)]
    pub fn generate_ray(&self, film: Vec2, lens: Vec2) -> Ray {
        match self {
            Camera::Perspective(p) => p.generate_ray(film),
            Camera::ThinLens(t) => t.generate_ray(film, lens),
            Camera::Orthographic(o) => o.generate_ray(film),
        }
    }

    /// The direction the camera looks along.
    pub fn forward(&self) -> Vec3 {
        match self {
            Camera::Perspective(p) => p.forward(),
            Camera::ThinLens(t) => t.pinhole().forward(),
            Camera::Orthographic(o) => o.forward(),
        }
    }
}

/// Where a camera is and how it is turned: its position, its unit viewing direction, and the
/// world directions of the image's +x (`right`) and top (`up`). `right` and `up` carry the
/// camera's scale along them (1 for a perspective camera, whose frame must be orthonormal;
/// the view extent for an orthographic one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraFrame {
    pub origin: Vec3,
    pub forward: Vec3,
    pub right: Vec3,
    pub up: Vec3,
}

impl CameraFrame {
    /// Looking from `origin` at `target`, the image's top towards `up`; `None` when `up` is
    /// zero or parallel to the viewing direction, or `target` is `origin`.
    pub fn look_at(origin: Vec3, target: Vec3, up: Vec3) -> Option<Self> {
        let forward = (target - origin).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let up = right.cross(forward);
        Some(CameraFrame { origin, forward, right, up })
    }

    /// The frame of Mitsuba's camera space under `t`: camera +z looks forward, +y is up, and
    /// the image's +x runs along camera −x. `right` and `up` keep the scale of `t` (the
    /// length of its x and y columns); `forward` is normalised. `None` when `t` maps the
    /// camera's axes onto fewer than three directions.
    pub fn from_transform(t: &Transform) -> Option<Self> {
        let forward = t.vector(Vec3::Z).try_normalize()?;
        let right = -t.vector(Vec3::X);
        let up = t.vector(Vec3::Y);
        (right.cross(up).length() > 0.0).then_some(CameraFrame { origin: t.point(Vec3::ZERO), forward, right, up })
    }

    /// Whether the frame is a rotation (or a mirroring) and a translation: `right`, `up` and
    /// `forward` of unit length (within `tol`) and orthogonal. A perspective camera needs
    /// it, as in Mitsuba (which refuses scale factors but accepts a scale of −1).
    pub fn is_rigid(&self, tol: f32) -> bool {
        let unit = |v: Vec3| (v.length() - 1.0).abs() <= tol;
        let ortho = |a: Vec3, b: Vec3| a.dot(b).abs() <= tol;
        unit(self.right) && unit(self.up) && ortho(self.right, self.up) && ortho(self.right, self.forward) && ortho(self.up, self.forward)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_look_at_transform_gives_the_look_at_frame() {
        // Mitsuba's look_at matrix has columns left = up × dir, up' = dir × left, dir, origin
        let (o, target, up) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.5, -1.0), Vec3::Y);
        let a = CameraFrame::look_at(o, target, up).unwrap();
        let dir = (target - o).normalize();
        let left = up.cross(dir).normalize();
        let new_up = dir.cross(left);
        let rows = [[left.x, new_up.x, dir.x, o.x], [left.y, new_up.y, dir.y, o.y], [left.z, new_up.z, dir.z, o.z], [0.0, 0.0, 0.0, 1.0]];
        let b = CameraFrame::from_transform(&Transform::from_rows(rows).unwrap()).unwrap();
        for (u, v) in [(a.forward, b.forward), (a.right, b.right), (a.up, b.up), (a.origin, b.origin)] {
            assert!((u - v).length() < 1e-5, "{u:?} vs {v:?}");
        }
        assert!(b.is_rigid(1e-4));
        let mirrored = Transform::from_rows(rows).unwrap().then_after(&Transform::scale(Vec3::new(-1.0, 1.0, 1.0)).unwrap());
        let m = CameraFrame::from_transform(&mirrored).unwrap();
        assert!(m.is_rigid(1e-4) && (m.right + a.right).length() < 1e-5, "mirroring flips the image's x");
        let scaled = Transform::from_rows(rows).unwrap().then_after(&Transform::scale(Vec3::splat(2.0)).unwrap());
        assert!(!CameraFrame::from_transform(&scaled).unwrap().is_rigid(1e-4));
    }
}
