//! The scene description every front end produces and the one builder reads
//! ([`super::build`]): objects (camera, film, sampler, integrator, materials, shapes,
//! lights, background), each a *kind* name plus named parameters whose values are small
//! typed trees. Nothing here knows TOML: the TOML loader ([`super::load::toml`]) fills it
//! from a file such as
//!
//! ```toml
//! [materials.red]
//! type = "diffuse"
//! reflectance = [0.6, 0.1, 0.1]
//! ```
//!
//! (an [`Object`] with id `red`, kind `diffuse` and one [`Param`] `reflectance`, a list of
//! three floats), and an XML front end would fill it from `<bsdf type="diffuse" id="red">`
//! the same way. Every parameter carries its [`Origin`]: the file, the line and the field
//! path that messages name (`materials.red.reflectance`, `shapes[2].radius`).

use crate::error::Error;
use std::sync::Arc;

/// Where a value was written: file (as shown in messages), 1-based line, and field path.
#[derive(Clone, Debug, PartialEq)]
pub struct Origin {
    pub file: Arc<str>,
    pub line: u32,
    pub field: String,
}

impl Origin {
    /// The place of an entry `key` of the object or table written here, at `line`.
    pub fn child(&self, key: &str, line: u32) -> Origin {
        Origin { file: self.file.clone(), line, field: format!("{}.{key}", self.field) }
    }

    /// The error `FILE:LINE: field: reason` at this place.
    pub fn error(&self, reason: impl Into<String>) -> Error {
        Error::scene(&self.file, self.line as usize, self.field.clone(), reason)
    }

    /// The same error under another field name (an element such as `to_world[1]`).
    pub fn error_as(&self, field: impl Into<String>, reason: impl Into<String>) -> Error {
        Error::scene(&self.file, self.line as usize, field, reason)
    }
}

/// A value of a parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    /// The id of another object (a shape's material).
    Ref(String),
    List(Vec<Item>),
    /// Named entries (an inline object such as an emitter, or a transform step), in the
    /// front end's order.
    Table(Vec<(String, Item)>),
}

/// A value inside a list or table, with the line it starts on.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub value: Value,
    pub line: u32,
}

/// A named parameter of an object.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub value: Value,
    pub origin: Origin,
}

/// The kind of an object (`type = "sphere"`) and where it was named.
#[derive(Clone, Debug, PartialEq)]
pub struct Kind {
    pub name: String,
    pub origin: Origin,
}

/// One object of the scene: an optional id (a material's name), a kind, parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub id: Option<String>,
    pub kind: Option<Kind>,
    pub params: Vec<Param>,
    /// Where the object starts; missing parameters are reported here.
    pub origin: Origin,
}

impl Object {
    /// The object written as `entries` at `origin`: the entry `type` (a string) is its
    /// kind, the others its parameters, each at `field.key`.
    pub fn from_entries(entries: Vec<(String, Item)>, origin: Origin) -> Result<Object, Error> {
        let mut obj = Object { id: None, kind: None, params: Vec::with_capacity(entries.len()), origin };
        for (name, item) in entries {
            let at = obj.origin.child(&name, item.line);
            match (name.as_str(), item.value) {
                ("type", Value::Str(s)) => obj.kind = Some(Kind { name: s, origin: at }),
                ("type", other) => return Err(at.error(format!("invalid type: {}, expected a string", other.describe()))),
                (_, value) => obj.params.push(Param { name, value, origin: at }),
            }
        }
        Ok(obj)
    }

    /// The parameter called `name`, if given.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.name == name)
    }
}

impl Value {
    /// The value as messages describe it: `string "wide"`, `integer `3``, `array`.
    pub fn describe(&self) -> String {
        match self {
            Value::Bool(b) => format!("boolean `{b}`"),
            Value::Int(i) => format!("integer `{i}`"),
            Value::Float(f) => format!("floating point `{f}`"),
            Value::Str(s) | Value::Ref(s) => format!("string {s:?}"),
            Value::List(_) => "array".into(),
            Value::Table(_) => "table".into(),
        }
    }

    /// A number (integers are accepted where numbers are).
    pub fn number(&self) -> Option<f64> {
        match self {
            Value::Float(f) => Some(*f),
            Value::Int(i) => Some(*i as f64),
            _ => None,
        }
    }
}

impl SceneDesc {
    /// A description with nothing in it yet; its camera, until one is read, is reported at
    /// `camera` (where a front end says a missing camera is).
    pub fn empty(camera: Origin) -> SceneDesc {
        SceneDesc {
            name: None,
            camera: Object { id: None, kind: None, params: Vec::new(), origin: camera },
            film: None,
            sampler: None,
            integrator: None,
            materials: Vec::new(),
            shapes: Vec::new(),
            groups: Vec::new(),
            lights: Vec::new(),
            background: None,
            files: Vec::new(),
            warnings: Vec::new(),
        }
    }
}

/// A whole scene, as any front end describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneDesc {
    pub name: Option<String>,
    pub camera: Object,
    pub film: Option<Object>,
    pub sampler: Option<Object>,
    /// `type` plus the integrator's options, kept as data (`scene::IntegratorSpec`).
    pub integrator: Option<Object>,
    /// Each with its name as id, in the order of the names.
    pub materials: Vec<Object>,
    pub shapes: Vec<Object>,
    /// Shape groups, each with its name as id and its `shapes` (a list of shape tables),
    /// placed by the shapes of kind `instance`.
    pub groups: Vec<Object>,
    pub lights: Vec<Object>,
    /// The environment: a `constant` (radiance) or an `envmap` (file, scale) emitter.
    pub background: Option<Object>,
    /// Files the front end read besides the scene file (included files).
    pub files: Vec<std::path::PathBuf>,
    /// What the front end left out or changed (a lenient read), one line each.
    pub warnings: Vec<String>,
}
