//! `wingbeat cancel SESSION…` and `wingbeat rm SESSION…`: what the
//! workbench's cancel and delete keys do, from the shell.
//!
//! Cancel sends SIGTERM to the session's worker
//! ([`crate::job::launch::cancel`]) and waits until the manifest says the
//! run ended (`cancelled`, with its checkpoints kept for `--resume`). Rm
//! deletes a session only when it is a directory of the sessions
//! directory (never a path elsewhere, e.g. a `slurm --dir` session), asks
//! first unless `--yes`, and refuses a running session unless `--force`,
//! which cancels it first.

use clap::Args;
use clap_complete::ArgValueCompleter;
use std::io::{BufRead, IsTerminal};
use std::path::Path;
use std::time::{Duration, Instant};

use super::error::{CliError, CliResult};
use crate::session::{self, job_process_alive, on_another_host, Session};

/// Arguments of `wingbeat cancel`.
#[derive(Debug, Args)]
pub struct CancelArgs {
    /// Sessions: path, id or unique id prefix.
    #[arg(required = true, add = ArgValueCompleter::new(super::complete::sessions))]
    pub sessions: Vec<String>,
    /// Seconds to wait for each worker to stop, 1–3600.
    #[arg(long, default_value_t = 60)]
    pub timeout: u64,
}

/// Arguments of `wingbeat rm`.
#[derive(Debug, Args)]
pub struct RmArgs {
    /// Sessions: path, id or unique id prefix.
    #[arg(required = true, add = ArgValueCompleter::new(super::complete::sessions))]
    pub sessions: Vec<String>,
    /// Delete without asking.
    #[arg(long, short = 'y')]
    pub yes: bool,
    /// Cancel a running session first (otherwise it is refused).
    #[arg(long)]
    pub force: bool,
}

/// How often a waiting cancel reads the manifest.
const POLL: Duration = Duration::from_millis(100);

/// The sessions directory and every session named, opened (a missing one
/// refused before anything is done).
fn open_all(queries: &[String]) -> CliResult<(std::path::PathBuf, Vec<Session>)> {
    let root = session::sessions_root()?;
    let sessions = queries
        .iter()
        .map(|q| Session::open(&root, q).map_err(CliError::NamedSession))
        .collect::<CliResult<_>>()?;
    Ok((root, sessions))
}

/// True while the session's worker runs on this machine.
fn running(s: &Session) -> CliResult<bool> {
    let m = s.manifest()?;
    Ok(m.status.is_active() && (on_another_host(&m) || job_process_alive(&m)))
}

/// SIGTERM to the worker of `s` and wait, at most `timeout`, for it to
/// end; the status it ended with.
fn cancel_one(root: &Path, s: &Session, timeout: Duration) -> CliResult<session::Status> {
    let m = s.manifest()?;
    if !m.status.is_active() || (!on_another_host(&m) && !job_process_alive(&m)) {
        return Err(CliError::BadInput(format!(
            "session {} is not running (status: {}); nothing to cancel",
            s.id(),
            s.effective_status(std::time::SystemTime::now())?
        )));
    }
    let pid = m.pid.unwrap_or_default();
    if on_another_host(&m) {
        return Err(CliError::BadInput(format!(
            "session {} runs on {} (pid {pid}), not on this machine: cancel it there, or with \
             `scancel` for a SLURM job",
            s.id(),
            m.host.as_deref().unwrap_or("another host")
        )));
    }
    crate::job::launch::cancel(root, s.id(), pid)?;
    let start = Instant::now();
    loop {
        let m = s.manifest()?;
        if !m.status.is_active() || !job_process_alive(&m) {
            return s
                .effective_status(std::time::SystemTime::now())
                .map_err(Into::into);
        }
        if start.elapsed() > timeout {
            return Err(CliError::Failure(format!(
                "session {}: worker {pid} got SIGTERM but is still running after {} s",
                s.id(),
                timeout.as_secs()
            )));
        }
        std::thread::sleep(POLL);
    }
}

/// Run `wingbeat cancel`.
pub fn cancel(args: &CancelArgs) -> CliResult {
    if !(1..=3600).contains(&args.timeout) {
        return Err(CliError::BadInput(format!(
            "--timeout {} is out of range (allowed: 1–3600 seconds)",
            args.timeout
        )));
    }
    let (root, sessions) = open_all(&args.sessions)?;
    for s in &sessions {
        let status = cancel_one(&root, s, Duration::from_secs(args.timeout))?;
        outln!("{} {status}", s.id())?;
    }
    Ok(())
}

/// Refuses a session that is not a directory of the sessions directory.
fn check_in_root(root: &Path, s: &Session) -> CliResult {
    let root = std::fs::canonicalize(root)
        .map_err(|e| CliError::Failure(format!("cannot resolve {}: {e}", root.display())))?;
    if s.path().parent() != Some(root.as_path()) {
        return Err(CliError::BadInput(format!(
            "{} is not in the sessions directory {}: wingbeat rm deletes only sessions there \
             (delete this one yourself)",
            s.path().display(),
            root.display()
        )));
    }
    Ok(())
}

/// Asks on the terminal whether to delete `s`.
fn confirm(s: &Session) -> CliResult<bool> {
    if !std::io::stdin().is_terminal() {
        return Err(CliError::BadInput(format!(
            "wingbeat rm {}: give --yes to delete without asking (standard input is not a terminal)",
            s.id()
        )));
    }
    let m = s.manifest()?;
    note!(
        "delete session {} ({}, {})? [y/N]",
        s.id(),
        m.name,
        m.status
    );
    let mut answer = String::new();
    std::io::stdin()
        .lock()
        .read_line(&mut answer)
        .map_err(|e| CliError::Failure(format!("cannot read the answer: {e}")))?;
    Ok(matches!(answer.trim(), "y" | "Y" | "yes"))
}

/// Run `wingbeat rm`: every session is checked before any is deleted.
pub fn rm(args: &RmArgs) -> CliResult {
    let (root, sessions) = open_all(&args.sessions)?;
    for s in &sessions {
        check_in_root(&root, s)?;
        if !args.force && running(s)? {
            return Err(CliError::BadInput(format!(
                "session {} is running: `wingbeat cancel {}` first, or rm --force to cancel and delete it",
                s.id(),
                s.id()
            )));
        }
    }
    for s in sessions {
        if !args.yes && !confirm(&s)? {
            note!("kept {}", s.id());
            continue;
        }
        if running(&s)? {
            cancel_one(&root, &s, Duration::from_secs(60))?;
        }
        let id = s.id().to_string();
        s.delete()?;
        outln!("deleted {id}")?;
    }
    Ok(())
}
