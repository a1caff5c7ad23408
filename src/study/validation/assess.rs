//! Measured against predicted: one row per observation (the model's global
//! minimum at the observed speed, Pennycuick's 1996 law), the statistics of
//! the ratios over the continuously flapping birds, the minimum-power
//! speeds, and the checked statements (docs/validation.md).
//!
//! This file holds the comparison's outline and its rows; its parts are the
//! ratio statistics (`study/validation/assess/stats.rs`), the checked
//! statements (`study/validation/assess/statements.rs`) and the results
//! document's table and headline (`study/validation/assess/table.rs`).

use serde::Serialize;
use serde_json::{json, Value};

use super::{minimum_power_part, Observation, ValidationData};
use crate::model::{Bird, Variable};
use crate::study::flight::{Setting, VariableSet};
use crate::study::results::{PointResult, Solution};

mod statements;
mod stats;
mod table;

use statements::{frequency_statements, power_statements, speed_statements};
pub use stats::{ratio_stats, RatioStats};

/// The flight style that is like for like with the model's steady level flight.
pub const LIKE_FOR_LIKE: &str = "continuous-flapping";

/// Pennycuick's 1996 wingbeat frequency (Hz), J. Exp. Biol. 199:1613,
/// abstract: `f = m^3/8 g^1/2 b^−23/24 S^−1/3 ρ^−3/8`, SI units, no fitted
/// factor (docs/species.md §5); `S` in Pennycuick's convention.
pub fn pennycuick_1996_frequency_hz(
    mass_kg: f64,
    gravity_m_s2: f64,
    span_m: f64,
    area_m2: f64,
    air_density_kg_m3: f64,
) -> f64 {
    mass_kg.powf(3.0 / 8.0)
        * gravity_m_s2.sqrt()
        * span_m.powf(-23.0 / 24.0)
        * area_m2.powf(-1.0 / 3.0)
        * air_density_kg_m3.powf(-3.0 / 8.0)
}

/// One observation against the model and the law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationRow {
    /// The bird preset.
    pub bird: String,
    /// How it flew.
    pub flight: String,
    /// The observed birds' mass (kg).
    pub mass_kg: Option<f64>,
    /// Air speed (m/s).
    pub speed_ms: f64,
    /// Measured frequency (Hz) and its SD.
    pub measured_frequency_hz: Option<f64>,
    /// Its SD (Hz).
    pub measured_frequency_sd_hz: Option<f64>,
    /// The model's frequency at its global minimum (Hz).
    pub model_frequency_hz: Option<f64>,
    /// Model over measured.
    pub model_ratio: Option<f64>,
    /// Pennycuick 1996 from the observed birds' m, b, S (Hz).
    pub pennycuick_frequency_hz: Option<f64>,
    /// Law over measured.
    pub pennycuick_ratio: Option<f64>,
    /// Measured stroke amplitude, peak to peak (degrees).
    pub measured_amplitude_deg: Option<f64>,
    /// The model's peak-to-peak elevation `2Φ` (degrees).
    pub model_amplitude_deg: Option<f64>,
    /// Measured power (W).
    pub measured_power_w: Option<f64>,
    /// `mechanical` or `metabolic`.
    pub power_kind: Option<String>,
    /// The model's mechanical power, both wings (W).
    pub model_power_w: Option<f64>,
    /// Model power over measured power (for a metabolic power: an apparent efficiency).
    pub power_ratio: Option<f64>,
    /// The model's solution id.
    pub solution: Option<String>,
    /// The free variables the solution holds at a bound.
    pub at_bound: Vec<String>,
    /// The source of the observation.
    pub source: String,
}

/// The whole comparison: the rows, the statistics, the minimum-power
/// speeds, the checked statements and what is missing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// One row per observation.
    pub rows: Vec<ValidationRow>,
    /// The model's ratios over the continuously flapping birds.
    pub model: Option<RatioStats>,
    /// Pennycuick's ratios over the same birds.
    pub pennycuick: Option<RatioStats>,
    /// Per other flight style: the model's and the law's ratios.
    pub other_flight: Vec<Value>,
    /// Per minimum-power bird: the model's V_mp and the reference speeds.
    pub minimum_power: Vec<Value>,
    /// `{claim, result, holds}`, as every study states them.
    pub statements: Vec<Value>,
    /// What the data do not hold and so could not be compared.
    pub missing: Vec<String>,
    /// Where the data were read.
    pub data: Value,
}

/// The free variables a solution holds at (within 0.1 % of) a bound.
fn at_bound(variables: &VariableSet, s: &Solution) -> Vec<String> {
    Variable::ALL
        .iter()
        .filter(|v| **v != Variable::SpeedMs)
        .filter_map(|v| {
            let Setting::Free { lower, upper } = variables.get(*v) else {
                return None;
            };
            let x = crate::study::run::variable_values(s)[v.index()];
            let tol = 1e-3 * (upper - lower);
            ((x - lower).abs() <= tol || (upper - x).abs() <= tol).then(|| v.key().to_string())
        })
        .collect()
}

