//! Results and per-unit checkpoints stored in a session directory.
//!
//! Each finished work unit (keys like `p003-c0012`) is one atomic file
//! `checkpoints/<key>.json`, so a resumed job skips exactly the units that
//! completed before it was interrupted.

use std::fs;
use std::io;
use std::path::PathBuf;

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::atomic::{read_json, read_json_opt, sweep_temp_files, write_atomic, write_json_atomic};
use super::error::{Result, SessionError};
use super::store::Session;

const MAX_NAME_LEN: usize = 200;

impl Session {
    /// Path of the result file `<dir>/<name>.json`.
    pub fn result_path(&self, name: &str) -> Result<PathBuf> {
        check_name("result name", name, &["manifest", "progress"])?;
        Ok(self.path().join(format!("{name}.json")))
    }

    /// Atomically writes the result `name` (e.g. `results`).
    pub fn write_result<T: Serialize + ?Sized>(&self, name: &str, value: &T) -> Result<()> {
        write_json_atomic(&self.result_path(name)?, value)
    }

    /// Atomically writes the result `name` as compact JSON (one line): for
    /// long arrays of numbers, which pretty-printing nearly doubles (the
    /// wake series).
    pub fn write_result_compact<T: Serialize + ?Sized>(&self, name: &str, value: &T) -> Result<()> {
        let path = self.result_path(name)?;
        let mut bytes = serde_json::to_vec(value).map_err(|error| SessionError::Serialize {
            path: path.clone(),
            error,
        })?;
        bytes.push(b'\n');
        write_atomic(&path, &bytes)
    }

    /// Reads the result `name`.
    pub fn read_result<T: DeserializeOwned>(&self, name: &str) -> Result<T> {
        read_json(&self.result_path(name)?)
    }

    /// Reads the result `name`; `Ok(None)` if it has not been written (yet),
    /// an error naming the file when it cannot be read or parsed.
    pub fn read_result_opt<T: DeserializeOwned>(&self, name: &str) -> Result<Option<T>> {
        read_json_opt(&self.result_path(name)?)
    }

    /// Path of the checkpoint for `unit_key` (e.g. `p003-c0012`).
    pub fn checkpoint_path(&self, unit_key: &str) -> Result<PathBuf> {
        check_name("checkpoint key", unit_key, &[])?;
        Ok(self.checkpoint_dir().join(format!("{unit_key}.json")))
    }

    /// Atomically writes the checkpoint of a finished work unit.
    pub fn write_checkpoint<T: Serialize + ?Sized>(&self, unit_key: &str, value: &T) -> Result<()> {
        let path = self.checkpoint_path(unit_key)?;
        let dir = self.checkpoint_dir();
        fs::create_dir_all(&dir).map_err(|e| SessionError::io("create directory", &dir, e))?;
        write_json_atomic(&path, value)
    }

    /// Reads the checkpoint for `unit_key`; `Ok(None)` if that unit has not
    /// been checkpointed.
    pub fn read_checkpoint<T: DeserializeOwned>(&self, unit_key: &str) -> Result<Option<T>> {
        read_json_opt(&self.checkpoint_path(unit_key)?)
    }

    /// The stored bytes of the checkpoint for `unit_key`; `Ok(None)` if that
    /// unit has not been checkpointed. With [`Session::import_checkpoint`]
    /// this copies a unit between sessions exactly, byte for byte.
    pub fn read_checkpoint_bytes(&self, unit_key: &str) -> Result<Option<Vec<u8>>> {
        let path = self.checkpoint_path(unit_key)?;
        match fs::read(&path) {
            Ok(bytes) => Ok(Some(bytes)),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(SessionError::io("read", &path, e)),
        }
    }

    /// Atomically writes `bytes` (as read by [`Session::read_checkpoint_bytes`]
    /// from another session) as the checkpoint for `unit_key`.
    pub fn import_checkpoint(&self, unit_key: &str, bytes: &[u8]) -> Result<()> {
        let path = self.checkpoint_path(unit_key)?;
        let dir = self.checkpoint_dir();
        fs::create_dir_all(&dir).map_err(|e| SessionError::io("create directory", &dir, e))?;
        write_atomic(&path, bytes)
    }

    /// Keys of every checkpointed unit, sorted.
    pub fn list_checkpoints(&self) -> Result<Vec<String>> {
        let dir = self.checkpoint_dir();
        let entries = match fs::read_dir(&dir) {
            Ok(e) => e,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
            Err(e) => return Err(SessionError::io("list", &dir, e)),
        };
        let mut keys = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| SessionError::io("list", &dir, e))?;
            let name = entry.file_name();
            let Some(name) = name.to_str() else { continue };
            if let Some(key) = name.strip_suffix(".json") {
                if check_name("checkpoint key", key, &[]).is_ok() {
                    keys.push(key.to_owned());
                }
            }
        }
        keys.sort();
        Ok(keys)
    }

    /// Removes temporary files left by dead writers (e.g. a killed job)
    /// from the session and checkpoint directories. Returns how many.
    pub fn sweep_temp_files(&self) -> Result<usize> {
        Ok(sweep_temp_files(self.path())? + sweep_temp_files(&self.checkpoint_dir())?)
    }
}

/// Refuses names that are empty, hidden, too long, reserved or contain
/// anything but `[A-Za-z0-9._-]` (so they cannot escape the directory).
fn check_name(kind: &'static str, name: &str, reserved: &[&str]) -> Result<()> {
    let reason = if name.is_empty() {
        "it is empty"
    } else if name.len() > MAX_NAME_LEN {
        "it is longer than 200 characters"
    } else if name.starts_with('.') {
        "it must not start with `.`"
    } else if !name
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'-'))
    {
        "only letters, digits, `.`, `_` and `-` are allowed"
    } else if reserved.contains(&name) {
        "that name is reserved for the session's own files"
    } else {
        return Ok(());
    };
    Err(SessionError::InvalidName {
        kind,
        name: name.to_owned(),
        reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_cannot_escape_the_directory() {
        for bad in ["", "../x", "a/b", ".hidden", "a b", "x\0"] {
            assert!(check_name("checkpoint key", bad, &[]).is_err(), "{bad:?}");
        }
        assert!(check_name("result name", "manifest", &["manifest"]).is_err());
        assert!(check_name("checkpoint key", "p003-c0012", &[]).is_ok());
    }
}
