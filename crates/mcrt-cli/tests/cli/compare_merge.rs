//! `mcrt compare` and `mcrt merge` through the binary, and the `count` and `variance.*`
//! layers of `mcrt render`'s EXR output.
//!
//! - The render's layers are checked against a film rendered in-process with the same seed:
//!   the colour bit for bit, `count` = spp, and `variance.*` against the variance of the mean
//!   recomputed here from the film's sums.
//! - `merge` of two seeds is checked against the count-weighted mean and the pooled variance
//!   computed here in f64 from the inputs (by sums of squares, the other form of the formula),
//!   and against the film of the union of both seeds' samples, to the rounding the f32 files
//!   allow.
//! - `compare` is checked against the hand-computed metrics of a 2x2 pair (the same pair as
//!   the unit tests of `mcrt::image::metrics`).
//! - Bad input fails with exit code 2, one line `error: …` naming the file and field, and
//!   writes nothing.

use crate::common;

use common::Dir;
use mcrt::film::{Film, PixelSums};
use mcrt::image::{read_exr_channels, write_image, ImageLayers};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

const SPP: u32 = 8;
const SIZE: u32 = 32;

/// Writes an EXR with the given layers; `var` and `count` are left out when `None`.
fn write_exr(path: &Path, w: u32, h: u32, rgb: &[f32], var: Option<&[f32]>, count: Option<&[f32]>) {
    write_image(path, &ImageLayers::render(w, h, rgb, var, count)).expect("write test image");
}

/// The built-in `cornell` at SIZE x SIZE pixels, written to `small.toml`.
fn small_cornell(dir: &Dir) -> PathBuf {
    dir.write("small.toml", common::cornell_toml(SIZE))
}

/// A render's layers, read back from its EXR.
struct Layers {
    mean: Vec<f32>,
    var: Vec<f32>,
    count: Vec<f32>,
}

fn read_layers(p: &Path) -> Layers {
    let ch = read_exr_channels(p).expect("read exr");
    assert_eq!((ch.width, ch.height), (SIZE, SIZE));
    Layers {
        mean: ch.interleaved_rgb(p, "").unwrap(),
        var: ch.interleaved_rgb(p, "variance.").unwrap(),
        count: ch.require(p, "count").unwrap().to_vec(),
    }
}

/// Half an ulp of an f32 near 1, relative: the rounding of one value written to the file.
const U: f64 = 1.0 / (1u64 << 24) as f64;

/// Renders the small Cornell box with the binary: `(seed, spp)` to `NAME.exr`.
fn render_cli(dir: &Dir, name: &str, seed: u64, spp: u32) -> PathBuf {
    let scene = dir.file("small.toml");
    if !scene.exists() {
        small_cornell(dir);
    }
    let out = format!("{name}.exr");
    dir.ok_quiet(&["render", scene.to_str().unwrap(), "--spp", &spp.to_string(), "--seed", &seed.to_string(), "-o", &out, "-q"]);
    dir.file(&out)
}

#[test]
fn render_writes_count_and_the_variance_of_the_mean() {
    let dir = Dir::new();
    let a = render_cli(&dir, "a", 1, SPP);
    let film = common::film_of(&dir.file("small.toml"), 1, SPP);
    let l = read_layers(&a);
    // the binary's image is the in-process film's, bit for bit
    assert_eq!(l.mean, film.mean_rgb());
    assert!(l.count.iter().all(|&n| n == SPP as f32), "count must be {SPP} everywhere");
    // variance.* is the variance of the mean: the sample variance
    // s² = (Σ L² − (Σ L)²/n)/(n − 1), divided by n
    let n = SPP as f64;
    let mut worst = 0.0f64;
    for (p, px) in film.pixels.iter().enumerate() {
        assert_eq!(px.count, SPP as u64);
        for c in 0..3 {
            let s2 = (px.sum_sq[c] - px.sum[c] * px.sum[c] / n) / (n - 1.0);
            let want = (s2 / n).max(0.0);
            let got = l.var[3 * p + c] as f64;
            let tol = 4.0 * U * want + 1e-12 * px.sum_sq[c] / (n * n);
            worst = worst.max((got - want).abs() / want.max(f64::MIN_POSITIVE));
            assert!((got - want).abs() <= tol, "pixel {p} channel {c}: variance {got}, want {want}");
            // and not the sample variance itself (off by the factor n)
            if want > 0.0 {
                assert!((got - s2).abs() > 0.5 * s2, "pixel {p}: variance.* looks like s², not s²/n");
            }
        }
    }
    eprintln!("variance.* vs s²/n from the film's sums: worst relative difference {worst:.2e}");
}

