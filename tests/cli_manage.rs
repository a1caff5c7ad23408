//! The command line a user who never opens the workbench lives in (issue
//! 14): shell completions (real bash, and the zsh/fish protocol) and manual pages, `run STUDY --list-keys` (and
//! the README's key table, which must match it), `wingbeat cancel` and
//! `wingbeat rm`, and the same exit code for the same error in every
//! command.

mod cli_support;

use cli_support::{failure, home, json, manifest, wingbeat};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn stdout(out: &std::process::Output) -> String {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// What the bash completion offers for `words` (the last one is being
/// completed): the registration script sourced in a real `bash`, its
/// completion function called as bash calls it on TAB.
fn bash_completes(h: &Path, words: &[&str]) -> Vec<String> {
    let script = h.join("wingbeat.bash");
    std::fs::write(&script, stdout(&wingbeat(h, &["completions", "bash"]))).unwrap();
    let quoted: Vec<String> = words.iter().map(|w| format!("'{w}'")).collect();
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "source {script} && complete -p wingbeat >&2 && \
             COMP_WORDS=({words}) && COMP_CWORD=$(( ${{#COMP_WORDS[@]}} - 1 )) && \
             _clap_complete_wingbeat wingbeat \"${{COMP_WORDS[COMP_CWORD]}}\" && \
             printf '%s\\n' \"${{COMPREPLY[@]}}\"",
            script = script.display(),
            words = quoted.join(" ")
        ))
        .env("WINGBEAT_HOME", h)
        .output()
        .unwrap();
    let registered = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && registered.contains("-F _clap_complete_wingbeat wingbeat"),
        "{registered}"
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| !l.is_empty())
        .map(str::to_string)
        .collect()
}

/// What `COMPLETE=SHELL wingbeat -- WORDS…` answers (the protocol the zsh
/// and fish scripts speak), one candidate a line, without the help.
fn protocol_completes(h: &Path, shell: &str, words: &[&str]) -> Vec<String> {
    let mut cmd = Command::new(cli_support::bin());
    cmd.arg("--")
        .args(words)
        .env("WINGBEAT_HOME", h)
        .env("COMPLETE", shell);
    if shell == "zsh" {
        cmd.env("_CLAP_COMPLETE_INDEX", (words.len() - 1).to_string())
            .env("_CLAP_IFS", "\n");
    }
    let out = stdout(&cmd.output().unwrap());
    let help = if shell == "zsh" { ':' } else { '\t' };
    out.lines()
        .filter(|l| !l.is_empty())
        .map(|l| l.split(help).next().unwrap().replace("\\:", ":"))
        .collect()
}

