//! From a scene description to a [`Scene`]: every value is checked here, and every error
//! names the file, the line and the field (`error: FILE:LINE: field: reason`).

use super::desc::{SceneDesc, ShapeDesc, ToWorldDesc};
use super::load::{obj::load_obj_within, Source};
use super::{builtin, IntegratorSpec, Scene, ShapeInfo};
use crate::accel::Bvh;
use crate::bsdf::{Bsdf, Dielectric, Diffuse, Mirror, Phong, RoughConductor};
use crate::camera::{FovAxis, Pinhole};
use crate::error::Error;
use crate::geometry::{Mesh, Planar, PlanarKind, Prim, Sphere};
use crate::light::{AreaLight, AreaShape, ConstantBackground, EnvMap, Light, LightSelection, LightSelector, PointLight};
use crate::math::{Aabb, Rgb, Transform, Vec3};
use crate::sampling::{Distribution1D, SamplerKind, MAX_SPP};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use toml::{Spanned, Table, Value};

/// Largest film side accepted.
pub const MAX_RESOLUTION: i64 = 16384;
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
        if p.exists() || arg.ends_with(".toml") || arg.contains('/') {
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
#[derive(Clone, Copy, Debug, Default)]
pub struct LoadOptions {
    /// Memory an OBJ mesh may take (`None`: the memory available); see [`load_scene_within`].
    pub max_memory: Option<u64>,
    /// Film width and height instead of the file's `[film]` (each in `1..=MAX_RESOLUTION`;
    /// the camera keeps its field of view on its `fov_axis`).
    pub film_size: Option<(u32, u32)>,
}

/// [`load_scene`] with [`LoadOptions`].
pub fn load_scene_with(src: &SceneSource, opt: &LoadOptions) -> Result<Scene, Error> {
    let source = src.source()?;
    let desc = source.parse()?;
    Builder { src: &source, opt: *opt, files: Default::default() }.build(desc)
}

/// Parses and builds the scene in `source`.
pub fn build_scene(source: &Source) -> Result<Scene, Error> {
    let desc = source.parse()?;
    Builder { src: source, opt: LoadOptions::default(), files: Default::default() }.build(desc)
}

struct Builder<'a> {
    src: &'a Source,
    opt: LoadOptions,
    /// The files read besides the scene text, in the order read.
    files: std::cell::RefCell<Vec<std::path::PathBuf>>,
}

fn num(v: &Value) -> Option<f32> {
    match v {
        Value::Float(f) => Some(*f as f32),
        Value::Integer(i) => Some(*i as f32),
        _ => None,
    }
}

fn vec3_of(v: &Value) -> Option<Vec3> {
    match v {
        Value::Array(a) if a.len() == 3 => Some(Vec3::new(num(&a[0])?, num(&a[1])?, num(&a[2])?)),
        _ => None,
    }
}

