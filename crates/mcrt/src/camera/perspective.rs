//! The perspective pinhole camera, as Mitsuba's `perspective` sensor.
//!
//! The camera's frame is either `look_at(origin, target, up)` or a `to_world` transform of
//! Mitsuba's camera space, which looks along +z with +y up; the image's +x runs along
//! camera −x (so `look_at` puts the image's right at `forward × up`, and a `to_world` with a
//! scale of −1 on x mirrors the image, as in Mitsuba). `tan_x`, `tan_y` are the tangents of
//! the half opening angles across the width and the height ([`FovAxis::tangents`]). A film
//! position `(x, y)` in pixels of the full film (pixel (0,0) top-left, covering `[0,1)²`)
//! maps to the direction
//! `forward + (2x/W − cx) tan_x · right + (cy − 2y/H) tan_y · up`, with `cx = 1 − 2·ppx`,
//! `cy = 1 − 2·ppy` for the principal point offsets `ppx`, `ppy` (fractions of the film,
//! Mitsuba's `principal_point_offset_x/y`). Rays start at the near plane and end at the far
//! plane (distances along `forward`).

use super::CameraFrame;
use crate::math::{Ray, Vec2, Vec3};

/// Which side of the film `fov` is measured across.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FovAxis {
    /// The width (Mitsuba's default).
    #[default]
    X,
    Y,
    /// The film's diagonal (a focal length is converted to it).
    Diagonal,
    Smaller,
    Larger,
}

impl FovAxis {
    /// The names read from scene files, in the order of the variants.
    pub const NAMES: &'static [&'static str] = &["x", "y", "diagonal", "smaller", "larger"];

    pub fn from_name(s: &str) -> Option<FovAxis> {
        let all = [FovAxis::X, FovAxis::Y, FovAxis::Diagonal, FovAxis::Smaller, FovAxis::Larger];
        Self::NAMES.iter().position(|n| *n == s).map(|i| all[i])
    }

    /// The tangents of the half opening angles across the width and the height of a
    /// `width × height` film whose full opening angle along this axis is `fov_deg`.
    pub fn tangents(self, fov_deg: f32, width: u32, height: u32) -> (f32, f32) {
        let t = (0.5 * fov_deg.to_radians()).tan();
        let aspect = width as f32 / height as f32;
        let along_x = match self {
            FovAxis::X => true,
            FovAxis::Y => false,
            FovAxis::Smaller => width <= height,
            FovAxis::Larger => width >= height,
            FovAxis::Diagonal => {
                let (w, h) = (width as f64, height as f64);
                let d = (w * w + h * h).sqrt();
                let t = t as f64;
                return ((t * w / d) as f32, (t * h / d) as f32);
            }
        };
        if along_x {
            (t, t / aspect)
        } else {
            (t * aspect, t)
        }
    }
}

/// The diagonal of 35 mm film (36 × 24 mm), which focal lengths are given against.
pub const FILM_35MM_DIAGONAL: f64 = 43.266_615_305_567_87;

/// The full diagonal opening angle, in degrees, of a lens of `focal_mm` on 35 mm film.
pub fn focal_length_to_fov(focal_mm: f32) -> f32 {
    (2.0 * (FILM_35MM_DIAGONAL / (2.0 * focal_mm as f64)).atan()).to_degrees() as f32
}

/// What a perspective camera is made of besides its frame.
#[derive(Clone, Copy, Debug)]
pub struct Projection {
    /// Full film size in pixels.
    pub width: u32,
    pub height: u32,
    pub tan_x: f32,
    pub tan_y: f32,
    /// Principal point offsets, fractions of the film's width and height.
    pub offset: Vec2,
    pub near: f32,
    pub far: f32,
}

#[derive(Clone, Debug)]
pub struct Perspective {
    pub origin: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_x: f32,
    tan_y: f32,
    inv_w: f32,
    inv_h: f32,
    cx: f32,
    cy: f32,
    near: f32,
    far: f32,
}

impl Perspective {
    pub fn new(frame: &CameraFrame, p: &Projection) -> Self {
        Perspective {
            origin: frame.origin,
            forward: frame.forward,
            right: frame.right,
            up: frame.up,
            tan_x: p.tan_x,
            tan_y: p.tan_y,
            inv_w: 1.0 / p.width as f32,
            inv_h: 1.0 / p.height as f32,
            cx: 1.0 - 2.0 * p.offset.x,
            cy: 1.0 - 2.0 * p.offset.y,
            near: p.near,
            far: p.far,
        }
    }

    /// The direction (not normalised; its component along `forward` is 1) through film
    /// position `film`.
    #[inline(always)]
    pub(super) fn direction(&self, film: Vec2) -> Vec3 {
        let sx = 2.0 * film.x * self.inv_w - self.cx;
        let sy = self.cy - 2.0 * film.y * self.inv_h;
        self.forward + self.right * (sx * self.tan_x) + self.up * (sy * self.tan_y)
    }

