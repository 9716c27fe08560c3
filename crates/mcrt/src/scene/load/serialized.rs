//! Mitsuba's `.serialized` meshes: the compact binary format of Mitsuba 0.6 and 3 (format id
//! `0x041C`, versions 3 and 4), read as its documentation describes it.
//!
//! A file is a sequence of shapes followed by a dictionary. Each shape is `u16 0x041C`,
//! `u16` version, then a zlib stream holding (all little-endian):
//!
//! ```text
//! u32 flags        0x0001 normals, 0x0002 UVs, 0x0008 vertex colours, 0x0010 face normals,
//!                  0x1000 single precision, 0x2000 double precision
//! name             version 4 only: UTF-8, terminated by a zero byte
//! u64 vertices, u64 triangles
//! positions [x y z] per vertex, then (when flagged) normals [x y z], UVs [u v],
//! colours [r g b], as f32 or f64; then the triangles, [u32; 3] each ([u64; 3] for a
//! mesh of more than 2^32 vertices)
//! ```
//!
//! The dictionary at the end of the file gives each shape's offset, `u64` (version 4) or
//! `u32` (version 3) each, then their number as `u32`; `shape_index` selects the shape (the
//! first, at offset 0, needs no dictionary). Vertex colours become the attribute
//! `vertex_color` (Mitsuba 3 skips them); the face-normals flag drops the normals as
//! `face_normals = true` does.
//!
//! The counts are held against the limits and the mesh's memory against the memory there is
//! before anything is decoded; the stream is decompressed only as far as the counts say, so
//! a stream that inflates to more than that costs nothing. Errors name the file, the shape
//! and the byte offset or array at fault.

use super::budget::{self, MeshCounts};
use super::ply::{LoadedMesh, MeshOptions};
use crate::error::Error;
use crate::geometry::{Mesh, MeshAttribute, MeshAttributes};
use crate::math::{PackedVec3, Vec2};
use crate::scene::build::MAX_TRIANGLES;
use std::io::Read;
use std::path::Path;

/// The format id of the first two bytes.
pub const SERIALIZED_MAGIC: u16 = 0x041C;
/// Largest serialized file read.
pub const MAX_SERIALIZED_BYTES: u64 = 4 << 30;
/// Most vertices of one shape: three per triangle of the largest mesh.
pub const MAX_SERIALIZED_VERTICES: u64 = 3 * MAX_TRIANGLES as u64;
/// Longest shape name read.
const MAX_NAME_BYTES: usize = 1 << 16;

const HAS_NORMALS: u32 = 0x0001;
const HAS_UVS: u32 = 0x0002;
const HAS_COLORS: u32 = 0x0008;
const FACE_NORMALS: u32 = 0x0010;
const DOUBLE: u32 = 0x2000;

/// Loads shape `shape_index` of the serialized file at `path`; `shown` names it in messages.
/// The file's size and the mesh's memory are held against `max_memory` (`None`: the memory
/// available) before the file is read and before the mesh is allocated.
pub fn load_serialized(path: &Path, shown: &str, shape_index: u32, opt: MeshOptions, max_memory: Option<u64>) -> Result<LoadedMesh, Error> {
    let io = |e: std::io::Error| Error::Io { path: shown.to_string(), reason: e.to_string() };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_SERIALIZED_BYTES {
        return Err(Error::Invalid(format!("{shown}: serialized: a file of {len} bytes; the limit is {MAX_SERIALIZED_BYTES}")));
    }
    budget::check(&MeshCounts::default(), len, max_memory, |r| Error::Invalid(format!("{shown}: serialized: {r}")))?;
    let data = std::fs::read(path).map_err(io)?;
    read(&data, shown, shape_index, opt, max_memory)
}

/// [`load_serialized`] of a file held in memory; the mesh's memory is held against the memory
/// available.
pub fn load_serialized_bytes(data: &[u8], shown: &str, shape_index: u32, opt: MeshOptions) -> Result<LoadedMesh, Error> {
    read(data, shown, shape_index, opt, None)
}

/// The number of shapes the dictionary at the end of `data` lists, if it has one that fits.
pub fn shape_count(data: &[u8]) -> Option<u32> {
    let n = u32::from_le_bytes(data.get(data.len().checked_sub(4)?..)?.try_into().ok()?);
    Some(n)
}

fn u16_at(d: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(d.get(at..at.checked_add(2)?)?.try_into().ok()?))
}

