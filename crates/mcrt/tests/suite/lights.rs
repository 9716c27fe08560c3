//! Area-light sampling (`mcrt::light::AreaLight`) on rectangles, disks, spheres and meshes.
//!
//! - Points are uniform in area: chi-square of `sample_area`'s points in the shape's own
//!   parameterisation (local `(u, v)` of a planar shape, `(cos θ, φ)` about a sphere's centre,
//!   barycentrics of each triangle of a mesh laid side by side), on odd grids a little larger
//!   than the shape, so that a point off the shape lands in a cell of zero expected count.
//! - Directions from a reference point have the density `pdf_li`: chi-square of `sample_li`'s
//!   directions against `pdf_li` at the point each direction hits on the light, for planar
//!   lights. (For a sphere the density of directions diverges like `1 / cos θ_y` at the
//!   silhouette, which no quadrature of `f32` values integrates reliably; its points are tested
//!   on the sphere instead, and `wi` against the point in `pdf_li_agrees_with_sample_li`.)
//!   Spheres sampled by solid angle have a bounded density, uniform in the subtended cone,
//!   and are tested like the planar lights.
//! - The estimators built on the pdf converge to closed forms (z-tests): the solid angle
//!   `E[1/p]` of a sphere's visible cap, of a disk and of a rectangle, and the cosine-weighted
//!   solid angle (irradiance of unit radiance) `E[cos θ / p]` of a disk and a rectangle, the
//!   latter also for a mesh that tiles the rectangle with triangles of unequal area, and
//!   `E[cos θ / p] = π (r/d)²` for a sphere sampled by area and by solid angle.
//! - `pdf_li` agrees with the pdf `sample_li` returns, and the rest of the sample is consistent.
//!
//! Chi-square tests use `10^6` samples and are held to the Šidák level of `ALPHA` over the
//! file's [`N_CHI2`] tests. z-tests fail at `|z| >= 5` (probability 5.7e-7 each for a correct
//! sampler, with the variance estimated from the same 2·10^5 samples). Seeds are fixed.

use mcrt::geometry::{Cylinder, Planar, PlanarKind, RayPre, Sphere, Triangle};
use mcrt::light::{AreaLight, AreaShape, EmitterSampling, Light};
use mcrt::math::{Frame, Ray, Rgb, Transform, Vec2, Vec3};
use mcrt::sampling::{Distribution1D, Pcg32};
use std::f64::consts::PI;
use testkit::{MeanVar, PlaneGrid, SphereGrid};

const ALPHA: f64 = 0.01;
/// Rectangle, disk, sphere, planar mesh, non-planar mesh, cube faces (points); rectangle, disk,
/// sphere by solid angle (directions); cylinder (points).
const N_CHI2: usize = 10;
const Z_MAX: f64 = 5.0;
const CHI2_SAMPLES: u64 = 1_000_000;
const Z_SAMPLES: usize = 200_000;

/// Half sides of the rectangle, and its placement: rotated off every axis, moved off the origin.
const HALF_A: f32 = 0.7;
const HALF_B: f32 = 0.4;

fn placement() -> Transform {
    Transform::translate(Vec3::new(0.3, -0.2, 1.5)).then_after(&Transform::rotate(Vec3::new(1.0, 2.0, -0.5), 37.0).unwrap())
}

fn rectangle() -> Planar {
    let t = placement().then_after(&Transform::scale(Vec3::new(HALF_A, HALF_B, 1.0)).unwrap());
    Planar::new(PlanarKind::Rectangle, &t, 0).unwrap()
}

