//! Faults during a checkpointed render: the output folder stops taking files, or the
//! process is killed (SIGKILL) at any moment. Either way the last checkpoint on disk is
//! whole and resumes to the image of a render that never failed, and no file is ever left
//! half-written under its own name (temporary `.NAME.tmp-PID` files excepted, which the next
//! run removes).

use crate::common;

use common::{checkpoint_spp, signal, wait_for_spp, Dir};
use std::path::Path;
use std::time::Duration;

const SPP: u32 = 256;

/// A temporary folder holding `s.toml`, the Cornell box at 64x64.
fn new_dir() -> Dir {
    let d = Dir::new();
    d.small_cornell("s.toml", 64);
    d
}

/// The names in `dir`, in order.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

fn reference(d: &Dir) -> Vec<u8> {
    d.ok(&["render", "s.toml", "--spp", &SPP.to_string(), "-o", "ref.exr", "--checkpoint", "ref.ckpt"]);
    std::fs::read(d.file("ref.ckpt")).unwrap()
}

/// Resumes the checkpoint `ckpt` (relative to the test folder) to the full spp and returns
/// the final checkpoint's bytes; the EXR written must match the reference's pixels.
fn resume(d: &Dir, ckpt: &str) -> Vec<u8> {
    d.ok(&["render", "s.toml", "--spp", &SPP.to_string(), "-o", "resumed.exr", "--resume", ckpt]);
    let a = mcrt::image::read_exr_channels(&d.file("resumed.exr")).unwrap();
    let b = mcrt::image::read_exr_channels(&d.file("ref.exr")).unwrap();
    let bits = |c: &mcrt::image::ExrChannels| -> Vec<Vec<u32>> {
        c.channels.iter().map(|(_, v)| v.iter().map(|x| x.to_bits()).collect()).collect()
    };
    assert!(bits(&a) == bits(&b), "the resumed image differs from the reference");
    std::fs::read(d.file(ckpt)).unwrap()
}

/// True when this process can create files in a folder it made read-only (root can).
fn writes_in_read_only_folders(d: &Dir) -> bool {
    use std::os::unix::fs::PermissionsExt;
    let probe = d.file("probe-folder");
    std::fs::create_dir(&probe).unwrap();
    std::fs::set_permissions(&probe, std::fs::Permissions::from_mode(0o555)).unwrap();
    let writes = std::fs::write(probe.join("f"), b"x").is_ok();
    std::fs::set_permissions(&probe, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::remove_dir_all(&probe).unwrap();
    writes
}

#[test]
fn output_folder_that_stops_taking_files() {
    use std::os::unix::fs::PermissionsExt;
    let d = new_dir();
    let reference = reference(&d);
    std::fs::create_dir(d.file("out")).unwrap();
    let spp = SPP.to_string();
    let mut child =
        d.spawn(&["render", "s.toml", "--spp", &spp, "-o", "out/img.exr", "--checkpoint", "out/run.ckpt", "--checkpoint-every", "0.01"]);
    assert!(wait_for_spp(&mut child, &d.file("out/run.ckpt"), SPP / 4), "the render ended before its checkpoint held {} spp", SPP / 4);
    // the folder where the last whole checkpoint stays
    let kept = if writes_in_read_only_folders(&d) {
        // root writes in read-only folders: take the folder away and put a file in its place
        println!("this user writes in read-only folders (root): the output folder is replaced by a file instead of chmod 0555");
        std::fs::rename(d.file("out"), d.file("out.moved")).unwrap();
        std::fs::write(d.file("out"), b"not a folder any more").unwrap();
        d.file("out.moved")
    } else {
        std::fs::set_permissions(d.file("out"), std::fs::Permissions::from_mode(0o555)).unwrap();
        d.file("out")
    };
    let at = checkpoint_spp(&kept.join("run.ckpt")).unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    if kept == d.file("out") {
        std::fs::set_permissions(d.file("out"), std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    // the render went on to its end, warned about each checkpoint it could not write, and
    // failed on the writes at the end with one error line
    assert_eq!(out.status.code(), Some(2), "stdout: {stdout}\nstderr: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert!(
        lines.iter().filter(|l| l.starts_with("error: ")).count() == 1 && lines.last().unwrap().starts_with("error: out/run.ckpt: "),
        "{stderr}"
    );
    assert!(lines[..lines.len() - 1].iter().all(|l| l.starts_with("warning: out/run.ckpt: cannot write the checkpoint")), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stdout.contains(&format!("cornell: {SPP} spp")), "{stdout}");
    // what is in the folder is whole: the last checkpoint written and no image; a temporary
    // file only if the folder went away while a checkpoint was being written to it
    let left = names(&kept);
    assert!(left.iter().filter(|n| *n != "run.ckpt").all(|n| n.starts_with(".run.ckpt.tmp-")) && left.len() <= 2, "{left:?}\n{stderr}");
    assert!(left.contains(&"run.ckpt".to_string()), "{left:?}");
    let last = checkpoint_spp(&kept.join("run.ckpt")).unwrap();
    assert!(last >= at && last < SPP);
    std::fs::copy(kept.join("run.ckpt"), d.file("kept.ckpt")).unwrap();
    assert!(resume(&d, "kept.ckpt") == reference, "the resumed checkpoint differs from the reference");
}

#[test]
fn killed_at_any_moment() {
    let d = new_dir();
    let reference = reference(&d);
    let spp = SPP.to_string();
    // killed early, half-way and late; checkpoints after every pass, so some kills may land
    // while one is being written
    for (k, at) in [1, SPP / 3, SPP * 2 / 3].into_iter().enumerate() {
        let ckpt = format!("k{k}.ckpt");
        let img = format!("k{k}.exr");
        let mut child = d.spawn(&["render", "s.toml", "--spp", &spp, "-o", &img, "--checkpoint", &ckpt, "--checkpoint-every", "0.01"]);
        assert!(wait_for_spp(&mut child, &d.file(&ckpt), at), "the render ended before its checkpoint held {at} spp");
        std::thread::sleep(Duration::from_millis(if k == 1 { 40 } else { 0 }));
        signal(&child, libc::SIGKILL);
        let status = child.wait().unwrap();
        // under their own names only whole files: the checkpoint and, if the render had
        // reached its end before the kill, the image; at most one temporary file each
        let had = checkpoint_spp(&d.file(&ckpt)).unwrap();
        assert!(had >= at);
        // killed, or (rarely: a last pass can jump to the end) done just before the kill
        let killed = std::os::unix::process::ExitStatusExt::signal(&status) == Some(libc::SIGKILL);
        assert!(killed || (status.success() && had == SPP), "{status:?}");
        let left: Vec<String> = names(d.path()).into_iter().filter(|n| n.contains(&format!("k{k}."))).collect();
        for n in &left {
            let temp = n.starts_with(&format!(".{ckpt}.tmp-")) || (had == SPP && n.starts_with(&format!(".{img}.tmp-")));
            assert!(*n == ckpt || temp || (had == SPP && *n == img), "{n} in {left:?}");
        }
        assert!(left.contains(&ckpt), "{left:?}");
        if left.contains(&img) {
            mcrt::image::read_exr_channels(&d.file(&img)).expect("a whole image");
        }
        assert!(resume(&d, &ckpt) == reference, "kill {k}: the resumed checkpoint differs from the reference");
        // the resumed run removed the killed process's temporary file
        assert!(names(d.path()).iter().all(|n| !n.contains(".tmp-")), "{:?}", names(d.path()));
    }
}
