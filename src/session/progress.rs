//! Job progress and heartbeat (`progress.json`).
//!
//! A worker owns one [`ProgressWriter`]. Its counters are atomics, so it
//! can be shared by reference (or in an `Arc`) with rayon worker threads
//! and updated from every finished work unit: a call that is not due to
//! write costs two atomic operations and a clock read. At most one write
//! per [`DEFAULT_MIN_INTERVAL`] reaches the disk unless forced with
//! [`ProgressWriter::flush`]. Each write also refreshes the heartbeat that
//! [`super::effective_status`] uses to spot dead or hung workers; for
//! long work units, [`ProgressWriter::start_heartbeat`] keeps it fresh from
//! a background thread.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError, TryLockError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime};

use serde::{Deserialize, Serialize};

use super::atomic::{read_json_opt, write_json_atomic};
use super::error::Result;
use super::time::{format_rfc3339, from_unix_ms, unix_ms};

/// Minimum time between two unforced progress writes.
pub const DEFAULT_MIN_INTERVAL: Duration = Duration::from_millis(250);

/// Version of `progress.json`; bump on incompatible changes.
pub const PROGRESS_SCHEMA_VERSION: u32 = 1;

/// Contents of `progress.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Progress {
    /// [`PROGRESS_SCHEMA_VERSION`] (files written before it existed read as 1).
    #[serde(default = "first_version")]
    pub schema_version: u32,
    /// Work units finished so far (including ones restored from checkpoints).
    pub units_done: u64,
    /// Work units in the whole job (0 if not yet known).
    pub units_total: u64,
    /// Best (lowest) objective value seen so far.
    pub best_objective: Option<f64>,
    /// Human-readable name of the current stage.
    pub stage: String,
    /// Time of this write, RFC 3339 UTC.
    pub updated: String,
    /// Time of this write in milliseconds since the Unix epoch.
    pub heartbeat_unix_ms: u64,
    /// Process id of the writer.
    pub pid: u32,
    /// How far the current stage has come, for a stage that counts
    /// something other than the job's units (an optimisation's `refine`
    /// stage: its points); absent in the others and in files written
    /// before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stage_progress: Option<StageProgress>,
}

/// The current stage's own progress ([`Progress::stage_progress`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StageProgress {
    /// Steps of this stage finished.
    pub done: u64,
    /// Steps in the whole stage.
    pub total: u64,
    /// What the steps are, for a person (e.g. `12/45 points refined,
    /// 0/45 warm-started`).
    pub detail: String,
}

impl StageProgress {
    /// Fraction done in `[0, 1]` (1 for a stage without steps).
    pub fn fraction(&self) -> f64 {
        if self.total == 0 {
            return 1.0;
        }
        (self.done as f64 / self.total as f64).clamp(0.0, 1.0)
    }
}

fn first_version() -> u32 {
    1
}

impl Progress {
    /// Reads `progress.json`; `Ok(None)` if it does not exist yet.
    pub fn read(path: &Path) -> Result<Option<Progress>> {
        read_json_opt(path)
    }

    /// Fraction of the job's units done in `[0, 1]`, or `None` when the
    /// total is unknown.
    pub fn fraction(&self) -> Option<f64> {
        (self.units_total > 0)
            .then(|| (self.units_done as f64 / self.units_total as f64).clamp(0.0, 1.0))
    }

    /// The fraction to show: the current stage's own
    /// ([`Progress::stage_progress`]) when it has one, else
    /// [`fraction`](Self::fraction).
    pub fn shown_fraction(&self) -> Option<f64> {
        match &self.stage_progress {
            Some(s) => Some(s.fraction()),
            None => self.fraction(),
        }
    }

    /// Time of the heartbeat.
    pub fn heartbeat(&self) -> SystemTime {
        from_unix_ms(self.heartbeat_unix_ms)
    }

    /// How long before `now` the heartbeat was written (zero if in the future).
    pub fn heartbeat_age(&self, now: SystemTime) -> Duration {
        now.duration_since(self.heartbeat())
            .unwrap_or(Duration::ZERO)
    }
}

/// Bit pattern meaning "no objective yet" (a NaN that `f64` ops never make).
const NO_OBJECTIVE: u64 = 0x7ff8_dead_beef_0001;

