//! Pieces shared by `mcrt converge` and `mcrt study`: log-log charts drawn to SVG with
//! plotters, text files written through a temporary file and a rename, and the checks of an
//! output folder that is only created once the work is done.

use mcrt::Error;
use plotters::prelude::*;
use std::path::Path;

/// Line colours, in the order the curves are given (they repeat after ten).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
];

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line with a dot at every point (measurements).
    Measured,
    /// A thin solid line (a fit).
    Fit,
    /// A dashed line (a guide such as a slope of −1/2, or a floor).
    Dashed,
}

/// One labelled curve of a panel; points with a coordinate ≤ 0 are left out (log axes).
#[derive(Clone, Debug)]
pub struct Curve {
    pub label: String,
    pub colour: RGBColor,
    pub stroke: Stroke,
    pub points: Vec<(f64, f64)>,
}

/// One chart with logarithmic axes.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub curves: Vec<Curve>,
}

/// The range of a log axis that holds every value of `values` (positive ones only), widened
/// by a little on both sides; a single value gets a factor of 2 on each side.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.filter(|v| v.is_finite() && *v > 0.0).fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (0.1, 10.0);
    }
    if hi / lo < 1.0 + 1e-9 {
        return (lo / 2.0, hi * 2.0);
    }
    let pad = (hi / lo).powf(0.04);
    (lo / pad, hi * pad)
}

/// A tick label: plain for moderate magnitudes, otherwise `1e-3`-style.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let e = a.log10().floor();
        let m = v / 10f64.powf(e);
        if (m.abs() - 1.0).abs() < 1e-6 {
            format!("1e{e}")
        } else {
            format!("{m:.1}e{e}")
        }
    }
}

/// [`tick`] for 1, 2 and 5 times a power of ten, nothing for the other ticks of a log axis
/// (which marks every 1…9 times a power of ten when it spans under a decade or two).
fn sparse_tick(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return String::new();
    }
    let m = v / 10f64.powf(v.log10().floor());
    if [1.0, 2.0, 5.0, 10.0].iter().any(|k| (m - k).abs() < 1e-6 * k) {
        tick(v)
    } else {
        String::new()
    }
}

/// Draws `panels` on a grid of `cols` columns, under `title`, into an SVG document of `size`
/// pixels.
pub fn draw_svg(size: (u32, u32), title: &str, cols: usize, panels: &[Panel]) -> Result<String, String> {
    let mut svg = String::new();
    draw_into(&mut svg, size, title, cols, panels).map_err(|e| format!("cannot draw the plot: {e}"))?;
    Ok(svg)
}

fn draw_into(svg: &mut String, size: (u32, u32), title: &str, cols: usize, panels: &[Panel]) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 18))?;
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let (x0, x1) = log_range(panel.curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)));
        let (y0, y1) = log_range(panel.curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)));
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(&panel.x_desc)
            .y_desc(&panel.y_desc)
            .x_label_formatter(&|v| sparse_tick(*v))
            .y_label_formatter(&|v| sparse_tick(*v))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for c in &panel.curves {
            let pts: Vec<(f64, f64)> =
                c.points.iter().copied().filter(|&(x, y)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite()).collect();
            if pts.is_empty() {
                continue;
            }
            let colour = c.colour;
            let anno = match c.stroke {
                Stroke::Measured => {
                    chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
                    chart.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))?
                }
                Stroke::Fit => chart.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(1)))?,
                Stroke::Dashed => chart.draw_series(DashedLineSeries::new(pts.clone(), 6, 4, colour.stroke_width(1)))?,
            };
            let width = if c.stroke == Stroke::Measured { 2 } else { 1 };
            anno.label(c.label.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(width)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// Writes `bytes` to `path` through a temporary file beside it and a rename, so `path` is
/// either untouched or complete.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    mcrt::atomic::write_bytes(path, bytes)
}

/// Checks, without creating anything, that the folder `dir` can receive the files `names`:
/// it exists and is a writable folder, or it does not exist and its parent is one (the
/// folder is then made by [`create_out_dir`]); and none of the files is a folder.
pub fn check_out_dir(flag: &str, dir: &Path, names: &[&str]) -> Result<(), Error> {
    let bad = |reason: String| Error::Invalid(format!("{flag}: {}: {reason}", dir.display()));
    let probe_in = |d: &Path| -> Result<(), Error> {
        let probe = d.join(format!(".mcrt-write-test-{}", std::process::id()));
        match std::fs::File::create(&probe) {
            Ok(_) => {
                let _ = std::fs::remove_file(&probe);
                Ok(())
            }
            Err(e) => Err(bad(format!("cannot write in `{}`: {e}", d.display()))),
        }
    };
    if dir.as_os_str().is_empty() {
        return Err(bad("empty folder name".into()));
    }
    if dir.exists() {
        if !dir.is_dir() {
            return Err(bad("exists and is not a folder".into()));
        }
        probe_in(dir)?;
        for n in names {
            if dir.join(n).is_dir() {
                return Err(bad(format!("`{n}` is a folder; it would be overwritten by a file")));
            }
        }
        return Ok(());
    }
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        let why = if parent.exists() { "is not a folder" } else { "does not exist" };
        return Err(bad(format!("the parent folder `{}` {why}", parent.display())));
    }
    probe_in(parent)
}

/// Makes the output folder if it does not exist yet (its parent was checked beforehand).
pub fn create_out_dir(dir: &Path) -> Result<(), Error> {
    if dir.is_dir() {
        return Ok(());
    }
    std::fs::create_dir(dir).map_err(|e| Error::Io { path: dir.display().to_string(), reason: format!("cannot create the folder: {e}") })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_read_well() {
        assert_eq!(tick(1.0), "1");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(100.0), "100");
        assert_eq!(tick(1e-3), "1e-3");
        assert_eq!(tick(2.5e-4), "2.5e-4");
        assert_eq!(tick(1e5), "1e5");
    }

    #[test]
    fn sparse_ticks_keep_one_two_five() {
        assert_eq!(sparse_tick(0.2), "0.2");
        assert_eq!(sparse_tick(50.0), "50");
        assert_eq!(sparse_tick(1e-3), "1e-3");
        assert_eq!(sparse_tick(0.3), "");
        assert_eq!(sparse_tick(7e-5), "");
    }

    #[test]
    fn log_ranges_hold_their_values() {
        let (lo, hi) = log_range([0.01, 1.0, -3.0, 0.0, 5.0].into_iter());
        assert!(lo < 0.01 && lo > 0.005 && hi > 5.0 && hi < 10.0, "{lo} {hi}");
        assert_eq!(log_range([2.0].into_iter()), (1.0, 4.0));
        assert_eq!(log_range(std::iter::empty()), (0.1, 10.0));
    }

    #[test]
    fn an_svg_is_drawn() {
        let panel = Panel {
            title: "t".into(),
            x_desc: "spp".into(),
            y_desc: "RMSE".into(),
            curves: vec![
                Curve { label: "first curve".into(), colour: PALETTE[0], stroke: Stroke::Measured, points: vec![(1.0, 1.0), (4.0, 0.5)] },
                Curve { label: "second curve".into(), colour: PALETTE[1], stroke: Stroke::Dashed, points: vec![(1.0, 0.3), (4.0, 0.3)] },
            ],
        };
        let svg = draw_svg((400, 300), "the title", 1, &[panel]).unwrap();
        assert!(
            svg.starts_with("<svg")
                && svg.contains("RMSE")
                && svg.contains("first curve")
                && svg.contains("second curve")
                && svg.contains("the title"),
            "{}",
            &svg[..200.min(svg.len())]
        );
    }
}
