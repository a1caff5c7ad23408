//! The comparison in the results document: its table (one row per
//! observation) and the summary's headline.

use serde_json::{json, Value};

use super::Assessment;
use crate::study::results::Table;

impl Assessment {
    /// The table of the results document (`species-validation`).
    pub fn table(&self) -> Table {
        let columns = [
            "bird",
            "flight",
            "mass_kg",
            "speed_ms",
            "measured_frequency_hz",
            "measured_frequency_sd_hz",
            "model_frequency_hz",
            "model_ratio",
            "pennycuick_frequency_hz",
            "pennycuick_ratio",
            "measured_amplitude_deg",
            "model_amplitude_deg",
            "measured_power_w",
            "power_kind",
            "model_power_w",
            "power_ratio",
            "solution",
            "at_bound",
            "source",
        ];
        let rows = self
            .rows
            .iter()
            .map(|r| {
                let v = serde_json::to_value(r).unwrap_or(Value::Null);
                columns
                    .iter()
                    .map(|c| match &v[*c] {
                        Value::Array(a) => json!(a
                            .iter()
                            .filter_map(|x| x.as_str())
                            .collect::<Vec<_>>()
                            .join(" ")),
                        other => other.clone(),
                    })
                    .collect()
            })
            .collect();
        Table {
            name: "species-validation".into(),
            description: "per observation: measured against predicted wingbeat frequency (the model's power-optimal wingbeat at the measured speed, Pennycuick's 1996 law), amplitude (model 2Φ) and power".into(),
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows,
        }
    }

    /// The summary's headline.
    pub fn headline(&self) -> Value {
        let mut v = serde_json::to_value(self).unwrap_or(Value::Null);
        v["kind"] = json!("species-validation");
        v
    }
}
