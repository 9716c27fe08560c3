//! What the tests of the `mcrt` binary share: a temporary folder to run it in, its runs, and
//! the check that a refusal is clean (exit code 2, one line `error: …`, nothing written).
//! Each test file uses a part of it.
#![allow(dead_code)]

use mcrt::film::Film;
use mcrt::integrator::{Integrator, IntegratorSpec};
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::scene::{load_scene, SceneSource};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// What one run of `mcrt` gave.
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

/// A temporary folder to run `mcrt` in, removed at the end of the test.
pub struct Dir {
    tmp: tempfile::TempDir,
}

/// Files at most this large are compared by content by [`Dir::snapshot`]; larger ones (the
/// sparse files of the size-limit tests) by length and modification time.
const COMPARED_BYTES: u64 = 1 << 22;

impl Dir {
    pub fn new() -> Self {
        Dir { tmp: tempfile::tempdir().expect("temp dir") }
    }

    pub fn path(&self) -> &Path {
        self.tmp.path()
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.path().join(name)
    }

    /// Writes `text` to `name` (relative to the folder, creating sub-folders).
    pub fn write(&self, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
        let p = self.file(name);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).expect("create folder");
        }
        std::fs::write(&p, text).expect("write file");
        p
    }

    /// The built-in `cornell` with a `size`×`size` film, written to `name`.
    pub fn small_cornell(&self, name: &str, size: u32) -> PathBuf {
        self.write(name, cornell_toml(size))
    }

    /// `mcrt ARGS` in this folder, without a backtrace on panic (a panic must still be seen
    /// as one: the message is kept).
    pub fn cmd(&self, args: &[&str]) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_mcrt"));
        c.args(args).current_dir(self.path()).env_remove("RUST_BACKTRACE");
        c
    }

    pub fn run(&self, args: &[&str]) -> Run {
        let out = self.cmd(args).output().expect("run mcrt");
        Run {
            code: out.status.code(),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }

    /// Starts `mcrt` with its output piped.
    pub fn spawn(&self, args: &[&str]) -> Child {
        self.cmd(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("spawn mcrt")
    }

    /// Runs `mcrt`, which must succeed; returns its stdout.
    pub fn ok(&self, args: &[&str]) -> String {
        let r = self.run(args);
        assert_eq!(r.code, Some(0), "mcrt {}\nstderr: {}", args.join(" "), r.stderr);
        r.stdout
    }

    /// [`Dir::ok`], and nothing may be printed on stderr.
    pub fn ok_quiet(&self, args: &[&str]) -> String {
        let r = self.run(args);
        assert_eq!(r.code, Some(0), "mcrt {}\nstderr: {}", args.join(" "), r.stderr);
        assert!(r.stderr.is_empty(), "mcrt {}: stderr: {}", args.join(" "), r.stderr);
        r.stdout
    }

    /// Every file and folder below the temporary folder, relative to it, with what tells a
    /// changed file: its content (small files) or its length and modification time.
    pub fn snapshot(&self) -> BTreeMap<PathBuf, Vec<u8>> {
        fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
            for e in std::fs::read_dir(d).expect("read folder").flatten() {
                let p = e.path();
                let rel = p.strip_prefix(root).expect("below root").to_path_buf();
                let meta = std::fs::symlink_metadata(&p).expect("metadata");
                if meta.is_dir() {
                    out.insert(rel, Vec::new());
                    walk(root, &p, out);
                } else if meta.len() <= COMPARED_BYTES {
                    out.insert(rel, std::fs::read(&p).unwrap_or_default());
                } else {
                    out.insert(rel, format!("{} bytes, modified {:?}", meta.len(), meta.modified().ok()).into_bytes());
                }
            }
        }
        let mut out = BTreeMap::new();
        walk(self.path(), self.path(), &mut out);
        out
    }

    /// Every file and folder below the temporary folder, relative to it.
    pub fn listing(&self) -> BTreeSet<PathBuf> {
        self.snapshot().into_keys().collect()
    }

    /// The names of the files and folders directly in the temporary folder.
    pub fn names(&self) -> BTreeSet<String> {
        std::fs::read_dir(self.path()).expect("read folder").flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect()
    }

    /// Runs `mcrt` expecting a clean refusal; returns the message (without `error: `).
    /// Checks: exit code 2, no panic, nothing on stdout, exactly one line on stderr, starting
    /// with `error: ` and holding each of `needles`, and no file created, removed or changed.
    pub fn fails(&self, args: &[&str], needles: &[&str]) -> String {
        let before = self.snapshot();
        let r = self.run(args);
        let after = self.snapshot();
        let ctx = format!("mcrt {}\nstderr: {:?}\nstdout: {:?}", args.join(" "), r.stderr, r.stdout);
        for sign in ["panicked", "internal error", "memory allocation", "RUST_BACKTRACE"] {
            assert!(!r.stderr.contains(sign), "a crash ({sign}): {ctx}");
        }
        assert_eq!(r.code, Some(2), "exit code: {ctx}");
        assert!(r.stdout.is_empty(), "nothing on stdout: {ctx}");
        let lines: Vec<&str> = r.stderr.lines().collect();
        assert_eq!(lines.len(), 1, "stderr must be one line: {ctx}");
        assert!(r.stderr.ends_with('\n'), "stderr must end with a newline: {ctx}");
        let msg = lines[0].strip_prefix("error: ").unwrap_or_else(|| panic!("must start with `error: `: {ctx}"));
        for n in needles {
            assert!(msg.contains(n), "expected `{n}` in the message: {ctx}");
        }
        let changed: BTreeSet<&PathBuf> = before.keys().chain(after.keys()).filter(|k| before.get(*k) != after.get(*k)).collect();
        assert!(changed.is_empty(), "files created, removed or changed: {changed:?}: {ctx}");
        msg.to_string()
    }
}

