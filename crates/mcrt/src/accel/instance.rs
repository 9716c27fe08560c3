//! Instances: the BVH of a shape group, built once, placed many times by affine transforms.
//! With the instances in a BVH of their own this is a two-level structure: the top level
//! finds the instances a ray passes, and each one traces the ray, carried into the group's
//! space, through the shared BVH. A hundred instances of a mesh cost a hundred transforms and
//! a top-level node or two, not a hundred meshes.
//!
//! The ray is carried by the inverse transform without normalising its direction, so its
//! parameter `t` is the same in both spaces: a hit's distance needs no conversion.

use super::{Accel, Bvh};
use crate::geometry::{Prim, PrimHit, Primitive, RayPre};
use crate::math::{Aabb, Ray, Transform, Vec3};
use std::sync::Arc;

#[derive(Clone)]
pub struct Instance {
    /// The group's BVH (shared by all its instances).
    pub blas: Arc<Bvh<Prim>>,
    /// The group's index in the scene.
    pub group: u32,
    pub to_world: Transform,
    /// The group's bounds carried to world space (the box of its eight transformed corners).
    pub bounds: Aabb,
}

impl Instance {
    pub fn new(blas: Arc<Bvh<Prim>>, group: u32, to_world: Transform) -> Instance {
        let b = blas.bounds();
        let mut bounds = Aabb::EMPTY;
        if !b.is_empty() {
            for k in 0..8 {
                let pick = |bit: usize, lo: f32, hi: f32| if k & bit != 0 { hi } else { lo };
                let c = Vec3::new(pick(1, b.min.x, b.max.x), pick(2, b.min.y, b.max.y), pick(4, b.min.z, b.max.z));
                bounds.grow(to_world.point(c));
            }
        }
        Instance { blas, group, to_world, bounds }
    }

    /// `ray` in the group's space.
    #[inline]
    pub fn local_ray(&self, o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> Ray {
        let inv = &self.to_world.inv;
        Ray { o: inv.transform_point3a(o), d: inv.transform_vector3a(d), t_min, t_max }
    }
}

impl Primitive for Instance {
    fn bounds(&self) -> Aabb {
        self.bounds
    }

    #[inline]
    fn intersect(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<PrimHit> {
        let h = self.blas.intersect(&self.local_ray(r.o, r.d, t_min, t_max))?;
        Some(PrimHit { inner: h.prim, ..h.hit })
    }

    /// Any hit in the group: the shared BVH's own any-hit traversal.
    #[inline]
    fn occluded(&self, r: &RayPre, t_min: f32, t_max: f32) -> bool {
        self.blas.occluded(&self.local_ray(r.o, r.d, t_min, t_max))
    }
}
