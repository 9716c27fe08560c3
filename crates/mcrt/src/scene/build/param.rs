//! Typed parameters: the table type every kind of object is described by, and the checked
//! reading of an object's parameters against it.
//!
//! A kind lists its parameters once, as [`Param`] entries (name, type with its rule,
//! default). That list says what is allowed (for the "not a parameter of `X`; allowed: …"
//! messages) and [`Args::read`] reads and checks every value by it, so the kind's
//! constructor only combines values already known good:
//!
//! ```text
//! Param::new("exponent", Ty::Float(POSITIVE), Default::Num(30.0))
//! ```

use super::transform::transform;
use crate::error::Error;
use crate::math::{Rgb, Transform, Vec3};
use crate::scene::desc::{Item, Object, Origin, Value};

/// A rule for a number: `ok` says whether it holds, `rule` says it in a message.
#[derive(Clone, Copy)]
pub struct Rule {
    pub ok: fn(f32) -> bool,
    pub rule: &'static str,
}

pub const POSITIVE: Rule = Rule { ok: |x| x.is_finite() && x > 0.0, rule: "must be a positive finite number" };
pub const NON_NEGATIVE: Rule = Rule { ok: |x| x.is_finite() && x >= 0.0, rule: "must be finite and non-negative" };
pub const ANY: Rule = Rule { ok: |_| true, rule: "" };

/// The type of a parameter, with the rule its values obey.
#[derive(Clone, Copy)]
pub enum Ty {
    /// An RGB colour, one number or `[r, g, b]`: finite, non-negative, each channel at most
    /// the bound when there is one (reflectances: 1).
    Rgb(Option<f32>),
    /// An RGB colour as [`Ty::Rgb`], or a texture: a table with its `type`.
    Tex(Option<f32>),
    Float(Rule),
    /// An index of refraction: a positive number, or the name of a dielectric
    /// ([`crate::bsdf::fresnel::DIELECTRICS`]: `"water"`, `"bk7"`, …).
    Ior,
    /// A number as [`Ty::Float`], or a texture (read as a scalar).
    FloatTex(Rule),
    /// An integer in `lo..=hi`.
    Int(i64, i64),
    Bool,
    /// Three finite numbers `[x, y, z]`.
    Vec3,
    /// One of the names; the word says what they are in messages (`axis`, `sampling`).
    Name(&'static [&'static str], &'static str),
    /// A string (a file name).
    Str,
    /// The id of another object.
    Ref,
    /// A transform (`to_world`): a 4x4 matrix or a list of steps.
    Transform,
    /// A nested object (an emitter).
    Object,
    /// A nested object given by its kind's name alone (`"gaussian"`) or as a table with its
    /// `type` and parameters (`{ type = "gaussian", stddev = 0.5 }`): a filter.
    Kind,
    /// A list of `[x, y, z]` (vertices, normals), each finite.
    Points,
    /// A list of `[i, j, k]` integers (triangles).
    Triples,
}

