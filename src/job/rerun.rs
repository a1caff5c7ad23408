//! `wingbeat rerun` (docs/formats.md#rerun): a run repeated from its
//! provenance record alone, and whether its numbers agree with the run
//! recorded.
//!
//! The record comes from a session (its results, or its manifest before
//! them), a results document, a JSON export (its `info`), or any export's
//! `FILE.meta.json` sidecar (given the sidecar or the file beside it). The
//! rerun flies the recorded birds — every parameter by value — and runs the
//! recorded study, so a bird or study file that changed or was deleted
//! since does not change it; it says so ([`Rerun::warnings`]). The new
//! session records `rerun_of`. The results are compared number by number
//! with the recorded run's ([`Agreement`]): with the same program they
//! must be identical, at any thread count.

use std::path::Path;

use serde::Serialize;
use serde_json::Value;

use super::control::Observer;
use super::error::{JobError, Result};
use super::plan::{Outcome, Plan};
use super::record::{self, Origin};
use crate::export::document::sidecar_path;
use crate::preset::bird::BirdSource;
use crate::preset::provenance::{ProgramInfo, Provenance};
use crate::preset::source::{sha256_hex, PresetSource};
use crate::session::{self, names, NewSession, Override, Session};
use crate::study::results::StudyResults;

/// What `wingbeat rerun` is asked for.
#[derive(Debug, Clone, Default)]
pub struct RerunRequest {
    /// Where the record is: a session (path or id), a results document, a
    /// JSON export, or an export file or its sidecar.
    pub source: String,
    /// `--session`: the directory of the new session.
    pub session: Option<String>,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
}

/// A record found, and the results of the run it records when they can be
/// read (to compare with).
#[derive(Debug, Clone)]
pub struct Recorded {
    /// The record.
    pub record: Provenance,
    /// The recorded run's results, or why there are none to compare with.
    pub results: std::result::Result<StudyResults, String>,
}

/// How the rerun's numbers compare with the recorded run's.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Agreement {
    /// Every value of the results document is the same, every number bit
    /// for bit (the session id and the record's run and program aside).
    Identical {
        /// Numbers compared.
        numbers: usize,
    },
    /// Some values differ.
    Different {
        /// Numbers compared.
        numbers: usize,
        /// Values that differ (numbers, strings, missing entries).
        differing: usize,
        /// Largest |rerun − recorded| / max(|recorded|, 1e-300) over the
        /// differing numbers.
        max_relative_difference: f64,
        /// JSON path of the first difference (`points[0].solutions[1].power_w`).
        first: String,
    },
    /// Nothing to compare with.
    NotCompared {
        /// Why.
        reason: String,
    },
}

/// What a rerun did.
#[derive(Debug)]
pub struct Rerun {
    /// The new session.
    pub session: Session,
    /// The session the record belongs to (its id), or the source given.
    pub rerun_of: String,
    /// The record run again.
    pub record: Provenance,
    /// Why the recorded program may not be this one, if it may not.
    pub program_differs: Option<String>,
    /// Inputs that changed on disk since the run (the rerun did not use them).
    pub warnings: Vec<String>,
    /// The rerun's results.
    pub results: StudyResults,
    /// How they compare with the recorded ones.
    pub agreement: Agreement,
}

/// Runs `request`: the record found, run again into a new session, the
/// results compared.
pub fn rerun(request: &RerunRequest, observer: &dyn Observer) -> Result<Rerun> {
    let root = session::sessions_root()?;
    let recorded = find(&root, &request.source)?;
    let record = recorded.record;
    let inputs = record.inputs.clone();
    let study = inputs.study().ok_or(JobError::NothingToRerun)?;
    let rerun_of = record
        .run
        .session
        .clone()
        .unwrap_or_else(|| request.source.clone());
    let warnings = changed_inputs(&record);
    let new = NewSession {
        overrides: inputs
            .sets
            .iter()
            .map(|s| match s.split_once('=') {
                Some((key, value)) => Override::new(key, value),
                None => Override::new(s, ""),
            })
            .collect(),
        ..NewSession::new(study.name().to_string(), study.bird().to_string())
    };
    let session = match &request.session {
        Some(dir) => Session::create_in(Path::new(dir), &new),
        None => Session::create(&root, &new),
    }?;
    let origin = Origin {
        rerun_of: Some(rerun_of.clone()),
        merged_from: Vec::new(),
    };
    record::created(&session, &inputs, request.threads, origin)?;
    let plan = Plan::run_in(session.clone(), inputs, request.threads)?;
    let results = match plan.execute(observer)? {
        Outcome::Results(results) => *results,
        _ => return Err(JobError::NothingToRerun),
    };
    let agreement = match &recorded.results {
        Ok(before) => compare(before, &results),
        Err(reason) => Agreement::NotCompared {
            reason: reason.clone(),
        },
    };
    Ok(Rerun {
        session,
        rerun_of,
        program_differs: ProgramInfo::current().differs_from(&record.program),
        record,
        warnings,
        results,
        agreement,
    })
}

