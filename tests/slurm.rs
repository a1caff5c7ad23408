//! Against a real SLURM: `wingbeat slurm … --submit` runs the shards as a
//! job array and the merge after it, and the merged session equals an
//! unsharded run. Needs `sinfo`/`sbatch` and a cluster that takes jobs
//! (`.ci/slurm-up` starts a single-node one). The scripts are written into
//! a directory with a space, a quote, `%` and `#`, with `--account`,
//! `--qos`, `--mem`, `--constraint` (the node feature `.ci/slurm-up`
//! declares: an unknown one is refused by sbatch), `--sbatch-arg` and
//! `--setup`, so the real sbatch reads the quoting and the options. Without SLURM the test says
//! so loudly and passes — unless `WINGBEAT_REQUIRE_SLURM=1` (set by
//! `.ci/run`), when it fails.

mod cli_support;

use cli_support::{comparable, home, json, manifest, run_args, wingbeat};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// 4 speeds × 2^5 = 32 starts: one search unit per point, 4 in all.
const STUDY: &[&str] = &[
    "speeds=4:16:4",
    "mesh.points_per_variable=2",
    "resolution.elements=16",
    "resolution.timesteps=100",
];

const TIMEOUT: Duration = Duration::from_secs(120);

/// Why SLURM cannot be used here, if it cannot.
fn slurm_unavailable() -> Option<String> {
    let sinfo = match Command::new("sinfo").args(["-h", "-o", "%a %T"]).output() {
        Ok(out) => out,
        Err(e) => return Some(format!("`sinfo` cannot run ({e}): SLURM is not installed")),
    };
    let text = String::from_utf8_lossy(&sinfo.stdout);
    if !sinfo.status.success() {
        return Some(format!(
            "`sinfo` failed (is slurmctld running? try .ci/slurm-up): {}",
            String::from_utf8_lossy(&sinfo.stderr).trim()
        ));
    }
    let usable = text.lines().any(|l| {
        l.starts_with("up ")
            && ["idle", "mixed", "allocated", "completing"]
                .iter()
                .any(|s| l.contains(s))
    });
    (!usable).then(|| {
        format!(
            "no partition is up with a usable node (sinfo: {:?})",
            text.trim()
        )
    })
}

fn squeue_has(job: &str) -> bool {
    Command::new("squeue")
        .args(["-h", "-j", job, "-o", "%i"])
        .output()
        .map(|o| !String::from_utf8_lossy(&o.stdout).trim().is_empty())
        .unwrap_or(false)
}

fn logs(dir: &Path) -> String {
    let mut text = String::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        text += &format!("--- {}\n", e.path().display());
        text += &std::fs::read_to_string(e.path()).unwrap_or_default();
    }
    text
}

#[test]
fn a_job_array_of_shards_and_its_merge_equal_the_unsharded_run() {
    if let Some(why) = slurm_unavailable() {
        if std::env::var("WINGBEAT_REQUIRE_SLURM").as_deref() == Ok("1") {
            panic!("WINGBEAT_REQUIRE_SLURM=1 but SLURM is not available: {why}");
        }
        eprintln!("\n!!! SKIPPED the SLURM test: {why}. Run .ci/slurm-up (as root) to test against a real SLURM.\n");
        return;
    }
    let h = home("slurm", "array");
    let mut args = vec!["slurm".to_string(), "cruise-speed-sweep".to_string()];
    for s in STUDY {
        args.extend(["--set".to_string(), s.to_string()]);
    }
    // A directory sbatch and bash must both read quoted (issue 18 item 1),
    // an account, a QoS, memory, a node feature, a further option and a
    // set-up line run in every job; the set-up line records the memory
    // SLURM granted (SLURM_MEM_PER_NODE, in MB).
    let dir = h.join("clus ter 'q' %a #1");
    let setup_log = h.join("setup.log");
    args.extend(
        [
            "--shards",
            "4",
            "--time",
            "00:05:00",
            "--account",
            "wingbeat-test",
            "--qos",
            "normal",
            "--mem",
            "200M",
            "--constraint",
            "wingbeat-ci",
            "--sbatch-arg=--comment=wingbeat test # 1",
            "--submit",
            "--json",
            "--dir",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    args.push(dir.display().to_string());
    args.push("--setup".into());
    args.push(format!(
        "echo \"setup ${{SLURM_ARRAY_TASK_ID:-merge}} mem ${{SLURM_MEM_PER_NODE:-none}}\" >> '{}'",
        setup_log.display()
    ));
    let submitted = json(&wingbeat(&h, &args));
    let array = submitted["array_job"]
        .as_str()
        .expect("array job id")
        .to_string();
    let merge = submitted["merge_job"]
        .as_str()
        .expect("merge job id")
        .to_string();
    let merged = Path::new(submitted["merged_session"].as_str().unwrap()).to_path_buf();
    let log_dir = Path::new(submitted["log_dir"].as_str().unwrap()).to_path_buf();

    // Wait for both jobs to leave the queue, then for the merged session.
    let start = Instant::now();
    while squeue_has(&array) || squeue_has(&merge) {
        assert!(
            start.elapsed() < TIMEOUT,
            "jobs {array} and {merge} still queued after {TIMEOUT:?}\n{}",
            logs(&log_dir)
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    assert!(
        merged.join("results.json").is_file(),
        "the merge job left no results\n{}",
        logs(&log_dir)
    );
    let m = manifest(&merged);
    assert_eq!(m["status"], "finished", "{m}");
    let mut setup: Vec<String> = std::fs::read_to_string(&setup_log)
        .unwrap_or_default()
        .lines()
        .map(str::to_string)
        .collect();
    setup.sort();
    assert_eq!(
        setup,
        [
            "setup 0 mem 200",
            "setup 1 mem 200",
            "setup 2 mem 200",
            "setup 3 mem 200",
            "setup merge mem 200"
        ],
        "the --setup line runs in every task and the merge, with the --mem SLURM granted"
    );
    assert!(
        log_dir.join("merge.out").is_file(),
        "sbatch wrote the merge log into the quoted log directory {}",
        log_dir.display()
    );
    assert_eq!(m["merged_from"].as_array().unwrap().len(), 4);
    for shard in submitted["shard_sessions"].as_array().unwrap() {
        let s = manifest(Path::new(shard.as_str().unwrap()));
        assert_eq!(s["status"], "finished");
        assert_eq!(s["units"].as_array().unwrap().len(), 1);
    }

    let shown = json(&wingbeat(&h, &["show", merged.to_str().unwrap(), "--json"]));
    let full = json(&wingbeat(
        &h,
        &run_args("cruise-speed-sweep", STUDY, &["--json"]),
    ));
    assert_eq!(comparable(shown["results"].clone()), comparable(full));
}
