//! Study presets: built-in TOML files under `presets/studies/` or user files.
//!
//! ```toml
//! name = "min-power-cruise"
//! description = "…"
//! thesis = "§5.1, Tables 3–4"
//! kind = "optimise"
//! bird = "pigeon"
//! cost = "power"                 # power | cost-of-transport | cost-of-vertical-transport
//! model = "full"
//! speeds = "free"                # "free", a list [0, 4, 8] or "START:STOP:STEP"
//! acceleration_ms2 = 0.0
//! descent_deg = 0.0
//!
//! [bounds]                       # free variables and their bounds
//! frequency_hz = [0, 50]
//!
//! [fixed]                        # fixed variables
//! downstroke_ratio = 0.5
//!
//! [mesh]
//! points_per_variable = 4
//!
//! [resolution]
//! elements = 32
//! timesteps = 400
//! search_elements = 8
//! search_timesteps = 64
//! ```
//!
//! Every variable must be either in `[bounds]` or in `[fixed]`.

use serde::Deserialize;
use std::collections::BTreeMap;

use super::data::DataFiles;
use super::error::{BuildError, PresetError};
use crate::model::Resolution;
use crate::model::Variable;
use crate::study::flight::VariableSet;
use crate::study::method::SearchMethod;
use crate::study::multistart::POINTS_PER_VARIABLE;
use crate::study::parse::{closed_range, sweep};
use crate::study::spec::{Speeds, StudySpec};

