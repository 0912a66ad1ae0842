//! What `sample` shows while it runs: on a terminal, a progress bar with the stage, the
//! elapsed time and, where the stage counts its steps, an ETA; otherwise one status line
//! every [`STATUS_EVERY`] on standard error (stage, time in it, steps done). Either way it records the wall time of each
//! stage for summary.json.

use powerpack::optimize::sampler::Progress;
use std::io::IsTerminal;
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant};

/// How often the status line is printed when standard error is not a terminal;
/// the environment variable `POWERPACK_STATUS_EVERY` (seconds) overrides it.
pub(crate) const STATUS_EVERY: Duration = Duration::from_secs(5);

fn status_every() -> Duration {
    std::env::var("POWERPACK_STATUS_EVERY")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .map_or(STATUS_EVERY, Duration::from_secs_f64)
}

/// The state the observer updates and the status lines read.
struct Shared {
    start: Instant,
    stage: String,
    stage_start: Instant,
    /// The stage's own progress: `(done, total)` steps, if it counts them.
    steps: Option<(u64, u64)>,
    detail: String,
    /// The most iterations of the diagram stage.
    iterations: u64,
    /// Finished stages and their wall seconds, in order.
    stages: Vec<(String, f64)>,
}

impl Shared {
    fn line(&self) -> String {
        let now = Instant::now();
        let mut l = format!(
            "powerpack sample: {:.0} s: {} ({:.0} s in it",
            (now - self.start).as_secs_f64(),
            self.stage,
            (now - self.stage_start).as_secs_f64()
        );
        if let Some((done, total)) = self.steps {
            l += &format!(", {done}/{total}");
        }
        l += ")";
        if !self.detail.is_empty() {
            l += &format!("  {}", self.detail);
        }
        l
    }

    fn enter(&mut self, stage: &str) {
        let now = Instant::now();
        let elapsed = (now - self.stage_start).as_secs_f64();
        let previous = std::mem::replace(&mut self.stage, stage.to_string());
        self.stages.push((previous, elapsed));
        self.stage_start = now;
        self.steps = None;
        self.detail.clear();
    }
}

/// The bar's look: with a bar, a count and an ETA when the stage counts its steps.
fn style(steps: bool) -> indicatif::ProgressStyle {
    let template = if steps {
        "{spinner} {elapsed:>4} {prefix} {bar:24} {pos}/{len} eta {eta}  {msg}"
    } else {
        "{spinner} {elapsed:>4} {prefix}  {msg}"
    };
    indicatif::ProgressStyle::with_template(template).expect("a valid template")
}

/// The bar or the status lines of one run, and its stage times.
pub(crate) struct RunStatus {
    bar: indicatif::ProgressBar,
    shared: Arc<Mutex<Shared>>,
    ticker: Option<(std::thread::JoinHandle<()>, mpsc::Sender<()>)>,
}

impl RunStatus {
    /// Starts the clock in stage `first`; nothing is shown when `quiet`.
    pub(crate) fn start(first: &str, quiet: bool) -> RunStatus {
        let now = Instant::now();
        let shared = Arc::new(Mutex::new(Shared {
            start: now,
            stage: first.to_string(),
            stage_start: now,
            steps: None,
            detail: String::new(),
            iterations: 0,
            stages: Vec::new(),
        }));
        let terminal = std::io::stderr().is_terminal();
        let bar = if quiet || !terminal {
            indicatif::ProgressBar::hidden()
        } else {
            let b = indicatif::ProgressBar::new(0);
            b.set_style(style(false));
            b.set_prefix(first.to_string());
            b.enable_steady_tick(Duration::from_millis(120));
            b
        };
        let ticker = (!quiet && !terminal).then(|| {
            let (stop, stopped) = mpsc::channel::<()>();
            let (shared, every) = (shared.clone(), status_every());
            let handle = std::thread::spawn(move || {
                while let Err(mpsc::RecvTimeoutError::Timeout) = stopped.recv_timeout(every) {
                    let line = shared.lock().expect("not poisoned").line();
                    eprintln!("{line}");
                }
            });
            (handle, stop)
        });
        RunStatus {
            bar,
            shared,
            ticker,
        }
    }

    /// An observer for the library's progress events.
    pub(crate) fn observer(&self) -> impl Fn(Progress) + Send + Sync + 'static {
        let (bar, shared) = (self.bar.clone(), self.shared.clone());
        move |p| {
            let mut s = shared.lock().expect("not poisoned");
            match p {
                Progress::Iteration(row) => {
                    s.detail = format!("porosity {:.4}  particles {}", row.porosity, row.particles);
                    if s.steps.is_none() {
                        bar.set_style(style(true));
                    }
                    s.steps = Some((row.iteration as u64, s.iterations));
                    bar.set_length(s.iterations);
                    bar.set_position(row.iteration as u64);
                    bar.set_message(s.detail.clone());
                }
                Progress::Stage(stage) => {
                    s.enter(stage);
                    bar.set_style(style(false));
                    bar.set_prefix(stage.to_string());
                    bar.set_message("");
                }
                Progress::Steps { done, total } => {
                    let (done, total) = (done as u64, total as u64);
                    if s.steps.map_or(true, |(_, t)| t != total) {
                        bar.set_style(style(true));
                        bar.reset_eta();
                    }
                    s.steps = Some((done, total));
                    bar.set_length(total);
                    bar.set_position(done);
                }
            }
        }
    }

    /// The most iterations of the diagram stage, for its progress.
    pub(crate) fn set_iterations(&self, total: usize) {
        self.shared.lock().expect("not poisoned").iterations = total as u64;
    }

    /// Stops the display; returns each stage with its wall seconds, in order.
    pub(crate) fn finish(self) -> Vec<(String, f64)> {
        self.bar.finish_and_clear();
        if let Some((handle, stop)) = self.ticker {
            drop(stop);
            let _ = handle.join();
        }
        let mut s = self.shared.lock().expect("not poisoned");
        s.enter("");
        std::mem::take(&mut s.stages)
    }
}
