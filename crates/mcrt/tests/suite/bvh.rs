//! The BVH against the brute-force reference, on random scenes and random rays.
//!
//! Both structures run the same primitive tests, so on every ray they must report the same
//! closest primitive at the same `t`, except where several primitives are hit at the same
//! distance (to the tolerance `T_REL`): then the BVH may report any of them, provided that
//! primitive really is hit there. `occluded` must agree with whether brute force finds a hit.
//! The one allowed difference: a hit that a primitive test reports on a ray missing the
//! primitive's own bounding box (by an ulp, at its very edge), which no BVH can see (see
//! [`compare`]). Every primitive carries a unique id in its `shape` field (and triangles also
//! in `index`), since `Bvh::build` reorders them.
//!
//! Scenes: random triangles of all sizes, long thin slivers, meshes whose triangles share
//! edges and vertices, spheres, rectangles and disks in every orientation, triangles and
//! rectangles on a coarse lattice (so that axis-aligned rays run exactly along box faces),
//! and degenerate sets whose centroids all coincide. Rays: from outside the scene towards it,
//! from inside, aimed at vertices and shared edges, with finite `t_max`, with `t_min > 0`,
//! with unnormalised directions, and along the axes (zero and negative-zero components).

use mcrt::accel::{Accel, BruteForce, Bvh, Part, PrimRef};
use mcrt::geometry::{Mesh, Planar, PlanarKind, Prim, Primitive, RayPre, Sphere, Triangle};
use mcrt::math::{Aabb, PackedVec3, Ray, Transform, Vec3};
use testkit::SplitMix64;

/// Relative tolerance on `t` within which two hits count as a tie.
const T_REL: f32 = 1e-5;

struct Gen {
    rng: SplitMix64,
    next_id: u32,
}

impl Gen {
    fn new(seed: u64) -> Self {
        Gen { rng: SplitMix64::new(seed), next_id: 0 }
    }

    fn f(&mut self, lo: f32, hi: f32) -> f32 {
        self.rng.range(lo as f64, hi as f64) as f32
    }

    fn point(&mut self, half: f32) -> Vec3 {
        Vec3::new(self.f(-half, half), self.f(-half, half), self.f(-half, half))
    }

    fn unit(&mut self) -> Vec3 {
        loop {
            let v = self.point(1.0);
            let l = v.length();
            if l > 1e-3 && l <= 1.0 {
                return v / l;
            }
        }
    }

    /// Log-uniform in `[lo, hi]`.
    fn log(&mut self, lo: f32, hi: f32) -> f32 {
        (self.f(lo.ln(), hi.ln())).exp()
    }

    fn id(&mut self) -> u32 {
        self.next_id += 1;
        self.next_id - 1
    }

    fn triangle(&mut self, p0: Vec3, p1: Vec3, p2: Vec3) -> Prim {
        let id = self.id();
        Prim::Triangle(Triangle::new(p0, p1, p2, id, id))
    }

    /// A triangle of size from 0.01 to 5 around a random point.
    fn random_triangle(&mut self, half: f32) -> Prim {
        let c = self.point(half);
        let s = self.log(0.01, 5.0);
        let (a, b, d) = (self.unit() * s, self.unit() * s, self.unit() * s);
        self.triangle(c + a, c + b, c + d)
    }

    /// A sliver: long (up to the scene's size) and 1e-3 wide.
    fn sliver(&mut self, half: f32) -> Prim {
        let c = self.point(half);
        let dir = self.unit() * self.f(1.0, 2.0 * half);
        let w = self.unit() * 1e-3;
        self.triangle(c - dir * 0.5, c + dir * 0.5, c + w)
    }

    fn sphere(&mut self, half: f32) -> Prim {
        let center = self.point(half);
        let radius = self.log(0.05, 2.0);
        Prim::Sphere(Sphere { center, radius, shape: self.id() })
    }

