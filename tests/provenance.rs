//! The provenance record and `wingbeat rerun` as a researcher uses them
//! (docs/formats.md#provenance, docs/formats.md#rerun): a custom bird file
//! is recorded by value (absolute path, SHA-256, every parameter), and a
//! rerun from the session — or from a CSV export's sidecar alone — flies
//! the recorded bird even after the file was deleted or changed, and
//! reproduces the results bit for bit at another thread count.

mod cli_support;

use cli_support::{failure, json};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The pigeon preset with body mass 0.45 kg (the example).
fn my_bird(dir: &Path, mass: &str) -> PathBuf {
    let pigeon = include_str!("../presets/birds/pigeon.toml");
    let text = pigeon
        .replacen("name = \"pigeon\"", "name = \"my-bird\"", 1)
        .replacen("mass_kg = 0.40", &format!("mass_kg = {mass}"), 1);
    let path = dir.join("my.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `wingbeat ARGS…` in the working directory `cwd`.
fn wingbeat_in(home: &Path, cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wingbeat"))
        .args(args)
        .current_dir(cwd)
        .env("WINGBEAT_HOME", home)
        .output()
        .expect("run wingbeat")
}

/// `run min-power-cruise`, small, flown with `./my.toml` on 2 threads.
fn run_with_my_bird(home: &Path) -> Value {
    let mut sets = vec!["bird=./my.toml"];
    sets.extend(cli_support::SMALL);
    let args = cli_support::run_args("min-power-cruise", &sets, &["--threads", "2", "--json"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    json(&wingbeat_in(home, home, &args))
}

fn rerun(home: &Path, source: &str) -> Value {
    json(&wingbeat_in(
        home,
        home,
        &["rerun", source, "--threads", "1", "--json"],
    ))
}

fn assert_identical(report: &Value) {
    let agreement = &report["agreement"];
    assert_eq!(agreement["status"], "identical", "{agreement}");
    assert!(agreement["numbers"].as_u64().unwrap() > 50, "{agreement}");
}

#[test]
fn a_custom_bird_file_is_recorded_by_value_and_rerun_after_it_is_deleted() {
    let home = cli_support::home("provenance", "deleted");
    let file = my_bird(&home, "0.45");
    let first = run_with_my_bird(&home);
    let record = &first["provenance"];
    let bird = &record["inputs"]["bird"];
    assert_eq!(bird["name"], "my-bird");
    assert_eq!(bird["parameters"]["body"]["mass_kg"], 0.45);
    assert_eq!(bird["source"]["kind"], "file");
    let recorded_path = bird["source"]["path"].as_str().unwrap();
    assert_eq!(
        Path::new(recorded_path),
        std::fs::canonicalize(&file).unwrap(),
        "the bird file is recorded by absolute path"
    );
    assert_eq!(
        bird["source"]["sha256"],
        wingbeat::preset::source::sha256_hex(&std::fs::read(&file).unwrap())
    );
    assert_eq!(record["run"]["threads"], 2);
    assert!(record["program"]["commit"].as_str().unwrap().len() >= 7);
    assert_eq!(record["inputs"]["resolved"]["kind"], "optimise");

    std::fs::remove_file(&file).unwrap();
    let id = first["session"].as_str().unwrap();
    let report = rerun(&home, id);
    assert_identical(&report);
    assert_eq!(report["rerun_of"], id);
    let warnings = report["warnings"].to_string();
    assert!(warnings.contains("is gone"), "{warnings}");
    let again = &report["results"]["provenance"];
    assert_eq!(again["run"]["rerun_of"], id);
    assert_eq!(again["run"]["threads"], 1);
    assert_eq!(again["inputs"]["bird"], *bird, "the same bird, by value");
    // One binary ran both; `program_differs` is null unless it was built
    // from a modified tree, which the commit does not identify.
    assert_eq!(report["recorded_program"], report["program"]);
    if report["program"]["dirty"] == false {
        assert_eq!(report["program_differs"], Value::Null, "{report}");
    }
}

#[test]
fn a_rerun_from_a_csv_export_alone_ignores_a_changed_bird_file() {
    let home = cli_support::home("provenance", "csv");
    let file = my_bird(&home, "0.45");
    let first = run_with_my_bird(&home);
    let id = first["session"].as_str().unwrap();
    let csv = home.join("solutions.csv");
    cli_support::export(&home, id, "solutions", "csv", &csv, &[]);
    let sidecar: Value = serde_json::from_str(
        &std::fs::read_to_string(home.join("solutions.csv.meta.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        sidecar["info"]["provenance"]["inputs"]["bird"]["parameters"]["body"]["mass_kg"],
        0.45
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(!text.contains("provenance"), "the CSV stays plain CSV");

    my_bird(&home, "0.90");
    let report = rerun(&home, csv.to_str().unwrap());
    assert_identical(&report);
    let warnings = report["warnings"].to_string();
    assert!(warnings.contains("changed since the run"), "{warnings}");
    assert_eq!(
        report["results"]["provenance"]["inputs"]["bird"]["parameters"]["body"]["mass_kg"],
        0.45
    );
    assert_eq!(file, home.join("my.toml"));
}

#[test]
fn rerun_of_something_without_a_record_is_bad_input() {
    let home = cli_support::home("provenance", "norecord");
    let stray = home.join("stray.csv");
    std::fs::write(&stray, "a,b\n1,2\n").unwrap();
    let err = failure(
        &wingbeat_in(&home, &home, &["rerun", stray.to_str().unwrap()]),
        2,
    );
    assert!(err.contains("stray.csv.meta.json"), "{err}");
    let err = failure(&wingbeat_in(&home, &home, &["rerun", "no-such-session"]), 2);
    assert!(err.contains("no-such-session"), "{err}");
}
