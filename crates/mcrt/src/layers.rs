//! The library's layers, as data, and the test that holds every module to them.
//!
//! A module may use what lies in a layer below its own, never what lies above it or beside
//! it (two modules of one layer stay independent of each other). The stack, from the top:
//!
//! | layer | modules |
//! |---|---|
//! | 11 | `aov`, `debug`, `checkpoint`: what a render command adds around the loop |
//! | 10 | `render`: the one per-pixel loop |
//! | 9 | `integrator` (the estimators), `mc` (the 1-D lab) |
//! | 8 | `scene`: the description, its front ends and the builder |
//! | 7 | `accel`, `bsdf`, `light`, `camera`: what a scene is made of |
//! | 6 | `texture`: what a colour or scalar parameter may hold |
//! | 5 | `image`: files of pixels (EXR, PNG, PFM), metrics, merging |
//! | 4 | `geometry` (shapes, surface interactions), `film` (per-pixel sums) |
//! | 3 | `sampling`: random numbers, warps, samplers, MIS heuristics |
//! | 2 | `math` |
//! | 1 | `error`, `atomic`, `memory`: support for every layer |
//! | 0 | `names`: the name tables of enums (`name_table!`) |
//!
//! (Any module may use `error`, the one exception inside a layer.)
//! The command-line binary sits above all of them, in its own crate.

/// `(module, layer)` for every top-level module of the library.
pub const LAYERS: &[(&str, u32)] = &[
    ("aov", 11),
    ("debug", 11),
    ("checkpoint", 11),
    ("render", 10),
    ("integrator", 9),
    ("mc", 9),
    ("scene", 8),
    ("accel", 7),
    ("bsdf", 7),
    ("light", 7),
    ("camera", 7),
    ("texture", 6),
    ("image", 5),
    ("geometry", 4),
    ("film", 4),
    ("sampling", 3),
    ("math", 2),
    ("error", 1),
    ("atomic", 1),
    ("memory", 1),
    ("names", 0),
    ("layers", 1),
];

/// Names the crate root re-exports (`crate::Error`), by the module they come from.
const ROOT_REEXPORTS: &[(&str, &str)] = &[("Error", "error"), ("Result", "error"), ("Scene", "scene")];

/// The layer of a top-level module, `None` for a module not in [`LAYERS`].
pub fn layer_of(module: &str) -> Option<u32> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|(_, l)| *l)
}

/// Whether code in `from` may use `to` (both top-level modules): a lower layer, or `error` from anywhere.
pub fn may_use(from: &str, to: &str) -> bool {
    if from == to {
        return true;
    }
    match (layer_of(from), layer_of(to)) {
        // `error` serves its own layer too
        (Some(a), Some(b)) => b < a || (to == "error" && b == a),
        _ => false,
    }
}

/// The top-level modules a line of code names through `crate::…` paths, including the
/// braces of `use crate::{a::X, b::Y}`. Comments and string literals are not code.
pub fn crate_paths(line: &str) -> Vec<String> {
    let code = strip_strings_and_comment(line);
    let mut out = Vec::new();
    let mut rest = code.as_str();
    while let Some(i) = rest.find("crate::") {
        // `crate` as a whole word: not the tail of `mcrate::`
        let word_start = i == 0 || !rest[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_');
        rest = &rest[i + "crate::".len()..];
        if !word_start {
            continue;
        }
        if let Some(inner) = rest.strip_prefix('{') {
            let end = matching_brace(inner);
            for item in split_top_level(&inner[..end]) {
                out.push(first_segment(item));
            }
            rest = &inner[end..];
        } else {
            out.push(first_segment(rest));
        }
    }
    out.retain(|m| !m.is_empty() && m != "self");
    out.iter().map(|m| ROOT_REEXPORTS.iter().find(|(n, _)| n == m).map_or(m.clone(), |(_, md)| md.to_string())).collect()
}

fn first_segment(s: &str) -> String {
    s.trim_start().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect()
}

/// The index of the `}` closing a group whose `{` was just passed (or the length).
fn matching_brace(s: &str) -> usize {
    let mut depth = 0;
    for (i, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => return i,
            '}' => depth -= 1,
            _ => {}
        }
    }
    s.len()
}

