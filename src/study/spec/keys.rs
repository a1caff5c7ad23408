//! The `--set KEY=VALUE` keys of an optimisation study: the flight
//! condition, the cost and model, the mesh and resolutions, the bird's
//! parameters, sweep axes, and `bounds.*`/`fixed.*` for every variable of
//! `model::VARIABLES`. Values are parsed by [`crate::study::parse`].

use super::{Axis, Speeds, StudySpec};
use crate::model::kinematics::{ACCELERATION_RANGE_MS2, DESCENT_RANGE_DEG};
use crate::model::{Bird, Resolution, Variable, Variant};
use crate::study::error::SetError;
use crate::study::flight::Cost;
use crate::study::method::SearchMethod;
use crate::study::multistart::POINTS_PER_VARIABLE;
use crate::study::parse::{
    bounds, by_name, integer_in, invalid, number, number_in, span, sweep_in,
};

/// Bird parameters a study may change, with the range the model accepts.
pub const BIRD_KEYS: &[(&str, f64, f64)] = &[
    ("body.mass_kg", 1e-4, 1000.0),
    ("body.frontal_area_m2", 0.0, 10.0),
    ("body.drag_coefficient", 0.0, 5.0),
    ("wing.length_m", 1e-4, 10.0),
    ("wing.area_m2", 1e-6, 10.0),
    ("wing.mass_kg", 0.0, 100.0),
    ("wing.radius_of_gyration_m", 0.0, 10.0),
    ("wing.hand_ratio", 0.0, 1.0),
    ("wing.max_circumduction_deg", 0.0, 180.0),
    ("aero.cl45", 0.0, 10.0),
    ("aero.cd0", 0.0, 10.0),
    ("aero.cd90", 0.0, 10.0),
];

/// The parameter of `bird` that the bird key `key` (one of [`BIRD_KEYS`]) sets.
fn bird_field<'a>(bird: &'a mut Bird, key: &str) -> Option<&'a mut f64> {
    Some(match key {
        "body.mass_kg" => &mut bird.body_mass_kg,
        "body.frontal_area_m2" => &mut bird.body_frontal_area_m2,
        "body.drag_coefficient" => &mut bird.body_drag_coefficient,
        "wing.length_m" => &mut bird.wing_length_m,
        "wing.area_m2" => &mut bird.wing_area_m2,
        "wing.mass_kg" => &mut bird.wing_mass_kg,
        "wing.radius_of_gyration_m" => &mut bird.radius_of_gyration_m,
        "wing.hand_ratio" => &mut bird.hand_ratio,
        "wing.max_circumduction_deg" => &mut bird.max_circumduction_deg,
        "aero.cl45" => &mut bird.section.cl45,
        "aero.cd0" => &mut bird.section.cd0,
        "aero.cd90" => &mut bird.section.cd90,
        _ => return None,
    })
}

/// Apply bird overrides (`aero.cl45` = 2.0, …) to `bird`.
pub fn apply_bird_overrides(bird: &mut Bird, overrides: &[(String, f64)]) {
    for (key, value) in overrides {
        if let Some(field) = bird_field(bird, key) {
            *field = *value;
        }
    }
}

/// The value of the bird key `key` (one of [`BIRD_KEYS`]) of `bird`.
pub fn bird_parameter(bird: &Bird, key: &str) -> Option<f64> {
    bird_field(&mut bird.clone(), key).map(|v| *v)
}

/// The keys only a validation study takes (its data files are read by the
/// preset layer, `preset::study::build`).
pub const VALIDATION_KEYS: &[(&str, &str)] = &[
    (
        "data",
        "species-validation: the observations, a CSV file like presets/data/wingbeat-measurements.csv (built-in: the shipped copy)",
    ),
    (
        "pigeon_data",
        "species-validation: the pigeon over speed, a CSV file like presets/data/pigeon-speed-kinematics.csv",
    ),
    (
        "reference_data",
        "species-validation: characteristic speeds, a CSV file like presets/data/reference-speeds.csv",
    ),
    (
        "minimum_power_birds",
        "species-validation: B1,B2,…: birds whose minimum-power speed is found with speed free (none: empty)",
    ),
];

