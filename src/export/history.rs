//! Time histories of one wingbeat as CSV or JSON: one row per time point,
//! units in the column names.
//!
//! The column names and their order are defined once here ([`KINEMATICS`],
//! [`FORCES`]); a run stores every solution's [`HistoryColumns::Beat`]
//! columns in its session (`histories-ID.json`, see
//! [`crate::session::names::histories`]), and readers load them back as a
//! [`HistoryTable`] — so an export of stored histories is byte for byte the
//! export of freshly computed ones, and readers never evaluate the model.

use std::collections::BTreeMap;

use serde_json::{json, Value};

use super::document::HistoryColumnsDocument;
use super::number::{cell, Style};
use super::ExportError;
use crate::model::Histories;
use crate::session::{names, Session};

/// How histories with per-element quantities are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Layout {
    /// One row per time point; α and c_l of element JJ at span R m in
    /// columns `alpha_deg_eJJ_rR.RRRRm`, `cl_eJJ_rR.RRRRm`.
    #[default]
    Wide,
    /// One row per time point and element (tidy): `element` and `span_m`
    /// columns, one column per quantity (`alpha_deg`, `cl`, and the time
    /// point's quantities, repeated on each of its elements' rows).
    Long,
}

/// The element columns of [`Layout::Long`], after the per-time-point ones.
pub const ELEMENT_COLUMNS: [&str; 4] = ["element", "span_m", "alpha_deg", "cl"];

/// Which columns of the histories to export.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HistoryColumns {
    /// Joint angles and extension (φ, θ, e).
    Kinematics,
    /// Force, torque and power coefficients and dimensional values.
    Forces,
    /// Kinematics and forces together (what a session stores per solution).
    Beat,
    /// Everything, plus α and c_l of every element (`wingbeat eval --history`).
    All,
}

/// The time columns every export starts with.
pub const TIME: [&str; 2] = ["time_s", "phase"];
/// The kinematic columns: φ, θ (degrees) and e.
pub const KINEMATICS: [&str; 3] = ["elevation_deg", "pronation_deg", "extension"];
/// The force, torque and power columns (one wing).
pub const FORCES: [&str; 11] = [
    "cfx",
    "cfy",
    "cfz",
    "ct",
    "cp",
    "power_per_wing_w",
    "fx0_per_wing_n",
    "fy0_per_wing_n",
    "fz0_per_wing_n",
    "aero_torque_nm",
    "muscle_torque_nm",
];

impl HistoryColumns {
    /// The named (not per-element) columns, in file order.
    pub fn names(self) -> Vec<&'static str> {
        let mut names = TIME.to_vec();
        if self != HistoryColumns::Forces {
            names.extend(KINEMATICS);
        }
        if self != HistoryColumns::Kinematics {
            names.extend(FORCES);
        }
        names
    }
}

/// The model's history behind a column name of [`TIME`], [`KINEMATICS`] or [`FORCES`].
fn model_column<'a>(h: &'a Histories, name: &str) -> &'a [f64] {
    match name {
        "time_s" => &h.time_s,
        "phase" => &h.phase,
        "elevation_deg" => &h.elevation_deg,
        "pronation_deg" => &h.pronation_deg,
        "extension" => &h.extension,
        "cfx" => &h.cfx,
        "cfy" => &h.cfy,
        "cfz" => &h.cfz,
        "ct" => &h.ct,
        "cp" => &h.cp,
        "power_per_wing_w" => &h.power_w,
        "fx0_per_wing_n" => &h.force_n[0],
        "fy0_per_wing_n" => &h.force_n[1],
        "fz0_per_wing_n" => &h.force_n[2],
        "aero_torque_nm" => &h.aero_torque_nm,
        "muscle_torque_nm" => &h.muscle_torque_nm,
        other => unreachable!("{other} is not a history column"),
    }
}

fn columns(h: &Histories, which: HistoryColumns) -> Vec<(String, Vec<f64>)> {
    let mut cols: Vec<(String, Vec<f64>)> = which
        .names()
        .into_iter()
        .map(|name| (name.to_string(), model_column(h, name).to_vec()))
        .collect();
    if which == HistoryColumns::All {
        let n_j = h.element_count();
        for (j, r) in h.element_span_m.iter().enumerate() {
            let v = (0..h.len()).map(|n| h.alpha_at(n, j)).collect();
            cols.push((format!("alpha_deg_e{:02}_r{:.4}m", j + 1, r), v));
        }
        for (j, r) in h.element_span_m.iter().enumerate() {
            let v = (0..h.len()).map(|n| h.lift_coefficient_at(n, j)).collect();
            cols.push((format!("cl_e{:02}_r{:.4}m", j + 1, r), v));
        }
        debug_assert_eq!(cols.len(), 16 + 2 * n_j);
    }
    cols
}

/// Named columns as CSV bytes (header row, one row per time point).
fn csv_of(cols: &[(String, Vec<f64>)]) -> Result<Vec<u8>, ExportError> {
    let rows = cols.first().map_or(0, |c| c.1.len());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(cols.iter().map(|(name, _)| name.as_str()))?;
    for n in 0..rows {
        w.write_record(cols.iter().map(|(_, v)| cell(v[n], Style::Digits10)))?;
    }
    w.into_inner().map_err(|e| ExportError::Csv(e.to_string()))
}

/// Named columns and the reference speed as one JSON object.
fn json_of(reference_speed_ms: Option<f64>, cols: Vec<(String, Vec<f64>)>) -> Value {
    let mut map = serde_json::Map::new();
    map.insert("reference_speed_ms".into(), json!(reference_speed_ms));
    for (name, v) in cols {
        map.insert(name, json!(v));
    }
    Value::Object(map)
}

