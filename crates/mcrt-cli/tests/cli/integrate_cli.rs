//! `mcrt integrate` through the binary: JSON output, the SVG plot, the integrand list, and
//! one-line errors with exit code 2 for bad arguments.

use crate::common;

use common::Dir;
use std::collections::BTreeSet;

const ESTIMATORS: [&str; 11] = [
    "uniform",
    "p1",
    "p2",
    "mis-average",
    "mis-balance",
    "mis-power",
    "mis-max",
    "one-sample-average",
    "one-sample-balance",
    "one-sample-power",
    "one-sample-max",
];

#[test]
fn json_lists_every_estimator() {
    let dir = Dir::new();
    let r = dir.run(&["integrate", "--json", "--samples", "100000", "--seed", "3"]);
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).expect("stdout is JSON");
    assert_eq!(doc["integrand"], "bimodal");
    let exact = doc["exact"].as_f64().unwrap();
    let ests = doc["estimators"].as_array().unwrap();
    let names: Vec<&str> = ests.iter().map(|e| e["name"].as_str().unwrap()).collect();
    assert_eq!(names, ESTIMATORS);
    for e in ests {
        let (est, se) = (e["estimate"].as_f64().unwrap(), e["std_error"].as_f64().unwrap());
        let (ve, va) = (e["variance_empirical"].as_f64().unwrap(), e["variance_analytic"].as_f64().unwrap());
        assert!(se > 0.0 && ve > 0.0 && va > 0.0, "{e}");
        assert_eq!(e["exact"].as_f64().unwrap(), exact);
        // se and the variance per sample are the same number seen two ways
        let n = e["samples"].as_f64().unwrap();
        assert!((se * se * n / ve - 1.0).abs() < 1e-9, "{e}");
        assert!((e["error_over_se"].as_f64().unwrap() - (est - exact).abs() / se).abs() < 1e-9);
    }
    // the same seed gives the same output
    let again = dir.run(&["integrate", "--json", "--samples", "100000", "--seed", "3"]);
    assert_eq!(again.stdout, r.stdout);
}

#[test]
fn json_of_the_zero_variance_case() {
    let dir = Dir::new();
    let r = dir.run(&["integrate", "--integrand", "power", "--estimator", "p1,uniform", "--json", "--samples", "1000"]);
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let p1 = &doc["estimators"][0];
    assert_eq!(p1["name"], "p1");
    assert_eq!(p1["estimate"].as_f64(), Some(0.25));
    assert_eq!(p1["variance_empirical"].as_f64(), Some(0.0));
    assert!(p1["error_over_se"].is_null());
    assert_eq!(doc["estimators"][1]["name"], "uniform");
}

#[test]
fn table_and_list() {
    let dir = Dir::new();
    let r = dir.run(&["integrate", "--integrand", "step", "--samples", "10000", "--n1", "2", "--n2", "3"]);
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    for name in ESTIMATORS {
        assert!(r.stdout.lines().any(|l| l.starts_with(&format!("{name} "))), "no row {name}:\n{}", r.stdout);
    }
    assert!(r.stdout.contains("n1 = 2, n2 = 3"));
    let l = dir.run(&["integrate", "--list"]);
    assert_eq!(l.code, Some(0));
    for name in ["bimodal", "power", "step"] {
        assert!(l.stdout.lines().any(|s| s.starts_with(name)), "{}", l.stdout);
    }
    assert!(l.stdout.contains("4 x^3"));
}

#[test]
fn plot_writes_an_svg_atomically() {
    let dir = Dir::new();
    let r = dir.run(&["integrate", "--samples", "1000", "--plot", "w.svg", "--n1", "3", "--estimator", "mis-balance"]);
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    let svg = std::fs::read_to_string(dir.file("w.svg")).unwrap();
    let head = svg.trim_start();
    assert!(head.starts_with("<svg") || head.starts_with("<?xml"), "{}", &svg[..svg.len().min(100)]);
    assert!(svg.trim_end().ends_with("</svg>"));
    // f, p1, p2 and the four weights are drawn as lines (plotters writes them as polylines)
    let lines = svg.matches("<polyline").count() + svg.matches("<path").count();
    assert!(lines >= 7, "{lines} line elements");
    for label in ["p1", "p2", "balance", "power", "max", "average", "n1 = 3, n2 = 1"] {
        assert!(svg.contains(label), "no `{label}` in the plot");
    }
    // no temporary file is left behind
    assert_eq!(dir.names(), BTreeSet::from(["w.svg".to_string()]));
}

#[test]
fn bad_arguments_give_one_line_and_exit_code_2() {
    let dir = Dir::new();
    let cases: &[(&[&str], &str)] = &[
        (&["--samples", "0"], "error: --samples: "),
        (&["--samples", "1", "--estimator", "mis-balance"], "error: --samples: "),
        (&["--integrand", "nope"], "error: --integrand: unknown integrand `nope`"),
        (&["--estimator", "p1,bogus"], "error: --estimator: unknown estimator `bogus`"),
        (&["--beta", "-1"], "error: --beta: "),
        (&["--beta", "inf"], "error: --beta: "),
        (&["--n1", "0"], "error: --n1: "),
        (&["--n2", "0"], "error: --n2: "),
        (&["--plot", "out.png"], "error: --plot: "),
        (&["--plot", "missing/out.svg"], "error: --plot: "),
        (&["--samples", "many"], "error: "),
        (&["--bogus"], "error: "),
    ];
    for (args, prefix) in cases {
        let mut all = vec!["integrate"];
        all.extend_from_slice(args);
        // one line, exit code 2, nothing written
        let msg = dir.fails(&all, &[]);
        assert!(format!("error: {msg}").starts_with(prefix), "{args:?}: {msg}");
    }
    assert!(dir.names().is_empty(), "files left: {:?}", dir.names());
}
