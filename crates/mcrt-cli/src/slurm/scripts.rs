//! The two batch scripts of `mcrt slurm submit`, and their submission.

use super::Plan;
use anyhow::Result;
use mcrt::Error;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

/// `s` quoted for the shell: in single quotes, a quote inside as `'\''`.
pub(crate) fn sh(s: &str) -> String {
    if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "/._-+:=,@%".contains(c)) {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn p(path: &Path) -> String {
    sh(&path.display().to_string())
}

/// The `#SBATCH` lines both jobs share: partition and the extra arguments.
fn common_lines(plan: &Plan) -> String {
    let mut t = String::new();
    if let Some(part) = &plan.a.partition {
        let _ = writeln!(t, "#SBATCH --partition={part}");
    }
    for arg in &plan.a.sbatch_args {
        let _ = writeln!(t, "#SBATCH {arg}");
    }
    t
}

/// DIR/render.sbatch: a job array of `parts` tasks, task K rendering part K/P with its
/// checkpoint, resuming from it when the task was requeued.
pub(crate) fn render_script(plan: &Plan) -> String {
    let a = &plan.a;
    let dir = p(&plan.dir);
    let mut flags = format!("--spp {} --seed {} --checkpoint-every {}", a.spp, a.seed, a.checkpoint_every);
    if let Some((w, h)) = a.size {
        let _ = write!(flags, " --size {w}x{h}");
    }
    if let Some(i) = &a.integrator {
        let _ = write!(flags, " -i {}", sh(i));
    }
    let mut t = String::new();
    let _ = writeln!(t, "#!/bin/bash");
    let _ =
        writeln!(t, "# Written by mcrt slurm submit: part K of {} of {} at {} spp, one part per array task.", a.parts, plan.scene, a.spp);
    let _ = writeln!(t, "# Every path is absolute: DIR, the scene, the output and mcrt must be on a file system");
    let _ = writeln!(t, "# that every node sees at the same path (docs/cluster.md).");
    let _ = writeln!(t, "#SBATCH --job-name=mcrt-render");
    let _ = writeln!(t, "#SBATCH --array=0-{}", a.parts - 1);
    let _ = writeln!(t, "#SBATCH --cpus-per-task={}", a.cpus_per_task);
    let _ = writeln!(t, "#SBATCH --ntasks=1");
    // preempted or requeued tasks run again; the part then resumes from its checkpoint
    let _ = writeln!(t, "#SBATCH --requeue");
    let _ = writeln!(t, "#SBATCH --open-mode=append");
    let _ = writeln!(t, "#SBATCH --output={}/logs/part-%a.log", plan.dir.display());
    if let Some(time) = &a.time {
        let _ = writeln!(t, "#SBATCH --time={time}");
    }
    t += &common_lines(plan);
    let _ = writeln!(
        t,
        r#"set -u
K=${{SLURM_ARRAY_TASK_ID:?this script is run by sbatch as a task of a job array}}
DIR={dir}
PART="$DIR/part-$K"
# SIGTERM (preemption, requeue, time limit) reaches mcrt too, which saves its checkpoint and
# exits with 143; the shell waits for it and records the stop
trap ':' TERM
[ -f "$PART.start" ] || date +%s >"$PART.start"
echo "running $(date +%s) $(hostname) ${{SLURM_RESTART_COUNT:-0}}" >"$PART.state"
if [ -f "$PART.ckpt" ]; then
    STATE=(--resume "$PART.ckpt")
else
    STATE=(--checkpoint "$PART.ckpt")
fi
{mcrt} render {scene} {flags} \
    --part "$K/{parts}" --threads "${{SLURM_CPUS_PER_TASK:-{cpus}}}" -o "$PART.exr" "${{STATE[@]}}" 2>"$PART.err"
rc=$?
cat "$PART.err" >&2
case $rc in
0) echo "done $(date +%s)" >"$PART.state" ;;
130 | 143) echo "stopped $(date +%s) by a signal; the checkpoint part-$K.ckpt is where it goes on" >"$PART.state" ;;
*) echo "failed $(date +%s) exit $rc: $(tail -n 1 "$PART.err")" >"$PART.state" ;;
esac
exit $rc"#,
        mcrt = p(&plan.mcrt),
        scene = sh(&plan.scene),
        parts = a.parts,
        cpus = a.cpus_per_task,
    );
    t
}