/// Rate-limited, thread-safe writer of `progress.json`.
#[derive(Debug)]
pub struct ProgressWriter {
    path: PathBuf,
    pid: u32,
    min_interval_ms: u64,
    epoch: Instant,
    /// Milliseconds since `epoch` of the last write attempt, plus one; 0 = never.
    last_write: AtomicU64,
    done: AtomicU64,
    total: AtomicU64,
    best_bits: AtomicU64,
    /// The stage and its own progress; the lock also serialises writes.
    stage: Mutex<Stage>,
}

/// The stage a [`ProgressWriter`] writes, and that stage's own progress.
#[derive(Debug)]
struct Stage {
    name: String,
    progress: Option<StageProgress>,
}

impl ProgressWriter {
    /// A writer for `path` (usually `<session>/progress.json`). Nothing is
    /// written until the first update, [`tick`](Self::tick) or
    /// [`flush`](Self::flush).
    pub fn new(path: impl Into<PathBuf>, units_total: u64, stage: impl Into<String>) -> Self {
        ProgressWriter {
            path: path.into(),
            pid: std::process::id(),
            min_interval_ms: DEFAULT_MIN_INTERVAL.as_millis() as u64,
            epoch: Instant::now(),
            last_write: AtomicU64::new(0),
            done: AtomicU64::new(0),
            total: AtomicU64::new(units_total),
            best_bits: AtomicU64::new(NO_OBJECTIVE),
            stage: Mutex::new(Stage {
                name: stage.into(),
                progress: None,
            }),
        }
    }

    /// Changes the minimum interval between unforced writes.
    pub fn with_min_interval(mut self, interval: Duration) -> Self {
        self.min_interval_ms = interval.as_millis().min(u128::from(u64::MAX)) as u64;
        self
    }

    /// The file this writer replaces.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Adds `n` finished units, then writes if due. Returns whether it wrote.
    pub fn add_done(&self, n: u64) -> Result<bool> {
        self.done.fetch_add(n, Ordering::Relaxed);
        self.tick()
    }

    /// Sets the finished-unit count (e.g. after restoring checkpoints),
    /// then writes if due.
    pub fn set_done(&self, n: u64) -> Result<bool> {
        self.done.store(n, Ordering::Relaxed);
        self.tick()
    }

    /// Sets the total number of units, then writes if due.
    pub fn set_total(&self, n: u64) -> Result<bool> {
        self.total.store(n, Ordering::Relaxed);
        self.tick()
    }

