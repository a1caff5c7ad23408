//! `wingbeat run`, `sessions`, `show` and `export` as a user or a script uses
//! them, each test with its own `$WINGBEAT_HOME`.

mod cli_support;

use cli_support::{comparable, json, wingbeat, SMALL_SWEEP};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

fn home(name: &str) -> PathBuf {
    cli_support::home("cli-run", name)
}

fn args_with(extra: &[&str]) -> Vec<String> {
    SMALL_SWEEP
        .iter()
        .chain(extra)
        .map(|s| s.to_string())
        .collect()
}

fn run_strings(home: &Path, args: &[String]) -> Output {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    wingbeat(home, &refs)
}

#[test]
fn run_json_has_the_contract_and_solutions_balance() {
    let h = home("contract");
    let v = json(&run_strings(&h, &args_with(&["--json"])));
    for key in [
        "schema_version",
        "study",
        "bird",
        "session",
        "points",
        "summary",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let weight = 0.40 * 9.81;
    for p in points {
        for key in ["condition", "solutions", "families", "envelopes", "global"] {
            assert!(p.get(key).is_some(), "point lacks {key}");
        }
        let sols = p["solutions"].as_array().unwrap();
        assert!(!sols.is_empty(), "no solution at {}", p["condition"]);
        for s in sols {
            for key in [
                "id",
                "family",
                "power_w",
                "cost",
                "speed_ms",
                "frequency_hz",
                "elevation_deg",
                "pronation_deg",
                "stroke_plane_deg",
                "extension",
                "downstroke_ratio",
                "advance_ratio",
                "fx_residual_n",
                "fz_residual_n",
                "converged",
            ] {
                assert!(s.get(key).is_some(), "solution lacks {key}");
            }
            assert_eq!(s["converged"], true);
            assert!(s["fx_residual_n"].as_f64().unwrap().abs() <= 1e-5 * weight * 1.000001);
            assert!(s["fz_residual_n"].as_f64().unwrap().abs() <= 1e-5 * weight * 1.000001);
            assert!(s["family"].as_u64().unwrap() >= 1);
        }
    }
    let summary = &v["summary"];
    assert_eq!(summary["kind"], "speed-sweep");
    assert!(summary["v_mp_ms"].as_f64().is_some());
    assert_eq!(summary["power_curve"].as_array().unwrap().len(), 3);
}

#[test]
fn results_are_identical_for_one_and_two_threads() {
    let h = home("threads");
    let one = json(&run_strings(&h, &args_with(&["--json", "--threads", "1"])));
    let two = json(&run_strings(&h, &args_with(&["--json", "--threads", "2"])));
    assert_eq!(comparable(one), comparable(two));
}

#[test]
fn bad_set_keys_and_values_exit_2_with_the_valid_keys() {
    let h = home("badset");
    for (set, needle) in [
        ("mesh.points=3", "valid keys: bird, cost, model, speeds"),
        ("bounds.wingspan=0:1", "allowed: speed_ms, frequency_hz"),
        ("bounds.elevation_deg=0:120", "bounds.elevation_deg"),
        (
            "mesh.points_per_variable=0",
            "1 ≤ mesh.points_per_variable ≤ 10",
        ),
        ("speeds=0:24", "START:STOP:STEP"),
        ("fixed.extension=abc", "not a finite number"),
        ("noequals", "expected KEY=VALUE"),
        ("search.method=quick", "allowed: default, fast, previous"),
    ] {
        let out = wingbeat(&h, &["run", "min-power-cruise", "--set", set]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(needle), "{set}: `{needle}` not in {err}");
    }
    // A method set after a search key would silently undo that key.
    let undone = ["--set", "search.polish=true", "--set", "search.method=fast"];
    let out = wingbeat(&h, &[&["run", "min-power-cruise"][..], &undone].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("search.polish=true") && err.contains("give search.method first"),
        "{err}"
    );
    // Nothing was created for rejected input.
    let listing = json(&wingbeat(&h, &["sessions", "--json"]));
    assert_eq!(listing["sessions"].as_array().unwrap().len(), 0);
    let out = wingbeat(&h, &["run", "no-such-study"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn show_says_which_search_methods_a_run_used() {
    let h = home("show-search");
    for (sets, line) in [
        (&[][..], "  search default\n"),
        (
            &["--set", "search.method=fast"][..],
            "  search fast: search.derivatives=exact search.qp=active-set search.early_stop=true\n",
        ),
        (
            &["--set", "search.polish=true"][..],
            "  search default with search.polish=true\n",
        ),
    ] {
        let v = json(&run_strings(
            &h,
            &args_with(&[&["--json"][..], sets].concat()),
        ));
        let id = v["session"].as_str().unwrap();
        let shown = wingbeat(&h, &["show", id]);
        let text = String::from_utf8_lossy(&shown.stdout);
        assert!(text.contains(line), "{sets:?}: `{line}` not in\n{text}");
    }
}

#[test]
fn sessions_show_and_export_after_a_run() {
    let h = home("export");
    let v = json(&run_strings(&h, &args_with(&["--json"])));
    let id = v["session"].as_str().unwrap().to_string();
    let listing = json(&wingbeat(&h, &["sessions", "--json"]));
    let sessions = listing["sessions"].as_array().unwrap();
    assert_eq!(sessions.len(), 1);
    assert_eq!(sessions[0]["status"], "finished");
    let shown = json(&wingbeat(&h, &["show", &id[..20], "--json"]));
    assert_eq!(shown["status"], "finished");
    assert_eq!(shown["results"]["study"], "cruise-speed-sweep");

    let out = wingbeat(
        &h,
        &["export", &id, "--what", "solutions", "--format", "csv"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let path = PathBuf::from(String::from_utf8(out.stdout).unwrap().trim());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("point,condition_speed_ms,id,family,status"));
    assert!(text.contains(",solution,final,"));

    let best = v["points"][1]["global"]["id"].as_str().unwrap();
    let csv_path = h.join("forces.csv");
    let out = wingbeat(
        &h,
        &[
            "export",
            &id,
            "--what",
            "forces",
            "--solution",
            best,
            "--out",
            csv_path.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.contains("cfz") && header.contains("power_per_wing_w"),
        "{header}"
    );
    assert_eq!(text.lines().count(), 101, "header + 100 time points");

    let out = wingbeat(
        &h,
        &["export", &id, "--what", "kinematics", "--format", "json"],
    );
    assert!(out.status.success());
    let path = PathBuf::from(String::from_utf8(out.stdout).unwrap().trim());
    let k: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(
        k["histories"]["elevation_deg"].as_array().unwrap().len(),
        100
    );

    let out = wingbeat(
        &h,
        &["export", &id, "--what", "forces", "--solution", "9.9"],
    );
    assert_eq!(out.status.code(), Some(2));
}

fn every_json_file_parses(dir: &Path) -> usize {
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            count += every_json_file_parses(&path);
        } else if path.extension().is_some_and(|e| e == "json") {
            let text = std::fs::read_to_string(&path).unwrap();
            serde_json::from_str::<serde_json::Value>(&text)
                .unwrap_or_else(|e| panic!("{} is torn: {e}", path.display()));
            count += 1;
        }
    }
    count
}

#[test]
fn a_killed_detached_worker_is_interrupted_and_resumes() {
    let h = home("kill");
    let out = run_strings(
        &h,
        &args_with(&["--detach", "--json", "--set", "mesh.points_per_variable=3"]),
    );
    let started = json(&out);
    let id = started["session"].as_str().unwrap().to_string();
    let pid = started["pid"].as_u64().unwrap() as i32;
    let dir = PathBuf::from(started["path"].as_str().unwrap());
    // Wait for the first finished unit, then kill the worker outright.
    let t = Instant::now();
    while std::fs::read_dir(dir.join("checkpoints"))
        .map(|d| d.count())
        .unwrap_or(0)
        == 0
    {
        assert!(
            t.elapsed() < Duration::from_secs(120),
            "no checkpoint appeared"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    unsafe {
        libc::kill(pid, libc::SIGKILL);
    }
    std::thread::sleep(Duration::from_millis(300));
    assert!(every_json_file_parses(&dir) >= 2);
    let shown = json(&wingbeat(&h, &["show", &id, "--json"]));
    assert_eq!(shown["status"], "interrupted", "{shown}");
    let done_before = std::fs::read_dir(dir.join("checkpoints")).unwrap().count();
    let resumed = json(&wingbeat(
        &h,
        &[
            "run",
            "cruise-speed-sweep",
            "--resume",
            "--session",
            &id,
            "--json",
        ],
    ));
    assert_eq!(resumed["points"].as_array().unwrap().len(), 3);
    let shown = json(&wingbeat(&h, &["show", &id, "--json"]));
    assert_eq!(shown["status"], "finished");
    assert!(std::fs::read_dir(dir.join("checkpoints")).unwrap().count() >= done_before);
    // The resumed session equals an uninterrupted run.
    let fresh = json(&run_strings(
        &h,
        &args_with(&["--json", "--set", "mesh.points_per_variable=3"]),
    ));
    assert_eq!(comparable(resumed)["points"], comparable(fresh)["points"]);
}

#[test]
fn wake_glide_runs_and_exports_markers_and_fields() {
    let h = home("wake");
    let v = json(&wingbeat(
        &h,
        &[
            "run",
            "wake-glide",
            "--json",
            "--set",
            "wake.beats=1",
            "--set",
            "wake.steps_per_beat=100",
            "--set",
            "wake.releases_per_beat=10",
        ],
    ));
    let id = v["session"].as_str().unwrap().to_string();
    let cases = v["summary"]["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2, "c_l 0.6 and 1.6");
    assert!(cases[0]["markers"].as_u64().unwrap() > 0);
    for (what, format, needle) in [
        ("wake", "vtk", "# vtk DataFile Version"),
        ("wake", "csv", "wing,filament,release_index"),
        ("field", "csv", "x_m"),
        ("field", "vtk", "DATASET UNSTRUCTURED_GRID"),
    ] {
        let out = wingbeat(
            &h,
            &[
                "export",
                &id,
                "--what",
                what,
                "--format",
                format,
                "--solution",
                "1",
            ],
        );
        assert!(
            out.status.success(),
            "{what} {format}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let path = PathBuf::from(String::from_utf8(out.stdout).unwrap().trim());
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(needle), "{what} {format}: no `{needle}`");
    }
    let out = wingbeat(&h, &["export", &id, "--what", "tables", "--format", "csv"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let first = String::from_utf8(out.stdout).unwrap();
    let path = PathBuf::from(first.lines().next().unwrap());
    assert!(std::fs::read_to_string(path)
        .unwrap()
        .starts_with("case,beat,time_s"));
}

#[test]
fn study_tables_export_as_csv() {
    let h = home("tables");
    let v = json(&run_strings(&h, &args_with(&["--json"])));
    let id = v["session"].as_str().unwrap().to_string();
    let out = wingbeat(
        &h,
        &[
            "export",
            &id,
            "--what",
            "tables",
            "--format",
            "csv",
            "--table",
            "global-minima",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let path = PathBuf::from(String::from_utf8(out.stdout).unwrap().trim());
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.starts_with("point,group,axes,cost_kind,condition_speed_ms"));
    assert_eq!(text.lines().count(), 4, "header + 3 speeds");
}

#[test]
fn a_wake_study_optimises_first_then_simulates_the_wake() {
    let h = home("wake-opt");
    let v = json(&wingbeat(
        &h,
        &[
            "run",
            "wake-stiff-wing",
            "--json",
            "--set",
            "source.mesh.points_per_variable=2",
            "--set",
            "source.resolution.elements=16",
            "--set",
            "source.resolution.timesteps=100",
            "--set",
            "wake.beats=1",
            "--set",
            "wake.steps_per_beat=100",
            "--set",
            "wake.releases_per_beat=10",
        ],
    ));
    let g = &v["points"][0]["global"];
    assert!(
        (g["extension"].as_f64().unwrap() - 1.0).abs() < 1e-12,
        "stiff wing: E fixed at 1"
    );
    let cases = v["summary"]["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 1);
    assert_eq!(cases[0]["case"], g["id"]);
    assert!(v["summary"]["optimisation"]["kind"].is_string());
}

/// Regression: a bad `source.KEY` of a wake study was reported under the key
/// without its prefix (`--set mesh.points_per_variable=0 is out of range`),
/// a key the user had not given.
#[test]
fn a_bad_wake_source_key_is_reported_as_the_sources() {
    let h = home("wake-source-error");
    for (set, needle) in [
        (
            "source.mesh.points_per_variable=0",
            "1 ≤ mesh.points_per_variable ≤ 10",
        ),
        (
            "source.search.method=quick",
            "allowed: default, fast, previous",
        ),
    ] {
        let out = wingbeat(&h, &["run", "wake-min-power-cruise", "--set", set]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(
            err.contains("the optimisation source `min-power-cruise`")
                && err.contains("source.KEY")
                && err.contains(needle),
            "{set}: {err}"
        );
    }
}

/// Regression: `show` and `export` of a directory that is not a session
/// exit with code 2 (bad input and a missing session, docs/formats.md#exit-codes), as `run
/// --resume` does; `show` used to exit with 1 for it.
#[test]
fn show_of_a_directory_that_is_no_session_is_bad_input() {
    let h = home("not-a-session");
    let dir = h.join("plain-directory");
    std::fs::create_dir_all(&dir).unwrap();
    let dir = dir.display().to_string();
    for args in [
        vec!["show", dir.as_str()],
        vec!["export", dir.as_str(), "--what", "solutions"],
        vec![
            "run",
            "min-power-cruise",
            "--resume",
            "--session",
            dir.as_str(),
        ],
    ] {
        let err = cli_support::failure(&wingbeat(&h, &args), 2);
        assert!(
            err.contains("is not a wingbeat session directory"),
            "{args:?}: {err}"
        );
    }
}
