//! What an optimisation study is: the bird, the flight conditions, the free
//! and fixed variables with their bounds, the cost, the mesh and the model
//! resolution ([`StudySpec`]); the `--set KEY=VALUE` overrides that change
//! any of them (`keys.rs`); and its sweep points ([`StudySpec::points`]).

mod keys;
mod points;
mod values;

pub use keys::{
    apply_bird_overrides, bird_parameter, set_keys, SetKey, BIRD_KEYS, VALIDATION_KEYS,
};
pub use values::{preset_value, set_text};

use serde::{Deserialize, Serialize};

use super::error::{FieldError, SetError};
use super::flight::{Cost, Setting, VariableSet};
use super::method::SearchMethod;
use super::validation::ValidationData;
use crate::model::{Resolution, Variable, Variant};

/// The flight speeds of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Speeds {
    /// Speed is an optimisation variable (within `bounds.speed_ms`).
    Free,
    /// One optimisation per listed speed (m/s).
    List(Vec<f64>),
}

/// A complete, validated study description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StudySpec {
    /// Preset name.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// The thesis section and tables it reproduces.
    pub thesis: String,
    /// Bird: preset name, TOML path or `mass:KG`.
    pub bird: String,
    /// What is minimised.
    pub cost: Cost,
    /// Which physics.
    pub model: Variant,
    /// The flight speeds.
    pub speeds: Speeds,
    /// Acceleration along the flight path (m/s²).
    pub acceleration_ms2: f64,
    /// Descent angle (degrees; negative climbs).
    pub descent_deg: f64,
    /// Free and fixed variables, with bounds.
    pub variables: VariableSet,
    /// Mesh points per free variable `k`.
    pub points_per_variable: usize,
    /// Resolution of the reported (final) solutions.
    pub resolution: Resolution,
    /// Resolution of the multi-start search.
    pub search_resolution: Resolution,
    /// Changes to the bird's parameters (`aero.cl45`, `wing.length_m`, …), in order.
    #[serde(default)]
    pub bird_overrides: Vec<(String, f64)>,
    /// Sweep axes: every combination of their values (first axis slowest) is
    /// crossed with the speeds; each value is applied as `KEY=VALUE`.
    #[serde(default)]
    pub axes: Vec<Axis>,
    /// Which headline summary the study states (`default`, `elevation-bound`, …).
    #[serde(default = "default_summary")]
    pub summary: String,
    /// How the search reaches its minima (`search.*` keys); a stored spec
    /// without it ran [`SearchMethod::previous`].
    #[serde(default = "SearchMethod::previous")]
    pub search: SearchMethod,
    /// Parts of a study: each applies its own `KEY=VALUE` overrides on top of
    /// the study (and may have its own axes); no parts = one part.
    #[serde(default)]
    pub parts: Vec<Part>,
    /// A validation study's measurements: its parts are made from them
    /// (one per bird, [`ValidationData::parts`]) and its summary compares
    /// the results with them (docs/validation.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationData>,
}

/// One part of a study (e.g. "E = 0", "E = 1", "E free").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Part {
    /// Short label (used in summaries and the points' conditions).
    pub name: String,
    /// `KEY=VALUE` overrides, applied in order.
    pub sets: Vec<String>,
}

fn default_summary() -> String {
    "default".into()
}

/// One sweep axis: a `--set` key and the values it takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Axis {
    /// The key each value is applied to (any `--set` key).
    pub key: String,
    /// The values, as they would follow `KEY=`.
    pub values: Vec<String>,
}

impl StudySpec {
    /// Make this a validation study of `data`: its parts become one per
    /// bird of the data ([`ValidationData::parts`]).
    pub fn set_validation(&mut self, data: ValidationData) {
        self.parts = data.parts();
        self.validation = Some(data);
    }

    /// Check the whole spec is consistent (after all overrides).
    pub fn validate(&self) -> Result<(), SetError> {
        if !self.parts.is_empty() {
            return self.validate_parts();
        }
        self.variables.validate()?;
        self.resolution
            .validate()
            .map_err(|e| FieldError::from_range("resolution.", e))?;
        self.search_resolution
            .validate()
            .map_err(|e| FieldError::from_range("resolution.search_", e))?;
        let speed_free = matches!(self.variables.get(Variable::SpeedMs), Setting::Free { .. });
        match (&self.speeds, speed_free) {
            (Speeds::Free, false) => {
                return Err(SetError::Inconsistent(
                    "speeds = free needs bounds.speed_ms (e.g. --set bounds.speed_ms=0:25)".into(),
                ))
            }
            (Speeds::List(list), _) if list.is_empty() => {
                return Err(FieldError::Missing {
                    field: "speeds".into(),
                    problem: "the list is empty".into(),
                }
                .into())
            }
            _ => {}
        }
        if self
            .variables
            .free_variables()
            .iter()
            .all(|v| *v == Variable::SpeedMs)
            && !matches!(self.speeds, Speeds::Free)
        {
            return Err(SetError::Inconsistent(
                "no free variable left to optimise (free one with --set bounds.NAME=LO:HI)".into(),
            ));
        }
        let descents: Vec<f64> = match self.axes.iter().find(|a| a.key == "descent_deg") {
            Some(a) => a.values.iter().filter_map(|v| v.parse().ok()).collect(),
            None => vec![self.descent_deg],
        };
        let level = descents.iter().find(|d| **d >= 0.0);
        if let (Cost::CostOfVerticalTransport, Some(bad)) = (self.cost, level) {
            return Err(SetError::Inconsistent(format!(
                "cost = cost-of-vertical-transport needs a climb (descent_deg < 0, got {bad})"
            )));
        }
        Ok(())
    }

    /// The variable set of one sweep point (speed fixed when speeds is a list).
    pub fn point_variables(&self, speed: Option<f64>) -> VariableSet {
        let mut vars = self.variables.clone();
        if let Some(v) = speed {
            vars.fix(Variable::SpeedMs, v);
        }
        vars
    }

    /// The speeds of the sweep points (`None` = free speed, one point).
    pub fn point_speeds(&self) -> Vec<Option<f64>> {
        match &self.speeds {
            Speeds::Free => vec![None],
            Speeds::List(list) => list.iter().map(|v| Some(*v)).collect(),
        }
    }
}

/// One sweep point of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSpec {
    /// Index in the sweep.
    pub index: usize,
    /// Index of its part and axis combination (points of one group differ only in speed).
    pub group: usize,
    /// The part it belongs to (empty when the study has no parts).
    pub part: String,
    /// The axis values applied.
    pub axes: Vec<(String, String)>,
    /// Fixed speed, or `None` when speed is optimised.
    pub speed: Option<f64>,
    /// Free and fixed variables at this point.
    pub variables: VariableSet,
    /// The study with this point's axis values applied.
    pub spec: StudySpec,
}