    fn planar(&mut self, half: f32, kind: PlanarKind) -> Prim {
        let c = self.point(half);
        self.planar_at(c, kind)
    }

    /// A rectangle or disk centred at `c`, in any orientation, with sides from 0.1 to 6.
    fn planar_at(&mut self, c: Vec3, kind: PlanarKind) -> Prim {
        let axis = self.unit();
        let angle = self.f(0.0, 360.0);
        let s = Vec3::new(self.log(0.05, 3.0), self.log(0.05, 3.0), 1.0);
        let t = Transform::translate(c).then_after(&Transform::rotate(axis, angle).unwrap()).then_after(&Transform::scale(s).unwrap());
        Prim::Planar(Box::new(Planar::new(kind, &t, self.id()).unwrap()))
    }

    /// A jittered height field of `n x n` quads, two triangles each, sharing edges and vertices.
    fn mesh_patch(&mut self, n: usize, half: f32) -> Vec<Prim> {
        let origin = self.point(half * 0.5);
        let (u, v) = (self.unit(), self.unit());
        let w = u.cross(v).normalize();
        let step = self.log(0.05, 1.0);
        let verts: Vec<Vec3> = (0..(n + 1) * (n + 1))
            .map(|k| {
                let (i, j) = ((k % (n + 1)) as f32, (k / (n + 1)) as f32);
                origin + u * (i * step) + v * (j * step) + w * self.f(-0.3, 0.3) * step
            })
            .collect();
        let mut out = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let at = |a: usize, b: usize| verts[b * (n + 1) + a];
                let (p00, p10, p01, p11) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
                out.push(self.triangle(p00, p10, p11));
                out.push(self.triangle(p00, p11, p01));
            }
        }
        out
    }

    /// A scene of about `n` primitives of every kind.
    fn mixed(&mut self, n: usize) -> Vec<Prim> {
        let half = 10.0;
        let mut prims = Vec::with_capacity(n);
        while prims.len() < n {
            let k = self.f(0.0, 1.0);
            if k < 0.4 {
                prims.push(self.random_triangle(half));
            } else if k < 0.5 {
                prims.push(self.sliver(half));
            } else if k < 0.6 && n - prims.len() >= 18 {
                prims.extend(self.mesh_patch(3, half));
            } else if k < 0.8 {
                prims.push(self.sphere(half));
            } else if k < 0.9 {
                prims.push(self.planar(half, PlanarKind::Rectangle));
            } else {
                prims.push(self.planar(half, PlanarKind::Disk));
            }
        }
        prims.truncate(n);
        prims
    }

    /// Triangles with vertices on the lattice `Z/4` in `[-2, 2]^3` and axis-aligned rectangles
    /// on lattice planes: boxes with faces, edges and corners on the lattice, and flat boxes.
    fn lattice(&mut self, n: usize) -> Vec<Prim> {
        let mut prims = Vec::with_capacity(n);
        let lattice = |g: &mut Gen| (g.f(-8.0, 8.999).floor() / 4.0).clamp(-2.0, 2.0);
        while prims.len() < n {
            if self.f(0.0, 1.0) < 0.8 {
                let mut p = [Vec3::ZERO; 3];
                for q in &mut p {
                    *q = Vec3::new(lattice(self), lattice(self), lattice(self));
                }
                if (p[1] - p[0]).cross(p[2] - p[0]).length_squared() > 0.0 {
                    prims.push(self.triangle(p[0], p[1], p[2]));
                }
            } else {
                // a rectangle in the plane of a lattice coordinate, facing along an axis
                let c = Vec3::new(lattice(self), lattice(self), lattice(self));
                let (axis, angle) = [(Vec3::X, 0.0), (Vec3::X, 90.0), (Vec3::Y, 90.0)][(self.f(0.0, 2.999)) as usize];
                let s = Vec3::new(0.25 * self.f(1.0, 4.999).floor(), 0.25 * self.f(1.0, 4.999).floor(), 1.0);
                let t =
                    Transform::translate(c).then_after(&Transform::rotate(axis, angle).unwrap()).then_after(&Transform::scale(s).unwrap());
                prims.push(Prim::Planar(Box::new(Planar::new(PlanarKind::Rectangle, &t, self.id()).unwrap())));
            }
        }
        prims
    }
}

