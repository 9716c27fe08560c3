//! BSDFs and textures: each Mitsuba BSDF as mcrt's material of the same model (Mitsuba's
//! defaults written out), textures as inline tables.

use super::*;
use crate::scene::build::material::MATERIALS;
use crate::scene::build::param::Ty;

impl<'r> Mapper<'r> {
    /// The material `o` describes (its id is set by the caller).
    pub(super) fn bsdf(&mut self, o: &Obj, field: &str) -> Result<Object, Error> {
        let mut p = Props::new(o, field);
        let mut out = object(&o.kind, p.here());
        match o.kind.as_str() {
            "diffuse" => self.pass_tex(&mut p, "reflectance", "reflectance", &mut out)?,
            "conductor" | "roughconductor" => {
                for name in ["material", "eta", "k"] {
                    if let Some(n) = p.get(name) {
                        if matches!(n.prop, Prop::Object(_) | Prop::Ref(_)) {
                            return self.lenient_bsdf(o, field, &format!("a textured `{name}` is not supported yet"), n.line);
                        }
                        let v = p.value(n)?;
                        out.params.push(Param { name: name.into(), value: v, origin: p.origin(name, n.line) });
                    }
                }
                if o.kind == "roughconductor" {
                    self.microfacet(&mut p, o, &mut out)?;
                }
                self.pass_tex(&mut p, "specular_reflectance", "specular_reflectance", &mut out)?;
            }
            "dielectric" | "thindielectric" | "roughdielectric" => {
                indices(&mut p, o, &mut out, "bk7")?;
                if o.kind == "roughdielectric" {
                    self.microfacet(&mut p, o, &mut out)?;
                }
                self.pass_tex(&mut p, "specular_reflectance", "specular_reflectance", &mut out)?;
                self.pass_tex(&mut p, "specular_transmittance", "specular_transmittance", &mut out)?;
            }
            "plastic" | "roughplastic" => {
                indices(&mut p, o, &mut out, "polypropylene")?;
                if o.kind == "roughplastic" {
                    if p.get("alpha_u").is_some() || p.get("alpha_v").is_some() {
                        let line = p.get("alpha_u").or_else(|| p.get("alpha_v")).map_or(o.line, |n| n.line);
                        return Err(p.err(line, "alpha_u", "roughplastic is isotropic: give `alpha` (as Mitsuba requires)"));
                    }
                    self.microfacet(&mut p, o, &mut out)?;
                }
                self.pass_tex(&mut p, "diffuse_reflectance", "diffuse_reflectance", &mut out)?;
                self.pass_tex(&mut p, "specular_reflectance", "specular_reflectance", &mut out)?;
                if let Some(n) = p.get("nonlinear") {
                    out.params.push(Param { name: "nonlinear".into(), value: p.value(n)?, origin: p.origin("nonlinear", n.line) });
                }
            }
            "principled" | "principledthin" => {
                // Mitsuba's properties are the material's own parameters, of the same names, and
                // a texture may give those the material takes as one
                let def = MATERIALS.iter().find(|k| k.name == o.kind).expect("mcrt has both principled models");
                for param in def.params {
                    let name = param.name;
                    if matches!(param.ty, Ty::Tex(_) | Ty::FloatTex(_)) {
                        self.pass_tex(&mut p, name, name, &mut out)?;
                    } else if let Some(n) = p.get(name) {
                        if matches!(n.prop, Prop::Object(_) | Prop::Ref(_)) {
                            return self.lenient_bsdf(o, field, &format!("a textured `{name}` is not supported yet"), n.line);
                        }
                        out.params.push(Param { name: name.into(), value: p.value(n)?, origin: p.origin(name, n.line) });
                    }
                }
            }
            "twosided" => {
                let sides = self.nested_bsdfs(&mut p, o, field, 1..=2)?;
                for ((m, line), name) in sides.into_iter().zip(["bsdf", "back"]) {
                    out.params.push(Param { name: name.into(), value: as_table(m), origin: p.origin(name, line) });
                }
            }
            "mask" => {
                self.pass_tex(&mut p, "opacity", "opacity", &mut out)?;
                let (m, line) = self.nested_bsdfs(&mut p, o, field, 1..=1)?.remove(0);
                out.params.push(Param { name: "bsdf".into(), value: as_table(m), origin: p.origin("bsdf", line) });
            }
            "blendbsdf" => {
                self.pass_tex(&mut p, "weight", "weight", &mut out)?;
                let pair = self.nested_bsdfs(&mut p, o, field, 2..=2)?;
                for ((m, line), name) in pair.into_iter().zip(["bsdf_0", "bsdf_1"]) {
                    out.params.push(Param { name: name.into(), value: as_table(m), origin: p.origin(name, line) });
                }
            }
            "null" => {}
            "normalmap" | "bumpmap" => {
                if o.kind == "normalmap" {
                    self.pass_tex(&mut p, "normalmap", "normalmap", &mut out)?;
                } else {
                    // the height field is the one nested texture, whatever its name
                    let textures: Vec<&str> = self.ids.iter().filter(|(_, o)| o.tag == "texture").map(|(k, _)| k.as_str()).collect();
                    let tex = p.children_where(|n| match &n.prop {
                        Prop::Object(c) => c.tag == "texture",
                        Prop::Ref(id) => textures.contains(&id.as_str()),
                        _ => false,
                    });
                    let [n] = tex.as_slice() else {
                        return Err(p.err(o.line, "texture", format!("{} needs one nested <texture> (it has {})", o.shown(), tex.len())));
                    };
                    let value = self.tex_value(&p, n, "height")?;
                    out.params.push(Param { name: "height".into(), value, origin: p.origin("height", n.line) });
                    if let Some(n) = p.get("scale") {
                        out.params.push(Param { name: "scale".into(), value: p.value(n)?, origin: p.origin("scale", n.line) });
                    }
                }
                for name in ["flip_invalid_normals", "use_shadowing_function"] {
                    if let Some(n) = p.get(name) {
                        out.params.push(Param { name: name.into(), value: p.value(n)?, origin: p.origin(name, n.line) });
                    }
                }
                let (m, line) = self.nested_bsdfs(&mut p, o, field, 1..=1)?.remove(0);
                out.params.push(Param { name: "bsdf".into(), value: as_table(m), origin: p.origin("bsdf", line) });
            }
            k => {
                let supported =
                    "diffuse, conductor, roughconductor, dielectric, thindielectric, roughdielectric, plastic, roughplastic, principled, principledthin, twosided, mask, blendbsdf, null, normalmap, bumpmap";
                return self.lenient_bsdf(o, field, &format!("BSDF `{k}` is not supported yet; supported: {supported}"), o.line);
            }
        }
        p.finish(self)?;
        Ok(out)
    }

