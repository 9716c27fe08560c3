//! Acceleration structures: closest-hit and any-hit queries over a set of primitives.
//!
//! [`Bvh`] is the one used for rendering; [`BruteForce`] tests every primitive and serves as
//! the reference that the BVH is compared against on random rays and scenes.

mod brute;
pub mod bvh;
mod instance;

pub use brute::BruteForce;
pub use bvh::{Bvh, BvhStats, Part, PrimRef, TraversalCounts};
pub use instance::Instance;

use crate::geometry::PrimHit;
use crate::math::Ray;

/// A closest hit: which primitive (for a [`Bvh`], a name that [`Bvh::primitive`] turns back
/// into the primitive; for [`BruteForce`], the index into its slice) and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub prim: u32,
    pub hit: PrimHit,
}

/// The queries every acceleration structure answers.
pub trait Accel {
    /// The closest hit with `t` in `[ray.t_min, ray.t_max]`.
    fn intersect(&self, ray: &Ray) -> Option<Hit>;
    /// Whether anything is hit in `[ray.t_min, ray.t_max]` (may stop at the first hit found).
    fn occluded(&self, ray: &Ray) -> bool;
}