#[test]
fn completions_offer_the_studys_set_keys_studies_sessions_and_birds() {
    let h = home("cli-manage", "completions");
    // The --set keys of the study on the line: the --list-keys list.
    let keys = bash_completes(
        &h,
        &["wingbeat", "run", "min-power-cruise", "--set", "mesh."],
    );
    assert_eq!(keys, ["mesh.points_per_variable="]);
    let scan_keys: BTreeSet<String> = listed_keys(&h, "pronation-scan")
        .iter()
        .map(|r| format!("{}=", r["key"].as_str().unwrap()))
        .collect();
    let offered = bash_completes(
        &h,
        &[
            "wingbeat",
            "run",
            "--bird",
            "hummingbird",
            "pronation-scan",
            "--set",
            "",
        ],
    );
    assert_eq!(offered.iter().cloned().collect::<BTreeSet<_>>(), scan_keys);
    // After an earlier --set, and for slurm.
    let later = bash_completes(
        &h,
        &[
            "wingbeat",
            "slurm",
            "cruise-speed-sweep",
            "--shards",
            "2",
            "--set",
            "speeds=4:8:4",
            "--set",
            "resolution.t",
        ],
    );
    assert_eq!(later, ["resolution.timesteps="]);
    // A wake study's source.KEY: the keys of its optimisation source.
    let source = bash_completes(
        &h,
        &[
            "wingbeat",
            "run",
            "wake-min-power-cruise",
            "--set",
            "source.mesh.",
        ],
    );
    assert_eq!(source, ["source.mesh.points_per_variable="]);
    // Studies of every kind after run.
    let studies = bash_completes(&h, &["wingbeat", "run", "wake-"]);
    assert!(studies.contains(&"wake-glide".to_string()), "{studies:?}");
    assert!(bash_completes(&h, &["wingbeat", "run", "pronation"]) == ["pronation-scan"]);
    // Birds after --bird.
    let birds = bash_completes(&h, &["wingbeat", "eval", "--bird", "pig"]);
    assert_eq!(birds, ["pigeon"]);
    // Session ids after show, export, plot, cancel, rm.
    stdout(&wingbeat(&h, &["run", "twist"]));
    let listed = json(&wingbeat(&h, &["sessions", "--json"]));
    let id = listed["sessions"][0]["id"].as_str().unwrap().to_string();
    for command in ["show", "export", "plot", "cancel", "rm"] {
        let offered = bash_completes(&h, &["wingbeat", command, "2"]);
        assert_eq!(offered, [id.as_str()], "{command}");
    }
    // zsh and fish: the same answers through the COMPLETE protocol.
    for shell in ["zsh", "fish"] {
        let keys = protocol_completes(
            &h,
            shell,
            &["wingbeat", "run", "min-power-cruise", "--set", "mesh."],
        );
        assert_eq!(keys, ["mesh.points_per_variable="], "{shell}");
        let sessions = protocol_completes(&h, shell, &["wingbeat", "show", "2"]);
        assert_eq!(sessions, [id.as_str()], "{shell}");
    }
    // Every shell's script registers the callback; it is what
    // `COMPLETE=SHELL wingbeat` prints.
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let script = stdout(&wingbeat(&h, &["completions", shell]));
        let out = Command::new(cli_support::bin())
            .env("COMPLETE", shell)
            .output()
            .unwrap();
        assert_eq!(script, stdout(&out), "{shell}");
        assert!(script.contains("COMPLETE"), "{shell}: {script}");
    }
    let err = failure(&wingbeat(&h, &["completions", "tcsh"]), 2);
    assert!(err.contains("tcsh"), "{err}");
}

#[test]
fn man_writes_one_page_per_command_and_overwrites_only_with_force() {
    let h = home("cli-manage", "man");
    let top = stdout(&wingbeat(&h, &["man"]));
    assert!(
        top.starts_with(".ie") || top.contains(".TH wingbeat"),
        "{top}"
    );
    let dir = h.join("man1");
    let written = stdout(&wingbeat(&h, &["man", "--out", dir.to_str().unwrap()]));
    let mut pages: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    pages.sort();
    for page in [
        "wingbeat.1",
        "wingbeat-run.1",
        "wingbeat-cancel.1",
        "wingbeat-rm.1",
        "wingbeat-slurm.1",
    ] {
        assert!(pages.contains(&page.to_string()), "{page} not in {pages:?}");
        assert!(written.contains(page), "{written}");
    }
    let run = std::fs::read_to_string(dir.join("wingbeat-run.1")).unwrap();
    assert!(
        run.contains(".TH wingbeat-run") && run.contains("list\\-keys"),
        "{run}"
    );
    let err = failure(&wingbeat(&h, &["man", "--out", dir.to_str().unwrap()]), 2);
    assert!(err.contains("--force"), "{err}");
    stdout(&wingbeat(
        &h,
        &["man", "--out", dir.to_str().unwrap(), "--force"],
    ));
}

/// The keys `run STUDY --list-keys --json` lists.
fn listed_keys(h: &Path, study: &str) -> Vec<serde_json::Value> {
    json(&wingbeat(h, &["run", study, "--list-keys", "--json"]))
        .as_array()
        .unwrap()
        .clone()
}

