//! From a scene description to a [`Scene`]: every value is checked here, and every error
//! names the file, the line and the field (`error: FILE:LINE: field: reason`).
//!
//! Each family of objects has its own module, and each kind in it is one entry of a table
//! ([`param::KindDef`]) giving its parameters ([`param::Param`]: name, type and rule,
//! default) and its constructor:
//!
//! - [`film`] reads `[film]`, `[sampler]` and `[camera]`;
//! - [`material`] reads `[materials.NAME]`;
//! - [`shape`] reads `[[shapes]]` and the area emitters on them;
//! - [`light`] reads `[[lights]]` and `background`;
//! - [`transform`] reads `to_world`;
//! - [`param`] holds the table type and the checked reading of parameters by it.
//!
//! This module puts them together: the description from any front end in, a [`Scene`] out.

pub mod film;
pub mod light;
pub mod material;
pub mod param;
pub mod shape;
pub mod texture;
pub mod transform;

use super::desc::{Object, Origin, SceneDesc, Value};
use super::load::xml::XmlOptions;
use super::load::Source;
use super::{builtin, IntegratorSpec, Scene, ShapeInfo};
use crate::accel::{Bvh, Instance};
use crate::bsdf::{Bsdf, Diffuse, Material};
use crate::error::Error;
use crate::geometry::Prim;
use crate::light::{Light, LightSelection, LightSelector};
use crate::math::{Aabb, Rgb, Transform};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// Largest film side accepted.
pub const MAX_RESOLUTION: i64 = 16384;
/// The largest side of a texture image, in pixels.
pub const MAX_TEXTURE_SIDE: i64 = 32768;
/// Largest number of triangles in one scene.
pub const MAX_TRIANGLES: usize = 64 << 20;

/// Where a scene comes from: a file path or a built-in name.
#[derive(Clone, Debug)]
pub enum SceneSource {
    File(std::path::PathBuf),
    Builtin(&'static str),
}

impl SceneSource {
    /// `arg` names a built-in scene unless it is an existing path or looks like a file name.
    pub fn resolve(arg: &str) -> Result<Self, Error> {
        let p = Path::new(arg);
        if p.exists() || arg.ends_with(".toml") || arg.ends_with(".xml") || arg.contains('/') {
            return Ok(SceneSource::File(p.to_path_buf()));
        }
        match builtin::find(arg) {
            Some(b) => Ok(SceneSource::Builtin(b.name)),
            None => {
                Err(Error::Invalid(format!("{arg}: scene: no such file or built-in scene; built-ins: {}", builtin::names().join(", "))))
            }
        }
    }

    pub fn source(&self) -> Result<Source, Error> {
        match self {
            SceneSource::File(p) => Source::from_file(p),
            SceneSource::Builtin(name) => {
                let b = builtin::find(name).expect("resolved built-in");
                Ok(Source { name: format!("builtin:{}", b.name), text: b.toml.to_string(), dir: std::path::PathBuf::from(".") })
            }
        }
    }
}

/// Loads and builds a scene from a file or built-in.
pub fn load_scene(src: &SceneSource) -> Result<Scene, Error> {
    load_scene_within(src, None)
}

/// [`load_scene`], refusing any OBJ mesh whose memory exceeds `max_memory` bytes (`None`: the
/// memory available), before the mesh is parsed.
pub fn load_scene_within(src: &SceneSource, max_memory: Option<u64>) -> Result<Scene, Error> {
    load_scene_with(src, &LoadOptions { max_memory, ..LoadOptions::default() })
}

/// What a caller may change about a scene as it is loaded.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// Memory an OBJ mesh may take (`None`: the memory available); see [`load_scene_within`].
    pub max_memory: Option<u64>,
    /// Film width and height instead of the file's `[film]` (each in `1..=MAX_RESOLUTION`;
    /// the camera keeps its field of view on its `fov_axis`; a crop window is dropped and
    /// the whole film rendered).
    pub film_size: Option<(u32, u32)>,
    /// How a Mitsuba XML scene is read (`-D`, `--lenient`).
    pub xml: XmlOptions,
}