/// One `--set` key: its name and what it takes.
pub struct SetKey {
    /// The key, e.g. `bounds.elevation_deg`.
    pub key: String,
    /// What values it takes.
    pub help: String,
}

/// Every key `--set` accepts, with its value syntax.
pub fn set_keys() -> Vec<SetKey> {
    let names = |all: &[&str]| all.join(" | ");
    let elements = format!(
        "integer {}–{}",
        Resolution::MIN_ELEMENTS,
        Resolution::MAX_ELEMENTS
    );
    let timesteps = format!(
        "integer {}–{}",
        Resolution::MIN_TIMESTEPS,
        Resolution::MAX_TIMESTEPS
    );
    let (acceleration, descent, mesh) = (
        ACCELERATION_RANGE_MS2,
        DESCENT_RANGE_DEG,
        POINTS_PER_VARIABLE,
    );
    let mut keys: Vec<(String, String)> = [
        ("bird", "bird preset (←→ in the workbench), TOML file, mass:KG, or measurements mass:KG,span:M,area:M2 (docs/species.md)".to_string()),
        ("cost", names(&Cost::ALL.map(|c| c.name()))),
        ("model", names(&Variant::ALL.map(|v| v.name()))),
        ("speeds", "free | START:STOP:STEP | V1,V2,… (m/s)".into()),
        (
            "acceleration_ms2",
            format!("m/s², {}", span(acceleration.0, acceleration.1)),
        ),
        (
            "descent_deg",
            format!("degrees, {} (negative climbs)", span(descent.0, descent.1)),
        ),
        (
            "mesh.points_per_variable",
            format!("integer {}–{}", mesh.0, mesh.1),
        ),
        ("resolution.elements", elements.clone()),
        ("resolution.timesteps", timesteps.clone()),
        ("resolution.search_elements", elements),
        ("resolution.search_timesteps", timesteps),
    ]
    .map(|(k, h)| (k.to_string(), h))
    .into();
    keys.extend(SearchMethod::keys().map(|(k, h)| (k.to_string(), h)));
    for (key, lo, hi) in BIRD_KEYS {
        keys.push((key.to_string(), format!("bird parameter, {lo}–{hi}")));
    }
    for (key, help) in VALIDATION_KEYS {
        keys.push((key.to_string(), help.to_string()));
    }
    keys.push((
        "axes.KEY".into(),
        "V1,V2,…: sweep KEY over these values (crossed with the speeds)".into(),
    ));
    for v in Variable::ALL {
        let (lo, hi) = v.model_range();
        keys.push((
            format!("bounds.{}", v.key()),
            format!("LOWER:UPPER within {lo}–{hi}; frees the variable"),
        ));
        keys.push((
            format!("fixed.{}", v.key()),
            format!("a value within {lo}–{hi}; fixes the variable"),
        ));
    }
    keys.into_iter()
        .map(|(key, help)| SetKey { key, help })
        .collect()
}

/// A number of blade elements `N_j`.
fn elements(key: &str, value: &str) -> Result<usize, SetError> {
    integer_in(
        key,
        value,
        Resolution::MIN_ELEMENTS,
        Resolution::MAX_ELEMENTS,
    )
}

/// A number of time points per beat `N_t`.
fn timesteps(key: &str, value: &str) -> Result<usize, SetError> {
    integer_in(
        key,
        value,
        Resolution::MIN_TIMESTEPS,
        Resolution::MAX_TIMESTEPS,
    )
}

fn unknown_key(key: &str) -> SetError {
    let keys: Vec<String> = set_keys().into_iter().map(|k| k.key).collect();
    SetError::UnknownKey {
        key: key.into(),
        scope: String::new(),
        valid: keys.join(", "),
    }
}

