//! `mcrt compare`: error metrics of an image against a reference (MSE, RMSE, relMSE, MAE,
//! SMAPE, channel means), optionally over a crop, optionally with false-colour error maps.
//! The formulas are in `mcrt::image::metrics` and `docs/study-tools.md`.

use crate::render::check_outputs_raw;
use anyhow::Result;
use clap::Args;
use mcrt::image::diff::{abs_map, signed_map, FalseColour, ROBUST_PERCENTILE};
use mcrt::image::metrics::{compare, first_non_finite, Crop, Metrics, RELMSE_EPS};
use mcrt::image::{read_rgb, write_png_rgb8};
use mcrt::Error;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The image to judge (.exr or .pfm).
    pub image: PathBuf,
    /// The reference it is compared with (.exr or .pfm, same size).
    pub reference: PathBuf,
    /// Compare only the pixels of columns x..x+w and rows y..y+h (row 0 at the top).
    #[arg(long, value_name = "x,y,w,h")]
    pub crop: Option<String>,
    /// Print one JSON object instead of one line per metric.
    #[arg(long)]
    pub json: bool,
    /// Write the signed error (mean over channels of IMAGE − REFERENCE) as a PNG: blue
    /// negative, white zero, red positive, full colour at the 99th percentile of |error|.
    #[arg(long, value_name = "OUT.png")]
    pub diff: Option<PathBuf>,
    /// Write the absolute error (mean over channels of |IMAGE − REFERENCE|) as a PNG on a
    /// dark-purple-to-yellow ramp, yellow at the 99th percentile.
    #[arg(long = "diff-abs", value_name = "OUT.png")]
    pub diff_abs: Option<PathBuf>,
}

fn check_png(flag: &str, p: &Path) -> Result<(), Error> {
    let is_png = p.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(Error::Invalid(format!("{flag}: {}: must be a .png file", p.display())));
    }
    check_outputs_raw(p)
}

/// Reads an image and refuses NaN or infinite values (they would make every metric NaN).
fn read_checked(p: &Path) -> Result<(u32, u32, Vec<f32>), Error> {
    let (w, h, rgb) = read_rgb(p)?;
    if let Some((x, y, c, v)) = first_non_finite(&rgb, w) {
        return Err(Error::Io {
            path: p.display().to_string(),
            reason: format!("channel `{c}`: pixel ({x},{y}): {v} is not a finite number"),
        });
    }
    Ok((w, h, rgb))
}

pub fn run(a: CompareArgs) -> Result<()> {
    // every argument and output is checked before anything is read or written
    let crop_arg = a.crop.as_deref().map(|t| Crop::parse(t).map_err(|e| Error::Invalid(format!("--crop: {e}")))).transpose()?;
    if let Some(p) = &a.diff {
        check_png("--diff", p)?;
    }
    if let Some(p) = &a.diff_abs {
        check_png("--diff-abs", p)?;
        if a.diff.as_ref() == Some(p) {
            return Err(Error::Invalid(format!("--diff-abs: {}: the same file as --diff", p.display())).into());
        }
    }
    let (w, h, image) = read_checked(&a.image)?;
    let (rw, rh, reference) = read_checked(&a.reference)?;
    if (w, h) != (rw, rh) {
        return Err(Error::Io {
            path: a.reference.display().to_string(),
            reason: format!("size: {rw}x{rh}, but {} is {w}x{h}", a.image.display()),
        }
        .into());
    }
    let crop = match crop_arg {
        Some(c) => {
            c.check(w, h).map_err(|e| Error::Invalid(format!("--crop: {e} (of {})", a.image.display())))?;
            c
        }
        None => Crop::full(w, h),
    };

    let m = compare(&image, &reference, w, crop);
    let signed = a.diff.as_ref().map(|p| (p, signed_map(&image, &reference, w, crop)));
    let absolute = a.diff_abs.as_ref().map(|p| (p, abs_map(&image, &reference, w, crop)));
    for (p, map) in signed.iter().chain(absolute.iter()) {
        write_png_rgb8(p, map.width, map.height, map.rgb8.clone())?;
    }

    if a.json {
        println!("{}", to_json(&m, signed.as_ref().map(|s| &s.1), absolute.as_ref().map(|s| &s.1)));
    } else {
        print_plain(&m, w, h, crop, &signed, &absolute);
    }
    Ok(())
}

fn to_json(m: &Metrics, signed: Option<&FalseColour>, absolute: Option<&FalseColour>) -> serde_json::Value {
    let mut v = serde_json::json!({
        "mse": m.mse,
        "rmse": m.rmse,
        "relmse": m.relmse,
        "mae": m.mae,
        "smape": m.smape,
        "mean": m.mean,
        "ref_mean": m.ref_mean,
        "pixels": m.pixels,
    });
    // the scales of the maps, only when a map was asked for
    if let Some(s) = signed {
        v["diff_scale"] = s.scale.into();
    }
    if let Some(s) = absolute {
        v["diff_abs_scale"] = s.scale.into();
    }
    v
}

fn print_plain(
    m: &Metrics,
    w: u32,
    h: u32,
    crop: Crop,
    signed: &Option<(&PathBuf, FalseColour)>,
    absolute: &Option<(&PathBuf, FalseColour)>,
) {
    let region = if crop == Crop::full(w, h) {
        format!("all of {w}x{h}")
    } else {
        format!("crop {}x{} at ({},{}) of {w}x{h}", crop.w, crop.h, crop.x, crop.y)
    };
    let rgb = |v: [f64; 3]| format!("{:.6} {:.6} {:.6}", v[0], v[1], v[2]);
    println!("pixels    {} ({region})", m.pixels);
    println!("mse       {:.6e}", m.mse);
    println!("rmse      {:.6e}", m.rmse);
    println!("relmse    {:.6e}  (epsilon {RELMSE_EPS})", m.relmse);
    println!("mae       {:.6e}", m.mae);
    println!("smape     {:.6e}", m.smape);
    println!("mean      {}", rgb(m.mean));
    println!("ref_mean  {}", rgb(m.ref_mean));
    let pct = ROBUST_PERCENTILE * 100.0;
    if let Some((p, s)) = signed {
        println!("diff      {} (signed; full red/blue at ±{:.6e}, the {pct}th percentile of |error|)", p.display(), s.scale);
    }
    if let Some((p, s)) = absolute {
        println!("diff_abs  {} (absolute; yellow at {:.6e}, the {pct}th percentile)", p.display(), s.scale);
    }
}
