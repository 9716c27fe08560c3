//! `mcrt scenes` lists every built-in scene, one line each: its name, then its summary.

use mcrt::scene::builtin::BUILTINS;
use std::process::Command;

#[test]
fn mcrt_scenes_lists_every_builtin() {
    let out = Command::new(env!("CARGO_BIN_EXE_mcrt")).arg("scenes").output().expect("run mcrt scenes");
    assert!(out.status.success(), "mcrt scenes failed: {}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8(out.stdout).expect("utf-8 output");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), BUILTINS.len(), "one line per built-in:\n{stdout}");
    for (line, b) in lines.iter().zip(BUILTINS) {
        let (name, summary) = line.split_once(' ').unwrap_or((line, ""));
        assert_eq!(name, b.name, "line {line:?}");
        assert_eq!(summary.trim(), b.summary, "line {line:?}");
    }
}

#[test]
fn a_new_builtin_renders_by_name() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = Command::new(env!("CARGO_BIN_EXE_mcrt"))
        .current_dir(dir.path())
        .args(["render", "veach-mis", "--spp", "1", "-q", "-o", "v.png"])
        .output()
        .expect("run mcrt render");
    assert!(out.status.success(), "mcrt render veach-mis failed: {}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.path().join("v.png").is_file(), "no v.png written");
}

/// A reader that stops early (`mcrt scenes | head -1`) closes the pipe: `mcrt` ends quietly
/// with success, not with an internal error. The pipe's read end is closed before `mcrt`
/// starts, so its first write always fails.
#[test]
fn a_closed_stdout_ends_quietly() {
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_mcrt")).arg("scenes").stdout(writer).output().expect("run mcrt scenes");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.is_empty(), "mcrt wrote to stderr: {stderr}");
    assert_eq!(out.status.code(), Some(0), "exit status {:?}", out.status);
}
