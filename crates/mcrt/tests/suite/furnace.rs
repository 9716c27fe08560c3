//! The furnace: the camera inside a closed box (normals inwards) that is diffuse with albedo
//! ρ and emits Le. The constant radiance `L = Le / (1 − ρ)` solves the rendering equation in
//! any closed enclosure of this kind, and `L = Le Σ_{k<D} ρ^k` for paths of at most `D`
//! segments. (A box rather than a sphere: inside a sphere the light-sampling and BSDF
//! densities coincide, `p_light = p_bsdf = cos θ / π`, an exact tie on which the max
//! heuristic's weights are decided by rounding.)
//!
//! Every path-tracing variant (lighting × Russian roulette × heuristic) is z-tested against
//! it, unbounded and truncated, and distribution ray tracing against the truncated series.
//! The z threshold is Šidák-corrected over all cases of the file at family-wise α = 1e-4,
//! with the standard error from the render's own per-pixel variance (about 65k samples per
//! case, so the image mean is normal to a very good approximation). Estimators with zero
//! variance (the implicit estimator without roulette) are compared exactly.

use crate::common;
use common::*;

const RHO: f64 = 0.5;
const LE: f64 = 1.0;

fn furnace() -> mcrt::Scene {
    scene(&format!(
        r#"
[camera]
origin = [0, 0, 0]
target = [0, 0, -1]
up = [0, 1, 0]
fov = 60
[film]
width = 16
height = 16
[materials.grey]
type = "diffuse"
reflectance = {RHO}
[[shapes]]
type = "cube"
material = "grey"
flip_normals = true
emitter = {{ radiance = {LE} }}
"#
    ))
}

fn series(depth: i64) -> f64 {
    if depth < 0 {
        LE / (1.0 - RHO)
    } else {
        (0..depth).map(|k| LE * RHO.powi(k as i32)).sum()
    }
}

#[test]
fn every_path_variant_matches_the_furnace() {
    let s = furnace();
    let mut cases = Vec::new();
    for lighting in ["implicit", "nee", "mis"] {
        for rr in ["off", "reflectance", "weight", "throughput"] {
            for depth in [-1i64, 1, 2, 4] {
                if rr == "off" && depth == -1 {
                    continue; // rejected as an error: paths would never end
                }
                for heuristic in ["balance", "power", "max", "average"] {
                    if lighting != "mis" && heuristic != "power" {
                        continue; // the heuristic only matters under MIS
                    }
                    cases.push(format!("path:lighting={lighting},rr={rr},rr_depth=1,max_depth={depth},heuristic={heuristic}"));
                }
            }
        }
    }
    let z = z_sidak(1e-4, cases.len());
    for (i, spec) in cases.iter().enumerate() {
        let depth: i64 = spec.split("max_depth=").nth(1).unwrap().split(',').next().unwrap().parse().unwrap();
        let film = render_film(&s, spec, 256, 1000 + i as u64);
        let (m, se) = mean_and_se(&film);
        assert_mean(spec, m, se, series(depth), z);
    }
}

#[test]
fn distribution_ray_tracing_matches_the_truncated_series() {
    let s = furnace();
    let cases: Vec<(u32, i64)> = vec![(1, 1), (2, 2), (3, 3), (2, 5)];
    let z = z_sidak(1e-4, cases.len() + 1);
    for (i, (n, d)) in cases.iter().enumerate() {
        let spec = format!("distribution:branching={n},max_depth={d}");
        let film = render_film(&s, &spec, 64, 77 + i as u64);
        let (m, se) = mean_and_se(&film);
        assert_mean(&spec, m, se, series(*d), z);
        // and it is biased with respect to the full series, by the missing tail
        assert!(series(-1) - m > 10.0 * se.max(1e-9), "{spec}: should miss the tail beyond max_depth");
    }
    // ad hoc termination by contribution only removes energy: a strict downward bias
    let full = mean_and_se(&render_film(&s, "distribution:branching=2,max_depth=6", 32, 5));
    let cut = mean_and_se(&render_film(&s, "distribution:branching=2,max_depth=6,min_contribution=0.1", 32, 5));
    assert!(cut.0 < full.0 - z * (full.1 * full.1 + cut.1 * cut.1).sqrt(), "min_contribution should bias downwards: {cut:?} vs {full:?}");
}

#[test]
fn direct_and_irradiance_in_the_furnace() {
    let s = furnace();
    // direct lighting = two segments; irradiance of a uniform radiance Le = π Le
    let cases = [
        ("direct:strategy=light", series(2)),
        ("direct:strategy=bsdf", series(2)),
        ("direct:strategy=cosine", series(2)),
        ("direct:strategy=uniform", series(2)),
        ("direct:strategy=mis,heuristic=balance", series(2)),
        ("direct:strategy=mis,heuristic=power", series(2)),
        ("direct:strategy=mis,heuristic=max", series(2)),
        ("direct:strategy=mis,heuristic=average", series(2)),
        ("direct:strategy=mis,mis=one,light_samples=2,bsdf_samples=1", series(2)),
        ("irradiance:strategy=uniform", std::f64::consts::PI * LE),
        ("irradiance:strategy=cosine", std::f64::consts::PI * LE),
        ("irradiance:strategy=light", std::f64::consts::PI * LE),
    ];
    let z = z_sidak(1e-4, cases.len());
    for (i, (spec, expected)) in cases.iter().enumerate() {
        let film = render_film(&s, spec, 64, 300 + i as u64);
        let (m, se) = mean_and_se(&film);
        assert_mean(spec, m, se, *expected, z);
    }
}
