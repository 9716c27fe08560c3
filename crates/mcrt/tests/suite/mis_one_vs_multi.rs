//! One-sample and multi-sample MIS estimate the same direct illumination, for every heuristic,
//! on Veach's MIS scene (glossy plates of four roughnesses, four sphere lights of very
//! different sizes), where the two techniques each fail somewhere.
//!
//! Statistic: each image is reduced to 4 x 4 block means of the three channels, with standard
//! errors from the per-pixel variances of the mean; each (heuristic, block, channel) is
//! compared by `z = (a − b) / √(se_a² + se_b²)`. A block mean averages thousands of independent
//! samples, so z is close to normal; the threshold is Šidák-corrected over all comparisons at
//! a family-wise α = 1e-4, and the seeds are fixed, so the test cannot fail by chance more
//! than once in ten thousand seeds, while a bias of a few standard errors in any block fails.
//! The weights themselves summing to one is tested in `sampling::mis`.

use crate::common;
use common::*;
use mcrt::scene::builtin;

const BLOCKS: usize = 4;

#[test]
fn one_sample_and_multi_sample_mis_agree_on_the_veach_scene() {
    let text = builtin::find("veach-mis").expect("veach-mis is a built-in").toml;
    // a quarter of the resolution in each direction keeps the test short
    let text = text.replace("width = 384", "width = 96").replace("height = 256", "height = 64");
    assert!(text.contains("width = 96"), "the scene's film size changed: update this test");
    let s = scene(&text);
    let heuristics = ["balance", "power", "max", "average"];
    let comparisons = heuristics.len() * BLOCKS * BLOCKS * 3;
    let z_max = z_sidak(1e-4, comparisons);
    let mut worst = 0.0f64;
    for (i, h) in heuristics.iter().enumerate() {
        let multi =
            render_film(&s, &format!("direct:strategy=mis,mis=multi,heuristic={h},light_samples=2,bsdf_samples=2"), 32, 70 + i as u64);
        let one = render_film(&s, &format!("direct:strategy=mis,mis=one,heuristic={h},light_samples=1,bsdf_samples=1"), 128, 80 + i as u64);
        for c in 0..3 {
            for (k, ((a, sa), (b, sb))) in block_means(&multi, BLOCKS, c).iter().zip(&block_means(&one, BLOCKS, c)).enumerate() {
                let z = (a - b) / (sa * sa + sb * sb).sqrt();
                worst = worst.max(z.abs());
                assert!(
                    z.abs() < z_max,
                    "{h}, block {k}, channel {c}: multi {a} ± {sa} vs one-sample {b} ± {sb}, z = {z:.2} (limit {z_max:.2})"
                );
            }
        }
    }
    eprintln!("largest |z| over {comparisons} comparisons: {worst:.2} (limit {z_max:.2})");
}