/// A primitive of the BVH as an owned [`Prim`] (a triangle of a packet rebuilt).
fn owned(p: PrimRef<'_, Prim>) -> Prim {
    match p {
        PrimRef::Triangle(t) => Prim::Triangle(t),
        PrimRef::Other(p) => p.clone(),
    }
}

fn id(p: &Prim) -> u32 {
    if let Prim::Triangle(t) = p {
        assert_eq!(t.index, t.shape, "a triangle's two ids differ");
    }
    p.shape()
}

fn bounds(prims: &[Prim]) -> Aabb {
    prims.iter().fold(Aabb::EMPTY, |b, p| b.union(&p.bounds()))
}

/// Points on primitives worth aiming at: vertices, edge midpoints, centres.
fn targets(prims: &[Prim]) -> Vec<Vec3> {
    let mut t = Vec::new();
    for p in prims {
        match p {
            Prim::Triangle(tr) => t.extend([tr.p0(), tr.p1(), tr.p2(), (tr.p0() + tr.p1()) * 0.5, (tr.p0() + tr.p1() + tr.p2()) / 3.0]),
            Prim::Sphere(s) => t.extend([s.center, s.center + Vec3::X * s.radius]),
            Prim::Planar(q) => t.extend([q.center, q.center + q.a, q.center + q.a + q.b]),
            Prim::Cylinder(c) => t.extend([c.point(0.0, 0.0).0, c.point(2.0, c.length).0]),
        }
    }
    t
}

/// Random rays of every kind described in the module docs.
fn rays(g: &mut Gen, prims: &[Prim], n: usize) -> Vec<Ray> {
    let b = bounds(prims);
    let (c, ext) = if b.is_empty() { (Vec3::ZERO, Vec3::ONE) } else { (b.center(), b.extent().max(Vec3::splat(1e-3))) };
    let radius = 0.5 * ext.length() + 1.0;
    let aims = targets(prims);
    let inside = |g: &mut Gen| c + Vec3::new(g.f(-0.5, 0.5) * ext.x, g.f(-0.5, 0.5) * ext.y, g.f(-0.5, 0.5) * ext.z);
    let axis_dir = |g: &mut Gen| {
        let k = g.f(0.0, 2.999) as usize;
        let mut d = [0.0f32; 3];
        d[k] = if g.f(0.0, 1.0) < 0.5 { 1.0 } else { -1.0 };
        // negative zeros in the other components, sometimes
        for (i, x) in d.iter_mut().enumerate() {
            if i != k && g.f(0.0, 1.0) < 0.3 {
                *x = -0.0;
            }
        }
        Vec3::from_array(d)
    };
    (0..n)
        .map(|i| {
            let mut ray = match i % 8 {
                // from outside towards a point inside the bounds
                0 => {
                    let o = c + g.unit() * (2.0 * radius);
                    Ray::new(o, inside(g) - o)
                }
                // from inside, any direction, unnormalised
                1 => Ray::new(inside(g), g.unit() * g.log(0.1, 10.0)),
                // aimed at a vertex, an edge or a centre
                2 | 3 if !aims.is_empty() => {
                    let target = aims[(g.f(0.0, 1.0) * aims.len() as f32) as usize % aims.len()];
                    let o = if i % 8 == 2 { c + g.unit() * (2.0 * radius) } else { inside(g) };
                    Ray::new(o, target - o)
                }
                // along an axis, from inside or from a lattice point
                4 => {
                    let o = if g.f(0.0, 1.0) < 0.5 {
                        inside(g)
                    } else {
                        let q = |g: &mut Gen| (g.f(-8.0, 8.999).floor() / 4.0).clamp(-2.0, 2.0);
                        Vec3::new(q(g), q(g), q(g))
                    };
                    Ray::new(o, axis_dir(g) * g.log(0.5, 2.0))
                }
                // one zero component
                5 => {
                    let mut d = g.unit().to_array();
                    d[(g.f(0.0, 2.999)) as usize] = 0.0;
                    Ray::new(inside(g), Vec3::from_array(d))
                }
                // from a point on a primitive (a secondary ray without an offset)
                _ if !aims.is_empty() => Ray::new(aims[(g.f(0.0, 1.0) * aims.len() as f32) as usize % aims.len()], g.unit()),
                _ => Ray::new(inside(g), g.unit()),
            };
            if ray.d == Vec3::ZERO {
                ray.d = Vec3::X;
            }
            // an interval: finite t_max for a third, t_min > 0 for a quarter
            let span = 4.0 * radius / ray.d.length();
            if g.f(0.0, 1.0) < 0.33 {
                ray.t_max = g.f(0.0, span);
            }
            if g.f(0.0, 1.0) < 0.25 {
                ray.t_min = g.f(0.0, 0.5 * span).min(ray.t_max);
            }
            ray
        })
        .collect()
}

