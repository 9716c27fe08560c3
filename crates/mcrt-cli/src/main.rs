//! `mcrt`: the command line of the mcrt renderer.
//!
//! With no arguments it renders the built-in `cornell` scene to `cornell.exr` and
//! `cornell.png`. Every error is one line, `error: …`, with exit code 2.

mod args;
mod compare;
mod converge;
mod convert;
mod info;
mod integrate;
mod merge;
mod part;
mod plot;
mod progress;
mod raybench;
mod render;
mod slurm;
mod study;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "mcrt", version, about = "A Monte Carlo path tracer: the estimators of the lecture, side by side", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene (a TOML file or a built-in name) to EXR / PNG / PFM.
    Render(render::RenderArgs),
    /// List the built-in scenes.
    Scenes,
    /// Measure BVH build time and ray throughput on binary mesh / ray files.
    Raybench(raybench::RaybenchArgs),
    /// Monte Carlo integration on [0,1]: uniform, importance and MIS estimators side by side.
    Integrate(integrate::IntegrateArgs),
    /// Error metrics of an image against a reference (MSE, relMSE, SMAPE, …), error maps.
    Compare(compare::CompareArgs),
    /// Pool independent renders of a scene (EXR with variance and count) into one.
    Merge(merge::MergeArgs),
    /// Error against a reference as one estimator renders progressively: CSV, SVG, slope.
    Converge(converge::ConvergeArgs),
    /// Several estimators at equal time or spp, side by side on a self-contained HTML page.
    Study(study::StudyArgs),
    /// Write a scene (a Mitsuba XML file, or TOML) as mcrt's TOML format.
    Convert(convert::ConvertArgs),
    /// What a scene holds: film, camera, integrator, shapes, triangles, memory, lights, bounds.
    Info(info::InfoArgs),
    /// Spread one render over a Slurm cluster (a job array of parts and a merge), and follow it.
    Slurm(slurm::SlurmArgs),
}

fn main() -> ExitCode {
    // A panic is a bug; still, report it on one line rather than with a backtrace.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        // stdout closed by its reader (`mcrt compare … | head -1`): what was asked for has
        // been read, so end quietly, as command-line tools do
        if msg.starts_with("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(0);
        }
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!("error: internal error: {msg}{at}");
    }));
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            // clap's message is several lines (error, tip, usage): keep the one that says what
            // is wrong, and point to --help for the rest
            let text = e.render().to_string();
            // the first paragraph, joined into one line
            let para: Vec<&str> = text.lines().map(str::trim).skip_while(|l| l.is_empty()).take_while(|l| !l.is_empty()).collect();
            let msg = para.join(" ");
            let msg = msg.strip_prefix("error: ").unwrap_or(&msg);
            eprintln!("error: {msg} (see mcrt --help)");
            return ExitCode::from(2);
        }
        Err(e) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
    };
    let result = match cli.command {
        None => render::run(render::RenderArgs::default_scene()),
        Some(Command::Render(a)) => render::run(a),
        Some(Command::Scenes) => {
            let builtins = mcrt::scene::builtin::BUILTINS;
            let width = builtins.iter().map(|b| b.name.len()).max().unwrap_or(0);
            for b in builtins {
                println!("{:<width$}  {}", b.name, b.summary);
            }
            Ok(())
        }
        Some(Command::Raybench(a)) => raybench::run(a),
        Some(Command::Integrate(a)) => integrate::run(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Merge(a)) => merge::run(a),
        Some(Command::Converge(a)) => converge::run(a),
        Some(Command::Study(a)) => study::run(a),
        Some(Command::Convert(a)) => convert::run(a),
        Some(Command::Info(a)) => info::run(a),
        Some(Command::Slurm(a)) => slurm::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // the library names settings; the command line says them as its flags
            let msg = e.downcast_ref::<mcrt::Error>().map(args::say).unwrap_or_else(|| e.to_string());
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}
