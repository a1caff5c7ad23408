//! The derivation rules against hand calculations from the cited formulas
//! (docs/species.md §3) and the thesis's pigeon (Table 1).

use super::*;

fn measured(mass: f64, span: Option<f64>, area: Option<f64>) -> Measurements {
    Measurements {
        wingspan_m: span,
        wing_area_m2: area,
        ..Measurements::mass_only(mass)
    }
}

fn derive_file(m: &Measurements) -> Result<Derivation, RangeError> {
    derive(m, &FieldNames::FILE)
}

/// Within `tol` of a value worked by hand to the digits given.
fn close(x: f64, hand: f64, tol: f64) -> bool {
    (x - hand).abs() <= tol
}

#[test]
fn thesis_pigeon_wing_mass_gyration_and_frontal_area_are_reproduced() {
    // Thesis Table 1 (0.40 kg, l* = 0.32 m): m_w = 25.8 g, R_g* = 96.9 mm;
    // §4.2.2: S_b = 0.00813 · 0.4^0.666 = 0.004416 m².
    let b = 0.64 + body_width_circular(frontal_area_pennycuick_1988(0.4));
    let d = derive_file(&measured(0.4, Some(b), None)).unwrap();
    assert!(close(d.wing_length_m.value, 0.32, 1e-12));
    assert!(
        close(d.wing_mass_kg.value, 0.0258, 5e-5),
        "{:?}",
        d.wing_mass_kg
    );
    assert!(close(d.radius_of_gyration_m.value, 0.0969, 5e-5));
    assert!(close(d.body_frontal_area_m2.value, 0.004416, 5e-7));
    assert_eq!(d.wing_mass_kg.rule, Rule::WingMassAllometric);
    assert_eq!(d.radius_of_gyration_m.rule, Rule::GyrationAllometric);
    let pigeon = Bird::pigeon();
    assert!(close(d.wing_mass_kg.value, pigeon.wing_mass_kg, 5e-5));
    assert!(close(
        d.radius_of_gyration_m.value,
        pigeon.radius_of_gyration_m,
        5e-5
    ));
    assert!(close(
        d.body_frontal_area_m2.value,
        pigeon.body_frontal_area_m2,
        5e-7
    ));
}

#[test]
fn wood_pigeon_worked_example_of_the_docs() {
    // docs/species.md §3.5, Pennycuick 2001 Table 1: 0.495 kg, 0.751 m,
    // 0.0797 m² → S_b = 0.00509 m², w_b = 0.081 m, l* = 0.335 m,
    // c_r = 0.115 m, S* = 0.0352 m², root box 0.0093 m² (12 % of S).
    let d = derive_file(&measured(0.495, Some(0.751), Some(0.0797))).unwrap();
    assert!(close(d.body_frontal_area_m2.value, 0.00509, 5e-6));
    let w = d.body_width_m.unwrap();
    assert!(close(w.value, 0.081, 5e-4) && w.rule == Rule::BodyWidthCircular);
    assert!(close(d.wing_length_m.value, 0.335, 5e-4));
    assert_eq!(d.wing_length_m.rule, Rule::LengthFromSpan);
    let c = d.root_chord_m.unwrap();
    assert!(close(c.value, 0.115, 5e-4));
    assert!(close(d.wing_area_m2.value, 0.0352, 5e-5));
    assert_eq!(d.wing_area_m2.rule, Rule::AreaFromTotal);
    let root_box = w.value * c.value;
    assert!(close(root_box, 0.0093, 5e-5));
    assert!(close(root_box / 0.0797, 0.12, 5e-3));
    // The two wings and the root box make up the measured area exactly.
    let sum = 2.0 * d.wing_area_m2.value + root_box;
    assert!((sum - 0.0797).abs() < 1e-15, "{sum}");
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
}

#[test]
fn mass_alone_is_the_allometric_bird_bit_for_bit() {
    for m in [0.003, 0.1, 0.4, 1.0, 9.0] {
        let d = derive_file(&Measurements::mass_only(m)).unwrap();
        let mut bird = d.bird("x");
        bird.name = format!("mass:{m}");
        assert_eq!(bird, Bird::allometric(m), "m = {m}");
        assert_eq!(d.wing_length_m.rule, Rule::LengthAllometric);
        assert_eq!(d.wing_area_m2.rule, Rule::AreaAllometric);
        assert!(d.body_width_m.is_none() && d.root_chord_m.is_none());
    }
    // van den Berg & Rayner 1995 Table 3 at 1 kg: the coefficients themselves.
    let one = derive_file(&Measurements::mass_only(1.0)).unwrap();
    assert_eq!(one.wing_length_m.value, 0.528);
    assert_eq!(one.wing_area_m2.value, 0.0782);
    assert_eq!(one.wing_mass_kg.value, 0.0706);
}

