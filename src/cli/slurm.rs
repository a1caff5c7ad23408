//! `wingbeat slurm STUDY --shards N`: write the `sbatch` scripts that run a
//! study as a SLURM job array (one shard per task, `run --shard I/N`) plus a
//! merge job that depends on the whole array (`--dependency=afterok`), and
//! print the commands that submit them — or, with `--submit`, submit both.
//! The plan, the scripts and the submission are the run layer's
//! ([`crate::job::slurm`]).

use clap::Args;
use clap_complete::ArgValueCompleter;

use super::complete;
use std::path::PathBuf;

use super::error::CliResult;
use super::output::print_json;
use crate::job::slurm::SlurmRequest;

/// Arguments of `wingbeat slurm`.
#[derive(Debug, Args, Clone)]
pub struct SlurmArgs {
    /// Study preset name (see `wingbeat presets`) or a study TOML file.
    #[arg(add = ArgValueCompleter::new(complete::studies))]
    pub study: String,
    /// Bird: preset name, TOML file or `mass:KG` (same as `--set bird=…`).
    #[arg(long, add = ArgValueCompleter::new(complete::birds))]
    pub bird: Option<String>,
    /// Override a study setting, e.g. `--set speeds=0:24:4`; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE", add = ArgValueCompleter::new(complete::set_keys))]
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
    /// Account charged for both jobs (`#SBATCH --account`).
    #[arg(long, value_name = "ACCOUNT")]
    pub account: Option<String>,
    /// Quality of service of both jobs (`#SBATCH --qos`).
    #[arg(long, value_name = "QOS")]
    pub qos: Option<String>,
    /// Memory per node of both jobs, e.g. 4G (`#SBATCH --mem`).
    #[arg(long, value_name = "SIZE")]
    pub mem: Option<String>,
    /// Node features both jobs need (`#SBATCH --constraint`).
    #[arg(long, value_name = "FEATURES")]
    pub constraint: Option<String>,
    /// A further sbatch option for both jobs, e.g. --sbatch-arg=--gres=gpu:1; repeatable.
    #[arg(long = "sbatch-arg", value_name = "OPTION", allow_hyphen_values = true)]
    pub sbatch_arg: Vec<String>,
    /// A shell line run before wingbeat in both scripts, e.g. --setup 'module load rust'; repeatable.
    #[arg(long, value_name = "LINE", allow_hyphen_values = true)]
    pub setup: Vec<String>,
    /// Submit both jobs with `sbatch` instead of printing the commands.
    #[arg(long)]
    pub submit: bool,
    /// Print one JSON document (scripts, sessions, job ids).
    #[arg(long)]
    pub json: bool,
}

/// Run `wingbeat slurm`.
pub fn run(args: &SlurmArgs) -> CliResult {
    let plan = SlurmRequest {
        study: args.study.clone(),
        bird: args.bird.clone(),
        sets: args.set.clone(),
        shards: args.shards,
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        dir: args.dir.clone(),
        account: args.account.clone(),
        qos: args.qos.clone(),
        mem: args.mem.clone(),
        constraint: args.constraint.clone(),
        sbatch_args: args.sbatch_arg.clone(),
        setup: args.setup.clone(),
    }
    .plan()?;
    plan.write_scripts()?;
    let jobs = if args.submit {
        Some(plan.submit()?)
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
    outln!("array script  {}", plan.array_script_path().display())?;
    outln!("merge script  {}", plan.merge_script_path().display())?;
    outln!(
        "sessions      {}-shard{{0..{}}}of{}  →  merged {}",
        merged.display(),
        plan.shards - 1,
        plan.shards,
        merged.display()
    )?;
    match &jobs {
        Some((array, merge)) => {
            outln!(
                "submitted     array job {array} ({} tasks), merge job {merge} (after the array)",
                plan.shards
            )?;
        }
        None => {
            outln!("submit with:")?;
            for c in plan.submit_commands() {
                outln!("  {c}")?;
            }
        }
    }
    outln!("watch with:   squeue --me    (or the workbench's Jobs tab)")?;
    outln!("results:      wingbeat show {}", merged.display())?;
    Ok(())
}
