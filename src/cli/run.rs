//! `wingbeat run`: run a study preset headless into a session (docs/formats.md#results).
//! The flags become a [`RunRequest`]; the run layer resolves it into a plan
//! and runs it ([`crate::job::run`]); this prints what it ended with.

use clap::Args;
use clap_complete::ArgValueCompleter;

use super::complete;

use super::error::CliResult;
use super::output::print_json;
use super::progress::StderrObserver;
use crate::job::launch::Detached;
use crate::job::shard::ShardDone;
use crate::job::{Outcome, RunRequest};
use crate::session::{names, Session};
use crate::study::results::StudyResults;

/// Arguments of `wingbeat run`.
#[derive(Debug, Args, Clone)]
pub struct RunArgs {
    /// Study preset name (see `wingbeat presets`) or a study TOML file.
    #[arg(add = ArgValueCompleter::new(complete::studies))]
    pub study: String,
    /// Bird: preset name, TOML file or `mass:KG` (same as `--set bird=…`).
    #[arg(long, add = ArgValueCompleter::new(complete::birds))]
    pub bird: Option<String>,
    /// Override a study setting, e.g. `--set speeds=0:24:4`; repeatable. `--list-keys` lists the keys.
    #[arg(long = "set", value_name = "KEY=VALUE", add = ArgValueCompleter::new(complete::set_keys))]
    pub set: Vec<String>,
    /// Session directory (created; or, with --resume, the session to finish: path or id).
    #[arg(long)]
    pub session: Option<String>,
    /// Print the results as one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
    /// Worker threads (default: all cores), 1–1024.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Start the work in a background worker that survives the terminal, and return at once.
    #[arg(long)]
    pub detach: bool,
    /// Finish an interrupted session (given with --session) without redoing finished work.
    #[arg(long)]
    pub resume: bool,
    /// Wake studies: take the wingbeat from this session (path or id) instead of optimising.
    #[arg(long, add = ArgValueCompleter::new(complete::sessions))]
    pub from: Option<String>,
    /// Wake studies with --from: the solution id (default: the best of the first point).
    #[arg(long)]
    pub solution: Option<String>,
    /// Compute only shard I of N of the search (0 ≤ I < N), for `wingbeat merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// List the study's `--set` keys (meaning, unit, range, the study's value) and exit.
    #[arg(long)]
    pub list_keys: bool,
    /// Internal: this process is the detached worker.
    #[arg(long, hide = true)]
    pub worker: bool,
}

impl RunArgs {
    fn request(&self) -> RunRequest {
        RunRequest {
            study: self.study.clone(),
            bird: self.bird.clone(),
            sets: self.set.clone(),
            session: self.session.clone(),
            threads: self.threads,
            detach: self.detach,
            resume: self.resume,
            from: self.from.clone(),
            solution: self.solution.clone(),
            shard: self.shard.clone(),
            worker: self.worker,
        }
    }
}

/// Run `wingbeat run`.
pub fn run(args: &RunArgs) -> CliResult {
    if args.list_keys {
        return super::keys::list(&args.study, args.bird.as_deref(), &args.set, args.json);
    }
    match crate::job::run(&args.request(), &StderrObserver::default())? {
        Outcome::Results(results) => output(&results, args.json),
        Outcome::Shard(done) => shard_done(&done, args.json),
        Outcome::Detached(worker) => detached(&worker, args.json),
        Outcome::AlreadyFinished { session, shard } => {
            note!("session {} is already finished", session.id());
            if shard {
                return Ok(()); // a shard has no results of its own
            }
            print_results(&session, args.json)
        }
    }
}

fn shard_done(done: &ShardDone, json: bool) -> CliResult {
    if json {
        print_json(&serde_json::json!({
            "session": done.session,
            "path": done.path,
            "status": "finished",
            "shard": done.shard,
            "units": done.units,
            "starts": done.starts,
        }))
    } else {
        outln!("{}", done.session)?;
        note!("{}", done.message);
        Ok(())
    }
}

fn detached(worker: &Detached, json: bool) -> CliResult {
    if json {
        print_json(&serde_json::json!({
            "session": worker.session,
            "path": worker.path,
            "pid": worker.pid,
            "detached": true,
        }))
    } else {
        let log = worker.path.join(names::WORKER_LOG_FILE);
        outln!("{}", worker.session)?;
        note!(
            "started worker {} for session {} (log: {}); follow it with `wingbeat show {}`",
            worker.pid,
            worker.session,
            log.display(),
            worker.session
        );
        Ok(())
    }
}

fn print_results(session: &Session, json: bool) -> CliResult {
    let results: StudyResults = session.read_result(names::RESULTS)?;
    output(&results, json)
}

/// Prints the results: one JSON document, or the table of `wingbeat show`.
pub(super) fn output(results: &StudyResults, json: bool) -> CliResult {
    if json {
        let value = serde_json::to_value(results).map_err(|e| {
            super::error::CliError::Failure(format!("cannot serialise results: {e}"))
        })?;
        print_json(&value)
    } else {
        super::output::print_text(&super::show::results_text(
            results,
            super::tables::output_width(),
        ))?;
        Ok(())
    }
}
