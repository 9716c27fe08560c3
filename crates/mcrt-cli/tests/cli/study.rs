//! `mcrt study` through the binary, on small Cornell boxes.
//!
//! - The page and its files: one picture, one signed and one absolute error map per
//!   estimator, the reference, the plot; relative links only, no script, inline CSS. The table
//!   (results.csv) agrees with `mcrt compare` run on the saved EXR files, and its efficiency
//!   is 1/(relMSE·seconds). A rendered reference has the stated budget.
//! - With `--reference` and `--time`, nothing is rendered but the estimators, each for at
//!   least its time.
//! - In headless Chromium every image of the page loads, and a missing or broken image is
//!   reported as such (`scripts/check_study_page.sh`; skipped with a message when no browser
//!   can be had).
//! - Bad input: one line `error: …`, exit code 2, nothing written.

use crate::common;

use common::Dir;
use std::io::Write as _;
use std::path::Path;
use std::process::Command;

/// The rows of results.csv as (field name → value) maps; fields in quotes may hold commas.
fn read_results(p: &Path) -> Vec<std::collections::HashMap<String, String>> {
    fn fields(line: &str) -> Vec<String> {
        let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '"' if quoted && chars.peek() == Some(&'"') => {
                    cur.push('"');
                    chars.next();
                }
                '"' => quoted = !quoted,
                ',' if !quoted => out.push(std::mem::take(&mut cur)),
                c => cur.push(c),
            }
        }
        out.push(cur);
        out
    }
    let text = std::fs::read_to_string(p).expect("read results.csv");
    let mut lines = text.lines();
    let head = fields(lines.next().expect("header"));
    lines.map(|l| head.iter().cloned().zip(fields(l)).collect()).collect()
}

/// Every `src="…"` and `href="…"` value of the page.
fn links(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let end = rest.find('"').expect("closing quote");
            out.push(rest[..end].to_string());
            rest = &rest[end..];
        }
    }
    out
}

fn num(m: &std::collections::HashMap<String, String>, k: &str) -> f64 {
    m[k].parse().unwrap_or_else(|_| panic!("{k}: {:?}", m[k]))
}

