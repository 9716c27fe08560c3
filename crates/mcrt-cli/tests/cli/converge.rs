//! `mcrt converge` through the binary.
//!
//! The slope test renders the Cornell box at 32×32 pixels. Its reference is rendered here,
//! in-process, with the scene's own estimator (path, max_depth 8) at 4096 spp and another
//! seed, and written as an EXR file with its variance layer. Only rows 7 to 31 are compared
//! (`--crop 0,7,32,25`): the rows above hold the light seen directly. A pixel on the light's
//! edge is a coin toss between about 18 and about 0.5 per sample, and the dozen such pixels
//! would carry most of the RMSE, so the curve would follow their luck.
//!
//! **Why the band cannot fail by accident.** The run is deterministic. Samples depend on
//! (seed, pixel, index) only, and the seeds are fixed, so every run of this test, on any
//! machine and with any number of threads, measures the same slope. What the band must
//! cover is the spread over seeds. A change in the renderer that redraws the random numbers
//! is in effect a new seed. When the test was written, 40 seeds against one
//! reference, and again against a reference of a different seed, gave slopes with mean
//! −0.499 and standard deviation 0.020 (minimum −0.556, maximum −0.462). The expected
//! slope is not exactly −1/2, because the reference's own noise adds a constant to every
//! MSE: `E[MSE(n)] = V/n + V/N_ref` for an estimator of per-sample variance `V` and a
//! reference of `N_ref` spp of the same estimator. The test fits the same least squares to
//! `½ ln(1/n + 1/N_ref)` and gets −0.4956, and the band is that value ± 0.10, five standard
//! deviations. A normal tail puts the chance that a fresh seed falls outside below 10⁻⁶.
//! An estimator that converges at another rate would fall outside: correlated passes, a
//! reference that shares the image's samples, or a bias give slopes near 0 or well below −1/2.
//!
//! The biased estimator is path tracing with `max_depth=2`, which is direct light only.
//! It is measured against the same full reference. Its MSE is `B² + V₂/n + V/N_ref` with
//! a squared bias `B²` (the missing indirect light) that dominates from the first few spp
//! on. Over the last five steps (16 to 256 spp) the fitted slope lay between −0.01 and 0.00
//! on each of the 12 seeds tried. The test asks for a slope above −0.25, half way to −1/2. The unbiased run
//! against the very same reference shows that the flattening does not come from the
//! reference.

use crate::common;

use common::Dir;
use mcrt::image::{write_image, RenderLayers};
use std::path::Path;

const SIZE: u32 = 32;
/// Samples per pixel of the reference: 16 times the last step.
const REF_SPP: u32 = 4096;
const REF_SEED: u64 = 1000;
const STEPS: [u32; 9] = [1, 2, 4, 8, 16, 32, 64, 128, 256];
/// Rows 7..31: everything below the light.
const CROP: &str = "0,7,32,25";
/// Half-width of the band around the expected slope: five standard deviations of the
/// slope over seeds (see the module documentation).
const BAND: f64 = 0.10;

/// Renders `scene` in-process with its own integrator and writes the film (colour, variance
/// of the mean, count) to `out`.
fn render_reference(scene: &Path, spp: u32, seed: u64, out: &Path) {
    write_image(out, &RenderLayers::from_film(&common::film_of(scene, seed, spp)).layers(0.0)).expect("write reference");
}

/// One row of convergence.csv.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Row {
    spp: u32,
    seconds: f64,
    rmse: f64,
    relmse: f64,
}

fn read_csv(p: &Path) -> Vec<Row> {
    let text = std::fs::read_to_string(p).expect("read convergence.csv");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("spp,seconds,rmse,relmse"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 4, "{l}");
            Row { spp: f[0].parse().unwrap(), seconds: f[1].parse().unwrap(), rmse: f[2].parse().unwrap(), relmse: f[3].parse().unwrap() }
        })
        .collect()
}

/// Least-squares slope of ln y on ln x.
fn slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0.ln()).sum::<f64>() / n, pts.iter().map(|p| p.1.ln()).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0.ln() - mx) * (p.1.ln() - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0.ln() - mx).powi(2)).sum();
    sxy / sxx
}

/// The number after `prefix` on the line of `stdout` that starts with it.
fn printed(stdout: &str, prefix: &str) -> f64 {
    let line = stdout.lines().find(|l| l.starts_with(prefix)).unwrap_or_else(|| panic!("no line `{prefix}` in {stdout}"));
    line[prefix.len()..].split_whitespace().next().unwrap().parse().unwrap_or_else(|_| panic!("{line}"))
}

fn spp_list() -> String {
    STEPS.map(|n| n.to_string()).join(",")
}

