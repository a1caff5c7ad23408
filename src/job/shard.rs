//! One shard of a study's multi-start search into a session
//! (`wingbeat run STUDY --shard I/N`), for a merge to combine.
//!
//! A shard session holds only search checkpoints (`pPPP-cCCCC`); its
//! manifest records the shard, the unit keys it computes, the study and its
//! overrides and the program version, and `study.json`
//! ([`names::STUDY`]) holds the resolved study, so the merge can refuse
//! shards of different studies.

use std::collections::BTreeSet;

use super::control::{install_cancel_handlers, with_run_control, Observer};
use super::error::{JobError, Result};
use super::finish::study_stopped;
use super::record;
use crate::preset::provenance::Inputs;
use crate::session::{names, Session, ShardInfo, Status};
use crate::study::run::{run_search, SearchUnit};
use crate::study::shard::Shard;
use crate::study::spec::StudySpec;
use crate::study::AnyStudy;

/// What a finished shard did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardDone {
    /// The session id.
    pub session: String,
    /// The session directory.
    pub path: std::path::PathBuf,
    /// Which shard.
    pub shard: ShardInfo,
    /// The search units it computed, by key.
    pub units: Vec<String>,
    /// Mesh starts in them.
    pub starts: usize,
    /// What the session's manifest says.
    pub message: String,
}

/// Checks `--shard I/N` for `study` and lists the units that shard computes.
pub fn plan(study: &AnyStudy, text: &str) -> Result<(ShardInfo, Vec<String>)> {
    let shard = Shard::parse(text).map_err(JobError::Shard)?;
    let AnyStudy::Optimise(spec) = study else {
        return Err(JobError::NotShardable {
            study: study.name().to_string(),
        });
    };
    let units: Vec<String> = shard.units(spec).iter().map(SearchUnit::key).collect();
    Ok((info(shard), units))
}

/// The session layer's record of a shard.
fn info(shard: Shard) -> ShardInfo {
    ShardInfo {
        index: shard.index as u32,
        count: shard.count as u32,
    }
}

/// Runs (or resumes) the shard recorded in `session`, with the birds of `inputs`.
pub fn execute(
    session: &Session,
    study: &AnyStudy,
    inputs: &Inputs,
    shard: ShardInfo,
    threads: Option<usize>,
    observer: &dyn Observer,
) -> Result<ShardDone> {
    let AnyStudy::Optimise(spec) = study else {
        return Err(JobError::ShardOfNonOptimisation {
            session: session.id().to_string(),
            study: study.name().to_string(),
        });
    };
    install_cancel_handlers();
    let manifest = session.manifest()?;
    let keys: BTreeSet<String> = manifest.units.iter().cloned().collect();
    check_units(spec, shard, &manifest.units)?;
    session.write_result(names::STUDY, spec)?;
    let record = record::started(session, inputs, threads)?;
    let label = format!("{} shard {}/{}", spec.name, shard.index, shard.count);
    let resolve = |bird: &str| inputs.bird(bird);
    let outcome = with_run_control(session, inputs, &label, threads, observer, |control| {
        run_search(spec, &resolve, control, &keys)
    })?;
    let starts = outcome.map_err(|e| study_stopped(session, &spec.name, e))?;
    let message = format!(
        "shard {}/{}: {} search units, {starts} starts; combine the shards with `wingbeat merge`",
        shard.index,
        shard.count,
        keys.len()
    );
    record::ended(session, &record)?;
    session.mark_ended(Status::Finished, Some(message.clone()))?;
    Ok(ShardDone {
        session: session.id().to_string(),
        path: session.path().to_path_buf(),
        shard,
        units: manifest.units,
        starts,
        message,
    })
}

/// The units recorded in a shard's manifest must be the ones this program
/// assigns to that shard (they differ if the program's unit list changed).
fn check_units(spec: &StudySpec, shard: ShardInfo, recorded: &[String]) -> Result<()> {
    let expected: Vec<String> = Shard {
        index: shard.index as usize,
        count: shard.count as usize,
    }
    .units(spec)
    .iter()
    .map(SearchUnit::key)
    .collect();
    if expected == recorded {
        Ok(())
    } else {
        Err(JobError::ShardUnitsChanged {
            index: shard.index,
            count: shard.count,
        })
    }
}
