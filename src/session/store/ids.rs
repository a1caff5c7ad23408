//! Session ids, `YYYYMMDD-HHMMSS-<study>-<hex4>`: making new ones and
//! listing the ones under a root.

use std::collections::hash_map::RandomState;
use std::fs;
use std::hash::{BuildHasher, Hash, Hasher};
use std::io;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::SystemTime;

use crate::session::error::{Result, SessionError};
use crate::session::time::compact_stamp;

/// Names of the session directories under `root`, newest first (ids begin
/// with their creation time). Hidden entries are skipped; a missing root
/// has no sessions.
pub(crate) fn session_ids(root: &Path) -> Result<Vec<String>> {
    let entries = match fs::read_dir(root) {
        Ok(e) => e,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(SessionError::io("list", root, e)),
    };
    let mut ids = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| SessionError::io("list", root, e))?;
        let Ok(name) = entry.file_name().into_string() else {
            continue;
        };
        if !name.starts_with('.') && entry.path().is_dir() {
            ids.push(name);
        }
    }
    ids.sort_by(|a, b| b.cmp(a));
    Ok(ids)
}

/// A new session id for `study`, `YYYYMMDD-HHMMSS-<study>-<hex4>`, for
/// callers that name a group of session directories themselves (the SLURM
/// shards of one study). Not reserved: the directory may still clash.
pub fn fresh_session_id(study: &str) -> String {
    format!(
        "{}-{}-{:04x}",
        compact_stamp(SystemTime::now()),
        slug(study),
        random_u16()
    )
}

/// Lowercase ASCII slug of a study name for use in ids.
pub(super) fn slug(study: &str) -> String {
    let mut out = String::new();
    for c in study.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('-') {
            out.push('-');
        }
        if out.len() >= 32 {
            break;
        }
    }
    let out = out.trim_end_matches('-');
    if out.is_empty() {
        "session".to_owned()
    } else {
        out.to_owned()
    }
}

pub(super) fn random_u16() -> u16 {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut h = RandomState::new().build_hasher();
    COUNTER.fetch_add(1, Ordering::Relaxed).hash(&mut h);
    std::process::id().hash(&mut h);
    SystemTime::now().hash(&mut h);
    h.finish() as u16
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs() {
        assert_eq!(slug("Cruise Flight (v2)"), "cruise-flight-v2");
        assert_eq!(slug("  --  "), "session");
        assert_eq!(slug("a".repeat(100).as_str()).len(), 32);
        assert_eq!(slug("über/take-off"), "ber-take-off");
    }
}
