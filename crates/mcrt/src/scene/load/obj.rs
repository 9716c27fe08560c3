//! Wavefront OBJ meshes (polygons fanned into triangles, one index per vertex). All objects
//! and groups of a file become one mesh; per-vertex normals (`vn`) and texture coordinates
//! (`vt`) are kept when every vertex has one. As Mitsuba's `obj` shape, `flip_tex_coords`
//! (on by default, [`OBJ_DEFAULTS`]) turns `v` into `1 - v` and `face_normals` drops the
//! normals; a gzip-compressed file (`.obj.gz`) is read as well. On a malformed file the error
//! names the first offending line.
//!
//! The text is cut into pieces of whole lines, and each piece is read on its own thread,
//! twice:
//!
//! 1. counted ([`count_obj_bytes`] gives the totals): the statements of each kind, the
//!    corners of the faces and the triangles they make once fanned, and a bound on the
//!    vertices. Only the first word of a line and the words of a face are looked at, so this
//!    costs a small part of a parse. The totals are held against [`MAX_TRIANGLES`] and
//!    [`MAX_OBJ_VERTICES`], and the memory the mesh will take ([`mesh_memory_bytes`]) against
//!    the memory there is, before any array of the mesh is allocated;
//! 2. parsed: every statement checked, its numbers written straight into arrays of the exact
//!    sizes counted, at the offsets the counts of the pieces before it give (which also
//!    resolve negative indices and number the lines of errors).
//!
//! One sequential sweep over the face corners then gives each distinct corner (`v`, `v/vt`,
//! `v//vn`, `v/vt/vn`) of an object its vertex, in the order the faces first use them, and
//! fans the faces. A file over a limit is only checked (the first error in it, or the line
//! where a count passes its limit, is named); a plain file too big to hold in memory at all
//! is checked as it streams past, one block of lines at a time.

use crate::error::Error;
use crate::geometry::Mesh;
use crate::math::{PackedVec3, Vec2};
use crate::scene::load::budget;
pub use crate::scene::load::ply::MeshOptions;
use rayon::prelude::*;
use std::collections::HashMap;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

pub use crate::scene::build::MAX_TRIANGLES;

/// Largest OBJ file read.
pub const MAX_OBJ_BYTES: u64 = 4 << 30;

/// Largest number of `v` statements in an OBJ file: three per triangle of the largest mesh
/// ([`MAX_TRIANGLES`]). A mesh never has more vertices than its faces have corners, and a
/// face of `n` corners makes `n - 2` triangles, so the parsed mesh of a file within both
/// limits has at most this many vertices too.
pub const MAX_OBJ_VERTICES: u64 = 3 * MAX_TRIANGLES as u64;

/// Longest line of an OBJ file, in bytes (without its line break); a polygon of a million
/// corners takes about 10 MB.
pub const MAX_OBJ_LINE_BYTES: usize = 64 << 20;

/// What the count of an OBJ file found before the file is parsed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObjCounts {
    /// Lines of the file.
    pub lines: u64,
    /// Statements followed by a comment on their line (`v 0 1 0 # top`).
    pub trailing_comments: u64,
    /// `v` statements (vertex positions).
    pub positions: u64,
    /// `v` statements that also give a colour (six numbers), counted by the check.
    pub colours: u64,
    /// `vt` statements.
    pub tex_coords: u64,
    /// `vn` statements.
    pub normals: u64,
    /// Faces: the `f` statements, and the `l` statements of three or more points, which are
    /// read as polygons too (an `l` of one or two points is dropped).
    pub faces: u64,
    /// Vertex references of those faces, `n` for a face of `n` corners.
    pub corners: u64,
    /// The corners of the faces of more than four corners.
    pub polygon_corners: u64,
    /// At least as many vertices as the parsed mesh has. Each distinct reference (`v`,
    /// `v/vt`, `v//vn`, `v/vt/vn`) of an object gets its own vertex, so an object has at most
    /// its corners; one whose references each repeat one index without a sign (`7`, `7/7`,
    /// `7//7`, `7/7/7`) has at most its positions times the forms it writes them in.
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
/// reading, the counts and the memory before the mesh's arrays are allocated.
pub fn load_obj_within(path: &Path, shown: &str, max_memory: Option<u64>) -> Result<Mesh, Error> {
    load_obj_with(path, shown, OBJ_DEFAULTS, max_memory)
}

/// [`load_obj_within`] with the options of the shape (`face_normals`, `flip_tex_coords`). A
/// gzip-compressed file (`.obj.gz`) is decompressed first, as far as [`MAX_OBJ_BYTES`] and
/// the memory limit allow, and then read as a plain one. A plain file larger than the memory
/// limit is checked as it streams past and refused (naming its first bad line if it has
/// one) without being read into memory.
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
        return load_text(&text, shown, opt, Some(max_memory), piece_size(text.len()));
    }
    file.seek(SeekFrom::Start(0)).map_err(io)?;
    if budget::limit(max_memory).is_some_and(|(limit, _)| len > limit) {
        // the text alone is more than the memory there is
        let counts = check_stream(&mut file, shown, &LIMITS, STREAM_BLOCK)?;
        check_mesh_memory(&counts, len, max_memory, shown)?;
        // more memory came free in the meantime
        file.seek(SeekFrom::Start(0)).map_err(io)?;
    }
    let text = read_file(&mut file, len).map_err(io)?;
    load_text(&text, shown, opt, Some(max_memory), piece_size(text.len()))
}

