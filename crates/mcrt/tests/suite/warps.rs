//! Every warp of `mcrt::sampling::warp` against its density.
//!
//! Chi-square tests: `10^6` samples binned on an odd-sized grid (`(cos θ, φ)` for directions,
//! the plane for points), expected counts integrated from the pdf per cell, cells below five
//! expected pooled. A correct warp fails one of them with probability `ALPHA` over random
//! seeds (each test is held to the Šidák level for [`N_CHI2`] tests); the seeds are fixed,
//! so the outcome never changes from run to run. A warp whose density is wrong by a few
//! percent anywhere is far beyond that level with this many samples.
//!
//! Normalisation: each pdf integrates to 1 over its domain. The quadrature is accurate to about
//! `1e-6` (see `testkit::quad`) and the `f32` pdf constants to `1e-7`, so the tolerance
//! [`NORM_TOL`] only admits rounding; a wrong constant is off by far more. Cones add the
//! rounding of `cos θ` to `f32` at their rim (see [`cone`]).

use mcrt::math::{Vec2, Vec3};
use mcrt::sampling::{warp, Pcg32};
use testkit::{PlaneGrid, SphereGrid};

/// Family-wise significance of this file's chi-square tests, and their number: the three
/// hemisphere and sphere warps, four cones, three cosine powers, the disk and the triangle.
const ALPHA: f64 = 0.01;
const N_CHI2: usize = 12;
const SAMPLES: u64 = 1_000_000;
const NORM_TOL: f64 = 1e-5;
/// Half the spacing of `f32` values in `[0.5, 1)`.
const F32_HALF_ULP: f64 = 1.0 / (1u64 << 25) as f64;

fn to_f64(w: Vec3) -> [f64; 3] {
    [w.x as f64, w.y as f64, w.z as f64]
}

fn to_vec3(d: [f64; 3]) -> Vec3 {
    Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32)
}

/// Runs the chi-square test of `warp` against `pdf` on `grid`, checking on the way that every
/// direction is a unit vector.
fn check_directions(name: &str, seed: u64, grid: SphereGrid, warp: impl Fn(Vec2) -> Vec3, pdf: impl Fn(Vec3) -> f32) {
    check_directions_tol(name, seed, grid, warp, pdf, NORM_TOL);
}

