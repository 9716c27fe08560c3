//! A progress bar on stderr (only when it is a terminal), fed by polling the renderer's
//! atomic counters from a second thread.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mcrt::render::{Budget, RenderControl};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Polls `control` until `done` is set, drawing a bar with percent, ETA and Msamples/s.
pub fn watch(control: &RenderControl, done: &AtomicBool, budget: Budget, pixels: u64, start_spp: u32) {
    if !std::io::stderr().is_terminal() {
        return;
    }
    let total = match budget {
        Budget::Spp(n) => (n.saturating_sub(start_spp)) as u64 * pixels,
        Budget::Time(t) => (t * 1000.0) as u64,
    };
    let bar = ProgressBar::with_draw_target(Some(total.max(1)), ProgressDrawTarget::stderr_with_hz(10));
    let style = ProgressStyle::with_template("{spinner} [{bar:40}] {percent:>3}%  ETA {eta:>4}  {msg}")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    bar.set_style(style);
    let t0 = Instant::now();
    while !done.load(Ordering::Relaxed) {
        let samples = control.samples_done.load(Ordering::Relaxed);
        let secs = t0.elapsed().as_secs_f64();
        let pos = match budget {
            Budget::Spp(_) => samples,
            Budget::Time(_) => (secs * 1000.0) as u64,
        };
        bar.set_position(pos.min(total));
        bar.set_message(format!(
            "{} spp  {:.2} Msamples/s",
            control.spp_done.load(Ordering::Relaxed),
            samples as f64 / secs.max(1e-9) / 1e6
        ));
        std::thread::sleep(Duration::from_millis(100));
    }
    bar.finish_and_clear();
}
