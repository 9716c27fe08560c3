//! Small geometric vocabulary: vectors (from `glam`), rays, boxes, frames, colours, transforms.

pub(crate) mod aabb;
mod frame;
mod ray;
mod rgb;
pub mod special;
mod transform;

pub use aabb::Aabb;
pub use frame::Frame;
pub use glam::{Mat4, Vec2};

/// The renderer's 3-vector: glam's `Vec3A`, three `f32` in a 16-byte SIMD register, so that
/// additions, products and cross products are single SSE instructions. (The 12-byte
/// `glam::Vec3` is scalar code; switching measured 13% fewer instructions per path sample on
/// the Cornell box.) Triangles, the bulk of a scene's memory, keep their own packed
/// `[f32; 9]` storage.
pub type Vec3 = glam::Vec3A;
/// Three `f32` without padding (12 bytes, glam's scalar `Vec3`): how meshes store their
/// vertices, where the 4 bytes a [`Vec3`] pads with would be a quarter of the memory.
pub type PackedVec3 = glam::Vec3;
pub use ray::Ray;
pub use rgb::Rgb;
pub use transform::Transform;

/// Relative offset used to move ray origins off surfaces (scaled by the magnitude of the point).
pub const RAY_EPS: f32 = 1e-4;

/// The largest `f32` below 1: where a number in `[0, 1)` is clamped.
pub const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

/// Offsets a surface point along the geometric normal `n`, to the side of `w`, so that a ray
/// leaving it does not hit the surface it starts on. The offset grows with the coordinates'
/// magnitude, since f32 rounding error does too.
#[inline]
pub fn offset_origin(p: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let scale = RAY_EPS * (1.0 + p.abs().max_element());
    if n.dot(w) >= 0.0 {
        p + n * scale
    } else {
        p - n * scale
    }
}

/// The angle of `(x, y)` from the x axis as a fraction of a turn, in `[0, 1)`: the `u`
/// texture coordinate of Mitsuba's spheres, disks and cylinders.
#[inline]
pub fn turn_fraction(y: f32, x: f32) -> f32 {
    let u = y.atan2(x) * (0.5 * std::f32::consts::FRAC_1_PI);
    if u < 0.0 {
        u + 1.0
    } else {
        u
    }
}
