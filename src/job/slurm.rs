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

use std::path::{Path, PathBuf};
use std::process::Command;

pub use super::error::SlurmError;
use super::error::{JobError, Result};
use crate::session::{self, names, write_atomic};
use crate::study::run::search_units;
use crate::study::shard::MAX_SHARDS;
use crate::study::AnyStudy;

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

/// Refuses a value for a script that holds a control character (a
/// newline, a tab, an escape): it could end the line it is written on.
pub fn check_line(what: &str, value: &str) -> std::result::Result<(), SlurmError> {
    if value.chars().any(char::is_control) {
        return Err(SlurmError::ControlCharacter {
            what: what.to_string(),
            value: value.escape_debug().to_string(),
        });
    }
    Ok(())
}

/// Checks `--mem`: a whole number with an optional unit K, M, G or T.
fn check_mem(text: &str) -> std::result::Result<(), SlurmError> {
    let digits = text.trim_end_matches(['K', 'M', 'G', 'T', 'k', 'm', 'g', 't']);
    let unit_len = text.len() - digits.len();
    let ok = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) && unit_len <= 1;
    if ok {
        Ok(())
    } else {
        Err(SlurmError::Mem(text.to_string()))
    }
}

/// Checks an `--sbatch-arg`: one option (`--gres=gpu:1`, `-C x`), on one line.
fn check_sbatch_arg(arg: &str) -> std::result::Result<(), SlurmError> {
    check_line("--sbatch-arg", arg)?;
    if !arg.starts_with('-') {
        return Err(SlurmError::SbatchArg(arg.to_string()));
    }
    Ok(())
}

/// The most shards a search of `units` search units splits into: one unit
/// each, and at most [`MAX_SHARDS`].
pub fn most_shards(units: usize) -> usize {
    units.min(MAX_SHARDS)
}

/// Checks a SLURM time limit: `HH:MM:SS` or `D-HH:MM:SS`, minutes and seconds 00–59.
pub fn check_time(text: &str) -> std::result::Result<(), SlurmError> {
    let bad = || SlurmError::Time(text.to_string());
    let (days, hms) = match text.split_once('-') {
        Some((d, rest)) => (Some(d), rest),
        None => (None, text),
    };
    let number = |s: &str, max: u32, width: std::ops::RangeInclusive<usize>| {
        width.contains(&s.len())
            && s.bytes().all(|b| b.is_ascii_digit())
            && s.parse::<u32>().is_ok_and(|v| v <= max)
    };
    if days.is_some_and(|d| !number(d, 365, 1..=3)) {
        return Err(bad());
    }
    let parts: Vec<&str> = hms.split(':').collect();
    match parts.as_slice() {
        [h, m, s] if number(h, 999, 1..=3) && number(m, 59, 2..=2) && number(s, 59, 2..=2) => {
            Ok(())
        }
        _ => Err(bad()),
    }
}

fn check_partition(p: &str) -> std::result::Result<(), SlurmError> {
    let ok = !p.is_empty()
        && p.bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.' | b','));
    if ok {
        Ok(())
    } else {
        Err(SlurmError::Partition(p.to_string()))
    }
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
}

impl SlurmRequest {
    /// Every value given for the scripts is one line.
    fn check_lines(&self) -> std::result::Result<(), SlurmError> {
        let named = [
            ("--study", Some(&self.study)),
            ("--bird", self.bird.as_ref()),
            ("--partition", self.partition.as_ref()),
            ("--time", self.time.as_ref()),
            ("--account", self.account.as_ref()),
            ("--qos", self.qos.as_ref()),
            ("--mem", self.mem.as_ref()),
            ("--constraint", self.constraint.as_ref()),
        ];
        for (what, value) in named {
            if let Some(v) = value {
                check_line(what, v)?;
            }
        }
        for line in &self.setup {
            check_line("--setup", line)?;
        }
        for set in &self.sets {
            check_line("--set", set)?;
        }
        Ok(())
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

/// Single-quote `text` for a POSIX shell.
pub fn sh_quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// Quote one argument of an `#SBATCH` line as sbatch reads it (not a
/// shell): in double quotes, with `\\` and `"` escaped by a backslash, so
/// spaces, `#` and quotes stay in the argument.
pub fn sbatch_quote(text: &str) -> String {
    format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\""))
}

