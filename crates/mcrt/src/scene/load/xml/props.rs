//! The second stage: an object element (`<bsdf type="diffuse">` and the like) into an
//! [`Obj`] of typed properties, with Mitsuba's rules for each property tag:
//!
//! - `float`, `integer`, `boolean` (`true`/`false`, any case), `string`;
//! - `rgb` (one number or three, separated by spaces or commas), `srgb` (a 0.x colour in
//!   sRGB encoding, decoded to linear);
//! - `spectrum`: one number (a constant; in an emitter, an equal-energy spectrum of that
//!   value), or `wavelength:value` pairs, integrated against the CIE 1931 curves into linear
//!   sRGB as Mitsuba's RGB variants do it ([`super::spectrum`]);
//! - `point`, `vector`: `value` (one number or three) or `x`, `y`, `z`;
//! - `transform`: `translate`, `rotate` (`x y z` or `value` axis, `angle` in degrees),
//!   `scale` (one number, three, or `x y z`), `matrix` (16 numbers, row by row, or 9) and
//!   `lookat` (`origin`, `target`, optional `up`), each applied after those before it;
//! - `ref` (`id`, optional `name`) and nested objects.

use super::spectrum;
use super::tree::Element;
use crate::error::Error;
use std::sync::Arc;

/// A 4x4 matrix, row by row.
pub type Mat4 = [[f64; 4]; 4];

pub const IDENTITY: Mat4 = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];

/// A property's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Prop {
    Float(f64),
    Int(i64),
    Bool(bool),
    Str(String),
    /// `rgb`, `srgb` or a spectrum, in linear RGB.
    Rgb([f64; 3]),
    /// A spectrum given by one number.
    Constant(f64),
    /// `point` or `vector`.
    Vec3([f64; 3]),
    Transform(Mat4),
    Object(Box<Obj>),
    /// `<ref id=…/>`.
    Ref(String),
}

impl Prop {
    /// What the value is, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Prop::Float(_) => "float",
            Prop::Int(_) => "integer",
            Prop::Bool(_) => "boolean",
            Prop::Str(_) => "string",
            Prop::Rgb(_) => "rgb",
            Prop::Constant(_) => "spectrum",
            Prop::Vec3(_) => "point",
            Prop::Transform(_) => "transform",
            Prop::Object(_) => "object",
            Prop::Ref(_) => "ref",
        }
    }
}

/// A property with its name (objects and refs may have none) and where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    pub name: Option<String>,
    pub prop: Prop,
    pub line: u32,
}

/// An object: its tag (`bsdf`), plugin (`diffuse`), id, and properties in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Obj {
    pub tag: String,
    pub kind: String,
    pub id: Option<String>,
    pub props: Vec<Named>,
    pub file: Arc<str>,
    pub line: u32,
}

/// The tags that make objects.
pub const OBJECT_TAGS: &[&str] =
    &["bsdf", "shape", "emitter", "sensor", "film", "rfilter", "sampler", "integrator", "texture", "medium", "phase", "volume"];

impl Obj {
    /// The object `e` (an element of one of [`OBJECT_TAGS`]) with its properties read.
    pub fn read(e: &Element) -> Result<Obj, Error> {
        e.only_attrs(&e.tag, &["type", "id", "name"])?;
        let Some(kind) = e.attr("type") else { return Err(e.error(e.tag.clone(), format!("{} needs attribute `type`", e.shown()))) };
        let mut o = Obj {
            tag: e.tag.clone(),
            kind: kind.to_string(),
            id: e.attr("id").map(str::to_string),
            props: Vec::with_capacity(e.children.len()),
            file: e.file.clone(),
            line: e.line,
        };
        if let Some(id) = &o.id {
            if id.starts_with('_') {
                return Err(e.error(format!("{}.id", e.tag), format!("`{id}`: ids starting with `_` are reserved")));
            }
        }
        for c in &e.children {
            let prop = property(c, e.tag == "emitter")?;
            let name = c.attr("name").map(str::to_string);
            if name.is_none() && !matches!(prop, Prop::Object(_) | Prop::Ref(_)) {
                return Err(c.error(c.tag.clone(), format!("<{}> needs attribute `name`", c.tag)));
            }
            if let Some(n) = &name {
                if n.starts_with('_') {
                    return Err(c.error(n.clone(), "names starting with `_` are reserved"));
                }
                if o.props.iter().any(|p| p.name.as_deref() == Some(n)) {
                    return Err(c.error(n.clone(), format!("`{n}` is given twice in {}", e.shown())));
                }
            }
            o.props.push(Named { name, prop, line: c.line });
        }
        Ok(o)
    }

