//! `wingbeat slurm` writes scripts no value can inject a command into
//! (issue 18 item 1): a value with a control character is refused, exit 2,
//! nothing written; every other value is quoted for bash and for sbatch's
//! reading of `#SBATCH` lines. The scripts are read back and run as SLURM
//! would run them (`SLURM_ARRAY_TASK_ID=I bash array.sbatch`, then
//! `bash merge.sbatch`), without SLURM.

mod cli_support;

use cli_support::{failure, home, json, manifest, wingbeat};
use std::path::{Path, PathBuf};
use std::process::Command;

/// 2 speeds × 2^5 starts: one search unit per speed, two shards.
const SMALL: &[&str] = &[
    "--set",
    "speeds=4:12:8",
    "--set",
    "mesh.points_per_variable=2",
    "--set",
    "resolution.elements=8",
    "--set",
    "resolution.timesteps=64",
    "--shards",
    "2",
];

fn slurm_args(extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> = vec!["slurm".into(), "cruise-speed-sweep".into()];
    args.extend(SMALL.iter().map(|s| s.to_string()));
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// The arguments of `#SBATCH` lines as sbatch reads them (its
/// `_get_argument`): whitespace separates, `"` and `'` group, a backslash
/// escapes the next character, an unquoted `#` starts a comment.
fn sbatch_arguments(script: &str) -> Vec<String> {
    let mut args = Vec::new();
    for line in script.lines() {
        let Some(rest) = line.strip_prefix("#SBATCH") else {
            continue;
        };
        let (mut arg, mut quote, mut escape, mut any) = (String::new(), None, false, false);
        for c in rest.chars() {
            if escape {
                arg.push(c);
                escape = false;
            } else if c == '\\' {
                escape = true;
                any = true;
            } else if let Some(q) = quote {
                if c == q {
                    quote = None;
                } else {
                    arg.push(c);
                }
            } else if c == '"' || c == '\'' {
                quote = Some(c);
                any = true;
            } else if c == '#' {
                break;
            } else if c.is_whitespace() {
                if any || !arg.is_empty() {
                    args.push(std::mem::take(&mut arg));
                    any = false;
                }
            } else {
                arg.push(c);
            }
        }
        if any || !arg.is_empty() {
            args.push(arg);
        }
    }
    args
}

#[test]
fn slurm_dir_with_a_newline_cannot_inject_a_command() {
    let h = home("slurm-scripts", "newline-dir");
    let dir = format!("{}/inj\ntouch {}/pwned;#", h.display(), h.display());
    let out = wingbeat(&h, &slurm_args(&["--dir", &dir]));
    let err = failure(&out, 2);
    assert!(
        err.contains("--dir") && err.contains("control character"),
        "{err}"
    );
    assert!(!h.join("inj\ntouch").exists() && !h.join("pwned").exists());
    assert!(
        std::fs::read_dir(&h).unwrap().next().is_none(),
        "nothing is written"
    );
}

#[test]
fn slurm_study_file_with_a_newline_in_its_path_cannot_inject_a_command() {
    let h = home("slurm-scripts", "newline-study");
    let dir = h.join(format!("s\ntouch {}/pwned;#", h.display()));
    std::fs::create_dir_all(&dir).unwrap();
    let study = dir.join("study.toml");
    std::fs::copy("presets/studies/cruise-speed-sweep.toml", &study).unwrap();
    let mut args = vec!["slurm".to_string(), study.display().to_string()];
    args.extend(SMALL.iter().map(|s| s.to_string()));
    args.extend(["--dir".into(), h.join("cluster").display().to_string()]);
    let err = failure(&wingbeat(&h, &args), 2);
    assert!(
        err.contains("study") && err.contains("control character"),
        "{err}"
    );
    assert!(!h.join("cluster").exists() && !h.join("pwned").exists());
}

#[test]
fn slurm_values_with_control_characters_are_refused() {
    let h = home("slurm-scripts", "control");
    let cluster = h.join("cluster").display().to_string();
    for (flag, value) in [
        ("--setup", "module load rust\ntouch pwned"),
        ("--account", "acct\ntouch pwned"),
        ("--qos", "normal\r"),
        ("--constraint", "a\u{1b}[2J"),
        ("--sbatch-arg", "--comment=x\ntouch pwned"),
        ("--set", "bounds.frequency_hz=0:50\ntouch pwned"),
        ("--partition", "debug\n"),
    ] {
        let arg = format!("{flag}={value}");
        let err = failure(&wingbeat(&h, &slurm_args(&[&arg, "--dir", &cluster])), 2);
        assert!(
            err.contains(flag) && err.contains("control character"),
            "{flag}: {err}"
        );
        assert!(!h.join("cluster").exists(), "{flag}: nothing is written");
    }
    let err = failure(
        &wingbeat(&h, &slurm_args(&["--mem=lots", "--dir", &cluster])),
        2,
    );
    assert!(err.contains("--mem"), "{err}");
    let err = failure(
        &wingbeat(&h, &slurm_args(&["--sbatch-arg=gres", "--dir", &cluster])),
        2,
    );
    assert!(err.contains("--sbatch-arg"), "{err}");
}

/// Runs `script` with bash in `cwd` (as a task when `task` is given).
fn run_script(script: &Path, cwd: &Path, home: &Path, task: Option<usize>) -> String {
    let mut cmd = Command::new("bash");
    cmd.arg(script).current_dir(cwd).env("WINGBEAT_HOME", home);
    if let Some(t) = task {
        cmd.env("SLURM_ARRAY_TASK_ID", t.to_string());
    }
    let out = cmd.output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{} failed:\n{text}", script.display());
    text
}

#[test]
fn hostile_printable_values_are_quoted_and_the_scripts_run_without_injection() {
    let h = home("slurm-scripts", "hostile");
    let root = h.display().to_string();
    let dir = format!(
        "{root}/dir with spaces/it's \"q\" $(touch {root}/pwned1) `touch {root}/pwned2` %a #x; touch {root}/pwned3"
    );
    let account = format!("acct \"x\" 'y' $(touch {root}/pwned4) #z");
    let setup = "echo \"setup ran in task ${SLURM_ARRAY_TASK_ID:-merge}\" >> setup.log";
    let submitted = json(&wingbeat(
        &h,
        &slurm_args(&[
            "--dir",
            &dir,
            "--account",
            &account,
            "--qos",
            "low prio",
            "--mem",
            "2G",
            "--constraint",
            "a&b|c",
            "--sbatch-arg=--comment=a b # c",
            "--setup",
            setup,
            "--json",
        ]),
    ));
    let path = |k: &str| PathBuf::from(submitted[k].as_str().unwrap());
    let (array, merge, logs) = (path("array_script"), path("merge_script"), path("log_dir"));
    assert!(array.starts_with(&dir), "{}", array.display());

    // Read back as sbatch reads them.
    for (script, log) in [(&array, "shard-%a.out"), (&merge, "merge.out")] {
        let text = std::fs::read_to_string(script).unwrap();
        let args = sbatch_arguments(&text);
        let expect = |a: String| assert!(args.contains(&a), "{a:?} not in {args:#?}\n{text}");
        let log_dir = logs.display().to_string().replace('%', "%%");
        expect(format!("--output={log_dir}/{log}"));
        expect(format!("--account={account}"));
        expect("--qos=low prio".into());
        expect("--mem=2G".into());
        expect("--constraint=a&b|c".into());
        expect("--comment=a b # c".into());
        assert!(
            text.lines().any(|l| l == setup),
            "the setup line is written verbatim:\n{text}"
        );
    }

    // Run the tasks and the merge as SLURM would.
    let work = h.join("work");
    std::fs::create_dir_all(&work).unwrap();
    for task in 0..2 {
        run_script(&array, &work, &h, Some(task));
    }
    run_script(&merge, &work, &h, None);
    let merged = path("merged_session");
    assert_eq!(manifest(&merged)["status"], "finished");
    for shard in submitted["shard_sessions"].as_array().unwrap() {
        assert_eq!(
            manifest(Path::new(shard.as_str().unwrap()))["status"],
            "finished"
        );
    }
    let setup_log = std::fs::read_to_string(work.join("setup.log")).unwrap();
    assert_eq!(
        setup_log,
        "setup ran in task 0\nsetup ran in task 1\nsetup ran in task merge\n"
    );
    // What an injected `touch ROOT/pwnedN` would have made.
    for n in 1..=4 {
        assert!(
            !h.join(format!("pwned{n}")).exists(),
            "pwned{n} was created"
        );
    }
}
