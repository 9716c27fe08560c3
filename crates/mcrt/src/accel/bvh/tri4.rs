//! Leaves of four triangles tested against a ray at once: the watertight test of
//! [`Triangle::intersect`] with the four triangles in the four SIMD lanes.
//!
//! The arithmetic is that of the one-triangle test, operation for operation, so each lane
//! finds the hit its triangle alone finds, with the same `t`, `u` and `v` bits. Unused lanes hold NaN vertices: every comparison with NaN is false, so they never
//! hit, without a mask.

use crate::geometry::{PrimHit, RayPre, Triangle};
use crate::math::Vec3;
use glam::Vec4;

/// Four triangles by vertex and axis (`p[vertex][axis]`, one triangle per lane), with the
/// shape and the index within it of each (`u32::MAX` as the shape of an unused lane): all
/// the BVH keeps of a triangle. 176 bytes.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub struct Tri4 {
    p: [[Vec4; 3]; 3],
    shape: [u32; 4],
    index: [u32; 4],
}

impl Tri4 {
    /// One to four triangles.
    pub fn new(tris: &[Triangle]) -> Self {
        assert!(!tris.is_empty() && tris.len() <= 4, "a packet holds one to four triangles");
        let mut p = [[Vec4::NAN; 3]; 3];
        let (mut shape, mut index) = ([u32::MAX; 4], [0; 4]);
        for (lane, t) in tris.iter().enumerate() {
            for (v, q) in [t.p0(), t.p1(), t.p2()].into_iter().enumerate() {
                for axis in 0..3 {
                    p[v][axis][lane] = q[axis];
                }
            }
            shape[lane] = t.shape;
            index[lane] = t.index;
        }
        Tri4 { p, shape, index }
    }

    /// The lanes that hold a triangle.
    pub fn len(&self) -> usize {
        self.shape.iter().filter(|&&s| s != u32::MAX).count()
    }

