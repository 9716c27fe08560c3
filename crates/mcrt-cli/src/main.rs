//! `mcrt`: the command line of the mcrt renderer.
//!
//! With no arguments it renders the built-in `cornell` scene to `cornell.exr` and
//! `cornell.png`. Every error is one line, `error: …`, with exit code 2.

mod progress;
mod raybench;
mod render;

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
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!("error: internal error: {msg}{at}");
    }));
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        None => render::run(render::RenderArgs::default_scene()),
        Some(Command::Render(a)) => render::run(a),
        Some(Command::Scenes) => {
            for b in mcrt::scene::builtin::BUILTINS {
                println!("{:<12} {}", b.name, b.summary);
            }
            Ok(())
        }
        Some(Command::Raybench(a)) => raybench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
