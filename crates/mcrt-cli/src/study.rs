//! `mcrt study`: several estimators on one scene at equal time (or equal spp), side by side.
//! Each estimator is rendered progressively and measured against the reference after every
//! chunk, so its error can be drawn against time; then a self-contained page `index.html`
//! shows the images, their signed and absolute error maps on one shared scale, a table of
//! spp, seconds, RMSE, relMSE and efficiency, and the convergence plot.
//!
//! Without `--reference`, a reference is rendered first (budget stated on the page and in
//! the terminal) and saved as `reference.exr`.

use crate::args::{self, open_scene, parse_sampler, resolve_spec};
use crate::converge::{sci, Base, Floor, Progressive, Reference, Steps};
use crate::plot::{self, Curve, Panel, Stroke, PALETTE};
use anyhow::Result;
use clap::Args;
use mcrt::film::Film;
use mcrt::image::diff::{abs_errors, ramp_colour, robust_max, signed_colour, signed_errors, RAMP, ROBUST_PERCENTILE};
use mcrt::image::metrics::{Crop, RELMSE_EPS};
use mcrt::image::{write_image, write_png_rgb8, ImageLayers};
use mcrt::integrator::Integrator;
use mcrt::render::{render_with, validate, Budget, RenderControl, Resume, Workers};
use mcrt::sampling::MAX_SPP;
use mcrt::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct StudyArgs {
    /// A scene file (.toml, or Mitsuba .xml) or the name of a built-in scene (see `mcrt scenes`).
    pub scene: String,
    /// An estimator, `name:key=value,…` as for `mcrt render` (merged with the scene's
    /// `[integrator]` when the names agree). Repeat for each estimator to compare.
    #[arg(short = 'i', long = "integrator", value_name = "SPEC", required = true)]
    pub integrators: Vec<String>,
    #[arg(long, value_name = "WxH", value_parser = args::parse_size, allow_hyphen_values = true, help = args::SIZE_HELP)]
    pub size: Option<(u32, u32)>,
    #[command(flatten)]
    pub xml: args::XmlArgs,
    /// Seconds of rendering for each estimator (equal time).
    #[arg(long, value_name = "SECONDS", conflicts_with = "spp")]
    pub time: Option<f64>,
    /// Samples per pixel for each estimator instead (equal spp).
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,
    /// The reference image (.exr or .pfm, of the scene's size or --size). Without it one is rendered
    /// first and saved as DIR/reference.exr.
    #[arg(long, value_name = "REF.exr")]
    pub reference: Option<PathBuf>,
    /// The estimator of the rendered reference (default: the first -i).
    #[arg(long = "reference-spec", value_name = "SPEC", conflicts_with = "reference")]
    pub reference_spec: Option<String>,
    /// Samples per pixel of the rendered reference (default: with --time T, T seconds of
    /// rendering; with --spp N, 16·N spp).
    #[arg(long = "reference-spp", value_name = "N", conflicts_with_all = ["reference", "reference_time"])]
    pub reference_spp: Option<u32>,
    /// Seconds of rendering of the rendered reference instead.
    #[arg(long = "reference-time", value_name = "SECONDS", conflicts_with = "reference")]
    pub reference_time: Option<f64>,
    /// Folder for index.html and the files it shows (made if it does not exist; its parent
    /// must).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Seed of the estimators' random number streams; a rendered reference uses seed + 1.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long, help = args::sampler_help("(default: the scene's)"))]
    pub sampler: Option<String>,
    #[arg(long, value_name = "PILOT", num_args = 0..=1, default_missing_value = "32", help = args::ADAPTIVE_HELP)]
    pub adaptive: Option<u32>,
    /// Exposure in stops of the PNG pictures of the renders.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// No progress lines, only the last one.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Checkpoints of a `--time T` render, as fractions of T: 1/64, 1/32, …, 1.
const TIME_CHECKPOINTS: u32 = 7;
/// A rendered reference gets this many times the study's spp when the study is by spp.
const REFERENCE_SPP_FACTOR: u32 = 16;

/// One estimator of the study.
struct Entry {
    /// As given with -i.
    given: String,
    /// Merged with the scene's integrator, written out in full.
    full: String,
    integrator: Integrator,
}

/// One estimator's result.
struct Outcome {
    run: Progressive,
    rgb: Vec<f32>,
    rmse: f64,
    relmse: f64,
}

impl Outcome {
    fn efficiency(&self) -> f64 {
        1.0 / (self.relmse * self.run.seconds).max(f64::MIN_POSITIVE)
    }
}

/// How the reference came about, for the page and the terminal.
enum RefSource {
    File(PathBuf),
    Rendered { spec: String, budget: Budget, spp: u32, seconds: f64, seed: u64 },
}

fn file_names(n: usize, rendered_reference: bool) -> Vec<String> {
    let mut v: Vec<String> =
        ["index.html", "convergence.svg", "convergence.csv", "results.csv", "reference.png"].map(String::from).to_vec();
    if rendered_reference {
        v.push("reference.exr".into());
    }
    for k in 1..=n {
        for suffix in [".png", ".exr", "-signed.png", "-abs.png"] {
            v.push(format!("estimator-{k}{suffix}"));
        }
    }
    v
}

fn budget_text(b: Budget) -> String {
    match b {
        Budget::Spp(n) => format!("{n} spp"),
        Budget::Time(t) => format!("{t} s"),
    }
}

pub fn run(a: StudyArgs) -> Result<()> {
    // every flag, the output folder, the scene, the specs and the reference are checked
    // before anything is rendered; nothing is written until the end
    let budget = match (a.spp, a.time) {
        (Some(n), None) => Budget::Spp(n),
        (None, Some(t)) => Budget::Time(t),
        _ => return Err(Error::Invalid("--time or --spp: give the budget of each estimator, e.g. --time 10".into()).into()),
    };
    let names = file_names(a.integrators.len(), a.reference.is_none());
    let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    plot::check_out_dir("--out", &a.out, &name_refs)?;
    let scene = open_scene(&a.scene, a.size, &a.xml)?;
    let sampler = parse_sampler(scene.sampler, a.sampler.as_deref())?;
    let base = Base { threads: a.threads, seed: a.seed, sampler, adaptive: a.adaptive.or(scene.adaptive) };
    validate(&base.settings(budget))?;
    let steps = match budget {
        Budget::Spp(n) if sampler.is_progressive() => {
            let mut v: Vec<u32> = (0..32).map(|k| 1u32 << k).take_while(|&s| s < n).collect();
            v.push(n);
            Steps::Spp(v)
        }
        Budget::Spp(n) => Steps::Spp(vec![n]),
        Budget::Time(t) => Steps::Time((0..TIME_CHECKPOINTS).rev().map(|k| t / f64::from(1u32 << k)).collect()),
    };
    steps.validate(&base)?;
    let workers = Workers::new(base.threads)?;
    let mut entries = Vec::new();
    for given in &a.integrators {
        let spec = resolve_spec(&scene, Some(given))?;
        let integrator = Integrator::from_spec(&spec)?;
        entries.push(Entry { given: given.clone(), full: spec.text(), integrator });
    }
    if !a.exposure.is_finite() {
        return Err(Error::Invalid(format!("--exposure: must be a finite number of stops, got {}", a.exposure)).into());
    }

    // the reference: a file, or a render planned now and made first
    let ref_path = a.out.join("reference.exr");
    let (reference_file, ref_plan) = match &a.reference {
        Some(p) => (Some(Reference::load(p, scene.width, scene.height)?), None),
        None => {
            let given = a.reference_spec.clone().unwrap_or_else(|| a.integrators[0].clone());
            let spec = resolve_spec(&scene, Some(&given))?;
            let integrator = Integrator::from_spec(&spec)?;
            let rb = match (a.reference_spp, a.reference_time, budget) {
                (Some(n), _, _) => Budget::Spp(n),
                (None, Some(t), _) => Budget::Time(t),
                (None, None, Budget::Time(t)) => Budget::Time(t),
                (None, None, Budget::Spp(n)) => Budget::Spp(n.saturating_mul(REFERENCE_SPP_FACTOR).min(MAX_SPP)),
            };
            let rbase = Base { seed: a.seed.wrapping_add(1), ..base };
            validate(&rbase.settings(rb)).map_err(|e| Error::Invalid(format!("reference: {}", args::say(&e))))?;
            (None, Some((spec.text(), integrator, rb, rbase)))
        }
    };

    let quiet = a.quiet;
    let say = |line: String| {
        if !quiet {
            println!("{line}");
        }
    };
    let what = match budget {
        Budget::Time(t) => format!("{t} s each (equal time)"),
        Budget::Spp(n) => format!("{n} spp each (equal spp)"),
    };
    say(format!("study {}: {} estimators, {what}, {}x{}, seed {}", scene.name, entries.len(), scene.width, scene.height, a.seed));

    let (reference, ref_source) = match (reference_file, ref_plan) {
        (Some(r), _) => {
            let src = RefSource::File(r.path.clone());
            (r, src)
        }
        (None, Some((spec, integrator, rb, rbase))) => {
            say(format!(
                "reference: rendering {spec} for {} with seed {} (a quick reference with noise of its own; a real study passes --reference, e.g. an `mcrt merge` of long renders)",
                budget_text(rb),
                rbase.seed
            ));
            let mut film = Film::new(scene.width, scene.height);
            let (from, control) = (Resume::default(), RenderControl::default());
            let stats = render_with(&workers, &scene, &integrator, &rbase.settings(rb), &mut film, &from, &control, &mut |_, _| {})?;
            say(format!("reference: {} spp in {:.2} s", stats.spp, stats.seconds));
            let r = Reference::from_film(ref_path.clone(), &film);
            let src = RefSource::Rendered { spec, budget: rb, spp: stats.spp, seconds: stats.seconds, seed: rbase.seed };
            (r, src)
        }
        (None, None) => unreachable!("a reference is either given or planned"),
    };
    let floor = reference.floor();

    let mut outcomes = Vec::new();
    for (k, e) in entries.iter().enumerate() {
        let run = crate::converge::run_steps(&workers, &scene, &e.integrator, &base, &steps, &reference, |_| {})?;
        let rgb = run.film.mean_rgb();
        let last = *run.steps.last().expect("at least one step");
        let o = Outcome { rgb, rmse: last.rmse, relmse: last.relmse, run };
        say(format!(
            "[{}/{}] {}: {} spp, {:.2} s, rmse {:.4e}, relmse {:.4e}, efficiency {:.4e}",
            k + 1,
            entries.len(),
            e.given,
            last.spp,
            o.run.seconds,
            o.rmse,
            o.relmse,
            o.efficiency()
        ));
        outcomes.push(o);
    }

    // error maps on one scale per kind, shared by every estimator
    let (w, h) = (scene.width, scene.height);
    let crop = Crop::full(w, h);
    let signed: Vec<Vec<f64>> = outcomes.iter().map(|o| signed_errors(&o.rgb, &reference.rgb, w, crop)).collect();
    let absolute: Vec<Vec<f64>> = outcomes.iter().map(|o| abs_errors(&o.rgb, &reference.rgb, w, crop)).collect();
    let signed_scale = robust_max(&signed.concat(), ROBUST_PERCENTILE);
    let abs_scale = robust_max(&absolute.concat(), ROBUST_PERCENTILE);

    let svg = study_svg(&scene.name, &entries, &outcomes, floor)
        .map_err(|e| Error::Io { path: a.out.join("convergence.svg").display().to_string(), reason: e })?;
    let page = Page {
        scene: &scene.name,
        size: (w, h),
        what: &what,
        seed: a.seed,
        threads: a.threads,
        entries: &entries,
        outcomes: &outcomes,
        reference: &ref_source,
        floor,
        scales: (signed_scale, abs_scale),
    }
    .html();

    plot::create_out_dir(&a.out)?;
    let out = |n: &str| a.out.join(n);
    let png = |p: &Path, rgb: &[f32]| {
        write_image(p, &ImageLayers { width: w, height: h, rgb, extra: vec![], mono: vec![], exposure: a.exposure })
    };
    if let RefSource::Rendered { spp, .. } = ref_source {
        // every pass covers every pixel, so the count is the spp everywhere
        let count = vec![spp as f32; w as usize * h as usize];
        write_render(&ref_path, w, h, &reference.rgb, reference.var.as_deref(), Some(&count))?;
    }
    png(&out("reference.png"), &reference.rgb)?;
    for (k, o) in outcomes.iter().enumerate() {
        let n = k + 1;
        png(&out(&format!("estimator-{n}.png")), &o.rgb)?;
        write_render(&out(&format!("estimator-{n}.exr")), w, h, &o.rgb, Some(&o.run.film.variance_rgb()), Some(&o.run.film.count_f32()))?;
        let s: Vec<u8> = signed[k].iter().flat_map(|v| signed_colour(v / signed_scale)).collect();
        write_png_rgb8(&out(&format!("estimator-{n}-signed.png")), w, h, s)?;
        let m: Vec<u8> = absolute[k].iter().flat_map(|v| ramp_colour(v / abs_scale)).collect();
        write_png_rgb8(&out(&format!("estimator-{n}-abs.png")), w, h, m)?;
    }
    plot::write_file(&out("convergence.svg"), svg.as_bytes())?;
    plot::write_file(&out("convergence.csv"), convergence_csv(&entries, &outcomes).as_bytes())?;
    plot::write_file(&out("results.csv"), results_csv(&entries, &outcomes).as_bytes())?;
    plot::write_file(&out("index.html"), page.as_bytes())?;
    println!("-> {}", out("index.html").display());
    Ok(())
}

/// Writes colour, `variance.*` and (when known) `count` layers to an EXR file.
fn write_render(p: &Path, w: u32, h: u32, rgb: &[f32], var: Option<&[f32]>, count: Option<&[f32]>) -> Result<(), Error> {
    write_image(p, &ImageLayers::render(w, h, rgb, var, count))
}

/// A CSV field: quoted when it holds a comma or a quote.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn convergence_csv(entries: &[Entry], outcomes: &[Outcome]) -> String {
    let mut s = String::from("estimator,spec,spp,seconds,rmse,relmse\n");
    for (k, (e, o)) in entries.iter().zip(outcomes).enumerate() {
        for st in &o.run.steps {
            let _ = writeln!(s, "{},{},{},{:.6},{},{}", k + 1, csv_field(&e.given), st.spp, st.seconds, sci(st.rmse), sci(st.relmse));
        }
    }
    s
}