#[test]
fn list_keys_gives_every_key_with_what_it_takes_and_the_studys_value() {
    let h = home("cli-manage", "list-keys");
    let keys = listed_keys(&h, "cruise-speed-sweep");
    let find = |k: &str| {
        keys.iter()
            .find(|r| r["key"] == k)
            .unwrap_or_else(|| panic!("{k} not listed"))
            .clone()
    };
    // The pigeon's wing length (presets/birds/pigeon.toml) and a range.
    let wing = find("wing.length_m");
    assert!(
        wing["takes"].as_str().unwrap().contains("0.0001–10"),
        "{wing}"
    );
    let pigeon: f64 = wing["value"].as_str().unwrap().parse().unwrap();
    assert!(pigeon > 0.2 && pigeon < 0.5, "{wing}");
    assert_eq!(find("bird")["value"], "pigeon");
    assert!(find("mesh.points_per_variable")["takes"]
        .as_str()
        .unwrap()
        .contains("integer"));
    // --set and --bird are applied before listing.
    let out = wingbeat(
        &h,
        &[
            "run",
            "cruise-speed-sweep",
            "--set",
            "wing.length_m=0.4",
            "--list-keys",
            "--json",
        ],
    );
    let changed = json(&out);
    let row = changed
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["key"] == "wing.length_m")
        .unwrap()
        .clone();
    assert_eq!(row["value"], "0.4");
    // Text form, scans and wake studies too.
    let text = stdout(&wingbeat(&h, &["run", "cruise-speed-sweep", "--list-keys"]));
    assert!(
        text.contains("aero.cl45") && text.contains("bounds.elevation_deg"),
        "{text}"
    );
    assert!(listed_keys(&h, "pronation-scan")
        .iter()
        .any(|r| r["key"] == "bird"));
    assert!(listed_keys(&h, "wake-glide")
        .iter()
        .any(|r| r["key"] == "wake.control_points"));
    let err = failure(&wingbeat(&h, &["run", "no-such-study", "--list-keys"]), 2);
    assert!(err.contains("built-in studies"), "{err}");
}

/// `--list-keys` rows as `key → value` (`None`: no value).
fn values(h: &Path, args: &[&str]) -> std::collections::BTreeMap<String, Option<String>> {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.extend(["--list-keys", "--json"]);
    json(&wingbeat(h, &all))
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let value = r["value"].as_str().map(str::to_string);
            (r["key"].as_str().unwrap().to_string(), value)
        })
        .collect()
}

/// A number of a preset file, `[table] key`.
fn preset_number(file: &str, table: &str, key: &str) -> f64 {
    let text = std::fs::read_to_string(file).unwrap();
    let doc: toml::Table = toml::from_str(&text).unwrap();
    let value = &doc[table][key];
    value
        .as_float()
        .or(value.as_integer().map(|k| k as f64))
        .unwrap()
}

#[test]
fn list_keys_shows_a_scans_and_a_wake_studys_own_values() {
    let h = home("cli-manage", "list-keys-values");
    let scan_file = "presets/studies/pronation-scan.toml";
    let scan = values(&h, &["pronation-scan"]);
    // Every key of the scan has the value it runs with: the preset's.
    for (key, value) in &scan {
        assert!(value.is_some(), "{key} has no value: {scan:?}");
    }
    let number = |k: &str| scan[k].as_deref().unwrap().parse::<f64>().unwrap();
    assert_eq!(
        number("kinematics.frequency_hz"),
        preset_number(scan_file, "kinematics", "frequency_hz")
    );
    assert_eq!(number("kinematics.stroke_plane_deg"), -90.0);
    assert_eq!(number("resolution.timesteps"), 400.0);
    assert_eq!(
        number("parameters.stop_deg"),
        preset_number(scan_file, "parameters", "stop_deg")
    );
    assert_eq!(number("parameters.step_deg"), 1.0);
    // --set changes what is listed; lists are written as --set takes them.
    let set = values(&h, &["pronation-scan", "--set", "parameters.step_deg=2.5"]);
    assert_eq!(set["parameters.step_deg"].as_deref(), Some("2.5"));
    let convergence = values(&h, &["convergence"]);
    assert_eq!(
        convergence["parameters.elements"].as_deref(),
        Some("2,4,8,16,32,64")
    );

    let wake = values(&h, &["wake-glide"]);
    let wake_file = "presets/studies/wake-glide.toml";
    for key in [
        "control_points",
        "releases_per_beat",
        "steps_per_beat",
        "beats",
    ] {
        let listed: f64 = wake[&format!("wake.{key}")]
            .as_deref()
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(listed, preset_number(wake_file, "wake", key), "wake.{key}");
    }
    assert_eq!(wake["wake.release_only_extended"].as_deref(), Some("0"));
    // The default core radius: ¼ of the pigeon's mean chord S*/l*
    // (presets/birds/pigeon.toml; thesis §4.4.2).
    let bird = "presets/birds/pigeon.toml";
    let quarter_chord =
        0.25 * preset_number(bird, "wing", "area_m2") / preset_number(bird, "wing", "length_m");
    let core: f64 = wake["wake.core_radius_m"]
        .as_deref()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (core - quarter_chord).abs() < 1e-12,
        "{core} vs {quarter_chord}"
    );
    // A glide has no optimisation source and no session to take a wingbeat from.
    assert_eq!(wake["source.KEY"], None);
    assert_eq!(wake["from"], None);
    let cruise = values(
        &h,
        &[
            "wake-min-power-cruise",
            "--set",
            "source.mesh.points_per_variable=2",
        ],
    );
    assert_eq!(
        cruise["source.KEY"].as_deref(),
        Some("min-power-cruise with mesh.points_per_variable=2")
    );
}

