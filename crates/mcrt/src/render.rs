//! The one render loop: progressive passes over the film, bands of rows in parallel,
//! a sample budget or a time budget, progress counters and cancellation.
//!
//! A pass adds the same number of samples to every pixel, so a render stopped between passes
//! (time budget, cancel) is a uniform-spp image; with adaptive sampling ([`adaptive`]) a
//! pass after the pilot advances every pixel to its count at the next level instead. Sample `s` of pixel `(x, y)` draws its
//! numbers from a stream keyed by `(seed, x, y, s)` alone and each pixel accumulates its
//! samples in index order, so the image does not depend on the number of threads, the band
//! order or how the samples were split into passes.
//!
//! A pass reads the film and writes its result to a second buffer of the same size, which
//! becomes the film when the pass is complete. The cancel flag is checked before every pixel,
//! so a cancelled render stops within one pixel's samples; the unfinished pass is dropped and
//! the film keeps the last whole pass (the copy costs no more than adding in place: every
//! pixel is read and written once per pass either way).
//!
//! A sample whose value is NaN, infinite or negative never reaches the film: it is counted
//! (its pixel gets a zero sample in its place) and the first few are reported, ordered by
//! (sample index, row, column), so the list is the same for any thread count and pass split.

pub mod adaptive;
mod splat;

use crate::error::{Error, Setting, Text};
use crate::film::{Film, PixelSums};
use crate::integrator::{Integrator, TraceStats};
use crate::math::{Ray, Rgb, Vec2};
use crate::sampling::{Sampler, SamplerKind, MAX_SPP};
use crate::scene::Scene;
use adaptive::Allocation;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Rows per parallel task (also of the AOV pass).
pub(crate) const ROWS_PER_TASK: usize = 4;
/// Target duration of one pass (bounds the latency of progress and cancellation).
const PASS_SECONDS: f64 = 0.25;
/// How many bad samples are remembered by position.
pub const BAD_SAMPLES_KEPT: usize = 8;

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
    /// Adaptive sampling after a uniform pilot of this many samples per pixel (even), or
    /// none: every pixel gets the same count ([`adaptive`]).
    pub adaptive: Option<u32>,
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

impl BadSample {
    /// The order of [`RenderStats::first_bad`]: sample index, then row, then column.
    fn key(&self) -> (u32, u32, u32) {
        (self.index, self.y, self.x)
    }
}

/// Adds `b` to the sorted list `list`, keeping only the first [`BAD_SAMPLES_KEPT`].
fn keep_first_bad(list: &mut Vec<BadSample>, b: BadSample) {
    let at = list.partition_point(|o| o.key() < b.key());
    if at < BAD_SAMPLES_KEPT {
        list.insert(at, b);
        list.truncate(BAD_SAMPLES_KEPT);
    }
}

/// What a film already holds when a render starts: its samples per pixel and the bad samples
/// found while taking them (`Default` for a new film).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Resume {
    pub spp: u32,
    pub bad_samples: u64,
    /// At most [`BAD_SAMPLES_KEPT`], in [`BadSample`] order.
    pub first_bad: Vec<BadSample>,
}

/// What a render did.
#[derive(Clone, Debug, Default)]
pub struct RenderStats {
    /// Samples per pixel in the film at the end.
    pub spp: u32,
    pub seconds: f64,
    /// Pixel samples taken in this run (whole passes only).
    pub samples: u64,
    /// Rays traced in this run (whole passes only).
    pub rays: u64,
    /// Bad samples in the film (those of the film it started from included).
    pub bad_samples: u64,
    /// The first bad samples in the film, by (sample index, row, column).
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
    /// The state to resume from after this render.
    pub fn resume(&self) -> Resume {
        Resume { spp: self.spp, bad_samples: self.bad_samples, first_bad: self.first_bad.clone() }
    }
}

/// Largest number of worker threads accepted.
pub const MAX_THREADS: usize = 1024;

/// The `threads` setting: 0 (one per core) up to [`MAX_THREADS`].
pub fn check_threads(n: usize) -> Result<(), Error> {
    if n > MAX_THREADS {
        return Err(Error::setting(Setting::Threads, format!("must be in 0..={MAX_THREADS} (0 = one per core), got {n}")));
    }
    Ok(())
}