/// A sheared parallelogram, for the uniformity test (its local coordinates are still uniform).
fn parallelogram() -> Planar {
    let shear = Transform::from_rows([[0.9, 0.5, 0.0, 0.0], [0.0, 0.3, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]).unwrap();
    Planar::new(PlanarKind::Rectangle, &placement().then_after(&shear), 0).unwrap()
}

fn disk(radius: f32) -> Planar {
    Planar::new(PlanarKind::Disk, &placement().then_after(&Transform::scale(Vec3::splat(radius)).unwrap()), 0).unwrap()
}

/// An elliptic disk, for the uniformity test.
fn ellipse() -> Planar {
    Planar::new(PlanarKind::Disk, &placement().then_after(&Transform::scale(Vec3::new(1.2, 0.5, 1.0)).unwrap()), 0).unwrap()
}

fn sphere() -> Sphere {
    Sphere { center: Vec3::new(-0.4, 0.8, 2.0), radius: 0.6, shape: 0 }
}

fn mesh_shape(triangles: Vec<Triangle>) -> AreaShape {
    let areas: Vec<f32> = triangles.iter().map(|t| t.area()).collect();
    AreaShape::Mesh { by_area: Distribution1D::new(&areas), triangles }
}

/// The rectangle as three triangles of areas `2ab`, `(a - e) b` and `(a + e) b`, counter-
/// clockwise seen from the front, so their normals are the rectangle's.
fn rectangle_mesh() -> AreaShape {
    let (a, b, e) = (HALF_A, HALF_B, 0.35);
    let t = placement();
    let p = |x: f32, y: f32| t.point(Vec3::new(x, y, 0.0));
    let (pa, pb, pc, pd, pe) = (p(-a, -b), p(a, -b), p(a, b), p(-a, b), p(e, b));
    let tri = |p0, p1, p2, index| Triangle::new(p0, p1, p2, 0, index);
    mesh_shape(vec![tri(pa, pb, pc, 0), tri(pa, pc, pe, 1), tri(pa, pe, pd, 2)])
}

/// Three disjoint triangles in different planes, of areas 0.5, 2.5 and about 0.95.
fn scattered_mesh() -> Vec<Triangle> {
    let v = Vec3::new;
    vec![
        Triangle::new(v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), 0, 0),
        Triangle::new(v(3.0, 0.0, 0.0), v(3.0, 2.0, 0.0), v(3.0, 0.0, 2.5), 0, 1),
        Triangle::new(v(0.0, 0.0, 5.0), v(1.5, 0.0, 5.5), v(0.0, 1.2, 6.0), 0, 2),
    ]
}

fn light(shape: AreaShape) -> AreaLight {
    AreaLight::new(shape, Rgb::new(2.0, 1.0, 0.5), 3)
}

