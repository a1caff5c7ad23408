//! Running the real `wingbeat` binary from integration tests, each test
//! with its own `$WINGBEAT_HOME`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small sweep: 3 speeds (4, 8, 12 m/s), 2 mesh points per variable,
/// coarse final resolution (about a second).
pub const SMALL_SWEEP: &[&str] = &[
    "run",
    "cruise-speed-sweep",
    "--set",
    "speeds=4:12:4",
    "--set",
    "mesh.points_per_variable=2",
    "--set",
    "resolution.elements=16",
    "--set",
    "resolution.timesteps=100",
];

/// `wingbeat eval` of the thesis's Table 4 wingbeat (the pigeon at
/// 12.1 m/s), to which a test adds its own options.
pub const TABLE4_EVAL: &[&str] = &[
    "eval",
    "--bird",
    "pigeon",
    "--speed",
    "12.1",
    "--frequency",
    "9.15",
    "--elevation",
    "55",
    "--pronation",
    "17.2",
    "--stroke-plane",
    "-15.5",
    "--extension",
    "0.37",
];

/// Runs [`SMALL_SWEEP`] with `$WINGBEAT_HOME` = `home`; the session's id.
pub fn small_sweep_session(home: &Path) -> String {
    let mut args = SMALL_SWEEP.to_vec();
    args.push("--json");
    json(&wingbeat(home, &args))["session"]
        .as_str()
        .expect("the session id")
        .to_string()
}

/// A fresh `$WINGBEAT_HOME` for the test `name`.
pub fn home(suite: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wingbeat-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The binary under test: this build's, or the one `$WINGBEAT_TEST_BIN`
/// names (to check that a regression test fails on an older build).
pub fn bin() -> PathBuf {
    std::env::var_os("WINGBEAT_TEST_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_wingbeat")))
}

/// Run `wingbeat ARGS…` with `$WINGBEAT_HOME = home`.
pub fn wingbeat<S: AsRef<std::ffi::OsStr>>(home: &Path, args: &[S]) -> Output {
    Command::new(bin())
        .args(args)
        .env("WINGBEAT_HOME", home)
        .output()
        .expect("run wingbeat")
}

/// Stdout of a run that must have succeeded, trimmed.
pub fn stdout_ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// The one JSON document on stdout of a successful run.
pub fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

/// Stderr of a run that must have failed with exit code `code`.
pub fn failure(out: &Output, code: i32) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    err
}

/// The results without what legitimately differs between sessions: the
/// session id, and the provenance record's run (session, threads, host,
/// times, where the session came from) and program.
pub fn comparable(mut v: serde_json::Value) -> serde_json::Value {
    v["session"] = serde_json::Value::Null;
    if let Some(record) = v.get_mut("provenance") {
        record["run"] = serde_json::Value::Null;
        record["program"] = serde_json::Value::Null;
    }
    v
}

/// The overrides of a small, quick optimisation: 2 mesh points per
/// variable, a coarse final resolution.
pub const SMALL: &[&str] = &[
    "mesh.points_per_variable=2",
    "resolution.elements=16",
    "resolution.timesteps=100",
];

/// `run STUDY` with these overrides, then `extra`.
pub fn run_args(study: &str, sets: &[&str], extra: &[&str]) -> Vec<String> {
    let mut args = vec!["run".to_string(), study.to_string()];
    for s in sets {
        args.push("--set".into());
        args.push(s.to_string());
    }
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// The manifest of the session directory `dir`.
pub fn manifest(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// `export SESSION --what WHAT --format FORMAT --out OUT EXTRA…`, which
/// must succeed.
pub fn export(home: &Path, session: &str, what: &str, format: &str, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "export",
        session,
        "--what",
        what,
        "--format",
        format,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let run = wingbeat(home, &args);
    assert!(
        run.status.success(),
        "export {what}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
}
