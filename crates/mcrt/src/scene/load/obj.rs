//! Wavefront OBJ meshes, read with `tobj` (polygons triangulated, one index per vertex).
//! All objects and groups of a file become one mesh; per-vertex normals (`vn`) and texture
//! coordinates (`vt`) are kept when every vertex has one. As Mitsuba's `obj` shape,
//! `flip_tex_coords` (on by default, [`OBJ_DEFAULTS`]) turns `v` into `1 - v` and
//! `face_normals` drops the normals; a gzip-compressed file (`.obj.gz`) is read as well. On a
//! malformed file the error names the first offending line.
//!
//! Before `tobj` sees a file, one pass over its lines ([`count_obj_bytes`], streamed from
//! the file by [`load_obj`]) checks every statement `tobj` interprets and counts what the
//! mesh will hold: vertices, faces, and the triangles the faces make once fanned. The counts
//! are held against [`MAX_TRIANGLES`] and [`MAX_OBJ_VERTICES`] as they grow, and the memory
//! the mesh will take ([`mesh_memory_bytes`]) against the memory there is, all before the
//! file is read into memory. A file over a limit costs that one pass, holding one line at a
//! time, and nothing more. The same limits are checked again on the parsed mesh.

use crate::error::Error;
use crate::geometry::Mesh;
use crate::math::{PackedVec3, Vec2};
use crate::scene::load::budget;
pub use crate::scene::load::ply::MeshOptions;
use std::io::{BufRead, Read, Seek, SeekFrom};
use std::path::Path;

pub use crate::scene::build::MAX_TRIANGLES;

/// Largest OBJ file read.
pub const MAX_OBJ_BYTES: u64 = 4 << 30;

/// Largest number of `v` statements in an OBJ file: three per triangle of the largest mesh
/// ([`MAX_TRIANGLES`]). A mesh never has more vertices than its faces have corners, and a
/// face of `n` corners makes `n - 2` triangles, so the parsed mesh of a file within both
/// limits has at most this many vertices too.
pub const MAX_OBJ_VERTICES: u64 = 3 * MAX_TRIANGLES as u64;

/// Longest line of an OBJ file, in bytes (without its line break). The scan holds one line
/// at a time; a polygon of a million corners takes about 10 MB.
pub const MAX_OBJ_LINE_BYTES: usize = 64 << 20;

/// What the scan of an OBJ file counted before the file is parsed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObjCounts {
    /// Lines of the file.
    pub lines: u64,
    /// Statements followed by a comment on their line (`v 0 1 0 # top`): the parser gets a
    /// copy of the text without comments when there are any.
    pub trailing_comments: u64,
    /// `v` statements (vertex positions).
    pub positions: u64,
    /// `v` statements that also give a colour (six numbers).
    pub colours: u64,
    /// `vt` statements.
    pub tex_coords: u64,
    /// `vn` statements.
    pub normals: u64,
    /// Faces: the `f` statements, and the `l` statements of three or more points, which
    /// `tobj` reads as polygons too (an `l` of one or two points is dropped).
    pub faces: u64,
    /// Vertex references of those faces, `n` for a face of `n` corners.
    pub corners: u64,
    /// The corners of the faces of more than four corners (`tobj` lists those apart).
    pub polygon_corners: u64,
    /// At least as many vertices as the parsed mesh has. One index per vertex gives each
    /// distinct reference (`v`, `v/vt`, `v//vn`, `v/vt/vn`) of an object its own vertex, so
    /// an object has at most its corners; one whose references each name one index (`7`,
    /// `7/7`, `7//7`, `7/7/7`) has at most its positions times the forms it writes them in.
    pub vertices: u64,
    /// Triangles of those faces fanned: `n - 2` for a face of `n` corners. This is the
    /// number of triangles of the parsed mesh.
    pub triangles: u64,
}

/// Loads an OBJ file; `shown` is how the path appears in messages. The memory the mesh needs
/// is held against the memory available (see [`load_obj_within`]).
pub fn load_obj(path: &Path, shown: &str) -> Result<Mesh, Error> {
    load_obj_within(path, shown, None)
}

/// What Mitsuba's `obj` shape does by default: texture coordinates flipped (`v -> 1 - v`),
/// the file's vertex normals kept.
pub const OBJ_DEFAULTS: MeshOptions = MeshOptions { face_normals: false, flip_tex_coords: true };

