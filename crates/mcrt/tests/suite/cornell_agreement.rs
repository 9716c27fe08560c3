//! Every unbiased estimator converges to the same Cornell box. Each estimator's image is
//! reduced to 16 region means per channel (4 x 4 blocks of 64 x 64 pixels) with standard
//! errors from the per-pixel variances, and compared with a reference estimator of the same
//! path length by `z = (a − b) / √(se_a² + se_b²)`. Each region mean averages 4096 pixels × spp
//! independent samples, so z is close to normal; the threshold is Šidák-corrected over all
//! comparisons at family-wise α = 1e-4, and the seeds are fixed.

use crate::common;
use common::*;
use mcrt::film::Film;
use mcrt::scene::{load_scene, SceneSource};

const BLOCKS: usize = 4;

/// Block means and standard errors, channel by channel, each channel's blocks row by row.
fn regions(film: &Film) -> Vec<(f64, f64)> {
    (0..3).flat_map(|c| block_means(film, BLOCKS, c)).collect()
}

#[test]
fn unbiased_estimators_agree_on_the_cornell_box() {
    let s = load_scene(&SceneSource::Builtin("cornell")).unwrap();
    // (reference, [estimators that must agree with it])
    let groups: Vec<(&str, Vec<&str>)> = vec![
        (
            "path:max_depth=8",
            vec![
                "path:max_depth=8,lighting=nee",
                "path:max_depth=8,lighting=implicit,rr=reflectance,rr_depth=2",
                "path:max_depth=8,rr=off",
                "path:max_depth=8,rr=weight,rr_depth=1",
                "path:max_depth=8,heuristic=balance,light_selection=power",
            ],
        ),
        ("path:max_depth=3", vec!["distribution:max_depth=3,branching=2", "path:max_depth=3,lighting=implicit,rr=off"]),
        (
            "path:max_depth=2",
            vec![
                "direct:strategy=light",
                "direct:strategy=bsdf",
                "direct:strategy=mis,heuristic=max",
                "direct:strategy=mis,mis=one,light_samples=3,bsdf_samples=1",
            ],
        ),
    ];
    let comparisons: usize = groups.iter().map(|g| g.1.len()).sum::<usize>() * BLOCKS * BLOCKS * 3;
    let z_max = z_sidak(1e-4, comparisons);
    for (gi, (reference, others)) in groups.iter().enumerate() {
        let r = regions(&render_film(&s, reference, 16, 500 + gi as u64));
        for (k, spec) in others.iter().enumerate() {
            let spp = if spec.contains("implicit") { 64 } else { 16 };
            let e = regions(&render_film(&s, spec, spp, 900 + (10 * gi + k) as u64));
            for (i, ((a, sa), (b, sb))) in e.iter().zip(&r).enumerate() {
                let z = (a - b) / (sa * sa + sb * sb).sqrt();
                assert!(
                    z.abs() < z_max,
                    "{spec} vs {reference}, block {}, channel {}: {a} vs {b}, z = {z:.2} (limit {z_max:.2})",
                    i % (BLOCKS * BLOCKS),
                    i / (BLOCKS * BLOCKS)
                );
            }
        }
    }
}