fn dvec(v: Vec3) -> [f64; 3] {
    [v.x as f64, v.y as f64, v.z as f64]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Coordinates `(s, t)` of `q` in the basis `(a, b)` (least squares, in `f64`).
fn coords(q: [f64; 3], a: [f64; 3], b: [f64; 3]) -> [f64; 2] {
    let (aa, ab, bb) = (dot(a, a), dot(a, b), dot(b, b));
    let (qa, qb) = (dot(q, a), dot(q, b));
    let det = aa * bb - ab * ab;
    [(qa * bb - qb * ab) / det, (qb * aa - qa * ab) / det]
}

fn next_u(rng: &mut Pcg32) -> Vec2 {
    Vec2::new(rng.next_f32(), rng.next_f32())
}

/// Points of a planar light in its local coordinates, checked to lie in its plane with its
/// normal.
fn planar_points(name: &str, seed: u64, p: Planar, pdf: impl Fn([f64; 2]) -> f64) {
    let l = light(AreaShape::Planar(p));
    let mut rng = Pcg32::new(seed, 3);
    let (c, a, b) = (dvec(p.center), dvec(p.a), dvec(p.b));
    let scale = p.a.length().max(p.b.length()) as f64;
    let res = PlaneGrid::new(-1.05, 1.05, -1.05, 1.05).chi2(
        name,
        CHI2_SAMPLES,
        || {
            let (y, n) = l.shape.sample_area(next_u(&mut rng));
            assert_eq!(n, p.n, "{name}: the normal of a sample is not the shape's");
            let q = sub(dvec(y), c);
            assert!(dot(q, dvec(p.n)).abs() < 1e-5 * (1.0 + scale), "{name}: {y} is off the plane");
            Some(coords(q, a, b))
        },
        pdf,
    );
    res.assert_passes(ALPHA, N_CHI2);
}

#[test]
fn rectangle_points_are_uniform() {
    planar_points("parallelogram", 1, parallelogram(), |p| if p[0].abs() <= 1.0 && p[1].abs() <= 1.0 { 0.25 } else { 0.0 });
}

#[test]
fn disk_points_are_uniform() {
    planar_points("elliptic disk", 2, ellipse(), |p| if p[0] * p[0] + p[1] * p[1] <= 1.0 { 1.0 / PI } else { 0.0 });
}

/// The planar mesh tiles the rectangle, so its points are uniform on the rectangle exactly when
/// triangles are chosen by area and sampled uniformly.
#[test]
fn planar_mesh_points_are_uniform() {
    let shape = rectangle_mesh();
    let (t, n) = (placement(), rectangle().n);
    let (c, a, b) = (dvec(t.point(Vec3::ZERO)), dvec(t.vector(Vec3::X * HALF_A)), dvec(t.vector(Vec3::Y * HALF_B)));
    let mut rng = Pcg32::new(3, 3);
    let res = PlaneGrid::new(-1.05, 1.05, -1.05, 1.05).chi2(
        "rectangle mesh",
        CHI2_SAMPLES,
        || {
            let (y, ny) = shape.sample_area(next_u(&mut rng));
            assert!((ny - n).length() < 1e-5, "mesh normal {ny} differs from the rectangle's {n}");
            Some(coords(sub(dvec(y), c), a, b))
        },
        |p| if p[0].abs() <= 1.0 && p[1].abs() <= 1.0 { 0.25 } else { 0.0 },
    );
    res.assert_passes(ALPHA, N_CHI2);
    assert!((shape.area() - 4.0 * HALF_A * HALF_B).abs() < 1e-5);
}

/// Triangles in different planes: each point is assigned to the triangle whose plane it lies
/// in and mapped to `(1.2 k + b1, b2)` by its barycentrics on triangle `k`; uniform points over
/// the mesh have density `2 A_k / A` on the half square `b1 + b2 <= 1` of triangle `k`.
#[test]
fn scattered_mesh_points_are_uniform() {
    let tris = scattered_mesh();
    let total: f64 = tris.iter().map(|t| t.area() as f64).sum();
    let shape = mesh_shape(tris.clone());
    assert!((shape.area() as f64 - total).abs() < 1e-5 * total);
    let mut rng = Pcg32::new(4, 3);
    let res = PlaneGrid::new(-0.1, 3.5, -0.1, 1.1).with_resolution(27, 9).chi2(
        "scattered mesh",
        CHI2_SAMPLES,
        || {
            let (y, n) = shape.sample_area(next_u(&mut rng));
            let dist = |t: &Triangle| dot(sub(dvec(y), dvec(t.p0())), dvec(t.normal_unnormalized().normalize())).abs();
            let k = (0..tris.len()).min_by(|&i, &j| dist(&tris[i]).total_cmp(&dist(&tris[j]))).unwrap();
            let t = &tris[k];
            assert!(dist(t) < 1e-5, "{y} lies on no triangle");
            assert!((n - t.normal_unnormalized().normalize()).length() < 1e-6, "normal {n} is not triangle {k}'s");
            let b = coords(sub(dvec(y), dvec(t.p0())), dvec(t.p1() - t.p0()), dvec(t.p2() - t.p0()));
            Some([1.2 * k as f64 + b[0], b[1]])
        },
        |p| {
            let k = ((p[0] + 0.1) / 1.2).floor();
            let (b1, b2) = (p[0] - 1.2 * k, p[1]);
            if (0.0..3.0).contains(&k) && b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 {
                2.0 * tris[k as usize].area() as f64 / total
            } else {
                0.0
            }
        },
    );
    res.assert_passes(ALPHA, N_CHI2);
}

/// The six faces of a cube scaled by (0.5, 1, 2) and placed off every axis (faces of three
/// different areas): points land on face `k` with probability `A_k / A` and uniformly in its
/// `(s, t)` square. Faces are laid side by side, `8/3` apart, on a grid whose cells of side
/// `2/3` have the faces' edges on cell boundaries.
#[test]
fn cube_face_points_are_uniform() {
    let to_world = placement().then_after(&Transform::scale(Vec3::new(0.5, 1.0, 2.0)).unwrap());
    let faces: Vec<Planar> = mcrt::geometry::Mesh::cube_faces()
        .iter()
        .map(|&(n, u, v)| Planar::from_axes(PlanarKind::Rectangle, to_world.point(n), to_world.vector(u), to_world.vector(v), 0).unwrap())
        .collect();
    let areas: Vec<f32> = faces.iter().map(|f| f.area()).collect();
    let total: f64 = areas.iter().map(|&a| a as f64).sum();
    assert!((total - 4.0 * (0.5 + 1.0 + 2.0) * 2.0).abs() < 1e-4, "surface area {total}");
    let shape = AreaShape::Faces { by_area: Distribution1D::new(&areas).unwrap(), faces: faces.clone() };
    assert!((shape.area() as f64 - total).abs() < 1e-5 * total);
    let mut rng = Pcg32::new(6, 5);
    let gap = 8.0 / 3.0;
    let res = PlaneGrid::new(-5.0 / 3.0, 15.0, -5.0 / 3.0, 5.0 / 3.0).with_resolution(25, 5).chi2(
        "cube faces",
        CHI2_SAMPLES,
        || {
            let (y, n) = shape.sample_area(next_u(&mut rng));
            let dist = |f: &Planar| dot(sub(dvec(y), dvec(f.center)), dvec(f.n)).abs();
            let k = (0..faces.len()).min_by(|&i, &j| dist(&faces[i]).total_cmp(&dist(&faces[j]))).unwrap();
            let f = &faces[k];
            assert!(dist(f) < 1e-5, "{y} lies on no face");
            assert!((n - f.n).length() < 1e-6, "normal {n} is not face {k}'s");
            assert!(f.n.dot(f.center - to_world.point(Vec3::ZERO)) > 0.0, "face {k}'s normal points inwards");
            let st = coords(sub(dvec(y), dvec(f.center)), dvec(f.a), dvec(f.b));
            Some([gap * k as f64 + st[0], st[1]])
        },
        |p| {
            let k = ((p[0] + 4.0 / 3.0) / gap).floor();
            let s = p[0] - gap * k;
            if (0.0..6.0).contains(&k) && s.abs() <= 1.0 && p[1].abs() <= 1.0 {
                areas[k as usize] as f64 / total / 4.0
            } else {
                0.0
            }
        },
    );
    res.assert_passes(ALPHA, N_CHI2);
}

#[test]
fn sphere_points_are_uniform() {
    let s = sphere();
    let l = light(AreaShape::Sphere(s));
    let mut rng = Pcg32::new(5, 3);
    let res = SphereGrid::sphere().chi2(
        "sphere",
        CHI2_SAMPLES,
        || {
            let (y, n) = l.shape.sample_area(next_u(&mut rng));
            let d = y - s.center;
            assert!((d.length() - s.radius).abs() < 1e-5, "{y} is off the sphere");
            assert!((n - d / s.radius).length() < 1e-5, "normal {n} at {y} does not point outwards");
            Some(dvec(d))
        },
        |_| 0.25 / PI,
    );
    res.assert_passes(ALPHA, N_CHI2);
    assert!((l.area() - 4.0 * std::f32::consts::PI * 0.36).abs() < 1e-5);
}

/// The density of `sample_li(x, ·)` in direction `w`: `pdf_li` at the front point of the light
/// that `w` hits, 0 where it hits nothing or a back side.
fn pdf_towards(l: &AreaLight, x: Vec3, w: Vec3) -> f32 {
    let ray = Ray::new(x, w);
    let r = RayPre::new(&ray);
    let (y, n) = match &l.shape {
        AreaShape::Planar(p) => match p.intersect(&r, 0.0, f32::INFINITY) {
            Some(h) => (ray.at(h.t), p.n),
            None => return 0.0,
        },
        AreaShape::Sphere(s) => match s.intersect(&r, 0.0, f32::INFINITY) {
            Some(h) => {
                let y = ray.at(h.t);
                (y, (y - s.center).normalize())
            }
            None => return 0.0,
        },
        AreaShape::Cylinder(c) => match c.intersect(&r, 0.0, f32::INFINITY) {
            Some(h) => {
                let y = ray.at(h.t);
                (y, c.normal(y))
            }
            None => return 0.0,
        },
        AreaShape::Mesh { .. } | AreaShape::Faces { .. } => unreachable!("directions are tested on single shapes"),
    };
    if n.dot(w) >= 0.0 {
        return 0.0;
    }
    l.pdf_li(x, y, n)
}

/// Chi-square of the directions of `sample_li` from `x`, in a frame about the direction to
/// `aim`, on a cap that holds every direction to the points `rim` (and a margin).
fn directions(name: &str, seed: u64, l: &AreaLight, x: Vec3, aim: Vec3, rim: &[Vec3]) {
    let frame = Frame::from_normal((aim - x).normalize());
    let cos_min = rim.iter().map(|p| frame.to_local((*p - x).normalize()).z as f64).fold(1.0, f64::min);
    let grid = SphereGrid::cap((cos_min - 0.05 * (1.0 - cos_min)).max(-1.0));
    let mut rng = Pcg32::new(seed, 4);
    let res = grid.chi2(
        name,
        CHI2_SAMPLES,
        || l.sample_li(x, next_u(&mut rng)).map(|s| dvec(frame.to_local(s.wi))),
        |d| pdf_towards(l, x, frame.to_world(Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32))) as f64,
    );
    res.assert_passes(ALPHA, N_CHI2);
}