/// Render the histories as CSV bytes (header row, one row per time point).
pub fn to_csv(h: &Histories, which: HistoryColumns) -> Result<Vec<u8>, ExportError> {
    csv_of(&columns(h, which))
}

/// Every quantity with one row per time point and blade element
/// ([`Layout::Long`]): the [`HistoryColumns::Beat`] columns, then
/// [`ELEMENT_COLUMNS`] (element numbered from 1, its span on the
/// outstretched wing in m, α in degrees, c_l).
pub fn to_csv_long(h: &Histories) -> Result<Vec<u8>, ExportError> {
    let beat = columns(h, HistoryColumns::Beat);
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = beat.iter().map(|(name, _)| name.as_str());
    w.write_record(header.chain(ELEMENT_COLUMNS))?;
    for n in 0..h.len() {
        let per_time: Vec<String> = beat
            .iter()
            .map(|(_, v)| cell(v[n], Style::Digits10))
            .collect();
        for (j, &r) in h.element_span_m.iter().enumerate() {
            let mut row = per_time.clone();
            row.push((j + 1).to_string());
            row.extend(
                [r, h.alpha_at(n, j), h.lift_coefficient_at(n, j)]
                    .map(|x| cell(x, Style::Digits10)),
            );
            w.write_record(&row)?;
        }
    }
    w.into_inner().map_err(|e| ExportError::Csv(e.to_string()))
}

/// Render the histories as a JSON object of named columns.
pub fn to_json(h: &Histories, which: HistoryColumns) -> Value {
    json_of(Some(h.reference_speed_ms), columns(h, which))
}

/// Stored time histories of one solution: named columns, as a run writes
/// them to `histories-ID.json` ([`to_json`] of [`HistoryColumns::Beat`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HistoryTable {
    /// Named columns (`elevation_deg`, `cfx`, …).
    pub columns: BTreeMap<String, Vec<f64>>,
    /// Tip speed used for the coefficients (m/s).
    pub reference_speed_ms: Option<f64>,
}

impl HistoryTable {
    /// Reads the stored histories of solution `id` from `session`.
    pub fn load(session: &Session, id: &str) -> Result<HistoryTable, ExportError> {
        let name = names::histories(id);
        let file = names::result_file(&name);
        let value: Value = session.read_result(&name).map_err(|e| {
            if e.is_not_found() {
                ExportError::NoStoredHistories {
                    id: id.to_string(),
                    file: file.clone(),
                }
            } else {
                ExportError::StoredHistories(e.to_string())
            }
        })?;
        HistoryTable::from_json(&value)
            .ok_or_else(|| ExportError::StoredHistories(format!("{file} is not a column object")))
    }

    /// Parses the column object of [`to_json`] (nulls read as NaN, as
    /// `serde_json` writes non-finite numbers).
    pub fn from_json(value: &Value) -> Option<HistoryTable> {
        let obj = value.as_object()?;
        let mut columns = BTreeMap::new();
        for (k, v) in obj {
            if let Some(a) = v.as_array() {
                let col: Vec<f64> = a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect();
                columns.insert(k.clone(), col);
            }
        }
        Some(HistoryTable {
            columns,
            reference_speed_ms: obj.get("reference_speed_ms").and_then(|v| v.as_f64()),
        })
    }

    /// The table of freshly computed histories (the [`HistoryColumns::Beat`]
    /// columns a session stores).
    pub fn of(h: &Histories) -> HistoryTable {
        HistoryTable {
            columns: columns(h, HistoryColumns::Beat).into_iter().collect(),
            reference_speed_ms: Some(h.reference_speed_ms),
        }
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns.get(name).map(Vec::as_slice)
    }

    /// The horizontal axis: `phase` (t/T) if stored, else time normalised.
    pub fn phase(&self) -> Vec<f64> {
        if let Some(p) = self.column("phase") {
            return p.to_vec();
        }
        let t = self.column("time_s").unwrap_or(&[]);
        let end = t.last().copied().unwrap_or(1.0).max(f64::MIN_POSITIVE);
        t.iter().map(|x| x / end).collect()
    }

    fn select(&self, which: HistoryColumns) -> Result<Vec<(String, Vec<f64>)>, ExportError> {
        which
            .names()
            .into_iter()
            .map(|name| {
                let v = self.column(name).ok_or_else(|| {
                    ExportError::StoredHistories(format!("the stored histories lack `{name}`"))
                })?;
                Ok((name.to_string(), v.to_vec()))
            })
            .collect()
    }

    /// The columns `which` (not [`HistoryColumns::All`]) as CSV bytes.
    pub fn to_csv(&self, which: HistoryColumns) -> Result<Vec<u8>, ExportError> {
        csv_of(&self.select(which)?)
    }

    /// The columns `which` (not [`HistoryColumns::All`]) as a JSON object.
    pub fn to_json(&self, which: HistoryColumns) -> Result<Value, ExportError> {
        Ok(json_of(self.reference_speed_ms, self.select(which)?))
    }

    /// The columns `which` as the typed document of a JSON export.
    pub fn document(&self, which: HistoryColumns) -> Result<HistoryColumnsDocument, ExportError> {
        Ok(HistoryColumnsDocument {
            reference_speed_ms: self.reference_speed_ms,
            columns: self.select(which)?.into_iter().collect(),
        })
    }
}
