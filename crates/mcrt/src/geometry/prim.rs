//! The primitive contract the acceleration structures build on, and the [`Prim`] enum that
//! dispatches statically over triangles, spheres and planar shapes.

use super::{Planar, Sphere, Triangle};
use crate::math::{Aabb, Ray, Vec3};

/// A ray with the quantities every box and triangle test needs, computed once per ray.
#[derive(Clone, Copy, Debug)]
pub struct RayPre {
    pub o: Vec3,
    pub d: Vec3,
    pub inv_d: Vec3,
    /// Axis permutation of the watertight triangle test: `kz` is the dominant axis of `d`.
    pub kx: usize,
    pub ky: usize,
    pub kz: usize,
    /// Shear constants of the watertight test.
    pub sx: f32,
    pub sy: f32,
    pub sz: f32,
}

impl RayPre {
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.d;
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z {
                0
            } else {
                2
            }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let sz = 1.0 / d[kz];
        RayPre { o: ray.o, d, inv_d: d.recip(), kx, ky, kz, sx: d[kx] * sz, sy: d[ky] * sz, sz }
    }
}

/// Where a ray hits a primitive: the distance and two surface parameters (barycentrics
/// `(b1, b2)` for triangles, local coordinates for planar shapes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrimHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
}

/// What the BVH needs of a primitive.
pub trait Primitive: Send + Sync {
    fn bounds(&self) -> Aabb;
    /// Closest hit with `t` in `[t_min, t_max]`.
    fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit>;
}

/// Any primitive of a scene. Triangles are stored inline (they are the bulk); the rarer
/// planar shapes are boxed to keep the enum small.
#[derive(Clone, Debug)]
pub enum Prim {
    Triangle(Triangle),
    Sphere(Sphere),
    Planar(Box<Planar>),
}

impl Prim {
    /// Index of the scene shape this primitive belongs to.
    #[inline]
    pub fn shape(&self) -> u32 {
        match self {
            Prim::Triangle(t) => t.shape,
            Prim::Sphere(s) => s.shape,
            Prim::Planar(p) => p.shape,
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
        }
    }

    #[inline]
    fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        match self {
            Prim::Triangle(t) => t.intersect(r, t_min, t_max),
            Prim::Sphere(s) => s.intersect(r, t_min, t_max),
            Prim::Planar(p) => p.intersect(r, t_min, t_max),
        }
    }
}
