//! Why a job could not be planned or did not finish ([`JobError`]), and
//! the errors of a merge ([`MergeError`]), a SLURM request
//! ([`SlurmError`]) and storing time histories ([`HistoriesError`]). Every variant that
//! refuses the user's input names the flag or field, the value and what is
//! allowed; the wrapped errors of the floors below keep their own types,
//! so `cli::error` maps all of them to exit codes in one place.

use std::path::PathBuf;

use crate::preset::BuildError;
use crate::preset::PresetError;
use crate::session::{SessionError, PROGRAM_VERSION};
use crate::study::run::StudyError;

/// The error of the run layer.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The study preset and overrides do not build.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The bird preset does not load.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A session could not be created, read or written.
    #[error(transparent)]
    Session(#[from] SessionError),
    /// A session the user named (`--from`) could not be opened.
    #[error("{0}")]
    Named(SessionError),
    /// A count flag outside its range.
    #[error("{flag} {value} is out of range (allowed: {lower} ≤ {flag} ≤ {upper})")]
    OutOfRange {
        /// The flag (`--threads`).
        flag: &'static str,
        /// The value given.
        value: usize,
        /// Smallest allowed.
        lower: usize,
        /// Largest allowed.
        upper: usize,
    },
    /// `--resume` without `--session`.
    #[error("--resume needs --session SESSION (a path or id; see `wingbeat sessions`)")]
    ResumeNeedsSession,
    /// `--resume` with settings of its own.
    #[error(
        "--resume takes the study, overrides and shard from the session; drop --set/--bird/--shard"
    )]
    ResumeTakesSettings,
    /// `--resume` of a partial merge.
    #[error(
        "session {session} is a partial merge ({missing} search units missing); resuming would \
         not add them — merge again with every shard's session"
    )]
    ResumePartialMerge {
        /// The session id.
        session: String,
        /// Its missing units.
        missing: usize,
    },
    /// `--resume` of a session with another study than the one it records.
    #[error(
        "--resume: session {session} holds the study `{recorded}`, not `{asked}`; \
         resume it as `wingbeat run {recorded} --resume --session {session}`"
    )]
    ResumeOtherStudy {
        /// The session id.
        session: String,
        /// The study it records.
        recorded: String,
        /// The study asked for.
        asked: String,
    },
    /// `--resume` of a session whose worker still runs.
    #[error("session {session} is still running (pid {pid}); cancel it before resuming")]
    StillRunning {
        /// The session id.
        session: String,
        /// Its worker.
        pid: u32,
    },
    /// `wingbeat rerun` of a record that holds no study.
    #[error("the session's record holds no study to run again")]
    NothingToRerun,
    /// `wingbeat rerun SOURCE` where SOURCE holds no provenance record.
    #[error("rerun {given}: {why} (give a session, a results document, a JSON export or an export's .meta.json sidecar)")]
    NoRecord {
        /// What was given.
        given: String,
        /// Why no record was found there.
        why: String,
    },
    /// The internal `--worker` flag without its session.
    #[error("worker without --session")]
    WorkerWithoutSession,
    /// `--shard I/N` that does not parse or is out of range.
    #[error(transparent)]
    Shard(#[from] crate::study::shard::ShardError),
    /// `--shard` of a study that is no multi-start search.
    #[error(
        "--shard: `{study}` is not an optimisation study; only optimisation studies \
         (multi-start searches) can be sharded"
    )]
    NotShardable {
        /// The study.
        study: String,
    },
    /// A shard session of a study that is no multi-start search.
    #[error("session {session} is a shard of `{study}`, which is not an optimisation study")]
    ShardOfNonOptimisation {
        /// The session id.
        session: String,
        /// The study.
        study: String,
    },
    /// A shard session whose recorded units this program would not assign it.
    #[error(
        "the session's shard {index}/{count} lists other search units than this wingbeat \
         assigns to it (made by another version?); start the shard again in a new session"
    )]
    ShardUnitsChanged {
        /// The shard index.
        index: u32,
        /// The shard count.
        count: u32,
    },
    /// `--from` names a session without results.
    #[error("--from {from}: that session has no results yet")]
    FromWithoutResults {
        /// The session given.
        from: String,
    },
    /// `--solution` names no solution of the wake's source.
    #[error("--solution {id}: no such solution")]
    UnknownSolution {
        /// The id given.
        id: String,
    },
    /// The optimisation a wake study ran found no solution.
    #[error("the optimisation found no solution to simulate the wake of")]
    NoWakeSolution,
    /// The worker to cancel is gone.
    #[error("worker {pid} is no longer running")]
    WorkerGone {
        /// Its pid.
        pid: u32,
    },
    /// The study stopped early (not cancelled), or its model refused.
    #[error(transparent)]
    Study(StudyError),
    /// A scan failed or was cancelled.
    #[error(transparent)]
    Scan(StudyError),
    /// The run's estimated memory does not fit in the machine's
    /// (docs/reliability.md#work-and-memory).
    #[error(
        "this run cannot fit in memory: it needs {estimate}, more than {limit}; the settings that size it: {settings}"
    )]
    TooBig {
        /// The estimate in words.
        estimate: String,
        /// The settings that size the run, with their values.
        settings: String,
        /// The memory the run may use, and where that figure came from.
        limit: String,
    },
    /// A wake could not be simulated.
    #[error("wake: {0}")]
    Wake(crate::wake::WakeError),
    /// A signal stopped the run; finished work is kept.
    #[error(
        "cancelled; finished work is kept: `wingbeat run {study} --resume --session {}` continues it",
        session.display()
    )]
    Cancelled {
        /// The study, as `wingbeat run` takes it.
        study: String,
        /// The session directory.
        session: PathBuf,
    },
    /// The stored time histories could not be written.
    #[error("{0}")]
    Histories(String),
    /// The shards given to a merge cannot be merged.
    #[error(transparent)]
    Merge(#[from] MergeError),
    /// The SLURM request is refused.
    #[error(transparent)]
    Slurm(#[from] SlurmError),
    /// Something the machine refused: a process, a file, threads.
    #[error("{0}")]
    System(String),
}

impl From<HistoriesError> for JobError {
    fn from(e: HistoriesError) -> Self {
        match e {
            HistoriesError::Session(e) => JobError::Session(e),
            e => JobError::Histories(e.to_string()),
        }
    }
}

/// Why shards cannot be merged. Every variant but [`MergeError::Unreadable`]
/// is the user's to fix (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// A session that was not run with `--shard`.
    #[error("{}: not a shard session (it was not run with --shard I/N)", .path.display())]
    NotAShard {
        /// The session directory.
        path: PathBuf,
    },
    /// A shard whose worker still runs.
    #[error("{}: the shard is still running (pid {pid}); merge when it has finished", .path.display())]
    Running {
        /// The session directory.
        path: PathBuf,
        /// Its worker.
        pid: u32,
    },
    /// Two shards of different runs.
    #[error(
        "cannot merge shards of different runs: {what} is {first_value} in {} but {other_value} in {}",
        .first.display(), .other.display()
    )]
    DifferentRuns {
        /// What differs (`the study`, `--set`, …).
        what: &'static str,
        /// Its value in the first shard.
        first_value: String,
        /// The first shard.
        first: PathBuf,
        /// Its value in this shard.
        other_value: String,
        /// This shard.
        other: PathBuf,
    },
    /// Shards made by another program version than this one.
    #[error(
        "the shards were made by wingbeat {made_by} but this is wingbeat {this}; \
         merge with the version that ran them",
        this = PROGRAM_VERSION
    )]
    Version {
        /// The shards' version.
        made_by: String,
    },
    /// A shard's stored study differs from what the study resolves to now.
    #[error(
        "{}: the shard ran study `{study}` with other settings than the study resolves to now \
         (was the study or bird file changed?)",
        .path.display()
    )]
    StudyChanged {
        /// The shard.
        path: PathBuf,
        /// The study.
        study: String,
    },
    /// A checkpoint that is no search unit of the study.
    #[error("{from}: unit {key} is not a search unit of this study; is it a shard session?")]
    ForeignUnit {
        /// The shard.
        from: String,
        /// The unit key.
        key: String,
    },
    /// A checkpoint that does not parse.
    #[error("{from}: the checkpoint of unit {key} cannot be read; run that shard again")]
    Unreadable {
        /// The shard.
        from: String,
        /// The unit key.
        key: String,
    },
    /// Two copies of a unit that differ.
    #[error("unit {key} differs between {first} and {other}: these are not shards of one run")]
    UnitsDiffer {
        /// The unit key.
        key: String,
        /// The shard of the first copy.
        first: String,
        /// The shard of this copy.
        other: String,
    },
    /// Units no shard holds (without `--allow-partial`).
    #[error(
        "{} of {total} search units are missing ({}), from shard(s) {}: give every shard's \
         session, finish the unfinished ones with `wingbeat run {study} --resume --session \
         SHARD`, or pass --allow-partial to merge without them",
        .missing.len(), listed(.missing), .shards.join(", ")
    )]
    Missing {
        /// The missing unit keys.
        missing: Vec<String>,
        /// Units of the study.
        total: usize,
        /// The shards that lack them (`I/N`).
        shards: Vec<String>,
        /// The study.
        study: String,
    },
}

