//! Progress on standard error (indicatif): one line per stage.
//!
//! A run that ends within its first second prints nothing but the summary line. After that,
//! the running stage is shown at once (a ticker thread reveals it even when the stage reports
//! nothing until it ends: the outlier step, the pilot run, an EMST), and every stage shown
//! keeps its line, with its time, when it ends. Nothing is drawn when standard error is not a
//! terminal or with `--quiet`.

use cloudcurve::progress::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a run goes before its stages are shown.
const QUIET_START: Duration = Duration::from_secs(1);

/// The environment variable that replaces [`QUIET_START`], in milliseconds (the tests set it
/// to 0 to see every stage's line).
const QUIET_START_VAR: &str = "CLOUDCURVE_PROGRESS_AFTER_MS";

/// How often the ticker looks for a stage to reveal, and a shown spinner redraws.
const TICK: Duration = Duration::from_millis(100);

/// The state the ticker thread shares.
struct Shared {
    started: Instant,
    quiet_start: Duration,
    bar: Mutex<Option<ProgressBar>>,
    stop: AtomicBool,
}

impl Shared {
    /// Shows `bar` once the run is past its quiet start.
    fn show_if_due(&self, bar: &ProgressBar) {
        if bar.is_hidden() && self.started.elapsed() >= self.quiet_start {
            bar.set_draw_target(ProgressDrawTarget::stderr_with_hz(10));
            bar.enable_steady_tick(TICK);
        }
    }
}

/// Draws a line per stage once the run has lasted a second (see the module documentation).
pub struct Bars {
    shared: Option<Arc<Shared>>,
    ticker: Option<JoinHandle<()>>,
}

impl Bars {
    /// Progress for this run; `quiet` (or a standard error that is not a terminal) hides it.
    pub fn new(quiet: bool) -> Bars {
        if quiet || !std::io::stderr().is_terminal() {
            return Bars {
                shared: None,
                ticker: None,
            };
        }
        let quiet_start = std::env::var(QUIET_START_VAR)
            .ok()
            .and_then(|v| v.parse().ok())
            .map_or(QUIET_START, Duration::from_millis);
        let shared = Arc::new(Shared {
            started: Instant::now(),
            quiet_start,
            bar: Mutex::new(None),
            stop: AtomicBool::new(false),
        });
        let watched = Arc::clone(&shared);
        let ticker = std::thread::Builder::new()
            .name("progress".into())
            .spawn(move || {
                while !watched.stop.load(Ordering::Relaxed) {
                    std::thread::sleep(TICK);
                    if let Ok(slot) = watched.bar.lock() {
                        if let Some(bar) = slot.as_ref() {
                            watched.show_if_due(bar);
                        }
                    }
                }
            })
            .ok();
        Bars {
            shared: Some(shared),
            ticker,
        }
    }

    /// Starts a stage line with `template`.
    fn begin(&self, stage: &str, total: Option<u64>, template: &str) {
        let Some(shared) = &self.shared else {
            return;
        };
        let bar = ProgressBar::with_draw_target(total, ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template(template) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(stage.to_string());
        shared.show_if_due(&bar);
        if let Ok(mut slot) = shared.bar.lock() {
            if let Some(old) = slot.replace(bar) {
                end(old);
            }
        }
    }
}

/// Ends a stage's line: kept, with its time, when it was shown.
fn end(bar: ProgressBar) {
    if bar.is_hidden() {
        return;
    }
    if let Some(len) = bar.length() {
        bar.set_position(len);
    }
    bar.finish();
}

/// Template of a stage measured in points.
const COUNT: &str = "{msg:>24} [{bar:32}] {pos}/{len} {elapsed}";
/// Template of a stage measured in bytes.
const BYTES: &str = "{msg:>24} [{bar:32}] {bytes}/{total_bytes} {elapsed}";
/// Template of a stage that reports only its end.
const SPINNER: &str = "{msg:>24} {spinner} {elapsed}";
/// Template of bytes of an unknown total (standard input).
const BYTES_SPINNER: &str = "{msg:>24} {spinner} {bytes} {elapsed}";

impl Progress for Bars {
    fn start(&self, stage: &str, total: u64) {
        if total <= 1 {
            self.begin(stage, None, SPINNER);
        } else {
            self.begin(stage, Some(total), COUNT);
        }
    }

    fn start_bytes(&self, stage: &str, total: u64) {
        if total == 0 {
            self.begin(stage, None, BYTES_SPINNER);
        } else {
            self.begin(stage, Some(total), BYTES);
        }
    }

    fn advance(&self, done: u64) {
        let Some(shared) = &self.shared else {
            return;
        };
        if let Ok(slot) = shared.bar.lock() {
            if let Some(bar) = slot.as_ref() {
                shared.show_if_due(bar);
                bar.inc(done);
            }
        }
    }

    fn finish(&self) {
        let Some(shared) = &self.shared else {
            return;
        };
        if let Ok(mut slot) = shared.bar.lock() {
            if let Some(bar) = slot.take() {
                end(bar);
            }
        }
    }
}

impl Drop for Bars {
    /// A stage still running (the run failed in it) is cleared, so that the error is the
    /// last line; the ticker thread stops.
    fn drop(&mut self) {
        if let Some(shared) = &self.shared {
            shared.stop.store(true, Ordering::Relaxed);
            if let Ok(mut slot) = shared.bar.lock() {
                if let Some(bar) = slot.take() {
                    bar.finish_and_clear();
                }
            }
        }
        if let Some(t) = self.ticker.take() {
            let _ = t.join();
        }
    }
}
