//! Wake studies (thesis §5.6, Figs 57–62, and the convergence of §4.4.2 Fig 27):
//! where the wingbeats come from (an optimisation run in the same session, a
//! glide at a stated c_l, explicit kinematics), the wake settings, and the
//! field planes to reconstruct.

use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use super::error::{FieldError, SetError};
use super::parse::number;
use super::results::{Solution, StudyResults, Table};
use crate::model::named::UnknownName;
use crate::model::{Bird, FlightCondition, Kinematics};
use crate::wake::field::{FieldGrid, FieldPlane};
use crate::wake::{
    glide_case, minimum_core_radius_m, simulate_until, Wake, WakeError, WakeSeries, WakeSettings,
};

/// Where a wake study's wingbeats come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum WakeSource {
    /// Run an optimisation study (with overrides) and take the global
    /// minimum of each of its points.
    Optimise {
        /// Study preset.
        study: String,
        /// `KEY=VALUE` overrides of that study.
        #[serde(default)]
        sets: Vec<String>,
    },
    /// Non-flapping glides at these section lift coefficients (docs/model.md#gliding-wakes).
    Glide {
        /// The c_l of each case.
        lift_coefficients: Vec<f64>,
    },
    /// One explicit wingbeat.
    Kinematics {
        /// The wingbeat.
        kinematics: Kinematics,
        /// Flight speed (m/s).
        speed_ms: f64,
    },
}

/// A wake study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WakeStudySpec {
    /// Preset name.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Thesis section and figures.
    pub thesis: String,
    /// Bird (preset, file or `mass:KG`).
    pub bird: String,
    /// Where the wingbeats come from.
    pub source: WakeSource,
    /// Wake settings (defaults of docs/model.md#wake).
    pub settings: WakeSettings,
    /// Streamwise positions of the field planes, body axes (m; negative is behind the bird).
    pub planes_x_m: Vec<f64>,
    /// Half-width of the square field window (m).
    pub plane_half_width_m: f64,
    /// Grid nodes per side.
    pub plane_nodes: usize,
    /// For a convergence study: `(setting, values)` scanned one at a time.
    #[serde(default)]
    pub convergence: Vec<(String, Vec<f64>)>,
    /// Take the wingbeat from this session instead of the source (`--from`).
    #[serde(default)]
    pub from_session: Option<String>,
    /// The solution of `from_session` (`--solution`; default its best).
    #[serde(default)]
    pub from_solution: Option<String>,
}

/// What a running wake case reports to and takes from its caller.
#[derive(Clone, Copy)]
pub struct WakeControl<'a> {
    /// `(step, total)` after every time step of the march.
    pub progress: &'a (dyn Fn(usize, usize) + Sync),
    /// Raised to stop: the case returns [`WakeError::Cancelled`] within one
    /// block of induced velocities (see [`crate::wake::simulate_until`]).
    pub cancel: &'a AtomicBool,
}

/// One simulated case.
pub struct WakeCase {
    /// Label (`0.1`, `c_l = 0.6`, `steps_per_beat = 100`, …).
    pub label: String,
    /// The simulated wake.
    pub wake: Wake,
    /// The wake at every stored step of its march.
    pub series: WakeSeries,
    /// Field planes at the snapshot phases.
    pub fields: Vec<FieldGrid>,
}

/// The `--set` keys of a wake study and what they take.
pub const WAKE_SET_KEYS: &[(&str, &str)] = &[
    ("bird", "bird preset, TOML file or mass:KG"),
    (
        "wake.control_points",
        "trailing filaments per wing K, integer ≥ 1",
    ),
    (
        "wake.releases_per_beat",
        "marker releases per wingbeat, integer ≥ 1",
    ),
    (
        "wake.steps_per_beat",
        "time steps per wingbeat, a multiple of the releases",
    ),
    ("wake.beats", "wingbeats simulated, integer ≥ 1"),
    ("wake.elements", "blade elements of the wing model N_j"),
    (
        "wake.core_radius_m",
        "vortex core radius (m), ≥ ¼ mean chord",
    ),
    (
        "wake.release_only_extended",
        "1: release markers only while the wing is extended",
    ),
    (
        "source.KEY",
        "any --set key of the optimisation source study, e.g. source.mesh.points_per_variable",
    ),
    (
        "from",
        "take the wingbeat from this session (path or id) instead of optimising",
    ),
    ("solution", "with from: the solution id"),
];