fn results_csv(entries: &[Entry], outcomes: &[Outcome]) -> String {
    let mut s = String::from("estimator,spec,full_spec,spp,seconds,rays_per_sample,rmse,relmse,efficiency\n");
    for (k, (e, o)) in entries.iter().zip(outcomes).enumerate() {
        let spp = o.run.steps.last().map_or(0, |st| st.spp);
        let _ = writeln!(
            s,
            "{},{},{},{spp},{:.6},{:.4},{},{},{}",
            k + 1,
            csv_field(&e.given),
            csv_field(&e.full),
            o.run.seconds,
            o.run.rays_per_sample(),
            sci(o.rmse),
            sci(o.relmse),
            sci(o.efficiency())
        );
    }
    s
}

/// relMSE and RMSE against seconds, one curve per estimator, with the reference's noise.
fn study_svg(scene: &str, entries: &[Entry], outcomes: &[Outcome], floor: Option<Floor>) -> Result<String, String> {
    let mut rel = Vec::new();
    let mut rmse = Vec::new();
    for (k, (e, o)) in entries.iter().zip(outcomes).enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let label = format!("{}: {}", k + 1, e.given);
        rel.push(Curve {
            label: label.clone(),
            colour,
            stroke: Stroke::Measured,
            points: o.run.steps.iter().map(|s| (s.seconds, s.relmse)).collect(),
        });
        rmse.push(Curve { label, colour, stroke: Stroke::Measured, points: o.run.steps.iter().map(|s| (s.seconds, s.rmse)).collect() });
    }
    if let Some(f) = floor {
        let xs = outcomes.iter().flat_map(|o| o.run.steps.iter().map(|s| s.seconds)).filter(|x| *x > 0.0);
        let (lo, hi) = xs.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
        if lo.is_finite() {
            let grey = PALETTE[9];
            rel.push(Curve {
                label: "reference noise".into(),
                colour: grey,
                stroke: Stroke::Dashed,
                points: vec![(lo, f.relmse), (hi, f.relmse)],
            });
            rmse.push(Curve {
                label: "reference noise".into(),
                colour: grey,
                stroke: Stroke::Dashed,
                points: vec![(lo, f.mse.sqrt()), (hi, f.mse.sqrt())],
            });
        }
    }
    let panels = [
        Panel { title: "relMSE against time".into(), x_desc: "seconds".into(), y_desc: "relMSE".into(), curves: rel },
        Panel { title: "RMSE against time".into(), x_desc: "seconds".into(), y_desc: "RMSE".into(), curves: rmse },
    ];
    plot::draw_svg((1100, 510), &format!("{scene}: error against rendering time"), 2, &panels)
}

