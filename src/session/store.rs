//! The [`Session`] handle: creating, opening and updating one session
//! directory. Its ids are made and listed in `session/store/ids.rs`, its
//! locks (the manifest's and the worker's) are `session/store/locks.rs`.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use super::error::{Result, SessionError};
use super::liveness::{effective_status, hostname, job_process_alive, process_start_time};
use super::manifest::{
    Manifest, Override, ShardInfo, Status, MANIFEST_SCHEMA_VERSION, PROGRAM_VERSION,
};
use super::names::{CHECKPOINTS_DIR, MANIFEST_FILE, PROGRESS_FILE, WORKER_LOG_FILE};
use super::progress::{Progress, ProgressWriter};
use super::time::{compact_stamp, format_rfc3339, now_rfc3339};

mod ids;
mod locks;

pub use ids::fresh_session_id;
pub(crate) use ids::session_ids;
use ids::{random_u16, slug};
pub use locks::WorkerLock;

const MAX_CREATE_ATTEMPTS: u32 = 64;
const NOT_FOUND_CANDIDATES: usize = 10;

/// What the caller knows about a session before it is created.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NewSession {
    /// Display name; empty means "use the id".
    pub name: String,
    /// Study preset name (also used, slugged, in the id).
    pub study: String,
    /// Bird preset name.
    pub bird: String,
    /// Parameter overrides in the order given.
    pub overrides: Vec<Override>,
    /// Shard of the study (`wingbeat run --shard I/N`).
    pub shard: Option<ShardInfo>,
    /// A shard: the search units (checkpoint keys) it computes.
    pub units: Vec<String>,
    /// The provenance record (docs/formats.md#provenance), as JSON.
    pub provenance: Option<serde_json::Value>,
}

impl NewSession {
    /// A session for `study` with `bird`, no overrides and no name.
    pub fn new(study: impl Into<String>, bird: impl Into<String>) -> Self {
        NewSession {
            study: study.into(),
            bird: bird.into(),
            ..NewSession::default()
        }
    }
}

/// Handle on one session directory. Cheap to clone; every accessor reads
/// the disk afresh, because a worker in another process may be writing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Session {
    dir: PathBuf,
    id: String,
}

impl Session {
    /// Creates a new session directory `root/<YYYYMMDD-HHMMSS>-<study>-<hex4>`
    /// with a `pending` manifest. `root` is created if missing. Never
    /// reuses an existing directory: on a clash another suffix is tried.
    pub fn create(root: &Path, spec: &NewSession) -> Result<Session> {
        Self::create_at(root, spec, SystemTime::now(), random_u16)
    }

