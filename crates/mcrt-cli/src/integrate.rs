//! `mcrt integrate`: the 1-D Monte Carlo experiment. Estimates `∫₀¹ f` with the plain,
//! importance-sampled and MIS estimators of `mcrt::mc`, and prints each estimate beside its
//! standard error and its empirical and exact per-sample variances. `--plot` draws f, p1, p2
//! and the MIS weights to an SVG file.

use anyhow::Result;
use clap::Args;
use mcrt::mc::estimators::{heuristic_name, heuristics};
use mcrt::mc::{analytic, estimate, integrands, mis_weights, Estimate, Estimator, Integrand, MisParams, Moments};
use mcrt::Error;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct IntegrateArgs {
    /// The integrand with its densities p1, p2 (see --list).
    #[arg(long, value_name = "NAME", default_value = "bimodal")]
    pub integrand: String,
    /// Samples per estimator; multi-sample MIS spends them in rounds of n1 + n2.
    #[arg(long, value_name = "N", default_value_t = 1_000_000)]
    pub samples: u64,
    /// MIS: samples from p1 per round (one-sample MIS picks p1 with n1 / (n1 + n2)).
    #[arg(long, value_name = "N1", default_value_t = 1)]
    pub n1: u32,
    /// MIS: samples from p2 per round.
    #[arg(long, value_name = "N2", default_value_t = 1)]
    pub n2: u32,
    /// Seed of the random number streams (each estimator has its own stream).
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Estimators, comma-separated: all, uniform, p1, p2, mis-average, mis-balance, mis-power,
    /// mis-max, one-sample-average, one-sample-balance, one-sample-power, one-sample-max.
    #[arg(long, value_name = "LIST", default_value = "all")]
    pub estimator: String,
    /// Exponent of the power heuristic.
    #[arg(long, value_name = "B", default_value_t = 2.0, allow_negative_numbers = true)]
    pub beta: f32,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Draw f, p1, p2 and the MIS weights w1(x) of every heuristic to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// List the integrands with their formulas and exit.
    #[arg(long)]
    pub list: bool,
}

fn invalid(msg: String) -> anyhow::Error {
    Error::Invalid(msg).into()
}

/// The estimators named in `--estimator`.
fn parse_estimators(list: &str) -> Result<Vec<Estimator>> {
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim) {
        if name == "all" {
            out.extend(Estimator::ALL);
            continue;
        }
        match Estimator::parse(name) {
            Some(e) => out.push(e),
            None => {
                let allowed: Vec<String> = std::iter::once("all".to_string()).chain(Estimator::ALL.iter().map(|e| e.name())).collect();
                return Err(invalid(format!("--estimator: unknown estimator `{name}`; allowed: {}", allowed.join(", "))));
            }
        }
    }
    let mut seen = Vec::new();
    out.retain(|e| {
        let new = !seen.contains(e);
        seen.push(*e);
        new
    });
    Ok(out)
}

/// Checks every argument before any work is done.
fn validate(a: &IntegrateArgs) -> Result<(Integrand, MisParams, Vec<Estimator>)> {
    let ig = Integrand::builtin(&a.integrand)
        .ok_or_else(|| invalid(format!("--integrand: unknown integrand `{}`; allowed: {}", a.integrand, integrands::NAMES.join(", "))))?;
    if a.n1 == 0 {
        return Err(invalid("--n1: must be at least 1".into()));
    }
    if a.n2 == 0 {
        return Err(invalid("--n2: must be at least 1".into()));
    }
    if !(a.beta.is_finite() && a.beta > 0.0) {
        return Err(invalid(format!("--beta: must be a positive finite number, got {}", a.beta)));
    }
    let params = MisParams { n1: a.n1, n2: a.n2, beta: a.beta };
    let ests = parse_estimators(&a.estimator)?;
    if a.samples == 0 {
        return Err(invalid("--samples: must be at least 1".into()));
    }
    let round = a.n1 as u64 + a.n2 as u64;
    if a.samples < round && ests.iter().any(|e| matches!(e, Estimator::Mis(_))) {
        return Err(invalid(format!("--samples: multi-sample MIS needs at least n1 + n2 = {round} samples, got {}", a.samples)));
    }
    if let Some(p) = &a.plot {
        if p.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("svg")) != Some(true) {
            return Err(invalid(format!("--plot: `{}` must end in .svg", p.display())));
        }
        crate::render::check_outputs_raw(p).map_err(|e| invalid(format!("--plot: {e}")))?;
    }
    Ok((ig, params, ests))
}

/// One row of the output.
struct Row {
    est: Estimate,
    exact: Moments,
}

impl Row {
    /// `|F − exact| / se`, with se from the empirical variance; `None` when both are zero.
    fn error_over_se(&self, exact: f64) -> Option<f64> {
        let (err, se) = ((self.est.mean - exact).abs(), self.est.std_error());
        if se > 0.0 {
            Some(err / se)
        } else if err == 0.0 {
            None
        } else {
            Some(f64::INFINITY)
        }
    }
}