/// [`load_scene`] with [`LoadOptions`].
pub fn load_scene_with(src: &SceneSource, opt: &LoadOptions) -> Result<Scene, Error> {
    let source = src.source()?;
    let desc = source.parse_with(&opt.xml)?;
    build(desc, &source, opt)
}

/// Parses and builds the scene in `source`.
pub fn build_scene(source: &Source) -> Result<Scene, Error> {
    let desc = source.parse_with(&XmlOptions::default())?;
    build(desc, source, &LoadOptions::default())
}

/// The description `d` of the scene in `src`, built.
pub fn build(d: SceneDesc, src: &Source, opt: &LoadOptions) -> Result<Scene, Error> {
    let mut spec = film::film(d.film.as_ref())?;
    if let Some((w, h)) = opt.film_size {
        let ok = |x: u32| (1..=MAX_RESOLUTION).contains(&(x as i64));
        if !(ok(w) && ok(h)) {
            return Err(Error::Invalid(format!("film size: must be in 1..={MAX_RESOLUTION} on each side, got {w}x{h}")));
        }
        // another size renders the whole of it: a crop window is of the file's size
        spec = film::FilmSpec { width: w, height: h, crop: [0, 0, w, h], ..spec };
    }
    let camera = film::camera(&d.camera, spec.width, spec.height)?;
    let [crop_x, crop_y, width, height] = spec.crop;
    let film::SamplerSpec { kind: sampler, spp, adaptive } = film::sampler(d.sampler.as_ref(), spec.filter.is_box())?;
    let integrator = d.integrator.as_ref().map(integrator).transpose()?;

    let mut materials = Vec::with_capacity(d.materials.len() + 1);
    let mut by_name: BTreeMap<&str, u32> = BTreeMap::new();
    let mut textures = texture::TexCx::new(src.dir.clone(), opt.max_memory, d.files.clone());
    // whether each material reads mesh attributes (then built again for each of its shapes)
    let mut deferred = Vec::with_capacity(d.materials.len() + 1);
    for m in &d.materials {
        by_name.insert(m.id.as_deref().unwrap_or_default(), materials.len() as u32);
        textures.attributes = texture::AttributeSource::Deferred { used: false };
        materials.push(material::material(m, &mut textures)?);
        deferred.push(matches!(textures.attributes, texture::AttributeSource::Deferred { used: true }));
    }
    textures.attributes = texture::AttributeSource::Refused;
    deferred.push(false);
    let default_material = materials.len() as u32;
    materials.push(Material::constant(Bsdf::Diffuse(Diffuse { reflectance: Rgb::splat(0.5) })));

    let mut prims = PrimList::default();
    let mut b = Shapes {
        shapes: Vec::with_capacity(d.shapes.len()),
        meshes: Vec::new(),
        lights: Vec::new(),
        geo: shape::Geo {
            dir: src.dir.clone(),
            max_memory: opt.max_memory,
            files: std::mem::take(&mut textures.files),
            to_world: crate::math::Transform::IDENTITY,
            flip: false,
            shape: 0,
        },
        by_name: &by_name,
        default_material,
        material_descs: &d.materials,
        deferred,
        materials,
        textures,
    };
    // instances wait for their groups: (group name, placement, the instance's arguments' place)
    let mut pending = Vec::new();
    for obj in &d.shapes {
        if let Some(inst) = b.add(obj, &mut prims, false)? {
            pending.push(inst);
        }
    }
    // each group's shapes into a BVH of their own, shared by its instances
    let mut groups: BTreeMap<&str, (u32, Arc<Bvh<Prim>>)> = BTreeMap::new();
    for (gi, g) in d.groups.iter().enumerate() {
        let name = g.id.as_deref().unwrap_or_default();
        let list = match g.param("shapes").map(|p| (&p.value, &p.origin)) {
            Some((Value::List(items), at)) => items.iter().enumerate().map(|(j, it)| (j, it, at)).collect::<Vec<_>>(),
            Some((v, at)) => return Err(at.error(format!("invalid type: {}, expected an array of shape tables", v.describe()))),
            None => return Err(g.origin.error("a shape group needs `shapes`")),
        };
        let mut group_prims = PrimList::default();
        for (j, it, at) in list {
            let Value::Table(t) = &it.value else { return Err(param::element(at, j, it).error("expected a shape table")) };
            let obj = Object::from_entries(t.clone(), param::element(at, j, it))?;
            b.add(&obj, &mut group_prims, true)?;
        }
        if group_prims.len == 0 {
            return Err(g.origin.error(format!("shape group `{name}` has no shapes")));
        }
        groups.insert(name, (gi as u32, Arc::new(Bvh::build_parts(group_prims.parts(&b.meshes)))));
    }
    let mut instances = Vec::with_capacity(pending.len());
    for (name, to_world, at) in pending {
        let Some((gi, blas)) = groups.get(name.as_str()) else {
            let known: Vec<&str> = groups.keys().copied().collect();
            let known = if known.is_empty() { "none".into() } else { known.join(", ") };
            return Err(at.error(format!("unknown shape group `{name}`; defined: {known}")));
        };
        instances.push(Instance::new(blas.clone(), *gi, to_world));
    }
    if instances.len() > MAX_TRIANGLES {
        return Err(Error::Invalid(format!("the scene has more than {MAX_TRIANGLES} instances")));
    }
    let Shapes { shapes, meshes, mut lights, geo, mut textures, mut materials, deferred, .. } = b;
    // a material that reads mesh attributes was built again for each of its shapes: the
    // stand-in built from its description alone is no shape's, and keeps no textures
    for (m, _) in materials.iter_mut().zip(&deferred).filter(|(_, &d)| d) {
        *m = Material::constant(m.bsdf);
    }
    for l in &d.lights {
        lights.push(light::light(l, &mut textures)?);
    }
    let mut geo = geo;
    geo.files.extend(textures.files);
    let mut files = light::Files { dir: src.dir.clone(), read: std::mem::take(&mut geo.files) };
    let background = match &d.background {
        Some(b) => light::background(b, &mut files)?.map(|l| {
            lights.push(l);
            lights.len() - 1
        }),
        None => None,
    };

    let mut bounds = prims.bounds(&meshes);
    for i in &instances {
        bounds = bounds.union(&i.bounds);
    }
    let radius = if bounds.is_empty() { 1.0 } else { 0.5 * bounds.extent().length() };
    // a directional light aims its shadow rays beyond the scene's bounding sphere
    let center = if bounds.is_empty() { crate::math::Vec3::ZERO } else { bounds.center() };
    for l in &mut lights {
        if let Light::Directional(d) = l {
            (d.center, d.radius) = (center, radius.max(1e-4) * (1.0 + 1e-4));
        }
    }
    let selectors =
        [LightSelector::new(&lights, LightSelection::Uniform, radius), LightSelector::new(&lights, LightSelection::Power, radius)];
    let accel = Bvh::build_parts(prims.parts(&meshes));
    let instances = (!instances.is_empty()).then(|| Bvh::build(instances));
    let masked = materials.iter().any(|m| m.opacity.is_some());
    // eight bytes per word, folded in place (no copy of the text)
    let source_hash = src.text.as_bytes().chunks(8).fold(src.text.len() as u64, |h, c| {
        let mut w = [0u8; 8];
        w[..c.len()].copy_from_slice(c);
        crate::sampling::rng::hash_words(&[h, u64::from_le_bytes(w)])
    });
    Ok(Scene {
        name: d.name.clone().unwrap_or_else(|| src.name.clone()),
        camera,
        width,
        height,
        crop_offset: (crop_x, crop_y),
        full_size: (spec.width, spec.height),
        filter: spec.filter,
        alpha: spec.alpha,
        accel,
        instances,
        shapes,
        meshes,
        materials,
        lights,
        background,
        masked,
        selectors,
        bounds,
        integrator,
        sampler,
        spp,
        adaptive,
        source_hash,
        files: files.read,
        warnings: d.warnings.clone(),
    })
}