#[derive(Default, Debug)]
struct Tally {
    rays: usize,
    hits: usize,
    ties: usize,
    /// Rays on which a primitive reported a hit outside its bounding box.
    outside_box: usize,
}

/// Whether the ray's interval meets the primitive's (closed) bounding box, computed in `f64`
/// with zero direction components handled on their own: exact up to `f64` rounding, far
/// below the `f32` rounding of the primitive tests.
fn box_hit(p: &Prim, ray: &Ray) -> bool {
    let b = p.bounds();
    let (mut lo, mut hi) = (ray.t_min as f64, ray.t_max as f64);
    for k in 0..3 {
        let (o, d, min, max) = (ray.o[k] as f64, ray.d[k] as f64, b.min[k] as f64, b.max[k] as f64);
        if d == 0.0 {
            if o < min || o > max {
                return false;
            }
            continue;
        }
        let (t0, t1) = ((min - o) / d, (max - o) / d);
        lo = lo.max(t0.min(t1));
        hi = hi.min(t0.max(t1));
    }
    lo <= hi + 1e-12 * hi.abs()
}

/// Compares the BVH with brute force on every ray; panics with the first disagreement.
///
/// At the very edge of a primitive (a ray aimed exactly at a vertex, or starting on a rim),
/// the `f32` primitive tests can report a hit on a ray that misses the primitive's bounding
/// box by an ulp, which no BVH can see. So where the BVH reports nothing or a farther hit
/// than brute force, every hit it skipped must be on a primitive whose exact box the ray
/// misses; such rays are counted in `Tally::outside_box`.
fn compare(name: &str, prims: Vec<Prim>, rays: &[Ray]) -> Tally {
    let bvh = Bvh::build(prims.clone());
    let brute = BruteForce { prims: &prims };
    // the BVH holds each primitive exactly once
    let mut ids: Vec<u32> = bvh.primitives().map(|p| id(&owned(p))).collect();
    ids.sort_unstable();
    let mut want: Vec<u32> = prims.iter().map(id).collect();
    want.sort_unstable();
    assert_eq!(ids, want, "{name}: the BVH's primitives are not a permutation of the input");
    assert_eq!(bvh.stats().primitives, prims.len());
    let mut tally = Tally { rays: rays.len(), ..Default::default() };
    for (k, ray) in rays.iter().enumerate() {
        let ctx = || format!("{name}, ray #{k}: {ray:?}");
        let r = RayPre::new(ray);
        let b = brute.intersect(ray).map(|h| (id(&prims[h.prim as usize]), h.hit.t));
        let v = bvh.intersect(ray).map(|h| (id(&owned(bvh.primitive(h.prim))), h.hit.t));
        if let Some((vid, vt)) = v {
            assert!(vt >= ray.t_min && vt <= ray.t_max, "{}: BVH hit at t = {vt} outside the interval", ctx());
            // whatever the BVH reports must really be hit there
            let vp = prims.iter().find(|p| id(p) == vid).unwrap();
            let direct = vp.intersect(&r, ray.t_min, ray.t_max);
            assert!(
                direct.is_some_and(|h| (h.t - vt).abs() <= T_REL * vt.abs()),
                "{}: the BVH reports primitive {vid} at t = {vt}, which a direct test puts at {direct:?}",
                ctx()
            );
        }
        match (b, v) {
            (None, None) => {}
            (None, Some(_)) => panic!("{}: the BVH reports {v:?}, brute force no hit", ctx()),
            (Some((bid, bt)), _) => {
                let vt = v.map_or(f32::INFINITY, |h| h.1);
                assert!(vt >= bt - T_REL * bt.abs(), "{}: the BVH's hit {v:?} is closer than brute force's {b:?}", ctx());
                if vt <= bt + T_REL * bt.abs() {
                    // the same distance; the primitives differ only in a tie
                    tally.hits += 1;
                    tally.ties += (v.unwrap().0 != bid) as usize;
                } else {
                    // the BVH skipped closer hits: all of them must lie outside their boxes
                    for p in &prims {
                        if let Some(h) = p.intersect(&r, ray.t_min, ray.t_max) {
                            assert!(
                                h.t >= vt - T_REL * vt.abs() || !box_hit(p, ray),
                                "{}: the BVH's closest hit (id, t) is {v:?}, but primitive {} is hit at t = {} and its box {:?} is on the ray \
                                 (brute force: {b:?})",
                                ctx(),
                                id(p),
                                h.t,
                                p.bounds()
                            );
                        }
                    }
                    tally.outside_box += 1;
                }
            }
        }
        let occluded = bvh.occluded(ray);
        assert_eq!(brute.occluded(ray), b.is_some(), "{}: brute force's occluded and intersect disagree", ctx());
        if occluded != b.is_some() {
            assert!(!occluded, "{}: occluded, but brute force finds no hit", ctx());
            for p in &prims {
                assert!(
                    p.intersect(&r, ray.t_min, ray.t_max).is_none() || !box_hit(p, ray),
                    "{}: not occluded, but primitive {} is hit and its box is on the ray",
                    ctx(),
                    id(p)
                );
            }
        }
    }
    tally
}

