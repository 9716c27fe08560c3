//! `mcrt slurm submit` and `mcrt slurm status`: one render spread over a Slurm cluster as a
//! job array of parts (`mcrt render --part K/P`, each with its checkpoint) and a merge job
//! that waits for all of them (`afterok`). docs/cluster.md tells what must be shared and
//! how faults (preemption, requeue, a failed part) are met.
//!
//! What a job directory DIR holds:
//!
//! | file | written by | says |
//! |---|---|---|
//! | `job.txt` | submit | `key=value` lines: scene, spp, parts, output, job ids |
//! | `render.sbatch`, `merge.sbatch` | submit | the two batch scripts |
//! | `part-K.state` | a part's script | `running START HOST RESTARTS`, `done END`, `stopped WHEN`, `failed WHEN exit N: LAST ERROR LINE` |
//! | `part-K.start` | a part's script | when it first started (kept across requeues) |
//! | `part-K.ckpt` | `mcrt render --checkpoint` | the part's saved state; a requeued part resumes from it |
//! | `part-K.exr` | `mcrt render --part` | the part's image and exact sums |
//! | `merge.state` | the merge script | `done END` or `failed WHEN exit N: LAST ERROR LINE` |
//! | `logs/` | Slurm | each part's and the merge's output |

mod scripts;
mod status;

use crate::args::{self, resolve_spec};
use anyhow::Result;
use clap::{Args, Subcommand};
use mcrt::integrator::Integrator;
use mcrt::Error;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct SlurmArgs {
    #[command(subcommand)]
    pub command: SlurmCommand,
}

#[derive(Subcommand, Debug)]
pub enum SlurmCommand {
    /// Write DIR/render.sbatch (a job array, one part per task) and DIR/merge.sbatch (after
    /// every part, with afterok), and submit both with sbatch.
    Submit(SubmitArgs),
    /// Each part of the job in DIR (pending, running with its samples so far, done, failed)
    /// and an estimate of the time left.
    Status(StatusArgs),
}

#[derive(Args, Debug, Clone)]
pub struct SubmitArgs {
    /// A scene file (.toml) or the name of a built-in scene; a file must be on the shared
    /// file system (with the files it names).
    pub scene: String,
    /// Samples per pixel of the whole render.
    #[arg(long)]
    pub spp: u32,
    /// Number of parts (array tasks).
    #[arg(long)]
    pub parts: u32,
    /// The job directory (created if missing), on the shared file system.
    #[arg(long, value_name = "DIR")]
    pub dir: PathBuf,
    /// The merged image (an .exr file), on the shared file system.
    #[arg(short = 'o', long = "output", value_name = "OUT.exr")]
    pub output: PathBuf,
    /// Slurm partition of both jobs.
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each part (Slurm's format: MINUTES, HH:MM:SS, D-HH…); at the limit a part
    /// saves its checkpoint and stops.
    #[arg(long)]
    pub time: Option<String>,
    /// Another option for sbatch, given to both jobs (repeatable), e.g. --sbatch-arg=--account=lab.
    #[arg(long = "sbatch-arg", value_name = "ARG", allow_hyphen_values = true)]
    pub sbatch_args: Vec<String>,
    /// CPUs of each part (its render threads).
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: u32,
    /// Seconds between a part's checkpoints.
    #[arg(long, default_value_t = 30.0)]
    pub checkpoint_every: f64,
    #[arg(long, value_name = "WxH", value_parser = args::parse_size, allow_hyphen_values = true, help = args::SIZE_HELP)]
    pub size: Option<(u32, u32)>,
    /// Seed of the random number streams.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(short = 'i', long = "integrator", help = args::integrator_help())]
    pub integrator: Option<String>,
    /// Write the scripts and print the sbatch commands, submit nothing.
    #[arg(long)]
    pub dry_run: bool,
}

#[derive(Args, Debug)]
pub struct StatusArgs {
    /// The job directory given to `mcrt slurm submit`.
    pub dir: PathBuf,
}

pub fn run(a: SlurmArgs) -> Result<()> {
    match a.command {
        SlurmCommand::Submit(s) => submit(s),
        SlurmCommand::Status(s) => status::run(&s.dir),
    }
}

/// Everything the scripts need, with every path absolute.
pub(crate) struct Plan {
    pub mcrt: PathBuf,
    /// The scene as `mcrt render` takes it: an absolute path, or a built-in name.
    pub scene: String,
    pub dir: PathBuf,
    pub output: PathBuf,
    pub a: SubmitArgs,
}

/// `path` made absolute without requiring it to exist: its folder resolved (symbolic links
/// included), its name kept.
fn absolute_in_existing_folder(path: &Path, what: &str) -> Result<PathBuf, Error> {
    let name = path.file_name().ok_or_else(|| Error::Invalid(format!("{what}: {}: not a file name", path.display())))?;
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let parent = parent
        .canonicalize()
        .map_err(|e| Error::Io { path: path.display().to_string(), reason: format!("{what}: folder `{}`: {e}", parent.display()) })?;
    Ok(parent.join(name))
}

fn submit(a: SubmitArgs) -> Result<()> {
    // every check a part would make, here, before anything is submitted
    if a.parts == 0 || a.parts > a.spp {
        return Err(Error::Invalid(format!(
            "--parts: {} parts of {} spp: must be in 1..={} (at least one sample a part)",
            a.parts, a.spp, a.spp
        ))
        .into());
    }
    if !(a.checkpoint_every.is_finite() && a.checkpoint_every > 0.0) {
        return Err(Error::Invalid(format!("--checkpoint-every: must be a positive number of seconds, got {}", a.checkpoint_every)).into());
    }
    if a.cpus_per_task == 0 {
        return Err(Error::Invalid("--cpus-per-task: must be at least 1".into()).into());
    }
    let is_exr = a.output.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if !is_exr {
        return Err(Error::Invalid(format!("-o: {}: must be an .exr file (the merge writes EXR)", a.output.display())).into());
    }
    let src = mcrt::scene::SceneSource::resolve(&a.scene)?;
    let scene = mcrt::scene::load_scene_with(&src, &mcrt::scene::LoadOptions { film_size: a.size, ..Default::default() })?;
    let spec = resolve_spec(&scene, a.integrator.as_deref())?;
    Integrator::from_spec(&spec)?;
    let scene_arg = match &src {
        mcrt::scene::SceneSource::File(p) => {
            p.canonicalize().map_err(|e| Error::Io { path: p.display().to_string(), reason: e.to_string() })?.display().to_string()
        }
        mcrt::scene::SceneSource::Builtin(n) => n.to_string(),
    };
    std::fs::create_dir_all(a.dir.join("logs")).map_err(|e| Error::Io { path: a.dir.display().to_string(), reason: e.to_string() })?;
    let dir = a.dir.canonicalize().map_err(|e| Error::Io { path: a.dir.display().to_string(), reason: e.to_string() })?;
    if dir.join("job.txt").exists() && !a.dry_run {
        return Err(Error::Invalid(format!(
            "--dir: {}: holds a job already (job.txt); give each render a directory of its own",
            dir.display()
        ))
        .into());
    }
    let output = absolute_in_existing_folder(&a.output, "-o")?;
    let mcrt = std::env::current_exe()
        .and_then(|p| p.canonicalize())
        .map_err(|e| Error::Invalid(format!("cannot find the mcrt executable to run on the nodes: {e}")))?;
    let plan = Plan { mcrt, scene: scene_arg, dir, output, a };
    scripts::write_and_submit(&plan)
}
