//! Scenes: the description format, its loading and validation, the built-in scenes, and the
//! [`Scene`] the integrators query.
//!
//! - [`desc`]: serde structs of the TOML format (docs/scene-format.md);
//! - [`load`]: TOML and Mitsuba XML text, OBJ meshes;
//! - [`convert`]: a description written back as TOML (`mcrt convert`);
//! - [`build`]: description → [`Scene`], with every check that names file, line and field;
//! - [`builtin`]: named scenes, stored as TOML text and loaded like files;
//! - [`integrator_spec`]: the `[integrator]` table as data, checked when it is built.

pub mod build;
pub mod builtin;
pub mod convert;
pub mod desc;
pub mod integrator_spec;
pub mod load;

pub use build::{load_scene, load_scene_with, load_scene_within, LoadOptions, SceneSource};

use crate::accel::{Accel, Bvh, Hit, Instance, PrimRef};
use crate::bsdf::{Bsdf, Material, SurfaceBsdf};
use crate::camera::Camera;
use crate::film::Filter;
use crate::geometry::sphere::sphere_uv;
use crate::geometry::{Mesh, Prim, SurfaceInteraction, Triangle};
use crate::light::{Light, LightSelection, LightSelector};
use crate::math::{offset_origin, Aabb, Frame, Ray, Rgb, Vec2, Vec3};
use crate::sampling::SamplerKind;
use crate::texture::{MeshPoint, TexPoint};
pub use integrator_spec::IntegratorSpec;

/// What a shape refers to besides its primitives.
#[derive(Clone, Debug)]
pub struct ShapeInfo {
    pub name: String,
    pub material: u32,
    /// Index into [`Scene::lights`] when the shape emits.
    pub light: Option<u32>,
    /// Index into [`Scene::meshes`] for meshes with shading normals, or with texture
    /// coordinates that the shape reads.
    pub mesh: Option<u32>,
    /// For a sphere: the rotation from world to its local frame, where its texture
    /// coordinates are measured (Mitsuba's: the azimuth about local z over 2π, the polar
    /// angle over π).
    pub sphere_frame: glam::Mat3,
    /// Whether the shape's material or emitter reads a texture: its hits then get their
    /// texture coordinates (an arc tangent and more on curved shapes), which no one else reads.
    pub uses_uv: bool,
    /// Spheres with `flip_normals`: the front side is the inside. (Planar shapes and meshes
    /// are flipped when they are built.)
    pub flip: bool,
    /// Whether the shape's material needs Mitsuba's shading frame (the first tangent along
    /// `dp/du`): anisotropic roughness, which it orients, or a normal map, whose `x` it is.
    /// Its hits on spheres, planar shapes and meshes with texture coordinates get that frame;
    /// for every other material any frame about the normal gives the same values.
    pub tangent_frame: bool,
    /// Whether the shape belongs to a shape group (its hits come through instances).
    pub in_group: bool,
    /// Whether the shape's material reads attributes of its mesh (`mesh_attribute`): its
    /// textures are then looked up at the point of the mesh ([`Scene::tex_point`]).
    pub attributes: bool,
}

/// A scene ready to render.
pub struct Scene {
    pub name: String,
    pub camera: Camera,
    /// The size of the image rendered: the crop window of the film (all of it by default).
    pub width: u32,
    pub height: u32,
    /// Where the crop window starts in the full film (pixels).
    pub crop_offset: (u32, u32),
    /// The full film the camera frames.
    pub full_size: (u32, u32),
    /// The film's reconstruction filter.
    pub filter: Filter,
    /// Whether images keep an alpha channel (`pixel_format = "rgba"`).
    pub alpha: bool,
    pub accel: Bvh<Prim>,
    /// The instances of shape groups, in a BVH of their own over the groups' shared BVHs
    /// (`None` for a scene without instances: its rays pay nothing for them).
    pub instances: Option<Bvh<Instance>>,
    pub shapes: Vec<ShapeInfo>,
    pub meshes: Vec<Mesh>,
    pub materials: Vec<Material>,
    pub lights: Vec<Light>,
    /// Index of the environment light in `lights`.
    pub background: Option<usize>,
    /// Whether a material is partly transparent (its [`Material::opacity`]): rays then pass
    /// through such surfaces where they do not stop.
    pub masked: bool,
    selectors: [LightSelector; 2],
    pub bounds: Aabb,
    /// The scene file's integrator, if it names one.
    pub integrator: Option<IntegratorSpec>,
    pub sampler: SamplerKind,
    /// Samples per pixel the scene file asks for (the command line may override it).
    pub spp: u32,
    /// The pilot of adaptive sampling the scene file asks for, if any (`[sampler] adaptive`).
    pub adaptive: Option<u32>,
    /// A hash of the scene text, for checkpoints.
    pub source_hash: u64,
    /// What the scene's front end left out or changed (a lenient Mitsuba read).
    pub warnings: Vec<String>,
    /// The files the scene read besides its text (meshes, environment maps), in the order
    /// read, as opened (relative to the working directory or absolute).
    pub files: Vec<std::path::PathBuf>,
}

