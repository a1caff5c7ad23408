//! Every JSON document real runs write validates against the schema
//! `wingbeat schema NAME` prints (docs/formats.md#schemas), checked by an
//! independent validator: Python's `jsonschema` (draft 2020-12). Without it
//! the test notes it and passes; with `WINGBEAT_REQUIRE_READERS=1` (set by
//! `.ci/run`, which installs it) it fails instead.

mod cli_support;
mod readers;

use cli_support::{json, wingbeat};
use std::path::{Path, PathBuf};

fn stdout_to(out: std::process::Output, path: &Path) -> PathBuf {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(path, &out.stdout).unwrap();
    path.to_path_buf()
}

#[test]
fn documents_of_real_runs_validate_against_the_printed_schemas() {
    if !readers::python_reader("jsonschema") {
        return;
    }
    let h = cli_support::home("schemas", "all");
    let d = |name: &str| h.join(name);
    let run = json(&wingbeat(
        &h,
        &cli_support::run_args("min-power-cruise", cli_support::SMALL, &["--json"]),
    ));
    let id = run["session"].as_str().unwrap().to_string();
    let shown = json(&wingbeat(&h, &["show", &id, "--json"]));
    let dir = PathBuf::from(shown["path"].as_str().unwrap());
    let best = run["points"][0]["global"]["id"]
        .as_str()
        .unwrap()
        .to_string();
    let mut pairs: Vec<(&str, PathBuf)> = vec![
        ("results", dir.join("results.json")),
        ("manifest", dir.join("manifest.json")),
        ("progress", dir.join("progress.json")),
        (
            "show",
            stdout_to(wingbeat(&h, &["show", &id, "--json"]), &d("show.json")),
        ),
        (
            "sessions",
            stdout_to(wingbeat(&h, &["sessions", "--json"]), &d("sessions.json")),
        ),
        (
            "presets",
            stdout_to(wingbeat(&h, &["presets", "--json"]), &d("presets.json")),
        ),
        (
            "eval",
            stdout_to(
                wingbeat(
                    &h,
                    &[
                        "eval",
                        "--speed",
                        "10",
                        "--frequency",
                        "0",
                        "--elevation",
                        "0",
                        "--pronation",
                        "0",
                        "--stroke-plane",
                        "-90",
                        "--extension",
                        "1",
                        "--json",
                    ],
                ),
                &d("eval.json"),
            ),
        ),
        (
            "rerun",
            stdout_to(wingbeat(&h, &["rerun", &id, "--json"]), &d("rerun.json")),
        ),
    ];
    for (name, what, extra) in [
        ("export-solutions", "solutions", vec![]),
        ("export-tables", "tables", vec![]),
        ("export-histories", "kinematics", vec!["--solution", &best]),
        ("export-postures", "postures", vec!["--solution", &best]),
        ("export-paths", "paths", vec!["--solution", &best]),
    ] {
        let out = d(&format!("{what}.json"));
        cli_support::export(&h, &id, what, "json", &out, &extra);
        pairs.push((name, out));
    }
    cli_support::export(&h, &id, "solutions", "csv", &d("solutions.csv"), &[]);
    pairs.push(("export-sidecar", d("solutions.csv.meta.json")));

    let mut files: Vec<PathBuf> = Vec::new();
    for (name, doc) in &pairs {
        let schema = stdout_to(
            wingbeat(&h, &["schema", name]),
            &d(&format!("{name}.schema.json")),
        );
        files.push(schema);
        files.push(doc.clone());
    }
    let refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let lines = readers::run_python("jsonschema validation", readers::VALIDATE_SCHEMAS, &refs);
    assert_eq!(
        lines.iter().filter(|l| l.starts_with("ok ")).count(),
        pairs.len(),
        "{lines:#?}"
    );
}

#[test]
fn schema_lists_the_documents_and_refuses_an_unknown_name() {
    let h = cli_support::home("schemas", "list");
    let out = wingbeat(&h, &["schema"]);
    assert!(out.status.success());
    let listing = String::from_utf8(out.stdout).unwrap();
    for name in [
        "results",
        "eval",
        "show",
        "presets",
        "export-sidecar",
        "provenance",
    ] {
        assert!(listing.lines().any(|l| l.starts_with(name)), "{listing}");
    }
    let err = cli_support::failure(&wingbeat(&h, &["schema", "nope"]), 2);
    assert!(
        err.contains("nope") && err.contains("allowed: results"),
        "{err}"
    );
}