/// The primitives of the scene or of a shape group, in the order of their shapes: those
/// given whole, and the meshes (by their place in [`Shapes::meshes`]) whose triangles the
/// BVH build reads from the mesh itself.
#[derive(Default)]
struct PrimList {
    parts: Vec<ListPart>,
    /// Primitives in all.
    len: usize,
}

enum ListPart {
    Prims(Vec<Prim>),
    /// The triangles of mesh `mesh` (`mesh.triangle(i, shape)`).
    Mesh {
        mesh: usize,
        shape: u32,
    },
}

impl PrimList {
    fn push(&mut self, prims: Vec<Prim>) {
        if prims.is_empty() {
            return;
        }
        self.len += prims.len();
        match self.parts.last_mut() {
            Some(ListPart::Prims(v)) => v.extend(prims),
            _ => self.parts.push(ListPart::Prims(prims)),
        }
    }

    fn push_mesh(&mut self, mesh: usize, shape: u32, triangles: usize) {
        if triangles > 0 {
            self.len += triangles;
            self.parts.push(ListPart::Mesh { mesh, shape });
        }
    }

    /// The parts of a BVH build, with the meshes in `meshes`.
    fn parts(self, meshes: &[crate::geometry::Mesh]) -> Vec<crate::accel::Part<'_, Prim>> {
        use crate::accel::Part;
        self.parts
            .into_iter()
            .map(|p| match p {
                ListPart::Prims(v) => Part::Prims(v),
                ListPart::Mesh { mesh, shape } => Part::Mesh { mesh: &meshes[mesh], shape },
            })
            .collect()
    }

    /// The union of the primitives' boxes, taken in order.
    fn bounds(&self, meshes: &[crate::geometry::Mesh]) -> Aabb {
        use crate::geometry::Primitive;
        let mut bounds = Aabb::EMPTY;
        for p in &self.parts {
            match p {
                ListPart::Prims(v) => v.iter().for_each(|p| bounds = bounds.union(&p.bounds())),
                ListPart::Mesh { mesh, shape } => {
                    let m = &meshes[*mesh];
                    (0..m.indices.len()).for_each(|i| bounds = bounds.union(&m.triangle(i, *shape).bounds()));
                }
            }
        }
        bounds
    }
}