#[test]
fn the_page_shows_every_estimator_and_its_numbers() {
    let dir = Dir::new();
    let scene = dir.small_cornell("small.toml", 24);
    let specs = ["path", "path:lighting=nee", "direct:strategy=light"];
    let mut args = vec!["study", scene.to_str().unwrap()];
    for s in &specs {
        args.extend(["-i", s]);
    }
    args.extend(["--spp", "16", "--out", "page"]);
    let out = dir.ok_quiet(&args);
    // the reference's budget is stated in the terminal and on the page: 16 × 16 spp, seed 1
    assert!(out.contains("reference: rendering path:max_depth=8,rr_depth=5 for 256 spp with seed 1"), "{out}");
    let page = dir.file("page");
    let html = std::fs::read_to_string(page.join("index.html")).unwrap();
    assert!(html.contains("budget 256 spp (reached 256 spp"), "the page states the reference's budget");

    // self-contained: inline CSS, no script, every link relative and to a file that exists
    assert!(html.contains("<style>") && !html.contains("<script") && !html.contains("<link"));
    let links = links(&html);
    for l in &links {
        assert!(!l.contains(':') && !l.starts_with('/') && !l.contains(".."), "not a relative link: {l}");
        assert!(page.join(l).is_file(), "{l} is missing");
    }
    for k in 1..=3 {
        for suffix in [".png", "-signed.png", "-abs.png"] {
            let name = format!("estimator-{k}{suffix}");
            assert!(links.contains(&name), "the page does not show {name}");
        }
        assert!(page.join(format!("estimator-{k}.exr")).is_file());
    }
    for name in ["reference.png", "convergence.svg", "reference.exr", "results.csv", "convergence.csv"] {
        assert!(links.iter().any(|l| l == name), "the page does not link {name}");
    }
    let svg = std::fs::read_to_string(page.join("convergence.svg")).unwrap();
    assert!(svg.contains("relMSE against time") && specs.iter().all(|s| svg.contains(s)), "one curve per estimator");

    // the table: spp reached, efficiency = 1/(relMSE·seconds), and metrics that `mcrt
    // compare` finds again on the saved files
    let rows = read_results(&page.join("results.csv"));
    assert_eq!(rows.len(), 3);
    for (k, (row, spec)) in rows.iter().zip(specs).enumerate() {
        assert_eq!(row["spec"], spec);
        assert_eq!(row["spp"], "16");
        let (rel, secs, eff) = (num(row, "relmse"), num(row, "seconds"), num(row, "efficiency"));
        assert!(rel > 0.0 && secs > 0.0);
        // the file holds seconds to 1e-6 and the others to six digits
        assert!((eff * rel * secs - 1.0).abs() < 1e-5 + 5e-7 / secs, "efficiency {eff} vs 1/({rel}·{secs})");
        let json = dir.ok_quiet(&["compare", &format!("page/estimator-{}.exr", k + 1), "page/reference.exr", "--json"]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let (c_rmse, c_rel) = (v["rmse"].as_f64().unwrap(), v["relmse"].as_f64().unwrap());
        assert!((c_rel - rel).abs() <= 1e-6 * rel, "relmse {rel} vs compare {c_rel}");
        assert!((c_rmse - num(row, "rmse")).abs() <= 1e-6 * c_rmse, "rmse vs compare {c_rmse}");
        assert!(html.contains(&format!("<td><code>{spec}</code>")), "the table has a row for {spec}");
    }
    // every estimator is measured at 1, 2, 4, 8 and 16 spp
    let conv = std::fs::read_to_string(page.join("convergence.csv")).unwrap();
    assert_eq!(conv.lines().next(), Some("estimator,spec,spp,seconds,rmse,relmse"));
    for k in 1..=3 {
        let spps: Vec<&str> =
            conv.lines().skip(1).filter(|l| l.starts_with(&format!("{k},"))).map(|l| l.split(',').rev().nth(3).unwrap()).collect();
        assert_eq!(spps, ["1", "2", "4", "8", "16"], "{conv}");
    }
    // the rendered reference is a render's EXR: 256 spp in every pixel
    let ch = mcrt::image::read_exr_channels(&page.join("reference.exr")).unwrap();
    assert!(ch.get("count").unwrap().iter().all(|&n| n == 256.0));
    assert!(ch.get("variance.R").is_some());
}

#[test]
fn a_given_reference_and_equal_time() {
    let dir = Dir::new();
    let scene = dir.small_cornell("small.toml", 16);
    let s = scene.to_str().unwrap();
    dir.ok_quiet(&["render", s, "--spp", "64", "--seed", "9", "-o", "ref.exr", "-q"]);
    let out = dir.ok_quiet(&[
        "study",
        s,
        "-i",
        "path",
        "-i",
        "path:lighting=implicit",
        "--time",
        "0.2",
        "--reference",
        "ref.exr",
        "--out",
        "timed",
    ]);
    assert!(!out.contains("rendering"), "nothing but the estimators is rendered: {out}");
    let page = dir.file("timed");
    assert!(!page.join("reference.exr").exists());
    let html = std::fs::read_to_string(page.join("index.html")).unwrap();
    assert!(html.contains("The reference is the file <code>ref.exr</code>"), "the page names the reference");
    assert!(html.contains("equal time"));
    for row in read_results(&page.join("results.csv")) {
        assert!(num(&row, "seconds") >= 0.2, "each estimator renders for at least its time: {row:?}");
    }
}

#[test]
fn size_sets_the_film_of_every_render() {
    // a built-in scene at another size: the rendered reference and each estimator's image
    // have that size, and a reference of the scene's own size is refused
    let dir = Dir::new();
    dir.ok_quiet(&["study", "cornell", "--size", "10x6", "-i", "path", "-i", "path:lighting=nee", "--spp", "2", "--out", "page", "-q"]);
    for name in ["reference.exr", "estimator-1.exr", "estimator-2.exr"] {
        let img = mcrt::image::read_exr_channels(&dir.file("page").join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!((img.width, img.height), (10, 6), "{name}");
    }
    dir.fails(
        &["study", "cornell", "--size", "12x6", "-i", "path", "--spp", "2", "--reference", "page/reference.exr", "--out", "other"],
        &["page/reference.exr: size: 10x6, but the scene renders 12x6"],
    );
    dir.fails(&["study", "cornell", "--size", "0x6", "-i", "path", "--spp", "2", "--out", "other"], &["--size"]);
}

#[test]
fn every_image_of_the_page_loads_in_chromium() {
    let dir = Dir::new();
    let scene = dir.small_cornell("tiny.toml", 12);
    dir.ok_quiet(&["study", scene.to_str().unwrap(), "-i", "path", "-i", "direct:strategy=bsdf", "--spp", "4", "--out", "page", "-q"]);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/check_study_page.sh");
    let marker = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chromium-install-tried");
    let check = |page: &Path| {
        let out = Command::new("bash").arg(&script).arg(page).env("MCRT_BROWSER_INSTALL_MARKER", &marker).output().expect("run bash");
        (out.status.code(), String::from_utf8_lossy(&out.stdout).trim().to_string(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let index = dir.file("page/index.html");
    let (code, stdout, stderr) = check(&index);
    if code == Some(77) {
        // written to the terminal directly, past the test harness's capture of println!
        let _ = writeln!(std::io::stderr(), "\nevery_image_of_the_page_loads_in_chromium: skipped, no browser: {stdout}");
        return;
    }
    // 2 estimators × (picture, signed, absolute) + the reference + the plot
    assert_eq!((code, stdout.as_str()), (Some(0), "IMAGE-CHECK loaded=8 broken=0"), "stderr: {stderr}");
    // and the check does see a missing file and a file that is not an image
    std::fs::remove_file(dir.file("page/estimator-2-abs.png")).unwrap();
    std::fs::write(dir.file("page/convergence.svg"), "not an image").unwrap();
    let (code, stdout, _) = check(&index);
    assert_eq!(code, Some(1), "{stdout}");
    assert!(
        stdout.starts_with("IMAGE-CHECK loaded=6 broken=2") && stdout.contains("estimator-2-abs.png") && stdout.contains("convergence.svg"),
        "{stdout}"
    );
}

#[test]
fn bad_input_is_one_line_and_writes_nothing() {
    let dir = Dir::new();
    let scene = dir.small_cornell("tiny.toml", 8);
    let other = dir.small_cornell("other.toml", 9);
    let s = scene.to_str().unwrap();
    dir.ok_quiet(&["render", other.to_str().unwrap(), "--spp", "2", "-o", "ref9.exr", "-q"]);
    dir.ok_quiet(&["render", s, "--spp", "2", "-o", "ref8.exr", "-q"]);
    std::fs::write(dir.file("a-file"), "x").unwrap();
    let with = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = ["study", s, "-i", "path"].iter().map(|x| x.to_string()).collect();
        v.extend(extra.iter().map(|x| x.to_string()));
        v
    };
    let check = |args: Vec<String>, needle: &str| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        dir.fails(&a, &[needle]);
    };
    check(with(&["--spp", "2", "--out", "o", "-i", "path:max_depth=x"]), "max_depth");
    check(with(&["--spp", "2", "--out", "o", "-i", "bogus"]), "unknown integrator `bogus`");
    check(with(&["--spp", "2", "--out", "o", "--reference", "ref9.exr"]), "ref9.exr: size: 9x9, but the scene renders 8x8");
    check(with(&["--spp", "2", "--out", "o", "--reference", "nope.exr"]), "nope.exr");
    check(with(&["--spp", "2", "--out", "a-file"]), "--out: a-file: exists and is not a folder");
    check(with(&["--spp", "2", "--out", "missing/o"]), "does not exist");
    check(with(&["--out", "o"]), "--time or --spp");
    check(with(&["--spp", "0", "--out", "o"]), "--spp: must be in 1..=");
    check(with(&["--time", "-1", "--out", "o"]), "");
    check(with(&["--time", "0", "--out", "o"]), "--time: must be a positive number of seconds");
    check(with(&["--spp", "2", "--time", "1", "--out", "o"]), "cannot be used with");
    check(with(&["--spp", "2", "--out", "o", "--reference", "ref8.exr", "--reference-spp", "8"]), "cannot be used with");
    check(with(&["--spp", "2", "--out", "o", "--reference-spp", "0"]), "reference: --spp: must be in 1..=");
    check(with(&["--spp", "2", "--out", "o", "--reference-spec", "nosuch"]), "unknown integrator `nosuch`");
    check(
        vec!["study".into(), "nosuchscene".into(), "-i".into(), "path".into(), "--spp".into(), "2".into(), "--out".into(), "o".into()],
        "nosuchscene: scene: no such file or built-in scene",
    );
    check(vec!["study".into(), s.into(), "--spp".into(), "2".into(), "--out".into(), "o".into()], "--integrator");
}
