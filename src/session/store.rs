//! The [`Session`] handle: creating, opening and updating one session
//! directory.

use std::collections::hash_map::RandomState;
use std::fs::{self, File, OpenOptions};
use std::hash::{BuildHasher, Hash, Hasher};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::SystemTime;

use super::error::{Result, SessionError};
use super::liveness::{effective_status, hostname, job_process_alive, process_start_time};
use super::manifest::{
    Manifest, Override, ShardInfo, Status, MANIFEST_SCHEMA_VERSION, PROGRAM_VERSION,
};
use super::names::{
    CHECKPOINTS_DIR, LOCK_FILE, MANIFEST_FILE, PROGRESS_FILE, WORKER_LOCK_FILE, WORKER_LOG_FILE,
};
use super::progress::{Progress, ProgressWriter};
use super::time::{compact_stamp, format_rfc3339, now_rfc3339};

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

/// Held while the manifest is read-modified-written (`flock` on `.lock`).
struct ManifestLock {
    _file: File,
}

/// Held by the one process that runs a session's job, for the job's whole
/// life (`flock` on `.worker.lock`, released when dropped or when the
/// process dies). See [`Session::lock_worker`].
#[derive(Debug)]
pub struct WorkerLock {
    _file: File,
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

    /// Takes the session's worker lock without waiting: the caller is now
    /// the one process running the session's job until the lock is dropped.
    /// Refused with [`SessionError::Busy`] (naming the holder's pid) when
    /// another process holds it, and with [`SessionError::NoLocks`] on a
    /// file system without file locks.
    pub fn lock_worker(&self) -> Result<WorkerLock> {
        use std::io::{Seek, Write};
        let (path, mut file) = self.open_lock_file(WORKER_LOCK_FILE)?;
        if let Err(e) = flock(&file, libc::LOCK_EX | libc::LOCK_NB) {
            return Err(match e.raw_os_error() {
                Some(libc::EWOULDBLOCK) => SessionError::Busy {
                    path: self.dir.clone(),
                    holder: holder_pid(&mut file),
                },
                Some(libc::ENOLCK | libc::EOPNOTSUPP | libc::ENOSYS) => {
                    SessionError::NoLocks { path, error: e }
                }
                _ => SessionError::io("lock", &path, e),
            });
        }
        // Who holds it, for a refused worker's message (best effort).
        let _ = file.set_len(0);
        let _ = file.rewind();
        let _ = write!(file, "{}", std::process::id());
        Ok(WorkerLock { _file: file })
    }

    fn lock(&self) -> Result<ManifestLock> {
        let (path, file) = self.open_lock_file(LOCK_FILE)?;
        flock(&file, libc::LOCK_EX).map_err(|e| SessionError::io("lock", &path, e))?;
        Ok(ManifestLock { _file: file })
    }

    /// The lock file `name` of this session, opened (created if missing).
    fn open_lock_file(&self, name: &str) -> Result<(PathBuf, File)> {
        let path = self.dir.join(name);
        let file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&path)
            .map_err(|e| SessionError::io("open lock file", &path, e))?;
        Ok((path, file))
    }
}

/// The pid the worker lock's holder wrote into `file`. The holder writes it
/// right after taking the lock, so a worker refused in between finds the
/// file empty (or just truncated): it reads again for up to 200 ms before
/// giving up (regression: `two_resumes_started_together_both_ran` saw a
/// refusal without the holder's pid).
fn holder_pid(file: &mut File) -> Option<u32> {
    use std::io::{Read, Seek};
    const WAIT: std::time::Duration = std::time::Duration::from_millis(200);
    let start = std::time::Instant::now();
    loop {
        let mut text = String::new();
        let read = file.rewind().and_then(|()| file.read_to_string(&mut text));
        if let Ok(pid) = text.trim().parse() {
            return Some(pid);
        }
        if read.is_err() || start.elapsed() >= WAIT {
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// `flock(2)` with `operation` on `file`, retried when a signal interrupts it.
fn flock(file: &File, operation: libc::c_int) -> io::Result<()> {
    use std::os::fd::AsRawFd;
    loop {
        // SAFETY: the descriptor is valid while `file` lives.
        if unsafe { libc::flock(file.as_raw_fd(), operation) } == 0 {
            return Ok(());
        }
        let e = io::Error::last_os_error();
        if e.kind() != io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
}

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
fn slug(study: &str) -> String {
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

fn random_u16() -> u16 {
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
