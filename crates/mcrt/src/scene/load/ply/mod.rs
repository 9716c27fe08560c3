//! Stanford PLY meshes (`ascii`, `binary_little_endian`, `binary_big_endian`; gzip-compressed
//! files too), read by hand as Mitsuba 3's `ply` shape reads them:
//!
//! - `element vertex`: positions `x y z` (required), normals `nx ny nz`, texture coordinates
//!   under the first pair present of `u v`, `texture_u texture_v`, `s t`, `texture_s
//!   texture_t`; any scalar types.
//! - `element face`: the list `vertex_index` or `vertex_indices` (any integer types); a
//!   polygon of `n` corners is fanned into `n - 2` triangles (Mitsuba takes triangles only).
//! - Every other scalar property of a vertex or a face is kept as a [`MeshAttribute`] named
//!   as Mitsuba names it: `r g b [a]` or `red green blue [alpha]` make `vertex_color` (or
//!   `face_color`); consecutive properties `P_x P_y P_z`, `P_r P_g P_b`, `P_0 P_1 P_2` or
//!   `P_1 P_2 P_3` (one to four of them, in that order) make `vertex_P` (`vertex_P_color` for
//!   `r g b`); any other property `Q` is kept alone as `vertex_Q` (`quality` becomes
//!   `vertex_quality`, which Mitsuba drops). Values are the file's numbers as `f32`; Mitsuba
//!   also keeps colours as written, but scales integer non-colour attributes to `[0, 1]`
//!   and decodes them from sRGB, which this reader does not.
//! - List properties other than the face indices, and other elements, are skipped.
//!
//! Before anything is allocated, the header's counts are held against the limits
//! ([`MAX_TRIANGLES`], [`MAX_PLY_VERTICES`]) and against the bytes the file has (an element
//! needs at least the bytes of its scalar properties, one count per list, in binary; two
//! characters a value in ASCII), and the memory the mesh will take against the memory there
//! is ([`super::budget`]). A first pass over the data then checks every value and counts
//! the triangles, and only then is the mesh allocated and filled by a second pass of the
//! same code. Errors name the file and, for the header and ASCII data, the line; for binary
//! data the element, its index and the byte offset.

use super::budget::{self, MeshCounts};
use crate::error::Error;
use crate::geometry::{Mesh, MeshAttribute, MeshAttributes};
use crate::math::{PackedVec3, Vec2};
use crate::scene::build::MAX_TRIANGLES;
use header::{header, Element, Format, Header, Scalar};
use std::io::Read;
use std::path::Path;

mod header;

/// Largest PLY file read (after decompression, for a gzip file).
pub const MAX_PLY_BYTES: u64 = 4 << 30;
/// Longest PLY header, in bytes.
pub const MAX_PLY_HEADER_BYTES: usize = 1 << 20;
/// Most vertices of a PLY mesh: three per triangle of the largest mesh.
pub const MAX_PLY_VERTICES: u64 = 3 * MAX_TRIANGLES as u64;

/// How a mesh file is turned into a mesh (the shape's parameters of the same names).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshOptions {
    /// Drop the file's vertex normals: flat shading by the triangles' own normals.
    pub face_normals: bool,
    /// `v -> 1 - v` for every texture coordinate.
    pub flip_tex_coords: bool,
}

/// A mesh and the named attributes read beside it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadedMesh {
    pub mesh: Mesh,
    pub attributes: MeshAttributes,
}

/// Loads the PLY file at `path` (plain or gzip-compressed); `shown` names it in messages. The
/// mesh's memory is held against `max_memory` (`None`: the memory available) before it is
/// allocated, and the file's size before it is read.
pub fn load_ply(path: &Path, shown: &str, opt: MeshOptions, max_memory: Option<u64>) -> Result<LoadedMesh, Error> {
    let io = |e: std::io::Error| Error::Io { path: shown.to_string(), reason: e.to_string() };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_PLY_BYTES {
        return Err(Error::scene(shown, 1, "ply", format!("a file of {len} bytes; the limit is {MAX_PLY_BYTES}")));
    }
    let mut file = std::fs::File::open(path).map_err(io)?;
    let mut data = Vec::new();
    let mut magic = [0u8; 2];
    let n = file.read(&mut magic).map_err(io)?;
    data.extend_from_slice(&magic[..n]);
    if data == [0x1f, 0x8b] {
        data = budget::gunzip(std::io::Cursor::new(data).chain(file), MAX_PLY_BYTES, max_memory)
            .map_err(|r| Error::scene(shown, 1, "ply", r))?;
    } else {
        let held = MeshCounts::default();
        budget::check(&held, len, max_memory, |r| Error::scene(shown, 1, "ply", r))?;
        data.reserve_exact(len.saturating_sub(n as u64) as usize);
        file.read_to_end(&mut data).map_err(io)?;
    }
    read(&data, shown, opt, max_memory)
}

