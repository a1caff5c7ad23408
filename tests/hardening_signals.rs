//! Issue #18 item 3: a signal stops every long loop of a run — wake steps,
//! field planes, a scan, refinement, a merge — within a second, and the
//! session says `cancelled`; and the wake stage keeps its heartbeat fresh so
//! a long wake is not shown as interrupted.
//!
//! The wake tests fail on the build before the fix (the wake ran on for
//! a minute and wrote no progress); refinement, scans and merges stopped in
//! time already and are kept as regression tests of the same promise. To
//! run them against another build: `WINGBEAT_TEST_BIN=path/to/wingbeat`.
//!
//! Each test runs the real binary, waits (by what the session says on disk,
//! never by a fixed sleep) until the run is inside the loop under test,
//! signals it and measures how long it takes to exit. The bound,
//! [`STOP_WITHIN`], is three times the promised second, for a machine shared
//! with other builds; every loop stopped after 10–60 s before the fix.

mod cli_support;

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

use cli_support::{bin, home, manifest, run_args, wingbeat};
use wingbeat::session::{effective_status_with, Manifest, Progress, Status};

/// How long a signalled run may take to exit (the promise is one second).
const STOP_WITHIN: Duration = Duration::from_secs(3);
/// How long a run may take to reach the loop under test.
const REACH_WITHIN: Duration = Duration::from_secs(120);

/// `wingbeat ARGS…` running in the background, its output in files.
struct Running {
    child: Child,
    stderr: PathBuf,
}

fn start(home: &Path, args: &[String]) -> Running {
    let stderr = home.join(format!("stderr-{}.txt", args.len()));
    let child = Command::new(bin())
        .args(args)
        .env("WINGBEAT_HOME", home)
        .stdin(Stdio::null())
        .stdout(File::create(home.join("stdout.txt")).unwrap())
        .stderr(File::create(&stderr).unwrap())
        .spawn()
        .expect("start wingbeat");
    Running { child, stderr }
}

