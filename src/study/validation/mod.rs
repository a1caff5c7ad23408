//! The model held against measured birds (`species-validation`,
//! docs/validation.md): for every species with a measured wingbeat
//! frequency, amplitude or power at a measured speed, the power-optimal
//! wingbeat at that speed; for the birds of `minimum_power_birds`, the
//! minimum-power speed with speed free. The measurements are data
//! ([`ValidationData`]) the preset layer reads from CSV files and records in
//! the study; this module makes the study's parts from them ([`ValidationData::parts`])
//! and compares the results with them and with Pennycuick's 1996 law
//! ([`assess`]).
//!
//! An optimisation study with one part per bird (see docs/architecture.md):
//! every part sets its bird and its speeds, so the multi-start search,
//! checkpoints, shards and the workbench's views work as for any study.

mod assess;

use serde::{Deserialize, Serialize};

pub use assess::{assess, pennycuick_1996_frequency_hz, Assessment, ValidationRow};

use super::spec::Part;

/// One published observation of a bird at a speed (a row of
/// `presets/data/wingbeat-measurements.csv` or of the pigeon's table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Observation {
    /// The bird preset the model uses for it.
    pub bird: String,
    /// How it flew: `continuous-flapping`, `flap-gliding`, `flap-bounding`,
    /// `hover`, `wind-tunnel`, … (only `continuous-flapping` is like for like
    /// with the model's steady level flight).
    pub flight: String,
    /// Air speed (m/s).
    pub speed_ms: f64,
    /// Measured wingbeat frequency (Hz).
    pub frequency_hz: Option<f64>,
    /// Its standard deviation (Hz).
    pub frequency_sd_hz: Option<f64>,
    /// Measured stroke amplitude, full peak-to-peak angle (degrees).
    pub amplitude_deg: Option<f64>,
    /// Measured power (W).
    pub power_w: Option<f64>,
    /// `mechanical` or `metabolic` (for a measured power).
    pub power_kind: Option<String>,
    /// The observed birds' body mass (kg), as the source gives it.
    pub mass_kg: Option<f64>,
    /// Their span (m).
    pub wingspan_m: Option<f64>,
    /// Their wing area in Pennycuick's convention (m²; from the aspect
    /// ratio when the source gives that).
    pub wing_area_m2: Option<f64>,
    /// Author, year, journal, table.
    pub source: String,
    /// File and line it was read from.
    pub origin: String,
}

/// A characteristic speed of a bird from `presets/data/reference-speeds.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ReferenceSpeed {
    /// The bird preset.
    pub bird: String,
    /// `minimum_power_speed`, `minimum_wingbeat_frequency_speed`, …
    pub quantity: String,
    /// Lower end of the value or range (m/s).
    pub speed_low_ms: f64,
    /// Upper end (m/s).
    pub speed_high_ms: f64,
    /// `calculated`, `measured` or `inferred from kinematics`.
    pub how: String,
    /// Author, year, journal.
    pub source: String,
}

/// The measurements a validation study compares with, and where they were read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ValidationData {
    /// Where the observations were read (`built-in presets/data/…` or a path).
    pub measurements_file: String,
    /// Where the pigeon's frequency and amplitude over speed were read.
    pub pigeon_file: String,
    /// Where the reference speeds were read.
    pub reference_file: String,
    /// Every observation, in file order (the pigeon's table last).
    pub observations: Vec<Observation>,
    /// Every reference speed, in file order.
    pub references: Vec<ReferenceSpeed>,
    /// Birds whose minimum-power speed is found with speed free and
    /// compared with their reference speeds.
    pub minimum_power_birds: Vec<String>,
}

/// The name of the part of a bird's minimum-power speed (speed free).
pub fn minimum_power_part(bird: &str) -> String {
    format!("{bird} V_mp")
}

impl ValidationData {
    /// The study's parts: one per observed bird, at its observed speeds
    /// (ascending, each once, in the order the birds first appear), then
    /// one per minimum-power bird with speed free.
    pub fn parts(&self) -> Vec<Part> {
        let mut birds: Vec<(&str, Vec<f64>)> = Vec::new();
        for o in &self.observations {
            match birds.iter_mut().find(|(b, _)| *b == o.bird) {
                Some((_, speeds)) => speeds.push(o.speed_ms),
                None => birds.push((&o.bird, vec![o.speed_ms])),
            }
        }
        let mut parts: Vec<Part> = birds
            .into_iter()
            .map(|(bird, mut speeds)| {
                speeds.sort_by(f64::total_cmp);
                speeds.dedup();
                let list: Vec<String> = speeds.iter().map(|v| v.to_string()).collect();
                Part {
                    name: bird.to_string(),
                    sets: vec![format!("bird={bird}"), format!("speeds={}", list.join(","))],
                }
            })
            .collect();
        parts.extend(self.minimum_power_birds.iter().map(|bird| Part {
            name: minimum_power_part(bird),
            sets: vec![format!("bird={bird}"), "speeds=free".into()],
        }));
        parts
    }

    /// Every bird the study runs (observed or minimum-power), each once.
    pub fn birds(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let all = self
            .observations
            .iter()
            .map(|o| &o.bird)
            .chain(&self.minimum_power_birds);
        for b in all {
            if !out.contains(b) {
                out.push(b.clone());
            }
        }
        out
    }
}

#[cfg(test)]
mod tests;