/// Built-in study presets: (name, TOML text).
pub const BUILT_IN: &[(&str, &str)] = &[
    (
        "min-power-cruise",
        include_str!("../../presets/studies/min-power-cruise.toml"),
    ),
    (
        "cruise-speed-sweep",
        include_str!("../../presets/studies/cruise-speed-sweep.toml"),
    ),
    (
        "elevation-bound",
        include_str!("../../presets/studies/elevation-bound.toml"),
    ),
    (
        "envelopes",
        include_str!("../../presets/studies/envelopes.toml"),
    ),
    (
        "lift-coefficient",
        include_str!("../../presets/studies/lift-coefficient.toml"),
    ),
    (
        "downstroke-ratio",
        include_str!("../../presets/studies/downstroke-ratio.toml"),
    ),
    (
        "extension-constrained",
        include_str!("../../presets/studies/extension-constrained.toml"),
    ),
    ("scale", include_str!("../../presets/studies/scale.toml")),
    (
        "scale-speed",
        include_str!("../../presets/studies/scale-speed.toml"),
    ),
    (
        "acceleration",
        include_str!("../../presets/studies/acceleration.toml"),
    ),
    ("climb", include_str!("../../presets/studies/climb.toml")),
    (
        "optimised-sensitivity",
        include_str!("../../presets/studies/optimised-sensitivity.toml"),
    ),
    (
        "species-validation",
        include_str!("../../presets/studies/species-validation.toml"),
    ),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: String,
    description: String,
    thesis: String,
    kind: String,
    bird: String,
    cost: String,
    model: String,
    speeds: SpeedsField,
    acceleration_ms2: f64,
    descent_deg: f64,
    bounds: BTreeMap<String, [f64; 2]>,
    #[serde(default)]
    fixed: BTreeMap<String, f64>,
    mesh: MeshTable,
    resolution: ResolutionTable,
    #[serde(default)]
    summary: Option<String>,
    #[serde(default)]
    bird_parameters: BTreeMap<String, f64>,
    #[serde(default)]
    axes: Vec<AxisTable>,
    #[serde(default)]
    parts: Vec<crate::study::spec::Part>,
    #[serde(default)]
    validation: Option<DataFiles>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisTable {
    key: String,
    values: Vec<toml::Value>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum SpeedsField {
    Text(String),
    List(Vec<f64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshTable {
    points_per_variable: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ResolutionTable {
    elements: usize,
    timesteps: usize,
    search_elements: usize,
    search_timesteps: usize,
}

/// Build a study from the preset `study`, an optional bird and `KEY=VALUE`
/// overrides applied in order (what `wingbeat run` and the TUI's launch form
/// do). Returns the validated spec and the overrides as given.
pub fn build(
    study: &str,
    bird: Option<&str>,
    sets: &[String],
) -> Result<(StudySpec, Vec<crate::session::Override>), BuildError> {
    let (spec, files) = load_with_files(study)?;
    apply_overrides(spec, files, bird, sets)
}

/// [`build`] with the preset's parts dropped first, so that `sets` (which
/// may then set what a part did, such as climb's `axes.descent_deg`)
/// make one condition of a study with parts, e.g. climb at 12 m/s and
/// ±15° with climb's bounds. A validation study makes its parts from its
/// data again.
pub fn build_without_parts(study: &str, sets: &[String]) -> Result<StudySpec, BuildError> {
    let (mut spec, files) = load_with_files(study)?;
    spec.parts.clear();
    apply_overrides(spec, files, None, sets).map(|(spec, _)| spec)
}

fn apply_overrides(
    mut spec: StudySpec,
    mut files: Option<DataFiles>,
    bird: Option<&str>,
    sets: &[String],
) -> Result<(StudySpec, Vec<crate::session::Override>), BuildError> {
    let mut overrides = super::any::parse_overrides(bird, sets, || {
        crate::study::spec::set_keys()
            .into_iter()
            .map(|k| k.key)
            .collect()
    })?;
    let mut reread = false;
    for o in &mut overrides {
        match files.as_mut() {
            Some(f) if validation_key(&o.key) => {
                set_data_key(f, o)?;
                reread = true;
            }
            _ => spec.set(&o.key, &o.value)?,
        }
    }
    if let (true, Some(f)) = (reread, &files) {
        spec.set_validation(f.read()?);
    }
    let sets: Vec<(&str, &str)> = overrides
        .iter()
        .map(|o| (o.key.as_str(), o.value.as_str()))
        .collect();
    spec.check_contradictions(&sets)?;
    spec.validate()?;
    Ok((spec, overrides))
}

fn validation_key(key: &str) -> bool {
    crate::study::spec::VALIDATION_KEYS
        .iter()
        .any(|(k, _)| *k == key)
}

/// One of a validation study's data keys; a file is recorded by its
/// absolute path, so a resumed or detached run reads the same file.
fn set_data_key(files: &mut DataFiles, o: &mut crate::session::Override) -> Result<(), BuildError> {
    if o.key == "minimum_power_birds" {
        files.minimum_power_birds = o
            .value
            .split(',')
            .map(str::trim)
            .filter(|b| !b.is_empty())
            .map(str::to_string)
            .collect();
        return Ok(());
    }
    if o.value != super::data::BUILT_IN {
        let path = std::path::Path::new(&o.value);
        if let Ok(absolute) = std::fs::canonicalize(path) {
            o.value = absolute.display().to_string();
        }
    }
    files.set(&o.key, &o.value);
    Ok(())
}

/// Name, description and thesis section of every built-in study.
pub fn list() -> Vec<(String, String, String)> {
    BUILT_IN
        .iter()
        .filter_map(|(name, text)| {
            let spec = parse(text, name).ok()?;
            Some((spec.name, spec.description, spec.thesis))
        })
        .collect()
}

/// Load a study by built-in name or TOML path.
pub fn load(spec: &str) -> Result<StudySpec, PresetError> {
    Ok(load_with_files(spec)?.0)
}

/// [`load`], with a validation study's data files (its `[validation]` table).
pub fn load_with_files(spec: &str) -> Result<(StudySpec, Option<DataFiles>), PresetError> {
    super::source::load("study", "study", spec, BUILT_IN, "", parse_with_files)
        .map(|(value, _)| value)
}

/// Parse a study TOML text; `origin` names it in error messages: the file,
/// its variables, its bird parameters and axes (through the study's own
/// `--set` checks), then the whole study.
pub fn parse(text: &str, origin: &str) -> Result<StudySpec, PresetError> {
    Ok(parse_with_files(text, origin)?.0)
}

/// [`parse`], with a validation study's data files, read into the study.
fn parse_with_files(
    text: &str,
    origin: &str,
) -> Result<(StudySpec, Option<DataFiles>), PresetError> {
    let f: StudyFile = super::source::from_toml(text, origin)?;
    if f.kind != "optimise" {
        return Err(PresetError::parse(
            origin,
            format!(
                "kind = \"{}\" is not a study kind (allowed: \"optimise\")",
                f.kind
            ),
        ));
    }
    let speeds = speeds_of(&f.speeds, origin)?;
    let variables = variables(&f, &speeds, origin)?;
    let mut spec = StudySpec {
        name: f.name,
        description: f.description,
        thesis: f.thesis,
        bird: f.bird,
        cost: f
            .cost
            .parse()
            .map_err(|e| PresetError::name(origin, "cost", e))?,
        model: f
            .model
            .parse()
            .map_err(|e| PresetError::name(origin, "model", e))?,
        speeds,
        acceleration_ms2: f.acceleration_ms2,
        descent_deg: f.descent_deg,
        variables,
        points_per_variable: f.mesh.points_per_variable,
        resolution: Resolution {
            elements: f.resolution.elements,
            timesteps: f.resolution.timesteps,
        },
        search_resolution: Resolution {
            elements: f.resolution.search_elements,
            timesteps: f.resolution.search_timesteps,
        },
        bird_overrides: Vec::new(),
        axes: Vec::new(),
        summary: f.summary.unwrap_or_else(|| "default".into()),
        search: SearchMethod::default(),
        parts: f.parts,
        validation: None,
    };
    if let Some(files) = &f.validation {
        if !spec.parts.is_empty() || !f.axes.is_empty() {
            return Err(PresetError::parse(
                origin,
                "a study with [validation] makes its parts from its data: no [[parts]] or [[axes]]",
            ));
        }
        spec.set_validation(files.read()?);
    }
    for (key, value) in &f.bird_parameters {
        spec.set(key, &value.to_string())
            .map_err(|e| PresetError::setting(origin, "[bird_parameters]: ", e))?;
    }
    for axis in &f.axes {
        set_axis(&mut spec, axis, origin)?;
    }
    check(&spec, origin)?;
    Ok((spec, f.validation))
}

/// The file's `speeds`: `"free"`, a sweep in text (`START:STOP:STEP` or
/// `V1,V2,…`) or a list of numbers.
fn speeds_of(field: &SpeedsField, origin: &str) -> Result<Speeds, PresetError> {
    Ok(match field {
        SpeedsField::Text(t) if t == "free" => Speeds::Free,
        SpeedsField::Text(t) => {
            Speeds::List(sweep("speeds", t).map_err(|e| PresetError::setting(origin, "", e))?)
        }
        SpeedsField::List(l) => Speeds::List(l.clone()),
    })
}

/// One `[[axes]]` table, set as `axes.KEY=V1,V2,…` (the study's own check
/// of every value).
fn set_axis(spec: &mut StudySpec, axis: &AxisTable, origin: &str) -> Result<(), PresetError> {
    let values: Vec<String> = axis
        .values
        .iter()
        .map(|v| match v {
            toml::Value::String(s) => s.clone(),
            other => other.to_string(),
        })
        .collect();
    spec.set(&format!("axes.{}", axis.key), &values.join(","))
        .map_err(|e| PresetError::setting(origin, &format!("[[axes]] {}: ", axis.key), e))
}

/// `[bounds]` and `[fixed]`: every variable in one of them (the speed may be
/// left out when `speeds` lists the speeds).
fn variables(f: &StudyFile, speeds: &Speeds, origin: &str) -> Result<VariableSet, PresetError> {
    let mut variables = VariableSet::default();
    let mut seen = Vec::new();
    for (key, [lo, hi]) in &f.bounds {
        let v: Variable = key
            .parse()
            .map_err(|e| PresetError::name(origin, "[bounds]", e))?;
        variables.free(v, *lo, *hi);
        seen.push(v);
    }
    for (key, value) in &f.fixed {
        let v: Variable = key
            .parse()
            .map_err(|e| PresetError::name(origin, "[fixed]", e))?;
        if seen.contains(&v) {
            return Err(PresetError::parse(
                origin,
                format!("`{key}` is in both [bounds] and [fixed]; keep one"),
            ));
        }
        variables.fix(v, *value);
        seen.push(v);
    }
    for v in Variable::ALL {
        let speed_listed = v == Variable::SpeedMs && matches!(speeds, Speeds::List(_));
        if !seen.contains(&v) && !speed_listed {
            return Err(PresetError::parse(
                origin,
                format!("missing `{}`: give it in [bounds] or [fixed]", v.key()),
            ));
        }
    }
    Ok(variables)
}

/// The whole study: a known summary, a consistent spec, a mesh in range.
fn check(spec: &StudySpec, origin: &str) -> Result<(), PresetError> {
    if (spec.summary == "species-validation") != spec.validation.is_some() {
        return Err(PresetError::parse(
            origin,
            "summary = \"species-validation\" and a [validation] table go together",
        ));
    }
    if !crate::study::summary::SUMMARIES.contains(&spec.summary.as_str()) {
        return Err(PresetError::parse(
            origin,
            format!(
                "summary = \"{}\" is not a known summary (allowed: {})",
                spec.summary,
                crate::study::summary::SUMMARIES.join(", ")
            ),
        ));
    }
    spec.validate()
        .map_err(|e| PresetError::setting(origin, "", e))?;
    let (lo, hi) = POINTS_PER_VARIABLE;
    if !(lo..=hi).contains(&spec.points_per_variable) {
        return Err(PresetError::Range {
            origin: origin.to_string(),
            key: "mesh.points_per_variable".into(),
            value: spec.points_per_variable.to_string(),
            allowed: closed_range("mesh.points_per_variable", lo, hi),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_studies_parse() {
        for (name, _) in BUILT_IN {
            let spec = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(&spec.name, name);
        }
    }
}
