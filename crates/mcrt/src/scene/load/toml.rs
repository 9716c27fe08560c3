//! Parsing the TOML scene format, with errors that name the file, line and field.

use crate::error::Error;
use crate::scene::desc::SceneDesc;
use std::ops::Range;
use std::path::PathBuf;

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
        toml::from_str::<SceneDesc>(&self.text).map_err(|e| {
            let line = e.span().map(|s| self.line_of(s.start)).unwrap_or(1);
            let msg = e.message().trim().replace('\n', " ");
            let named = field_from_message(&msg);
            let field = match (self.key_path(&e, line), named) {
                (Some(path), Some(f)) => Some(format!("{path}.{f}")),
                (Some(path), None) => Some(path),
                (None, named) => named.or_else(|| self.key_at_line(line)),
            };
            Error::scene(&self.name, line, field.unwrap_or_else(|| "toml".into()), msg)
        })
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

/// Largest scene file accepted (meshes are separate files).
pub const MAX_SCENE_BYTES: u64 = 64 << 20;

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