/// [`load_obj`], refusing a mesh whose memory ([`mesh_memory_bytes`]) exceeds `max_memory`
/// bytes or, with `None`, the memory available ([`crate::memory::available_memory`]; no
/// check where that is not known). The size of the file is checked before it is opened for
/// reading, the counts and the memory before it is read into memory and parsed.
pub fn load_obj_within(path: &Path, shown: &str, max_memory: Option<u64>) -> Result<Mesh, Error> {
    load_obj_with(path, shown, OBJ_DEFAULTS, max_memory)
}

/// [`load_obj_within`] with the options of the shape (`face_normals`, `flip_tex_coords`). A
/// gzip-compressed file (`.obj.gz`) is decompressed first, as far as [`MAX_OBJ_BYTES`] and
/// the memory limit allow, and then scanned and parsed as a plain one.
pub fn load_obj_with(path: &Path, shown: &str, opt: MeshOptions, max_memory: Option<u64>) -> Result<Mesh, Error> {
    let io = |e: std::io::Error| Error::Io { path: shown.to_string(), reason: e.to_string() };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_OBJ_BYTES {
        return Err(Error::scene(shown, 1, "obj", format!("OBJ file of {len} bytes; the limit is {MAX_OBJ_BYTES}")));
    }
    let mut file = std::fs::File::open(path).map_err(io)?;
    let mut magic = [0u8; 2];
    let n = file.read(&mut magic).map_err(io)?;
    if budget::is_gzip(&magic[..n]) {
        let text = budget::gunzip(std::io::Cursor::new(magic).chain(file), MAX_OBJ_BYTES, max_memory)
            .map_err(|r| Error::scene(shown, 1, "obj", r))?;
        let counts = scan(&text[..], shown)?;
        check_mesh_memory(&counts, text.len() as u64, max_memory, shown)?;
        return parse(&text, &counts, shown, opt);
    }
    file.seek(SeekFrom::Start(0)).map_err(io)?;
    let counts = scan(std::io::BufReader::new(&mut file), shown)?;
    check_mesh_memory(&counts, len, max_memory, shown)?;
    // the same open file as the scan: a file renamed in between cannot slip past it
    file.seek(SeekFrom::Start(0)).map_err(io)?;
    let mut text = Vec::with_capacity(len as usize);
    file.read_to_end(&mut text).map_err(io)?;
    parse(&text, &counts, shown, opt)
}

/// [`load_obj`] of the text of an OBJ file held in memory; `shown` names it in messages. The
/// counts are checked against the limits; memory is not checked (the caller already holds the
/// text, and [`check_mesh_memory`] takes the counts of [`count_obj_bytes`]).
pub fn load_obj_bytes(text: &[u8], shown: &str) -> Result<Mesh, Error> {
    load_obj_bytes_with(text, shown, OBJ_DEFAULTS)
}

/// [`load_obj_bytes`] with the options of the shape.
pub fn load_obj_bytes_with(text: &[u8], shown: &str, opt: MeshOptions) -> Result<Mesh, Error> {
    let counts = scan(text, shown)?;
    parse(text, &counts, shown, opt)
}

/// The scan [`load_obj`] and [`load_obj_bytes`] make before parsing: every statement checked,
/// the counts, and the limits on them.
pub fn count_obj_bytes(text: &[u8], shown: &str) -> Result<ObjCounts, Error> {
    scan(text, shown)
}

/// Memory in bytes that loading an OBJ file of `file_len` bytes with these counts takes, and
/// that its mesh then takes in the scene: the larger of the two peaks.
///
/// - Parsing: the text, what `tobj` keeps of each statement (positions, colours, texture
///   coordinates and normals as `f32`; 104 bytes per face, 24 more per corner of a polygon),
///   then the meshes it makes, with the hash table that gives each distinct corner its
///   vertex, then our copy of them.
/// - In the scene: the mesh, each triangle in the shape's list, its weight in the area
///   distribution, its primitive, and the BVH build: a reference per primitive, up to two
///   binary nodes per primitive, held twice while the parallel build joins its halves.
///
/// The vertices are the bound [`ObjCounts::vertices`] and the BVH's nodes as many as a
/// build can make, so the estimate errs on the large side: for a grid of 2 M triangles with
/// normals (`f 7//7 …`, a 92 MB file), 600 MB against a peak of 440 MB measured.
pub fn mesh_memory_bytes(c: &ObjCounts, file_len: u64) -> u64 {
    use crate::accel::bvh::build::{BuildRef, Node};
    use crate::geometry::{Prim, Triangle};
    use std::mem::size_of;
    let vertices = c.vertices;
    let tris = c.triangles;
    let if_any = |n: u64, bytes: u64| if n > 0 { bytes } else { 0 };
    let tobj_vertex = 12 + if_any(c.normals, 12) + if_any(c.tex_coords, 8) + if_any(c.colours, 12);
    let our_vertex = 12 + if_any(c.normals, 12) + if_any(c.tex_coords, 8);
    let statements = 12 * c.positions + 12 * c.colours + 8 * c.tex_coords + 12 * c.normals + 104 * c.faces + 24 * c.polygon_corners;
    // hash table entries of 32 bytes and a control byte, at down to 7/16 load while it grows
    let corner_table = 80 * vertices;
    let tobj_meshes = tobj_vertex * vertices + 12 * tris;
    let ours = our_vertex * vertices + 12 * tris;
    // the text, and its copy without comments when lines have trailing ones
    let text = if c.trailing_comments > 0 { 2 * file_len } else { file_len };
    let parse = text + (statements + corner_table + tobj_meshes).max(tobj_meshes + ours);
    let bvh_build = size_of::<BuildRef>() as u64 + 4 * size_of::<Node>() as u64 + 4;
    let per_triangle = size_of::<Triangle>() as u64 + 12 + size_of::<Prim>() as u64 + bvh_build;
    let scene = ours + per_triangle * tris;
    parse.max(scene)
}

