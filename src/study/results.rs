//! The results of a study, as stored in a session and printed by `wingbeat run --json`
//! (docs/formats.md#results: `schema_version`, `study`, `bird`, `session`, `points`, `summary`).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use super::spec::StudySpec;

/// Version of the results document; bump on incompatible changes.
pub const RESULTS_SCHEMA_VERSION: u32 = 1;

/// A number that JSON stores as `null` when it is not finite (serde_json
/// writes NaN and ±∞ as `null`): read back as NaN, so a results file with a
/// failed end point still opens.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// One optimised wingbeat (or a rejected end point, kept for debugging).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Solution {
    /// `POINT.RANK`: sweep point index and rank by cost from 1 (`0.1` is the
    /// best solution of the first point). Rejected end points are `POINT.rN`.
    pub id: String,
    /// Family number (from 1, lowest cost); 0 for rejected end points.
    pub family: usize,
    /// Mean mechanical power of the bird, both wings (W).
    #[serde(deserialize_with = "nan_if_null")]
    pub power_w: f64,
    /// Mean mechanical power of one wing (W), as tabulated in the thesis.
    #[serde(deserialize_with = "nan_if_null")]
    pub power_per_wing_w: f64,
    /// The study's cost (W, or J/m for the transport costs).
    #[serde(deserialize_with = "nan_if_null")]
    pub cost: f64,
    /// Flight speed (m/s).
    #[serde(deserialize_with = "nan_if_null")]
    pub speed_ms: f64,
    /// Wingbeat frequency (Hz).
    #[serde(deserialize_with = "nan_if_null")]
    pub frequency_hz: f64,
    /// Elevation amplitude Φ (degrees).
    #[serde(deserialize_with = "nan_if_null")]
    pub elevation_deg: f64,
    /// Pronation amplitude Θ (degrees).
    #[serde(deserialize_with = "nan_if_null")]
    pub pronation_deg: f64,
    /// Stroke-plane angle γ (degrees).
    #[serde(deserialize_with = "nan_if_null")]
    pub stroke_plane_deg: f64,
    /// Extension amplitude E.
    #[serde(deserialize_with = "nan_if_null")]
    pub extension: f64,
    /// Downstroke ratio T_d.
    #[serde(deserialize_with = "nan_if_null")]
    pub downstroke_ratio: f64,
    /// Advance ratio V / V_ref.
    pub advance_ratio: Option<f64>,
    /// Power loading |F̄| / P (N/W).
    pub power_loading_n_per_w: Option<f64>,
    /// Axial balance residual (N).
    #[serde(deserialize_with = "nan_if_null")]
    pub fx_residual_n: f64,
    /// Normal balance residual (N).
    #[serde(deserialize_with = "nan_if_null")]
    pub fz_residual_n: f64,
    /// The SQP met its KKT and feasibility tolerances.
    pub converged: bool,
    /// The balance residuals are within 1e-5 m g at the reported resolution.
    pub feasible: bool,
    /// `final` (full resolution) or `search` (a coarse end point).
    pub stage: String,
    /// SQP iterations (of the stage that produced it).
    pub iterations: usize,
    /// Model evaluations (of the stage that produced it).
    pub evaluations: usize,
    /// Why the SQP stopped.
    pub stop: String,
    /// Number of mesh starts whose search ended at this minimum.
    pub starts: usize,
}

/// A solution family (thesis Fig 29).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FamilyReport {
    /// Family number, from 1.
    pub id: usize,
    /// Id of its lowest-cost member.
    pub best: String,
    /// Ids of every member, lowest cost first.
    pub members: Vec<String>,
    /// Power of the best member (W).
    pub power_w: f64,
    /// Cost of the best member.
    pub cost: f64,
}

/// An envelope of local minima within a surplus of the global minimum (thesis Fig 34).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EnvelopeReport {
    /// Surplus over the global minimum (%).
    pub surplus_percent: f64,
    /// Largest cost inside.
    pub cost_limit: f64,
    /// Ids of the minima inside.
    pub members: Vec<String>,
    /// `[min, max]` of every variable over the members, keyed like solutions.
    pub ranges: BTreeMap<String, [f64; 2]>,
}

