//! Triangles and the watertight ray–triangle test of Woop, Benthin & Wald (JCGT 2013).
//!
//! The ray is transformed so that it starts at the origin and runs along +z (a permutation
//! and a shear, computed once per ray in [`RayPre`]); the edge functions `U, V, W` of the
//! transformed vertices are then exact in sign whenever they are not zero, and recomputed in
//! `f64` when they are, so a ray through an edge or vertex shared by two triangles hits at
//! least one of them. Barycentrics: the hit point is `b0 p0 + b1 p1 + b2 p2`.

use super::prim::{PrimHit, RayPre};
use crate::math::{Aabb, Vec3};

/// A triangle of a mesh, with its vertices in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    pub p0: Vec3,
    pub p1: Vec3,
    pub p2: Vec3,
    /// Scene shape (mesh) index.
    pub shape: u32,
    /// Index of the triangle within its mesh.
    pub index: u32,
}

impl Triangle {
    #[inline]
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::from_point(self.p0);
        b.grow(self.p1);
        b.grow(self.p2);
        b
    }

    /// Unnormalised geometric normal `(p1 - p0) x (p2 - p0)` (counter-clockwise = front).
    #[inline]
    pub fn normal_unnormalized(&self) -> Vec3 {
        (self.p1 - self.p0).cross(self.p2 - self.p0)
    }

    pub fn area(&self) -> f32 {
        0.5 * self.normal_unnormalized().length()
    }

    #[inline(always)]
    pub fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        let a = self.p0 - r.o;
        let b = self.p1 - r.o;
        let c = self.p2 - r.o;
        // permute by the ray's axes (indices masked into a 4-array: no bounds checks)
        let (kx, ky, kz) = (r.kx & 3, r.ky & 3, r.kz & 3);
        let (a, b, c) = (a.extend(0.0).to_array(), b.extend(0.0).to_array(), c.extend(0.0).to_array());
        let (az, bz, cz) = (a[kz], b[kz], c[kz]);
        let ax = a[kx] - r.sx * az;
        let ay = a[ky] - r.sy * az;
        let bx = b[kx] - r.sx * bz;
        let by = b[ky] - r.sy * bz;
        let cx = c[kx] - r.sx * cz;
        let cy = c[ky] - r.sy * cz;
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            u = (cx as f64 * by as f64 - cy as f64 * bx as f64) as f32;
            v = (ax as f64 * cy as f64 - ay as f64 * cx as f64) as f32;
            w = (bx as f64 * ay as f64 - by as f64 * ax as f64) as f32;
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let t_scaled = (u * az + v * bz + w * cz) * r.sz;
        // compare t = t_scaled / det against [t_min, t_max] without dividing
        let (ts, dt) = if det < 0.0 { (-t_scaled, -det) } else { (t_scaled, det) };
        if ts < t_min * dt || ts > t_max * dt {
            return None;
        }
        let inv = 1.0 / det;
        let t = t_scaled * inv;
        if !(t >= t_min && t <= t_max) {
            return None;
        }
        Some(PrimHit { t, u: v * inv, v: w * inv })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;

    fn tri(p0: Vec3, p1: Vec3, p2: Vec3) -> Triangle {
        Triangle { p0, p1, p2, shape: 0, index: 0 }
    }

    #[test]
    fn hits_interior_with_barycentrics() {
        let t = tri(Vec3::ZERO, Vec3::X, Vec3::Y);
        let r = Ray::new(Vec3::new(0.25, 0.5, 1.0), -Vec3::Z);
        let h = t.intersect(&RayPre::new(&r), 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 1.0).abs() < 1e-6);
        assert!((h.u - 0.25).abs() < 1e-6 && (h.v - 0.5).abs() < 1e-6);
        // beyond t_max, behind the origin, outside the triangle
        assert!(t.intersect(&RayPre::new(&r), 0.0, 0.5).is_none());
        assert!(t.intersect(&RayPre::new(&Ray::new(Vec3::new(0.25, 0.5, -1.0), -Vec3::Z)), 0.0, f32::INFINITY).is_none());
        assert!(t.intersect(&RayPre::new(&Ray::new(Vec3::new(0.75, 0.75, 1.0), -Vec3::Z)), 0.0, f32::INFINITY).is_none());
    }

    #[test]
    fn shared_edge_is_watertight() {
        // Two triangles sharing the diagonal of a square; rays through points on the diagonal
        // must hit at least one of them.
        let a = tri(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
        let b = tri(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0));
        let mut rng = crate::sampling::Pcg32::new(9, 9);
        for _ in 0..20_000 {
            let s = 2.0 * rng.next_f32() - 1.0;
            let target = Vec3::new(s, s, 0.0);
            let o = Vec3::new(rng.next_f32() * 4.0 - 2.0, rng.next_f32() * 4.0 - 2.0, 1.0 + rng.next_f32());
            let r = RayPre::new(&Ray::new(o, target - o));
            assert!(a.intersect(&r, 0.0, f32::INFINITY).is_some() || b.intersect(&r, 0.0, f32::INFINITY).is_some(), "leak at {target}");
        }
    }
}
