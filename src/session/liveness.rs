//! Is the job behind a session still alive?
//!
//! A worker records its pid (and, on Linux, its process start time) in the
//! manifest and refreshes a heartbeat in `progress.json`. A manifest that
//! claims a job is active is not believed when the pid is gone, belongs to
//! a different (recycled) process, or the heartbeat has gone stale: such a
//! session is shown as [`Status::Interrupted`] and may be resumed.

use std::time::{Duration, SystemTime};

use super::manifest::{Manifest, Status};
use super::progress::Progress;
use super::time::parse_rfc3339;

/// Heartbeat age after which an active job counts as interrupted.
pub const DEFAULT_STALE_AFTER: Duration = Duration::from_secs(30);

/// True if a process with this pid exists (including ones owned by other
/// users: `EPERM` counts as alive). Pid 0 and pids that do not fit in a
/// `pid_t` are never alive.
#[cfg(unix)]
pub fn pid_alive(pid: u32) -> bool {
    let Ok(raw) = libc::pid_t::try_from(pid) else {
        return false;
    };
    if raw <= 0 {
        return false;
    }
    // SAFETY: signal 0 performs only the existence and permission checks.
    if unsafe { libc::kill(raw, 0) } == 0 {
        return true;
    }
    std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// On non-Unix platforms liveness cannot be checked; assume alive.
#[cfg(not(unix))]
pub fn pid_alive(pid: u32) -> bool {
    pid != 0
}

/// Fields of `/proc/PID/stat` after the parenthesised command name.
#[cfg(target_os = "linux")]
fn proc_stat_fields(pid: u32) -> Option<Vec<String>> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name may contain spaces and parentheses; it ends at the
    // last `)`.
    let rest = &text[text.rfind(')')? + 1..];
    Some(rest.split_whitespace().map(str::to_owned).collect())
}

/// Start time of process `pid` in clock ticks since boot (field 22 of
/// `/proc/PID/stat`), or `None` where unavailable.
pub fn process_start_time(pid: u32) -> Option<u64> {
    #[cfg(target_os = "linux")]
    {
        // Field 3 (state) is the first after the command name.
        proc_stat_fields(pid)?.get(22 - 3)?.parse().ok()
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = pid;
        None
    }
}

/// True if the process is a zombie (exited, not yet reaped).
fn is_zombie(pid: u32) -> bool {
    #[cfg(target_os = "linux")]
    {
        proc_stat_fields(pid)
            .and_then(|f| f.first().cloned())
            .is_some_and(|state| state == "Z" || state == "X")
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = pid;
        false
    }
}

/// True if the process recorded in the manifest is still running: the pid
/// exists, is not a zombie, and (when both are known) has the recorded
/// start time. Does not look at the heartbeat.
pub fn job_process_alive(manifest: &Manifest) -> bool {
    let Some(pid) = manifest.pid else {
        return false;
    };
    if !pid_alive(pid) || is_zombie(pid) {
        return false;
    }
    match (manifest.pid_start_time, process_start_time(pid)) {
        (Some(recorded), Some(actual)) => recorded == actual,
        _ => true,
    }
}

/// The status to show for a session, with the default staleness limit.
/// See [`effective_status_with`].
pub fn effective_status(
    manifest: &Manifest,
    progress: &Option<Progress>,
    now: SystemTime,
) -> Status {
    effective_status_with(manifest, progress, now, DEFAULT_STALE_AFTER)
}

/// The status to show for a session.
///
/// Terminal statuses and a `Pending` session without a pid (never
/// started) are returned as recorded. A `Running` session, or a `Pending`
/// one with a pid, is `Interrupted` when:
/// - it has no pid, or the process is gone ([`job_process_alive`]; not
///   checked for a worker on another host — a SLURM task on a compute node
///   — whose pid means nothing here), or
/// - its heartbeat is older than `stale_after`. The heartbeat is the one in
///   `progress` if that was written by the same pid, otherwise the later
///   of the manifest's `updated` and `started` times.
pub fn effective_status_with(
    manifest: &Manifest,
    progress: &Option<Progress>,
    now: SystemTime,
    stale_after: Duration,
) -> Status {
    let recorded = manifest.status;
    match (recorded, manifest.pid) {
        (Status::Running, None) => return Status::Interrupted,
        (Status::Running | Status::Pending, Some(_)) => {}
        _ => return recorded,
    }
    if !on_another_host(manifest) && !job_process_alive(manifest) {
        return Status::Interrupted;
    }
    let heartbeat = match progress {
        Some(p) if Some(p.pid) == manifest.pid => Some(p.heartbeat()),
        _ => [Some(&manifest.updated), manifest.started.as_ref()]
            .into_iter()
            .flatten()
            .filter_map(|t| parse_rfc3339(t).ok())
            .max(),
    };
    match heartbeat {
        Some(t) if now.duration_since(t).unwrap_or(Duration::ZERO) <= stale_after => recorded,
        _ => Status::Interrupted,
    }
}

/// True when the manifest names a worker host that is not this machine.
pub fn on_another_host(manifest: &Manifest) -> bool {
    match (&manifest.host, hostname()) {
        (Some(worker), Some(here)) => *worker != here,
        _ => false,
    }
}

/// This machine's host name, if it can be read.
pub fn hostname() -> Option<String> {
    #[cfg(unix)]
    {
        let mut buf = [0u8; 256];
        // SAFETY: the buffer is valid for `buf.len()` bytes.
        let rc = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
        if rc != 0 {
            return None;
        }
        let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
        let name = String::from_utf8_lossy(&buf[..end]).into_owned();
        (!name.is_empty()).then_some(name)
    }
    #[cfg(not(unix))]
    {
        std::env::var("COMPUTERNAME").ok()
    }
}

