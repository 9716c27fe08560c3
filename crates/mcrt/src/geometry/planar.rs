//! Planar shapes: the rectangle (local `[-1,1]^2` at z = 0) and the disk (local unit disk at
//! z = 0), mapped by an affine `to_world` to a parallelogram or ellipse `c + u a + v b`.
//! The front normal is `normalize(a x b)`, which for the rectangle equals Mitsuba's
//! `normalize(cross(c1 - c0, c3 - c0))`.

use super::prim::{PrimHit, RayPre};
use crate::math::{Aabb, Frame, Transform, Vec2, Vec3};

/// Mitsuba's texture coordinates of a rectangle: `((s + 1) / 2, (t + 1) / 2)`.
pub const RECTANGLE_UV: [[f32; 3]; 2] = [[0.5, 0.0, 0.5], [0.0, 0.5, 0.5]];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanarKind {
    Rectangle,
    Disk,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planar {
    pub kind: PlanarKind,
    pub center: Vec3,
    pub a: Vec3,
    pub b: Vec3,
    /// Unit front normal (see [`Planar::flip`]).
    pub n: Vec3,
    /// The shading frame about `n`, built once for every hit.
    pub frame: Frame,
    /// Dual basis: `u = (p - c) . a_dual`, `v = (p - c) . b_dual`.
    a_dual: Vec3,
    b_dual: Vec3,
    /// Texture coordinates of a rectangle's local point `(s, t)`: `uv = M (s, t, 1)`, rows of
    /// `M`. Mitsuba's `((s + 1) / 2, (t + 1) / 2)` unless set (a cube's faces). A disk's are
    /// polar and fixed ([`Planar::tex_uv`]).
    pub uv: [[f32; 3]; 2],
    pub shape: u32,
}

impl Planar {
    /// `None` if the transform squashes the shape to zero area.
    pub fn new(kind: PlanarKind, to_world: &Transform, shape: u32) -> Option<Self> {
        Planar::from_axes(kind, to_world.point(Vec3::ZERO), to_world.vector(Vec3::X), to_world.vector(Vec3::Y), shape)
    }

    /// The shape `center + u a + v b` over the local domain; `None` if `a` and `b` span no area.
    pub fn from_axes(kind: PlanarKind, center: Vec3, a: Vec3, b: Vec3, shape: u32) -> Option<Self> {
        let nn = a.cross(b);
        let n = nn.try_normalize()?;
        let a_dual = b.cross(n) / a.dot(b.cross(n));
        let b_dual = n.cross(a) / b.dot(n.cross(a));
        if !(a_dual.is_finite() && b_dual.is_finite()) {
            return None;
        }
        Some(Planar { kind, center, a, b, n, frame: Frame::from_normal(n), a_dual, b_dual, uv: RECTANGLE_UV, shape })
    }

    /// Turns the shape's front side to the back.
    pub fn flip(&mut self) {
        self.n = -self.n;
        self.frame = Frame::from_normal(self.n);
    }

    pub fn area(&self) -> f32 {
        let par = self.a.cross(self.b).length();
        match self.kind {
            PlanarKind::Rectangle => 4.0 * par,
            PlanarKind::Disk => std::f32::consts::PI * par,
        }
    }

    /// The texture coordinates of the point with local coordinates `st` (Mitsuba's): the
    /// rectangle's map [`Planar::uv`]; for the disk, the radius and the angle from the local
    /// x axis over 2π, in `[0, 1)`.
    #[inline]
    pub fn tex_uv(&self, st: Vec2) -> Vec2 {
        match self.kind {
            PlanarKind::Rectangle => {
                let [a, b] = self.uv;
                Vec2::new(a[0] * st.x + a[1] * st.y + a[2], b[0] * st.x + b[1] * st.y + b[2])
            }
            PlanarKind::Disk => Vec2::new(st.length(), crate::math::turn_fraction(st.y, st.x)),
        }
    }

    /// The shading frame oriented as Mitsuba orients it, its first tangent along the
    /// direction in which the texture coordinate `u` grows at the local point `st` (for a
    /// rectangle or a cube's face, the same everywhere; for a disk, radial). Only
    /// anisotropic materials see the difference from [`Planar::frame`].
    pub fn tangent_frame(&self, st: Vec2) -> Frame {
        Frame::from_normal_tangent(self.n, self.dp_duv(st).0)
    }

    /// The derivatives `dp/du` and `dp/dv` of the point along the texture coordinates, at
    /// the local point `st`.
    pub fn dp_duv(&self, st: Vec2) -> (Vec3, Vec3) {
        match self.kind {
            PlanarKind::Rectangle => {
                // uv = M (s, t) + c, p = center + a s + b t: (dp/du, dp/dv) = (a, b) M⁻¹
                let [[m00, m01, _], [m10, m11, _]] = self.uv;
                let det = m00 * m11 - m01 * m10;
                ((self.a * m11 - self.b * m10) / det, (self.b * m00 - self.a * m01) / det)
            }
            PlanarKind::Disk => {
                // u the radius, v the angle over 2π
                let r = st.length();
                let radial = if r > 0.0 { (self.a * st.x + self.b * st.y) / r } else { self.a };
                (radial, (self.b * st.x - self.a * st.y) * std::f32::consts::TAU)
            }
        }
    }

    /// The local coordinates `(s, t)` of a point of the shape's plane.
    #[inline]
    pub fn local(&self, p: Vec3) -> Vec2 {
        let d = p - self.center;
        Vec2::new(d.dot(self.a_dual), d.dot(self.b_dual))
    }

    /// The point with local coordinates `(u, v)`.
    #[inline]
    pub fn point(&self, uv: Vec2) -> Vec3 {
        self.center + self.a * uv.x + self.b * uv.y
    }

    pub fn bounds(&self) -> Aabb {
        let mut bb = Aabb::EMPTY;
        match self.kind {
            PlanarKind::Rectangle => {
                for (u, v) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    bb.grow(self.point(Vec2::new(u, v)));
                }
            }
            PlanarKind::Disk => {
                // extent of an ellipse along axis i: sqrt(a_i^2 + b_i^2)
                let e = (self.a * self.a + self.b * self.b).map(f32::sqrt);
                bb = Aabb { min: self.center - e, max: self.center + e };
            }
        }
        bb
    }

    #[inline]
    pub fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        // The hit point's coordinates are linear in t: with o' = o - c, (o' + t d) . a_dual =
        // o' . a_dual + t (d . a_dual). All six dot products are independent of t and of each
        // other, so only one multiply-add waits for the division.
        let oc = r.o - self.center;
        let dn = r.d.dot(self.n);
        let (ou, du) = (oc.dot(self.a_dual), r.d.dot(self.a_dual));
        let (ov, dv) = (oc.dot(self.b_dual), r.d.dot(self.b_dual));
        if dn == 0.0 {
            return None;
        }
        let t = -oc.dot(self.n) / dn;
        if !(t >= t_min && t <= t_max) {
            return None;
        }
        let u = ou + t * du;
        let v = ov + t * dv;
        let inside = match self.kind {
            PlanarKind::Rectangle => u.abs() <= 1.0 && v.abs() <= 1.0,
            PlanarKind::Disk => u * u + v * v <= 1.0,
        };
        inside.then_some(PrimHit { t, u, v, inner: 0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;

    /// The first tangent of the Mitsuba frame runs along increasing `u`: a rectangle's local
    /// x axis (its default map), a cube face's own direction of `u`, a disk's radius.
    #[test]
    fn tangent_frames_follow_u() {
        let a = Vec3::new(0.0, 0.0, -2.0);
        let b = Vec3::new(0.0, 1.0, 0.0);
        let mut q = Planar::from_axes(PlanarKind::Rectangle, Vec3::ZERO, a, b, 0).unwrap();
        let f = q.tangent_frame(Vec2::ZERO);
        assert!((f.s - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6 && (f.n - q.n).length() < 1e-6);
        // u grows along -t (a face whose map is turned): dp/du along -b
        q.uv = [[0.0, -0.5, 0.5], [0.5, 0.0, 0.5]];
        assert!((q.tangent_frame(Vec2::ZERO).s - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-6);
        let d = Planar::from_axes(PlanarKind::Disk, Vec3::ZERO, Vec3::X, Vec3::Y, 0).unwrap();
        let st = Vec2::new(-0.3, 0.4);
        assert!((d.tangent_frame(st).s - Vec3::new(-0.6, 0.8, 0.0)).length() < 1e-6);
    }

    #[test]
    fn rectangle_matches_mitsuba_corners() {
        let m = Transform::translate(Vec3::new(0.0, 0.99, 0.01))
            .then_after(&Transform::rotate(Vec3::X, 90.0).unwrap())
            .then_after(&Transform::scale(Vec3::new(0.23, 0.19, 0.19)).unwrap());
        let p = Planar::new(PlanarKind::Rectangle, &m, 0).unwrap();
        assert!((p.n - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-6);
        assert!((p.area() - 0.1748).abs() < 1e-5);
        let h = p.intersect(&RayPre::new(&Ray::new(Vec3::new(0.2, 0.0, 0.15), Vec3::Y)), 0.0, f32::INFINITY).unwrap();
        assert!((h.t - 0.99).abs() < 1e-6);
        assert!(p.intersect(&RayPre::new(&Ray::new(Vec3::new(0.25, 0.0, 0.0), Vec3::Y)), 0.0, f32::INFINITY).is_none());
    }

    // Expected values: Mitsuba 3.9.1's `rectangle` and `disk`, hit by rays along -z.
    #[test]
    fn texture_coordinates_are_mitsubas() {
        let r = Planar::new(PlanarKind::Rectangle, &Transform::IDENTITY, 0).unwrap();
        assert_eq!(r.tex_uv(Vec2::new(0.5, 0.25)), Vec2::new(0.75, 0.625));
        assert!((r.tex_uv(Vec2::new(-0.9, -0.9)) - Vec2::new(0.05, 0.05)).abs().max_element() < 1e-6);
        let d = Planar::new(PlanarKind::Disk, &Transform::IDENTITY, 0).unwrap();
        for (st, uv) in [((0.5, 0.0), (0.5, 0.0)), ((0.0, 0.5), (0.5, 0.25)), ((-0.25, -0.25), (0.35355, 0.625))] {
            let got = d.tex_uv(Vec2::new(st.0, st.1));
            assert!((got - Vec2::new(uv.0, uv.1)).abs().max_element() < 1e-5, "{st:?}: {got}");
        }
    }

    #[test]
    fn disk_hits_inside_only() {
        let p = Planar::new(PlanarKind::Disk, &Transform::scale(Vec3::splat(2.0)).unwrap(), 0).unwrap();
        assert!((p.area() - 4.0 * std::f32::consts::PI).abs() < 1e-4);
        assert!(p.intersect(&RayPre::new(&Ray::new(Vec3::new(1.9, 0.0, 1.0), -Vec3::Z)), 0.0, f32::INFINITY).is_some());
        assert!(p.intersect(&RayPre::new(&Ray::new(Vec3::new(1.5, 1.5, 1.0), -Vec3::Z)), 0.0, f32::INFINITY).is_none());
    }
}