#[test]
fn unbiased_path_falls_as_one_over_root_n_and_a_truncated_one_flattens() {
    let dir = Dir::new();
    let scene = dir.small_cornell("small.toml", SIZE);
    let reference = dir.file("ref.exr");
    render_reference(&scene, REF_SPP, REF_SEED, &reference);
    let (scene_s, ref_s) = (scene.to_str().unwrap(), reference.to_str().unwrap());
    let list = spp_list();
    // one estimator over the steps, measured on the crop, into the folder `out`
    let converge = |spec: &str, out: &str| {
        dir.ok(&["converge", scene_s, "-i", spec, "--reference", ref_s, "--spp", &list, "--crop", CROP, "--seed", "1", "--out", out])
    };

    // the scene's own estimator: path tracing, max_depth 8
    let out = converge("path", "unbiased");
    let rows = read_csv(&dir.file("unbiased/convergence.csv"));
    assert_eq!(rows.iter().map(|r| r.spp).collect::<Vec<_>>(), STEPS);
    // one film, growing: the seconds add up
    assert!(rows.windows(2).all(|w| w[1].seconds >= w[0].seconds), "{rows:?}");
    let got = slope(&rows.iter().map(|r| (r.spp as f64, r.rmse)).collect::<Vec<_>>());
    assert!((printed(&out, "slope: ") - got).abs() <= 0.005 + 1e-9, "printed slope vs the CSV's: {got}\n{out}");
    let expected = slope(&STEPS.map(|n| (n as f64, (1.0 / n as f64 + 1.0 / REF_SPP as f64).sqrt())));
    assert!((expected + 0.4956).abs() < 1e-3, "{expected}");
    assert!((got - expected).abs() <= BAND, "slope {got:.4}, expected {expected:.4} ± {BAND}\n{out}");
    // relMSE falls too, at about twice the rate (not tested tightly: it is not the fitted line)
    assert!(rows[8].relmse < rows[0].relmse / 50.0, "{rows:?}");
    let svg = std::fs::read_to_string(dir.file("unbiased/convergence.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("RMSE against spp") && svg.contains("relMSE against time"));

    // direct light only, against the same full reference: the bias takes over
    let out = converge("path:max_depth=2", "biased");
    let rows = read_csv(&dir.file("biased/convergence.csv"));
    let tail: Vec<(f64, f64)> = rows[4..].iter().map(|r| (r.spp as f64, r.rmse)).collect();
    let tail_slope = slope(&tail);
    assert!(tail_slope > -0.25, "a biased estimator must flatten out: tail slope {tail_slope:.4}\n{out}");
    assert!((printed(&out, "slope of the last 5 steps: ") - tail_slope).abs() <= 0.005 + 1e-9, "{out}");
    // and it stays far above the unbiased one's error at 256 spp
    let unbiased = read_csv(&dir.file("unbiased/convergence.csv"));
    assert!(rows[8].rmse > 3.0 * unbiased[8].rmse, "{rows:?} vs {unbiased:?}");
}

#[test]
fn a_growing_film_equals_renders_from_scratch_and_time_steps_add_up() {
    let dir = Dir::new();
    let scene = dir.small_cornell("tiny.toml", 12);
    let reference = dir.file("ref.exr");
    render_reference(&scene, 64, 7, &reference);
    let (scene_s, ref_s) = (scene.to_str().unwrap(), reference.to_str().unwrap());
    // 2 → 5 → 9 grows one film; 9, 5, 2 starts a new film at every step
    dir.ok(&["converge", scene_s, "--reference", ref_s, "--spp", "2,5,9", "--out", "up", "-q"]);
    dir.ok(&["converge", scene_s, "--reference", ref_s, "--spp", "9,5,2", "--out", "down", "-q"]);
    let up = read_csv(&dir.file("up/convergence.csv"));
    let mut down = read_csv(&dir.file("down/convergence.csv"));
    down.reverse();
    for (u, d) in up.iter().zip(&down) {
        assert_eq!((u.spp, u.rmse, u.relmse), (d.spp, d.rmse, d.relmse), "the same image either way");
    }

    let out = dir.ok(&["converge", scene_s, "--reference", ref_s, "--time", "0.05,0.1,0.2", "--out", "timed"]);
    let rows = read_csv(&dir.file("timed/convergence.csv"));
    assert_eq!(rows.len(), 3, "{out}");
    for (r, t) in rows.iter().zip([0.05, 0.1, 0.2]) {
        assert!(r.seconds >= t, "a step ends after its time: {rows:?}");
    }
    // a step renders more passes only when the film's time is still short of it (a pass can
    // overshoot a step, most on tiny films, whose first pass is a poor clock)
    for (k, t) in [(1, 0.1), (2, 0.2)] {
        let (prev, cur) = (rows[k - 1], rows[k]);
        if prev.seconds < t {
            assert!(cur.spp > prev.spp, "the film grows: {rows:?}");
        } else {
            assert_eq!(cur, prev, "nothing to add: {rows:?}");
        }
    }
    assert!(out.contains("slope: "), "{out}");
}

#[test]
fn size_renders_a_built_in_scene_at_another_film_size() {
    // the 9x9 reference fits `other.toml` (a 9x9 cornell) and `cornell --size 9x9` alike, and
    // the two runs measure the same images: the same scene at the same size
    let dir = Dir::new();
    let other = dir.small_cornell("other.toml", 9);
    let reference = dir.file("ref9.exr");
    render_reference(&other, 16, 3, &reference);
    let r = reference.to_str().unwrap();
    dir.ok(&["converge", "cornell", "--size", "9x9", "--reference", r, "--spp", "1,2", "--out", "sized", "-q"]);
    dir.ok(&["converge", other.to_str().unwrap(), "--reference", r, "--spp", "1,2", "--out", "file", "-q"]);
    let (sized, file) = (read_csv(&dir.file("sized/convergence.csv")), read_csv(&dir.file("file/convergence.csv")));
    assert_eq!(sized.len(), 2);
    for (a, b) in sized.iter().zip(&file) {
        assert_eq!((a.spp, a.rmse, a.relmse), (b.spp, b.rmse, b.relmse), "the same renders");
    }
    dir.fails(
        &["converge", "cornell", "--size", "9x8", "--reference", r, "--spp", "1,2", "--out", "o"],
        &["size: 9x9, but the scene renders 9x8"],
    );
}

#[test]
fn bad_input_is_one_line_and_writes_nothing() {
    let dir = Dir::new();
    let scene = dir.small_cornell("tiny.toml", 8);
    let other = dir.small_cornell("other.toml", 9);
    let (reference, wrong) = (dir.file("ref.exr"), dir.file("ref9.exr"));
    render_reference(&scene, 4, 1, &reference);
    render_reference(&other, 4, 1, &wrong);
    std::fs::write(dir.file("a-file"), "x").unwrap();
    let s = scene.to_str().unwrap();
    let r = reference.to_str().unwrap();
    let w = wrong.to_str().unwrap();
    let base = |extra: &[&'static str]| -> Vec<String> {
        let mut v: Vec<String> = ["converge", s, "--reference", r, "--out", "out"].iter().map(|x| x.to_string()).collect();
        v.extend(extra.iter().map(|x| x.to_string()));
        v
    };
    let check = |args: Vec<String>, needle: &str| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        dir.fails(&a, &[needle]);
    };
    check(base(&["--spp", "1,x"]), "--spp: `x`: expected a whole number");
    check(base(&["--spp", "0,2"]), "--spp: 0: must be in 1..=");
    check(base(&["--spp", "4"]), "--spp: `4`: needs at least two different values");
    check(base(&["--time", "1,0.5"]), "--time: 0.5 after 1: the times must increase");
    check(base(&[]), "--spp or --time");
    check(base(&["--spp", "1,2", "--time", "1,2"]), "cannot be used with");
    check(base(&["--spp", "1,2", "-i", "path:lighting=bogus"]), "lighting");
    check(base(&["--spp", "1,2", "-i", "nosuch"]), "unknown integrator `nosuch`");
    check(base(&["--spp", "1,2", "--crop", "0,0,9,1"]), "--crop: x + w = 9 exceeds the image width 8");
    check(base(&["--spp", "2,4", "--sampler", "stratified"]), "--spp: the stratified sampler needs a square number");
    check(base(&["--time", "0.1,0.2", "--sampler", "stratified"]), "stratified sampler needs a planned sample count");
    check(
        vec![
            "converge".into(),
            "nosuchscene".into(),
            "--reference".into(),
            r.into(),
            "--spp".into(),
            "1,2".into(),
            "--out".into(),
            "out".into(),
        ],
        "nosuchscene: scene: no such file or built-in scene",
    );
    check(
        vec!["converge".into(), s.into(), "--reference".into(), w.into(), "--spp".into(), "1,2".into(), "--out".into(), "out".into()],
        "size: 9x9, but the scene renders 8x8",
    );
    check(
        vec![
            "converge".into(),
            s.into(),
            "--reference".into(),
            "missing.exr".into(),
            "--spp".into(),
            "1,2".into(),
            "--out".into(),
            "out".into(),
        ],
        "missing.exr",
    );
    check(vec!["converge".into(), s.into(), "--spp".into(), "1,2".into(), "--out".into(), "out".into()], "--reference: required");
    check(
        vec!["converge".into(), s.into(), "--reference".into(), r.into(), "--spp".into(), "1,2".into(), "--out".into(), "a-file".into()],
        "--out: a-file: exists and is not a folder",
    );
    check(
        vec![
            "converge".into(),
            s.into(),
            "--reference".into(),
            r.into(),
            "--spp".into(),
            "1,2".into(),
            "--out".into(),
            "no/such/dir".into(),
        ],
        "the parent folder `no/such` does not exist",
    );
}