/// Escapes text for HTML.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

/// Three significant digits in scientific form, for the page.
fn num(v: f64) -> String {
    format!("{v:.3e}")
}

const CSS: &str = "
body { font: 15px/1.45 system-ui, sans-serif; margin: 1.5em auto; max-width: 1400px; padding: 0 1em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
code { font-size: 0.92em; background: #f3f3f3; padding: 0 0.2em; }
table.results { border-collapse: collapse; }
table.results th, table.results td { border-bottom: 1px solid #ddd; padding: 0.25em 0.7em; text-align: right; }
table.results th:nth-child(2), table.results td:nth-child(2) { text-align: left; }
table.results tr.best td.rel { font-weight: bold; }
.full { color: #666; font-size: 0.85em; }
.note { color: #555; max-width: 60em; }
.warn { color: #8a4b00; }
.scroll { overflow-x: auto; }
table.pictures { border-collapse: collapse; }
table.pictures td, table.pictures th { padding: 0.3em; vertical-align: top; text-align: center; font-weight: normal; }
table.pictures th code { word-break: break-all; }
table.pictures th.row { text-align: right; color: #555; }
img.pic { height: auto; display: block; }
img.plot { max-width: 100%; height: auto; }
.bar { display: inline-block; width: 14em; height: 0.9em; vertical-align: middle; border: 1px solid #999; }
";

/// The width the pictures are shown at: small renders are enlarged by a whole factor to at
/// least 192 pixels (and drawn as blocks), large ones shrunk to 320 pixels, so that a row of
/// several fits on a screen.
fn picture_css(width: u32) -> String {
    const SMALL: u32 = 192;
    const LARGE: u32 = 320;
    if width < SMALL {
        let shown = width * SMALL.div_ceil(width.max(1));
        format!(
            "img.pic {{ width: {shown}px; image-rendering: pixelated; }} table.pictures th, table.pictures td {{ width: {shown}px; }}\n"
        )
    } else {
        let shown = width.min(LARGE);
        format!("img.pic {{ width: {shown}px; }} table.pictures th, table.pictures td {{ width: {shown}px; }}\n")
    }
}

struct Page<'a> {
    scene: &'a str,
    size: (u32, u32),
    what: &'a str,
    seed: u64,
    threads: usize,
    entries: &'a [Entry],
    outcomes: &'a [Outcome],
    reference: &'a RefSource,
    floor: Option<Floor>,
    scales: (f64, f64),
}

impl Page<'_> {
    fn html(&self) -> String {
        let mut h = String::new();
        let (w, ht) = self.size;
        let threads = if self.threads == 0 { "one thread per core".to_string() } else { format!("{} threads", self.threads) };
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>mcrt study: {}</title>\n<style>{CSS}{}</style>\n</head>\n<body>\n",
            esc(self.scene),
            picture_css(w)
        );
        let _ = writeln!(h, "<h1>Study of <code>{}</code>: {} estimators, {}</h1>", esc(self.scene), self.entries.len(), esc(self.what));
        let _ = writeln!(
            h,
            "<p>{w}×{ht} pixels, seed {}, {threads}. Seconds are the wall-clock time of rendering on the machine that made this page; measuring the error between chunks is not counted.</p>",
            self.seed
        );

        h.push_str("<h2>Reference</h2>\n");
        match self.reference {
            RefSource::File(p) => {
                let _ = writeln!(h, "<p>The reference is the file <code>{}</code>.</p>", esc(&p.display().to_string()));
            }
            RefSource::Rendered { spec, budget, spp, seconds, seed } => {
                let _ = writeln!(
                    h,
                    "<p>The reference was rendered for this page with <code>{}</code>, budget {} (reached {spp} spp in {seconds:.2} s), seed {seed}, and saved as <a href=\"reference.exr\">reference.exr</a>. <span class=\"warn\">It is a quick reference with noise of its own, which adds to every error below; a real study passes <code>--reference</code>, for example an <code>mcrt merge</code> of long renders with other seeds.</span></p>",
                    esc(spec),
                    budget_text(*budget)
                );
            }
        }
        match self.floor {
            Some(f) => {
                let _ = writeln!(
                    h,
                    "<p>From its variance layer, the reference's own noise adds about {} to each MSE (RMSE {}) and about {} to each relMSE, on average. Errors near that level say more about the reference than about the estimator.</p>",
                    num(f.mse),
                    num(f.mse.sqrt()),
                    num(f.relmse)
                );
            }
            None => h.push_str("<p>The reference has no variance layer, so its own noise is not known.</p>\n"),
        }

        h.push_str("<h2>Results</h2>\n<table class=\"results\">\n<tr><th>#</th><th>estimator</th><th>spp</th><th>seconds</th><th>rays / sample</th><th>RMSE</th><th>relMSE</th><th>efficiency</th><th>relative</th></tr>\n");
        let best_eff = self.outcomes.iter().map(Outcome::efficiency).fold(0.0f64, f64::max);
        let best_rel = self.outcomes.iter().map(|o| o.relmse).fold(f64::INFINITY, f64::min);
        for (k, (e, o)) in self.entries.iter().zip(self.outcomes).enumerate() {
            let spp = o.run.steps.last().map_or(0, |s| s.spp);
            let class = if o.relmse == best_rel { " class=\"best\"" } else { "" };
            let _ = writeln!(
                h,
                "<tr{class}><td>{}</td><td><code>{}</code><br><span class=\"full\">{}</span></td><td>{spp}</td><td>{:.2}</td><td>{:.2}</td><td>{}</td><td class=\"rel\">{}</td><td>{}</td><td>{:.2}</td></tr>",
                k + 1,
                esc(&e.given),
                esc(&e.full),
                o.run.seconds,
                o.run.rays_per_sample(),
                num(o.rmse),
                num(o.relmse),
                num(o.efficiency()),
                o.efficiency() / best_eff.max(f64::MIN_POSITIVE)
            );
        }
        h.push_str("</table>\n");
        let _ = writeln!(
            h,
            "<p class=\"note\">Over the K = 3·pixels values of the image I and the reference R: RMSE = √((1/K) Σ (I − R)²); relMSE = (1/K) Σ (I − R)² / (R² + {RELMSE_EPS}); efficiency = 1 / (relMSE · seconds), which stays constant as an unbiased estimator renders longer (its relMSE falls as 1/time), so it compares estimators whatever the budget; relative = efficiency / the best one's. The lowest relMSE is in bold. Full specs (second line) include the scene's <code>[integrator]</code> options. The same numbers are in <a href=\"results.csv\">results.csv</a>, and every measurement of the plot in <a href=\"convergence.csv\">convergence.csv</a>.</p>"
        );
        let bad: u64 = self.outcomes.iter().map(|o| o.run.bad_samples).sum();
        if bad > 0 {
            let _ = writeln!(h, "<p class=\"warn\">{bad} samples were NaN, infinite or negative and were counted as 0.</p>");
        }

        h.push_str("<h2>Convergence</h2>\n<p><img class=\"plot\" src=\"convergence.svg\" alt=\"relMSE and RMSE against seconds for every estimator\"></p>\n");
        h.push_str("<p class=\"note\">Each estimator's error is measured after each chunk of its render (at 1/64, 1/32, … of its budget, or at 1, 2, 4, … spp). On these log-log axes an unbiased estimator's relMSE falls along a line of slope −1 (RMSE: −1/2) until it meets the reference's noise.</p>\n");

        let (ss, sa) = self.scales;
        let pct = ROBUST_PERCENTILE * 100.0;
        h.push_str("<h2>Images</h2>\n");
        let _ = writeln!(
            h,
            "<p class=\"note\">Signed error (mean over channels of I − R): <span class=\"bar\" style=\"background: linear-gradient(to right, rgb(0,0,255), rgb(255,255,255), rgb(255,0,0))\"></span> from −{} to +{}. Absolute error (mean over channels of |I − R|): <span class=\"bar\" style=\"background: linear-gradient(to right, {})\"></span> from 0 to {}. Each scale is the {pct}th percentile over the pixels of all the estimators' maps together, so the colours compare across columns; larger errors saturate.</p>",
            num(ss),
            num(ss),
            RAMP.iter().map(|c| format!("rgb({},{},{})", c[0], c[1], c[2])).collect::<Vec<_>>().join(", "),
            num(sa)
        );
        h.push_str("<div class=\"scroll\"><table class=\"pictures\">\n<tr><th></th><th>reference</th>");
        for (k, e) in self.entries.iter().enumerate() {
            let _ = write!(h, "<th>{}: <code>{}</code></th>", k + 1, esc(&e.given));
        }
        h.push_str("</tr>\n");
        let row = |h: &mut String, title: &str, suffix: &str, with_ref: bool| {
            let _ = write!(h, "<tr><th class=\"row\">{title}</th>");
            if with_ref {
                h.push_str("<td><a href=\"reference.png\"><img class=\"pic\" src=\"reference.png\" alt=\"reference\"></a></td>");
            } else {
                h.push_str("<td></td>");
            }
            for k in 1..=self.entries.len() {
                let f = format!("estimator-{k}{suffix}.png");
                let _ = write!(h, "<td><a href=\"{f}\"><img class=\"pic\" src=\"{f}\" alt=\"estimator {k}: {title}\"></a></td>");
            }
            h.push_str("</tr>\n");
        };
        row(&mut h, "image", "", true);
        row(&mut h, "signed error", "-signed", false);
        row(&mut h, "absolute error", "-abs", false);
        h.push_str("</table></div>\n");
        h.push_str("<p class=\"note\">A click on a picture opens it at its own size.</p>\n");
        h.push_str("<p class=\"note\">Each render is also saved with its variance and count layers as <code>estimator-N.exr</code>, for <code>mcrt compare</code> and <code>mcrt merge</code>.</p>\n");
        h.push_str("</body>\n</html>\n");
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping() {
        assert_eq!(esc("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
        assert_eq!(csv_field("path:lighting=nee,rr=off"), "\"path:lighting=nee,rr=off\"");
        assert_eq!(csv_field("a\"b"), "\"a\"\"b\"");
        assert_eq!(csv_field("path"), "path");
    }

    #[test]
    fn output_names() {
        let v = file_names(2, true);
        assert!(v.contains(&"reference.exr".to_string()) && v.contains(&"estimator-2-abs.png".to_string()));
        assert!(!file_names(1, false).contains(&"reference.exr".to_string()));
    }
}