/// Why the SLURM request is refused.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    /// `--time` is not a SLURM time limit.
    #[error(
        "--time {0:?}: expected HH:MM:SS or D-HH:MM:SS (hours 0–999, minutes and seconds \
         00–59, days 0–365), e.g. --time 02:00:00"
    )]
    Time(String),
    /// `--partition` is not a partition name.
    #[error(
        "--partition {0:?}: a partition name has only letters, digits, `_`, `-`, `.` and `,` \
         (see `sinfo`)"
    )]
    Partition(String),
    /// A value for a script holds a control character.
    #[error(
        "{what} \"{value}\": holds a control character (a newline, tab or escape); a value \
         written into a SLURM script must be one line of printable text"
    )]
    ControlCharacter {
        /// The flag or what the value is.
        what: String,
        /// The value, escaped.
        value: String,
    },
    /// `--mem` is not an amount of memory.
    #[error(
        "--mem {0:?}: expected a whole number with an optional unit K, M, G or T, e.g. --mem 4G"
    )]
    Mem(String),
    /// `--sbatch-arg` is not an option.
    #[error(
        "--sbatch-arg {0:?}: expected one sbatch option starting with `-`, e.g. \
         --sbatch-arg=--gres=gpu:1"
    )]
    SbatchArg(String),
    /// `--dir` cannot hold the sessions.
    #[error("--dir {}: {reason}", .path.display())]
    Dir {
        /// The directory.
        path: PathBuf,
        /// Why not.
        reason: String,
    },
    /// The study is no multi-start search.
    #[error(
        "`{0}` is not an optimisation study; only optimisation studies (multi-start \
         searches) run as sharded SLURM arrays"
    )]
    NotOptimisation(String),
    /// `--shards` outside 1 … the study's search units.
    #[error(
        "--shards {value}: out of range (allowed: 1 ≤ --shards ≤ {most}; this study has \
         {units} search units of up to 64 starts)"
    )]
    Shards {
        /// The count asked for.
        value: usize,
        /// Largest allowed.
        most: usize,
        /// The study's search units.
        units: usize,
    },
}

/// Why the histories could not be stored.
#[derive(Debug, thiserror::Error)]
pub enum HistoriesError {
    /// A solution could not be replayed.
    #[error(transparent)]
    Replay(crate::study::error::StudyError),
    /// The session could not be written.
    #[error(transparent)]
    Session(#[from] SessionError),
}

/// Units listed in [`MergeError::Missing`] before `and N more`.
const MAX_LISTED: usize = 12;

fn listed(keys: &[String]) -> String {
    let shown: Vec<&str> = keys.iter().take(MAX_LISTED).map(String::as_str).collect();
    match keys.len().saturating_sub(MAX_LISTED) {
        0 => shown.join(", "),
        more => format!("{} and {more} more", shown.join(", ")),
    }
}

/// Result of the run layer.
pub type Result<T, E = JobError> = std::result::Result<T, E>;