/// Points on the boundary of a planar shape, as seen by the direction test's cap.
fn planar_rim(p: &Planar) -> Vec<Vec3> {
    (0..4096)
        .map(|i| {
            let t = i as f32 / 4096.0 * 2.0 * std::f32::consts::PI;
            let uv = match p.kind {
                PlanarKind::Disk => Vec2::new(t.cos(), t.sin()),
                // the square's boundary by the ray from the centre: max-norm normalisation
                PlanarKind::Rectangle => {
                    let v = Vec2::new(t.cos(), t.sin());
                    v / v.abs().max_element()
                }
            };
            p.point(uv)
        })
        .collect()
}

fn solid_angle_light() -> AreaLight {
    light(AreaShape::Sphere(sphere())).with_solid_angle_sampling().expect("spheres can be sampled by solid angle")
}

/// Directions uniform in the cone a sphere subtends: the grid's cap is the cone (with a
/// margin), and the density is `pdf_li` wherever the direction hits the sphere.
#[test]
fn sphere_solid_angle_directions_follow_pdf_li() {
    let s = sphere();
    let x = s.center + Vec3::new(0.9, -1.1, 0.5);
    let d = x - s.center;
    let frame = Frame::from_normal(-d.normalize());
    let cos_max = (1.0 - (s.radius / d.length()).powi(2)).sqrt();
    let sin_max = s.radius / d.length();
    // points on the tangent circle, seen from x at the cone's half-angle
    let rim: Vec<Vec3> = (0..64)
        .map(|i| {
            let phi = i as f32 / 64.0 * 2.0 * std::f32::consts::PI;
            x + frame.to_world(Vec3::new(sin_max * phi.cos(), sin_max * phi.sin(), cos_max))
        })
        .collect();
    directions("sphere light directions by solid angle", 9, &solid_angle_light(), x, s.center, &rim);
}

