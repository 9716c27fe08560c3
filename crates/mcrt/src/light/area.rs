//! Area lights: a shape that emits constant radiance `Le` from its front side
//! (`cos(n, w) > 0`), Lambertian.
//!
//! Sampling is the lecture's uniform area sampling: a point `y` uniform on the surface,
//! `p_A(y) = 1/A`, converted to solid angle at the reference point `x`:
//! `p_ω = p_A |x - y|² / |cos θ_y|`. Meshes pick a triangle by area first, so the point is
//! still uniform over the whole mesh. Spheres can instead be sampled by solid angle
//! (`sampling = "solid_angle"`): a direction uniform in the cone the sphere subtends from
//! `x`, `p_ω = 1 / (2π (1 − cos θ_max))` with `sin θ_max = r / |x − c|`, which never wastes a
//! sample on the far side (from inside the sphere it falls back to area sampling).
//!
//! ```toml
//! emitter = { radiance = [10, 10, 10], sampling = "solid_angle" }   # spheres only
//! ```

use super::LightSample;
use crate::geometry::sphere::sphere_uv;
use crate::geometry::{Cylinder, Planar, PlanarKind, Sphere, Triangle};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::{warp, Distribution1D};
use crate::texture::Texture;
use std::f32::consts::PI;

/// The geometry an area light samples points on.
#[derive(Clone, Debug)]
pub enum AreaShape {
    Planar(Planar),
    Sphere(Sphere),
    Cylinder(Cylinder),
    Mesh {
        triangles: Vec<Triangle>,
        by_area: Option<Distribution1D>,
    },
    /// Parallelograms (a cube's six faces), chosen by area.
    Faces {
        faces: Vec<Planar>,
        by_area: Distribution1D,
    },
}

impl AreaShape {
    pub fn area(&self) -> f32 {
        match self {
            AreaShape::Planar(p) => p.area(),
            AreaShape::Sphere(s) => s.area(),
            AreaShape::Cylinder(c) => c.area(),
            AreaShape::Mesh { by_area, .. } => by_area.as_ref().map_or(0.0, |d| d.total() as f32),
            AreaShape::Faces { by_area, .. } => by_area.total() as f32,
        }
    }

    /// A point uniform in area and its unit front normal. (Planar shapes inline, the other
    /// shapes out of line.)
    #[inline(always)]
    pub fn sample_area(&self, u: Vec2) -> (Vec3, Vec3) {
        let (p, n, _) = self.sample_area_at(u);
        (p, n)
    }

    /// [`Self::sample_area`], and where on the shape the point lies (what its texture
    /// coordinates are found from).
    #[inline(always)]
    fn sample_area_at(&self, u: Vec2) -> (Vec3, Vec3, Local) {
        match self {
            AreaShape::Planar(p) => {
                let st = match p.kind {
                    PlanarKind::Rectangle => 2.0 * u - Vec2::ONE,
                    PlanarKind::Disk => warp::square_to_uniform_disk_concentric(u),
                };
                (p.point(st), p.n, Local::Planar(st))
            }
            AreaShape::Sphere(s) => sample_sphere(s, u),
            AreaShape::Cylinder(c) => sample_cylinder(c, u),
            AreaShape::Mesh { triangles, by_area } => sample_mesh(triangles, by_area.as_ref(), u),
            AreaShape::Faces { faces, by_area } => sample_faces(faces, by_area, u),
        }
    }

    /// The texture coordinates of the point `y` that [`Self::sample_area_at`] gave at `at`.
    fn uv_at(&self, y: Vec3, at: Local, t: &RadianceTexture) -> Vec2 {
        match (self, at) {
            (AreaShape::Planar(p), Local::Planar(st)) => p.tex_uv(st),
            (AreaShape::Sphere(s), _) => sphere_uv(t.sphere_frame * ((y - s.center) / s.radius)),
            (AreaShape::Cylinder(c), _) => c.uv(y),
            (AreaShape::Mesh { .. }, Local::Triangle(i, b)) => match &t.triangle_uvs {
                Some(uvs) => uvs[i][0] * (1.0 - b.x - b.y) + uvs[i][1] * b.x + uvs[i][2] * b.y,
                None => b,
            },
            (AreaShape::Faces { faces, .. }, Local::Face(i, st)) => faces[i].tex_uv(st),
            _ => Vec2::ZERO,
        }
    }
}