    /// The triangle of `lane`, as it was given.
    #[inline]
    pub fn triangle(&self, lane: usize) -> Triangle {
        let v = |i: usize| Vec3::new(self.p[i][0][lane], self.p[i][1][lane], self.p[i][2][lane]);
        Triangle::new(v(0), v(1), v(2), self.shape[lane], self.index[lane])
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The closest hit with `t` in `[t_min, t_max]` among the four triangles: the lane and
    /// the hit. Of equal distances (two triangles meeting at an edge) the last lane wins.
    #[inline(always)]
    pub fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<(usize, PrimHit)> {
        let s = r.shear();
        // SAFETY (all three): the shear's axes are 0, 1 or 2
        let axis = |v: usize, k: usize| unsafe { *self.p.get_unchecked(v).get_unchecked(k) };
        let (kx, ky, kz) = (s.kx, s.ky, s.kz);
        // the vertices relative to the origin, sheared so that the ray runs along +z
        let az = axis(0, kz) - s.o_k[2];
        let bz = axis(1, kz) - s.o_k[2];
        let cz = axis(2, kz) - s.o_k[2];
        let ax = (axis(0, kx) - s.o_k[0]) - s.sx * az;
        let ay = (axis(0, ky) - s.o_k[1]) - s.sy * az;
        let bx = (axis(1, kx) - s.o_k[0]) - s.sx * bz;
        let by = (axis(1, ky) - s.o_k[1]) - s.sy * bz;
        let cx = (axis(2, kx) - s.o_k[0]) - s.sx * cz;
        let cy = (axis(2, ky) - s.o_k[1]) - s.sy * cz;
        // edge functions, as in the one-triangle test
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        let zero = u.cmpeq(Vec4::ZERO) | v.cmpeq(Vec4::ZERO) | w.cmpeq(Vec4::ZERO);
        if zero.any() {
            // a ray through an edge or a vertex: those lanes in f64
            let mut bits = zero.bitmask();
            while bits != 0 {
                let l = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let f = |px: f32, py: f32, qx: f32, qy: f32| (px as f64 * qy as f64 - py as f64 * qx as f64) as f32;
                u[l] = f(cx[l], cy[l], bx[l], by[l]);
                v[l] = f(ax[l], ay[l], cx[l], cy[l]);
                w[l] = f(bx[l], by[l], ax[l], ay[l]);
            }
        }
        let neg = u.cmplt(Vec4::ZERO) | v.cmplt(Vec4::ZERO) | w.cmplt(Vec4::ZERO);
        let pos = u.cmpgt(Vec4::ZERO) | v.cmpgt(Vec4::ZERO) | w.cmpgt(Vec4::ZERO);
        let det = u + v + w;
        let inside = !(neg & pos) & det.cmpne(Vec4::ZERO);
        if !inside.any() {
            return None;
        }
        let t_scaled = (u * az + v * bz + w * cz) * Vec4::splat(s.sz);
        // t = t_scaled / det in [t_min, t_max], compared without dividing: both flipped to
        // the sign of a positive det
        let sign = det.cmplt(Vec4::ZERO);
        let ts = Vec4::select(sign, -t_scaled, t_scaled);
        let dt = det.abs();
        let in_range = ts.cmpge(Vec4::splat(t_min) * dt) & ts.cmple(Vec4::splat(t_max) * dt);
        let mask = inside & in_range;
        if !mask.any() {
            return None;
        }
        let inv = Vec4::ONE / det;
        let t = t_scaled * inv;
        let ok = mask & t.cmpge(Vec4::splat(t_min)) & t.cmple(Vec4::splat(t_max));
        let mut bits = ok.bitmask();
        if bits == 0 {
            return None;
        }
        // the nearest lane; of equal ones the last
        let mut best = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        while bits != 0 {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            if t[l] <= t[best] {
                best = l;
            }
        }
        Some((best, PrimHit { t: t[best], u: v[best] * inv[best], v: w[best] * inv[best], inner: 0 }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;

    fn lcg(s: &mut u64) -> f32 {
        *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*s >> 40) as f32 / (1u64 << 24) as f32
    }

    /// A packet finds what testing its triangles one by one finds, bit for bit: the nearest
    /// of their hits (the last of equal ones), with that triangle's own `t`, `u` and `v`, on
    /// random rays and triangles, partly filled packets and rays through shared edges
    /// included.
    #[test]
    fn a_packet_hits_what_its_triangles_hit_one_by_one() {
        let mut s = 7u64;
        let v3 = |s: &mut u64| Vec3::new(lcg(s) * 2.0 - 1.0, lcg(s) * 2.0 - 1.0, lcg(s) * 2.0 - 1.0);
        let mut hits = 0;
        for case in 0..4000 {
            let n = 1 + case % 4;
            let mut tris: Vec<Triangle> = (0..n).map(|i| Triangle::new(v3(&mut s), v3(&mut s), v3(&mut s), 0, i as u32)).collect();
            if case % 3 == 0 && n >= 2 {
                // two triangles sharing an edge, and a ray aimed at a point of it
                let (a, b) = (tris[0].p0(), tris[0].p1());
                tris[1] = Triangle::new(b, a, v3(&mut s), 0, 1);
            }
            let target = if case % 3 == 0 { tris[0].point(0.5, 0.0) } else { tris[0].point(lcg(&mut s), lcg(&mut s) * 0.5) };
            let o = v3(&mut s) * 3.0;
            let ray = Ray::new(o, (target - o).normalize());
            let pre = RayPre::new(&ray);
            let (t_min, t_max) = (0.0, if case % 5 == 0 { 2.0 } else { f32::INFINITY });
            let packet = Tri4::new(&tris);
            assert_eq!(packet.len(), n);
            for (lane, t) in tris.iter().enumerate() {
                assert_eq!(packet.triangle(lane), *t, "a packet gives its triangles back as they were");
            }
            // one by one, each over the whole range: the nearest, the last of equal ones
            let mut best: Option<(usize, PrimHit)> = None;
            for (i, t) in tris.iter().enumerate() {
                if let Some(h) = t.intersect(&pre, t_min, t_max) {
                    if best.is_none_or(|(_, b)| h.t <= b.t) {
                        best = Some((i, h));
                    }
                }
            }
            let got = packet.intersect(&pre, t_min, t_max);
            assert_eq!(got, best, "case {case}");
            hits += best.is_some() as usize;
        }
        assert!(hits > 1500, "the rays are aimed at the triangles: {hits} hits");
    }

    /// Rays along an axis through a shared vertex or edge, where the edge functions are exactly
    /// zero in `f32` and the lanes are recomputed in `f64`: the packet still agrees with the
    /// one-by-one test, and the fan of triangles around the vertex is hit (watertight).
    #[test]
    fn a_packet_recomputes_exact_zero_edges_as_one_triangle_does() {
        let v = |x: f32, y: f32| Vec3::new(x, y, 0.0);
        // four triangles around the origin, and one whose edge runs along the x axis
        let fan = [
            Triangle::new(v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0), 0, 0),
            Triangle::new(v(0.0, 0.0), v(0.0, 1.0), v(-1.0, 0.0), 0, 1),
            Triangle::new(v(0.0, 0.0), v(-1.0, 0.0), v(0.0, -1.0), 0, 2),
            Triangle::new(v(0.0, 0.0), v(0.0, -1.0), v(1.0, 0.0), 0, 3),
        ];
        let packet = Tri4::new(&fan);
        for (x, y) in [(0.0, 0.0), (0.5, 0.0), (0.0, -0.25), (-0.5, 0.0)] {
            for dz in [1.0, -1.0] {
                let ray = Ray::new(Vec3::new(x, y, -3.0 * dz), Vec3::new(0.0, 0.0, dz));
                let pre = RayPre::new(&ray);
                let mut best: Option<(usize, PrimHit)> = None;
                for (i, t) in fan.iter().enumerate() {
                    if let Some(h) = t.intersect(&pre, 0.0, f32::INFINITY) {
                        if best.is_none_or(|(_, b)| h.t <= b.t) {
                            best = Some((i, h));
                        }
                    }
                }
                assert!(best.is_some(), "a ray through ({x}, {y}) leaks through the fan");
                assert_eq!(packet.intersect(&pre, 0.0, f32::INFINITY), best, "ray through ({x}, {y}) along z {dz}");
            }
        }
    }
}