/// A sphere of radius `r` at distance `d` straight above a surface point: `∫ cos θ dω = π (r/d)²`,
/// by solid-angle and by area sampling.
#[test]
fn sphere_irradiance() {
    let s = sphere();
    for (name, l) in [("solid angle", solid_angle_light()), ("area", light(AreaShape::Sphere(s)))] {
        for (k, ratio) in [1.5f32, 6.0].into_iter().enumerate() {
            let n = Vec3::new(0.2, -0.5, 0.9).normalize();
            let x = s.center - n * (ratio * s.radius);
            let m = estimate(&l, x, 80 + k as u64, |ls| ls.wi.dot(n).max(0.0) as f64 / ls.pdf as f64);
            let t = m.z_test(PI / (ratio as f64).powi(2));
            assert!(t.z().abs() < Z_MAX, "sphere sampled by {name}, d = {ratio} r: {t}");
        }
    }
}

#[test]
fn rectangle_directions_follow_pdf_li() {
    let p = rectangle();
    let x = p.center + p.n * 0.8 + p.a * 1.3 - p.b * 0.4;
    directions("rectangle light directions", 7, &light(AreaShape::Planar(p)), x, p.center, &planar_rim(&p));
}

#[test]
fn disk_directions_follow_pdf_li() {
    let p = disk(0.9);
    let x = p.center + p.n * 0.5 + p.a * 0.3 + p.b * 0.6;
    directions("disk light directions", 8, &light(AreaShape::Planar(p)), x, p.center, &planar_rim(&p));
}

