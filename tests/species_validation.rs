//! The `species-validation` study at small settings against what the thesis
//! says of its model and real birds (§5.2.6, §5.3.2: the power-optimal
//! wingbeats use frequencies above those measured), and its data files.

mod cli_support;

use cli_support::{home, json, run_args, wingbeat};
use wingbeat::preset;

/// Small settings: 2 mesh points per variable, coarse search and final
/// resolutions (docs/validation.md gives the full-settings numbers).
const SMALL: &[&str] = &[
    "mesh.points_per_variable=2",
    "resolution.elements=12",
    "resolution.timesteps=80",
    "resolution.search_elements=6",
    "resolution.search_timesteps=32",
];

fn statement<'a>(h: &'a serde_json::Value, starts: &str) -> &'a serde_json::Value {
    h["statements"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["claim"].as_str().unwrap().starts_with(starts))
        .unwrap_or_else(|| panic!("no statement `{starts}`: {h:#}"))
}

#[test]
fn the_model_overpredicts_the_measured_frequencies_as_the_thesis_says() {
    // As a user runs it: `wingbeat run species-validation`, then `show`.
    let home = home("species-validation", "thesis");
    let session = home.join("validation");
    let session_arg = session.display().to_string();
    let r = json(&wingbeat(
        &home,
        &run_args(
            "species-validation",
            SMALL,
            &["--json", "--session", &session_arg],
        ),
    ));
    let h = &r["summary"]["headline"];
    assert_eq!(h["kind"], "species-validation");
    // One row per observation of presets/data/wingbeat-measurements.csv
    // (16 Pennycuick 2001 species, the hovering hummingbird, the starling's
    // two metabolic powers), each with the model's frequency.
    let rows = h["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 19);
    let flapping: Vec<_> = rows
        .iter()
        .filter(|r| r["flight"] == "continuous-flapping")
        .collect();
    assert_eq!(flapping.len(), 11);
    // At these small settings the search may miss a bird (the 9 kg swan's
    // few converging starts, docs/validation.md); most must be found.
    let ratios: Vec<f64> = flapping
        .iter()
        .filter_map(|r| r["model_ratio"].as_f64())
        .collect();
    assert!(ratios.len() >= 9, "{} of 11 birds solved", ratios.len());
    assert_eq!(h["model"]["n"], ratios.len());
    // §5.2.6 / §5.3.2: frequencies above those measured — for the median
    // of the continuously flapping birds, and for most of them one by one.
    let s = statement(h, "§5.2.6, §5.3.2");
    assert_eq!(s["holds"], true, "{s:#}");
    let above = ratios.iter().filter(|x| **x > 1.0).count();
    assert!(
        above + 2 >= ratios.len(),
        "{above} of {} above the measured frequency",
        ratios.len()
    );
    // Pennycuick's 1996 law is a fit to birds like these: within 20 % of
    // them (Pennycuick 2001: observed/f_ref 0.81–1.04, median 0.93).
    let law = &h["pennycuick"];
    let median = law["median"].as_f64().unwrap();
    assert!(
        (1.0 / 1.04..=1.0 / 0.81).contains(&median),
        "law median {median}"
    );
    assert_eq!(statement(h, "Pennycuick's 1996 law")["holds"], true);
    // The pigeon's minimum-power speed with speed free, against Pennycuick
    // 1968's calculated 8–9 m/s (the thesis, §5.2.4: its model's is higher).
    let vmp = h["minimum_power"].as_array().unwrap();
    let pigeon = vmp.iter().find(|m| m["bird"] == "pigeon").unwrap();
    let v = pigeon["model_v_mp_ms"].as_f64().unwrap();
    assert!(
        v > 9.0,
        "thesis §5.2.4: V_mp above the calculated 8–9 m/s, got {v}"
    );
    // What the data cannot show is said.
    let missing = h["missing"].to_string();
    assert!(
        missing.contains("pigeon-speed-kinematics.csv has no rows"),
        "{missing}"
    );
    assert!(missing.contains("stroke amplitude"), "{missing}");
    assert_eq!(r["tables"][0]["name"], "species-validation");
    // The text a user reads: the table of measured against predicted and
    // the statements.
    let shown = wingbeat(&home, &["show", &session_arg]);
    let text = String::from_utf8_lossy(&shown.stdout);
    assert!(shown.status.success(), "{text}");
    assert!(text.contains("measured against predicted"), "{text}");
    assert!(
        text.contains("hooded-crow") && text.contains("3.84"),
        "{text}"
    );
    assert!(
        text.contains("Pennycuick 1996 law") && text.contains("holds  §5.2.6"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&home);
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

const HEADER: &str = "bird,flight,speed_ms,speed_sd_ms,frequency_hz,frequency_sd_hz,amplitude_deg,power_w,power_kind,source_mass_kg,source_wingspan_m,source_wing_area_m2,source_aspect_ratio,source,notes\n";

#[test]
fn a_users_data_file_is_read_and_recorded_by_absolute_path() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "mine.csv",
        &format!("{HEADER}hooded-crow,continuous-flapping,10.5,,3.84,,,,,0.553,0.925,0.147,,my notebook,one row\n"),
    );
    let sets = vec![format!("data={file}"), "minimum_power_birds=".into()];
    let all: Vec<String> = SMALL.iter().map(|s| s.to_string()).chain(sets).collect();
    let (spec, overrides) = preset::study::build("species-validation", None, &all).unwrap();
    let data = spec.validation.as_ref().unwrap();
    assert_eq!(data.observations.len(), 1);
    assert!(data.minimum_power_birds.is_empty());
    assert_eq!(spec.parts.len(), 1);
    assert_eq!(spec.parts[0].sets, ["bird=hooded-crow", "speeds=10.5"]);
    let recorded = std::fs::canonicalize(&file).unwrap();
    assert_eq!(data.measurements_file, recorded.display().to_string());
    assert!(overrides
        .iter()
        .any(|o| o.value == recorded.display().to_string()));
}

#[test]
fn bad_rows_and_keys_are_refused_naming_file_line_field_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let build = |sets: &[String]| {
        let all: Vec<String> = SMALL
            .iter()
            .map(|s| s.to_string())
            .chain(sets.iter().cloned())
            .collect();
        preset::study::build("species-validation", None, &all)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let bad = |name: &str, row: &str| {
        let file = write(dir.path(), name, &format!("{HEADER}{row}\n"));
        (file.clone(), build(&[format!("data={file}")]))
    };
    let (file, e) = bad(
        "negative.csv",
        "hooded-crow,continuous-flapping,10.5,,-3.84,,,,,,,,,src,n",
    );
    assert!(
        e.contains(&format!("{file}:2")) && e.contains("frequency_hz") && e.contains("-3.84"),
        "{e}"
    );
    let (_, e) = bad(
        "dodo.csv",
        "dodo,continuous-flapping,10.5,,3.84,,,,,,,,,src,n",
    );
    assert!(e.contains("bird `dodo` does not resolve"), "{e}");
    let (_, e) = bad(
        "fast.csv",
        "hooded-crow,continuous-flapping,500,,3.84,,,,,,,,,src,n",
    );
    assert!(e.contains("speed_ms") && e.contains("500"), "{e}");
    let (_, e) = bad(
        "nothing.csv",
        "hooded-crow,continuous-flapping,10.5,,,,,,,,,,,src,n",
    );
    assert!(e.contains("nothing measured"), "{e}");
    let (_, e) = bad(
        "kind.csv",
        "hooded-crow,continuous-flapping,10.5,,,,,12,,,,,,src,n",
    );
    assert!(e.contains("power_kind"), "{e}");
    // A validation study takes its birds and speeds from its data.
    let e = build(&["bird=pigeon".into()]);
    assert!(e.contains("bird") && e.contains("from its data"), "{e}");
    let e = build(&["speeds=0:10:5".into()]);
    assert!(e.contains("speeds"), "{e}");
    // Only a validation study takes data keys.
    let e = preset::study::build("min-power-cruise", None, &["data=x.csv".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("only a validation study"), "{e}");
}
