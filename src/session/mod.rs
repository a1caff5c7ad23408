//! The on-disk session layer: one directory per simulation job.
//!
//! Sessions live under the *sessions root*, `$WINGBEAT_HOME/sessions` when
//! `WINGBEAT_HOME` is set, else `sessions/` in the user data directory
//! (see [`sessions_root`]). Each session is one directory:
//!
//! ```text
//! <root>/sessions/<id>/manifest.json        what was asked for, status, pid
//!                      progress.json        units done, best objective, heartbeat
//!                      results.json         (written by the caller)
//!                      checkpoints/<unit>.json   one file per finished work unit
//!                      worker.log           (written by the detached worker)
//!                      .lock                serialises manifest updates
//! ```
//!
//! Every name, with the results a run stores (time histories, wake cases,
//! a shard's study) and the shard and SLURM directory names, is defined
//! once in [`names`].
//!
//! The id is `YYYYMMDD-HHMMSS-<study>-<hex4>` (UTC creation time), so ids
//! sort by age and can be abbreviated to any unique prefix.
//!
//! Every file is written to a temporary name and renamed into place
//! ([`write_atomic`]), so a job killed at any instant (even by SIGKILL)
//! leaves only complete files; at worst a hidden `.<name>.tmp.<pid>.<n>`
//! file remains, which [`Session::sweep_temp_files`] removes.
//!
//! A detached worker calls [`Session::mark_started`], updates progress
//! through a [`ProgressWriter`] (whose writes double as a heartbeat),
//! writes a checkpoint per finished unit and finally
//! [`Session::mark_ended`]. Readers (the TUI in another terminal) use
//! [`list_sessions`] or [`Session::effective_status`], which report a job
//! whose process died or whose heartbeat went stale as
//! [`Status::Interrupted`]; resuming it means skipping the units returned by
//! [`Session::list_checkpoints`].
//!
//! ```
//! use wingbeat::session::{sessions_root_under, NewSession, Session, Status};
//!
//! # fn main() -> wingbeat::session::Result<()> {
//! # let tmp = tempfile::tempdir().unwrap();
//! let root = sessions_root_under(tmp.path())?; // normally `sessions_root()?`
//! let session = Session::create(&root, &NewSession::new("cruise", "pigeon"))?;
//!
//! // In the worker:
//! session.mark_started()?;
//! let progress = session.progress_writer(2, "mesh");
//! for unit in ["p000-c0000", "p000-c0001"] {
//!     if session.read_checkpoint::<f64>(unit)?.is_none() {
//!         session.write_checkpoint(unit, &1.5)?; // the unit's result
//!     }
//!     progress.add_done(1)?;
//! }
//! progress.flush()?;
//! session.write_result("results", &[1.5, 1.5])?;
//! session.mark_ended(Status::Finished, None)?;
//!
//! // In the TUI, later, using the id or any unique prefix of it:
//! let again = Session::open(&root, &session.id()[..18])?;
//! assert_eq!(again.list_checkpoints()?, ["p000-c0000", "p000-c0001"]);
//! # Ok(())
//! # }
//! ```
//!
//! This module does no physics and no terminal I/O.
//!
//! Floor 1 of `docs/architecture.md`: it uses no other module of the crate.

mod atomic;
mod checkpoint;
mod error;
mod home;
mod list;
mod liveness;
mod manifest;
pub mod names;
pub mod output;
mod progress;
mod store;
pub mod time;

pub use atomic::{
    is_temp_file_name, read_json, read_json_opt, sweep_temp_files, temp_file_pid, write_atomic,
    write_json_atomic,
};
pub use error::{Result, SessionError};
pub use home::{
    data_home, data_home_from, sessions_root, sessions_root_to_read, sessions_root_under, HOME_ENV,
};
pub use list::{list_sessions, list_sessions_at, SessionListing, SessionSummary, SkippedSession};
pub use liveness::{
    effective_status, effective_status_with, hostname, job_process_alive, on_another_host,
    pid_alive, process_start_time, DEFAULT_STALE_AFTER,
};
pub use manifest::{
    Manifest, Override, ShardInfo, Status, MANIFEST_SCHEMA_VERSION, PROGRAM_VERSION,
};
pub use names::{
    CHECKPOINTS_DIR, LOCK_FILE, MANIFEST_FILE, PROGRESS_FILE, SESSIONS_DIR, WORKER_LOG_FILE,
};
pub use progress::{
    Heartbeat, Progress, ProgressWriter, StageProgress, DEFAULT_MIN_INTERVAL,
    PROGRESS_SCHEMA_VERSION,
};
pub use store::{fresh_session_id, NewSession, Session, WorkerLock};
pub use time::{format_rfc3339, now_rfc3339, parse_rfc3339};
