//! BVH benchmarks: build time and closest-hit / any-hit throughput on a deterministic
//! subdivided sphere (like the ray-throughput benchmark's `sphere-1m`, smaller) with rays of
//! random origin in its bounding box and random direction.
//!
//! `cargo bench -p mcrt --bench bvh`. For comparisons with Embree on the same triangles and
//! rays, use `mcrt raybench` (see docs/benchmarks.md).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use mcrt::accel::{Accel, Bvh};
use mcrt::geometry::{Prim, Triangle};
use mcrt::math::{Ray, Vec2, Vec3};
use mcrt::sampling::{warp, Pcg32};
use std::hint::black_box;

/// A unit sphere as `n x 2n` latitude-longitude quads split into triangles.
fn sphere(n: usize) -> Vec<Prim> {
    let p = |i: usize, j: usize| {
        let th = std::f32::consts::PI * i as f32 / n as f32;
        let ph = std::f32::consts::PI * j as f32 / n as f32;
        Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
    };
    let mut tris = Vec::new();
    for i in 0..n {
        for j in 0..2 * n {
            let (a, b, c, d) = (p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
            let k = tris.len() as u32;
            tris.push(Prim::Triangle(Triangle::new(a, b, c, 0, k)));
            tris.push(Prim::Triangle(Triangle::new(a, c, d, 0, k + 1)));
        }
    }
    tris
}

fn rays(n: usize) -> Vec<Ray> {
    let mut r = Pcg32::new(1, 2);
    (0..n)
        .map(|_| {
            let o = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 2.0 - Vec3::ONE;
            Ray::new(o, warp::square_to_uniform_sphere(Vec2::new(r.next_f32(), r.next_f32())))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let prims = sphere(256); // 262,144 triangles
    let rs = rays(100_000);
    let mut g = c.benchmark_group("bvh");
    g.sample_size(10);
    g.throughput(Throughput::Elements(prims.len() as u64));
    g.bench_function("build_262k_triangles", |b| b.iter_batched(|| prims.clone(), |p| black_box(Bvh::build(p)), BatchSize::LargeInput));
    let bvh = Bvh::build(prims);
    g.throughput(Throughput::Elements(rs.len() as u64));
    g.bench_function("closest_hit_incoherent", |b| b.iter(|| rs.iter().filter(|r| bvh.intersect(r).is_some()).count()));
    g.bench_function("any_hit_incoherent", |b| b.iter(|| rs.iter().filter(|r| bvh.occluded(r)).count()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