/// Runs [`compare`] and checks that the rays exercised the structure (at least a tenth hit
/// something).
fn run(name: &str, prims: Vec<Prim>, n_rays: usize, seed: u64) -> Tally {
    let mut g = Gen::new(seed);
    let rs = rays(&mut g, &prims, n_rays);
    let t = compare(name, prims, &rs);
    println!("{name}: {t:?}");
    assert!(t.hits * 10 >= t.rays, "{name}: only {} of {} rays hit anything; the test would be weak", t.hits, t.rays);
    t
}

#[test]
fn empty_scene() {
    let prims: Vec<Prim> = Vec::new();
    let bvh = Bvh::build(prims.clone());
    let mut g = Gen::new(1);
    for ray in rays(&mut g, &prims, 100) {
        assert!(bvh.intersect(&ray).is_none() && !bvh.occluded(&ray));
    }
}

#[test]
fn single_primitives() {
    for (k, kind) in ["triangle", "sliver", "sphere", "rectangle", "disk"].iter().enumerate() {
        let mut g = Gen::new(10 + k as u64);
        let p = match k {
            0 => g.random_triangle(1.0),
            1 => g.sliver(1.0),
            2 => g.sphere(1.0),
            3 => g.planar(1.0, PlanarKind::Rectangle),
            _ => g.planar(1.0, PlanarKind::Disk),
        };
        run(&format!("one {kind}"), vec![p], 20_000, 20 + k as u64);
    }
}

