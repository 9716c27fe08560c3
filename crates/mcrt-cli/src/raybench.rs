//! `mcrt raybench MESH RAYS`: builds the BVH over a binary triangle mesh and traces a binary
//! ray file, printing one JSON line; optionally writes the hits. The formats are those of the
//! ray-throughput benchmark (8-byte magic, then `u32` version, count, count, reserved):
//! `RBMESH1` (f32 vertices, u32 triangle indices), `RBRAYS1` (8 f32 per ray: origin,
//! direction, t_min, t_max), `RBHITS1` (closest: f32 t + u32 primitive id, miss = inf /
//! 0xFFFFFFFF; occlusion: one byte per ray).

use anyhow::Result;
use clap::Args;
use mcrt::accel::{Accel, Bvh, Part, TraversalCounts};
use mcrt::geometry::{Mesh, Prim};
use mcrt::math::{PackedVec3, Ray, Vec3};
use mcrt::Error;
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug)]
pub struct RaybenchArgs {
    /// Binary mesh file (RBMESH1).
    pub mesh: PathBuf,
    /// Binary ray file (RBRAYS1).
    pub rays: PathBuf,
    /// Worker threads for build and tracing (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Any-hit (shadow) queries instead of closest hit.
    #[arg(long)]
    pub occlusion: bool,
    /// Write the hits (RBHITS1) to this file.
    #[arg(long)]
    pub hits: Option<PathBuf>,
    /// Timed repetitions of the trace (the median is reported), after one warm-up.
    #[arg(long, default_value_t = 3)]
    pub reps: usize,
    /// Builds of the BVH timed after the first (the fastest is reported as `build_ms`, as the
    /// Embree baseline reports its fastest of `--reps` builds); 0: the first build only.
    #[arg(long, default_value_t = 0)]
    pub build_reps: usize,
}

fn bad(path: &Path, field: &str, reason: impl std::fmt::Display) -> Error {
    Error::Invalid(format!("{}: {field}: {reason}", path.display()))
}

fn read_header(path: &Path, data: &[u8], magic: &[u8; 8]) -> Result<[u32; 4], Error> {
    if data.len() < 24 {
        return Err(bad(path, "header", format!("file is {} bytes, shorter than the 24-byte header", data.len())));
    }
    if &data[..8] != magic {
        return Err(bad(path, "magic", format!("expected {:?}", String::from_utf8_lossy(&magic[..7]))));
    }
    let w = |i: usize| u32::from_le_bytes(data[8 + 4 * i..12 + 4 * i].try_into().expect("4 bytes"));
    let h = [w(0), w(1), w(2), w(3)];
    if h[0] != 1 {
        return Err(bad(path, "version", format!("expected 1, got {}", h[0])));
    }
    Ok(h)
}

fn f32s(b: &[u8]) -> impl Iterator<Item = f32> + '_ {
    b.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
}

/// The mesh (its triangle `i` is the primitive `mesh.triangle(i, 0)`).
pub fn read_mesh(path: &Path) -> Result<Mesh, Error> {
    let data = std::fs::read(path).map_err(|e| Error::Io { path: path.display().to_string(), reason: e.to_string() })?;
    let [_, nv, nt, _] = read_header(path, &data, b"RBMESH1\0")?;
    let (nv, nt) = (nv as usize, nt as usize);
    let need = 24 + 12 * nv + 12 * nt;
    if data.len() != need {
        return Err(bad(path, "size", format!("{nv} vertices and {nt} triangles need {need} bytes, the file has {}", data.len())));
    }
    let positions: Vec<PackedVec3> = data[24..24 + 12 * nv]
        .chunks_exact(12)
        .map(|c| {
            let mut f = f32s(c);
            let mut next = || f.next().expect("3 floats");
            PackedVec3::new(next(), next(), next())
        })
        .collect();
    let idx = &data[24 + 12 * nv..];
    let mut indices = Vec::with_capacity(nt);
    for (i, t) in idx.chunks_exact(12).enumerate() {
        let k = |j: usize| u32::from_le_bytes(t[4 * j..4 * j + 4].try_into().expect("4 bytes"));
        let (a, b, c) = (k(0), k(1), k(2));
        if a as usize >= nv || b as usize >= nv || c as usize >= nv {
            return Err(bad(path, &format!("triangle {i}"), format!("vertex index out of range ({a}, {b}, {c}; {nv} vertices)")));
        }
        indices.push([a, b, c]);
    }
    drop(data);
    Ok(Mesh { positions, indices, normals: None, uvs: None })
}

pub fn read_rays(path: &Path) -> Result<Vec<Ray>, Error> {
    let data = std::fs::read(path).map_err(|e| Error::Io { path: path.display().to_string(), reason: e.to_string() })?;
    let [_, n, k, _] = read_header(path, &data, b"RBRAYS1\0")?;
    if k != 8 {
        return Err(bad(path, "floats per ray", format!("expected 8, got {k}")));
    }
    let need = 24 + 32 * n as usize;
    if data.len() != need {
        return Err(bad(path, "size", format!("{n} rays need {need} bytes, the file has {}", data.len())));
    }
    let f: Vec<f32> = f32s(&data[24..]).collect();
    Ok(f.chunks_exact(8)
        .map(|r| Ray { o: Vec3::new(r[0], r[1], r[2]), d: Vec3::new(r[3], r[4], r[5]), t_min: r[6], t_max: r[7] })
        .collect())
}

enum Hits {
    Closest(Vec<(f32, u32)>),
    Occluded(Vec<u8>),
}

