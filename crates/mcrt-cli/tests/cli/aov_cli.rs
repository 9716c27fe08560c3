//! `mcrt render --aov` through the binary: the EXR layers and PNG files it writes, the colour
//! it leaves bit-identical, the refusals (one line, exit code 2, nothing written) and a
//! render stopped by a signal, which skips the AOV pass.

use crate::common;

use common::Dir;
use mcrt::image::{read_exr_channels, ExrChannels};
use std::path::Path;
use std::time::Duration;

const SIDE: u32 = 48;

/// A temporary folder holding `s.toml`, the Cornell box at SIDE² pixels.
fn new_dir() -> Dir {
    let d = Dir::new();
    d.small_cornell("s.toml", SIDE);
    d
}

fn exr(path: &Path) -> ExrChannels {
    read_exr_channels(path).unwrap_or_else(|e| panic!("{e}"))
}

/// The width and height in a PNG file's header (after the 8-byte signature, the IHDR chunk:
/// length, type, then width and height as big-endian u32).
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}: a PNG file", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

const AOV_CHANNELS: [&str; 14] = [
    "albedo.R",
    "albedo.G",
    "albedo.B",
    "normal.X",
    "normal.Y",
    "normal.Z",
    "depth.Z",
    "mis_light.R",
    "mis_light.G",
    "mis_light.B",
    "mis_bsdf.R",
    "mis_bsdf.G",
    "mis_bsdf.B",
    "mis_share.Y",
];

#[test]
fn every_aov_as_exr_layers_and_pngs_and_the_colour_unchanged() {
    let d = new_dir();
    let common = ["render", "s.toml", "--spp", "4", "--seed", "5", "-i", "direct:strategy=mis"];
    let out = d.ok(&[&common[..], &["--aov", "albedo,normal,depth", "--aov", "mis", "-o", "a.exr", "-o", "a.png"]].concat());
    assert!(out.contains(", AOVs albedo,normal,depth,mis in "), "{out}");
    d.ok(&[&common[..], &["-o", "b.exr", "-o", "b.png"]].concat());
    let names = d.names();
    for n in ["a.exr", "a.png", "a.albedo.png", "a.normal.png", "a.depth.png", "a.mis.png", "b.exr", "b.png"] {
        assert!(names.contains(n), "{n} written: {names:?}");
    }
    // nothing else: no AOV files without --aov, no temporary files left
    assert_eq!(names.len(), 9, "{names:?}");
    for n in ["a.albedo.png", "a.normal.png", "a.depth.png", "a.mis.png"] {
        assert_eq!(png_size(&d.file(n)), (SIDE, SIDE), "{n}");
    }
    // the colour PNG does not change either
    assert_eq!(std::fs::read(d.file("a.png")).unwrap(), std::fs::read(d.file("b.png")).unwrap());

    let (a, b) = (exr(&d.file("a.exr")), exr(&d.file("b.exr")));
    // the colour, its variance and the count are bit-identical with and without the AOVs
    for (name, values) in &b.channels {
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a.require(Path::new("a.exr"), name).unwrap()), bits(values), "channel {name}");
    }
    assert_eq!(a.channels.len(), b.channels.len() + AOV_CHANNELS.len(), "channels: {}", a.names());
    let get = |n: &str| a.require(Path::new("a.exr"), n).unwrap();
    for n in AOV_CHANNELS {
        assert!(get(n).iter().all(|v| v.is_finite()), "{n}: finite");
    }
    let pixels = (SIDE * SIDE) as usize;
    // light + bsdf is the colour up to f32 rounding (the parts are summed in another order)
    for ch in ["R", "G", "B"] {
        let (colour, l, bs) = (get(ch), get(&format!("mis_light.{ch}")), get(&format!("mis_bsdf.{ch}")));
        for (i, ((&c, &l), &bs)) in colour.iter().zip(l).zip(bs).enumerate() {
            assert!(l >= 0.0 && bs >= 0.0);
            assert!((l + bs - c).abs() <= 8.0 * f32::EPSILON * c, "pixel {i} {ch}: {l} + {bs} vs {c}");
        }
    }
    for i in 0..pixels {
        let n2: f32 = ["normal.X", "normal.Y", "normal.Z"].iter().map(|n| get(n)[i] * get(n)[i]).sum();
        assert!(n2 <= 1.0 + 1e-4, "pixel {i}: |n|² = {n2}");
        assert!(get("depth.Z")[i] >= 0.0);
        assert!((0.0..=1.0).contains(&get("mis_share.Y")[i]));
        assert!(["albedo.R", "albedo.G", "albedo.B"].iter().all(|n| (0.0..=1.0).contains(&get(n)[i])));
    }
    // a pixel all of whose samples miss is 0 in every geometric AOV; the box fills nearly
    // the whole view
    let depth = get("depth.Z");
    for i in (0..pixels).filter(|&i| depth[i] == 0.0) {
        let v: Vec<f32> = ["albedo.R", "albedo.G", "albedo.B", "normal.X", "normal.Y", "normal.Z"].iter().map(|n| get(n)[i]).collect();
        assert_eq!(v, [0.0; 6], "pixel {i}: a miss");
    }
    assert!(depth.iter().filter(|&&z| z > 0.0).count() > pixels * 9 / 10);
    // the walls are lit both ways: some pixels lean to light sampling, some to BSDF sampling
    let share = get("mis_share.Y");
    assert!(share.iter().any(|&s| s > 0.5) && share.iter().any(|&s| s < 0.5));
}