fn no_record(source: &str, why: impl Into<String>) -> JobError {
    JobError::NoRecord {
        given: source.to_string(),
        why: why.into(),
    }
}

/// The record `source` names, and the recorded results when readable.
pub fn find(root: &Path, source: &str) -> Result<Recorded> {
    let path = Path::new(source);
    if !path.is_file() {
        let session = Session::open(root, source).map_err(JobError::Named)?;
        return of_session(&session, source);
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| no_record(source, format!("cannot read it: {e}")))?;
    let document: Value = match serde_json::from_str(&text) {
        Ok(value @ Value::Object(_)) => value,
        // A CSV, VTK or the field's bare array: the sidecar beside it.
        _ => return of_sidecar(root, source, &sidecar_path(path)),
    };
    if document.get("points").is_some() && document.get("provenance").is_some() {
        let results: StudyResults = serde_json::from_value(document)
            .map_err(|e| no_record(source, format!("not a results document: {e}")))?;
        let record = Provenance::of_results(&results)
            .ok_or_else(|| no_record(source, "its provenance record does not read"))?;
        return Ok(Recorded {
            record,
            results: Ok(results),
        });
    }
    let record = document
        .get("provenance")
        .or_else(|| document.get("info").and_then(|i| i.get("provenance")));
    match Provenance::from_value(record) {
        Some(record) => Ok(Recorded {
            results: recorded_results(root, &record),
            record,
        }),
        None if path.extension().is_some_and(|e| e == "json") => {
            of_sidecar(root, source, &sidecar_path(path))
        }
        None => Err(no_record(source, "it holds no provenance record")),
    }
}

fn of_session(session: &Session, source: &str) -> Result<Recorded> {
    if session.result_path(names::RESULTS)?.is_file() {
        let results: StudyResults = session.read_result(names::RESULTS)?;
        if let Some(record) = Provenance::of_results(&results) {
            return Ok(Recorded {
                record,
                results: Ok(results),
            });
        }
    }
    let record = Provenance::of_manifest(&session.manifest()?).ok_or_else(|| {
        no_record(
            source,
            "the session has no provenance record (written before wingbeat recorded one)",
        )
    })?;
    Ok(Recorded {
        record,
        results: Err(format!("session {} has no results yet", session.id())),
    })
}

fn of_sidecar(root: &Path, source: &str, sidecar: &Path) -> Result<Recorded> {
    let text = std::fs::read_to_string(sidecar).map_err(|e| {
        no_record(
            source,
            format!(
                "it is no JSON document with a record, and its sidecar {} does not read: {e}",
                sidecar.display()
            ),
        )
    })?;
    let value: Value = serde_json::from_str(&text)
        .map_err(|e| no_record(source, format!("{}: {e}", sidecar.display())))?;
    let record = Provenance::from_value(value.get("info").and_then(|i| i.get("provenance")))
        .ok_or_else(|| {
            no_record(
                source,
                format!("{} holds no provenance record", sidecar.display()),
            )
        })?;
    Ok(Recorded {
        results: recorded_results(root, &record),
        record,
    })
}

