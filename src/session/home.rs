//! Where sessions live on disk.
//!
//! The sessions root is `$WINGBEAT_HOME/sessions` when `WINGBEAT_HOME` is set
//! (and not empty), otherwise `sessions/` inside the per-user data directory
//! reported by [`directories::ProjectDirs`] for the application `wingbeat`
//! (for example `~/.local/share/wingbeat/sessions` on Linux).

use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};

use super::error::{Result, SessionError};
use super::names::SESSIONS_DIR;

/// Environment variable that overrides the wingbeat data directory.
pub const HOME_ENV: &str = "WINGBEAT_HOME";

/// The wingbeat data directory: `$WINGBEAT_HOME` or the platform data dir.
///
/// The result is absolute (a relative `WINGBEAT_HOME` is resolved against
/// the current directory), so it can be handed to a detached worker.
/// Nothing is created.
pub fn data_home() -> Result<PathBuf> {
    data_home_from(std::env::var_os(HOME_ENV).as_deref())
}

/// [`data_home`] with the value of `WINGBEAT_HOME` passed in explicitly.
pub fn data_home_from(home_env: Option<&OsStr>) -> Result<PathBuf> {
    let base = match home_env {
        Some(h) if !h.is_empty() => PathBuf::from(h),
        _ => directories::ProjectDirs::from("", "", "wingbeat")
            .ok_or(SessionError::NoDataDir)?
            .data_dir()
            .to_path_buf(),
    };
    std::path::absolute(&base).map_err(|e| SessionError::io("resolve", &base, e))
}

/// The sessions root (`<data home>/sessions`), created if missing.
pub fn sessions_root() -> Result<PathBuf> {
    sessions_root_under(&data_home()?)
}

/// Where the sessions are, for readers (`sessions`, `show`): not created,
/// so listing works on a read-only home (a missing root has no sessions).
pub fn sessions_root_to_read() -> Result<PathBuf> {
    Ok(data_home()?.join(SESSIONS_DIR))
}

/// `<base>/sessions`, created (with parents) if missing.
pub fn sessions_root_under(base: &Path) -> Result<PathBuf> {
    let root = base.join(SESSIONS_DIR);
    fs::create_dir_all(&root).map_err(|e| SessionError::io("create directory", &root, e))?;
    Ok(root)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explicit_home_is_used_and_created() {
        let dir = tempfile::tempdir().unwrap();
        let home = dir.path().join("custom");
        let base = data_home_from(Some(home.as_os_str())).unwrap();
        assert_eq!(base, home);
        let root = sessions_root_under(&base).unwrap();
        assert_eq!(root, home.join("sessions"));
        assert!(root.is_dir());
        // Idempotent.
        assert_eq!(sessions_root_under(&base).unwrap(), root);
    }

    #[test]
    fn relative_home_becomes_absolute() {
        let base = data_home_from(Some(OsStr::new("some/rel"))).unwrap();
        assert!(base.is_absolute());
        assert!(base.ends_with("some/rel"));
    }

    #[test]
    fn empty_home_falls_back_to_platform_dir() {
        // May legitimately fail on a machine with no home directory.
        if let Ok(p) = data_home_from(Some(OsStr::new(""))) {
            assert!(p.is_absolute());
            assert!(p.to_string_lossy().contains("wingbeat"));
        }
    }

    #[test]
    fn unwritable_root_error_says_what_to_do() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("plain-file");
        fs::write(&file, "").unwrap();
        let err = sessions_root_under(&file).unwrap_err().to_string();
        assert!(err.contains("plain-file"), "{err}");
    }
}
