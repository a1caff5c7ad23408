//! Crash-safe file replacement: write a temporary file, then rename it.
//!
//! A reader (or a job killed half-way through a write) only ever sees the
//! old complete file or the new complete file, never a torn mixture:
//! `rename(2)` within one directory atomically swaps the directory entry.
//!
//! Temporary files are named `.{name}.tmp.{pid}.{counter}` in the target's
//! directory, so they are hidden from directory listings, never collide
//! between processes or threads, and can be traced back to the process that
//! left them behind (see [`sweep_temp_files`]).

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::error::{Result, SessionError};

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// The directory that holds `path` (`.` for a bare file name).
pub(super) fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A fresh, unique temporary path next to `path`.
pub(super) fn temp_path_for(path: &Path) -> Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| SessionError::InvalidName {
        kind: "file path",
        name: path.display().to_string(),
        reason: "it does not end in a file name",
    })?;
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = format!(".{}.tmp.{}.{n}", name.to_string_lossy(), std::process::id());
    Ok(parent_dir(path).join(tmp))
}

/// True if `file_name` looks like a temporary file made by [`write_atomic`].
pub fn is_temp_file_name(file_name: &str) -> bool {
    temp_file_pid(file_name).is_some()
}

/// The pid encoded in a temporary file name made by [`write_atomic`].
pub fn temp_file_pid(file_name: &str) -> Option<u32> {
    let rest = file_name.strip_prefix('.')?;
    let mut parts = rest.rsplitn(3, '.');
    let counter = parts.next()?;
    let pid = parts.next()?;
    let stem = parts.next()?;
    if !stem.ends_with(".tmp") || counter.is_empty() || !counter.bytes().all(|c| c.is_ascii_digit())
    {
        return None;
    }
    pid.parse().ok()
}

/// Best-effort `fsync` of a directory, so a completed rename survives a crash.
pub(super) fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Atomically replaces the file at `path` with `bytes`.
///
/// Writes a unique temporary file in the same directory, `fsync`s it,
/// renames it over `path` and then `fsync`s the directory (best effort).
/// The directory must already exist. On failure the temporary file is
/// removed and `path` is left as it was.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path_for(path)?;
    let written = (|| -> io::Result<()> {
        let mut f = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(SessionError::io("write temporary file", &tmp, e));
    }
    if let Err(e) = fs::rename(&tmp, path) {
        let _ = fs::remove_file(&tmp);
        return Err(SessionError::io("replace", path, e));
    }
    sync_dir(parent_dir(path));
    Ok(())
}

/// Serialises `value` as pretty JSON (plus a trailing newline) and writes
/// it to `path` with [`write_atomic`].
pub fn write_json_atomic<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|error| SessionError::Serialize {
        path: path.to_path_buf(),
        error,
    })?;
    bytes.push(b'\n');
    write_atomic(path, &bytes)
}

/// Reads and parses the JSON file at `path`; errors name the file.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let bytes = fs::read(path).map_err(|e| SessionError::io("read", path, e))?;
    serde_json::from_slice(&bytes).map_err(|error| SessionError::Parse {
        path: path.to_path_buf(),
        error,
    })
}

/// Like [`read_json`], but a missing file gives `Ok(None)`.
pub fn read_json_opt<T: DeserializeOwned>(path: &Path) -> Result<Option<T>> {
    match read_json(path) {
        Ok(v) => Ok(Some(v)),
        Err(e) if e.is_not_found() => Ok(None),
        Err(e) => Err(e),
    }
}