#[cfg(test)]
mod tests {
    use super::super::manifest::{Manifest, MANIFEST_SCHEMA_VERSION};
    use super::super::time::{format_rfc3339, unix_ms};
    use super::*;

    fn dead_pid() -> u32 {
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        pid
    }

    fn manifest(status: Status, pid: Option<u32>, updated: SystemTime) -> Manifest {
        let t = format_rfc3339(updated);
        Manifest {
            schema_version: MANIFEST_SCHEMA_VERSION,
            id: "id".into(),
            name: "n".into(),
            study: "s".into(),
            bird: "b".into(),
            overrides: vec![],
            program_version: "0".into(),
            status,
            created: t.clone(),
            updated: t,
            started: None,
            finished: None,
            pid,
            pid_start_time: pid.and_then(process_start_time),
            host: None,
            message: None,
            shard: None,
            partial: false,
            units: Vec::new(),
            missing_units: Vec::new(),
            merged_from: Vec::new(),
            provenance: None,
        }
    }

    fn progress(pid: u32, at: SystemTime) -> Option<Progress> {
        Some(Progress {
            schema_version: 1,
            units_done: 1,
            units_total: 2,
            best_objective: None,
            stage: "s".into(),
            updated: format_rfc3339(at),
            heartbeat_unix_ms: unix_ms(at),
            pid,
            stage_progress: None,
        })
    }

    #[test]
    fn own_and_dead_pids() {
        let me = std::process::id();
        assert!(pid_alive(me));
        assert!(!pid_alive(dead_pid()));
        assert!(!pid_alive(0));
        assert!(!pid_alive(u32::MAX));
        #[cfg(target_os = "linux")]
        {
            assert!(process_start_time(me).is_some());
            assert!(pid_alive(1), "init exists (EPERM or not)");
        }
    }

    #[test]
    fn a_worker_on_another_host_is_judged_by_its_heartbeat() {
        let now = SystemTime::now();
        let remote = dead_pid(); // means nothing here: the worker runs elsewhere
        let mut m = manifest(Status::Running, Some(remote), now);
        m.host = Some("compute-node-that-is-not-this-one".into());
        assert_eq!(
            effective_status(&m, &progress(remote, now), now),
            Status::Running
        );
        let old = now - Duration::from_secs(120);
        assert_eq!(
            effective_status(&m, &progress(remote, old), now),
            Status::Interrupted
        );
        m.host = hostname();
        assert_eq!(
            effective_status(&m, &progress(remote, now), now),
            Status::Interrupted,
            "on this host the dead pid counts"
        );
    }

    #[test]
    fn dead_pid_is_interrupted_and_own_pid_is_running() {
        let now = SystemTime::now();
        let dead = dead_pid();
        let m = manifest(Status::Running, Some(dead), now);
        assert_eq!(
            effective_status(&m, &progress(dead, now), now),
            Status::Interrupted
        );
        let m = manifest(Status::Pending, Some(dead), now);
        assert_eq!(effective_status(&m, &None, now), Status::Interrupted);
        let me = std::process::id();
        let m = manifest(Status::Running, Some(me), now);
        assert_eq!(
            effective_status(&m, &progress(me, now), now),
            Status::Running
        );
        assert_eq!(effective_status(&m, &None, now), Status::Running);
    }

    #[test]
    fn stale_heartbeat_is_interrupted() {
        let me = std::process::id();
        let now = SystemTime::now();
        let old = now - Duration::from_secs(120);
        let m = manifest(Status::Running, Some(me), old);
        assert_eq!(
            effective_status(&m, &progress(me, old), now),
            Status::Interrupted
        );
        // Without progress the manifest's own timestamps are the heartbeat.
        assert_eq!(effective_status(&m, &None, now), Status::Interrupted);
        // A fresh heartbeat from the same pid wins over an old manifest.
        assert_eq!(
            effective_status(&m, &progress(me, now), now),
            Status::Running
        );
        // Progress left by a previous run (other pid) is ignored.
        assert_eq!(
            effective_status(&m, &progress(me + 1, now), now),
            Status::Interrupted
        );
        // A custom limit.
        let limit = Duration::from_secs(600);
        assert_eq!(
            effective_status_with(&m, &None, now, limit),
            Status::Running
        );
    }

    #[test]
    fn recycled_pid_is_not_the_job() {
        let now = SystemTime::now();
        let mut m = manifest(Status::Running, Some(std::process::id()), now);
        if let Some(t) = m.pid_start_time {
            m.pid_start_time = Some(t + 1);
            assert!(!job_process_alive(&m));
            assert_eq!(effective_status(&m, &None, now), Status::Interrupted);
        }
    }

    #[test]
    fn terminal_and_unstarted_statuses_are_kept() {
        let now = SystemTime::now();
        let dead = dead_pid();
        for s in [
            Status::Finished,
            Status::Failed,
            Status::Cancelled,
            Status::Interrupted,
        ] {
            let m = manifest(s, Some(dead), now - Duration::from_secs(9999));
            assert_eq!(effective_status(&m, &None, now), s);
        }
        let m = manifest(Status::Pending, None, now - Duration::from_secs(9999));
        assert_eq!(effective_status(&m, &None, now), Status::Pending);
        let m = manifest(Status::Running, None, now);
        assert_eq!(effective_status(&m, &None, now), Status::Interrupted);
    }

    #[test]
    fn hostname_is_available() {
        #[cfg(unix)]
        assert!(hostname().is_some());
    }
}
