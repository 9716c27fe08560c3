//! `mcrt render --part K/P`, `mcrt merge` of parts, and `mcrt slurm submit --dry-run` and
//! `mcrt slurm status` (the real cluster is scripts/slurm-e2e.sh).
//!
//! - The parts 0..P of a render, merged, are the file the whole render writes, byte for byte
//!   (P = 1, 3, 4; spp 10, which 3 and 4 do not divide): the same colour, variance and count
//!   bits, the same header.
//! - Merge refuses parts of another scene, another seed, duplicates and overlaps, names the
//!   missing parts, and `--partial` merges what is there (its count is the samples present).
//! - `--part` with `--time` is refused: a part is a slice of a planned sample count.
//! - The scripts of a dry run: array size, afterok, requeue, absolute checkpoint paths.
//! - Status of a job directory with fabricated state files and a real checkpoint.

use crate::common;

use common::Dir;
use mcrt::image::read_exr_channels;
use std::path::Path;

const SPP: &str = "10";

fn render_part(dir: &Dir, scene: &str, part: &str, out: &str, extra: &[&str]) {
    let mut args = vec!["render", scene, "--spp", SPP, "--part", part, "-o", out, "-q", "--threads", "2"];
    args.extend_from_slice(extra);
    dir.ok_quiet(&args);
}

#[test]
fn all_parts_merge_to_the_whole_render_byte_for_byte() {
    let dir = Dir::new();
    let scene = dir.small_cornell("box.toml", 24);
    let scene = scene.to_str().unwrap();
    dir.ok_quiet(&["render", scene, "--spp", SPP, "-o", "whole.exr", "-q"]);
    let whole = std::fs::read(dir.file("whole.exr")).unwrap();
    for parts in [1u32, 3, 4] {
        let mut names = Vec::new();
        // rendered in reverse order and given to merge shuffled: the order does not matter
        for k in (0..parts).rev() {
            let name = format!("p{k}of{parts}.exr");
            render_part(&dir, scene, &format!("{k}/{parts}"), &name, &[]);
            names.push(name);
        }
        names.rotate_left(1);
        let out = format!("merged{parts}.exr");
        let mut args = vec!["merge"];
        args.extend(names.iter().map(String::as_str));
        args.extend(["-o", &out]);
        let said = dir.ok_quiet(&args);
        assert!(said.contains(&format!("merged all {parts} parts: 10 spp")), "{said}");
        let merged = std::fs::read(dir.file(&out)).unwrap();
        assert!(merged == whole, "{parts} parts merged differ from the whole render");
    }
    // a part's own file says what it is and holds its samples only
    let ch = read_exr_channels(&dir.file("p1of3.exr")).unwrap();
    let note = &ch.texts.iter().find(|(n, _)| n == "mcrtPart").expect("part attribute").1;
    assert!(note.contains("part=1/3\nsamples=3..6\nspp=10\n"), "{note}");
    assert!(note.contains("scene_hash=") && note.contains("seed=0") && note.contains("integrator=path"), "{note}");
    assert!(ch.get("count").unwrap().iter().all(|&c| c == 3.0));
}

#[test]
fn merge_refuses_what_is_not_one_render_and_names_the_missing() {
    let dir = Dir::new();
    let a = dir.small_cornell("a.toml", 8);
    // the same scene with another light: another fingerprint
    let b = dir.write("b.toml", common::cornell_toml(8) + "\n# the same box, another text: another fingerprint\n");
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    for k in 0..4 {
        render_part(&dir, a, &format!("{k}/4"), &format!("a{k}.exr"), &[]);
    }
    render_part(&dir, b, "1/4", "b1.exr", &[]);
    render_part(&dir, a, "1/4", "s1.exr", &["--seed", "9"]);
    render_part(&dir, a, "0/2", "h0.exr", &[]);
    dir.fails(&["merge", "a0.exr", "b1.exr", "a2.exr", "a3.exr", "-o", "m.exr"], &["b1.exr: scene_hash differs", "a0.exr"]);
    dir.fails(&["merge", "a0.exr", "s1.exr", "a2.exr", "a3.exr", "-o", "m.exr"], &["s1.exr: seed differs: `9` there, `0` in a0.exr"]);
    dir.fails(&["merge", "a0.exr", "a1.exr", "a1.exr", "a2.exr", "a3.exr", "-o", "m.exr"], &["a1.exr and a1.exr are the same part 1/4"]);
    dir.fails(&["merge", "h0.exr", "a1.exr", "a2.exr", "a3.exr", "-o", "m.exr"], &["overlap", "h0.exr (part 0/2 (samples 0..5))"]);
    dir.fails(&["merge", "a0.exr", "a2.exr", "-o", "m.exr"], &["missing part 1/4 (samples 2..5), part 3/4 (samples 7..10)", "--partial"]);
    dir.fails(&["merge", "a0.exr", "whole.exr", "-o", "m.exr"], &["whole.exr"]);
    dir.ok_quiet(&["render", a, "--spp", SPP, "-o", "whole.exr", "-q"]);
    dir.fails(&["merge", "a0.exr", "whole.exr", "-o", "m.exr"], &["a0.exr is part 0/4", "whole.exr is a whole render"]);
    dir.fails(&["merge", "whole.exr", "-o", "m.exr"], &["one render alone"]);
    // a preview: the parts there are, their samples counted (0..2 and 5..7: 4 samples)
    let said = dir.ok_quiet(&["merge", "a0.exr", "a2.exr", "--partial", "-o", "preview.exr"]);
    assert!(said.contains("2 parts: 4 of 10 spp (a preview; missing part 1/4"), "{said}");
    let ch = read_exr_channels(&dir.file("preview.exr")).unwrap();
    assert!(ch.get("count").unwrap().iter().all(|&c| c == 4.0));
    assert!(!ch.texts.iter().any(|(n, _)| n == "mcrtPart"), "a merge is no part");
}

