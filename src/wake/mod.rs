//! Vortex-point free wake of the flapping (or gliding) bird (thesis §4.4,
//! docs/model.md#wake). Pure: no I/O; its CSV, JSON and VTK writers live in
//! [`crate::export::wake`].
//!
//! [`simulate`] evaluates the inverse dynamic model for the wingbeat, then
//! marches the wake:
//!
//! 1. **Release** ([`shedding`]): every `N_t / f_w` steps each of the `K`
//!    wake control points per wing releases a vortex point at its current
//!    position. Its circulation is the difference of the neighbouring strips'
//!    bound circulations (Fig 26), which come from the blade-element lift per
//!    span by Kutta–Joukowski (eq 73).
//! 2. **Induction** ([`biot_savart`]): every point's velocity is the sum of
//!    the regularised Biot–Savart contributions of all points of both wings
//!    (eqs 74–75), in parallel over the points.
//! 3. **Advection** ([`advect`]): Euler step with the stream and the induced
//!    velocity (eq 76).
//!
//! Along the way: the wake at every release period ([`series`]), for a
//! time series of its growth. Afterwards: the RMS wake geometry per beat
//! ([`diagnostics`], Fig 27), the wake at chosen phases of the last beat,
//! and from those the induced
//! velocity and streamwise vorticity on planes parallel to `y0–z0`
//! ([`field`], eq 77).
//!
//! Above `model`, below `study` (see `docs/architecture.md`): it owns the
//! wake settings, the march ([`simulate`], in `simulate.rs` and
//! `simulate/`), the vortex elements and the field reconstruction; it knows
//! nothing of studies or sessions.
//!
//! Axes: body axes (freestream axes, shoulder at the origin; x0 forward, y0
//! towards the left wing, z0 up); the air streams past at `−V∞ x̂0`. The
//! modelled wing is the left one; the right wing is its mirror image.
//!
//! # Defaults (thesis §4.4.2)
//!
//! `K = 8` control points per wing, `f_w = 20` releases per beat,
//! `N_t = 400` steps per beat (the model's time points), 3 beats, core radius
//! `r_c` = ¼ of the mean chord `S*/l*` (smaller is refused: the thesis found
//! the scheme unstable below it). That is `2 × 8 × 20 × 3 = 960` points at the
//! end. The direct summation costs `M_n × 2M_n` pair evaluations at step `n`
//! (`M_n` left-wing points as targets — the right wing follows by symmetry —
//! and the points of both wings as sources): `1.9·10⁸` over the 1200 steps.
//! In general about `⅔ N_t K² f_w² B³` for `B` beats: quadratic in the
//! marker count, cubic in the number of beats. Direct summation with the
//! vectorised kernel wins at these sizes (≤ a few thousand points); a tree
//! code or fast multipole method (`O(M log M)` or `O(M)` per step) would pay
//! for long wakes — tens of beats, `K ≥ 32` or hover wakes that stay near the
//! bird — where `M` reaches 10⁴ and more.
//!
//! # Gliding
//!
//! For a non-flapping wing (`f = 0`) docs/model.md#gliding-wakes follows the thesis's §5.6.2:
//! the incidence is set so every section reaches a stated `c_l` and the
//! circulation comes from `no-induced` aerodynamics. [`glide_case`] builds
//! such a wing with the model's own kinematics (Φ = 0, Θ = 0, E = 1, the
//! incidence as the stroke-plane angle γ = −α), so the model computes
//! `c_l = A sin 2α` and `Γ = ½ V c c_l` on every section; [`simulate`] then
//! releases points every step (or every [`GlideTiming::release_every`]
//! steps) for [`GlideTiming::duration_s`].

pub mod advect;
pub mod biot_savart;
pub mod cost;
pub mod diagnostics;
pub mod field;
pub mod series;
pub mod shedding;

mod elements;
mod settings;
mod simulate;

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::model::{Bird, FlightCondition, Kinematics, RangeError};