/// The flight condition of one sweep point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Condition {
    /// Fixed flight speed (m/s), or `null` when speed is optimised.
    pub speed_ms: Option<f64>,
    /// Acceleration (m/s²).
    pub acceleration_ms2: f64,
    /// Descent angle (degrees).
    pub descent_deg: f64,
    /// Index of the point's axis combination (points of a group differ only in speed).
    #[serde(default)]
    pub group: usize,
    /// The sweep-axis values of this point (`aero.cl45` → `2.0`, …).
    #[serde(default)]
    pub axes: BTreeMap<String, String>,
    /// The cost minimised at this point.
    #[serde(default)]
    pub cost: String,
    /// The study part the point belongs to (empty without parts).
    #[serde(default)]
    pub part: String,
    /// Weight of the bird at this point (N).
    #[serde(default)]
    pub weight_n: f64,
    /// Wing loading `m g / (2 S*)` of the bird at this point (N/m², eq 67).
    #[serde(default)]
    pub wing_loading_n_m2: f64,
}

/// How the multi-start search went at one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
pub struct StartCounts {
    /// Mesh starts.
    pub total: usize,
    /// Starts whose coarse search converged.
    pub converged: usize,
    /// Distinct coarse end points refined at full resolution.
    pub refined: usize,
    /// Model evaluations of the search, over every start (finite
    /// differences and line searches included; docs/performance.md).
    #[serde(default)]
    pub evaluations: usize,
    /// Exact gradients the search took (0 with finite differences).
    #[serde(default)]
    pub gradients: usize,
}

/// Everything found at one sweep point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PointResult {
    /// Index of the point in the sweep.
    pub index: usize,
    /// Its flight condition.
    pub condition: Condition,
    /// Distinct converged, feasible local minima at full resolution, lowest cost first.
    pub solutions: Vec<Solution>,
    /// End points that did not converge or are infeasible (never counted as solutions).
    pub rejected: Vec<Solution>,
    /// Solution families, lowest cost first.
    pub families: Vec<FamilyReport>,
    /// Envelopes at 1, 3 and 5 % surplus.
    pub envelopes: Vec<EnvelopeReport>,
    /// The global minimum, if any solution was found.
    pub global: Option<Solution>,
    /// Start statistics.
    pub starts: StartCounts,
}

/// A table of results: named columns (units in the names) and rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Table {
    /// Short name, used in file names (`power-curve`).
    pub name: String,
    /// What the table shows.
    pub description: String,
    /// Column names with units (`speed_ms`, `power_w`).
    pub columns: Vec<String>,
    /// Rows; cells are numbers, strings or null.
    pub rows: Vec<Vec<serde_json::Value>>,
}

/// The whole results document of a study run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StudyResults {
    /// [`RESULTS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Study name.
    pub study: String,
    /// Bird name.
    pub bird: String,
    /// Session id (set by the caller that stores it).
    pub session: String,
    /// The study as run, with every override applied.
    pub settings: StudySpec,
    /// Per sweep point (optimisation studies; empty for scans).
    pub points: Vec<PointResult>,
    /// The study's tables (every study kind; exported with `--what tables`).
    #[serde(default)]
    pub tables: Vec<Table>,
    /// The study's headline result.
    pub summary: serde_json::Value,
    /// Wake studies: their settings (the wakes are stored as `wake-N`, `field-N`).
    #[serde(default)]
    pub wake: Option<super::wake_study::WakeStudySpec>,
    /// The provenance record of the run (docs/formats.md#provenance; its
    /// type, `preset::provenance::Provenance`, is above this floor, so it
    /// is kept here as JSON); absent in documents written before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<serde_json::Value>,
}

impl StudyResults {
    /// Find a solution (or rejected end point) by id.
    pub fn solution(&self, id: &str) -> Option<&Solution> {
        self.points
            .iter()
            .flat_map(|p| p.solutions.iter().chain(&p.rejected))
            .find(|s| s.id == id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rejected_end_point_with_non_finite_power_reads_back() {
        let s = Solution {
            id: "1.r5".into(),
            family: 0,
            power_w: f64::NAN,
            power_per_wing_w: f64::NAN,
            cost: f64::INFINITY,
            speed_ms: 6.0,
            frequency_hz: 41.7,
            elevation_deg: 37.5,
            pronation_deg: 10.0,
            stroke_plane_deg: -30.0,
            extension: 0.5,
            downstroke_ratio: 0.5,
            advance_ratio: None,
            power_loading_n_per_w: None,
            fx_residual_n: -0.09,
            fz_residual_n: -3.924,
            converged: false,
            feasible: false,
            stage: "search".into(),
            iterations: 1,
            evaluations: 9,
            stop: "EvaluationFailed".into(),
            starts: 0,
        };
        let text = serde_json::to_string(&s).unwrap();
        assert!(text.contains("\"power_w\":null"), "{text}");
        let back: Solution = serde_json::from_str(&text).unwrap();
        assert!(back.power_w.is_nan() && back.cost.is_nan());
        assert_eq!(back.speed_ms, 6.0);
        assert_eq!(back.fz_residual_n, -3.924);
    }
}
