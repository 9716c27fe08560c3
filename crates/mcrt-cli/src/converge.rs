//! `mcrt converge`: how one estimator's error falls as it takes more samples. One film is
//! rendered progressively (each step adds samples to the film of the step before), and at
//! every step the image is compared with a reference: spp, seconds, RMSE and relMSE go to
//! `convergence.csv`, log-log charts to `convergence.svg`, and the least-squares slope of
//! ln RMSE against ln spp is printed (−1/2 for an unbiased estimator with independent samples,
//! flatter once a bias dominates).
//!
//! The progressive renders, the reference and the list parsing are shared with `mcrt study`.

use crate::args::{self, open_scene, parse_sampler, resolve_spec};
use crate::plot::{self, Curve, Panel, Stroke, PALETTE};
use anyhow::Result;
use clap::Args;
use mcrt::film::Film;
use mcrt::image::metrics::{compare, first_non_finite, Crop, Metrics, RELMSE_EPS};
use mcrt::image::{read_exr_channels, read_pfm};
use mcrt::integrator::Integrator;
use mcrt::render::{render_with, validate, Budget, RenderControl, RenderSettings, Resume, Workers};
use mcrt::sampling::SamplerKind;
use mcrt::sampling::MAX_SPP;
use mcrt::{Error, Scene};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct ConvergeArgs {
    /// A scene file (.toml, or Mitsuba .xml) or the name of a built-in scene (see `mcrt scenes`).
    pub scene: String,
    /// Integrator and options, `name:key=value,…`, as for `mcrt render` (default: the scene's).
    #[arg(short = 'i', long = "integrator", value_name = "SPEC")]
    pub integrator: Option<String>,
    /// The image the error is measured against (.exr or .pfm, of the scene's size or --size), e.g. a long
    /// render or an `mcrt merge` of several seeds. Required.
    #[arg(long, value_name = "REF.exr")]
    pub reference: Option<PathBuf>,
    #[arg(long, value_name = "WxH", value_parser = args::parse_size, allow_hyphen_values = true, help = args::SIZE_HELP)]
    pub size: Option<(u32, u32)>,
    #[command(flatten)]
    pub xml: args::XmlArgs,
    /// Total samples per pixel at each step, e.g. 1,2,4,8; an increasing list renders one
    /// film progressively.
    #[arg(long, value_name = "N1,N2,…", conflicts_with = "time")]
    pub spp: Option<String>,
    /// Total seconds of rendering at each step instead, increasing, e.g. 0.5,1,2,4 (whole
    /// passes: a step ends at the first pass boundary after its time).
    #[arg(long, value_name = "T1,T2,…")]
    pub time: Option<String>,
    /// Folder for convergence.csv and convergence.svg (made if it does not exist; its parent
    /// must).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Seed of the random number streams (use one the reference was not rendered with).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long, help = args::sampler_help("(default: the scene's). A stratified film cannot grow, so each step is then a render of its own (needs square spp, and --spp)"))]
    pub sampler: Option<String>,
    /// Measure only the pixels of columns x..x+w and rows y..y+h (row 0 at the top), as
    /// `mcrt compare --crop` does; e.g. to leave out a light seen directly, whose edge pixels
    /// would otherwise dominate the RMSE.
    #[arg(long, value_name = "x,y,w,h")]
    pub crop: Option<String>,
    /// Print only the slope line.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    #[arg(long, value_name = "PILOT", num_args = 0..=1, default_missing_value = "32", help = args::ADAPTIVE_HELP)]
    pub adaptive: Option<u32>,
}

/// The files `converge` writes into its folder.
const CONVERGE_FILES: [&str; 2] = ["convergence.csv", "convergence.svg"];

// ---------------------------------------------------------------------------------------
// Shared with `mcrt study`

/// Threads, seed, sampler and adaptive sampling: what every render of a run shares.
#[derive(Clone, Copy, Debug)]
pub struct Base {
    pub threads: usize,
    pub seed: u64,
    pub sampler: SamplerKind,
    /// The pilot of adaptive sampling, if any.
    pub adaptive: Option<u32>,
}

