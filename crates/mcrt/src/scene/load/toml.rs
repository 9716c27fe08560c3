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
        if let Some((line, depth)) = too_deep(&self.text) {
            return Err(Error::scene(
                &self.name,
                line,
                "toml",
                format!("arrays and inline tables nested {depth} deep; the limit is {MAX_NESTING}"),
            ));
        }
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