/// Refuses a mesh whose memory ([`mesh_memory_bytes`]) exceeds `max_memory` or, with `None`,
/// the memory available; the error names the OBJ file and the counts.
pub fn check_mesh_memory(c: &ObjCounts, file_len: u64, max_memory: Option<u64>, shown: &str) -> Result<(), Error> {
    use crate::memory::human_bytes;
    let need = mesh_memory_bytes(c, file_len);
    let (limit, what) = match max_memory {
        Some(m) => (m, "allowed (--max-memory)"),
        None => match crate::memory::available_memory() {
            Some(a) => (a, "available"),
            None => return Ok(()),
        },
    };
    if need <= limit {
        return Ok(());
    }
    Err(Error::scene(
        shown,
        1,
        "obj",
        format!(
            "a mesh of {} triangles ({} `v` lines, {} faces with {} corners, counted before the file is parsed) needs about {} \
             of memory to load, more than the {} {what}",
            c.triangles,
            c.positions,
            c.faces,
            c.corners,
            human_bytes(need),
            human_bytes(limit)
        ),
    ))
}

/// `text` without its comments: `#` starts a comment anywhere on a line, as the scan reads
/// it, while `tobj` knows only whole-line comments and takes the words of a trailing one for
/// more numbers (`v 1 2 3 # top` fails as a colour). Called only for a file whose scan found
/// trailing comments.
fn without_comments(text: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(text.len());
    for (i, line) in text.split(|&b| b == b'\n').enumerate() {
        if i > 0 {
            out.push(b'\n');
        }
        out.extend_from_slice(line.split(|&b| b == b'#').next().unwrap_or(&[]));
    }
    out
}

/// The mesh of a file that passed the scan.
fn parse(text: &[u8], counts: &ObjCounts, shown: &str, opt: MeshOptions) -> Result<Mesh, Error> {
    let opts = tobj::LoadOptions { triangulate: true, single_index: true, ignore_points: true, ignore_lines: true };
    let stripped = (counts.trailing_comments > 0).then(|| without_comments(text));
    let mut reader = std::io::BufReader::new(stripped.as_deref().unwrap_or(text));
    let (models, _) = tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| Error::scene(shown, 1, "obj", format!("cannot parse OBJ: {e}")))?;
    let mut mesh = Mesh::default();
    let mut normals = (!opt.face_normals).then(Vec::new);
    let mut uvs = Some(Vec::new());
    for m in &models {
        let m = &m.mesh;
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(m.positions.chunks_exact(3).map(|p| PackedVec3::new(p[0], p[1], p[2])));
        mesh.indices.extend(m.indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
        match &mut normals {
            Some(ns) if m.normals.len() == m.positions.len() => {
                ns.extend(m.normals.chunks_exact(3).map(|n| PackedVec3::new(n[0], n[1], n[2])))
            }
            _ => normals = None,
        }
        match &mut uvs {
            Some(t) if 3 * m.texcoords.len() == 2 * m.positions.len() => {
                let flip = |v: f32| if opt.flip_tex_coords { 1.0 - v } else { v };
                t.extend(m.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], flip(c[1]))))
            }
            _ => uvs = None,
        }
    }
    // the scan's limits, on what was parsed: the scan counts exactly these triangles, and
    // never fewer vertices than a mesh within its limits can have, so these only fail if the
    // scan has a bug
    if mesh.indices.len() > MAX_TRIANGLES {
        return Err(Error::scene(shown, 1, "obj", format!("{} triangles; the limit is {MAX_TRIANGLES}", mesh.indices.len())));
    }
    if mesh.positions.len() as u64 > MAX_OBJ_VERTICES {
        return Err(Error::scene(shown, 1, "obj", format!("{} vertices; the limit is {MAX_OBJ_VERTICES}", mesh.positions.len())));
    }
    if mesh.indices.is_empty() {
        return Err(Error::scene(shown, 1, "obj", "the file has no faces"));
    }
    mesh.normals = normals.filter(|n| !n.is_empty());
    mesh.uvs = uvs.filter(|t| !t.is_empty());
    Ok(mesh)
}

