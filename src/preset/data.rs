//! The measurement tables of `presets/data/` (docs/species.md §6) read into
//! a validation study's [`ValidationData`]: the built-in copies compiled in,
//! or a user's CSV file of the same columns. Every row is checked (its bird
//! resolves, its numbers are finite and in range) and named by file and line
//! when refused.

use std::path::Path;

use serde::Deserialize;

use super::error::PresetError;
use crate::model::Variable;
use crate::study::validation::{Observation, ReferenceSpeed, ValidationData};

/// The observations (`wingbeat-measurements.csv`).
pub const MEASUREMENTS: (&str, &str) = (
    "presets/data/wingbeat-measurements.csv",
    include_str!("../../presets/data/wingbeat-measurements.csv"),
);
/// The pigeon's frequency and amplitude over speed (`pigeon-speed-kinematics.csv`).
pub const PIGEON: (&str, &str) = (
    "presets/data/pigeon-speed-kinematics.csv",
    include_str!("../../presets/data/pigeon-speed-kinematics.csv"),
);
/// Characteristic speeds (`reference-speeds.csv`).
pub const REFERENCE_SPEEDS: (&str, &str) = (
    "presets/data/reference-speeds.csv",
    include_str!("../../presets/data/reference-speeds.csv"),
);

/// The value of a data key that means the built-in copy.
pub const BUILT_IN: &str = "built-in";