impl Base {
    pub fn settings(&self, budget: Budget) -> RenderSettings {
        RenderSettings { budget, threads: self.threads, seed: self.seed, sampler: self.sampler, adaptive: self.adaptive }
    }

    /// Whether one film can take a run's steps one after the other: not with the stratified
    /// sampler (its strata need the planned count) nor with adaptive sampling (a film
    /// cannot go on past its pilot's allocation).
    fn grows(&self) -> bool {
        self.sampler.is_progressive() && self.adaptive.is_none()
    }
}

/// The points at which a progressive render is measured: total spp, or total seconds.
#[derive(Clone, Debug, PartialEq)]
pub enum Steps {
    Spp(Vec<u32>),
    Time(Vec<f64>),
}

impl Steps {
    pub fn len(&self) -> usize {
        match self {
            Steps::Spp(v) => v.len(),
            Steps::Time(v) => v.len(),
        }
    }

    /// Checks every render the steps imply before any is started (threads, square spp for
    /// the stratified sampler, no time budget with it).
    pub fn validate(&self, base: &Base) -> Result<(), Error> {
        match self {
            Steps::Spp(v) => v.iter().try_for_each(|&n| validate(&base.settings(Budget::Spp(n)))),
            Steps::Time(v) => v.iter().try_for_each(|&t| validate(&base.settings(Budget::Time(t)))),
        }
    }
}

/// Parses `--spp N1,N2,…`: whole numbers in 1..=MAX_SPP, at least two different ones (a
/// slope needs two points). Any order is accepted; a step below the one before it is
/// rendered from scratch.
pub fn parse_spp_list(text: &str) -> Result<Vec<u32>, Error> {
    let bad = |m: String| Error::Invalid(format!("--spp: {m}"));
    let mut out = Vec::new();
    for item in text.split(',').map(str::trim) {
        if item.is_empty() {
            return Err(bad(format!("`{text}`: empty item; expected whole numbers separated by commas, e.g. 1,2,4,8")));
        }
        let n: u64 = item.parse().map_err(|_| bad(format!("`{item}`: expected a whole number of samples per pixel")))?;
        if n == 0 || n > MAX_SPP as u64 {
            return Err(bad(format!("{item}: must be in 1..={MAX_SPP}")));
        }
        out.push(n as u32);
    }
    let mut distinct = out.clone();
    distinct.sort_unstable();
    distinct.dedup();
    if distinct.len() < 2 {
        return Err(bad(format!("`{text}`: needs at least two different values to measure a slope")));
    }
    Ok(out)
}

/// Parses `--time T1,T2,…`: positive seconds, strictly increasing, at least two.
pub fn parse_time_list(text: &str) -> Result<Vec<f64>, Error> {
    let bad = |m: String| Error::Invalid(format!("--time: {m}"));
    let mut out: Vec<f64> = Vec::new();
    for item in text.split(',').map(str::trim) {
        if item.is_empty() {
            return Err(bad(format!("`{text}`: empty item; expected seconds separated by commas, e.g. 0.5,1,2,4")));
        }
        let t: f64 = item.parse().map_err(|_| bad(format!("`{item}`: expected a number of seconds")))?;
        if !(t.is_finite() && t > 0.0) {
            return Err(bad(format!("{item}: must be a positive number of seconds")));
        }
        if let Some(&prev) = out.last() {
            if t <= prev {
                return Err(bad(format!("{item} after {prev}: the times must increase (each is the total time of one growing render)")));
            }
        }
        out.push(t);
    }
    if out.len() < 2 {
        return Err(bad(format!("`{text}`: needs at least two times to measure a slope")));
    }
    Ok(out)
}