/// DIR/merge.sbatch: after every task of the array `render_job` ended well, merges the parts
/// into the output. Run by hand (`bash DIR/merge.sbatch`) it merges what is there, or says
/// which parts are missing.
pub(crate) fn merge_script(plan: &Plan, render_job: &str) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "#!/bin/bash");
    let _ = writeln!(t, "# Written by mcrt slurm submit: merges the {} parts in DIR once all are done.", plan.a.parts);
    let _ = writeln!(t, "#SBATCH --job-name=mcrt-merge");
    let _ = writeln!(t, "#SBATCH --dependency=afterok:{render_job}");
    // a failed part leaves this job waiting (not cancelled), and `mcrt slurm status` says why
    let _ = writeln!(t, "#SBATCH --kill-on-invalid-dep=no");
    let _ = writeln!(t, "#SBATCH --cpus-per-task=1");
    let _ = writeln!(t, "#SBATCH --ntasks=1");
    let _ = writeln!(t, "#SBATCH --output={}/logs/merge.log", plan.dir.display());
    t += &common_lines(plan);
    let _ = writeln!(
        t,
        r#"set -u
DIR={dir}
shopt -s nullglob
PARTS=("$DIR"/part-*.exr)
if [ ${{#PARTS[@]}} -eq 0 ]; then
    echo "failed $(date +%s) exit 2: no part has written its image yet" | tee "$DIR/merge.state" >&2
    exit 2
fi
{mcrt} merge "${{PARTS[@]}}" -o {out} 2>"$DIR/merge.err"
rc=$?
cat "$DIR/merge.err" >&2
if [ $rc -eq 0 ]; then
    echo "done $(date +%s)" >"$DIR/merge.state"
else
    echo "failed $(date +%s) exit $rc: $(tail -n 1 "$DIR/merge.err")" >"$DIR/merge.state"
fi
exit $rc"#,
        dir = p(&plan.dir),
        mcrt = p(&plan.mcrt),
        out = p(&plan.output),
    );
    t
}

fn write(path: &Path, text: &str) -> Result<(), Error> {
    mcrt::atomic::write_through_temp(path, |tmp| std::fs::write(tmp, text).map_err(|e| e.to_string()))
}

/// `sbatch --parsable SCRIPT`: the job id, or an error with what sbatch said.
fn sbatch(script: &Path) -> Result<String, Error> {
    let out = Command::new("sbatch").arg("--parsable").arg(script).output().map_err(|e| {
        Error::Invalid(format!("sbatch: cannot run it ({e}); is this a Slurm login node? (--dry-run writes the scripts only)"))
    })?;
    let said = String::from_utf8_lossy(&out.stderr).lines().filter(|l| !l.trim().is_empty()).collect::<Vec<_>>().join(" ");
    if !out.status.success() {
        return Err(Error::Invalid(format!("sbatch {}: {said}", script.display())));
    }
    let id = String::from_utf8_lossy(&out.stdout).trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(Error::Invalid(format!(
            "sbatch {}: no job id in its answer `{}` {said}",
            script.display(),
            String::from_utf8_lossy(&out.stdout).trim()
        )));
    }
    Ok(id)
}

/// The `job.txt` of a job directory.
pub(crate) fn job_text(plan: &Plan, render_job: &str, merge_job: &str) -> String {
    let a = &plan.a;
    let size = a.size.map(|(w, h)| format!("{w}x{h}")).unwrap_or_else(|| "scene".into());
    format!(
        "scene={}\nspp={}\nparts={}\nsize={size}\nseed={}\noutput={}\nmcrt={}\nrender_job={render_job}\nmerge_job={merge_job}\nsubmitted={}\n",
        plan.scene,
        a.spp,
        a.parts,
        a.seed,
        plan.output.display(),
        plan.mcrt.display(),
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()),
    )
}

pub(crate) fn write_and_submit(plan: &Plan) -> Result<()> {
    let render = plan.dir.join("render.sbatch");
    let merge = plan.dir.join("merge.sbatch");
    write(&render, &render_script(plan))?;
    if plan.a.dry_run {
        write(&merge, &merge_script(plan, "RENDER_JOB_ID"))?;
        write(&plan.dir.join("job.txt"), &job_text(plan, "dry-run", "dry-run"))?;
        println!("dry run: wrote {} and {}; to submit:", render.display(), merge.display());
        println!("  sbatch --parsable {}", render.display());
        println!("  (replace RENDER_JOB_ID in {} by the id it prints)", merge.display());
        println!("  sbatch --parsable {}", merge.display());
        return Ok(());
    }
    let render_job = sbatch(&render)?;
    write(&merge, &merge_script(plan, &render_job))?;
    let merge_job = match sbatch(&merge) {
        Ok(id) => id,
        Err(e) => {
            let _ = write(&plan.dir.join("job.txt"), &job_text(plan, &render_job, "none"));
            return Err(Error::Invalid(format!(
                "{e} (the render job {render_job} is submitted; merge by hand with bash {})",
                merge.display()
            ))
            .into());
        }
    };
    write(&plan.dir.join("job.txt"), &job_text(plan, &render_job, &merge_job))?;
    println!(
        "submitted render job {render_job} ({} parts of {} at {} spp) and merge job {merge_job} -> {}; mcrt slurm status {}",
        plan.a.parts,
        plan.scene,
        plan.a.spp,
        plan.output.display(),
        plan.dir.display()
    );
    Ok(())
}