fn trace(bvh: &Bvh<Prim>, rays: &[Ray], out: &mut Hits) {
    const CHUNK: usize = 4096;
    // into arrays allocated once, as the Embree baseline writes its hits
    match out {
        Hits::Occluded(o) => {
            o.resize(rays.len(), 0);
            o.par_chunks_mut(CHUNK).zip(rays.par_chunks(CHUNK)).for_each(|(o, c)| {
                for (o, r) in o.iter_mut().zip(c) {
                    *o = bvh.occluded(r) as u8;
                }
            })
        }
        Hits::Closest(o) => {
            o.resize(rays.len(), (0.0, 0));
            o.par_chunks_mut(CHUNK).zip(rays.par_chunks(CHUNK)).for_each(|(o, c)| {
                for (o, r) in o.iter_mut().zip(c) {
                    *o = match bvh.intersect(r) {
                        // the triangle's index, from the packet just tested
                        Some(h) => (h.hit.t, bvh.primitive(h.prim).triangle().map_or(u32::MAX, |t| t.index)),
                        None => (f32::INFINITY, u32::MAX),
                    };
                }
            })
        }
    }
}

pub fn run(a: RaybenchArgs) -> Result<()> {
    if let Some(h) = &a.hits {
        crate::render::check_outputs_raw(h)?;
    }
    mcrt::render::check_threads(a.threads)?;
    let mesh = read_mesh(&a.mesh)?;
    if !a.rays.is_file() {
        return Err(Error::Io { path: a.rays.display().to_string(), reason: "no such file".into() }.into());
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(a.threads).build()?;
    let threads = pool.current_num_threads();
    let ntris = mesh.indices.len();
    let build = || {
        pool.install(|| {
            let t0 = Instant::now();
            // the triangles made from the mesh as the build reads them, as a scene's are
            let bvh: Bvh<Prim> = Bvh::build_parts(vec![Part::Mesh { mesh: &mesh, shape: 0 }]);
            (bvh, t0.elapsed().as_secs_f64() * 1e3)
        })
    };
    // each build is dropped before the next, so that only one is alive at a time
    let mut build_all = Vec::new();
    for _ in 0..a.build_reps {
        build_all.push(build().1);
    }
    let (bvh, last_ms) = build();
    build_all.push(last_ms);
    let build_first_ms = build_all[0];
    let build_ms = if build_all.len() > 1 { build_all[1..].iter().copied().fold(f64::INFINITY, f64::min) } else { build_first_ms };
    // the packets hold all the tracing needs
    drop(mesh);
    // read after the build, so the build's peak memory does not include the rays
    let rays = read_rays(&a.rays)?;
    let mut times = Vec::new();
    let mut hits = if a.occlusion { Hits::Occluded(Vec::new()) } else { Hits::Closest(Vec::new()) };
    for rep in 0..=a.reps.max(1) {
        let t0 = Instant::now();
        pool.install(|| trace(&bvh, &rays, &mut hits));
        if rep > 0 {
            times.push(t0.elapsed().as_secs_f64());
        }
    }
    times.sort_by(f64::total_cmp);
    // what the traversal visits, counted in a pass of its own (not timed)
    let counts = pool.install(|| {
        rays.par_iter().map(|r| bvh.trace_counted(r, a.occlusion).1).reduce(TraversalCounts::default, |mut x, y| {
            x += y;
            x
        })
    });
    let per_ray = |v: u64| v as f64 / rays.len().max(1) as f64;
    let secs = times[times.len() / 2];
    let nhit = match &hits {
        Hits::Closest(v) => v.iter().filter(|h| h.1 != u32::MAX).count(),
        Hits::Occluded(v) => v.iter().filter(|&&o| o != 0).count(),
    };
    let st = bvh.stats();
    let line = serde_json::json!({
        "mesh": a.mesh.display().to_string(),
        "rays_file": a.rays.display().to_string(),
        "query": if a.occlusion { "occluded" } else { "closest" },
        "threads": threads,
        "triangles": ntris,
        "build_ms": (build_ms * 100.0).round() / 100.0,
        "build_first_ms": (build_first_ms * 100.0).round() / 100.0,
        "build_all_ms": build_all,
        "rays": rays.len(),
        "seconds": secs,
        "mrays_per_s": rays.len() as f64 / secs / 1e6,
        "all_seconds": times,
        "hits": nhit,
        "bvh_nodes": st.nodes,
        "bvh_max_depth": st.max_depth,
        "bvh_leaves": st.leaves,
        "bvh_bytes_per_triangle": (st.node_bytes + st.prim_bytes + st.packet_bytes) as f64 / ntris.max(1) as f64,
        "bvh_packets": st.packets,
        "nodes_per_ray": per_ray(counts.nodes),
        "leaves_per_ray": per_ray(counts.leaves),
        "packets_per_ray": per_ray(counts.packets),
        "prims_per_ray": per_ray(counts.prims),
        "bvh_node_bytes_per_triangle": st.node_bytes as f64 / ntris.max(1) as f64,
    });
    println!("{line}");
    if let Some(path) = &a.hits {
        let mut out = Vec::new();
        let (kind, n) = match &hits {
            Hits::Closest(v) => (0u32, v.len()),
            Hits::Occluded(v) => (1u32, v.len()),
        };
        out.extend_from_slice(b"RBHITS1\0");
        for w in [1u32, n as u32, kind, 0] {
            out.extend_from_slice(&w.to_le_bytes());
        }
        match &hits {
            Hits::Closest(v) => {
                for (t, p) in v {
                    out.extend_from_slice(&t.to_le_bytes());
                    out.extend_from_slice(&p.to_le_bytes());
                }
            }
            Hits::Occluded(v) => out.extend_from_slice(v),
        }
        let tmp = path.with_extension("tmp-hits");
        let write = || -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(&out)?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            Error::Io { path: path.display().to_string(), reason: e.to_string() }
        })?;
    }
    Ok(())
}