/// The reference image: colour and, when the file has it (renders' EXR files do), the
/// variance of each pixel's mean.
pub struct Reference {
    pub path: PathBuf,
    pub width: u32,
    pub rgb: Vec<f32>,
    pub var: Option<Vec<f32>>,
    /// The pixels that are compared (the whole image unless cropped).
    pub crop: Crop,
}

/// What the reference's own noise adds to a measured error, on average: an image and a
/// reference with independent noise have `E[MSE] = (true MSE) + (1/K) Σ v_ref`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floor {
    pub mse: f64,
    pub relmse: f64,
}

impl Reference {
    /// Reads `path` (.exr with `R, G, B` and optionally `variance.R/G/B`, or .pfm) and
    /// checks that it is `width × height` and finite.
    pub fn load(path: &Path, width: u32, height: u32) -> Result<Self, Error> {
        let io = |reason: String| Error::Io { path: path.display().to_string(), reason };
        let ext = path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
        let (w, h, rgb, var) = match ext.as_deref() {
            Some("exr") => {
                let ch = read_exr_channels(path)?;
                let rgb = ch.interleaved_rgb(path, "")?;
                let var = ch.interleaved_rgb(path, "variance.").ok();
                (ch.width, ch.height, rgb, var)
            }
            Some("pfm") => {
                let (w, h, rgb) = read_pfm(path)?;
                (w, h, rgb, None)
            }
            _ => return Err(io("unknown image extension; a reference is an .exr or .pfm file".into())),
        };
        if (w, h) != (width, height) {
            return Err(io(format!("size: {w}x{h}, but the scene renders {width}x{height}")));
        }
        if let Some((x, y, c, v)) = first_non_finite(&rgb, w) {
            return Err(io(format!("channel `{c}`: pixel ({x},{y}): {v} is not a finite number")));
        }
        // a variance layer that is not usable is ignored rather than refused: it only feeds
        // the estimate of the reference's noise
        let var = var.filter(|v| v.iter().all(|x| x.is_finite() && *x >= 0.0));
        Ok(Reference { path: path.to_path_buf(), width, rgb, var, crop: Crop::full(width, height) })
    }

    /// A reference made from a film rendered in this run.
    pub fn from_film(path: PathBuf, film: &Film) -> Self {
        let crop = Crop::full(film.width, film.height);
        Reference { path, width: film.width, rgb: film.mean_rgb(), var: Some(film.variance_rgb()), crop }
    }

    /// The metrics of `image` against this reference, over its crop.
    pub fn measure(&self, image: &[f32]) -> Metrics {
        compare(image, &self.rgb, self.width, self.crop)
    }

    /// The average error the reference's own noise adds to the MSE and to the relMSE
    /// (`(1/K) Σ v` and `(1/K) Σ v / (R² + ε)`), when its variance is known.
    pub fn floor(&self) -> Option<Floor> {
        let var = self.var.as_ref()?;
        let k = 3.0 * self.crop.pixels() as f64;
        let values = || self.crop.indices(self.width).flat_map(|p| 3 * p..3 * p + 3);
        let mse = values().map(|i| var[i] as f64).sum::<f64>() / k;
        // a noise of variance v on R adds about v / (R² + ε) to a relMSE term
        let relmse = values().map(|i| var[i] as f64 / ((self.rgb[i] as f64).powi(2) + RELMSE_EPS)).sum::<f64>() / k;
        Some(Floor { mse, relmse })
    }
}

/// One measured step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// Samples per pixel in the film.
    pub spp: u32,
    /// Seconds spent rendering this film (the sum of its render calls; measuring is not
    /// counted).
    pub seconds: f64,
    pub rmse: f64,
    pub relmse: f64,
}

/// A finished progressive render: its steps and its last film.
pub struct Progressive {
    pub steps: Vec<Step>,
    pub film: Film,
    /// Seconds, rays, pixel samples and bad samples of the last film.
    pub seconds: f64,
    pub rays: u64,
    pub samples: u64,
    pub bad_samples: u64,
}

