//! Triangles and the watertight ray–triangle test of Woop, Benthin & Wald (JCGT 2013).
//!
//! The ray is transformed so that it starts at the origin and runs along +z (a permutation
//! and a shear, computed once per ray in [`RayPre`]); the edge functions `U, V, W` of the
//! transformed vertices are then exact in sign whenever they are not zero, and recomputed in
//! `f64` when they are, so a ray through an edge or vertex shared by two triangles hits at
//! least one of them. Barycentrics: the hit point is `b0 p0 + b1 p1 + b2 p2`.

use super::prim::{PrimHit, RayPre};
use crate::math::{Aabb, Vec3};
use glam::{Vec4, Vec4Swizzles};

/// A triangle of a mesh, with its vertices in world space, stored by coordinate
/// (`x0 x1 x2 y0 y1 y2 z0 z1 z2`) so that the intersection test handles the three vertices
/// of one axis together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    v: [f32; 9],
    /// Scene shape (mesh) index.
    pub shape: u32,
    /// Index of the triangle within its mesh.
    pub index: u32,
}

impl Triangle {
    pub fn new(p0: Vec3, p1: Vec3, p2: Vec3, shape: u32, index: u32) -> Self {
        Triangle { v: [p0.x, p1.x, p2.x, p0.y, p1.y, p2.y, p0.z, p1.z, p2.z], shape, index }
    }

    #[inline]
    fn vertex(&self, i: usize) -> Vec3 {
        Vec3::new(self.v[i], self.v[3 + i], self.v[6 + i])
    }

    #[inline]
    pub fn p0(&self) -> Vec3 {
        self.vertex(0)
    }

    #[inline]
    pub fn p1(&self) -> Vec3 {
        self.vertex(1)
    }

    #[inline]
    pub fn p2(&self) -> Vec3 {
        self.vertex(2)
    }

    /// The same triangle seen from the other side (`p1` and `p2` swapped).
    pub fn flipped(&self) -> Self {
        Triangle::new(self.p0(), self.p2(), self.p1(), self.shape, self.index)
    }

    /// The point with barycentrics `(b1, b2)`: `(1 - b1 - b2) p0 + b1 p1 + b2 p2`.
    #[inline]
    pub fn point(&self, b1: f32, b2: f32) -> Vec3 {
        self.p0() * (1.0 - b1 - b2) + self.p1() * b1 + self.p2() * b2
    }

    #[inline]
    pub fn bounds(&self) -> Aabb {
        let mut b = Aabb::from_point(self.p0());
        b.grow(self.p1());
        b.grow(self.p2());
        b
    }

    /// Unnormalised geometric normal `(p1 - p0) x (p2 - p0)` (counter-clockwise = front).
    #[inline]
    pub fn normal_unnormalized(&self) -> Vec3 {
        let p0 = self.p0();
        (self.p1() - p0).cross(self.p2() - p0)
    }

    pub fn area(&self) -> f32 {
        0.5 * self.normal_unnormalized().length()
    }

    /// Coordinate `k` (0..3) of the three vertices, in lanes 0..3 (lane 3 is zero).
    #[inline(always)]
    fn row(&self, k: usize) -> Vec4 {
        let k = 3 * k.min(2);
        Vec4::new(self.v[k], self.v[k + 1], self.v[k + 2], 0.0)
    }

    #[inline(always)]
    pub fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        let r = r.shear();
        // the vertices relative to the origin, by the ray's permuted axes: lanes are the
        // vertices (a, b, c) = (p0, p1, p2) - o
        let z = self.row(r.kz) - r.o_k[2];
        // shear so that the ray runs along +z
        let x = (self.row(r.kx) - r.o_k[0]) - r.sx * z;
        let y = (self.row(r.ky) - r.o_k[1]) - r.sy * z;
        // edge functions (u, v, w) = (cx by - cy bx, ax cy - ay cx, bx ay - by ax)
        let (x_c, x_b) = (x.zxyw(), x.yzxw());
        let (y_c, y_b) = (y.zxyw(), y.yzxw());
        let mut e = x_c * y_b - y_c * x_b;
        if e.cmpeq(Vec4::ZERO).bitmask() & 7 != 0 {
            e = edges_f64(x, y);
        }
        let (neg, pos) = (e.cmplt(Vec4::ZERO).bitmask() & 7, e.cmpgt(Vec4::ZERO).bitmask() & 7);
        if neg != 0 && pos != 0 {
            return None;
        }
        let [u, v, w, _] = e.to_array();
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let [az, bz, cz, _] = z.to_array();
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
        Some(PrimHit { t, u: v * inv, v: w * inv, inner: 0 })
    }
}

/// The edge functions recomputed in `f64`, for when one of them is zero in `f32` (a ray
/// through an edge or a vertex): exact enough to decide its sign. Rare, so out of line.
#[cold]
#[inline(never)]
fn edges_f64(x: Vec4, y: Vec4) -> Vec4 {
    let (x, y) = (x.to_array(), y.to_array());
    let f = |i: usize, j: usize| (x[i] as f64 * y[j] as f64 - y[i] as f64 * x[j] as f64) as f32;
    Vec4::new(f(2, 1), f(0, 2), f(1, 0), 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;

    fn tri(p0: Vec3, p1: Vec3, p2: Vec3) -> Triangle {
        Triangle::new(p0, p1, p2, 0, 0)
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
