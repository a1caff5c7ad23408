//! Listing the sessions under a root, for the TUI and the CLI.

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use super::error::Result;
use super::liveness::effective_status;
use super::manifest::{Manifest, ShardInfo, Status};
use super::names::{MANIFEST_FILE, PROGRESS_FILE};
use super::progress::Progress;
use super::store::session_ids;
use super::time::parse_rfc3339;

/// A directory without a manifest younger than this is assumed to be a
/// session being created right now, and is skipped silently.
const CREATION_GRACE: Duration = Duration::from_secs(10);

/// One line of the session list.
#[derive(Debug, Clone, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct SessionSummary {
    /// Session id (directory name).
    pub id: String,
    /// Display name.
    pub name: String,
    /// Study preset.
    pub study: String,
    /// Bird preset.
    pub bird: String,
    /// Creation time, RFC 3339 UTC.
    pub created: String,
    /// Status to show (see [`super::effective_status`]).
    pub status: Status,
    /// Status as recorded in the manifest.
    pub recorded_status: Status,
    /// The latest progress record, if any.
    pub progress: Option<Progress>,
    /// Why `progress.json` could not be read, if it exists but is broken.
    pub progress_error: Option<String>,
    /// The session directory.
    pub path: PathBuf,
    /// The shard of a study this session computes, if it is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardInfo>,
}

/// A directory under the root that is not listed, and why.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
pub struct SkippedSession {
    /// The directory.
    pub path: PathBuf,
    /// Human-readable reason (names the file and the problem).
    pub reason: String,
}

/// Result of [`list_sessions`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SessionListing {
    /// Readable sessions, newest first.
    pub sessions: Vec<SessionSummary>,
    /// Directories whose manifest is missing or does not parse.
    pub skipped: Vec<SkippedSession>,
}

/// Lists the sessions under `root` (as returned by
/// [`super::sessions_root`]), newest first, with the status they should be
/// shown with at this moment. A missing root gives an empty listing.
pub fn list_sessions(root: &Path) -> Result<SessionListing> {
    list_sessions_at(root, SystemTime::now())
}

/// [`list_sessions`] evaluated as of `now`.
pub fn list_sessions_at(root: &Path, now: SystemTime) -> Result<SessionListing> {
    let mut listing = SessionListing::default();
    for id in session_ids(root)? {
        let dir = root.join(&id);
        let manifest_path = dir.join(MANIFEST_FILE);
        if !manifest_path.exists() && recently_created(&dir, now) {
            continue;
        }
        let manifest = match Manifest::read(&manifest_path) {
            Ok(m) => m,
            Err(e) => {
                listing.skipped.push(SkippedSession {
                    path: dir,
                    reason: e.to_string(),
                });
                continue;
            }
        };
        let (progress, progress_error) = match Progress::read(&dir.join(PROGRESS_FILE)) {
            Ok(p) => (p, None),
            Err(e) => (None, Some(e.to_string())),
        };
        listing.sessions.push(SessionSummary {
            status: effective_status(&manifest, &progress, now),
            recorded_status: manifest.status,
            id,
            name: manifest.name,
            study: manifest.study,
            bird: manifest.bird,
            created: manifest.created,
            progress,
            progress_error,
            path: dir,
            shard: manifest.shard,
        });
    }
    // Newest first by creation time; the id (which starts with the
    // creation time) breaks ties and orders unparseable timestamps.
    listing.sessions.sort_by(|a, b| {
        let ta = parse_rfc3339(&a.created).ok();
        let tb = parse_rfc3339(&b.created).ok();
        tb.cmp(&ta).then_with(|| b.id.cmp(&a.id))
    });
    Ok(listing)
}

fn recently_created(dir: &Path, now: SystemTime) -> bool {
    dir.metadata()
        .and_then(|m| m.modified())
        .is_ok_and(|t| now.duration_since(t).unwrap_or(Duration::ZERO) < CREATION_GRACE)
}