impl Progressive {
    pub fn rays_per_sample(&self) -> f64 {
        self.rays as f64 / self.samples.max(1) as f64
    }
}

/// Renders `steps` into one film, measuring it against `reference` after each; `report` is
/// called with each step as it is measured. The film grows from step to step when it can
/// (a progressive sampler, spp not below the film's); otherwise the step starts a new film.
/// Samples depend only on (seed, pixel, index), so either way the image of a step is the one
/// a single render of that many spp gives.
pub fn run_steps(
    workers: &Workers,
    scene: &Scene,
    integrator: &Integrator,
    base: &Base,
    steps: &Steps,
    reference: &Reference,
    mut report: impl FnMut(&Step),
) -> Result<Progressive, Error> {
    let mut run = Progressive {
        steps: Vec::with_capacity(steps.len()),
        film: Film::new(scene.width, scene.height),
        seconds: 0.0,
        rays: 0,
        samples: 0,
        bad_samples: 0,
    };
    let mut spp = 0u32;
    let control = RenderControl::default();
    let grows = base.grows();
    let go = |run: &mut Progressive, spp: &mut u32, budget: Budget| -> Result<(), Error> {
        let from = Resume { spp: *spp, ..Resume::default() };
        let stats = render_with(workers, scene, integrator, &base.settings(budget), &mut run.film, &from, &control, &mut |_, _| {})?;
        *spp = stats.spp;
        run.seconds += stats.seconds;
        run.rays += stats.rays;
        run.samples += stats.samples;
        run.bad_samples += stats.bad_samples;
        Ok(())
    };
    let count = steps.len();
    for k in 0..count {
        match steps {
            Steps::Spp(list) => {
                let n = list[k];
                if !grows || n < spp {
                    run.film = Film::new(scene.width, scene.height);
                    (spp, run.seconds, run.rays, run.samples, run.bad_samples) = (0, 0.0, 0, 0, 0);
                }
                if n > spp {
                    go(&mut run, &mut spp, Budget::Spp(n))?;
                }
            }
            Steps::Time(list) if !grows => {
                run.film = Film::new(scene.width, scene.height);
                (spp, run.seconds, run.rays, run.samples, run.bad_samples) = (0, 0.0, 0, 0, 0);
                go(&mut run, &mut spp, Budget::Time(list[k]))?;
            }
            Steps::Time(list) => {
                let left = list[k] - run.seconds;
                if left > 0.0 {
                    go(&mut run, &mut spp, Budget::Time(left))?;
                }
            }
        }
        let m = reference.measure(&run.film.mean_rgb());
        let step = Step { spp, seconds: run.seconds, rmse: m.rmse, relmse: m.relmse };
        report(&step);
        run.steps.push(step);
    }
    Ok(run)
}

/// The least-squares slope of ln y against ln x over the points with positive x and y;
/// `None` unless there are two different x.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let p: Vec<(f64, f64)> = points.iter().filter(|(x, y)| *x > 0.0 && *y > 0.0).map(|(x, y)| (x.ln(), y.ln())).collect();
    let n = p.len() as f64;
    if p.len() < 2 {
        return None;
    }
    let mx = p.iter().map(|q| q.0).sum::<f64>() / n;
    let my = p.iter().map(|q| q.1).sum::<f64>() / n;
    let sxx: f64 = p.iter().map(|q| (q.0 - mx) * (q.0 - mx)).sum();
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    if sxx <= 1e-12 {
        return None;
    }
    Some(sxy / sxx)
}

/// The line `y = y0 · (x / x0)^slope` from `x0` to `x1`, for guides and fits on log axes.
pub fn power_line(x0: f64, y0: f64, x1: f64, slope: f64) -> Vec<(f64, f64)> {
    vec![(x0, y0), (x1, y0 * (x1 / x0).powf(slope))]
}

