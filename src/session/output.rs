//! Writing a file the user named (`--out`, `--history`, `--paths`,
//! `man --out`, …): the one output writer every command uses.
//!
//! The files of a session are wingbeat's own and are replaced atomically
//! ([`super::write_atomic`]). A path the user gives may be anything, so it
//! is *written*, not blindly replaced:
//!
//! | the path is | what happens |
//! |---|---|
//! | `-` | the bytes go to standard output |
//! | missing | a new file: written to a temporary file in its directory, then linked into place only if the name is still free (nothing half-written is ever visible) |
//! | a regular file | refused ([`OutputError::Exists`]) unless `force`; with `force` replaced atomically (temporary file and rename), keeping its permissions |
//! | a symbolic link | followed (a chain of them too): what it points to is written as above, the link stays |
//! | a FIFO, a character or block device (`/dev/stdout`, `/dev/null`, `/dev/full`) | written through: opened and written in place, every write error reported |
//! | a directory | refused ([`OutputError::Directory`]) |
//!
//! A write to standard output that fails because the reader went away
//! ([`OutputError::is_closed_pipe`]) is the reader's choice, not an error:
//! the command line ends quietly with success.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use super::atomic::{parent_dir, sync_dir, temp_path_for};

/// Symbolic links followed before a path is refused as a loop (as Linux's `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// Where an output goes: standard output (`-`) or a path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Output {
    /// Standard output (the path `-`).
    Stdout,
    /// A path as the user gave it.
    Path(PathBuf),
}

impl Output {
    /// `-` is standard output, anything else a path.
    pub fn from_arg(path: &Path) -> Output {
        if path.as_os_str() == "-" {
            Output::Stdout
        } else {
            Output::Path(path.to_path_buf())
        }
    }

    /// True for standard output.
    pub fn is_stdout(&self) -> bool {
        matches!(self, Output::Stdout)
    }

    /// `standard output` or the path, for messages.
    pub fn describe(&self) -> String {
        match self {
            Output::Stdout => "standard output".into(),
            Output::Path(p) => p.display().to_string(),
        }
    }
}

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A regular file is there and `--force` was not given.
    #[error("{} exists; give --force to overwrite it (or choose another path)", .path.display())]
    Exists {
        /// The path given (or the file a link points to).
        path: PathBuf,
    },
    /// The path is a directory.
    #[error("{} is a directory; give a file path", .path.display())]
    Directory {
        /// The path given.
        path: PathBuf,
    },
    /// The directory that would hold the new file does not exist.
    #[error("cannot write {}: directory {} does not exist", .path.display(), .dir.display())]
    NoDirectory {
        /// The path given.
        path: PathBuf,
        /// Its directory.
        dir: PathBuf,
    },
    /// Symbolic links that never end in a file.
    #[error("{}: too many levels of symbolic links", .path.display())]
    LinkLoop {
        /// The path given.
        path: PathBuf,
    },
    /// The operating system refused a write (a full disk, `/dev/full`, permissions).
    #[error("cannot write {}: {error}", .target.describe())]
    Write {
        /// Where.
        target: Output,
        /// What the system said.
        error: io::Error,
    },
}

impl OutputError {
    /// True when standard output is a pipe whose reader has gone
    /// (`wingbeat … | head`): not a failure of the command.
    pub fn is_closed_pipe(&self) -> bool {
        matches!(self, OutputError::Write { target: Output::Stdout, error }
            if error.kind() == io::ErrorKind::BrokenPipe)
    }

    /// True when the user's path is what is wrong (an existing file, a
    /// directory, a missing directory, a link loop), false for a write
    /// the system refused.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, OutputError::Write { .. })
    }

    fn write(path: &Path, error: io::Error) -> OutputError {
        OutputError::Write {
            target: Output::Path(path.to_path_buf()),
            error,
        }
    }
}

/// Writes `bytes` to standard output and flushes it.
pub fn write_stdout(bytes: &[u8]) -> Result<(), OutputError> {
    let mut out = io::stdout().lock();
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(|error| OutputError::Write {
            target: Output::Stdout,
            error,
        })
}

/// Writes `bytes` to `output` as the [module](self) describes; an existing
/// regular file is replaced only when `force`.
pub fn write_output(output: &Output, bytes: &[u8], force: bool) -> Result<(), OutputError> {
    match output {
        Output::Stdout => write_stdout(bytes),
        Output::Path(path) => write_path(path, bytes, force),
    }
}

/// Checks, before any work is done, that `output` can be written: what
/// [`write_output`] would refuse (an existing file without `force`, a
/// directory, a missing directory, a link loop) is refused now.
pub fn check_output(output: &Output, force: bool) -> Result<(), OutputError> {
    let Output::Path(path) = output else {
        return Ok(());
    };
    let target = follow_links(path)?;
    match fs::metadata(&target) {
        Ok(m) if m.is_dir() => Err(OutputError::Directory {
            path: path.to_path_buf(),
        }),
        Ok(m) if m.is_file() && !force => Err(OutputError::Exists { path: target }),
        Ok(_) => Ok(()),
        Err(_) if !parent_dir(&target).is_dir() => Err(OutputError::NoDirectory {
            path: path.to_path_buf(),
            dir: parent_dir(&target).to_path_buf(),
        }),
        Err(_) => Ok(()),
    }
}