/// The largest error in the pooled variance of the mean that f32 inputs can explain:
/// each input mean is known to ±U·|m_k| and each variance to ±U·v_k (half an ulp), and the
/// output is rounded once more. First order in U; the last term covers f64 cancellation in
/// the reference computations.
fn variance_tolerance(ms: &[f64], vs: &[f64], ns: &[f64], pooled_var: f64) -> f64 {
    let n: f64 = ns.iter().sum();
    let mean: f64 = ms.iter().zip(ns).map(|(m, k)| m * k).sum::<f64>() / n;
    // D = Σ (n_k − 1) n_k v_k + Σ n_k (m_k − M)²; perturbing m_k moves the second sum by at
    // most 2 n_k |m_k − M| U |m_k| (the shift of M itself cancels to first order)
    let mut d_err = 0.0;
    for ((m, v), k) in ms.iter().zip(vs).zip(ns) {
        d_err += (k - 1.0) * k * v * U + 2.0 * k * (m - mean).abs() * U * m.abs();
    }
    let extra = 1e-13 * ms.iter().zip(ns).map(|(m, k)| k * m * m).sum::<f64>();
    (d_err + extra) / (n * (n - 1.0)) + 2.0 * U * pooled_var
}

/// Checks a merged render against (1) the count-weighted mean and the pooled variance of the
/// mean computed here in f64 from the inputs' layers by sums of squares, and (2) the film of
/// the union of the inputs' samples when `films` are given. Returns the worst error as a
/// fraction of the bound.
fn check_merge(inputs: &[Layers], merged: &Layers, films: Option<&[&Film]>) -> f64 {
    let mut worst_ratio = 0.0f64;
    for p in 0..(SIZE * SIZE) as usize {
        let ns: Vec<f64> = inputs.iter().map(|l| l.count[p] as f64).collect();
        let n: f64 = ns.iter().sum();
        assert_eq!(merged.count[p] as f64, n, "pixel {p}: count");
        let union = films.map(|fs| {
            let mut u = PixelSums::default();
            for f in fs {
                u.merge(&f.pixels[p]);
            }
            assert_eq!(u.count as f64, n, "pixel {p}: the files' counts are the films'");
            u
        });
        for c in 0..3 {
            let i = 3 * p + c;
            let ms: Vec<f64> = inputs.iter().map(|l| l.mean[i] as f64).collect();
            let vs: Vec<f64> = inputs.iter().map(|l| l.var[i] as f64).collect();

            // mean: the count-weighted average of the inputs, in f64
            let want = ms.iter().zip(&ns).map(|(m, k)| m * k).sum::<f64>() / n;
            let got = merged.mean[i] as f64;
            let tol = 2.0 * U * want.abs();
            assert!((got - want).abs() <= tol, "pixel {p} channel {c}: mean {got}, want {want}");
            // … and the mean of the union of samples (the inputs were rounded once more)
            if let Some(u) = &union {
                let truth = u.mean()[c];
                assert!((got - truth).abs() <= 2.0 * tol + 2.0 * U * truth.abs(), "pixel {p} channel {c}: mean {got} vs union {truth}");
            }

            // variance of the mean, by sums: S_k = n_k m_k, Q_k = (n_k − 1) n_k v_k + n_k m_k²,
            // pooled s² = (Σ Q_k − (Σ S_k)²/n)/(n − 1), variance of the mean s²/n
            let s: f64 = ms.iter().zip(&ns).map(|(m, k)| k * m).sum();
            let q: f64 = ms.iter().zip(&vs).zip(&ns).map(|((m, v), k)| (k - 1.0) * k * v + k * m * m).sum();
            let want = ((q - s * s / n) / (n - 1.0) / n).max(0.0);
            let got = merged.var[i] as f64;
            let tol = variance_tolerance(&ms, &vs, &ns, want);
            assert!((got - want).abs() <= tol, "pixel {p} channel {c}: variance {got}, want {want} ± {tol}");
            worst_ratio = worst_ratio.max((got - want).abs() / tol);
            // … and the union film's own variance of the mean
            if let Some(u) = &union {
                let truth = u.variance_of_mean()[c];
                assert!((got - truth).abs() <= tol, "pixel {p} channel {c}: variance {got} vs union {truth} ± {tol}");
                worst_ratio = worst_ratio.max((got - truth).abs() / tol);
            }
        }
    }
    worst_ratio
}

