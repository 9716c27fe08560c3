//! The local description of a surface point hit by a ray.

use crate::math::{Frame, Vec2, Vec3};

/// A point on a surface as the integrators see it.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceInteraction {
    /// Position.
    pub p: Vec3,
    /// Unit geometric normal on the primitive's front side (not flipped towards the ray).
    pub ng: Vec3,
    /// Shading frame; `frame.n` is the shading normal, on the same side as `ng` (until
    /// `Scene::scattering` turns it over for a two-sided material seen from behind).
    pub frame: Frame,
    /// Texture coordinates, as Mitsuba defines them for each shape (a mesh's own, or its
    /// barycentrics where it has none), for a shape whose material or emitter reads a
    /// texture; elsewhere zero, or a triangle's barycentrics (no one reads them there).
    pub uv: Vec2,
    /// Distance along the ray (in units of the ray direction's length).
    pub t: f32,
    /// Scene shape index (material, emitter).
    pub shape: u32,
    /// Primitive index in the accelerator's order.
    pub prim: u32,
}

impl SurfaceInteraction {
    /// Origin for a ray leaving towards `w`, offset off the surface.
    #[inline]
    pub fn spawn_origin(&self, w: Vec3) -> Vec3 {
        crate::math::offset_origin(self.p, self.ng, w)
    }
}
