//! The first stage of reading a Mitsuba file: XML text into a tree of [`Element`]s with
//! everything that is not a plugin resolved away, as Mitsuba's own parser does it:
//!
//! - the root's `version` below 2.0.0 upgrades the file (parameter names from camelCase to
//!   snake_case, `lookAt` to `lookat`, a diffuse BSDF's `diffuse_reflectance` to
//!   `reflectance`);
//! - `$name` in any attribute is replaced by the value of `name`: a `-D name=value` of the
//!   command line, else the first `<default name=… value=…/>` read before it; longer names
//!   are replaced first, and a `$` left over is an error;
//! - `<include filename=…/>` is replaced by the children of the included `<scene>` (or by
//!   the one object the file holds), the file found on the search path: the folders of
//!   `<path value=…/>` (last given first), then the scene's folder, then the working folder
//!   — so an include inside an included file is found from the scene's folder too;
//! - comments go; text other than white space is an error.
//!
//! Every element keeps its file and line for messages.

use crate::error::Error;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Deepest nesting of elements accepted in one file.
pub const MAX_DEPTH: usize = 64;
/// Deepest chain of includes accepted.
pub const MAX_INCLUDES: usize = 16;
/// Most elements accepted in one file.
pub const MAX_NODES: u32 = 4 << 20;

/// One XML element, after upgrading, substitution and includes.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    pub tag: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub file: Arc<str>,
    pub line: u32,
}

impl Element {
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }

    /// The error `FILE:LINE: field: reason` at this element.
    pub fn error(&self, field: impl Into<String>, reason: impl Into<String>) -> Error {
        Error::scene(&self.file, self.line as usize, field, reason)
    }

    /// `<tag type="kind" name="name">` as messages show it.
    pub fn shown(&self) -> String {
        let mut s = format!("<{}", self.tag);
        for k in ["type", "name", "id"] {
            if let Some(v) = self.attr(k) {
                s += &format!(" {k}=\"{v}\"");
            }
        }
        s + ">"
    }

    /// Checks that every attribute is one of `allowed`.
    pub fn only_attrs(&self, field: &str, allowed: &[&str]) -> Result<(), Error> {
        match self.attrs.iter().find(|(k, _)| !allowed.contains(&k.as_str())) {
            None => Ok(()),
            Some((k, _)) => {
                Err(self.error(field, format!("unexpected attribute `{k}` in {}; accepted: {}", self.shown(), allowed.join(", "))))
            }
        }
    }
}

/// What reading a scene needs from outside and collects on the way.
pub struct Reader {
    /// `$name` values: those of the command line first (they win), then the defaults read.
    params: Vec<(String, String)>,
    /// `<path>` folders, most recent first.
    paths: Vec<PathBuf>,
    scene_dir: PathBuf,
    /// Every file read (the scene, its includes), for the render's fingerprint.
    pub files: Vec<PathBuf>,
    /// The texts read, for the scene's hash.
    pub texts: Vec<String>,
}

impl Reader {
    pub fn new(defines: &[(String, String)], scene_dir: &Path) -> Reader {
        Reader { params: defines.to_vec(), paths: Vec::new(), scene_dir: scene_dir.to_path_buf(), files: Vec::new(), texts: Vec::new() }
    }

    /// The folders a relative file name is looked up in, in order.
    pub fn search_path(&self) -> Vec<PathBuf> {
        let mut v = self.paths.clone();
        v.push(self.scene_dir.clone());
        if let Ok(cwd) = std::env::current_dir() {
            if !v.contains(&cwd) {
                v.push(cwd);
            }
        }
        v
    }

    /// `name` found on the search path, or an error listing where it was looked for.
    pub fn resolve(&self, name: &str) -> Result<PathBuf, String> {
        let p = Path::new(name);
        if p.is_absolute() {
            return if p.exists() { Ok(p.to_path_buf()) } else { Err(format!("`{name}` not found")) };
        }
        let dirs = self.search_path();
        for d in &dirs {
            let c = d.join(p);
            if c.exists() {
                // absolute: the builder joins file names to the scene's folder, which a
                // path found from a relative folder would then repeat
                return Ok(std::path::absolute(&c).unwrap_or(c));
            }
        }
        let shown: Vec<String> = dirs.iter().map(|d| d.join(p).display().to_string()).collect();
        Err(format!("`{name}` not found; looked for {}", shown.join(", ")))
    }

