//! `wingbeat slurm STUDY --shards N`: write the `sbatch` scripts that run a
//! study as a SLURM job array (one shard per task, `run --shard I/N`) plus a
//! merge job that depends on the whole array (`--dependency=afterok`), and
//! print the commands that submit them — or, with `--submit`, submit both.

use clap::Args;
use std::path::{Path, PathBuf};
use std::process::Command;

use super::error::{CliError, CliResult};
use super::output::print_json;
use super::run::{build_any, session_error, AnyStudy};
use super::slurm_script::ArrayPlan;
use crate::preset;
use crate::session::{self, write_atomic};
use crate::study::run::search_units;
use crate::study::shard::MAX_SHARDS;

/// Arguments of `wingbeat slurm`.
#[derive(Debug, Args, Clone)]
pub struct SlurmArgs {
    /// Study preset name (see `wingbeat presets`) or a study TOML file.
    pub study: String,
    /// Bird: preset name, TOML file or `mass:KG` (same as `--set bird=…`).
    #[arg(long)]
    pub bird: Option<String>,
    /// Override a study setting, e.g. `--set speeds=0:24:4`; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Number of shards = array tasks (1 ≤ N ≤ the study's search units).
    #[arg(long, value_name = "N")]
    pub shards: usize,
    /// SLURM partition of both jobs.
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each job, HH:MM:SS or D-HH:MM:SS.
    #[arg(long, value_name = "HH:MM:SS")]
    pub time: Option<String>,
    /// CPUs of each array task and of the merge job (1–1024).
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Directory for the shard and merged sessions, on a filesystem the
    /// compute nodes share (default: the sessions directory).
    #[arg(long, value_name = "DIR")]
    pub dir: Option<String>,
    /// Submit both jobs with `sbatch` instead of printing the commands.
    #[arg(long)]
    pub submit: bool,
    /// Print one JSON document (scripts, sessions, job ids).
    #[arg(long)]
    pub json: bool,
}

/// Check a SLURM time limit: `HH:MM:SS` or `D-HH:MM:SS`, minutes and seconds 00–59.
pub fn check_time(text: &str) -> Result<(), String> {
    let bad = || {
        format!(
            "--time {text:?}: expected HH:MM:SS or D-HH:MM:SS (hours 0–999, minutes and \
             seconds 00–59, days 0–365), e.g. --time 02:00:00"
        )
    };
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

fn check_partition(p: &str) -> CliResult {
    let ok = !p.is_empty()
        && p.bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.' | b','));
    if ok {
        Ok(())
    } else {
        Err(CliError::BadInput(format!(
            "--partition {p:?}: a partition name has only letters, digits, `_`, `-`, `.` and \
             `,` (see `sinfo`)"
        )))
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

fn session_dir(dir: Option<&str>) -> CliResult<PathBuf> {
    let dir = match dir {
        Some(d) => PathBuf::from(d),
        None => session::sessions_root().map_err(session_error)?,
    };
    std::fs::create_dir_all(&dir).map_err(|e| {
        CliError::BadInput(format!("--dir {}: cannot create it: {e}", dir.display()))
    })?;
    let dir = std::fs::canonicalize(&dir)
        .map_err(|e| CliError::BadInput(format!("--dir {}: {e}", dir.display())))?;
    if dir.display().to_string().contains(['"', '$', '`', '\\']) {
        return Err(CliError::BadInput(format!(
            "--dir {}: the path must not contain `\"`, `$`, a backquote or `\\` (it goes into shell scripts)",
            dir.display()
        )));
    }
    Ok(dir)
}

/// Build the plan after checking every argument (exit 2 on bad input).
fn plan(args: &SlurmArgs) -> CliResult<ArrayPlan> {
    if let Some(t) = &args.time {
        check_time(t).map_err(CliError::BadInput)?;
    }
    if let Some(p) = &args.partition {
        check_partition(p)?;
    }
    if !(1..=1024).contains(&args.cpus_per_task) {
        return Err(CliError::BadInput(format!(
            "--cpus-per-task {} is out of range (allowed: 1 ≤ --cpus-per-task ≤ 1024)",
            args.cpus_per_task
        )));
    }
    let study = absolute_if_file(&args.study);
    let bird = args.bird.as_deref().map(absolute_if_file);
    let given: Vec<String> = args
        .set
        .iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) if k.trim() == "bird" => format!("bird={}", absolute_if_file(v.trim())),
            _ => s.clone(),
        })
        .collect();
    let (any, _) = build_any(&study, bird.as_deref(), &given)?;
    let AnyStudy::Optimise(spec) = any else {
        return Err(CliError::BadInput(format!(
            "`{}` is not an optimisation study; only optimisation studies (multi-start \
             searches) run as sharded SLURM arrays",
            args.study
        )));
    };
    preset::bird::load(&spec.bird)?;
    let units = search_units(&spec).len();
    let most = units.min(MAX_SHARDS);
    if !(1..=most).contains(&args.shards) {
        return Err(CliError::BadInput(format!(
            "--shards {}: out of range (allowed: 1 ≤ --shards ≤ {most}; this study has {units} \
             search units of up to 64 starts)",
            args.shards
        )));
    }
    let mut sets: Vec<String> = bird.iter().map(|b| format!("bird={b}")).collect();
    sets.extend(given);
    let exe = std::env::current_exe()
        .and_then(std::fs::canonicalize)
        .map_err(|e| CliError::Failure(format!("cannot find the wingbeat executable: {e}")))?;
    Ok(ArrayPlan {
        exe,
        study,
        sets,
        shards: args.shards,
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        dir: session_dir(args.dir.as_deref())?,
        base: session::fresh_session_id(&spec.name),
    })
}

