//! The numerical settings of a wake simulation (thesis §4.4.2) and what they
//! resolve to for one run.

use serde::{Deserialize, Serialize};

use super::{CirculationSpeed, CoreModel, VortexKernel, WakeError};
use crate::model::geometry::WingGeometry;
use crate::model::{Resolution, Variant};

/// The smallest vortex core radius, and the default: ¼ of the wing's mean
/// chord (thesis §4.4.2).
pub fn minimum_core_radius_m(geometry: &WingGeometry) -> f64 {
    0.25 * geometry.mean_chord_m()
}

/// Which vorticity leaves the wing.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum ShedVorticity {
    /// Trailing vorticity only: the vortex points of Fig 26 (the thesis).
    #[default]
    Trailing,
    /// Also the spanwise vorticity shed by a changing bound circulation, as
    /// elements between the rows of points (a vortex lattice obeying
    /// Helmholtz's laws; extra sources, no extra advected points).
    Lattice,
}

/// Where on the chord the control points sit.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum ReleaseLine {
    /// On the quarter-chord line, with the blade-element control points (default).
    #[default]
    QuarterChord,
    /// On the trailing edge (`−¾c` along the blade `x4` axis).
    TrailingEdge,
}

/// Time stepping of a non-flapping wing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct GlideTiming {
    /// Simulated time (s); default: the time the stream takes to travel six
    /// wing lengths, `6 l*/V`.
    pub duration_s: Option<f64>,
    /// Time step (s); default `r_c / (2V)` (points half a core radius apart).
    pub step_s: Option<f64>,
    /// Release every this many steps (default 1: continuously).
    pub release_every: usize,
}

impl Default for GlideTiming {
    fn default() -> Self {
        GlideTiming {
            duration_s: None,
            step_s: None,
            release_every: 1,
        }
    }
}

/// Numerical settings of the wake (thesis §4.4.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct WakeSettings {
    /// Wake control points per wing `K` (≥ 2).
    pub control_points: usize,
    /// Span fractions of the control points (strictly increasing in `[0, 1]`,
    /// `K` of them); default `(k + ½)/(K − ½)`.
    pub span_fractions: Option<Vec<f64>>,
    /// Releases per wingbeat `f_w` (must divide `steps_per_beat`).
    pub releases_per_beat: usize,
    /// Time steps per wingbeat `N_t`; also the model's time points.
    pub steps_per_beat: usize,
    /// Wingbeats simulated.
    pub beats: usize,
    /// Blade elements `N_j` of the model.
    pub elements: usize,
    /// Core radius `r_c` (m); default ¼ of the mean chord; never smaller.
    pub core_radius_m: Option<f64>,
    /// How a vortex point induces velocity (eq 74 along its segment, or lumped).
    pub kernel: VortexKernel,
    /// Speed in the Kutta–Joukowski relation.
    pub circulation_speed: CirculationSpeed,
    /// Trailing vorticity only (thesis) or a full lattice.
    pub shed_vorticity: ShedVorticity,
    /// Where on the chord the points are released.
    pub release_line: ReleaseLine,
    /// Release only while the wing is fully extended (`e > 0.999`), the
    /// thesis's recommendation for retracting wings (§5.6.2).
    pub release_only_extended: bool,
    /// Model variant for the circulation; default `full` for a flapping wing,
    /// `no-induced` for a non-flapping one (docs/model.md#gliding-wakes).
    pub variant: Option<Variant>,
    /// Phases of the last beat (`0 ≤ p < 1`, rounded to the nearest step) at
    /// which to keep the wake for field reconstruction; default
    /// mid-downstroke and mid-upstroke (thesis Figs 62–63).
    pub snapshot_phases: Vec<f64>,
    /// Blow-up limit: a point faster than this many times
    /// `max(V∞, V_ref, 1 m/s)` relative to still air stops the simulation.
    pub blow_up_factor: f64,
    /// Time stepping of a non-flapping wing.
    pub glide: GlideTiming,
}