/// An `#SBATCH` option line: the option's name bare when it is plain
/// (`--gres`, `-C`), then its value quoted — after `=` (`--gres=gpu:1`) or
/// as a separate argument (`-C x`); anything else is quoted whole.
fn sbatch_line(option: &str) -> String {
    let plain = |name: &str| {
        name.starts_with('-')
            && name
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
    };
    if let Some((name, value)) = option.split_once('=').filter(|(n, _)| plain(n)) {
        return format!("#SBATCH {name}={}", sbatch_quote(value));
    }
    if let Some((name, value)) = option.split_once(' ').filter(|(n, _)| plain(n)) {
        return format!("#SBATCH {name} {}", sbatch_quote(value.trim_start()));
    }
    if plain(option) {
        return format!("#SBATCH {option}");
    }
    format!("#SBATCH {}", sbatch_quote(option))
}

/// A directory for sbatch's `--output`, whose `%` starts a pattern (`%a`
/// is the task): a literal `%` is written `%%`.
fn sbatch_file_name(path: &Path) -> String {
    path_str(path).replace('%', "%%")
}

fn path_str(p: &Path) -> String {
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

    fn shard_name(&self, index: &str) -> String {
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

    /// The `#SBATCH` lines, `set -euo pipefail`, the `--setup` lines and
    /// the variables both scripts use. The study in the comment cannot end
    /// the comment: it holds no newline ([`check_line`]).
    fn header(&self, job: &str, log: &str, extra: &[String]) -> String {
        let mut lines = vec![
            "#!/bin/bash".to_string(),
            format!(
                "# Written by `wingbeat slurm` for study {}; submit with `sbatch --parsable`.",
                self.study
            ),
            format!("#SBATCH --job-name=wingbeat-{job}"),
        ];
        lines.extend(extra.iter().cloned());
        lines.push(format!("#SBATCH --cpus-per-task={}", self.cpus_per_task));
        lines.push(format!(
            "#SBATCH --output={}",
            sbatch_quote(&format!("{}/{log}", sbatch_file_name(&self.log_dir())))
        ));
        lines.extend(self.options.iter().map(|o| sbatch_line(o)));
        lines.push("set -euo pipefail".into());
        if !self.setup.is_empty() {
            lines.push("# --setup: the environment wingbeat runs in".into());
            lines.extend(self.setup.iter().cloned());
        }
        lines.push(format!("WINGBEAT={}", sh_quote(&path_str(&self.exe))));
        lines.push(format!("STUDY={}", sh_quote(&self.study)));
        lines.push(format!(
            "THREADS=\"${{SLURM_CPUS_PER_TASK:-{}}}\"",
            self.cpus_per_task
        ));
        lines.join("\n") + "\n"
    }

    /// The job-array script: task `I` runs shard `I/N` into its session, or
    /// resumes that session when it exists (a requeued task).
    pub fn array_script(&self) -> String {
        let sets: String = self
            .sets
            .iter()
            .map(|s| format!(" --set {}", sh_quote(s)))
            .collect();
        // DIR/BASE-shard, the task id, ofN: quoted apart so only the id expands.
        let marker = "\u{0}";
        let name = self.shard_name(marker);
        let (before, after) = name
            .split_once(marker)
            .expect("the shard name holds the index");
        let session = format!(
            "{}\"${{SLURM_ARRAY_TASK_ID}}\"{}",
            sh_quote(&format!("{}/{before}", path_str(&self.dir))),
            sh_quote(after)
        );
        let array = format!("#SBATCH --array=0-{}", self.shards - 1);
        self.header("shards", "shard-%a.out", &[array])
            + &format!(
                "SESSION={session}\n\
                 if [ -f \"$SESSION/manifest.json\" ]; then\n  \
                 exec \"$WINGBEAT\" run \"$STUDY\" --resume --session \"$SESSION\" --threads \"$THREADS\"\n\
                 fi\n\
                 exec \"$WINGBEAT\" run \"$STUDY\"{sets} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" \
                 --session \"$SESSION\" --threads \"$THREADS\"\n",
                n = self.shards
            )
    }

    /// The merge script: merges every shard session into the merged session
    /// (or resumes the merged session when it exists).
    pub fn merge_script(&self) -> String {
        let shards: String = (0..self.shards)
            .map(|i| format!(" {}", sh_quote(&path_str(&self.shard_session(i)))))
            .collect();
        let out = sh_quote(&path_str(&self.merged_session()));
        self.header("merge", "merge.out", &[])
            + &format!(
                "OUT={out}\n\
                 if [ -f \"$OUT/manifest.json\" ]; then\n  \
                 exec \"$WINGBEAT\" run \"$STUDY\" --resume --session \"$OUT\" --threads \"$THREADS\"\n\
                 fi\n\
                 exec \"$WINGBEAT\" merge \"$OUT\"{shards} --threads \"$THREADS\"\n"
            )
    }

    /// Writes both scripts (and creates the log directory).
    pub fn write_scripts(&self) -> Result<()> {
        let logs = self.log_dir();
        std::fs::create_dir_all(&logs)
            .map_err(|e| JobError::System(format!("cannot create {}: {e}", logs.display())))?;
        for (path, text) in [
            (self.array_script_path(), self.array_script()),
            (self.merge_script_path(), self.merge_script()),
        ] {
            write_atomic(&path, text.as_bytes())?;
        }
        Ok(())
    }

    /// Submits the array, then the merge after it: their job ids.
    pub fn submit(&self) -> Result<(String, String)> {
        let array = sbatch(&[self.array_script_path().display().to_string()])?;
        let merge = sbatch(&[
            format!("--dependency=afterok:{array}"),
            self.merge_script_path().display().to_string(),
        ])?;
        Ok((array, merge))
    }

    /// The shell commands that submit both jobs, the merge after the array.
    pub fn submit_commands(&self) -> Vec<String> {
        vec![
            format!(
                "ARRAY=$(sbatch --parsable {})",
                sh_quote(&path_str(&self.array_script_path()))
            ),
            format!(
                "sbatch --parsable --dependency=afterok:${{ARRAY%%;*}} {}",
                sh_quote(&path_str(&self.merge_script_path()))
            ),
        ]
    }
}

/// Runs `sbatch --parsable ARGS…` and returns the job id it prints
/// (`ID` or `ID;CLUSTER`).
fn sbatch(args: &[String]) -> Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(|e| {
            JobError::System(format!(
                "cannot run sbatch ({e}); is SLURM installed and on the PATH?"
            ))
        })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(JobError::System(format!(
            "sbatch {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    parse_job_id(&stdout)
        .ok_or_else(|| JobError::System(format!("sbatch printed no job id: {:?}", stdout.trim())))
}

/// The job id in `sbatch --parsable` output: `ID` or `ID;CLUSTER`.
pub fn parse_job_id(stdout: &str) -> Option<String> {
    let id = stdout.trim().split(';').next()?.trim();
    (!id.is_empty() && id.bytes().all(|b| b.is_ascii_digit())).then(|| id.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_limits() {
        for ok in ["02:00:00", "0:05:00", "1-12:00:00", "100:00:00"] {
            assert!(check_time(ok).is_ok(), "{ok}");
        }
        for bad in [
            "2:00",
            "01:60:00",
            "01:00:5",
            "x",
            "1-2-03:00:00",
            "",
            "01:00:00:00",
        ] {
            let e = check_time(bad).unwrap_err().to_string();
            assert!(e.contains("--time") && e.contains("HH:MM:SS"), "{e}");
        }
    }

    #[test]
    fn job_ids_from_parsable_output() {
        assert_eq!(parse_job_id("1234\n").as_deref(), Some("1234"));
        assert_eq!(parse_job_id("1234;cluster\n").as_deref(), Some("1234"));
        assert_eq!(parse_job_id("Submitted batch job 1"), None);
    }

    #[test]
    fn sbatch_option_lines_keep_each_value_one_argument() {
        assert_eq!(sbatch_line("--gres=gpu:1"), "#SBATCH --gres=\"gpu:1\"");
        assert_eq!(sbatch_line("-C x y"), "#SBATCH -C \"x y\"");
        assert_eq!(sbatch_line("--exclusive"), "#SBATCH --exclusive");
        assert_eq!(sbatch_line("--a\"b"), "#SBATCH \"--a\\\"b\"");
        assert_eq!(sbatch_quote(r"a\b"), r#""a\\b""#);
    }

    #[test]
    fn quoting_survives_single_quotes() {
        assert_eq!(sh_quote("a b"), "'a b'");
        assert_eq!(sh_quote("it's"), r"'it'\''s'");
    }
}