#[test]
fn part_flags_are_checked() {
    let dir = Dir::new();
    let a = dir.small_cornell("a.toml", 8);
    let a = a.to_str().unwrap();
    dir.fails(&["render", a, "--time", "1", "--part", "0/2", "-o", "t.exr"], &["--part: 0/2", "--time plans none", "--spp N"]);
    dir.fails(&["render", a, "--spp", "4", "--part", "2/2", "-o", "t.exr"], &["--part", "0 ≤ K < P"]);
    dir.fails(&["render", a, "--spp", "4", "--part", "0/5", "-o", "t.exr"], &["--part: 0/5: 5 parts of 4 samples"]);
    dir.fails(&["render", a, "--spp", "4", "--part", "0/2", "-o", "t.png"], &["needs an .exr output"]);
    dir.fails(&["render", a, "--spp", "4", "--part", "0/2", "--sampler", "stratified", "-o", "t.exr"], &["stratified"]);
    dir.fails(&["render", a, "--spp", "4", "--part", "0/2", "--aov", "albedo", "-o", "t.exr"], &["AOVs"]);
}

#[test]
fn a_stopped_part_resumes_its_own_checkpoint_only() {
    let dir = Dir::new();
    let a = dir.small_cornell("a.toml", 8);
    let a = a.to_str().unwrap();
    // part 1/2 of 10 holds 5..10; a checkpoint of part 0/2 (at sample 5) is not of it
    render_part(&dir, a, "0/2", "p0.exr", &["--checkpoint", "p0.ckpt"]);
    dir.fails(
        &["render", a, "--spp", SPP, "--part", "1/2", "-o", "p1.exr", "--resume", "p0.ckpt", "--checkpoint", "p1.ckpt"],
        &["p0.ckpt", "holds samples 0..5 of every pixel", "the checkpoint of another part"],
    );
    // its own checkpoint, done, resumes to the same file
    render_part(&dir, a, "1/2", "p1.exr", &["--checkpoint", "p1.ckpt"]);
    let first = std::fs::read(dir.file("p1.exr")).unwrap();
    render_part(&dir, a, "1/2", "p1.exr", &["--resume", "p1.ckpt"]);
    assert!(std::fs::read(dir.file("p1.exr")).unwrap() == first);
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn slurm_dry_run_writes_the_two_scripts() {
    let dir = Dir::new();
    let scene = dir.small_cornell("box.toml", 8);
    let said = dir.ok_quiet(&[
        "slurm",
        "submit",
        "box.toml",
        "--spp",
        "64",
        "--parts",
        "5",
        "--dir",
        "job",
        "-o",
        "out.exr",
        "--partition",
        "gpu",
        "--time",
        "00:30:00",
        "--sbatch-arg=--account=lab",
        "--dry-run",
    ]);
    assert!(said.contains("dry run"), "{said}");
    let job = dir.path().canonicalize().unwrap().join("job");
    let render = read(&job, "render.sbatch");
    let merge = read(&job, "merge.sbatch");
    for line in ["#SBATCH --array=0-4", "#SBATCH --requeue", "#SBATCH --partition=gpu", "#SBATCH --time=00:30:00", "#SBATCH --account=lab"]
    {
        assert!(render.lines().any(|l| l == line), "render.sbatch lacks `{line}`:\n{render}");
    }
    let jd = job.display().to_string();
    assert!(render.contains(&format!("DIR={jd}\n")) && render.contains("PART=\"$DIR/part-$K\""), "{render}");
    assert!(render.contains("--checkpoint \"$PART.ckpt\"") && render.contains("--resume \"$PART.ckpt\""), "{render}");
    assert!(render.contains("--part \"$K/5\""), "{render}");
    assert!(render.contains(&scene.canonicalize().unwrap().display().to_string()), "the scene by its absolute path:\n{render}");
    assert!(render.contains(&format!("#SBATCH --output={jd}/logs/part-%a.log")), "{render}");
    assert!(merge.lines().any(|l| l == "#SBATCH --dependency=afterok:RENDER_JOB_ID"), "{merge}");
    assert!(merge.lines().any(|l| l == "#SBATCH --kill-on-invalid-dep=no"), "{merge}");
    assert!(merge.contains(&format!("-o {}/out.exr", dir.path().canonicalize().unwrap().display())), "{merge}");
    // every mcrt the scripts run is the absolute path of this one
    let exe = Path::new(env!("CARGO_BIN_EXE_mcrt")).canonicalize().unwrap().display().to_string();
    assert!(render.contains(&format!("{exe} render")) && merge.contains(&format!("{exe} merge")), "{render}\n{merge}");
    // nothing is submitted for a bad scene or too many parts
    dir.fails(&["slurm", "submit", "nope.toml", "--spp", "8", "--parts", "2", "--dir", "j2", "-o", "o.exr", "--dry-run"], &["nope.toml"]);
    dir.fails(
        &["slurm", "submit", "box.toml", "--spp", "4", "--parts", "8", "--dir", "j2", "-o", "o.exr", "--dry-run"],
        &["--parts: 8 parts of 4 spp"],
    );
}

#[test]
fn slurm_status_reads_the_job_directory() {
    let dir = Dir::new();
    let a = dir.small_cornell("a.toml", 8);
    let a = a.to_str().unwrap();
    let job = dir.file("job");
    std::fs::create_dir_all(&job).unwrap();
    // 4 parts of 40 spp: 0 done, 1 running with a checkpoint at sample 16 (6 of its 10),
    // 2 never started, 3 failed
    dir.write("job/job.txt", "scene=a.toml\nspp=40\nparts=4\noutput=/x/out.exr\nrender_job=none\nmerge_job=none\n");
    dir.write("job/part-0.start", "1000\n");
    dir.write("job/part-0.state", "done 1010\n");
    dir.write("job/part-1.start", "1000\n");
    dir.write("job/part-1.state", "running 1000 node7 1\n");
    // a checkpoint at sample 16: for part 1 (samples 10..20), 6 samples done
    dir.ok_quiet(&["render", a, "--spp", "16", "-o", "job/ignored.exr", "-q", "--checkpoint", "job/part-1.ckpt"]);
    dir.write("job/part-3.state", "failed 1020 exit 2: error: /data/box.toml: Is a directory (os error 21)\n");
    let out = dir.ok_quiet(&["slurm", "status", "job"]);
    let line = |k: u32| out.lines().find(|l| l.starts_with(&format!("part {k}/4"))).unwrap_or_else(|| panic!("no part {k}: {out}"));
    assert!(line(0).contains("samples 0..10") && line(0).ends_with("done in 10 s"), "{out}");
    assert!(line(1).contains("running on node7: 6 of 10 samples (checkpoint") && line(1).contains("requeued 1 times"), "{out}");
    assert!(line(2).ends_with("pending"), "{out}");
    assert!(line(3).contains("failed: exit 2: error: /data/box.toml: Is a directory"), "{out}");
    assert!(out.contains("merge: not run yet; waits for ever: part 3/4 failed"), "{out}");
    assert!(
        out.contains("1 done, 1 running, 1 pending, 1 failed; 24 samples per pixel left, not before the failed parts run again"),
        "{out}"
    );
    dir.fails(&["slurm", "status", "nowhere"], &["nowhere/job.txt"]);
}

#[test]
fn parts_of_a_wide_filter_render_are_refused() {
    let dir = Dir::new();
    let box_scene = dir.small_cornell("box.toml", 8);
    let text = std::fs::read_to_string(&box_scene).unwrap();
    assert!(text.contains("filter = \"box\""), "{text}");
    dir.write("wide.toml", text.replace("filter = \"box\"", "filter = \"gaussian\""));
    dir.fails(&["render", "wide.toml", "--spp", "4", "--part", "0/2", "-o", "p.exr"], &["--part: 0/2", "gaussian", "box filter"]);
}