#[test]
fn mis_needs_the_direct_mis_integrator() {
    let d = new_dir();
    for integrator in ["path", "direct:strategy=light"] {
        d.fails(
            &["render", "s.toml", "--spp", "1", "-i", integrator, "--aov", "albedo,mis", "-o", "a.exr", "-o", "a.png"],
            &["--aov", "mis", "needs -i direct:strategy=mis"],
        );
    }
}

#[test]
fn unknown_kind_lists_the_allowed_ones() {
    let d = new_dir();
    d.fails(&["render", "s.toml", "--spp", "1", "--aov", "foo", "-o", "a.exr"], &["--aov", "foo", "albedo, normal, depth, mis"]);
    d.fails(&["render", "s.toml", "--spp", "1", "--aov", "depth,,normal", "-o", "a.exr"], &["--aov", "albedo, normal, depth, mis"]);
}

/// A render stopped by SIGINT keeps its last whole pass, but skips the AOV pass: the files
/// hold the colour only, and the exit code is still 130.
#[test]
fn a_stopped_render_skips_the_aovs() {
    let d = new_dir();
    let child = d.spawn(&[
        "render",
        "s.toml",
        "--spp",
        "1000000",
        "-i",
        "direct:strategy=mis",
        "--aov",
        "albedo,mis",
        "-o",
        "a.exr",
        "-o",
        "a.png",
    ]);
    // long enough for the signal handler to be installed and a pass or two to finish
    std::thread::sleep(Duration::from_millis(1500));
    // SAFETY: kill with the pid of a child process that has not been waited for
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) }, 0);
    let out = child.wait_with_output().expect("wait");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("AOVs skipped (stopped by SIGINT)"), "{stdout}");
    let names = d.names();
    assert!(!names.iter().any(|n| n.contains("albedo") || n.contains("mis")), "{names:?}");
    if names.contains("a.exr") {
        let a = exr(&d.file("a.exr"));
        assert!(a.get("albedo.R").is_none() && a.get("mis_share.Y").is_none(), "{}", a.names());
    }
}

/// `mcrt merge` pools the AOV layers every input has as means weighted by the inputs' counts
/// (the AOVs are pixel means over the colour's samples), derives the light share from the
/// pooled parts as a render does, and leaves out (and names) layers some inputs lack.
#[test]
fn merge_pools_the_aov_layers_by_count() {
    let d = new_dir();
    let render = |spp: &str, seed: &str, aov: &str, out: &str| {
        d.ok(&["render", "s.toml", "--spp", spp, "--seed", seed, "-i", "direct:strategy=mis", "--aov", aov, "-o", out, "-q"]);
    };
    render("4", "1", "albedo,normal,depth,mis", "a.exr");
    render("12", "2", "albedo,normal,depth,mis", "b.exr");
    render("4", "3", "albedo", "c.exr");
    let out = d.ok(&["merge", "a.exr", "b.exr", "-o", "ab.exr"]);
    assert!(out.contains("AOV layers albedo, normal, depth, mis_light, mis_bsdf -> ab.exr"), "{out}");
    let (a, b, ab) = (exr(&d.file("a.exr")), exr(&d.file("b.exr")), exr(&d.file("ab.exr")));
    for name in AOV_CHANNELS.iter().filter(|n| !n.starts_with("mis_share")) {
        let (va, vb, v) = (a.get(name).unwrap(), b.get(name).unwrap(), ab.get(name).unwrap());
        for p in 0..v.len() {
            // counts 4 and 12 in every pixel; f32 rounding of the inputs and the result
            let want = (4.0 * va[p] as f64 + 12.0 * vb[p] as f64) / 16.0;
            assert!((v[p] as f64 - want).abs() <= 1e-6 * want.abs().max(1.0), "{name} pixel {p}: {} vs {want}", v[p]);
        }
    }
    let y = |rgb: [f32; 3]| 0.212671 * rgb[0] as f64 + 0.715160 * rgb[1] as f64 + 0.072169 * rgb[2] as f64;
    let chan = |prefix: &str, p: usize| [".R", ".G", ".B"].map(|c| ab.get(&format!("{prefix}{c}")).unwrap()[p]);
    let share = ab.get("mis_share.Y").unwrap();
    let mut mixed = 0;
    for (p, &s) in share.iter().enumerate() {
        let (l, t) = (y(chan("mis_light", p)), y(chan("mis_light", p)) + y(chan("mis_bsdf", p)));
        let want = if t > 0.0 { (l / t).clamp(0.0, 1.0) } else { 0.0 };
        assert!((s as f64 - want).abs() < 1e-5, "pixel {p}: share {s} vs {want}");
        mixed += (want > 0.01 && want < 0.99) as usize;
    }
    assert!(mixed > 0, "some pixels take light from both techniques");
    // the colour is pooled as before: its count is the sum
    assert!(ab.get("count").unwrap().iter().all(|&n| n == 16.0));

    let out = d.ok(&["merge", "a.exr", "b.exr", "c.exr", "-o", "abc.exr"]);
    assert!(out.contains("AOV layers albedo (left out, not in every input: normal, depth, mis_light, mis_bsdf)"), "{out}");
    let abc = exr(&d.file("abc.exr"));
    assert!(abc.get("albedo.R").is_some() && abc.get("depth.Z").is_none() && abc.get("mis_share.Y").is_none(), "{}", abc.names());
}