    /// The error `FILE:LINE: field: reason` at `line` of this object's file.
    pub fn error_at(&self, line: u32, field: impl Into<String>, reason: impl Into<String>) -> Error {
        Error::scene(&self.file, line as usize, field, reason)
    }

    /// `<bsdf type="diffuse" id="red">` as messages show it.
    pub fn shown(&self) -> String {
        match &self.id {
            Some(id) => format!("<{} type=\"{}\" id=\"{id}\">", self.tag, self.kind),
            None => format!("<{} type=\"{}\">", self.tag, self.kind),
        }
    }
}

fn numbers(e: &Element, field: &str, text: &str) -> Result<Vec<f64>, Error> {
    text.split(|c: char| c == ',' || c.is_whitespace()).filter(|t| !t.is_empty()).map(|t| number(e, field, t)).collect()
}

fn number(e: &Element, field: &str, t: &str) -> Result<f64, Error> {
    match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(e.error(field, format!("`{t}` is not a finite number"))),
        Err(_) => Err(e.error(field, format!("`{t}` is not a number"))),
    }
}

fn need<'a>(e: &'a Element, field: &str, attr: &str) -> Result<&'a str, Error> {
    e.attr(attr).ok_or_else(|| e.error(field, format!("{} needs attribute `{attr}`", e.shown())))
}

/// Properties whose colours may exceed 1 (indices of refraction).
const UNBOUNDED: &[&str] = &["eta", "k", "int_ior", "ext_ior"];

/// One child element of an object (an emitter when `in_emitter`) as a property.
fn property(e: &Element, in_emitter: bool) -> Result<Prop, Error> {
    let field = e.attr("name").unwrap_or(&e.tag).to_string();
    let leaf = |allowed: &[&str]| -> Result<(), Error> {
        e.only_attrs(&field, allowed)?;
        if let Some(c) = e.children.first() {
            return Err(c.error(field.clone(), format!("{} cannot hold {}", e.shown(), c.shown())));
        }
        Ok(())
    };
    match e.tag.as_str() {
        "float" => {
            leaf(&["name", "value"])?;
            Ok(Prop::Float(number(e, &field, need(e, &field, "value")?)?))
        }
        "integer" => {
            leaf(&["name", "value"])?;
            let v = need(e, &field, "value")?;
            v.trim().parse::<i64>().map(Prop::Int).map_err(|_| e.error(field.clone(), format!("`{v}` is not an integer")))
        }
        "boolean" => {
            leaf(&["name", "value"])?;
            match need(e, &field, "value")?.to_ascii_lowercase().as_str() {
                "true" => Ok(Prop::Bool(true)),
                "false" => Ok(Prop::Bool(false)),
                v => Err(e.error(field, format!("`{v}` is not a boolean: must be true or false"))),
            }
        }
        "string" => {
            leaf(&["name", "value"])?;
            Ok(Prop::Str(need(e, &field, "value")?.to_string()))
        }
        "rgb" | "srgb" => {
            leaf(&["name", "value"])?;
            let v = numbers(e, &field, need(e, &field, "value")?)?;
            let mut c = match v.as_slice() {
                [x] => [*x; 3],
                [r, g, b] => [*r, *g, *b],
                _ => return Err(e.error(field, format!("<{}> needs one or three numbers, got {}", e.tag, v.len()))),
            };
            if e.tag == "srgb" {
                c = c.map(spectrum::srgb_to_linear);
            }
            Ok(Prop::Rgb(c))
        }
        "spectrum" => {
            leaf(&["name", "value", "filename"])?;
            if e.attr("filename").is_some() {
                return Err(e.error(field, "spectra from files are not supported; give wavelength:value pairs in `value`"));
            }
            let v = need(e, &field, "value")?;
            let tokens: Vec<&str> = v.split(|c: char| c == ',' || c.is_whitespace()).filter(|t| !t.is_empty()).collect();
            if let [one] = tokens.as_slice() {
                if !one.contains(':') {
                    let v = number(e, &field, one)?;
                    // an emitter's constant spectrum is an equal-energy one (white is then
                    // not (1, 1, 1) in sRGB), as Mitsuba's RGB variants take it
                    if in_emitter {
                        return Ok(Prop::Rgb(spectrum::pairs_to_rgb(&[(360.0, v), (830.0, v)], true, false)));
                    }
                    return Ok(Prop::Constant(v));
                }
            }
            let mut pairs = Vec::with_capacity(tokens.len());
            for t in tokens {
                let Some((w, x)) = t.split_once(':') else {
                    return Err(e.error(field, format!("`{t}`: a spectrum is one number or wavelength:value pairs")));
                };
                pairs.push((number(e, &field, w)?, number(e, &field, x)?));
            }
            if pairs.windows(2).any(|w| w[1].0 <= w[0].0) {
                return Err(e.error(field, "the wavelengths must increase"));
            }
            let bounded = !(in_emitter || UNBOUNDED.contains(&field.as_str()));
            Ok(Prop::Rgb(spectrum::pairs_to_rgb(&pairs, in_emitter, bounded)))
        }
        "point" | "vector" => {
            leaf(&["name", "value", "x", "y", "z"])?;
            Ok(Prop::Vec3(xyz(e, &field, 0.0)?))
        }
        "transform" => {
            e.only_attrs(&field, &["name"])?;
            let mut m = IDENTITY;
            for op in &e.children {
                m = mul(&transform_op(op, &field)?, &m);
            }
            Ok(Prop::Transform(m))
        }
        "ref" => {
            leaf(&["name", "id"])?;
            Ok(Prop::Ref(need(e, &field, "id")?.to_string()))
        }
        t if OBJECT_TAGS.contains(&t) => Ok(Prop::Object(Box::new(Obj::read(e)?))),
        t => Err(e.error(field, format!("unexpected element <{t}>"))),
    }
}

