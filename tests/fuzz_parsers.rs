//! Issue #18 item 11: property tests that feed the parsers of everything a
//! user or a disk hands wingbeat — bird and study TOML, `--set`, the
//! session's JSON files — arbitrary input: real files mutated byte by byte
//! and token by token, and free text. None may panic; every refusal is an
//! error with a message.
//!
//! Bounded in CI (proptest's default of 256 cases per property); before a
//! release run longer: `PROPTEST_CASES=100000 cargo test --release --test
//! fuzz_parsers` (see docs/reliability.md).

use proptest::prelude::*;
use wingbeat::preset;
use wingbeat::session::{Manifest, Progress};
use wingbeat::study::results::StudyResults;

const BIRD: &str = include_str!("../presets/birds/pigeon.toml");
const STUDY: &str = include_str!("../presets/studies/cruise-speed-sweep.toml");
const CLIMB: &str = include_str!("../presets/studies/climb.toml");
const SCAN: &str = include_str!("../presets/studies/pronation-scan.toml");
const WAKE: &str = include_str!("../presets/studies/wake-glide.toml");

/// Values a hostile or careless user types.
fn nasty_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("1e-300".to_string()),
        Just("-0".to_string()),
        Just("".to_string()),
        Just("0:1e9:1e-9".to_string()),
        Just("1:0:-1".to_string()),
        Just(",,,".to_string()),
        Just("\u{1b}[2J".to_string()),
        Just("18446744073709551616".to_string()),
        any::<f64>().prop_map(|x| x.to_string()),
        any::<i64>().prop_map(|x| x.to_string()),
        "[ -~]{0,12}",
        ".{0,12}",
    ]
}

/// `text` with one edit: a span removed, a nasty value or free text
/// inserted, or a number replaced by a nasty value.
fn mutated(text: &'static str) -> impl Strategy<Value = String> {
    let len = text.len();
    (0..=len, 0..=len, nasty_value(), 0..3u8).prop_map(move |(a, b, value, how)| {
        let (lo, hi) = (a.min(b), a.max(b));
        let at = |i: usize| {
            (0..=i)
                .rev()
                .find(|&j| text.is_char_boundary(j))
                .unwrap_or(0)
        };
        let (lo, hi) = (at(lo), at(hi));
        match how {
            0 => format!("{}{}", &text[..lo], &text[hi..]),
            1 => format!("{}{value}{}", &text[..lo], &text[lo..]),
            _ => {
                // The first number at or after `lo`, replaced.
                let rest = &text[lo..];
                match rest.find(|c: char| c.is_ascii_digit()) {
                    Some(i) => {
                        let start = lo + i;
                        let end = text[start..]
                            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                            .map_or(len, |j| start + j);
                        format!("{}{value}{}", &text[..start], &text[end..])
                    }
                    None => format!("{text}{value}"),
                }
            }
        }
    })
}

/// A refusal says something.
fn explained<T, E: std::fmt::Display>(r: Result<T, E>) -> bool {
    match r {
        Ok(_) => true,
        Err(e) => !e.to_string().trim().is_empty(),
    }
}

proptest! {
    #[test]
    fn bird_toml_never_panics(text in mutated(BIRD)) {
        prop_assert!(explained(preset::bird::parse(&text, "fuzz.toml")));
    }

    #[test]
    fn study_toml_never_panics(text in prop_oneof![mutated(STUDY), mutated(CLIMB)]) {
        prop_assert!(explained(preset::study::parse(&text, "fuzz.toml")));
    }

    #[test]
    fn scan_and_wake_toml_never_panic(scan in mutated(SCAN), wake in mutated(WAKE)) {
        prop_assert!(explained(preset::scan::parse(&scan, "fuzz.toml")));
        prop_assert!(explained(preset::wake::parse(&wake, "fuzz.toml")));
    }

    #[test]
    fn free_text_as_toml_never_panics(text in ".{0,200}") {
        prop_assert!(explained(preset::bird::parse(&text, "fuzz.toml")));
        prop_assert!(explained(preset::study::parse(&text, "fuzz.toml")));
    }

    #[test]
    fn set_never_panics(
        keys in prop::collection::vec(prop::sample::select(set_keys()), 1..4),
        values in prop::collection::vec(nasty_value(), 4),
        study in prop::sample::select(vec![
            "cruise-speed-sweep", "climb", "pronation-scan", "wake-glide",
        ]),
    ) {
        let sets: Vec<String> = keys
            .iter()
            .zip(&values)
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        prop_assert!(explained(preset::any::build(study, None, &sets)));
    }

    #[test]
    fn session_json_never_panics(text in prop_oneof![
        mutated(MANIFEST),
        mutated(PROGRESS),
        ".{0,200}",
    ]) {
        prop_assert!(explained(serde_json::from_str::<Manifest>(&text)));
        prop_assert!(explained(serde_json::from_str::<Progress>(&text)));
        prop_assert!(explained(serde_json::from_str::<StudyResults>(&text)));
    }
}

/// Every `--set` key of every kind of study, and a few that are not.
fn set_keys() -> Vec<String> {
    let mut keys: Vec<String> = wingbeat::study::spec::set_keys()
        .into_iter()
        .map(|k| k.key)
        .collect();
    keys.extend(
        [
            "parameters.step_deg",
            "wake.control_points",
            "wake.steps_per_beat",
            "nope",
            "",
        ]
        .map(String::from),
    );
    keys
}

const MANIFEST: &str = r#"{
  "schema_version": 1,
  "id": "20260301-100000-min-power-cruise-aaaa",
  "name": "baseline",
  "study": "min-power-cruise",
  "bird": "pigeon",
  "overrides": [{"key": "speeds", "value": "4"}],
  "status": "running",
  "created": "2026-03-01T10:00:00Z",
  "updated": "2026-03-01T10:00:00Z",
  "pid": 12345,
  "program_version": "0.1.0"
}"#;

const PROGRESS: &str = r#"{
  "schema_version": 1,
  "pid": 12345,
  "units_done": 3,
  "units_total": 10,
  "stage": "search",
  "heartbeat_unix_ms": 1767000000000
}"#;