pub use biot_savart::{CoreModel, VortexKernel};
pub use cost::WakeCost;
pub use diagnostics::RmsGeometry;
pub use elements::{Marker, ShedElement, VortexView, WakeSnapshot, Wing};
pub use field::{FieldGrid, FieldPlane};
pub use series::{WakeFrame, WakeSeries};
pub use settings::{
    minimum_core_radius_m, GlideTiming, ReleaseLine, ResolvedSettings, ShedVorticity, WakeSettings,
};
pub use shedding::CirculationSpeed;
pub use simulate::{march_size, simulate, simulate_series, simulate_until};

use settings::setting;

/// Extension above which the wing counts as fully extended (thesis §5.6.2's
/// recommendation to release only then).
pub const EXTENDED: f64 = 0.999;

/// What the inverse dynamic model said about the wingbeat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ModelSummary {
    /// Whether the momentum iteration converged (reported, never hidden).
    pub converged: bool,
    /// Momentum-theory induced velocity `(v_x1, v_z1)` (m/s).
    pub induced_velocity_ms: [f64; 2],
    /// `V_ref`, the maximum tip flapping speed (m/s).
    pub tip_speed_ms: f64,
    /// Mean normal force on both wings `F̄z0` (N).
    pub fz_n: f64,
    /// Largest strip circulation over the beat `max |Γ_i|` (m²/s).
    pub max_bound_circulation_m2_s: f64,
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Wake {
    /// Markers of both wings at the end (left then right; filament-major,
    /// oldest first).
    pub markers: Vec<Marker>,
    /// Shed elements at the end (empty unless [`ShedVorticity::Lattice`]).
    pub shed: Vec<ShedElement>,
    /// End time (s).
    pub time_s: f64,
    /// The wake at [`WakeSettings::snapshot_phases`] of the last beat.
    pub snapshots: Vec<WakeSnapshot>,
    /// RMS wake geometry at the end of each beat (empty for a glide).
    pub rms: Vec<RmsGeometry>,
    /// Settings used.
    pub settings: ResolvedSettings,
    /// The model's view of the wingbeat.
    pub model: ModelSummary,
}

impl Wake {
    /// The vortex elements at the end.
    pub fn view(&self) -> VortexView<'_> {
        VortexView {
            markers: &self.markers,
            shed: &self.shed,
        }
    }

    /// The snapshot nearest to `phase` (modulo 1), if any.
    pub fn snapshot_near(&self, phase: f64) -> Option<&WakeSnapshot> {
        let d = |p: f64| {
            let x = (p - phase).rem_euclid(1.0);
            x.min(1.0 - x)
        };
        self.snapshots
            .iter()
            .min_by(|a, b| d(a.phase).total_cmp(&d(b.phase)))
    }

    /// The core model used.
    pub fn core(&self) -> CoreModel {
        self.settings.core
    }
}

/// Why the wake was declared blown up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub enum BlowUpReason {
    /// A position or induced velocity is not finite.
    NonFinite,
    /// A marker moved faster (relative to still air) than the limit.
    TooFast {
        /// The marker's induced speed (m/s).
        speed_ms: f64,
        /// The limit (m/s).
        limit_ms: f64,
    },
}

impl fmt::Display for BlowUpReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BlowUpReason::NonFinite => f.write_str("has a non-finite position or velocity"),
            BlowUpReason::TooFast { speed_ms, limit_ms } => write!(
                f,
                "moves at {speed_ms:.3} m/s relative to still air, above the limit of {limit_ms:.3} m/s"
            ),
        }
    }
}