/// `value` (one number or three) or `x`, `y`, `z` (each `missing` when absent).
fn xyz(e: &Element, field: &str, missing: f64) -> Result<[f64; 3], Error> {
    if let Some(v) = e.attr("value") {
        if e.attr("x").is_some() || e.attr("y").is_some() || e.attr("z").is_some() {
            return Err(e.error(field, format!("{} mixes `value` with `x`/`y`/`z`", e.shown())));
        }
        return match numbers(e, field, v)?.as_slice() {
            [a] => Ok([*a; 3]),
            [a, b, c] => Ok([*a, *b, *c]),
            n => Err(e.error(field, format!("`value` needs one or three numbers, got {}", n.len()))),
        };
    }
    let mut out = [missing; 3];
    for (i, k) in ["x", "y", "z"].iter().enumerate() {
        if let Some(v) = e.attr(k) {
            out[i] = number(e, field, v)?;
        }
    }
    Ok(out)
}

fn vec_attr(e: &Element, field: &str, attr: &str) -> Result<[f64; 3], Error> {
    match numbers(e, field, need(e, field, attr)?)?.as_slice() {
        [a, b, c] => Ok([*a, *b, *c]),
        n => Err(e.error(field, format!("`{attr}` needs three numbers, got {}", n.len()))),
    }
}