fn cylinder() -> Cylinder {
    let axis = Vec3::new(0.3, 1.0, -0.4).normalize();
    let f = Frame::from_normal(axis);
    Cylinder { base: Vec3::new(0.2, -0.3, 1.0), axis, x: f.s, y: f.t, length: 1.2, radius: 0.3, shape: 3 }
}

/// Points uniform on a tube: in its coordinates `(angle / 2π, height / length)` the density
/// is 1 on the unit square; each point lies on the tube with its outward normal.
#[test]
fn cylinder_points_are_uniform() {
    let c = cylinder();
    let l = light(AreaShape::Cylinder(c));
    let mut rng = Pcg32::new(10, 3);
    let res = PlaneGrid::new(-0.05, 1.05, -0.05, 1.05).chi2(
        "cylinder",
        CHI2_SAMPLES,
        || {
            let (y, n) = l.shape.sample_area(next_u(&mut rng));
            let q = y - c.base;
            let radial = q - c.axis * q.dot(c.axis);
            assert!((radial.length() - c.radius).abs() < 1e-5, "{y} is off the tube");
            assert!((n - radial / c.radius).length() < 1e-4, "normal {n} at {y} does not point outwards");
            let uv = c.uv(y);
            Some([uv.x as f64, uv.y as f64])
        },
        |p| if (0.0..=1.0).contains(&p[0]) && (0.0..=1.0).contains(&p[1]) { 1.0 } else { 0.0 },
    );
    res.assert_passes(ALPHA, N_CHI2);
    assert!((l.area() - 2.0 * std::f32::consts::PI * 0.3 * 1.2).abs() < 1e-5);
}

/// Means of `g(sample)` over `Z_SAMPLES` calls of `sample_li(x, ·)`, counting failed samples
/// as 0.
fn estimate(l: &AreaLight, x: Vec3, seed: u64, g: impl Fn(&mcrt::light::LightSample) -> f64) -> MeanVar {
    let mut rng = Pcg32::new(seed, 5);
    (0..Z_SAMPLES).map(|_| l.sample_li(x, next_u(&mut rng)).map_or(0.0, |s| g(&s))).collect()
}

/// `E[1/p]` over the visible cap of a sphere at distance `d` from its centre:
/// `2π (1 - sqrt(1 - (r/d)²))`. Samples on the far side of the sphere return `None`.
#[test]
fn sphere_solid_angle() {
    let s = sphere();
    let l = light(AreaShape::Sphere(s));
    for (k, (ratio, dir)) in
        [(1.2f32, Vec3::new(1.0, 0.2, -0.3)), (3.0, Vec3::new(-0.2, -1.0, 0.4)), (20.0, Vec3::new(0.3, 0.3, 1.0))].into_iter().enumerate()
    {
        let x = s.center + dir.normalize() * (ratio * s.radius);
        let m = estimate(&l, x, 10 + k as u64, |ls| 1.0 / ls.pdf as f64);
        let want = 2.0 * PI * (1.0 - (1.0 - 1.0 / (ratio as f64 * ratio as f64)).sqrt());
        let t = m.z_test(want);
        assert!(t.z().abs() < Z_MAX, "sphere at d = {ratio} r: {t}");
    }
}