/// Reads `read` one line at a time through [`Scan::line`], stopping at the first malformed
/// statement or the first count over its limit.
fn scan(read: impl BufRead, shown: &str) -> Result<ObjCounts, Error> {
    scan_within(read, shown, Scan::new(MAX_TRIANGLES as u64, MAX_OBJ_VERTICES, MAX_OBJ_LINE_BYTES))
}

/// [`scan`] with the limits of `s`.
fn scan_within(mut read: impl BufRead, shown: &str, mut s: Scan) -> Result<ObjCounts, Error> {
    let mut buf = Vec::new();
    loop {
        buf.clear();
        let n = (&mut read)
            .take(s.max_line as u64 + 2)
            .read_until(b'\n', &mut buf)
            .map_err(|e| Error::Io { path: shown.to_string(), reason: e.to_string() })?;
        if n == 0 {
            s.end_object();
            return Ok(s.counts);
        }
        s.counts.lines += 1;
        let line = s.counts.lines as usize;
        // the line breaks of `str::lines` and of `tobj`: `\n`, or `\r\n`
        if buf.last() == Some(&b'\n') {
            buf.pop();
            if buf.last() == Some(&b'\r') {
                buf.pop();
            }
        }
        if buf.len() > s.max_line {
            return Err(Error::scene(shown, line, "obj", format!("a line longer than {} bytes", s.max_line)));
        }
        let Ok(text) = std::str::from_utf8(&buf) else {
            return Err(Error::scene(shown, line, "obj", "not valid UTF-8 text"));
        };
        s.line(text).map_err(|(field, reason)| Error::scene(shown, line, field, reason))?;
    }
}

/// The counts so far, and their limits.
struct Scan {
    counts: ObjCounts,
    /// The object being read (`tobj` starts a new one at each `o` or `g` after a face).
    object: Object,
    max_triangles: u64,
    max_vertices: u64,
    max_line: usize,
}

/// What bounds the vertices of one object: its corners; the forms of reference it uses
/// (bit `k` for form `k`: 0 `v`, 1 `v/vt`, 2 `v//vn`, 3 `v/vt/vn`); whether every reference
/// names one index.
#[derive(Clone, Copy)]
struct Object {
    corners: u64,
    forms: u8,
    one_index: bool,
}

impl Object {
    const EMPTY: Object = Object { corners: 0, forms: 0, one_index: true };
}

impl Scan {
    fn new(max_triangles: u64, max_vertices: u64, max_line: usize) -> Self {
        Scan { counts: ObjCounts::default(), object: Object::EMPTY, max_triangles, max_vertices, max_line }
    }

    /// Adds the vertices of the object read so far to the bound, and starts another.
    fn end_object(&mut self) {
        let o = std::mem::replace(&mut self.object, Object::EMPTY);
        let by_position = if o.one_index { self.counts.positions * o.forms.count_ones() as u64 } else { u64::MAX };
        self.counts.vertices += o.corners.min(by_position);
    }

