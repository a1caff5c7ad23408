use super::*;
use crate::model::species::Rule;

#[test]
fn built_in_birds_parse() {
    for (name, _) in BUILT_IN {
        let bird = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&bird.name, name);
    }
    assert_eq!(summaries().len(), BUILT_IN.len());
}

#[test]
fn every_file_of_the_library_is_built_in() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/birds");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            Some(name.strip_suffix(".toml")?.to_string())
        })
        .collect();
    files.sort();
    let mut listed: Vec<String> = BUILT_IN.iter().map(|(n, _)| n.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed);
    assert!(listed.len() >= 30 + 3, "at least 30 species");
}

#[test]
fn the_library_runs_lightest_to_heaviest() {
    let masses: Vec<f64> = summaries().iter().skip(3).map(|b| b.mass_kg).collect();
    assert!(masses.windows(2).all(|w| w[0] <= w[1]), "{masses:?}");
    assert!(
        masses[0] < 0.01 && *masses.last().unwrap() > 9.0,
        "hummingbird to swan"
    );
}

#[test]
fn pigeon_preset_is_the_design_pigeon() {
    let file = load("pigeon").unwrap();
    let code = Bird::pigeon();
    assert_eq!(file, code);
}

#[test]
fn allometric_forms_agree() {
    let a = load("mass:1").unwrap();
    let b = load("allometric-1kg").unwrap();
    assert_eq!(a.wing_length_m, b.wing_length_m);
    assert!((a.wing_length_m - 0.528).abs() < 1e-12);
    assert_eq!(a, Bird::allometric(1.0));
    assert_eq!(load("mass:0.40").unwrap().name, "mass:0.4");
}

#[test]
fn measurements_on_the_command_line() {
    let loaded = load_described("mass:0.4,span:0.67,area:0.065").unwrap();
    assert_eq!(loaded.form, Form::Measured);
    assert_eq!(loaded.bird.name, "mass:0.4,span:0.67,area:0.065");
    let d = loaded.derivation.unwrap();
    assert_eq!(d.wing_length_m.rule, Rule::LengthFromSpan);
    assert_eq!(d.wing_area_m2.rule, Rule::AreaFromTotal);
    // Any order, spaces, aspect ratio and wing mass; the name is canonical.
    let b = load(" span:0.67 , ar:6.9, mass:0.4,wing_mass:0.03").unwrap();
    assert_eq!(b.name, "mass:0.4,span:0.67,ar:6.9,wing_mass:0.03");
    assert_eq!(b.wing_mass_kg, 0.03);
}

#[test]
fn a_measured_file_and_the_same_command_line_give_the_same_bird() {
    let file = load("common-swift").unwrap();
    let line = load("mass:0.038,span:0.4,area:0.0168").unwrap();
    assert_eq!(
        Bird {
            name: String::new(),
            ..file
        },
        Bird {
            name: String::new(),
            ..line
        }
    );
}

fn error(spec: &str) -> String {
    load(spec).expect_err(spec).to_string()
}

#[test]
fn bad_command_line_birds_name_the_key_value_and_reason() {
    let e = error("mass:0.4,span:0.05");
    assert!(
        e.contains("--bird mass:0.4,span:0.05") && e.contains("span = 0.05"),
        "{e}"
    );
    assert!(e.contains("shorter than the body"), "{e}");
    let e = error("mass:0.4,span:0.6,area:0.3");
    assert!(
        e.contains("area = 0.3") && e.contains("half the span"),
        "{e}"
    );
    let e = error("mass:0.4,span:0.6,ar:1");
    assert!(e.contains("ar = 1") && e.contains("2 ≤ ar ≤ 50"), "{e}");
    let e = error("mass:0.4,span:abc");
    assert!(e.contains("span = abc") && e.contains("metres"), "{e}");
    let e = error("mass:0.4,spam:0.6");
    assert!(e.contains("unknown key `spam`"), "{e}");
    let e = error("span:0.6");
    assert!(e.contains("mass:KG is required"), "{e}");
    let e = error("mass:0.4,mass:0.5");
    assert!(e.contains("twice"), "{e}");
    let e = error("mass:inf");
    assert!(e.contains("mass = inf"), "{e}");
    let e = error("mass:-1");
    assert!(e.contains("0.001 ≤ mass ≤ 50 kg"), "{e}");
    let e = error("dodo");
    assert!(e.contains("mass:KG,span:M,area:M2"), "{e}");
}

#[test]
fn summaries_carry_the_rules() {
    let s = summary("common-wood-pigeon").unwrap();
    assert_eq!(s.form, Form::Measured);
    assert_eq!(s.wingspan_m, Some(0.751));
    assert!((s.aspect_ratio.unwrap() - 0.751 * 0.751 / 0.0797).abs() < 1e-12);
    let symbols: Vec<&str> = s.derived().iter().map(|d| d.0).collect();
    assert_eq!(symbols, ["S", "w_b", "l*", "S*", "m_w", "R_g*", "S_b"]);
    let p = summary("pigeon").unwrap();
    assert_eq!(p.form, Form::Explicit);
    assert!(p.derived().iter().all(|d| d.3 == Rule::Explicit));
    let h = summary("rufous-hummingbird").unwrap();
    assert_eq!(h.form, Form::Allometric);
    assert!(!h.warnings.is_empty());
}

/// Issue 13's record of a bird from measurements: its kind, what was
/// measured, every parameter flown and the rule of each derived value.
#[test]
fn a_measured_bird_is_recorded_with_its_measurements_and_rules() {
    let r = record("mass:0.4,span:0.67,area:0.065", &[]).unwrap();
    assert_eq!(r.form, "measured");
    let BirdSource::Measured { measured } = &r.source else {
        panic!("source {:?}", r.source);
    };
    assert_eq!(measured.wingspan_m, Some(0.67));
    let d = r.derivation.as_ref().expect("a derivation");
    assert_eq!(r.parameters.wing.length_m, d.wing_length_m.value);
    assert_eq!(r.parameters.wing.area_m2, d.wing_area_m2.value);
    assert_eq!(r.bird(), load("mass:0.4,span:0.67,area:0.065").unwrap());
    // mass alone stays allometric, a measured file is recorded by its preset
    // source with its derivation, an explicit file has none.
    let a = record("mass:0.4", &[]).unwrap();
    assert_eq!(a.form, "allometric");
    assert_eq!(a.source, BirdSource::Allometric { mass_kg: 0.4 });
    let w = record("common-wood-pigeon", &[]).unwrap();
    assert_eq!(w.form, "measured");
    assert!(matches!(w.source, BirdSource::Preset(_)));
    assert_eq!(w.derivation.unwrap().measured.wing_area_m2, Some(0.0797));
    assert!(record("pigeon", &[]).unwrap().derivation.is_none());
    // the record survives its JSON form (resume and rerun read it back).
    let json = serde_json::to_string(&r).unwrap();
    let back: BirdRecord = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
}

#[test]
fn the_pigeon_summary_is_thesis_table_1() {
    let all = summaries();
    let pigeon = all.iter().find(|b| b.name == "pigeon").unwrap();
    assert_eq!(pigeon.mass_kg, 0.40);
    assert!((pigeon.span_m() - 0.64).abs() < 1e-12);
    assert!(
        pigeon.description.contains("Table 1"),
        "{}",
        pigeon.description
    );
}
