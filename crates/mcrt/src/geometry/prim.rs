//! The primitive contract the acceleration structures build on, and the [`Prim`] enum that
//! dispatches statically over triangles, spheres and planar shapes.

use super::{Cylinder, Planar, Sphere, Triangle};
use crate::math::{Aabb, Ray, Vec3};
use glam::Vec4;
use std::cell::OnceCell;

/// A ray with the quantities the box and primitive tests need, computed once per ray; the
/// triangle test's shear only when the ray first meets a triangle (a ray that meets only
/// planar shapes and spheres never pays for it).
#[derive(Clone, Debug)]
pub struct RayPre {
    pub o: Vec3,
    pub d: Vec3,
    /// Reciprocal direction, for the box tests.
    pub inv_d: Vec3,
    shear: OnceCell<Shear>,
}

/// The ray in the coordinates of the watertight triangle test (Woop et al. 2013).
#[derive(Clone, Copy, Debug)]
pub struct Shear {
    /// Axis permutation: `kz` is the dominant axis of `d`, `(kx, ky)` the other two (swapped
    /// when `d[kz] < 0`, to keep the winding).
    pub kx: usize,
    pub ky: usize,
    pub kz: usize,
    /// `o[kx], o[ky], o[kz]`, each in all four lanes.
    pub o_k: [Vec4; 3],
    /// Shear constants `sx = d[kx] / d[kz]`, `sy = d[ky] / d[kz]` (in all lanes) and
    /// `sz = 1 / d[kz]`.
    pub sx: Vec4,
    pub sy: Vec4,
    pub sz: f32,
}

impl Shear {
    fn new(o: Vec3, d: Vec3) -> Self {
        let a = d.abs();
        // the dominant axis kz and the other two in cyclic order, with d and o permuted alike
        let (mut kx, mut ky, kz, mut p_d, mut p_o) = if a.x > a.y && a.x > a.z {
            (1, 2, 0, [d.y, d.z, d.x], [o.y, o.z, o.x])
        } else if a.y > a.z {
            (2, 0, 1, [d.z, d.x, d.y], [o.z, o.x, o.y])
        } else {
            (0, 1, 2, [d.x, d.y, d.z], [o.x, o.y, o.z])
        };
        // keep the winding: swap x and y when the ray runs along -z
        if p_d[2] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
            p_d.swap(0, 1);
            p_o.swap(0, 1);
        }
        let sz = 1.0 / p_d[2];
        Shear {
            kx,
            ky,
            kz,
            o_k: [Vec4::splat(p_o[0]), Vec4::splat(p_o[1]), Vec4::splat(p_o[2])],
            sx: Vec4::splat(p_d[0] * sz),
            sy: Vec4::splat(p_d[1] * sz),
            sz,
        }
    }
}

impl RayPre {
    #[inline(always)]
    pub fn new(ray: &Ray) -> Self {
        RayPre { o: ray.o, d: ray.d, inv_d: ray.d.recip(), shear: OnceCell::new() }
    }

    /// The triangle test's view of the ray, computed at the first call.
    #[inline(always)]
    pub fn shear(&self) -> &Shear {
        self.shear.get_or_init(|| Shear::new(self.o, self.d))
    }
}

/// Where a ray hits a primitive: the distance and two surface parameters (barycentrics
/// `(b1, b2)` for triangles, local coordinates for planar shapes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrimHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
    /// For an instance: the primitive of its group that the ray hit (a name for the group's
    /// `Bvh::primitive`); 0 for every other primitive.
    pub inner: u32,
}

/// What the BVH needs of a primitive.
pub trait Primitive: Send + Sync {
    fn bounds(&self) -> Aabb;
    /// Closest hit with `t` in `[t_min, t_max]`.
    fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit>;
    /// Whether any hit has `t` in `[t_min, t_max]`: for shadow rays. A primitive made of
    /// others (an instance) may stop at the first it finds.
    #[inline(always)]
    fn occluded(&self, r: &RayPre, t_min: f32, t_max: f32) -> bool {
        self.intersect(r, t_min, t_max).is_some()
    }
    /// The primitive as a triangle, if it is one: the BVH then tests it in a packet of four
    /// (with the same result as [`Primitive::intersect`], bit for bit).
    fn triangle(&self) -> Option<&Triangle> {
        None
    }
}

/// Any primitive of a scene. Triangles are stored inline (they are the bulk); the rarer
/// planar shapes are boxed to keep the enum small.
#[derive(Clone, Debug)]
pub enum Prim {
    Triangle(Triangle),
    Sphere(Sphere),
    Planar(Box<Planar>),
    Cylinder(Box<Cylinder>),
}

impl From<Triangle> for Prim {
    fn from(t: Triangle) -> Self {
        Prim::Triangle(t)
    }
}

impl Prim {
    /// Index of the scene shape this primitive belongs to.
    #[inline]
    pub fn shape(&self) -> u32 {
        match self {
            Prim::Triangle(t) => t.shape,
            Prim::Sphere(s) => s.shape,
            Prim::Planar(p) => p.shape,
            Prim::Cylinder(c) => c.shape,
        }
    }
}

impl Primitive for Prim {
    #[inline]
    fn bounds(&self) -> Aabb {
        match self {
            Prim::Triangle(t) => t.bounds(),
            Prim::Sphere(s) => s.bounds(),
            Prim::Planar(p) => p.bounds(),
            Prim::Cylinder(c) => c.bounds(),
        }
    }

    #[inline(always)]
    fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        match self {
            Prim::Triangle(t) => t.intersect(r, t_min, t_max),
            Prim::Sphere(s) => s.intersect(r, t_min, t_max),
            Prim::Planar(p) => p.intersect(r, t_min, t_max),
            Prim::Cylinder(c) => c.intersect(r, t_min, t_max),
        }
    }

    #[inline]
    fn triangle(&self) -> Option<&Triangle> {
        match self {
            Prim::Triangle(t) => Some(t),
            _ => None,
        }
    }
}