fn row(variables: &VariableSet, o: &Observation, points: &[PointResult]) -> ValidationRow {
    let air = Bird::pigeon();
    let global = points
        .iter()
        .find(|p| p.condition.part == o.bird && p.condition.speed_ms == Some(o.speed_ms))
        .and_then(|p| p.global.as_ref());
    let law = match (o.mass_kg, o.wingspan_m, o.wing_area_m2) {
        (Some(m), Some(b), Some(s)) => Some(pennycuick_1996_frequency_hz(
            m,
            air.gravity_m_s2,
            b,
            s,
            air.air_density_kg_m3,
        )),
        _ => None,
    };
    let f_model = global.map(|g| g.frequency_hz).filter(|f| f.is_finite());
    let ratio = |x: Option<f64>, y: Option<f64>| x.zip(y).map(|(x, y)| x / y);
    let p_model = global.map(|g| g.power_w).filter(|p| p.is_finite());
    ValidationRow {
        bird: o.bird.clone(),
        flight: o.flight.clone(),
        mass_kg: o.mass_kg,
        speed_ms: o.speed_ms,
        measured_frequency_hz: o.frequency_hz,
        measured_frequency_sd_hz: o.frequency_sd_hz,
        model_frequency_hz: f_model,
        model_ratio: ratio(f_model, o.frequency_hz),
        pennycuick_frequency_hz: law,
        pennycuick_ratio: ratio(law, o.frequency_hz),
        measured_amplitude_deg: o.amplitude_deg,
        model_amplitude_deg: global.map(|g| 2.0 * g.elevation_deg),
        measured_power_w: o.power_w,
        power_kind: o.power_kind.clone(),
        model_power_w: p_model,
        power_ratio: ratio(p_model, o.power_w),
        solution: global.map(|g| g.id.clone()),
        at_bound: global.map(|g| at_bound(variables, g)).unwrap_or_default(),
        source: o.source.clone(),
    }
}

/// Compare the study's points with its data (see the module doc);
/// `variables` are the study's (a solution at one of their bounds is flagged).
pub fn assess(
    variables: &VariableSet,
    data: &ValidationData,
    points: &[PointResult],
) -> Assessment {
    let rows: Vec<ValidationRow> = data
        .observations
        .iter()
        .map(|o| row(variables, o, points))
        .collect();
    let pairs = |flight: &dyn Fn(&str) -> bool, pick: fn(&ValidationRow) -> Option<f64>| {
        rows.iter()
            .filter(|r| flight(&r.flight))
            .filter_map(|r| Some((pick(r)?, r.mass_kg)))
            .collect::<Vec<_>>()
    };
    let like = |f: &str| f == LIKE_FOR_LIKE;
    let model = ratio_stats(&pairs(&like, |r| r.model_ratio));
    let pennycuick = ratio_stats(&pairs(&like, |r| r.pennycuick_ratio));
    let mut styles: Vec<&str> = rows
        .iter()
        .map(|r| r.flight.as_str())
        .filter(|f| !like(f))
        .collect();
    styles.dedup();
    styles.sort();
    styles.dedup();
    let other_flight = styles
        .iter()
        .map(|style| {
            let is = |f: &str| f == *style;
            json!({
                "flight": style,
                "model": ratio_stats(&pairs(&is, |r| r.model_ratio)),
                "pennycuick": ratio_stats(&pairs(&is, |r| r.pennycuick_ratio)),
            })
        })
        .collect();
    let minimum_power = minimum_power(data, points);
    let mut statements = frequency_statements(model.as_ref(), pennycuick.as_ref());
    statements.extend(speed_statements(&minimum_power));
    statements.extend(power_statements(&rows));
    Assessment {
        missing: missing(data, &rows),
        data: json!({
            "measurements": data.measurements_file,
            "pigeon": data.pigeon_file,
            "reference_speeds": data.reference_file,
        }),
        rows,
        model,
        pennycuick,
        other_flight,
        minimum_power,
        statements,
    }
}

/// Per minimum-power bird: the global minimum with speed free, the reference speeds.
fn minimum_power(data: &ValidationData, points: &[PointResult]) -> Vec<Value> {
    data.minimum_power_birds
        .iter()
        .map(|bird| {
            let part = minimum_power_part(bird);
            let global = points
                .iter()
                .find(|p| p.condition.part == part)
                .and_then(|p| p.global.as_ref());
            let references: Vec<_> = data.references.iter().filter(|r| &r.bird == bird).collect();
            json!({
                "bird": bird,
                "model_v_mp_ms": global.map(|g| g.speed_ms),
                "model_power_w": global.map(|g| g.power_w),
                "model_frequency_hz": global.map(|g| g.frequency_hz),
                "solution": global.map(|g| g.id.clone()),
                "references": references,
            })
        })
        .collect()
}

/// What the data lack for the comparison the study was asked for.
fn missing(data: &ValidationData, rows: &[ValidationRow]) -> Vec<String> {
    let mut out = Vec::new();
    if !data
        .observations
        .iter()
        .any(|o| o.origin.starts_with(&data.pigeon_file))
    {
        out.push(format!(
            "the pigeon's wingbeat frequency and amplitude over speed: {} has no rows (docs/species.md §6: Tobalske & Dial 1996's table could not be read)",
            data.pigeon_file
        ));
    }
    if rows.iter().all(|r| r.measured_amplitude_deg.is_none()) {
        out.push("a measured stroke amplitude: no observation has one".into());
    }
    if !rows
        .iter()
        .any(|r| r.power_kind.as_deref() == Some("mechanical"))
    {
        out.push("a measured mechanical power: no observation has one".into());
    }
    for bird in &data.minimum_power_birds {
        let measured = data
            .references
            .iter()
            .any(|r| &r.bird == bird && r.how == "measured" && r.quantity == "minimum_power_speed");
        if !measured {
            out.push(format!(
                "a measured minimum-power speed of {bird}: only calculated or indirect reference speeds"
            ));
        }
    }
    out
}