fn read(data: &[u8], shown: &str, shape_index: u32, opt: MeshOptions, max_memory: Option<u64>) -> Result<LoadedMesh, Error> {
    let fail = |reason: String| Error::Invalid(format!("{shown}: serialized: {reason}"));
    let (Some(magic), Some(version)) = (u16_at(data, 0), u16_at(data, 2)) else {
        return Err(fail(format!("a file of {} bytes is too short for the header", data.len())));
    };
    if magic != SERIALIZED_MAGIC {
        return Err(fail(format!("not a Mitsuba serialized file (format id {magic:#06x}, expected {SERIALIZED_MAGIC:#06x})")));
    }
    if version != 3 && version != 4 {
        return Err(fail(format!("format version {version}; versions 3 and 4 are read")));
    }
    let offset = if shape_index == 0 { 0 } else { dictionary(data, version, shape_index).map_err(fail)? };
    let shape = |reason: String| Error::Invalid(format!("{shown}: serialized shape {shape_index}: {reason}"));
    if (u16_at(data, offset), u16_at(data, offset + 2)) != (Some(magic), Some(version)) {
        return Err(shape(format!("no shape header (format id and version {version}) at byte {offset}")));
    }
    let mut z = Stream { dec: flate2::read::ZlibDecoder::new(&data[offset + 4..]), read: 0 };
    let flags = u32::from_le_bytes(z.bytes::<4>("the flags").map_err(shape)?);
    if flags & DOUBLE != 0 && flags & 0x1000 != 0 {
        return Err(shape(format!("flags {flags:#x} ask for single and double precision")));
    }
    if version == 4 {
        let mut name = 0;
        while z.bytes::<1>("the shape's name").map_err(shape)? != [0] {
            name += 1;
            if name > MAX_NAME_BYTES {
                return Err(shape(format!("a name longer than {MAX_NAME_BYTES} bytes")));
            }
        }
    }
    let vertices = u64::from_le_bytes(z.bytes::<8>("the vertex count").map_err(shape)?);
    let triangles = u64::from_le_bytes(z.bytes::<8>("the triangle count").map_err(shape)?);
    if vertices > MAX_SERIALIZED_VERTICES {
        return Err(shape(format!("{vertices} vertices; the limit is {MAX_SERIALIZED_VERTICES}")));
    }
    if triangles > MAX_TRIANGLES as u64 {
        return Err(shape(format!("{triangles} triangles; the limit is {MAX_TRIANGLES}")));
    }
    if vertices == 0 || triangles == 0 {
        return Err(shape(format!("a mesh of {vertices} vertices and {triangles} triangles; a mesh needs at least one triangle")));
    }
    let normals = flags & HAS_NORMALS != 0 && flags & FACE_NORMALS == 0 && !opt.face_normals;
    let counts = MeshCounts {
        vertices,
        triangles,
        normals,
        uvs: flags & HAS_UVS != 0,
        attribute_values: if flags & HAS_COLORS != 0 { 3 * vertices } else { 0 },
    };
    budget::check(&counts, data.len() as u64, max_memory, shape)?;
    let double = flags & DOUBLE != 0;
    let n = vertices as usize;
    let mut mesh = Mesh { positions: Vec::with_capacity(n), ..Mesh::default() };
    z.floats((3 * n, 3), double, "vertex positions", |v| mesh.positions.push(PackedVec3::from_slice(v))).map_err(shape)?;
    if flags & HAS_NORMALS != 0 {
        let mut ns = Vec::with_capacity(if normals { n } else { 0 });
        z.floats((3 * n, 3), double, "vertex normals", |v| {
            if normals {
                ns.push(PackedVec3::from_slice(v))
            }
        })
        .map_err(shape)?;
        mesh.normals = normals.then_some(ns);
    }
    if flags & HAS_UVS != 0 {
        let mut uvs = Vec::with_capacity(n);
        let flip = opt.flip_tex_coords;
        z.floats((2 * n, 2), double, "texture coordinates", |v| uvs.push(Vec2::new(v[0], if flip { 1.0 - v[1] } else { v[1] })))
            .map_err(shape)?;
        mesh.uvs = Some(uvs);
    }
    let mut attributes = MeshAttributes::default();
    if flags & HAS_COLORS != 0 {
        let mut values = Vec::with_capacity(3 * n);
        z.floats((3 * n, 3), double, "vertex colours", |v| values.extend_from_slice(v)).map_err(shape)?;
        attributes.list.push(MeshAttribute { name: "vertex_color".into(), dim: 3, values });
    }
    mesh.indices = Vec::with_capacity(triangles as usize);
    let wide = vertices > u32::MAX as u64;
    for t in 0..triangles {
        let mut tri = [0u32; 3];
        for k in &mut tri {
            let i = if wide {
                u64::from_le_bytes(z.bytes::<8>("the triangles").map_err(shape)?)
            } else {
                u32::from_le_bytes(z.bytes::<4>("the triangles").map_err(shape)?) as u64
            };
            if i >= vertices {
                return Err(shape(format!("triangle {t}: index {i} out of range: there are {vertices} vertices (0-based)")));
            }
            *k = i as u32;
        }
        mesh.indices.push(tri);
    }
    // the end of the stream, where its checksum is checked
    match z.dec.read(&mut [0u8; 1]) {
        Ok(0) => {}
        Ok(_) => return Err(shape(format!("the compressed data holds more than its counts say (after {} bytes)", z.read))),
        Err(e) => return Err(shape(z.ended("the end of the stream", e))),
    }
    Ok(LoadedMesh { mesh, attributes })
}