    /// The nested BSDFs of an adapter (`twosided`, `mask`, `blendbsdf`), in order, each
    /// mapped, with its line: `<bsdf>` elements or `<ref>`s to them, as many as `count`
    /// allows.
    fn nested_bsdfs(
        &mut self,
        p: &mut Props,
        o: &Obj,
        field: &str,
        count: std::ops::RangeInclusive<usize>,
    ) -> Result<Vec<(Object, u32)>, Error> {
        let mut out = Vec::new();
        for n in p.children() {
            let child = match &n.prop {
                Prop::Object(c) if c.tag == "bsdf" => (**c).clone(),
                Prop::Ref(id) => match self.ids.iter().find(|(k, _)| k == id).map(|(_, o)| o.clone()) {
                    Some(c) if c.tag == "bsdf" => c,
                    Some(c) => return Err(p.err(n.line, "bsdf", format!("`{id}` is {}, not a bsdf", c.shown()))),
                    None => return Err(p.err(n.line, "bsdf", format!("no object has id `{id}`"))),
                },
                _ => return Err(p.err(n.line, "bsdf", format!("{} holds only <bsdf> elements", o.shown()))),
            };
            out.push((self.bsdf(&child, &format!("{field}.bsdf"))?, n.line));
        }
        if !count.contains(&out.len()) {
            let want =
                if count.start() == count.end() { count.start().to_string() } else { format!("{} or {}", count.start(), count.end()) };
            return Err(p.err(o.line, "bsdf", format!("{} needs {want} nested <bsdf> (it has {})", o.shown(), out.len())));
        }
        Ok(out)
    }

