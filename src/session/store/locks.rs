//! The two locks of a session: the manifest lock, held while the manifest
//! is read-modified-written, and the worker lock, held by the one process
//! that runs the session's job (both `flock(2)` on a file in the session).

use std::fs::{File, OpenOptions};
use std::io;
use std::path::PathBuf;

use super::Session;
use crate::session::error::{Result, SessionError};
use crate::session::names::{LOCK_FILE, WORKER_LOCK_FILE};

/// Held while the manifest is read-modified-written (`flock` on `.lock`).
pub(super) struct ManifestLock {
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

    pub(super) fn lock(&self) -> Result<ManifestLock> {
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
