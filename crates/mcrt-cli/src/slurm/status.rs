//! `mcrt slurm status DIR`: what each part of a job is doing, from the files of the job
//! directory (state files, checkpoints) and, where `squeue` answers, from the queue.

use anyhow::Result;
use mcrt::image::part::PartInfo;
use mcrt::Error;
use std::collections::HashMap;
use std::path::Path;
use std::process::Command;
use std::time::SystemTime;

/// What became of one part.
#[derive(Clone, Debug, PartialEq)]
enum State {
    /// Not started (the queue's reason, if it answered).
    Pending(Option<String>),
    Running {
        host: String,
        restarts: u32,
    },
    /// Stopped by a signal, waiting to run again (requeued) or to be resubmitted.
    Stopped,
    Done,
    Failed(String),
}

fn now() -> f64 {
    SystemTime::now().duration_since(SystemTime::UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

fn read_kv(path: &Path) -> Result<HashMap<String, String>, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Io { path: path.display().to_string(), reason: format!("{e} (not a job directory of mcrt slurm submit?)") })?;
    Ok(text.lines().filter_map(|l| l.split_once('=')).map(|(k, v)| (k.to_string(), v.to_string())).collect())
}

/// The array's tasks in the queue, by index: (state, reason). `None` when there is no
/// queue to ask (no squeue, no such job id).
fn queued_tasks(job: &str) -> Option<HashMap<u32, (String, String)>> {
    if job.is_empty() || !job.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let out = Command::new("squeue").args(["-h", "-r", "-j", job, "-o", "%i|%T|%r"]).output().ok()?;
    if !out.status.success() {
        // a job no longer known to the controller: none of its tasks is queued
        return Some(HashMap::new());
    }
    let mut tasks = HashMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let f: Vec<&str> = line.split('|').collect();
        if f.len() == 3 {
            if let Some(k) = f[0].rsplit_once('_').and_then(|(_, k)| k.parse::<u32>().ok()) {
                tasks.insert(k, (f[1].to_string(), f[2].to_string()));
            }
        }
    }
    Some(tasks)
}

/// The state file of a part, read.
fn state_file(dir: &Path, k: u32) -> Option<State> {
    let text = std::fs::read_to_string(dir.join(format!("part-{k}.state"))).ok()?;
    let line = text.lines().next()?.to_string();
    let mut w = line.splitn(5, ' ');
    Some(match w.next()? {
        "running" => {
            let _start = w.next();
            let host = w.next().unwrap_or("?").to_string();
            let restarts = w.next().and_then(|r| r.parse().ok()).unwrap_or(0);
            State::Running { host, restarts }
        }
        "done" => State::Done,
        "stopped" => State::Stopped,
        "failed" => State::Failed(line.splitn(3, ' ').nth(2).unwrap_or("").to_string()),
        _ => return None,
    })
}

/// Samples per pixel a part's checkpoint holds beyond the part's start, and the age of the
/// checkpoint in seconds.
fn checkpoint_samples(dir: &Path, k: u32, start: u32) -> Option<(u32, f64)> {
    let path = dir.join(format!("part-{k}.ckpt"));
    let info = mcrt::checkpoint::verify(&path).ok()?;
    let modified = std::fs::metadata(&path).ok()?.modified().ok()?;
    let age = SystemTime::now().duration_since(modified).map_or(0.0, |d| d.as_secs_f64());
    Some((info.state.spp.saturating_sub(start), age))
}

fn first_time(dir: &Path, k: u32, name: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(format!("part-{k}.{name}"))).ok()?;
    text.split_whitespace().find_map(|w| w.parse::<f64>().ok())
}

