//! The validation's arithmetic against closed forms and published values.

use super::assess::ratio_stats;
use super::*;

fn observation(bird: &str, flight: &str, speed_ms: f64, frequency_hz: f64) -> Observation {
    Observation {
        bird: bird.into(),
        flight: flight.into(),
        speed_ms,
        frequency_hz: Some(frequency_hz),
        frequency_sd_hz: None,
        amplitude_deg: None,
        power_w: None,
        power_kind: None,
        mass_kg: Some(1.0),
        wingspan_m: Some(1.0),
        wing_area_m2: Some(0.1),
        source: "test".into(),
        origin: "test.csv:2".into(),
    }
}

fn data(observations: Vec<Observation>, minimum_power_birds: &[&str]) -> ValidationData {
    ValidationData {
        measurements_file: "test.csv".into(),
        pigeon_file: "pigeon.csv".into(),
        reference_file: "reference.csv".into(),
        observations,
        references: Vec::new(),
        minimum_power_birds: minimum_power_birds.iter().map(|b| b.to_string()).collect(),
    }
}

/// Pennycuick 2001 (J. Exp. Biol. 204:3283, Tables 1–2) prints the 1996
/// law's f_ref for his Falsterbo birds, computed with ρ = 1.23 kg/m³ and
/// g = 9.81 m/s² (docs/species.md §5): the law here reproduces them to the
/// printed three figures (0.3 %).
#[test]
fn pennycuick_1996_law_reproduces_pennycuick_2001_f_ref() {
    // (mass kg, span m, area m², published f_ref Hz), Pennycuick 2001 Tables 1–2.
    let birds = [
        ("hooded crow", 0.553, 0.925, 0.147, 4.74),
        ("common chaffinch", 0.0228, 0.262, 0.013, 10.8),
        ("mute swan", 9.01, 2.31, 0.682, 3.37),
        ("great cormorant", 2.56, 1.35, 0.224, 5.09),
        ("black-headed gull", 0.28, 0.963, 0.0985, 4.04),
    ];
    for (name, m, b, s, f_ref) in birds {
        let f = pennycuick_1996_frequency_hz(m, 9.81, b, s, 1.23);
        assert!(
            (f / f_ref - 1.0).abs() < 3e-3,
            "{name}: {f} Hz against f_ref {f_ref} Hz"
        );
    }
}

/// The law's exponents: m^3/8, b^−23/24, S^−1/3, ρ^−3/8, g^1/2 (no factor).
#[test]
fn pennycuick_1996_law_has_its_published_exponents() {
    let base = pennycuick_1996_frequency_hz(1.0, 1.0, 1.0, 1.0, 1.0);
    assert!((base - 1.0).abs() < 1e-15, "no fitted factor: {base}");
    let scaled = |i: usize| {
        let mut x = [1.0; 5];
        x[i] = 2.0;
        pennycuick_1996_frequency_hz(x[0], x[1], x[2], x[3], x[4]).log2()
    };
    for (i, exponent) in [3.0 / 8.0, 0.5, -23.0 / 24.0, -1.0 / 3.0, -3.0 / 8.0]
        .into_iter()
        .enumerate()
    {
        assert!(
            (scaled(i) - exponent).abs() < 1e-12,
            "argument {i}: {}",
            scaled(i)
        );
    }
}

/// Median, range, geometric SD and the mass trend of known ratios.
#[test]
fn ratio_statistics_of_known_ratios() {
    // ratio = 2 m^0.25 exactly: the fitted mass exponent is 0.25.
    let pairs: Vec<(f64, Option<f64>)> = [0.01_f64, 0.1, 1.0, 10.0]
        .iter()
        .map(|m| (2.0 * m.powf(0.25), Some(*m)))
        .collect();
    let s = ratio_stats(&pairs).expect("four ratios");
    assert_eq!(s.n, 4);
    let expected_median = 0.5 * (2.0 * 0.1_f64.powf(0.25) + 2.0);
    assert!((s.median - expected_median).abs() < 1e-12);
    assert!((s.range[0] - 2.0 * 0.01_f64.powf(0.25)).abs() < 1e-12);
    assert!((s.range[1] - 2.0 * 10.0_f64.powf(0.25)).abs() < 1e-12);
    assert!((s.mass_exponent.unwrap() - 0.25).abs() < 1e-12);
    // ln r = ln 2 + 0.25 ln m: sample SD of 0.25·ln m over the four masses.
    let logs: Vec<f64> = [0.01_f64, 0.1, 1.0, 10.0]
        .iter()
        .map(|m| 0.25 * m.ln())
        .collect();
    let mean = logs.iter().sum::<f64>() / 4.0;
    let sd = (logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / 3.0).sqrt();
    assert!((s.geometric_sd - sd.exp()).abs() < 1e-12);
    // Equal ratios: no spread; fewer than three masses: no trend.
    let flat = ratio_stats(&[(1.3, Some(1.0)), (1.3, Some(2.0))]).unwrap();
    assert_eq!(flat.geometric_sd, 1.0);
    assert_eq!(flat.mass_exponent, None);
    assert!(ratio_stats(&[]).is_none());
}

/// One part per bird at its observed speeds (sorted, each once), then one
/// part per minimum-power bird with speed free.
#[test]
fn parts_are_one_per_bird_then_one_per_minimum_power_bird() {
    let d = data(
        vec![
            observation("crow", "continuous-flapping", 10.5, 3.8),
            observation("starling", "flap-bounding", 17.3, 10.6),
            observation("crow", "wind-tunnel", 8.0, 4.1),
            observation("crow", "wind-tunnel", 10.5, 3.9),
        ],
        &["pigeon"],
    );
    let parts = d.parts();
    let got: Vec<(&str, Vec<&str>)> = parts
        .iter()
        .map(|p| (p.name.as_str(), p.sets.iter().map(String::as_str).collect()))
        .collect();
    assert_eq!(
        got,
        vec![
            ("crow", vec!["bird=crow", "speeds=8,10.5"]),
            ("starling", vec!["bird=starling", "speeds=17.3"]),
            ("pigeon V_mp", vec!["bird=pigeon", "speeds=free"]),
        ]
    );
    assert_eq!(d.birds(), vec!["crow", "starling", "pigeon"]);
}

/// Without results, every row holds the measurement and the law but no
/// model value, no statement is made about the model, and what the data
/// lack is said.
#[test]
fn an_assessment_without_results_claims_nothing_about_the_model() {
    let d = data(
        vec![observation("crow", "continuous-flapping", 10.5, 3.8)],
        &["pigeon"],
    );
    let a = assess(&crate::study::flight::VariableSet::default(), &d, &[]);
    assert_eq!(a.rows.len(), 1);
    assert_eq!(a.rows[0].model_frequency_hz, None);
    let law = pennycuick_1996_frequency_hz(1.0, 9.81, 1.0, 0.1, 1.225);
    assert!((a.rows[0].pennycuick_frequency_hz.unwrap() - law).abs() < 1e-12);
    assert!(a.model.is_none());
    assert!(a.statements.is_empty(), "{:?}", a.statements);
    assert!(
        a.missing
            .iter()
            .any(|m| m.contains("pigeon.csv has no rows")),
        "{:?}",
        a.missing
    );
    assert!(a
        .missing
        .iter()
        .any(|m| m.contains("minimum-power speed of pigeon")));
}