/// The results of the session `record` names, if it is still there and
/// still holds the run of these inputs.
fn recorded_results(root: &Path, record: &Provenance) -> std::result::Result<StudyResults, String> {
    let id = record
        .run
        .session
        .as_deref()
        .ok_or("the record names no session")?;
    let missing = |why: String| format!("the recorded session {id} {why}");
    let session = Session::open(root, id).map_err(|e| missing(format!("is not here ({e})")))?;
    let results: StudyResults = session
        .read_result(names::RESULTS)
        .map_err(|e| missing(format!("has no results ({e})")))?;
    match Provenance::of_results(&results) {
        Some(theirs) if theirs.inputs == record.inputs => Ok(results),
        _ => Err(missing("holds another run".into())),
    }
}

/// The recorded files (birds, the study) that changed or are gone since
/// the run, in words.
fn changed_inputs(record: &Provenance) -> Vec<String> {
    let mut files: Vec<(&str, &PresetSource)> = Vec::new();
    for bird in record.inputs.birds() {
        if let BirdSource::Preset(source) = &bird.source {
            files.push(("bird", source));
        }
    }
    if let Some(source) = &record.inputs.study_source {
        files.push(("study", source));
    }
    let mut warnings = Vec::new();
    for (what, source) in files {
        let PresetSource::File { path, sha256 } = source else {
            continue;
        };
        let used = if what == "bird" {
            "its recorded parameters"
        } else {
            "the recorded study"
        };
        match std::fs::read(path) {
            Err(_) => warnings.push(format!(
                "the {what} file {path} is gone; the rerun uses {used}"
            )),
            Ok(bytes) if sha256_hex(&bytes) != *sha256 => warnings.push(format!(
                "the {what} file {path} changed since the run (sha256 {} now, {} then); the \
                 rerun uses {used}",
                &sha256_hex(&bytes)[..12],
                sha256.get(..12).unwrap_or(sha256)
            )),
            Ok(_) => {}
        }
    }
    warnings
}

/// The results of two runs compared value by value, without what differs
/// between sessions (the id, the record's run and program).
pub fn compare(before: &StudyResults, after: &StudyResults) -> Agreement {
    let comparable = |r: &StudyResults| {
        let mut value = serde_json::to_value(r).unwrap_or(Value::Null);
        if let Value::Object(map) = &mut value {
            map.remove("session");
            map.remove("provenance");
        }
        value
    };
    let mut diff = Diff::default();
    diff.walk("", &comparable(before), &comparable(after));
    match diff.first {
        None => Agreement::Identical {
            numbers: diff.numbers,
        },
        Some(first) => Agreement::Different {
            numbers: diff.numbers,
            differing: diff.differing,
            max_relative_difference: diff.max_relative,
            first,
        },
    }
}

#[derive(Default)]
struct Diff {
    numbers: usize,
    differing: usize,
    max_relative: f64,
    first: Option<String>,
}

impl Diff {
    fn differs(&mut self, path: &str) {
        self.differing += 1;
        if self.first.is_none() {
            self.first = Some(path.trim_start_matches('.').to_string());
        }
    }

    fn walk(&mut self, path: &str, a: &Value, b: &Value) {
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => {
                for (key, value) in x {
                    let at = format!("{path}.{key}");
                    match y.get(key) {
                        Some(other) => self.walk(&at, value, other),
                        None => self.differs(&at),
                    }
                }
                for key in y.keys().filter(|k| !x.contains_key(*k)) {
                    self.differs(&format!("{path}.{key}"));
                }
            }
            (Value::Array(x), Value::Array(y)) => {
                for (i, (u, v)) in x.iter().zip(y).enumerate() {
                    self.walk(&format!("{path}[{i}]"), u, v);
                }
                if x.len() != y.len() {
                    self.differs(&format!("{path}[{}]", x.len().min(y.len())));
                }
            }
            (Value::Number(x), Value::Number(y)) => {
                self.numbers += 1;
                let (u, v) = (x.as_f64().unwrap_or(0.0), y.as_f64().unwrap_or(0.0));
                if x != y {
                    self.differs(path);
                    let relative = (v - u).abs() / u.abs().max(1e-300);
                    self.max_relative = self.max_relative.max(relative);
                }
            }
            _ if a == b => {}
            _ => self.differs(path),
        }
    }
}