fn transform_op(e: &Element, field: &str) -> Result<Mat4, Error> {
    if let Some(c) = e.children.first() {
        return Err(c.error(field, format!("{} cannot hold {}", e.shown(), c.shown())));
    }
    let mut m = IDENTITY;
    match e.tag.as_str() {
        "translate" => {
            e.only_attrs(field, &["value", "x", "y", "z"])?;
            let t = xyz(e, field, 0.0)?;
            (0..3).for_each(|i| m[i][3] = t[i]);
        }
        "scale" => {
            e.only_attrs(field, &["value", "x", "y", "z"])?;
            let s = xyz(e, field, 1.0)?;
            (0..3).for_each(|i| m[i][i] = s[i]);
        }
        "rotate" => {
            e.only_attrs(field, &["value", "x", "y", "z", "angle"])?;
            let axis = xyz(e, field, 0.0)?;
            let angle = number(e, field, need(e, field, "angle")?)?;
            let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            if len == 0.0 {
                return Err(e.error(field, "<rotate> needs a non-zero axis"));
            }
            m = rotation(axis.map(|a| a / len), angle.to_radians());
        }
        "matrix" => {
            e.only_attrs(field, &["value"])?;
            let v = numbers(e, field, need(e, field, "value")?)?;
            match v.len() {
                16 => (0..16).for_each(|k| m[k / 4][k % 4] = v[k]),
                9 => (0..9).for_each(|k| m[k / 3][k % 3] = v[k]),
                n => return Err(e.error(field, format!("<matrix> needs 16 or 9 numbers, got {n}"))),
            }
        }
        "lookat" => {
            e.only_attrs(field, &["origin", "target", "up"])?;
            let o = vec_attr(e, field, "origin")?;
            let t = vec_attr(e, field, "target")?;
            let up = if e.attr("up").is_some() { vec_attr(e, field, "up")? } else { [0.0; 3] };
            m = look_at(o, t, up).ok_or_else(|| e.error(field, "<lookat> needs target ≠ origin and up not along the view"))?;
        }
        t => return Err(e.error(field, format!("unexpected <{t}> in a transform; accepted: translate, rotate, scale, matrix, lookat"))),
    }
    Ok(m)
}

pub fn mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