    /// The distribution of normals of a rough model: `distribution` (written out, since
    /// Mitsuba's default is beckmann and mcrt's ggx), the roughness and `sample_visible`.
    pub(super) fn microfacet(&mut self, p: &mut Props, o: &Obj, out: &mut Object) -> Result<(), Error> {
        let (d, line) = p.string("distribution")?.unwrap_or(("beckmann".into(), o.line));
        out.params.push(Param { name: "distribution".into(), value: Value::Str(d), origin: p.origin("distribution", line) });
        for name in ["alpha", "alpha_u", "alpha_v"] {
            self.pass_tex(p, name, name, out)?;
        }
        if let Some(n) = p.get("sample_visible") {
            out.params.push(Param { name: "sample_visible".into(), value: p.value(n)?, origin: p.origin("sample_visible", n.line) });
        }
        Ok(())
    }

    /// The property `name` as the parameter `to` of `out`: a value, or a texture (nested, or
    /// named by a `<ref>`), mapped to an inline table.
    pub(super) fn pass_tex(&mut self, p: &mut Props, name: &'static str, to: &str, out: &mut Object) -> Result<(), Error> {
        let Some(n) = p.get(name) else { return Ok(()) };
        let value = self.tex_value(p, n, name)?;
        out.params.push(Param { name: to.to_string(), value, origin: p.origin(name, n.line) });
        Ok(())
    }

    /// The value of the property `n` (called `name`): a value, or a texture (nested, or named
    /// by a `<ref>`) as an inline table.
    pub(super) fn tex_value(&mut self, p: &Props, n: &Named, name: &str) -> Result<Value, Error> {
        Ok(match &n.prop {
            Prop::Object(o) if o.tag == "texture" => self.texture(o, &format!("{}.{name}", p.field))?,
            Prop::Ref(id) => match self.ids.iter().find(|(k, _)| k == id).map(|(_, o)| o.clone()) {
                Some(o) if o.tag == "texture" => self.texture(&o, &format!("texture.{id}"))?,
                Some(o) => return Err(p.err(n.line, name, format!("`{id}` is {}, not a texture", o.shown()))),
                None => return Err(p.err(n.line, name, format!("no object has id `{id}`"))),
            },
            _ => p.value(n)?,
        })
    }

