//! The scan kinds, their parameters and which kinematics keys enter each.

use serde::{Deserialize, Serialize};
use std::fmt;

use super::{
    ConvergenceParameters, PronationParameters, SensitivityParameters, TwistParameters,
    VariantsParameters,
};
use crate::model::named::parse_by_name;
use crate::model::Variable;
use crate::study::error::SetError;

/// Which scan a [`super::ScanSpec`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ScanKind {
    /// Numerical convergence with `N_j` and `N_t` (thesis §4.2.10, Fig 21).
    Convergence,
    /// One- and two-at-a-time sensitivity screening (thesis §4.2.10, Fig 22).
    SensitivityScreening,
    /// The five model variants in hover (thesis §4.2.9, Figs 18–20).
    ModelVariants,
    /// Twist for a constant angle of attack (thesis Appendix, eqs 79–81, Fig 65).
    Twist,
    /// Hover weight support against pronation amplitude (thesis §4.3.3, Fig 24).
    PronationScan,
}

impl ScanKind {
    /// Every scan kind.
    pub const ALL: [ScanKind; 5] = [
        ScanKind::Convergence,
        ScanKind::SensitivityScreening,
        ScanKind::ModelVariants,
        ScanKind::Twist,
        ScanKind::PronationScan,
    ];

    /// The preset / TOML name (`scan = "…"`).
    pub fn name(&self) -> &'static str {
        match self {
            ScanKind::Convergence => "convergence",
            ScanKind::SensitivityScreening => "sensitivity-screening",
            ScanKind::ModelVariants => "model-variants",
            ScanKind::Twist => "twist",
            ScanKind::PronationScan => "pronation-scan",
        }
    }

    /// The thesis parameters of this kind.
    pub fn default_parameters(&self) -> ScanParameters {
        match self {
            ScanKind::Convergence => ScanParameters::Convergence(Default::default()),
            ScanKind::SensitivityScreening => {
                ScanParameters::SensitivityScreening(Default::default())
            }
            ScanKind::ModelVariants => ScanParameters::ModelVariants(Default::default()),
            ScanKind::Twist => ScanParameters::Twist(Default::default()),
            ScanKind::PronationScan => ScanParameters::PronationScan(Default::default()),
        }
    }

    /// The variables that enter this scan as `kinematics.*` keys (the others
    /// are not used).
    pub fn kinematics_variables(&self) -> &'static [Variable] {
        use Variable::*;
        match self {
            ScanKind::Convergence | ScanKind::SensitivityScreening | ScanKind::ModelVariants => {
                &Variable::ALL
            }
            // Eq 81 needs Φ and ω only; V∞ follows from the advance ratio.
            ScanKind::Twist => &[FrequencyHz, ElevationDeg],
            // Θ is the scanned variable.
            ScanKind::PronationScan => &[
                SpeedMs,
                FrequencyHz,
                ElevationDeg,
                StrokePlaneDeg,
                Extension,
                DownstrokeRatio,
            ],
        }
    }

    /// True when `resolution.elements` / `resolution.timesteps` enter this scan.
    pub fn uses_resolution(&self) -> bool {
        matches!(
            self,
            ScanKind::SensitivityScreening | ScanKind::ModelVariants | ScanKind::PronationScan
        )
    }
}

impl fmt::Display for ScanKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

parse_by_name!(ScanKind, "scan", name);

/// The kind-specific parameters of a scan (`[parameters]` in a preset).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ScanParameters {
    /// `convergence`.
    Convergence(ConvergenceParameters),
    /// `sensitivity-screening`.
    SensitivityScreening(SensitivityParameters),
    /// `model-variants`.
    ModelVariants(VariantsParameters),
    /// `twist`.
    Twist(TwistParameters),
    /// `pronation-scan`.
    PronationScan(PronationParameters),
}

impl ScanParameters {
    /// The scan kind these parameters belong to.
    pub fn kind(&self) -> ScanKind {
        match self {
            ScanParameters::Convergence(_) => ScanKind::Convergence,
            ScanParameters::SensitivityScreening(_) => ScanKind::SensitivityScreening,
            ScanParameters::ModelVariants(_) => ScanKind::ModelVariants,
            ScanParameters::Twist(_) => ScanKind::Twist,
            ScanParameters::PronationScan(_) => ScanKind::PronationScan,
        }
    }

    pub(crate) fn keys(&self) -> Vec<(String, String)> {
        match self {
            ScanParameters::Convergence(p) => p.keys(),
            ScanParameters::SensitivityScreening(p) => p.keys(),
            ScanParameters::ModelVariants(p) => p.keys(),
            ScanParameters::Twist(p) => p.keys(),
            ScanParameters::PronationScan(p) => p.keys(),
        }
    }

    /// Apply `parameters.NAME=VALUE`; `Ok(false)` when NAME is not a parameter.
    pub(crate) fn set(&mut self, key: &str, name: &str, value: &str) -> Result<bool, SetError> {
        match self {
            ScanParameters::Convergence(p) => p.set(key, name, value),
            ScanParameters::SensitivityScreening(p) => p.set(key, name, value),
            ScanParameters::ModelVariants(p) => p.set(key, name, value),
            ScanParameters::Twist(p) => p.set(key, name, value),
            ScanParameters::PronationScan(p) => p.set(key, name, value),
        }
    }

    /// Check every parameter (ranges and consistency).
    pub fn validate(&self) -> Result<(), SetError> {
        match self {
            ScanParameters::Convergence(p) => p.validate(),
            ScanParameters::SensitivityScreening(p) => p.validate(),
            ScanParameters::ModelVariants(p) => p.validate(),
            ScanParameters::Twist(p) => p.validate(),
            ScanParameters::PronationScan(p) => p.validate(),
        }
    }
}

/// Why `kinematics.VARIABLE` does not enter a scan (for the message refusing it).
pub(crate) fn not_used_reason(kind: ScanKind, variable: Variable) -> &'static str {
    match (kind, variable) {
        (ScanKind::PronationScan, Variable::PronationDeg) => {
            " (Θ is scanned: parameters.start_deg, stop_deg, step_deg)"
        }
        (ScanKind::Twist, Variable::SpeedMs) => {
            " (V∞ follows from the advance ratio: parameters.advance_ratios)"
        }
        (ScanKind::Twist, _) => {
            " (eq 81 takes Φ and f only: a non-retracting wing in axial flight)"
        }
        _ => "",
    }
}