/// The shapes built so far and what they refer to.
struct Shapes<'a> {
    shapes: Vec<ShapeInfo>,
    meshes: Vec<crate::geometry::Mesh>,
    lights: Vec<Light>,
    geo: shape::Geo,
    by_name: &'a BTreeMap<&'a str, u32>,
    default_material: u32,
    /// The materials: those of the description, in order, then the default one, then those
    /// built for a shape.
    materials: Vec<Material>,
    /// The description's materials.
    material_descs: &'a [Object],
    /// By material of the description: whether it reads mesh attributes, so that each shape
    /// that uses it gets it built again for its mesh.
    deferred: Vec<bool>,
    /// For textured emitters (the materials' textures are built before the shapes).
    textures: texture::TexCx,
}

impl Shapes<'_> {
    /// Material `k` of the description, which reads mesh attributes, built for the shape
    /// of arguments `a` and geometry `g`: its index.
    fn material_for(&mut self, k: u32, a: &param::Args, g: &shape::Geometry, in_group: bool) -> Result<u32, Error> {
        let name = self.material_descs[k as usize].id.as_deref().unwrap_or_default();
        if in_group {
            return a.err("material", format!("material `{name}` reads mesh attributes, which a shape in a shape group cannot give"));
        }
        if g.mesh.is_none() {
            return a.err("material", format!("material `{name}` reads mesh attributes, which only a mesh has (ply, serialized)"));
        }
        let shown = a.str("file").map_or_else(|| "the mesh".to_string(), |f| format!("the mesh `{f}`"));
        self.textures.attributes = texture::AttributeSource::Mesh { attributes: g.attributes.clone(), shown };
        let m = material::material(&self.material_descs[k as usize], &mut self.textures);
        self.textures.attributes = texture::AttributeSource::Refused;
        self.materials.push(m?);
        Ok(self.materials.len() as u32 - 1)
    }

    /// Builds the shape `obj` into `prims` (and its info, mesh and emitter beside the
    /// others); an instance is returned instead, to be placed once the groups are built.
    /// `in_group`: the shape belongs to a shape group, which may hold neither emitters nor
    /// instances (as in Mitsuba).
    fn add(&mut self, obj: &Object, prims: &mut PrimList, in_group: bool) -> Result<Option<(String, Transform, Origin)>, Error> {
        let i = self.shapes.len();
        self.geo.shape = i as u32;
        let (a, g) = shape::shape(obj, &mut self.geo)?;
        if let Some(group) = g.instance {
            if in_group {
                return Err(obj.origin.error("a shape group cannot hold an instance"));
            }
            for k in ["material", "emitter"] {
                if a.given(k).is_some() {
                    return a.err(k, "an instance takes its materials from its group's shapes and cannot emit");
                }
            }
            let to_world = self.geo.to_world;
            if to_world.determinant().abs() < 1e-12 || !to_world.inv.is_finite() {
                return a.err("to_world", "an instance's transform must be invertible");
            }
            // a placeholder keeps shape indices those of the description
            self.shapes.push(ShapeInfo {
                name: a.str("name").map_or_else(|| format!("shape{i}"), str::to_string),
                material: self.default_material,
                light: None,
                mesh: None,
                sphere_frame: glam::Mat3::IDENTITY,
                uses_uv: false,
                flip: false,
                tangent_frame: false,
                in_group: false,
                attributes: false,
            });
            return Ok(Some((group, to_world, a.origin("group"))));
        }
        let material = match a.str("material") {
            None => self.default_material,
            Some(m) => match self.by_name.get(m) {
                Some(&k) => k,
                None => {
                    let known: Vec<&str> = self.by_name.keys().copied().collect();
                    let known = if known.is_empty() { "none".into() } else { known.join(", ") };
                    return a.err("material", format!("unknown material `{m}`; defined: {known}"));
                }
            },
        };
        let material = if self.deferred.get(material as usize).copied().unwrap_or(false) {
            self.material_for(material, &a, &g, in_group)?
        } else {
            material
        };
        let mut info = ShapeInfo {
            name: a.str("name").map_or_else(|| format!("shape{i}"), str::to_string),
            material,
            light: None,
            mesh: None,
            sphere_frame: match g.area {
                // the rotation of the transform: its linear part over the (uniform) scale
                crate::light::AreaShape::Sphere(_) => {
                    let l = glam::Mat3::from_mat4(self.geo.to_world.m);
                    (l * (1.0 / l.x_axis.length())).transpose()
                }
                _ => glam::Mat3::IDENTITY,
            },
            uses_uv: self.materials[material as usize].is_textured(),
            flip: g.flip_at_hit,
            tangent_frame: self.materials[material as usize].needs_tangent_frame(),
            in_group,
            attributes: self.materials[material as usize].reads_attributes(),
        };
        prims.push(g.prims);
        if a.given("emitter").is_some() && self.materials[material as usize].opacity.is_some() {
            return a.err("material", "an emitter's material must be opaque (not a mask or null)");
        }
        let emitter = match a.object("emitter") {
            Some(e) if in_group => {
                return Err(e.origin.error("a shape in a shape group cannot emit (instanced emitters are not supported, as in Mitsuba)"))
            }
            Some(e) => {
                let area = match &g.mesh {
                    Some(m) => shape::mesh_area(m, self.geo.shape),
                    None => g.area,
                };
                let mut host = shape::Host { area: Some(area), shape: self.geo.shape, flip: info.flip };
                let mut light = shape::emitter(e, &mut host)?;
                if let Some(p) = e.param("radiance").filter(|p| matches!(p.value, Value::Table(_))) {
                    let Value::Table(t) = &p.value else { unreachable!() };
                    let texture = texture::texture(&Object::from_entries(t.clone(), p.origin.clone())?, &mut self.textures)?;
                    let (lo, _) = texture.range();
                    if lo < 0.0 {
                        return Err(p
                            .origin
                            .error(format!("a {} texture with values down to {lo}; radiance must not be negative", texture.kind())));
                    }
                    // the corners' texture coordinates of each emitting triangle, by its index
                    let triangle_uvs = match (&light.shape, g.mesh.as_ref().and_then(|m| m.uvs.as_ref().map(|uv| (m, uv)))) {
                        (crate::light::AreaShape::Mesh { triangles, .. }, Some((m, uv))) => {
                            Some(triangles.iter().map(|t| m.indices[t.index as usize].map(|k| uv[k as usize])).collect())
                        }
                        _ => None,
                    };
                    info.uses_uv = true;
                    light.radiance = texture.max_rgb();
                    light.texture =
                        Some(Box::new(crate::light::RadianceTexture { texture, sphere_frame: info.sphere_frame, triangle_uvs }));
                }
                Some(light)
            }
            None => None,
        };
        if let Some(m) = g.mesh {
            if m.normals.is_some() || (m.uvs.is_some() && info.uses_uv) || info.attributes {
                info.mesh = Some(self.meshes.len() as u32);
            }
            prims.push_mesh(self.meshes.len(), self.geo.shape, m.indices.len());
            self.meshes.push(m);
        }
        if let Some(light) = emitter {
            info.light = Some(self.lights.len() as u32);
            self.lights.push(Light::Area(light));
        }
        self.shapes.push(info);
        if prims.len > MAX_TRIANGLES {
            return Err(obj.origin.error(format!("the scene has more than {MAX_TRIANGLES} primitives")));
        }
        Ok(None)
    }
}

