//! Model variants of thesis Figs 18–19 and the model resolution.

use crate::model::named::parse_by_name;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Which physics the inverse dynamic model includes.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// Aerodynamics (with added mass and induced velocity) and wing inertia.
    #[default]
    Full,
    /// Aerodynamic loads only: `I = 0`, `m_w = 0`.
    AeroOnly,
    /// Inertial loads only: no aerodynamic loads.
    InertiaOnly,
    /// Full model without the added-mass loads (eqs 34–35).
    NoAddedMass,
    /// Full model with the induced velocity held at zero.
    NoInduced,
}

impl Variant {
    /// Every variant, in the order of the thesis figures.
    pub const ALL: [Variant; 5] = [
        Variant::Full,
        Variant::AeroOnly,
        Variant::InertiaOnly,
        Variant::NoAddedMass,
        Variant::NoInduced,
    ];

    /// The command-line / preset name.
    pub fn name(&self) -> &'static str {
        match self {
            Variant::Full => "full",
            Variant::AeroOnly => "aero-only",
            Variant::InertiaOnly => "inertia-only",
            Variant::NoAddedMass => "no-added-mass",
            Variant::NoInduced => "no-induced",
        }
    }

    /// True when aerodynamic loads are computed.
    pub fn has_aerodynamics(&self) -> bool {
        *self != Variant::InertiaOnly
    }

    /// True when wing inertia (`I`, `m_w`) is included.
    pub fn has_inertia(&self) -> bool {
        *self != Variant::AeroOnly
    }

    /// True when added-mass loads are included.
    pub fn has_added_mass(&self) -> bool {
        matches!(self, Variant::Full | Variant::AeroOnly | Variant::NoInduced)
    }

    /// True when the induced velocity is computed from momentum theory.
    pub fn has_induced_velocity(&self) -> bool {
        matches!(
            self,
            Variant::Full | Variant::AeroOnly | Variant::NoAddedMass
        )
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

parse_by_name!(Variant, "model variant", name);

/// Spatial and temporal resolution: `N_j` elements, `N_t` time points per beat.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Resolution {
    /// Number of blade elements `N_j`.
    pub elements: usize,
    /// Number of time points per wingbeat `N_t`.
    pub timesteps: usize,
}

impl Default for Resolution {
    /// Thesis §4.2.10: `N_j = 32`, `N_t = 400`.
    fn default() -> Self {
        Resolution {
            elements: 32,
            timesteps: 400,
        }
    }
}

impl Resolution {
    /// Smallest accepted number of elements.
    pub const MIN_ELEMENTS: usize = 1;
    /// Largest accepted number of elements.
    pub const MAX_ELEMENTS: usize = 1024;
    /// Smallest accepted number of time points (four resolve a beat's phases).
    pub const MIN_TIMESTEPS: usize = 4;
    /// Largest accepted number of time points.
    pub const MAX_TIMESTEPS: usize = 100_000;

    /// Check the resolution is usable (`1 ≤ N_j ≤ 1024`, `4 ≤ N_t ≤ 100000`).
    pub fn validate(&self) -> Result<(), super::error::RangeError> {
        super::error::check_range(
            "elements",
            self.elements as f64,
            Self::MIN_ELEMENTS as f64,
            Self::MAX_ELEMENTS as f64,
        )?;
        super::error::check_range(
            "timesteps",
            self.timesteps as f64,
            Self::MIN_TIMESTEPS as f64,
            Self::MAX_TIMESTEPS as f64,
        )
    }
}
