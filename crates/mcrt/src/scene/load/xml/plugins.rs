//! The third stage: Mitsuba's plugins, each mapped onto the kind of mcrt that computes the
//! same thing, with Mitsuba's defaults written out where mcrt's differ (a perspective
//! camera's `fov_axis` is `x`, a film's filter `gaussian`, a dielectric's indices `bk7` and
//! `air`). Each plugin reads its properties by name; one left unread is an error naming it
//! and the names the plugin accepts, as Mitsuba reports an unreferenced property.
//!
//! | Mitsuba | mcrt |
//! |---|---|
//! | `integrator` `path` (`max_depth`, `rr_depth`, `hide_emitters`) | `path` (MIS, throughput roulette) |
//! | `integrator` `direct` (`emitter_samples`, `bsdf_samples`, `hide_emitters`) | `direct` (power heuristic, multi-sample) |
//! | `integrator` `moment` | its nested integrator |
//! | `sensor` `perspective`, its `film` `hdrfilm` and `sampler` | `[camera]`, `[film]`, `[sampler]` |
//! | `sampler` `independent` / `stratified` | the same |
//! | `sampler` `ldsampler` / `multijitter`, `orthogonal` | `sobol` / `pmj`, at the count Mitsuba rounds to |
//! | `bsdf` `diffuse` | `diffuse` |
//! | `bsdf` `twosided` (one or two nested BSDFs) | `twosided` (`bsdf`, `back`) |
//! | `bsdf` `conductor` | `conductor` |
//! | `bsdf` `roughconductor` (`distribution` written out: Mitsuba's default is `beckmann`) | `roughconductor` |
//! | `bsdf` `dielectric`, `thindielectric`, `roughdielectric` | the same (indices by name or number) |
//! | `shape` `obj`, `ply`, `serialized`, `sphere`, `rectangle`, `disk`, `cube`, `cylinder` | the same |
//! | `emitter` `area` (on a shape), `point`, `spot`, `directional`, `constant`, `envmap` | area, `point`, `spot`, `directional`, the background |
//!
//! With `lenient`, a BSDF mcrt does not have becomes grey diffuse, an emitter it does not
//! have is left out, and a property it does not read is ignored, each with one warning per
//! plugin.

use super::props::{Mat4, Named, Obj, Prop};
use super::tree::{Element, Reader};
use crate::bsdf::fresnel::{dielectric_ior, DIELECTRICS};
use crate::error::Error;
use crate::scene::desc::{Item, Kind, Object, Origin, Param, SceneDesc, Value};
use std::collections::BTreeSet;
use std::sync::Arc;

mod emitters;
mod materials;
mod sensor;

/// How the scene is mapped.
pub struct Mapper<'r> {
    pub reader: &'r Reader,
    pub lenient: bool,
    /// One line per plugin (or property) left out under `lenient`.
    pub warnings: BTreeSet<String>,
    /// Top-level objects by id, for `<ref>`.
    ids: Vec<(String, Obj)>,
    desc: SceneDesc,
}

/// The properties of one object, read by name, with a check that all were read.
struct Props<'a> {
    obj: &'a Obj,
    /// The field path of the object in messages (`shape[2]`, `sensor.film`).
    field: String,
    used: Vec<bool>,
    accepted: Vec<&'static str>,
}

impl<'a> Props<'a> {
    fn new(obj: &'a Obj, field: impl Into<String>) -> Self {
        Props { obj, field: field.into(), used: vec![false; obj.props.len()], accepted: Vec::new() }
    }

