//! `wingbeat run --shard I/N` and `wingbeat merge`: a study sharded and
//! merged gives the unsharded results bit for bit; mismatched, missing and
//! conflicting shards are refused.

mod cli_support;

use cli_support::{comparable, failure, home, json, manifest, run_args, wingbeat};
use std::path::{Path, PathBuf};
use wingbeat::preset;
use wingbeat::study::run::{search_units, SearchUnit};
use wingbeat::study::shard::{unit_owners, Shard};

/// 3 speeds × 3^5 = 243 starts = 4 search units per point, 12 in all.
const SWEEP: &[&str] = &[
    "speeds=4:12:4",
    "mesh.points_per_variable=3",
    "resolution.elements=16",
    "resolution.timesteps=100",
];

/// 3 speeds × 2^5 = 32 starts: one search unit per point.
const SMALL: &[&str] = &[
    "speeds=4:12:4",
    "mesh.points_per_variable=2",
    "resolution.elements=16",
    "resolution.timesteps=100",
];

fn shard(h: &Path, sets: &[&str], which: &str, name: &str) -> PathBuf {
    let dir = h.join(name);
    let args = run_args(
        "cruise-speed-sweep",
        sets,
        &[
            "--shard",
            which,
            "--session",
            dir.to_str().unwrap(),
            "--json",
        ],
    );
    let v = json(&wingbeat(h, &args));
    assert_eq!(v["status"], "finished");
    dir
}

fn merge(h: &Path, out: &str, shards: &[&PathBuf], extra: &[&str]) -> std::process::Output {
    let mut args: Vec<String> = vec!["merge".into(), h.join(out).display().to_string()];
    args.extend(shards.iter().map(|p| p.display().to_string()));
    args.extend(extra.iter().map(|s| s.to_string()));
    wingbeat(h, &args)
}

