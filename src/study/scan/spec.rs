//! What a scan is ([`ScanSpec`]) and the `KEY=VALUE` overrides that change
//! it: `bird`, `kinematics.*` (the variables of `model::VARIABLES` that
//! enter the scan), `resolution.*` and the kind's `parameters.*`.

use serde::{Deserialize, Serialize};

use super::kind::not_used_reason;
use super::{ScanKind, ScanParameters};
use crate::model::{FlightCondition, Kinematics, Resolution, Variable};
use crate::study::error::{FieldError, SetError};
use crate::study::parse::{check, integer_in, number_in};

/// A complete scan study: what to evaluate and how.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ScanSpec {
    /// Preset name.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// The thesis section and figures it reproduces.
    pub thesis: String,
    /// Bird: preset name, TOML path or `mass:KG`.
    pub bird: String,
    /// Which scan.
    pub kind: ScanKind,
    /// The fixed wing kinematics (the scanned variable, if any, is replaced;
    /// [`ScanKind::kinematics_variables`] lists the ones that enter).
    pub kinematics: Kinematics,
    /// The flight condition (`kinematics.speed_ms`; level, unaccelerated).
    pub condition: FlightCondition,
    /// Model resolution (not used by `convergence`, which sets its own, nor
    /// by `twist`, which is analytic).
    pub resolution: Resolution,
    /// The kind-specific parameters.
    pub parameters: ScanParameters,
}

const BIRD_HELP: &str = "bird preset, TOML file or mass:KG";

