//! The session manifest: what was asked for, by which program, and how the
//! job is doing (`manifest.json`).

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::atomic::{read_json, write_json_atomic};
use super::error::{Result, SessionError};

/// Schema version written into new manifests.
///
/// Bump it when a change would make older programs misread the file;
/// adding optional fields does not need a bump.
pub const MANIFEST_SCHEMA_VERSION: u32 = 1;

/// Version of the program that creates manifests (from `Cargo.toml`).
pub const PROGRAM_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Lifecycle state of a session's job, serialised in lowercase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Created; no worker has started (or a worker is starting up).
    Pending,
    /// A worker is (or claims to be) computing.
    Running,
    /// The job completed and its results are written.
    Finished,
    /// The job stopped with an error (see [`Manifest::message`]).
    Failed,
    /// The user cancelled the job; it stopped cleanly.
    Cancelled,
    /// The worker died without recording an end (killed, crashed, host
    /// rebooted). Finished units are kept; the job can be resumed.
    Interrupted,
}

impl Status {
    /// Every status, in lifecycle order.
    pub const ALL: [Status; 6] = [
        Status::Pending,
        Status::Running,
        Status::Finished,
        Status::Failed,
        Status::Cancelled,
        Status::Interrupted,
    ];

    /// The lowercase name used on disk.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Pending => "pending",
            Status::Running => "running",
            Status::Finished => "finished",
            Status::Failed => "failed",
            Status::Cancelled => "cancelled",
            Status::Interrupted => "interrupted",
        }
    }

    /// True for `Pending` and `Running`: a worker may own the session.
    pub fn is_active(self) -> bool {
        matches!(self, Status::Pending | Status::Running)
    }

    /// True when the job can be started again without losing finished work
    /// (`Pending`, `Failed`, `Cancelled`, `Interrupted`).
    pub fn is_resumable(self) -> bool {
        matches!(
            self,
            Status::Pending | Status::Failed | Status::Cancelled | Status::Interrupted
        )
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One `key = value` override of the study or bird preset, in the order
/// the user gave them.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Override {
    /// Dotted parameter path, e.g. `wing.span`.
    pub key: String,
    /// The value as typed by the user.
    pub value: String,
}

impl Override {
    /// Builds an override from anything string-like.
    pub fn new(key: impl Into<String>, value: impl Into<String>) -> Self {
        Override {
            key: key.into(),
            value: value.into(),
        }
    }
}

/// Which part of a study a session computes: shard `index` of `count` of
/// its search units (`wingbeat run --shard I/N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ShardInfo {
    /// Zero-based index of this shard.
    pub index: u32,
    /// Total number of shards.
    pub count: u32,
}

/// Contents of `manifest.json`.
///
/// Unknown fields are ignored on read and optional fields default to
/// `None`, so adding fields is backwards compatible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Manifest {
    /// Layout version, see [`MANIFEST_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Session id: the directory name, `YYYYMMDD-HHMMSS-<study>-<hex4>`.
    pub id: String,
    /// Display name; may be changed with [`super::Session::rename`].
    pub name: String,
    /// Name of the study preset.
    pub study: String,
    /// Name of the bird preset.
    pub bird: String,
    /// Parameter overrides, in the order given.
    #[serde(default)]
    pub overrides: Vec<Override>,
    /// Version of the program that created the session.
    pub program_version: String,
    /// Recorded status (see [`super::effective_status`] for what to show).
    pub status: Status,
    /// Creation time, RFC 3339 UTC.
    pub created: String,
    /// Time of the last manifest update, RFC 3339 UTC.
    pub updated: String,
    /// When the current (or last) run started.
    #[serde(default)]
    pub started: Option<String>,
    /// When the last run ended (finished, failed or cancelled).
    #[serde(default)]
    pub finished: Option<String>,
    /// Process id of the worker that owns (or owned) the session.
    #[serde(default)]
    pub pid: Option<u32>,
    /// Start time of that process (Linux `/proc/PID/stat` field 22, clock
    /// ticks since boot), so a recycled pid is not mistaken for the job.
    #[serde(default)]
    pub pid_start_time: Option<u64>,
    /// Host name of the machine the worker runs on.
    #[serde(default)]
    pub host: Option<String>,
    /// Free-form message, e.g. the error of a failed job.
    #[serde(default)]
    pub message: Option<String>,
    /// Shard of the study computed here (`wingbeat run --shard I/N`).
    #[serde(default)]
    pub shard: Option<ShardInfo>,
    /// True when the results on disk cover only part of the study (a merge
    /// with `--allow-partial` that lacked units; see `missing_units`).
    #[serde(default)]
    pub partial: bool,
    /// A shard: the search units (checkpoint keys) it computes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub units: Vec<String>,
    /// A partial merge: the search units that no shard provided.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub missing_units: Vec<String>,
    /// A merged session: the shard sessions it was merged from (paths).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
    /// The provenance record of the session's run (docs/formats.md#provenance),
    /// written by the run layer when the session is created and updated at
    /// the start and end of the run. Kept as JSON: the session layer does
    /// not read it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<serde_json::Value>,
}