/// Checks settings that depend on each other before any work is done.
pub fn validate(settings: &RenderSettings) -> Result<(), Error> {
    check_threads(settings.threads)?;
    if let Budget::Spp(n) = settings.budget {
        if n == 0 || n > MAX_SPP {
            return Err(Error::setting(Setting::Spp, format!("must be in 1..={MAX_SPP}, got {n}")));
        }
    }
    if let Budget::Time(t) = settings.budget {
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::setting(Setting::Time, format!("must be a positive number of seconds, got {t}")));
        }
    }
    if let Some(p) = settings.adaptive {
        if p < 2 || p % 2 != 0 || p > MAX_SPP {
            return Err(Error::setting(
                Setting::Adaptive,
                format!("the pilot must be an even number of samples per pixel in 2..={MAX_SPP}, got {p}"),
            ));
        }
        if settings.sampler == SamplerKind::Stratified {
            let reason = Text::new("needs a progressive sampler (not ").setting(Setting::Sampler, "stratified").then(")");
            return Err(Error::setting(Setting::Adaptive, reason));
        }
    }
    if settings.sampler == SamplerKind::Stratified {
        match settings.budget {
            Budget::Spp(n) => {
                let r = (n as f64).sqrt().round() as u32;
                if r * r != n {
                    return Err(Error::setting(
                        Setting::Spp,
                        format!("the stratified sampler needs a square number of samples (1, 4, 9, 16, …), got {n}"),
                    ));
                }
            }
            Budget::Time(_) => {
                let reason = Text::new("the stratified sampler needs a planned sample count; use ").setting(Setting::Spp, "N (a square)");
                return Err(Error::setting(Setting::Time, reason));
            }
        }
    }
    Ok(())
}

/// The number of samples per pixel the sampler plans for (a time budget plans for the most
/// accepted). The stratified sampler's strata depend on it.
pub fn planned_spp(budget: Budget) -> u32 {
    match budget {
        Budget::Spp(n) => n,
        Budget::Time(_) => MAX_SPP,
    }
}

/// The sampler of a render with these settings, as every pixel sample starts from it.
pub fn sampler_for(settings: &RenderSettings) -> Sampler {
    Sampler::new(settings.sampler, settings.seed, planned_spp(settings.budget))
}

/// Starts sample `s` of pixel `(x, y)` of the image (the crop window) and returns its camera
/// ray with the position it goes through on the full film. The sample's streams are keyed by
/// the pixel's place in the full film, so a crop is a window of the whole image (with the box
/// filter). A camera with a lens draws its aperture point from the two dimensions right
/// after the film position; the others draw nothing more. The render loop and
/// `--debug-sample` both start a sample here.
#[inline(always)]
pub fn camera_sample(scene: &Scene, smp: &mut Sampler, x: u32, y: u32, s: u32) -> (Vec2, Ray) {
    let (x, y) = (x + scene.crop_offset.0, y + scene.crop_offset.1);
    smp.start_pixel_sample(x, y, s);
    let u = smp.pixel_2d();
    let film = Vec2::new(x as f32 + u.x, y as f32 + u.y);
    let lens = if scene.camera.has_lens() { smp.lens_2d() } else { Vec2::ZERO };
    (film, scene.camera.generate_ray(film, lens))
}

/// The alpha of a sample, as Mitsuba's: 1 when its camera ray hits a surface or the scene
/// has a background (which every escaping ray sees), 0 otherwise.
#[inline]
pub(crate) fn alpha_of(scene: &Scene, at: &SampleAt) -> f64 {
    if scene.background.is_some() || scene.occluded(&at.ray) {
        1.0
    } else {
        0.0
    }
}

/// Memory a render of a `width × height` film needs beyond the scene, in bytes: the film and
/// the buffer a pass writes into, then the images made from the film (colour, variance and
/// count in `f32`) and the copy of them an image writer makes.
pub fn film_memory_bytes(width: u32, height: u32) -> u64 {
    let pixels = width as u64 * height as u64;
    let film = 2 * std::mem::size_of::<PixelSums>() as u64;
    let images = 2 * (3 + 3 + 1) * 4;
    pixels * (film + images)
}

