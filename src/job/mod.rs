//! The run layer (floor 7 of `docs/architecture.md`): between the front
//! ends (`cli`, `tui`) and the studies (`study`) and sessions (`session`).
//!
//! A request — a study preset, its overrides and what to do with them — is
//! resolved once into a plan ([`RunRequest::plan`]: the session created or
//! opened, the study built, every argument checked), then carried out by one
//! dispatch ([`Plan::execute`]) to the kind of job: an optimisation, a scan,
//! a wake study or one shard of a search. Around the study the layer owns
//! the session's side of a run: progress with a heartbeat, checkpoints, the
//! cancel flag and its signal handlers, the finishing states, the stored
//! time histories; and the jobs that are not one study: merging shards,
//! SLURM job arrays, detached workers and the command lines the workbench
//! starts them with.
//!
//! | module | what |
//! |---|---|
//! | [`plan`] | `wingbeat run`'s request → plan → one dispatch |
//! | [`optimise`], [`scan`], [`wake`], [`shard`] | each kind of job into its session |
//! | [`merge`] | shard sessions → one merged session |
//! | [`slurm`] | a sharded study as a SLURM job array and its merge job |
//! | [`launch`] | detached workers, the workbench's command lines, cancel |
//! | [`control`] | cancel flag, threads, progress, checkpoints, [`Observer`] |
//! | [`finish`] | finished / cancelled / failed, placeholder settings |
//! | [`record`] | the provenance record in the session |
//! | [`rerun`] | `wingbeat rerun`: a run repeated from its record, compared |
//! | [`histories`] | stored time histories of every solution |
//! | [`error`] | [`JobError`] |
//!
//! Errors are typed ([`JobError`], [`merge::MergeError`],
//! [`slurm::SlurmError`]) and keep the errors of the floors below as they
//! are; `cli::error` maps them all to exit codes.

pub mod control;
pub mod cost;
pub mod error;
pub mod finish;
pub mod histories;
pub mod launch;
pub mod merge;
pub mod optimise;
pub mod plan;
pub mod record;
pub mod rerun;
pub mod scan;
pub mod shard;
pub mod slurm;
pub mod wake;

pub use control::{Observer, Unobserved};
pub use error::{JobError, Result};
pub use plan::{run, Outcome, Plan, RunRequest};