/// On the axis of a disk of radius `r` at height `h`: solid angle `2π (1 - h / sqrt(h² + r²))`,
/// and `∫ cos θ dω = π r² / (h² + r²)`.
#[test]
fn disk_solid_angle_and_irradiance() {
    let r = 0.9f32;
    let p = disk(r);
    let l = light(AreaShape::Planar(p));
    for (k, h) in [0.5f32, 2.0].into_iter().enumerate() {
        let x = p.center + p.n * h;
        let (h, r) = (h as f64, r as f64);
        let omega = estimate(&l, x, 20 + k as u64, |ls| 1.0 / ls.pdf as f64).z_test(2.0 * PI * (1.0 - h / (h * h + r * r).sqrt()));
        assert!(omega.z().abs() < Z_MAX, "disk solid angle at h = {h}: {omega}");
        let irr = estimate(&l, x, 30 + k as u64, |ls| ls.wi.dot(-p.n) as f64 / ls.pdf as f64).z_test(PI * r * r / (h * h + r * r));
        assert!(irr.z().abs() < Z_MAX, "disk irradiance at h = {h}: {irr}");
    }
}

/// On the axis of a `2a x 2b` rectangle at height `h`: solid angle
/// `4 asin(ab / sqrt((a² + h²)(b² + h²)))`, and `∫ cos θ dω = 4π F` with the corner form
/// factor `F = 1/(2π) (X/sqrt(1+X²) atan(Y/sqrt(1+X²)) + Y/sqrt(1+Y²) atan(X/sqrt(1+Y²)))`,
/// `X = a/h`, `Y = b/h`.
fn rectangle_closed_forms(h: f64) -> (f64, f64) {
    let (a, b) = (HALF_A as f64, HALF_B as f64);
    let omega = 4.0 * (a * b / ((a * a + h * h) * (b * b + h * h)).sqrt()).asin();
    let (x, y) = (a / h, b / h);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    let f = (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI);
    (omega, 4.0 * PI * f)
}

fn rectangle_estimates(name: &str, shape: AreaShape, seed: u64) {
    let n = rectangle().n;
    let l = light(shape);
    for (k, h) in [0.5f32, 2.0].into_iter().enumerate() {
        let x = placement().point(Vec3::ZERO) + n * h;
        let (omega, irr) = rectangle_closed_forms(h as f64);
        let s = seed + 2 * k as u64;
        let t = estimate(&l, x, s, |ls| 1.0 / ls.pdf as f64).z_test(omega);
        assert!(t.z().abs() < Z_MAX, "{name} solid angle at h = {h}: {t}");
        let t = estimate(&l, x, s + 1, |ls| ls.wi.dot(-n) as f64 / ls.pdf as f64).z_test(irr);
        assert!(t.z().abs() < Z_MAX, "{name} irradiance at h = {h}: {t}");
    }
}

#[test]
fn rectangle_solid_angle_and_irradiance() {
    rectangle_estimates("rectangle", AreaShape::Planar(rectangle()), 40);
}

#[test]
fn mesh_solid_angle_and_irradiance() {
    rectangle_estimates("rectangle mesh", rectangle_mesh(), 50);
}

/// A one-sided emitter is invisible from behind (and a sphere from inside): every sample
/// fails.
#[test]
fn lights_are_dark_from_behind() {
    let mut rng = Pcg32::new(60, 5);
    let behind = placement().point(Vec3::new(0.1, 0.1, 0.0)) - rectangle().n * 0.7;
    let inside = sphere().center + Vec3::new(0.1, -0.2, 0.3);
    let cases = [
        (light(AreaShape::Planar(rectangle())), behind),
        (light(AreaShape::Planar(disk(0.9))), behind),
        (light(rectangle_mesh()), behind),
        (light(AreaShape::Sphere(sphere())), inside),
        (solid_angle_light(), inside),
    ];
    for (l, x) in cases {
        for _ in 0..10_000 {
            assert!(l.sample_li(x, next_u(&mut rng)).is_none(), "{:?}: a sample of the back side from {x}", l.shape);
        }
    }
}

