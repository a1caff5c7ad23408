//! What a running job needs around the study: the cancel flag raised by
//! signals, worker threads, progress into the session (with a heartbeat) and
//! to an [`Observer`] (the command line's progress bar), and the session's
//! checkpoints.

use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::error::{JobError, Result};
use crate::preset::provenance::Inputs;
use crate::session::{Session, PROGRAM_VERSION};
use crate::study::run::{CheckpointError, Checkpoints, ProgressUpdate, RunControl, UnitRecord};

/// How often a running job refreshes its heartbeat in `progress.json`
/// from a background thread (well inside the 30 s after which readers call
/// a job interrupted, `session::DEFAULT_STALE_AFTER`).
pub const HEARTBEAT: Duration = Duration::from_secs(5);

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
    /// Something the user should know that does not stop the job (a
    /// checkpoint that does not match its session, recomputed).
    fn warning(&self, _text: &str) {}
}

/// An observer that shows nothing.
pub struct Unobserved;

impl Observer for Unobserved {}

/// A unit's checkpoint as stored: what it belongs to, then its record. A
/// checkpoint is only used when all three match the session's run
/// (docs/formats.md#checkpoints); otherwise the unit is recomputed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The unit's key (`p003-c0012`): the file's own name.
    pub unit: String,
    /// SHA-256 of the run's recorded inputs (study, birds, every `--set`,
    /// numerics): see [`inputs_identity`].
    pub inputs_sha256: String,
    /// The program version that computed it.
    pub program_version: String,
    /// The finished runs of the unit.
    pub record: UnitRecord,
}

/// What ties a checkpoint to the run of `inputs`: the SHA-256 of their JSON
/// as the manifest records it (read back once, so a fresh run and its
/// resume from the record hash the same text).
pub fn inputs_identity(inputs: &Inputs) -> String {
    let recorded = serde_json::to_value(inputs)
        .ok()
        .and_then(|v| serde_json::from_value::<Inputs>(v).ok());
    let json = serde_json::to_vec(recorded.as_ref().unwrap_or(inputs)).unwrap_or_default();
    crate::preset::source::sha256_hex(&json)
}

impl Checkpoint {
    /// Why this checkpoint does not belong to unit `key` of the run whose
    /// inputs have `identity`; `None` when it does.
    pub fn mismatch(&self, key: &str, identity: &str) -> Option<String> {
        if self.unit != key {
            Some(format!("it is the checkpoint of unit {}", self.unit))
        } else if self.inputs_sha256 != identity {
            Some("it was computed for other inputs (study, birds or settings)".into())
        } else if self.program_version != PROGRAM_VERSION {
            Some(format!(
                "it was computed by wingbeat {}, this is {PROGRAM_VERSION}",
                self.program_version
            ))
        } else {
            None
        }
    }
}

/// Session-backed checkpoints of the run whose inputs have `identity`.
struct SessionCheckpoints<'a> {
    session: &'a Session,
    identity: String,
    observer: &'a dyn Observer,
    /// Units already warned about (a unit is looked up more than once).
    warned: Mutex<BTreeSet<String>>,
}

impl Checkpoints for SessionCheckpoints<'_> {
    fn load(&self, key: &str) -> Option<UnitRecord> {
        let why = match self.session.read_checkpoint::<Checkpoint>(key) {
            Ok(None) => return None,
            Ok(Some(c)) => match c.mismatch(key, &self.identity) {
                None => return Some(c.record),
                Some(why) => why,
            },
            Err(e) => e.to_string(),
        };
        if self
            .warned
            .lock()
            .expect("warned lock")
            .insert(key.to_string())
        {
            self.observer.warning(&format!(
                "checkpoint {key} of session {} is not this run's ({why}); computing the unit again",
                self.session.id()
            ));
        }
        None
    }
    fn save(&self, key: &str, record: &UnitRecord) -> std::result::Result<(), CheckpointError> {
        let checkpoint = Checkpoint {
            unit: key.to_string(),
            inputs_sha256: self.identity.clone(),
            program_version: PROGRAM_VERSION.to_string(),
            record: record.clone(),
        };
        Ok(self.session.write_checkpoint(key, &checkpoint)?)
    }
}

/// Runs `work` on `threads` workers (default: all cores) with a
/// [`RunControl`] whose progress goes to the session (with a heartbeat) and
/// to `observer`, and whose checkpoints are the session's.
pub fn with_run_control<R: Send>(
    session: &Session,
    inputs: &Inputs,
    label: &str,
    threads: Option<usize>,
    observer: &dyn Observer,
    work: impl FnOnce(&RunControl) -> R + Send,
) -> Result<R> {
    let writer = Arc::new(session.progress_writer(0, "search"));
    let heartbeat = writer.start_heartbeat(HEARTBEAT);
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
        if let Some(r) = u.refine {
            let _ = writer.set_stage_progress(r.into());
        }
        observer.search_progress(&u);
    };
    let control = RunControl {
        cancel: &CANCEL,
        progress: &report,
        checkpoints: &SessionCheckpoints {
            session,
            identity: inputs_identity(inputs),
            observer,
            warned: Mutex::default(),
        },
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
