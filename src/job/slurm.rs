//! A study as a SLURM job array (`wingbeat slurm STUDY --shards N`): the
//! plan checked from the request, the two `sbatch` scripts — a job array
//! with one shard per task (`run --shard I/N`), and the merge job that runs
//! after all of them succeeded (`--dependency=afterok`) — and submitting
//! them.
//!
//! Both scripts call the wingbeat binary by absolute path and name every
//! session by absolute path, so they run on any compute node that shares
//! the filesystem. A requeued task resumes its session instead of starting
//! over.
//!
//! **Nothing the user gives can inject a command.** Every value written
//! into a script — the directory, the study and bird files, every `--set`,
//! the `#SBATCH` options, the `--setup` lines — is refused when it holds a
//! control character (a newline above all: one value, one line), and
//! quoted for whoever reads it otherwise: single quotes for bash
//! ([`sh_quote`]), double quotes with backslash escapes for sbatch's own
//! reading of `#SBATCH` lines ([`sbatch_quote`], which also doubles `%` in
//! file names, sbatch's pattern character). `--setup` lines are the user's
//! own shell (`module load rust`) and are written verbatim, one line each,
//! before wingbeat runs in both scripts.
//!
//! This file holds the request, its plan and where the plan puts the
//! sessions, scripts and logs; the checks are `job/slurm/check.rs`, the
//! quoting `job/slurm/quote.rs`, the scripts `job/slurm/script.rs` and
//! submitting them `job/slurm/submit.rs`.

use std::path::{Path, PathBuf};

pub use super::error::SlurmError;
use super::error::{JobError, Result};
use crate::session::{self, names};
use crate::study::run::search_units;
use crate::study::shard::MAX_SHARDS;
use crate::study::AnyStudy;

mod check;
mod quote;
mod script;
mod submit;

pub use check::{check_line, check_time};
use check::{check_mem, check_partition, check_sbatch_arg};
pub use quote::{sbatch_quote, sh_quote};
pub use submit::parse_job_id;

/// What `wingbeat slurm` is asked for.
#[derive(Debug, Clone, Default)]
pub struct SlurmRequest {
    /// Study preset name or study file.
    pub study: String,
    /// `--bird`.
    pub bird: Option<String>,
    /// `--set KEY=VALUE`, in order.
    pub sets: Vec<String>,
    /// Number of shards (array tasks).
    pub shards: usize,
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time`.
    pub time: Option<String>,
    /// CPUs of each array task and of the merge job.
    pub cpus_per_task: usize,
    /// Directory of the sessions (default: the sessions directory).
    pub dir: Option<String>,
    /// `--account`: the account charged for both jobs.
    pub account: Option<String>,
    /// `--qos`: the quality of service of both jobs.
    pub qos: Option<String>,
    /// `--mem`: memory per node of both jobs (`4G`, `4000M`, …).
    pub mem: Option<String>,
    /// `--constraint`: node features both jobs need.
    pub constraint: Option<String>,
    /// `--sbatch-arg`: further `sbatch` options, one `#SBATCH` line each.
    pub sbatch_args: Vec<String>,
    /// `--setup`: shell lines run before wingbeat in both scripts.
    pub setup: Vec<String>,
}

/// The most shards a search of `units` search units splits into: one unit
/// each, and at most [`MAX_SHARDS`].
pub fn most_shards(units: usize) -> usize {
    units.min(MAX_SHARDS)
}

/// A study file or bird file given by a relative path must still be found
/// from the compute node's working directory: make it absolute.
fn absolute_if_file(name: &str) -> String {
    let p = Path::new(name);
    if p.is_file() {
        if let Ok(abs) = std::fs::canonicalize(p) {
            return abs.display().to_string();
        }
    }
    name.to_string()
}

/// The directory of the sessions, created and made absolute; a path that
/// is not UTF-8 or holds a control character or a `\` is refused before
/// anything is created.
fn session_dir(dir: Option<&str>) -> Result<PathBuf> {
    let dir = match dir {
        Some(d) => PathBuf::from(d),
        None => session::sessions_root()?,
    };
    let refuse = |path: &Path, reason: String| SlurmError::Dir {
        path: path.to_path_buf(),
        reason,
    };
    // sbatch reads a `\` in `--output` as "expand no %a pattern here".
    let check = |dir: &Path| -> Result<()> {
        let text = dir
            .to_str()
            .ok_or_else(|| refuse(dir, "the path is not UTF-8 text".into()))?;
        check_line("--dir", text)?;
        if text.contains('\\') {
            let why = "the path must not contain `\\` (SLURM's log file names treat it specially)";
            return Err(refuse(dir, why.into()).into());
        }
        Ok(())
    };
    check(&dir)?;
    std::fs::create_dir_all(&dir).map_err(|e| refuse(&dir, format!("cannot create it: {e}")))?;
    let dir = std::fs::canonicalize(&dir).map_err(|e| refuse(&dir, e.to_string()))?;
    check(&dir)?;
    Ok(dir)
}

/// The `KEY=VALUE` overrides of the scripts: `--bird` first (as
/// `bird=…`), then every `--set`, bird files made absolute.
fn script_sets(bird: Option<&str>, given: &[String]) -> Vec<String> {
    let mut sets: Vec<String> = bird.iter().map(|b| format!("bird={b}")).collect();
    sets.extend(given.iter().cloned());
    sets
}