/// [`load_ply`] of a file held in memory (plain or gzip-compressed); the memory of the mesh
/// is held against the memory available.
pub fn load_ply_bytes(data: &[u8], shown: &str, opt: MeshOptions) -> Result<LoadedMesh, Error> {
    if data.starts_with(&[0x1f, 0x8b]) {
        let plain = budget::gunzip(data, MAX_PLY_BYTES, None).map_err(|r| Error::scene(shown, 1, "ply", r))?;
        return read(&plain, shown, opt, None);
    }
    read(data, shown, opt, None)
}

/// What a property of the vertex or face element is read into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Slot in the vertex's fixed values: `x y z nx ny nz u v`.
    Fixed(usize),
    /// The face's index list.
    Indices,
    /// Component of a named attribute (its index among the element's attributes).
    Attr(usize, usize),
    Skip,
}

/// The roles of an element's properties and the attributes they make.
struct Plan {
    roles: Vec<Role>,
    attrs: Vec<(String, usize)>,
    /// Where each attribute's values start among the element's (and, last, their number).
    offsets: Vec<usize>,
    normals: bool,
    uvs: bool,
}

fn plan_vertex(el: &Element, opt: MeshOptions) -> Result<Plan, String> {
    let find = |n: &str| el.props.iter().position(|p| p.name == n && p.list.is_none());
    let mut roles = vec![Role::Skip; el.props.len()];
    for (k, n) in ["x", "y", "z"].into_iter().enumerate() {
        roles[find(n).ok_or_else(|| format!("element `vertex` has no scalar property `{n}`"))?] = Role::Fixed(k);
    }
    let mut reserved = vec!["x", "y", "z", "nx", "ny", "nz"];
    let normals = ["nx", "ny", "nz"].iter().all(|n| find(n).is_some());
    if normals && !opt.face_normals {
        for (k, n) in ["nx", "ny", "nz"].into_iter().enumerate() {
            roles[find(n).unwrap_or_default()] = Role::Fixed(3 + k);
        }
    }
    let uv = [("u", "v"), ("texture_u", "texture_v"), ("s", "t"), ("texture_s", "texture_t")]
        .into_iter()
        .find(|(u, v)| find(u).is_some() && find(v).is_some());
    if let Some((u, v)) = uv {
        roles[find(u).unwrap_or_default()] = Role::Fixed(6);
        roles[find(v).unwrap_or_default()] = Role::Fixed(7);
        reserved.extend([u, v]);
    }
    let attrs = plan_attributes(el, "vertex_", &reserved, &mut roles);
    Ok(Plan { roles, offsets: offsets(&attrs), attrs, normals: normals && !opt.face_normals, uvs: uv.is_some() })
}

fn plan_face(el: &Element) -> Result<Plan, String> {
    let list = ["vertex_index", "vertex_indices"].iter().find_map(|n| el.props.iter().position(|p| p.name == *n && p.list.is_some()));
    let Some(list) = list else { return Err("element `face` has no list property `vertex_index` or `vertex_indices`".into()) };
    if !el.props[list].ty.is_int() {
        return Err(format!("the indices `{}` must have an integer type", el.props[list].name));
    }
    let mut roles = vec![Role::Skip; el.props.len()];
    roles[list] = Role::Indices;
    let attrs = plan_attributes(el, "face_", &[], &mut roles);
    Ok(Plan { roles, offsets: offsets(&attrs), attrs, normals: false, uvs: false })
}

fn offsets(attrs: &[(String, usize)]) -> Vec<usize> {
    std::iter::once(0)
        .chain(attrs.iter().scan(0, |o, a| {
            *o += a.1;
            Some(*o)
        }))
        .collect()
}

