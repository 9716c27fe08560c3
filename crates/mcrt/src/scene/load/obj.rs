//! Wavefront OBJ meshes, read with `tobj` (polygons triangulated, one index per vertex).
//! All objects and groups of a file become one mesh; per-vertex normals are kept when every
//! vertex has one. On a malformed file the error names the first offending line.

use crate::error::Error;
use crate::geometry::Mesh;
use crate::math::Vec3;
use std::path::Path;

/// Largest OBJ file read.
pub const MAX_OBJ_BYTES: u64 = 4 << 30;

/// Loads an OBJ file; `shown` is how the path appears in messages.
pub fn load_obj(path: &Path, shown: &str) -> Result<Mesh, Error> {
    let io = |e: std::io::Error| Error::Io { path: shown.to_string(), reason: e.to_string() };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_OBJ_BYTES {
        return Err(Error::scene(shown, 1, "obj", format!("OBJ file of {len} bytes; the limit is {MAX_OBJ_BYTES}")));
    }
    let text = std::fs::read(path).map_err(io)?;
    load_obj_bytes(&text, shown)
}

/// [`load_obj`] of the text of an OBJ file held in memory; `shown` names it in messages.
pub fn load_obj_bytes(text: &[u8], shown: &str) -> Result<Mesh, Error> {
    let opts = tobj::LoadOptions { triangulate: true, single_index: true, ignore_points: true, ignore_lines: true };
    // check first: tobj's errors carry no line numbers, and some malformed input it accepts
    if let Some((line, field, reason)) = first_bad_line(text) {
        return Err(Error::scene(shown, line, field, reason));
    }
    let mut reader = std::io::BufReader::new(text);
    let (models, _) = tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| Error::scene(shown, 1, "obj", format!("cannot parse OBJ: {e}")))?;
    let mut mesh = Mesh::default();
    let mut normals = Some(Vec::new());
    for m in &models {
        let m = &m.mesh;
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(m.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        mesh.indices.extend(m.indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
        match &mut normals {
            Some(ns) if m.normals.len() == m.positions.len() => ns.extend(m.normals.chunks_exact(3).map(|n| Vec3::new(n[0], n[1], n[2]))),
            _ => normals = None,
        }
    }
    if mesh.indices.is_empty() {
        return Err(Error::scene(shown, 1, "obj", "the file has no faces"));
    }
    mesh.normals = normals.filter(|n| !n.is_empty());
    Ok(mesh)
}

/// Scans the statements `tobj` interprets and reports the first malformed one:
/// `(line, field, reason)`.
fn first_bad_line(text: &[u8]) -> Option<(usize, &'static str, String)> {
    let text = match std::str::from_utf8(text) {
        Ok(t) => t,
        Err(e) => {
            let line = text[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() + 1;
            return Some((line, "obj", "not valid UTF-8 text".into()));
        }
    };
    let (mut nv, mut nt, mut nn) = (0i64, 0i64, 0i64);
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.split('#').next().unwrap_or("").trim();
        let mut it = l.split_whitespace();
        let Some(tag) = it.next() else { continue };
        let args: Vec<&str> = it.collect();
        let floats = |n: usize, what: &'static str| -> Option<(usize, &'static str, String)> {
            if args.len() < n {
                return Some((line, what, format!("expected {n} numbers, found {}", args.len())));
            }
            for a in &args[..n] {
                match a.parse::<f32>() {
                    Ok(v) if v.is_finite() => {}
                    _ => return Some((line, what, format!("`{a}` is not a finite number"))),
                }
            }
            None
        };
        match tag {
            "v" => {
                if let Some(e) = floats(3, "v") {
                    return Some(e);
                }
                nv += 1;
            }
            "vt" => {
                if let Some(e) = floats(1, "vt") {
                    return Some(e);
                }
                nt += 1;
            }
            "vn" => {
                if let Some(e) = floats(3, "vn") {
                    return Some(e);
                }
                nn += 1;
            }
            "f" => {
                if args.len() < 3 {
                    return Some((line, "f", format!("a face needs at least 3 vertices, found {}", args.len())));
                }
                for a in &args {
                    for (k, part) in a.split('/').enumerate() {
                        if part.is_empty() && k > 0 {
                            continue;
                        }
                        let count = [nv, nt, nn][k.min(2)];
                        let idx: i64 = match part.parse() {
                            Ok(v) => v,
                            Err(_) => return Some((line, "f", format!("`{a}` is not a vertex reference"))),
                        };
                        let resolved = if idx < 0 { count + idx + 1 } else { idx };
                        if idx == 0 || resolved < 1 || resolved > count {
                            return Some((line, "f", format!("index {idx} out of range (1..={count} defined so far)")));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_bad_lines() {
        assert_eq!(first_bad_line(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), None);
        assert_eq!(first_bad_line(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap().0, 4);
        assert_eq!(first_bad_line(b"v 0 0\n").unwrap().0, 1);
        assert_eq!(first_bad_line(b"v 0 0 0\nv nan 0 0\n").unwrap().0, 2);
        assert_eq!(first_bad_line(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3\n"), None);
        assert_eq!(first_bad_line(b"v 0 0 0\nf 1 x 1\n").unwrap().0, 2);
    }
}