#[test]
fn sharded_three_ways_then_merged_equals_the_unsharded_run() {
    let h = home("shard-merge", "equal");
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| shard(&h, SWEEP, &format!("{i}/3"), &format!("s{i}")))
        .collect();
    // Each shard records its share; together they hold every unit once.
    let mut units: Vec<String> = Vec::new();
    for (i, dir) in shards.iter().enumerate() {
        let m = manifest(dir);
        assert_eq!(m["shard"]["index"], i as u64);
        assert_eq!(m["shard"]["count"], 3);
        assert_eq!(m["program_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(m["overrides"].as_array().unwrap().len(), SWEEP.len());
        let mine: Vec<String> = m["units"]
            .as_array()
            .unwrap()
            .iter()
            .map(|u| u.as_str().unwrap().to_string())
            .collect();
        assert_eq!(mine.len(), 4, "{mine:?}");
        units.extend(mine);
    }
    units.sort();
    units.dedup();
    assert_eq!(units.len(), 12);

    let refs: Vec<&PathBuf> = shards.iter().collect();
    let merged = json(&merge(&h, "merged", &refs, &["--json"]));
    let full = json(&wingbeat(
        &h,
        &run_args("cruise-speed-sweep", SWEEP, &["--json"]),
    ));
    assert_eq!(comparable(merged.clone()), comparable(full));

    // The merged session is a normal one: show and export read it.
    let out = h.join("merged");
    let m = manifest(&out);
    assert_eq!(m["status"], "finished");
    assert_eq!(m["partial"], false);
    assert!(m.get("shard").is_none_or(|s| s.is_null()));
    assert_eq!(m["merged_from"].as_array().unwrap().len(), 3);
    let shown = json(&wingbeat(&h, &["show", out.to_str().unwrap(), "--json"]));
    assert_eq!(shown["results"]["points"], merged["points"]);
    let exported = wingbeat(
        &h,
        &[
            "export",
            out.to_str().unwrap(),
            "--what",
            "solutions",
            "--format",
            "csv",
        ],
    );
    assert!(exported.status.success());
}

#[test]
fn merge_refuses_shards_of_different_overrides_or_studies() {
    let h = home("shard-merge", "mismatch");
    // Shard 1/2 of a one-unit study computes nothing: cheap sessions to refuse.
    let one = ["speeds=8", "mesh.points_per_variable=2"];
    let a = shard(&h, &one, "1/2", "a");
    let b = shard(
        &h,
        &[
            "speeds=8",
            "mesh.points_per_variable=2",
            "cost=cost-of-transport",
        ],
        "0/2",
        "b",
    );
    let err = failure(&merge(&h, "out1", &[&a, &b], &[]), 2);
    assert!(
        err.contains("different runs") && err.contains("--set"),
        "{err}"
    );
    assert!(
        !h.join("out1").exists(),
        "nothing is written for refused input"
    );

    let dir = h.join("c");
    let args = run_args(
        "min-power-cruise",
        &["mesh.points_per_variable=2"],
        &["--shard", "1/2", "--session", dir.to_str().unwrap()],
    );
    assert!(wingbeat(&h, &args).status.success());
    let err = failure(&merge(&h, "out2", &[&a, &dir], &[]), 2);
    assert!(err.contains("the study is cruise-speed-sweep"), "{err}");

    // A session that is not a shard.
    let plain = h.join("plain");
    let args = run_args(
        "cruise-speed-sweep",
        &one,
        &["--session", plain.to_str().unwrap()],
    );
    assert!(wingbeat(&h, &args).status.success());
    let err = failure(&merge(&h, "out3", &[&a, &plain], &[]), 2);
    assert!(err.contains("not a shard session"), "{err}");
}

#[test]
fn merge_reports_missing_units_and_allow_partial_marks_the_session() {
    let h = home("shard-merge", "missing");
    let s: Vec<PathBuf> = (0..3)
        .map(|i| shard(&h, SMALL, &format!("{i}/3"), &format!("s{i}")))
        .collect();
    let err = failure(&merge(&h, "out", &[&s[0], &s[2]], &[]), 2);
    assert!(
        err.contains("1 of 3 search units are missing (p001-c0000)")
            && err.contains("shard(s) 1/3")
            && err.contains("--allow-partial"),
        "{err}"
    );
    assert!(!h.join("out").exists());

    let v = json(&merge(
        &h,
        "partial",
        &[&s[0], &s[2]],
        &["--allow-partial", "--json"],
    ));
    let m = manifest(&h.join("partial"));
    assert_eq!(m["partial"], true);
    assert_eq!(m["missing_units"], serde_json::json!(["p001-c0000"]));
    // Nothing was computed for the missing unit: its point has no starts.
    assert_eq!(v["points"][1]["starts"]["total"], 0);
    assert_eq!(v["points"][0]["starts"]["total"], 32);
    // A partial merge is not resumed into a complete one behind the user's back.
    let partial = h.join("partial");
    let args = [
        "run",
        "cruise-speed-sweep",
        "--resume",
        "--session",
        partial.to_str().unwrap(),
    ];
    let err = failure(&wingbeat(&h, &args), 2);
    assert!(err.contains("partial merge"), "{err}");
}

#[test]
fn duplicate_units_must_be_identical() {
    let h = home("shard-merge", "duplicates");
    let s: Vec<PathBuf> = (0..3)
        .map(|i| shard(&h, SMALL, &format!("{i}/3"), &format!("s{i}")))
        .collect();
    let copy = h.join("copy");
    std::fs::create_dir_all(copy.join("checkpoints")).unwrap();
    for f in ["manifest.json", "study.json", "checkpoints/p000-c0000.json"] {
        std::fs::copy(s[0].join(f), copy.join(f)).unwrap();
    }
    // An identical second copy of shard 0 is accepted.
    let out = merge(&h, "same", &[&s[0], &copy, &s[1], &s[2]], &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // A copy whose unit differs is refused.
    let unit = copy.join("checkpoints/p000-c0000.json");
    let text = std::fs::read_to_string(&unit).unwrap();
    let changed = text.replacen("\"iterations\": ", "\"iterations\": 1", 1);
    assert_ne!(text, changed);
    std::fs::write(&unit, changed).unwrap();
    let err = failure(&merge(&h, "differ", &[&s[0], &copy, &s[1], &s[2]], &[]), 2);
    assert!(err.contains("unit p000-c0000 differs"), "{err}");
    assert!(!h.join("differ").exists());
}

#[test]
fn bad_shard_values_exit_2_naming_the_field_and_range() {
    let h = home("shard-merge", "badshard");
    for (value, needle) in [
        ("3/3", "I = 3 is out of range (allowed: 0 ≤ I ≤ 2)"),
        ("0/0", "N = 0 is out of range (allowed: 1 ≤ N ≤ 10000)"),
        ("a/2", "I = \"a\" is not a whole number"),
        ("2", "expected I/N"),
    ] {
        let args = run_args("cruise-speed-sweep", SMALL, &["--shard", value]);
        let err = failure(&wingbeat(&h, &args), 2);
        assert!(
            err.contains("--shard") && err.contains(needle),
            "{value}: {err}"
        );
    }
    let err = failure(
        &wingbeat(&h, &["run", "pronation-scan", "--shard", "0/2"]),
        2,
    );
    assert!(err.contains("not an optimisation study"), "{err}");
    let listing = json(&wingbeat(&h, &["sessions", "--json"]));
    assert_eq!(listing["sessions"].as_array().unwrap().len(), 0);
}

#[test]
fn slurm_arguments_are_checked_before_anything_is_written() {
    let h = home("shard-merge", "slurmargs");
    let dir = h.join("cluster");
    let base = [
        "slurm",
        "cruise-speed-sweep",
        "--set",
        "speeds=4:12:4",
        "--dir",
    ];
    for (extra, needle) in [
        (vec!["--shards", "4"], "1 ≤ --shards ≤ 3"),
        (vec!["--shards", "0"], "1 ≤ --shards ≤"),
        (
            vec!["--shards", "2", "--time", "1:00"],
            "--time \"1:00\": expected HH:MM:SS",
        ),
        (
            vec!["--shards", "2", "--cpus-per-task", "0"],
            "1 ≤ --cpus-per-task ≤ 1024",
        ),
        (
            vec!["--shards", "2", "--partition", "a b"],
            "--partition \"a b\"",
        ),
    ] {
        let mut args: Vec<&str> = base.to_vec();
        args.push(dir.to_str().unwrap());
        args.extend(["--set", "mesh.points_per_variable=2"]);
        args.extend(extra.iter().copied());
        let err = failure(&wingbeat(&h, &args), 2);
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    assert!(!dir.exists());
}

#[test]
fn slurm_writes_array_and_merge_scripts_with_absolute_paths() {
    let h = home("shard-merge", "scripts");
    let dir = h.join("cluster");
    let v = json(&wingbeat(
        &h,
        &[
            "slurm",
            "cruise-speed-sweep",
            "--set",
            "speeds=4:12:4",
            "--set",
            "mesh.points_per_variable=2",
            "--set",
            "bird=presets/birds/pigeon.toml",
            "--shards",
            "3",
            "--time",
            "01:30:00",
            "--partition",
            "debug",
            "--cpus-per-task",
            "2",
            "--dir",
            dir.to_str().unwrap(),
            "--json",
        ],
    ));
    let array = std::fs::read_to_string(v["array_script"].as_str().unwrap()).unwrap();
    let exe = std::fs::canonicalize(env!("CARGO_BIN_EXE_wingbeat")).unwrap();
    // A relative bird file is made absolute for the compute nodes.
    let bird = std::fs::canonicalize("presets/birds/pigeon.toml").unwrap();
    let bird_set = format!("--set 'bird={}'", bird.display());
    for needle in [
        bird_set.as_str(),
        "#SBATCH --array=0-2",
        "#SBATCH --time=\"01:30:00\"",
        "#SBATCH --partition=\"debug\"",
        "#SBATCH --cpus-per-task=2",
        "--shard \"${SLURM_ARRAY_TASK_ID}/3\"",
        "--set 'mesh.points_per_variable=2'",
        exe.to_str().unwrap(),
    ] {
        assert!(array.contains(needle), "`{needle}` not in\n{array}");
    }
    let merge = std::fs::read_to_string(v["merge_script"].as_str().unwrap()).unwrap();
    assert!(
        merge.contains("merge \"$OUT\"") && merge.contains("shard2of3"),
        "{merge}"
    );
    let submit = v["submit"].as_array().unwrap();
    assert!(submit[1]
        .as_str()
        .unwrap()
        .contains("--dependency=afterok:${ARRAY%%;*}"));
    assert!(v["array_job"].is_null());
}

/// The split itself (no run): round-robin over the study's search units.
#[test]
fn shards_partition_the_units_round_robin() {
    let mut spec = preset::study::load("cruise-speed-sweep").unwrap();
    spec.set("speeds", "0:12:6").unwrap();
    spec.set("mesh.points_per_variable", "3").unwrap();
    let all: Vec<String> = search_units(&spec).iter().map(SearchUnit::key).collect();
    // 3 speeds × 3^5 = 243 starts = 4 chunks each.
    assert_eq!(all.len(), 12);
    let mut seen: Vec<String> = Vec::new();
    for index in 0..5 {
        let keys: Vec<String> = Shard { index, count: 5 }
            .units(&spec)
            .iter()
            .map(SearchUnit::key)
            .collect();
        assert!(keys.len() == 2 || keys.len() == 3, "{keys:?}");
        seen.extend(keys);
    }
    seen.sort();
    assert_eq!(seen, all);
    let owners = unit_owners(&spec, 5);
    assert_eq!(owners[7], (all[7].clone(), 2));
}