#[test]
fn the_readme_key_table_matches_list_keys() {
    let h = home("cli-manage", "readme-keys");
    let readme = std::fs::read_to_string("README.md").unwrap();
    let table: Vec<&str> = readme
        .lines()
        .skip_while(|l| !l.starts_with("| key | value |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert!(!table.is_empty(), "README has no `| key | value |` table");
    let variables: Vec<String> = listed_keys(&h, "cruise-speed-sweep")
        .iter()
        .filter_map(|r| {
            r["key"]
                .as_str()?
                .strip_prefix("fixed.")
                .map(str::to_string)
        })
        .collect();
    let mut in_readme = BTreeSet::new();
    for row in table {
        let first = row.split('|').nth(1).unwrap();
        for key in first.split('`').skip(1).step_by(2) {
            match key.strip_suffix(".VAR") {
                Some(prefix) => in_readme.extend(variables.iter().map(|v| format!("{prefix}.{v}"))),
                None => {
                    in_readme.insert(key.to_string());
                }
            }
        }
    }
    let listed: BTreeSet<String> = listed_keys(&h, "cruise-speed-sweep")
        .iter()
        .map(|r| r["key"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(in_readme, listed, "README key table vs --list-keys");
}

/// A detached run of the full cruise-speed sweep on one thread: minutes of
/// work, so it is still running when cancelled. Its id and directory.
fn start_long_run(h: &Path) -> (String, PathBuf) {
    let started = json(&wingbeat(
        h,
        &[
            "run",
            "cruise-speed-sweep",
            "--detach",
            "--json",
            "--threads",
            "1",
        ],
    ));
    let id = started["session"].as_str().unwrap().to_string();
    let dir = PathBuf::from(started["path"].as_str().unwrap());
    let t = Instant::now();
    while manifest(&dir)["status"] != "running" {
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "the worker never started"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    (id, dir)
}

#[test]
fn cancel_stops_the_worker_and_keeps_the_session_resumable() {
    let h = home("cli-manage", "cancel");
    let (id, dir) = start_long_run(&h);
    let out = stdout(&wingbeat(&h, &["cancel", &id]));
    assert_eq!(out.trim(), format!("{id} cancelled"));
    let m = manifest(&dir);
    assert_eq!(m["status"], "cancelled", "{m}");
    // Cancelling it again, or a session that is not there: exit 2.
    let err = failure(&wingbeat(&h, &["cancel", &id]), 2);
    assert!(err.contains("not running"), "{err}");
    failure(&wingbeat(&h, &["cancel", "no-such-session"]), 2);
}

#[test]
fn rm_refuses_a_running_session_and_paths_outside_the_sessions_directory() {
    let h = home("cli-manage", "rm");
    let (id, dir) = start_long_run(&h);
    let err = failure(&wingbeat(&h, &["rm", "--yes", &id]), 2);
    assert!(err.contains("running") && err.contains("--force"), "{err}");
    assert!(dir.join("manifest.json").is_file());
    // Not a terminal and no --yes: asks nobody, deletes nothing.
    let out = wingbeat(&h, &["rm", "--force", &id]);
    assert!(failure(&out, 2).contains("--yes"));
    assert!(dir.is_dir());
    // --force cancels the worker, then deletes.
    let out = stdout(&wingbeat(&h, &["rm", "--yes", "--force", &id]));
    assert_eq!(out.trim(), format!("deleted {id}"));
    assert!(!dir.exists());
    failure(&wingbeat(&h, &["show", &id]), 2);

    // A session directory outside the sessions directory is never deleted.
    stdout(&wingbeat(
        &h,
        &[
            "run",
            "pronation-scan",
            "--set",
            "resolution.elements=8",
            "--set",
            "resolution.timesteps=64",
        ],
    ));
    let sessions: Vec<PathBuf> = std::fs::read_dir(h.join("sessions"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("manifest.json").is_file())
        .collect();
    let [inside] = sessions.as_slice() else {
        panic!("one session expected: {sessions:?}");
    };
    let outside = h.join("elsewhere");
    std::fs::create_dir_all(&outside).unwrap();
    let copy = outside.join("copy");
    assert!(Command::new("cp")
        .arg("-r")
        .arg(inside)
        .arg(&copy)
        .status()
        .unwrap()
        .success());
    let err = failure(&wingbeat(&h, &["rm", "--yes", copy.to_str().unwrap()]), 2);
    assert!(err.contains("not in the sessions directory"), "{err}");
    assert!(copy.join("manifest.json").is_file());
    // Inside, by path: deleted.
    stdout(&wingbeat(&h, &["rm", "--yes", inside.to_str().unwrap()]));
    assert!(!inside.exists());
}

/// Every command, given a bad value, an unknown name or a missing session,
/// exits 2 and names the field and the value; a write the system refuses
/// exits 1 (docs/formats.md#exit-codes). One row per case: the arguments
/// (`SESSION` is a finished session of this home), the exit code, and what
/// the message must name.
#[test]
fn every_command_gives_the_same_exit_code_for_the_same_error() {
    let h = home("cli-manage", "exit-codes");
    stdout(&wingbeat(&h, &["run", "twist"]));
    let listed = json(&wingbeat(&h, &["sessions", "--json"]));
    let session = listed["sessions"][0]["id"].as_str().unwrap().to_string();
    let eval = |speed: &'static str| {
        vec![
            "eval",
            "--speed",
            speed,
            "--frequency",
            "9",
            "--elevation",
            "50",
            "--pronation",
            "10",
            "--stroke-plane",
            "-20",
            "--extension",
            "0.5",
            "--downstroke-ratio",
            "0.5",
        ]
    };
    let shards = ["slurm", "cruise-speed-sweep", "--shards"];
    let cases: Vec<(Vec<&str>, i32, &[&str])> = vec![
        // Bad values: the field, the value and the allowed range.
        (eval("1000"), 2, &["--speed", "1000", "100"]),
        (eval("nan"), 2, &["--speed", "NaN"]),
        (
            vec!["run", "twist", "--set", "parameters.samples=2"],
            2,
            &["parameters.samples", "2", "8"],
        ),
        (
            vec!["run", "twist", "--threads", "0"],
            2,
            &["--threads", "0", "1024"],
        ),
        (
            vec!["run", "cruise-speed-sweep", "--shard", "5/2"],
            2,
            &["--shard", "5"],
        ),
        ([&shards[..], &["0"]].concat(), 2, &["--shards", "0"]),
        (
            [&shards[..], &["2", "--time", "99"]].concat(),
            2,
            &["--time", "99"],
        ),
        (
            [&shards[..], &["2", "--mem", "4G\n"]].concat(),
            2,
            &["--mem", "control character"],
        ),
        (
            vec!["rerun", "SESSION", "--threads", "0"],
            2,
            &["--threads", "0"],
        ),
        (
            vec!["cancel", "SESSION", "--timeout", "0"],
            2,
            &["--timeout", "0"],
        ),
        (
            vec!["export", "SESSION", "--what", "tables", "--format", "vtk"],
            2,
            &["--format", "vtk"],
        ),
        (
            vec!["plot", "SESSION", "--what", "power-curve", "--out", "f.pdf"],
            2,
            &["--out", "f.pdf"],
        ),
        (
            vec!["bench", "studies", "--only", "twist"],
            2,
            &["--only", "twist"],
        ),
        (
            vec!["bench", "optimise", "--set", "search.qp=simplex"],
            2,
            &["search.qp", "simplex", "active-set or clarabel"],
        ),
        // Regression: a --set of a key a part sets itself was accepted and
        // silently had no effect (acceleration ran all 45 points at its
        // five accelerations).
        (
            vec!["run", "acceleration", "--set", "axes.acceleration_ms2=0"],
            2,
            &[
                "axes.acceleration_ms2=0",
                "part `4 and 12 m/s`",
                "cruise-speed-sweep",
            ],
        ),
        (
            vec!["run", "min-power-cruise", "--set", "search.kernel=slow"],
            2,
            &["search.kernel", "slow", "fast, reference"],
        ),
        (
            vec!["bench", "optimise", "--set", "mesh.points_per_variable=2"],
            2,
            &["mesh.points_per_variable", "search.early_stop"],
        ),
        (
            vec!["bench", "eval", "--set", "search.qp=clarabel"],
            2,
            &["search.qp=clarabel", "bench optimise"],
        ),
        (vec!["presets", "--kind", "fish"], 2, &["--kind", "fish"]),
        (vec!["completions", "tcsh"], 2, &["tcsh"]),
        (vec!["sessions", "--bogus"], 2, &["--bogus"]),
        // Unknown names: the name and what exists.
        (
            vec!["run", "no-such-study"],
            2,
            &["no-such-study", "built-in studies"],
        ),
        (
            vec!["run", "twist", "--set", "no.key=1"],
            2,
            &["no.key", "valid keys"],
        ),
        (
            vec!["run", "twist", "--bird", "dodo"],
            2,
            &["dodo", "built-in birds"],
        ),
        (
            [&["eval", "--bird", "dodo"][..], &eval("10")[1..]].concat(),
            2,
            &["dodo", "built-in birds"],
        ),
        (
            [&["slurm", "no-such-study"][..], &["--shards", "2"]].concat(),
            2,
            &["no-such-study", "built-in studies"],
        ),
        (
            vec!["schema", "no-such-doc"],
            2,
            &["no-such-doc", "results"],
        ),
        (
            vec!["export", "SESSION", "--what", "tables", "--table", "nope"],
            2,
            &["table", "twist"],
        ),
        (
            vec![
                "plot",
                "SESSION",
                "--what",
                "histories",
                "--solution",
                "7.7",
            ],
            2,
            &["7.7"],
        ),
        (
            vec!["export", "SESSION", "--what", "wake"],
            2,
            &["wake case"],
        ),
        // A missing session, in every command that takes one.
        (vec!["show", "nope"], 2, &["nope"]),
        (vec!["export", "nope", "--what", "solutions"], 2, &["nope"]),
        (vec!["plot", "nope", "--what", "power-curve"], 2, &["nope"]),
        (vec!["cancel", "nope"], 2, &["nope"]),
        (vec!["rm", "--yes", "nope"], 2, &["nope"]),
        (vec!["rerun", "nope"], 2, &["nope"]),
        (vec!["merge", "merged", "nope"], 2, &["nope"]),
        (
            vec!["run", "cruise-speed-sweep", "--resume", "--session", "nope"],
            2,
            &["nope"],
        ),
        (
            vec!["run", "wake-min-power-cruise", "--from", "nope"],
            2,
            &["nope"],
        ),
        // Refused for what the session is.
        (vec!["cancel", "SESSION"], 2, &["not running"]),
        (vec!["merge", "merged", "SESSION"], 2, &["not a shard"]),
        // The system refuses the write: a failure, not bad input.
        (
            vec![
                "export",
                "SESSION",
                "--what",
                "tables",
                "--format",
                "json",
                "--out",
                "/dev/full",
            ],
            1,
            &["/dev/full"],
        ),
        (
            vec!["man", "--out", "/proc/wingbeat-man"],
            1,
            &["/proc/wingbeat-man"],
        ),
    ];
    let mut commands = BTreeSet::new();
    for (args, code, named) in &cases {
        let args: Vec<String> = args
            .iter()
            .map(|a| a.replace("SESSION", &session).replace("\\n", "\n"))
            .collect();
        let out = Command::new(cli_support::bin())
            .args(&args)
            .current_dir(&h)
            .env("WINGBEAT_HOME", &h)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(*code), "{args:?}: {err}");
        for name in *named {
            assert!(
                err.contains(name),
                "{args:?}: the message does not name `{name}`: {err}"
            );
        }
        commands.insert(args[0].clone());
    }
    let every: BTreeSet<String> = [
        "eval",
        "run",
        "show",
        "export",
        "plot",
        "cancel",
        "rm",
        "slurm",
        "merge",
        "rerun",
        "schema",
        "presets",
        "sessions",
        "bench",
        "man",
        "completions",
    ]
    .map(String::from)
    .into();
    assert_eq!(commands, every);
}
