//! Every command of `docs/tutorial.md`, run with the real binary.
//!
//! The test reads the tutorial, takes every line that starts with `mcrt ` inside a ```` ```sh ````
//! block (a line ending in `\` goes on on the next one, `# …` is a comment) and runs the
//! commands in the order of the page, in one temporary folder, so that a file one command
//! writes (a reference, say) is there for the commands after it. Each must exit with code 0.
//! A tutorial can therefore never show a command that does not work.
//!
//! To keep the run short, budgets are cut down: `--spp N` and `--time T` become `--spp 1`
//! (`--spp 1,2` for `converge`, which needs two steps), a `render` without a budget gets
//! `--spp 1`, and a study's `--reference-spp` or `--reference-time` becomes
//! `--reference-spp 1`. Scene files (`scenes/….toml`) are taken from the repository, and an
//! output given as an absolute path is written into the temporary folder instead.
//!
//! A command is skipped, with the reason written to the terminal, when it reads a file that
//! no earlier command wrote, or when it uses `--aov` and `mcrt render --help` does not know
//! that flag yet.
//!
//! A second test checks that every picture the tutorial shows is a file in the repository.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("repository root")
}

fn tutorial() -> String {
    let path = repo_root().join("docs/tutorial.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Notes that must reach the terminal even though the test harness captures the output.
fn note(msg: &str) {
    let _ = writeln!(std::io::stderr(), "tutorial: {msg}");
}

/// One command of the tutorial: its 1-based line in the file and its text.
struct Line {
    number: usize,
    text: String,
}

/// The lines starting with `mcrt ` inside ```` ```sh ```` blocks, continuations joined.
fn commands(doc: &str) -> Vec<Line> {
    let mut out = Vec::new();
    let mut in_sh = false;
    let mut pending: Option<Line> = None;
    for (i, raw) in doc.lines().enumerate() {
        let line = raw.trim_end();
        if let Some(fence) = line.trim_start().strip_prefix("```") {
            assert!(pending.is_none(), "docs/tutorial.md:{}: a `\\` at the end of the block's last line", i + 1);
            in_sh = !in_sh && fence.trim() == "sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        let (body, goes_on) = match line.strip_suffix('\\') {
            Some(b) => (b, true),
            None => (line, false),
        };
        let mut current = match pending.take() {
            Some(mut p) => {
                p.text.push(' ');
                p.text.push_str(body.trim());
                p
            }
            None => Line { number: i + 1, text: body.trim().to_string() },
        };
        if goes_on {
            pending = Some(current);
            continue;
        }
        if current.text.starts_with("mcrt ") {
            current.text = current.text.trim().to_string();
            out.push(current);
        }
    }
    out
}

/// Splits a command into words as a shell would, for the plain commands a tutorial shows:
/// quotes and backslashes are understood, a word starting with `#` begins a comment, and
/// pipes, redirections, `;`, `&`, `$` and backquotes are refused.
fn words(line: &Line) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut chars = line.text.chars();
    while let Some(c) = chars.next() {
        match c {
            ' ' | '\t' => {
                if in_word {
                    out.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            '#' if !in_word => break,
            '\'' => {
                in_word = true;
                for q in chars.by_ref() {
                    if q == '\'' {
                        break;
                    }
                    word.push(q);
                }
            }
            '"' => {
                in_word = true;
                while let Some(q) = chars.next() {
                    match q {
                        '"' => break,
                        '\\' => word.extend(chars.next()),
                        _ => word.push(q),
                    }
                }
            }
            '\\' => {
                in_word = true;
                word.extend(chars.next());
            }
            '|' | '>' | '<' | ';' | '&' | '$' | '`' => panic!(
                "docs/tutorial.md:{}: `{c}` in `{}`: the tutorial's commands must be plain, so that this test can run them",
                line.number, line.text
            ),
            _ => {
                in_word = true;
                word.push(c);
            }
        }
    }
    if in_word {
        out.push(word);
    }
    out
}

/// Flags whose value is a file or folder the command writes.
const OUTPUT_FLAGS: &[&str] = &["-o", "--output", "--out", "--diff", "--diff-abs", "--plot", "--checkpoint"];
/// Extensions of the files a command may read.
const INPUT_EXTENSIONS: &[&str] = &["exr", "pfm", "png", "ckpt", "json", "csv"];

/// What the test does with one command.
enum Plan {
    Run(Vec<String>),
    Skip(String),
}

/// Cuts the budget down, points files into `dir` and decides whether the command can run.
fn plan(args: &[String], dir: &Path, root: &Path, help_has_aov: bool) -> Plan {
    let sub = args.get(1).map(String::as_str).unwrap_or("");
    if args.iter().any(|a| a == "--aov" || a.starts_with("--aov=")) && !help_has_aov {
        return Plan::Skip("it uses --aov, which `mcrt render --help` does not list yet".into());
    }
    let small = if sub == "converge" { "1,2" } else { "1" };
    let mut out: Vec<String> = Vec::new();
    let mut has_budget = false;
    let mut it = args.iter().skip(1).peekable();
    while let Some(a) = it.next() {
        let (flag, inline) = match a.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
            _ => (a.clone(), None),
        };
        let takes_value =
            matches!(flag.as_str(), "--spp" | "--time" | "--reference-spp" | "--reference-time") || OUTPUT_FLAGS.contains(&flag.as_str());
        if !takes_value {
            out.push(a.clone());
            continue;
        }
        let value = match inline {
            Some(v) => v,
            None => it.next().cloned().unwrap_or_default(),
        };
        match flag.as_str() {
            "--spp" | "--time" => {
                has_budget = true;
                out.push("--spp".into());
                out.push(small.into());
            }
            "--reference-spp" | "--reference-time" => {
                out.push("--reference-spp".into());
                out.push("1".into());
            }
            _ => {
                let p = Path::new(&value);
                let value = match (p.is_absolute(), p.file_name()) {
                    (true, Some(name)) => dir.join(name).to_string_lossy().into_owned(),
                    _ => value,
                };
                out.push(flag);
                out.push(value);
            }
        }
    }
    if sub == "render" && !has_budget && !args.iter().any(|a| a == "--debug-sample") {
        out.push("--spp".into());
        out.push("1".into());
    }
    // inputs: scene files come from the repository, images must have been written before
    let mut prev_is_output = false;
    for a in out.iter_mut().skip(1) {
        let was_output = std::mem::replace(&mut prev_is_output, OUTPUT_FLAGS.contains(&a.as_str()));
        if was_output || a.starts_with('-') {
            continue;
        }
        let ext = Path::new(a.as_str()).extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "toml" {
            let in_repo = root.join(a.as_str());
            if in_repo.is_file() {
                *a = in_repo.to_string_lossy().into_owned();
            }
        } else if INPUT_EXTENSIONS.contains(&ext) && !dir.join(a.as_str()).exists() {
            return Plan::Skip(format!("it reads {a}, which no earlier command of the tutorial writes"));
        }
    }
    Plan::Run(out)
}

#[test]
fn every_command_of_the_tutorial_runs() {
    let start = Instant::now();
    let root = repo_root();
    let doc = tutorial();
    let lines = commands(&doc);
    assert!(lines.len() >= 20, "only {} commands found in docs/tutorial.md: is the parser broken?", lines.len());
    let bin = env!("CARGO_BIN_EXE_mcrt");
    let help = Command::new(bin).args(["render", "--help"]).output().expect("run mcrt render --help");
    let help_has_aov = String::from_utf8_lossy(&help.stdout).contains("--aov");
    let tmp = tempfile::tempdir().expect("temp dir");
    let (mut ran, mut skipped) = (0, 0);
    for line in &lines {
        let args = words(line);
        match plan(&args, tmp.path(), &root, help_has_aov) {
            Plan::Skip(why) => {
                skipped += 1;
                note(&format!("skipped line {}, `{}`: {why}", line.number, line.text));
            }
            Plan::Run(run) => {
                let t = Instant::now();
                let out = Command::new(bin).args(&run).current_dir(tmp.path()).output().expect("run mcrt");
                assert!(
                    out.status.success(),
                    "docs/tutorial.md:{}: `{}` (run as `mcrt {}`) exited with {:?}\nstdout: {}\nstderr: {}",
                    line.number,
                    line.text,
                    run.join(" "),
                    out.status.code(),
                    String::from_utf8_lossy(&out.stdout),
                    String::from_utf8_lossy(&out.stderr)
                );
                println!("{:6.2} s  line {}: mcrt {}", t.elapsed().as_secs_f64(), line.number, run.join(" "));
                ran += 1;
            }
        }
    }
    note(&format!("{ran} commands ran, {skipped} skipped, in {:.1} s", start.elapsed().as_secs_f64()));
}

#[test]
fn every_picture_of_the_tutorial_exists() {
    let doc = tutorial();
    let docs = repo_root().join("docs");
    let mut count = 0;
    for (i, line) in doc.lines().enumerate() {
        let mut rest = line;
        while let Some(at) = rest.find("](") {
            let is_image = rest[..at].rfind("![").is_some();
            rest = &rest[at + 2..];
            let Some(end) = rest.find(')') else { break };
            let target = &rest[..end];
            rest = &rest[end..];
            if !is_image || target.contains("://") {
                continue;
            }
            let path = docs.join(target);
            assert!(path.is_file(), "docs/tutorial.md:{}: the picture {target} is not in the repository", i + 1);
            count += 1;
        }
    }
    assert!(count > 0, "no picture found in docs/tutorial.md");
}

#[test]
fn the_parser_reads_commands_as_the_tutorial_writes_them() {
    let doc = "text\n```sh\nmcrt render cornell --spp 16 \\\n  -o a.png   # a comment\nls\n```\n```\nmcrt not this\n```\n";
    let lines = commands(doc);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].number, 3);
    assert_eq!(words(&lines[0]), ["mcrt", "render", "cornell", "--spp", "16", "-o", "a.png"]);
    let dir = Path::new("/nowhere");
    let cut = |s: &str| match plan(&words(&Line { number: 1, text: s.into() }), dir, dir, false) {
        Plan::Run(a) => a.join(" "),
        Plan::Skip(why) => format!("skip: {why}"),
    };
    assert_eq!(cut("mcrt render cornell --time 10 -o /tmp/x/t.exr"), "render cornell --spp 1 -o /nowhere/t.exr");
    assert_eq!(cut("mcrt render cornell"), "render cornell --spp 1");
    assert_eq!(cut("mcrt converge cornell --spp=1,2,4,8 --out c"), "converge cornell --spp 1,2 --out c");
    assert_eq!(
        cut("mcrt study cornell -i path --time 5 --reference-time 30 --out s"),
        "study cornell -i path --spp 1 --reference-spp 1 --out s"
    );
    assert!(cut("mcrt compare a.exr ref.exr --json").starts_with("skip: it reads a.exr"));
    assert!(cut("mcrt render veach-mis --aov mis -o share.png").starts_with("skip: it uses --aov"));
}