/// Groups the element's scalar properties that have no role yet (and are not `reserved`)
/// into named attributes, as the module's documentation says.
fn plan_attributes(el: &Element, prefix: &str, reserved: &[&str], roles: &mut [Role]) -> Vec<(String, usize)> {
    let free =
        |i: usize, roles: &[Role]| roles[i] == Role::Skip && el.props[i].list.is_none() && !reserved.contains(&el.props[i].name.as_str());
    let find = |n: &str, roles: &[Role]| (0..el.props.len()).find(|&i| el.props[i].name == n && free(i, roles));
    let mut attrs = Vec::new();
    for names in [["r", "g", "b", "a"], ["red", "green", "blue", "alpha"]] {
        let rgb: Option<Vec<usize>> = names[..3].iter().map(|n| find(n, roles)).collect();
        if let Some(mut at) = rgb {
            at.extend(find(names[3], roles));
            for (c, &i) in at.iter().enumerate() {
                roles[i] = Role::Attr(attrs.len(), c);
            }
            attrs.push((format!("{prefix}color"), at.len()));
            break;
        }
    }
    const SUFFIXES: [[char; 4]; 4] = [['x', 'y', 'z', 'w'], ['r', 'g', 'b', 'a'], ['0', '1', '2', '3'], ['1', '2', '3', '4']];
    let split = |n: &str| n.rsplit_once('_').filter(|(_, s)| s.len() == 1).map(|(p, s)| (p.to_string(), s.chars().next().unwrap_or(' ')));
    let mut i = 0;
    while i < el.props.len() {
        if !free(i, roles) {
            i += 1;
            continue;
        }
        let group = split(&el.props[i].name).and_then(|(p, s)| SUFFIXES.iter().position(|seq| seq[0] == s).map(|k| (p, k)));
        let mut len = 1;
        let name = match group {
            Some((p, k)) => {
                while len < 4
                    && i + len < el.props.len()
                    && free(i + len, roles)
                    && split(&el.props[i + len].name) == Some((p.clone(), SUFFIXES[k][len]))
                {
                    len += 1;
                }
                format!("{prefix}{p}{}", if k == 1 { "_color" } else { "" })
            }
            None => format!("{prefix}{}", el.props[i].name),
        };
        if attrs.iter().all(|(n, _)| *n != name) {
            for c in 0..len {
                roles[i + c] = Role::Attr(attrs.len(), c);
            }
            attrs.push((name, len));
        }
        i += len;
    }
    attrs
}

/// A value as read: integers exactly, floats as `f64`.
#[derive(Clone, Copy)]
enum Num {
    Int(i128),
    Float(f64),
}

impl Num {
    fn f64(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(f) => f,
        }
    }
}

/// Where the data of the body is read from, and where an error is.
struct Body<'a> {
    data: &'a [u8],
    pos: usize,
    format: Format,
    /// The line of `pos` (ASCII).
    line: usize,
    /// Where the value read last starts.
    last: usize,
}