/// The worker threads of a command: made once from the `threads` setting and lent to every
/// render and AOV pass the command runs.
pub struct Workers {
    pool: rayon::ThreadPool,
}

impl Workers {
    /// `threads` workers (0 = one per core).
    pub fn new(threads: usize) -> Result<Self, Error> {
        check_threads(threads)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::setting(Setting::Threads, format!("cannot start the worker threads: {e}")))?;
        Ok(Workers { pool })
    }

    /// How many threads there are.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }
}

impl std::fmt::Debug for Workers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Workers({})", self.threads())
    }
}

/// What one pass over the film computes: the per-pixel loop ([`run_pass`]) calls it for the
/// samples of every pixel, in sample index order, a band of rows at a time.
///
/// `Band` is the state of one band, made when a thread starts it and handed back with
/// [`Pass::end_band`] when the band is whole or stopped: counters, or (for a pass that
/// writes to neighbouring pixels) a buffer covering the band and its margin, merged in
/// `end_band` in band order by the caller's own means.
pub(crate) trait Pass: Sync {
    /// What the pass keeps per pixel.
    type Pixel: Send;
    type Band: Send;
    /// The state of a band of rows `rows`.
    fn start_band(&self, rows: std::ops::Range<u32>) -> Self::Band;
    /// The value pixel `index` (row-major) starts the pass from.
    fn start_pixel(&self, index: usize) -> Self::Pixel;
    /// One sample, `smp` at its stream after [`camera_sample`] drew the camera ray.
    fn sample(&self, band: &mut Self::Band, smp: &mut Sampler, px: &mut Self::Pixel, at: SampleAt);
    /// A band is over; `pixels` of its pixels got every sample (all of them unless cancelled).
    fn end_band(&self, band: Self::Band, pixels: usize);
}

/// Where one sample of a pass is: sample `index` of pixel `(x, y)`, through film position
/// `film` (of the full film), along camera ray `ray`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SampleAt {
    pub x: u32,
    pub y: u32,
    pub index: u32,
    pub film: Vec2,
    pub ray: Ray,
}

/// The samples a pass takes: `range` of every pixel of a film `width` pixels wide, from
/// the streams of `sampler`; or, with an allocation, the levels `range` of it (pixel `i`
/// takes its samples `alloc.count(i, range.start)..alloc.count(i, range.end)`).
pub(crate) struct Samples<'a> {
    pub sampler: &'a Sampler,
    pub width: usize,
    pub range: std::ops::Range<u32>,
    pub alloc: Option<&'a Allocation>,
}

/// The one per-pixel loop: takes `samples` of every pixel of `out` (row-major) through
/// `pass`, bands of [`ROWS_PER_TASK`] rows in parallel on `workers`, each pixel's samples in
/// index order. `cancel` is checked before every pixel; returns false when it stopped the
/// pass (some pixels of `out` then hold no result).
pub(crate) fn run_pass<P: Pass>(
    workers: &Workers,
    scene: &Scene,
    samples: Samples<'_>,
    cancel: &AtomicBool,
    pass: &P,
    out: &mut [P::Pixel],
) -> bool {
    let Samples { sampler, width, range, alloc } = samples;
    let stopped = AtomicBool::new(false);
    let band_len = ROWS_PER_TASK * width.max(1);
    workers.pool.install(|| {
        out.par_chunks_mut(band_len).enumerate().for_each_init(
            || sampler.clone(),
            |smp, (band, pixels)| {
                let base = band * band_len;
                let row0 = (band * ROWS_PER_TASK) as u32;
                let mut state = pass.start_band(row0..row0 + pixels.len().div_ceil(width.max(1)) as u32);
                let mut done = 0;
                for (k, dst) in pixels.iter_mut().enumerate() {
                    if cancel.load(Ordering::Relaxed) {
                        stopped.store(true, Ordering::Relaxed);
                        break;
                    }
                    let (x, y) = (((base + k) % width) as u32, ((base + k) / width) as u32);
                    let mut px = pass.start_pixel(base + k);
                    let indices = match alloc {
                        Some(a) => a.count(base + k, range.start)..a.count(base + k, range.end),
                        None => range.clone(),
                    };
                    for index in indices {
                        let (film, ray) = camera_sample(scene, smp, x, y, index);
                        pass.sample(&mut state, smp, &mut px, SampleAt { x, y, index, film, ray });
                    }
                    *dst = px;
                    done += 1;
                }
                pass.end_band(state, done);
            },
        )
    });
    !stopped.into_inner()
}

