//! mcrt's Cornell box converges to Mitsuba 3's.
//!
//! The reference (tests/data/README.md) is Mitsuba 3's own render of the same scene at
//! 16384 spp. We render the built-in `cornell` at 64 spp and compare:
//! - each channel's image mean, by a z-test against the standard error of our image mean
//!   (from the per-pixel variance estimates), plus the reference's own error (1/256 of ours,
//!   since it has 256 times the samples);
//! - every 16 x 16 block of pixels (16384 samples each, so the block mean is close to normal),
//!   by a z-test per block and channel, Šidák-corrected over the 768 tests.
//!
//! With α = 1e-4 for the whole test family, a correct renderer fails with probability 1e-4;
//! the seeds are fixed, so the outcome is deterministic. A systematic error (a wrong
//! convention, a missing factor, a biased estimator) moves the block means by many standard
//! errors and fails.

use mcrt::film::Film;
use mcrt::image::read_exr;
use mcrt::integrator::Integrator;
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::sampling::SamplerKind;
use mcrt::scene::{load_scene, SceneSource};
use std::path::Path;

const SPP: u32 = 64;
const REF_SPP: f64 = 16384.0;
const BLOCK: usize = 16;

#[test]
fn cornell_matches_mitsuba_reference() {
    let scene = load_scene(&SceneSource::Builtin("cornell")).unwrap();
    let integrator = Integrator::from_spec(scene.integrator.as_ref().unwrap()).unwrap();
    let settings = RenderSettings { budget: Budget::Spp(SPP), threads: 0, seed: 7, sampler: SamplerKind::Independent, adaptive: None };
    let mut film = Film::new(scene.width, scene.height);
    render(&scene, &integrator, &settings, &mut film, 0, &RenderControl::default()).unwrap();

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/cornell_mitsuba_16384spp.exr");
    let (w, h, reference) = read_exr(&path).unwrap();
    assert_eq!((w, h), (scene.width, scene.height));
    let (w, h) = (w as usize, h as usize);
    let mean = film.mean_rgb();
    let var = film.variance_rgb();
    // the reference's variance of the mean, estimated from ours
    let ref_scale = SPP as f64 / REF_SPP;

    // whole-image channel means
    for c in 0..3 {
        let n = (w * h) as f64;
        let m: f64 = (0..w * h).map(|i| mean[3 * i + c] as f64).sum::<f64>() / n;
        let r: f64 = (0..w * h).map(|i| reference[3 * i + c] as f64).sum::<f64>() / n;
        let v: f64 = (0..w * h).map(|i| var[3 * i + c] as f64).sum::<f64>() / (n * n);
        let z = (m - r) / (v * (1.0 + ref_scale)).sqrt();
        assert!(z.abs() < 4.5, "channel {c}: mean {m} vs Mitsuba {r}, z = {z}");
        // and the relative difference is small in absolute terms too
        assert!(((m - r) / r).abs() < 0.01, "channel {c}: mean {m} vs Mitsuba {r}");
    }

    // 16x16 blocks
    let blocks = (w / BLOCK) * (h / BLOCK) * 3;
    let z_max = testkit::z_sidak(1e-4, blocks);
    let mut worst = (0.0f64, 0, 0, 0);
    for by in 0..h / BLOCK {
        for bx in 0..w / BLOCK {
            for c in 0..3 {
                let (mut m, mut r, mut v) = (0.0f64, 0.0f64, 0.0f64);
                for y in by * BLOCK..(by + 1) * BLOCK {
                    for x in bx * BLOCK..(bx + 1) * BLOCK {
                        let i = 3 * (y * w + x) + c;
                        m += mean[i] as f64;
                        r += reference[i] as f64;
                        v += var[i] as f64;
                    }
                }
                let n = (BLOCK * BLOCK) as f64;
                let z = if v > 0.0 { (m / n - r / n) / (v * (1.0 + ref_scale)).sqrt() * n } else { (m - r) * 1e6 };
                if z.abs() > worst.0.abs() {
                    worst = (z, bx, by, c);
                }
            }
        }
    }
    assert!(worst.0.abs() < z_max, "block ({}, {}) channel {}: z = {:.2} beyond {z_max:.2}", worst.1, worst.2, worst.3, worst.0);
}