    fn create_at(
        root: &Path,
        spec: &NewSession,
        now: SystemTime,
        mut suffix: impl FnMut() -> u16,
    ) -> Result<Session> {
        fs::create_dir_all(root).map_err(|e| SessionError::io("create directory", root, e))?;
        let prefix = format!("{}-{}", compact_stamp(now), slug(&spec.study));
        let mut last = root.join(&prefix);
        for _ in 0..MAX_CREATE_ATTEMPTS {
            let id = format!("{prefix}-{:04x}", suffix());
            let dir = root.join(&id);
            match fs::create_dir(&dir) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    last = dir;
                    continue;
                }
                Err(e) => return Err(SessionError::io("create directory", &dir, e)),
            }
            let session = Session { dir, id };
            session.write_initial_manifest(spec, now)?;
            return Ok(session);
        }
        Err(SessionError::AlreadyExists { path: last })
    }

    /// Creates a new session in the directory `dir` chosen by the user
    /// (`wingbeat run --session DIR`): the directory is created and must not
    /// exist yet, or be empty. The session id is the directory's name.
    pub fn create_in(dir: &Path, spec: &NewSession) -> Result<Session> {
        let id = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .filter(|n| !n.is_empty() && !n.starts_with('.'))
            .ok_or_else(|| SessionError::InvalidName {
                kind: "session directory",
                name: dir.display().to_string(),
                reason: "it must end in a directory name that does not start with `.`",
            })?;
        if dir.exists() {
            let empty = fs::read_dir(dir)
                .map_err(|e| SessionError::io("read directory", dir, e))?
                .next()
                .is_none();
            if !empty {
                return Err(SessionError::AlreadyExists {
                    path: dir.to_path_buf(),
                });
            }
        } else {
            fs::create_dir_all(dir).map_err(|e| SessionError::io("create directory", dir, e))?;
        }
        let dir = fs::canonicalize(dir).map_err(|e| SessionError::io("resolve", dir, e))?;
        let session = Session { dir, id };
        session.write_initial_manifest(spec, SystemTime::now())?;
        Ok(session)
    }

    fn write_initial_manifest(&self, spec: &NewSession, now: SystemTime) -> Result<()> {
        let t = format_rfc3339(now);
        let manifest = Manifest {
            schema_version: MANIFEST_SCHEMA_VERSION,
            id: self.id.clone(),
            name: match spec.name.trim() {
                "" => self.id.clone(),
                n => n.to_owned(),
            },
            study: spec.study.clone(),
            bird: spec.bird.clone(),
            overrides: spec.overrides.clone(),
            program_version: PROGRAM_VERSION.to_owned(),
            status: Status::Pending,
            created: t.clone(),
            updated: t,
            started: None,
            finished: None,
            pid: None,
            pid_start_time: None,
            host: None,
            message: None,
            shard: spec.shard,
            partial: false,
            units: spec.units.clone(),
            missing_units: Vec::new(),
            merged_from: Vec::new(),
            provenance: spec.provenance.clone(),
        };
        if let Err(e) = manifest.write(&self.manifest_path()) {
            let _ = fs::remove_dir_all(&self.dir);
            return Err(e);
        }
        Ok(())
    }

    /// Opens a session given either a path to its directory (anything
    /// absolute or containing `/`) or an id, or unique prefix of an id,
    /// under `root`. An exact id wins over prefix matches.
    pub fn open(root: &Path, path_or_id: &str) -> Result<Session> {
        let query = path_or_id.trim();
        if query.is_empty() {
            return Err(SessionError::InvalidName {
                kind: "session id",
                name: path_or_id.to_owned(),
                reason: "it is empty",
            });
        }
        let as_path = Path::new(query);
        if as_path.is_absolute()
            || query.contains('/')
            || query.contains(std::path::MAIN_SEPARATOR)
            || query == "."
            || query == ".."
        {
            return Session::open_path(as_path);
        }
        let ids = session_ids(root)?;
        if ids.iter().any(|id| id == query) {
            return Session::open_path(&root.join(query));
        }
        let matches: Vec<String> = ids
            .iter()
            .filter(|id| id.starts_with(query))
            .cloned()
            .collect();
        match matches.len() {
            0 => Err(SessionError::NotFound {
                query: query.to_owned(),
                root: root.to_path_buf(),
                candidates: ids.into_iter().take(NOT_FOUND_CANDIDATES).collect(),
            }),
            1 => Session::open_path(&root.join(&matches[0])),
            _ => Err(SessionError::Ambiguous {
                query: query.to_owned(),
                root: root.to_path_buf(),
                candidates: matches,
            }),
        }
    }

    /// Opens the session directory `dir` (which must contain a manifest).
    pub fn open_path(dir: &Path) -> Result<Session> {
        if !dir.join(MANIFEST_FILE).is_file() {
            return Err(SessionError::NotASession {
                path: dir.to_path_buf(),
            });
        }
        let dir = fs::canonicalize(dir).map_err(|e| SessionError::io("resolve", dir, e))?;
        let id = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(Session { dir, id })
    }

    /// The session id (its directory name).
    pub fn id(&self) -> &str {
        &self.id
    }

    /// The session directory.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// `<dir>/manifest.json`.
    pub fn manifest_path(&self) -> PathBuf {
        self.dir.join(MANIFEST_FILE)
    }

    /// `<dir>/progress.json`.
    pub fn progress_path(&self) -> PathBuf {
        self.dir.join(PROGRESS_FILE)
    }

    /// `<dir>/worker.log`, for the detached worker's output.
    pub fn log_path(&self) -> PathBuf {
        self.dir.join(WORKER_LOG_FILE)
    }

    /// `<dir>/checkpoints`.
    pub fn checkpoint_dir(&self) -> PathBuf {
        self.dir.join(CHECKPOINTS_DIR)
    }

    /// Reads the manifest.
    pub fn manifest(&self) -> Result<Manifest> {
        Manifest::read(&self.manifest_path())
    }

    /// Reads, modifies and atomically rewrites the manifest, holding an
    /// inter-process lock so concurrent updaters do not lose each other's
    /// changes. Sets `updated` to now. Returns the new manifest.
    pub fn update_manifest(&self, f: impl FnOnce(&mut Manifest)) -> Result<Manifest> {
        let _lock = self.lock()?;
        let mut m = self.manifest()?;
        f(&mut m);
        m.updated = now_rfc3339();
        m.write(&self.manifest_path())?;
        Ok(m)
    }

    /// Records that the current process now runs the job: status
    /// `running`, pid, process start time, host and `started`; clears
    /// `finished` and `message`.
    pub fn mark_started(&self) -> Result<Manifest> {
        let pid = std::process::id();
        self.update_manifest(|m| {
            m.status = Status::Running;
            m.pid = Some(pid);
            m.pid_start_time = process_start_time(pid);
            m.host = hostname();
            m.started = Some(now_rfc3339());
            m.finished = None;
            m.message = None;
        })
    }

    /// Records the end of a run with `status` (normally `finished`,
    /// `failed` or `cancelled`) and an optional message; sets `finished`.
    pub fn mark_ended(&self, status: Status, message: Option<String>) -> Result<Manifest> {
        self.update_manifest(|m| {
            m.status = status;
            m.message = message;
            m.finished = Some(now_rfc3339());
        })
    }

    /// Changes the display name (the id and directory stay the same).
    pub fn rename(&self, new_name: &str) -> Result<Manifest> {
        let name = new_name.trim();
        if name.is_empty() {
            return Err(SessionError::InvalidName {
                kind: "session name",
                name: new_name.to_owned(),
                reason: "it is empty",
            });
        }
        self.update_manifest(|m| m.name = name.to_owned())
    }

    /// Reads `progress.json`, if any.
    pub fn progress(&self) -> Result<Option<Progress>> {
        Progress::read(&self.progress_path())
    }

    /// A progress writer for this session's `progress.json`.
    pub fn progress_writer(&self, units_total: u64, stage: impl Into<String>) -> ProgressWriter {
        ProgressWriter::new(self.progress_path(), units_total, stage)
    }

    /// The status to show (see [`super::effective_status`]). An unreadable
    /// progress file counts as absent.
    pub fn effective_status(&self, now: SystemTime) -> Result<Status> {
        let m = self.manifest()?;
        let p = self.progress().ok().flatten();
        Ok(effective_status(&m, &p, now))
    }

    /// True if the manifest says a job is active and its process is alive
    /// (regardless of the heartbeat).
    pub fn is_live(&self) -> Result<bool> {
        let m = self.manifest()?;
        Ok(m.status.is_active() && job_process_alive(&m))
    }

    /// Deletes the session directory and everything in it. Refused while a
    /// live job runs in it. The directory is first renamed to a hidden
    /// name, so listings never see a half-deleted session.
    pub fn delete(self) -> Result<()> {
        let lock = self.lock()?;
        if let Ok(m) = self.manifest() {
            if m.status.is_active() && job_process_alive(&m) {
                return Err(SessionError::Live {
                    path: self.dir.clone(),
                    pid: m.pid.unwrap_or_default(),
                });
            }
        }
        let parent = self.dir.parent().unwrap_or(Path::new("."));
        let trash = parent.join(format!(".deleting-{}-{}", self.id, std::process::id()));
        fs::rename(&self.dir, &trash).map_err(|e| SessionError::io("delete", &self.dir, e))?;
        drop(lock);
        fs::remove_dir_all(&trash).map_err(|e| SessionError::io("remove", &trash, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn existing_directory_is_never_overwritten() {
        let root = tempfile::tempdir().unwrap();
        let spec = NewSession::new("cruise", "pigeon");
        let now = SystemTime::now();
        let a = Session::create_at(root.path(), &spec, now, || 0xbeef).unwrap();
        a.write_result("results", &1).unwrap();
        let err = Session::create_at(root.path(), &spec, now, || 0xbeef).unwrap_err();
        assert!(matches!(err, SessionError::AlreadyExists { .. }), "{err}");
        assert!(err.to_string().contains(a.id()), "{err}");
        assert_eq!(a.read_result::<i32>("results").unwrap(), 1);
        // A clash is retried with another suffix.
        let mut n = 0xbeef_u16;
        let b = Session::create_at(root.path(), &spec, now, || {
            n = n.wrapping_add(1);
            n - 1
        })
        .unwrap();
        assert!(b.id().ends_with("-bef0"), "{}", b.id());
    }
}
