//! Analytic spheres: `|p - c| = r`, normal pointing outwards.

use super::prim::{PrimHit, RayPre};
use crate::math::{Aabb, Vec3};

/// Mitsuba's texture coordinates of the unit direction `d` (in the sphere's own frame): the
/// azimuth `atan2(y, x)` over 2π in `[0, 1)`, and the polar angle `acos(z)` over π.
#[inline]
pub fn sphere_uv(d: Vec3) -> crate::math::Vec2 {
    crate::math::Vec2::new(crate::math::turn_fraction(d.y, d.x), d.z.clamp(-1.0, 1.0).acos() * std::f32::consts::FRAC_1_PI)
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
    pub shape: u32,
}

impl Sphere {
    #[inline]
    pub fn bounds(&self) -> Aabb {
        Aabb { min: self.center - Vec3::splat(self.radius), max: self.center + Vec3::splat(self.radius) }
    }

    pub fn area(&self) -> f32 {
        4.0 * std::f32::consts::PI * self.radius * self.radius
    }

    /// Closest root of `|o + t d - c|^2 = r^2` in `[t_min, t_max]`. The discriminant is formed
    /// from the squared distance of the centre to the ray's line (Hearn & Baker), which loses
    /// no precision for small spheres far away.
    #[inline]
    pub fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        let f = r.o - self.center;
        let a = r.d.length_squared();
        let b = -f.dot(r.d); // t of the closest approach is b / a
        let l = f + r.d * (b / a);
        let disc = self.radius * self.radius - l.length_squared();
        if disc < 0.0 {
            return None;
        }
        let s = (a * disc).sqrt();
        let q = if b >= 0.0 { b + s } else { b - s };
        let (t0, t1) = {
            let x0 = q / a;
            let x1 = if q != 0.0 { (f.length_squared() - self.radius * self.radius) / q } else { x0 };
            if x0 <= x1 {
                (x0, x1)
            } else {
                (x1, x0)
            }
        };
        let t = if t0 >= t_min && t0 <= t_max {
            t0
        } else if t1 >= t_min && t1 <= t_max {
            t1
        } else {
            return None;
        };
        Some(PrimHit { t, u: 0.0, v: 0.0, inner: 0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;

    #[test]
    fn hits_front_and_from_inside() {
        let s = Sphere { center: Vec3::new(0.0, 0.0, -5.0), radius: 1.0, shape: 0 };
        let h = s.intersect(&RayPre::new(&Ray::new(Vec3::ZERO, -Vec3::Z)), 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 4.0).abs() < 1e-5);
        let h = s.intersect(&RayPre::new(&Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::X * 2.0)), 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 0.5).abs() < 1e-6);
        assert!(s.intersect(&RayPre::new(&Ray::new(Vec3::ZERO, Vec3::Z)), 0.0, f32::INFINITY).is_none());
        assert!(s.intersect(&RayPre::new(&Ray::new(Vec3::new(0.0, 1.5, 0.0), -Vec3::Z)), 0.0, f32::INFINITY).is_none());
    }
}