fn write_scripts(plan: &ArrayPlan) -> CliResult {
    let logs = plan.log_dir();
    std::fs::create_dir_all(&logs)
        .map_err(|e| CliError::Failure(format!("cannot create {}: {e}", logs.display())))?;
    for (path, text) in [
        (plan.array_script_path(), plan.array_script()),
        (plan.merge_script_path(), plan.merge_script()),
    ] {
        write_atomic(&path, text.as_bytes()).map_err(session_error)?;
    }
    Ok(())
}

/// Run `sbatch --parsable ARGS…` and return the job id it prints
/// (`ID` or `ID;CLUSTER`).
fn sbatch(args: &[String]) -> CliResult<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(|e| {
            CliError::Failure(format!(
                "cannot run sbatch ({e}); is SLURM installed and on the PATH?"
            ))
        })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(CliError::Failure(format!(
            "sbatch {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    parse_job_id(&stdout)
        .ok_or_else(|| CliError::Failure(format!("sbatch printed no job id: {:?}", stdout.trim())))
}

/// The job id in `sbatch --parsable` output: `ID` or `ID;CLUSTER`.
pub fn parse_job_id(stdout: &str) -> Option<String> {
    let id = stdout.trim().split(';').next()?.trim();
    (!id.is_empty() && id.bytes().all(|b| b.is_ascii_digit())).then(|| id.to_string())
}

/// Run `wingbeat slurm`.
pub fn run(args: &SlurmArgs) -> CliResult {
    let plan = plan(args)?;
    write_scripts(&plan)?;
    let jobs = if args.submit {
        let array = sbatch(&[plan.array_script_path().display().to_string()])?;
        let merge = sbatch(&[
            format!("--dependency=afterok:{array}"),
            plan.merge_script_path().display().to_string(),
        ])?;
        Some((array, merge))
    } else {
        None
    };
    let merged = plan.merged_session();
    let shards: Vec<PathBuf> = (0..plan.shards).map(|i| plan.shard_session(i)).collect();
    if args.json {
        return print_json(&serde_json::json!({
            "session": plan.base,
            "array_script": plan.array_script_path(),
            "merge_script": plan.merge_script_path(),
            "log_dir": plan.log_dir(),
            "shard_sessions": shards,
            "merged_session": merged,
            "submit": plan.submit_commands(),
            "array_job": jobs.as_ref().map(|j| &j.0),
            "merge_job": jobs.as_ref().map(|j| &j.1),
        }));
    }
    println!("array script  {}", plan.array_script_path().display());
    println!("merge script  {}", plan.merge_script_path().display());
    println!(
        "sessions      {}-shard{{0..{}}}of{}  →  merged {}",
        merged.display(),
        plan.shards - 1,
        plan.shards,
        merged.display()
    );
    match &jobs {
        Some((array, merge)) => {
            println!(
                "submitted     array job {array} ({} tasks), merge job {merge} (after the array)",
                plan.shards
            );
        }
        None => {
            println!("submit with:");
            for c in plan.submit_commands() {
                println!("  {c}");
            }
        }
    }
    println!("watch with:   squeue --me    (or the workbench's Jobs tab)");
    println!("results:      wingbeat show {}", merged.display());
    Ok(())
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
            let e = check_time(bad).unwrap_err();
            assert!(e.contains("--time") && e.contains("HH:MM:SS"), "{e}");
        }
    }

    #[test]
    fn job_ids_from_parsable_output() {
        assert_eq!(parse_job_id("1234\n").as_deref(), Some("1234"));
        assert_eq!(parse_job_id("1234;cluster\n").as_deref(), Some("1234"));
        assert_eq!(parse_job_id("Submitted batch job 1"), None);
    }
}