impl SlurmRequest {
    /// The plan, after checking every argument.
    pub fn plan(&self) -> Result<ArrayPlan> {
        self.check_lines()?;
        if let Some(t) = &self.time {
            check_time(t)?;
        }
        if let Some(p) = &self.partition {
            check_partition(p)?;
        }
        if let Some(m) = &self.mem {
            check_mem(m)?;
        }
        for a in &self.sbatch_args {
            check_sbatch_arg(a)?;
        }
        if !(1..=1024).contains(&self.cpus_per_task) {
            return Err(JobError::OutOfRange {
                flag: "--cpus-per-task",
                value: self.cpus_per_task,
                lower: 1,
                upper: 1024,
            });
        }
        let study = absolute_if_file(&self.study);
        let bird = self.bird.as_deref().map(absolute_if_file);
        let given: Vec<String> = self
            .sets
            .iter()
            .map(|s| match s.split_once('=') {
                Some((k, v)) if k.trim() == "bird" => {
                    format!("bird={}", absolute_if_file(v.trim()))
                }
                _ => s.clone(),
            })
            .collect();
        check_line("the study file", &study)?;
        let (any, _) = crate::preset::any::build(&study, bird.as_deref(), &given)?;
        let AnyStudy::Optimise(spec) = any else {
            return Err(SlurmError::NotOptimisation(self.study.clone()).into());
        };
        crate::preset::bird::load(&spec.bird)?;
        let units = search_units(&spec).len();
        let most = most_shards(units);
        if !(1..=most).contains(&self.shards) {
            return Err(SlurmError::Shards {
                value: self.shards,
                most,
                units,
            }
            .into());
        }
        let exe = std::env::current_exe()
            .and_then(std::fs::canonicalize)
            .map_err(|e| JobError::System(format!("cannot find the wingbeat executable: {e}")))?;
        check_line("the wingbeat executable's path", &path_str(&exe))?;
        let sets = script_sets(bird.as_deref(), &given);
        for s in &sets {
            check_line("--set", s)?;
        }
        Ok(ArrayPlan {
            exe,
            study,
            sets,
            shards: self.shards,
            options: self.options(),
            setup: self.setup.clone(),
            cpus_per_task: self.cpus_per_task,
            dir: session_dir(self.dir.as_deref())?,
            base: session::fresh_session_id(&spec.name),
        })
    }

    /// The `#SBATCH` options of both jobs (after the job name and CPUs),
    /// unquoted: the partition, time, account, QOS, memory and
    /// constraint, then every `--sbatch-arg` in order (so they can
    /// override the others).
    fn options(&self) -> Vec<String> {
        let named = [
            ("partition", &self.partition),
            ("time", &self.time),
            ("account", &self.account),
            ("qos", &self.qos),
            ("mem", &self.mem),
            ("constraint", &self.constraint),
        ];
        let mut options: Vec<String> = named
            .into_iter()
            .filter_map(|(flag, v)| v.as_ref().map(|v| format!("--{flag}={v}")))
            .collect();
        options.extend(self.sbatch_args.iter().cloned());
        options
    }
}

/// What the scripts need to know.
#[derive(Debug, Clone)]
pub struct ArrayPlan {
    /// The wingbeat executable (absolute).
    pub exe: PathBuf,
    /// Study preset name or absolute study file.
    pub study: String,
    /// `KEY=VALUE` overrides, in order (including `bird=…`).
    pub sets: Vec<String>,
    /// Number of shards (array tasks).
    pub shards: usize,
    /// The `#SBATCH` options of both jobs beyond the job name, CPUs,
    /// array and log (`--partition=…`, `--account=…`, `--sbatch-arg`s),
    /// each one line of printable text, quoted when written.
    pub options: Vec<String>,
    /// Shell lines run before wingbeat in both scripts (`--setup`).
    pub setup: Vec<String>,
    /// `#SBATCH --cpus-per-task` of every task and of the merge job.
    pub cpus_per_task: usize,
    /// Directory holding the shard sessions and the merged session.
    pub dir: PathBuf,
    /// Common id of the sessions (`YYYYMMDD-HHMMSS-<study>-<hex4>`).
    pub base: String,
}

pub(super) fn path_str(p: &Path) -> String {
    p.display().to_string()
}

impl ArrayPlan {
    /// The merged session's directory.
    pub fn merged_session(&self) -> PathBuf {
        self.dir.join(&self.base)
    }

    /// Shard `index`'s session directory.
    pub fn shard_session(&self, index: usize) -> PathBuf {
        self.dir.join(self.shard_name(&index.to_string()))
    }

    pub(super) fn shard_name(&self, index: &str) -> String {
        names::shard_session(&self.base, index, self.shards)
    }

    /// Where the scripts and the job logs go (hidden, so not listed as a session).
    pub fn script_dir(&self) -> PathBuf {
        self.dir.join(names::slurm_dir(&self.base))
    }

    /// The job-array script's path.
    pub fn array_script_path(&self) -> PathBuf {
        self.script_dir().join("array.sbatch")
    }

    /// The merge script's path.
    pub fn merge_script_path(&self) -> PathBuf {
        self.script_dir().join("merge.sbatch")
    }

    /// The SLURM job logs' directory.
    pub fn log_dir(&self) -> PathBuf {
        self.script_dir().join("logs")
    }
}