#[test]
fn two_primitives() {
    for seed in 0..8 {
        let mut g = Gen::new(30 + seed);
        let prims = vec![g.random_triangle(1.0), if seed % 2 == 0 { g.sphere(1.0) } else { g.planar(1.0, PlanarKind::Disk) }];
        run("two primitives", prims, 5_000, 40 + seed);
    }
}

#[test]
fn hundred_primitives() {
    for seed in 0..4 {
        let mut g = Gen::new(50 + seed);
        let prims = g.mixed(100);
        run("100 primitives", prims, 20_000, 60 + seed);
    }
}

#[test]
fn ten_thousand_primitives() {
    let mut g = Gen::new(70);
    let prims = g.mixed(10_000);
    run("10000 primitives", prims, 4_000, 71);
}

/// Shared edges and vertices: rays through them hit two or more triangles at the same `t`.
#[test]
fn meshes_with_shared_edges() {
    let mut g = Gen::new(80);
    let mut prims = Vec::new();
    for _ in 0..6 {
        prims.extend(g.mesh_patch(8, 3.0));
    }
    run("meshes", prims, 30_000, 81);
}

/// Lattice scenes with axis-aligned rays from lattice points: rays running in the planes of
/// box faces, where the slab test meets `0 · ∞`.
#[test]
fn lattice_and_axis_aligned_rays() {
    for seed in 0..3 {
        let mut g = Gen::new(90 + seed);
        let prims = g.lattice(300);
        run("lattice", prims, 30_000, 95 + seed);
    }
}

/// 1000 copies of one triangle: every hit is a 1000-way tie, and no split separates the
/// centroids.
#[test]
fn identical_triangles() {
    let mut g = Gen::new(100);
    let (a, b, c) = (g.point(1.0), g.point(1.0), g.point(1.0));
    let prims: Vec<Prim> = (0..1000).map(|_| g.triangle(a, b, c)).collect();
    let t = run("1000 identical triangles", prims, 5_000, 101);
    assert!(t.ties > 0, "identical triangles must produce ties");
}

/// 1000 different triangles, spheres and disks that all have the same centroid.
#[test]
fn coincident_centroids() {
    let mut g = Gen::new(110);
    let c = Vec3::new(0.3, -0.2, 0.1);
    let prims: Vec<Prim> = (0..1000)
        .map(|k| match k % 3 {
            0 => {
                let (u, v, s) = (g.unit(), g.unit(), g.log(0.01, 2.0));
                // vertices c + s u, c + s v, c - s (u + v): centroid c
                g.triangle(c + u * s, c + v * s, c - (u + v) * s)
            }
            1 => {
                let id = g.id();
                Prim::Sphere(Sphere { center: c, radius: g.log(0.01, 2.0), shape: id })
            }
            _ => g.planar_at(c, PlanarKind::Disk),
        })
        .collect();
    run("coincident centroids", prims, 10_000, 111);
}

/// `Aabb::hit` on rays that lie in a face plane of the box: for that axis the slab distances
/// are `0 · ∞ = NaN` (or `±∞` for the other face), which must not empty the slab; the ray
/// touches the box and hits it. Rays beside the box in that plane still miss.
#[test]
fn aabb_hit_accepts_rays_in_face_planes() {
    let b = Aabb { min: Vec3::ZERO, max: Vec3::ONE };
    let cases = [
        // in the plane x = 0 (the min face), moving along z
        (Vec3::new(0.0, 0.5, -1.0), Vec3::new(0.0, 0.0, 1.0)),
        (Vec3::new(0.0, 0.5, -1.0), Vec3::new(-0.0, 0.0, 1.0)),
        // in the plane y = 1 (the max face), moving along x
        (Vec3::new(-1.0, 1.0, 0.5), Vec3::new(1.0, 0.0, 0.0)),
        // along an edge
        (Vec3::new(0.0, 0.0, -1.0), Vec3::new(0.0, 0.0, 1.0)),
    ];
    for (o, d) in cases {
        assert!(b.hit(o, d.recip(), 0.0, f32::INFINITY).is_some(), "the ray {o} + t {d} lies on the box's surface");
    }
    // and rays outside the slabs still miss
    assert!(b.hit(Vec3::new(-0.1, 0.5, -1.0), Vec3::new(0.0, 0.0, 1.0).recip(), 0.0, f32::INFINITY).is_none());
}