impl Running {
    /// Waits until `progress.json` of `session` satisfies `ready`.
    fn wait_for(&mut self, session: &Path, what: &str, ready: impl Fn(&Progress) -> bool) {
        let deadline = Instant::now() + REACH_WITHIN;
        loop {
            if let Ok(Some(p)) = Progress::read(&session.join("progress.json")) {
                if p.pid == self.child.id() && ready(&p) {
                    return;
                }
            }
            if let Some(status) = self.child.try_wait().unwrap() {
                panic!(
                    "wingbeat ended ({status}) before {what}: {}",
                    std::fs::read_to_string(&self.stderr).unwrap_or_default()
                );
            }
            assert!(Instant::now() < deadline, "never reached {what}");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Sends `signal` and returns how long the process took to exit, and its
    /// exit code and stderr.
    fn signal(mut self, signal: libc::c_int) -> (Duration, Option<i32>, String) {
        let pid = self.child.id() as libc::pid_t;
        let sent = Instant::now();
        // SAFETY: kill(2) on our own child, which has not been reaped.
        assert_eq!(unsafe { libc::kill(pid, signal) }, 0);
        let status = loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                break status;
            }
            if sent.elapsed() > Duration::from_secs(120) {
                let _ = self.child.kill();
                panic!("still running two minutes after signal {signal}");
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let took = sent.elapsed();
        let stderr = std::fs::read_to_string(&self.stderr).unwrap_or_default();
        (took, status.code(), stderr)
    }
}

/// The run stopped within [`STOP_WITHIN`], exited 1 saying so, and its
/// session records `cancelled`.
fn assert_cancelled(session: &Path, (took, code, stderr): (Duration, Option<i32>, String)) {
    assert!(
        took <= STOP_WITHIN,
        "took {took:?} to stop (allowed {STOP_WITHIN:?}); stderr: {stderr}"
    );
    assert_eq!(code, Some(1), "stderr: {stderr}");
    assert!(stderr.contains("cancelled"), "{stderr}");
    let m = manifest(session);
    assert_eq!(m["status"], "cancelled", "{m}");
}

/// [`assert_cancelled`], and the run says how to continue its kept work.
fn assert_cancelled_resumable(session: &Path, stopped: (Duration, Option<i32>, String)) {
    assert!(stopped.2.contains("--resume"), "{}", stopped.2);
    assert_cancelled(session, stopped);
    assert_eq!(manifest(session)["message"], "cancelled by signal");
}

fn with_session(mut args: Vec<String>, session: &Path) -> Vec<String> {
    args.extend(["--session".into(), session.display().to_string()]);
    args
}

/// A wake study file: the gliding wing of `wake-glide` at one c_l, with
/// `planes` field planes of 401 × 401 nodes behind it and `[wake]` as given.
fn glide_study(dir: &Path, planes: usize, wake: &str) -> PathBuf {
    let path = dir.join("glide.toml");
    let x: Vec<String> = (0..planes)
        .map(|i| format!("{:.2}", -0.2 - 0.05 * i as f64))
        .collect();
    std::fs::write(
        &path,
        format!(
            "name = \"glide-test\"\nkind = \"wake\"\ndescription = \"test\"\nthesis = \"§5.6.2\"\n\
             bird = \"pigeon\"\nsource = {{ kind = \"glide\", lift_coefficients = [0.6] }}\n\
             planes_x_m = [{}]\nplane_half_width_m = 0.6\nplane_nodes = 401\n\
             [wake]\n{wake}\n",
            x.join(", ")
        ),
    )
    .unwrap();
    path
}

/// The session `s` of `home` and `wingbeat run` of [`glide_study`] into it.
fn glide_run(home: &Path, planes: usize, wake: &str) -> (PathBuf, Vec<String>) {
    let study = glide_study(home, planes, wake);
    let session = home.join("s");
    let args = vec!["run".to_string(), study.display().to_string()];
    (session.clone(), with_session(args, &session))
}

#[test]
fn a_wake_run_ignored_sigterm_and_sigint() {
    let home = home("signals", "wake-steps");
    for (name, signal) in [("term", libc::SIGTERM), ("int", libc::SIGINT)] {
        let session = home.join(name);
        let args = run_args(
            "wake-glide",
            &["wake.control_points=64"],
            &["--threads", "1"],
        );
        let mut run = start(&home, &with_session(args, &session));
        run.wait_for(&session, "the wake steps", |p| {
            p.stage == "wake" && p.units_done >= 3 && p.units_done < p.units_total
        });
        assert_cancelled_resumable(&session, run.signal(signal));
    }
}

#[test]
fn field_planes_ignored_a_signal_and_the_wake_stage_wrote_no_heartbeat() {
    let home = home("signals", "field-planes");
    // 30 × 403² grid nodes against the markers of 16 filaments per wing:
    // about half a minute of field planes on this machine.
    let (session, args) = glide_run(&home, 30, "control_points = 16");
    let mut run = start(&home, &args);
    run.wait_for(&session, "the field planes", |p| {
        p.stage == "wake" && p.units_total > 0 && p.units_done == p.units_total
    });
    // No step reports now: only the heartbeat thread keeps the session alive.
    let first = Progress::read(&session.join("progress.json"))
        .unwrap()
        .unwrap();
    run.wait_for(&session, "a fresh heartbeat", |p| {
        p.heartbeat_unix_ms >= first.heartbeat_unix_ms + 4000
    });
    let m: Manifest = serde_json::from_value(manifest(&session)).unwrap();
    let p = Progress::read(&session.join("progress.json")).unwrap();
    let later = SystemTime::now() + Duration::from_secs(20);
    assert_eq!(
        effective_status_with(&m, &p, later, Duration::from_secs(30)),
        Status::Running,
        "a wake 20 s from now must still count as running: {p:?}"
    );
    assert_cancelled_resumable(&session, run.signal(libc::SIGTERM));
}

/// `wingbeat run STUDY --set SETS… --threads 1` in the session `s` of a
/// fresh home, once its progress says it is in `stage`.
fn one_thread_run_in(test: &str, study: &str, sets: &[&str], stage: &str) -> (Running, PathBuf) {
    let home = home("signals", test);
    let session = home.join("s");
    let args = run_args(study, sets, &["--threads", "1"]);
    let mut run = start(&home, &with_session(args, &session));
    run.wait_for(&session, stage, |p| p.stage == stage && p.units_done > 5);
    (run, session)
}

/// Search and refinement settings whose refinement takes about ten seconds.
const SLOW_REFINEMENT: [&str; 4] = [
    "speeds=4:12:4",
    "mesh.points_per_variable=2",
    "resolution.elements=64",
    "resolution.timesteps=2000",
];

#[test]
fn refinement_stops_within_a_second_of_sigint() {
    let (mut run, session) =
        one_thread_run_in("refine", "cruise-speed-sweep", &SLOW_REFINEMENT, "refine");
    // progress.json counts the stage's own steps: 3 speeds, each refined
    // and then warm-started.
    run.wait_for(&session, "the refine stage's own progress", |p| {
        p.stage_progress
            .as_ref()
            .is_some_and(|s| s.total == 6 && s.detail.ends_with("/3 warm-started"))
    });
    let shown = wingbeat(
        session.parent().unwrap(),
        &["show", session.to_str().unwrap()],
    );
    let shown = String::from_utf8_lossy(&shown.stdout);
    assert!(
        shown.contains("stage refine (") && shown.contains("/3 points refined"),
        "`wingbeat show` names the refine stage's points: {shown}"
    );
    std::thread::sleep(Duration::from_millis(300)); // well inside a refinement
    assert_cancelled_resumable(&session, run.signal(libc::SIGINT));
}

#[test]
fn a_scan_stops_within_a_second_of_sigterm() {
    let sets = ["parameters.step_deg=0.01", "resolution.timesteps=2000"];
    let (run, session) = one_thread_run_in("scan", "pronation-scan", &sets, "scan");
    assert_cancelled(&session, run.signal(libc::SIGTERM));
}

#[test]
fn a_merge_stops_within_a_second_of_sigterm_while_refining() {
    let home = home("signals", "merge");
    let sets = SLOW_REFINEMENT;
    let mut shards = Vec::new();
    for i in 0..2 {
        let dir = home.join(format!("shard{i}"));
        let args = run_args(
            "cruise-speed-sweep",
            &sets,
            &["--shard", &format!("{i}/2"), "--json"],
        );
        let out = wingbeat(&home, &with_session(args, &dir));
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        shards.push(dir.display().to_string());
    }
    let merged = home.join("merged");
    let mut args = vec!["merge".to_string(), merged.display().to_string()];
    args.extend(shards);
    args.extend(["--threads".into(), "1".into()]);
    let mut run = start(&home, &args);
    run.wait_for(&merged, "the merge's refinement", |p| p.stage == "refine");
    std::thread::sleep(Duration::from_millis(300));
    assert_cancelled_resumable(&merged, run.signal(libc::SIGTERM));
}

/// Every file under `dir`, recursively, in order.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    // A directory removed while it is read (the export's own) holds nothing.
    let Ok(entries) = std::fs::read_dir(dir) else {
        return files;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files.extend(files_under(&path));
        } else {
            files.push(path);
        }
    }
    files.sort();
    files
}

