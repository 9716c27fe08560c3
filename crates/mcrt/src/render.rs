//! The one render loop: progressive passes over the film, bands of rows in parallel,
//! a sample budget or a time budget, progress counters and cancellation.
//!
//! A pass adds the same number of samples to every pixel, so a render stopped between passes
//! (time budget, cancel) is a uniform-spp image. Sample `s` of pixel `(x, y)` draws its
//! numbers from a stream keyed by `(seed, x, y, s)` alone and each pixel accumulates its
//! samples in index order, so the image does not depend on the number of threads, the band
//! order or how the samples were split into passes.
//!
//! A sample whose value is NaN, infinite or negative never reaches the film: it is counted
//! (its pixel gets a zero sample in its place) and the first few are reported.

use crate::error::Error;
use crate::film::Film;
use crate::integrator::{Integrator, TraceStats};
use crate::math::{Rgb, Vec2};
use crate::sampling::{Sampler, SamplerKind};
use crate::scene::Scene;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Largest number of samples per pixel accepted.
pub const MAX_SPP: u32 = 1 << 24;
/// Rows per parallel task.
const ROWS_PER_TASK: usize = 4;
/// Target duration of one pass (bounds the latency of progress and cancellation).
const PASS_SECONDS: f64 = 0.25;
/// How many bad samples are remembered by position.
const BAD_SAMPLES_KEPT: usize = 8;

/// How long to render.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// Exactly this many samples per pixel.
    Spp(u32),
    /// As many whole passes as fit in this many seconds.
    Time(f64),
}

#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub budget: Budget,
    /// Worker threads; 0 = one per core.
    pub threads: usize,
    pub seed: u64,
    pub sampler: SamplerKind,
}

/// Shared with whoever watches the render: progress counters and a cancel flag.
#[derive(Debug, Default)]
pub struct RenderControl {
    pub cancel: AtomicBool,
    /// Pixel samples finished in this run.
    pub samples_done: AtomicU64,
    /// Whole samples per pixel finished (including those resumed from).
    pub spp_done: AtomicU64,
}

/// A pixel sample that produced NaN, infinity or a negative value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BadSample {
    pub x: u32,
    pub y: u32,
    pub index: u32,
}

/// What a render did.
#[derive(Clone, Debug, Default)]
pub struct RenderStats {
    /// Samples per pixel in the film at the end.
    pub spp: u32,
    pub seconds: f64,
    /// Pixel samples taken in this run.
    pub samples: u64,
    pub rays: u64,
    pub bad_samples: u64,
    pub first_bad: Vec<BadSample>,
    pub cancelled: bool,
}

impl RenderStats {
    pub fn msamples_per_s(&self) -> f64 {
        self.samples as f64 / self.seconds.max(1e-9) / 1e6
    }
    pub fn mrays_per_s(&self) -> f64 {
        self.rays as f64 / self.seconds.max(1e-9) / 1e6
    }
}

/// Largest number of worker threads accepted.
pub const MAX_THREADS: usize = 1024;

/// `--threads N`: 0 (one per core) up to [`MAX_THREADS`].
pub fn check_threads(n: usize) -> Result<(), Error> {
    if n > MAX_THREADS {
        return Err(Error::Invalid(format!("--threads: must be in 0..={MAX_THREADS} (0 = one per core), got {n}")));
    }
    Ok(())
}

/// Checks settings that depend on each other before any work is done.
pub fn validate(settings: &RenderSettings) -> Result<(), Error> {
    check_threads(settings.threads)?;
    if let Budget::Spp(n) = settings.budget {
        if n == 0 || n > MAX_SPP {
            return Err(Error::Invalid(format!("--spp: must be in 1..={MAX_SPP}, got {n}")));
        }
    }
    if let Budget::Time(t) = settings.budget {
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::Invalid(format!("--time: must be a positive number of seconds, got {t}")));
        }
    }
    if settings.sampler == SamplerKind::Stratified {
        match settings.budget {
            Budget::Spp(n) => {
                let r = (n as f64).sqrt().round() as u32;
                if r * r != n {
                    return Err(Error::Invalid(format!(
                        "--spp: the stratified sampler needs a square number of samples (1, 4, 9, 16, …), got {n}"
                    )));
                }
            }
            Budget::Time(_) => {
                return Err(Error::Invalid("--time: the stratified sampler needs a planned sample count; use --spp N (a square)".into()))
            }
        }
    }
    Ok(())
}