    /// The root element of the scene `text` (read from `file`), resolved.
    pub fn read_scene(&mut self, text: &str, file: &str) -> Result<Element, Error> {
        let root = parse_text(text, file)?;
        if root.tag != "scene" {
            return Err(root.error("scene", format!("the root element must be <scene>, got <{}>", root.tag)));
        }
        let Some(version) = root.attr("version") else {
            return Err(root.error("scene", "missing attribute `version` of <scene> (e.g. version=\"3.0.0\")"));
        };
        let version = parse_version(version)
            .ok_or_else(|| root.error("scene.version", format!("`{version}` is not a version number of three parts (e.g. 3.0.0)")))?;
        let mut root = root;
        if version < (2, 0, 0) {
            upgrade(&mut root);
        }
        root.attrs.retain(|(k, _)| k != "version");
        root.only_attrs("scene", &[])?;
        self.texts.push(text.to_string());
        let children = std::mem::take(&mut root.children);
        root.children = self.expand(children, 1, 0)?;
        Ok(root)
    }

    /// The children of an element with substitution done and defaults, paths and includes
    /// taken out (`depth`: of the children in the file; `includes`: files deep).
    fn expand(&mut self, children: Vec<Element>, depth: usize, includes: usize) -> Result<Vec<Element>, Error> {
        let mut out = Vec::with_capacity(children.len());
        for mut e in children {
            self.substitute(&mut e)?;
            match e.tag.as_str() {
                "default" => {
                    e.only_attrs("default", &["name", "value"])?;
                    let (Some(name), Some(value)) = (e.attr("name"), e.attr("value")) else {
                        return Err(e.error("default", "<default> needs attributes `name` and `value`"));
                    };
                    if name.is_empty() {
                        return Err(e.error("default.name", "must not be empty"));
                    }
                    if !self.params.iter().any(|(k, _)| k == name) {
                        self.params.push((name.to_string(), value.to_string()));
                    }
                }
                "path" => {
                    e.only_attrs("path", &["value"])?;
                    if depth != 1 {
                        return Err(e.error("path", "<path> may only be a child of <scene>"));
                    }
                    let v = e.attr("value").unwrap_or_default();
                    let p = Path::new(v);
                    let p = if p.is_absolute() { p.to_path_buf() } else { self.scene_dir.join(p) };
                    if !p.is_dir() {
                        return Err(e.error("path.value", format!("folder `{}` not found", p.display())));
                    }
                    self.paths.insert(0, p);
                }
                "include" => out.extend(self.include(&e, depth, includes)?),
                _ => {
                    let kids = std::mem::take(&mut e.children);
                    e.children = self.expand(kids, depth + 1, includes)?;
                    out.push(e);
                }
            }
        }
        Ok(out)
    }

    fn include(&mut self, e: &Element, depth: usize, includes: usize) -> Result<Vec<Element>, Error> {
        e.only_attrs("include", &["filename"])?;
        let Some(name) = e.attr("filename") else { return Err(e.error("include", "<include> needs attribute `filename`")) };
        if includes + 1 > MAX_INCLUDES {
            return Err(e.error("include.filename", format!("includes nested more than {MAX_INCLUDES} deep (a cycle?)")));
        }
        let path = self.resolve(name).map_err(|why| e.error("include.filename", why))?;
        let shown = path.display().to_string();
        let text = read_text(&path).map_err(|why| e.error("include.filename", why))?;
        self.files.push(path);
        self.texts.push(text.clone());
        let mut root = parse_text(&text, &shown)?;
        // as in the scene file, the root names its version (a <scene> may leave it out)
        match root.attr("version") {
            Some(v) => {
                let Some(version) = parse_version(v) else {
                    return Err(root.error(format!("{}.version", root.tag), format!("`{v}` is not a version number of three parts")));
                };
                if version < (2, 0, 0) {
                    upgrade(&mut root);
                }
                root.attrs.retain(|(k, _)| k != "version");
            }
            None if root.tag != "scene" => {
                return Err(root.error(root.tag.clone(), format!("missing attribute `version` of the root element {}", root.shown())));
            }
            None => {}
        }
        if root.tag == "scene" {
            let kids = std::mem::take(&mut root.children);
            self.expand(kids, depth, includes + 1)
        } else {
            self.expand(vec![root], depth, includes + 1)
        }
    }