/// The bird the pigeon's table is of: the thesis's pigeon (Pennycuick
/// 1968's 400 g birds, `presets/birds/pigeon.toml`).
pub const PIGEON_BIRD: &str = "pigeon";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeasurementRow {
    bird: String,
    flight: String,
    speed_ms: f64,
    #[allow(dead_code)]
    speed_sd_ms: Option<f64>,
    frequency_hz: Option<f64>,
    frequency_sd_hz: Option<f64>,
    amplitude_deg: Option<f64>,
    power_w: Option<f64>,
    power_kind: Option<String>,
    source_mass_kg: Option<f64>,
    source_wingspan_m: Option<f64>,
    source_wing_area_m2: Option<f64>,
    source_aspect_ratio: Option<f64>,
    source: String,
    #[allow(dead_code)]
    notes: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PigeonRow {
    speed_ms: f64,
    frequency_hz: Option<f64>,
    frequency_sd_hz: Option<f64>,
    amplitude_deg: Option<f64>,
    #[allow(dead_code)]
    amplitude_sd_deg: Option<f64>,
    #[allow(dead_code)]
    n_birds: Option<f64>,
    flight: String,
    source: String,
    #[allow(dead_code)]
    notes: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferenceRow {
    bird: String,
    quantity: String,
    speed_low_ms: f64,
    speed_high_ms: f64,
    how: String,
    source: String,
    #[allow(dead_code)]
    notes: String,
}

/// A data file's text and how the study records where it came from: the
/// built-in copy, or the file at `value` (recorded as its absolute path).
pub fn source(value: &str, built_in: (&str, &str)) -> Result<(String, String), PresetError> {
    if value == BUILT_IN {
        return Ok((format!("built-in {}", built_in.0), built_in.1.to_string()));
    }
    let path = Path::new(value);
    let text = std::fs::read_to_string(path).map_err(|source| PresetError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let absolute = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    Ok((absolute.display().to_string(), text))
}

/// Every row of a CSV text, deserialized, with its line number (1 = header).
fn rows<T: serde::de::DeserializeOwned>(
    origin: &str,
    text: &str,
) -> Result<Vec<(usize, T)>, PresetError> {
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    reader
        .deserialize::<T>()
        .map(|row| {
            let line = |e: &csv::Error| e.position().map_or(0, |p| p.line() as usize);
            row.map_err(|e| PresetError::parse(&format!("{origin}:{}", line(&e)), e.to_string()))
        })
        .enumerate()
        .map(|(i, row)| row.map(|r| (i + 2, r)))
        .collect()
}

fn range(origin: &str, key: &str, x: f64, lo: f64, hi: f64) -> Result<f64, PresetError> {
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(PresetError::Range {
            origin: origin.into(),
            key: key.into(),
            value: x.to_string(),
            allowed: format!("{lo} ≤ {key} ≤ {hi}"),
        })
    }
}

fn positive(origin: &str, key: &str, x: Option<f64>) -> Result<Option<f64>, PresetError> {
    match x {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(PresetError::Range {
            origin: origin.into(),
            key: key.into(),
            value: v.to_string(),
            allowed: format!("{key} > 0, or empty"),
        }),
        other => Ok(other),
    }
}

/// The bird of a row must be one `--bird` takes.
fn bird(origin: &str, name: &str) -> Result<(), PresetError> {
    super::bird::load(name)
        .map(|_| ())
        .map_err(|e| PresetError::parse(origin, format!("bird `{name}` does not resolve: {e}")))
}

/// An observation's speed, frequency, amplitude and power, checked.
fn checked(origin: &str, mut o: Observation) -> Result<Observation, PresetError> {
    let (lo, hi) = Variable::SpeedMs.model_range();
    o.speed_ms = range(origin, "speed_ms", o.speed_ms, lo, hi)?;
    o.frequency_hz = positive(origin, "frequency_hz", o.frequency_hz)?;
    o.amplitude_deg = positive(origin, "amplitude_deg", o.amplitude_deg)?;
    o.power_w = positive(origin, "power_w", o.power_w)?;
    match (o.power_w, o.power_kind.as_deref()) {
        (Some(_), Some("mechanical" | "metabolic")) | (None, None) => {}
        (_, kind) => {
            return Err(PresetError::parse(
                origin,
                format!(
                    "power_kind = {kind:?}: give `mechanical` or `metabolic` with a power_w, and neither without one"
                ),
            ))
        }
    }
    if o.frequency_hz.is_none() && o.amplitude_deg.is_none() && o.power_w.is_none() {
        return Err(PresetError::parse(
            origin,
            "nothing measured: give frequency_hz, amplitude_deg or power_w",
        ));
    }
    bird(origin, &o.bird)?;
    Ok(o)
}

/// The observations of a `wingbeat-measurements.csv` text.
pub fn observations(file: &str, text: &str) -> Result<Vec<Observation>, PresetError> {
    rows::<MeasurementRow>(file, text)?
        .into_iter()
        .map(|(line, r)| {
            let origin = format!("{file}:{line}");
            let area = match (
                r.source_wing_area_m2,
                r.source_aspect_ratio,
                r.source_wingspan_m,
            ) {
                (Some(s), _, _) => Some(s),
                (None, Some(ar), Some(b)) => Some(b * b / ar),
                _ => None,
            };
            let o = Observation {
                bird: r.bird,
                flight: r.flight,
                speed_ms: r.speed_ms,
                frequency_hz: r.frequency_hz,
                frequency_sd_hz: r.frequency_sd_hz,
                amplitude_deg: r.amplitude_deg,
                power_w: r.power_w,
                power_kind: r.power_kind,
                mass_kg: positive(&origin, "source_mass_kg", r.source_mass_kg)?,
                wingspan_m: positive(&origin, "source_wingspan_m", r.source_wingspan_m)?,
                wing_area_m2: positive(&origin, "source_wing_area_m2", area)?,
                source: r.source,
                origin: origin.clone(),
            };
            checked(&origin, o)
        })
        .collect()
}

/// The observations of a `pigeon-speed-kinematics.csv` text (the bird is
/// [`PIGEON_BIRD`]; its morphology is the thesis pigeon's, so no law value).
pub fn pigeon_observations(file: &str, text: &str) -> Result<Vec<Observation>, PresetError> {
    rows::<PigeonRow>(file, text)?
        .into_iter()
        .map(|(line, r)| {
            let origin = format!("{file}:{line}");
            let o = Observation {
                bird: PIGEON_BIRD.into(),
                flight: r.flight,
                speed_ms: r.speed_ms,
                frequency_hz: r.frequency_hz,
                frequency_sd_hz: r.frequency_sd_hz,
                amplitude_deg: r.amplitude_deg,
                power_w: None,
                power_kind: None,
                mass_kg: None,
                wingspan_m: None,
                wing_area_m2: None,
                source: r.source,
                origin: origin.clone(),
            };
            checked(&origin, o)
        })
        .collect()
}

/// The reference speeds of a `reference-speeds.csv` text.
pub fn reference_speeds(file: &str, text: &str) -> Result<Vec<ReferenceSpeed>, PresetError> {
    rows::<ReferenceRow>(file, text)?
        .into_iter()
        .map(|(line, r)| {
            let origin = format!("{file}:{line}");
            let (lo, hi) = Variable::SpeedMs.model_range();
            let low = range(&origin, "speed_low_ms", r.speed_low_ms, lo, hi)?;
            let high = range(&origin, "speed_high_ms", r.speed_high_ms, low, hi)?;
            Ok(ReferenceSpeed {
                bird: r.bird,
                quantity: r.quantity,
                speed_low_ms: low,
                speed_high_ms: high,
                how: r.how,
                source: r.source,
            })
        })
        .collect()
}

/// Where each of a validation study's three files comes from: `built-in` or a path.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataFiles {
    /// The observations.
    pub data: String,
    /// The pigeon over speed.
    pub pigeon_data: String,
    /// The reference speeds.
    pub reference_data: String,
    /// Birds whose minimum-power speed is found with speed free.
    pub minimum_power_birds: Vec<String>,
}

impl DataFiles {
    /// Set one of the file keys (`data`, `pigeon_data`, `reference_data`); false for any other key.
    pub fn set(&mut self, key: &str, value: &str) -> bool {
        let slot = match key {
            "data" => &mut self.data,
            "pigeon_data" => &mut self.pigeon_data,
            "reference_data" => &mut self.reference_data,
            _ => return false,
        };
        *slot = value.to_string();
        true
    }

    /// Read the three files into the study's data.
    pub fn read(&self) -> Result<ValidationData, PresetError> {
        let (measurements_file, text) = source(&self.data, MEASUREMENTS)?;
        let mut observations = observations(&measurements_file, &text)?;
        let (pigeon_file, text) = source(&self.pigeon_data, PIGEON)?;
        observations.extend(pigeon_observations(&pigeon_file, &text)?);
        let (reference_file, text) = source(&self.reference_data, REFERENCE_SPEEDS)?;
        let references = reference_speeds(&reference_file, &text)?;
        for b in &self.minimum_power_birds {
            bird("minimum_power_birds", b)?;
        }
        Ok(ValidationData {
            measurements_file,
            pigeon_file,
            reference_file,
            observations,
            references,
            minimum_power_birds: self.minimum_power_birds.clone(),
        })
    }
}
