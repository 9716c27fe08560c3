//! The memory a mesh read from a binary-sized format (PLY, Mitsuba's serialized) takes, known
//! from the counts its header announces, and the check of it against the memory there is: the
//! readers call [`check`] before they allocate the mesh, so that a header announcing 10^12
//! vertices costs nothing but the header.

use crate::error::Error;

/// What a mesh will hold, counted before it is decoded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshCounts {
    pub vertices: u64,
    pub triangles: u64,
    pub normals: bool,
    pub uvs: bool,
    /// `f32` values of the named attributes (all vertex and face attributes together).
    pub attribute_values: u64,
}

/// Bytes that loading a mesh of these counts takes at its peak, with `held` bytes of file
/// data in memory while it is decoded: the data and the mesh's arrays (`geometry::Mesh`:
/// 12 bytes a position or normal, 8 a UV pair, 12 a triangle; 4 an attribute value), then
/// in the scene the mesh and [`scene_bytes_per_triangle`] for each triangle.
pub fn mesh_bytes(c: &MeshCounts, held: u64) -> u64 {
    let vertex = 12 + if c.normals { 12 } else { 0 } + if c.uvs { 8 } else { 0 };
    let mesh = (vertex as u64).saturating_mul(c.vertices).saturating_add(c.triangles.saturating_mul(12));
    let mesh = mesh.saturating_add(c.attribute_values.saturating_mul(4));
    let decode = held.saturating_add(mesh);
    let scene = mesh.saturating_add(scene_bytes_per_triangle().saturating_mul(c.triangles));
    decode.max(scene)
}

/// Bytes a triangle of a mesh takes in the scene at the peak, besides the mesh's own arrays
/// (which the BVH build reads its triangles from): on an emitting mesh, the triangle in the
/// emitter's list and its weight in the area distribution (12 bytes); then the larger of
/// the two stages of the BVH build:
///
/// - the binary tree: the triangle's reference, up to two binary nodes (a tree over `n`
///   references has fewer than `2n`), and its place in the final order (5 bytes);
/// - the packing into leaves, by then without the references and the binary nodes: the
///   finished BVH (packets and wide nodes, 55 to 64 bytes a triangle on the meshes of
///   docs/benchmarks.md), the order, and the list of leaves (25 bytes a leaf, at most one
///   leaf a triangle).
pub fn scene_bytes_per_triangle() -> u64 {
    use crate::accel::bvh::build::{BuildRef, Node};
    use crate::geometry::Triangle;
    use std::mem::size_of;
    let emitter = size_of::<Triangle>() as u64 + 12;
    let tree = size_of::<BuildRef>() as u64 + 2 * size_of::<Node>() as u64 + 5;
    let packing = 64 + 5 + 25;
    emitter + tree.max(packing)
}

/// The memory a loader may take: `max_memory` (`--max-memory`), or with `None` the memory
/// available, with the words that name it in a message; `None` where neither is known.
pub fn limit(max_memory: Option<u64>) -> Option<(u64, &'static str)> {
    match max_memory {
        Some(m) => Some((m, "allowed (--max-memory)")),
        None => crate::memory::available_memory().map(|a| (a, "available")),
    }
}

/// Refuses a mesh of counts `c` whose memory ([`mesh_bytes`] with `held` bytes of data) is
/// more than the limit; `at` makes the error (the file and where in it the counts come from).
pub fn check(c: &MeshCounts, held: u64, max_memory: Option<u64>, at: impl FnOnce(String) -> Error) -> Result<(), Error> {
    use crate::memory::human_bytes;
    let need = mesh_bytes(c, held);
    let Some((limit, what)) = limit(max_memory) else { return Ok(()) };
    if need <= limit {
        return Ok(());
    }
    Err(at(format!(
        "a mesh of {} vertices and {} triangles (counted before it is decoded) needs about {} of memory to load, more than the {} {what}",
        c.vertices,
        c.triangles,
        human_bytes(need),
        human_bytes(limit)
    )))
}

/// Whether `data` starts as a gzip stream does.
pub fn is_gzip(data: &[u8]) -> bool {
    data.starts_with(&[0x1f, 0x8b])
}

/// A gzip stream (one member or several) decompressed; `Err(reason)` when it is malformed or
/// passes `max_bytes` or the memory limit (`max_memory`, as [`limit`]), found as it grows.
pub fn gunzip(r: impl std::io::Read, max_bytes: u64, max_memory: Option<u64>) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let cap = limit(max_memory).map_or(max_bytes, |(l, _)| l.min(max_bytes));
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(r)
        .take(cap + 1)
        .read_to_end(&mut out)
        .map_err(|e| format!("cannot decompress the gzip data: {e}"))?;
    if out.len() as u64 > cap {
        return Err(format!("the gzip data decompresses to more than {cap} bytes"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_grows_with_every_count() {
        let base = MeshCounts { vertices: 1000, triangles: 2000, ..Default::default() };
        let m = mesh_bytes(&base, 0);
        assert!(m > 2000 * 100, "the scene's share per triangle is counted: {m}");
        assert!(mesh_bytes(&MeshCounts { normals: true, ..base }, 0) > m);
        assert!(mesh_bytes(&MeshCounts { uvs: true, ..base }, 0) > m);
        assert!(mesh_bytes(&MeshCounts { attribute_values: 10, ..base }, 0) > m);
        assert!(mesh_bytes(&base, 1 << 40) > 1 << 40);
        let huge = MeshCounts { vertices: u64::MAX, triangles: u64::MAX, normals: true, uvs: true, attribute_values: u64::MAX };
        assert_eq!(mesh_bytes(&huge, u64::MAX), u64::MAX, "saturates instead of overflowing");
    }

    #[test]
    fn counts_the_larger_stage_of_the_bvh_build() {
        // an emitter's triangle (44 + 12), then the reference (32), two binary nodes (64)
        // and the order (5) of the tree stage, more than the packing's 64 + 5 + 25
        assert_eq!(scene_bytes_per_triangle(), 44 + 12 + 32 + 64 + 5);
        let c = MeshCounts { vertices: 4_000_000, triangles: 8_000_000, normals: true, ..Default::default() };
        let mesh = 24 * 4_000_000 + 12 * 8_000_000;
        assert_eq!(mesh_bytes(&c, 0), mesh + 157 * 8_000_000);
    }

    #[test]
    fn refuses_above_the_limit_only() {
        let c = MeshCounts { vertices: 3, triangles: 1, ..Default::default() };
        let need = mesh_bytes(&c, 100);
        let at = |r: String| Error::Invalid(format!("m.ply: {r}"));
        assert!(check(&c, 100, Some(need), at).is_ok());
        let e = check(&c, 100, Some(need - 1), at).unwrap_err().to_string();
        assert!(e.starts_with("m.ply: a mesh of 3 vertices and 1 triangles"), "{e}");
        assert!(e.ends_with("allowed (--max-memory)"), "{e}");
    }
}
