//! The error type of the session layer.

use std::io;
use std::path::{Path, PathBuf};

/// Result alias used throughout [`crate::session`].
pub type Result<T, E = SessionError> = std::result::Result<T, E>;

/// Everything that can go wrong while reading or writing sessions on disk.
///
/// Every message names the file or directory involved and, where there is
/// one, says what the user can do about it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SessionError {
    /// An operating-system call on `path` failed.
    #[error("cannot {action} {}: {error}{}", path.display(), io_hint(.error))]
    Io {
        /// What was being attempted ("read", "create directory", ...).
        action: &'static str,
        /// The file or directory involved.
        path: PathBuf,
        /// The underlying error.
        error: io::Error,
    },

    /// A JSON file exists but does not parse as the expected structure.
    #[error(
        "cannot parse {}: {error}; the file was edited by hand or written by an \
         incompatible wingbeat version; restore or remove it",
        path.display()
    )]
    Parse {
        /// The file that failed to parse.
        path: PathBuf,
        /// The JSON error (with line and column).
        error: serde_json::Error,
    },

    /// A value could not be turned into JSON (a programming error).
    #[error("cannot serialise data for {}: {error} (this is a bug in wingbeat)", path.display())]
    Serialize {
        /// The file that was about to be written.
        path: PathBuf,
        /// The serialisation error.
        error: serde_json::Error,
    },

    /// Neither `$WINGBEAT_HOME` nor a user data directory is available.
    #[error(
        "cannot determine a data directory for wingbeat (is $HOME set?); \
         set WINGBEAT_HOME to a writable directory"
    )]
    NoDataDir,

    /// A manifest was written by a newer program with a newer schema.
    #[error(
        "{} has manifest schema version {found}, but this wingbeat only understands \
         versions up to {supported}; upgrade wingbeat to open this session",
        path.display()
    )]
    NewerSchema {
        /// The manifest file.
        path: PathBuf,
        /// Schema version found in the file.
        found: u32,
        /// Highest schema version this build understands.
        supported: u32,
    },

    /// A path given as a session does not contain a manifest.
    #[error(
        "{} is not a wingbeat session directory (it has no manifest.json); \
         pass a session directory or a session id",
        path.display()
    )]
    NotASession {
        /// The directory that was given.
        path: PathBuf,
    },

    /// No session id under the root matches the query.
    #[error("no session matches `{query}` under {}{}", root.display(), candidates_hint(.candidates))]
    NotFound {
        /// What the user typed.
        query: String,
        /// The sessions directory that was searched.
        root: PathBuf,
        /// Some existing session ids (newest first), to help the user.
        candidates: Vec<String>,
    },

    /// More than one session id starts with the query.
    #[error(
        "`{query}` matches {} sessions under {}: {}; type more of the id to choose one",
        candidates.len(), root.display(), candidates.join(", ")
    )]
    Ambiguous {
        /// What the user typed.
        query: String,
        /// The sessions directory that was searched.
        root: PathBuf,
        /// Every matching session id (newest first).
        candidates: Vec<String>,
    },

    /// The session directory to be created exists already.
    #[error(
        "refusing to overwrite existing session directory {}; \
         choose another name or delete the old session first",
        path.display()
    )]
    AlreadyExists {
        /// The directory that exists.
        path: PathBuf,
    },

    /// The operation is refused because a job is still running in the session.
    #[error(
        "session {} has a running job (pid {pid}); cancel the job or wait for it \
         to finish first",
        path.display()
    )]
    Live {
        /// The session directory.
        path: PathBuf,
        /// Process id of the running job.
        pid: u32,
    },

    /// Another process holds the session's worker lock: its job runs there.
    #[error(
        "session {} is being worked on by {}; wait for it, or cancel it \
         (wingbeat cancel) before starting another worker",
        path.display(), holder_text(*.holder)
    )]
    Busy {
        /// The session directory.
        path: PathBuf,
        /// The process id written into the lock file by its holder, if readable.
        holder: Option<u32>,
    },

    /// The file system of the session cannot lock files (some Lustre or
    /// NFS mounts without `flock`), so two workers could not be kept apart.
    #[error(
        "cannot lock {}: {error}; this file system does not support file locks \
         (some Lustre and NFS mounts); set WINGBEAT_HOME or --session to a \
         directory on a local or lock-capable file system",
        path.display()
    )]
    NoLocks {
        /// The lock file.
        path: PathBuf,
        /// The error `flock` gave.
        error: io::Error,
    },

    /// A checkpoint key, result name or session query is not acceptable.
    #[error("invalid {kind} `{name}`: {reason}")]
    InvalidName {
        /// What kind of name it is ("checkpoint key", "result name", ...).
        kind: &'static str,
        /// The offending name.
        name: String,
        /// Why it was refused.
        reason: &'static str,
    },

    /// A timestamp is not in the RFC 3339 form this crate writes.
    #[error("invalid RFC 3339 timestamp `{text}`: {reason}; expected e.g. 2026-12-13T20:10:10Z")]
    Timestamp {
        /// The text that failed to parse.
        text: String,
        /// What is wrong with it.
        reason: &'static str,
    },
}

impl SessionError {
    /// Builds an [`SessionError::Io`] for `path`.
    pub fn io(action: &'static str, path: impl AsRef<Path>, error: io::Error) -> Self {
        SessionError::Io {
            action,
            path: path.as_ref().to_path_buf(),
            error,
        }
    }

    /// True when this is an I/O error of kind [`io::ErrorKind::NotFound`].
    pub fn is_not_found(&self) -> bool {
        matches!(self, SessionError::Io { error, .. } if error.kind() == io::ErrorKind::NotFound)
    }
}

fn io_hint(error: &io::Error) -> &'static str {
    match error.kind() {
        io::ErrorKind::PermissionDenied => {
            "; check the permissions, or set WINGBEAT_HOME to a writable directory"
        }
        io::ErrorKind::StorageFull => "; free some disk space and try again",
        io::ErrorKind::ReadOnlyFilesystem => {
            "; the file system is read-only; set WINGBEAT_HOME to a writable directory"
        }
        _ => "",
    }
}

fn holder_text(holder: Option<u32>) -> String {
    match holder {
        Some(pid) => format!("another wingbeat process (pid {pid})"),
        None => "another wingbeat process".to_owned(),
    }
}

fn candidates_hint(candidates: &[String]) -> String {
    if candidates.is_empty() {
        "; there are no sessions there yet".to_owned()
    } else {
        format!("; existing sessions include: {}", candidates.join(", "))
    }
}
