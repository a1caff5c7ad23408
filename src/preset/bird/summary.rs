//! One row per bird — what `wingbeat presets`, `wingbeat show` and the
//! workbench say of a bird: its measurements and the one-wing values the
//! model uses, each with the rule that gave it (docs/species.md §3).

use serde::Serialize;

use super::{load_described, Form, LoadedBird, BUILT_IN};
use crate::model::species::{Derived, Rule};
use crate::preset::error::PresetError;

/// A bird's measurements and derived one-wing values, with their rules.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct BirdSummary {
    /// Preset name, file path or command-line measurements.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// How the parameters were obtained.
    pub form: Form,
    /// Body mass `m` (kg).
    pub mass_kg: f64,
    /// Span `b` (m), when measured.
    pub wingspan_m: Option<f64>,
    /// Area of both wings and the root box `S` (m²), when known.
    pub total_area_m2: Option<Derived>,
    /// Aspect ratio `b²/S`, when span and area are known.
    pub aspect_ratio: Option<f64>,
    /// Body width at the wing roots `w_b` (m), when a rule used it.
    pub body_width_m: Option<Derived>,
    /// One wing's length `l*` (m).
    pub wing_length_m: Derived,
    /// One wing's area `S*` (m²).
    pub wing_area_m2: Derived,
    /// One wing's mass `m_w` (kg).
    pub wing_mass_kg: Derived,
    /// One wing's radius of gyration `R_g*` (m).
    pub radius_of_gyration_m: Derived,
    /// Body frontal area `S_b` (m²).
    pub body_frontal_area_m2: Derived,
    /// Values outside the library's ranges (accepted).
    pub warnings: Vec<String>,
}

impl BirdSummary {
    /// The summary of a loaded bird, under the name it was asked for.
    pub fn of(name: &str, loaded: &LoadedBird) -> BirdSummary {
        let b = &loaded.bird;
        let given = |value| Derived {
            value,
            rule: Rule::Explicit,
        };
        let mut s = BirdSummary {
            name: name.to_string(),
            description: loaded.description.clone(),
            form: loaded.form,
            mass_kg: b.body_mass_kg,
            wingspan_m: None,
            total_area_m2: None,
            aspect_ratio: None,
            body_width_m: None,
            wing_length_m: given(b.wing_length_m),
            wing_area_m2: given(b.wing_area_m2),
            wing_mass_kg: given(b.wing_mass_kg),
            radius_of_gyration_m: given(b.radius_of_gyration_m),
            body_frontal_area_m2: given(b.body_frontal_area_m2),
            warnings: Vec::new(),
        };
        if let Some(d) = &loaded.derivation {
            s.wingspan_m = d.measured.wingspan_m;
            s.total_area_m2 = d.total_area_m2;
            s.aspect_ratio = d
                .measured
                .wingspan_m
                .zip(d.total_area_m2)
                .map(|(b, a)| b * b / a.value);
            s.body_width_m = d.body_width_m;
            s.wing_length_m = d.wing_length_m;
            s.wing_area_m2 = d.wing_area_m2;
            s.wing_mass_kg = d.wing_mass_kg;
            s.radius_of_gyration_m = d.radius_of_gyration_m;
            s.body_frontal_area_m2 = d.body_frontal_area_m2;
            s.warnings = d.warnings.clone();
        }
        s
    }

    /// Span tip to tip (m): the measured span `b`, else 2 l* (a bird given
    /// by its one-wing parameters: the model's wings meet at the shoulder,
    /// no body width).
    pub fn span_m(&self) -> f64 {
        self.wingspan_m.unwrap_or(2.0 * self.wing_length_m.value)
    }

    /// The derived values, each with its symbol, for listings:
    /// `(symbol, value, unit, rule)`.
    pub fn derived(&self) -> Vec<(&'static str, f64, &'static str, Rule)> {
        let mut out = Vec::new();
        if let Some(s) = self.total_area_m2 {
            out.push(("S", s.value, "m²", s.rule));
        }
        if let Some(w) = self.body_width_m {
            out.push(("w_b", w.value, "m", w.rule));
        }
        for (symbol, d, unit) in [
            ("l*", self.wing_length_m, "m"),
            ("S*", self.wing_area_m2, "m²"),
            ("m_w", self.wing_mass_kg, "kg"),
            ("R_g*", self.radius_of_gyration_m, "m"),
            ("S_b", self.body_frontal_area_m2, "m²"),
        ] {
            out.push((symbol, d.value, unit, d.rule));
        }
        out
    }
}

/// The summary of the bird `spec` (a preset name, a file or measurements).
pub fn summary(spec: &str) -> Result<BirdSummary, PresetError> {
    Ok(BirdSummary::of(spec, &load_described(spec)?))
}

/// The summary of every built-in bird, in [`BUILT_IN`] order: the one list
/// of bird rows (`wingbeat presets`, `presets --json`, the workbench).
pub fn summaries() -> Vec<BirdSummary> {
    BUILT_IN
        .iter()
        .filter_map(|(name, _)| summary(name).ok())
        .collect()
}