/// Every field of a light sample against the others, and `pdf_li` (through `AreaLight` and
/// through the `Light` enum) against the sample's pdf, to `f32` rounding. The pdf divides by
/// `cos θ_y`, a dot product of unit vectors with an absolute rounding error of a few `ε`, so
/// near grazing angles the pdfs agree only to a relative `~ε / cos θ_y`.
#[test]
fn pdf_li_agrees_with_sample_li() {
    let s = sphere();
    let lights = [
        light(AreaShape::Planar(rectangle())),
        light(AreaShape::Planar(parallelogram())),
        light(AreaShape::Planar(disk(0.9))),
        light(AreaShape::Sphere(s)),
        solid_angle_light(),
        light(rectangle_mesh()),
        light(mesh_shape(scattered_mesh())),
        light(AreaShape::Cylinder(cylinder())),
    ];
    let points = [Vec3::new(0.5, 0.5, 3.5), Vec3::new(-1.0, 0.3, 0.2), Vec3::new(2.0, -1.5, 1.0), Vec3::new(1.5, 0.7, 2.5)];
    let mut rng = Pcg32::new(70, 5);
    let mut some = 0;
    for al in lights {
        let l = Light::Area(al.clone());
        for x in points {
            for _ in 0..5_000 {
                let u = next_u(&mut rng);
                let Some(ls) = l.sample_li(x, u) else { continue };
                some += 1;
                let ctx = format!("{:?} from {x}: sample at {}", al.shape, ls.p);
                let d = ls.p - x;
                assert!((ls.dist - d.length()).abs() <= 1e-5 * d.length(), "{ctx}: dist {} vs {}", ls.dist, d.length());
                assert!((ls.wi - d / d.length()).length() < 1e-5, "{ctx}: wi {}", ls.wi);
                assert!((ls.n.length() - 1.0).abs() < 1e-5 && ls.n.dot(ls.wi) < 0.0, "{ctx}: normal {} does not face x", ls.n);
                assert_eq!(ls.li, al.radiance, "{ctx}");
                assert!(!ls.is_delta && ls.pdf > 0.0 && ls.pdf.is_finite(), "{ctx}: pdf {}", ls.pdf);
                let cos_y = -ls.n.dot(ls.wi);
                let rel = 1e-5 + 16.0 * f32::EPSILON / cos_y;
                if al.sampling == EmitterSampling::Area {
                    let want = d.length_squared() / (cos_y * al.area());
                    assert!((ls.pdf - want).abs() <= rel * want, "{ctx}: pdf {} vs dist²/(cos A) = {want}", ls.pdf);
                } else if let AreaShape::Sphere(sp) = &al.shape {
                    // the point is on the sphere, and the pdf is uniform over the cone
                    assert!(((ls.p - sp.center).length() - sp.radius).abs() < 1e-5, "{ctx}: the point is off the sphere");
                    let sin2 = (sp.radius / (x - sp.center).length()).powi(2);
                    let want = 1.0 / (2.0 * std::f32::consts::PI * (1.0 - (1.0 - sin2).sqrt()));
                    assert!((ls.pdf - want).abs() <= 1e-4 * want, "{ctx}: pdf {} vs 1 / (2π (1 - cos θ_max)) = {want}", ls.pdf);
                }
                let p1 = al.pdf_li(x, ls.p, ls.n);
                let p2 = l.pdf_li(x, ls.wi, ls.p, ls.n);
                assert!((p1 - ls.pdf).abs() <= rel * ls.pdf, "{ctx}: pdf_li {p1} vs sample pdf {} (cos θ_y = {cos_y})", ls.pdf);
                assert_eq!(p1, p2, "{ctx}: AreaLight::pdf_li and Light::pdf_li differ");
                assert!(al.le(ls.n, -ls.wi) == al.radiance && al.le(ls.n, ls.wi).is_black(), "{ctx}: emission is not one-sided");
            }
        }
    }
    assert!(some > 50_000, "too few samples succeeded: {some}");
}