impl Builder<'_> {
    fn err<T>(&self, span: std::ops::Range<usize>, field: impl Into<String>, reason: impl Into<String>) -> Result<T, Error> {
        Err(Error::scene(&self.src.name, self.src.line_of_span(&span), field, reason))
    }

    /// Refuses the first parameter given (`Some(span)`) that `kind` does not take, naming
    /// `field.key` and the parameters `kind` allows.
    fn only_params(
        &self,
        field: &str,
        kind: &str,
        allowed: &[&str],
        given: impl IntoIterator<Item = (&'static str, Option<std::ops::Range<usize>>)>,
    ) -> Result<(), Error> {
        for (k, sp) in given {
            if let (Some(sp), false) = (sp, allowed.contains(&k)) {
                let list = if allowed.is_empty() { String::new() } else { format!("; allowed: {}", allowed.join(", ")) };
                return self.err(sp, format!("{field}.{k}"), format!("not a parameter of `{kind}`{list}"));
            }
        }
        Ok(())
    }

    fn finite3(&self, v: &Spanned<[f32; 3]>, field: &str) -> Result<Vec3, Error> {
        let a = *v.get_ref();
        if a.iter().any(|x| !x.is_finite()) {
            return self.err(v.span(), field, format!("must be finite, got {a:?}"));
        }
        Ok(Vec3::from_array(a))
    }

    /// An RGB value: one number or three; finite, non-negative, and at most `max` if given.
    fn rgb(&self, v: &Spanned<Value>, field: &str, max: Option<f32>) -> Result<Rgb, Error> {
        let c = match v.get_ref() {
            x @ (Value::Float(_) | Value::Integer(_)) => Rgb::splat(num(x).unwrap_or(f32::NAN)),
            Value::Array(a) if a.len() == 3 && a.iter().all(|x| num(x).is_some()) => {
                Rgb::new(num(&a[0]).unwrap_or(0.0), num(&a[1]).unwrap_or(0.0), num(&a[2]).unwrap_or(0.0))
            }
            other => return self.err(v.span(), field, format!("expected an RGB colour (a number or [r, g, b]), got {}", other.type_str())),
        };
        for x in c.to_array() {
            if !x.is_finite() || x < 0.0 {
                return self.err(v.span(), field, format!("must be finite and non-negative, got {:?}", c.to_array()));
            }
            if let Some(m) = max {
                if x > m {
                    return self.err(v.span(), field, format!("must be at most {m}, got {:?}", c.to_array()));
                }
            }
        }
        Ok(c)
    }

    /// `to_world`: a 4x4 row-major matrix or a list of steps, applied last first. A bad row
    /// or step is reported at its own line.
    fn transform(&self, v: &Spanned<ToWorldDesc>, field: &str) -> Result<Transform, Error> {
        let span = v.span();
        let arr = &v.get_ref().0;
        let is_matrix = !arr.is_empty() && arr.iter().all(|r| matches!(r.get_ref(), Value::Array(_)));
        if is_matrix {
            let mut rows = [[0f32; 4]; 4];
            if arr.len() != 4 {
                return self.err(span, field, format!("a matrix needs 4 rows, got {}", arr.len()));
            }
            for (i, r) in arr.iter().enumerate() {
                let nums = r.get_ref().as_array().map(|r| r.iter().map(num).collect::<Option<Vec<f32>>>());
                match nums {
                    Some(Some(n)) if n.len() == 4 => rows[i].copy_from_slice(&n),
                    _ => return self.err(r.span(), field, format!("row {i} must be 4 numbers")),
                }
            }
            return Transform::from_rows(rows)
                .map_or_else(|| self.err(span, field, "singular, non-finite or non-affine matrix (last row must be [0, 0, 0, 1])"), Ok);
        }
        let mut t = Transform::IDENTITY;
        for (i, step) in arr.iter().enumerate() {
            let bad = |why: String| self.err(step.span(), format!("{field}[{i}]"), why);
            let step = step.get_ref();
            let Some(tab) = step.as_table() else { return bad("expected a table such as { translate = [x, y, z] }".into()) };
            if tab.len() != 1 {
                return bad(format!("a step has exactly one of translate, rotate, scale; got {} keys", tab.len()));
            }
            let (k, val) = tab.iter().next().expect("one key");
            let s = match k.as_str() {
                "translate" => match vec3_of(val).filter(|v| v.is_finite()) {
                    Some(v) => Transform::translate(v),
                    None => return bad("translate needs [x, y, z] (finite numbers)".into()),
                },
                "rotate" => {
                    let axis = val.get("axis").and_then(vec3_of);
                    let angle = val.get("angle").and_then(num);
                    let extra = val.as_table().map(|t| t.keys().find(|k| *k != "axis" && *k != "angle").cloned()).unwrap_or(None);
                    if let Some(x) = extra {
                        return bad(format!("rotate: unknown key `{x}`; allowed: axis, angle"));
                    }
                    match (axis, angle) {
                        (Some(a), Some(g)) if a.is_finite() && g.is_finite() => match Transform::rotate(a, g) {
                            Some(r) => r,
                            None => return bad("rotate: the axis must not be zero".into()),
                        },
                        _ => return bad("rotate needs { axis = [x, y, z], angle = degrees }".into()),
                    }
                }
                "scale" => {
                    let s = match val {
                        Value::Array(_) => vec3_of(val),
                        x => num(x).map(Vec3::splat),
                    };
                    match s.and_then(Transform::scale) {
                        Some(s) => s,
                        None => return bad("scale needs a non-zero finite number or [x, y, z]".into()),
                    }
                }
                other => return bad(format!("unknown step `{other}`; allowed: translate, rotate, scale")),
            };
            t = t.then_after(&s);
        }
        // the product of valid steps can still be numerically singular
        Transform::from_matrix(t.m).map_or_else(|| self.err(span, field, "the steps give a singular transform"), Ok)
    }

    fn build(&self, d: SceneDesc) -> Result<Scene, Error> {
        // film
        let (width, height) = match &d.film {
            Some(f) => {
                let f = f.get_ref();
                for (v, name) in [(&f.width, "film.width"), (&f.height, "film.height")] {
                    let x = *v.get_ref();
                    if !(1..=MAX_RESOLUTION).contains(&x) {
                        return self.err(v.span(), name, format!("must be in 1..={MAX_RESOLUTION}, got {x}"));
                    }
                }
                if let Some(flt) = &f.filter {
                    if flt.get_ref() != "box" {
                        return self.err(flt.span(), "film.filter", format!("unknown filter `{}`; allowed: box", flt.get_ref()));
                    }
                }
                (*f.width.get_ref() as u32, *f.height.get_ref() as u32)
            }
            None => (256, 256),
        };
        let (width, height) = match self.opt.film_size {
            Some((w, h)) => {
                let ok = |x: u32| (1..=MAX_RESOLUTION).contains(&(x as i64));
                if !(ok(w) && ok(h)) {
                    return Err(Error::Invalid(format!("film size: must be in 1..={MAX_RESOLUTION} on each side, got {w}x{h}")));
                }
                (w, h)
            }
            None => (width, height),
        };
        let camera = self.camera(&d, width, height)?;

        // sampler
        let (sampler, spp) = match &d.sampler {
            Some(s) => {
                let s = s.get_ref();
                let kind = match &s.kind {
                    None => SamplerKind::Independent,
                    Some(k) => match SamplerKind::from_name(k.get_ref()) {
                        Some(kind) => kind,
                        None => {
                            return self.err(
                                k.span(),
                                "sampler.type",
                                format!("unknown sampler `{}`; allowed: {}", k.get_ref(), SamplerKind::NAMES.join(", ")),
                            )
                        }
                    },
                };
                let spp = match &s.spp {
                    Some(v) => {
                        let x = *v.get_ref();
                        if !(1..=MAX_SPP as i64).contains(&x) {
                            return self.err(v.span(), "sampler.spp", format!("must be in 1..={}, got {x}", MAX_SPP));
                        }
                        let root = (x as f64).sqrt().round() as i64;
                        if kind == SamplerKind::Stratified && root * root != x {
                            return self.err(
                                v.span(),
                                "sampler.spp",
                                format!("the stratified sampler needs a square number of samples (1, 4, 9, 16, …), got {x}"),
                            );
                        }
                        x as u32
                    }
                    None => 64,
                };
                (kind, spp)
            }
            None => (SamplerKind::Independent, 64),
        };

        // integrator
        let integrator = match &d.integrator {
            Some(t) => Some(self.integrator(t)?),
            None => None,
        };

        // materials
        let mut materials = Vec::new();
        let mut by_name: HashMap<&str, u32> = HashMap::new();
        for (name, m) in &d.materials {
            let field = format!("materials.{name}");
            let md = m.get_ref();
            let kind = md.kind.get_ref().as_str();
            // which parameters each type takes
            let allowed: &[&str] = match kind {
                "diffuse" | "mirror" => &["reflectance"],
                "phong" => &["kd", "ks", "exponent"],
                "dielectric" => &["int_ior", "ext_ior", "specular_reflectance", "specular_transmittance"],
                "roughconductor" => &["alpha", "specular_reflectance"],
                other => {
                    return self.err(
                        md.kind.span(),
                        format!("{field}.type"),
                        format!("unknown material `{other}`; allowed: {}", Bsdf::NAMES.join(", ")),
                    )
                }
            };
            let given: [(&str, Option<std::ops::Range<usize>>); 9] = [
                ("reflectance", md.reflectance.as_ref().map(|v| v.span())),
                ("kd", md.kd.as_ref().map(|v| v.span())),
                ("ks", md.ks.as_ref().map(|v| v.span())),
                ("exponent", md.exponent.as_ref().map(|v| v.span())),
                ("int_ior", md.int_ior.as_ref().map(|v| v.span())),
                ("ext_ior", md.ext_ior.as_ref().map(|v| v.span())),
                ("specular_reflectance", md.specular_reflectance.as_ref().map(|v| v.span())),
                ("specular_transmittance", md.specular_transmittance.as_ref().map(|v| v.span())),
                ("alpha", md.alpha.as_ref().map(|v| v.span())),
            ];
            self.only_params(&field, kind, allowed, given)?;
            // a reflectance-like colour: each channel in [0, 1]
            let colour = |v: &Option<Spanned<Value>>, key: &str, default: f32| -> Result<Rgb, Error> {
                match v {
                    Some(v) => self.rgb(v, &format!("{field}.{key}"), Some(1.0)),
                    None => Ok(Rgb::splat(default)),
                }
            };
            // a number, checked by `ok` (`rule` says what it requires)
            let number = |v: &Option<Spanned<f32>>, key: &str, default: f32, ok: fn(f32) -> bool, rule: &str| -> Result<f32, Error> {
                match v {
                    Some(v) if ok(*v.get_ref()) => Ok(*v.get_ref()),
                    Some(v) => self.err(v.span(), format!("{field}.{key}"), format!("{rule}, got {}", v.get_ref())),
                    None => Ok(default),
                }
            };
            let positive = |x: f32| x.is_finite() && x > 0.0;
            const POSITIVE: &str = "must be a positive finite number";
            let bsdf = match kind {
                "diffuse" => Bsdf::Diffuse(Diffuse { reflectance: colour(&md.reflectance, "reflectance", 0.5)? }),
                "phong" => {
                    let kd = colour(&md.kd, "kd", 0.5)?;
                    let ks = colour(&md.ks, "ks", 0.2)?;
                    let exponent = number(&md.exponent, "exponent", 30.0, positive, POSITIVE)?;
                    let sum = kd + ks;
                    // a little slack for decimal inputs such as 0.7 + 0.3, inexact in binary
                    if sum.max_component() > 1.0 + 1e-6 {
                        let (at, key) = match (&md.ks, &md.kd) {
                            (Some(v), _) => (v.span(), "ks"),
                            (None, Some(v)) => (v.span(), "kd"),
                            (None, None) => (m.span(), "ks"),
                        };
                        return self.err(
                            at,
                            format!("{field}.{key}"),
                            format!("kd + ks must be at most 1 in every channel (energy conservation), got kd + ks = {:?}", sum.to_array()),
                        );
                    }
                    Bsdf::Phong(Phong { kd, ks, exponent })
                }
                "mirror" => Bsdf::Mirror(Mirror { reflectance: colour(&md.reflectance, "reflectance", 1.0)? }),
                "dielectric" => Bsdf::Dielectric(Dielectric {
                    int_ior: number(&md.int_ior, "int_ior", 1.5, positive, POSITIVE)?,
                    ext_ior: number(&md.ext_ior, "ext_ior", 1.0, positive, POSITIVE)?,
                    specular_reflectance: colour(&md.specular_reflectance, "specular_reflectance", 1.0)?,
                    specular_transmittance: colour(&md.specular_transmittance, "specular_transmittance", 1.0)?,
                }),
                "roughconductor" => Bsdf::RoughConductor(RoughConductor {
                    alpha: number(&md.alpha, "alpha", 0.1, |a| (1e-4..=1.0).contains(&a), "must be in [0.0001, 1]")?,
                    specular_reflectance: colour(&md.specular_reflectance, "specular_reflectance", 1.0)?,
                }),
                _ => unreachable!("checked above"),
            };
            by_name.insert(name.as_str(), materials.len() as u32);
            materials.push(bsdf);
        }
        let default_material = materials.len() as u32;
        materials.push(Bsdf::Diffuse(Diffuse { reflectance: Rgb::splat(0.5) }));

        // shapes
        let mut prims: Vec<Prim> = Vec::new();
        let mut shapes = Vec::new();
        let mut meshes = Vec::new();
        let mut lights = Vec::new();
        for (i, s) in d.shapes.iter().enumerate() {
            let field = format!("shapes[{i}]");
            let sd = s.get_ref();
            let material = match &sd.material {
                Some(m) => match by_name.get(m.get_ref().as_str()) {
                    Some(&k) => k,
                    None => {
                        let mut known: Vec<&str> = by_name.keys().copied().collect();
                        known.sort();
                        return self.err(
                            m.span(),
                            format!("{field}.material"),
                            format!(
                                "unknown material `{}`; defined: {}",
                                m.get_ref(),
                                if known.is_empty() { "none".into() } else { known.join(", ") }
                            ),
                        );
                    }
                },
                None => default_material,
            };
            let shape_index = shapes.len() as u32;
            let area_shape = self.shape(sd, s.span(), &field, shape_index, &mut prims, &mut meshes)?;
            let area_shape = if sd.flip_normals.as_ref().is_some_and(|f| *f.get_ref()) {
                flip_built(area_shape, &mut prims, &mut meshes)
            } else {
                area_shape
            };
            let flip = sd.flip_normals.as_ref().is_some_and(|f| *f.get_ref());
            let mut info = ShapeInfo {
                name: sd.name.clone().unwrap_or_else(|| format!("shape{i}")),
                material,
                light: None,
                mesh: None,
                flip: flip && sd.kind.get_ref() == "sphere",
            };
            if let AreaShape::Mesh { .. } = &area_shape {
                if meshes.last().is_some_and(|m: &Mesh| m.normals.is_some()) {
                    info.mesh = Some(meshes.len() as u32 - 1);
                }
            }
            if let Some(e) = &sd.emitter {
                let ed = e.get_ref();
                if let Some(k) = &ed.kind {
                    if k.get_ref() != "area" {
                        return self.err(
                            k.span(),
                            format!("{field}.emitter.type"),
                            format!("unknown emitter `{}`; allowed: area", k.get_ref()),
                        );
                    }
                }
                let radiance = self.rgb(&ed.radiance, &format!("{field}.emitter.radiance"), None)?;
                let area = area_shape.area();
                if !(area > 0.0 && area.is_finite()) {
                    return self.err(e.span(), format!("{field}.emitter"), format!("an emitter needs a positive finite area, got {area}"));
                }
                let mut light = AreaLight::new(area_shape, radiance, shape_index);
                light.flip = info.flip;
                if let Some(smp) = &ed.sampling {
                    light = match smp.get_ref().as_str() {
                        "area" => light,
                        "solid_angle" => match light.with_solid_angle_sampling() {
                            Some(l) => l,
                            None => {
                                return self.err(
                                    smp.span(),
                                    format!("{field}.emitter.sampling"),
                                    "solid_angle sampling is for spheres only; use area",
                                )
                            }
                        },
                        other => {
                            return self.err(
                                smp.span(),
                                format!("{field}.emitter.sampling"),
                                format!("unknown sampling `{other}`; allowed: area, solid_angle"),
                            )
                        }
                    };
                }
                info.light = Some(lights.len() as u32);
                lights.push(Light::Area(light));
            }
            shapes.push(info);
            if prims.len() > MAX_TRIANGLES {
                return self.err(s.span(), field, format!("the scene has more than {MAX_TRIANGLES} primitives"));
            }
        }

        // other lights
        for (i, l) in d.lights.iter().enumerate() {
            let field = format!("lights[{i}]");
            let ld = l.get_ref();
            match ld.kind.get_ref().as_str() {
                "point" => {
                    let Some(pos) = &ld.position else {
                        return self.err(l.span(), format!("{field}.position"), "a point light needs a position");
                    };
                    let Some(int) = &ld.intensity else {
                        return self.err(l.span(), format!("{field}.intensity"), "a point light needs an intensity");
                    };
                    let position = self.finite3(pos, &format!("{field}.position"))?;
                    let intensity = self.rgb(int, &format!("{field}.intensity"), None)?;
                    lights.push(Light::Point(PointLight { position, intensity }));
                }
                other => return self.err(ld.kind.span(), format!("{field}.type"), format!("unknown light `{other}`; allowed: point")),
            }
        }
        let background = match &d.background {
            Some(b) if b.get_ref().is_table() => {
                lights.push(Light::EnvMap(self.envmap(b)?));
                Some(lights.len() - 1)
            }
            Some(b) => {
                let radiance = self.rgb(b, "background", None)?;
                if radiance.is_black() {
                    None
                } else {
                    lights.push(Light::Background(ConstantBackground { radiance }));
                    Some(lights.len() - 1)
                }
            }
            None => None,
        };

        let mut bounds = Aabb::EMPTY;
        for p in &prims {
            bounds = bounds.union(&crate::geometry::Primitive::bounds(p));
        }
        let radius = if bounds.is_empty() { 1.0 } else { 0.5 * bounds.extent().length() };
        let selectors =
            [LightSelector::new(&lights, LightSelection::Uniform, radius), LightSelector::new(&lights, LightSelection::Power, radius)];
        let accel = Bvh::build(prims);
        // eight bytes per word, folded in place (no copy of the text)
        let source_hash = self.src.text.as_bytes().chunks(8).fold(self.src.text.len() as u64, |h, c| {
            let mut w = [0u8; 8];
            w[..c.len()].copy_from_slice(c);
            crate::sampling::rng::hash_words(&[h, u64::from_le_bytes(w)])
        });
        Ok(Scene {
            name: d.name.clone().unwrap_or_else(|| self.src.name.clone()),
            camera,
            width,
            height,
            accel,
            shapes,
            meshes,
            materials,
            lights,
            background,
            selectors,
            bounds,
            integrator,
            sampler,
            spp,
            source_hash,
            files: self.files.take(),
        })
    }

    /// The `[integrator]` table as data, with the place of each entry (in the order written)
    /// so that the integrator, when built, can name the line of the one at fault.
    fn integrator(&self, t: &Spanned<BTreeMap<String, Spanned<Value>>>) -> Result<IntegratorSpec, Error> {
        let at = |span: std::ops::Range<usize>| format!("{}:{}", self.src.name, self.src.line_of_span(&span));
        let mut entries: Vec<(&String, &Spanned<Value>)> = t.get_ref().iter().collect();
        entries.sort_by_key(|(_, v)| v.span().start);
        let origins = entries.iter().map(|(k, v)| (k.to_string(), at(v.span()))).collect();
        let table: Table = entries.into_iter().map(|(k, v)| (k.clone(), v.get_ref().clone())).collect();
        IntegratorSpec::from_table(table, at(t.span()), origins)
    }

    /// `background = { type = "envmap", file = "…exr", scale = 1 }`.
    fn envmap(&self, b: &Spanned<Value>) -> Result<EnvMap, Error> {
        let span = b.span();
        let t = b.get_ref().as_table().expect("checked by the caller");
        for k in t.keys() {
            if !["type", "file", "scale"].contains(&k.as_str()) {
                return self.err(span, format!("background.{k}"), "unknown key; allowed: type, file, scale");
            }
        }
        match t.get("type").and_then(Value::as_str) {
            Some("envmap") => {}
            Some(other) => {
                return self.err(span, "background.type", format!("unknown background `{other}`; allowed: envmap (or an RGB colour)"))
            }
            None => return self.err(span, "background.type", "missing; allowed: envmap (or an RGB colour)"),
        }
        let Some(file) = t.get("file").and_then(Value::as_str) else {
            return self.err(span, "background.file", "an envmap needs `file` (a lat-long EXR)");
        };
        let scale = match t.get("scale") {
            None => 1.0,
            Some(v) => match num(v) {
                Some(x) if x.is_finite() && x >= 0.0 => x,
                _ => return self.err(span, "background.scale", "must be a non-negative finite number"),
            },
        };
        let path = self.src.dir.join(file);
        if !path.is_file() {
            return self.err(span, "background.file", format!("cannot read `{}`: no such file", path.display()));
        }
        let (w, h, mut rgb) = crate::image::read_exr(&path)?;
        self.files.borrow_mut().push(path.clone());
        if w as i64 > MAX_RESOLUTION || h as i64 > MAX_RESOLUTION || w == 0 || h == 0 {
            return self.err(
                span,
                "background.file",
                format!("{}: {w}x{h} pixels; each side must be in 1..={MAX_RESOLUTION}", path.display()),
            );
        }
        if let Some(i) = rgb.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            let px = i / 3;
            return self.err(
                span,
                "background.file",
                format!(
                    "{}: pixel ({}, {}) is {} (must be finite and non-negative)",
                    path.display(),
                    px % w as usize,
                    px / w as usize,
                    rgb[i]
                ),
            );
        }
        rgb.iter_mut().for_each(|v| *v *= scale);
        Ok(EnvMap::new(w as usize, h as usize, &rgb))
    }

    fn camera(&self, d: &SceneDesc, width: u32, height: u32) -> Result<Pinhole, Error> {
        let c = d.camera.get_ref();
        if let Some(k) = &c.kind {
            if k.get_ref() != "perspective" {
                return self.err(k.span(), "camera.type", format!("unknown camera `{}`; allowed: perspective", k.get_ref()));
            }
        }
        let origin = self.finite3(&c.origin, "camera.origin")?;
        let target = self.finite3(&c.target, "camera.target")?;
        let up = self.finite3(&c.up, "camera.up")?;
        let fov = *c.fov.get_ref();
        if !(fov > 0.0 && fov < 180.0) {
            return self.err(c.fov.span(), "camera.fov", format!("must be in (0, 180) degrees, got {fov}"));
        }
        let axis = match &c.fov_axis {
            None => FovAxis::Smaller,
            Some(a) => match a.get_ref().as_str() {
                "x" => FovAxis::X,
                "y" => FovAxis::Y,
                "smaller" => FovAxis::Smaller,
                other => return self.err(a.span(), "camera.fov_axis", format!("unknown axis `{other}`; allowed: x, y, smaller")),
            },
        };
        let near = c.near_clip.as_ref().map_or(Ok(1e-3), |v| {
            let x = *v.get_ref();
            if x.is_finite() && x >= 0.0 {
                Ok(x)
            } else {
                self.err(v.span(), "camera.near_clip", format!("must be finite and non-negative, got {x}"))
            }
        })?;
        let far = c.far_clip.as_ref().map_or(Ok(f32::INFINITY), |v| {
            let x = *v.get_ref();
            if x > near {
                Ok(x)
            } else {
                self.err(v.span(), "camera.far_clip", format!("must be greater than near_clip ({near}), got {x}"))
            }
        })?;
        if (target - origin).length_squared() == 0.0 {
            return self.err(c.target.span(), "camera.target", "must differ from camera.origin");
        }
        match Pinhole::new(origin, target, up, fov, axis, width, height, near, far) {
            Some(p) => Ok(p),
            None => self.err(c.up.span(), "camera.up", "must not be zero or parallel to the viewing direction"),
        }
    }

    /// Adds the primitives of one shape; returns the geometry its emitter (if any) samples.
    fn shape(
        &self,
        sd: &ShapeDesc,
        span: std::ops::Range<usize>,
        field: &str,
        shape: u32,
        prims: &mut Vec<Prim>,
        meshes: &mut Vec<Mesh>,
    ) -> Result<AreaShape, Error> {
        let kind = sd.kind.get_ref().as_str();
        let to_world = match &sd.to_world {
            Some(v) => self.transform(v, &format!("{field}.to_world"))?,
            None => Transform::IDENTITY,
        };
        // which optional keys each type takes
        let allowed: &[&str] = match kind {
            "rectangle" | "disk" | "cube" => &[],
            "sphere" => &["center", "radius"],
            "obj" => &["file"],
            "mesh" => &["vertices", "indices", "normals"],
            other => {
                return self.err(
                    sd.kind.span(),
                    format!("{field}.type"),
                    format!("unknown shape `{other}`; allowed: rectangle, disk, cube, sphere, obj, mesh"),
                );
            }
        };
        let given: [(&str, Option<std::ops::Range<usize>>); 6] = [
            ("center", sd.center.as_ref().map(|v| v.span())),
            ("radius", sd.radius.as_ref().map(|v| v.span())),
            ("file", sd.file.as_ref().map(|v| v.span())),
            ("vertices", sd.vertices.as_ref().map(|v| v.span())),
            ("indices", sd.indices.as_ref().map(|v| v.span())),
            ("normals", sd.normals.as_ref().map(|v| v.span())),
        ];
        self.only_params(field, kind, allowed, given)?;
        let mesh_shape = |mesh: Mesh, prims: &mut Vec<Prim>, meshes: &mut Vec<Mesh>| -> Result<AreaShape, Error> {
            let mut tris = Vec::with_capacity(mesh.indices.len());
            for i in 0..mesh.indices.len() {
                tris.push(mesh.triangle(i, shape));
            }
            let areas: Vec<f32> = tris.iter().map(|t| t.area()).collect();
            prims.extend(tris.iter().map(|t| Prim::Triangle(*t)));
            // None for an all-degenerate mesh: zero area, which the emitter check rejects
            let by_area = Distribution1D::new(&areas);
            meshes.push(mesh);
            Ok(AreaShape::Mesh { triangles: tris, by_area })
        };
        match kind {
            "rectangle" | "disk" => {
                let pk = if kind == "rectangle" { PlanarKind::Rectangle } else { PlanarKind::Disk };
                let Some(p) = Planar::new(pk, &to_world, shape) else {
                    let at = sd.to_world.as_ref().map_or(span, |t| t.span());
                    return self.err(at, format!("{field}.to_world"), "the transform gives the shape zero area");
                };
                prims.push(Prim::Planar(Box::new(p)));
                Ok(AreaShape::Planar(p))
            }
            "cube" => {
                // six parallelograms: the surface of Mitsuba's twelve-triangle cube, with half
                // the primitives and a cheaper test per primitive
                let mut faces = Vec::with_capacity(6);
                for (n, u, v) in Mesh::cube_faces() {
                    let Some(f) =
                        Planar::from_axes(PlanarKind::Rectangle, to_world.point(n), to_world.vector(u), to_world.vector(v), shape)
                    else {
                        let at = sd.to_world.as_ref().map_or(span, |t| t.span());
                        return self.err(at, format!("{field}.to_world"), "the transform gives a face of the cube zero area");
                    };
                    faces.push(f);
                }
                let Some(by_area) = Distribution1D::new(&faces.iter().map(|f| f.area()).collect::<Vec<_>>()) else {
                    let at = sd.to_world.as_ref().map_or(span, |t| t.span());
                    return self.err(at, format!("{field}.to_world"), "the transform gives the cube no finite area");
                };
                prims.extend(faces.iter().map(|f| Prim::Planar(Box::new(*f))));
                Ok(AreaShape::Faces { faces, by_area })
            }
            "sphere" => {
                let c = match &sd.center {
                    Some(c) => self.finite3(c, &format!("{field}.center"))?,
                    None => Vec3::ZERO,
                };
                let r = match &sd.radius {
                    Some(r) => {
                        let x = *r.get_ref();
                        if !(x.is_finite() && x > 0.0) {
                            return self.err(r.span(), format!("{field}.radius"), format!("must be a positive finite number, got {x}"));
                        }
                        x
                    }
                    None => 1.0,
                };
                let Some(scale) = to_world.uniform_scale(1e-4) else {
                    return self.err(
                        sd.to_world.as_ref().map_or(span, |t| t.span()),
                        format!("{field}.to_world"),
                        "a sphere's transform must be a similarity (rotation, uniform scale, translation)",
                    );
                };
                let s = Sphere { center: to_world.point(c), radius: r * scale, shape };
                prims.push(Prim::Sphere(s));
                Ok(AreaShape::Sphere(s))
            }
            "obj" => {
                let Some(f) = &sd.file else { return self.err(span, format!("{field}.file"), "an obj shape needs `file`") };
                let path = self.src.dir.join(f.get_ref());
                let shown = path.display().to_string();
                if !path.is_file() {
                    return self.err(f.span(), format!("{field}.file"), format!("cannot read `{shown}`: no such file"));
                }
                let mesh = load_obj_within(&path, &shown, self.opt.max_memory)?;
                self.files.borrow_mut().push(path.clone());
                if mesh.indices.len() > MAX_TRIANGLES {
                    return self.err(
                        f.span(),
                        format!("{field}.file"),
                        format!("{} triangles; the limit is {MAX_TRIANGLES}", mesh.indices.len()),
                    );
                }
                mesh_shape(mesh.transformed(&to_world), prims, meshes)
            }
            "mesh" => {
                let (Some(v), Some(ix)) = (&sd.vertices, &sd.indices) else {
                    return self.err(span, format!("{field}.vertices"), "an inline mesh needs `vertices` and `indices`");
                };
                // each vertex, triangle and normal is reported at its own line
                let finite = |list: &[Spanned<[f32; 3]>], what: &str| -> Result<Vec<Vec3>, Error> {
                    let mut out = Vec::with_capacity(list.len());
                    for (j, p) in list.iter().enumerate() {
                        out.push(self.finite3(p, &format!("{field}.{what}[{j}]"))?);
                    }
                    Ok(out)
                };
                let positions = finite(v.get_ref(), "vertices")?;
                let mut indices = Vec::new();
                for (j, t) in ix.get_ref().iter().enumerate() {
                    let t = *t.get_ref();
                    if t.iter().any(|&k| k < 0 || k as usize >= positions.len()) {
                        return self.err(
                            ix.get_ref()[j].span(),
                            format!("{field}.indices[{j}]"),
                            format!("index out of range in {t:?}: there are {} vertices (0-based)", positions.len()),
                        );
                    }
                    indices.push([t[0] as u32, t[1] as u32, t[2] as u32]);
                }
                if indices.is_empty() {
                    return self.err(ix.span(), format!("{field}.indices"), "a mesh needs at least one triangle");
                }
                let normals = match &sd.normals {
                    Some(n) => {
                        if n.get_ref().len() != positions.len() {
                            return self.err(
                                n.span(),
                                format!("{field}.normals"),
                                format!("needs one normal per vertex ({}), got {}", positions.len(), n.get_ref().len()),
                            );
                        }
                        Some(finite(n.get_ref(), "normals")?)
                    }
                    None => None,
                };
                mesh_shape(Mesh { positions, indices, normals }.transformed(&to_world), prims, meshes)
            }
            _ => unreachable!("checked above"),
        }
    }
}

