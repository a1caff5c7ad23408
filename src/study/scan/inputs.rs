//! The nine physical inputs of thesis Table 1 screened in §4.2.10 / Fig 22.

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::model::named::parse_by_name;
use crate::model::Bird;

/// A Table 1 input of the sensitivity screening.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Input {
    /// Wing length `l*`.
    WingLength,
    /// Wing mass `m_w`.
    WingMass,
    /// Radius of gyration `R_g*`.
    RadiusOfGyration,
    /// Hand : wing length ratio `h`.
    HandRatio,
    /// Maximum wrist circumduction `σ_max`.
    MaxCircumduction,
    /// Control-point chord fraction (not modelled: control points on the quarter chord).
    ControlPointChordFraction,
    /// Maximum section lift coefficient `c_l45`.
    Cl45,
    /// Zero-lift drag coefficient `c_d0`.
    Cd0,
    /// Maximum drag coefficient `c_d90`.
    Cd90,
}

impl Input {
    /// The nine inputs of thesis Table 1 / Fig 22, in its order.
    pub const ALL: [Input; 9] = [
        Input::WingLength,
        Input::WingMass,
        Input::RadiusOfGyration,
        Input::HandRatio,
        Input::MaxCircumduction,
        Input::ControlPointChordFraction,
        Input::Cl45,
        Input::Cd0,
        Input::Cd90,
    ];

    /// Preset name.
    pub fn name(&self) -> &'static str {
        match self {
            Input::WingLength => "wing_length",
            Input::WingMass => "wing_mass",
            Input::RadiusOfGyration => "radius_of_gyration",
            Input::HandRatio => "hand_ratio",
            Input::MaxCircumduction => "max_circumduction",
            Input::ControlPointChordFraction => "control_point_chord_fraction",
            Input::Cl45 => "cl45",
            Input::Cd0 => "cd0",
            Input::Cd90 => "cd90",
        }
    }

    /// Thesis symbol.
    pub fn symbol(&self) -> &'static str {
        match self {
            Input::WingLength => "l*",
            Input::WingMass => "m_w",
            Input::RadiusOfGyration => "R_g*",
            Input::HandRatio => "h",
            Input::MaxCircumduction => "σ_max",
            Input::ControlPointChordFraction => "control-point chord fraction",
            Input::Cl45 => "c_l45",
            Input::Cd0 => "c_d0",
            Input::Cd90 => "c_d90",
        }
    }

    /// The input's value in `bird`, `None` when it is not modelled.
    pub fn value(&self, bird: &Bird) -> Option<f64> {
        Some(match self {
            Input::WingLength => bird.wing_length_m,
            Input::WingMass => bird.wing_mass_kg,
            Input::RadiusOfGyration => bird.radius_of_gyration_m,
            Input::HandRatio => bird.hand_ratio,
            Input::MaxCircumduction => bird.max_circumduction_deg,
            Input::ControlPointChordFraction => return None,
            Input::Cl45 => bird.section.cl45,
            Input::Cd0 => bird.section.cd0,
            Input::Cd90 => bird.section.cd90,
        })
    }

    /// `bird` with this input multiplied by `1 + percent/100`; `None` when not modelled.
    pub fn apply(&self, bird: &Bird, percent: f64) -> Option<Bird> {
        let factor = 1.0 + percent / 100.0;
        let mut b = bird.clone();
        let v = self.value(bird)? * factor;
        match self {
            Input::WingLength => b.wing_length_m = v,
            Input::WingMass => b.wing_mass_kg = v,
            Input::RadiusOfGyration => b.radius_of_gyration_m = v,
            Input::HandRatio => b.hand_ratio = v,
            Input::MaxCircumduction => b.max_circumduction_deg = v,
            Input::ControlPointChordFraction => return None,
            Input::Cl45 => b.section.cl45 = v,
            Input::Cd0 => b.section.cd0 = v,
            Input::Cd90 => b.section.cd90 = v,
        }
        Some(b)
    }

    /// True when the model has this input.
    pub fn is_modelled(&self) -> bool {
        *self != Input::ControlPointChordFraction
    }
}

impl fmt::Display for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

parse_by_name!(Input, "input", name);