/// The geometric mean of the y of the points, and of their x: the point a fit passes through.
fn fit_anchor(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let p: Vec<&(f64, f64)> = points.iter().filter(|(x, y)| *x > 0.0 && *y > 0.0).collect();
    if p.is_empty() {
        return None;
    }
    let n = p.len() as f64;
    Some(((p.iter().map(|q| q.0.ln()).sum::<f64>() / n).exp(), (p.iter().map(|q| q.1.ln()).sum::<f64>() / n).exp()))
}

/// Writes a number for a CSV file or a table: six significant digits.
pub fn sci(v: f64) -> String {
    format!("{v:.6e}")
}

// ---------------------------------------------------------------------------------------

pub fn run(a: ConvergeArgs) -> Result<()> {
    // flags first, then the output folder, then the scene and the reference: nothing is
    // rendered or written unless everything is right
    let steps = match (&a.spp, &a.time) {
        (Some(s), None) => Steps::Spp(parse_spp_list(s)?),
        (None, Some(t)) => Steps::Time(parse_time_list(t)?),
        _ => return Err(Error::Invalid("--spp or --time: give one list of steps, e.g. --spp 1,2,4,8,16".into()).into()),
    };
    let Some(ref_path) = a.reference.clone() else {
        return Err(Error::Invalid(
            "--reference: required: converge measures the error against a reference image (make one with `mcrt render SCENE --spp 4096 --seed 1 -o ref.exr` or `mcrt merge`, or use `mcrt study`, which renders one)".into(),
        )
        .into());
    };
    let crop_arg = a.crop.as_deref().map(|t| Crop::parse(t).map_err(|e| Error::Invalid(format!("--crop: {e}")))).transpose()?;
    plot::check_out_dir("--out", &a.out, &CONVERGE_FILES)?;
    let scene = open_scene(&a.scene, a.size, &a.xml)?;
    let spec = resolve_spec(&scene, a.integrator.as_deref())?;
    let integrator = Integrator::from_spec(&spec)?;
    let base = Base {
        threads: a.threads,
        seed: a.seed,
        sampler: parse_sampler(scene.sampler, a.sampler.as_deref())?,
        adaptive: a.adaptive.or(scene.adaptive),
    };
    steps.validate(&base)?;
    let workers = Workers::new(base.threads)?;
    let crop = match &crop_arg {
        Some(c) => {
            c.check(scene.width, scene.height)
                .map_err(|e| Error::Invalid(format!("--crop: {e} (of the scene's {}x{})", scene.width, scene.height)))?;
            *c
        }
        None => Crop::full(scene.width, scene.height),
    };
    let mut reference = Reference::load(&ref_path, scene.width, scene.height)?;
    reference.crop = crop;

    let label = spec.text();
    if !a.quiet {
        let region = if crop == Crop::full(scene.width, scene.height) {
            format!("all of {}x{}", scene.width, scene.height)
        } else {
            format!("crop {}x{} at ({},{}) of {}x{}", crop.w, crop.h, crop.x, crop.y, scene.width, scene.height)
        };
        println!("converge {}: {label} against {} ({region}), {} steps, seed {}", scene.name, ref_path.display(), steps.len(), a.seed);
        println!("{:>9} {:>10} {:>13} {:>13}", "spp", "seconds", "rmse", "relmse");
    }
    let quiet = a.quiet;
    let run = run_steps(&workers, &scene, &integrator, &base, &steps, &reference, |s| {
        if !quiet {
            println!("{:>9} {:>10.3} {:>13.6e} {:>13.6e}", s.spp, s.seconds, s.rmse, s.relmse);
        }
    })?;

    let pts: Vec<(f64, f64)> = run.steps.iter().map(|s| (s.spp as f64, s.rmse)).collect();
    let slope = loglog_slope(&pts);
    // the last half of the steps, by spp: where a bias shows as a flattening
    let mut by_spp = pts.clone();
    by_spp.sort_by(|p, q| p.0.total_cmp(&q.0));
    by_spp.dedup_by(|p, q| p.0 == q.0);
    let tail = (by_spp.len() >= 4).then(|| &by_spp[by_spp.len() / 2..]);
    let tail_slope = tail.and_then(loglog_slope);

    let mut csv = String::from("spp,seconds,rmse,relmse\n");
    for s in &run.steps {
        let _ = writeln!(csv, "{},{:.6},{},{}", s.spp, s.seconds, sci(s.rmse), sci(s.relmse));
    }
    let floor = reference.floor();
    let svg = converge_svg(&scene.name, &label, &run.steps, slope, floor)
        .map_err(|e| Error::Io { path: a.out.join("convergence.svg").display().to_string(), reason: e })?;
    plot::create_out_dir(&a.out)?;
    let (csv_path, svg_path) = (a.out.join(CONVERGE_FILES[0]), a.out.join(CONVERGE_FILES[1]));
    plot::write_file(&csv_path, csv.as_bytes())?;
    plot::write_file(&svg_path, svg.as_bytes())?;

    match slope {
        Some(s) => println!("slope: {s:.2}"),
        None => println!("slope: n/a (the steps reached fewer than two different spp)"),
    }
    if !a.quiet {
        if let (Some(t), Some(ts)) = (tail, tail_slope) {
            println!("slope of the last {} steps: {ts:.2} (spp {}..{})", t.len(), t[0].0, t[t.len() - 1].0);
        }
        println!("  (least squares of ln RMSE on ln spp; -0.50 for an unbiased estimator, flatter where a bias or the reference's noise dominates)");
        if let Some(f) = floor {
            println!("reference noise: adds about {:.3e} to the MSE (rmse {:.3e}), from its variance layer", f.mse, f.mse.sqrt());
        }
        if run.bad_samples > 0 {
            println!("warning: {} samples were NaN, infinite or negative and counted as 0", run.bad_samples);
        }
        println!("-> {}, {}", csv_path.display(), svg_path.display());
    }
    Ok(())
}