fn check_directions_tol(name: &str, seed: u64, grid: SphereGrid, warp: impl Fn(Vec2) -> Vec3, pdf: impl Fn(Vec3) -> f32, norm_tol: f64) {
    let mut rng = Pcg32::new(seed, 0);
    let res = grid.chi2(
        name,
        SAMPLES,
        || {
            let w = warp(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!((w.length() - 1.0).abs() < 1e-5, "{name}: not a unit vector: {w}");
            Some(to_f64(w))
        },
        |d| pdf(to_vec3(d)) as f64,
    );
    res.assert_passes(ALPHA, N_CHI2);
    let total = grid.integrate(&|d| pdf(to_vec3(d)) as f64);
    assert!((total - 1.0).abs() < norm_tol, "{name}: the pdf integrates to {total}");
}

#[test]
fn uniform_hemisphere() {
    check_directions("uniform hemisphere", 1, SphereGrid::sphere(), warp::square_to_uniform_hemisphere, warp::uniform_hemisphere_pdf);
}

#[test]
fn cosine_hemisphere() {
    check_directions("cosine hemisphere", 2, SphereGrid::sphere(), warp::square_to_cosine_hemisphere, warp::cosine_hemisphere_pdf);
}

#[test]
fn uniform_sphere() {
    check_directions("uniform sphere", 3, SphereGrid::sphere(), warp::square_to_uniform_sphere, |_| warp::uniform_sphere_pdf());
}

/// The cone's grid starts a little below its rim, so that the rim runs through the first row
/// of cells and a sample outside the cone lands in a cell of zero expected count.
///
/// The pdf tests `w.z >= cos_max` on the `f32` direction, so its rim moves by up to half an
/// `f32` spacing of `cos θ`; the mass gained is that shift over the cone's height `1 - cos_max`
/// (3e-5 for `cos_max = 0.999`), which the normalisation tolerance adds.
fn cone(seed: u64, cos_max: f32) {
    let c = cos_max as f64;
    check_directions_tol(
        &format!("uniform cone, cos_max = {cos_max}"),
        seed,
        SphereGrid::cap(c - 0.05 * (1.0 - c)),
        |u| warp::square_to_uniform_cone(u, cos_max),
        |w| warp::uniform_cone_pdf(w, cos_max),
        NORM_TOL + F32_HALF_ULP / (1.0 - c),
    );
}

#[test]
fn uniform_cone_wider_than_a_hemisphere() {
    cone(4, -0.5);
}

#[test]
fn uniform_cone_half() {
    cone(5, 0.5);
}

#[test]
fn uniform_cone_narrow() {
    cone(6, 0.95);
}

#[test]
fn uniform_cone_very_narrow() {
    cone(7, 0.999);
}

/// Grids that resolve each lobe: the whole sphere for `cos θ`, caps holding all but
/// `z_lo^(n+1)` of the mass for the sharper ones (`0.4^11 = 4e-5`, `0.9^101 = 2e-5`), which the
/// cell outside the cap accounts for.
#[test]
fn cosine_power_1() {
    check_directions(
        "cosine power 1",
        8,
        SphereGrid::sphere(),
        |u| warp::square_to_cosine_power(u, 1.0),
        |w| warp::cosine_power_pdf(w, 1.0),
    );
}

#[test]
fn cosine_power_10() {
    check_directions(
        "cosine power 10",
        9,
        SphereGrid::cap(0.4),
        |u| warp::square_to_cosine_power(u, 10.0),
        |w| warp::cosine_power_pdf(w, 10.0),
    );
}

#[test]
fn cosine_power_100() {
    check_directions(
        "cosine power 100",
        10,
        SphereGrid::cap(0.9),
        |u| warp::square_to_cosine_power(u, 100.0),
        |w| warp::cosine_power_pdf(w, 100.0),
    );
}

#[test]
fn cosine_power_1_is_the_cosine_density() {
    for w in [Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::new(0.0, -0.99, 0.141), Vec3::new(0.0, 0.6, -0.8)] {
        let (a, b) = (warp::cosine_power_pdf(w, 1.0), warp::cosine_hemisphere_pdf(w));
        assert!((a - b).abs() <= 1e-6 * b.max(1e-30), "{w}: {a} vs {b}");
    }
}

/// The disk's grid is a little larger than the disk, so that the rim crosses cells.
#[test]
fn uniform_disk_concentric() {
    let mut rng = Pcg32::new(11, 0);
    let pdf = |p: [f64; 2]| if p[0] * p[0] + p[1] * p[1] <= 1.0 { warp::uniform_disk_pdf() as f64 } else { 0.0 };
    let grid = PlaneGrid::new(-1.05, 1.05, -1.05, 1.05);
    let res = grid.chi2(
        "concentric disk",
        SAMPLES,
        || {
            let p = warp::square_to_uniform_disk_concentric(Vec2::new(rng.next_f32(), rng.next_f32()));
            Some([p.x as f64, p.y as f64])
        },
        pdf,
    );
    res.assert_passes(ALPHA, N_CHI2);
    let total = grid.integrate(&pdf);
    assert!((total - 1.0).abs() < NORM_TOL, "the disk pdf integrates to {total}");
}

/// Barycentrics applied to a triangle whose edges run obliquely across the grid; the density
/// is `1 / area` on it (there is no library pdf to normalise here).
#[test]
fn uniform_triangle() {
    let (p0, p1, p2) = ([0.1, 0.05], [0.93, 0.2], [0.3, 0.97]);
    let edge = |a: [f64; 2], b: [f64; 2], p: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    let area = 0.5 * edge(p0, p1, p2);
    let pdf = |p: [f64; 2]| if edge(p0, p1, p) >= 0.0 && edge(p1, p2, p) >= 0.0 && edge(p2, p0, p) >= 0.0 { 1.0 / area } else { 0.0 };
    let mut rng = Pcg32::new(12, 0);
    let grid = PlaneGrid::unit_square();
    let res = grid.chi2(
        "uniform triangle",
        SAMPLES,
        || {
            let b = warp::square_to_uniform_triangle(Vec2::new(rng.next_f32(), rng.next_f32()));
            let (b1, b2) = (b.x as f64, b.y as f64);
            assert!(b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 + 1e-6, "barycentrics outside the triangle: {b}");
            let b0 = 1.0 - b1 - b2;
            Some([b0 * p0[0] + b1 * p1[0] + b2 * p2[0], b0 * p0[1] + b1 * p1[1] + b2 * p2[1]])
        },
        pdf,
    );
    res.assert_passes(ALPHA, N_CHI2);
}