/// What a parameter is when it is not given.
#[derive(Clone, Copy)]
pub enum Default {
    /// Must be given.
    Required,
    /// May be left out; the kind decides what that means.
    Absent,
    /// A number (a colour's every channel, a vector's every component).
    Num(f32),
    Int(i64),
    Bool(bool),
    Name(&'static str),
}

/// One entry of a kind's table.
#[derive(Clone, Copy)]
pub struct Param {
    pub name: &'static str,
    pub ty: Ty,
    pub default: Default,
}

impl Param {
    pub const fn new(name: &'static str, ty: Ty, default: Default) -> Self {
        Param { name, ty, default }
    }
}

/// One kind of object: its name, its parameters, and how it is built from them (in a
/// context `C`, such as the shapes built so far).
pub struct KindDef<T, C: ?Sized = ()> {
    pub name: &'static str,
    pub params: &'static [Param],
    pub build: fn(&Args, &mut C) -> Result<T, Error>,
}

/// A value read and checked by its [`Ty`].
#[derive(Clone, Debug)]
pub enum Val {
    Rgb(Rgb),
    Float(f32),
    Int(i64),
    Bool(bool),
    Vec3(Vec3),
    Name(&'static str),
    Str(String),
    Transform(Transform),
    Object(Object),
    Points(Vec<Vec3>),
    Triples(Vec<(Origin, [i64; 3])>),
}

/// The parameters of one object, read by the tables of its kind.
pub struct Args<'a> {
    pub obj: &'a Object,
    pub kind: &'a str,
    /// The parameters every kind of the family takes, then the kind's own.
    common: &'static [Param],
    own: &'static [Param],
    /// By parameter, in the order of the tables: the value and where it was given.
    vals: Vec<(&'static str, Option<Val>, Option<&'a Origin>)>,
}

/// Finds the kind an object names among `kinds` (or `default` when it names none);
/// `hint` follows the list of kinds in messages.
pub fn find_kind<'k, T, C: ?Sized>(
    kinds: &'k [KindDef<T, C>],
    obj: &Object,
    what: &str,
    default: Option<&str>,
    hint: &str,
) -> Result<&'k KindDef<T, C>, Error> {
    let names = || kinds.iter().map(|k| k.name).collect::<Vec<_>>().join(", ");
    let (name, origin) = match (&obj.kind, default) {
        (Some(k), _) => (k.name.as_str(), k.origin.clone()),
        (None, Some(d)) => (d, obj.origin.clone()),
        (None, None) => {
            return Err(obj.origin.child("type", obj.origin.line).error(format!("missing field `type`; allowed: {}{hint}", names())))
        }
    };
    kinds.iter().find(|k| k.name == name).ok_or_else(|| origin.error(format!("unknown {what} `{name}`; allowed: {}{hint}", names())))
}

/// Builds `obj` as the kind it names among `kinds` (a `what`, `default` when it names none;
/// `hint` follows the list of kinds in messages), in the context `ctx`.
pub fn build_one<T, C: ?Sized>(
    kinds: &'static [KindDef<T, C>],
    obj: &Object,
    (what, default, hint): (&str, Option<&str>, &str),
    ctx: &mut C,
) -> Result<T, Error> {
    let kind = find_kind(kinds, obj, what, default, hint)?;
    let a = Args::read(obj, kind.name, (&[], kind.params), kinds.iter().map(|k| k.params), true)?;
    (kind.build)(&a, ctx)
}