impl StudySpec {
    /// `--set` on a validation study: its birds and speeds come from its
    /// data, its data files and minimum-power birds are the preset layer's
    /// (`preset::study::build` reads them); every other key as for any study.
    fn set_in_validation(&mut self, key: &str, value: &str) -> Result<(), SetError> {
        match key {
            "bird" | "speeds" => Err(SetError::NotHere {
                key: key.into(),
                reason: "a validation study takes every bird and speed from its data (--set data=FILE; docs/validation.md)".into(),
            }),
            k if k.starts_with("axes.") => Err(SetError::NotHere {
                key: key.into(),
                reason: "a validation study has one part per bird of its data and no sweep axes".into(),
            }),
            k if VALIDATION_KEYS.iter().any(|(v, _)| *v == k) => Err(SetError::NotHere {
                key: key.into(),
                reason: "a validation study's data files and minimum-power birds are read when the study is built (wingbeat run species-validation --set data=FILE)".into(),
            }),
            _ => {
                let data = self.validation.take();
                let applied = self.set(key, value);
                self.validation = data;
                applied
            }
        }
    }

    /// Refuses `--set`s (`(key, value)` in order, already applied) that
    /// contradict each other or the study, where one would silently be
    /// ignored: a speed variable set (`fixed.speed_ms`, `bounds.speed_ms`)
    /// while the study sweeps listed `speeds` (every point flies its listed
    /// speed), one variable both fixed and bounded, and a `search.method`
    /// after a `search.*` key it would undo.
    pub fn check_contradictions(&self, sets: &[(&str, &str)]) -> Result<(), SetError> {
        SearchMethod::check_order(sets)?;
        let given = |key: &str| sets.iter().rev().find(|(k, _)| *k == key);
        let speed = Variable::SpeedMs.key();
        for key in [format!("fixed.{speed}"), format!("bounds.{speed}")] {
            let (Some(&(k, v)), Speeds::List(list)) = (given(&key), &self.speeds) else {
                continue;
            };
            let second = match given("speeds") {
                Some((sk, sv)) => format!("--set {sk}={sv}"),
                None => format!("the study's speeds = {list:?}"),
            };
            return Err(SetError::Contradiction {
                first: format!("{k}={v}"),
                second,
                why: "a sweep over listed speeds flies every point at its own speed; \
                      drop one (speeds=free with bounds.speed_ms optimises the speed)"
                    .into(),
            });
        }
        if let Some(e) = self.part_override_of(sets) {
            return Err(e);
        }
        for &(k, v) in sets {
            let Some(name) = k.strip_prefix("fixed.") else {
                continue;
            };
            if let Some((bk, bv)) = given(&format!("bounds.{name}")) {
                return Err(SetError::Contradiction {
                    first: format!("{k}={v}"),
                    second: format!("--set {bk}={bv}"),
                    why: "a variable is either held fixed or optimised within bounds; give one"
                        .into(),
                });
            }
        }
        Ok(())
    }

    /// A `--set` of a key that one of the study's parts sets itself: each
    /// part applies its own settings after the command line's
    /// ([`StudySpec::points`]), so the value would not reach that part.
    fn part_override_of(&self, sets: &[(&str, &str)]) -> Option<SetError> {
        sets.iter().find_map(|&(k, v)| {
            let (part, own) = self.parts.iter().find_map(|part| {
                part.sets
                    .iter()
                    .find(|own| own.split_once('=').is_some_and(|(pk, _)| pk == k))
                    .map(|own| (part, own))
            })?;
            Some(SetError::Contradiction {
                first: format!("{k}={v}"),
                second: format!("part `{}`'s own {own}", part.name),
                why: "a part applies its own settings after --set, so this value would not \
                      reach it; for one condition run cruise-speed-sweep with the same keys, \
                      or drop this --set"
                    .into(),
            })
        })
    }