    /// Checks one line (without its line break) as `tobj` will read it and counts what it
    /// adds; `Err((field, reason))` for a malformed statement or a count over its limit.
    fn line(&mut self, raw: &str) -> Result<(), (&'static str, String)> {
        let (max_triangles, max_vertices) = (self.max_triangles, self.max_vertices);
        let c = &mut self.counts;
        let l = raw.split('#').next().unwrap_or("");
        let mut args = l.split_whitespace();
        let Some(tag) = args.next() else { return Ok(()) };
        if l.len() < raw.len() {
            c.trailing_comments += 1;
        }
        let finite = |a: &str, what: &'static str| -> Result<f32, (&'static str, String)> {
            match a.parse::<f32>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err((what, format!("`{a}` is not a finite number"))),
            }
        };
        // the first `n` arguments as finite numbers; how many arguments there are in all
        let numbers = |n: usize, what: &'static str| -> Result<([f32; 3], usize), (&'static str, String)> {
            let mut v = [0.0; 3];
            let mut found = 0;
            for a in args.clone() {
                if found < n {
                    v[found] = finite(a, what)?;
                }
                found += 1;
            }
            if found < n {
                return Err((what, format!("expected {n} numbers, found {found}")));
            }
            Ok((v, found))
        };
        match tag {
            "v" => {
                let (p, found) = numbers(3, "v")?;
                match found {
                    3 => {}
                    // a weight that divides the position
                    4 => {
                        let a = args.clone().nth(3).unwrap_or("");
                        let w = finite(a, "v")?;
                        if w == 0.0 {
                            return Err(("v", "the weight (the fourth number) is zero".into()));
                        }
                        if p.iter().any(|x| !(x / w).is_finite()) {
                            return Err(("v", format!("the position divided by the weight `{a}` is not finite")));
                        }
                    }
                    6 => c.colours += 1,
                    n => return Err(("v", format!("expected 3 numbers, 4 (with a weight) or 6 (with a colour), found {n}"))),
                }
                c.positions += 1;
                if c.positions > max_vertices {
                    return Err((
                        "v",
                        format!(
                            "{} `v` lines up to here (counted before the file is parsed); the limit is {max_vertices} \
                             vertices, three per triangle of the largest mesh",
                            c.positions
                        ),
                    ));
                }
            }
            "vt" => {
                numbers(2, "vt")?;
                c.tex_coords += 1;
            }
            "vn" => {
                numbers(3, "vn")?;
                c.normals += 1;
            }
            "o" | "g" => self.end_object(),
            "f" | "l" => {
                let counts = [c.positions as i64, c.tex_coords as i64, c.normals as i64];
                let mut n = 0u64;
                let (mut forms, mut one_index) = (0u8, true);
                for a in args {
                    let [v, vt, vn] = check_reference(a, counts).map_err(|r| (if tag == "f" { "f" } else { "l" }, r))?;
                    forms |= 1 << (vt.is_some() as u8 + 2 * vn.is_some() as u8);
                    one_index &= vt.is_none_or(|t| Some(t) == v) && vn.is_none_or(|t| Some(t) == v);
                    n += 1;
                }
                if tag == "f" && n < 3 {
                    return Err(("f", format!("a face needs at least 3 vertices, found {n}")));
                }
                if n == 0 {
                    return Err(("l", "a line needs at least one vertex".into()));
                }
                if n >= 3 {
                    c.faces += 1;
                    c.corners += n;
                    if n > 4 {
                        c.polygon_corners += n;
                    }
                    c.triangles += n - 2;
                    let o = &mut self.object;
                    o.corners += n;
                    o.forms |= forms;
                    o.one_index &= one_index;
                }
                if c.triangles > max_triangles {
                    return Err((
                        if tag == "f" { "f" } else { "l" },
                        format!(
                            "{} triangles in the {} faces up to here (a face of n vertices makes n - 2; counted before the file \
                             is parsed); the limit is {max_triangles}",
                            c.triangles, c.faces
                        ),
                    ));
                }
            }
            _ => {}
        }
        Ok(())
    }
}

/// Checks one vertex reference of a face, `v`, `v/vt`, `v//vn` or `v/vt/vn`, against the
/// positions, texture coordinates and normals defined so far (`counts`, in that order);
/// returns the three indices it names (from 1, negative ones resolved).
fn check_reference(a: &str, counts: [i64; 3]) -> Result<[Option<i64>; 3], String> {
    let mut named = [None; 3];
    for (k, part) in a.split('/').enumerate() {
        if k > 2 {
            return Err(format!("`{a}` is not a vertex reference (more than three parts)"));
        }
        if part.is_empty() && k > 0 {
            continue;
        }
        let count = counts[k];
        let idx: i64 = match part.parse() {
            Ok(v) => v,
            Err(_) => return Err(format!("`{a}` is not a vertex reference")),
        };
        let resolved = if idx < 0 { count + idx + 1 } else { idx };
        if idx == 0 || resolved < 1 || resolved > count {
            return Err(format!("index {idx} out of range (1..={count} defined so far)"));
        }
        named[k] = Some(resolved);
    }
    Ok(named)
}

#[cfg(test)]
#[path = "obj_tests.rs"]
mod tests;