impl<'a> Args<'a> {
    /// Reads `obj` as a `kind` taking the parameters `(common, own)`; `others` are the
    /// tables of the other kinds of the same family, so that a parameter of another kind
    /// is named as such. `typed`: whether the object may name a kind.
    pub fn read(
        obj: &'a Object,
        kind: &'a str,
        (common, own): (&'static [Param], &'static [Param]),
        mut others: impl Iterator<Item = &'static [Param]>,
        typed: bool,
    ) -> Result<Args<'a>, Error> {
        let tables = [common, own];
        if let (false, Some(k)) = (typed, &obj.kind) {
            return Err(k.origin.error(unknown_field("type", &tables, false)));
        }
        let known = |n: &str| tables.iter().any(|t| t.iter().any(|p| p.name == n));
        if let Some(p) = obj.params.iter().find(|p| !known(&p.name)) {
            return Err(if others.any(|t| t.iter().any(|q| q.name == p.name)) {
                let names: Vec<&str> = own.iter().map(|q| q.name).collect();
                let list = if names.is_empty() { String::new() } else { format!("; allowed: {}", names.join(", ")) };
                p.origin.error(format!("not a parameter of `{kind}`{list}"))
            } else {
                p.origin.error(unknown_field(&p.name, &tables, typed))
            });
        }
        let mut vals = Vec::with_capacity(common.len() + own.len());
        for def in common.iter().chain(own) {
            let given = obj.param(def.name);
            let val = match given {
                Some(p) => Some(read_value(&p.value, def.ty, &p.origin)?),
                None => {
                    if let Default::Required = def.default {
                        let at = obj.origin.child(def.name, obj.origin.line);
                        return Err(at.error(format!("missing field `{}` (`{kind}` needs it)", def.name)));
                    }
                    None
                }
            };
            vals.push((def.name, val, given.map(|p| &p.origin)));
        }
        Ok(Args { obj, kind, common, own, vals })
    }

    fn slot(&self, name: &str) -> (&Option<Val>, Default) {
        let i =
            self.vals.iter().position(|(n, ..)| *n == name).unwrap_or_else(|| panic!("`{name}` is not in the tables of `{}`", self.kind));
        let def = self.common.iter().chain(self.own).find(|p| p.name == name).map_or(Default::Absent, |p| p.default);
        (&self.vals[i].1, def)
    }

    /// The value of `name` as given, if it was.
    pub fn given(&self, name: &str) -> Option<&Val> {
        self.slot(name).0.as_ref()
    }

    /// Where `name` was given, or else where the object starts, named `field.name`.
    pub fn origin(&self, name: &str) -> Origin {
        match self.vals.iter().find(|(n, ..)| *n == name).and_then(|v| v.2) {
            Some(o) => o.clone(),
            None => self.obj.origin.child(name, self.obj.origin.line),
        }
    }

    /// An error about `name`, at its line (or the object's when it was not given).
    pub fn err<T>(&self, name: &str, reason: impl Into<String>) -> Result<T, Error> {
        Err(self.origin(name).error(reason))
    }

    pub fn rgb(&self, name: &str) -> Rgb {
        match self.slot(name) {
            (Some(Val::Rgb(c)), _) => *c,
            (_, Default::Num(x)) => Rgb::splat(x),
            _ => Rgb::BLACK,
        }
    }

    pub fn float(&self, name: &str) -> f32 {
        match self.slot(name) {
            (Some(Val::Float(x)), _) => *x,
            (_, Default::Num(x)) => x,
            _ => 0.0,
        }
    }

    pub fn int(&self, name: &str) -> i64 {
        match self.slot(name) {
            (Some(Val::Int(x)), _) => *x,
            (_, Default::Int(x)) => x,
            _ => 0,
        }
    }

    pub fn flag(&self, name: &str) -> bool {
        match self.slot(name) {
            (Some(Val::Bool(b)), _) => *b,
            (_, Default::Bool(b)) => b,
            _ => false,
        }
    }

    pub fn vec3(&self, name: &str) -> Vec3 {
        match self.slot(name) {
            (Some(Val::Vec3(v)), _) => *v,
            (_, Default::Num(x)) => Vec3::splat(x),
            _ => Vec3::ZERO,
        }
    }

    pub fn name(&self, name: &str) -> &'static str {
        match self.slot(name) {
            (Some(Val::Name(s)), _) => s,
            (_, Default::Name(s)) => s,
            _ => "",
        }
    }

    pub fn str(&self, name: &str) -> Option<&str> {
        match self.given(name) {
            Some(Val::Str(s)) => Some(s),
            _ => None,
        }
    }

    pub fn transform(&self, name: &str) -> Transform {
        match self.given(name) {
            Some(Val::Transform(t)) => *t,
            _ => Transform::IDENTITY,
        }
    }

    pub fn object(&self, name: &str) -> Option<&Object> {
        match self.given(name) {
            Some(Val::Object(o)) => Some(o),
            _ => None,
        }
    }

    pub fn points(&self, name: &str) -> Option<&[Vec3]> {
        match self.given(name) {
            Some(Val::Points(p)) => Some(p),
            _ => None,
        }
    }

    pub fn triples(&self, name: &str) -> Option<&[(Origin, [i64; 3])]> {
        match self.given(name) {
            Some(Val::Triples(t)) => Some(t),
            _ => None,
        }
    }
}

