//! Checkpoints through the `mcrt` binary: a render stopped by SIGINT or SIGTERM at any
//! moment and resumed ends with exactly the film and images of a render that never stopped;
//! a checkpoint of another scene or other settings, or a damaged one, is refused with one
//! line naming what is wrong.
//!
//! The scene is the Cornell box at 64x64; at 384 spp a render takes one to three seconds on
//! two cores, long enough to be stopped early, half-way and near its end.

use crate::common;

use common::{checkpoint_spp, signal, wait_for_spp, Dir};
use std::path::Path;
use std::time::{Duration, Instant};

const SPP: u32 = 384;

/// A temporary folder holding `s.toml`, the Cornell box at 64x64.
fn new_dir() -> Dir {
    let d = Dir::new();
    d.small_cornell("s.toml", 64);
    d
}

/// Colour, variance and count of an EXR render, as bits.
fn exr_bits(path: &Path) -> Vec<(String, Vec<u32>)> {
    let ch = mcrt::image::read_exr_channels(path).unwrap_or_else(|e| panic!("{e}"));
    ch.channels.into_iter().map(|(n, v)| (n, v.into_iter().map(f32::to_bits).collect())).collect()
}

fn exr_count(path: &Path) -> Vec<f32> {
    mcrt::image::read_exr_channels(path).unwrap().get("count").unwrap().to_vec()
}

