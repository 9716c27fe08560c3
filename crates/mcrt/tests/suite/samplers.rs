//! Every estimator is unbiased with every sampler, with and without adaptive sampling, and the
//! low-discrepancy samplers converge faster than independent sampling.
//!
//! The scene is a diffuse plane (albedo 0.5) under a disk light (radius 0.5, radiance 2, one
//! unit above), seen straight down through a 0.01° field of view, so every pixel sees the
//! point below the light: irradiance `E = π L R² / (h² + R²)` and radiance `ρ E / π`.
//!
//! With a low-discrepancy sampler the samples of one pixel are not independent, so the
//! render's per-pixel variance is not the variance of the pixel's mean. Each pixel, though, is
//! an independent randomisation of the same estimator (its patterns are keyed by the pixel),
//! so the 256 pixel means are i.i.d. replicates: the test statistic is the t statistic of
//! their mean against the closed form, with 255 degrees of freedom. The critical value is the
//! Šidák-corrected normal quantile at family-wise α = 1e-4 widened to Student's t by the
//! Cornish–Fisher expansion. Seeds are fixed, so the outcome never changes between runs.

use crate::common;
use common::*;
use mcrt::render::{Budget, RenderSettings};
use mcrt::sampling::SamplerKind;
use std::f64::consts::PI;

const L: f64 = 2.0;
const R: f64 = 0.5;
const H: f64 = 1.0;
const ALBEDO: f64 = 0.5;

fn disk_scene() -> mcrt::Scene {
    crate::analytic_lights::plane_scene_sized(&crate::analytic_lights::disk_light(L, R, H), ALBEDO, 16)
}

/// The mean of the pixel means of channel 0, and their sample standard deviation.
fn replicates(film: &mcrt::film::Film) -> (f64, f64) {
    let m: Vec<f64> = film.pixels.iter().map(|p| p.mean()[0]).collect();
    let n = m.len() as f64;
    let mean = m.iter().sum::<f64>() / n;
    let var = m.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// Student's t quantile for the normal quantile `z` and `dof` degrees of freedom
/// (Cornish–Fisher, accurate to about 1e-3 at dof ≥ 30 for z ≤ 5).
fn t_quantile(z: f64, dof: f64) -> f64 {
    z + (z.powi(3) + z) / (4.0 * dof) + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * dof * dof)
}

const LD: [SamplerKind; 3] = [SamplerKind::Stratified, SamplerKind::Sobol, SamplerKind::Pmj];

#[test]
fn every_estimator_is_unbiased_with_every_sampler() {
    let s = disk_scene();
    let e = PI * L * R * R / (H * H + R * R);
    let lo = ALBEDO * e / PI;
    let cases: &[(&str, f64)] = &[
        ("irradiance:strategy=uniform", e),
        ("irradiance:strategy=cosine", e),
        ("irradiance:strategy=light", e),
        ("irradiance:strategy=light,samples=3", e),
        ("direct:strategy=light", lo),
        ("direct:strategy=bsdf", lo),
        ("direct:strategy=mis", lo),
        ("direct:strategy=mis,mis=one,light_samples=2,bsdf_samples=1", lo),
        ("path:max_depth=2,lighting=implicit", lo),
        ("path:max_depth=2,lighting=nee", lo),
        ("path:max_depth=2,lighting=mis", lo),
        ("distribution:max_depth=2,branching=3", lo),
    ];
    let n = 256.0;
    let t = t_quantile(z_sidak(1e-4, cases.len() * LD.len()), n - 1.0);
    let mut seed = 40;
    for sampler in LD {
        for (spec, want) in cases {
            seed += 1;
            let (m, sd) = replicates(&render_film_with(&s, spec, 16, seed, sampler));
            let se = sd / n.sqrt();
            assert_mean(&format!("{} with {spec}", sampler.name()), m, se, *want, t);
        }
    }
}