/// A scene's `cube` is built as six parallelograms; they must be the surface of the
/// twelve-triangle cube (`Mesh::cube`) under the same transform: on 200 000 random rays
/// (from outside and inside, aimed at points in and around the cube) both report a hit or
/// both a miss, at the same point (to rounding), with the same unit normal. The two tests differ only
/// where a ray passes within rounding of an edge of the cube: there the two may pick either
/// face (a tie: the same `t`, on the edge of the face; allowed in fewer than 0.1% of hits).
#[test]
fn cube_faces_match_the_triangle_cube() {
    use mcrt::geometry::Mesh;
    let t = Transform::translate(Vec3::new(0.4, -0.3, 1.1))
        .then_after(&Transform::rotate(Vec3::new(0.3, 1.0, -0.6), 23.0).unwrap())
        .then_after(&Transform::scale(Vec3::new(0.3, 1.2, 0.7)).unwrap());
    let faces: Vec<Prim> = Mesh::cube_faces()
        .iter()
        .map(|&(n, u, v)| {
            Prim::Planar(Box::new(Planar::from_axes(PlanarKind::Rectangle, t.point(n), t.vector(u), t.vector(v), 0).unwrap()))
        })
        .collect();
    let mesh = Mesh::cube().transformed(&t);
    let tris: Vec<Prim> = (0..mesh.indices.len()).map(|i| Prim::Triangle(mesh.triangle(i, 0))).collect();
    let normal = |p: &Prim| match p {
        Prim::Planar(q) => q.n,
        Prim::Triangle(tr) => tr.normal_unnormalized().normalize(),
        _ => unreachable!(),
    };
    let (a, b) = (BruteForce { prims: &faces }, BruteForce { prims: &tris });
    let mut g = Gen::new(0xc0be);
    let (mut hits, mut ties, n) = (0, 0, 200_000);
    for i in 0..n {
        let o = if i % 4 == 0 { t.point(g.point(0.9)) } else { t.point(g.point(4.0)) };
        let ray = Ray::new(o, t.point(g.point(1.3)) - o);
        match (a.intersect(&ray), b.intersect(&ray)) {
            (None, None) => {}
            (Some(x), Some(y)) => {
                hits += 1;
                let (nx, ny) = (normal(&faces[x.prim as usize]), normal(&tris[y.prim as usize]));
                if (nx - ny).length() >= 1e-5 {
                    // a ray through an edge: a tie, provided the two hits are one point
                    // on the edge of the face found
                    let on_edge = x.hit.u.abs().max(x.hit.v.abs()) > 1.0 - 1e-5;
                    let same_t = (x.hit.t - y.hit.t).abs() <= T_REL * y.hit.t;
                    assert!(on_edge && same_t, "ray {i}: normal {nx} vs {ny} off an edge: {x:?} {y:?}");
                    ties += 1;
                    continue;
                }
                // the two points agree across the face to rounding of the scene's size (2.5);
                // along a grazing ray that is a distance longer by 1 / |cos|
                let across = (x.hit.t - y.hit.t).abs() * ray.d.dot(ny).abs();
                assert!(across <= 1e-5 * 2.5, "ray {i}: t {} vs {}, {across} across the face", x.hit.t, y.hit.t);
            }
            (x, y) => panic!("ray {i} from {o}: faces {x:?}, triangles {y:?}"),
        }
        assert_eq!(a.occluded(&ray), b.occluded(&ray), "ray {i}");
    }
    assert!(hits > n / 2, "only {hits} of {n} rays hit the cube");
    assert!(ties * 1000 < hits, "{ties} of {hits} hits on an edge");
}

