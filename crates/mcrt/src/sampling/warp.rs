//! Warps: maps from the unit square `[0,1)^2` to other domains, each with its density.
//!
//! Densities are per unit solid angle for directions and per unit area for points. Directions
//! are in a local frame with z up (the normal). Each `square_to_*` has a `*_pdf` beside it; the
//! chi-square tests in `tests/suite/warps.rs` check that the two agree.

use crate::math::Vec3;
use glam::Vec2;
use std::f32::consts::{FRAC_1_PI, FRAC_PI_2, FRAC_PI_4, PI};

const INV_2PI: f32 = 0.5 * FRAC_1_PI;
const INV_4PI: f32 = 0.25 * FRAC_1_PI;

/// `(sin t, cos t)` for `|t| <= π/4`, by their Taylor series to degree 9 and 10 (truncation
/// error below 3e-9 there, so the result is within a few ulps). Warps call this instead of
/// the C library's `sincosf`, whose range reduction costs several times as much. The
/// polynomials in `x = t²` are evaluated by Estrin's scheme (pairs of terms, then pairs of
/// pairs), whose chain of dependent operations is shorter than Horner's.
#[inline(always)]
fn sin_cos_small(t: f32) -> (f32, f32) {
    let x = t * t;
    let x2 = x * x;
    let s = t * ((1.0 - x * (1.0 / 6.0)) + x2 * ((1.0 / 120.0 - x * (1.0 / 5040.0)) + x2 * (1.0 / 362880.0)));
    let c = (1.0 - 0.5 * x) + x2 * ((1.0 / 24.0 - x * (1.0 / 720.0)) + x2 * (1.0 / 40320.0 - x * (1.0 / 3628800.0)));
    (s, c)
}

/// `(sin 2πu, cos 2πu)` for `u` in `[0, 1]`: the angle is split into quarter turns `q` and a
/// fraction `f`, the fraction's sine and cosine come from [`sin_cos_small`] (of `f π/2`, or of
/// `(1 - f) π/2` with the two swapped), and the quarter turns are exact swaps and negations.
#[inline]
pub fn sin_cos_2pi(u: f32) -> (f32, f32) {
    let x = 4.0 * u;
    let q = x.floor();
    let f = x - q;
    let (s, c) = if f <= 0.5 {
        sin_cos_small(FRAC_PI_2 * f)
    } else {
        let (s, c) = sin_cos_small(FRAC_PI_2 * (1.0 - f));
        (c, s)
    };
    match (q as i32) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// Uniform point on the unit disk by the concentric map (Shirley & Chiu 1997), which keeps
/// strata compact.
#[inline]
pub fn square_to_uniform_disk_concentric(u: Vec2) -> Vec2 {
    let a = 2.0 * u.x - 1.0;
    let b = 2.0 * u.y - 1.0;
    if a == 0.0 && b == 0.0 {
        return Vec2::ZERO;
    }
    // the angle is π/4 (b/a), or π/2 - π/4 (a/b), whose sine and cosine are the cosine and
    // sine of π/4 (a/b)
    let (r, (s, c)) = if a * a > b * b {
        (a, sin_cos_small(FRAC_PI_4 * (b / a)))
    } else {
        let (s, c) = sin_cos_small(FRAC_PI_4 * (a / b));
        (b, (c, s))
    };
    Vec2::new(r * c, r * s)
}

#[inline]
pub fn uniform_disk_pdf() -> f32 {
    FRAC_1_PI
}

/// Uniform direction on the hemisphere z > 0: `p(ω) = 1/(2π)`.
#[inline]
pub fn square_to_uniform_hemisphere(u: Vec2) -> Vec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = sin_cos_2pi(u.y);
    Vec3::new(r * c, r * s, z)
}

#[inline]
pub fn uniform_hemisphere_pdf(w: Vec3) -> f32 {
    if w.z > 0.0 {
        INV_2PI
    } else {
        0.0
    }
}

