//! The brute-force reference: every ray is tested against every primitive.

use super::{Accel, Hit};
use crate::geometry::{Primitive, RayPre};
use crate::math::Ray;

pub struct BruteForce<'a, P> {
    pub prims: &'a [P],
}

impl<P: Primitive> Accel for BruteForce<'_, P> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let r = RayPre::new(ray);
        let mut best: Option<Hit> = None;
        let mut t_max = ray.t_max;
        for (i, p) in self.prims.iter().enumerate() {
            if let Some(h) = p.intersect(&r, ray.t_min, t_max) {
                t_max = h.t;
                best = Some(Hit { prim: i as u32, hit: h });
            }
        }
        best
    }

    fn occluded(&self, ray: &Ray) -> bool {
        let r = RayPre::new(ray);
        self.prims.iter().any(|p| p.intersect(&r, ray.t_min, ray.t_max).is_some())
    }
}