    fn get(&mut self, name: &'static str) -> Option<&'a Named> {
        self.accepted.push(name);
        let i = self.obj.props.iter().position(|p| p.name.as_deref() == Some(name))?;
        self.used[i] = true;
        Some(&self.obj.props[i])
    }

    /// Reads and drops a property mcrt has no use for (its effect is documented).
    fn ignore(&mut self, name: &'static str) {
        self.get(name);
    }

    fn origin(&self, name: &str, line: u32) -> Origin {
        Origin { file: self.obj.file.clone(), line, field: format!("{}.{name}", self.field) }
    }

    fn here(&self) -> Origin {
        Origin { file: self.obj.file.clone(), line: self.obj.line, field: self.field.clone() }
    }

    fn err(&self, line: u32, name: &str, reason: impl Into<String>) -> Error {
        self.origin(name, line).error(reason)
    }

    /// The property `name` as the parameter `to` of `out`, its value as the description's.
    fn pass(&mut self, name: &'static str, to: &str, out: &mut Object) -> Result<(), Error> {
        if let Some(p) = self.get(name) {
            let value = self.value(p)?;
            out.params.push(Param { name: to.to_string(), value, origin: self.origin(name, p.line) });
        }
        Ok(())
    }

    fn value(&self, p: &Named) -> Result<Value, Error> {
        let name = p.name.as_deref().unwrap_or("?");
        let v = match &p.prop {
            Prop::Object(o) => {
                return Err(self.err(
                    p.line,
                    name,
                    format!("{} here is not supported (textures and nested objects come later)", o.shown()),
                ));
            }
            Prop::Ref(id) => return Err(self.err(p.line, name, format!("a reference (to `{id}`) is not supported here"))),
            other => prop_value(other, p.line),
        };
        Ok(v)
    }

    fn string(&mut self, name: &'static str) -> Result<Option<(String, u32)>, Error> {
        match self.get(name) {
            None => Ok(None),
            Some(Named { prop: Prop::Str(s), line, .. }) => Ok(Some((s.clone(), *line))),
            Some(p) => Err(self.err(p.line, name, format!("expected a <string>, got <{}>", p.prop.kind()))),
        }
    }

    fn number(&mut self, name: &'static str) -> Result<Option<(f64, u32)>, Error> {
        match self.get(name) {
            None => Ok(None),
            Some(Named { prop: Prop::Float(x) | Prop::Constant(x), line, .. }) => Ok(Some((*x, *line))),
            Some(Named { prop: Prop::Int(i), line, .. }) => Ok(Some((*i as f64, *line))),
            Some(p) => Err(self.err(p.line, name, format!("expected a <float>, got <{}>", p.prop.kind()))),
        }
    }

    fn integer(&mut self, name: &'static str) -> Result<Option<(i64, u32)>, Error> {
        match self.get(name) {
            None => Ok(None),
            Some(Named { prop: Prop::Int(i), line, .. }) => Ok(Some((*i, *line))),
            Some(p) => Err(self.err(p.line, name, format!("expected an <integer>, got <{}>", p.prop.kind()))),
        }
    }

    fn transform(&mut self, name: &'static str) -> Result<Option<(Mat4, u32)>, Error> {
        match self.get(name) {
            None => Ok(None),
            Some(Named { prop: Prop::Transform(m), line, .. }) => Ok(Some((*m, *line))),
            Some(p) => Err(self.err(p.line, name, format!("expected a <transform>, got <{}>", p.prop.kind()))),
        }
    }

    /// The unnamed children (nested objects and references) not read yet.
    /// The unread properties that `keep` picks, marked read.
    fn children_where(&mut self, keep: impl Fn(&Named) -> bool) -> Vec<&'a Named> {
        let mut out = Vec::new();
        for (i, p) in self.obj.props.iter().enumerate() {
            if !self.used[i] && keep(p) {
                self.used[i] = true;
                out.push(p);
            }
        }
        out
    }

    fn children(&mut self) -> Vec<&'a Named> {
        let mut out = Vec::new();
        for (i, p) in self.obj.props.iter().enumerate() {
            if !self.used[i] && (p.name.is_none() || matches!(p.prop, Prop::Object(_) | Prop::Ref(_))) {
                self.used[i] = true;
                out.push(p);
            }
        }
        out
    }

    /// Fails on (or, leniently, warns of) a property no one read.
    fn finish(self, m: &mut Mapper) -> Result<(), Error> {
        for (i, p) in self.obj.props.iter().enumerate() {
            if self.used[i] {
                continue;
            }
            let name = p.name.clone().unwrap_or_else(|| format!("<{}>", p.prop.kind()));
            let mut accepted = self.accepted.clone();
            accepted.sort_unstable();
            accepted.dedup();
            let accepted = if accepted.is_empty() { "none".to_string() } else { accepted.join(", ") };
            let why = format!("{} does not take `{name}`; it accepts: {accepted}", self.obj.shown());
            if m.lenient {
                m.warnings.insert(format!("{}:{}: {why} (ignored)", self.obj.file, p.line));
            } else {
                return Err(self.err(p.line, &name, why));
            }
        }
        Ok(())
    }
}