/// Where a sampled point lies on its shape, beyond its position: a planar shape's local
/// coordinates, a triangle (its index among the light's) and its barycentrics, a face and its
/// local coordinates; `Surface` where the position says it all.
#[derive(Clone, Copy, Debug)]
enum Local {
    Surface,
    Planar(Vec2),
    Triangle(usize, Vec2),
    Face(usize, Vec2),
}

// The shapes other than planar ones are sampled out of line, keeping the planar path (the
// common one: rectangles and disks) short where it is inlined.

#[inline(never)]
fn sample_sphere(s: &Sphere, u: Vec2) -> (Vec3, Vec3, Local) {
    let d = warp::square_to_uniform_sphere(u);
    (s.center + d * s.radius, d, Local::Surface)
}

/// Uniform in area: the height and the angle about the axis uniform.
#[inline(never)]
fn sample_cylinder(c: &Cylinder, u: Vec2) -> (Vec3, Vec3, Local) {
    let (p, n) = c.point(2.0 * PI * u.y, c.length * u.x);
    (p, n, Local::Surface)
}

/// A triangle chosen by area, then a point uniform on it; an all-degenerate mesh (no
/// distribution, zero area) gives the origin, which its zero area never lets contribute.
#[inline(never)]
fn sample_mesh(triangles: &[Triangle], by_area: Option<&Distribution1D>, u: Vec2) -> (Vec3, Vec3, Local) {
    let Some(by_area) = by_area else { return (Vec3::ZERO, Vec3::Z, Local::Surface) };
    let (i, _, ux) = by_area.sample(u.x);
    let t = &triangles[i];
    let b = warp::square_to_uniform_triangle(Vec2::new(ux, u.y));
    let p = t.point(b.x, b.y);
    (p, t.normal_unnormalized().normalize(), Local::Triangle(i, b))
}

#[inline(never)]
fn sample_faces(faces: &[Planar], by_area: &Distribution1D, u: Vec2) -> (Vec3, Vec3, Local) {
    let (i, _, ux) = by_area.sample(u.x);
    let f = &faces[i];
    let st = 2.0 * Vec2::new(ux, u.y) - Vec2::ONE;
    (f.point(st), f.n, Local::Face(i, st))
}

/// Radiance that varies over an emitter: a texture looked up at the texture coordinates of
/// the point (as the shape defines them when it is hit), with what sampled points need to
/// find theirs.
#[derive(Clone, Debug)]
pub struct RadianceTexture {
    pub texture: Texture,
    /// For a sphere: the rotation from world to its own frame.
    pub sphere_frame: glam::Mat3,
    /// For a mesh with texture coordinates: those of each triangle's corners.
    pub triangle_uvs: Option<Vec<[Vec2; 3]>>,
}

/// How an area light picks its sample points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EmitterSampling {
    /// Uniform in area (any shape).
    #[default]
    Area,
    /// Uniform in the subtended cone (spheres).
    SolidAngle,
}

#[derive(Clone, Debug)]
pub struct AreaLight {
    pub shape: AreaShape,
    /// The radiance; with a texture, its greatest value in each channel.
    pub radiance: Rgb,
    /// Radiance that varies over the surface (`None`: `radiance` everywhere).
    pub texture: Option<Box<RadianceTexture>>,
    pub sampling: EmitterSampling,
    /// The front side is the inside (spheres with `flip_normals`).
    pub flip: bool,
    /// Scene shape index of the emitting surface.
    pub shape_index: u32,
    area: f32,
}

impl AreaLight {
    pub fn new(shape: AreaShape, radiance: Rgb, shape_index: u32) -> Self {
        let area = shape.area();
        AreaLight { shape, radiance, texture: None, sampling: EmitterSampling::Area, flip: false, shape_index, area }
    }

    /// The radiance at a point with texture coordinates `uv`.
    #[inline]
    pub fn radiance_at(&self, uv: Vec2) -> Rgb {
        match &self.texture {
            None => self.radiance,
            Some(t) => t.texture.eval(uv),
        }
    }

    /// Sampling by solid angle; only spheres support it (else `None`).
    pub fn with_solid_angle_sampling(mut self) -> Option<Self> {
        matches!(self.shape, AreaShape::Sphere(_)).then(|| {
            self.sampling = EmitterSampling::SolidAngle;
            self
        })
    }