#[test]
fn a_signal_killed_an_export_and_left_temporary_files_and_half_a_collection() {
    // Before the fix SIGTERM killed `wingbeat export` at once (exit 143),
    // leaving `.grid-NN.vts.tmp.PID.0` and the pieces written so far beside
    // the old index. 12 field planes of 401 × 401 nodes: a .vtm of
    // 12 × 20 MB pieces, about a second of writing.
    let home = home("signals", "export");
    let (session, args) = glide_run(&home, 12, "control_points = 8");
    let ran = wingbeat(&home, &args);
    assert!(
        ran.status.success(),
        "{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    let out = home.join("out");
    std::fs::create_dir_all(out.join("f")).unwrap();
    let (index, old_piece) = (out.join("f.vtm"), out.join("f").join("grid-00.vts"));
    std::fs::write(&index, "old index\n").unwrap();
    std::fs::write(&old_piece, "old piece\n").unwrap();
    let before = files_under(&out);
    for signal in [libc::SIGTERM, libc::SIGINT] {
        let args: Vec<String> = ["export", &session.display().to_string()]
            .into_iter()
            .chain(["--what", "field", "--format", "vts", "--force", "--out"])
            .map(String::from)
            .chain([index.display().to_string()])
            .collect();
        let mut export = start(&home, &args);
        let deadline = Instant::now() + REACH_WITHIN;
        // Writing has begun once any file under `out` is new.
        while files_under(&out) == before {
            if let Some(status) = export.child.try_wait().unwrap() {
                panic!("export ended ({status}) before writing its pieces");
            }
            assert!(Instant::now() < deadline, "never began writing its pieces");
            std::thread::sleep(Duration::from_millis(5));
        }
        let (took, code, stderr) = export.signal(signal);
        assert!(
            took <= STOP_WITHIN,
            "took {took:?} to stop; stderr: {stderr}"
        );
        assert_eq!(code, Some(1), "stderr: {stderr}");
        assert!(stderr.contains("export cancelled by signal"), "{stderr}");
        assert_eq!(files_under(&out), before, "a file was left or removed");
        assert_eq!(std::fs::read_to_string(&index).unwrap(), "old index\n");
        assert_eq!(std::fs::read_to_string(&old_piece).unwrap(), "old piece\n");
        assert_eq!(
            std::fs::read_dir(&out).unwrap().count(),
            2,
            "only f.vtm and f/"
        );
    }
}