/// The offset of shape `index` (at least 1) from the dictionary at the end of the file.
fn dictionary(data: &[u8], version: u16, index: u32) -> Result<usize, String> {
    let Some(count) = shape_count(data) else { return Err("no dictionary of shapes at the end of the file".into()) };
    if index >= count {
        return Err(format!(
            "shape_index {index} out of range: the file's dictionary lists {count} shapes (0..={})",
            count.saturating_sub(1)
        ));
    }
    let entry = if version == 4 { 8 } else { 4 };
    let table = (count as u64) * entry + 4;
    if table > data.len() as u64 {
        return Err(format!("a dictionary of {count} shapes does not fit in a file of {} bytes", data.len()));
    }
    let at = data.len() - table as usize + index as usize * entry as usize;
    let raw = &data[at..at + entry as usize];
    let offset = if version == 4 {
        u64::from_le_bytes(raw.try_into().unwrap_or_default())
    } else {
        u32::from_le_bytes(raw.try_into().unwrap_or_default()) as u64
    };
    // (an offset near 2^64 must not wrap around)
    if offset.saturating_add(4) > (data.len() as u64) - table {
        return Err(format!("shape {index} at byte {offset}, past the shapes' data ({} bytes)", data.len() as u64 - table));
    }
    Ok(offset as usize)
}

/// The decompressed stream of one shape, and how much of it has been read.
struct Stream<'a> {
    dec: flate2::read::ZlibDecoder<&'a [u8]>,
    read: u64,
}

impl Stream<'_> {
    fn bytes<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut b = [0u8; N];
        self.dec.read_exact(&mut b).map_err(|e| self.ended(what, e))?;
        self.read += N as u64;
        Ok(b)
    }

    fn ended(&self, what: &str, e: std::io::Error) -> String {
        if e.kind() == std::io::ErrorKind::UnexpectedEof {
            format!("the compressed data ends in {what} (after {} bytes decompressed)", self.read)
        } else {
            format!("cannot decompress {what} (after {} bytes decompressed): {e}", self.read)
        }
    }

    /// Reads `n` values (f64 when `double`, else f32), each finite, and hands them to `f`
    /// in groups of `group` (`n` is a multiple of it).
    fn floats(&mut self, (n, group): (usize, usize), double: bool, what: &str, mut f: impl FnMut(&[f32])) -> Result<(), String> {
        let size = if double { 8 } else { 4 };
        let mut buf = vec![0u8; 4096 * size * group];
        let mut vals = Vec::with_capacity(4096 * group);
        let mut done = 0;
        while done < n {
            let take = (n - done).min(4096 * group);
            let chunk = &mut buf[..take * size];
            self.dec.read_exact(chunk).map_err(|e| self.ended(what, e))?;
            self.read += chunk.len() as u64;
            vals.clear();
            for c in chunk.chunks_exact(size) {
                let v = if double {
                    f64::from_le_bytes(c.try_into().unwrap_or_default()) as f32
                } else {
                    f32::from_le_bytes(c.try_into().unwrap_or_default())
                };
                if !v.is_finite() {
                    return Err(format!("{what}: value {} is not a finite number", done + vals.len()));
                }
                vals.push(v);
            }
            vals.chunks_exact(group).for_each(&mut f);
            done += take;
        }
        Ok(())
    }
}