/// The bytes of a file of `len` bytes (and any that were added since its size was taken).
/// On Unix they are read in blocks on the threads of the pool, which share the copy out of
/// the page cache and the first touch of each page of the buffer.
fn read_file(file: &mut std::fs::File, len: u64) -> std::io::Result<Vec<u8>> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        const BLOCK: usize = 8 << 20;
        let mut text = vec![0u8; len as usize];
        let f: &std::fs::File = file;
        text.par_chunks_mut(BLOCK).enumerate().try_for_each(|(i, block)| f.read_exact_at(block, (i * BLOCK) as u64))?;
        file.seek(SeekFrom::Start(len))?;
        file.read_to_end(&mut text)?;
        Ok(text)
    }
    #[cfg(not(unix))]
    {
        let mut text = Vec::with_capacity(len as usize);
        file.read_to_end(&mut text)?;
        Ok(text)
    }
}

/// [`load_obj`] of the text of an OBJ file held in memory; `shown` names it in messages. The
/// counts are checked against the limits; memory is not checked (the caller already holds the
/// text, and [`check_mesh_memory`] takes the counts of [`count_obj_bytes`]).
pub fn load_obj_bytes(text: &[u8], shown: &str) -> Result<Mesh, Error> {
    load_obj_bytes_with(text, shown, OBJ_DEFAULTS)
}

/// [`load_obj_bytes`] with the options of the shape.
pub fn load_obj_bytes_with(text: &[u8], shown: &str, opt: MeshOptions) -> Result<Mesh, Error> {
    load_text(text, shown, opt, None, piece_size(text.len()))
}

/// The counts [`load_obj`] and [`load_obj_bytes`] take before they parse, after every
/// statement of the file is checked against them and the limits (the first error found, as
/// loading the file would report it).
pub fn count_obj_bytes(text: &[u8], shown: &str) -> Result<ObjCounts, Error> {
    check_within(text, shown, &LIMITS, piece_size(text.len()))
}

/// Memory in bytes that loading an OBJ file of `file_len` bytes with these counts takes, and
/// that its mesh then takes in the scene: the larger of the two peaks.
///
/// - Parsing: the text; the numbers of the `v`, `vt` and `vn` statements as `f32`, each
///   face corner as three indices; then the table that finds a position's vertex (4 bytes a
///   position, and a hash table entry for each other vertex of the same position), the
///   triangles, and the mesh's vertices.
/// - In the scene: the mesh, each triangle in the shape's list, its weight in the area
///   distribution, its primitive, and the BVH build: a reference per primitive, up to two
///   binary nodes per primitive, held twice while the parallel build joins its halves.
///
/// The vertices are the bound [`ObjCounts::vertices`] and the BVH's nodes as many as a
/// build can make, so the estimate errs on the large side.
pub fn mesh_memory_bytes(c: &ObjCounts, file_len: u64) -> u64 {
    let vertices = c.vertices;
    let tris = c.triangles;
    let if_any = |n: u64, bytes: u64| if n > 0 { bytes } else { 0 };
    let our_vertex = 12 + if_any(c.normals, 12) + if_any(c.tex_coords, 8);
    let statements = 12 * c.positions + 8 * c.tex_coords + 12 * c.normals + 12 * c.corners;
    // entries of 16 bytes and a control byte, at down to 7/16 load while the table grows
    let vertex_table = 4 * c.positions + 40 * vertices;
    let ours = our_vertex * vertices + 12 * tris;
    let parse = file_len + statements + vertex_table + ours;
    let scene = ours + budget::scene_bytes_per_triangle() * tris;
    parse.max(scene)
}