/// Turns a just-built shape inside out: planar normals negated, mesh windings reversed and
/// shading normals negated (the primitives of the shape are the last ones in `prims`).
/// Spheres are flipped by their `ShapeInfo` instead.
fn flip_built(shape: AreaShape, prims: &mut [Prim], meshes: &mut [Mesh]) -> AreaShape {
    match shape {
        AreaShape::Planar(mut p) => {
            p.flip();
            if let Some(Prim::Planar(q)) = prims.last_mut() {
                q.flip();
            }
            AreaShape::Planar(p)
        }
        AreaShape::Mesh { mut triangles, by_area } => {
            for t in triangles.iter_mut() {
                *t = t.flipped();
            }
            let n = triangles.len();
            let start = prims.len() - n;
            for (p, t) in prims[start..].iter_mut().zip(&triangles) {
                *p = Prim::Triangle(*t);
            }
            if let Some(m) = meshes.last_mut() {
                for ix in m.indices.iter_mut() {
                    ix.swap(1, 2);
                }
                if let Some(ns) = &mut m.normals {
                    ns.iter_mut().for_each(|v| *v = -*v);
                }
            }
            AreaShape::Mesh { triangles, by_area }
        }
        AreaShape::Faces { mut faces, by_area } => {
            let start = prims.len() - faces.len();
            for (p, f) in prims[start..].iter_mut().zip(faces.iter_mut()) {
                f.flip();
                if let Prim::Planar(q) = p {
                    q.flip();
                }
            }
            AreaShape::Faces { faces, by_area }
        }
        s @ AreaShape::Sphere(_) => s,
    }
}
