//! The seven kinematic variables of a wingbeat and its flight speed (thesis
//! Table 2): one table of what the program knows about each — the key used in
//! presets, `--set` and JSON, the symbol and unit, the default optimisation
//! bounds, the range the model is defined on and a one-line description.
//!
//! Everything that names, bounds or validates a variable reads it here: the
//! flight problem and its `bounds.*`/`fixed.*` keys, the scans'
//! `kinematics.*` keys, [`Kinematics::validate`], tables and the workbench.
//! See `docs/architecture.md` for who uses the model.

use serde::{Deserialize, Serialize};
use std::fmt;

use super::kinematics::{FlightCondition, Kinematics};
use super::named::parse_by_name;

/// An optimisation variable of thesis Table 2: the flight speed and the six
/// wing kinematic variables.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// Flight speed V∞ (m/s).
    SpeedMs,
    /// Wingbeat frequency f (Hz).
    FrequencyHz,
    /// Elevation amplitude Φ (degrees).
    ElevationDeg,
    /// Pronation amplitude Θ (degrees).
    PronationDeg,
    /// Stroke-plane angle γ (degrees).
    StrokePlaneDeg,
    /// Extension amplitude E.
    Extension,
    /// Downstroke ratio T_d.
    DownstrokeRatio,
}

/// One row of [`VARIABLES`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariableFacts {
    /// The variable.
    pub variable: Variable,
    /// Key in presets, `--set` and JSON (`elevation_deg`).
    pub key: &'static str,
    /// Symbol in tables (`Φ`).
    pub symbol: &'static str,
    /// Unit in tables (`°`; empty for a ratio).
    pub unit: &'static str,
    /// Symbol and unit together, as a column heading (`Φ (°)`).
    pub label: &'static str,
    /// Default optimisation bounds `(lower, upper)`.
    pub default_bounds: (f64, f64),
    /// The widest range `(lower, upper)` the model accepts.
    pub model_range: (f64, f64),
    /// What it is, in words, with symbol and unit (for help texts).
    pub description: &'static str,
}

/// `symbol (unit)`, or the bare symbol of a dimensionless variable.
macro_rules! label {
    ($symbol:literal, "") => {
        $symbol
    };
    ($symbol:literal, $unit:literal) => {
        concat!($symbol, " (", $unit, ")")
    };
}

/// One row of the table; the label is made from the symbol and the unit
/// (`$unit` is a token tree so that `label!` can still match `""`).
macro_rules! row {
    ($variable:ident, $key:literal, $symbol:literal, $unit:tt,
     bounds $bounds:expr, model $model:expr, $description:literal) => {
        VariableFacts {
            variable: Variable::$variable,
            key: $key,
            symbol: $symbol,
            unit: $unit,
            label: label!($symbol, $unit),
            default_bounds: $bounds,
            model_range: $model,
            description: $description,
        }
    };
}

/// The table, in [`Variable::ALL`] order.
///
/// Default bounds are those of thesis Table 2 (the wing variables, as the
/// presets' `[bounds]` repeat them from Tables 3 and 5), with two additions:
/// a free speed is searched in 0–25 m/s (the pigeon's range, Fig 36: 0–24
/// m/s; Table 2 gives no speed bound), and `T_d` in 0.3–0.7 (Table 5, the
/// range §5.2.7 frees it in; Table 2 prints 0.5 < T_d < 0.7). Model ranges
/// are wider: every value at which the inverse dynamic model is defined
/// (−90° < Θ for a reversed pronation, γ down to −180° for the descents of
/// §5.5, 0.05 ≤ T_d ≤ 0.95 keeps both half-strokes of finite length).
pub const VARIABLES: [VariableFacts; 7] = [
    row!(
        SpeedMs,
        "speed_ms",
        "V",
        "m/s",
        bounds(0.0, 25.0),
        model(0.0, 100.0),
        "flight speed V∞ (m/s)"
    ),
    row!(
        FrequencyHz,
        "frequency_hz",
        "f",
        "Hz",
        bounds(0.0, 50.0),
        model(0.0, 500.0),
        "wingbeat frequency f (Hz)"
    ),
    row!(
        ElevationDeg,
        "elevation_deg",
        "Φ",
        "°",
        bounds(0.0, 75.0),
        model(0.0, 90.0),
        "elevation amplitude Φ (degrees)"
    ),
    row!(
        PronationDeg,
        "pronation_deg",
        "Θ",
        "°",
        bounds(0.0, 90.0),
        model(-90.0, 90.0),
        "pronation amplitude Θ (degrees)"
    ),
    row!(
        StrokePlaneDeg,
        "stroke_plane_deg",
        "γ",
        "°",
        bounds(-90.0, 0.0),
        model(-180.0, 90.0),
        "stroke-plane angle γ (degrees; −90 horizontal)"
    ),
    row!(
        Extension,
        "extension",
        "E",
        "",
        bounds(0.0, 1.0),
        model(0.0, 1.0),
        "extension amplitude E"
    ),
    row!(
        DownstrokeRatio,
        "downstroke_ratio",
        "T_d",
        "",
        bounds(0.3, 0.7),
        model(0.05, 0.95),
        "downstroke ratio T_d"
    ),
];