#[test]
fn adaptive_sampling_is_unbiased_where_samples_are_heavy_tailed() {
    // A small bright disk (radius 0.05, radiance 200, one unit above) found by BSDF sampling
    // alone: a sample hits it with probability R²/(H² + R²) ≈ 0.0025 and is then worth ρL =
    // 100, so most pixels' pilots of 16 samples miss it and a few hit it. A pixel that chose
    // its own count from its own pilot would take more samples where it had hit and dilute
    // the outlier: it would be biased low. Adaptive sampling sets a pixel's count from its
    // neighbours' pilots only, so every pixel mean stays unbiased and uncorrelated with the
    // others' (given the others, a pixel's count is fixed and its samples are its own): the
    // 1024 pixel means are independent, unbiased replicates of unequal variance, and the t
    // statistic of their mean has the Šidák-corrected critical value of the test above.
    // (With the pixel's own signal in its share, this test fails: see docs/study-tools.md.)
    let (l, r) = (200.0, 0.05);
    let s = crate::analytic_lights::plane_scene_sized(&crate::analytic_lights::disk_light(l, r, H), ALBEDO, 32);
    let e = PI * l * r * r / (H * H + r * r);
    let lo = ALBEDO * e / PI;
    let cases: &[(&str, f64)] = &[
        ("direct:strategy=bsdf", lo),
        ("direct:strategy=mis", lo),
        ("path:max_depth=2,lighting=implicit", lo),
        ("irradiance:strategy=cosine", e),
    ];
    let samplers = [SamplerKind::Independent, SamplerKind::Sobol];
    let n = 1024.0;
    let t = t_quantile(z_sidak(1e-4, cases.len() * samplers.len()), n - 1.0);
    let mut seed = 90;
    for sampler in samplers {
        for (spec, want) in cases {
            seed += 1;
            let settings = RenderSettings { budget: Budget::Spp(64), threads: 0, seed, sampler, adaptive: Some(16) };
            let film = render_film_as(&s, spec, &settings);
            let counts: Vec<u64> = film.pixels.iter().map(|p| p.count).collect();
            assert!(counts.iter().any(|&c| c > 64) && counts.iter().any(|&c| c < 64), "{spec}: the counts did not adapt: {counts:?}");
            let (m, sd) = replicates(&film);
            assert_mean(&format!("adaptive {} with {spec}", sampler.name()), m, sd / n.sqrt(), *want, t);
        }
    }
}

/// RMSE over the pixels against the closed form, of `spec` with `sampler` at `spp`.
fn rmse(s: &mcrt::Scene, spec: &str, sampler: SamplerKind, spp: u32, want: f64) -> f64 {
    let film = render_film_with(s, spec, spp, 7, sampler);
    let n = film.pixels.len() as f64;
    (film.pixels.iter().map(|p| (p.mean()[0] - want).powi(2)).sum::<f64>() / n).sqrt()
}

#[test]
fn low_discrepancy_samplers_converge_faster_than_independent_ones() {
    // Irradiance from the disk by light sampling is a smooth 2D integral: independent samples
    // give RMSE ∝ spp^-0.5, the Owen-scrambled (0,2)-sequences close to spp^-1.5 there, and
    // stratification spp^-1 or better. The slope between 16 and 1024 spp is measured over 256
    // replicates; the relative noise of each RMSE is about 1/sqrt(2·256) = 4.4%, which moves a
    // slope over ln 64 by about 0.015, so the bounds below (−0.65 and −0.45) are 10 such
    // errors from what each sampler reaches.
    let s = disk_scene();
    let e = PI * L * R * R / (H * H + R * R);
    let spec = "irradiance:strategy=light";
    let slope = |sampler| {
        let a = rmse(&s, spec, sampler, 16, e);
        let b = rmse(&s, spec, sampler, 1024, e);
        (b / a).ln() / 64f64.ln()
    };
    let independent = slope(SamplerKind::Independent);
    assert!((-0.65..=-0.35).contains(&independent), "independent: slope {independent}");
    for sampler in LD {
        let k = slope(sampler);
        assert!(k <= -0.65, "{}: slope {k}, independent {independent}", sampler.name());
    }
}

#[test]
fn sobol_converges_faster_than_stratified_on_the_cornell_box_with_direct_lighting() {
    // `cornell -i direct` at 32×32 against a 4096-spp reference of its own (another seed):
    // the slope of the image RMSE from 4 to 256 spp. The reference's own error, about
    // (256/4096)^0.7 = 14% of the error at 256 spp, adds 1% to it in quadrature, and the
    // RMSE over 3072 pixel channels varies by about 2% from seed to seed: the slope is known
    // to ±0.01. Sobol reaches about −0.7 there and independent sampling −0.5; the bound is
    // −0.6, and Sobol must not be worse than stratified by more than 0.05.
    let source = mcrt::scene::SceneSource::resolve("cornell").unwrap();
    let opts = mcrt::scene::LoadOptions { film_size: Some((32, 32)), ..Default::default() };
    let s = mcrt::scene::load_scene_with(&source, &opts).unwrap();
    let spec = "direct";
    let reference = render_film_with(&s, spec, 4096, 1234, SamplerKind::Sobol);
    let rmse = |sampler, spp| {
        let f = render_film_with(&s, spec, spp, 5, sampler);
        let mut sum = 0.0;
        for (p, r) in f.pixels.iter().zip(&reference.pixels) {
            for c in 0..3 {
                sum += (p.mean()[c] - r.mean()[c]).powi(2);
            }
        }
        (sum / (3.0 * f.pixels.len() as f64)).sqrt()
    };
    let slope = |sampler| (rmse(sampler, 256) / rmse(sampler, 4)).ln() / 64f64.ln();
    let sobol = slope(SamplerKind::Sobol);
    let stratified = slope(SamplerKind::Stratified);
    let independent = slope(SamplerKind::Independent);
    assert!(sobol <= -0.6, "sobol slope {sobol}");
    assert!(sobol <= stratified + 0.05, "sobol {sobol} vs stratified {stratified}");
    assert!(independent > -0.6, "independent slope {independent}: the test cannot tell the samplers apart");
}