/// Apply a numeric wake setting by name, then check every setting.
pub fn set_wake(settings: &mut WakeSettings, key: &str, value: f64) -> Result<(), FieldError> {
    let count = |v: f64| {
        (v >= 0.0 && v.fract() == 0.0)
            .then_some(v as usize)
            .ok_or_else(|| FieldError::Invalid {
                field: format!("wake.{key}"),
                value: v.to_string(),
                problem: "expected a whole number".into(),
            })
    };
    match key {
        "control_points" => settings.control_points = count(value)?,
        "releases_per_beat" => settings.releases_per_beat = count(value)?,
        "steps_per_beat" => settings.steps_per_beat = count(value)?,
        "beats" => settings.beats = count(value)?,
        "elements" => settings.elements = count(value)?,
        "core_radius_m" => settings.core_radius_m = Some(value),
        "release_only_extended" => settings.release_only_extended = value != 0.0,
        _ => {
            return Err(FieldError::Name(UnknownName {
                what: "wake setting",
                name: key.into(),
                allowed: WAKE_SET_KEYS
                    .iter()
                    .filter_map(|(k, _)| k.strip_prefix("wake."))
                    .collect::<Vec<_>>()
                    .join(", "),
            }))
        }
    }
    Ok(settings.validate()?)
}

impl WakeStudySpec {
    /// Apply one `KEY=VALUE`: `bird`, `wake.SETTING`, `source.KEY=VALUE` (an
    /// override of the optimisation source), `from`, `solution`.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), SetError> {
        match key {
            "bird" => self.bird = value.to_string(),
            "from" => self.from_session = Some(value.to_string()),
            "solution" => self.from_solution = Some(value.to_string()),
            _ => {
                if let Some(setting) = key.strip_prefix("wake.") {
                    let v = number(key, value)?;
                    return set_wake(&mut self.settings, setting, v)
                        .map_err(|source| SetError::field(key, value, source));
                }
                if let Some(inner) = key.strip_prefix("source.") {
                    return match &mut self.source {
                        WakeSource::Optimise { sets, .. } => {
                            sets.push(format!("{inner}={value}"));
                            Ok(())
                        }
                        _ => Err(SetError::NotHere {
                            key: key.into(),
                            reason: "this wake study has no optimisation source".into(),
                        }),
                    };
                }
                let valid: Vec<&str> = WAKE_SET_KEYS.iter().map(|(k, _)| *k).collect();
                return Err(SetError::UnknownKey {
                    key: key.into(),
                    scope: " for a wake study".into(),
                    valid: valid.join(", "),
                });
            }
        }
        Ok(())
    }

    /// The value of the `--set` key `key` (one of [`WAKE_SET_KEYS`]) in
    /// this study, as `--set` takes it: what `--list-keys` shows. `bird` is
    /// the study's bird, which gives the default core radius (¼ of its mean
    /// chord); the wake settings are read from their serialised form, whose
    /// field names are the keys' names. `None`: no value (`from` and
    /// `solution` unset, `source.KEY` of a study without an optimisation).
    pub fn set_value(&self, key: &str, bird: Option<&Bird>) -> Option<String> {
        match key {
            "bird" => return Some(self.bird.clone()),
            "from" => return self.from_session.clone(),
            "solution" => return self.from_solution.clone(),
            "source.KEY" => {
                return match &self.source {
                    WakeSource::Optimise { study, sets } if sets.is_empty() => Some(study.clone()),
                    WakeSource::Optimise { study, sets } => {
                        Some(format!("{study} with {}", sets.join(" ")))
                    }
                    _ => None,
                }
            }
            _ => {}
        }
        let name = key.strip_prefix("wake.")?;
        if name == "core_radius_m" && self.settings.core_radius_m.is_none() {
            let resolution = crate::model::Resolution {
                elements: self.settings.elements,
                timesteps: self.settings.steps_per_beat,
            };
            let geometry = crate::model::geometry::WingGeometry::new(bird?, resolution).ok()?;
            return Some(format!("{}", minimum_core_radius_m(&geometry)));
        }
        let settings = serde_json::to_value(&self.settings).ok()?;
        super::spec::set_text(settings.get(name)?)
    }

    /// The field window at streamwise position `x`.
    fn plane(&self) -> FieldPlane {
        FieldPlane::centred(0.0, self.plane_half_width_m, self.plane_nodes)
    }

    /// Simulate one wingbeat with `settings` and reconstruct its fields.
    pub fn case(
        &self,
        label: String,
        bird: &Bird,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        settings: &WakeSettings,
        control: WakeControl,
    ) -> Result<WakeCase, WakeError> {
        let (progress, cancel) = (control.progress, control.cancel);
        let (wake, series) =
            simulate_until(bird, kinematics, condition, settings, progress, cancel)?;
        let phases = settings.snapshot_phases.clone();
        let fields = wake.field_planes_until(&phases, &self.planes_x_m, &self.plane(), cancel)?;
        Ok(WakeCase {
            label,
            wake,
            series,
            fields,
        })
    }

    /// The cases of a glide or explicit-kinematics source (an optimisation
    /// source is resolved by the caller, which owns the session).
    pub fn direct_cases(
        &self,
        bird: &Bird,
        control: WakeControl,
    ) -> Result<Vec<WakeCase>, WakeError> {
        let mut cases = Vec::new();
        match &self.source {
            WakeSource::Glide { lift_coefficients } => {
                for &cl in lift_coefficients {
                    let g = glide_case(bird, cl, None)?;
                    cases.push(self.case(
                        format!("c_l = {cl}"),
                        bird,
                        &g.kinematics,
                        &g.condition,
                        &self.settings,
                        control,
                    )?);
                }
            }
            WakeSource::Kinematics {
                kinematics,
                speed_ms,
            } => {
                let condition = FlightCondition::level(*speed_ms);
                if self.convergence.is_empty() {
                    cases.push(self.case(
                        "wingbeat".into(),
                        bird,
                        kinematics,
                        &condition,
                        &self.settings,
                        control,
                    )?);
                }
                for (key, values) in &self.convergence {
                    for &v in values {
                        let mut s = self.settings.clone();
                        set_wake(&mut s, key, v).map_err(|e| WakeError::Setting {
                            field: key.clone(),
                            value: v,
                            allowed: e.to_string(),
                        })?;
                        cases.push(self.case(
                            format!("{key} = {v}"),
                            bird,
                            kinematics,
                            &condition,
                            &s,
                            control,
                        )?);
                    }
                }
            }
            WakeSource::Optimise { .. } => {}
        }
        Ok(cases)
    }
}