fn seconds(s: f64) -> String {
    if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 5400.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

pub fn run(dir: &Path) -> Result<()> {
    let job = read_kv(&dir.join("job.txt"))?;
    let num = |k: &str| -> Result<u32, Error> {
        job.get(k).and_then(|v| v.parse().ok()).ok_or_else(|| Error::Io {
            path: dir.join("job.txt").display().to_string(),
            reason: format!("{k}: missing or not a whole number"),
        })
    };
    let (spp, parts) = (num("spp")?, num("parts")?);
    let get = |k: &str| job.get(k).map(String::as_str).unwrap_or("?");
    let render_job = get("render_job");
    let merge_job = get("merge_job");
    println!(
        "{}: {} at {spp} spp in {parts} parts -> {}; render job {render_job}, merge job {merge_job}",
        dir.display(),
        get("scene"),
        get("output")
    );
    let queue = queued_tasks(render_job);
    let t = now();
    let (mut rates, mut to_go, mut running, mut failed) = (Vec::new(), 0u64, 0, Vec::new());
    let mut counts: HashMap<&str, u32> = HashMap::new();
    for k in 0..parts {
        let r = PartInfo::range(k, parts, spp);
        let len = r.end - r.start;
        let from_file = state_file(dir, k);
        let in_queue = queue.as_ref().and_then(|q| q.get(&k)).cloned();
        let state = match (&from_file, &in_queue) {
            (Some(State::Done), _) => State::Done,
            (Some(State::Failed(m)), None) => State::Failed(m.clone()),
            (_, Some((st, reason))) if st == "PENDING" || st == "REQUEUED" || st == "CONFIGURING" => match from_file {
                Some(_) => State::Stopped,
                None => State::Pending(Some(reason.clone())),
            },
            (Some(s), _) => s.clone(),
            (None, _) => State::Pending(None),
        };
        let ckpt = checkpoint_samples(dir, k, r.start);
        let held = match state {
            State::Done => len,
            _ => ckpt.map_or(0, |c| c.0.min(len)),
        };
        let start = first_time(dir, k, "start");
        let mut text = format!("part {k}/{parts}  samples {}..{}  ", r.start, r.end);
        match &state {
            State::Done => {
                *counts.entry("done").or_default() += 1;
                text += "done";
                if let (Some(s), Some(e)) = (start, first_time(dir, k, "state")) {
                    if e > s {
                        rates.push(len as f64 / (e - s));
                        text += &format!(" in {}", seconds(e - s));
                    }
                }
            }
            State::Running { host, restarts } => {
                *counts.entry("running").or_default() += 1;
                running += 1;
                text += &format!("running on {host}: {held} of {len} samples");
                match ckpt {
                    Some((_, age)) => text += &format!(" (checkpoint {} old)", seconds(age)),
                    None => text += " (no checkpoint yet)",
                }
                if *restarts > 0 {
                    text += &format!(", requeued {restarts} times");
                }
                if let (Some(s), Some((h, age))) = (start, ckpt) {
                    let span = t - age - s;
                    if h > 0 && span > 0.0 {
                        rates.push(h as f64 / span);
                    }
                }
                if queue.as_ref().is_some_and(|q| !q.contains_key(&k)) {
                    text += &format!(
                        "; but not in the queue: its node was lost or it was killed (sbatch --array={k} {} goes on from the checkpoint)",
                        dir.join("render.sbatch").display()
                    );
                }
            }
            State::Stopped => {
                *counts.entry("stopped").or_default() += 1;
                text += &format!("stopped at {held} of {len} samples, ");
                text += match &in_queue {
                    Some(_) => "requeued: goes on from its checkpoint when it runs again".to_string(),
                    None => format!(
                        "not in the queue (a time limit?): sbatch --array={k} {} goes on from its checkpoint",
                        dir.join("render.sbatch").display()
                    ),
                }
                .as_str();
            }
            State::Pending(reason) => {
                *counts.entry("pending").or_default() += 1;
                text += "pending";
                if let Some(r) = reason.as_ref().filter(|r| !r.is_empty() && *r != "None") {
                    text += &format!(" ({r})");
                }
            }
            State::Failed(why) => {
                *counts.entry("failed").or_default() += 1;
                text += &format!("failed: {why}");
                failed.push(k);
            }
        }
        if state != State::Done {
            to_go += (len - held) as u64;
        }
        println!("{text}");
    }
    // the merge
    let merge_state = std::fs::read_to_string(dir.join("merge.state")).ok();
    let merge_queue = if merge_job.chars().all(|c| c.is_ascii_digit()) && !merge_job.is_empty() {
        Command::new("squeue")
            .args(["-h", "-j", merge_job, "-o", "%T|%r"])
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .filter(|s| !s.is_empty())
    } else {
        None
    };
    let mut merge = match (&merge_state, &merge_queue) {
        (Some(s), _) if s.starts_with("done") => format!("merge: done -> {}", get("output")),
        (Some(s), _) => format!("merge: {}", s.trim()),
        (None, Some(q)) => {
            let (st, reason) = q.split_once('|').unwrap_or((q.as_str(), ""));
            format!("merge: {} ({reason})", st.to_lowercase())
        }
        (None, None) => "merge: not run yet".to_string(),
    };
    if !failed.is_empty() && merge_state.is_none() {
        let names: Vec<String> = failed.iter().map(|k| format!("{k}/{parts}")).collect();
        merge += &format!(
            "; waits for ever: part {} failed (see its line above and {}/logs). Fix the cause, run sbatch --array={} {}, then bash {}",
            names.join(", "),
            dir.display(),
            failed.iter().map(u32::to_string).collect::<Vec<_>>().join(","),
            dir.join("render.sbatch").display(),
            dir.join("merge.sbatch").display()
        );
    }
    println!("{merge}");
    let summary: Vec<String> =
        ["done", "running", "stopped", "pending", "failed"].iter().filter_map(|s| counts.get(s).map(|n| format!("{n} {s}"))).collect();
    let left = if to_go == 0 {
        "nothing left to render".to_string()
    } else if !failed.is_empty() {
        format!("{to_go} samples per pixel left, not before the failed parts run again")
    } else if rates.is_empty() {
        format!("{to_go} samples per pixel left; time left unknown until a part has saved a checkpoint")
    } else {
        let rate = rates.iter().sum::<f64>() / rates.len() as f64;
        let slots = running.max(1) as f64;
        format!(
            "{to_go} samples per pixel left: about {} at {rate:.2} samples per pixel per second a part, {} at a time",
            seconds(to_go as f64 / (rate * slots)),
            running.max(1)
        )
    };
    println!("parts: {}; {left}", summary.join(", "));
    Ok(())
}
