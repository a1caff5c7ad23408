//! Progress of a long run on stderr: an indicatif bar on a terminal, plain
//! lines (at most one per 5 % or 30 s) otherwise. Nothing goes to stdout.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::session::StageProgress;
use crate::study::run::ProgressUpdate;

/// Shows [`ProgressUpdate`]s on stderr.
pub struct ProgressDisplay {
    bar: Option<ProgressBar>,
    plain: Mutex<PlainState>,
    name: String,
}

struct PlainState {
    last_line: Option<Instant>,
    last_fraction: f64,
    last_stage: &'static str,
}

impl ProgressDisplay {
    /// A display for the study `name`.
    pub fn new(name: &str) -> ProgressDisplay {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(0);
            bar.set_style(
                ProgressStyle::with_template(
                    "{prefix} {bar:30} {pos}/{len} starts  {msg}  [{elapsed_precise} < {eta}]",
                )
                .expect("valid template"),
            );
            bar.set_prefix(name.to_string());
            bar.enable_steady_tick(Duration::from_millis(250));
            bar
        });
        ProgressDisplay {
            bar,
            plain: Mutex::new(PlainState {
                last_line: None,
                last_fraction: -1.0,
                last_stage: "",
            }),
            name: name.to_string(),
        }
    }

    /// Show an update.
    pub fn update(&self, u: &ProgressUpdate) {
        let best = u
            .best_cost
            .map(|b| format!("best {b:.3}"))
            .unwrap_or_else(|| "no solution yet".into());
        // The refine stage's own progress, after the search's.
        let refine = u.refine.map(|r| {
            let stage = StageProgress::from(r);
            let fraction = stage.fraction();
            (stage.detail, fraction)
        });
        if let Some(bar) = &self.bar {
            bar.set_length(u.total as u64);
            bar.set_position(u.done as u64);
            match &refine {
                Some((text, _)) => bar.set_message(format!("{} · {text}", u.stage)),
                None => bar.set_message(format!("{} · {best}", u.stage)),
            }
            return;
        }
        let mut s = self.plain.lock().expect("progress lock");
        let fraction = match &refine {
            Some((_, f)) => *f,
            None if u.total > 0 => u.done as f64 / u.total as f64,
            None => 0.0,
        };
        let due = s
            .last_line
            .is_none_or(|t| t.elapsed() > Duration::from_secs(30))
            || fraction - s.last_fraction >= 0.05
            || s.last_stage != u.stage;
        if due {
            match &refine {
                Some((text, _)) => note!("{}: {} {text}", self.name, u.stage),
                None => note!(
                    "{}: {} {}/{} starts ({:.0} %), {best}",
                    self.name,
                    u.stage,
                    u.done,
                    u.total,
                    100.0 * fraction
                ),
            }
            s.last_line = Some(Instant::now());
            s.last_fraction = fraction;
            s.last_stage = u.stage;
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// What a foreground job shows on stderr: the progress of its searches
/// ([`ProgressDisplay`]), every 400th wake step and the job's notes.
#[derive(Default)]
pub struct StderrObserver {
    display: std::sync::RwLock<Option<ProgressDisplay>>,
}

impl crate::job::Observer for StderrObserver {
    fn search_started(&self, label: &str) {
        *self.display.write().expect("progress lock") = Some(ProgressDisplay::new(label));
    }

    fn search_progress(&self, update: &ProgressUpdate) {
        if let Some(d) = self.display.read().expect("progress lock").as_ref() {
            d.update(update);
        }
    }

    fn search_finished(&self) {
        if let Some(d) = self.display.write().expect("progress lock").take() {
            d.finish();
        }
    }

    fn wake_step(&self, study: &str, step: usize, total: usize) {
        if step % 400 == 0 || step == total {
            note!("{study}: wake step {step}/{total}");
        }
    }

    fn note(&self, text: &str) {
        note!("{text}");
    }

    fn warning(&self, text: &str) {
        eprintln!("warning: {text}");
    }
}