/// The `[integrator]` object as data, with the place of each entry in the order written,
/// so that the integrator, when built, can name the line of the one at fault.
fn integrator(obj: &Object) -> Result<IntegratorSpec, Error> {
    let at = |line: u32| format!("{}:{line}", obj.origin.file);
    let mut entries: Vec<(&str, toml::Value, u32)> =
        obj.params.iter().map(|p| (p.name.as_str(), to_toml(&p.value), p.origin.line)).collect();
    if let Some(k) = &obj.kind {
        entries.push(("type", toml::Value::String(k.name.clone()), k.origin.line));
    }
    entries.sort_by_key(|e| e.2);
    let origins = entries.iter().map(|(k, _, line)| (k.to_string(), at(*line))).collect();
    let table = entries.into_iter().map(|(k, v, _)| (k.to_string(), v)).collect();
    IntegratorSpec::from_table(table, at(obj.origin.line), origins)
}

/// A description value as the TOML value the integrators' options are read from.
fn to_toml(v: &Value) -> toml::Value {
    match v {
        Value::Bool(b) => toml::Value::Boolean(*b),
        Value::Int(i) => toml::Value::Integer(*i),
        Value::Float(f) => toml::Value::Float(*f),
        Value::Str(s) | Value::Ref(s) => toml::Value::String(s.clone()),
        Value::List(l) => toml::Value::Array(l.iter().map(|i| to_toml(&i.value)).collect()),
        Value::Table(t) => toml::Value::Table(t.iter().map(|(k, i)| (k.clone(), to_toml(&i.value))).collect()),
    }
}
