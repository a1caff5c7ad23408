//! The provenance record of a run (docs/formats.md#provenance): which
//! program ([`ProgramInfo`]: version, the git commit it was built from,
//! target, profile, the blade-element kernel that ran), which inputs
//! ([`Inputs`]: the study as asked for and where it came from, every
//! override, every bird with every parameter, the fully resolved study,
//! the numerics) and which run ([`RunInfo`]: session, threads, host,
//! times). One record, written into the results document, the manifest,
//! `show --json`, `eval --json` and every export.
//!
//! The inputs are enough to run the study again: a resume, a detached
//! worker and `wingbeat rerun` fly the recorded birds and run the recorded
//! study ([`Inputs::study`], [`Inputs::bird`]), never the files again.
//!
//! It sits in `preset` because the inputs are presets resolved (the bird
//! records are [`super::bird::BirdRecord`]); the floors below keep the
//! record as JSON (`StudyResults::provenance`, `Manifest::provenance`),
//! read back here ([`Provenance::of_results`], [`Provenance::of_manifest`]).
//!
//! This file holds the record and the run; the program is
//! `preset/provenance/program.rs`, the inputs `preset/provenance/inputs.rs`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::bird;
use crate::model::Bird;
use crate::session::Manifest;
use crate::study::error::BirdError;
use crate::study::results::StudyResults;

mod inputs;
mod program;

pub use inputs::{Inputs, Numerics, ResolvedStudy};
pub use program::{KernelInfo, ProgramInfo};

/// Version of the provenance record; bump on incompatible changes.
pub const PROVENANCE_SCHEMA_VERSION: u32 = 1;

/// What the commit is said to be when the build recorded none.
pub const UNKNOWN_COMMIT: &str = "unknown (not built from a git checkout)";

/// The provenance record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Provenance {
    /// [`PROVENANCE_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The program that ran.
    pub program: ProgramInfo,
    /// What it ran: enough to run it again.
    pub inputs: Inputs,
    /// Where and when.
    pub run: RunInfo,
}

/// Where and when a run ran.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct RunInfo {
    /// The session (its id), or `null` for `eval`.
    pub session: Option<String>,
    /// Worker threads.
    pub threads: usize,
    /// Host name of the machine.
    pub host: Option<String>,
    /// When it started (RFC 3339 UTC), `null` before.
    pub started: Option<String>,
    /// When it ended, `null` before.
    pub finished: Option<String>,
    /// `wingbeat rerun`: the session whose record this run repeats.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rerun_of: Option<String>,
    /// `wingbeat merge`: the shard sessions merged (paths).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
}

impl Provenance {
    /// The record of `inputs` run by this program in `run`.
    pub fn new(inputs: Inputs, run: RunInfo) -> Provenance {
        Provenance {
            schema_version: PROVENANCE_SCHEMA_VERSION,
            program: ProgramInfo::current(),
            inputs,
            run,
        }
    }

    /// The record as the JSON the lower floors keep.
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// Reads a record kept as JSON (`None` if absent or unreadable).
    pub fn from_value(value: Option<&serde_json::Value>) -> Option<Provenance> {
        value.and_then(|v| Provenance::deserialize(v).ok())
    }

    /// The record in a results document (sessions written before 0.2 have none).
    pub fn of_results(results: &StudyResults) -> Option<Provenance> {
        Provenance::from_value(results.provenance.as_ref())
    }

    /// The record in a manifest.
    pub fn of_manifest(manifest: &Manifest) -> Option<Provenance> {
        Provenance::from_value(manifest.provenance.as_ref())
    }
}

/// The bird resolver of a stored results document: its recorded birds, or
/// for a document without a record the presets by name (what exports and
/// the stored time histories replay solutions with).
pub fn bird_resolver(results: &StudyResults) -> impl Fn(&str) -> Result<Bird, BirdError> + Sync {
    let inputs = Provenance::of_results(results).map(|p| p.inputs);
    move |spec: &str| match &inputs {
        Some(inputs) => inputs.bird(spec),
        None => bird::resolve(spec),
    }
}
