//! Open cylinders (tubes without caps), as Mitsuba's `cylinder`: the points at distance
//! `radius` from the segment `base + z axis`, `0 ≤ z ≤ length`. The front normal points away
//! from the axis (inwards with `flip_normals`, applied where the surface is shaded).
//!
//! Texture coordinates: `u` the angle about the axis from the local x axis over 2π, in
//! `[0, 1)`, and `v = z / length`. The local x and y axes are Mitsuba's: the frame it builds
//! about `p1 - p0` (Duff et al.'s basis, [`crate::math::Frame::from_normal`]), turned by
//! `to_world`.

use super::prim::{PrimHit, RayPre};
use crate::math::{Aabb, Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    pub base: Vec3,
    /// Unit direction of the axis.
    pub axis: Vec3,
    /// Unit local x and y axes (perpendicular to the axis), for texture coordinates.
    pub x: Vec3,
    pub y: Vec3,
    pub length: f32,
    pub radius: f32,
    pub shape: u32,
}

impl Cylinder {
    pub fn area(&self) -> f32 {
        2.0 * std::f32::consts::PI * self.radius * self.length
    }

    /// The bounds of the two end disks, each of extent `r sqrt(1 - a_i²)` along axis `i`.
    pub fn bounds(&self) -> Aabb {
        let e = (Vec3::ONE - self.axis * self.axis).max(Vec3::ZERO).map(f32::sqrt) * self.radius;
        let (a, b) = (self.base, self.base + self.axis * self.length);
        Aabb { min: a.min(b) - e, max: a.max(b) + e }
    }

    /// The point at angle `phi` and height `z`, and its outward normal.
    #[inline]
    pub fn point(&self, phi: f32, z: f32) -> (Vec3, Vec3) {
        let (s, c) = phi.sin_cos();
        let n = self.x * c + self.y * s;
        (self.base + self.axis * z + n * self.radius, n)
    }

    /// The outward unit normal at a point `p` of the surface.
    #[inline]
    pub fn normal(&self, p: Vec3) -> Vec3 {
        let q = p - self.base;
        (q - self.axis * q.dot(self.axis)).normalize_or(self.x)
    }

    /// Mitsuba's texture coordinates of the point `p` of the surface.
    #[inline]
    pub fn uv(&self, p: Vec3) -> Vec2 {
        let q = p - self.base;
        Vec2::new(crate::math::turn_fraction(q.dot(self.y), q.dot(self.x)), q.dot(self.axis) / self.length)
    }

    /// The nearest hit in `[t_min, t_max]` of `|q(t) - (q(t)·a) a| = r`, where `q(t)` is
    /// `o - base + t d`, whose height lies on the segment; either root may be the one (from
    /// inside the tube, the far one).
    #[inline]
    pub fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        let q = r.o - self.base;
        let (qa, da) = (q.dot(self.axis), r.d.dot(self.axis));
        // the components perpendicular to the axis
        let qp = q - self.axis * qa;
        let dp = r.d - self.axis * da;
        let a = dp.length_squared();
        if a == 0.0 {
            return None;
        }
        let b = -qp.dot(dp);
        // the discriminant from the distance of the axis to the ray's line (as for spheres)
        let l = qp + dp * (b / a);
        let disc = self.radius * self.radius - l.length_squared();
        if disc < 0.0 {
            return None;
        }
        let s = (a * disc).sqrt();
        let k = if b >= 0.0 { b + s } else { b - s };
        let x0 = k / a;
        let x1 = if k != 0.0 { (qp.length_squared() - self.radius * self.radius) / k } else { x0 };
        let (t0, t1) = if x0 <= x1 { (x0, x1) } else { (x1, x0) };
        for t in [t0, t1] {
            let z = qa + t * da;
            if t >= t_min && t <= t_max && (0.0..=self.length).contains(&z) {
                return Some(PrimHit { t, u: 0.0, v: z, inner: 0 });
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;

    fn tube() -> Cylinder {
        // Mitsuba's cylinder with p0 = (0, 0, -1), p1 = (0, 0, 2), radius 0.5
        Cylinder { base: Vec3::new(0.0, 0.0, -1.0), axis: Vec3::Z, x: Vec3::X, y: Vec3::Y, length: 3.0, radius: 0.5, shape: 0 }
    }

    fn hit(c: &Cylinder, o: [f32; 3], d: [f32; 3]) -> Option<PrimHit> {
        c.intersect(&RayPre::new(&Ray::new(Vec3::from_array(o), Vec3::from_array(d))), 0.0, f32::INFINITY)
    }

    // Expected values: Mitsuba 3.9.1's `cylinder` hit by the same rays.
    #[test]
    fn hits_from_outside_and_inside_with_mitsubas_coordinates() {
        let c = tube();
        let h = hit(&c, [5.0, 0.0, 0.5], [-1.0, 0.0, 0.0]).unwrap();
        assert!((h.t - 4.5).abs() < 1e-5);
        let p = Vec3::new(0.5, 0.0, 0.5);
        assert!((c.uv(p) - Vec2::new(0.0, 0.5)).abs().max_element() < 1e-6);
        assert!((c.normal(p) - Vec3::X).length() < 1e-6);
        // from the axis outwards: the far root, the normal still outward
        let h = hit(&c, [0.0, 0.0, 0.5], [1.0, 0.0, 0.0]).unwrap();
        assert!((h.t - 0.5).abs() < 1e-6);
        let h = hit(&c, [0.0, 5.0, -0.25], [0.0, -1.0, 0.0]).unwrap();
        assert!((h.t - 4.5).abs() < 1e-5);
        assert!((c.uv(Vec3::new(0.0, 0.5, -0.25)) - Vec2::new(0.25, 0.25)).abs().max_element() < 1e-6);
        // above the top: no cap
        assert!(hit(&c, [5.0, 0.0, 3.0], [-1.0, 0.0, 0.0]).is_none());
        // along the axis: inside, never meets the wall
        assert!(hit(&c, [0.0, 0.0, -5.0], [0.0, 0.0, 1.0]).is_none());
    }

    #[test]
    fn the_bounds_hold_sampled_points_and_the_area_is_the_tubes() {
        let a = Vec3::new(1.0, 2.0, -0.5).normalize();
        let f = crate::math::Frame::from_normal(a);
        let c = Cylinder { base: Vec3::new(0.3, -0.2, 1.0), axis: a, x: f.s, y: f.t, length: 2.0, radius: 0.7, shape: 0 };
        let b = c.bounds();
        for i in 0..64 {
            let (p, n) = c.point(i as f32 * 0.1, (i % 9) as f32 * 0.25);
            assert!(b.min.cmple(p + 1e-5).all() && b.max.cmpge(p - 1e-5).all(), "{p} outside {b:?}");
            assert!((c.normal(p) - n).length() < 1e-4);
        }
        assert!((c.area() - 2.0 * std::f32::consts::PI * 0.7 * 2.0).abs() < 1e-5);
    }
}