/// [`write_output`] to a path (`-` is a file named `-` here).
pub fn write_path(path: &Path, bytes: &[u8], force: bool) -> Result<(), OutputError> {
    let target = follow_links(path)?;
    match fs::metadata(&target) {
        Ok(m) if m.is_dir() => Err(OutputError::Directory {
            path: path.to_path_buf(),
        }),
        Ok(m) if m.is_file() => {
            if !force {
                return Err(OutputError::Exists { path: target });
            }
            replace_file(&target, bytes, m.permissions())
        }
        Ok(_) => write_through(&target, bytes),
        Err(e) if e.kind() == io::ErrorKind::NotFound => create_file(path, &target, bytes, force),
        Err(e) => Err(OutputError::write(&target, e)),
    }
}

/// The path at the end of `path`'s chain of symbolic links (the path
/// itself when it is no link; a link to a missing file gives that file).
fn follow_links(path: &Path) -> Result<PathBuf, OutputError> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = fs::read_link(&current).map_err(|e| OutputError::write(&current, e))?;
                current = if next.is_absolute() {
                    next
                } else {
                    parent_dir(&current).join(next)
                };
            }
            _ => return Ok(current),
        }
    }
    Err(OutputError::LinkLoop {
        path: path.to_path_buf(),
    })
}

/// A FIFO or a device: opened for writing and written in place.
fn write_through(target: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = OpenOptions::new()
        .write(true)
        .open(target)
        .map_err(|e| OutputError::write(target, e))?;
    f.write_all(bytes)
        .and_then(|()| f.flush())
        .map_err(|e| OutputError::write(target, e))
}

/// The whole of `bytes` in a fresh temporary file next to `target`, synced.
fn temporary_copy(target: &Path, bytes: &[u8]) -> Result<PathBuf, OutputError> {
    let tmp = temp_path_for(target).map_err(|_| OutputError::Directory {
        path: target.to_path_buf(),
    })?;
    let written = (|| -> io::Result<()> {
        let mut f = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    match written {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(OutputError::write(target, e))
        }
    }
}

/// An existing regular file (`--force`): a temporary copy with its
/// permissions, renamed over it.
fn replace_file(target: &Path, bytes: &[u8], perms: fs::Permissions) -> Result<(), OutputError> {
    let tmp = temporary_copy(target, bytes)?;
    let mode = fs::Permissions::from_mode(perms.mode() & 0o7777);
    let renamed = fs::set_permissions(&tmp, mode).and_then(|()| fs::rename(&tmp, target));
    if let Err(e) = renamed {
        let _ = fs::remove_file(&tmp);
        return Err(OutputError::write(target, e));
    }
    sync_dir(parent_dir(target));
    Ok(())
}

/// A new file: a temporary copy hard-linked to the name, which fails if
/// the name was taken meanwhile (no file is replaced unasked). Where the
/// filesystem has no hard links the copy is renamed instead.
fn create_file(given: &Path, target: &Path, bytes: &[u8], force: bool) -> Result<(), OutputError> {
    let dir = parent_dir(target);
    if !dir.is_dir() {
        return Err(OutputError::NoDirectory {
            path: given.to_path_buf(),
            dir: dir.to_path_buf(),
        });
    }
    let tmp = temporary_copy(target, bytes)?;
    let placed = match fs::hard_link(&tmp, target) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists && !force => Err(OutputError::Exists {
            path: target.to_path_buf(),
        }),
        Err(_) => fs::rename(&tmp, target).map_err(|e| OutputError::write(target, e)),
    };
    let _ = fs::remove_file(&tmp);
    placed?;
    sync_dir(dir);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dash_is_standard_output() {
        assert_eq!(Output::from_arg(Path::new("-")), Output::Stdout);
        assert_eq!(
            Output::from_arg(Path::new("./-")),
            Output::Path(PathBuf::from("./-"))
        );
    }

    #[test]
    fn a_new_file_is_written_and_an_existing_one_needs_force() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.csv");
        write_path(&path, b"one", false).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"one");
        let e = write_path(&path, b"two", false).unwrap_err();
        assert!(matches!(e, OutputError::Exists { .. }), "{e}");
        assert!(e.to_string().contains("--force"), "{e}");
        assert_eq!(fs::read(&path).unwrap(), b"one");
        write_path(&path, b"two", true).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"two");
        // No temporary file is left behind.
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn forced_replacement_keeps_the_permissions() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.csv");
        fs::write(&path, "old").unwrap();
        fs::set_permissions(&path, fs::Permissions::from_mode(0o640)).unwrap();
        write_path(&path, b"new", true).unwrap();
        let mode = fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn a_symlink_is_followed_not_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("target.csv", &link).unwrap();
        // A dangling link: the file it names is created.
        write_path(&link, b"one", false).unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read(&target).unwrap(), b"one");
        write_path(&link, b"two", true).unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read(&target).unwrap(), b"two");
    }

    #[test]
    fn a_link_loop_and_a_directory_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a");
        std::os::unix::fs::symlink("b", &a).unwrap();
        std::os::unix::fs::symlink("a", dir.path().join("b")).unwrap();
        assert!(matches!(
            write_path(&a, b"x", true),
            Err(OutputError::LinkLoop { .. })
        ));
        assert!(matches!(
            write_path(dir.path(), b"x", true),
            Err(OutputError::Directory { .. })
        ));
        let missing = dir.path().join("no/such/dir/file.csv");
        let e = write_path(&missing, b"x", false).unwrap_err();
        assert!(
            e.is_bad_input() && e.to_string().contains("does not exist"),
            "{e}"
        );
    }

    #[test]
    fn a_device_is_written_through() {
        use std::os::unix::fs::FileTypeExt;
        write_path(Path::new("/dev/null"), b"x", false).unwrap();
        assert!(fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device());
        let e = write_path(Path::new("/dev/full"), b"x", false).unwrap_err();
        assert!(!e.is_bad_input(), "{e}");
    }
}
