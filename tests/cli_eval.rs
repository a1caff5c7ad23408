//! `wingbeat eval` and `wingbeat presets` as a script would use them.

mod cli_support;

use std::process::{Command, Output};

fn wingbeat(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wingbeat"))
        .args(args)
        .env(
            "WINGBEAT_HOME",
            std::env::temp_dir().join("wingbeat-cli-eval-tests"),
        )
        .output()
        .expect("run wingbeat")
}

const TABLE4: &[&str] = cli_support::TABLE4_EVAL;

fn with(extra: &[&str]) -> Vec<String> {
    TABLE4.iter().chain(extra).map(|s| s.to_string()).collect()
}

fn run_strings(args: &[String]) -> Output {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    wingbeat(&refs)
}

#[test]
fn eval_json_has_the_contract_keys_and_converges() {
    let out = run_strings(&with(&["--json"]));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    for key in [
        "fx_n",
        "fy_n",
        "fz_n",
        "power_w",
        "power_per_wing_w",
        "body_drag_n",
        "weight_n",
        "fx_required_n",
        "fz_required_n",
        "advance_ratio",
        "tip_speed_ms",
        "induced_velocity_ms",
        "power_loading_n_per_w",
        "converged",
        "speed_ms",
        "frequency_hz",
        "elevation_deg",
        "pronation_deg",
        "stroke_plane_deg",
        "extension",
        "downstroke_ratio",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["converged"], true);
    assert_eq!(v["induced_velocity_ms"].as_array().unwrap().len(), 2);
    let per_wing = v["power_per_wing_w"].as_f64().unwrap();
    assert!((per_wing - 20.7).abs() < 0.05, "{per_wing}");
}

#[test]
fn eval_table_is_human_readable() {
    let out = run_strings(&with(&[]));
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("mechanical power, one wing (W)"));
    assert!(text.contains("converged"));
}

#[test]
fn history_csv_has_units_and_one_row_per_time_point() {
    let path = std::env::temp_dir().join(format!("wingbeat-history-{}.csv", std::process::id()));
    let out = run_strings(&with(&[
        "--history",
        path.to_str().unwrap(),
        "--timesteps",
        "120",
    ]));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    for column in [
        "time_s",
        "phase",
        "elevation_deg",
        "cfx",
        "ct",
        "cp",
        "power_per_wing_w",
        "alpha_deg_e01_r0.0050m",
        "cl_e32_",
    ] {
        assert!(header.contains(column), "header lacks {column}: {header}");
    }
    assert_eq!(lines.count(), 120);
    std::fs::remove_file(path).ok();
}

#[test]
fn out_of_range_flags_exit_2_naming_flag_and_range() {
    for (flag, value, range) in [
        ("--frequency", "600", "0 ≤ --frequency ≤ 500"),
        ("--extension", "1.5", "0 ≤ --extension ≤ 1"),
        ("--elevation", "-5", "0 ≤ --elevation ≤ 90"),
        ("--downstroke-ratio", "0.99", "--downstroke-ratio ≤ 0.95"),
        ("--elements", "0", "1 ≤ --elements ≤ 1024"),
        ("--speed", "nan", "--speed"),
    ] {
        let mut args = with(&[]);
        let at = args.iter().position(|a| a == flag);
        match at {
            Some(i) => args[i + 1] = value.to_string(),
            None => {
                args.push(flag.to_string());
                args.push(value.to_string());
            }
        }
        let out = run_strings(&args);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(flag) && err.contains(range),
            "{flag} {value}: {err}"
        );
        assert!(out.stdout.is_empty(), "nothing on stdout on error");
    }
}

#[test]
fn bad_model_and_bird_names_exit_2() {
    let out = run_strings(&with(&["--model", "magic"]));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("aero-only"));
    let mut args = with(&[]);
    args[2] = "dodo".into();
    let out = run_strings(&args);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("pigeon"));
    args[2] = "mass:-1".into();
    let out = run_strings(&args);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("0.001 ≤ mass ≤ 50 kg"));
}

fn bird_file(name: &str, from: &str, to: &str) -> std::path::PathBuf {
    let text = include_str!("../presets/birds/pigeon.toml").replace(from, to);
    let path = std::env::temp_dir().join(format!("wingbeat-{}-{name}.toml", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn bad_bird_files_name_the_file_and_key() {
    // (case, text to replace, replacement, what the message must contain)
    let cases = [
        (
            "unknown",
            "hand_ratio = 0.74",
            "hand_ratio = 0.74\nwingspan_m = 0.7",
            "wingspan_m",
        ),
        ("missing", "hand_ratio = 0.74\n", "", "hand_ratio"),
        ("nan", "length_m = 0.32", "length_m = nan", "wing.length_m"),
        (
            "range",
            "hand_ratio = 0.74",
            "hand_ratio = 1.7",
            "0 ≤ wing.hand_ratio ≤ 1",
        ),
        ("syntax", "cl45 = 1.6", "cl45 = ", "line"),
    ];
    for (name, from, to, needle) in cases {
        let path = bird_file(name, from, to);
        let mut args = with(&[]);
        args[2] = path.to_string_lossy().into_owned();
        let out = run_strings(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(&*path.to_string_lossy()),
            "{name}: file not named: {err}"
        );
        assert!(err.contains(needle), "{name}: `{needle}` not in: {err}");
        std::fs::remove_file(path).ok();
    }
}

#[test]
fn presets_json_lists_birds() {
    let out = wingbeat(&["presets", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = v["presets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    for n in ["pigeon", "hummingbird", "allometric-1kg"] {
        assert!(names.contains(&n), "{names:?}");
    }
    assert!(v["presets"][0]["kind"].is_string() && v["presets"][0]["description"].is_string());
}

#[test]
fn allometric_bird_from_the_command_line() {
    let mut args = with(&["--json"]);
    args[2] = "mass:1".into();
    let out = run_strings(&args);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["weight_n"].as_f64().unwrap() - 9.81).abs() < 1e-9);
}
