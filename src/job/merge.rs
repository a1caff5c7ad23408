//! Combining the shard sessions of one study (`wingbeat run --shard I/N`)
//! into one normal session (`wingbeat merge OUT SHARD...`).
//!
//! The shards hold only search units. The merge copies every unit into OUT,
//! byte for byte, and then runs the same study runner as an unsharded run:
//! it loads every search unit from those checkpoints and computes only the
//! phases that need all of a point's units and its neighbours' minima —
//! refinement at full resolution and warm starts. So the merged results are
//! those of an unsharded run, and the merge job needs CPUs of its own.
//!
//! Refused (nothing written): sessions that are not shards, shards of
//! different studies, overrides, shard counts or program versions, a shard
//! still running, two copies of a unit that differ, and — unless
//! `allow_partial` — missing units. With `allow_partial` the merge uses the
//! units it has and computes none of the missing ones (they would take a
//! shard's time on the merge node); the session is marked `partial: true`
//! and lists `missing_units`, and its results are those of a study whose
//! mesh lacks those starts.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::control::{
    check_threads, install_cancel_handlers, with_run_control, Checkpoint, Observer,
};
pub use super::error::MergeError;
use super::error::{JobError, Result};
use super::finish::{finished, study_stopped};
use super::record::{self, Origin};
use crate::preset::provenance::{Inputs, Provenance};
use crate::session::{self, names, Manifest, NewSession, Session, PROGRAM_VERSION};
use crate::study::results::StudyResults;
use crate::study::run::{run_study_in, Scope};
use crate::study::shard::unit_owners;
use crate::study::spec::StudySpec;
use crate::study::AnyStudy;

/// What a merge is asked to do.
#[derive(Debug, Clone)]
pub struct MergeRequest {
    /// Directory of the merged session (created; must not exist or be empty).
    pub out: String,
    /// The shard sessions (paths or ids), in any order.
    pub shards: Vec<String>,
    /// Merge without the missing units, marking the session partial.
    pub allow_partial: bool,
    /// Worker threads for the refinement (default: all cores).
    pub threads: Option<usize>,
}

/// A shard session and its manifest.
struct ShardSession {
    session: Session,
    manifest: Manifest,
}

/// Where a unit's bytes came from.
struct UnitCopy {
    bytes: Vec<u8>,
    from: String,
}

fn open_shards(which: &[String]) -> Result<Vec<ShardSession>> {
    let root = session::sessions_root()?;
    which
        .iter()
        .map(|w| {
            let session = Session::open(&root, w)?;
            let manifest = session.manifest()?;
            let path = session.path().to_path_buf();
            if manifest.shard.is_none() {
                return Err(MergeError::NotAShard { path }.into());
            }
            if session.is_live()? {
                let pid = manifest.pid.unwrap_or(0);
                return Err(MergeError::Running { path, pid }.into());
            }
            Ok(ShardSession { session, manifest })
        })
        .collect()
}

/// Every shard must come from the same study, overrides, shard count and
/// program version — and this program's version, which does the refinement.
fn check_same_run(shards: &[ShardSession]) -> Result<()> {
    let first = &shards[0];
    let count = |m: &Manifest| m.shard.map(|s| s.count).unwrap_or(0);
    for other in &shards[1..] {
        let (a, b) = (&first.manifest, &other.manifest);
        let differs = |what: &'static str, first_value: String, other_value: String| {
            JobError::from(MergeError::DifferentRuns {
                what,
                first_value,
                first: first.session.path().to_path_buf(),
                other_value,
                other: other.session.path().to_path_buf(),
            })
        };
        if a.study != b.study {
            return Err(differs("the study", a.study.clone(), b.study.clone()));
        }
        if a.set_args() != b.set_args() {
            let show = |m: &Manifest| format!("[{}]", m.set_args().join(" "));
            return Err(differs("--set", show(a), show(b)));
        }
        if count(a) != count(b) {
            let n = |m: &Manifest| format!("N = {}", count(m));
            return Err(differs("the shard count", n(a), n(b)));
        }
        if a.program_version != b.program_version {
            let v = |m: &Manifest| m.program_version.clone();
            return Err(differs("the program version", v(a), v(b)));
        }
    }
    if first.manifest.program_version != PROGRAM_VERSION {
        return Err(MergeError::Version {
            made_by: first.manifest.program_version.clone(),
        }
        .into());
    }
    Ok(())
}

/// The study the shards ran and its inputs: as the first shard recorded
/// them (every shard must have recorded the same), or for shards without a
/// record resolved now; refused if a shard's stored study (`study.json`)
/// differs from it.
fn resolve_study(shards: &[ShardSession]) -> Result<(StudySpec, Inputs)> {
    let first = &shards[0].manifest;
    let recorded = |s: &ShardSession| Provenance::of_manifest(&s.manifest).map(|p| p.inputs);
    let inputs = match recorded(&shards[0]) {
        Some(inputs) => {
            if let Some(other) = shards[1..]
                .iter()
                .find(|s| recorded(s).as_ref() != Some(&inputs))
            {
                return Err(MergeError::DifferentRuns {
                    what: "the recorded inputs (study, birds, settings)",
                    first_value: shards[0].session.id().to_string(),
                    first: shards[0].session.path().to_path_buf(),
                    other_value: other.session.id().to_string(),
                    other: other.session.path().to_path_buf(),
                }
                .into());
            }
            inputs
        }
        None => {
            let (spec, _) = crate::preset::study::build(&first.study, None, &first.set_args())?;
            Inputs::resolve(&first.study, &first.overrides, &AnyStudy::Optimise(spec))?
        }
    };
    let Some(AnyStudy::Optimise(spec)) = inputs.study() else {
        return Err(MergeError::NotAShard {
            path: shards[0].session.path().to_path_buf(),
        }
        .into());
    };
    let resolved = serde_json::to_value(&spec)
        .map_err(|e| JobError::System(format!("cannot serialise the study: {e}")))?;
    for s in shards {
        let stored: Option<serde_json::Value> = s.session.read_result(names::STUDY).ok();
        if stored.is_some_and(|v| v != resolved) {
            return Err(MergeError::StudyChanged {
                path: s.session.path().to_path_buf(),
                study: first.study.clone(),
            }
            .into());
        }
    }
    Ok((spec, inputs))
}

