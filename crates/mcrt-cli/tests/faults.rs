//! Faults during a checkpointed render: the output folder stops taking files, or the
//! process is killed (SIGKILL) at any moment. Either way the last checkpoint on disk is
//! whole and resumes to the image of a render that never failed, and no file is ever left
//! half-written under its own name (temporary `.NAME.tmp-PID` files excepted, which the next
//! run removes).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const SPP: u32 = 256;

struct Dir {
    tmp: tempfile::TempDir,
}

impl Dir {
    fn new() -> Self {
        let d = Dir { tmp: tempfile::tempdir().expect("temp dir") };
        let text = include_str!("../../../scenes/cornell.toml").replace("width = 256", "width = 64").replace("height = 256", "height = 64");
        std::fs::write(d.file("s.toml"), text).unwrap();
        d
    }

    fn file(&self, name: &str) -> PathBuf {
        self.tmp.path().join(name)
    }

    fn cmd(&self, args: &[&str]) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_mcrt"));
        c.args(args).current_dir(self.tmp.path()).env_remove("RUST_BACKTRACE");
        c
    }

    fn ok(&self, args: &[&str]) -> String {
        let out = self.cmd(args).output().unwrap();
        assert!(out.status.success(), "mcrt {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    fn spawn(&self, args: &[&str]) -> Child {
        self.cmd(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
    }
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// The spp field of a checkpoint (24-byte header, then width, height, seed, sampler, plan).
fn checkpoint_spp(path: &Path) -> Option<u32> {
    let b = std::fs::read(path).ok()?;
    Some(u32::from_le_bytes(b.get(48..52)?.try_into().ok()?))
}

fn wait_for_spp(child: &mut Child, path: &Path, spp: u32) {
    let t0 = Instant::now();
    while checkpoint_spp(path).is_none_or(|s| s < spp) {
        assert!(child.try_wait().unwrap().is_none(), "the render ended before its checkpoint held {spp} spp");
        assert!(t0.elapsed() < Duration::from_secs(60), "no checkpoint with {spp} spp after 60 s");
        std::thread::sleep(Duration::from_millis(2));
    }
}

fn signal(child: &Child, sig: i32) {
    // SAFETY: kill with the pid of a child that has not been waited for
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, sig) }, 0);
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
    let d = Dir::new();
    let reference = reference(&d);
    std::fs::create_dir(d.file("out")).unwrap();
    let spp = SPP.to_string();
    let mut child =
        d.spawn(&["render", "s.toml", "--spp", &spp, "-o", "out/img.exr", "--checkpoint", "out/run.ckpt", "--checkpoint-every", "0.01"]);
    wait_for_spp(&mut child, &d.file("out/run.ckpt"), SPP / 4);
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
    let d = Dir::new();
    let reference = reference(&d);
    let spp = SPP.to_string();
    // killed early, half-way and late; checkpoints after every pass, so some kills may land
    // while one is being written
    for (k, at) in [1, SPP / 3, SPP * 2 / 3].into_iter().enumerate() {
        let ckpt = format!("k{k}.ckpt");
        let img = format!("k{k}.exr");
        let mut child = d.spawn(&["render", "s.toml", "--spp", &spp, "-o", &img, "--checkpoint", &ckpt, "--checkpoint-every", "0.01"]);
        wait_for_spp(&mut child, &d.file(&ckpt), at);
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
        let left: Vec<String> = names(d.tmp.path()).into_iter().filter(|n| n.contains(&format!("k{k}."))).collect();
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
        assert!(names(d.tmp.path()).iter().all(|n| !n.contains(".tmp-")), "{:?}", names(d.tmp.path()));
    }
}