impl Default for WakeSettings {
    fn default() -> Self {
        WakeSettings {
            control_points: 8,
            span_fractions: None,
            releases_per_beat: 20,
            steps_per_beat: 400,
            beats: 3,
            elements: 32,
            core_radius_m: None,
            kernel: VortexKernel::Segment,
            circulation_speed: CirculationSpeed::Local,
            shed_vorticity: ShedVorticity::Trailing,
            release_line: ReleaseLine::QuarterChord,
            release_only_extended: false,
            variant: None,
            snapshot_phases: vec![0.25, 0.75],
            blow_up_factor: 10.0,
            glide: GlideTiming::default(),
        }
    }
}

/// What the settings resolved to for this run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ResolvedSettings {
    /// The settings as given.
    pub requested: WakeSettings,
    /// Core model used.
    pub core: CoreModel,
    /// Spans of the control points on the outstretched wing (m).
    pub control_point_span_m: Vec<f64>,
    /// Strip boundaries (m).
    pub strip_bounds_m: Vec<f64>,
    /// Time step `Δt` (s).
    pub time_step_s: f64,
    /// Number of steps.
    pub steps: usize,
    /// Steps between releases.
    pub release_every: usize,
    /// Model variant used for the circulation.
    pub variant: Variant,
    /// Flight speed `V∞` (m/s).
    pub flight_speed_ms: f64,
    /// Wingbeat period (s), 0 for a glide.
    pub period_s: f64,
    /// Blow-up speed limit (m/s).
    pub speed_limit_ms: f64,
}

/// A [`WakeError::Setting`] for `field = value`, outside `allowed`.
pub(super) fn setting(field: &str, value: f64, allowed: &str) -> WakeError {
    WakeError::Setting {
        field: field.into(),
        value,
        allowed: allowed.into(),
    }
}

impl WakeSettings {
    /// Check the settings that do not depend on the bird.
    pub fn validate(&self) -> Result<(), WakeError> {
        if !(2..=256).contains(&self.control_points) {
            return Err(setting(
                "control_points",
                self.control_points as f64,
                "2 ≤ control_points ≤ 256",
            ));
        }
        if let Some(f) = &self.span_fractions {
            if f.len() != self.control_points {
                return Err(setting(
                    "span_fractions",
                    f.len() as f64,
                    "one span fraction per control point",
                ));
            }
            for (i, &x) in f.iter().enumerate() {
                if !(0.0..=1.0).contains(&x) || (i > 0 && x <= f[i - 1]) {
                    return Err(setting(
                        "span_fractions",
                        x,
                        "strictly increasing fractions in [0, 1]",
                    ));
                }
            }
        }
        if self.steps_per_beat < 4 || self.steps_per_beat > Resolution::MAX_TIMESTEPS {
            return Err(setting(
                "steps_per_beat",
                self.steps_per_beat as f64,
                "4 ≤ steps_per_beat ≤ 100000",
            ));
        }
        if self.releases_per_beat == 0 || self.steps_per_beat % self.releases_per_beat != 0 {
            return Err(setting(
                "releases_per_beat",
                self.releases_per_beat as f64,
                "a divisor of steps_per_beat, at least 1",
            ));
        }
        if !(1..=1000).contains(&self.beats) {
            return Err(setting("beats", self.beats as f64, "1 ≤ beats ≤ 1000"));
        }
        if let Some(rc) = self.core_radius_m {
            if !(rc.is_finite() && rc > 0.0) {
                return Err(setting("core_radius_m", rc, "a positive length"));
            }
        }
        for &p in &self.snapshot_phases {
            if !(0.0..1.0).contains(&p) {
                return Err(setting("snapshot_phases", p, "0 ≤ phase < 1"));
            }
        }
        if !(self.blow_up_factor.is_finite() && self.blow_up_factor > 0.0) {
            return Err(setting(
                "blow_up_factor",
                self.blow_up_factor,
                "a positive number",
            ));
        }
        let g = &self.glide;
        for (name, v) in [
            ("glide.duration_s", g.duration_s),
            ("glide.step_s", g.step_s),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(setting(name, v, "a positive time"));
                }
            }
        }
        if g.release_every == 0 {
            return Err(setting("glide.release_every", 0.0, "at least 1"));
        }
        Ok(())
    }
}