    /// Apply one `--set KEY=VALUE`.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), SetError> {
        if self.validation.is_some() {
            return self.set_in_validation(key, value);
        }
        match key {
            "bird" => self.bird = value.to_string(),
            "cost" => self.cost = by_name(key, value)?,
            "model" => self.model = by_name(key, value)?,
            "speeds" => {
                self.speeds = if value == "free" {
                    Speeds::Free
                } else {
                    let (lo, hi) = Variable::SpeedMs.model_range();
                    Speeds::List(sweep_in(key, value, lo, hi)?)
                }
            }
            "acceleration_ms2" => {
                let (lo, hi) = ACCELERATION_RANGE_MS2;
                self.acceleration_ms2 = number_in(key, value, lo, hi)?
            }
            "descent_deg" => {
                let (lo, hi) = DESCENT_RANGE_DEG;
                self.descent_deg = number_in(key, value, lo, hi)?
            }
            "mesh.points_per_variable" => {
                let (lo, hi) = POINTS_PER_VARIABLE;
                self.points_per_variable = integer_in(key, value, lo, hi)?
            }
            "resolution.elements" => self.resolution.elements = elements(key, value)?,
            "resolution.timesteps" => self.resolution.timesteps = timesteps(key, value)?,
            "resolution.search_elements" => self.search_resolution.elements = elements(key, value)?,
            "resolution.search_timesteps" => {
                self.search_resolution.timesteps = timesteps(key, value)?
            }
            k if VALIDATION_KEYS.iter().any(|(v, _)| *v == k) => {
                return Err(SetError::NotHere {
                    key: key.into(),
                    reason: "only a validation study (species-validation) takes its data files and minimum-power birds".into(),
                })
            }
            _ if self.search.set(key, value)? => {}
            _ => self.set_open_key(key, value)?,
        }
        Ok(())
    }

    /// A `--set` of a key no fixed name matches: a bird parameter (a
    /// study-level bird override), a sweep axis (`axes.KEY`), a free
    /// variable's bounds (`bounds.VAR`) or a fixed variable (`fixed.VAR`).
    fn set_open_key(&mut self, key: &str, value: &str) -> Result<(), SetError> {
        if let Some(&(_, lo, hi)) = BIRD_KEYS.iter().find(|(k, _, _)| *k == key) {
            let x = number_in(key, value, lo, hi)?;
            self.bird_overrides.retain(|(k, _)| k != key);
            self.bird_overrides.push((key.to_string(), x));
            return Ok(());
        }
        if let Some(axis_key) = key.strip_prefix("axes.") {
            return self.set_axis(key, axis_key, value);
        }
        if let Some(name) = key.strip_prefix("bounds.") {
            let v = by_name(key, name)?;
            let (lower, upper) = bounds(key, value)?;
            self.variables.free(v, lower, upper);
        } else if let Some(name) = key.strip_prefix("fixed.") {
            let v = by_name(key, name)?;
            self.variables.fix(v, number(key, value)?);
        } else {
            return Err(unknown_key(key));
        }
        self.variables
            .validate()
            .map_err(|source| SetError::field(key, value, source))?;
        Ok(())
    }

    /// `axes.KEY=V1,V2,…` (`key`, with `axis_key` the `KEY`): the sweep axis
    /// over `KEY`, replacing one already there.
    fn set_axis(&mut self, key: &str, axis_key: &str, value: &str) -> Result<(), SetError> {
        let values: Vec<String> = value
            .split(',')
            .map(|v| v.trim().to_string())
            .filter(|v| !v.is_empty())
            .collect();
        if values.is_empty() {
            return Err(invalid(key, value, "give V1,V2,…"));
        }
        // Every value must apply on its own.
        for v in &values {
            let mut probe = self.clone();
            probe.set(axis_key, v)?;
        }
        match self.axes.iter_mut().find(|a| a.key == axis_key) {
            Some(a) => a.values = values,
            None => self.axes.push(Axis {
                key: axis_key.to_string(),
                values,
            }),
        }
        Ok(())
    }
}