/// A property value as the description's value.
fn prop_value(p: &Prop, line: u32) -> Value {
    let f = |x: f64| Item { value: Value::Float(x), line };
    match p {
        Prop::Float(x) | Prop::Constant(x) => Value::Float(*x),
        Prop::Int(i) => Value::Int(*i),
        Prop::Bool(b) => Value::Bool(*b),
        Prop::Str(s) => Value::Str(s.clone()),
        Prop::Rgb(c) | Prop::Vec3(c) => Value::List(c.iter().map(|&x| f(x)).collect()),
        Prop::Transform(m) => matrix_value(m, line),
        Prop::Object(_) | Prop::Ref(_) => Value::Str(String::new()),
    }
}

fn matrix_value(m: &Mat4, line: u32) -> Value {
    let row = |r: &[f64; 4]| Item { value: Value::List(r.iter().map(|&x| Item { value: Value::Float(x), line }).collect()), line };
    Value::List(m.iter().map(row).collect())
}

fn object(kind: &str, origin: Origin) -> Object {
    Object { id: None, kind: Some(Kind { name: kind.to_string(), origin: origin.clone() }), params: Vec::new(), origin }
}

fn param(out: &mut Object, name: &str, value: Value) {
    let origin = out.origin.clone();
    out.params.push(Param { name: name.to_string(), value, origin });
}

fn apply(m: &Mat4, p: [f64; 3], w: f64) -> [f64; 3] {
    let mut o = [0.0; 3];
    for (i, x) in o.iter_mut().enumerate() {
        *x = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3] * w;
    }
    o
}

fn vec3(v: [f64; 3], line: u32) -> Value {
    Value::List(v.iter().map(|&x| Item { value: Value::Float(x), line }).collect())
}

impl<'r> Mapper<'r> {
    pub fn new(reader: &'r Reader, lenient: bool, file: &Arc<str>) -> Self {
        let origin = Origin { file: file.clone(), line: 1, field: "sensor".into() };
        Mapper { reader, lenient, warnings: BTreeSet::new(), ids: Vec::new(), desc: SceneDesc::empty(origin) }
    }

    /// The description of the scene whose root element is `root`.
    pub fn scene(mut self, root: &Element) -> Result<(SceneDesc, BTreeSet<String>), Error> {
        let mut objs = Vec::with_capacity(root.children.len());
        for c in &root.children {
            if !super::props::OBJECT_TAGS.contains(&c.tag.as_str()) {
                return Err(c.error(
                    c.tag.clone(),
                    format!("unexpected {} in <scene>: only objects (bsdf, shape, emitter, sensor, integrator, …) go here", c.shown()),
                ));
            }
            objs.push(Obj::read(c)?);
        }
        for o in &objs {
            if let Some(id) = &o.id {
                if let Some((_, prev)) = self.ids.iter().find(|(k, _)| k == id) {
                    return Err(o.error_at(
                        o.line,
                        format!("{}.id", o.tag),
                        format!("id `{id}` is already used by {} at line {}", prev.shown(), prev.line),
                    ));
                }
                self.ids.push((id.clone(), o.clone()));
            }
        }
        let mut sensor = false;
        let (mut shapes, mut emitters) = (0, 0);
        for o in &objs {
            match o.tag.as_str() {
                "integrator" => {
                    if self.desc.integrator.is_some() {
                        return Err(o.error_at(o.line, "integrator", "a scene takes one <integrator>"));
                    }
                    let i = self.integrator(o, "integrator")?;
                    self.desc.integrator = Some(i);
                }
                "sensor" => {
                    if sensor {
                        return Err(o.error_at(o.line, "sensor", "mcrt renders one <sensor>; the scene has several"));
                    }
                    sensor = true;
                    self.sensor(o)?;
                }
                "bsdf" => {
                    let id = o.id.clone().unwrap_or_else(|| format!("bsdf{}", self.desc.materials.len()));
                    let field = format!("bsdf.{id}");
                    let mut m = self.bsdf(o, &field)?;
                    m.id = Some(id);
                    self.desc.materials.push(m);
                }
                "shape" if o.kind == "shapegroup" => {
                    let g = self.group(o, &format!("shape[{shapes}]"))?;
                    shapes += 1;
                    self.desc.groups.push(g);
                }
                "shape" => {
                    let s = self.shape(o, &format!("shape[{shapes}]"))?;
                    shapes += 1;
                    self.desc.shapes.extend(s);
                }
                "emitter" => {
                    self.emitter(o, &format!("emitter[{emitters}]"))?;
                    emitters += 1;
                }
                // used where a `<ref>` names it; mapped here too, so that its errors show
                "texture" => {
                    self.texture(o, &format!("texture.{}", o.id.as_deref().unwrap_or("?")))?;
                }
                _ => return Err(o.error_at(o.line, o.tag.clone(), format!("{} is not supported at the top of a scene", o.shown()))),
            }
        }
        if !sensor {
            return Err(Error::scene(&root.file, root.line as usize, "scene", "the scene has no <sensor>: mcrt needs a camera"));
        }
        if self.desc.integrator.is_none() {
            // Mitsuba's default: a path tracer with its default parameters
            let origin = Origin { file: root.file.clone(), line: root.line, field: "integrator".into() };
            self.desc.integrator = Some(object("path", origin));
        }
        Ok((self.desc, self.warnings))
    }