/// Rotation by `angle` radians about the unit `axis`, counter-clockwise looking down it.
fn rotation(a: [f64; 3], angle: f64) -> Mat4 {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let [x, y, z] = a;
    [
        [x * x * t + c, x * y * t - z * s, x * z * t + y * s, 0.0],
        [x * y * t + z * s, y * y * t + c, y * z * t - x * s, 0.0],
        [x * z * t - y * s, y * z * t + x * s, z * z * t + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: [f64; 3]) -> Option<[f64; 3]> {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (l > 0.0 && l.is_finite()).then(|| a.map(|x| x / l))
}

/// The camera-to-world matrix that puts the origin at `o` looking at `t`: columns `left =
/// up × dir`, `up' = dir × left`, `dir`, `o` (Mitsuba's convention). A zero `up` picks one
/// perpendicular to the view.
fn look_at(o: [f64; 3], t: [f64; 3], up: [f64; 3]) -> Option<Mat4> {
    let dir = normalize(sub(t, o))?;
    let up = if up == [0.0; 3] {
        // any vector perpendicular to dir (the frame Mitsuba builds around it)
        if dir[2].abs() < 0.9 {
            cross([0.0, 0.0, 1.0], dir)
        } else {
            cross([1.0, 0.0, 0.0], dir)
        }
    } else {
        up
    };
    let left = normalize(cross(up, dir))?;
    let new_up = cross(dir, left);
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][0] = left[i];
        m[i][1] = new_up[i];
        m[i][2] = dir[i];
        m[i][3] = o[i];
    }
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load::xml::tree::Reader;
    use std::path::Path;

    fn obj(text: &str) -> Result<Obj, Error> {
        let root = Reader::new(&[], Path::new(".")).read_scene(&format!("<scene version=\"3.0.0\">{text}</scene>"), "t.xml")?;
        Obj::read(&root.children[0])
    }

    fn apply(m: &Mat4, p: [f64; 3]) -> [f64; 3] {
        let mut o = [0.0; 3];
        for (i, x) in o.iter_mut().enumerate() {
            *x = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
        }
        o
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12)
    }

    #[test]
    fn properties_are_typed_as_mitsuba_reads_them() {
        let o = obj(r#"<bsdf type="x" id="m"><float name="f" value="0.5"/><integer name="i" value="-3"/>
            <boolean name="b" value="TRUE"/><string name="s" value="a b"/><rgb name="c" value="0.1, 0.2 0.3"/>
            <rgb name="g" value="0.5"/><spectrum name="k" value="2"/><point name="p" x="1" z="2"/>
            <vector name="v" value="4"/><ref id="other"/></bsdf>"#)
        .unwrap();
        let p: Vec<&Prop> = o.props.iter().map(|n| &n.prop).collect();
        assert_eq!(p[0], &Prop::Float(0.5));
        assert_eq!(p[1], &Prop::Int(-3));
        assert_eq!(p[2], &Prop::Bool(true));
        assert_eq!(p[3], &Prop::Str("a b".into()));
        assert_eq!(p[4], &Prop::Rgb([0.1, 0.2, 0.3]));
        assert_eq!(p[5], &Prop::Rgb([0.5; 3]));
        assert_eq!(p[6], &Prop::Constant(2.0));
        assert_eq!(p[7], &Prop::Vec3([1.0, 0.0, 2.0]));
        assert_eq!(p[8], &Prop::Vec3([4.0; 3]));
        assert_eq!(p[9], &Prop::Ref("other".into()));
        assert_eq!(o.id.as_deref(), Some("m"));
    }

    #[test]
    fn transform_steps_apply_in_the_order_written() {
        // translate then scale: p -> 2 (p + t)
        let o = obj(r#"<shape type="x"><transform name="to_world"><translate x="1"/><scale value="2"/></transform></shape>"#).unwrap();
        let Prop::Transform(m) = &o.props[0].prop else { panic!() };
        assert!(close(apply(m, [0.0, 0.0, 0.0]), [2.0, 0.0, 0.0]));
        // a quarter turn about z takes x to y
        let o = obj(r#"<shape type="x"><transform name="t"><rotate z="1" angle="90"/></transform></shape>"#).unwrap();
        let Prop::Transform(m) = &o.props[0].prop else { panic!() };
        assert!(close(apply(m, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]));
        // lookat: camera +z goes to the view direction, the origin to the eye, +y to up
        let o =
            obj(r#"<sensor type="x"><transform name="t"><lookat origin="0 0 5" target="0 0 0" up="0 1 0"/></transform></sensor>"#).unwrap();
        let Prop::Transform(m) = &o.props[0].prop else { panic!() };
        assert!(close(apply(m, [0.0, 0.0, 0.0]), [0.0, 0.0, 5.0]));
        assert!(close(apply(m, [0.0, 0.0, 1.0]), [0.0, 0.0, 4.0]));
        assert!(close(apply(m, [0.0, 1.0, 0.0]), [0.0, 1.0, 5.0]));
        // camera +x (left) is up x dir = y x -z = -x
        assert!(close(apply(m, [1.0, 0.0, 0.0]), [-1.0, 0.0, 5.0]));
        let o =
            obj(r#"<shape type="x"><transform name="t"><matrix value="1 0 0 3 0 1 0 0 0 0 1 0 0 0 0 1"/></transform></shape>"#).unwrap();
        let Prop::Transform(m) = &o.props[0].prop else { panic!() };
        assert!(close(apply(m, [0.0; 3]), [3.0, 0.0, 0.0]));
    }

    #[test]
    fn bad_properties_are_located() {
        for (text, needle) in [
            ("<bsdf type=\"x\">\n<float name=\"a\" value=\"abc\"/></bsdf>", "`abc` is not a number"),
            ("<bsdf type=\"x\">\n<rgb name=\"a\" value=\"1 2\"/></bsdf>", "one or three"),
            ("<bsdf type=\"x\">\n<boolean name=\"a\" value=\"yes\"/></bsdf>", "true or false"),
            ("<bsdf type=\"x\">\n<float name=\"a\" value=\"1\"/><float name=\"a\" value=\"2\"/></bsdf>", "given twice"),
            ("<bsdf type=\"x\">\n<transform name=\"t\"><skew/></transform></bsdf>", "unexpected <skew>"),
            ("<bsdf type=\"x\">\n<banana name=\"a\"/></bsdf>", "unexpected element <banana>"),
            ("<bsdf type=\"x\">\n<float name=\"a\" value=\"1\" units=\"m\"/></bsdf>", "unexpected attribute `units`"),
        ] {
            let err = obj(text).unwrap_err().to_string();
            assert!(err.contains("t.xml:2") && err.contains(needle), "{text}: {err}");
        }
    }
}
