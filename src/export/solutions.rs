//! The solutions of a study as a CSV table (one row per solution, rejected
//! end points included and marked) or JSON.

use super::number::{cell, Style};
use super::ExportError;
use crate::study::results::{Solution, StudyResults};

const HEADER: [&str; 24] = [
    "point",
    "condition_speed_ms",
    "id",
    "family",
    "status",
    "stage",
    "power_w",
    "power_per_wing_w",
    "cost",
    "speed_ms",
    "frequency_hz",
    "elevation_deg",
    "pronation_deg",
    "stroke_plane_deg",
    "extension",
    "downstroke_ratio",
    "advance_ratio",
    "power_loading_n_per_w",
    "fx_residual_n",
    "fz_residual_n",
    "iterations",
    "evaluations",
    "starts",
    "stop",
];

fn status(s: &Solution) -> &'static str {
    match (s.converged, s.feasible) {
        (true, true) => "solution",
        (true, false) => "infeasible",
        _ => "unconverged",
    }
}

fn number(x: f64) -> String {
    cell(x, Style::Plain)
}

/// CSV of every solution and rejected end point of every point.
pub fn to_csv(results: &StudyResults) -> Result<Vec<u8>, ExportError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(HEADER)?;
    for p in &results.points {
        for s in p.solutions.iter().chain(&p.rejected) {
            w.write_record([
                p.index.to_string(),
                p.condition.speed_ms.map(number).unwrap_or_default(),
                s.id.clone(),
                s.family.to_string(),
                status(s).to_string(),
                s.stage.clone(),
                number(s.power_w),
                number(s.power_per_wing_w),
                number(s.cost),
                number(s.speed_ms),
                number(s.frequency_hz),
                number(s.elevation_deg),
                number(s.pronation_deg),
                number(s.stroke_plane_deg),
                number(s.extension),
                number(s.downstroke_ratio),
                s.advance_ratio.map(number).unwrap_or_default(),
                s.power_loading_n_per_w.map(number).unwrap_or_default(),
                number(s.fx_residual_n),
                number(s.fz_residual_n),
                s.iterations.to_string(),
                s.evaluations.to_string(),
                s.starts.to_string(),
                s.stop.clone(),
            ])?;
        }
    }
    w.into_inner().map_err(|e| ExportError::Csv(e.to_string()))
}