/// The colour pass: adds samples to the film's sums, read from `film` and written to the
/// pass's buffer; bad samples are counted and replaced by zero.
struct ColourPass<'a> {
    scene: &'a Scene,
    integrator: &'a Integrator,
    film: &'a [PixelSums],
    /// Samples per pixel of the pass.
    this: u32,
    control: &'a RenderControl,
    rays: AtomicU64,
    bad: AtomicU64,
    first_bad: Mutex<Vec<BadSample>>,
}

/// What a band of the colour pass counts.
#[derive(Default)]
pub(crate) struct ColourBand {
    ts: TraceStats,
    bad: u64,
    first_bad: Vec<BadSample>,
}

impl Pass for ColourPass<'_> {
    type Pixel = PixelSums;
    type Band = ColourBand;

    fn start_band(&self, _: std::ops::Range<u32>) -> ColourBand {
        ColourBand::default()
    }

    #[inline(always)]
    fn start_pixel(&self, index: usize) -> PixelSums {
        self.film[index]
    }

    #[inline(always)]
    fn sample(&self, band: &mut ColourBand, smp: &mut Sampler, px: &mut PixelSums, at: SampleAt) {
        let l = self.integrator.li(self.scene, at.ray, smp, &mut band.ts);
        if l.is_valid_sample() {
            px.add(l);
        } else {
            px.add(Rgb::BLACK);
            band.bad += 1;
            keep_first_bad(&mut band.first_bad, BadSample { x: at.x, y: at.y, index: at.index });
        }
        if self.scene.alpha {
            px.alpha += alpha_of(self.scene, &at);
        }
    }

    fn end_band(&self, band: ColourBand, pixels: usize) {
        // counted once per band: a shared counter written per pixel would bounce its cache
        // line between the cores
        self.control.samples_done.fetch_add(self.this as u64 * pixels as u64, Ordering::Relaxed);
        self.rays.fetch_add(band.ts.rays, Ordering::Relaxed);
        if band.bad > 0 {
            self.bad.fetch_add(band.bad, Ordering::Relaxed);
            if let Ok(mut v) = self.first_bad.lock() {
                for b in band.first_bad {
                    keep_first_bad(&mut v, b);
                }
            }
        }
    }
}

/// Renders into `film`, which already holds `start_spp` samples per pixel (0 for a new render),
/// on worker threads of its own (`settings.threads` of them).
pub fn render(
    scene: &Scene,
    integrator: &Integrator,
    settings: &RenderSettings,
    film: &mut Film,
    start_spp: u32,
    control: &RenderControl,
) -> Result<RenderStats, Error> {
    validate(settings)?;
    let from = Resume { spp: start_spp, ..Default::default() };
    render_with(&Workers::new(settings.threads)?, scene, integrator, settings, film, &from, control, &mut |_, _| {})
}

