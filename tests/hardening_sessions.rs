//! Issue #18 items 4–8: the worker's session lock, half-written temporary
//! files swept, tampered checkpoints, contradicting settings and corrupt
//! session files — each probe of the issue as a regression test on the
//! real binary.

mod cli_support;

use std::fs::OpenOptions;
use std::io::Write;
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};
use std::process::Output;

use cli_support::{failure, home, json, manifest, run_args, wingbeat};

/// A small sweep: 3 speeds, 2 mesh points per variable, coarse resolution.
const SMALL_SWEEP: [&str; 4] = [
    "speeds=4:12:4",
    "mesh.points_per_variable=2",
    "resolution.elements=16",
    "resolution.timesteps=100",
];

fn run_in(home: &Path, dir: &Path, extra: &[&str]) -> Output {
    let mut args = run_args("cruise-speed-sweep", &SMALL_SWEEP, extra);
    args.extend(["--session".into(), dir.display().to_string()]);
    wingbeat(home, &args)
}

fn resume_args(dir: &Path) -> Vec<String> {
    let session = dir.display().to_string();
    [
        "run",
        "cruise-speed-sweep",
        "--resume",
        "--session",
        &session,
        "--json",
    ]
    .map(String::from)
    .to_vec()
}

fn resume(home: &Path, dir: &Path) -> Output {
    wingbeat(home, &resume_args(dir))
}

