//! The TOML front end: scene text into the front-end-neutral [`SceneDesc`], with errors
//! that name the file, line and field.
//!
//! ```toml
//! [camera]                      # an object: kind from `type`, the rest parameters
//! origin = [0, 1, 4]
//! [materials.red]               # an object with id `red`
//! type = "diffuse"
//! [[shapes]]                    # shapes[0]; `material` becomes a reference
//! type = "sphere"
//! material = "red"
//! background = 0.5              # a `constant` emitter (or `{ type = "envmap", … }`)
//! ```
//!
//! The text is parsed by the `toml` crate (whose messages are kept for syntax errors) into
//! values that keep their byte spans; [`convert`] turns the spans into lines and the tables
//! into objects. Which parameters each kind takes is the builder's business.

use crate::error::Error;
use crate::scene::desc::{Item, Kind, Object, Origin, Param, SceneDesc, Value};
use std::ops::Range;
use std::path::PathBuf;
use std::sync::Arc;
use toml::Spanned;

/// The text of a scene and where it came from (for error messages and relative paths).
#[derive(Clone, Debug)]
pub struct Source {
    /// Shown in messages: the path as given, or `builtin:NAME`.
    pub name: String,
    pub text: String,
    /// Folder that relative mesh paths are resolved against.
    pub dir: PathBuf,
}

impl Source {
    /// Reads a scene file; the error names the path.
    pub fn from_file(path: &std::path::Path) -> Result<Self, Error> {
        let meta = std::fs::metadata(path).map_err(|e| Error::Io { path: path.display().to_string(), reason: e.to_string() })?;
        if meta.len() > MAX_SCENE_BYTES {
            return Err(Error::scene(
                &path.display().to_string(),
                1,
                "file",
                format!("scene file is {} bytes; the limit is {MAX_SCENE_BYTES}", meta.len()),
            ));
        }
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io { path: path.display().to_string(), reason: e.to_string() })?;
        let dir = path.parent().map(|p| p.to_path_buf()).unwrap_or_default();
        Ok(Source { name: path.display().to_string(), text, dir })
    }

    /// 1-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
    }

    pub fn line_of_span(&self, span: &Range<usize>) -> usize {
        self.line_of(span.start)
    }

    /// The key written at the start of a line (`key = …`, or a `[table]` header), for naming
    /// the field of a parser error.
    fn key_at_line(&self, line: usize) -> Option<String> {
        let l = self.text.lines().nth(line.saturating_sub(1))?.trim();
        if l.starts_with('[') {
            return Some(l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
        }
        let (k, _) = l.split_once('=')?;
        let k = k.trim().trim_matches('"');
        (!k.is_empty() && !k.contains(' ')).then(|| k.to_string())
    }

    /// Parses the text into a scene description.
    pub fn parse(&self) -> Result<SceneDesc, Error> {
        if let Some((line, depth)) = too_deep(&self.text) {
            return Err(Error::scene(
                &self.name,
                line,
                "toml",
                format!("arrays and inline tables nested {depth} deep; the limit is {MAX_NESTING}"),
            ));
        }
        let root = toml::from_str::<Node>(&self.text).map_err(|e| {
            let line = e.span().map(|s| self.line_of(s.start)).unwrap_or(1);
            let msg = e.message().trim().replace('\n', " ");
            let named = field_from_message(&msg);
            let field = match (self.key_path(&e, line), named) {
                (Some(path), Some(f)) => Some(format!("{path}.{f}")),
                (Some(path), None) => Some(path),
                (None, named) => named.or_else(|| self.key_at_line(line)),
            };
            Error::scene(&self.name, line, field.unwrap_or_else(|| "toml".into()), msg)
        })?;
        convert(root, &self.name, &self.text)
    }

    /// The dotted path of the value a deserialisation error is about (`camera.fov`,
    /// `shapes[2].emitter`), as the builder names fields. `toml` prints that path on a last
    /// line `in `…`` when the error carries no source text; an element of `[[shapes]]` or
    /// `[[lights]]` gets its index by counting those headers up to the error's line.
    fn key_path(&self, e: &toml::de::Error, line: usize) -> Option<String> {
        let mut e = e.clone();
        e.set_input(None);
        let shown = e.to_string();
        let path = shown.lines().last()?.strip_prefix("in `")?.strip_suffix('`')?;
        let (first, rest) = path.split_once('.').map_or((path, None), |(a, b)| (a, Some(b)));
        let mut out = first.to_string();
        if first == "shapes" || first == "lights" {
            let header = format!("[[{first}]]");
            let n = self.text.lines().take(line).filter(|l| l.split('#').next().unwrap_or("").trim() == header).count();
            if n > 0 {
                out += &format!("[{}]", n - 1);
            }
        }
        if let Some(rest) = rest {
            out = format!("{out}.{rest}");
        }
        Some(out)
    }
}