    /// Offers an objective value; the lowest finite one is kept.
    /// Writes if due.
    pub fn offer_objective(&self, value: f64) -> Result<bool> {
        if value.is_finite() {
            let _ = self
                .best_bits
                .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |bits| {
                    (bits == NO_OBJECTIVE || value < f64::from_bits(bits))
                        .then_some(value.to_bits())
                });
        }
        self.tick()
    }

    /// Changes the stage name: a new name clears the stage's own progress
    /// ([`set_stage_progress`](Self::set_stage_progress)) and is written
    /// immediately; the same name again only writes if due.
    pub fn set_stage(&self, stage: impl Into<String>) -> Result<()> {
        let name = stage.into();
        {
            let mut guard = lock(&self.stage);
            if guard.name != name {
                guard.name = name;
                guard.progress = None;
                return self.write_locked(&guard);
            }
        }
        self.tick().map(|_| ())
    }

    /// Sets the current stage's own progress, then writes: immediately
    /// the first time in a stage, else if due.
    pub fn set_stage_progress(&self, progress: StageProgress) -> Result<bool> {
        {
            let mut guard = lock(&self.stage);
            if guard.progress.replace(progress).is_none() {
                return self.write_locked(&guard).map(|()| true);
            }
        }
        self.tick()
    }

    /// Writes if at least the minimum interval has passed since the last
    /// write and no other thread is writing. Returns whether it wrote.
    pub fn tick(&self) -> Result<bool> {
        if !self.due() {
            return Ok(false);
        }
        let guard = match self.stage.try_lock() {
            Ok(g) => g,
            Err(TryLockError::WouldBlock) => return Ok(false),
            Err(TryLockError::Poisoned(p)) => p.into_inner(),
        };
        // Another thread may have written between the check and the lock.
        if !self.due() {
            return Ok(false);
        }
        self.write_locked(&guard).map(|()| true)
    }

    /// Writes now, regardless of the rate limit.
    pub fn flush(&self) -> Result<()> {
        let guard = lock(&self.stage);
        self.write_locked(&guard)
    }

    /// The record that the next write would contain.
    pub fn snapshot(&self) -> Progress {
        self.snapshot_with(&lock(&self.stage))
    }

    /// Starts a thread that [`flush`](Self::flush)es every `every`, so the
    /// heartbeat stays fresh while a long work unit runs. Write errors in
    /// that thread are ignored. The thread stops when the returned guard is
    /// dropped.
    pub fn start_heartbeat(self: &Arc<Self>, every: Duration) -> Heartbeat {
        let (tx, rx) = mpsc::channel::<()>();
        let writer = Arc::clone(self);
        let handle = std::thread::Builder::new()
            .name("wingbeat-heartbeat".into())
            .spawn(move || {
                // Any message, or the sender being dropped, stops the loop.
                while let Err(RecvTimeoutError::Timeout) = rx.recv_timeout(every) {
                    let _ = writer.flush();
                }
            })
            .ok();
        Heartbeat {
            stop: Some(tx),
            handle,
        }
    }

    fn elapsed_ms(&self) -> u64 {
        self.epoch.elapsed().as_millis() as u64
    }

    fn due(&self) -> bool {
        let last = self.last_write.load(Ordering::Acquire);
        last == 0 || (self.elapsed_ms() + 1).saturating_sub(last) >= self.min_interval_ms
    }

    fn snapshot_with(&self, stage: &Stage) -> Progress {
        let now = SystemTime::now();
        let bits = self.best_bits.load(Ordering::Relaxed);
        Progress {
            schema_version: PROGRESS_SCHEMA_VERSION,
            units_done: self.done.load(Ordering::Relaxed),
            units_total: self.total.load(Ordering::Relaxed),
            best_objective: (bits != NO_OBJECTIVE).then(|| f64::from_bits(bits)),
            stage: stage.name.clone(),
            updated: format_rfc3339(now),
            heartbeat_unix_ms: unix_ms(now),
            pid: self.pid,
            stage_progress: stage.progress.clone(),
        }
    }

    fn write_locked(&self, guard: &MutexGuard<'_, Stage>) -> Result<()> {
        let progress = self.snapshot_with(guard);
        let result = write_json_atomic(&self.path, &progress);
        // Record the attempt even on failure, so a full disk is not
        // hammered from every callback.
        self.last_write
            .store(self.elapsed_ms() + 1, Ordering::Release);
        result
    }
}

fn lock(m: &Mutex<Stage>) -> MutexGuard<'_, Stage> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Guard of the background heartbeat thread; dropping it stops the thread.
#[derive(Debug)]
pub struct Heartbeat {
    stop: Option<mpsc::Sender<()>>,
    handle: Option<JoinHandle<()>>,
}

impl Heartbeat {
    /// Stops the thread and waits for it.
    pub fn stop(self) {
        drop(self);
    }
}

impl Drop for Heartbeat {
    fn drop(&mut self) {
        drop(self.stop.take());
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::names::PROGRESS_FILE;

    fn assert_sync<T: Send + Sync>() {}

    #[test]
    fn writer_is_send_and_sync() {
        assert_sync::<ProgressWriter>();
    }

    #[test]
    fn rate_limit_skips_and_flush_forces() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(PROGRESS_FILE);
        let w = ProgressWriter::new(&p, 10, "mesh").with_min_interval(Duration::from_secs(3600));
        assert!(Progress::read(&p).unwrap().is_none());
        assert!(w.add_done(1).unwrap(), "first update writes");
        assert!(!w.add_done(1).unwrap(), "second is rate-limited");
        assert!(!w.offer_objective(3.5).unwrap());
        assert!(!w.offer_objective(f64::NAN).unwrap());
        assert!(!w.offer_objective(7.0).unwrap());
        let on_disk = Progress::read(&p).unwrap().unwrap();
        assert_eq!(on_disk.units_done, 1);
        assert_eq!(on_disk.best_objective, None);
        w.flush().unwrap();
        let on_disk = Progress::read(&p).unwrap().unwrap();
        assert_eq!(on_disk.units_done, 2);
        assert_eq!(on_disk.units_total, 10);
        assert_eq!(on_disk.best_objective, Some(3.5));
        assert_eq!(on_disk.stage, "mesh");
        assert_eq!(on_disk.pid, std::process::id());
        assert_eq!(on_disk.fraction(), Some(0.2));
        assert!(on_disk.heartbeat_age(SystemTime::now()) < Duration::from_secs(60));
        w.set_stage("refine").unwrap();
        assert_eq!(Progress::read(&p).unwrap().unwrap().stage, "refine");
    }