/// A jittered grid of `n x n` quads as an indexed mesh, two triangles a quad.
fn grid_mesh(g: &mut Gen, n: usize, half: f32) -> Mesh {
    let origin = g.point(half * 0.5);
    let (u, v) = (g.unit(), g.unit());
    let step = 2.0 * half / n as f32;
    let positions = (0..(n + 1) * (n + 1))
        .map(|k| {
            let (i, j) = ((k % (n + 1)) as f32, (k / (n + 1)) as f32);
            PackedVec3::from(origin + u * (i * step) + v * (j * step) + g.unit() * (0.3 * step))
        })
        .collect();
    let mut indices = Vec::new();
    for j in 0..n as u32 {
        for i in 0..n as u32 {
            let at = |a: u32, b: u32| b * (n as u32 + 1) + a;
            indices.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            indices.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    Mesh { positions, indices, normals: None, uvs: None }
}

/// A BVH built from parts, whole primitives and indexed meshes in any order (empty ones
/// too), is that of the same primitives made into one array: the same tree, the same
/// primitives under the same names (mesh triangles kept whole in leaves shared with other
/// primitives included), and the same hits, bit for bit.
#[test]
fn parts_build_the_tree_of_the_whole_array() {
    let mut g = Gen::new(90);
    // a mesh large enough for the parallel build, one among the other primitives, one empty
    let big = grid_mesh(&mut g, 150, 10.0);
    let small = grid_mesh(&mut g, 6, 10.0);
    let empty = Mesh::default();
    let (a, b) = (g.mixed(3000), g.mixed(200));
    let whole: Vec<Prim> = a
        .iter()
        .cloned()
        .chain((0..big.indices.len()).map(|i| Prim::Triangle(big.triangle(i, 7))))
        .chain(b.iter().cloned())
        .chain((0..small.indices.len()).map(|i| Prim::Triangle(small.triangle(i, 8))))
        .collect();
    let parts = vec![
        Part::Prims(a),
        Part::Mesh { mesh: &big, shape: 7 },
        Part::Prims(Vec::new()),
        Part::Mesh { mesh: &empty, shape: 9 },
        Part::Prims(b),
        Part::Mesh { mesh: &small, shape: 8 },
    ];
    let rs = rays(&mut g, &whole, 20_000);
    let from_parts = Bvh::build_parts(parts);
    let from_array = Bvh::build(whole);
    assert_eq!(from_parts.stats(), from_array.stats());
    let shown = |bvh: &Bvh<Prim>| bvh.primitives().map(|p| format!("{:?}", owned(p))).collect::<Vec<_>>();
    let (p, q) = (shown(&from_parts), shown(&from_array));
    assert_eq!(p, q, "the same primitives in the same order");
    let kept = from_parts.primitives().filter(|p| matches!(p, PrimRef::Other(Prim::Triangle(_)))).count();
    assert!(kept > 0, "some triangles share leaves with other primitives: the test would be weak");
    let mut hits = 0;
    for r in &rs {
        let (h, k) = (from_parts.intersect(r), from_array.intersect(r));
        assert_eq!(h, k);
        if let Some(h) = h {
            hits += 1;
            assert_eq!(format!("{:?}", owned(from_parts.primitive(h.prim))), format!("{:?}", owned(from_array.primitive(h.prim))));
        }
        assert_eq!(from_parts.occluded(r), from_array.occluded(r));
    }
    assert!(hits * 4 >= rs.len(), "only {hits} of {} rays hit", rs.len());
}