/// Cosine-weighted direction on the hemisphere z > 0 (Malley's method): `p(ω) = cosθ/π`.
#[inline]
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = square_to_uniform_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

#[inline]
pub fn cosine_hemisphere_pdf(w: Vec3) -> f32 {
    if w.z > 0.0 {
        w.z * FRAC_1_PI
    } else {
        0.0
    }
}

/// Uniform direction on the unit sphere: `p(ω) = 1/(4π)`.
#[inline]
pub fn square_to_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = sin_cos_2pi(u.y);
    Vec3::new(r * c, r * s, z)
}

#[inline]
pub fn uniform_sphere_pdf() -> f32 {
    INV_4PI
}

/// Uniform direction in the cone around +z with `cos θ >= cos_max`:
/// `p(ω) = 1 / (2π (1 - cos_max))`.
#[inline]
pub fn square_to_uniform_cone(u: Vec2, cos_max: f32) -> Vec3 {
    let z = 1.0 - u.x * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = sin_cos_2pi(u.y);
    Vec3::new(r * c, r * s, z)
}

#[inline]
pub fn uniform_cone_pdf(w: Vec3, cos_max: f32) -> f32 {
    if w.z >= cos_max {
        1.0 / (2.0 * PI * (1.0 - cos_max))
    } else {
        0.0
    }
}

/// Uniform barycentric coordinates `(b1, b2)` on a triangle (the point is
/// `(1-b1-b2) p0 + b1 p1 + b2 p2`), by the square-root parameterisation.
#[inline]
pub fn square_to_uniform_triangle(u: Vec2) -> Vec2 {
    let s = u.x.sqrt();
    Vec2::new(1.0 - s, u.y * s)
}

/// Phong-lobe direction around +z with density `(n+1)/(2π) cos^n θ`.
#[inline]
pub fn square_to_cosine_power(u: Vec2, exponent: f32) -> Vec3 {
    let z = u.x.powf(1.0 / (exponent + 1.0));
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = sin_cos_2pi(u.y);
    Vec3::new(r * c, r * s, z)
}

#[inline]
pub fn cosine_power_pdf(w: Vec3, exponent: f32) -> f32 {
    if w.z > 0.0 {
        (exponent + 1.0) * INV_2PI * w.z.powf(exponent)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_2pi_agrees_with_the_library() {
        // every 1/4096 of a turn, and the quarter-turn boundaries exactly
        for i in 0..=4096 {
            let u = i as f32 / 4096.0;
            let (s, c) = sin_cos_2pi(u);
            let (se, ce) = (2.0 * std::f64::consts::PI * u as f64).sin_cos();
            assert!((s as f64 - se).abs() < 4e-7 && (c as f64 - ce).abs() < 4e-7, "u = {u}: ({s}, {c}) vs ({se}, {ce})");
        }
        // the small-angle series at the end of its range
        let (s, c) = sin_cos_small(FRAC_PI_4);
        assert!((s - std::f32::consts::FRAC_1_SQRT_2).abs() < 2e-7 && (c - std::f32::consts::FRAC_1_SQRT_2).abs() < 2e-7);
    }

    #[test]
    fn directions_are_unit_and_in_domain() {
        let mut r = crate::sampling::Pcg32::new(3, 0);
        for _ in 0..1000 {
            let u = Vec2::new(r.next_f32(), r.next_f32());
            for w in [
                square_to_uniform_hemisphere(u),
                square_to_cosine_hemisphere(u),
                square_to_cosine_power(u, 20.0),
                square_to_uniform_cone(u, 0.7),
            ] {
                assert!((w.length() - 1.0).abs() < 1e-4 && w.z >= 0.0);
            }
            assert!((square_to_uniform_sphere(u).length() - 1.0).abs() < 1e-4);
            assert!(square_to_uniform_disk_concentric(u).length() <= 1.0 + 1e-6);
            let b = square_to_uniform_triangle(u);
            assert!(b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-6);
        }
    }
}
