//! Every file and directory name of a session, defined once: the session
//! layer's own files, the results a run stores
//! ([`Session::write_result`](super::Session::write_result) names, written
//! as `NAME.json`), and the names that tie shard sessions and SLURM
//! scripts to their merged session.
//!
//! ```text
//! <id>/manifest.json           MANIFEST_FILE
//!      progress.json           PROGRESS_FILE
//!      checkpoints/<unit>.json CHECKPOINTS_DIR
//!      worker.log              WORKER_LOG_FILE
//!      .lock                   LOCK_FILE
//!      .worker.lock            WORKER_LOCK_FILE: held by the one worker
//!      results.json            RESULTS
//!      histories-<ID>.json     histories(ID): a solution's time histories
//!      wake-<N>.json           wake_case(N): the markers of wake case N
//!      field-<N>.json          field_case(N): its field planes
//!      wake-series-<N>.json    wake_series(N): its wake at every stored step
//!      study.json              STUDY: a shard's resolved study
//!      exports/                EXPORTS_DIR: `wingbeat export`'s default place
//! <base>-shard<I>of<N>/        shard_session(base, I, N)
//! .slurm-<base>/               slurm_dir(base): SLURM scripts and logs
//! ```

use std::path::{Path, PathBuf};

/// Name of the directory below the data directory that holds sessions.
pub const SESSIONS_DIR: &str = "sessions";
/// File name of the manifest inside a session directory.
pub const MANIFEST_FILE: &str = "manifest.json";
/// File name of the progress record inside a session directory.
pub const PROGRESS_FILE: &str = "progress.json";
/// Directory (inside a session) holding one file per finished work unit.
pub const CHECKPOINTS_DIR: &str = "checkpoints";
/// Log file written by the detached worker.
pub const WORKER_LOG_FILE: &str = "worker.log";
/// Lock file serialising manifest updates between processes.
pub const LOCK_FILE: &str = ".lock";
/// Lock file held (with its pid inside) by the one process running the
/// session's job, for the job's whole life.
pub const WORKER_LOCK_FILE: &str = ".worker.lock";
/// Directory (inside a session) where exports go by default.
pub const EXPORTS_DIR: &str = "exports";

/// Result name of the results document (`results.json`).
pub const RESULTS: &str = "results";
/// Result name of a shard's resolved study (`study.json`), which the merge
/// compares with the study it resolves.
pub const STUDY: &str = "study";

/// The file of the result `name` (`NAME.json`).
pub fn result_file(name: &str) -> String {
    format!("{name}.json")
}

/// Result name of the stored time histories of solution `id`.
pub fn histories(id: &str) -> String {
    format!("histories-{id}")
}

/// Result name of the markers of wake case `index`.
pub fn wake_case(index: usize) -> String {
    format!("wake-{index}")
}

/// Result name of the wake series (the wake at every stored step) of wake
/// case `index`.
pub fn wake_series(index: usize) -> String {
    format!("wake-series-{index}")
}

/// Result name of the field planes of wake case `index`.
pub fn field_case(index: usize) -> String {
    format!("field-{index}")
}

/// Directory name of shard `index` of `count` of the sessions named `base`
/// (`index` is text so that a script can put `${SLURM_ARRAY_TASK_ID}` there).
pub fn shard_session(base: &str, index: &str, count: usize) -> String {
    format!("{base}-shard{index}of{count}")
}

/// The merged session of the shard session `shard_dir` (shard `index` of
/// `count`), when its name follows [`shard_session`].
pub fn merged_session_of(shard_dir: &Path, index: u32, count: u32) -> Option<PathBuf> {
    let name = shard_dir.file_name()?.to_str()?;
    let suffix = shard_session("", &index.to_string(), count as usize);
    let base = name.strip_suffix(&suffix)?;
    Some(shard_dir.with_file_name(base))
}

/// Directory name of the SLURM scripts and logs of the sessions named
/// `base` (hidden, so not listed as a session).
pub fn slurm_dir(base: &str) -> String {
    format!(".slurm-{base}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shard_finds_its_merged_session() {
        let base = "20250101-000000-cruise-ab12";
        let shard = Path::new("/s").join(shard_session(base, "3", 8));
        assert_eq!(shard, Path::new("/s/20250101-000000-cruise-ab12-shard3of8"));
        assert_eq!(
            merged_session_of(&shard, 3, 8),
            Some(Path::new("/s").join(base))
        );
        assert_eq!(merged_session_of(&shard, 2, 8), None);
    }
}
