//! Hooks through which the path tracer reports each step of a path as it takes it.
//!
//! A render passes [`NoObserver`]: its methods are empty and always inlined, so the code that
//! renders is the same as without the hooks. `--debug-sample` passes an observer that prints
//! every event (`debug::PathPrinter`).

use super::lighting::{DirectSample, Emission};
use crate::bsdf::{BsdfSample, SurfaceBsdf};
use crate::geometry::SurfaceInteraction;
use crate::math::{Rgb, Vec3};

/// What the path tracer tells about one path, in the order it happens.
pub trait PathObserver {
    /// The ray found a surface: vertex `depth` (1 = where the camera ray ends).
    fn vertex(&mut self, depth: i64, si: &SurfaceInteraction);
    /// The BSDF that scatters at the current vertex, as the material gives it there (its
    /// textures looked up, a blend's choice made, a normal map's tilt), the viewer's
    /// direction `wo` in its frame, and whether the surface was turned over for a two-sided
    /// material seen from behind.
    fn scattering(&mut self, bsdf: &SurfaceBsdf, wo: Vec3, turned: bool);
    /// The ray found emission `e`, counted with MIS weight `weight` under throughput `beta`.
    fn emission(&mut self, e: &Emission, weight: f32, beta: Rgb);
    /// Light sampling at the current vertex found nothing (no light, zero, or occluded).
    fn no_light_sample(&mut self);
    /// The light sample at the current vertex, its MIS weight and `f Le |cos| w / p`
    /// (before the path throughput).
    fn light_sample(&mut self, ds: &DirectSample, weight: f32, value: Rgb);
    /// The BSDF sample that extends the path, the roulette survival probability divided out
    /// (1 without roulette), and the throughput after it.
    fn bsdf_sample(&mut self, bs: &BsdfSample, q: f32, beta: Rgb);
    /// The path ends.
    fn end(&mut self, why: &'static str);
}

/// The observer of a render: does nothing, costs nothing.
pub struct NoObserver;

impl PathObserver for NoObserver {
    #[inline(always)]
    fn vertex(&mut self, _: i64, _: &SurfaceInteraction) {}
    #[inline(always)]
    fn scattering(&mut self, _: &SurfaceBsdf, _: Vec3, _: bool) {}
    #[inline(always)]
    fn emission(&mut self, _: &Emission, _: f32, _: Rgb) {}
    #[inline(always)]
    fn no_light_sample(&mut self) {}
    #[inline(always)]
    fn light_sample(&mut self, _: &DirectSample, _: f32, _: Rgb) {}
    #[inline(always)]
    fn bsdf_sample(&mut self, _: &BsdfSample, _: f32, _: Rgb) {}
    #[inline(always)]
    fn end(&mut self, _: &'static str) {}
}
