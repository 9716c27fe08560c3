//! Mesh loading: the time `load_ply` takes for a binary PLY file of a UV sphere of about a
//! million triangles (positions, normals and UVs as `float`, faces as `uchar`/`int` lists;
//! written to a temporary folder first, 30 MB), and the memory the loaded `Mesh` takes per
//! triangle (printed once).
//!
//! `cargo bench -p mcrt --bench mesh_load`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mcrt::scene::load::ply::{load_ply, MeshOptions};
use std::hint::black_box;
use std::io::Write;

/// A unit UV sphere of `n` rings and `2n` segments as a binary little-endian PLY file: a
/// vertex per (ring, segment) pair with the seam repeated, the pole rings' degenerate
/// triangles left out, so `(n + 1)(2n + 1)` vertices and `2n (2n - 2)` triangles.
fn sphere_ply(n: usize) -> (Vec<u8>, usize) {
    let (rings, segs) = (n, 2 * n);
    let mut verts = Vec::new();
    for i in 0..=rings {
        for j in 0..=segs {
            let th = std::f32::consts::PI * i as f32 / rings as f32;
            let ph = 2.0 * std::f32::consts::PI * j as f32 / segs as f32;
            let p = [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()];
            let uv = [j as f32 / segs as f32, i as f32 / rings as f32];
            verts.push([p[0], p[1], p[2], p[0], p[1], p[2], uv[0], uv[1]]);
        }
    }
    let at = |i: usize, j: usize| (i * (segs + 1) + j) as i32;
    let mut faces = Vec::new();
    for i in 0..rings {
        for j in 0..segs {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if i != 0 {
                faces.push([a, b, d]);
            }
            if i != rings - 1 {
                faces.push([b, c, d]);
            }
        }
    }
    let mut out = Vec::new();
    write!(
        out,
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        verts.len(),
        faces.len()
    )
    .unwrap();
    for v in &verts {
        v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes()));
    }
    for f in &faces {
        out.push(3);
        f.iter().for_each(|i| out.extend_from_slice(&i.to_le_bytes()));
    }
    (out, faces.len())
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let small = dir.path().join("sphere-64k.ply");
    std::fs::write(&small, sphere_ply(128).0).unwrap();
    let m = load_ply(&small, "sphere-64k.ply", MeshOptions::default(), None).unwrap().mesh;
    println!(
        "UV sphere, {} vertices, {} triangles, normals and UVs: {} bytes, {:.2} bytes per triangle",
        m.positions.len(),
        m.indices.len(),
        m.bytes(),
        m.bytes() as f64 / m.indices.len() as f64
    );
    let (bytes, triangles) = sphere_ply(512);
    let path = dir.path().join("sphere-1m.ply");
    std::fs::write(&path, &bytes).unwrap();
    let mut g = c.benchmark_group("load_ply");
    g.sample_size(10);
    g.throughput(Throughput::Elements(triangles as u64));
    g.bench_function(format!("binary LE, {triangles} triangles, {} MB", bytes.len() / 1_000_000), |b| {
        b.iter(|| black_box(load_ply(&path, "sphere-1m.ply", MeshOptions::default(), None).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