/// Errors of the wake simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WakeError {
    /// A bird, kinematics or flight-condition input out of the model's range.
    #[error("{0}")]
    Model(#[from] RangeError),
    /// A wake setting out of range.
    #[error("wake setting {field} = {value} is out of range (allowed: {allowed})")]
    Setting {
        /// Setting name.
        field: String,
        /// Offending value.
        value: f64,
        /// Allowed range, human readable.
        allowed: String,
    },
    /// The simulation became unstable.
    #[error(
        "wake blew up at step {step} (t = {time_s:.6} s): marker {marker} \
         (left wing, filament {filament}, released at {release_time_s:.6} s) {reason}; \
         try a larger core radius, fewer control points or release_only_extended"
    )]
    BlowUp {
        /// Step at which it happened (0-based).
        step: usize,
        /// Time of that step (s).
        time_s: f64,
        /// Index of the marker in [`Wake::markers`] order (left wing).
        marker: usize,
        /// Its filament.
        filament: usize,
        /// Its release time (s).
        release_time_s: f64,
        /// What went wrong.
        reason: BlowUpReason,
    },
    /// The cancel flag was raised (a signal): the march or the field planes
    /// stopped where they were; nothing is returned.
    #[error("cancelled")]
    Cancelled,
}

impl From<biot_savart::Cancelled> for WakeError {
    fn from(_: biot_savart::Cancelled) -> Self {
        WakeError::Cancelled
    }
}

impl WakeError {
    /// True when an input is at fault (a setting, or a bird, wingbeat or
    /// flight condition outside the model's range), false when the
    /// simulation itself failed (it blew up).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, WakeError::BlowUp { .. } | WakeError::Cancelled)
    }
}

/// A non-flapping wing at a stated section lift coefficient (thesis §5.6.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct GlideCase {
    /// `f = 0`, Φ = 0, Θ = 0, E = 1, γ = −α.
    pub kinematics: Kinematics,
    /// Level flight at [`GlideCase::condition`]'s speed.
    pub condition: FlightCondition,
    /// The section lift coefficient every section reaches.
    pub lift_coefficient: f64,
    /// Incidence α (degrees): `c_l = c_l45 sin 2α`, the smaller root.
    pub incidence_deg: f64,
}

/// Build a glide at section lift coefficient `lift_coefficient`: an
/// outstretched wing held level (Φ = 0, Θ = 0, E = 1) and pitched nose-up
/// by α through the stroke-plane angle (γ = −α; with Φ = 0 the stroke-plane
/// rotation is a pure pitch of the wing). With `no-induced` aerodynamics
/// every section then meets the stream at α and reaches `c_l` exactly.
///
/// `speed_ms`: the flight speed; `None` picks the speed at which the two
/// wings' lift carries the weight, `V = √(m g / (ρ S* c_l))`. (The thesis
/// does not state its glide speed; drag is not balanced: the wake does not
/// depend on the glide angle.) `c_l = 0.6` is the pigeon section's best
/// lift-to-drag ratio, `1.6 = c_l45` its maximum lift.
pub fn glide_case(
    bird: &Bird,
    lift_coefficient: f64,
    speed_ms: Option<f64>,
) -> Result<GlideCase, WakeError> {
    bird.validate()?;
    let a = bird.section.lift_amplitude();
    if !(lift_coefficient.is_finite() && lift_coefficient > 0.0 && lift_coefficient <= a) {
        return Err(setting(
            "lift_coefficient",
            lift_coefficient,
            &format!("0 < c_l ≤ c_l45 = {a}"),
        ));
    }
    let alpha = 0.5 * (lift_coefficient / a).asin();
    let speed = match speed_ms {
        Some(v) => v,
        None => (bird.weight_n() / (bird.air_density_kg_m3 * bird.wing_area_m2 * lift_coefficient))
            .sqrt(),
    };
    let condition = FlightCondition::level(speed);
    condition.validate()?;
    if speed <= 0.0 {
        return Err(setting("speed_ms", speed, "a glide needs V > 0"));
    }
    Ok(GlideCase {
        kinematics: Kinematics {
            frequency_hz: 0.0,
            elevation_deg: 0.0,
            pronation_deg: 0.0,
            stroke_plane_deg: -alpha.to_degrees(),
            extension: 1.0,
            downstroke_ratio: 0.5,
        },
        condition,
        lift_coefficient,
        incidence_deg: alpha.to_degrees(),
    })
}
