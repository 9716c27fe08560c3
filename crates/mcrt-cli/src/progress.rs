//! A progress bar on stderr (only when it is a terminal), fed by polling the renderer's
//! atomic counters from a second thread; and the signals that stop a render ([`stop`]).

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

/// Stopping a render by signal: the first SIGINT or SIGTERM sets the render's cancel flag
/// (the render then stops within a pixel's samples, and `mcrt render` saves what it has);
/// a second one ends the process at once, the default way.
pub mod stop {
    use std::sync::atomic::{AtomicBool, AtomicI32, AtomicPtr, Ordering};

    /// The first stop signal received (0 = none).
    static SIGNAL: AtomicI32 = AtomicI32::new(0);
    /// The cancel flag of the render in progress (null = none yet).
    static CANCEL: AtomicPtr<AtomicBool> = AtomicPtr::new(std::ptr::null_mut());

    extern "C" fn on_signal(sig: libc::c_int) {
        // only atomics and async-signal-safe calls in here
        if SIGNAL.compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst).is_err() {
            // SAFETY: signal and raise are async-signal-safe; this restores the default action
            // (ending the process) and delivers the signal again
            unsafe {
                libc::signal(sig, libc::SIG_DFL);
                libc::raise(sig);
            }
            return;
        }
        let p = CANCEL.load(Ordering::SeqCst);
        if !p.is_null() {
            // SAFETY: CANCEL only ever holds a pointer to a flag with 'static lifetime
            unsafe { (*p).store(true, Ordering::SeqCst) };
        }
    }

    /// Handles SIGINT and SIGTERM from now on.
    pub fn install() {
        for sig in [libc::SIGINT, libc::SIGTERM] {
            // SAFETY: a zeroed sigaction is valid; the handler only touches atomics
            unsafe {
                let mut sa: libc::sigaction = std::mem::zeroed();
                sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
                libc::sigemptyset(&mut sa.sa_mask);
                // system calls interrupted by the signal go on (a checkpoint being written)
                sa.sa_flags = libc::SA_RESTART;
                libc::sigaction(sig, &sa, std::ptr::null_mut());
            }
        }
    }

    /// From now on a stop signal sets `cancel` (at once if one came already).
    pub fn cancels(cancel: &'static AtomicBool) {
        CANCEL.store(cancel as *const AtomicBool as *mut AtomicBool, Ordering::SeqCst);
        if received().is_some() {
            cancel.store(true, Ordering::SeqCst);
        }
    }

    /// The stop signal received, if any.
    pub fn received() -> Option<i32> {
        match SIGNAL.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s),
        }
    }

    pub fn name(sig: i32) -> &'static str {
        match sig {
            libc::SIGINT => "SIGINT",
            libc::SIGTERM => "SIGTERM",
            _ => "a signal",
        }
    }

    /// The exit code after a render stopped by `sig`: 128 + the signal number, as shells
    /// report a process ended by it (130 for SIGINT, 143 for SIGTERM).
    pub fn exit_code(sig: i32) -> i32 {
        128 + sig
    }
}