/// "unknown field `k`, expected one of `type`, `a`, `b`" over the parameters of `tables`.
fn unknown_field(k: &str, tables: &[&'static [Param]; 2], typed: bool) -> String {
    let names: Vec<String> =
        typed.then_some("type").into_iter().chain(tables.iter().flat_map(|t| t.iter().map(|p| p.name))).map(|n| format!("`{n}`")).collect();
    format!("unknown field `{k}`, expected one of {}", names.join(", "))
}

fn invalid(v: &Value, expected: &str) -> String {
    format!("invalid type: {}, expected {expected}", v.describe())
}

/// Three finite numbers, or a message.
fn three(v: &Value) -> Result<[f32; 3], String> {
    let xs = match v {
        Value::List(l) if l.len() == 3 => l.iter().map(|i| i.value.number().map(|x| x as f32)).collect::<Option<Vec<f32>>>(),
        _ => None,
    };
    let Some(xs) = xs else {
        return Err(match v {
            Value::List(l) => format!("expected [x, y, z] (3 numbers), got an array of {} values", l.len()),
            other => invalid(other, "[x, y, z] (3 numbers)"),
        });
    };
    let a = [xs[0], xs[1], xs[2]];
    if a.iter().any(|x| !x.is_finite()) {
        return Err(format!("must be finite, got {a:?}"));
    }
    Ok(a)
}

/// An RGB value: one number or three; finite, non-negative, and at most `max` if given.
pub fn read_rgb(v: &Value, max: Option<f32>) -> Result<Rgb, String> {
    let c = match v {
        Value::Int(_) | Value::Float(_) => Rgb::splat(v.number().unwrap_or(f64::NAN) as f32),
        Value::List(a) if a.len() == 3 && a.iter().all(|x| x.value.number().is_some()) => {
            let n = |i: usize| a[i].value.number().unwrap_or(0.0) as f32;
            Rgb::new(n(0), n(1), n(2))
        }
        other => return Err(format!("expected an RGB colour (a number or [r, g, b]), got {}", type_name(other))),
    };
    for x in c.to_array() {
        if !x.is_finite() || x < 0.0 {
            return Err(format!("must be finite and non-negative, got {:?}", c.to_array()));
        }
        if let Some(m) = max.filter(|&m| x > m) {
            return Err(format!("must be at most {m}, got {:?}", c.to_array()));
        }
    }
    Ok(c)
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Bool(_) => "boolean",
        Value::Int(_) => "integer",
        Value::Float(_) => "float",
        Value::Str(_) | Value::Ref(_) => "string",
        Value::List(_) => "array",
        Value::Table(_) => "table",
    }
}