/// A TOML value with the byte span of every nested value.
enum Node {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    /// A date or time, which no parameter takes (kept to name it in the message).
    Datetime(String),
    Array(Vec<Spanned<Node>>),
    Table(Vec<(String, Spanned<Node>)>),
}

impl<'de> serde::Deserialize<'de> for Node {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Node;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a TOML value")
            }
            fn visit_bool<E>(self, v: bool) -> Result<Node, E> {
                Ok(Node::Bool(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Node, E> {
                Ok(Node::Int(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Node, E> {
                i64::try_from(v).map(Node::Int).map_err(|_| E::custom(format!("integer `{v}` is out of range")))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Node, E> {
                Ok(Node::Float(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<Node, E> {
                Ok(Node::Str(v.to_string()))
            }
            fn visit_string<E>(self, v: String) -> Result<Node, E> {
                Ok(Node::Str(v))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element()? {
                    v.push(x);
                }
                Ok(Node::Array(v))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
                let mut v = Vec::new();
                while let Some(k) = map.next_key::<String>()? {
                    // how the `toml` crate hands over a datetime
                    if k == "$__toml_private_datetime" {
                        return Ok(Node::Datetime(map.next_value()?));
                    }
                    v.push((k, map.next_value()?));
                }
                Ok(Node::Table(v))
            }
        }
        d.deserialize_any(Visit)
    }
}

/// Lines of byte offsets, by the offsets where lines start.
struct Lines(Vec<usize>);

impl Lines {
    fn new(text: &str) -> Self {
        Lines(std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect())
    }

    fn of(&self, offset: usize) -> u32 {
        self.0.partition_point(|&start| start <= offset) as u32
    }
}

/// The top-level keys of the format, in the order messages list them.
const TOP_LEVEL: &[&str] = &["name", "camera", "film", "sampler", "integrator", "materials", "groups", "shapes", "lights", "background"];

/// The parsed document into the scene description.
fn convert(root: Node, file: &str, text: &str) -> Result<SceneDesc, Error> {
    let lines = Lines::new(text);
    let file: Arc<str> = file.into();
    let at = |field: &str, line: u32| Origin { file: file.clone(), line, field: field.to_string() };
    let item = |n: Spanned<Node>| to_item(n, &lines);
    let Node::Table(top) = root else { return Err(at("toml", 1).error("expected a table")) };
    let mut d = SceneDesc::empty(at("camera", 1));
    let mut camera = false;
    for (key, node) in top {
        let it = item(node);
        let origin = at(&key, it.line);
        match key.as_str() {
            "name" => match it.value {
                Value::Str(s) => d.name = Some(s),
                v => return Err(origin.error(format!("invalid type: {}, expected a string", v.describe()))),
            },
            "camera" => (d.camera, camera) = (object(it, origin)?, true),
            "film" => d.film = Some(object(it, origin)?),
            "sampler" => d.sampler = Some(object(it, origin)?),
            "integrator" => d.integrator = Some(object(it, origin)?),
            "materials" => {
                for (name, m) in entries(it, &origin)? {
                    let mut obj = object(m.clone(), origin.child(&name, m.line))?;
                    obj.id = Some(name);
                    d.materials.push(obj);
                }
            }
            "groups" => {
                for (name, g) in entries(it, &origin)? {
                    let mut obj = object(g.clone(), origin.child(&name, g.line))?;
                    obj.id = Some(name);
                    d.groups.push(obj);
                }
            }
            "shapes" | "lights" => {
                let mut list = Vec::new();
                for (i, el) in elements(it, &origin)?.into_iter().enumerate() {
                    let o = at(&format!("{key}[{i}]"), el.line);
                    let mut obj = object(el, o)?;
                    // a shape names its material by id
                    for p in obj.params.iter_mut().filter(|p| p.name == "material") {
                        if let Value::Str(s) = &mut p.value {
                            p.value = Value::Ref(std::mem::take(s));
                        }
                    }
                    list.push(obj);
                }
                if key == "shapes" {
                    d.shapes = list;
                } else {
                    d.lights = list;
                }
            }
            "background" => {
                d.background = Some(match it.value {
                    Value::Table(_) => object(it, origin)?,
                    value => {
                        let kind = Kind { name: "constant".into(), origin: origin.clone() };
                        let radiance = Param { name: "radiance".into(), value, origin: origin.clone() };
                        Object { id: None, kind: Some(kind), params: vec![radiance], origin }
                    }
                })
            }
            other => {
                let list: Vec<String> = TOP_LEVEL.iter().map(|k| format!("`{k}`")).collect();
                return Err(origin.error(format!("unknown field `{other}`, expected one of {}", list.join(", "))));
            }
        }
    }
    if !camera {
        return Err(at("camera", 1).error("missing field `camera`"));
    }
    Ok(d)
}

fn to_item(n: Spanned<Node>, lines: &Lines) -> Item {
    let line = lines.of(n.span().start);
    let value = match n.into_inner() {
        Node::Bool(b) => Value::Bool(b),
        Node::Int(i) => Value::Int(i),
        Node::Float(f) => Value::Float(f),
        Node::Str(s) | Node::Datetime(s) => Value::Str(s),
        Node::Array(a) => Value::List(a.into_iter().map(|x| to_item(x, lines)).collect()),
        Node::Table(t) => Value::Table(t.into_iter().map(|(k, x)| (k, to_item(x, lines))).collect()),
    };
    Item { value, line }
}

/// A table written at `origin` as an object.
fn object(it: Item, origin: Origin) -> Result<Object, Error> {
    let entries = entries(it, &origin)?;
    Object::from_entries(entries, origin)
}

fn entries(it: Item, origin: &Origin) -> Result<Vec<(String, Item)>, Error> {
    match it.value {
        Value::Table(t) => Ok(t),
        v => Err(origin.error(format!("invalid type: {}, expected a table", v.describe()))),
    }
}

fn elements(it: Item, origin: &Origin) -> Result<Vec<Item>, Error> {
    match it.value {
        Value::List(l) => Ok(l),
        v => Err(origin.error(format!("invalid type: {}, expected an array of tables", v.describe()))),
    }
}

/// Largest scene file accepted (meshes are separate files).
pub const MAX_SCENE_BYTES: u64 = 64 << 20;

/// Deepest nesting of arrays and inline tables accepted (the format itself needs 4:
/// `to_world = [{ rotate = { axis = [x, y, z] } }]`).
pub const MAX_NESTING: usize = 32;

/// The first place where `[ ]` and `{ }` outside strings and comments nest deeper than
/// [`MAX_NESTING`]: `(line, depth)`. Table headers count like arrays (they close on their
/// line). Checked before parsing, so that the limit is this format's, stated in the message.
fn too_deep(text: &str) -> Option<(usize, usize)> {
    let b = text.as_bytes();
    let (mut i, mut line, mut depth) = (0, 1, 0usize);
    while i < b.len() {
        match b[i] {
            b'\n' => line += 1,
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            q @ (b'"' | b'\'') => {
                let multi = b[i..].starts_with(if q == b'"' { b"\"\"\"" } else { b"'''" });
                let fence: &[u8] = if multi { &b[i..i + 3] } else { &b[i..i + 1] };
                i += fence.len();
                while i < b.len() && !b[i..].starts_with(fence) {
                    if b[i] == b'\n' {
                        line += 1;
                    }
                    // an escape in a basic string skips the next byte (a quote or a backslash)
                    i += if q == b'"' && b[i] == b'\\' { 2 } else { 1 };
                }
                i += fence.len();
                continue;
            }
            b'[' | b'{' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some((line, depth));
                }
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    None
}

/// `unknown field `x`` and `missing field `x`` messages name the field themselves.
fn field_from_message(msg: &str) -> Option<String> {
    for pat in ["unknown field `", "missing field `", "duplicate key `"] {
        if let Some(i) = msg.find(pat) {
            let rest = &msg[i + pat.len()..];
            return rest.find('`').map(|j| rest[..j].to_string());
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_outside_strings_and_comments() {
        assert_eq!(too_deep("a = [[1, 2], [3]]\n[t]\nb = { c = [1] }\n"), None);
        let deep = format!("a = 1\nb = {}{}\n", "[".repeat(MAX_NESTING + 1), "]".repeat(MAX_NESTING + 1));
        assert_eq!(too_deep(&deep), Some((2, MAX_NESTING + 1)));
        assert_eq!(too_deep(&format!("b = {}{}\n", "[".repeat(MAX_NESTING), "]".repeat(MAX_NESTING))), None);
        let hidden = "[".repeat(100);
        assert_eq!(
            too_deep(&format!("a = \"{hidden}\"\nb = '{hidden}'\n# {hidden}\nc = \"\"\"\n{hidden}\n\"\"\"\nd = \"\\\"{hidden}\"\n")),
            None
        );
        assert_eq!(too_deep(&format!("a = '''\n{hidden}'''\nb = [1]\n")), None);
    }
}

#[cfg(test)]
mod desc_tests {
    use super::*;

    fn parse(text: &str) -> Result<SceneDesc, Error> {
        Source { name: "t.toml".into(), text: text.into(), dir: PathBuf::new() }.parse()
    }

    const CAMERA: &str = "[camera]\norigin = [0, 0, 4]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n";

    #[test]
    fn tables_become_objects_with_located_parameters() {
        let d = parse(&format!("background = 0.5\n{CAMERA}[materials.red]\ntype = \"diffuse\"\n\n[[shapes]]\ntype = \"sphere\"\nmaterial = \"red\"\nemitter = {{ radiance = 1 }}\n")).unwrap();
        let fov = d.camera.param("fov").unwrap();
        assert_eq!((fov.origin.line, fov.origin.field.as_str(), &fov.value), (6, "camera.fov", &Value::Int(40)));
        let red = &d.materials[0];
        assert_eq!((red.id.as_deref(), red.kind.as_ref().map(|k| k.name.as_str())), (Some("red"), Some("diffuse")));
        let s = &d.shapes[0];
        assert_eq!(
            s.kind.as_ref().map(|k| (k.name.as_str(), k.origin.line, k.origin.field.as_str())),
            Some(("sphere", 11, "shapes[0].type"))
        );
        assert_eq!(s.param("material").map(|p| &p.value), Some(&Value::Ref("red".into())));
        assert!(matches!(s.param("emitter").map(|p| &p.value), Some(Value::Table(_))));
        let bg = d.background.unwrap();
        assert_eq!(bg.kind.map(|k| k.name), Some("constant".into()));
        assert_eq!(bg.params[0].origin.field, "background");
    }

    #[test]
    fn structure_errors_name_the_key() {
        let e = parse(&format!("exposure = 2\n{CAMERA}")).unwrap_err().to_string();
        assert!(e.starts_with("t.toml:1: exposure: unknown field `exposure`, expected one of `name`, `camera`"), "{e}");
        let e = parse("name = \"x\"\n").unwrap_err().to_string();
        assert_eq!(e, "t.toml:1: camera: missing field `camera`");
        let e = parse(&format!("shapes = 5\n{CAMERA}")).unwrap_err().to_string();
        assert_eq!(e, "t.toml:1: shapes: invalid type: integer `5`, expected an array of tables");
        let e = parse(&format!("{CAMERA}[[shapes]]\ntype = 3\n")).unwrap_err().to_string();
        assert_eq!(e, "t.toml:7: shapes[0].type: invalid type: integer `3`, expected a string");
    }

    #[test]
    fn line_index_counts_from_one() {
        let l = Lines::new("a\nbb\n\nc");
        assert_eq!([l.of(0), l.of(1), l.of(2), l.of(4), l.of(5), l.of(6)], [1, 1, 2, 2, 3, 4]);
    }
}
