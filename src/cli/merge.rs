//! `wingbeat merge OUT SHARD...`: combine the shard sessions of one study
//! (`wingbeat run --shard I/N`) into one normal session. What is merged,
//! and what is refused, is the run layer's ([`crate::job::merge`]).

use clap::Args;
use clap_complete::ArgValueCompleter;

use super::error::CliResult;
use super::progress::StderrObserver;
use super::run::output;
use crate::job::merge::{merge, MergeRequest};

/// Arguments of `wingbeat merge`.
#[derive(Debug, Args, Clone)]
pub struct MergeArgs {
    /// Directory of the merged session (created; must not exist or be empty).
    pub out: String,
    /// The shard sessions to merge (paths or ids), in any order.
    #[arg(required = true, value_name = "SHARD", add = ArgValueCompleter::new(super::complete::sessions))]
    pub shards: Vec<String>,
    /// Merge even if search units are missing: use the units the shards
    /// have, compute none of the others, and mark the session partial.
    #[arg(long)]
    pub allow_partial: bool,
    /// Print the results as one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
    /// Worker threads for the refinement (default: all cores), 1–1024.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Run `wingbeat merge`.
pub fn run(args: &MergeArgs) -> CliResult {
    let request = MergeRequest {
        out: args.out.clone(),
        shards: args.shards.clone(),
        allow_partial: args.allow_partial,
        threads: args.threads,
    };
    let results = merge(&request, &StderrObserver::default())?;
    output(&results, args.json)
}