impl Manifest {
    /// Reads a manifest, refusing files from a newer schema.
    pub fn read(path: &Path) -> Result<Manifest> {
        let m: Manifest = read_json(path)?;
        if m.schema_version > MANIFEST_SCHEMA_VERSION {
            return Err(SessionError::NewerSchema {
                path: path.to_path_buf(),
                found: m.schema_version,
                supported: MANIFEST_SCHEMA_VERSION,
            });
        }
        Ok(m)
    }

    /// Writes the manifest atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_json_atomic(path, self)
    }

    /// The overrides as the `KEY=VALUE` arguments of `--set`, in order
    /// (what rebuilds the study this session ran).
    pub fn set_args(&self) -> Vec<String> {
        self.overrides
            .iter()
            .map(|o| format!("{}={}", o.key, o.value))
            .collect()
    }

    /// The overrides as `(key, value)` pairs, in order.
    pub fn override_pairs(&self) -> impl Iterator<Item = (&str, &str)> {
        self.overrides
            .iter()
            .map(|o| (o.key.as_str(), o.value.as_str()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::names::MANIFEST_FILE;

    fn sample() -> Manifest {
        Manifest {
            schema_version: MANIFEST_SCHEMA_VERSION,
            id: "20261213-201010-cruise-ab12".into(),
            name: "cruise test".into(),
            study: "cruise".into(),
            bird: "pigeon".into(),
            overrides: vec![Override::new("z.last", "1"), Override::new("a.first", "2")],
            program_version: PROGRAM_VERSION.into(),
            status: Status::Running,
            created: "2026-12-13T20:10:10Z".into(),
            updated: "2026-12-13T20:10:10Z".into(),
            started: None,
            finished: None,
            pid: Some(42),
            pid_start_time: None,
            host: None,
            message: None,
            shard: Some(ShardInfo { index: 0, count: 2 }),
            partial: false,
            units: vec!["p000-c0000".into()],
            missing_units: Vec::new(),
            merged_from: Vec::new(),
            provenance: None,
        }
    }

    #[test]
    fn status_serialises_lowercase() {
        for s in Status::ALL {
            let json = serde_json::to_string(&s).unwrap();
            assert_eq!(json, format!("\"{}\"", s.as_str()));
            assert_eq!(serde_json::from_str::<Status>(&json).unwrap(), s);
            assert_eq!(s.to_string(), s.as_str());
        }
    }

    #[test]
    fn round_trip_keeps_override_order() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(MANIFEST_FILE);
        let m = sample();
        m.write(&p).unwrap();
        let back = Manifest::read(&p).unwrap();
        assert_eq!(back, m);
        let keys: Vec<_> = back.override_pairs().map(|(k, _)| k).collect();
        assert_eq!(keys, ["z.last", "a.first"]);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains("\"status\": \"running\""), "{text}");
    }

    #[test]
    fn optional_fields_may_be_missing_and_unknown_ones_are_ignored() {
        let json = r#"{"schema_version":1,"id":"x","name":"x","study":"s","bird":"b",
            "program_version":"0.0.1","status":"pending","created":"1970-01-01T00:00:00Z",
            "updated":"1970-01-01T00:00:00Z","from_the_future":true}"#;
        let m: Manifest = serde_json::from_str(json).unwrap();
        assert_eq!(m.status, Status::Pending);
        assert!(m.overrides.is_empty() && m.pid.is_none() && !m.partial);
    }

    #[test]
    fn newer_schema_is_refused_with_advice() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(MANIFEST_FILE);
        let mut m = sample();
        m.schema_version = MANIFEST_SCHEMA_VERSION + 1;
        m.write(&p).unwrap();
        let err = Manifest::read(&p).unwrap_err().to_string();
        assert!(
            err.contains("upgrade wingbeat") && err.contains(MANIFEST_FILE),
            "{err}"
        );
    }
}