/// Reads one value by its type; a bad element of a list is reported at its own line.
fn read_value(v: &Value, ty: Ty, at: &Origin) -> Result<Val, Error> {
    let bad = |m: String| at.error(m);
    Ok(match (ty, v) {
        (Ty::Tex(_) | Ty::FloatTex(_), Value::Table(t)) => Val::Object(Object::from_entries(t.clone(), at.clone())?),
        (Ty::Rgb(max), v) => Val::Rgb(read_rgb(v, max).map_err(bad)?),
        (Ty::Tex(max), v) => Val::Rgb(read_rgb(v, max).map_err(|m| match v {
            Value::Int(_) | Value::Float(_) | Value::List(_) => bad(m),
            _ => bad(format!("{m}, or a texture (a table with `type`)")),
        })?),
        (Ty::FloatTex(r), v) => return read_value(v, Ty::Float(r), at),
        (Ty::Float(r), Value::Int(_) | Value::Float(_)) => {
            let x = v.number().unwrap_or(f64::NAN) as f32;
            if !(r.ok)(x) {
                return Err(bad(format!("{}, got {x}", r.rule)));
            }
            Val::Float(x)
        }
        (Ty::Float(_), v) => return Err(bad(invalid(v, "a number"))),
        (Ty::Ior, Value::Str(name)) => match crate::bsdf::fresnel::dielectric_ior(name) {
            Some(x) => Val::Float(x as f32),
            None => {
                let names: Vec<&str> = crate::bsdf::fresnel::DIELECTRICS.iter().map(|d| d.0).collect();
                return Err(bad(format!("unknown material `{}`; known: {}", name.escape_debug(), names.join(", "))));
            }
        },
        (Ty::Ior, v) => return read_value(v, Ty::Float(POSITIVE), at),
        (Ty::Int(lo, hi), Value::Int(x)) => {
            if !(lo..=hi).contains(x) {
                return Err(bad(format!("must be in {lo}..={hi}, got {x}")));
            }
            Val::Int(*x)
        }
        (Ty::Int(..), v) => return Err(bad(invalid(v, "an integer"))),
        (Ty::Bool, Value::Bool(b)) => Val::Bool(*b),
        (Ty::Bool, v) => return Err(bad(invalid(v, "a boolean"))),
        (Ty::Vec3, v) => Val::Vec3(Vec3::from_array(three(v).map_err(bad)?)),
        (Ty::Name(names, what), Value::Str(s)) => match names.iter().find(|n| *n == s) {
            Some(n) => Val::Name(n),
            None => return Err(bad(format!("unknown {what} `{s}`; allowed: {}", names.join(", ")))),
        },
        (Ty::Name(..), v) => return Err(bad(invalid(v, "a string"))),
        (Ty::Str | Ty::Ref, Value::Str(s) | Value::Ref(s)) => Val::Str(s.clone()),
        (Ty::Str | Ty::Ref, v) => return Err(bad(invalid(v, "a string"))),
        (Ty::Transform, Value::List(steps)) => Val::Transform(transform(steps, at)?),
        (Ty::Transform, v) => return Err(bad(invalid(v, "a 4x4 matrix or a list of steps such as [{ translate = [x, y, z] }]"))),
        (Ty::Object, Value::Table(t)) => Val::Object(Object::from_entries(t.clone(), at.clone())?),
        (Ty::Object, v) => return Err(bad(invalid(v, "a table"))),
        (Ty::Kind, Value::Str(s)) => {
            let kind = Some(crate::scene::desc::Kind { name: s.clone(), origin: at.clone() });
            Val::Object(Object { id: None, kind, params: Vec::new(), origin: at.clone() })
        }
        (Ty::Kind, Value::Table(t)) => Val::Object(Object::from_entries(t.clone(), at.clone())?),
        (Ty::Kind, v) => return Err(bad(invalid(v, "a name or a table with `type`"))),
        (Ty::Points, Value::List(l)) => Val::Points(each(l, at, |v| three(v).map(Vec3::from_array))?),
        (Ty::Triples, Value::List(l)) => {
            let read = |v: &Value| match v {
                Value::List(t) if t.len() == 3 => match (&t[0].value, &t[1].value, &t[2].value) {
                    (Value::Int(a), Value::Int(b), Value::Int(c)) => Ok([*a, *b, *c]),
                    _ => Err("expected [i, j, k] (3 integers)".to_string()),
                },
                other => Err(invalid(other, "[i, j, k] (3 integers)")),
            };
            let vals = each(l, at, read)?;
            Val::Triples(l.iter().enumerate().zip(vals).map(|((j, it), t)| (element(at, j, it), t)).collect())
        }
        (Ty::Points | Ty::Triples, v) => return Err(bad(invalid(v, "an array"))),
    })
}

/// The place of element `j` of the list at `at`: `field[j]` at its own line.
pub fn element(at: &Origin, j: usize, it: &Item) -> Origin {
    Origin { file: at.file.clone(), line: it.line, field: format!("{}[{j}]", at.field) }
}

fn each<T>(l: &[Item], at: &Origin, read: impl Fn(&Value) -> Result<T, String>) -> Result<Vec<T>, Error> {
    l.iter().enumerate().map(|(j, it)| read(&it.value).map_err(|m| element(at, j, it).error(m))).collect()
}

#[cfg(test)]
mod tests {
    use super::Default::{Num, Required};
    use super::*;
    use crate::scene::desc::Param as Given;

    const OWN: &[Param] = &[Param::new("size", Ty::Float(POSITIVE), Num(2.0)), Param::new("count", Ty::Int(1, 9), Required)];
    const OTHER: &[Param] = &[Param::new("colour", Ty::Rgb(Some(1.0)), Num(0.5))];