/// The value of the EXR header attribute `spp` (an `int`).
fn exr_spp_attribute(path: &Path) -> i32 {
    let b = std::fs::read(path).unwrap();
    let key = b"spp\0int\0\x04\0\0\0";
    let at = b.windows(key.len()).position(|w| w == key).expect("an spp attribute") + key.len();
    i32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

/// The uninterrupted render everything is compared with.
fn reference(d: &Dir) {
    let spp = SPP.to_string();
    let out = d.ok(&["render", "s.toml", "--spp", &spp, "--seed", "3", "-o", "ref.exr", "--checkpoint", "ref.ckpt"]);
    assert!(out.contains(&format!("{SPP} spp")), "{out}");
    assert_eq!(exr_spp_attribute(&d.file("ref.exr")), SPP as i32);
}

/// Starts a render to `run.exr` with checkpoints to `run.ckpt` after every pass, stops it
/// with `sig` once the checkpoint holds `at` spp (after `delay` more), and checks what it
/// left: exit code 128 + sig, a summary with the real spp, images and a checkpoint with
/// that many samples in every pixel. Returns the spp it stopped at.
fn stop_at(d: &Dir, at: u32, delay: Duration, sig: i32, resume: bool) -> u32 {
    let spp = SPP.to_string();
    let mut args = vec!["render", "s.toml", "--spp", &spp, "--seed", "3", "-o", "run.exr", "--checkpoint-every", "0.01"];
    if resume {
        args.extend(["--resume", "run.ckpt"]);
    } else {
        args.extend(["--checkpoint", "run.ckpt"]);
    }
    let mut child = d.spawn(&args);
    wait_for_spp(&mut child, &d.file("run.ckpt"), at);
    std::thread::sleep(delay);
    let finished_first = child.try_wait().unwrap().is_some();
    let signalled = Instant::now();
    if !finished_first {
        signal(&child, sig);
    }
    let out = child.wait_with_output().unwrap();
    // stopping takes well under a second (a pixel's samples, then a small checkpoint and
    // image); the bound is loose for busy machines, but catches a render that runs on
    let took = signalled.elapsed();
    assert!(took < Duration::from_secs(5), "the render took {took:?} to stop");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let got = checkpoint_spp(&d.file("run.ckpt")).expect("a checkpoint");
    if finished_first || out.status.code() == Some(0) {
        // the render ended before the signal: nothing to check here
        assert_eq!(got, SPP, "{stdout}{stderr}");
        return got;
    }
    assert_eq!(out.status.code(), Some(128 + sig), "stdout: {stdout}\nstderr: {stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    let name = if sig == libc::SIGINT { "SIGINT" } else { "SIGTERM" };
    assert!(stdout.contains(&format!("cornell: {got} spp (stopped by {name} before the {SPP} spp asked for)")), "{stdout}");
    assert!(stdout.contains("checkpoint run.ckpt"), "{stdout}");
    assert!(got < SPP);
    // the images are normalised by the spp they hold, and say it
    assert!(exr_count(&d.file("run.exr")).iter().all(|&c| c == got as f32), "the image has {got} spp in every pixel");
    assert_eq!(exr_spp_attribute(&d.file("run.exr")), got as i32);
    assert!(d.names().iter().all(|n| !n.contains(".tmp-")), "temporary files left: {:?}", d.names());
    got
}

/// Resumes `run.ckpt` to the full spp and checks that the film and the image are those of
/// the reference, bit for bit.
fn resume_and_compare(d: &Dir, from: u32) {
    let spp = SPP.to_string();
    let out = d.ok(&["render", "s.toml", "--spp", &spp, "--seed", "3", "-o", "run.exr", "--resume", "run.ckpt", "--threads", "1"]);
    if from < SPP {
        assert!(out.contains(&format!("resumed at {from} spp")), "{out}");
    }
    assert!(std::fs::read(d.file("run.ckpt")).unwrap() == std::fs::read(d.file("ref.ckpt")).unwrap(), "checkpoints differ");
    assert!(exr_bits(&d.file("run.exr")) == exr_bits(&d.file("ref.exr")), "images differ");
}

#[test]
fn stopped_and_resumed_renders_equal_one_render() {
    let d = new_dir();
    reference(&d);
    // early (just after the first pass), half-way (mid-pass: passes last a quarter of a
    // second and the signal comes at a random point of one), and near the end
    for (at, delay) in [(1, 0), (SPP / 2, 60), (SPP * 9 / 10, 0)] {
        let _ = std::fs::remove_file(d.file("run.ckpt"));
        let got = stop_at(&d, at, Duration::from_millis(delay), libc::SIGINT, false);
        resume_and_compare(&d, got);
    }
}

#[test]
fn stopped_twice_by_sigterm_and_sigint() {
    let d = new_dir();
    reference(&d);
    let first = stop_at(&d, SPP / 4, Duration::ZERO, libc::SIGTERM, false);
    // the resumed render is stopped again and resumed again
    let second = stop_at(&d, (first + SPP) / 2, Duration::from_millis(30), libc::SIGINT, true);
    assert!(second >= first);
    resume_and_compare(&d, second);
}

#[test]
fn a_finished_checkpoint_grows_by_more_spp() {
    let d = new_dir();
    reference(&d);
    d.ok(&["render", "s.toml", "--spp", "100", "--seed", "3", "-o", "run.exr", "--checkpoint", "run.ckpt"]);
    assert_eq!(checkpoint_spp(&d.file("run.ckpt")), Some(100));
    // asking for the spp it holds renders nothing and writes the same images
    let out = d.ok(&["render", "s.toml", "--spp", "100", "--seed", "3", "-o", "again.exr", "--resume", "run.ckpt"]);
    assert!(out.contains("cornell: 100 spp") && out.contains("resumed at 100 spp"), "{out}");
    assert!(exr_bits(&d.file("again.exr")) == exr_bits(&d.file("run.exr")));
    resume_and_compare(&d, 100);
    // a time budget adds whole passes to a checkpoint
    let out = d.ok(&["render", "s.toml", "--time", "0.3", "--seed", "3", "-o", "run.exr", "--resume", "run.ckpt"]);
    let more = checkpoint_spp(&d.file("run.ckpt")).unwrap();
    assert!(more > SPP, "{out}");
    assert!(exr_count(&d.file("run.exr")).iter().all(|&c| c == more as f32));
}

#[test]
fn checkpoints_of_other_renders_are_refused() {
    let d = new_dir();
    d.write("small.toml", common::cornell_toml(16));
    d.ok(&["render", "small.toml", "--spp", "4", "--seed", "1", "-o", "a.exr", "--checkpoint", "a.ckpt"]);
    let resume = |args: &[&str], needles: &[&str]| {
        let mut all = vec!["render", "small.toml", "-o", "b.exr", "--resume", "a.ckpt"];
        all.extend_from_slice(args);
        let msg = d.fails(&all, needles);
        assert!(msg.starts_with("--resume: a.ckpt: ") || msg.starts_with("--spp"), "{msg}");
    };
    resume(&["--spp", "8", "--seed", "2"], &["seed differs", "--seed 1", "--seed 2"]);
    resume(
        &["--spp", "8", "--seed", "1", "-i", "path:max_depth=3"],
        &["integrator differs", "path:max_depth=8,rr_depth=5", "path:max_depth=3,rr_depth=5"],
    );
    resume(&["--spp", "16", "--seed", "1", "--sampler", "stratified"], &["sampler differs", "independent", "stratified"]);
    resume(&["--spp", "2", "--seed", "1"], &["--spp", "already holds 4 samples per pixel", "2 asked for"]);
    // the stratified sampler's strata depend on the spp planned
    d.ok(&["render", "small.toml", "--spp", "4", "--sampler", "stratified", "-o", "s.exr", "--checkpoint", "s.ckpt"]);
    d.fails(
        &["render", "small.toml", "--spp", "9", "--sampler", "stratified", "-o", "s.exr", "--resume", "s.ckpt"],
        &["--resume: s.ckpt: sample plan differs", "plans 4", "this render 9"],
    );
    // another scene: other text (a changed colour) or another resolution
    d.write("other.toml", common::cornell_toml(16).replace("reflectance = [0.885809", "reflectance = [0.885808"));
    let msg = d.fails(&["render", "other.toml", "--spp", "8", "--seed", "1", "-o", "b.exr", "--resume", "a.ckpt"], &["scene differs"]);
    assert!(msg.starts_with("--resume: a.ckpt: scene differs"), "{msg}");
    d.fails(
        &["render", "s.toml", "--spp", "8", "--seed", "1", "-o", "b.exr", "--resume", "a.ckpt"],
        &["resolution differs", "16x16", "64x64"],
    );
    // the same text under another name is the same scene, and settings that do not change
    // the samples (threads, outputs, exposure) may change
    std::fs::copy(d.file("small.toml"), d.file("copy.toml")).unwrap();
    d.ok(&[
        "render",
        "copy.toml",
        "--spp",
        "4",
        "--seed",
        "1",
        "-o",
        "b.png",
        "--exposure",
        "1",
        "--resume",
        "a.ckpt",
        "--checkpoint",
        "b.ckpt",
    ]);
    d.ok(&["render", "small.toml", "--spp", "8", "--seed", "1", "--threads", "1", "-o", "b.exr", "--resume", "a.ckpt"]);
    assert_eq!(checkpoint_spp(&d.file("a.ckpt")), Some(8));
}

#[test]
fn a_changed_mesh_file_makes_another_scene() {
    let d = new_dir();
    let tri = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0 0.5 0\nf 1 2 3\n";
    d.write("tri.obj", tri);
    let scene = common::cornell_toml(8) + "\n[[shapes]]\ntype = \"obj\"\nfile = \"tri.obj\"\nmaterial = \"white\"\n";
    d.write("m.toml", &scene);
    d.ok(&["render", "m.toml", "--spp", "2", "-o", "m.exr", "--checkpoint", "m.ckpt"]);
    d.write("tri.obj", tri.replace("v 0 0.5 0", "v 0 0.6 0"));
    d.fails(&["render", "m.toml", "--spp", "4", "-o", "m.exr", "--resume", "m.ckpt"], &["scene differs"]);
    d.write("tri.obj", tri);
    d.ok(&["render", "m.toml", "--spp", "4", "-o", "m.exr", "--resume", "m.ckpt"]);
}

#[test]
fn damaged_checkpoints_are_refused() {
    let d = new_dir();
    d.write("small.toml", common::cornell_toml(16));
    d.ok(&["render", "small.toml", "--spp", "2", "-o", "a.exr", "--checkpoint", "a.ckpt"]);
    let good = std::fs::read(d.file("a.ckpt")).unwrap();
    let args = ["render", "small.toml", "--spp", "4", "-o", "a.exr", "--resume", "bad.ckpt"];
    let check = |bytes: &[u8], needles: &[&str]| {
        std::fs::write(d.file("bad.ckpt"), bytes).unwrap();
        let msg = d.fails(&args, needles);
        assert!(msg.starts_with("--resume: bad.ckpt: "), "{msg}");
    };
    check(&good[..good.len() / 2], &["truncated"]);
    check(&good[..good.len() - 1], &["truncated"]);
    check(&good[..20], &["truncated"]);
    check(b"", &["not an mcrt checkpoint"]);
    check(b"P6 this is some other kind of file, long enough to hold a header", &["not an mcrt checkpoint"]);
    // one flipped bit in the fields, in the pixels, in the checksum
    for at in [44, good.len() / 2, good.len() - 2] {
        let mut b = good.clone();
        b[at] ^= 0x10;
        check(&b, &["damaged", "checksum mismatch"]);
    }
    let mut b = good.clone();
    // files of the formats before (1: the integrator as a debug dump; 2: pixels without the
    // filter's weights) or after this one
    for (v, said) in [(1u8, "format version 1"), (2, "format version 2"), (4, "format version 4")] {
        b[8] = v;
        check(&b, &[said, "reads version 3"]);
    }
    let mut longer = good.clone();
    longer.extend_from_slice(b"trailing garbage");
    check(&longer, &["damaged"]);
    std::fs::remove_file(d.file("bad.ckpt")).unwrap();
    d.fails(&args, &["--resume: bad.ckpt: No such file"]);
    std::fs::create_dir(d.file("bad.ckpt")).unwrap();
    d.fails(&args, &["--resume: bad.ckpt: not a file"]);
}

#[test]
fn checkpoint_flags_are_checked_first() {
    let d = new_dir();
    d.fails(&["render", "s.toml", "--checkpoint", "nowhere/a.ckpt"], &["--checkpoint: nowhere/a.ckpt", "does not exist"]);
    std::fs::create_dir(d.file("folder")).unwrap();
    d.fails(&["render", "s.toml", "--checkpoint", "folder"], &["--checkpoint: folder", "is a folder"]);
    d.fails(&["render", "s.toml", "-o", "x.exr", "--checkpoint", "x.exr"], &["--checkpoint: x.exr", "the same file as an output"]);
    for bad in ["0", "-1", "nan", "inf"] {
        let flag = format!("--checkpoint-every={bad}");
        d.fails(&["render", "s.toml", "--checkpoint", "a.ckpt", &flag], &["--checkpoint-every", "positive"]);
    }
    d.fails(&["render", "s.toml", "--checkpoint-every", "5"], &["--checkpoint-every: needs --checkpoint"]);
    d.fails(&["render", "s.toml", "--debug-sample", "1,1,0", "--checkpoint", "a.ckpt"], &["--debug-sample"]);
    // an existing checkpoint is not replaced by a new render
    d.write("old.ckpt", "the state of another render");
    d.fails(&["render", "s.toml", "--checkpoint", "old.ckpt"], &["--checkpoint: old.ckpt: already exists", "--resume old.ckpt"]);
}

/// A benchmark, not a test: the time to write a checkpoint of a 256x256 and of a 1920x1080
/// film, against the default interval of 60 s. Run with
/// `cargo test --release -p mcrt-cli --test checkpoint -- --ignored --nocapture`.
#[test]
#[ignore]
fn checkpoint_write_time() {
    use mcrt::checkpoint::{write, RenderIdentity};
    use mcrt::render::Resume;
    let dir = tempfile::tempdir().unwrap();
    for (w, h) in [(256u32, 256u32), (1920, 1080)] {
        let mut film = mcrt::film::Film::new(w, h);
        for (i, p) in film.pixels.iter_mut().enumerate() {
            p.add(mcrt::math::Rgb::splat(i as f32 * 1e-6));
        }
        let id = RenderIdentity {
            mcrt_version: env!("CARGO_PKG_VERSION").into(),
            scene_name: "bench".into(),
            scene_hash: 1,
            width: w,
            height: h,
            seed: 0,
            sampler: mcrt::sampling::SamplerKind::Independent,
            sample_plan: 0,
            integrator_spec: "path".into(),
            integrator: "path".into(),
        };
        let state = Resume { spp: 1, ..Default::default() };
        let path = dir.path().join("bench.ckpt");
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t0 = Instant::now();
            let bytes = write(&path, &id, &state, &film).unwrap();
            let s = t0.elapsed().as_secs_f64();
            best = best.min(s);
            assert_eq!(bytes, std::fs::metadata(&path).unwrap().len());
        }
        let t0 = Instant::now();
        let info = mcrt::checkpoint::verify(&path).unwrap();
        mcrt::checkpoint::read_film(&path, &info).unwrap();
        let read = t0.elapsed().as_secs_f64();
        println!(
            "{w}x{h}: {} bytes, written in {:.1} ms (best of 5, with fsync) = {:.3}% of a 60 s interval; verified and read in {:.1} ms",
            std::fs::metadata(&path).unwrap().len(),
            best * 1e3,
            best / 60.0 * 100.0,
            read * 1e3
        );
    }
}