impl Variable {
    /// Every variable, in the order solutions list them.
    pub const ALL: [Variable; 7] = [
        Variable::SpeedMs,
        Variable::FrequencyHz,
        Variable::ElevationDeg,
        Variable::PronationDeg,
        Variable::StrokePlaneDeg,
        Variable::Extension,
        Variable::DownstrokeRatio,
    ];

    /// The six wing kinematic variables: all but the speed, in [`Variable::ALL`] order.
    pub const WING: &'static [Variable] = Variable::ALL.split_at(1).1;

    /// Its row of [`VARIABLES`].
    pub fn facts(&self) -> &'static VariableFacts {
        &VARIABLES[self.index()]
    }

    /// The key used in presets, `--set` and JSON (`elevation_deg`, …).
    pub fn key(&self) -> &'static str {
        self.facts().key
    }

    /// Symbol and unit for tables (`Φ (°)`).
    pub fn label(&self) -> &'static str {
        self.facts().label
    }

    /// Default optimisation bounds (see [`VARIABLES`]).
    pub fn default_bounds(&self) -> (f64, f64) {
        self.facts().default_bounds
    }

    /// The widest range the model accepts for this variable.
    pub fn model_range(&self) -> (f64, f64) {
        self.facts().model_range
    }

    /// What it is, with symbol and unit (`elevation amplitude Φ (degrees)`).
    pub fn description(&self) -> &'static str {
        self.facts().description
    }

    /// Index in [`Variable::ALL`].
    pub fn index(&self) -> usize {
        *self as usize
    }

    /// The variable with this key (`elevation_deg`), if any.
    pub fn from_key(key: &str) -> Option<Variable> {
        Variable::ALL.into_iter().find(|v| v.key() == key)
    }

    /// Its value in a wingbeat and flight condition.
    pub fn get(&self, kinematics: &Kinematics, condition: &FlightCondition) -> f64 {
        self.wing_value(kinematics).unwrap_or(condition.speed_ms)
    }

    /// Its value in a wingbeat (`None` for the speed, which is not part of one).
    pub fn wing_value(&self, kinematics: &Kinematics) -> Option<f64> {
        Some(match self {
            Variable::SpeedMs => return None,
            Variable::FrequencyHz => kinematics.frequency_hz,
            Variable::ElevationDeg => kinematics.elevation_deg,
            Variable::PronationDeg => kinematics.pronation_deg,
            Variable::StrokePlaneDeg => kinematics.stroke_plane_deg,
            Variable::Extension => kinematics.extension,
            Variable::DownstrokeRatio => kinematics.downstroke_ratio,
        })
    }

    /// Set its value in a wingbeat and flight condition.
    pub fn set(&self, kinematics: &mut Kinematics, condition: &mut FlightCondition, value: f64) {
        let slot = match self {
            Variable::SpeedMs => &mut condition.speed_ms,
            Variable::FrequencyHz => &mut kinematics.frequency_hz,
            Variable::ElevationDeg => &mut kinematics.elevation_deg,
            Variable::PronationDeg => &mut kinematics.pronation_deg,
            Variable::StrokePlaneDeg => &mut kinematics.stroke_plane_deg,
            Variable::Extension => &mut kinematics.extension,
            Variable::DownstrokeRatio => &mut kinematics.downstroke_ratio,
        };
        *slot = value;
    }
}

impl fmt::Display for Variable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

parse_by_name!(Variable, "variable", key);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_in_variable_order() {
        for (i, v) in Variable::ALL.iter().enumerate() {
            assert_eq!(VARIABLES[i].variable, *v);
            assert_eq!(v.index(), i);
            assert_eq!(Variable::from_key(v.key()), Some(*v));
        }
        assert_eq!(&Variable::ALL[1..], Variable::WING);
    }

    #[test]
    fn labels_join_symbol_and_unit() {
        assert_eq!(Variable::SpeedMs.label(), "V (m/s)");
        assert_eq!(Variable::ElevationDeg.label(), "Φ (°)");
        assert_eq!(Variable::Extension.label(), "E");
        assert_eq!(Variable::DownstrokeRatio.label(), "T_d");
    }

    #[test]
    fn default_bounds_lie_in_the_model_range() {
        for f in VARIABLES {
            let ((lo, hi), (min, max)) = (f.default_bounds, f.model_range);
            assert!(min <= lo && lo < hi && hi <= max, "{}", f.key);
        }
    }

    #[test]
    fn get_and_set_address_one_field_each() {
        let mut k = Kinematics {
            frequency_hz: 0.0,
            elevation_deg: 0.0,
            pronation_deg: 0.0,
            stroke_plane_deg: 0.0,
            extension: 0.0,
            downstroke_ratio: 0.0,
        };
        let mut c = FlightCondition::level(0.0);
        for (i, v) in Variable::ALL.iter().enumerate() {
            v.set(&mut k, &mut c, i as f64 + 1.0);
        }
        for (i, v) in Variable::ALL.iter().enumerate() {
            assert_eq!(v.get(&k, &c), i as f64 + 1.0);
        }
    }
}