/// Removes temporary files in `dir` left behind by processes that are no
/// longer running (for example a job killed with SIGKILL mid-write).
///
/// Returns how many were removed. A missing directory counts as empty.
pub fn sweep_temp_files(dir: &Path) -> Result<usize> {
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(SessionError::io("list", dir, e)),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.map_err(|e| SessionError::io("list", dir, e))?;
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temp_file_pid) else {
            continue;
        };
        if pid != std::process::id() && !super::liveness::pid_alive(pid) {
            match fs::remove_file(entry.path()) {
                Ok(()) => removed += 1,
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(e) => return Err(SessionError::io("remove", entry.path(), e)),
            }
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;

    #[derive(Serialize, Deserialize, Debug, PartialEq, schemars::JsonSchema)]
    struct Blob {
        writer: usize,
        seq: usize,
        payload: Vec<usize>,
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn content_is_replaced_whole_and_no_temp_files_remain() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("data.json");
        write_atomic(&p, &vec![b'x'; 100_000]).unwrap();
        write_atomic(&p, b"short").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"short");
        write_json_atomic(&p, &vec![1, 2, 3]).unwrap();
        let text = fs::read_to_string(&p).unwrap();
        assert!(text.ends_with("]\n"), "{text:?}");
        assert_eq!(read_json::<Vec<i32>>(&p).unwrap(), vec![1, 2, 3]);
        assert_eq!(names(dir.path()), vec!["data.json"]);
    }

    #[test]
    fn errors_name_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("broken.json");
        fs::write(&p, "{ not json").unwrap();
        let err = read_json::<Vec<i32>>(&p).unwrap_err().to_string();
        assert!(err.contains("broken.json"), "{err}");
        let missing = dir.path().join("missing.json");
        let err = read_json::<Vec<i32>>(&missing).unwrap_err();
        assert!(err.is_not_found());
        assert!(err.to_string().contains("missing.json"));
        assert!(read_json_opt::<Vec<i32>>(&missing).unwrap().is_none());
        let err = write_atomic(&dir.path().join("no/such/dir.json"), b"x").unwrap_err();
        assert!(err.to_string().contains("no/such"), "{err}");
    }

    #[test]
    fn temp_names_are_recognised() {
        let t = temp_path_for(Path::new("/x/progress.json")).unwrap();
        let name = t.file_name().unwrap().to_str().unwrap();
        assert!(name.starts_with(".progress.json.tmp."));
        assert_eq!(temp_file_pid(name), Some(std::process::id()));
        assert!(!is_temp_file_name("progress.json"));
        assert!(!is_temp_file_name(".lock"));
        assert!(!is_temp_file_name(".a.tmp.x.1"));
    }

    #[test]
    fn sweep_removes_only_dead_writers_temps() {
        let dir = tempfile::tempdir().unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let ours = format!(".a.json.tmp.{}.7", std::process::id());
        fs::write(dir.path().join(format!(".a.json.tmp.{dead}.3")), "{").unwrap();
        fs::write(dir.path().join(&ours), "{").unwrap();
        fs::write(dir.path().join("a.json"), "{}").unwrap();
        assert_eq!(sweep_temp_files(dir.path()).unwrap(), 1);
        assert_eq!(names(dir.path()), vec![ours, "a.json".to_owned()]);
        assert_eq!(sweep_temp_files(&dir.path().join("nope")).unwrap(), 0);
    }

    #[test]
    fn concurrent_writers_never_produce_a_torn_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = Arc::new(dir.path().join("shared.json"));
        write_json_atomic(
            &p,
            &Blob {
                writer: 0,
                seq: 0,
                payload: vec![],
            },
        )
        .unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let reader = {
            let (p, stop) = (p.clone(), stop.clone());
            std::thread::spawn(move || {
                let mut reads = 0usize;
                while !stop.load(Ordering::Relaxed) || reads < 10 {
                    let b: Blob = read_json(&p).expect("every read parses");
                    assert!(b.payload.iter().all(|&x| x == b.writer * 1000 + b.seq));
                    reads += 1;
                }
                reads
            })
        };
        let writers: Vec<_> = (1..=4)
            .map(|w| {
                let p = p.clone();
                std::thread::spawn(move || {
                    for seq in 0..150 {
                        // Sizes vary a lot so a torn file could not parse.
                        let len = (seq * 37 + w * 101) % 3000;
                        let blob = Blob {
                            writer: w,
                            seq,
                            payload: vec![w * 1000 + seq; len],
                        };
                        write_json_atomic(&p, &blob).unwrap();
                    }
                })
            })
            .collect();
        for h in writers {
            h.join().unwrap();
        }
        stop.store(true, Ordering::Relaxed);
        assert!(reader.join().unwrap() >= 10);
        assert_eq!(names(dir.path()), vec!["shared.json"]);
    }
}