impl Body<'_> {
    /// The next value of type `t`; `Err(reason)` at the end of the data or on a malformed value.
    fn value(&mut self, t: Scalar) -> Result<Num, String> {
        if self.format == Format::Ascii {
            return self.token(t);
        }
        let n = t.size();
        self.last = self.pos;
        let Some(b) = self.data.get(self.pos..self.pos + n) else { return Err("the file ends inside this element".into()) };
        self.pos += n;
        // fixed-size reads, so that no value costs a call to memcpy
        let big = self.format == Format::Big;
        let u = match n {
            1 => b[0] as u64,
            2 => {
                let a = [b[0], b[1]];
                (if big { u16::from_be_bytes(a) } else { u16::from_le_bytes(a) }) as u64
            }
            4 => {
                let a = [b[0], b[1], b[2], b[3]];
                (if big { u32::from_be_bytes(a) } else { u32::from_le_bytes(a) }) as u64
            }
            _ => {
                let a = [b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]];
                if big {
                    u64::from_be_bytes(a)
                } else {
                    u64::from_le_bytes(a)
                }
            }
        };
        use Scalar::*;
        Ok(match t {
            I8 => Num::Int(u as u8 as i8 as i128),
            U8 | U16 | U32 | U64 => Num::Int(u as i128),
            I16 => Num::Int(u as u16 as i16 as i128),
            I32 => Num::Int(u as u32 as i32 as i128),
            I64 => Num::Int(u as i64 as i128),
            F16 => Num::Float(half(u as u16)),
            F32 => Num::Float(f32::from_bits(u as u32) as f64),
            F64 => Num::Float(f64::from_bits(u)),
        })
    }

    fn token(&mut self, t: Scalar) -> Result<Num, String> {
        let line = self.line;
        while let Some(&c) = self.data.get(self.pos) {
            if !c.is_ascii_whitespace() {
                break;
            }
            if c == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        self.last = start;
        while self.data.get(self.pos).is_some_and(|c| !c.is_ascii_whitespace()) {
            self.pos += 1;
        }
        if start == self.pos {
            // at the line of the last value, not past the file's last line break
            self.line = line;
            return Err("the file ends inside this element".into());
        }
        let word = String::from_utf8_lossy(&self.data[start..self.pos]);
        if t.is_int() {
            let (lo, hi) = t.range();
            match word.parse::<i128>() {
                Ok(v) if (lo..=hi).contains(&v) => Ok(Num::Int(v)),
                _ => Err(format!("`{word}` is not an integer in {lo}..={hi}")),
            }
        } else {
            word.parse::<f64>().map(Num::Float).map_err(|_| format!("`{word}` is not a number"))
        }
    }

    /// Skips `n` values of type `t`.
    fn skip(&mut self, t: Scalar, n: u64) -> Result<(), String> {
        if self.format == Format::Ascii {
            return (0..n).try_for_each(|_| self.token(t).map(drop));
        }
        self.last = self.pos;
        let bytes = n.checked_mul(t.size() as u64).filter(|&b| b <= (self.data.len() - self.pos) as u64);
        let Some(bytes) = bytes else { return Err("the file ends inside this element".into()) };
        self.pos += bytes as usize;
        Ok(())
    }
}

/// An IEEE half-precision value.
fn half(h: u16) -> f64 {
    let (sign, exp, frac) = (if h >> 15 == 1 { -1.0 } else { 1.0 }, (h >> 10) & 0x1f, (h & 0x3ff) as f64);
    sign * match exp {
        0 => frac * 2f64.powi(-24),
        31 if frac == 0.0 => f64::INFINITY,
        31 => f64::NAN,
        e => (1.0 + frac / 1024.0) * 2f64.powi(e as i32 - 15),
    }
}

/// What the second pass fills.
struct Out {
    mesh: Mesh,
    attrs: Vec<MeshAttribute>,
}