pub fn run(a: IntegrateArgs) -> Result<()> {
    if a.list {
        for ig in Integrand::builtins() {
            println!("{:<8} {}", ig.name, ig.summary);
            println!("         f(x)  = {}   (integral {:.10})", ig.f.formula(), ig.exact());
            println!("         p1(x) = {}   [{}]", ig.p1.formula(), ig.p1.label());
            println!("         p2(x) = {}   [{}]", ig.p2.formula(), ig.p2.label());
        }
        return Ok(());
    }
    let (ig, params, ests) = validate(&a)?;
    let rows: Vec<Row> = ests
        .par_iter()
        .map(|&e| -> Result<Row, Error> {
            Ok(Row { est: estimate(e, &ig, &params, a.samples, a.seed)?, exact: analytic(e, &ig, &params)? })
        })
        .collect::<Result<_, Error>>()?;
    if let Some(p) = &a.plot {
        write_plot(p, &ig, &params)?;
    }
    let exact = ig.exact();
    if a.json {
        let list: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "name": r.est.estimator.name(),
                    "estimate": r.est.mean,
                    "std_error": r.est.std_error(),
                    "variance_empirical": r.est.variance_per_sample(),
                    "variance_analytic": r.exact.variance_per_sample(),
                    "exact": exact,
                    "error_over_se": r.error_over_se(exact).filter(|v| v.is_finite()),
                    "samples": r.est.samples(),
                })
            })
            .collect();
        let doc = serde_json::json!({
            "integrand": ig.name,
            "f": ig.f.formula(),
            "p1": ig.p1.formula(),
            "p2": ig.p2.formula(),
            "exact": exact,
            "samples": a.samples,
            "n1": params.n1,
            "n2": params.n2,
            "beta": params.beta,
            "seed": a.seed,
            "estimators": list,
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!("integrand {}: f(x) = {}, exact integral {exact:.7}", ig.name, ig.f.formula());
    println!("  p1(x) = {}", ig.p1.formula());
    println!("  p2(x) = {}", ig.p2.formula());
    println!("  {} samples per estimator, n1 = {}, n2 = {}, beta = {}, seed = {}", a.samples, params.n1, params.n2, params.beta, a.seed);
    println!("  variances are per sample (N se^2); a multi-sample MIS round of n1 + n2 samples counts n1 + n2 times");
    println!();
    println!(
        "{:<20} {:>11} {:>10} {:>13} {:>13} {:>11} {:>8}",
        "estimator", "estimate", "std err", "var empirical", "var analytic", "exact", "|err|/se"
    );
    for r in &rows {
        let z = match r.error_over_se(exact) {
            Some(z) => format!("{z:.2}"),
            None => "exact".into(),
        };
        println!(
            "{:<20} {:>11.7} {:>10.3e} {:>13.5e} {:>13.5e} {:>11.7} {:>8}",
            r.est.estimator.name(),
            r.est.mean,
            r.est.std_error(),
            r.est.variance_per_sample(),
            r.exact.variance_per_sample(),
            exact,
            z
        );
    }
    if let Some(p) = &a.plot {
        println!("\nplot -> {}", p.display());
    }
    Ok(())
}

/// Draws the plot into a string and moves it into place with a rename, so `path` is either
/// the old file or the complete new one.
fn write_plot(path: &Path, ig: &Integrand, params: &MisParams) -> Result<()> {
    let svg =
        draw_svg(ig, params).map_err(|e| Error::Io { path: path.display().to_string(), reason: format!("cannot draw the plot: {e}") })?;
    Ok(mcrt::atomic::write_bytes(path, svg.as_bytes())?)
}

/// A labelled curve of the plot.
type Curve<'a> = (&'a str, plotters::style::RGBColor, &'a dyn Fn(f64) -> f64);

fn draw_svg(ig: &Integrand, params: &MisParams) -> Result<String, Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    const POINTS: usize = 2000;
    let xs: Vec<f64> = (0..=POINTS).map(|i| i as f64 / POINTS as f64).collect();
    let (f, p1, p2) = (|x: f64| ig.f(x), |x: f64| ig.p1.pdf(x), |x: f64| ig.p2.pdf(x));
    let curves: [Curve; 3] = [("f", BLACK, &f), ("p1", RGBColor(214, 39, 40), &p1), ("p2", RGBColor(31, 119, 180), &p2)];
    let ymax = curves.iter().flat_map(|(_, _, g)| xs.iter().map(|&x| g(x))).fold(0.0f64, f64::max) * 1.05;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 820)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, bottom) = root.split_vertically(410);

        let mut chart = ChartBuilder::on(&top)
            .caption(format!("{}: f(x) = {}", ig.name, ig.f.formula()), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(32)
            .y_label_area_size(48)
            .build_cartesian_2d(0f64..1f64, 0f64..ymax.max(1e-9))?;
        chart.configure_mesh().x_desc("x").draw()?;
        for (label, color, g) in &curves {
            let color = *color;
            chart
                .draw_series(LineSeries::new(xs.iter().map(|&x| (x, g(x))), color.stroke_width(2)))?
                .label(*label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;

        let mut chart = ChartBuilder::on(&bottom)
            .caption(format!("MIS weight w1(x) of p1, n1 = {}, n2 = {}", params.n1, params.n2), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(32)
            .y_label_area_size(48)
            .build_cartesian_2d(0f64..1f64, -0.03f64..1.03f64)?;
        chart.configure_mesh().x_desc("x").y_desc("w1").draw()?;
        let colors = [RGBColor(127, 127, 127), RGBColor(44, 160, 44), RGBColor(148, 103, 189), RGBColor(255, 127, 14)];
        for (h, color) in heuristics().into_iter().zip(colors) {
            let label = match h {
                mcrt::sampling::mis::Heuristic::Power => format!("power (beta = {})", params.beta),
                _ => heuristic_name(h).to_string(),
            };
            chart
                .draw_series(LineSeries::new(
                    xs.iter().map(|&x| (x, mis_weights(h, params, ig.p1.pdf(x), ig.p2.pdf(x))[0])),
                    color.stroke_width(2),
                ))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}