/// Refuses a mesh whose memory ([`mesh_memory_bytes`]) exceeds `max_memory` or, with `None`,
/// the memory available; the error names the OBJ file and the counts.
pub fn check_mesh_memory(c: &ObjCounts, file_len: u64, max_memory: Option<u64>, shown: &str) -> Result<(), Error> {
    use crate::memory::human_bytes;
    let need = mesh_memory_bytes(c, file_len);
    let Some((limit, what)) = budget::limit(max_memory) else { return Ok(()) };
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

/// The limits a file is read within.
struct Limits {
    triangles: u64,
    vertices: u64,
    /// The longest line, in bytes without its line break.
    line: usize,
}

const LIMITS: Limits = Limits { triangles: MAX_TRIANGLES as u64, vertices: MAX_OBJ_VERTICES, line: MAX_OBJ_LINE_BYTES };

/// An error at a line of the file: its number, the field (the statement's keyword, or `obj`)
/// and the reason.
type LineError = (usize, &'static str, String);

fn at_line(shown: &str, (line, field, reason): LineError) -> Error {
    Error::scene(shown, line, field, reason)
}

/// [`load_obj_bytes_with`], and with `Some(max_memory)` the memory check of
/// [`load_obj_within`], reading pieces of about `size` bytes.
fn load_text(text: &[u8], shown: &str, opt: MeshOptions, memory: Option<Option<u64>>, size: usize) -> Result<Mesh, Error> {
    let pieces = pieces(text, size);
    let tallies: Vec<Tally> = pieces.par_iter().map(|p| tally(p)).collect();
    let (counts, starts) = totals(&tallies);
    let over = counts.triangles > LIMITS.triangles || counts.positions > LIMITS.vertices;
    let memory = match memory {
        Some(max) => check_mesh_memory(&counts, text.len() as u64, max, shown),
        None => Ok(()),
    };
    if over || memory.is_err() {
        // the first malformed line comes before a count over its limit or the memory, and
        // this check finds it without allocating anything
        check_pieces(&pieces, &starts, &LIMITS).map_err(|e| at_line(shown, e))?;
        memory?;
        // (the check names the line where a count passes its limit)
        return Err(Error::scene(shown, 1, "obj", "the counts pass the limits"));
    }
    let parsed = parse_pieces(&pieces, &tallies, &starts, &counts).map_err(|e| at_line(shown, e))?;
    if parsed.colours > 0 {
        check_colours(text, shown)?;
    }
    build_mesh(parsed, counts.triangles, opt, shown)
}

/// The counts of `text` after every statement is checked, within the limits `lim`, reading
/// pieces of about `size` bytes.
fn check_within(text: &[u8], shown: &str, lim: &Limits, size: usize) -> Result<ObjCounts, Error> {
    let pieces = pieces(text, size);
    let tallies: Vec<Tally> = pieces.par_iter().map(|p| tally(p)).collect();
    let (mut counts, starts) = totals(&tallies);
    counts.colours = check_pieces(&pieces, &starts, lim).map_err(|e| at_line(shown, e))?;
    Ok(counts)
}

/// The size of the pieces a text of `len` bytes is read in: several per thread, and none
/// much smaller than 256 kB.
fn piece_size(len: usize) -> usize {
    let threads = rayon::current_num_threads().max(1);
    (len / (8 * threads)).clamp(1 << 18, 1 << 24)
}

/// `text` cut into pieces of whole lines (each ends with its line break, but the last), each
/// the first line that ends at or after `size` bytes (at least one byte).
fn pieces(text: &[u8], size: usize) -> Vec<&[u8]> {
    let size = size.max(1);
    let mut out = Vec::new();
    let mut start = 0;
    while start < text.len() {
        let cut = start + size - 1;
        let end = match text.get(cut..).and_then(|rest| memchr::memchr(b'\n', rest)) {
            Some(i) => cut + i + 1,
            None => text.len(),
        };
        out.push(&text[start..end]);
        start = end;
    }
    out
}

// ---------------------------------------------------------------------------------------
// Lines and words

/// What each byte of an ASCII line is to [`Words`]: [`SPACE`] for whitespace as
/// `str::split_whitespace` finds it among ASCII characters, [`COMMENT`] for `#`, 0 for a
/// byte of a word.
static CLASS: [u8; 256] = {
    let mut c = [0u8; 256];
    let mut i = 0;
    while i < 256 {
        c[i] = match i as u8 {
            b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r' => SPACE,
            b'#' => COMMENT,
            _ => 0,
        };
        i += 1;
    }
    c
};
const SPACE: u8 = 1;
const COMMENT: u8 = 2;

/// The words of a line before its comment (`#` starts one anywhere): split at ASCII
/// whitespace for an ASCII line, at any Unicode whitespace otherwise.
enum Words<'a> {
    Ascii { line: &'a str, at: usize },
    Any(std::str::SplitWhitespace<'a>),
}

impl<'a> Words<'a> {
    fn new(line: &'a str, ascii: bool) -> Self {
        if ascii {
            Words::Ascii { line, at: 0 }
        } else {
            Words::Any(line.split('#').next().unwrap_or("").split_whitespace())
        }
    }

    /// The rest of an ASCII line, after the words read so far.
    fn rest(&self) -> Option<&'a [u8]> {
        match self {
            Words::Ascii { line, at } => line.as_bytes().get(*at..),
            Words::Any(_) => None,
        }
    }
}

impl<'a> Iterator for Words<'a> {
    type Item = &'a str;

    #[inline]
    fn next(&mut self) -> Option<&'a str> {
        match self {
            Words::Ascii { line, at } => {
                let b = line.as_bytes();
                let mut i = *at;
                while i < b.len() && CLASS[b[i] as usize] == SPACE {
                    i += 1;
                }
                if i == b.len() || CLASS[b[i] as usize] == COMMENT {
                    *at = b.len();
                    return None;
                }
                let start = i;
                while i < b.len() && CLASS[b[i] as usize] == 0 {
                    i += 1;
                }
                *at = i;
                line.get(start..i)
            }
            Words::Any(words) => words.next(),
        }
    }
}

/// Calls `each(number, line)` for the lines of a piece starting after line `first`, each
/// without its line break (`\n`, or `\r\n` as `BufRead::lines` reads them), as long as it
/// returns `Ok`; `Err` at a line longer than `max_line` bytes or one that is not valid
/// UTF-8. `each` is also told whether the line is ASCII.
fn each_line(
    piece: &[u8],
    first: u64,
    max_line: usize,
    mut each: impl FnMut(usize, &str, bool) -> Result<(), LineError>,
) -> Result<(), LineError> {
    let valid = match std::str::from_utf8(piece) {
        Ok(_) => piece.len(),
        Err(e) => e.valid_up_to(),
    };
    let text = std::str::from_utf8(&piece[..valid]).unwrap_or("");
    let all_ascii = text.is_ascii();
    let mut number = first as usize;
    let mut start = 0;
    while start < piece.len() {
        let (mut end, next) = match memchr::memchr(b'\n', &piece[start..]) {
            Some(i) => (start + i, start + i + 1),
            None => (piece.len(), piece.len()),
        };
        if next > end && end > start && piece[end - 1] == b'\r' {
            end -= 1;
        }
        number += 1;
        if end - start > max_line {
            return Err((number, "obj", format!("a line longer than {max_line} bytes")));
        }
        // the line holds the first byte that is not UTF-8
        let Some(line) = text.get(start..end) else {
            return Err((number, "obj", "not valid UTF-8 text".into()));
        };
        each(number, line, all_ascii || line.is_ascii())?;
        start = next;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// The count

/// What bounds the vertices of one object: its corners; the forms of reference it uses
/// (bit `k` for form `k`: 0 `v`, 1 `v/vt`, 2 `v//vn`, 3 `v/vt/vn`); whether every reference
/// repeats one index without a sign.
#[derive(Clone, Copy, Debug)]
struct Object {
    corners: u64,
    forms: u8,
    one_index: bool,
}

impl Object {
    const EMPTY: Object = Object { corners: 0, forms: 0, one_index: true };

    fn join(self, o: Object) -> Object {
        Object { corners: self.corners + o.corners, forms: self.forms | o.forms, one_index: self.one_index && o.one_index }
    }

    /// At most as many vertices as the object has, with `positions` positions defined.
    fn vertices(self, positions: u64) -> u64 {
        let by_position = if self.one_index { positions.saturating_mul(self.forms.count_ones() as u64) } else { u64::MAX };
        self.corners.min(by_position)
    }
}

/// What the count finds in one piece. For a piece that is read without error, its
/// statements are the ones the parse writes.
#[derive(Clone, Debug, Default)]
struct Tally {
    lines: u64,
    trailing_comments: u64,
    positions: u64,
    tex_coords: u64,
    normals: u64,
    faces: u64,
    corners: u64,
    polygon_corners: u64,
    triangles: u64,
    /// The object the piece starts in (continued from the pieces before), if an `o` or `g`
    /// ends it in this piece, with the piece's positions up to there.
    first_end: Option<(Object, u64)>,
    /// The objects that start and end in this piece and have faces, each with the piece's
    /// positions up to its end.
    ended: Vec<(Object, u64)>,
    /// The object the piece ends in.
    open: Option<Object>,
}

/// The form of a vertex reference, and whether it repeats one index without a sign; only
/// what bounds the vertices (a malformed reference is found by the parse).
fn reference_form(a: &str) -> (u8, bool) {
    let (_, [v, vt, vn]) = parts(a.as_bytes());
    let form = 1 << (!vt.is_empty() as u8 + 2 * !vn.is_empty() as u8);
    let same = |p: &[u8]| p.is_empty() || p == v;
    (form, !v.starts_with(b"-") && same(vt) && same(vn))
}

/// The references of a face on an ASCII line (`rest`, after its keyword), in one pass over
/// its bytes: how many there are, and their forms as [`reference_form`] finds them.
fn face_forms(rest: &[u8]) -> (u64, Object) {
    let mut face = Object::EMPTY;
    let mut n = 0;
    let mut i = 0;
    loop {
        while i < rest.len() && CLASS[rest[i] as usize] == SPACE {
            i += 1;
        }
        if i == rest.len() || CLASS[rest[i] as usize] == COMMENT {
            return (n, face);
        }
        let start = i;
        let (mut slashes, mut cut) = (0, [0; 2]);
        while i < rest.len() && CLASS[rest[i] as usize] == 0 {
            if rest[i] == b'/' {
                if slashes < 2 {
                    cut[slashes] = i;
                }
                slashes += 1;
            }
            i += 1;
        }
        let [v, vt, vn]: [&[u8]; 3] = match slashes {
            0 => [&rest[start..i], &[], &[]],
            1 => [&rest[start..cut[0]], &rest[cut[0] + 1..i], &[]],
            _ => [&rest[start..cut[0]], &rest[cut[0] + 1..cut[1]], &rest[cut[1] + 1..i]],
        };
        face.forms |= 1 << (!vt.is_empty() as u8 + 2 * !vn.is_empty() as u8);
        let same = |p: &[u8]| p.is_empty() || p == v;
        face.one_index &= slashes <= 2 && !v.starts_with(b"-") && same(vt) && same(vn);
        n += 1;
    }
}

/// The count of one piece: the first word of each line, and the words of the faces. It
/// stops at a line that is not UTF-8 (where the parse stops too).
fn tally(piece: &[u8]) -> Tally {
    let mut t = Tally::default();
    let mut object = Object::EMPTY;
    let mut continued = true;
    let _ = each_line(piece, 0, usize::MAX, |_, line, ascii| {
        let mut words = Words::new(line, ascii);
        let Some(tag) = words.next() else { return Ok(()) };
        if line.as_bytes().contains(&b'#') {
            t.trailing_comments += 1;
        }
        match tag.as_bytes() {
            b"v" => t.positions += 1,
            b"vt" => t.tex_coords += 1,
            b"vn" => t.normals += 1,
            b"f" | b"l" => {
                let (n, mut face) = match words.rest() {
                    Some(rest) => face_forms(rest),
                    None => {
                        let mut face = Object::EMPTY;
                        let mut n = 0;
                        for a in words {
                            let (form, one) = reference_form(a);
                            face.forms |= form;
                            face.one_index &= one;
                            n += 1;
                        }
                        (n, face)
                    }
                };
                if n >= 3 {
                    face.corners = n;
                    object = object.join(face);
                    t.faces += 1;
                    t.corners += n;
                    t.triangles += n - 2;
                    if n > 4 {
                        t.polygon_corners += n;
                    }
                }
            }
            b"o" | b"g" => {
                let o = std::mem::replace(&mut object, Object::EMPTY);
                if continued {
                    t.first_end = Some((o, t.positions));
                    continued = false;
                } else if o.corners > 0 {
                    t.ended.push((o, t.positions));
                }
            }
            _ => {}
        }
        Ok(())
    });
    t.lines = memchr::memchr_iter(b'\n', piece).count() as u64 + u64::from(piece.last().is_some_and(|&b| b != b'\n'));
    t.open = Some(object);
    t
}

/// Where a piece starts: the lines and statements of the pieces before it.
#[derive(Clone, Copy, Debug, Default)]
struct Start {
    lines: u64,
    positions: u64,
    tex_coords: u64,
    normals: u64,
    faces: u64,
    corners: u64,
    triangles: u64,
}

impl Start {
    /// Where the piece after one that starts here and tallies `t` starts.
    fn after(self, t: &Tally) -> Start {
        Start {
            lines: self.lines + t.lines,
            positions: self.positions + t.positions,
            tex_coords: self.tex_coords + t.tex_coords,
            normals: self.normals + t.normals,
            faces: self.faces + t.faces,
            corners: self.corners + t.corners,
            triangles: self.triangles + t.triangles,
        }
    }
}

/// The counts of a file from those of its pieces, and where each piece starts.
fn totals(tallies: &[Tally]) -> (ObjCounts, Vec<Start>) {
    let mut c = ObjCounts::default();
    let mut starts = Vec::with_capacity(tallies.len());
    let mut object = Object::EMPTY;
    for t in tallies {
        starts.push(Start {
            lines: c.lines,
            positions: c.positions,
            tex_coords: c.tex_coords,
            normals: c.normals,
            faces: c.faces,
            corners: c.corners,
            triangles: c.triangles,
        });
        if let Some((o, p)) = t.first_end {
            c.vertices = c.vertices.saturating_add(object.join(o).vertices(c.positions + p));
            object = Object::EMPTY;
        }
        for &(o, p) in &t.ended {
            c.vertices = c.vertices.saturating_add(o.vertices(c.positions + p));
        }
        if let Some(o) = t.open {
            object = object.join(o);
        }
        c.lines += t.lines;
        c.trailing_comments += t.trailing_comments;
        c.positions += t.positions;
        c.tex_coords += t.tex_coords;
        c.normals += t.normals;
        c.faces += t.faces;
        c.corners += t.corners;
        c.polygon_corners += t.polygon_corners;
        c.triangles += t.triangles;
    }
    c.vertices = c.vertices.saturating_add(object.vertices(c.positions));
    (c, starts)
}

// ---------------------------------------------------------------------------------------
// The parse

/// An index a reference does not give (`vt` or `vn`).
const NONE: u32 = u32::MAX;

/// Set on the position index of the first corner of each face (positions are fewer than
/// [`MAX_OBJ_VERTICES`], below 2^28).
const FACE_START: u32 = 1 << 31;

/// Where the parse of one piece writes: its share of the file's arrays.
struct Out<'a> {
    positions: &'a mut [[f32; 3]],
    tex_coords: &'a mut [[f32; 2]],
    normals: &'a mut [[f32; 3]],
    /// Each corner's position, texture coordinate and normal index (from 0, [`NONE`] for
    /// one not given), the first corner of a face marked with [`FACE_START`].
    corners: &'a mut [[u32; 3]],
    /// The corners (numbered in the whole file) at which an `o` or `g` ends an object.
    object_ends: Vec<u64>,
    every_tex_coord: bool,
    every_normal: bool,
}

/// `slot` of `out`, or the error of a piece whose statements are not the ones counted.
fn slot<T>(out: &mut [T], k: u64, line: usize) -> Result<&mut T, LineError> {
    out.get_mut(k as usize).ok_or_else(|| (line, "obj", "more statements than counted".to_string()))
}

fn finite(a: &str, what: &'static str, line: usize) -> Result<f32, LineError> {
    match a.parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err((line, what, format!("`{a}` is not a finite number"))),
    }
}

/// The first `N` words as finite numbers (further words are ignored).
fn numbers<const N: usize>(words: &mut Words, what: &'static str, line: usize) -> Result<[f32; N], LineError> {
    let mut v = [0.0; N];
    for (k, x) in v.iter_mut().enumerate() {
        let Some(a) = words.next() else {
            return Err((line, what, format!("expected {N} numbers, found {k}")));
        };
        *x = finite(a, what, line)?;
    }
    Ok(v)
}

/// Checks every statement of one piece, which starts at `s`, and with `out` writes what
/// they give; the first error, or a count over its limit, stops it. Gives the number of
/// `v` statements with a colour.
fn parse_piece(piece: &[u8], s: &Start, lim: &Limits, mut out: Option<&mut Out>) -> Result<u64, LineError> {
    let mut c = *s;
    let mut colours = 0;
    let mut face: Vec<[u32; 3]> = Vec::new();
    each_line(piece, s.lines, lim.line, |line, text, ascii| {
        let mut words = Words::new(text, ascii);
        let Some(tag) = words.next() else { return Ok(()) };
        match tag.as_bytes() {
            b"v" => {
                let mut p = [0.0f32; 3];
                let mut found = 0;
                let mut fourth = "";
                for a in words {
                    if found < 3 {
                        p[found] = finite(a, "v", line)?;
                    } else if found == 3 {
                        fourth = a;
                    }
                    found += 1;
                }
                match found {
                    0..=2 => return Err((line, "v", format!("expected 3 numbers, found {found}"))),
                    3 => {}
                    6 => colours += 1,
                    // a weight that divides the position
                    4 => {
                        let w = finite(fourth, "v", line)?;
                        if w == 0.0 {
                            return Err((line, "v", "the weight (the fourth number) is zero".into()));
                        }
                        if p.iter().any(|x| !(x / w).is_finite()) {
                            return Err((line, "v", format!("the position divided by the weight `{fourth}` is not finite")));
                        }
                        p = p.map(|x| x / w);
                    }
                    n => return Err((line, "v", format!("expected 3 numbers, 4 (with a weight) or 6 (with a colour), found {n}"))),
                }
                if let Some(o) = out.as_deref_mut() {
                    *slot(o.positions, c.positions - s.positions, line)? = p;
                }
                c.positions += 1;
                if c.positions > lim.vertices {
                    return Err((
                        line,
                        "v",
                        format!(
                            "{} `v` lines up to here (counted before the file is parsed); the limit is {} vertices, three \
                             per triangle of the largest mesh",
                            c.positions, lim.vertices
                        ),
                    ));
                }
            }
            b"vt" => {
                let t = numbers::<2>(&mut words, "vt", line)?;
                if let Some(o) = out.as_deref_mut() {
                    *slot(o.tex_coords, c.tex_coords - s.tex_coords, line)? = t;
                }
                c.tex_coords += 1;
            }
            b"vn" => {
                let n = numbers::<3>(&mut words, "vn", line)?;
                if let Some(o) = out.as_deref_mut() {
                    *slot(o.normals, c.normals - s.normals, line)? = n;
                }
                c.normals += 1;
            }
            b"o" | b"g" => {
                if let Some(o) = out.as_deref_mut() {
                    if o.object_ends.last() != Some(&c.corners) {
                        o.object_ends.push(c.corners);
                    }
                }
            }
            b"usemtl" => {
                // the material's name: the rest of the line after its first space
                let before_comment = text.split('#').next().unwrap_or("");
                if before_comment.split_once(' ').is_none_or(|(_, name)| name.trim().is_empty()) {
                    return Err((line, "usemtl", "a material name is missing".into()));
                }
            }
            b"f" | b"l" => {
                let field = if tag == "f" { "f" } else { "l" };
                let defined = [c.positions, c.tex_coords, c.normals];
                face.clear();
                for a in words {
                    face.push(reference(a, defined).map_err(|r| (line, field, r))?);
                }
                let n = face.len() as u64;
                if tag == "f" && n < 3 {
                    return Err((line, "f", format!("a face needs at least 3 vertices, found {n}")));
                }
                if n == 0 {
                    return Err((line, "l", "a line needs at least one vertex".into()));
                }
                if n >= 3 {
                    if let Some(o) = out.as_deref_mut() {
                        let k = (c.corners - s.corners) as usize;
                        let Some(dest) = o.corners.get_mut(k..k + face.len()) else {
                            return Err((line, "obj", "more statements than counted".to_string()));
                        };
                        dest.copy_from_slice(&face);
                        dest[0][0] |= FACE_START;
                        o.every_tex_coord &= face.iter().all(|r| r[1] != NONE);
                        o.every_normal &= face.iter().all(|r| r[2] != NONE);
                    }
                    c.faces += 1;
                    c.corners += n;
                    c.triangles += n - 2;
                }
                if c.triangles > lim.triangles {
                    return Err((
                        line,
                        field,
                        format!(
                            "{} triangles in the {} faces up to here (a face of n vertices makes n - 2; counted before the \
                             file is parsed); the limit is {}",
                            c.triangles, c.faces, lim.triangles
                        ),
                    ));
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    Ok(colours)
}

/// One vertex reference of a face, `v`, `v/vt`, `v//vn` or `v/vt/vn`, checked against the
/// positions, texture coordinates and normals defined so far (`defined`, in that order):
/// the three indices it names, from 0 and negative ones resolved, [`NONE`] for one not
/// given.
fn reference(a: &str, defined: [u64; 3]) -> Result<[u32; 3], String> {
    let mut named = [NONE; 3];
    let (n, split) = parts(a.as_bytes());
    for (k, &part) in split.iter().enumerate().take(n) {
        if part.is_empty() && k > 0 {
            continue;
        }
        let count = defined[k] as i64;
        let Some(idx) = integer(part) else {
            return Err(format!("`{a}` is not a vertex reference"));
        };
        let resolved = if idx < 0 { count.saturating_add(idx).saturating_add(1) } else { idx };
        if idx == 0 || resolved < 1 || resolved > count {
            return Err(format!("index {idx} out of range (1..={count} defined so far)"));
        }
        // below the count of statements, which is below 2^32 in a file of at most 4 GiB
        named[k] = (resolved - 1) as u32;
    }
    if n > 3 {
        return Err(format!("`{a}` is not a vertex reference (more than three parts)"));
    }
    Ok(named)
}

/// The parts of `a` between its slashes: how many there are (4 for four or more) and the
/// first three (empty where there are fewer).
fn parts(a: &[u8]) -> (usize, [&[u8]; 3]) {
    let mut out: [&[u8]; 3] = [&[]; 3];
    let mut rest = a;
    for (k, part) in out.iter_mut().enumerate() {
        match rest.iter().position(|&c| c == b'/') {
            Some(i) => {
                *part = &rest[..i];
                rest = &rest[i + 1..];
            }
            None => {
                *part = rest;
                return (k + 1, out);
            }
        }
    }
    (4, out)
}

/// A decimal integer as `i64::from_str` reads it (a sign, then at least one digit); `None`
/// for anything else or a value out of range.
fn integer(s: &[u8]) -> Option<i64> {
    let (negative, digits) = match s {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, s),
    };
    if digits.is_empty() {
        return None;
    }
    // gathered as a negative number, which reaches `i64::MIN`
    let mut v: i64 = 0;
    for &d in digits {
        let d = d.wrapping_sub(b'0');
        if d > 9 {
            return None;
        }
        v = v.checked_mul(10)?.checked_sub(d as i64)?;
    }
    if negative {
        Some(v)
    } else {
        v.checked_neg()
    }
}

/// Checks the pieces, each from its start: the first error in the file, or the number of
/// `v` statements with a colour.
fn check_pieces(pieces: &[&[u8]], starts: &[Start], lim: &Limits) -> Result<u64, LineError> {
    pieces.par_iter().zip(starts).map(|(p, s)| parse_piece(p, s, lim, None)).collect::<Vec<_>>().into_iter().sum()
}

/// What the parse of a file gives, before its corners are made vertices.
struct Parsed {
    positions: Vec<[f32; 3]>,
    tex_coords: Vec<[f32; 2]>,
    normals: Vec<[f32; 3]>,
    corners: Vec<[u32; 3]>,
    object_ends: Vec<u64>,
    every_tex_coord: bool,
    every_normal: bool,
    /// `v` statements with a colour.
    colours: u64,
}

/// Parses the pieces, each into its share of arrays of the counted sizes.
fn parse_pieces(pieces: &[&[u8]], tallies: &[Tally], starts: &[Start], c: &ObjCounts) -> Result<Parsed, LineError> {
    let mut positions = vec![[0.0f32; 3]; c.positions as usize];
    let mut tex_coords = vec![[0.0f32; 2]; c.tex_coords as usize];
    let mut normals = vec![[0.0f32; 3]; c.normals as usize];
    let mut corners = vec![[0u32; 3]; c.corners as usize];
    let mut outs = Vec::with_capacity(pieces.len());
    let colours;
    {
        let (mut p, mut t, mut n, mut k) = (&mut positions[..], &mut tex_coords[..], &mut normals[..], &mut corners[..]);
        for tl in tallies {
            let (p0, p1) = std::mem::take(&mut p).split_at_mut(tl.positions as usize);
            let (t0, t1) = std::mem::take(&mut t).split_at_mut(tl.tex_coords as usize);
            let (n0, n1) = std::mem::take(&mut n).split_at_mut(tl.normals as usize);
            let (k0, k1) = std::mem::take(&mut k).split_at_mut(tl.corners as usize);
            (p, t, n, k) = (p1, t1, n1, k1);
            outs.push(Out {
                positions: p0,
                tex_coords: t0,
                normals: n0,
                corners: k0,
                object_ends: Vec::new(),
                every_tex_coord: true,
                every_normal: true,
            });
        }
        let results: Vec<_> = pieces
            .par_iter()
            .zip(starts)
            .zip(outs.par_iter_mut())
            .map(|((piece, s), out)| parse_piece(piece, s, &LIMITS, Some(out)))
            .collect();
        colours = results.into_iter().sum::<Result<u64, _>>()?;
    }
    let object_ends = outs.iter().flat_map(|o| o.object_ends.iter().copied()).collect();
    let every_tex_coord = outs.iter().all(|o| o.every_tex_coord);
    let every_normal = outs.iter().all(|o| o.every_normal);
    drop(outs);
    Ok(Parsed { positions, tex_coords, normals, corners, object_ends, every_tex_coord, every_normal, colours })
}

// a vertex's key: the object (fewer than 2^36, one per line at most), the position index
// (28 bits) and the other two (32 bits each)
const _: () = assert!(MAX_OBJ_VERTICES < 1 << 28 && MAX_OBJ_BYTES < 1 << 36);

/// A hash of the keys of the vertices that share a position with another of their object.
#[derive(Default)]
struct KeyHasher(u64);

impl std::hash::Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }

    fn write_u64(&mut self, x: u64) {
        let m = ((self.0 ^ x) as u128).wrapping_mul(0x9e37_79b9_7f4a_7c15_f39c_c060_5ced_c835);
        self.0 = (m >> 64) as u64 ^ m as u64;
    }

    fn write_u128(&mut self, x: u128) {
        self.write_u64(x as u64);
        self.write_u64((x >> 64) as u64);
    }
}

/// The mesh of a parsed file: each distinct corner of an object made a vertex, numbered in
/// the order the faces first use them, and the faces fanned (`a b c d` makes `a b c` and
/// `a c d`).
fn build_mesh(parsed: Parsed, triangles: u64, opt: MeshOptions, shown: &str) -> Result<Mesh, Error> {
    let Parsed { positions, tex_coords, normals, mut corners, object_ends, every_tex_coord, every_normal, .. } = parsed;
    // the vertex made first of each position in the object, if any; the indices of each
    // vertex go to the front of `corners` (never past the corner being read)
    let mut first_of = vec![u32::MAX; positions.len()];
    let mut others: HashMap<u128, u32, std::hash::BuildHasherDefault<KeyHasher>> = HashMap::default();
    let mut indices = Vec::with_capacity(triangles as usize);
    let mut ends = object_ends.iter().peekable();
    let (mut object, mut object_first, mut next) = (0u128, 0u32, 0u32);
    let (mut a, mut b, mut k) = (0u32, 0u32, 0u8);
    for i in 0..corners.len() {
        while ends.next_if(|&&e| e <= i as u64).is_some() {
            object_first = next;
            object += 1;
        }
        let [p, vt, vn] = corners[i];
        let v = p & !FACE_START;
        let seen = first_of[v as usize];
        let id = if seen != u32::MAX && seen >= object_first {
            let [_, t, n] = corners[seen as usize];
            if t == vt && n == vn {
                seen
            } else {
                let key = v as u128 | (vt as u128) << 28 | (vn as u128) << 60 | object << 92;
                match others.get(&key) {
                    Some(&id) => id,
                    None => {
                        others.insert(key, next);
                        corners[next as usize] = [v, vt, vn];
                        next += 1;
                        next - 1
                    }
                }
            }
        } else {
            first_of[v as usize] = next;
            corners[next as usize] = [v, vt, vn];
            next += 1;
            next - 1
        };
        if p & FACE_START != 0 {
            (a, k) = (id, 1);
        } else if k == 1 {
            (b, k) = (id, 2);
        } else {
            indices.push([a, b, id]);
            b = id;
        }
    }
    drop((first_of, others));
    corners.truncate(next as usize);
    // the limits, on what was parsed: the count gives exactly these triangles, and never
    // fewer vertices than a mesh within its limits can have, so these only fail if the
    // count has a bug
    if indices.len() > MAX_TRIANGLES {
        return Err(Error::scene(shown, 1, "obj", format!("{} triangles; the limit is {MAX_TRIANGLES}", indices.len())));
    }
    if corners.len() as u64 > MAX_OBJ_VERTICES {
        return Err(Error::scene(shown, 1, "obj", format!("{} vertices; the limit is {MAX_OBJ_VERTICES}", corners.len())));
    }
    if indices.is_empty() {
        return Err(Error::scene(shown, 1, "obj", "the file has no faces"));
    }
    let flip = |v: f32| if opt.flip_tex_coords { 1.0 - v } else { v };
    let mesh = Mesh {
        positions: corners.iter().map(|k| PackedVec3::from_array(positions[k[0] as usize])).collect(),
        indices,
        normals: (every_normal && !opt.face_normals)
            .then(|| corners.iter().map(|k| PackedVec3::from_array(normals[k[2] as usize])).collect()),
        uvs: every_tex_coord.then(|| {
            corners
                .iter()
                .map(|k| {
                    let [u, v] = tex_coords[k[1] as usize];
                    Vec2::new(u, flip(v))
                })
                .collect()
        }),
    };
    Ok(mesh)
}

/// Refuses, as the file's colours are read, a face of an object that uses a vertex without a
/// colour while other vertices have one: colours (the last three of six numbers of a `v`,
/// up to the first that is not a number) are taken in order, one for each of the first
/// vertices, and must cover every vertex a face uses once any are given. They are not kept;
/// only files with colours are read this once more.
fn check_colours(text: &[u8], shown: &str) -> Result<(), Error> {
    let (mut positions, mut values) = (0u64, 0u64);
    // the largest position (from 0) a face of the object uses, and the first line using it
    let mut used: Option<(u64, usize)> = None;
    let check = |used: Option<(u64, usize)>, values: u64| match used {
        Some((v, line)) if values > 0 && 3 * v + 2 >= values => Err(Error::scene(
            shown,
            line,
            "f",
            format!(
                "vertex {} has no colour, while `v` lines give colours to {} vertices: either every vertex has one, or none",
                v + 1,
                values / 3
            ),
        )),
        _ => Ok(()),
    };
    let mut result = Ok(());
    let _ = each_line(text, 0, usize::MAX, |line, text, ascii| {
        let mut words = Words::new(text, ascii);
        match words.next() {
            Some("v") => {
                positions += 1;
                let w: Vec<&str> = words.collect();
                if w.len() == 6 {
                    values += w[3..].iter().take_while(|a| a.parse::<f32>().is_ok()).count() as u64;
                }
            }
            Some("f" | "l") => {
                let refs: Vec<&str> = words.collect();
                if refs.len() >= 3 {
                    for a in refs {
                        let idx: i64 = a.split('/').next().and_then(|p| p.parse().ok()).unwrap_or(1);
                        let v = (if idx < 0 { positions as i64 + idx } else { idx - 1 }).max(0) as u64;
                        if used.is_none_or(|(u, _)| v > u) {
                            used = Some((v, line));
                        }
                    }
                }
            }
            Some("o" | "g") => {
                if let Err(e) = check(used.take(), values) {
                    result = Err(e);
                    return Err((0, "", String::new()));
                }
            }
            _ => {}
        }
        Ok(())
    });
    result?;
    check(used, values)
}

/// The bytes [`check_stream`] reads at a time.
const STREAM_BLOCK: u64 = 4 << 20;

/// Checks a file as it streams past, `block` bytes read at a time and the whole lines read
/// so far checked, without holding it: the counts, or the first error.
fn check_stream(read: &mut impl Read, shown: &str, lim: &Limits, block: u64) -> Result<ObjCounts, Error> {
    let io = |e: std::io::Error| Error::Io { path: shown.to_string(), reason: e.to_string() };
    let mut buf = Vec::new();
    let mut tallies = Vec::new();
    let mut at = Start::default();
    let mut colours = 0;
    loop {
        let n = read.by_ref().take(block.max(1)).read_to_end(&mut buf).map_err(io)?;
        let end = if n == 0 {
            buf.len()
        } else {
            match memchr::memrchr(b'\n', &buf) {
                Some(i) => i + 1,
                // a line longer than the limit is named as soon as that is seen
                None if buf.len() > lim.line + 2 => buf.len(),
                None => continue,
            }
        };
        let piece = &buf[..end];
        let t = tally(piece);
        colours += parse_piece(piece, &at, lim, None).map_err(|e| at_line(shown, e))?;
        at = at.after(&t);
        tallies.push(t);
        buf.drain(..end);
        if n == 0 {
            return Ok(ObjCounts { colours, ..totals(&tallies).0 });
        }
    }
}

#[cfg(test)]
#[path = "obj_tests.rs"]
mod tests;