/// Reads the PLY file in `data`.
fn read(data: &[u8], shown: &str, opt: MeshOptions, max_memory: Option<u64>) -> Result<LoadedMesh, Error> {
    let h = header(data, shown)?;
    let at = |el: &Element, reason: String| Error::scene(shown, el.line, format!("element {}", el.name), reason);
    let find = |n: &str| h.elements.iter().find(|e| e.name == n);
    for n in ["vertex", "face"] {
        if let Some(second) = h.elements.iter().filter(|e| e.name == n).nth(1) {
            return Err(Error::scene(shown, second.line, "ply header", format!("a second `element {n}`")));
        }
    }
    let Some(vertex) = find("vertex") else { return Err(Error::scene(shown, h.lines, "ply header", "no `element vertex`")) };
    let Some(face) = find("face") else { return Err(Error::scene(shown, h.lines, "ply header", "no `element face`: not a mesh")) };
    if vertex.count > MAX_PLY_VERTICES {
        return Err(at(vertex, format!("{} vertices; the limit is {MAX_PLY_VERTICES}", vertex.count)));
    }
    if face.count > MAX_TRIANGLES as u64 {
        return Err(at(face, format!("{} faces; the limit is {MAX_TRIANGLES} triangles", face.count)));
    }
    // the least the data can take: a value of each scalar and a count of each list, in
    // bytes (binary) or two characters each (ASCII)
    let body = (data.len() - h.len) as u64;
    for el in &h.elements {
        let least: u64 = el.props.iter().map(|p| if h.format == Format::Ascii { 2 } else { p.list.unwrap_or(p.ty).size() as u64 }).sum();
        // (the last value of an ASCII file may end it without a line break)
        if el.count.saturating_mul(least) > body + 1 {
            return Err(at(
                el,
                format!("{} elements of at least {least} bytes each do not fit in the {body} bytes after the header", el.count),
            ));
        }
    }
    let vplan = plan_vertex(vertex, opt).map_err(|r| at(vertex, r))?;
    let fplan = plan_face(face).map_err(|r| at(face, r))?;
    let dims = |p: &Plan| p.attrs.iter().map(|a| a.1 as u64).sum::<u64>();
    let mut counts = MeshCounts {
        vertices: vertex.count,
        triangles: face.count,
        normals: vplan.normals,
        uvs: vplan.uvs,
        attribute_values: vertex.count * dims(&vplan) + face.count * dims(&fplan),
    };
    let memory = |c: &MeshCounts| budget::check(c, data.len() as u64, max_memory, |r| at(face, r));
    memory(&counts)?;
    let triangles = pass(data, &h, (&vplan, &fplan), opt, shown, None)?;
    if triangles == 0 {
        return Err(at(face, "the mesh has no faces".into()));
    }
    counts.triangles = triangles;
    counts.attribute_values = vertex.count * dims(&vplan) + triangles * dims(&fplan);
    memory(&counts)?;
    let n = vertex.count as usize;
    let mut out = Out {
        mesh: Mesh {
            positions: Vec::with_capacity(n),
            indices: Vec::with_capacity(triangles as usize),
            normals: vplan.normals.then(|| Vec::with_capacity(n)),
            uvs: vplan.uvs.then(|| Vec::with_capacity(n)),
        },
        attrs: Vec::new(),
    };
    for (plan, count) in [(&vplan, vertex.count), (&fplan, triangles)] {
        for (name, dim) in &plan.attrs {
            out.attrs.push(MeshAttribute { name: name.clone(), dim: *dim, values: Vec::with_capacity(count as usize * dim) });
        }
    }
    pass(data, &h, (&vplan, &fplan), opt, shown, Some(&mut out))?;
    Ok(LoadedMesh { mesh: out.mesh, attributes: MeshAttributes { list: out.attrs } })
}