    fn unsupported(&self, o: &Obj, what: &str, why: &str) -> Error {
        o.error_at(o.line, what.to_string(), format!("{}: {why}", o.shown()))
    }

    fn integrator(&mut self, o: &Obj, field: &str) -> Result<Object, Error> {
        let mut p = Props::new(o, field);
        let mut out = object(&o.kind, p.here());
        match o.kind.as_str() {
            "path" => {
                p.pass("max_depth", "max_depth", &mut out)?;
                p.pass("rr_depth", "rr_depth", &mut out)?;
                p.pass("hide_emitters", "hide_emitters", &mut out)?;
            }
            "direct" => {
                // Mitsuba weighs the two strategies by the power heuristic, each pdf times
                // its sample count: mcrt's multi-sample MIS with beta = 2
                param(&mut out, "heuristic", Value::Str("power".into()));
                param(&mut out, "mis", Value::Str("multi".into()));
                let shading = p.integer("shading_samples")?.map(|(n, _)| n);
                let count = |p: &mut Props, name: &'static str| -> Result<i64, Error> {
                    Ok(p.integer(name)?.map(|(n, _)| n).or(shading).unwrap_or(1))
                };
                let (l, b) = (count(&mut p, "emitter_samples")?, count(&mut p, "bsdf_samples")?);
                let strategy = match (l, b) {
                    (0, 0) => return Err(p.err(o.line, "emitter_samples", "emitter_samples and bsdf_samples are both 0")),
                    (_, 0) => "light",
                    (0, _) => "bsdf",
                    _ => "mis",
                };
                param(&mut out, "strategy", Value::Str(strategy.into()));
                param(&mut out, "light_samples", Value::Int(l.max(1)));
                param(&mut out, "bsdf_samples", Value::Int(b.max(1)));
                p.pass("hide_emitters", "hide_emitters", &mut out)?;
            }
            "moment" => {
                let kids = p.children();
                let nested: Vec<&Obj> = kids.iter().filter_map(|n| if let Prop::Object(o) = &n.prop { Some(&**o) } else { None }).collect();
                let [inner] = nested.as_slice() else {
                    return Err(p.err(o.line, "integrator", "<integrator type=\"moment\"> takes exactly one nested integrator"));
                };
                let inner = self.integrator(inner, &format!("{field}.integrator"))?;
                p.finish(self)?;
                return Ok(inner);
            }
            k => {
                return Err(self.unsupported(o, field, &format!("integrator `{k}` is not supported; supported: path, direct, moment")));
            }
        }
        p.finish(self)?;
        Ok(out)
    }

    fn material_ref(&mut self, id: &str, line: u32, p: &Props) -> Result<String, Error> {
        match self.ids.iter().find(|(k, _)| k == id) {
            Some((_, o)) if o.tag == "bsdf" => Ok(id.to_string()),
            Some((_, o)) => Err(p.err(line, "ref", format!("`{id}` is {}, not a bsdf", o.shown()))),
            None => Err(p.err(line, "ref", format!("no object has id `{id}`"))),
        }
    }

    /// A `shapegroup`: its shapes, as the description's group of that id (placed by
    /// `instance` shapes, drawn only through them).
    fn group(&mut self, o: &Obj, field: &str) -> Result<Object, Error> {
        let Some(id) = o.id.clone() else { return Err(o.error_at(o.line, field.to_string(), "a shapegroup needs an `id`")) };
        let mut p = Props::new(o, field);
        let mut list = Vec::new();
        for n in p.children() {
            match &n.prop {
                Prop::Object(c) if c.tag == "shape" && c.kind != "shapegroup" && c.kind != "instance" => {
                    for s in self.shape(c, &format!("{field}.shape[{}]", list.len()))? {
                        let mut entries = Vec::with_capacity(s.params.len() + 1);
                        if let Some(k) = &s.kind {
                            entries.push(("type".to_string(), Item { value: Value::Str(k.name.clone()), line: k.origin.line }));
                        }
                        entries.extend(s.params.into_iter().map(|q| (q.name, Item { value: q.value, line: q.origin.line })));
                        list.push(Item { value: Value::Table(entries), line: c.line });
                    }
                }
                Prop::Object(c) => {
                    return Err(c.error_at(
                        c.line,
                        field.to_string(),
                        format!("unexpected {} in a shapegroup (shapes only, no groups or instances)", c.shown()),
                    ))
                }
                _ => return Err(p.err(n.line, field, "unexpected reference in a shapegroup")),
            }
        }
        p.finish(self)?;
        let mut g = Object {
            id: Some(id),
            kind: None,
            params: Vec::new(),
            origin: Origin { file: o.file.clone(), line: o.line, field: field.to_string() },
        };
        param(&mut g, "shapes", Value::List(list));
        Ok(g)
    }

    /// An `instance`: the group its `<ref>` names, placed by its `to_world`.
    fn instance(&mut self, o: &Obj, field: &str) -> Result<Vec<Object>, Error> {
        let mut p = Props::new(o, field);
        let mut out = object("instance", p.here());
        p.pass("to_world", "to_world", &mut out)?;
        let kids = p.children();
        let [n] = kids.as_slice() else { return Err(p.err(o.line, "ref", "an instance takes exactly one <ref> to a shapegroup")) };
        let Prop::Ref(id) = &n.prop else { return Err(p.err(n.line, "ref", "an instance takes a <ref> to a shapegroup")) };
        match self.ids.iter().find(|(k, _)| k == id) {
            Some((_, g)) if g.tag == "shape" && g.kind == "shapegroup" => {}
            Some((_, g)) => return Err(p.err(n.line, "ref", format!("`{id}` is {}, not a shapegroup", g.shown()))),
            None => return Err(p.err(n.line, "ref", format!("no object has id `{id}`"))),
        }
        out.params.push(Param { name: "group".into(), value: Value::Ref(id.clone()), origin: p.origin("ref", n.line) });
        p.finish(self)?;
        Ok(vec![out])
    }

    /// The shapes `o` describes (none when it is left out).
    fn shape(&mut self, o: &Obj, field: &str) -> Result<Vec<Object>, Error> {
        if o.kind == "instance" {
            return self.instance(o, field);
        }
        let mut p = Props::new(o, field);
        let mut out = object(&o.kind, p.here());
        match o.kind.as_str() {
            "obj" | "ply" | "serialized" => {
                let Some((file, line)) = p.string("filename")? else {
                    return Err(p.err(o.line, "filename", format!("{} needs a `filename`", o.shown())));
                };
                let path = self.reader.resolve(&file).map_err(|why| p.err(line, "filename", why))?;
                out.params.push(Param {
                    name: "file".into(),
                    value: Value::Str(path.display().to_string()),
                    origin: p.origin("filename", line),
                });
                for k in ["face_normals", "flip_tex_coords", "shape_index"] {
                    p.pass(k, k, &mut out)?;
                }
                // as Mitsuba: vertex normals are computed for a file that has none
                param(&mut out, "compute_normals", Value::Bool(true));
            }
            "sphere" => {
                p.pass("center", "center", &mut out)?;
                p.pass("radius", "radius", &mut out)?;
            }
            "rectangle" | "disk" | "cube" => {}
            "cylinder" => {
                for k in ["p0", "p1", "radius"] {
                    p.pass(k, k, &mut out)?;
                }
            }
            k => {
                return Err(self.unsupported(
                    o,
                    field,
                    &format!("shape `{k}` is not supported yet; supported: obj, ply, serialized, sphere, rectangle, disk, cube, cylinder, shapegroup, instance"),
                ));
            }
        }
        p.pass("to_world", "to_world", &mut out)?;
        p.pass("flip_normals", "flip_normals", &mut out)?;
        let mut material = None;
        let mut emitter = None;
        for n in p.children() {
            let dup = |what: &str| p.err(n.line, what, format!("{} has more than one {what}", o.shown()));
            match &n.prop {
                Prop::Ref(id) => {
                    if material.is_some() {
                        return Err(dup("bsdf"));
                    }
                    material = Some((self.material_ref(id, n.line, &p)?, n.line));
                }
                Prop::Object(c) if c.tag == "bsdf" => {
                    if material.is_some() {
                        return Err(dup("bsdf"));
                    }
                    let id = c.id.clone().unwrap_or_else(|| format!("{}.bsdf", field));
                    let mut m = self.bsdf(c, &format!("{field}.bsdf"))?;
                    m.id = Some(id.clone());
                    self.desc.materials.push(m);
                    material = Some((id, n.line));
                }
                Prop::Object(c) if c.tag == "emitter" => {
                    if emitter.is_some() {
                        return Err(dup("emitter"));
                    }
                    emitter = self.area(c, &format!("{field}.emitter"))?;
                }
                Prop::Object(c) => return Err(c.error_at(c.line, field.to_string(), format!("unexpected {} in {}", c.shown(), o.shown()))),
                other => return Err(p.err(n.line, field, format!("a <{}> needs a `name`", other.kind()))),
            }
        }
        if material.is_none() && emitter.is_some() {
            // Mitsuba gives an emitter without a BSDF a black diffuse one: it only emits
            let id = format!("{field}.bsdf");
            let mut m = object("diffuse", p.here());
            param(&mut m, "reflectance", Value::Float(0.0));
            m.id = Some(id.clone());
            self.desc.materials.push(m);
            material = Some((id, o.line));
        }
        if let Some((id, line)) = material {
            out.params.push(Param { name: "material".into(), value: Value::Ref(id), origin: p.origin("bsdf", line) });
        }
        if let Some(mut e) = emitter {
            // Mitsuba samples an emitting sphere by the cone it subtends
            if let (true, Value::Table(entries)) = (o.kind == "sphere", &mut e) {
                entries.push(("sampling".into(), Item { value: Value::Str("solid_angle".into()), line: o.line }));
            }
            out.params.push(Param { name: "emitter".into(), value: e, origin: p.origin("emitter", o.line) });
        }
        p.finish(self)?;
        Ok(vec![out])
    }
}