/// Four log-log panels: RMSE and relMSE, against spp and against seconds.
fn converge_svg(scene: &str, label: &str, steps: &[Step], slope: Option<f64>, floor: Option<Floor>) -> Result<String, String> {
    let grey = PALETTE[9];
    let measured = |pts: Vec<(f64, f64)>| Curve { label: "measured".into(), colour: PALETTE[0], stroke: Stroke::Measured, points: pts };
    let guide = |pts: &[(f64, f64)], s: f64, text: &str| -> Option<Curve> {
        let first = pts.iter().copied().filter(|p| p.0 > 0.0 && p.1 > 0.0).min_by(|p, q| p.0.total_cmp(&q.0))?;
        let last = pts.iter().map(|p| p.0).fold(0.0f64, f64::max);
        Some(Curve { label: text.into(), colour: grey, stroke: Stroke::Dashed, points: power_line(first.0, first.1, last, s) })
    };
    let flat = |pts: &[(f64, f64)], y: f64, text: &str| -> Curve {
        let lo = pts.iter().map(|p| p.0).filter(|x| *x > 0.0).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(|p| p.0).fold(0.0f64, f64::max);
        Curve { label: text.into(), colour: PALETTE[1], stroke: Stroke::Dashed, points: vec![(lo, y), (hi, y)] }
    };
    let rmse_spp: Vec<(f64, f64)> = steps.iter().map(|s| (s.spp as f64, s.rmse)).collect();
    let rmse_sec: Vec<(f64, f64)> = steps.iter().map(|s| (s.seconds, s.rmse)).collect();
    let rel_spp: Vec<(f64, f64)> = steps.iter().map(|s| (s.spp as f64, s.relmse)).collect();
    let rel_sec: Vec<(f64, f64)> = steps.iter().map(|s| (s.seconds, s.relmse)).collect();

    let mut p1 = vec![measured(rmse_spp.clone())];
    if let (Some(s), Some((gx, gy))) = (slope, fit_anchor(&rmse_spp)) {
        let lo = rmse_spp.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let hi = rmse_spp.iter().map(|p| p.0).fold(0.0f64, f64::max);
        let y_lo = gy * (lo / gx).powf(s);
        p1.push(Curve {
            label: format!("fit: slope {s:.2}"),
            colour: PALETTE[2],
            stroke: Stroke::Fit,
            points: power_line(lo, y_lo, hi, s),
        });
    }
    p1.extend(guide(&rmse_spp, -0.5, "slope -1/2"));
    let mut p2 = vec![measured(rmse_sec.clone())];
    p2.extend(guide(&rmse_sec, -0.5, "slope -1/2"));
    let mut p3 = vec![measured(rel_spp.clone())];
    p3.extend(guide(&rel_spp, -1.0, "slope -1"));
    let mut p4 = vec![measured(rel_sec.clone())];
    p4.extend(guide(&rel_sec, -1.0, "slope -1"));
    if let Some(f) = floor {
        p1.push(flat(&rmse_spp, f.mse.sqrt(), "reference noise"));
        p2.push(flat(&rmse_sec, f.mse.sqrt(), "reference noise"));
        p3.push(flat(&rel_spp, f.relmse, "reference noise"));
        p4.push(flat(&rel_sec, f.relmse, "reference noise"));
    }
    let panel =
        |title: &str, x: &str, y: &str, curves: Vec<Curve>| Panel { title: title.into(), x_desc: x.into(), y_desc: y.into(), curves };
    let panels = [
        panel("RMSE against spp", "samples per pixel", "RMSE", p1),
        panel("RMSE against time", "seconds", "RMSE", p2),
        panel("relMSE against spp", "samples per pixel", "relMSE", p3),
        panel("relMSE against time", "seconds", "relMSE", p4),
    ];
    plot::draw_svg((1000, 790), &format!("{scene}: {label}"), 2, &panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spp_lists() {
        assert_eq!(parse_spp_list("1, 2,4").unwrap(), [1, 2, 4]);
        assert_eq!(parse_spp_list("8,2").unwrap(), [8, 2]);
        for (bad, needle) in [
            ("", "empty item"),
            ("1,,2", "empty item"),
            ("1,x", "`x`: expected a whole number"),
            ("0,4", "0: must be in"),
            ("4,4", "two different"),
            ("1,-2", "`-2`"),
        ] {
            let e = parse_spp_list(bad).unwrap_err().to_string();
            assert!(e.starts_with("--spp: ") && e.contains(needle), "{bad}: {e}");
        }
        assert!(parse_spp_list("1,16777217").unwrap_err().to_string().contains("1..=16777216"));
    }

    #[test]
    fn time_lists() {
        assert_eq!(parse_time_list("0.5,1, 2").unwrap(), [0.5, 1.0, 2.0]);
        for (bad, needle) in [
            ("1", "at least two"),
            ("1,1", "must increase"),
            ("2,1", "must increase"),
            ("0,1", "positive"),
            ("1,nan", "positive"),
            ("a,1", "`a`"),
        ] {
            let e = parse_time_list(bad).unwrap_err().to_string();
            assert!(e.starts_with("--time: ") && e.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn slopes_of_power_laws() {
        let pts: Vec<(f64, f64)> = [1.0, 2.0, 4.0, 8.0, 16.0].iter().map(|&n: &f64| (n, 3.0 * n.powf(-0.5))).collect();
        assert!((loglog_slope(&pts).unwrap() + 0.5).abs() < 1e-12);
        // points with a zero coordinate are left out; one x is not enough
        assert!((loglog_slope(&[(0.0, 1.0), (1.0, 1.0), (4.0, 0.25)]).unwrap() + 1.0).abs() < 1e-12);
        assert_eq!(loglog_slope(&[(2.0, 1.0), (2.0, 0.5)]), None);
        assert_eq!(loglog_slope(&[(2.0, 1.0)]), None);
        let line = power_line(1.0, 1.0, 100.0, -0.5);
        assert!((line[1].1 - 0.1).abs() < 1e-12);
    }
}