    /// The primary ray through film position `film` (in pixels), with unit direction.
    #[inline]
    pub fn generate_ray(&self, film: Vec2) -> Ray {
        let d = self.direction(film);
        let len = d.length();
        let d = d / len;
        // distance along forward = t * cos; cos = 1/len
        Ray { o: self.origin, d, t_min: self.near * len, t_max: self.far * len }
    }

    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    pub(super) fn right(&self) -> Vec3 {
        self.right
    }

    pub(super) fn up(&self) -> Vec3 {
        self.up
    }

    pub(super) fn clip(&self) -> (f32, f32) {
        (self.near, self.far)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(fov: f32, axis: FovAxis, w: u32, h: u32) -> Perspective {
        let frame = CameraFrame::look_at(Vec3::new(0.0, 0.0, 3.9), Vec3::ZERO, Vec3::Y).unwrap();
        let (tan_x, tan_y) = axis.tangents(fov, w, h);
        Perspective::new(&frame, &Projection { width: w, height: h, tan_x, tan_y, offset: Vec2::ZERO, near: 0.0, far: 100.0 })
    }

    #[test]
    fn image_axes_follow_the_convention() {
        let c = camera(90.0, FovAxis::X, 200, 100);
        let centre = c.generate_ray(Vec2::new(100.0, 50.0));
        assert!((centre.d - (-Vec3::Z)).length() < 1e-6);
        // right edge, middle row: 45 degrees to +x
        let r = c.generate_ray(Vec2::new(200.0, 50.0));
        assert!((r.d - Vec3::new(1.0, 0.0, -1.0).normalize()).length() < 1e-6);
        // top row: towards +y, half the tangent for a 2:1 film
        let t = c.generate_ray(Vec2::new(100.0, 0.0));
        assert!((t.d - Vec3::new(0.0, 0.5, -1.0).normalize()).length() < 1e-6);
    }

    /// The opening angles across the width of a 200 × 100 film, in degrees, computed by hand
    /// from `tan(fov_x/2)`: for `fov = 60` on `y`, `tan_x = 2 tan 30°`, so
    /// `fov_x = 2 atan(2/√3) = 98.2132°`; on the diagonal (√(200² + 100²) = 223.607 pixels),
    /// `tan_x = tan 30° · 200/223.607`, so `fov_x = 54.6235°`. Mitsuba 3.9 reports
    /// the same `x_fov` for these sensors.
    #[test]
    fn fov_axes_and_focal_length_convert_as_by_hand() {
        let fov_x = |axis: FovAxis, fov: f32| 2.0 * axis.tangents(fov, 200, 100).0.atan().to_degrees();
        for (axis, want) in
            [(FovAxis::X, 60.0), (FovAxis::Larger, 60.0), (FovAxis::Y, 98.2132), (FovAxis::Smaller, 98.2132), (FovAxis::Diagonal, 54.6235)]
        {
            assert!((fov_x(axis, 60.0) - want).abs() < 1e-3, "{axis:?}: {} vs {want}", fov_x(axis, 60.0));
        }
        // the height's angle follows the aspect ratio: tan_y = tan_x / 2
        let (tx, ty) = FovAxis::Diagonal.tangents(60.0, 200, 100);
        assert!((tx - 2.0 * ty).abs() < 1e-6);
        // 50 mm on 35 mm film: diagonal 43.2666 mm, fov = 2 atan(43.2666 / 100) = 46.7930°;
        // across a 200 × 100 film that is x_fov = 42.3117° (Mitsuba's default sensor)
        let fov = focal_length_to_fov(50.0);
        assert!((fov - 46.7930).abs() < 1e-3, "{fov}");
        assert!((fov_x(FovAxis::Diagonal, fov) - 42.3117).abs() < 1e-3);
        // 24 mm: 2 atan(43.2666 / 48) = 84.0624°
        assert!((focal_length_to_fov(24.0) - 84.0624).abs() < 1e-3);
    }

    #[test]
    fn the_principal_point_offset_shifts_the_image_by_fractions_of_the_film() {
        // Mitsuba: with offsets (0.1, 0.2), film point (u, v) sees what (u + 0.1, v + 0.2)
        // sees without them
        let frame = CameraFrame::look_at(Vec3::new(0.0, 0.0, 3.9), Vec3::ZERO, Vec3::Y).unwrap();
        let (tan_x, tan_y) = FovAxis::X.tangents(60.0, 200, 100);
        let p = Projection { width: 200, height: 100, tan_x, tan_y, offset: Vec2::new(0.1, 0.2), near: 0.0, far: 100.0 };
        let shifted = Perspective::new(&frame, &p);
        let plain = Perspective::new(&frame, &Projection { offset: Vec2::ZERO, ..p });
        let a = shifted.generate_ray(Vec2::new(80.0, 30.0));
        let b = plain.generate_ray(Vec2::new(100.0, 50.0));
        assert!((a.d - b.d).length() < 1e-6, "{:?} {:?}", a.d, b.d);
        // Mitsuba 3.9's ray through the film's centre: [0.113961, -0.113961, -0.986928]
        let c = shifted.generate_ray(Vec2::new(100.0, 50.0));
        assert!((c.d - Vec3::new(0.113961, -0.113961, -0.986928)).length() < 1e-5, "{:?}", c.d);
    }
}