    #[test]
    fn stage_progress_is_written_and_cleared_by_the_next_stage() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(PROGRESS_FILE);
        let w = ProgressWriter::new(&p, 4, "search").with_min_interval(Duration::ZERO);
        w.set_done(4).unwrap();
        w.set_stage("refine").unwrap();
        let refine = StageProgress {
            done: 1,
            total: 4,
            detail: "1/2 points refined, 0/2 warm-started".into(),
        };
        assert!(w.set_stage_progress(refine.clone()).unwrap());
        let on_disk = Progress::read(&p).unwrap().unwrap();
        assert_eq!(on_disk.stage_progress.as_ref(), Some(&refine));
        assert_eq!(on_disk.fraction(), Some(1.0), "every start is done");
        assert_eq!(
            on_disk.shown_fraction(),
            Some(0.25),
            "the stage's own share"
        );
        w.set_stage("refine").unwrap();
        assert!(
            w.snapshot().stage_progress.is_some(),
            "the same stage keeps it"
        );
        w.set_stage("done").unwrap();
        let on_disk = Progress::read(&p).unwrap().unwrap();
        assert_eq!(on_disk.stage_progress, None);
        assert_eq!(on_disk.shown_fraction(), Some(1.0));
    }

    #[test]
    fn a_progress_file_without_stage_progress_still_reads() {
        let old = r#"{"units_done":3,"units_total":8,"best_objective":null,"stage":"search",
            "updated":"2026-01-01T00:00:00Z","heartbeat_unix_ms":0,"pid":7}"#;
        let p: Progress = serde_json::from_str(old).unwrap();
        assert_eq!((p.schema_version, &p.stage_progress), (1, &None));
        let written = serde_json::to_string(&p).unwrap();
        assert!(!written.contains("stage_progress"), "{written}");
    }

    #[test]
    fn zero_interval_writes_every_time() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(PROGRESS_FILE);
        let w = ProgressWriter::new(&p, 0, "x").with_min_interval(Duration::ZERO);
        for i in 1..=5 {
            assert!(w.add_done(1).unwrap());
            assert_eq!(Progress::read(&p).unwrap().unwrap().units_done, i);
        }
        assert_eq!(w.snapshot().fraction(), None);
    }

    #[test]
    fn parallel_updates_are_all_counted() {
        let dir = tempfile::tempdir().unwrap();
        let w = ProgressWriter::new(dir.path().join(PROGRESS_FILE), 4000, "par")
            .with_min_interval(Duration::from_millis(1));
        std::thread::scope(|s| {
            for t in 0..4 {
                let w = &w;
                s.spawn(move || {
                    for i in 0..1000 {
                        w.add_done(1).unwrap();
                        w.offer_objective(f64::from(t * 1000 + i)).unwrap();
                    }
                });
            }
        });
        w.flush().unwrap();
        let p = Progress::read(w.path()).unwrap().unwrap();
        assert_eq!(p.units_done, 4000);
        assert_eq!(p.best_objective, Some(0.0));
    }

    #[test]
    fn heartbeat_thread_refreshes_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let w = Arc::new(ProgressWriter::new(
            dir.path().join(PROGRESS_FILE),
            1,
            "slow",
        ));
        let hb = w.start_heartbeat(Duration::from_millis(20));
        let deadline = Instant::now() + Duration::from_secs(10);
        while Progress::read(w.path()).unwrap().is_none() {
            assert!(Instant::now() < deadline, "heartbeat never wrote");
            std::thread::sleep(Duration::from_millis(5));
        }
        hb.stop();
        assert_eq!(Arc::strong_count(&w), 1, "thread released its handle");
    }
}