/// Renders into `film`, which holds what `from` says, on `workers` (`settings.threads` is
/// not read), calling `after_pass` after every whole pass with the film (`stats.spp`
/// samples in every pixel, or on average under adaptive sampling) and the totals so far. The time spent in
/// `after_pass` counts against a time budget.
#[allow(clippy::too_many_arguments)]
pub fn render_with(
    workers: &Workers,
    scene: &Scene,
    integrator: &Integrator,
    settings: &RenderSettings,
    film: &mut Film,
    from: &Resume,
    control: &RenderControl,
    after_pass: &mut dyn FnMut(&Film, &RenderStats),
) -> Result<RenderStats, Error> {
    validate(settings)?;
    let width = film.width as usize;
    if film.pixels.len() != width * film.height as usize {
        return Err(Error::Invalid(format!("film: {} pixels for {}x{}", film.pixels.len(), film.width, film.height)));
    }
    if settings.adaptive.is_some() {
        if !scene.filter.is_box() {
            return Err(Error::setting(Setting::Adaptive, crate::film::filter::ADAPTIVE_NEEDS_BOX));
        }
        if from.spp > 0 {
            return Err(Error::setting(Setting::Adaptive, "cannot continue a film (its pilot is not kept); start a new render"));
        }
    }
    let planned = planned_spp(settings.budget);
    let sampler = sampler_for(settings);
    // adaptive sampling: the pilot's size, the film after its first half, then the allocation
    let pilot = settings.adaptive.unwrap_or(0);
    let mut half: Vec<adaptive::FirstHalf> = Vec::new();
    let mut alloc: Option<Allocation> = None;
    let t0 = Instant::now();
    let mut stats = RenderStats { spp: from.spp, bad_samples: from.bad_samples, first_bad: from.first_bad.clone(), ..Default::default() };
    let mut pass_spp = 1u32;
    // the buffer a pass writes into; it becomes the film when the pass is whole
    let mut next_film: Vec<PixelSums> = Vec::new();
    control.spp_done.store(from.spp as u64, Ordering::Relaxed);
    loop {
        // a render that is done is not cancelled, whenever the flag was set
        let remaining = planned.saturating_sub(stats.spp);
        if remaining == 0 {
            break;
        }
        if let Budget::Time(limit) = settings.budget {
            if t0.elapsed().as_secs_f64() >= limit {
                break;
            }
        }
        if control.cancel.load(Ordering::Relaxed) {
            stats.cancelled = true;
            break;
        }
        if next_film.len() != film.pixels.len() && scene.filter.is_box() {
            next_film = vec![PixelSums::default(); film.pixels.len()];
        }
        // a splatting pass takes one sample per pixel, so that the film's sums do not depend
        // on how a render was split into passes (render/splat.rs)
        let mut this = if scene.filter.is_box() { pass_spp.min(remaining) } else { 1 };
        // (the pilot's passes end at its half and at its end)
        for edge in [pilot / 2, pilot] {
            if stats.spp < edge {
                this = this.min(edge - stats.spp);
                break;
            }
        }
        let first = stats.spp;
        let tp = Instant::now();
        // sample indices, or after the pilot the levels of the allocation
        let range = if alloc.is_some() { first - pilot..first - pilot + this } else { first..first + this };
        let samples = Samples { sampler: &sampler, width, range: range.clone(), alloc: alloc.as_ref() };
        let (rays, bad, first_bad) = if scene.filter.is_box() {
            let pass = ColourPass {
                scene,
                integrator,
                film: &film.pixels,
                this,
                control,
                rays: AtomicU64::new(0),
                bad: AtomicU64::new(0),
                first_bad: Mutex::new(Vec::new()),
            };
            if !run_pass(workers, scene, samples, &control.cancel, &pass, &mut next_film) {
                // some pixels did not get this pass: drop it, the film keeps the last whole pass
                stats.cancelled = true;
                break;
            }
            let counts = (pass.rays.into_inner(), pass.bad.into_inner(), pass.first_bad.into_inner().unwrap_or_default());
            std::mem::swap(&mut film.pixels, &mut next_film);
            counts
        } else {
            let Some((pixels, rays, bad, first_bad)) = splat::run(workers, scene, integrator, samples, control, &film.pixels) else {
                stats.cancelled = true;
                break;
            };
            film.pixels = pixels;
            (rays, bad, first_bad)
        };
        let pass_seconds = tp.elapsed().as_secs_f64();
        // (before a pilot's end makes the allocation, which the next pass takes from)
        stats.samples += match &alloc {
            Some(a) => a.samples(range),
            None => this as u64 * film.pixels.len() as u64,
        };
        stats.spp += this;
        if pilot > 0 && alloc.is_none() {
            if stats.spp == pilot / 2 {
                half = adaptive::FirstHalf::of(&film.pixels);
            } else if stats.spp == pilot {
                alloc = Some(Allocation::from_pilot(width, &half, &film.pixels, pilot));
                half = Vec::new();
            }
        }

        stats.rays += rays;
        stats.bad_samples += bad;
        for b in first_bad {
            keep_first_bad(&mut stats.first_bad, b);
        }
        control.spp_done.store(stats.spp as u64, Ordering::Relaxed);
        stats.seconds = t0.elapsed().as_secs_f64();
        after_pass(film, &stats);
        // size the next pass to take about PASS_SECONDS (and to fit a time budget)
        let per_spp = pass_seconds / this as f64;
        let mut next = (PASS_SECONDS / per_spp.max(1e-9)).floor();
        if let Budget::Time(limit) = settings.budget {
            next = next.min(((limit - t0.elapsed().as_secs_f64()) / per_spp.max(1e-9)).floor());
        }
        pass_spp = next.clamp(1.0, 1024.0) as u32;
    }
    stats.seconds = t0.elapsed().as_secs_f64();
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_bad_keeps_the_smallest_in_order() {
        let mut v = Vec::new();
        for i in (0..20u32).rev() {
            keep_first_bad(&mut v, BadSample { x: i % 3, y: i % 5, index: i / 4 });
        }
        assert_eq!(v.len(), BAD_SAMPLES_KEPT);
        assert!(v.windows(2).all(|w| w[0].key() < w[1].key()), "{v:?}");
        assert_eq!(v[0], BadSample { x: 0, y: 0, index: 0 });
    }

    /// Records each pixel's samples (index and first number drawn) and counts pixels per band.
    struct Record(AtomicU64);

    impl Pass for Record {
        type Pixel = Vec<(u32, u32)>;
        type Band = ();
        fn start_band(&self, _: std::ops::Range<u32>) {}
        fn start_pixel(&self, _: usize) -> Vec<(u32, u32)> {
            Vec::new()
        }
        fn sample(&self, _: &mut (), smp: &mut Sampler, px: &mut Vec<(u32, u32)>, at: SampleAt) {
            px.push((at.index, smp.get_1d(crate::sampling::sampler::Dim::Roulette).to_bits()));
        }
        fn end_band(&self, _: (), pixels: usize) {
            self.0.fetch_add(pixels as u64, Ordering::Relaxed);
        }
    }

    #[test]
    fn the_pixel_loop_does_not_depend_on_the_threads_and_stops_at_cancel() {
        let scene = crate::scene::load_scene_with(
            &crate::scene::SceneSource::resolve("cornell").unwrap(),
            &crate::scene::LoadOptions { film_size: Some((7, 9)), ..Default::default() },
        )
        .unwrap();
        let sampler = Sampler::new(SamplerKind::Independent, 3, MAX_SPP);
        let run = |threads: usize, cancel: bool| {
            let pass = Record(AtomicU64::new(0));
            let mut out = vec![Vec::new(); 63];
            let samples = Samples { sampler: &sampler, width: 7, range: 2..5, alloc: None };
            let whole = run_pass(&Workers::new(threads).unwrap(), &scene, samples, &AtomicBool::new(cancel), &pass, &mut out);
            (whole, pass.0.into_inner(), out)
        };
        let (whole, pixels, one) = run(1, false);
        assert!(whole);
        assert_eq!(pixels, 63);
        assert!(one.iter().all(|p| p.iter().map(|s| s.0).eq(2..5)), "{one:?}");
        assert_ne!(one[0], one[1], "pixels draw from streams of their own");
        assert_eq!(run(3, false).2, one);
        let (whole, pixels, out) = run(2, true);
        assert!(!whole);
        assert_eq!(pixels, 0);
        assert!(out.iter().all(Vec::is_empty));
    }

    #[test]
    fn film_memory_counts_both_buffers() {
        assert_eq!(film_memory_bytes(1, 1), 2 * 104 + 56);
        assert!(film_memory_bytes(16384, 16384) > 40_000_000_000);
    }
}
