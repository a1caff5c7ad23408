//! What a running job needs around the study: the cancel flag raised by
//! signals, worker threads, progress into the session (with a heartbeat) and
//! to an [`Observer`] (the command line's progress bar), and the session's
//! checkpoints.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use super::error::{JobError, Result};
use crate::session::Session;
use crate::study::run::{CheckpointError, Checkpoints, ProgressUpdate, RunControl, UnitRecord};

/// Raised by SIGTERM, SIGINT and SIGHUP (see [`install_cancel_handlers`]):
/// the run stops at the next start.
pub static CANCEL: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    CANCEL.store(true, Ordering::SeqCst);
}

/// SIGTERM, SIGINT and SIGHUP raise [`CANCEL`]: the run stops at the next
/// start, records `cancelled` and keeps every finished unit for `--resume`.
pub fn install_cancel_handlers() {
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(libc::SIGTERM, handler);
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGHUP, handler);
    }
}

/// True once a signal asked the run to stop.
pub fn cancelled() -> bool {
    CANCEL.load(Ordering::Relaxed)
}

/// Whoever watches a job in the foreground (the command line prints to
/// stderr). Called from worker threads; every method defaults to nothing.
pub trait Observer: Sync {
    /// A multi-start search called `label` begins.
    fn search_started(&self, _label: &str) {}
    /// Progress of the search (after every start and at stage changes).
    fn search_progress(&self, _update: &ProgressUpdate) {}
    /// The search ended.
    fn search_finished(&self) {}
    /// Step `step` of `total` of a wake of the study `study`.
    fn wake_step(&self, _study: &str, _step: usize, _total: usize) {}
    /// A note for the user (what a merge is doing).
    fn note(&self, _text: &str) {}
}

/// An observer that shows nothing.
pub struct Unobserved;

impl Observer for Unobserved {}

/// Session-backed checkpoints.
struct SessionCheckpoints<'a>(&'a Session);

impl Checkpoints for SessionCheckpoints<'_> {
    fn load(&self, key: &str) -> Option<UnitRecord> {
        self.0.read_checkpoint(key).ok().flatten()
    }
    fn save(&self, key: &str, record: &UnitRecord) -> std::result::Result<(), CheckpointError> {
        Ok(self.0.write_checkpoint(key, record)?)
    }
}

/// Runs `work` on `threads` workers (default: all cores) with a
/// [`RunControl`] whose progress goes to the session (with a heartbeat) and
/// to `observer`, and whose checkpoints are the session's.
pub fn with_run_control<R: Send>(
    session: &Session,
    label: &str,
    threads: Option<usize>,
    observer: &dyn Observer,
    work: impl FnOnce(&RunControl) -> R + Send,
) -> Result<R> {
    let writer = Arc::new(session.progress_writer(0, "search"));
    let heartbeat = writer.start_heartbeat(Duration::from_secs(5));
    observer.search_started(label);
    let report = |u: ProgressUpdate| {
        let _ = writer.set_total(u.total as u64);
        let _ = writer.set_done(u.done as u64);
        if let Some(b) = u.best_cost {
            let _ = writer.offer_objective(b);
        }
        if u.stage != "search" {
            let _ = writer.set_stage(u.stage);
        }
        observer.search_progress(&u);
    };
    let control = RunControl {
        cancel: &CANCEL,
        progress: &report,
        checkpoints: &SessionCheckpoints(session),
    };
    let pool = thread_pool(threads)?;
    let outcome = pool.install(|| work(&control));
    observer.search_finished();
    heartbeat.stop();
    let _ = writer.flush();
    Ok(outcome)
}

/// A pool of `threads` workers (default: all cores).
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        b = b.num_threads(t);
    }
    b.build()
        .map_err(|e| JobError::System(format!("cannot start worker threads: {e}")))
}

/// Allowed `--threads`.
pub const THREADS: (usize, usize) = (1, 1024);

/// Refuse a `--threads` count outside [`THREADS`].
pub fn check_threads(threads: Option<usize>) -> Result<()> {
    match threads {
        Some(t) if !(THREADS.0..=THREADS.1).contains(&t) => Err(JobError::OutOfRange {
            flag: "--threads",
            value: t,
            lower: THREADS.0,
            upper: THREADS.1,
        }),
        _ => Ok(()),
    }
}