/// One pass over the data: every value checked, the triangles counted (and returned), and
/// with `out` the mesh and its attributes filled.
fn pass(
    data: &[u8],
    h: &Header,
    (vplan, fplan): (&Plan, &Plan),
    opt: MeshOptions,
    shown: &str,
    mut out: Option<&mut Out>,
) -> Result<u64, Error> {
    let mut b = Body { data, pos: h.len, format: h.format, line: h.lines + 1, last: h.len };
    let vertices = h.elements.iter().find(|e| e.name == "vertex").map_or(0, |e| e.count);
    let nv = vplan.attrs.len();
    let mut triangles = 0u64;
    let mut scratch: Vec<f32> = Vec::new();
    let mut corners: Vec<u32> = Vec::new();
    for el in &h.elements {
        let plan = match el.name.as_str() {
            "vertex" => Some(vplan),
            "face" => Some(fplan),
            _ => None,
        };
        // a binary element of scalars only, not read: skipped at once
        if plan.is_none() && h.format != Format::Ascii && el.props.iter().all(|p| p.list.is_none()) {
            let size: u64 = el.props.iter().map(|p| p.ty.size() as u64).sum();
            b.skip(Scalar::U8, el.count.saturating_mul(size)).map_err(|r| locate(&b, shown, el, 0, "", r))?;
            continue;
        }
        for i in 0..el.count {
            let mut fixed = [0f64; 8];
            scratch.clear();
            scratch.resize(plan.map_or(0, |pl| pl.offsets.last().copied().unwrap_or(0)), 0.0);
            corners.clear();
            for (k, p) in el.props.iter().enumerate() {
                let role = plan.map_or(Role::Skip, |pl| pl.roles[k]);
                let fail = |b: &Body, r: String| locate(b, shown, el, i, &p.name, r);
                if let Some(ct) = p.list {
                    let n = match b.value(ct).map_err(|r| fail(&b, r))? {
                        Num::Int(n) if n >= 0 => n as u64,
                        _ => return Err(fail(&b, "a negative list length".into())),
                    };
                    if role != Role::Indices {
                        b.skip(p.ty, n).map_err(|r| fail(&b, r))?;
                        continue;
                    }
                    if n < 3 {
                        return Err(fail(&b, format!("a face of {n} vertices; a face needs at least 3")));
                    }
                    for _ in 0..n {
                        match b.value(p.ty).map_err(|r| fail(&b, r))? {
                            Num::Int(v) if v >= 0 && (v as u64) < vertices => corners.push(v as u32),
                            v => return Err(fail(&b, format!("index {} out of range: there are {vertices} vertices (0-based)", v.f64()))),
                        }
                    }
                    triangles += n - 2;
                    if triangles > MAX_TRIANGLES as u64 {
                        return Err(fail(
                            &b,
                            format!("{triangles} triangles up to here (a face of n vertices makes n - 2); the limit is {MAX_TRIANGLES}"),
                        ));
                    }
                    continue;
                }
                let v = b.value(p.ty).map_err(|r| fail(&b, r))?;
                if role == Role::Skip {
                    continue;
                }
                let x = v.f64();
                if !(x as f32).is_finite() {
                    return Err(fail(&b, format!("{x:e} is not a finite number (as f32)")));
                }
                match role {
                    Role::Fixed(s) => fixed[s] = x,
                    Role::Attr(a, c) => scratch[plan.map_or(0, |pl| pl.offsets[a]) + c] = x as f32,
                    _ => {}
                }
            }
            let Some(o) = out.as_deref_mut() else { continue };
            let f = |k: usize| fixed[k] as f32;
            match plan {
                Some(pl) if std::ptr::eq(pl, vplan) => {
                    o.mesh.positions.push(PackedVec3::new(f(0), f(1), f(2)));
                    if let Some(ns) = &mut o.mesh.normals {
                        ns.push(PackedVec3::new(f(3), f(4), f(5)));
                    }
                    if let Some(uvs) = &mut o.mesh.uvs {
                        uvs.push(Vec2::new(f(6), if opt.flip_tex_coords { 1.0 - f(7) } else { f(7) }));
                    }
                    push_attrs(&mut o.attrs[..nv], pl, &scratch, 1);
                }
                Some(pl) => {
                    for w in corners.windows(2).skip(1) {
                        o.mesh.indices.push([corners[0], w[0], w[1]]);
                    }
                    push_attrs(&mut o.attrs[nv..], pl, &scratch, corners.len().saturating_sub(2));
                }
                None => {}
            }
        }
    }
    let rest = &data[b.pos.min(data.len())..];
    if (h.format == Format::Ascii && rest.iter().any(|c| !c.is_ascii_whitespace())) || (h.format != Format::Ascii && !rest.is_empty()) {
        let line = b.line + rest.iter().take_while(|c| c.is_ascii_whitespace()).filter(|&&c| c == b'\n').count();
        return Err(match h.format {
            Format::Ascii => Error::scene(shown, line, "ply", "more values after the last element"),
            _ => Error::Invalid(format!("{shown}: ply: at byte {}: {} bytes after the last element", b.pos, rest.len())),
        });
    }
    Ok(triangles)
}

/// The values of one element's attributes (attribute `a` at `plan.offsets[a]..`) appended
/// `times` times.
fn push_attrs(attrs: &mut [MeshAttribute], plan: &Plan, values: &[f32], times: usize) {
    for (a, attr) in attrs.iter_mut().enumerate() {
        let v = &values[plan.offsets[a]..plan.offsets[a + 1]];
        for _ in 0..times {
            attr.values.extend_from_slice(v);
        }
    }
}

/// The error of a value of element `el` (its index `i`, its property `prop`): the line in
/// an ASCII file, the byte offset in a binary one.
fn locate(b: &Body, shown: &str, el: &Element, i: u64, prop: &str, reason: String) -> Error {
    let field = if prop.is_empty() { el.name.clone() } else { format!("{}[{i}].{prop}", el.name) };
    match b.format {
        Format::Ascii => Error::scene(shown, b.line, field, reason),
        _ => Error::Invalid(format!("{shown}: {field}: at byte {}: {reason}", b.last)),
    }
}