impl ScanSpec {
    /// Apply one `KEY=VALUE` override (`bird`, `kinematics.NAME`,
    /// `resolution.NAME`, `parameters.NAME`). The value is checked against
    /// its own range here; consistency between values is checked by
    /// [`ScanSpec::validate`] once every override is applied.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), SetError> {
        let value = value.trim();
        if key == "bird" {
            if value.is_empty() {
                return Err(SetError::Invalid {
                    key: key.into(),
                    value: value.into(),
                    problem: format!("give a {BIRD_HELP}"),
                });
            }
            self.bird = value.to_string();
            return Ok(());
        }
        if let Some(variable) = key.strip_prefix("kinematics.").and_then(Variable::from_key) {
            return self.set_kinematic(key, variable, value);
        }
        if let Some(name) = key.strip_prefix("resolution.") {
            if self.set_resolution(key, name, value)? {
                return Ok(());
            }
        }
        if let Some(name) = key.strip_prefix("parameters.") {
            if self.parameters.set(key, name, value)? {
                return Ok(());
            }
        }
        Err(SetError::UnknownKey {
            key: key.into(),
            scope: format!(" for the {} scan", self.kind),
            valid: self.key_list(),
        })
    }

    /// `kinematics.VARIABLE=VALUE`, when the variable enters this scan.
    fn set_kinematic(&mut self, key: &str, v: Variable, value: &str) -> Result<(), SetError> {
        if !self.kind.kinematics_variables().contains(&v) {
            return Err(SetError::NotHere {
                key: key.into(),
                reason: format!(
                    "`{key}` does not enter the {} scan{}; valid keys: {}",
                    self.kind,
                    not_used_reason(self.kind, v),
                    self.key_list()
                ),
            });
        }
        let (lo, hi) = v.model_range();
        let x = number_in(key, value, lo, hi)?;
        v.set(&mut self.kinematics, &mut self.condition, x);
        Ok(())
    }

    /// `resolution.NAME=VALUE`; `Ok(false)` when NAME is no resolution key.
    fn set_resolution(&mut self, key: &str, name: &str, value: &str) -> Result<bool, SetError> {
        if !matches!(name, "elements" | "timesteps") {
            return Ok(false);
        }
        if !self.kind.uses_resolution() {
            let instead = match self.kind {
                ScanKind::Convergence => {
                    " (it sets its own: parameters.elements, parameters.timesteps)"
                }
                _ => " (it is analytic: parameters.samples sets the time points)",
            };
            return Err(SetError::NotHere {
                key: key.into(),
                reason: format!(
                    "the {} scan has no `resolution`{instead}; valid keys: {}",
                    self.kind,
                    self.key_list()
                ),
            });
        }
        if name == "elements" {
            self.resolution.elements = integer_in(
                key,
                value,
                Resolution::MIN_ELEMENTS,
                Resolution::MAX_ELEMENTS,
            )?;
        } else {
            self.resolution.timesteps = integer_in(
                key,
                value,
                Resolution::MIN_TIMESTEPS,
                Resolution::MAX_TIMESTEPS,
            )?;
        }
        Ok(true)
    }

    fn key_list(&self) -> String {
        self.set_keys()
            .into_iter()
            .map(|(k, _)| k)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Every key [`ScanSpec::set`] accepts for this scan, with what it takes.
    pub fn set_keys(&self) -> Vec<(String, String)> {
        let mut keys = vec![("bird".to_string(), BIRD_HELP.to_string())];
        for v in self.kind.kinematics_variables() {
            let (lo, hi) = v.model_range();
            keys.push((
                format!("kinematics.{}", v.key()),
                format!("{}, {lo}–{hi}", v.description()),
            ));
        }
        if self.kind.uses_resolution() {
            keys.push((
                "resolution.elements".into(),
                format!(
                    "blade elements N_j, integer {}–{}",
                    Resolution::MIN_ELEMENTS,
                    Resolution::MAX_ELEMENTS
                ),
            ));
            keys.push((
                "resolution.timesteps".into(),
                format!(
                    "time points per beat N_t, integer {}–{}",
                    Resolution::MIN_TIMESTEPS,
                    Resolution::MAX_TIMESTEPS
                ),
            ));
        }
        keys.extend(self.parameters.keys());
        keys
    }

    /// The value of the `--set` key `key` (one of [`ScanSpec::set_keys`])
    /// in this scan, as `--set` takes it: what `--list-keys` shows. The
    /// parameters are read from the spec's own serialised form, whose field
    /// names are the keys' names.
    pub fn set_value(&self, key: &str) -> Option<String> {
        if key == "bird" {
            return Some(self.bird.clone());
        }
        if let Some(variable) = key.strip_prefix("kinematics.").and_then(Variable::from_key) {
            return Some(format!(
                "{}",
                variable.get(&self.kinematics, &self.condition)
            ));
        }
        match key {
            "resolution.elements" => return Some(self.resolution.elements.to_string()),
            "resolution.timesteps" => return Some(self.resolution.timesteps.to_string()),
            _ => {}
        }
        let name = key.strip_prefix("parameters.")?;
        let parameters = serde_json::to_value(&self.parameters).ok()?;
        // `{"pronation-scan": {"start_deg": …}}`: the one variant's fields.
        let fields = parameters.as_object()?.values().next()?;
        crate::study::spec::set_text(fields.get(name)?)
    }

    /// Check the whole spec (after every override).
    pub fn validate(&self) -> Result<(), SetError> {
        if self.parameters.kind() != self.kind {
            return Err(SetError::Inconsistent(format!(
                "scan = \"{}\" but the parameters are those of `{}`",
                self.kind,
                self.parameters.kind()
            )));
        }
        if self.bird.trim().is_empty() {
            return Err(FieldError::Missing {
                field: "bird".into(),
                problem: format!("give a {BIRD_HELP}"),
            }
            .into());
        }
        for v in self.kind.kinematics_variables() {
            let (lo, hi) = v.model_range();
            let x = v.get(&self.kinematics, &self.condition);
            check(&format!("kinematics.{}", v.key()), x, lo, hi)?;
        }
        if self.kind.uses_resolution() {
            self.resolution
                .validate()
                .map_err(|e| FieldError::from_range("resolution.", e))?;
        }
        self.parameters.validate()
    }
}