/// Offset of a shadow ray's end before the light sample, relative to its length.
const SHADOW_EPS: f32 = 1e-4;

/// The most partly transparent surfaces a ray passes through before it stops at the next.
const MAX_LAYERS: usize = 256;

/// A number in `[0, 1)` from a point and a direction: the stochastic choices made at a
/// surface (a ray's stop at a partly transparent one, the material of a blend). A hash of
/// the exact bits, so that the choice is the same however often it is asked, and
/// uncorrelated with the sampler's numbers.
#[inline]
fn choice(p: Vec3, d: Vec3) -> f32 {
    let bits = |v: Vec3| ((v.x.to_bits() as u64) << 32 | v.y.to_bits() as u64, v.z.to_bits() as u64);
    let ((a, b), (c, e)) = (bits(p), bits(d));
    let h = crate::sampling::rng::hash_words(&[a, b, c, e]);
    (h >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

impl Scene {
    #[inline]
    pub fn selector(&self, how: LightSelection) -> &LightSelector {
        &self.selectors[how as usize]
    }

    /// The BSDF at a surface point for a viewer in front: its shape's material, textures
    /// looked up at its `uv` (for a blend, the material chosen as [`Scene::scattering`]
    /// chooses it for a viewer along the normal).
    #[inline]
    pub fn bsdf(&self, si: &SurfaceInteraction) -> Bsdf {
        let material = &self.materials[self.shapes[si.shape as usize].material as usize];
        let u = if material.blends() { choice(si.p, si.frame.n) } else { 0.0 };
        material.bsdf_facing(&self.tex_point(si), 1.0, u).0
    }

    /// Where the textures of the hit `si` are looked up: its texture coordinates, and on a
    /// mesh whose material reads the mesh's attributes, the point of the mesh.
    #[inline(always)]
    pub fn tex_point(&self, si: &SurfaceInteraction) -> TexPoint {
        if self.shapes[si.shape as usize].attributes {
            self.mesh_point(si)
        } else {
            TexPoint { uv: si.uv, mesh: None }
        }
    }

    /// [`Scene::tex_point`] on a mesh: the hit's triangle, its vertices, and the barycentric
    /// weights of the hit point (found from the point, as Mitsuba does).
    #[inline(never)]
    fn mesh_point(&self, si: &SurfaceInteraction) -> TexPoint {
        let info = &self.shapes[si.shape as usize];
        let index = match self.accel.primitive(si.prim) {
            PrimRef::Triangle(t) => Some(t.index),
            PrimRef::Other(Prim::Triangle(t)) => Some(t.index),
            _ => None,
        };
        let (Some(m), Some(index)) = (info.mesh, index) else { return TexPoint { uv: si.uv, mesh: None } };
        let mesh = &self.meshes[m as usize];
        let corners = mesh.indices[index as usize];
        let [a, b, c] = corners.map(|k| mesh.position(k));
        let (e1, e2, e) = (b - a, c - a, si.p - a);
        let (d00, d01, d11) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (d20, d21) = (e.dot(e1), e.dot(e2));
        let det = d00 * d11 - d01 * d01;
        let (b1, b2) = if det > 0.0 { ((d11 * d20 - d01 * d21) / det, (d00 * d21 - d01 * d20) / det) } else { (0.0, 0.0) };
        TexPoint { uv: si.uv, mesh: Some(MeshPoint { triangle: index, corners, bary: [1.0 - b1 - b2, b1, b2] }) }
    }

    /// The BSDF at a hit for a viewer in the direction `wo_world`, and that direction in the
    /// hit's shading frame. A two-sided material seen from behind turns the frame over
    /// (`si.frame.n` negated, the tangents kept, as Mitsuba's `twosided` mirrors both
    /// directions' `z`), so that its BSDF sees the viewer in front; every direction the
    /// integrator takes to or from this frame afterwards follows.
    ///
    /// A normal-mapped material's BSDF carries the tilt of its frame at the point (in the
    /// coordinates of `si.frame`, which stays the surface's).
    #[inline(always)]
    pub fn scattering(&self, si: &mut SurfaceInteraction, wo_world: Vec3) -> (SurfaceBsdf, Vec3) {
        let material = &self.materials[self.shapes[si.shape as usize].material as usize];
        let mut wo = si.frame.to_local(wo_world);
        // the hash only where a blend has a choice to make
        let u = if material.blends() { choice(si.p, wo_world) } else { 0.0 };
        let at = self.tex_point(si);
        let (leaf, flip) = material.facing(&at, wo.z, u);
        if flip {
            wo.z = -wo.z;
        }
        let tilt = leaf.normal_map.as_ref().map(|n| self.tilt(n, si, wo));
        if flip {
            si.frame.n = -si.frame.n;
        }
        (SurfaceBsdf { bsdf: leaf.bsdf_at(&at), tilt }, wo)
    }

    /// The tilt of a normal or bump map at the hit `si` (its frame not yet turned over) for
    /// a viewer in the direction `wo` of the frame the BSDF sees. A bump map's tangents and
    /// geometric normal are taken in the frame before any turn, as Mitsuba's `twosided`
    /// hands its nested BSDF the surface unchanged.
    #[inline(never)]
    fn tilt(&self, map: &crate::bsdf::NormalMap, si: &SurfaceInteraction, wo: Vec3) -> crate::bsdf::Tilt {
        map.tilt_at(si.uv, wo, || {
            let (du, dv) = self.dp_duv(si);
            let f = si.frame;
            (f.to_local(du), f.to_local(dv), f.to_local(si.ng))
        })
    }

    /// The derivatives `dp/du` and `dp/dv` of the surface point along its texture
    /// coordinates, as Mitsuba parameterises each shape (a mesh without texture coordinates,
    /// a cylinder and a shape seen through an instance: the shading frame's unit tangents).
    fn dp_duv(&self, si: &SurfaceInteraction) -> (Vec3, Vec3) {
        let info = &self.shapes[si.shape as usize];
        let fallback = (si.frame.s, si.frame.t);
        if info.in_group {
            return fallback;
        }
        let triangle = |index: u32| info.mesh.and_then(|m| self.meshes[m as usize].dp_duv(index as usize)).unwrap_or(fallback);
        match self.accel.primitive(si.prim) {
            PrimRef::Triangle(t) => triangle(t.index),
            PrimRef::Other(Prim::Triangle(t)) => triangle(t.index),
            PrimRef::Other(Prim::Planar(q)) => q.dp_duv(q.local(si.p)),
            PrimRef::Other(Prim::Sphere(s)) => {
                // u the azimuth about the local z over 2π, v the polar angle over π
                let l = info.sphere_frame * glam::Vec3::from((si.p - s.center) / s.radius);
                let (cos_t, sin_t) = (l.z.clamp(-1.0, 1.0), (l.x * l.x + l.y * l.y).sqrt());
                let (cos_p, sin_p) = if sin_t > 0.0 { (l.x / sin_t, l.y / sin_t) } else { (1.0, 0.0) };
                let back = info.sphere_frame.transpose();
                let du = back * glam::Vec3::new(-l.y, l.x, 0.0) * (std::f32::consts::TAU * s.radius);
                let dv = back * glam::Vec3::new(cos_t * cos_p, cos_t * sin_p, -sin_t) * (std::f32::consts::PI * s.radius);
                (Vec3::from(du), Vec3::from(dv))
            }
            PrimRef::Other(Prim::Cylinder(_)) => fallback,
        }
    }

    /// The radiance of area light `light` at a point with texture coordinates `uv`.
    #[inline]
    pub fn area_radiance(&self, light: u32, uv: Vec2) -> Rgb {
        match &self.lights[light as usize] {
            Light::Area(a) => a.radiance_at(uv),
            _ => Rgb::BLACK,
        }
    }

    #[inline]
    pub fn background_radiance(&self, dir: Vec3) -> Rgb {
        match self.background.map(|i| &self.lights[i]) {
            Some(Light::Background(b)) => b.le(dir),
            Some(Light::EnvMap(e)) => e.le(dir),
            _ => Rgb::BLACK,
        }
    }

    /// Whether a surface stops `ray` before its end.
    #[inline(always)]
    pub fn occluded(&self, ray: &Ray) -> bool {
        if self.masked {
            return self.occluded_through_masks(ray);
        }
        self.accel.occluded(ray) || self.instances.as_ref().is_some_and(|i| i.occluded(ray))
    }

    /// [`Scene::occluded`] where surfaces may let rays through: the first surface that
    /// stops the ray, if any (out of line, so that the opaque test stays small).
    #[inline(never)]
    fn occluded_through_masks(&self, ray: &Ray) -> bool {
        self.intersect(ray).is_some()
    }

    /// The shadow ray from `si` towards `wi`, to the light point `p` with normal `n` (zero for
    /// a point light) at distance `dist` (infinite for the environment), stopping just short
    /// of the light.
    #[inline]
    pub fn shadow_ray(&self, si: &SurfaceInteraction, wi: Vec3, p: Vec3, n: Vec3, dist: f32) -> Ray {
        let o = si.spawn_origin(wi);
        if dist.is_infinite() {
            return Ray::new(o, wi);
        }
        let target = if n == Vec3::ZERO { p } else { offset_origin(p, n, -wi) };
        Ray::segment(o, target - o, 1.0 - SHADOW_EPS)
    }

    /// The closest surface along `ray` that stops it. (Always inlined: the integrators'
    /// loops are the only callers, and a call here measurably costs.)
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        // the hit is built in place where nothing is masked
        if self.masked {
            self.through_masks(ray)
        } else {
            self.intersect_surface(ray)
        }
    }

    /// The closest surface along `ray` that stops it, past those that let it through: a ray stops at a
    /// point with the probability of its material's opacity there, decided by a hash of the
    /// ray and the point (so the image stays a function of the seed alone); otherwise it
    /// goes on unchanged from just behind the surface. The hit returned keeps `t` along
    /// `ray`.
    #[cold]
    #[inline(never)]
    fn through_masks(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        let mut si = self.intersect_surface(ray)?;
        let mut rest = *ray;
        let mut t0 = 0.0f32;
        // beyond this many layers the ray stops at the next one (against endless loops on
        // coincident surfaces)
        for _ in 0..MAX_LAYERS {
            let material = &self.materials[self.shapes[si.shape as usize].material as usize];
            let opacity = material.opacity_at(self.tex_point(&si));
            if opacity >= 1.0 || (opacity > 0.0 && choice(si.p, rest.d) < opacity) {
                si.t += t0;
                return Some(si);
            }
            let o = si.spawn_origin(rest.d);
            // the parameter of the new origin along the current ray (the offset is tiny)
            let dt = (o - rest.o).dot(rest.d) / rest.d.length_squared();
            t0 += dt;
            rest = Ray { o, d: rest.d, t_min: 0.0, t_max: rest.t_max - dt };
            if rest.t_max.is_nan() || rest.t_max <= 0.0 {
                return None;
            }
            si = self.intersect_surface(&rest)?;
        }
        si.t += t0;
        Some(si)
    }

    /// The closest surface along `ray`, transparent or not.
    #[inline(always)]
    fn intersect_surface(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        let h = self.accel.intersect(ray);
        if let Some(top) = &self.instances {
            let nearer = Ray { t_max: h.map_or(ray.t_max, |h| h.hit.t), ..*ray };
            if let Some(hi) = top.intersect(&nearer) {
                return Some(self.at_instance(top, hi, ray));
            }
        }
        let h = h?;
        let (p, ng, frame, uv, shape) = self.surface(&self.accel, h, ray);
        Some(SurfaceInteraction { p, ng, frame, uv, t: h.hit.t, shape, prim: h.prim })
    }

    /// The surface an instance shows where `ray` hits it: found in the group's space, its
    /// normals carried back by the inverse transpose (as Mitsuba's instances carry them).
    #[inline(never)]
    fn at_instance(&self, top: &Bvh<Instance>, hi: Hit, ray: &Ray) -> SurfaceInteraction {
        let PrimRef::Other(inst) = top.primitive(hi.prim) else { unreachable!("instances are not triangles") };
        let local = inst.local_ray(ray.o, ray.d, ray.t_min, ray.t_max);
        let inner = Hit { prim: hi.hit.inner, hit: crate::geometry::PrimHit { inner: 0, ..hi.hit } };
        let (_, ng, frame, uv, shape) = self.surface(&inst.blas, inner, &local);
        let t = &inst.to_world;
        let ng = t.normal(ng).normalize();
        let ns = t.normal(frame.n).normalize();
        SurfaceInteraction { p: ray.at(hi.hit.t), ng, frame: Frame::from_normal(ns), uv, t: hi.hit.t, shape, prim: hi.prim }
    }

    /// Position, geometric normal, shading frame, texture coordinates and shape of the hit
    /// `h` of `ray` on a primitive of `bvh`.
    #[inline(always)]
    fn surface(&self, bvh: &Bvh<Prim>, h: Hit, ray: &Ray) -> (Vec3, Vec3, Frame, Vec2, u32) {
        let triangle = |t: &Triangle| {
            let (b1, b2) = (h.hit.u, h.hit.v);
            let p = t.point(b1, b2);
            let ng = t.normal_unnormalized().normalize();
            let (uv, ns) = match self.shapes[t.shape as usize].mesh {
                Some(m) => {
                    let s = self.meshes[m as usize].shading(t.index as usize, b1, b2);
                    (s.uv, s.normal)
                }
                // Mitsuba's texture coordinates of a mesh without them: the barycentrics
                None => (Vec2::new(b1, b2), None),
            };
            let info = &self.shapes[t.shape as usize];
            let frame = |n: Vec3| match info.mesh {
                Some(m) if info.tangent_frame => match self.meshes[m as usize].dp_du(t.index as usize) {
                    Some(dp_du) => Frame::from_normal_tangent(n, dp_du),
                    None => Frame::from_normal(n),
                },
                _ => Frame::from_normal(n),
            };
            match ns {
                // keep the geometric normal on the shading normal's side
                Some(ns) => (p, if ng.dot(ns) < 0.0 { -ng } else { ng }, frame(ns), uv, t.shape),
                None => (p, ng, frame(ng), uv, t.shape),
            }
        };
        match bvh.primitive(h.prim) {
            PrimRef::Triangle(t) => triangle(&t),
            PrimRef::Other(Prim::Triangle(t)) => triangle(t),
            PrimRef::Other(Prim::Sphere(s)) => {
                let d = (ray.at(h.hit.t) - s.center).normalize();
                let info = &self.shapes[s.shape as usize];
                let n = if info.flip { -d } else { d };
                let uv = if info.uses_uv { sphere_uv(info.sphere_frame * d) } else { Vec2::ZERO };
                let frame = if info.tangent_frame {
                    // dp/du is the azimuthal tangent about the sphere's local z
                    let l = info.sphere_frame * glam::Vec3::from(d);
                    let dp_du = info.sphere_frame.transpose() * glam::Vec3::new(-l.y, l.x, 0.0);
                    Frame::from_normal_tangent(n, Vec3::from(dp_du))
                } else {
                    Frame::from_normal(n)
                };
                (s.center + d * s.radius, n, frame, uv, s.shape)
            }
            PrimRef::Other(Prim::Cylinder(c)) => {
                let p = ray.at(h.hit.t);
                let d = c.normal(p);
                let info = &self.shapes[c.shape as usize];
                let n = if info.flip { -d } else { d };
                (p, n, Frame::from_normal(n), if info.uses_uv { c.uv(p) } else { Vec2::ZERO }, c.shape)
            }
            // a planar shape's frame is the same everywhere: built with the shape
            PrimRef::Other(Prim::Planar(q)) => {
                let st = Vec2::new(h.hit.u, h.hit.v);
                let info = &self.shapes[q.shape as usize];
                let uv = if info.uses_uv { q.tex_uv(st) } else { Vec2::ZERO };
                let frame = if info.tangent_frame { q.tangent_frame(st) } else { q.frame };
                (q.point(st), q.n, frame, uv, q.shape)
            }
        }
    }

    /// Radius of the bounding sphere of the scene's geometry.
    pub fn radius(&self) -> f32 {
        if self.bounds.is_empty() {
            1.0
        } else {
            0.5 * self.bounds.extent().length()
        }
    }
}