    /// The cone a sphere subtends from `x`: `(axis, distance to centre, 1 − cos θ_max)`,
    /// or `None` when `x` is inside (or on) the sphere or area sampling is selected.
    #[inline]
    fn cone(&self, x: Vec3) -> Option<(Vec3, f32, f32)> {
        let AreaShape::Sphere(s) = &self.shape else { return None };
        // from outside, a flipped sphere shows only its back: nothing to sample by cone
        if self.sampling != EmitterSampling::SolidAngle || self.flip {
            return None;
        }
        let d = s.center - x;
        let dist2 = d.length_squared();
        let r2 = s.radius * s.radius;
        if dist2 <= r2 * (1.0 + 1e-4) {
            return None;
        }
        let dist = dist2.sqrt();
        let sin2 = r2 / dist2;
        let cos_max = (1.0 - sin2).max(0.0).sqrt();
        // 1 − cos θ_max without cancellation for small spheres
        let one_minus = sin2 / (1.0 + cos_max);
        Some((d / dist, dist, one_minus))
    }

    pub fn area(&self) -> f32 {
        self.area
    }

    /// Radiance leaving the front side towards `w` (unit, pointing away from the surface).
    #[inline]
    pub fn le(&self, n: Vec3, w: Vec3) -> Rgb {
        if n.dot(w) > 0.0 {
            self.radiance
        } else {
            Rgb::BLACK
        }
    }

    #[inline(always)]
    pub fn sample_li(&self, x: Vec3, u: Vec2) -> Option<LightSample> {
        if let Some((axis, dist_c, one_minus)) = self.cone(x) {
            return self.sample_cone(x, u, axis, dist_c, one_minus);
        }
        let (y, n, at) = self.shape.sample_area_at(u);
        let n = if self.flip { -n } else { n };
        let li = match &self.texture {
            None => self.radiance,
            Some(t) => t.texture.eval(self.shape.uv_at(y, at, t)),
        };
        let d = y - x;
        let dist2 = d.length_squared();
        if dist2 <= 0.0 {
            return None;
        }
        // the cosine at the light from `d` itself, `-n.d = cos_y dist`: the test and the pdf
        // then need not wait for the square root and the division of `wi`
        let nd = -n.dot(d);
        if nd <= 0.0 {
            return None; // back side: emits nothing
        }
        let dist = dist2.sqrt();
        let wi = d / dist;
        // dist² / (cos_y area)
        let pdf = dist2 * dist / (nd * self.area);
        Some(LightSample { wi, dist, p: y, n, li, pdf, is_delta: false })
    }

    /// Solid-angle sampling of a sphere seen from `x` (outside it): uniform in the cone of
    /// directions it subtends. Kept out of line, so the common area-sampling path stays short.
    #[inline(never)]
    fn sample_cone(&self, x: Vec3, u: Vec2, axis: Vec3, dist_c: f32, one_minus: f32) -> Option<LightSample> {
        let AreaShape::Sphere(s) = &self.shape else { return None };
        // uniform in the cone: cos θ = 1 − u (1 − cos θ_max)
        let cos_t = 1.0 - u.x * one_minus;
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let (sp, cp) = crate::sampling::warp::sin_cos_2pi(u.y);
        let wi = crate::math::Frame::from_normal(axis).to_world(Vec3::new(sin_t * cp, sin_t * sp, cos_t));
        // nearest intersection with the sphere along wi
        let b = dist_c * cos_t;
        let disc = (s.radius * s.radius - (dist_c * dist_c - b * b)).max(0.0);
        let t = b - disc.sqrt();
        let y = x + wi * t;
        let n = (y - s.center).normalize();
        let pdf = 1.0 / (2.0 * PI * one_minus);
        let li = match &self.texture {
            None => self.radiance,
            Some(tex) => tex.texture.eval(sphere_uv(tex.sphere_frame * n)),
        };
        Some(LightSample { wi, dist: t, p: y, n, li, pdf, is_delta: false })
    }

    #[inline]
    pub fn pdf_li(&self, x: Vec3, y: Vec3, n_y: Vec3) -> f32 {
        if let Some((.., one_minus)) = self.cone(x) {
            return 1.0 / (2.0 * PI * one_minus);
        }
        let d = y - x;
        let dist2 = d.length_squared();
        let cos_y = n_y.dot(d).abs() / dist2.sqrt();
        if cos_y <= 0.0 {
            return 0.0;
        }
        dist2 / (cos_y * self.area)
    }

    /// Flux `π A · mean(Le)` (one-sided Lambertian emitter).
    pub fn power(&self) -> f32 {
        let mean = self.texture.as_ref().map_or(self.radiance, |t| t.texture.mean());
        PI * self.area * mean.mean()
    }
}