    fn obj(params: &[(&str, Value, u32)]) -> Object {
        let origin = Origin { file: "t.toml".into(), line: 1, field: "things[0]".into() };
        let params =
            params.iter().map(|(n, v, line)| Given { name: n.to_string(), value: v.clone(), origin: origin.child(n, *line) }).collect();
        Object { id: None, kind: None, params, origin }
    }

    fn read(o: &Object) -> Result<Args<'_>, String> {
        Args::read(o, "thing", (&[], OWN), [OWN, OTHER].into_iter(), true).map_err(|e| e.to_string())
    }

    #[test]
    fn values_are_read_by_type_with_defaults() {
        let o = obj(&[("count", Value::Int(3), 2)]);
        let a = read(&o).unwrap();
        assert_eq!((a.int("count"), a.float("size")), (3, 2.0));
        assert!(a.given("size").is_none());
        assert_eq!(a.origin("size").line, 1, "an absent parameter is placed at its object");
    }

    #[test]
    fn each_refusal_names_line_and_field() {
        let e = read(&obj(&[])).err().expect("refused");
        assert_eq!(e, "t.toml:1: things[0].count: missing field `count` (`thing` needs it)");
        let e = read(&obj(&[("count", Value::Int(10), 4)])).err().expect("refused");
        assert_eq!(e, "t.toml:4: things[0].count: must be in 1..=9, got 10");
        let e = read(&obj(&[("count", Value::Int(1), 2), ("size", Value::Str("big".into()), 3)])).err().expect("refused");
        assert_eq!(e, "t.toml:3: things[0].size: invalid type: string \"big\", expected a number");
        let e = read(&obj(&[("count", Value::Int(1), 2), ("size", Value::Float(-1.0), 5)])).err().expect("refused");
        assert_eq!(e, "t.toml:5: things[0].size: must be a positive finite number, got -1");
    }

    #[test]
    fn a_parameter_of_another_kind_is_told_from_an_unknown_one() {
        let e = read(&obj(&[("colour", Value::Float(0.5), 6)])).err().expect("refused");
        assert_eq!(e, "t.toml:6: things[0].colour: not a parameter of `thing`; allowed: size, count");
        let e = read(&obj(&[("color", Value::Float(0.5), 7)])).err().expect("refused");
        assert_eq!(e, "t.toml:7: things[0].color: unknown field `color`, expected one of `type`, `size`, `count`");
    }

    #[test]
    fn list_elements_are_reported_at_their_own_line() {
        let item = |value, line| Item { value, line };
        let good = Value::List(vec![item(Value::Int(0), 3), item(Value::Int(1), 3), item(Value::Int(2), 3)]);
        let bad = Value::List(vec![item(Value::Int(0), 4), item(Value::Float(f64::NAN), 4), item(Value::Int(2), 4)]);
        let at = Origin { file: "t.toml".into(), line: 2, field: "shapes[0].vertices".into() };
        let e = read_value(&Value::List(vec![item(good, 3), item(bad, 4)]), Ty::Points, &at).unwrap_err().to_string();
        assert!(e.starts_with("t.toml:4: shapes[0].vertices[1]: must be finite"), "{e}");
    }

    #[test]
    fn colours_take_one_number_or_three_within_the_bound() {
        let three = |a: f64, b: f64, c: f64| Value::List([a, b, c].iter().map(|&x| Item { value: Value::Float(x), line: 1 }).collect());
        assert_eq!(read_rgb(&Value::Int(1), Some(1.0)).unwrap(), Rgb::splat(1.0));
        assert_eq!(read_rgb(&three(0.1, 0.2, 0.3), None).unwrap(), Rgb::new(0.1, 0.2, 0.3));
        assert!(read_rgb(&three(0.1, 1.2, 0.3), Some(1.0)).unwrap_err().contains("at most 1"));
        assert!(read_rgb(&Value::Float(-0.5), None).unwrap_err().contains("non-negative"));
        assert!(read_rgb(&Value::Bool(true), None).unwrap_err().contains("got boolean"));
    }
}