/// The comma-separated items of a `use` group, not splitting inside nested braces.
fn split_top_level(s: &str) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out
}

/// `line` without string literals and without a trailing `//` comment.
fn strip_strings_and_comment(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut chars = line.chars().peekable();
    let mut in_str = false;
    while let Some(c) = chars.next() {
        if in_str {
            match c {
                '\\' => {
                    chars.next();
                }
                '"' => in_str = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_str = true,
            '/' if chars.peek() == Some(&'/') => break,
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::{Path, PathBuf};

    fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir).expect("src folder").map(|e| e.expect("entry").path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                rust_files(&p, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }

    #[test]
    fn paths_are_found_in_uses_groups_and_expressions() {
        assert_eq!(crate_paths("use crate::math::{Ray, Rgb};"), ["math"]);
        assert_eq!(crate_paths("use crate::{bsdf::Bsdf, light::{Light, Point}, Error};"), ["bsdf", "light", "error"]);
        assert_eq!(crate_paths("let n = crate::render::MAX_SPP + crate::Scene::x();"), ["render", "scene"]);
        assert_eq!(crate_paths("let s = \"crate::render\"; // crate::aov"), Vec::<String>::new());
        assert_eq!(crate_paths("use mcrate::render;"), Vec::<String>::new());
        assert_eq!(crate_paths("use crate::{    accel::Bvh,    scene::{Scene, X},};"), ["accel", "scene"]);
        assert!(may_use("scene", "geometry") && !may_use("scene", "integrator") && !may_use("bsdf", "light"));
        assert!(may_use("atomic", "error") && may_use("scene", "scene") && !may_use("names", "error"));
    }

    /// Every `crate::…` path in the library's sources, outside comments, names a module at a
    /// lower layer than the file's own (or its own module, or `error`). The message names each
    /// file, line and path that points up or sideways, and every module missing from
    /// [`LAYERS`].
    #[test]
    fn no_module_uses_a_layer_above_or_beside_it() {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        assert!(files.len() > 40, "found only {} source files under {}", files.len(), src.display());
        let mut bad = Vec::new();
        for f in &files {
            let rel = f.strip_prefix(&src).expect("under src");
            let top = rel.components().next().expect("a component").as_os_str().to_string_lossy().trim_end_matches(".rs").to_string();
            if top == "lib" {
                continue;
            }
            if layer_of(&top).is_none() {
                bad.push(format!("{}: module `{top}` has no layer in LAYERS", rel.display()));
                continue;
            }
            let text = std::fs::read_to_string(f).expect("readable source");
            let lines: Vec<&str> = text.lines().collect();
            for (n, line) in lines.iter().enumerate() {
                let t = line.trim_start();
                if t.starts_with("//") {
                    continue;
                }
                // a `use crate::{` group that rustfmt broke over lines is read as one
                let mut stmt = strip_strings_and_comment(line);
                if stmt.contains("crate::{") {
                    let mut k = n + 1;
                    while stmt.matches('{').count() > stmt.matches('}').count() && k < lines.len() {
                        stmt += &strip_strings_and_comment(lines[k]);
                        k += 1;
                    }
                }
                for to in crate_paths(&stmt) {
                    if !may_use(&top, &to) {
                        let why = match layer_of(&to) {
                            Some(l) => format!("layer {l} from layer {}", layer_of(&top).unwrap_or(0)),
                            None => "a module with no layer".into(),
                        };
                        bad.push(format!("{}:{}: `{}` uses `{to}` ({why})", rel.display(), n + 1, t.trim()));
                    }
                }
            }
        }
        assert!(bad.is_empty(), "imports that break the layering (crates/mcrt/src/layers.rs):\n{}", bad.join("\n"));
    }
}
