//! The studies of thesis chapter 5: the flight optimisation problem
//! ([`flight`]), the multi-start search ([`multistart`]), solution families
//! and envelopes ([`families`]), what to run ([`spec`], with its `--set`
//! keys parsed by [`parse`]), running it ([`run`], [`shard`]), what comes out
//! ([`results`], [`summary`], [`tables`], [`headline`]), recomputing a stored
//! solution ([`replay`]); the fixed-kinematics scans of chapter 4 and the
//! Appendix ([`scan`]); the wake studies ([`wake_study`]); a study of any
//! kind ([`AnyStudy`]); and their typed errors ([`error`]).
//!
//! Above `model`, `optimise` and `wake`, below `preset` (see
//! `docs/architecture.md`): it imports nothing from `preset`, `export` or
//! the run layer and front ends, does no I/O and prints nothing. Birds are
//! injected (a [`run::BirdResolver`] or a resolved bird), checkpoints too
//! ([`run::Checkpoints`]). Errors say whose fault they are
//! ([`error::ErrorKind`]), for the run layer to map to exit codes.

mod any;
mod assemble;
pub mod basin;
pub mod error;
pub mod families;
pub mod flight;
pub mod headline;
pub mod method;
pub mod multistart;
pub mod parse;
pub mod progress;
pub mod refine;
pub mod replay;
pub mod results;
pub mod run;
pub mod scan;
pub mod shard;
pub mod spec;
pub mod summary;
pub mod tables;
pub mod units;
pub mod validation;
pub mod wake_study;
mod warm;

pub use any::{AnyStudy, StudyKind};