#[test]
fn merge_of_two_seeds_is_the_film_of_their_union() {
    let dir = Dir::new();
    let (a, b) = (render_cli(&dir, "a", 1, SPP), render_cli(&dir, "b", 2, SPP));
    let out = dir.ok_quiet(&["merge", "a.exr", "b.exr", "-o", "ab.exr"]);
    assert!(out.contains(&format!("merged 2 renders: {SIZE}x{SIZE}, {} spp -> ab.exr", 2 * SPP)), "{out}");
    let (la, lb) = (read_layers(&a), read_layers(&b));
    let scene = dir.file("small.toml");
    let (fa, fb) = (common::film_of(&scene, 1, SPP), common::film_of(&scene, 2, SPP));
    assert_eq!(la.mean, fa.mean_rgb(), "a.exr is the seed-1 film");
    assert_eq!(lb.mean, fb.mean_rgb(), "b.exr is the seed-2 film");
    let ratio = check_merge(&[la, lb], &read_layers(&dir.file("ab.exr")), Some(&[&fa, &fb]));
    eprintln!("merge of seeds 1 and 2: worst error {ratio:.2} of the f32 rounding bound");

    // the order of the inputs does not matter (to rounding)
    dir.ok_quiet(&["merge", "b.exr", "a.exr", "-o", "ba.exr", "-q"]);
    let (ab, ba) = (read_layers(&dir.file("ab.exr")), read_layers(&dir.file("ba.exr")));
    assert_eq!(ab.count, ba.count);
    for (x, y) in ab.mean.iter().zip(&ba.mean) {
        assert!((x - y).abs() as f64 <= 2.0 * U * x.abs() as f64, "{x} vs {y}");
    }
}

#[test]
fn merge_weights_each_render_by_its_count() {
    // unequal counts, 8 + 3 + 1 spp, where a plain average of the means would be far off;
    // merged at once, and in two steps (a merged file is an input like a render)
    let dir = Dir::new();
    let scene = small_cornell(&dir);
    render_cli(&dir, "a", 1, SPP);
    render_cli(&dir, "c", 3, 3);
    render_cli(&dir, "d", 4, 1);
    dir.ok_quiet(&["merge", "c.exr", "d.exr", "-o", "cd.exr", "-q"]);
    dir.ok_quiet(&["merge", "a.exr", "cd.exr", "-o", "a_cd.exr", "-q"]);
    let inputs = [read_layers(&dir.file("a.exr")), read_layers(&dir.file("c.exr")), read_layers(&dir.file("d.exr"))];
    let films = [common::film_of(&scene, 1, SPP), common::film_of(&scene, 3, 3), common::film_of(&scene, 4, 1)];
    for (l, f) in inputs.iter().zip(&films) {
        assert_eq!(l.mean, f.mean_rgb(), "each file is its film");
    }
    dir.ok_quiet(&["merge", "a.exr", "c.exr", "d.exr", "-o", "acd.exr", "-q"]);
    let merged = read_layers(&dir.file("acd.exr"));
    assert!(merged.count.iter().all(|&n| n == (SPP + 4) as f32));
    let ratio = check_merge(&inputs, &merged, Some(&[&films[0], &films[1], &films[2]]));
    eprintln!("merge of 8 + 3 + 1 spp: worst error {ratio:.2} of the f32 rounding bound");
    // merging in two steps: the inputs of the second step are a.exr and the merged cd.exr
    let two_step = read_layers(&dir.file("a_cd.exr"));
    let ratio = check_merge(&[read_layers(&dir.file("a.exr")), read_layers(&dir.file("cd.exr"))], &two_step, None);
    eprintln!("merge of 8 + (3 + 1) spp: worst error {ratio:.2} of the f32 rounding bound");
}