/// A pid no process has (a child that has been reaped).
fn dead_pid() -> u32 {
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

/// A finished small sweep in `home/name`, then made to look as if its
/// worker had been killed: `running` with a dead pid (shown `interrupted`).
fn interrupted_session(home: &Path, name: &str) -> (PathBuf, serde_json::Value) {
    let dir = home.join(name);
    let results = json(&run_in(home, &dir, &["--json"]));
    let mut m = manifest(&dir);
    m["status"] = "running".into();
    m["pid"] = dead_pid().into();
    m["finished"] = serde_json::Value::Null;
    std::fs::write(dir.join("manifest.json"), m.to_string()).unwrap();
    (dir, results)
}

#[test]
fn two_resumes_at_once_both_ran() {
    let home = home("hardening", "worker-lock");
    let (dir, _) = interrupted_session(&home, "s");
    // Another worker holds the session (as a `--resume` started a moment
    // earlier would): its lock, with its pid inside.
    let mut held = OpenOptions::new()
        .create(true)
        .truncate(true)
        .write(true)
        .open(dir.join(".worker.lock"))
        .unwrap();
    // SAFETY: flock on a descriptor we own.
    assert_eq!(
        unsafe { libc::flock(held.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) },
        0
    );
    write!(held, "{}", std::process::id()).unwrap();
    let err = failure(&resume(&home, &dir), 2);
    assert!(
        err.contains(&format!("pid {}", std::process::id())) && err.contains("being worked on"),
        "{err}"
    );
    assert_eq!(
        manifest(&dir)["status"],
        "running",
        "the refused worker left it alone"
    );
    drop(held);
    let resumed = json(&resume(&home, &dir));
    assert_eq!(resumed["points"].as_array().unwrap().len(), 3);
    assert_eq!(manifest(&dir)["status"], "finished");
}

/// Issue 18 item 4, as probed: two `--resume` started together. The
/// session's checkpoints are removed so the work takes seconds; exactly one
/// resume runs it, the other is refused (exit 2) naming the holder's pid —
/// by its lock, or by its heartbeat when it plans after the winner started.
#[test]
fn two_resumes_started_together_both_ran() {
    let home = home("hardening", "resume-race");
    let (dir, _) = interrupted_session(&home, "s");
    std::fs::remove_dir_all(dir.join("checkpoints")).unwrap();
    let start = || {
        std::process::Command::new(cli_support::bin())
            .args(resume_args(&dir))
            .env("WINGBEAT_HOME", &home)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (start(), start());
    let pids = [a.id(), b.id()];
    let outs = [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()];
    let codes: Vec<_> = outs.iter().map(|o| o.status.code()).collect();
    let ran = codes.iter().position(|c| *c == Some(0));
    let refused = codes.iter().position(|c| *c == Some(2));
    let (Some(ran), Some(refused)) = (ran, refused) else {
        panic!("exit codes {codes:?}: exactly one must run and one be refused");
    };
    let err = String::from_utf8_lossy(&outs[refused].stderr);
    assert!(
        (err.contains("being worked on") || err.contains("still running"))
            && err.contains(&format!("pid {}", pids[ran])),
        "{err}"
    );
    assert_eq!(json(&outs[ran])["points"].as_array().unwrap().len(), 3);
    assert_eq!(manifest(&dir)["status"], "finished");
}

#[test]
fn half_written_temp_files_stayed_in_the_session() {
    let home = home("hardening", "sweep");
    let (dir, _) = interrupted_session(&home, "s");
    let dead = dead_pid();
    let left = [
        dir.join(format!(".results.json.tmp.{dead}.3")),
        dir.join("checkpoints")
            .join(format!(".p000-c0001.json.tmp.{dead}.0")),
    ];
    for f in &left {
        std::fs::write(f, "{\"half").unwrap();
    }
    json(&resume(&home, &dir));
    for f in &left {
        assert!(!f.exists(), "{} was left behind", f.display());
    }
}

#[test]
fn tampered_or_misplaced_checkpoints_were_trusted() {
    let home = home("hardening", "checkpoints");
    let (dir, finished) = interrupted_session(&home, "s");
    let ck = dir.join("checkpoints");
    // The probe of the issue: one unit emptied, another unit's copied over.
    std::fs::write(ck.join("p000-c0000.json"), "{\"outcomes\": []}").unwrap();
    std::fs::copy(ck.join("p001-c0000.json"), ck.join("p002-c0000.json")).unwrap();
    std::fs::remove_file(dir.join("results.json")).unwrap();
    let out = resume(&home, &dir);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let resumed = json(&out);
    for (unit, why) in [
        ("p000-c0000", "computing the unit again"),
        ("p002-c0000", "it is the checkpoint of unit p001-c0000"),
    ] {
        assert!(
            err.contains(&format!("warning: checkpoint {unit}")) && err.contains(why),
            "{err}"
        );
    }
    assert_eq!(
        err.matches("warning: checkpoint").count(),
        2,
        "only the two tampered units are recomputed: {err}"
    );
    assert_eq!(
        cli_support::comparable(resumed)["points"],
        cli_support::comparable(finished)["points"],
        "the recomputed units give the uninterrupted results"
    );
}

/// A directory where a file should go: every write of that file fails
/// (an injected write failure, as a full disk gives).
fn block_file(path: &Path) {
    std::fs::create_dir_all(path.join("blocked")).unwrap();
}

#[test]
fn a_full_disk_stopped_a_run_for_good() {
    let home = home("hardening", "full-disk");
    let (dir, finished) = interrupted_session(&home, "s");
    let id = finished["points"][0]["solutions"][0]["id"]
        .as_str()
        .unwrap();
    let histories = dir.join(format!("histories-{id}.json"));
    std::fs::remove_file(&histories).unwrap();
    std::fs::remove_file(dir.join("results.json")).unwrap();
    block_file(&histories);
    let err = failure(&resume(&home, &dir), 1);
    assert!(err.contains(&format!("histories-{id}.json")), "{err}");
    // The results were written first; the session says what failed.
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    assert_eq!(results["points"], finished["points"]);
    let m = manifest(&dir);
    assert_eq!(m["status"], "failed", "{m}");
    assert!(m["message"].as_str().unwrap().contains("histories-"), "{m}");
    // Once there is room, --resume finishes it.
    std::fs::remove_dir_all(&histories).unwrap();
    json(&resume(&home, &dir));
    assert_eq!(manifest(&dir)["status"], "finished");
    assert!(histories.is_file());
}

#[test]
fn contradicting_settings_were_silently_ignored() {
    let home = home("hardening", "contradictions");
    for (sets, first, second) in [
        (
            vec!["speeds=4", "fixed.speed_ms=5"],
            "fixed.speed_ms=5",
            "--set speeds=4",
        ),
        (
            vec!["speeds=4", "bounds.speed_ms=5:10"],
            "bounds.speed_ms=5:10",
            "--set speeds=4",
        ),
        (
            vec!["fixed.speed_ms=5"],
            "fixed.speed_ms=5",
            "the study's speeds",
        ),
        (
            vec!["fixed.stroke_plane_deg=10", "bounds.stroke_plane_deg=0:20"],
            "fixed.stroke_plane_deg=10",
            "--set bounds.stroke_plane_deg=0:20",
        ),
    ] {
        let err = failure(
            &wingbeat(&home, &run_args("cruise-speed-sweep", &sets, &[])),
            2,
        );
        assert!(
            err.contains(&format!("--set {first} contradicts {second}")),
            "{sets:?}: {err}"
        );
    }
    let sessions = home.join("sessions");
    let left = std::fs::read_dir(&sessions).map(|d| d.count()).unwrap_or(0);
    assert_eq!(left, 0, "a refused run leaves no session behind");
}

#[test]
fn corrupt_result_files_misled_show_and_export() {
    let home = home("hardening", "corrupt");
    let dir = home.join("s");
    json(&run_in(&home, &dir, &["--json"]));
    let session = dir.display().to_string();
    let good = std::fs::read(dir.join("results.json")).unwrap();

    // A garbage progress.json: show still shows the intact results.
    std::fs::write(dir.join("progress.json"), "\u{1b}[2Jgarbage").unwrap();
    let out = wingbeat(&home, &["show", &session]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("warning: cannot parse") && err.contains("progress.json"),
        "{err}"
    );
    let shown = String::from_utf8_lossy(&out.stdout);
    assert!(
        shown.contains("finished") && shown.contains("P (W)"),
        "{shown}"
    );

    // A garbage results.json: show and export name the file and what is wrong.
    std::fs::write(dir.join("results.json"), "{\"points\": 7").unwrap();
    let out = wingbeat(&home, &["show", &session]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("warning: cannot parse") && err.contains("results.json"),
        "{err}"
    );
    let out = wingbeat(&home, &["export", &session, "--what", "solutions"]);
    let err = failure(&out, 1);
    assert!(
        err.contains("results.json") && !err.contains("no results yet"),
        "{err}"
    );
    std::fs::write(dir.join("results.json"), good).unwrap();
}

/// The session directories under `home`'s sessions root.
fn sessions_in(home: &Path) -> usize {
    std::fs::read_dir(home.join("sessions"))
        .map(|d| d.count())
        .unwrap_or(0)
}

#[test]
fn a_bad_from_or_solution_left_a_failed_session_behind() {
    let home = home("hardening", "from");
    let dir = home.join("s");
    json(&run_in(&home, &dir, &["--json"]));
    let from = dir.display().to_string();
    for (args, needle) in [
        (vec!["--from", "no-such-session"], "no-such-session"),
        (
            vec!["--from", &from, "--solution", "9.9"],
            "--solution 9.9: no such solution",
        ),
    ] {
        let run = run_args("wake-min-power-cruise", &[], &args);
        let err = failure(&wingbeat(&home, &run), 2);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(sessions_in(&home), 0, "{args:?} left a session behind");
    }
}

#[test]
fn resume_with_another_study_silently_resumed_the_sessions_own() {
    let home = home("hardening", "resume-other");
    let (dir, _) = interrupted_session(&home, "s");
    let session = dir.display().to_string();
    let out = wingbeat(
        &home,
        &["run", "pronation-scan", "--resume", "--session", &session],
    );
    let err = failure(&out, 2);
    assert!(
        err.contains("holds the study `cruise-speed-sweep`, not `pronation-scan`"),
        "{err}"
    );
    assert_eq!(manifest(&dir)["status"], "running", "left as it was");
}

#[test]
fn escape_sequences_from_a_manifest_reached_the_terminal() {
    let home = home("hardening", "escapes");
    let dir = home.join("sessions").join("s");
    json(&run_in(&home, &dir, &["--json"]));
    let mut m = manifest(&dir);
    m["name"] = "\u{1b}]0;pwned\u{7}\u{1b}[2J".into();
    m["message"] = "\u{1b}[31mred\u{1b}[0m".into();
    std::fs::write(dir.join("manifest.json"), m.to_string()).unwrap();
    for args in [vec!["sessions"], vec!["show", "s"]] {
        let out = wingbeat(&home, &args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            !out.stdout.contains(&0x1b) && !out.stderr.contains(&0x1b),
            "{args:?} printed an escape sequence: {:?}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
}

#[test]
fn absurd_inputs_printed_numbers_hundreds_of_digits_long() {
    let home = home("hardening", "absurd");
    for (flag, value) in [("--frequency", "1e-300"), ("--speed", "1e-300")] {
        // A wingbeat near the thesis's Table 4, one value absurd.
        let wingbeat_args = "eval --speed 12 --frequency 9 --elevation 55 --pronation 17 \
                             --stroke-plane -15 --extension 0.4";
        let mut args: Vec<&str> = wingbeat_args.split_whitespace().collect();
        let at = args.iter().position(|a| *a == flag).unwrap();
        args[at + 1] = value;
        let out = wingbeat(&home, &args);
        for text in [&out.stdout, &out.stderr] {
            let text = String::from_utf8_lossy(text);
            let longest = text.lines().map(|l| l.chars().count()).max().unwrap_or(0);
            assert!(
                longest < 200,
                "{flag} {value}: a line of {longest} characters:\n{text}"
            );
        }
    }
}

#[test]
fn sessions_failed_on_a_read_only_home() {
    // /proc refuses new directories even to root: a home nothing can be
    // created in, as a read-only one.
    let out = std::process::Command::new(cli_support::bin())
        .arg("sessions")
        .env("WINGBEAT_HOME", "/proc/wingbeat-read-only-home")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("no sessions"), "{text}");
}

/// Issue 18 item 10: a wake whose memory is far beyond the machine's
/// (10⁸ releases of 256 points) started and ran until it died. It is
/// refused before a session exists, naming its settings and the limit.
#[test]
fn a_wake_far_beyond_the_machines_memory_started_anyway() {
    let home = home("hardening", "too-big");
    let sets = [
        "wake.control_points=256",
        "wake.steps_per_beat=100000",
        "wake.releases_per_beat=100000",
        "wake.beats=1000",
    ];
    let err = failure(
        &wingbeat(&home, &run_args("wake-min-power-cruise", &sets, &[])),
        2,
    );
    for needle in [
        "cannot fit in memory",
        "wake.control_points = 256",
        "wake.steps_per_beat = 100000",
        "wake.releases_per_beat = 100000",
        "wake.beats = 1000",
        "GiB available (",
    ] {
        assert!(err.contains(needle), "{needle:?} in {err}");
    }
    assert_eq!(sessions_in(&home), 0, "no session was created");
}

/// A big but feasible wake (10⁵ steps per beat) says its estimate before
/// it starts: read from its stderr, then the run is cancelled.
#[test]
fn a_big_wake_says_its_estimate_before_it_starts() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    let home = home("hardening", "big");
    let mut child = Command::new(cli_support::bin())
        .args(run_args(
            "wake-min-power-cruise",
            &["wake.steps_per_beat=100000"],
            &["--json"],
        ))
        .env("WINGBEAT_HOME", &home)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = BufReader::new(child.stderr.take().unwrap());
    let (tx, rx) = std::sync::mpsc::channel();
    let reader = std::thread::spawn(move || {
        for line in stderr.lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    let note = loop {
        match rx.recv_timeout(std::time::Duration::from_secs(120)) {
            Ok(line) if line.contains("a big run") => break line,
            Ok(_) => {}
            Err(e) => {
                let _ = child.kill();
                panic!("no estimate on stderr: {e}");
            }
        }
    };
    // SAFETY: a signal to the child this test started.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) };
    child.wait().unwrap();
    reader.join().unwrap();
    assert!(
        note.contains("vortex-pair evaluations") && note.contains("300000 time steps"),
        "{note}"
    );
    assert!(note.contains("GiB of memory"), "{note}");
}