/// The built-in `cornell` scene's TOML with a `size`×`size` film.
pub fn cornell_toml(size: u32) -> String {
    let text = mcrt::scene::builtin::find("cornell").expect("built-in cornell").toml;
    let mut out = String::new();
    let mut section = "";
    let mut replaced = 0;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            section = t;
        }
        if section == "[film]" && (t.starts_with("width") || t.starts_with("height")) {
            out += &format!("{} = {size}\n", if t.starts_with("width") { "width" } else { "height" });
            replaced += 1;
        } else {
            out += line;
            out += "\n";
        }
    }
    assert_eq!(replaced, 2, "cornell's [film] has no width and height lines any more");
    out
}

/// The spp field of a checkpoint (see crates/mcrt/src/checkpoint.rs): after the 24-byte
/// header, width, height, seed (8 bytes), sampler and sample plan.
pub fn checkpoint_spp(path: &Path) -> Option<u32> {
    let b = std::fs::read(path).ok()?;
    let at = 24 + 4 + 4 + 8 + 4 + 4;
    Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
}

/// Waits until the checkpoint `path` holds at least `spp` samples per pixel: true then,
/// false if the process ended first.
pub fn wait_for_spp(child: &mut Child, path: &Path, spp: u32) -> bool {
    let t0 = Instant::now();
    loop {
        if checkpoint_spp(path).is_some_and(|s| s >= spp) {
            return true;
        }
        if child.try_wait().expect("try_wait").is_some() {
            return false;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no checkpoint with {spp} spp after 60 s");
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Sends `sig` to the running `child`.
pub fn signal(child: &Child, sig: i32) {
    // SAFETY: kill with the pid of a child process that has not been waited for
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, sig) }, 0, "kill");
}

/// Renders `scene` in-process exactly as `mcrt render SCENE --spp SPP --seed SEED` does.
pub fn film_of(scene: &Path, seed: u64, spp: u32) -> Film {
    let scene = load_scene(&SceneSource::File(scene.to_path_buf())).expect("scene");
    let spec = scene.integrator.clone().unwrap_or_else(|| IntegratorSpec {
        name: "path".into(),
        options: Default::default(),
        origin: "default".into(),
        option_origins: Vec::new(),
    });
    let integrator = Integrator::from_spec(&spec).expect("integrator");
    let settings = RenderSettings { budget: Budget::Spp(spp), threads: 0, seed, sampler: scene.sampler, adaptive: None };
    let mut film = Film::new(scene.width, scene.height);
    render(&scene, &integrator, &settings, &mut film, 0, &RenderControl::default()).expect("render");
    film
}
