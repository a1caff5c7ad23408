//! The vortex elements of a wake: which wing, the Lagrangian markers of the
//! trailing filaments, the shed (lattice) elements, and a wake at one
//! instant.

use serde::{Deserialize, Serialize};
use std::fmt;

use super::advect::mirror_axial;
use super::biot_savart::Sources;
use super::CoreModel;
use crate::model::geometry::{mirror, Point};

/// Which wing of the mirror pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Wing {
    /// The modelled wing, on the `+y0` side.
    Left,
    /// Its mirror image, on the `−y0` side.
    Right,
}

impl Wing {
    /// `"left"` or `"right"`.
    pub fn name(&self) -> &'static str {
        match self {
            Wing::Left => "left",
            Wing::Right => "right",
        }
    }
}

impl fmt::Display for Wing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One Lagrangian marker: a vortex point of a trailing filament.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Marker {
    /// Which wing released it.
    pub wing: Wing,
    /// Filament (control point) index, 0 innermost … `K − 1` at the tip.
    pub filament: usize,
    /// Release row: the how-many-th release of the simulation (0 first).
    pub release_index: usize,
    /// Filament segment: increments when releases pause (release-while-extended).
    pub segment: usize,
    /// Release time (s).
    pub release_time_s: f64,
    /// Position in body axes (m).
    pub position: Point,
    /// Vector strength `α = Γ dl` (m³/s), along the filament.
    pub strength: Point,
    /// Circulation `Γ` (m²/s), positive about the filament's older → newer
    /// direction; the right wing's is the left's negated (mirror image).
    pub circulation_m2_s: f64,
}

impl Marker {
    /// The mirror image on the other wing.
    pub fn mirrored(&self) -> Marker {
        Marker {
            wing: match self.wing {
                Wing::Left => Wing::Right,
                Wing::Right => Wing::Left,
            },
            position: mirror(self.position),
            strength: mirror_axial(self.strength),
            circulation_m2_s: -self.circulation_m2_s,
            ..*self
        }
    }

    /// `|α|` (m³/s).
    pub fn strength_magnitude(&self) -> f64 {
        let a = self.strength;
        (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
    }
}

/// A spanwise shed-vorticity element ([`ShedVorticity::Lattice`](super::ShedVorticity::Lattice) only).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ShedElement {
    /// Which wing.
    pub wing: Wing,
    /// Strip index (between filaments `strip` and `strip + 1`).
    pub strip: usize,
    /// The two release rows it lies between (equal at a segment's start or end).
    pub rows: [usize; 2],
    /// Time it was shed (s).
    pub release_time_s: f64,
    /// Position (m): the centre of its lattice cell or edge.
    pub position: Point,
    /// Vector strength (m³/s), along the span.
    pub strength: Point,
    /// Change of bound circulation it carries (m²/s), about the root → tip
    /// direction of the left wing (negated on the right).
    pub circulation_m2_s: f64,
}

impl ShedElement {
    /// The mirror image on the other wing.
    pub fn mirrored(&self) -> ShedElement {
        ShedElement {
            wing: match self.wing {
                Wing::Left => Wing::Right,
                Wing::Right => Wing::Left,
            },
            position: mirror(self.position),
            strength: mirror_axial(self.strength),
            circulation_m2_s: -self.circulation_m2_s,
            ..*self
        }
    }
}

/// Borrowed vortex elements (markers and shed elements) of a wake state.
#[derive(Debug, Clone, Copy)]
pub struct VortexView<'a> {
    /// The markers.
    pub markers: &'a [Marker],
    /// The shed elements (empty for trailing-only wakes).
    pub shed: &'a [ShedElement],
}

impl VortexView<'_> {
    /// Biot–Savart sources of every element for `core`.
    pub fn sources(&self, core: CoreModel) -> Sources {
        let mut s = Sources::with_capacity(core, self.markers.len() + self.shed.len());
        for m in self.markers {
            s.push(m.position, m.strength, m.circulation_m2_s);
        }
        for e in self.shed {
            s.push(e.position, e.strength, e.circulation_m2_s);
        }
        s
    }
}

/// The wake at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WakeSnapshot {
    /// Time since the start (s).
    pub time_s: f64,
    /// Wingbeat phase `t/T` modulo 1 (0 for a glide).
    pub phase: f64,
    /// Markers of both wings (left then right; filament-major, oldest first).
    pub markers: Vec<Marker>,
    /// Shed elements of both wings.
    pub shed: Vec<ShedElement>,
}

impl WakeSnapshot {
    /// The vortex elements.
    pub fn view(&self) -> VortexView<'_> {
        VortexView {
            markers: &self.markers,
            shed: &self.shed,
        }
    }
}