/// Every unit the shards hold, keyed by checkpoint key. Identical copies of
/// a unit are tolerated; copies that differ, units the study does not have
/// and unreadable units are refused.
fn collect_units(
    shards: &[ShardSession],
    expected: &BTreeSet<String>,
) -> Result<BTreeMap<String, UnitCopy>> {
    let mut units: BTreeMap<String, UnitCopy> = BTreeMap::new();
    for s in shards {
        let from = s.session.path().display().to_string();
        for key in s.session.list_checkpoints()? {
            if !expected.contains(&key) {
                return Err(MergeError::ForeignUnit { from, key }.into());
            }
            let bytes = s.session.read_checkpoint_bytes(&key)?.unwrap_or_default();
            if serde_json::from_slice::<Checkpoint>(&bytes).is_err() {
                return Err(MergeError::Unreadable { from, key }.into());
            }
            match units.get(&key) {
                Some(seen) if seen.bytes != bytes => {
                    let first = seen.from.clone();
                    return Err(MergeError::UnitsDiffer {
                        key,
                        first,
                        other: from,
                    }
                    .into());
                }
                Some(_) => {}
                None => {
                    let from = from.clone();
                    units.insert(key, UnitCopy { bytes, from });
                }
            }
        }
    }
    Ok(units)
}

/// Merges the shards of `request` into a new session and refines it there:
/// the merged session and its results.
pub fn merge(request: &MergeRequest, observer: &dyn Observer) -> Result<StudyResults> {
    check_threads(request.threads)?;
    let shards = open_shards(&request.shards)?;
    check_same_run(&shards)?;
    let (spec, inputs) = resolve_study(&shards)?;
    let first = &shards[0].manifest;
    let count = first.shard.map(|s| s.count as usize).unwrap_or(1);
    let owners = unit_owners(&spec, count);
    let expected: BTreeSet<String> = owners.iter().map(|(k, _)| k.clone()).collect();
    let units = collect_units(&shards, &expected)?;
    let lacking: Vec<&(String, usize)> = owners
        .iter()
        .filter(|(k, _)| !units.contains_key(k))
        .collect();
    let missing: Vec<String> = lacking.iter().map(|(k, _)| k.clone()).collect();
    if !missing.is_empty() && !request.allow_partial {
        let shards: BTreeSet<String> = lacking
            .iter()
            .map(|(_, i)| format!("{i}/{count}"))
            .collect();
        return Err(MergeError::Missing {
            missing,
            total: expected.len(),
            shards: shards.into_iter().collect(),
            study: first.study.clone(),
        }
        .into());
    }
    let out = create_merged(&request.out, &shards, &units, &missing)?;
    let origin = Origin {
        rerun_of: None,
        merged_from: out.manifest()?.merged_from,
    };
    record::created(&out, &inputs, request.threads, origin)?;
    observer.note(&format!(
        "merging {} shard sessions ({} of {} search units) into {}; refining",
        shards.len(),
        units.len(),
        expected.len(),
        out.path().display()
    ));
    refine(
        &out,
        (&spec, &inputs),
        &units,
        missing.len(),
        request.threads,
        observer,
    )
}

/// The merged session with the shards' units copied in, recording where
/// they came from and what is missing.
fn create_merged(
    dir: &str,
    shards: &[ShardSession],
    units: &BTreeMap<String, UnitCopy>,
    missing: &[String],
) -> Result<Session> {
    let first = &shards[0].manifest;
    let new = NewSession {
        overrides: first.overrides.clone(),
        ..NewSession::new(first.study.clone(), first.bird.clone())
    };
    let out = Session::create_in(Path::new(dir), &new)?;
    out.update_manifest(|m| {
        m.merged_from = shards
            .iter()
            .map(|s| s.session.path().display().to_string())
            .collect();
        m.partial = !missing.is_empty();
        m.missing_units = missing.to_vec();
    })?;
    for (key, copy) in units {
        out.import_checkpoint(key, &copy.bytes)?;
    }
    Ok(out)
}

/// Refines and assembles the merged study (`spec` of `inputs`) in `out`
/// and writes its results.
fn refine(
    out: &Session,
    (spec, inputs): (&StudySpec, &Inputs),
    units: &BTreeMap<String, UnitCopy>,
    missing: usize,
    threads: Option<usize>,
    observer: &dyn Observer,
) -> Result<StudyResults> {
    install_cancel_handlers();
    let record = record::started(out, inputs, threads)?;
    let available: BTreeSet<String> = units.keys().cloned().collect();
    let scope = if missing == 0 {
        Scope::Whole
    } else {
        Scope::Only(&available)
    };
    let resolve = |bird: &str| inputs.bird(bird);
    let outcome = with_run_control(out, inputs, &spec.name, threads, observer, |control| {
        run_study_in(spec, &resolve, control, scope)
    })?;
    let mut results = outcome.map_err(|e| study_stopped(out, &spec.name, e))?;
    results.session = out.id().to_string();
    let message = match missing {
        0 => format!("merged from {} search units", units.len()),
        n => format!("partial: {n} search units missing (see missing_units)"),
    };
    finished(out, &mut results, &record, Some(message), Some(&resolve))?;
    Ok(results)
}