    /// A `<texture>` as the inline table of mcrt's texture of the same kind.
    pub(super) fn texture(&mut self, o: &Obj, field: &str) -> Result<Value, Error> {
        let mut p = Props::new(o, field);
        let mut entries = vec![("type".to_string(), Item { value: Value::Str(o.kind.clone()), line: o.line })];
        let put = |entries: &mut Vec<(String, Item)>, k: &str, value: Value, line: u32| entries.push((k.to_string(), Item { value, line }));
        match o.kind.as_str() {
            "bitmap" => {
                let Some((file, line)) = p.string("filename")? else {
                    return Err(p.err(o.line, "filename", format!("{} needs a `filename`", o.shown())));
                };
                let path = self.reader.resolve(&file).map_err(|why| p.err(line, "filename", why))?;
                put(&mut entries, "file", Value::Str(path.display().to_string()), line);
                for (from, to) in [("filter_type", "filter"), ("wrap_mode", "wrap")] {
                    if let Some((v, line)) = p.string(from)? {
                        put(&mut entries, to, Value::Str(v), line);
                    }
                }
                if let Some(n) = p.get("raw") {
                    put(&mut entries, "raw", p.value(n)?, n.line);
                }
            }
            "checkerboard" => {
                for k in ["color0", "color1"] {
                    if let Some(n) = p.get(k) {
                        put(&mut entries, k, p.value(n)?, n.line);
                    }
                }
            }
            "mesh_attribute" => {
                let Some((name, line)) = p.string("name")? else {
                    return Err(p.err(o.line, "name", format!("{} needs the `name` of the attribute", o.shown())));
                };
                put(&mut entries, "name", Value::Str(name), line);
                if let Some(n) = p.get("scale") {
                    put(&mut entries, "scale", p.value(n)?, n.line);
                }
            }
            k => {
                let why = format!("texture `{k}` is not supported yet; supported: bitmap, checkerboard, mesh_attribute");
                if !self.lenient {
                    return Err(self.unsupported(o, field, &why));
                }
                // leniently: the parameter takes a middle grey
                self.warnings.insert(format!("{}: {why}; rendered as 0.5", o.shown()));
                return Ok(Value::Float(0.5));
            }
        }
        if let Some(n) = p.get("to_uv") {
            put(&mut entries, "to_uv", p.value(n)?, n.line);
        }
        p.finish(self)?;
        Ok(Value::Table(entries))
    }

    /// Under `lenient`, grey diffuse for a BSDF mcrt cannot render (one warning per kind);
    /// otherwise the error.
    pub(super) fn lenient_bsdf(&mut self, o: &Obj, field: &str, why: &str, line: u32) -> Result<Object, Error> {
        if !self.lenient {
            return Err(o.error_at(line, field.to_string(), format!("{}: {why}", o.shown())));
        }
        self.warnings.insert(format!("{}: {why}; rendered as grey diffuse", o.shown()));
        let mut out = object("diffuse", Origin { file: o.file.clone(), line: o.line, field: field.to_string() });
        param(&mut out, "reflectance", Value::Float(0.5));
        Ok(out)
    }
}

/// An object as the inline table of a parameter (`type` first, then its parameters).
pub(super) fn as_table(o: Object) -> Value {
    let mut entries = Vec::with_capacity(o.params.len() + 1);
    if let Some(k) = o.kind {
        entries.push(("type".to_string(), Item { value: Value::Str(k.name), line: k.origin.line }));
    }
    entries.extend(o.params.into_iter().map(|p| (p.name, Item { value: p.value, line: p.origin.line })));
    Value::Table(entries)
}

/// A dielectric interface's `int_ior` (default the named `int_default`) and `ext_ior`
/// (default `air`), each a number or one of Mitsuba's names, written out as numbers.
pub(super) fn indices(p: &mut Props, o: &Obj, out: &mut Object, int_default: &str) -> Result<(), Error> {
    for (name, default) in [("int_ior", int_default), ("ext_ior", "air")] {
        let (v, line) = match p.get(name) {
            None => (dielectric_ior(default).unwrap_or(1.0), o.line),
            Some(Named { prop: Prop::Str(s), line, .. }) => match dielectric_ior(s) {
                Some(v) => (v, *line),
                None => {
                    let names: Vec<&str> = DIELECTRICS.iter().map(|x| x.0).collect();
                    return Err(p.err(*line, name, format!("unknown material `{s}`; known: {}", names.join(", "))));
                }
            },
            Some(Named { prop: Prop::Float(x) | Prop::Constant(x), line, .. }) => (*x, *line),
            Some(Named { prop: Prop::Int(i), line, .. }) => (*i as f64, *line),
            Some(n) => return Err(p.err(n.line, name, format!("expected a <float> or a material name, got <{}>", n.prop.kind()))),
        };
        out.params.push(Param { name: name.into(), value: Value::Float(v), origin: p.origin(name, line) });
    }
    Ok(())
}