/// Renders into `film`, which already holds `start_spp` samples per pixel (0 for a new render).
pub fn render(
    scene: &Scene,
    integrator: &Integrator,
    settings: &RenderSettings,
    film: &mut Film,
    start_spp: u32,
    control: &RenderControl,
) -> Result<RenderStats, Error> {
    validate(settings)?;
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(settings.threads).build().map_err(|e| Error::Invalid(format!("--threads: {e}")))?;
    let planned = match settings.budget {
        Budget::Spp(n) => n,
        Budget::Time(_) => MAX_SPP,
    };
    let sampler = Sampler::new(settings.sampler, settings.seed, planned);
    let t0 = Instant::now();
    let mut stats = RenderStats { spp: start_spp, ..Default::default() };
    let rays = AtomicU64::new(0);
    let bad = AtomicU64::new(0);
    let first_bad = Mutex::new(Vec::new());
    let mut pass_spp = 1u32;
    let width = film.width as usize;
    control.spp_done.store(start_spp as u64, Ordering::Relaxed);
    loop {
        if control.cancel.load(Ordering::Relaxed) {
            stats.cancelled = true;
            break;
        }
        let remaining = planned.saturating_sub(stats.spp);
        if remaining == 0 {
            break;
        }
        if let Budget::Time(limit) = settings.budget {
            if t0.elapsed().as_secs_f64() >= limit {
                break;
            }
        }
        let this = pass_spp.min(remaining);
        let first = stats.spp;
        let tp = Instant::now();
        pool.install(|| {
            film.pixels.par_chunks_mut(ROWS_PER_TASK * width).enumerate().for_each_init(
                || sampler.clone(),
                |smp, (band, pixels)| {
                    let mut ts = TraceStats::default();
                    let base = band * ROWS_PER_TASK * width;
                    for (k, px) in pixels.iter_mut().enumerate() {
                        let (x, y) = (((base + k) % width) as u32, ((base + k) / width) as u32);
                        for s in first..first + this {
                            smp.start_pixel_sample(x, y, s);
                            let u = smp.pixel_2d();
                            let ray = scene.camera.generate_ray(Vec2::new(x as f32 + u.x, y as f32 + u.y));
                            let l = integrator.li(scene, ray, smp, &mut ts);
                            if l.is_valid_sample() {
                                px.add(l);
                            } else {
                                px.add(Rgb::BLACK);
                                if bad.fetch_add(1, Ordering::Relaxed) < BAD_SAMPLES_KEPT as u64 {
                                    if let Ok(mut v) = first_bad.lock() {
                                        v.push(BadSample { x, y, index: s });
                                    }
                                }
                            }
                        }
                    }
                    // counted once per band: a shared counter written per pixel would bounce
                    // its cache line between the cores
                    control.samples_done.fetch_add(this as u64 * pixels.len() as u64, Ordering::Relaxed);
                    rays.fetch_add(ts.rays, Ordering::Relaxed);
                },
            )
        });
        stats.spp += this;
        stats.samples += this as u64 * film.pixels.len() as u64;
        control.spp_done.store(stats.spp as u64, Ordering::Relaxed);
        // size the next pass to take about PASS_SECONDS (and to fit a time budget)
        let per_spp = tp.elapsed().as_secs_f64() / this as f64;
        let mut next = (PASS_SECONDS / per_spp.max(1e-9)).floor();
        if let Budget::Time(limit) = settings.budget {
            next = next.min(((limit - t0.elapsed().as_secs_f64()) / per_spp.max(1e-9)).floor());
        }
        pass_spp = next.clamp(1.0, 1024.0) as u32;
    }
    stats.seconds = t0.elapsed().as_secs_f64();
    stats.rays = rays.into_inner();
    stats.bad_samples = bad.into_inner();
    let mut fb = first_bad.into_inner().unwrap_or_default();
    fb.sort_by_key(|b| (b.index, b.y, b.x));
    stats.first_bad = fb;
    Ok(stats)
}