/// The sample count Mitsuba 3's sampler `kind` renders when asked for `n`: `stratified` the
/// next square, `multijitter` `r·⌈n/r⌉` with `r = ⌊√n⌋`, `ldsampler` the next power of 4 (at
/// least 4), `orthogonal` the next square of a prime (at least 4), `independent` `n`.
pub fn mitsuba_sample_count(kind: &str, n: i64) -> i64 {
    let root_up = |n: i64| {
        let mut r = (n as f64).sqrt() as i64;
        while r * r < n {
            r += 1;
        }
        r
    };
    match kind {
        "stratified" => root_up(n).pow(2),
        "multijitter" => {
            let mut r = (n as f64).sqrt() as i64;
            while (r + 1) * (r + 1) <= n {
                r += 1;
            }
            let r = r.max(1);
            r * ((n + r - 1) / r)
        }
        "ldsampler" => {
            let mut c = 4;
            while c < n {
                c *= 4;
            }
            c
        }
        "orthogonal" => {
            let is_prime = |p: i64| p >= 2 && (2..).take_while(|d| d * d <= p).all(|d| p % d != 0);
            let mut p = root_up(n).max(2);
            while !is_prime(p) {
                p += 1;
            }
            p * p
        }
        _ => n,
    }
}

#[cfg(test)]
mod sample_count_tests {
    use super::mitsuba_sample_count as count;

    #[test]
    fn counts_round_as_mitsuba_3_rounds_them() {
        // read back from Mitsuba 3.9.1's samplers (Sampler.sample_count())
        for (kind, n, want) in [
            ("independent", 7, 7),
            ("stratified", 10, 16),
            ("stratified", 64, 64),
            ("multijitter", 5, 6),
            ("multijitter", 10, 12),
            ("multijitter", 50, 56),
            ("multijitter", 1000, 1023),
            ("ldsampler", 5, 16),
            ("ldsampler", 17, 64),
            ("ldsampler", 100, 256),
            ("ldsampler", 1, 4),
            ("orthogonal", 10, 25),
            ("orthogonal", 26, 49),
            ("orthogonal", 50, 121),
            ("orthogonal", 256, 289),
        ] {
            assert_eq!(count(kind, n), want, "{kind} {n}");
        }
    }
}