/// The wingbeat of a stored solution.
pub fn solution_wingbeat(s: &Solution, results: &StudyResults) -> (Kinematics, FlightCondition) {
    super::replay::kinematics_of(s, results)
}

/// Tables and summary of the simulated cases.
pub fn wake_tables(cases: &[WakeCase]) -> (Vec<Table>, Value) {
    let mut rms = Table {
        name: "wake-rms".into(),
        description: "RMS wake geometry per beat (thesis Fig 27)".into(),
        columns: [
            "case",
            "beat",
            "time_s",
            "markers",
            "rms_x_m",
            "rms_y_m",
            "rms_z_m",
            "rms_radius_m",
            "rms_distortion_m",
            "relative_change",
        ]
        .map(String::from)
        .to_vec(),
        rows: Vec::new(),
    };
    let mut summary = Vec::new();
    for c in cases {
        for r in &c.wake.rms {
            rms.rows.push(vec![
                json!(c.label),
                json!(r.beat),
                json!(r.time_s),
                json!(r.markers),
                json!(r.rms_m[0]),
                json!(r.rms_m[1]),
                json!(r.rms_m[2]),
                json!(r.rms_radius_m),
                json!(r.rms_distortion_m),
                json!(r.relative_change),
            ]);
        }
        let peak_vorticity = c
            .fields
            .iter()
            .flat_map(|f| f.vorticity_x_per_s.iter())
            .fold(0.0_f64, |a, w| a.max(w.abs()));
        summary.push(json!({
            "case": c.label,
            "markers": c.wake.markers.len(),
            "final_rms_relative_change": c.wake.rms.last().and_then(|r| r.relative_change),
            "final_rms_radius_m": c.wake.rms.last().map(|r| r.rms_radius_m),
            "field_planes": c.fields.len(),
            "peak_streamwise_vorticity_per_s": peak_vorticity,
        }));
    }
    (vec![rms], json!({ "kind": "wake", "cases": summary }))
}