#[test]
fn aspect_ratio_gives_the_area() {
    // Dunlin, Hedenström & Alerstam 1992: b = 0.40 m, AR = 11 → S = 0.16/11.
    let m = Measurements {
        aspect_ratio: Some(11.0),
        ..measured(0.042, Some(0.40), None)
    };
    let d = derive_file(&m).unwrap();
    let s = d.total_area_m2.unwrap();
    assert_eq!(s.rule, Rule::AreaFromAspectRatio);
    assert!((s.value - 0.16 / 11.0).abs() < 1e-15);
}

#[test]
fn a_measured_wing_mass_replaces_the_allometry() {
    // Harvey et al. 2022's pigeon: one wing 24.9 g at 0.2599 kg.
    let m = Measurements {
        wing_mass_kg: Some(0.0249),
        ..measured(0.2599, Some(0.613), None)
    };
    let d = derive_file(&m).unwrap();
    assert_eq!(d.wing_mass_kg, Derived::new(0.0249, Rule::Measured));
    // Span, no area: l* from the span, S* allometric.
    assert_eq!(d.wing_length_m.rule, Rule::LengthFromSpan);
    assert_eq!(d.wing_area_m2.rule, Rule::AreaAllometric);
    // w_b = 0.065 m at this mass (docs/species.md §3.3), so l* = 0.274 m.
    assert!(close(d.body_width_m.unwrap().value, 0.065, 5e-4));
    assert!(close(d.wing_length_m.value, 0.274, 5e-4));
}

#[test]
fn an_area_without_a_span_keeps_the_allometric_length() {
    let d = derive_file(&measured(0.4, None, Some(0.07))).unwrap();
    assert_eq!(d.wing_length_m.rule, Rule::LengthAllometric);
    let (w, c) = (d.body_width_m.unwrap().value, d.root_chord_m.unwrap().value);
    assert!((2.0 * d.wing_area_m2.value + w * c - 0.07).abs() < 1e-15);
}

fn refused(m: Measurements) -> RangeError {
    derive_file(&m).expect_err("refused")
}

#[test]
fn impossible_and_inconsistent_values_are_refused_with_field_value_and_reason() {
    // A span shorter than the body (w_b = 0.081 m at 0.495 kg).
    let e = refused(measured(0.495, Some(0.07), None));
    assert_eq!((e.field.as_str(), e.value), ("wingspan_m", 0.07));
    assert!(e.allowed.contains("shorter than the body"), "{e}");
    // An area per span that leaves a chord longer than half the span.
    let e = refused(measured(0.495, Some(0.4), Some(0.09)));
    assert_eq!(e.field, "wing_area_m2");
    assert!(
        e.allowed.contains("mean chord longer than half the span"),
        "{e}"
    );
    // Aspect ratio below 2.
    let e = refused(Measurements {
        aspect_ratio: Some(1.5),
        ..measured(0.4, Some(0.6), None)
    });
    assert_eq!((e.field.as_str(), e.value), ("aspect_ratio", 1.5));
    assert!(e.allowed.contains("2 ≤ aspect_ratio ≤ 50"), "{e}");
    // Both an area and an aspect ratio; an aspect ratio without a span.
    let e = refused(Measurements {
        aspect_ratio: Some(8.0),
        ..measured(0.4, Some(0.6), Some(0.05))
    });
    assert!(e.allowed.contains("not both"), "{e}");
    let e = refused(Measurements {
        aspect_ratio: Some(8.0),
        ..measured(0.4, None, None)
    });
    assert!(e.allowed.contains("needs wingspan_m"), "{e}");
    // Non-finite and out of range.
    for bad in [f64::NAN, f64::INFINITY, -0.4, 0.0, 80.0] {
        let e = refused(measured(bad, None, None));
        assert_eq!(e.field, "mass_kg");
        assert!(e.allowed.contains("0.001 ≤ mass_kg ≤ 50 kg"), "{e}");
    }
    let e = refused(measured(0.4, Some(f64::NAN), None));
    assert_eq!(e.field, "wingspan_m");
    let e = refused(measured(0.4, Some(0.6), Some(-1.0)));
    assert_eq!(e.field, "wing_area_m2");
    // A wing heavier than half the bird.
    let e = refused(Measurements {
        wing_mass_kg: Some(0.3),
        ..measured(0.4, None, None)
    });
    assert_eq!((e.field.as_str(), e.value), ("wing_mass_kg", 0.3));
}

#[test]
fn unusual_values_are_accepted_with_a_warning() {
    // The rufous hummingbird: 3 g, far below the allometric data.
    let d = derive_file(&Measurements::mass_only(0.003)).unwrap();
    assert!(d.warnings.iter().any(|w| w.contains("extrapolation")));
    // Aspect ratio 3 (accepted: ≥ 2) is below the library's 4–15.
    let d = derive_file(&measured(0.4, Some(0.6), Some(0.12))).unwrap();
    assert!(d.warnings.iter().any(|w| w.contains("aspect ratio")));
}