/// The 2x2 pair of `mcrt::image::metrics`' unit tests, pixel index 2·y + x:
/// image (1,1,1) (0.1,0,0) (1,3,2) (1,0,0.5); reference (1,1,1) (0,0,0) (2,2,2) (0.5,0.5,0.5).
fn write_pair(dir: &Dir) {
    let image = [1.0, 1.0, 1.0, 0.1, 0.0, 0.0, 1.0, 3.0, 2.0, 1.0, 0.0, 0.5];
    let reference = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 0.5, 0.5, 0.5];
    write_exr(&dir.file("i.exr"), 2, 2, &image, None, None);
    write_exr(&dir.file("r.exr"), 2, 2, &reference, None, None);
    let img = ImageLayers { width: 2, height: 2, rgb: &image, extra: vec![], mono: vec![], exposure: 0.0 };
    write_image(&dir.file("i.pfm"), &img).unwrap();
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-6 * want.abs().max(1e-6)
}

#[test]
fn compare_reports_the_hand_computed_metrics() {
    let dir = Dir::new();
    write_pair(&dir);
    let out = dir.ok_quiet(&["compare", "i.exr", "r.exr", "--json"]);
    assert_eq!(out.lines().count(), 1, "one JSON object on one line: {out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let keys: BTreeSet<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, BTreeSet::from(["mse", "rmse", "relmse", "mae", "smape", "mean", "ref_mean", "pixels"]));
    // the hand computations are written out in mcrt::image::metrics' tests
    let f = |k: &str| v[k].as_f64().unwrap();
    assert!(close(f("mse"), 2.51 / 12.0), "{v}");
    assert!(close(f("rmse"), (2.51f64 / 12.0).sqrt()), "{v}");
    assert!(close(f("relmse"), (1.0 + 2.0 / 4.01 + 2.0 * 0.25 / 0.26) / 12.0), "{v}");
    assert!(close(f("mae"), 3.1 / 12.0), "{v}");
    assert!(close(f("smape"), 43.0 / 180.0), "{v}");
    for (k, want) in [("mean", [0.775, 1.0, 0.875]), ("ref_mean", [0.875; 3])] {
        let got: Vec<f64> = v[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(got.len() == 3 && got.iter().zip(want).all(|(g, w)| close(*g, w)), "{k}: {got:?}");
    }
    assert_eq!(v["pixels"].as_u64(), Some(4));

    // a PFM image reads the same
    let pfm: serde_json::Value = serde_json::from_str(&dir.ok_quiet(&["compare", "i.pfm", "r.exr", "--json"])).unwrap();
    assert_eq!(pfm, v);

    // plain output: one line per metric
    let plain = dir.ok_quiet(&["compare", "i.exr", "r.exr"]);
    let names: Vec<&str> = plain.lines().map(|l| l.split_whitespace().next().unwrap()).collect();
    assert_eq!(names, ["pixels", "mse", "rmse", "relmse", "mae", "smape", "mean", "ref_mean"], "{plain}");
    assert!(plain.contains("epsilon 0.01"), "{plain}");

    // an image against itself
    let same: serde_json::Value = serde_json::from_str(&dir.ok_quiet(&["compare", "r.exr", "r.exr", "--json"])).unwrap();
    for k in ["mse", "rmse", "relmse", "mae", "smape"] {
        assert_eq!(same[k].as_f64(), Some(0.0), "{k}");
    }
}

/// Width and height from a PNG's IHDR chunk (bytes 16..24, big-endian).
fn png_size(p: &Path) -> (u32, u32) {
    let b = std::fs::read(p).expect("read png");
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", p.display());
    (u32::from_be_bytes(b[16..20].try_into().unwrap()), u32::from_be_bytes(b[20..24].try_into().unwrap()))
}

#[test]
fn compare_crop_and_error_maps() {
    let dir = Dir::new();
    write_pair(&dir);
    // crop x=1, y=0, w=1, h=2: pixels (1,0) and (1,1); MSE (0.01 + 0.25 + 0.25)/6 = 0.085
    let out = dir.ok_quiet(&["compare", "i.exr", "r.exr", "--crop", "1,0,1,2", "--json", "--diff", "d.png", "--diff-abs", "a.png"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["pixels"].as_u64(), Some(2));
    assert!(close(v["mse"].as_f64().unwrap(), 0.085), "{v}");
    // signed errors of the crop: 0.1/3 and 0, so the scale is 0.1/3; absolute: 0.1/3, 1/3
    assert!(close(v["diff_scale"].as_f64().unwrap(), 0.1 / 3.0), "{v}");
    assert!(close(v["diff_abs_scale"].as_f64().unwrap(), 1.0 / 3.0), "{v}");
    assert_eq!(png_size(&dir.file("d.png")), (1, 2));
    assert_eq!(png_size(&dir.file("a.png")), (1, 2));

    let plain = dir.ok_quiet(&["compare", "i.exr", "r.exr", "--diff", "full.png"]);
    assert!(plain.lines().any(|l| l.starts_with("diff ") && l.contains("full.png")), "{plain}");
    assert_eq!(png_size(&dir.file("full.png")), (2, 2));
}

#[test]
fn compare_bad_input() {
    let dir = Dir::new();
    write_pair(&dir);
    write_exr(&dir.file("big.exr"), 3, 2, &[0.5; 18], None, None);
    std::fs::write(dir.file("junk.exr"), b"this is not an EXR file").unwrap();
    let mut nan = [0.25f32; 12];
    nan[4] = f32::NAN; // pixel (1,0), channel G
    write_exr(&dir.file("nan.exr"), 2, 2, &nan, None, None);

    dir.fails(&["compare", "i.exr", "big.exr"], &["big.exr: size: 3x2, but i.exr is 2x2"]);
    dir.fails(&["compare", "junk.exr", "r.exr"], &["junk.exr: not a readable EXR file"]);
    dir.fails(&["compare", "i.exr", "missing.exr"], &["missing.exr: No such file"]);
    dir.fails(&["compare", "i.exr", "r.png"], &["r.png: unknown image extension"]);
    dir.fails(&["compare", "nan.exr", "r.exr"], &["nan.exr: channel `G`: pixel (1,0): NaN"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--crop", "1,1,2,1"], &["--crop: x + w = 3 exceeds the image width 2"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--crop", "0,2,1,1"], &["--crop: y + h = 3 exceeds the image height 2"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--crop", "0,0,1"], &["--crop: expected x,y,w,h"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--crop", "0,0,0,1"], &["--crop: w and h must be at least 1"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--diff", "d.exr"], &["--diff: d.exr: must be a .png file"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--diff", "d.png", "--diff-abs", "d.png"], &["--diff-abs: d.png: the same file as --diff"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--diff", "no/such/d.png"], &["no/such/d.png: output folder"]);
    // an error after the maps were asked for still writes none
    dir.fails(&["compare", "i.exr", "big.exr", "--diff", "d.png", "--diff-abs", "a.png"], &["big.exr: size"]);
    dir.fails(&["compare", "i.exr", "r.exr", "--crop", "5,0,1,1", "--diff", "d.png"], &["--crop"]);
    dir.fails(&["compare", "i.exr"], &[]);
}

#[test]
fn merge_bad_input() {
    let dir = Dir::new();
    let (rgb, var, count) = ([0.5f32; 12], [0.01f32; 12], [4.0f32; 4]);
    write_exr(&dir.file("a.exr"), 2, 2, &rgb, Some(&var), Some(&count));
    write_exr(&dir.file("b.exr"), 2, 2, &rgb, Some(&var), Some(&count));
    write_exr(&dir.file("nocount.exr"), 2, 2, &rgb, Some(&var), None);
    write_exr(&dir.file("novar.exr"), 2, 2, &rgb, None, Some(&count));
    write_exr(&dir.file("wide.exr"), 4, 1, &rgb, Some(&var), Some(&count));
    write_exr(&dir.file("half.exr"), 2, 2, &rgb, Some(&var), Some(&[4.0, 4.0, 1.5, 4.0]));
    std::fs::write(dir.file("junk.exr"), b"not an EXR").unwrap();
    write_image(&dir.file("a.pfm"), &ImageLayers { width: 2, height: 2, rgb: &rgb, extra: vec![], mono: vec![], exposure: 0.0 }).unwrap();

    dir.fails(&["merge", "a.exr", "nocount.exr", "-o", "m.exr"], &["nocount.exr: channel `count`: missing", "merge needs"]);
    dir.fails(&["merge", "novar.exr", "a.exr", "-o", "m.exr"], &["novar.exr: channel `variance.R`: missing"]);
    dir.fails(&["merge", "a.exr", "wide.exr", "-o", "m.exr"], &["wide.exr: size: 4x1, but a.exr is 2x2"]);
    dir.fails(&["merge", "a.exr", "half.exr", "-o", "m.exr"], &["half.exr: channel `count`: pixel (0,1): 1.5 is not a whole number"]);
    dir.fails(&["merge", "a.exr", "junk.exr", "-o", "m.exr"], &["junk.exr: not a readable EXR file"]);
    dir.fails(&["merge", "a.exr", "gone.exr", "-o", "m.exr"], &["gone.exr: No such file"]);
    dir.fails(&["merge", "a.exr", "a.pfm", "-o", "m.exr"], &["a.pfm: not an .exr file; merge needs"]);
    dir.fails(&["merge", "a.exr", "b.exr", "-o", "m.png"], &["-o: m.png: must be an .exr file"]);
    dir.fails(&["merge", "a.exr", "b.exr", "-o", "no/such/m.exr"], &["no/such/m.exr: output folder"]);
    dir.fails(&["merge", "a.exr", "-o", "m.exr"], &[]);
    dir.fails(&["merge", "a.exr", "b.exr"], &["--output"]);

    // and the good pair merges: 4 + 4 samples of the same mean, each with s² = 4·0.01
    // pooled s² = (3·0.04 + 3·0.04 + 0)/7 = 0.24/7, variance of the mean 0.24/56
    dir.ok_quiet(&["merge", "a.exr", "b.exr", "-o", "m.exr", "-q"]);
    let m = read_exr_channels(&dir.file("m.exr")).unwrap();
    assert!(m.get("count").unwrap().iter().all(|&n| n == 8.0));
    assert!(m.get("R").unwrap().iter().all(|&v| v == 0.5));
    for &v in m.get("variance.G").unwrap() {
        assert!((v as f64 - 0.24 / 56.0).abs() < 1e-9, "{v}");
    }
}

/// `--adaptive`: the `count` layer holds each pixel's own count, which after the pilot
/// varies from pixel to pixel and averages the spp asked for, the summary line gives the
/// pilot and the range of the counts, and the thread count changes neither the counts nor
/// the colour.
#[test]
fn adaptive_render_writes_each_pixel_count() {
    let dir = Dir::new();
    small_cornell(&dir);
    let render = |threads: &str, out: &str| {
        let args = ["render", "small.toml", "--spp", "8", "--adaptive", "2", "--sampler", "sobol", "--threads", threads, "-o", out];
        let summary = dir.ok(&args);
        (read_layers(&dir.file(out)), summary)
    };
    let (l, summary) = render("1", "a.exr");
    let (lo, hi) = l.count.iter().fold((f32::MAX, 0f32), |(lo, hi), &n| (lo.min(n), hi.max(n)));
    assert!(summary.contains(&format!(", adaptive after a 2-spp pilot ({lo} to {hi} spp in a pixel)")), "{summary}");
    assert!(l.count.iter().all(|&n| n >= 2.0 && n.fract() == 0.0), "{:?}", l.count);
    assert!(l.count.iter().any(|&n| n > 8.0) && l.count.iter().any(|&n| n < 8.0), "the counts did not adapt: {:?}", l.count);
    let mean = l.count.iter().map(|&n| n as f64).sum::<f64>() / l.count.len() as f64;
    assert!((mean - 8.0).abs() < 0.5, "mean count {mean}");
    let (b, _) = render("2", "b.exr");
    assert_eq!((&l.mean, &l.count), (&b.mean, &b.count), "1 thread vs 2 threads");
    // the scene file's `[sampler] adaptive = 2` is the flag's `--adaptive 2`
    let text = std::fs::read_to_string(dir.file("small.toml")).unwrap();
    assert!(text.contains("[sampler]\n"), "{text}");
    dir.write("adaptive.toml", text.replacen("[sampler]\n", "[sampler]\nadaptive = 2\n", 1));
    dir.ok_quiet(&["render", "adaptive.toml", "--spp", "8", "--sampler", "sobol", "--threads", "2", "-o", "c.exr", "-q"]);
    let c = read_layers(&dir.file("c.exr"));
    assert_eq!((l.mean, l.count), (c.mean, c.count), "[sampler] adaptive = 2 vs --adaptive 2");
}