    /// Replaces `$name` in every attribute of `e` (not of its children).
    fn substitute(&self, e: &mut Element) -> Result<(), Error> {
        if !e.attrs.iter().any(|(_, v)| v.contains('$')) {
            return Ok(());
        }
        let mut params: Vec<&(String, String)> = self.params.iter().collect();
        params.sort_by_key(|(k, _)| std::cmp::Reverse(k.len()));
        for i in 0..e.attrs.len() {
            let mut v = e.attrs[i].1.clone();
            if !v.contains('$') {
                continue;
            }
            for (k, val) in &params {
                v = v.replace(&format!("${k}"), val);
            }
            if let Some(at) = v.find('$') {
                let name: String = v[at + 1..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                let field = format!("{}.{}", e.tag, e.attrs[i].0);
                return Err(
                    e.error(field, format!("`${name}` is not set: give it with -D {name}=VALUE or a <default name=\"{name}\" value=…/>"))
                );
            }
            e.attrs[i].1 = v;
        }
        Ok(())
    }
}

/// A file's text, held against the scene size limit before it is read.
pub fn read_text(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let limit = super::super::toml::MAX_SCENE_BYTES;
    let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !meta.is_file() {
        return Err(format!("{}: not a regular file", path.display()));
    }
    if meta.len() > limit {
        return Err(format!("{}: {} bytes; the limit is {limit}", path.display(), meta.len()));
    }
    // the length read is bounded too: a file may grow between the two calls
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.len() as u64 > limit {
        return Err(format!("{}: more than {limit} bytes", path.display()));
    }
    String::from_utf8(bytes).map_err(|_| format!("{}: not UTF-8 text", path.display()))
}

fn parse_version(v: &str) -> Option<(u32, u32, u32)> {
    let parts: Vec<&str> = v.trim().split('.').collect();
    let [a, b, c] = parts.as_slice() else { return None };
    Some((a.parse().ok()?, b.parse().ok()?, c.parse().ok()?))
}

/// The XML text as a tree of elements (no substitution yet).
fn parse_text(text: &str, file: &str) -> Result<Element, Error> {
    let opt = roxmltree::ParsingOptions { allow_dtd: false, nodes_limit: MAX_NODES };
    let doc = roxmltree::Document::parse_with_options(text, opt).map_err(|e| {
        let pos = e.pos();
        let msg = e.to_string();
        // roxmltree ends its messages with "at LINE:COL"; the line is given separately
        let msg = msg.rsplit_once(" at ").map_or(msg.as_str(), |(m, _)| m).to_string();
        Error::scene(file, pos.row as usize, "xml", msg)
    })?;
    let file: Arc<str> = Arc::from(file);
    convert(&doc, doc.root_element(), &file, 0)
}

fn convert(doc: &roxmltree::Document, n: roxmltree::Node, file: &Arc<str>, depth: usize) -> Result<Element, Error> {
    let line = doc.text_pos_at(n.range().start).row;
    if depth > MAX_DEPTH {
        return Err(Error::scene(file, line as usize, "xml", format!("elements nested more than {MAX_DEPTH} deep")));
    }
    let mut e = Element {
        tag: n.tag_name().name().to_string(),
        attrs: n.attributes().map(|a| (a.name().to_string(), a.value().to_string())).collect(),
        children: Vec::new(),
        file: file.clone(),
        line,
    };
    for c in n.children() {
        if c.is_element() {
            e.children.push(convert(doc, c, file, depth + 1)?);
        } else if c.is_text() && !c.text().unwrap_or_default().trim().is_empty() {
            let at = doc.text_pos_at(c.range().start).row;
            let t: String = c.text().unwrap_or_default().trim().chars().take(20).collect();
            return Err(Error::scene(file, at as usize, e.tag.clone(), format!("unexpected text `{t}` in {}", e.shown())));
        }
    }
    Ok(e)
}

/// Mitsuba 0.x names: `maxDepth` → `max_depth`, `lookAt` → `lookat`, and the diffuse
/// BSDF's `diffuse_reflectance` → `reflectance`.
fn upgrade(e: &mut Element) {
    if e.tag == "lookAt" {
        e.tag = "lookat".into();
    }
    if e.tag != "default" {
        for (k, v) in &mut e.attrs {
            if k == "name" {
                *v = snake_case(v);
            }
        }
    }
    let diffuse = e.tag == "bsdf" && e.attr("type") == Some("diffuse");
    for c in &mut e.children {
        upgrade(c);
        if diffuse {
            for (k, v) in &mut c.attrs {
                if k == "name" && v == "diffuse_reflectance" {
                    *v = "reflectance".into();
                }
            }
        }
    }
}

/// `intIOR` → `int_ior`, `fovAxis` → `fov_axis`: an underscore before each run of capitals
/// that follows a small letter, the run in small letters.
pub fn snake_case(s: &str) -> String {
    let c: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len() + 4);
    let mut i = 0;
    while i < c.len() {
        out.push(c[i]);
        if i + 1 < c.len() && c[i].is_ascii_lowercase() && c[i + 1].is_ascii_uppercase() {
            out.push('_');
            i += 1;
            while i < c.len() && c[i].is_ascii_uppercase() {
                out.push(c[i].to_ascii_lowercase());
                i += 1;
            }
            continue;
        }
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn camel_case_names_become_snake_case_as_mitsuba_upgrades_them() {
        assert_eq!(snake_case("maxDepth"), "max_depth");
        assert_eq!(snake_case("intIOR"), "int_ior");
        assert_eq!(snake_case("fovAxis"), "fov_axis");
        assert_eq!(snake_case("sampleCount"), "sample_count");
        assert_eq!(snake_case("toWorld"), "to_world");
        assert_eq!(snake_case("radius"), "radius");
        assert_eq!(snake_case("specularReflectance"), "specular_reflectance");
    }

    fn read(text: &str, defines: &[(&str, &str)]) -> Result<Element, Error> {
        let d: Vec<(String, String)> = defines.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
        Reader::new(&d, Path::new(".")).read_scene(text, "t.xml")
    }

    #[test]
    fn defaults_substitute_and_the_command_line_wins() {
        let text = r#"<scene version="3.0.0">
            <default name="spp" value="16"/>
            <default name="sp" value="X"/>
            <integer name="n" value="$spp"/>
            <string name="s" value="$sp-$spp"/>
        </scene>"#;
        let e = read(text, &[]).unwrap();
        assert_eq!(e.children.len(), 2);
        assert_eq!(e.children[0].attr("value"), Some("16"));
        assert_eq!(e.children[1].attr("value"), Some("X-16"));
        let e = read(text, &[("spp", "4")]).unwrap();
        assert_eq!(e.children[0].attr("value"), Some("4"));
    }

    #[test]
    fn an_unset_name_is_an_error_naming_it_and_its_line() {
        let err = read("<scene version=\"3.0.0\">\n<integer name=\"n\" value=\"$depth\"/></scene>", &[]).unwrap_err().to_string();
        assert!(err.contains("t.xml:2") && err.contains("$depth") && err.contains("-D depth="), "{err}");
    }

    #[test]
    fn old_versions_are_upgraded_and_lookat_renamed() {
        let e = read(r#"<scene version="0.6.0"><integrator type="path"><integer name="maxDepth" value="3"/></integrator><transform name="toWorld"><lookAt origin="0 0 1" target="0 0 0"/></transform></scene>"#, &[]).unwrap();
        assert_eq!(e.children[0].children[0].attr("name"), Some("max_depth"));
        assert_eq!(e.children[1].attr("name"), Some("to_world"));
        assert_eq!(e.children[1].children[0].tag, "lookat");
    }

    #[test]
    fn malformed_xml_a_missing_version_and_text_are_located() {
        let err = read("<scene version=\"3.0.0\">\n\n<float name=\"a\" value=\"1\">\n</scene>", &[]).unwrap_err().to_string();
        assert!(err.contains("t.xml:4"), "{err}");
        let err = read("<scene>\n</scene>", &[]).unwrap_err().to_string();
        assert!(err.contains("t.xml:1") && err.contains("version"), "{err}");
        let err = read("<scene version=\"3.0.0\">\nhello</scene>", &[]).unwrap_err().to_string();
        assert!(err.contains("t.xml:1") && err.contains("hello"), "{err}");
    }

    #[test]
    fn includes_are_spliced_found_from_the_scene_folder_and_cycles_stop() {
        let dir = std::env::temp_dir().join(format!("mcrt-xml-include-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/a.xml"), r#"<scene version="3.0.0"><include filename="b.xml"/><float name="a" value="1"/></scene>"#)
            .unwrap();
        // b.xml is found from the scene's folder, not from sub/
        std::fs::write(dir.join("b.xml"), r#"<float name="b" value="2" version="3.0.0"/>"#).unwrap();
        let main = r#"<scene version="3.0.0"><include filename="sub/a.xml"/><float name="c" value="3"/></scene>"#;
        let mut r = Reader::new(&[], &dir);
        let e = r.read_scene(main, "main.xml").unwrap();
        let names: Vec<_> = e.children.iter().map(|c| c.attr("name").unwrap()).collect();
        assert_eq!(names, ["b", "a", "c"]);
        assert_eq!(r.files.len(), 2);
        std::fs::write(dir.join("loop.xml"), r#"<scene version="3.0.0"><include filename="loop.xml"/></scene>"#).unwrap();
        let err = Reader::new(&[], &dir).read_scene(r#"<scene version="3.0.0"><include filename="loop.xml"/></scene>"#, "m.xml");
        assert!(err.unwrap_err().to_string().contains("nested more than"));
        let err = Reader::new(&[], &dir).read_scene("<scene version=\"3.0.0\">\n<include filename=\"nope.xml\"/></scene>", "m.xml");
        let err = err.unwrap_err().to_string();
        assert!(err.contains("m.xml:2") && err.contains("nope.xml") && err.contains("looked for"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
